//! The steady solves on one problem: Newton on the surface deflection at a fixed flux
//! (analytic Jacobian, damped so the gap stays open) and the bordered Newton that fixes
//! the deflection at one node and finds the flux (the continuation's corrector).

use super::*;

/// Most chord iterations a corrector tries before Newton takes over.
const MAX_CHORD_ITERATIONS: usize = 40;
/// Most refinements of a tangent on a nearby point's factorisation.
const MAX_REFINEMENTS: usize = 40;

use faer::linalg::solvers::PartialPivLu;
use std::sync::Arc;

impl SteadyProblem {
    /// `J = I - F K dh/dw` (dense `n x n`; `K dh/dw` in `O(n^2)` from the structure of
    /// `dh/dw`, see `SurfaceCoupling::add_compliance_times_load_jacobian`).
    pub(super) fn jacobian(&self, w: &[f64], flux: f64) -> Mat<f64> {
        let n = w.len();
        let mut jac = Mat::<f64>::identity(n, n);
        self.coupling
            .add_compliance_times_load_jacobian(&self.compliance, w, -flux, jac.as_mut());
        jac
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

    /// The bordered matrix `[[J, -(K h + w_D)], [e_m^T, 0]]` at `(w, F)`, built in place
    /// (one `(n + 1)^2` allocation).
    pub(super) fn bordered(&self, w: &[f64], flux: f64, resp: &[f64], node: usize) -> Mat<f64> {
        let n = w.len();
        let mut m = Mat::<f64>::zeros(n + 1, n + 1);
        for i in 0..n {
            m[(i, i)] = 1.0;
            m[(i, n)] = -resp[i];
        }
        m[(n, node)] = 1.0;
        self.coupling
            .add_compliance_times_load_jacobian(&self.compliance, w, -flux, m.as_mut());
        m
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
        self.solve_at_node_from(node, tau, w0, f0, None)
    }

    /// [`solve_at_node`](Self::solve_at_node), first by chord iterations with the bordered
    /// Jacobian of `near` (a converged point at the same node, e.g. the last branch point):
    /// each costs two `O(n^2)` products instead of a new `O(n^3)` factorisation. While the
    /// residual falls to at most 0.7 of the best so far they continue; otherwise, or after
    /// [`MAX_CHORD_ITERATIONS`], Newton goes on from the best iterate. Either way the point
    /// is accepted only at the Newton tolerance, and its tangent solves the exact bordered
    /// system there (refined on the chord factorisation, see
    /// [`refined_tangent`](Self::refined_tangent), else factorised), so the result is
    /// Newton's to within that tolerance.
    pub(super) fn solve_at_node_from(
        &self,
        node: usize,
        tau: f64,
        w0: &[f64],
        f0: f64,
        near: Option<&Solved>,
    ) -> Result<Solved, SolverError> {
        let n = w0.len();
        let mut w = w0.to_vec();
        let mut flux = f0;
        let mut chord: Option<Arc<PartialPivLu<f64>>> = near
            .filter(|p| p.node == node)
            .map(|p| p.jacobian_lu.clone());
        if let Some(lu) = &chord {
            (w, flux) = self.chord_iterations(node, tau, w, flux, lu);
        }
        let mut residual = f64::INFINITY;
        for it in 0..self.settings.max_newton_iterations {
            let (resp, r) = self.bordered_residual(&w, flux, node, tau).ok_or_else(|| {
                SolverError::GapClosed {
                    context: format!("while continuing at bulge parameter {tau:.5}"),
                    min_gap: self.coupling.min_gap_at_points(&w),
                }
            })?;
            residual = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if residual < self.tolerance(&w) {
                // The tangent: by iterative refinement on the chord matrix when that
                // converges, else from the exact factorisation here.
                let (t, lu) = match chord
                    .as_ref()
                    .and_then(|lu| Some((self.refined_tangent(lu, &w, flux, &resp, node)?, lu)))
                {
                    Some((t, lu)) => (t, lu.clone()),
                    None => {
                        let lu = Arc::new(self.bordered(&w, flux, &resp, node).partial_piv_lu());
                        let mut t = Mat::<f64>::zeros(n + 1, 1);
                        t[(n, 0)] = -1.0;
                        lu.solve_in_place(t.as_mut());
                        ((0..=n).map(|i| t[(i, 0)]).collect(), lu)
                    }
                };
                let tangent_f = t[n];
                if !tangent_f.is_finite() {
                    break;
                }
                return Ok(Solved {
                    w,
                    flux,
                    node,
                    tangent_w: t[..n].to_vec(),
                    tangent_f,
                    jacobian_lu: lu,
                });
            }
            if !residual.is_finite() || residual > 1e6 {
                break;
            }
            let lu = Arc::new(self.bordered(&w, flux, &resp, node).partial_piv_lu());
            let mut rhs = Mat::from_fn(n + 1, 1, |i, _| -r[i]);
            lu.solve_in_place(rhs.as_mut());
            chord = Some(lu);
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

    /// The residual of the bordered system at `(w, F)`: `r_i = w_i - F (K h + w_D)_i` and
    /// `r_n = w[node] + tau`, with the response `K h + w_D` it needed; `None` where the gap
    /// has closed.
    fn bordered_residual(
        &self,
        w: &[f64],
        flux: f64,
        node: usize,
        tau: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let resp = self.response_per_flux(w)?;
        let mut r: Vec<f64> = w.iter().zip(&resp).map(|(wi, ri)| wi - flux * ri).collect();
        r.push(w[node] + tau);
        Some((resp, r))
    }

    /// The tangent `d(w, F)/dtau` at a converged point, solving the bordered system
    /// `B t = (0, -1)` by iterative refinement on the factorised `lu` of a nearby point's
    /// `B`, each refinement a product with the exact `B` in `O(n^2)` (`K (H x)`, with `H x`
    /// in `O(n)`). Converged at 1e-12 of the tangent, or at 1e-9 of it with the flux
    /// component settled to 1e-9 of itself (away from a fold; measured: the folds are
    /// unchanged to 1e-13, the continuation at A = 200 on the fine mesh 30 % faster).
    /// `None` when the corrections do not fall by 0.9 each time or do not converge within
    /// [`MAX_REFINEMENTS`] (the caller then factorises `B`).
    fn refined_tangent(
        &self,
        lu: &PartialPivLu<f64>,
        w: &[f64],
        flux: f64,
        resp: &[f64],
        node: usize,
    ) -> Option<Vec<f64>> {
        let n = w.len();
        let rhs = |i: usize| if i == n { -1.0 } else { 0.0 };
        let mut x = Mat::from_fn(n + 1, 1, |i, _| rhs(i));
        lu.solve_in_place(x.as_mut());
        let mut last = f64::INFINITY;
        for _ in 0..MAX_REFINEMENTS {
            let xw: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
            let xf = x[(n, 0)];
            let mut khx = vec![0.0; n];
            self.add_compliance_times(&self.coupling.load_jacobian_times(w, &xw), &mut khx);
            // r = b - B x, B = [[I - F K H, -resp], [e_node^T, 0]].
            let mut r = Mat::from_fn(n + 1, 1, |i, _| {
                if i < n {
                    rhs(i) - (xw[i] - flux * khx[i] - resp[i] * xf)
                } else {
                    rhs(n) - xw[node]
                }
            });
            lu.solve_in_place(r.as_mut());
            let (dx, xn) = (0..=n).fold((0.0f64, 0.0f64), |(d, m), i| {
                (d.max(r[(i, 0)].abs()), m.max(x[(i, 0)].abs()))
            });
            if !(dx.is_finite() && dx <= 0.9 * last) {
                return None;
            }
            for i in 0..=n {
                x[(i, 0)] += r[(i, 0)];
            }
            // Converged at 1e-12 of the tangent; or, away from a fold, once the flux
            // component is settled to 1e-9 of itself and the rest to 1e-9 of the tangent:
            // the deflection part only predicts the next point (the corrector converges
            // from it alike), and the flux part's sign and size are what the fold search
            // reads; where it nears zero (the fold) only the first test can pass.
            let df = r[(n, 0)].abs();
            if dx <= 1e-12 * xn || (dx <= 1e-9 * xn && df <= 1e-9 * x[(n, 0)].abs()) {
                return Some((0..=n).map(|i| x[(i, 0)]).collect());
            }
            last = dx;
        }
        None
    }

    /// Chord iterations on `R(w, F) = 0, w[node] = -tau` with the fixed factorised
    /// bordered Jacobian `lu`, from `(w, flux)`, accelerated by Anderson mixing of the last
    /// [`ANDERSON_DEPTH`] chord steps (Walker & Ni 2011: the step is the chord step less
    /// its least-squares projection on the earlier steps' differences, which turns the
    /// linear contraction of the chord iteration into a Krylov-like one): the best
    /// iterate, converged or not.
    fn chord_iterations(
        &self,
        node: usize,
        tau: f64,
        mut w: Vec<f64>,
        mut flux: f64,
        lu: &PartialPivLu<f64>,
    ) -> (Vec<f64>, f64) {
        let n = w.len();
        let mut best: Option<(Vec<f64>, f64, f64)> = None;
        let mut mixing = AndersonMixing::new(ANDERSON_DEPTH);
        for _ in 0..MAX_CHORD_ITERATIONS {
            let Some((_, r)) = self.bordered_residual(&w, flux, node, tau) else {
                break;
            };
            let residual = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut rhs = Mat::from_fn(n + 1, 1, |i, _| -r[i]);
            if !residual.is_finite() {
                break;
            }
            match &best {
                Some((_, _, r)) if residual > 0.7 * r => break, // not contracting
                _ => best = Some((w.clone(), flux, residual)),
            }
            if residual < self.tolerance(&w) {
                break;
            }
            lu.solve_in_place(rhs.as_mut());
            let chord: Vec<f64> = (0..=n).map(|i| rhs[(i, 0)]).collect();
            let mut x = w.clone();
            x.push(flux);
            let step = mixing.step(&x, &chord);
            let Some((next, lambda)) = self.damped_update(&w, &step[..n]) else {
                break;
            };
            if lambda < 1.0 {
                // A damped step leaves the mixing's secant pairs inconsistent: restart it.
                mixing = AndersonMixing::new(ANDERSON_DEPTH);
            }
            w = next;
            flux += lambda * step[n];
        }
        match best {
            Some((w, flux, _)) => (w, flux),
            None => (w, flux),
        }
    }
}

/// Earlier chord steps the Anderson mixing of [`SteadyProblem::chord_iterations`] uses.
const ANDERSON_DEPTH: usize = 5;

/// Anderson mixing (type II) of a fixed-point iteration `x -> x + f(x)`: the differences
/// of the last iterates and of their steps `f`, and the mixed step from them.
struct AndersonMixing {
    depth: usize,
    last: Option<(Vec<f64>, Vec<f64>)>,
    dx: std::collections::VecDeque<Vec<f64>>,
    df: std::collections::VecDeque<Vec<f64>>,
}

impl AndersonMixing {
    fn new(depth: usize) -> Self {
        Self {
            depth,
            last: None,
            dx: Default::default(),
            df: Default::default(),
        }
    }

    /// The step from `x` whose plain step is `f`: `f - (dX + dF) gamma`, `gamma` the least
    /// squares fit of `f` by the step differences `dF` (the plain step when there are none
    /// or the fit is degenerate).
    fn step(&mut self, x: &[f64], f: &[f64]) -> Vec<f64> {
        if let Some((px, pf)) = self.last.take() {
            self.dx
                .push_back(x.iter().zip(&px).map(|(a, b)| a - b).collect());
            self.df
                .push_back(f.iter().zip(&pf).map(|(a, b)| a - b).collect());
            if self.dx.len() > self.depth {
                self.dx.pop_front();
                self.df.pop_front();
            }
        }
        self.last = Some((x.to_vec(), f.to_vec()));
        let m = self.df.len();
        if m == 0 {
            return f.to_vec();
        }
        // Normal equations (dF^T dF) gamma = dF^T f, with a relative ridge.
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut g = vec![vec![0.0; m + 1]; m];
        for i in 0..m {
            for j in 0..m {
                g[i][j] = dot(&self.df[i], &self.df[j]);
            }
            g[i][m] = dot(&self.df[i], f);
        }
        let ridge = 1e-14 * (0..m).map(|i| g[i][i]).fold(0.0, f64::max);
        for (i, row) in g.iter_mut().enumerate() {
            row[i] += ridge;
        }
        let Some(gamma) = solve_small(g) else {
            return f.to_vec();
        };
        let mut step = f.to_vec();
        for (k, gk) in gamma.iter().enumerate() {
            for i in 0..step.len() {
                step[i] -= gk * (self.dx[k][i] + self.df[k][i]);
            }
        }
        if step.iter().all(|v| v.is_finite()) {
            step
        } else {
            f.to_vec()
        }
    }
}

/// Gaussian elimination with partial pivoting of the augmented `m x (m + 1)` system;
/// `None` when singular.
fn solve_small(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let m = a.len();
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() == 0.0 || !a[p][c].is_finite() {
            return None;
        }
        a.swap(c, p);
        for r in c + 1..m {
            let factor = a[r][c] / a[c][c];
            for k in c..=m {
                a[r][k] -= factor * a[c][k];
            }
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|k| a[r][k] * x[k]).sum();
        x[r] = (a[r][m] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Geometry, MeshSpec};

    /// On a linear fixed-point iteration `x -> x + P^-1 (b - A x)` of dimension 4 whose
    /// plain form contracts slowly (rate about 0.9), Anderson mixing of depth 5 converges
    /// like a Krylov method: after 8 steps within 1e-10 (the plain iteration within 1e-2).
    #[test]
    fn anderson_mixing_accelerates_a_slow_linear_iteration() {
        let a = [
            [4.0, 1.0, 0.0, 0.2],
            [1.0, 3.0, 0.5, 0.0],
            [0.0, 0.5, 2.0, 0.3],
            [0.2, 0.0, 0.3, 1.0],
        ];
        let b = [1.0, -2.0, 0.5, 3.0];
        // P = A / 0.1 approximately: the plain iteration contracts by about 0.9.
        let step = |x: &[f64]| -> Vec<f64> {
            (0..4)
                .map(|i| {
                    let ax: f64 = (0..4).map(|j| a[i][j] * x[j]).sum();
                    0.1 * (b[i] - ax) / a[i][i]
                })
                .collect()
        };
        let exact = {
            let g: Vec<Vec<f64>> = (0..4)
                .map(|i| {
                    let mut row = a[i].to_vec();
                    row.push(b[i]);
                    row
                })
                .collect();
            solve_small(g).unwrap()
        };
        let error = |x: &[f64]| (0..4).fold(0.0f64, |m, i| m.max((x[i] - exact[i]).abs()));
        let (mut plain, mut mixed) = (vec![0.0; 4], vec![0.0; 4]);
        let mut mixing = AndersonMixing::new(5);
        for _ in 0..8 {
            let f = step(&plain);
            plain.iter_mut().zip(&f).for_each(|(x, d)| *x += d);
            let f = step(&mixed);
            let d = mixing.step(&mixed, &f);
            mixed.iter_mut().zip(&d).for_each(|(x, d)| *x += d);
        }
        assert!(error(&mixed) < 1e-10, "mixed {:e}", error(&mixed));
        assert!(error(&plain) > 1e-2, "plain {:e}", error(&plain));
        assert!(solve_small(vec![vec![0.0, 1.0], vec![0.0, 2.0]]).is_none());
    }

    /// The `O(n^2)` product `K dh/dw` and the `O(n)` product `dh/dw v` are the dense
    /// products with the Jacobian, which is the central difference of the load, on a
    /// deformed state of the cell and of the 2D layer.
    #[test]
    fn the_structured_jacobian_product_is_the_dense_one_and_the_load_derivative() {
        for (geometry, flux) in [
            (Geometry::axisymmetric(8.57).unwrap(), 10.0),
            (Geometry::axisymmetric(200.0).unwrap(), 200.0),
            (Geometry::boundary_layer(8.0).unwrap(), 1.0),
        ] {
            let p = SteadyProblem::new(geometry, MeshSpec::coarse()).unwrap();
            let w = p.solve_at_flux(flux, None).unwrap().deflection;
            assert!(w.iter().any(|v| v.abs() > 0.1), "a deformed state");
            let jac = p.coupling.load_jacobian(&w);
            let dense = &p.compliance * &jac;
            let fast = p.coupling.compliance_times_load_jacobian(&p.compliance, &w);
            let n = w.len();
            let scale = (0..n)
                .flat_map(|j| (0..n).map(move |i| (i, j)))
                .fold(0.0f64, |m, (i, j)| m.max(dense[(i, j)].abs()));
            let diff = (0..n)
                .flat_map(|j| (0..n).map(move |i| (i, j)))
                .fold(0.0f64, |m, (i, j)| {
                    m.max((dense[(i, j)] - fast[(i, j)]).abs())
                });
            assert!(diff <= 1e-13 * scale, "{geometry:?}: {:.2e}", diff / scale);
            // H v in O(n) is the dense product too.
            let v: Vec<f64> = (0..n)
                .map(|i| ((i * 7919) % 13) as f64 / 13.0 - 0.5)
                .collect();
            let hv = p.coupling.load_jacobian_times(&w, &v);
            let mut worst_hv = 0.0f64;
            let mut hv_scale = 0.0f64;
            for i in 0..n {
                let dense_i: f64 = (0..n).map(|j| jac[(i, j)] * v[j]).sum();
                worst_hv = worst_hv.max((dense_i - hv[i]).abs());
                hv_scale = hv_scale.max(dense_i.abs());
            }
            assert!(
                worst_hv <= 1e-12 * hv_scale,
                "{geometry:?}: H v {:.2e}",
                worst_hv / hv_scale
            );
            // The Jacobian itself against central differences of the load, column by column.
            let h = 1e-6;
            let mut worst = 0.0f64;
            let jac_scale = (0..n)
                .flat_map(|j| (0..n).map(move |i| (i, j)))
                .fold(0.0f64, |m, (i, j)| m.max(jac[(i, j)].abs()));
            for j in (0..n).step_by(7) {
                let (mut up, mut down) = (w.clone(), w.clone());
                up[j] += h;
                down[j] -= h;
                let hu = p.coupling.load_per_flux(&up).unwrap();
                let hd = p.coupling.load_per_flux(&down).unwrap();
                for i in 0..n {
                    worst = worst.max(((hu[i] - hd[i]) / (2.0 * h) - jac[(i, j)]).abs());
                }
            }
            assert!(
                worst <= 1e-6 * jac_scale,
                "{geometry:?}: {:.2e}",
                worst / jac_scale
            );
        }
    }
}
