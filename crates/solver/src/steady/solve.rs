//! The steady solves on one problem: Newton on the surface deflection at a fixed flux
//! (analytic Jacobian, damped so the gap stays open) and the bordered Newton that fixes
//! the deflection at one node and finds the flux (the continuation's corrector).

use super::*;

impl SteadyProblem {
    /// `J = I - F K dh/dw` (dense `n x n`).
    pub(super) fn jacobian(&self, w: &[f64], flux: f64) -> Mat<f64> {
        let hjac = self.coupling.load_jacobian(w);
        let kh = &self.compliance * &hjac;
        let n = w.len();
        Mat::from_fn(
            n,
            n,
            |i, j| if i == j { 1.0 } else { 0.0 } - flux * kh[(i, j)],
        )
    }

    pub(super) fn tolerance(&self, w: &[f64]) -> f64 {
        self.settings.newton_tolerance * w.iter().fold(1.0_f64, |m, v| m.max(v.abs()))
    }

    /// The steady state at flux `flux`, by Newton from `guess` (or from the linear
    /// response when `None`). Fails if Newton does not converge (e.g. beyond the fold).
    pub fn solve_at_flux(
        &self,
        flux: f64,
        guess: Option<&[f64]>,
    ) -> Result<SteadyState, SolverError> {
        if !(flux.is_finite() && flux >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "flux",
                value: flux,
                accepted: "a finite F >= 0".into(),
            });
        }
        let n = self.nodes().len();
        let mut w = match guess {
            Some(g) => g.to_vec(),
            None => {
                let lin = self
                    .response_per_flux(&vec![0.0; n])
                    .expect("the undeformed gap is open");
                lin.iter().map(|v| flux * v).collect()
            }
        };
        let mut residual = f64::INFINITY;
        for it in 0..self.settings.max_newton_iterations {
            let Some(resp) = self.response_per_flux(&w) else {
                return Err(SolverError::GapClosed {
                    context: format!("in the steady solve at F = {flux}"),
                    min_gap: self.coupling.min_gap_at_points(&w),
                });
            };
            let r: Vec<f64> = w.iter().zip(&resp).map(|(wi, ri)| wi - flux * ri).collect();
            residual = r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if residual < self.tolerance(&w) {
                return Ok(SteadyState {
                    flux,
                    deflection: w,
                });
            }
            let jac = self.jacobian(&w, flux);
            let mut rhs = Mat::from_fn(n, 1, |i, _| -r[i]);
            jac.partial_piv_lu().solve_in_place(rhs.as_mut());
            let delta: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
            w = self
                .damped_update(&w, &delta)
                .map(|(next, _)| next)
                .ok_or_else(|| SolverError::NewtonFailed {
                    context: format!("at F = {flux} (iteration {it}: the update closes the gap)"),
                    residual,
                    iterations: it,
                })?;
        }
        Err(SolverError::NewtonFailed {
            context: format!("at F = {flux}"),
            residual,
            iterations: self.settings.max_newton_iterations,
        })
    }

    /// `w + lambda delta` with `lambda` halved (at most 20 times) until the gap stays open
    /// at every quadrature point, with that `lambda`.
    pub(super) fn damped_update(&self, w: &[f64], delta: &[f64]) -> Option<(Vec<f64>, f64)> {
        crate::newton::damped_update(w, delta, 20, |x| self.coupling.min_gap_at_points(x) > 0.0)
    }

    /// The bordered matrix `[[J, -(K h + w_D)], [e_m^T, 0]]` at `(w, F)`.
    pub(super) fn bordered(&self, w: &[f64], flux: f64, resp: &[f64], node: usize) -> Mat<f64> {
        let n = w.len();
        let jac = self.jacobian(w, flux);
        Mat::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            (true, true) => jac[(i, j)],
            (true, false) => -resp[i],
            (false, true) => {
                if j == node {
                    1.0
                } else {
                    0.0
                }
            }
            (false, false) => 0.0,
        })
    }

    /// Solves `R(w, F) = 0, w[node] = -tau` by Newton on the bordered system from the
    /// guess, and returns the point with its tangent `d(w, F)/dtau`.
    pub(super) fn solve_at_node(
        &self,
        node: usize,
        tau: f64,
        w0: &[f64],
        f0: f64,
    ) -> Result<Solved, SolverError> {
        let n = w0.len();
        let mut w = w0.to_vec();
        let mut flux = f0;
        let mut residual = f64::INFINITY;
        for it in 0..self.settings.max_newton_iterations {
            let resp = self
                .response_per_flux(&w)
                .ok_or_else(|| SolverError::GapClosed {
                    context: format!("while continuing at bulge parameter {tau:.5}"),
                    min_gap: self.coupling.min_gap_at_points(&w),
                })?;
            let r: Vec<f64> = w.iter().zip(&resp).map(|(wi, ri)| wi - flux * ri).collect();
            let c = w[node] + tau;
            residual = r.iter().fold(c.abs(), |m, v| m.max(v.abs()));
            let m = self.bordered(&w, flux, &resp, node);
            let lu = m.partial_piv_lu();
            if residual < self.tolerance(&w) {
                let mut t = Mat::<f64>::zeros(n + 1, 1);
                t[(n, 0)] = -1.0;
                lu.solve_in_place(t.as_mut());
                let tangent_w: Vec<f64> = (0..n).map(|i| t[(i, 0)]).collect();
                let tangent_f = t[(n, 0)];
                if !tangent_f.is_finite() {
                    break;
                }
                return Ok(Solved {
                    w,
                    flux,
                    node,
                    tangent_w,
                    tangent_f,
                });
            }
            if !residual.is_finite() || residual > 1e6 {
                break;
            }
            let mut rhs = Mat::from_fn(n + 1, 1, |i, _| if i < n { -r[i] } else { -c });
            lu.solve_in_place(rhs.as_mut());
            let delta: Vec<f64> = (0..n).map(|i| rhs[(i, 0)]).collect();
            let df = rhs[(n, 0)];
            let Some((next, lambda)) = self.damped_update(&w, &delta) else {
                return Err(SolverError::NewtonFailed {
                    context: format!(
                        "at bulge parameter {tau:.5} (iteration {it}: the update closes the gap)"
                    ),
                    residual,
                    iterations: it,
                });
            };
            w = next;
            flux += lambda * df;
        }
        Err(SolverError::NewtonFailed {
            context: format!("at bulge parameter {tau:.5} near F = {flux:.6}"),
            residual,
            iterations: self.settings.max_newton_iterations,
        })
    }
}
