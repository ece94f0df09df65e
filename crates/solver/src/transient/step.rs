//! The implicit step and its Newton iteration: the BDF formula, the predictor, the
//! imposed flux, and the Newton solve of `w - K f(w, dw/dt) = 0` with its Jacobian.

use super::*;

impl Transient<'_> {
    /// `dw/dt = alpha w + beta` for a step of size `h` (BDF2, or BDF1 without history).
    pub(super) fn bdf(&self, h: f64) -> (f64, Vec<f64>) {
        match &self.w_prev {
            None => (1.0 / h, self.w.iter().map(|w| -w / h).collect()),
            Some(wp) => {
                let om = h / self.h_prev;
                let alpha = (1.0 + 2.0 * om) / ((1.0 + om) * h);
                let beta = self
                    .w
                    .iter()
                    .zip(wp)
                    .map(|(wn, wm)| (-(1.0 + om) * wn + om * om / (1.0 + om) * wm) / h)
                    .collect();
                (alpha, beta)
            }
        }
    }

    /// Extrapolated guess for the next state.
    pub(super) fn predict(&self, h: f64) -> Vec<f64> {
        match &self.w_prev {
            None => self.w.clone(),
            Some(wp) => {
                let r = h / self.h_prev;
                self.w
                    .iter()
                    .zip(wp)
                    .map(|(wn, wm)| wn + r * (wn - wm))
                    .collect()
            }
        }
    }

    /// The imposed flux at time `t` (with the ramp).
    pub(super) fn imposed_flux(&self, t: f64) -> f64 {
        match self.supply {
            Supply::Flux(f) if self.settings.ramp_time > 0.0 => {
                f * (t / self.settings.ramp_time).min(1.0)
            }
            Supply::Flux(f) => f,
            Supply::PressureDrop { .. } => self.flux,
        }
    }

    /// Newton for one implicit step of size `h`.
    pub(super) fn solve_step(&self, h: f64, guess: &[f64]) -> Result<Solved, String> {
        let n = self.w.len();
        let np = self.quad.position.len();
        let (alpha, beta) = self.bdf(h);
        let k: MatRef<f64> = self.problem.compliance().as_ref();
        let phi = &self.quad.cumulative;
        let pressure_mode = matches!(self.supply, Supply::PressureDrop { .. });
        let mut w = guess.to_vec();
        let mut flux = self.imposed_flux(self.time + h);
        let mut iterations = 0;
        let mut previous_norm = f64::INFINITY;
        loop {
            iterations += 1;
            let rate: Vec<f64> = w.iter().zip(&beta).map(|(w, b)| alpha * w + b).collect();
            // Per point: gap, c = W/g^3, local flux q.
            let mut c = vec![0.0; np];
            let mut dc = vec![0.0; np]; // -3 W q / g^4
            let mut q = vec![0.0; np];
            for p in 0..np {
                let e = self.quad.element[p];
                let g = gap_on_element(&w, e, &self.quad.basis[p]);
                if g.is_nan() || g <= 0.0 {
                    return Err(format!("the gap closed in a Newton iterate (g = {g:.2e})"));
                }
                let mut vdot = 0.0;
                for j in 0..=(2 * e + 2).min(n - 1) {
                    vdot += phi[(p, j)] * rate[j];
                }
                q[p] = flux - vdot;
                let wp = self.quad.weight[p] * self.active[p];
                c[p] = wp / (g * g * g);
                dc[p] = -3.0 * wp * q[p] / (g * g * g * g);
            }
            // Load f = Phi^T (c q) and residual R = w - K f - F w_ff.
            let cq: Vec<f64> = c.iter().zip(&q).map(|(a, b)| a * b).collect();
            let mut f = vec![0.0; n];
            for p in 0..np {
                let e = self.quad.element[p];
                for i in 0..=(2 * e + 2).min(n - 1) {
                    f[i] += phi[(p, i)] * cq[p];
                }
            }
            let kf = k * faer::ColRef::from_slice(&f);
            let res: Vec<f64> = (0..n)
                .map(|i| w[i] - kf[i] - flux * self.far_field[i])
                .collect();
            let drop_res = match self.supply {
                Supply::PressureDrop { drop, .. } => cq.iter().sum::<f64>() - drop,
                Supply::Flux(_) => 0.0,
            };
            // Relative to the larger of w and K f: the residual's roundoff is that of K f.
            let scale = w
                .iter()
                .zip(kf.iter())
                .fold(1e-300f64, |m, (a, b)| m.max(a.abs()).max(b.abs()));
            let norm = res.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let drop_scale = match self.supply {
                Supply::PressureDrop { drop, .. } => drop,
                Supply::Flux(_) => 1.0,
            };
            // Converged, or stagnating at roundoff (the point-source load sums large
            // terms) within a thousand times the tolerance.
            let tol = self.settings.newton_tolerance;
            let stagnant =
                iterations >= 3 && norm <= 1e3 * tol * scale && norm > 0.5 * previous_norm;
            previous_norm = norm;
            if (norm <= tol * scale || stagnant)
                && drop_res.abs() <= 1e3 * tol * drop_scale
                && (drop_res.abs() <= tol * drop_scale || stagnant)
            {
                let converged = norm <= tol * scale && drop_res.abs() <= tol * drop_scale;
                return Ok(Solved {
                    w,
                    flux,
                    rate,
                    iterations,
                    stagnant: !converged,
                });
            }
            if iterations > self.settings.max_newton_iterations {
                return Err(format!(
                    "Newton did not converge in {} iterations (residual {norm:.2e})",
                    self.settings.max_newton_iterations
                ));
            }
            // Jacobian of f: Phi^T [diag(c) (-alpha Phi) + D], D_pj = dc_p phi_j(s_p).
            let mut scaled = Mat::<f64>::zeros(np, n);
            for p in 0..np {
                let e = self.quad.element[p];
                for j in 0..=(2 * e + 2).min(n - 1) {
                    scaled[(p, j)] = -alpha * c[p] * phi[(p, j)];
                }
                for a in 0..3 {
                    scaled[(p, 2 * e + a)] += dc[p] * self.quad.basis[p][a];
                }
            }
            let jf = phi.transpose() * &scaled;
            let m = n + usize::from(pressure_mode);
            let mut jac = Mat::<f64>::zeros(m, m);
            let kj = k * &jf;
            for i in 0..n {
                for j in 0..n {
                    jac[(i, j)] = -kj[(i, j)];
                }
                jac[(i, i)] += 1.0;
            }
            let mut rhs = Mat::<f64>::zeros(m, 1);
            for i in 0..n {
                rhs[(i, 0)] = -res[i];
            }
            if pressure_mode {
                // dR/dF = -K Phi^T c; dR_F/dw = sum_p scaled[p, j]; dR_F/dF = sum_p c_p.
                let mut phic = vec![0.0; n];
                for p in 0..np {
                    let e = self.quad.element[p];
                    for i in 0..=(2 * e + 2).min(n - 1) {
                        phic[i] += phi[(p, i)] * c[p];
                    }
                }
                let kc = k * faer::ColRef::from_slice(&phic);
                for i in 0..n {
                    jac[(i, n)] = -kc[i] - self.far_field[i];
                }
                for j in 0..n {
                    let mut s = 0.0;
                    for p in 0..np {
                        s += scaled[(p, j)];
                    }
                    jac[(n, j)] = s;
                }
                jac[(n, n)] = c.iter().sum();
                rhs[(n, 0)] = -drop_res;
            }
            let delta = jac.partial_piv_lu().solve(&rhs);
            // Damped update: the step halved (at most 30 times) until the gap stays open
            // at every node; if it never does, the smallest step is taken anyway and the
            // next iterate's gap check reports the failure.
            let dw: Vec<f64> = (0..n).map(|i| delta[(i, 0)]).collect();
            let smallest = 0.5_f64.powi(30);
            let (next, lambda) =
                crate::newton::damped_update(&w, &dw, 30, |x| x.iter().all(|v| 1.0 + v > 0.0))
                    .unwrap_or_else(|| {
                        let last = w.iter().zip(&dw).map(|(a, d)| a + smallest * d).collect();
                        (last, smallest)
                    });
            w = next;
            if pressure_mode {
                flux += lambda * delta[(n, 0)];
            }
            if w.iter().any(|v| !v.is_finite()) || !flux.is_finite() {
                return Err("Newton produced a non-finite iterate".into());
            }
        }
    }
}
