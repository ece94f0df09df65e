//! The cell with an off-centre inlet (issue 14): its steady states and their fold.
//!
//! Owns the coupled non-axisymmetric problem
//!
//! ```text
//!   R_m(w, F) = w_m - F K_m [h(w)]_m = 0,     m = 0 .. M - 1,
//! ```
//!
//! with `w_m` the cosine modes of the surface deflection (`w(r, theta) = sum_m w_m(r) cos
//! m theta`, the inlet on `theta = 0`), `K_m` the compliance of mode `m`
//! ([`crate::elastic::fourier`]; mode 0 is the axisymmetric operator's), and `[h]_m` the
//! cosine projection of the lubrication load per unit `F` that the rays of [`rays`] put on
//! the surface for the gap `g = 1 + w` at their angles. `F` is the FSI parameter of the
//! axisymmetric cell (total flux `2 pi F`), so `C(A, eps) = F_c/A` as for `C(A)`.
//!
//! The branch is traced from `F = 0` with the deflection at the node and ray where it is
//! least as the parameter (re-selected each step), each point by Newton on the bordered
//! system with the exact Jacobian (the load's derivative in every mode and node, through
//! the ray flow's own factorisation), and the fold is bracketed by the sign change of
//! `dF/dtau` and located by an Illinois iteration on `dF/dtau = 0` at a fixed node, as
//! for the axisymmetric branch ([`crate::steady`]).

mod dual;
pub(crate) mod rays;

use crate::elastic::fourier::ModeOperator;
use crate::error::SolverError;
use crate::lubrication::{SurfaceCoupling, deflection_minimum};
use crate::material::Slab;
use crate::mesh::{Geometry, Grading, Mesh, MeshSpec};
use crate::steady::{SteadyProblem, SteadySettings, WARM_START_FRACTION};
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use rays::{Flow, Rays};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Instant;

/// Jacobian columns whose flows are solved together.
const JACOBIAN_BATCH: usize = 32;
/// Most refinements of a tangent on an earlier point's factorisation.
const MAX_REFINEMENTS: usize = 30;

/// Accepted inlet offsets `eps = e/R_o` (the solver's; the designer's range is narrower).
pub const OFFSET_RANGE: (f64, f64) = (-0.9, 0.9);

/// How finely the angle is resolved: the deflection's cosine modes and the fluid's rays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct AngularResolution {
    /// Cosine modes `M` of the deflection (`m = 0 .. M - 1`).
    pub modes: usize,
    /// Rays `N` of the fluid on the half disc (`N > M`).
    pub rays: usize,
}

impl AngularResolution {
    fn check(&self) -> Result<(), SolverError> {
        if self.modes < 1 || self.modes > 64 {
            return Err(SolverError::InvalidParameter {
                name: "modes",
                value: self.modes as f64,
                accepted: "1 to 64 cosine modes".into(),
            });
        }
        if self.rays <= self.modes || self.rays > 257 {
            return Err(SolverError::InvalidParameter {
                name: "rays",
                value: self.rays as f64,
                accepted: format!("more rays than modes ({}) and at most 257", self.modes),
            });
        }
        Ok(())
    }
}

/// Wall-clock seconds of each phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct OffCentreTiming {
    /// Meshing, and assembling and factorising every mode with its compliance.
    pub modes: f64,
    /// Tracing the branch and locating the fold.
    pub continuation: f64,
    /// Of which building Jacobians.
    pub jacobians: f64,
}

/// The fold of the off-centre cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffCentreFold {
    pub aspect_ratio: f64,
    /// `eps = e/R_o` (negative: the inlet on `theta = pi`).
    pub inlet_offset: f64,
    pub resolution: AngularResolution,
    pub mesh: String,
    /// Critical FSI parameter `F_c`.
    pub f_crit: f64,
    /// `C(A, eps) = F_c / A`.
    pub c_crit: f64,
    /// Largest bulge `-min w` at the fold (units of `b`).
    pub beta_crit: f64,
    /// The angle (rad) of the ray where the bulge is largest.
    pub bulge_angle: f64,
    /// The rays' angles and the bulge `-min_r w` on each at the fold.
    pub rim_bulge: Vec<(f64, f64)>,
    /// The rim flux per radian on each ray at the fold, over its mean (the Poisson kernel
    /// `(1 - eps^2)/(1 - 2 eps cos theta + eps^2)` for the rigid gap).
    pub rim_flux: Vec<f64>,
    /// `dF/dtau` at the located fold.
    pub fold_slope: f64,
    pub branch_points: usize,
    pub jacobians: usize,
    pub timing: OffCentreTiming,
}

/// The discretised off-centre problem on one mesh and angular resolution.
pub struct OffCentreProblem {
    aspect_ratio: f64,
    offset: f64,
    resolution: AngularResolution,
    mesh: String,
    nodes: Vec<f64>,
    compliance: Vec<Mat<f64>>,
    /// `cos(m theta_j)`, mode-major.
    cosines: Vec<Vec<f64>>,
    rays: Rays,
    /// The centred cell on the same mesh: mode 0's compliance, and the warm start.
    axisymmetric: SteadyProblem,
    settings: SteadySettings,
    timing: OffCentreTiming,
    jacobians: std::sync::Mutex<(usize, f64)>,
}

/// A converged point of the branch.
struct Point {
    w: Vec<f64>,
    flux: f64,
    /// `(node, ray)` the parameter is the deflection of.
    node: (usize, usize),
    tangent_w: Vec<f64>,
    /// `dF/dtau`.
    tangent_f: f64,
    /// The factorised bordered Jacobian the tangent was solved with (here or at an
    /// earlier point): the next corrector's chord.
    lu: Arc<PartialPivLu<f64>>,
}

impl OffCentreProblem {
    /// The cell of aspect ratio `aspect_ratio` with its inlet at `offset` times the
    /// radius from the centre (on `theta = 0`; negative: on `theta = pi`).
    pub fn new(
        aspect_ratio: f64,
        offset: f64,
        spec: MeshSpec,
        resolution: AngularResolution,
    ) -> Result<Self, SolverError> {
        let geometry = Geometry::axisymmetric(aspect_ratio)?;
        if !(offset.is_finite() && offset > OFFSET_RANGE.0 && offset < OFFSET_RANGE.1) {
            return Err(SolverError::InvalidParameter {
                name: "inlet-offset",
                value: offset,
                accepted: format!(
                    "e/R_o in ({}, {}) (0: the centre)",
                    OFFSET_RANGE.0, OFFSET_RANGE.1
                ),
            });
        }
        resolution.check()?;
        let t = Instant::now();
        let mesh = Mesh::new(geometry, spec, &Grading::default())?;
        crate::budget::check(&mesh)?;
        let label = mesh.spec.label();
        let axisymmetric = SteadyProblem::new(geometry, spec)?;
        let nodes = axisymmetric.nodes().to_vec();
        let mut compliance = vec![axisymmetric.compliance().clone()];
        let higher: Result<Vec<Mat<f64>>, SolverError> = {
            use rayon::prelude::*;
            (1..resolution.modes as u32)
                .into_par_iter()
                .map(|m| {
                    ModeOperator::new(mesh.clone(), m, Slab::INCOMPRESSIBLE)
                        .map(|op| op.surface_compliance())
                })
                .collect()
        };
        compliance.extend(higher?);
        let coupling = SurfaceCoupling::new(geometry, &nodes);
        let rays = Rays::new(
            &nodes,
            resolution.rays,
            offset * aspect_ratio,
            coupling.point_quadrature(),
        )?;
        let cosines = (0..resolution.modes)
            .map(|m| rays.angles().iter().map(|t| (m as f64 * t).cos()).collect())
            .collect();
        let timing = OffCentreTiming {
            modes: t.elapsed().as_secs_f64(),
            ..Default::default()
        };
        Ok(Self {
            aspect_ratio,
            offset,
            resolution,
            mesh: label,
            nodes,
            compliance,
            cosines,
            rays,
            axisymmetric,
            settings: SteadySettings::default(),
            timing,
            jacobians: std::sync::Mutex::new((0, 0.0)),
        })
    }

    /// Surface node positions `s_i`.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    fn n(&self) -> usize {
        self.nodes.len()
    }

    /// The deflection on every ray (`n x N`, node-major) of the modes `w` (mode-major).
    fn on_rays(&self, w: &[f64]) -> Vec<f64> {
        let (n, nr) = (self.n(), self.rays.n_rays());
        let mut out = vec![0.0; n * nr];
        for (m, cos) in self.cosines.iter().enumerate() {
            for k in 0..n {
                let wm = w[m * n + k];
                for j in 0..nr {
                    out[k * nr + j] += wm * cos[j];
                }
            }
        }
        out
    }

    /// The cosine modes (mode-major) of a field on the rays (node-major): the
    /// trapezoidal projection, exact for the modes below `N - 1`.
    fn project(&self, f: &[f64]) -> Vec<f64> {
        let (n, nr) = (self.n(), self.rays.n_rays());
        let widths = self.rays.widths();
        let mut out = vec![0.0; n * self.resolution.modes];
        for (m, cos) in self.cosines.iter().enumerate() {
            let norm = if m == 0 {
                std::f64::consts::PI
            } else {
                0.5 * std::f64::consts::PI
            };
            for k in 0..n {
                let mut sum = 0.0;
                for j in 0..nr {
                    sum += widths[j] * cos[j] * f[k * nr + j];
                }
                out[m * n + k] = sum / norm;
            }
        }
        out
    }

    /// `K_m v_m` for every mode.
    fn comply(&self, v: &[f64]) -> Vec<f64> {
        let n = self.n();
        let mut out = vec![0.0; v.len()];
        for (m, k) in self.compliance.iter().enumerate() {
            for j in 0..n {
                let vj = v[m * n + j];
                if vj != 0.0 {
                    for (o, kk) in out[m * n..(m + 1) * n].iter_mut().zip(k.col_as_slice(j)) {
                        *o += kk * vj;
                    }
                }
            }
        }
        out
    }

    /// The gap on the rays, or `None` if it has closed at a node.
    fn gap(&self, w: &[f64]) -> Option<Vec<f64>> {
        let gap: Vec<f64> = self.on_rays(w).iter().map(|v| 1.0 + v).collect();
        gap.iter().all(|g| *g > 0.0).then_some(gap)
    }

    /// The deflection per unit `F`, `K Pi h(w)`, with the flow it came from.
    fn response(&self, w: &[f64]) -> Result<(Vec<f64>, Vec<f64>, Flow), SolverError> {
        let gap = self.gap(w).ok_or_else(|| SolverError::GapClosed {
            context: "in the off-centre steady solve".into(),
            min_gap: self
                .on_rays(w)
                .iter()
                .fold(f64::INFINITY, |a, v| a.min(1.0 + v)),
        })?;
        let flow = self.rays.flow(&gap)?;
        let load = self.rays.load(&gap, &flow);
        Ok((self.comply(&self.project(&load)), gap, flow))
    }

    /// `d(K Pi h)/dw` (dense, mode-major both ways): a column per mode and node, the
    /// flow's changes solved in batches on the flow's factorisation, on rayon's pool.
    fn response_jacobian(&self, gap: &[f64], flow: &Flow) -> Mat<f64> {
        use rayon::prelude::*;
        let t = Instant::now();
        let n = self.n();
        let size = n * self.resolution.modes;
        let x = &flow.unknowns;
        let columns: Vec<(usize, usize)> = (0..self.resolution.modes)
            .flat_map(|m| (0..n).map(move |k| (m, k)))
            .collect();
        let projected: Vec<Vec<f64>> = columns
            .par_chunks(JACOBIAN_BATCH)
            .flat_map_iter(|chunk| {
                let mut rhs = Mat::<f64>::zeros(self.rays.n_unknowns(), chunk.len());
                for (c, &(m, k)) in chunk.iter().enumerate() {
                    let cos = &self.cosines[m];
                    let dgap = |kk: usize, j: usize| if kk == k { cos[j] } else { 0.0 };
                    self.rays.equation_change(
                        gap,
                        x,
                        &dgap,
                        self.rays.elements_of(k),
                        rhs.col_as_slice_mut(c),
                    );
                }
                flow.lu.solve_in_place(rhs.as_mut());
                chunk
                    .iter()
                    .enumerate()
                    .map(|(c, &(m, k))| {
                        let cos = &self.cosines[m];
                        let dgap = |kk: usize, j: usize| if kk == k { cos[j] } else { 0.0 };
                        let d = self.rays.load_change(
                            gap,
                            x,
                            rhs.col_as_slice(c),
                            &dgap,
                            self.rays.elements_of(k),
                        );
                        self.project(&d)
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        let load_jacobian = Mat::<f64>::from_fn(size, size, |i, j| projected[j][i]);
        let mut out = Mat::<f64>::zeros(size, size);
        for (m, k) in self.compliance.iter().enumerate() {
            let product = k * load_jacobian.subrows(m * n, n);
            out.subrows_mut(m * n, n).copy_from(&product);
        }
        if let Ok(mut tally) = self.jacobians.lock() {
            tally.0 += 1;
            tally.1 += t.elapsed().as_secs_f64();
        }
        out
    }

    /// The bordered Jacobian times `(v, v_F)`: `(v - F dr v - v_F r, -e . v)`, with `dr
    /// v` from one linearised flow (no Jacobian formed).
    fn bordered_times(
        &self,
        flux: f64,
        response: &[f64],
        gap: &[f64],
        flow: &Flow,
        node: (usize, usize),
        v: &[f64],
    ) -> Vec<f64> {
        let size = response.len();
        let nr = self.rays.n_rays();
        let dgap = self.on_rays(&v[..size]);
        let dh = self.rays.load_derivative(
            gap,
            flow,
            &|k, j| dgap[k * nr + j],
            self.rays.all_elements(),
        );
        let dr = self.comply(&self.project(&dh));
        let mut out: Vec<f64> = (0..size)
            .map(|i| v[i] - flux * dr[i] - v[size] * response[i])
            .collect();
        out.push(-self.deflection_at(&v[..size], node));
        out
    }

    /// The bordered Jacobian `[[I - F dr, -r], [-e^T, 0]]` at `(w, F)` for the node.
    fn bordered(
        &self,
        flux: f64,
        response: &[f64],
        gap: &[f64],
        flow: &Flow,
        node: (usize, usize),
    ) -> PartialPivLu<f64> {
        let size = response.len();
        let dr = self.response_jacobian(gap, flow);
        let mut jac = Mat::<f64>::zeros(size + 1, size + 1);
        for c in 0..size {
            for r in 0..size {
                jac[(r, c)] = -flux * dr[(r, c)];
            }
            jac[(c, c)] += 1.0;
            jac[(c, size)] = -response[c];
        }
        let n = self.n();
        for (m, cos) in self.cosines.iter().enumerate() {
            jac[(size, m * n + node.0)] = -cos[node.1];
        }
        jac.partial_piv_lu()
    }

    /// The deflection at `(node, ray)` of the modes `w`.
    fn deflection_at(&self, w: &[f64], node: (usize, usize)) -> f64 {
        let n = self.n();
        self.cosines
            .iter()
            .enumerate()
            .map(|(m, cos)| w[m * n + node.0] * cos[node.1])
            .sum()
    }

    /// The point of the branch with `-w(node) = tau`, by Newton from `(w, flux)`: on the
    /// chord matrix `chord` while it converges (at least halving the residual), then on
    /// the exact Jacobian, rebuilt whenever the convergence slows.
    fn correct(
        &self,
        mut w: Vec<f64>,
        mut flux: f64,
        node: (usize, usize),
        tau: f64,
        mut chord: Option<Arc<PartialPivLu<f64>>>,
    ) -> Result<Point, SolverError> {
        let size = w.len();
        let mut previous = f64::INFINITY;
        for it in 0..self.settings.max_newton_iterations {
            let (response, gap, flow) = self.response(&w)?;
            let mut rhs = Mat::<f64>::zeros(size + 1, 1);
            for i in 0..size {
                rhs[(i, 0)] = -(w[i] - flux * response[i]);
            }
            rhs[(size, 0)] = self.deflection_at(&w, node) + tau;
            let residual = (0..=size).fold(0.0_f64, |a, i| a.max(rhs[(i, 0)].abs()));
            let scale = w.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
            if residual < self.settings.newton_tolerance * scale {
                let (tangent, lu) = self.tangent(flux, &response, &gap, &flow, node, chord);
                return Ok(Point {
                    w,
                    flux,
                    node,
                    tangent_f: tangent[size],
                    tangent_w: tangent[..size].to_vec(),
                    lu,
                });
            }
            if residual > 0.5 * previous {
                chord = None;
            }
            previous = residual;
            let lu = match &chord {
                Some(lu) => lu.clone(),
                None => {
                    let lu = Arc::new(self.bordered(flux, &response, &gap, &flow, node));
                    chord = Some(lu.clone());
                    lu
                }
            };
            let step = lu.solve(&rhs);
            let mut damping = 1.0;
            loop {
                let trial: Vec<f64> = (0..size).map(|i| w[i] + damping * step[(i, 0)]).collect();
                if self.gap(&trial).is_some() {
                    w = trial;
                    flux += damping * step[(size, 0)];
                    break;
                }
                damping *= 0.5;
                if damping < 1e-3 {
                    return Err(SolverError::NewtonFailed {
                        context: format!(
                            "off-centre corrector at tau = {tau:.6}: the update closes the gap"
                        ),
                        residual,
                        iterations: it,
                    });
                }
            }
        }
        Err(SolverError::NewtonFailed {
            context: format!("off-centre corrector at tau = {tau:.6}"),
            residual: previous,
            iterations: self.settings.max_newton_iterations,
        })
    }

    /// The tangent `(dw/dtau, dF/dtau)` at a converged point: refined on `chord` with the
    /// exact Jacobian's products while that converges, else solved on the exact
    /// Jacobian; returned with the factorisation it used.
    fn tangent(
        &self,
        flux: f64,
        response: &[f64],
        gap: &[f64],
        flow: &Flow,
        node: (usize, usize),
        chord: Option<Arc<PartialPivLu<f64>>>,
    ) -> (Vec<f64>, Arc<PartialPivLu<f64>>) {
        let size = response.len();
        let mut b = Mat::<f64>::zeros(size + 1, 1);
        b[(size, 0)] = 1.0;
        let to_vec = |m: &Mat<f64>| (0..=size).map(|i| m[(i, 0)]).collect::<Vec<f64>>();
        if let Some(lu) = chord {
            let mut t = to_vec(&lu.solve(&b));
            let mut previous = f64::INFINITY;
            for _ in 0..MAX_REFINEMENTS {
                let jt = self.bordered_times(flux, response, gap, flow, node, &t);
                let r = Mat::<f64>::from_fn(size + 1, 1, |i, _| b[(i, 0)] - jt[i]);
                let norm = (0..=size).fold(0.0_f64, |a, i| a.max(r[(i, 0)].abs()));
                let scale = t.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
                if norm < 1e-12 * scale {
                    return (t, lu);
                }
                if norm > 0.5 * previous {
                    break;
                }
                previous = norm;
                let dt = lu.solve(&r);
                for (ti, i) in t.iter_mut().zip(0..) {
                    *ti += dt[(i, 0)];
                }
            }
        }
        let lu = self.bordered(flux, response, gap, flow, node);
        (to_vec(&lu.solve(&b)), Arc::new(lu))
    }

    /// The node and ray where `w` (a deflection or its tangent) is least.
    fn lowest(&self, w: &[f64]) -> (usize, usize) {
        let nr = self.rays.n_rays();
        let rays = self.on_rays(w);
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (i, v) in rays.iter().enumerate() {
            if *v < best {
                best = *v;
                at = i;
            }
        }
        (at / nr, at % nr)
    }

    /// Traces the branch to its fold and locates it.
    ///
    /// The branch starts at [`WARM_START_FRACTION`] of the centred cell's fold on the same
    /// mesh (its deflection scaled, as mode 0), where that start lies on the rising side,
    /// and at `F = 0` otherwise; the fold is this problem's own either way (the corrector
    /// and the fold search converge to their tolerances from any start on the rising
    /// branch).
    pub fn fold(&self) -> Result<OffCentreFold, SolverError> {
        let t = Instant::now();
        let centred = self.axisymmetric.fold()?;
        let (node, w_min) =
            centred
                .deflection
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |a, (i, v)| if *v < a.1 { (i, *v) } else { a },
                );
        let mut guess = vec![0.0; self.n() * self.resolution.modes];
        for (g, v) in guess.iter_mut().zip(&centred.deflection) {
            *g = WARM_START_FRACTION * v;
        }
        let ray = if self.offset < 0.0 {
            self.rays.n_rays() - 1
        } else {
            0
        };
        let tau = -WARM_START_FRACTION * w_min;
        match self.correct(guess, centred.f_crit, (node, ray), tau, None) {
            Ok(start) if start.tangent_f > 0.0 => self.trace(start, self.settings.max_step, t),
            _ => self.fold_from_rest(),
        }
    }

    /// [`fold`](Self::fold) with the branch traced from `F = 0`.
    pub fn fold_from_rest(&self) -> Result<OffCentreFold, SolverError> {
        let t = Instant::now();
        let size = self.n() * self.resolution.modes;
        // The linear response picks the first node.
        let (linear, _, _) = self.response(&vec![0.0; size])?;
        let node = self.lowest(&linear);
        let slope = -self.deflection_at(&linear, node);
        let tau0 = self.settings.initial_step;
        let guess: Vec<f64> = linear.iter().map(|v| v * tau0 / slope).collect();
        let start = self.correct(guess, tau0 / slope, node, tau0, None)?;
        self.trace(start, self.settings.initial_step, t)
    }

    /// Continues the branch from `start` with first step `step` to the fold.
    fn trace(&self, start: Point, mut step: f64, t: Instant) -> Result<OffCentreFold, SolverError> {
        let mut current = start;
        let mut points = 1;
        loop {
            // The parameter is the deflection where the branch moves fastest (a local
            // parametrisation: the least bulged node can stall as the bulge slides).
            let node = self.lowest(&current.tangent_w);
            let tau = -self.deflection_at(&current.w, node);
            let along = -self.deflection_at(&current.tangent_w, node);
            if tau > 0.995 {
                return Err(SolverError::NoFold {
                    bulge_height: tau,
                    flux: current.flux,
                });
            }
            // The tangent scaled to this node's parameter.
            let (tw, tf): (Vec<f64>, f64) = if along > 0.0 {
                (
                    current.tangent_w.iter().map(|v| v / along).collect(),
                    current.tangent_f / along,
                )
            } else {
                (current.tangent_w.clone(), current.tangent_f)
            };
            let next_tau = tau + step;
            let guess: Vec<f64> = current
                .w
                .iter()
                .zip(&tw)
                .map(|(w, t)| w + step * t)
                .collect();
            let chord = (node == current.node).then(|| current.lu.clone());
            match self.correct(guess, current.flux + step * tf, node, next_tau, chord) {
                Ok(next) => {
                    points += 1;
                    if next.tangent_f < 0.0 && current.tangent_f > 0.0 {
                        let fold = self.locate(&current, &next, node)?;
                        return Ok(self.report(fold, points, t));
                    }
                    current = next;
                    step = (step * 1.5).min(self.settings.max_step);
                }
                Err(e) => {
                    step *= 0.5;
                    if step < self.settings.min_step {
                        return Err(e);
                    }
                }
            }
        }
    }

    /// The fold between `a` (`dF/dtau > 0`) and `b` (`< 0`), at `a`'s parameter node
    /// `node`, by the Illinois iteration on `dF/dtau = 0`.
    fn locate(&self, a: &Point, b: &Point, node: (usize, usize)) -> Result<Point, SolverError> {
        let slope_at = |p: &Point| p.tangent_f / (-self.deflection_at(&p.tangent_w, node));
        let mut lo = (
            -self.deflection_at(&a.w, node),
            slope_at(a),
            a.w.clone(),
            a.flux,
            a.lu.clone(),
        );
        let mut hi = (
            -self.deflection_at(&b.w, node),
            slope_at(b),
            b.w.clone(),
            b.flux,
            b.lu.clone(),
        );
        let mut side = 0i8;
        let mut best: Option<Point> = None;
        for _ in 0..60 {
            let tau = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
            let start = if (tau - lo.0).abs() < (hi.0 - tau).abs() {
                &lo
            } else {
                &hi
            };
            let p = self.correct(start.2.clone(), start.3, node, tau, Some(start.4.clone()))?;
            let s = slope_at(&p);
            let width = (hi.0 - lo.0).abs();
            let entry = (tau, s, p.w.clone(), p.flux, p.lu.clone());
            if s > 0.0 {
                lo = entry;
                if side == 1 {
                    hi.1 *= 0.5;
                }
                side = 1;
            } else {
                hi = entry;
                if side == -1 {
                    lo.1 *= 0.5;
                }
                side = -1;
            }
            let done =
                width < self.settings.fold_tolerance * tau.abs().max(1e-3) || s.abs() < 1e-12;
            best = Some(p);
            if done {
                break;
            }
        }
        best.ok_or_else(|| SolverError::NewtonFailed {
            context: "locating the off-centre fold".into(),
            residual: f64::NAN,
            iterations: 0,
        })
    }

    fn report(&self, fold: Point, points: usize, start: Instant) -> OffCentreFold {
        let (n, nr) = (self.n(), self.rays.n_rays());
        let rays = self.on_rays(&fold.w);
        let rim_bulge: Vec<(f64, f64)> = (0..nr)
            .map(|j| {
                let w: Vec<f64> = (0..n).map(|k| rays[k * nr + j]).collect();
                (
                    self.rays.angles()[j],
                    -deflection_minimum(&self.nodes, &w).0,
                )
            })
            .collect();
        let (angle, beta) =
            rim_bulge.iter().fold(
                (0.0, f64::NEG_INFINITY),
                |a, b| if b.1 > a.1 { *b } else { a },
            );
        let rim_flux = match self.gap(&fold.w).map(|g| self.rays.flow(&g)) {
            Some(Ok(flow)) => (0..nr).map(|j| self.rays.rim_flux(&flow, j)).collect(),
            _ => Vec::new(),
        };
        let (jacobians, jacobian_time) = self.jacobians.lock().map_or((0, 0.0), |t| *t);
        OffCentreFold {
            aspect_ratio: self.aspect_ratio,
            inlet_offset: self.offset,
            resolution: self.resolution,
            mesh: self.mesh.clone(),
            f_crit: fold.flux,
            c_crit: fold.flux / self.aspect_ratio,
            beta_crit: beta,
            bulge_angle: angle,
            rim_bulge,
            rim_flux,
            fold_slope: fold.tangent_f,
            branch_points: points,
            jacobians,
            timing: OffCentreTiming {
                modes: self.timing.modes,
                continuation: start.elapsed().as_secs_f64(),
                jacobians: jacobian_time,
            },
        }
    }
}

#[cfg(test)]
mod tests;
