//! The cell with an off-centre inlet (docs/offcentre.md): its steady states and their fold.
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

mod continuation;
mod dual;
pub mod estimate;
mod krylov;
mod operating;
pub(crate) mod rays;

use crate::elastic::fourier::ModeOperator;
use crate::error::SolverError;
use crate::lubrication::{PointQuadrature, SurfaceCoupling, deflection_minimum};
use crate::material::Slab;
use crate::mesh::{Geometry, Grading, Mesh, MeshSpec};
use crate::steady::{FoldResult, SteadyProblem, SteadySettings, WARM_START_FRACTION};
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};

/// The factorised bordered Jacobian, in single precision: GMRES's preconditioner.
type JacobianFactor = PartialPivLu<f32>;
pub use operating::OffCentreState;
pub use rays::InletShape;

use rays::{Flow, Rays};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Instant;

/// Jacobian columns whose flows are solved together.
const JACOBIAN_BATCH: usize = 32;
/// Most GMRES iterations before the exact Jacobian is formed instead.
const MAX_KRYLOV_ITERATIONS: usize = 40;

/// How far below a nearby fold (in the deflection at its fold node, units of `b`) a fold
/// started from it begins ([`OffCentreProblem::fold_after`]): one step of the trace's
/// largest at A = 100, where the branch is flattest near the fold.
const NEAR_START_BACK: f64 = 0.02;
/// Relative tolerance of a Newton step's linear solve (inexact Newton).
const NEWTON_FORCING: f64 = 1e-4;
/// Relative tolerance of a tangent's linear solve (its `dF/dtau` locates the fold).
const TANGENT_TOLERANCE: f64 = 1e-10;
/// Newton's tolerance on the points the trace steps through (the fold, the states at a
/// flux and the first point are corrected to the settings' tolerance).
const TRACE_NEWTON_TOLERANCE: f64 = 1e-8;
/// A traced point's tangent tolerance (it predicts the next point and brackets the fold
/// by its sign; the bracket's ends are corrected again, tightly, by the fold search).
const TRACE_TANGENT_TOLERANCE: f64 = 1e-6;

/// How tightly a point of the branch is corrected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Precision {
    /// To the settings' Newton tolerance and [`TANGENT_TOLERANCE`].
    Tight,
    /// To [`TRACE_NEWTON_TOLERANCE`] and [`TRACE_TANGENT_TOLERANCE`].
    Trace,
}

/// Most trials of an Illinois iteration (the fold's search, a state's flux).
const ILLINOIS_ITERATIONS: usize = 60;

/// Accepted inlet offsets `eps = e/R_o` (the solver's; the designer's range is narrower).
pub const OFFSET_RANGE: (f64, f64) = (-0.9, 0.9);

/// `offset` in [`OFFSET_RANGE`], or the one-line error naming it.
fn check_offset(offset: f64) -> Result<(), SolverError> {
    if offset.is_finite() && offset > OFFSET_RANGE.0 && offset < OFFSET_RANGE.1 {
        return Ok(());
    }
    Err(SolverError::InvalidParameter {
        name: "inlet-offset",
        value: offset,
        accepted: format!(
            "e/R_o in ({}, {}) (0: the centre)",
            OFFSET_RANGE.0, OFFSET_RANGE.1
        ),
    })
}

/// How finely the angle is resolved: the deflection's cosine modes and the fluid's rays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct AngularResolution {
    /// Cosine modes `M` of the deflection (`m = 0 .. M - 1`).
    pub modes: usize,
    /// Rays `N` of the fluid on the half disc (`N > M`).
    pub rays: usize,
}

impl AngularResolution {
    /// The default: 8 modes on 17 rays (at A = 8.57, eps = 0.2 within 3.5e-6 of C of 16
    /// modes on 33 rays, docs/offcentre.md).
    pub const DEFAULT: Self = Self { modes: 8, rays: 17 };

    pub(crate) fn check(&self) -> Result<(), SolverError> {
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
    /// `C(A, 0)` of the centred cell on the same mesh (when the fold was warm-started
    /// from it).
    pub centred_c_crit: Option<f64>,
    /// Largest bulge `-min w` at the fold (units of `b`).
    pub beta_crit: f64,
    /// The angle (rad) of the ray where the bulge is largest.
    pub bulge_angle: f64,
    /// The rays' angles and the bulge `-min_r w` on each at the fold.
    pub rim_bulge: Vec<(f64, f64)>,
    /// The rim flux per radian over `F` on each ray at the fold (its mean over the angle
    /// is 1; the Poisson kernel `(1 - eps^2)/(1 - 2 eps cos theta + eps^2)` for the rigid
    /// gap).
    pub rim_flux: Vec<f64>,
    /// `dF/dtau` at the located fold.
    pub fold_slope: f64,
    pub branch_points: usize,
    /// The branch points traced, the located fold last.
    #[serde(skip)]
    pub branch: Vec<OffCentreBranchPoint>,
    pub jacobians: usize,
    /// GMRES iterations (each one product with the exact Jacobian).
    pub krylov_iterations: usize,
    pub timing: OffCentreTiming,
    /// The deflection's cosine modes at the fold (mode-major), to start another offset's.
    #[serde(skip)]
    pub deflection: Vec<f64>,
    /// The branch's tangent at the fold per unit `tau` at [`Self::fold_node`] (mode-major
    /// like the deflection; its flux component is `fold_slope`), to start a nearby fold.
    #[serde(skip)]
    pub fold_tangent: Vec<f64>,
    /// `(surface node, ray)` whose deflection parametrised the fold's search.
    #[serde(skip)]
    pub fold_node: (usize, usize),
}

/// The factorised bordered Jacobian at a fold (opaque): the first corrector's
/// preconditioner when the next fold on the same mesh and resolution starts from it
/// ([`OffCentreProblem::fold_after`]), so that the start forms no Jacobian.
#[derive(Clone)]
pub struct Chord {
    lu: Arc<JacobianFactor>,
    size: usize,
}

impl std::fmt::Debug for Chord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Chord({} unknowns)", self.size)
    }
}

/// What the continuation spent, counted as it goes.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    jacobians: usize,
    jacobian_seconds: f64,
    krylov_iterations: usize,
}

/// A point of the off-centre branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OffCentreBranchPoint {
    /// FSI parameter `F`.
    pub flux: f64,
    /// `F/A` (`Q/Q_c*`).
    pub rim_flux: f64,
    /// The largest bulge `-min w` over the rays (units of b).
    pub bulge_height: f64,
    /// The angle (rad) of the ray where it is largest.
    pub bulge_angle: f64,
}

/// The discretised off-centre problem on one mesh and angular resolution.
pub struct OffCentreProblem {
    aspect_ratio: f64,
    offset: f64,
    resolution: AngularResolution,
    mesh: String,
    nodes: Vec<f64>,
    /// The slab's modes, shared by every offset of the same cell ([`Self::at_offset`]).
    slab: Arc<ModalSlab>,
    /// `cos(m theta_j)`, mode-major.
    cosines: Vec<Vec<f64>>,
    rays: Rays,
    settings: SteadySettings,
    timing: OffCentreTiming,
    /// Jacobians formed and the seconds they took; GMRES iterations (Jacobian products).
    tally: std::sync::Mutex<Tally>,
}

/// What does not depend on the inlet: the modes' compliances, the surface quadrature and
/// the centred cell on the same mesh (mode 0's compliance, and the warm start's fold,
/// solved once).
struct ModalSlab {
    axisymmetric: SteadyProblem,
    compliance: Vec<Mat<f64>>,
    quadrature: PointQuadrature,
    centred: std::sync::OnceLock<Result<FoldResult, SolverError>>,
}

/// What a Newton step linearises about: the flux, the deflection per unit flux there
/// (`K Pi h(w)`), the gap on the rays and its flow.
struct Linearised {
    flux: f64,
    response: Vec<f64>,
    gap: Vec<f64>,
    flow: Flow,
}

/// Where a trace of the branch stopped.
enum Traced {
    /// The located fold, with the branch points before it.
    Fold(Point, Vec<OffCentreBranchPoint>),
    /// The first point at or above the target flux, the point before it and the node
    /// whose deflection parametrised the step between them.
    Passed {
        below: Point,
        above: Point,
        node: (usize, usize),
    },
}

/// An end of a bracket on the deflection `tau` at one node, for the Illinois iteration:
/// the function's value there, and the point to start a corrector from (its chord, if
/// any).
struct End {
    tau: f64,
    value: f64,
    flux: f64,
    w: Vec<f64>,
    lu: Option<Arc<JacobianFactor>>,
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
    lu: Arc<JacobianFactor>,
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
        check_offset(offset)?;
        resolution.check()?;
        let t = Instant::now();
        let mesh = Mesh::new(geometry, spec, &Grading::default())?;
        crate::budget::check(&mesh)?;
        let axisymmetric = SteadyProblem::new(geometry, spec)?;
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
        let quadrature = SurfaceCoupling::new(geometry, axisymmetric.nodes()).point_quadrature();
        let slab = ModalSlab {
            axisymmetric,
            compliance,
            quadrature,
            centred: std::sync::OnceLock::new(),
        };
        Self::on(
            Arc::new(slab),
            aspect_ratio,
            (offset, InletShape::Point),
            mesh.spec.label(),
            resolution,
            t,
        )
    }

    /// The same cell with its inlet at `offset` instead: the slab's modes and the centred
    /// fold are shared, only the rays are built again (a sweep over offsets factorises
    /// the slab once).
    pub fn at_offset(&self, offset: f64) -> Result<Self, SolverError> {
        check_offset(offset)?;
        Self::on(
            self.slab.clone(),
            self.aspect_ratio,
            (offset, InletShape::Point),
            self.mesh.clone(),
            self.resolution,
            Instant::now(),
        )
    }

    /// The same cell and offset with the inlet's flux spread as `shape`, its radius in
    /// units of `R_o` (`r_in/R_o`, below `e/R_o`): a second representation of the
    /// source, to check that the fold does not depend on it beyond `r_in` itself.
    pub fn with_inlet(&self, shape: InletShape) -> Result<Self, SolverError> {
        let a = self.aspect_ratio;
        let scaled = match shape {
            InletShape::Point => InletShape::Point,
            InletShape::Disc(r) => InletShape::Disc(r * a),
            InletShape::Ring(r) => InletShape::Ring(r * a),
        };
        Self::on(
            self.slab.clone(),
            a,
            (self.offset, scaled),
            self.mesh.clone(),
            self.resolution,
            Instant::now(),
        )
    }

    /// The problem on the slab `slab`, with the rays of the inlet at `offset` spread as
    /// `shape` (slab depths); `t` the start of the set-up (for the timing).
    fn on(
        slab: Arc<ModalSlab>,
        aspect_ratio: f64,
        (offset, shape): (f64, InletShape),
        mesh: String,
        resolution: AngularResolution,
        t: Instant,
    ) -> Result<Self, SolverError> {
        let nodes = slab.axisymmetric.nodes().to_vec();
        let rays = Rays::with_inlet(
            &nodes,
            resolution.rays,
            offset * aspect_ratio,
            shape,
            slab.quadrature.clone(),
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
            mesh,
            nodes,
            slab,
            cosines,
            rays,
            settings: SteadySettings::default(),
            timing,
            tally: std::sync::Mutex::new(Tally::default()),
        })
    }

    /// The centred cell's fold on the same mesh (solved once per slab).
    fn centred_fold(&self) -> Result<FoldResult, SolverError> {
        self.slab
            .centred
            .get_or_init(|| self.slab.axisymmetric.fold())
            .clone()
    }

    /// `A = R_o/d`.
    pub fn aspect_ratio(&self) -> f64 {
        self.aspect_ratio
    }

    /// `eps = e/R_o`.
    pub fn inlet_offset(&self) -> f64 {
        self.offset
    }

    pub fn resolution(&self) -> AngularResolution {
        self.resolution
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
        for (m, k) in self.slab.compliance.iter().enumerate() {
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

    /// The bordered Jacobian `[[I - F dr, -r], [-e^T, 0]]` at `(w, F)` for the node, with
    /// `dr = d(K Pi h)/dw` (dense, mode-major both ways): a column per mode and node, the
    /// flow's changes solved in batches on the flow's factorisation, on rayon's pool.
    /// Assembled and factorised in single precision (it only preconditions GMRES on the
    /// exact products, which sets the accuracy), with at most two dense single copies
    /// alive at once (the load's Jacobian and the bordered matrix; then the matrix and
    /// its factor): the memory of one double copy.
    fn bordered(&self, at: &Linearised, node: (usize, usize)) -> JacobianFactor {
        let (gap, flow, flux, response) = (&at.gap, &at.flow, at.flux, &at.response);
        use rayon::prelude::*;
        let t = Instant::now();
        let n = self.n();
        let size = n * self.resolution.modes;
        let x = &flow.unknowns;
        let columns: Vec<(usize, usize)> = (0..self.resolution.modes)
            .flat_map(|m| (0..n).map(move |k| (m, k)))
            .collect();
        let projected: Vec<Vec<f32>> = columns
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
                        // Single precision: the factor only preconditions GMRES on the
                        // exact products.
                        self.project(&d).into_iter().map(|v| v as f32).collect()
                    })
                    .collect::<Vec<Vec<f32>>>()
            })
            .collect();
        let load_jacobian = Mat::<f32>::from_fn(size, size, |i, j| projected[j][i]);
        drop(projected);
        let mut jac = Mat::<f32>::zeros(size + 1, size + 1);
        let scale = -flux as f32;
        for (m, k) in self.slab.compliance.iter().enumerate() {
            let k = Mat::<f32>::from_fn(n, n, |i, j| k[(i, j)] as f32);
            let product = &k * load_jacobian.subrows(m * n, n);
            jac.submatrix_mut(m * n, 0, n, size)
                .copy_from(&(product * faer::Scale(scale)));
        }
        drop(load_jacobian);
        for c in 0..size {
            jac[(c, c)] += 1.0;
            jac[(c, size)] = -response[c] as f32;
        }
        for (m, cos) in self.cosines.iter().enumerate() {
            jac[(size, m * n + node.0)] = -cos[node.1] as f32;
        }
        let lu = jac.partial_piv_lu();
        if let Ok(mut tally) = self.tally.lock() {
            tally.jacobians += 1;
            tally.jacobian_seconds += t.elapsed().as_secs_f64();
        }
        lu
    }

    /// The bordered Jacobian times `(v, v_F)`: `(v - F dr v - v_F r, -e . v)`, with `dr
    /// v` from one linearised flow (no Jacobian formed).
    fn bordered_times(&self, at: &Linearised, node: (usize, usize), v: &[f64]) -> Vec<f64> {
        let (flux, response, gap, flow) = (at.flux, &at.response, &at.gap, &at.flow);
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

    /// The deflection at `(node, ray)` of the modes `w`.
    fn deflection_at(&self, w: &[f64], node: (usize, usize)) -> f64 {
        let n = self.n();
        self.cosines
            .iter()
            .enumerate()
            .map(|(m, cos)| w[m * n + node.0] * cos[node.1])
            .sum()
    }
}

#[cfg(test)]
mod tests;
