//! The implicit step and its Newton iteration: the BDF formula, the predictor, the
//! imposed flux, and the Newton solve of `w - K f(w, dw/dt) = 0` (its Jacobian is
//! [`jacobian`](super::jacobian)'s).

use super::*;

impl Transient<'_> {
    /// The order of the step about to be taken: the settings' order once the history
    /// allows it (BDF-k needs k - 1 earlier states, its predictor k).
    pub(super) fn step_order(&self) -> usize {
        self.settings.order.min(self.past.len()).max(1)
    }

    /// Whether the step about to be taken is written in log-time (see [`log_time`]):
    /// every step but the first, which (no history: backward Euler from the undeformed
    /// state) is in `t` itself, so that its rate is `(w_1 - w_0)/h` and the volume
    /// bookkeeping of the samples (trapezoids in time) holds from the start.
    fn in_log_time(&self) -> bool {
        !self.past.is_empty()
    }

    /// The log-times `x = ln(t + t_0)` (`t` for the first step, [`Self::in_log_time`]) of
    /// the states behind a step to `t_n + h`: `t_n + h`, `t_n`, then the earlier ones (as
    /// many as `count` in all). The BDF polynomials are polynomials in `x`.
    fn nodes(&self, h: f64, count: usize) -> Vec<f64> {
        let t0 = self.settings.first_step;
        let x = |t: f64| {
            if self.in_log_time() {
                log_time(t, t0)
            } else {
                t
            }
        };
        let mut nodes = vec![x(self.time + h), x(self.time)];
        nodes.extend(self.past.iter().map(|(t, _)| x(*t)));
        nodes.truncate(count);
        nodes
    }

    /// The state at node `j` of [`Self::nodes`] (`j >= 1`).
    fn state(&self, j: usize) -> &[f64] {
        if j == 1 { &self.w } else { &self.past[j - 2].1 }
    }

    /// `dw/dt = alpha w + beta` for a step of size `h`: the derivative at `t_n + h` of the
    /// polynomial in log-time through the new state and the last `k` (variable-step BDF-k
    /// in `x = ln(t + t_0)`), divided by `dt/dx = t + t_0`.
    pub(super) fn bdf(&self, h: f64) -> (f64, Vec<f64>) {
        let weights = self.bdf_weights(h);
        let mut beta = vec![0.0; self.w.len()];
        for (j, wj) in weights.iter().enumerate().skip(1) {
            for (b, v) in beta.iter_mut().zip(self.state(j)) {
                *b += wj * v;
            }
        }
        (weights[0], beta)
    }

    /// The weights of `d/dt` at `t_n + h` on the new state and the last `k` (in the order
    /// of [`Self::nodes`]): the BDF formula of [`Self::bdf`].
    pub(super) fn bdf_weights(&self, h: f64) -> Vec<f64> {
        let k = self.step_order();
        let x = self.nodes(h, k + 1);
        let per_time = if self.in_log_time() {
            1.0 / (self.time + h + self.settings.first_step)
        } else {
            1.0
        };
        derivative_weights(&x)
            .into_iter()
            .map(|c| c * per_time)
            .collect()
    }

    /// The step that follows a step of size `h` from `t_n` (accepted, to `t_n + h`, or
    /// rejected, from `t_n` again) when the step in log-time is scaled by `factor`.
    pub(super) fn scaled_step(&self, h: f64, factor: f64, accepted: bool) -> f64 {
        let t0 = self.settings.first_step;
        let dx = log_time(self.time + h, t0) - log_time(self.time, t0);
        let from = if accepted { self.time + h } else { self.time } + t0;
        from * (factor * dx).exp_m1()
    }

    /// Extrapolated guess for the next state: the polynomial through the current state
    /// and the last `k` earlier ones, `k` the step's order (the current state alone before
    /// any history).
    pub(super) fn predict(&self, h: f64) -> Vec<f64> {
        let k = self.step_order().min(self.past.len());
        let x = self.nodes(h, k + 2);
        let mut out = vec![0.0; self.w.len()];
        for j in 1..x.len() {
            let l: f64 = (1..x.len())
                .filter(|m| *m != j)
                .map(|m| (x[0] - x[m]) / (x[j] - x[m]))
                .product();
            for (o, v) in out.iter_mut().zip(self.state(j)) {
                *o += l * v;
            }
        }
        out
    }

    /// The ratio of the corrector's error to `|corrector - predictor|` for a step of size
    /// `h` at the step's order `k` (Milne's device). With nodes `x_0 = t_n + h` and
    /// `x_1.. x_{k+1}` the earlier states, both errors are proportional to the `(k+1)`-th
    /// derivative: the extrapolation's by `prod_{i=1..k+1} (x_0 - x_i)`, the BDF value's
    /// (of opposite sign) by `prod_{i=1..k} (x_0 - x_i) / alpha`, `alpha` its weight of
    /// the new state. For BDF2 at constant steps this is 2/11.
    pub(super) fn milne_factor(&self, h: f64) -> f64 {
        let k = self.step_order();
        let x = self.nodes(h, k + 2);
        let alpha: f64 = derivative_weights(&x[..=k])[0];
        let corrector: f64 = x[1..=k].iter().map(|xi| x[0] - xi).product::<f64>() / alpha;
        let predictor: f64 = x[1..].iter().map(|xi| x[0] - xi).product();
        corrector / (corrector + predictor)
    }

    /// The imposed flux at time `t` (with the ramp).
    pub(super) fn imposed_flux(&self, t: f64) -> f64 {
        match self.supply {
            Supply::Flux(f) if self.settings.ramp_time > 0.0 => {
                f * (t / self.settings.ramp_time).min(1.0)
            }
            Supply::Flux(f) => f,
            _ => self.flux,
        }
    }

    /// Newton for one implicit step of size `h`. The Jacobian is reused from earlier steps
    /// (see [`StepJacobian`]) and rebuilt at the current iterate when the iteration
    /// contracts slowly or fails with a reused one.
    pub(super) fn solve_step(&mut self, h: f64, guess: &[f64]) -> Result<Solved, String> {
        match self.newton(h, guess, false) {
            Ok(solved) => Ok(solved),
            // A reused Jacobian may be too far from the current one: retry with a fresh one.
            Err(_) if self.jacobian.as_ref().is_some_and(|j| j.usable && !j.fresh) => {
                if let Some(j) = &mut self.jacobian {
                    j.usable = false;
                }
                self.newton(h, guess, true)
            }
            Err(reason) => Err(reason),
        }
    }

    fn newton(&mut self, h: f64, guess: &[f64], fresh_only: bool) -> Result<Solved, String> {
        let n = self.w.len();
        let np = self.quad.position.len();
        let (alpha, beta) = self.bdf(h);
        let k: MatRef<f64> = self.problem.compliance().as_ref();
        let pressure_mode = self.supply.pressure_driven();
        // A pump's compliance: dp/dt = alpha p + beta_p by the same BDF formula as dw/dt.
        let beta_p: f64 = self
            .bdf_weights(h)
            .iter()
            .skip(1)
            .zip(std::iter::once(&self.pressure).chain(self.past_pressure.iter()))
            .map(|(c, p)| c * p)
            .sum();
        // A pressure (drop or source) ramps from zero over `ramp_time` as a flux does.
        let ramp = if self.settings.ramp_time > 0.0 {
            ((self.time + h) / self.settings.ramp_time).min(1.0)
        } else {
            1.0
        };
        let mut w = guess.to_vec();
        let mut flux = self.imposed_flux(self.time + h);
        let mut iterations = 0;
        let mut previous_norm = f64::INFINITY;
        let mut previous_update = f64::INFINITY;
        let mut update_contraction = 0.0;
        if let Some(j) = &mut self.jacobian {
            j.fresh = false;
        }
        // The Newton error allowed: a share of the step's local error tolerance; near a
        // steady state (the last rate within NEAR_STEADY of the steady criterion) also
        // a hundredth of the steady rate over the step, so that Newton's error, divided by
        // a long step, does not read as motion that keeps the run from ever being steady.
        let allowed = {
            let share = NEWTON_SHARE * self.error_scale(guess);
            let wmax = self.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let steady = self.settings.steady_rate * wmax;
            if self.last.rate <= NEAR_STEADY * steady {
                share.min(1e-2 * steady * h)
            } else {
                share
            }
        };
        let mut c = vec![0.0; np];
        let mut dc = vec![0.0; np]; // -3 W q / g^4
        let mut q = vec![0.0; np];
        let mut cq = vec![0.0; np];
        let mut f = vec![0.0; n];
        let mut kf = faer::Col::<f64>::zeros(n);
        let mut rate = vec![0.0; n];
        let mut res = vec![0.0; n];
        let mut update_rhs = vec![0.0; n + usize::from(pressure_mode)];
        loop {
            iterations += 1;
            for ((r, w), b) in rate.iter_mut().zip(&w).zip(&beta) {
                *r = alpha * w + b;
            }
            // Per point: gap, c = W/g^3, local flux q.
            self.point_values(&w, &rate, flux, &mut c, &mut dc, &mut q)?;
            // Load f = Phi^T (c q) and residual R = w - K f - F w_ff.
            for ((o, a), b) in cq.iter_mut().zip(&c).zip(&q) {
                *o = a * b;
            }
            f.fill(0.0);
            self.add_cumulative_transpose_times(&cq, &mut f);
            // K f on this thread (faer's product is sequential at this size anyway).
            faer::linalg::matmul::matmul(
                kf.as_mut(),
                faer::Accum::Replace,
                k,
                faer::ColRef::from_slice(&f),
                1.0,
                faer::Par::Seq,
            );
            for (i, r) in res.iter_mut().enumerate() {
                *r = w[i] - kf[i] - flux * self.far_field[i];
            }
            let pressure: f64 = cq.iter().sum();
            // The pressure condition at the inlet: the cell's pressure there against what
            // the supply holds it at (for a pump, by its compliance's balance
            // C dp/dt = Q_pump - F).
            let drop_res = match self.supply {
                Supply::Flux(_) => 0.0,
                Supply::PressureDrop { drop, .. } => pressure - ramp * drop,
                Supply::Source {
                    pressure: p0,
                    resistance,
                    ..
                } => pressure - (ramp * p0 - resistance * flux),
                Supply::Pump { compliance, .. } => {
                    pressure + beta_p / alpha
                        - (ramp * self.pump_flux - flux) / (compliance * alpha)
                }
            };
            // Relative to the larger of w and K f: the residual's roundoff is that of K f.
            let scale = w
                .iter()
                .zip(kf.iter())
                .fold(1e-300f64, |m, (a, b)| m.max(a.abs()).max(b.abs()));
            let norm = res.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let drop_scale = match self.supply {
                Supply::Flux(_) => 1.0,
                Supply::PressureDrop { drop, .. } => drop,
                Supply::Source { pressure: p0, .. } => p0,
                // The largest term of the balance: the pressure, its history's share, and
                // the rise the pump's flux alone would give over the step.
                Supply::Pump { compliance, .. } => pressure
                    .abs()
                    .max((beta_p / alpha).abs())
                    .max(self.pump_flux / (compliance * alpha))
                    .max(1e-12),
            };
            // Converged: the residual below `newton_tolerance` relative to the scale of
            // `w`, or below `allowed` (a Newton error that small is negligible beside the
            // time discretisation's); or stagnating at
            // roundoff (the point-source load sums large terms) within a thousand times
            // `newton_tolerance`.
            let tol = self.settings.newton_tolerance;
            let target = (tol * scale).max(allowed);
            let contraction = norm / previous_norm;
            let stagnant = iterations >= 3 && norm <= 1e3 * tol * scale && contraction > 0.5;
            previous_norm = norm;
            if (norm <= target || stagnant)
                && drop_res.abs() <= 1e3 * tol * drop_scale
                && (drop_res.abs() <= tol * drop_scale || stagnant)
            {
                let converged = norm <= target && drop_res.abs() <= tol * drop_scale;
                return Ok(Solved {
                    w,
                    flux,
                    pressure,
                    rate,
                    iterations,
                    stagnant: !converged,
                });
            }
            let limit = self.settings.max_newton_iterations;
            if iterations > limit {
                return Err(format!(
                    "Newton did not converge in {limit} iterations (residual {norm:.2e})"
                ));
            }
            // A reused Jacobian is rebuilt here when it contracts slowly: by less than
            // SLOW_CONTRACTION, or so that reaching the target would take more than
            // three further iterations (a fresh one converges quadratically); a fresh one
            // is kept.
            let projected = if update_contraction < 1.0 {
                (target * (1.0 - update_contraction) / previous_update.max(1e-300)).ln()
                    / update_contraction.ln()
            } else {
                f64::INFINITY
            };
            let slow = update_contraction > SLOW_CONTRACTION || projected > MOST_REUSED_ITERATIONS;
            let pump = matches!(self.supply, Supply::Pump { .. });
            let stale = match &self.jacobian {
                None => true,
                Some(j) => {
                    !j.usable || (!j.fresh && (fresh_only || slow)) || (pump && !j.built_at(alpha))
                }
            };
            if stale {
                let storage = self.jacobian.take();
                self.jacobian = Some(self.build_jacobian(alpha, &c, &dc, storage));
                self.jacobian_builds += 1;
                self.factorisations += 1;
            }
            let Some(jacobian) = &mut self.jacobian else {
                return Err("no Jacobian".into());
            };
            if jacobian.needs_factorisation(alpha) {
                jacobian.factorise(alpha);
                self.factorisations += 1;
            }
            for (d, r) in update_rhs.iter_mut().zip(&res) {
                *d = -r;
            }
            if pressure_mode {
                update_rhs[n] = -drop_res;
            }
            jacobian.solve_in_place(&mut update_rhs);
            let delta = &update_rhs;
            // Damped update: the step halved (at most 30 times) until the gap stays open
            // at every node; if it never does, the smallest step is taken anyway and the
            // next iterate's gap check reports the failure.
            let dw = &delta[..n];
            let smallest = 0.5_f64.powi(30);
            let (next, lambda) =
                crate::newton::damped_update(&w, dw, 30, |x| x.iter().all(|v| 1.0 + v > 0.0))
                    .unwrap_or_else(|| {
                        let last = w.iter().zip(dw).map(|(a, d)| a + smallest * d).collect();
                        (last, smallest)
                    });
            if next.iter().any(|v| !v.is_finite()) || !flux.is_finite() {
                return Err("Newton produced a non-finite iterate".into());
            }
            // Converged on the update (flux supply): a full Newton update whose size, times
            // theta/(1 - theta) for the observed contraction theta of the updates (taken
            // as 1 at the first), is below the target is the remaining error of the
            // iterate it produced, which is accepted without another residual.
            let update = dw.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let theta = update / previous_update;
            previous_update = update;
            update_contraction = theta;
            let remaining = if iterations == 1 {
                update
            } else if theta < 1.0 {
                update * theta / (1.0 - theta)
            } else {
                f64::INFINITY
            };
            if !pressure_mode && lambda == 1.0 && remaining <= target {
                let rate = next.iter().zip(&beta).map(|(w, b)| alpha * w + b).collect();
                return Ok(Solved {
                    w: next,
                    flux,
                    pressure: 0.0,
                    rate,
                    iterations,
                    stagnant: false,
                });
            }
            w = next;
            if pressure_mode {
                flux += lambda * delta[n];
            }
        }
    }

    /// Gap-dependent values at each quadrature point: `c = W/g^3`, `dc = -3 W q/g^4` and the
    /// local flux `q = F - dV/dt`; an error if the gap closed at a point.
    pub(super) fn point_values(
        &self,
        w: &[f64],
        rate: &[f64],
        flux: f64,
        c: &mut [f64],
        dc: &mut [f64],
        q: &mut [f64],
    ) -> Result<(), String> {
        // dV/dt(s_p) = sum_j Phi_j(s_p) rate_j: the nodes before the point's element
        // contribute their whole moment (a running sum), its own three their partial one.
        let partial = &self.quad.partial;
        let moment = &self.quad.moment;
        let (mut before, mut upto) = (0.0, 0);
        for p in 0..c.len() {
            let e = self.quad.element[p];
            while upto < 2 * e {
                before += moment[upto] * rate[upto];
                upto += 1;
            }
            let g = gap_on_element(w, e, &self.quad.basis[p]);
            if g.is_nan() || g <= 0.0 {
                return Err(format!("the gap closed in a Newton iterate (g = {g:.2e})"));
            }
            let vdot = before + (0..3).map(|a| partial[p][a] * rate[2 * e + a]).sum::<f64>();
            q[p] = flux - vdot;
            let wp = self.quad.weight[p] * self.active[p];
            let g3 = g * g * g;
            c[p] = wp / g3;
            dc[p] = -3.0 * wp * q[p] / (g3 * g);
        }
        Ok(())
    }

    /// `out += Phi^T v` over the quadrature points: node `i` takes its whole moment times
    /// the sum of `v` over the elements beyond it
    /// ([`add_moment_times_tail`](crate::lubrication::add_moment_times_tail)), and its
    /// partial moment at the points of its own elements.
    pub(super) fn add_cumulative_transpose_times(&self, v: &[f64], out: &mut [f64]) {
        let mut per_element = vec![0.0; (out.len() - 1) / 2];
        for ((vp, e), partial) in v.iter().zip(&self.quad.element).zip(&self.quad.partial) {
            per_element[*e] += vp;
            for a in 0..3 {
                out[2 * e + a] += partial[a] * vp;
            }
        }
        crate::lubrication::add_moment_times_tail(&self.quad.moment, &per_element, out);
    }
}

/// The log-time `x = ln(t + t_0)` in which the BDF formulas are written (`t_0` the first
/// step). The early spreading is self-similar (`w ~ t^(1/3)` profiles), smooth in `ln t`:
/// steps of a constant ratio in `t` are constant in `x`, so the step-ratio limits of
/// variable-step BDF3/4 ([`MAX_GROWTH`](super::control)) no longer cap the growth of the
/// step over the ten decades from the first step; where the step is short beside `t`
/// (the passage past the fold, the closure), `x` is `t` rescaled.
pub(super) fn log_time(t: f64, t0: f64) -> f64 {
    (t + t0).ln()
}

/// Weights `c_j` with `p'(x_0) = sum_j c_j p(x_j)` for the polynomial through the nodes.
pub(super) fn derivative_weights(x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|j| {
            if j == 0 {
                x[1..].iter().map(|xm| 1.0 / (x[0] - xm)).sum()
            } else {
                let others: f64 = (1..x.len())
                    .filter(|m| *m != j)
                    .map(|m| (x[0] - x[m]) / (x[j] - x[m]))
                    .product();
                others / (x[j] - x[0])
            }
        })
        .collect()
}

/// A reused Jacobian contracting by less than this per iteration is rebuilt.
const SLOW_CONTRACTION: f64 = 0.8;

/// A reused Jacobian projected to need more iterations than this to converge is rebuilt
/// (an iteration costs about a tenth of a build and factorisation).
const MOST_REUSED_ITERATIONS: f64 = 6.0;

/// Newton stops at this fraction of the step's local error tolerance (or at
/// `newton_tolerance`, whichever is looser): loose enough to save iterations, tight enough
/// that the choke times do not move (`docs/measurements.md`).
const NEWTON_SHARE: f64 = 1e-1;

/// How close to the steady-rate criterion (as a multiple of it) the last rate of change
/// must be for the Newton target to tighten to the steady rate over the step.
const NEAR_STEADY: f64 = 1e3;
