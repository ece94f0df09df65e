//! The time-dependent cell (Eq. 3 of the paper): spreading, approach to a steady state,
//! and choking.
//!
//! Owns the method of lines on the surface grid of a [`SteadyProblem`] (its factorised
//! slab and compliance `K` are reused). The slab is quasi-static, `w = K f`, and the
//! fluid obeys `dw/dt = (1/m) d/ds (m g^3 dP/ds)` (docs/solver.md, Equations). Integrating the
//! lubrication equation from the axis gives the local flux
//!
//! ```text
//!   q(s, t) = F - dV/dt (s, t),   V(s, t) = int_0^s w m ds,
//! ```
//!
//! and the load on surface node `i`, by parts as in the steady problem,
//! `f_i = int_0^S omega q g^-3 Phi_i ds` with `Phi_i(s) = int_0^s phi_i m ds`, so that
//! `dV/dt` at a quadrature point is `sum_j Phi_j(s_p) dw_j/dt`. Each implicit step solves
//! `w - K f(w, dw/dt) = 0` by Newton with the analytic Jacobian; `dw/dt` is the
//! variable-step BDF2 formula (BDF1 for the first step), the step size is chosen from a
//! predictor-corrector estimate of the local error, and Newton failures halve it.
//!
//! A run stops at a steady state (`max |dw/dt| <= steady_rate * max |w|`), at choking
//! (the minimum gap below `choke_gap`: `t_choke` is interpolated between the two steps
//! around the crossing), or at `end_time`. With a fixed pressure drop between an inlet
//! radius and the rim instead of a fixed flux, `F(t)` joins the unknowns.

use crate::error::SolverError;
use crate::lubrication::{PointQuadrature, deflection_minimum, deflection_volume, gap_on_element};
use crate::mesh::Geometry;
use crate::observe::Observe;
use crate::steady::SteadyProblem;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// How fluid is supplied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Supply {
    /// A constant flux `F` (the rim flux `Lambda` for the boundary layer) from `t = 0`.
    Flux(f64),
    /// A constant pressure drop (units of `G b/d`) between the inlet radius (slab depths;
    /// snapped to the nearest surface vertex) and the rim.
    PressureDrop { drop: f64, inlet_radius: f64 },
}

/// Tolerances and limits of a time run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TransientSettings {
    /// First step (time unit `t* = 12 mu d^3/(G b^3)`): tiny, to resolve the early
    /// `t^(1/3)` spreading.
    pub first_step: f64,
    /// A step that fails below this size ends the run with an error.
    pub min_step: f64,
    pub max_step: f64,
    /// Local error per step, relative to `min(max|w|, min gap)`.
    pub tolerance: f64,
    pub end_time: f64,
    /// Steady when `max|dw/dt| <= steady_rate * max|w|`.
    pub steady_rate: f64,
    /// Choked when the minimum gap (units of b) falls below this.
    pub choke_gap: f64,
    pub max_steps: usize,
    pub newton_tolerance: f64,
    pub max_newton_iterations: usize,
    /// The imposed flux ramps linearly from 0 over this time (0: switched on at once).
    /// The 2D layer needs a ramp: its far-field displacement profile is proportional to
    /// the flux, and switching it on instantly makes the initial `dw/dt` singular; when
    /// this is 0 there, [`BOUNDARY_LAYER_RAMP`] is used.
    pub ramp_time: f64,
}

/// Default flux ramp of the 2D boundary layer (units of t*). A ramp of 0.1 t* chokes the
/// layer during the ramp below its fold (the far field displaces the solid faster than the
/// fluid relaxes); 1 t* and 10 t* both settle below the fold and choke above it (steady states and choke
/// times lie at t ~ 1 to 100).
pub const BOUNDARY_LAYER_RAMP: f64 = 1.0;

impl Default for TransientSettings {
    fn default() -> Self {
        Self {
            first_step: 1e-10,
            min_step: 1e-16,
            max_step: 1e4,
            tolerance: 1e-3,
            end_time: 1e6,
            steady_rate: 1e-9,
            choke_gap: 1e-3,
            max_steps: 200_000,
            newton_tolerance: 1e-9,
            max_newton_iterations: 12,
            ramp_time: 0.0,
        }
    }
}

/// The state after an accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub time: f64,
    /// Flux in at the axis (`F`, or `Lambda` in 2D; varies for a pressure supply).
    pub flux_in: f64,
    /// Flux out at the rim `q(S)`.
    pub outflux: f64,
    /// Central deflection `w(0)` (cell only).
    pub central_deflection: Option<f64>,
    /// Minimum gap `1 + min w` (units of b) and where it is (`A - r`, slab depths).
    pub min_gap: f64,
    pub min_gap_distance_from_rim: f64,
    /// Front of the injected fluid `r_f` from `int_0^{r_f} r g dr = int F dt` (cell only;
    /// `None` once the front has reached the rim).
    pub front: Option<f64>,
    /// `int F dt`, `int q(S) dt` (trapezoid) and `int w m ds`: the global balance is
    /// `injected = outflow + gap volume change`.
    pub injected: f64,
    pub outflow: f64,
    pub gap_volume_change: f64,
    /// The same balance at mid-radius `s = S/2`: `V(S/2)` and `int q(S/2) dt`.
    pub inner_volume: f64,
    pub inner_outflow: f64,
    /// `max |dw/dt|`.
    pub rate: f64,
    pub step_size: f64,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// The deflection stopped changing.
    Steady { time: f64 },
    /// The minimum gap crossed `threshold` at `time`.
    Choked { time: f64, threshold: f64 },
    /// `end_time` was reached first.
    EndTime { time: f64 },
}

/// A whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransientRun {
    pub geometry: Geometry,
    pub supply: Supply,
    /// The inlet radius actually used (snapped to a vertex), for a pressure supply.
    pub inlet_radius: Option<f64>,
    pub outcome: Outcome,
    pub samples: Vec<Sample>,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    /// Steps whose Newton iteration was accepted on stagnation at roundoff (residual
    /// below 1000x the tolerance and no longer falling) rather than at the tolerance.
    pub stagnant_steps: usize,
    pub seconds: f64,
    /// Final surface deflection.
    #[serde(skip)]
    pub deflection: Vec<f64>,
}

/// What one call of [`Transient::step`] produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStep {
    Accepted(Sample),
    Finished(Outcome),
}

/// The time-stepping state machine (callers may observe and stop it between steps).
pub struct Transient<'a> {
    problem: &'a SteadyProblem,
    quad: PointQuadrature,
    settings: TransientSettings,
    supply: Supply,
    /// Point mask for the pressure supply (1 outside the inlet, 0 inside).
    active: Vec<f64>,
    inlet_radius: Option<f64>,
    far_field: Vec<f64>,
    time: f64,
    w: Vec<f64>,
    w_prev: Option<Vec<f64>>,
    h_prev: f64,
    flux: f64,
    step_size: f64,
    steps: usize,
    rejected: usize,
    newton_iterations: usize,
    stagnant_steps: usize,
    last: Sample,
    finished: Option<Outcome>,
    mid_index: usize,
    /// `q(S/2)` at the last accepted step.
    last_inner_flux: f64,
}

/// One converged implicit step.
struct Solved {
    w: Vec<f64>,
    flux: f64,
    rate: Vec<f64>,
    iterations: usize,
    /// Accepted on stagnation (residual within 1000x the tolerance, no longer falling)
    /// rather than at the tolerance itself.
    stagnant: bool,
}

impl<'a> Transient<'a> {
    /// Starts from the undeformed, fluid-filled cell at `t = 0`.
    pub fn new(
        problem: &'a SteadyProblem,
        supply: Supply,
        settings: TransientSettings,
    ) -> Result<Self, SolverError> {
        let check = |name: &'static str, v: f64, accepted: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SolverError::InvalidParameter {
                    name,
                    value: v,
                    accepted: accepted.into(),
                })
            }
        };
        check(
            "end-time",
            settings.end_time,
            "a time > 0 (units of 12 mu d^3/(G b^3))",
        )?;
        check(
            "choke-gap",
            settings.choke_gap,
            "a gap in (0, 1) (units of b)",
        )?;
        if settings.choke_gap >= 1.0 {
            return Err(SolverError::InvalidParameter {
                name: "choke-gap",
                value: settings.choke_gap,
                accepted: "a gap in (0, 1) (units of b)".into(),
            });
        }
        let mut settings = settings;
        if !problem.geometry().is_axisymmetric() && settings.ramp_time == 0.0 {
            settings.ramp_time = BOUNDARY_LAYER_RAMP;
        }
        if !(settings.ramp_time.is_finite() && settings.ramp_time >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "ramp-time",
                value: settings.ramp_time,
                accepted: "a time >= 0".into(),
            });
        }
        let quad = problem.coupling().point_quadrature();
        let nodes = problem.nodes();
        let length = problem.geometry().length();
        let (flux, active, inlet_radius) = match supply {
            Supply::Flux(f) => {
                check("flux", f, "a flux F > 0")?;
                let initial = if settings.ramp_time > 0.0 { 0.0 } else { f };
                (initial, vec![1.0; quad.position.len()], None)
            }
            Supply::PressureDrop { drop, inlet_radius } => {
                check(
                    "pressure-drop",
                    drop,
                    "a pressure drop > 0 (units of G b/d)",
                )?;
                if !problem.geometry().is_axisymmetric() {
                    return Err(SolverError::InvalidParameter {
                        name: "pressure-drop",
                        value: drop,
                        accepted: "a pressure supply for the axisymmetric cell only".into(),
                    });
                }
                if !(inlet_radius.is_finite() && inlet_radius > 0.0 && inlet_radius < 0.5 * length)
                {
                    return Err(SolverError::InvalidParameter {
                        name: "inlet-radius",
                        value: inlet_radius,
                        accepted: format!("a radius in (0, {}) slab depths", 0.5 * length),
                    });
                }
                // Snap to the nearest element vertex.
                let r_in = nodes
                    .iter()
                    .step_by(2)
                    .copied()
                    .filter(|s| *s > 0.0)
                    .min_by(|a, b| {
                        (a - inlet_radius)
                            .abs()
                            .total_cmp(&(b - inlet_radius).abs())
                    })
                    .unwrap_or(inlet_radius);
                let active = quad
                    .position
                    .iter()
                    .map(|s| if *s > r_in { 1.0 } else { 0.0 })
                    .collect();
                (0.0, active, Some(r_in))
            }
        };
        let n = nodes.len();
        let mid = nodes
            .iter()
            .enumerate()
            .step_by(2)
            .min_by(|a, b| {
                (a.1 - 0.5 * length)
                    .abs()
                    .total_cmp(&(b.1 - 0.5 * length).abs())
            })
            .map_or(0, |(i, _)| i);
        Ok(Self {
            problem,
            quad,
            settings,
            supply,
            active,
            inlet_radius,
            far_field: problem.far_field_response().to_vec(),
            time: 0.0,
            w: vec![0.0; n],
            w_prev: None,
            h_prev: 0.0,
            flux,
            step_size: settings.first_step,
            steps: 0,
            rejected: 0,
            newton_iterations: 0,
            stagnant_steps: 0,
            last: Sample {
                time: 0.0,
                flux_in: flux,
                outflux: 0.0,
                central_deflection: problem.geometry().is_axisymmetric().then_some(0.0),
                min_gap: 1.0,
                min_gap_distance_from_rim: 0.0,
                front: problem.geometry().is_axisymmetric().then_some(0.0),
                injected: 0.0,
                outflow: 0.0,
                gap_volume_change: 0.0,
                inner_volume: 0.0,
                inner_outflow: 0.0,
                rate: 0.0,
                step_size: 0.0,
            },
            finished: None,
            mid_index: mid,
            last_inner_flux: flux,
        })
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn deflection(&self) -> &[f64] {
        &self.w
    }

    pub fn inlet_radius(&self) -> Option<f64> {
        self.inlet_radius
    }

    /// `dw/dt = alpha w + beta` for a step of size `h` (BDF2, or BDF1 without history).
    fn bdf(&self, h: f64) -> (f64, Vec<f64>) {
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
    fn predict(&self, h: f64) -> Vec<f64> {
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
    fn imposed_flux(&self, t: f64) -> f64 {
        match self.supply {
            Supply::Flux(f) if self.settings.ramp_time > 0.0 => {
                f * (t / self.settings.ramp_time).min(1.0)
            }
            Supply::Flux(f) => f,
            Supply::PressureDrop { .. } => self.flux,
        }
    }

    /// Newton for one implicit step of size `h`.
    fn solve_step(&self, h: f64, guess: &[f64]) -> Result<Solved, String> {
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

    /// `r_f` with `int_0^{r_f} m g ds = volume` (cell only; `None` past the rim).
    fn front(&self, w: &[f64], volume: f64) -> Option<f64> {
        let g = self.problem.geometry();
        if !g.is_axisymmetric() {
            return None;
        }
        let nodes = self.problem.nodes();
        let rule = crate::quadrature::GaussRule::new(4);
        let mut acc = 0.0;
        for e in 0..(nodes.len() - 1) / 2 {
            let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
            let integral = |t_end: f64| -> f64 {
                rule.points
                    .iter()
                    .zip(&rule.weights)
                    .map(|(t, wt)| {
                        let tt = t * t_end;
                        let b = crate::elastic::quadratic_basis(tt);
                        let gap = gap_on_element(w, e, &b);
                        wt * t_end * (s1 - s0) * gap * g.measure(s0 + (s1 - s0) * tt)
                    })
                    .sum()
            };
            let whole = integral(1.0);
            if acc + whole >= volume {
                // Bisection inside the element (the integrand is positive).
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if acc + integral(mid) < volume {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return Some(s0 + (s1 - s0) * 0.5 * (lo + hi));
            }
            acc += whole;
        }
        None
    }

    /// The sample after a step of size `h` to `solved`, and the flux `q(S/2)` there.
    fn sample(&self, solved: &Solved, h: f64) -> (Sample, f64) {
        let nodes = self.problem.nodes();
        let g = self.problem.geometry();
        let (w_min, s_min) = deflection_minimum(nodes, &solved.w);
        let outflux = solved.flux
            - self
                .quad
                .moment
                .iter()
                .zip(&solved.rate)
                .map(|(m, r)| m * r)
                .sum::<f64>();
        // V(S/2) and its rate, integrated up to the mid vertex.
        let mid = self.mid_index;
        let inner = |v: &[f64]| -> f64 { deflection_volume(&g, &nodes[..=mid], &v[..=mid]) };
        let inner_volume = inner(&solved.w);
        let inner_rate = inner(&solved.rate);
        let t_new = self.time + h;
        let injected = self.last.injected + 0.5 * h * (self.last.flux_in + solved.flux);
        let inner_q = solved.flux - inner_rate;
        let prev_inner_q = if self.steps == 0 {
            inner_q
        } else {
            self.last_inner_flux
        };
        let sample = Sample {
            time: t_new,
            flux_in: solved.flux,
            outflux,
            central_deflection: g.is_axisymmetric().then(|| solved.w[0]),
            min_gap: 1.0 + w_min.min(0.0),
            min_gap_distance_from_rim: g.length() - s_min,
            front: self.front(&solved.w, injected),
            injected,
            outflow: self.last.outflow
                + 0.5
                    * h
                    * (if self.steps == 0 {
                        outflux
                    } else {
                        self.last.outflux
                    } + outflux),
            gap_volume_change: deflection_volume(&g, nodes, &solved.w),
            inner_volume,
            inner_outflow: self.last.inner_outflow + 0.5 * h * (prev_inner_q + inner_q),
            rate: solved.rate.iter().fold(0.0, |m, v| m.max(v.abs())),
            step_size: h,
        };
        (sample, inner_q)
    }

    /// Advances by one accepted step, or reports how the run ended.
    pub fn step(&mut self) -> Result<TimeStep, SolverError> {
        if let Some(o) = self.finished {
            return Ok(TimeStep::Finished(o));
        }
        let s = self.settings;
        if self.time >= s.end_time || self.steps >= s.max_steps {
            let o = Outcome::EndTime { time: self.time };
            self.finished = Some(o);
            return Ok(TimeStep::Finished(o));
        }
        loop {
            let h = self.step_size.min(s.max_step).min(s.end_time - self.time);
            let predicted = self.predict(h);
            match self.solve_step(h, &predicted) {
                Ok(solved) => {
                    self.newton_iterations += solved.iterations;
                    self.stagnant_steps += usize::from(solved.stagnant);
                    // Local error estimate (Milne's device, as used here): the difference
                    // between the BDF2 corrector and the predictor, relative to the smaller
                    // of the deflection scale and the minimum gap.
                    //
                    // Derivation and its limits. For a constant step, BDF2's local error is
                    // -(2/9) h^3 w''' and a *quadratic* extrapolation predictor's is
                    // +h^3 w''', so the corrector's error is (2/9)/(1 + 2/9) = 2/11 ~ 0.2
                    // times |corrector - predictor|: the factor 0.2 (0.5 for the first,
                    // BDF1 step), and the error then scales like h^3, hence the step factor
                    // 0.9 err^(-1/3) clamped to [0.2, 2]. The predictor here is *linear*
                    // extrapolation (`predict`), whose own error is O(h^2) w''; so `err`
                    // overestimates the BDF2 error where w'' dominates and the steps are
                    // smaller than the tolerance needs. It is conservative, not exact: the
                    // choke time's time-step error is measured by halving the tolerance,
                    // not inferred from this estimate (issue 13 replaces the controller).
                    let wmax = solved.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let gap = 1.0
                        + solved
                            .w
                            .iter()
                            .copied()
                            .fold(f64::INFINITY, f64::min)
                            .min(0.0);
                    let scale = s.tolerance * wmax.min(gap).max(1e-300);
                    let factor = if self.w_prev.is_none() { 0.5 } else { 0.2 };
                    let err = solved
                        .w
                        .iter()
                        .zip(&predicted)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                        * factor
                        / scale;
                    let grow = if err > 0.0 {
                        (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 2.0)
                    } else {
                        2.0
                    };
                    // The first step has no history to estimate its error from: it is
                    // taken at the (tiny) first step size and accepted.
                    let err = if self.w_prev.is_none() { 0.5 } else { err };
                    let grow = if self.w_prev.is_none() { 2.0 } else { grow };
                    if err > 1.0 && h > s.min_step {
                        self.rejected += 1;
                        self.step_size = h * grow;
                        continue;
                    }
                    let (sample, inner_flux) = self.sample(&solved, h);
                    let previous_gap = self.last.min_gap;
                    let previous_time = self.time;
                    self.w_prev = Some(std::mem::replace(&mut self.w, solved.w));
                    self.h_prev = h;
                    self.flux = solved.flux;
                    self.time += h;
                    self.steps += 1;
                    self.step_size = h * grow;
                    self.last = sample;
                    self.last_inner_flux = inner_flux;
                    if sample.min_gap <= s.choke_gap {
                        // Linear interpolation of the gap between the two steps.
                        let frac = (previous_gap - s.choke_gap) / (previous_gap - sample.min_gap);
                        let t = previous_time + frac.clamp(0.0, 1.0) * h;
                        self.finished = Some(Outcome::Choked {
                            time: t,
                            threshold: s.choke_gap,
                        });
                    } else if sample.rate <= s.steady_rate * wmax {
                        self.finished = Some(Outcome::Steady { time: self.time });
                    }
                    return Ok(TimeStep::Accepted(sample));
                }
                Err(reason) => {
                    self.rejected += 1;
                    self.step_size = 0.25 * h;
                    if self.step_size < s.min_step {
                        return Err(SolverError::TimeStepFailed {
                            time: self.time,
                            step: self.steps,
                            min_gap: self.last.min_gap,
                            min_step: s.min_step,
                            reason,
                        });
                    }
                }
            }
        }
    }

    /// Runs to the end, keeping every accepted sample.
    pub fn run(mut self) -> Result<TransientRun, SolverError> {
        let start = Instant::now();
        let mut samples = vec![self.last];
        let outcome = loop {
            match self.step()? {
                TimeStep::Accepted(s) => samples.push(s),
                TimeStep::Finished(o) => break o,
            }
        };
        Ok(TransientRun {
            geometry: self.problem.geometry(),
            supply: self.supply,
            inlet_radius: self.inlet_radius,
            outcome,
            samples,
            steps: self.steps,
            rejected_steps: self.rejected,
            newton_iterations: self.newton_iterations,
            stagnant_steps: self.stagnant_steps,
            seconds: start.elapsed().as_secs_f64(),
            deflection: self.w,
        })
    }
}

/// Runs the transient for `supply` with default settings.
pub fn simulate(
    problem: &SteadyProblem,
    supply: Supply,
    settings: TransientSettings,
) -> Result<TransientRun, SolverError> {
    Transient::new(problem, supply, settings)?.run()
}

/// One point of the time-flux characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CharacteristicPoint {
    /// `Q/Q_c = F/F_c`.
    pub flux_ratio: f64,
    /// Time to choke (units of `t*`) at the stated minimum-gap threshold.
    pub choke_time: f64,
    pub steps: usize,
    pub seconds: f64,
}

/// The time to choke at `Q/Q_c = ratio` (> 1) from the undeformed cell: the run at
/// `ratio * critical_flux` until the minimum gap reaches `settings.choke_gap`. `observer`
/// sees every accepted step and returns `false` to cancel ([`SolverError::Cancelled`]).
/// A run that does not choke (a steady state, as a compressible slab reaches above its
/// cutoff, or the end time) is [`SolverError::NotChoked`] with what it did.
pub fn choke_time_observed(
    problem: &SteadyProblem,
    critical_flux: f64,
    ratio: f64,
    settings: TransientSettings,
    mut observer: impl Observe<Sample>,
) -> Result<CharacteristicPoint, SolverError> {
    if !(ratio.is_finite() && ratio > 1.0) {
        return Err(SolverError::InvalidParameter {
            name: "flux-ratio",
            value: ratio,
            accepted: "Q/Q_c > 1 (below the fold the cell reaches a steady state)".into(),
        });
    }
    let start = Instant::now();
    let mut run = Transient::new(problem, Supply::Flux(ratio * critical_flux), settings)?;
    let (mut steps, mut min_gap) = (0, 1.0);
    let outcome = loop {
        match run.step()? {
            TimeStep::Accepted(sample) => {
                steps += 1;
                min_gap = sample.min_gap;
                if !observer.observe(&sample) {
                    return Err(SolverError::Cancelled);
                }
            }
            TimeStep::Finished(o) => break o,
        }
    };
    let throttles = if problem.slab().is_incompressible() {
        ""
    } else {
        " (a compressible slab throttles above its cutoff instead of sealing)"
    };
    match outcome {
        Outcome::Choked { time, .. } => Ok(CharacteristicPoint {
            flux_ratio: ratio,
            choke_time: time,
            steps,
            seconds: start.elapsed().as_secs_f64(),
        }),
        Outcome::Steady { time } => Err(SolverError::NotChoked {
            reason: format!(
                "at Q/Q_c = {ratio} it settled at t = {time:.4} t* in a steady state with minimum gap {min_gap:.4} b{throttles}"
            ),
        }),
        Outcome::EndTime { time } => Err(SolverError::NotChoked {
            reason: format!(
                "at Q/Q_c = {ratio} the end time t = {time:.4} t* came first (minimum gap {min_gap:.4} b)"
            ),
        }),
    }
}

/// `t_choke` against `Q/Q_c` for each ratio (all above 1), on the problem's mesh.
pub fn characteristic(
    problem: &SteadyProblem,
    critical_flux: f64,
    ratios: &[f64],
    settings: TransientSettings,
) -> Result<Vec<CharacteristicPoint>, SolverError> {
    ratios
        .iter()
        .map(|&ratio| {
            choke_time_observed(
                problem,
                critical_flux,
                ratio,
                settings,
                crate::observe::unobserved,
            )
        })
        .collect()
}
