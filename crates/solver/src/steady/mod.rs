//! Steady states of the coupled slab–lubrication problem, their branch and its fold.
//!
//! Owns the nonlinear surface problem
//!
//! ```text
//!   R(w, F) = w - F (K h(w) + w_D) = 0,
//! ```
//!
//! with `K` the surface compliance, `F h(w)` the lubrication load
//! ([`crate::lubrication`]) and `w_D` the deflection that the far-field profile imposes at
//! unit rim flux (2D boundary layer only; zero for the confined cell). `F` is the FSI
//! parameter `12 mu Q d/(2 pi G b^4)` for the cell and the rim flux `Lambda` for the layer.
//!
//! The branch is traced from `F = 0` with the deflection at the current minimum node as
//! the continuation parameter (re-selected each step: the bulge moves towards the wall as
//! it grows), each point solved by Newton on the bordered system
//! `[[J, R_F], [e_m^T, 0]]` with the analytic Jacobian `J = I - F K dh/dw`. The fold (max
//! F) is bracketed by the sign change of the tangent's `dF/dtau`, then located by an
//! Illinois (modified false-position) iteration on `dF/dtau = 0` with the node fixed.
//! [`Continuation`] is a state machine a caller steps, observes and may stop at any point.

use crate::elastic::SlabOperator;
use crate::error::SolverError;
use crate::lubrication::{SurfaceCoupling, deflection_minimum, deflection_volume};
use crate::material::Slab;
use crate::mesh::{Geometry, Grading, Mesh, MeshSpec};
use crate::observe::Observe;
use faer::Mat;
use faer::linalg::solvers::Solve;
use serde::{Deserialize, Serialize};
use std::time::Instant;

mod continuation;
mod solve;

pub use continuation::Continuation;

/// Wall-clock seconds spent in each phase of a solve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTiming {
    pub mesh: f64,
    pub factorisation: f64,
    pub compliance: f64,
    pub continuation: f64,
}

impl PhaseTiming {
    pub fn total(&self) -> f64 {
        self.mesh + self.factorisation + self.compliance + self.continuation
    }
}

/// What a mesh is, for reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshSummary {
    pub label: String,
    pub spacing: f64,
    pub elements_s: usize,
    pub elements_z: usize,
    pub unknowns: usize,
    pub surface_nodes: usize,
    pub min_element_s: f64,
    pub min_element_z: f64,
}

impl MeshSummary {
    fn of(mesh: &Mesh, unknowns: usize) -> Self {
        Self {
            label: mesh.spec.label(),
            spacing: mesh.spec.spacing(),
            elements_s: mesh.n_s(),
            elements_z: mesh.n_z(),
            unknowns,
            surface_nodes: 2 * mesh.n_s() + 1,
            min_element_s: mesh.min_size_s(),
            min_element_z: mesh.min_size_z(),
        }
    }
}

/// Largest continuation step for a compressible slab (see [`SteadyProblem::compressible`]).
pub const COMPRESSIBLE_MAX_STEP: f64 = 0.01;

/// Tolerances and step sizes of the steady solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SteadySettings {
    /// Newton stops when `max|R| < newton_tolerance * max(1, max|w|)`.
    pub newton_tolerance: f64,
    pub max_newton_iterations: usize,
    /// First continuation step in bulge height.
    pub initial_step: f64,
    /// Largest continuation step in bulge height (docs/solver.md, Method: ~0.04 works).
    pub max_step: f64,
    /// Smallest step before the continuation gives up.
    pub min_step: f64,
    /// Relative width in `tau` to which the fold is bracketed.
    pub fold_tolerance: f64,
}

impl Default for SteadySettings {
    fn default() -> Self {
        Self {
            newton_tolerance: 1e-11,
            max_newton_iterations: 30,
            initial_step: 0.01,
            max_step: 0.04,
            min_step: 1e-5,
            fold_tolerance: 1e-10,
        }
    }
}

/// One steady state: the surface deflection and what is reported about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteadyState {
    /// FSI parameter `F` (the rim flux `Lambda` for the boundary layer).
    pub flux: f64,
    /// Surface deflection `w` at the surface nodes (units of `b`; positive widens the gap).
    pub deflection: Vec<f64>,
}

/// A point of the steady branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// FSI parameter `F` (= `Lambda` for the boundary layer).
    pub flux: f64,
    /// Rim-local flux `Lambda = F / A = Q / Q_c*`.
    pub rim_flux: f64,
    /// Bulge height `beta = -min w` (units of `b`).
    pub bulge_height: f64,
    /// Minimum gap `1 - beta` (units of `b`).
    pub min_gap: f64,
    /// Boundary-layer width `L_BL = A - r_bulge` (slab depths).
    pub boundary_layer_width: f64,
    /// Central deflection `w(0)` (cell only).
    pub central_deflection: Option<f64>,
}

/// The fold of the steady branch: the critical flux beyond which no steady state exists.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldResult {
    pub geometry: Geometry,
    /// Compressibility `kappa = G/K` of the slab (0: incompressible).
    #[serde(default)]
    pub compressibility: f64,
    pub mesh: MeshSummary,
    /// Critical FSI parameter `F_c` (= `Lambda_c` in 2D).
    pub f_crit: f64,
    /// Critical constant `C = F_c / A` (= `Lambda_c` in 2D).
    pub c_crit: f64,
    /// Bulge height at the fold.
    pub beta_crit: f64,
    /// `L_BL = A - r_bulge` at the fold.
    pub l_bl: f64,
    /// Central deflection `w(0)` at the fold (cell only).
    pub w0: Option<f64>,
    /// `dF/dtau` at the located fold (zero at an exact fold).
    pub fold_slope: f64,
    /// Width in `tau` of the final fold bracket.
    pub fold_bracket: f64,
    /// Branch points traced up to the fold.
    pub branch_points: usize,
    pub timing: PhaseTiming,
    /// Surface deflection at the fold (at the surface nodes).
    #[serde(skip)]
    pub deflection: Vec<f64>,
}

/// The discretised steady problem on one mesh: compliance, coupling, far-field response.
pub struct SteadyProblem {
    geometry: Geometry,
    slab: Slab,
    mesh: MeshSummary,
    coupling: SurfaceCoupling,
    compliance: Mat<f64>,
    /// Surface deflection of the far-field profile at unit rim flux (zero for the cell).
    far_field: Vec<f64>,
    settings: SteadySettings,
    timing: PhaseTiming,
}

impl std::fmt::Debug for SteadyProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SteadyProblem")
            .field("geometry", &self.geometry)
            .field("mesh", &self.mesh)
            .finish()
    }
}

/// A converged point with its tangent (with respect to the node it was solved at).
#[derive(Debug, Clone)]
struct Solved {
    w: Vec<f64>,
    flux: f64,
    node: usize,
    tangent_w: Vec<f64>,
    /// `dF/dtau`, `tau = -w[node]`.
    tangent_f: f64,
    /// LU of the bordered Jacobian at this point (the tangent's): the chord matrix of the
    /// next corrector at the same node.
    jacobian_lu: std::sync::Arc<faer::linalg::solvers::PartialPivLu<f64>>,
}

impl SteadyProblem {
    /// Meshes, assembles and factorises the slab, and builds the compliance.
    pub fn new(geometry: Geometry, spec: MeshSpec) -> Result<Self, SolverError> {
        Self::with_settings(
            geometry,
            spec,
            &Grading::default(),
            SteadySettings::default(),
        )
    }

    pub fn with_settings(
        geometry: Geometry,
        spec: MeshSpec,
        grading: &Grading,
        settings: SteadySettings,
    ) -> Result<Self, SolverError> {
        Self::with_slab(geometry, Slab::INCOMPRESSIBLE, spec, grading, settings)
    }

    /// The problem for a slab of compressibility `slab` with default grading and settings,
    /// except that a compressible slab continues in steps of at most
    /// [`COMPRESSIBLE_MAX_STEP`]: near `kappa*` the fold and the minimum after it lie
    /// closer together than the default step, which could step over both.
    pub fn compressible(
        geometry: Geometry,
        slab: Slab,
        spec: MeshSpec,
    ) -> Result<Self, SolverError> {
        let mut settings = SteadySettings::default();
        if !slab.is_incompressible() {
            settings.max_step = COMPRESSIBLE_MAX_STEP;
        }
        Self::with_slab(geometry, slab, spec, &Grading::default(), settings)
    }

    /// Meshes, assembles and factorises the slab of material `slab`, and builds the
    /// compliance.
    pub fn with_slab(
        geometry: Geometry,
        slab: Slab,
        spec: MeshSpec,
        grading: &Grading,
        settings: SteadySettings,
    ) -> Result<Self, SolverError> {
        let mut timing = PhaseTiming::default();
        let t = Instant::now();
        let mesh = Mesh::new(geometry, spec, grading)?;
        crate::budget::check(&mesh)?;
        timing.mesh = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let op = SlabOperator::with_slab(mesh, slab)?;
        timing.factorisation = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let compliance = op.surface_compliance();
        let far_field = if geometry.is_axisymmetric() {
            vec![0.0; op.surface_nodes().len()]
        } else {
            op.solve(&vec![0.0; op.n_total()], Some(&op.far_field_values()))
                .surface_deflection()
        };
        timing.compliance = t.elapsed().as_secs_f64();
        let coupling = SurfaceCoupling::new(geometry, op.surface_nodes());
        let mesh = MeshSummary::of(op.mesh(), op.n_free());
        Ok(Self {
            geometry,
            slab,
            mesh,
            coupling,
            compliance,
            far_field,
            settings,
            timing,
        })
    }

    pub fn geometry(&self) -> Geometry {
        self.geometry
    }

    /// The slab's material (its compressibility).
    pub fn slab(&self) -> Slab {
        self.slab
    }

    pub fn mesh(&self) -> &MeshSummary {
        &self.mesh
    }

    pub fn timing(&self) -> PhaseTiming {
        self.timing
    }

    pub fn settings(&self) -> &SteadySettings {
        &self.settings
    }

    /// Surface node positions `s_i`.
    pub fn nodes(&self) -> &[f64] {
        self.coupling.nodes()
    }

    /// Surface deflection of the far-field profile per unit rim flux (zero for the cell).
    pub(crate) fn far_field_response(&self) -> &[f64] {
        &self.far_field
    }

    /// The surface compliance `K`.
    pub fn compliance(&self) -> &Mat<f64> {
        &self.compliance
    }

    /// The lubrication coupling on the surface.
    pub(crate) fn coupling(&self) -> &SurfaceCoupling {
        &self.coupling
    }

    /// The lubrication load on the slab surface per unit flux, `h_i(w) = int omega g^-3
    /// Phi_i ds` at the surface nodes (the load is `F h`), or `None` where the gap `g = 1 +
    /// w` has closed.
    pub fn surface_load_per_flux(&self, w: &[f64]) -> Option<Vec<f64>> {
        self.coupling.load_per_flux(w)
    }

    /// Deflection per unit flux, `K h(w) + w_D`, or `None` where the gap has closed.
    pub fn response_per_flux(&self, w: &[f64]) -> Option<Vec<f64>> {
        let h = self.coupling.load_per_flux(w)?;
        let mut out = self.far_field.clone();
        self.add_compliance_times(&h, &mut out);
        Some(out)
    }

    /// `out += K v` (dense, column by column; zero entries of `v` skipped).
    pub(super) fn add_compliance_times(&self, v: &[f64], out: &mut [f64]) {
        for (j, &vj) in v.iter().enumerate() {
            if vj != 0.0 {
                for (o, k) in out.iter_mut().zip(self.compliance.col_as_slice(j)) {
                    *o += k * vj;
                }
            }
        }
    }

    /// What is reported about a state.
    pub fn describe(&self, flux: f64, w: &[f64]) -> BranchPoint {
        let nodes = self.nodes();
        let (min_w, s_min) = deflection_minimum(nodes, w);
        let length = self.geometry.length();
        BranchPoint {
            flux,
            rim_flux: match self.geometry {
                Geometry::Axisymmetric { aspect_ratio } => flux / aspect_ratio,
                Geometry::BoundaryLayer { .. } => flux,
            },
            bulge_height: -min_w,
            min_gap: 1.0 + min_w,
            boundary_layer_width: length - s_min,
            central_deflection: self.geometry.is_axisymmetric().then(|| w[0]),
        }
    }

    /// `int w m ds` over the surface (zero for the confined incompressible cell;
    /// `-Lambda/3` in 2D; for a compressible slab the volume the solid lost).
    pub fn deflection_volume(&self, w: &[f64]) -> f64 {
        deflection_volume(&self.geometry, self.nodes(), w)
    }

    /// The steady pressure drop per unit flux from radius `from` (slab depths) to the rim,
    /// `P(from)/F = int_from^S omega g^-3 ds` (units of `G b/d` per unit `F`; the
    /// pressure is `F` times this). `None` where the gap has closed or `from` is not in
    /// `(0, S)`.
    pub fn pressure_drop_per_flux(&self, w: &[f64], from: f64) -> Option<f64> {
        crate::lubrication::pressure_drop_per_flux(&self.geometry, self.nodes(), w, from)
    }

    /// The state on the open (lower) branch at flux `F`: the continuation from `F = 0`
    /// up to the first point beyond `F`, then Newton at `F` from the point before it.
    /// Above the fold there is none ([`SolverError::AboveFold`]).
    pub fn open_state(&self, flux: f64) -> Result<SteadyState, SolverError> {
        if !(flux.is_finite() && flux >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "flux",
                value: flux,
                accepted: "a finite F >= 0".into(),
            });
        }
        let mut guess = vec![0.0; self.nodes().len()];
        if flux > 0.0 {
            let mut cont = self.continuation()?;
            loop {
                let before = cont.deflection().to_vec();
                match cont.step()? {
                    Step::Fold(f) if f.flux() < flux => {
                        return Err(SolverError::AboveFold {
                            flux,
                            fold: f.flux(),
                            c_crit: match self.geometry {
                                Geometry::Axisymmetric { aspect_ratio } => f.flux() / aspect_ratio,
                                Geometry::BoundaryLayer { .. } => f.flux(),
                            },
                        });
                    }
                    Step::Point(p) if p.flux >= flux => {
                        guess = before;
                        break;
                    }
                    _ => {}
                }
            }
        }
        self.solve_at_flux(flux, Some(&guess))
    }

    /// Starts a continuation of the steady branch from `F = 0`.
    pub fn continuation(&self) -> Result<Continuation<'_>, SolverError> {
        Continuation::new(self)
    }

    /// Traces the branch to the fold and locates it.
    pub fn fold(&self) -> Result<FoldResult, SolverError> {
        self.fold_observed(crate::observe::unobserved)
    }

    /// [`fold`](Self::fold), showing each branch point to `observer` as it is accepted;
    /// the observer returns `false` to cancel (then the result is
    /// [`SolverError::Cancelled`]).
    pub fn fold_observed(
        &self,
        observer: impl Observe<BranchPoint>,
    ) -> Result<FoldResult, SolverError> {
        self.fold_observed_from(None, observer)
    }

    /// [`fold_observed`](Self::fold_observed), started near the fold of another mesh of
    /// the same cell when `near` is given: the continuation begins at
    /// [`WARM_START_FRACTION`] of that fold's bulge parameter, from its deflection
    /// interpolated onto this mesh, instead of at `F = 0` (and from `F = 0` after all when
    /// that start fails). The fold is this mesh's own either way (the corrector and the
    /// fold search converge to their tolerances from any start on the rising branch);
    /// only the branch points before the start are not traced.
    pub fn fold_observed_from(
        &self,
        near: Option<&WarmStart>,
        mut observer: impl Observe<BranchPoint>,
    ) -> Result<FoldResult, SolverError> {
        let t = Instant::now();
        let warm = near.and_then(|near| Continuation::near_fold(self, near));
        let mut cont = match warm {
            Some(c) => c,
            None => self.continuation()?,
        };
        let fold = loop {
            let step = match cont.step() {
                // The bulge parameter degenerates as the bulge slides into the rim corner;
                // if the flux is still rising there the branch has not folded.
                Err(SolverError::ContinuationStalled { .. }) if cont.slope() > 0.0 => {
                    let p = cont.current();
                    return Err(SolverError::NoFold {
                        bulge_height: p.bulge_height,
                        flux: p.flux,
                    });
                }
                other => other?,
            };
            match step {
                Step::Fold(state) => break state,
                Step::Point(p) if p.bulge_height > 0.995 => {
                    return Err(SolverError::NoFold {
                        bulge_height: p.bulge_height,
                        flux: p.flux,
                    });
                }
                Step::Point(p) => {
                    if !observer.observe(&p) {
                        return Err(SolverError::Cancelled);
                    }
                }
                Step::LowerTurn(_) => {}
            }
        };
        let mut timing = self.timing;
        timing.continuation = t.elapsed().as_secs_f64();
        Ok(self.fold_result(&fold, cont.points.len(), timing))
    }

    /// What a warm start of another mesh's fold takes from this one's: its surface nodes,
    /// deflection at the fold and critical flux.
    pub fn warm_start(&self, fold: &FoldResult) -> WarmStart {
        WarmStart {
            nodes: self.nodes().to_vec(),
            deflection: fold.deflection.clone(),
            flux: fold.f_crit,
        }
    }

    fn fold_result(
        &self,
        fold: &FoldState,
        branch_points: usize,
        timing: PhaseTiming,
    ) -> FoldResult {
        let p = self.describe(fold.state.flux, &fold.state.w);
        FoldResult {
            geometry: self.geometry,
            compressibility: self.slab.compressibility,
            mesh: self.mesh.clone(),
            f_crit: p.flux,
            c_crit: p.rim_flux,
            beta_crit: p.bulge_height,
            l_bl: p.boundary_layer_width,
            w0: p.central_deflection,
            fold_slope: fold.state.tangent_f,
            fold_bracket: fold.bracket,
            branch_points,
            timing,
            deflection: fold.state.w.clone(),
        }
    }

    /// Traces the branch from `F = 0` until the bulge height reaches `max_bulge`,
    /// locating the fold on the way. Returns every point (and the fold, if passed).
    pub fn branch(
        &self,
        max_bulge: f64,
    ) -> Result<(Vec<BranchPoint>, Option<FoldResult>), SolverError> {
        self.branch_observed(max_bulge, crate::observe::unobserved)
    }

    /// [`branch`](Self::branch), showing each point to `observer` as it is accepted; the
    /// observer returns `false` to cancel ([`SolverError::Cancelled`]).
    pub fn branch_observed(
        &self,
        max_bulge: f64,
        mut observer: impl Observe<BranchPoint>,
    ) -> Result<(Vec<BranchPoint>, Option<FoldResult>), SolverError> {
        if !(max_bulge.is_finite() && max_bulge > 0.0 && max_bulge < 0.99) {
            return Err(SolverError::InvalidParameter {
                name: "max-bulge",
                value: max_bulge,
                accepted: "a bulge height in (0, 0.99)".into(),
            });
        }
        let t = Instant::now();
        let mut cont = self.continuation()?;
        let mut fold = None;
        loop {
            match cont.step()? {
                Step::Fold(state) => fold = Some(state),
                Step::Point(p) if p.bulge_height >= max_bulge => break,
                Step::Point(p) => {
                    if !observer.observe(&p) {
                        return Err(SolverError::Cancelled);
                    }
                }
                Step::LowerTurn(_) => {}
            }
        }
        let mut timing = self.timing;
        timing.continuation = t.elapsed().as_secs_f64();
        let fold = fold.map(|f| self.fold_result(&f, cont.points.len(), timing));
        Ok((cont.points, fold))
    }
}

/// Fraction of another mesh's fold bulge parameter at which a warm-started continuation
/// begins: below the fold on the rising side for a mesh pair (the default and fine
/// meshes' fold bulges differ by 0.3 % at A = 8.57; a start past the fold falls back to
/// `F = 0`), near enough to leave a few steps (4 branch points instead of 18, measured).
pub const WARM_START_FRACTION: f64 = 0.9;

/// Another mesh's fold, to start a continuation near it
/// ([`SteadyProblem::fold_observed_from`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    nodes: Vec<f64>,
    deflection: Vec<f64>,
    pub(super) flux: f64,
}

impl WarmStart {
    /// The deflection interpolated linearly at `nodes` (clamped at the ends).
    pub(super) fn interpolated(&self, nodes: &[f64]) -> Vec<f64> {
        let (xs, ys) = (&self.nodes, &self.deflection);
        nodes
            .iter()
            .map(|&x| {
                let k = xs.partition_point(|&v| v < x).clamp(1, xs.len().max(2) - 1);
                let (x0, x1) = (xs[k - 1], xs[k]);
                let s = if x1 > x0 {
                    ((x - x0) / (x1 - x0)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                ys[k - 1] + s * (ys[k] - ys[k - 1])
            })
            .collect()
    }
}

/// The located fold: the state and the width of its final bracket.
#[derive(Debug, Clone)]
pub struct FoldState {
    state: Solved,
    bracket: f64,
}

impl FoldState {
    pub fn flux(&self) -> f64 {
        self.state.flux
    }
    pub fn deflection(&self) -> &[f64] {
        &self.state.w
    }
}

/// What one continuation step produced.
#[derive(Debug, Clone)]
pub enum Step {
    /// A new branch point.
    Point(BranchPoint),
    /// The fold was passed and located (the next step continues beyond it).
    Fold(FoldState),
    /// The lower turning point beyond the fold (the minimum of `F`) was passed and located
    /// (only when asked for: [`Continuation::locating_lower_turn`]).
    LowerTurn(FoldState),
}
