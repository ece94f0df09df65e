//! Verification of a design with the full solver: the fold at the design's aspect ratio
//! on the default and the fine mesh, against the surrogate's C(A).

use crate::calc::{Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
pub use softfuse_solver::MeshSpec;
/// For the TUI, which reaches the solver through this crate (see the solver's doc).
pub use softfuse_solver::budget::return_large_blocks_to_the_system;
use softfuse_solver::convergence::{PairProgress, fold_with_error_observed};
pub use softfuse_solver::transient::Sample;
use softfuse_solver::{Geometry, Observe, Slab, SteadyProblem};
use softfuse_surrogate::Surrogate;
use std::time::Instant;

/// What the solver found and how it compares.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    pub aspect_ratio: f64,
    /// The slab's compressibility `G/K` the solver ran with (0: incompressible).
    pub compressibility: f64,
    /// C(A) from the solver on the reference (finer) mesh and its error estimate
    /// `|C_h - C_h/2|` (as in the table).
    pub solver_c: f64,
    pub solver_c_error: f64,
    pub surrogate_c: f64,
    pub surrogate_c_error: f64,
    /// `surrogate - solver`, absolute and relative.
    pub difference: f64,
    pub relative_difference: f64,
    /// Whether the difference lies within the two error bars combined.
    pub agrees: bool,
    /// Q_c with the solver's C (m^3/s) and its error.
    pub solver_critical_flux: f64,
    pub solver_critical_flux_error: f64,
    pub mesh: String,
    pub reference_mesh: String,
    pub seconds: f64,
}

/// Progress of a verification, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VerifyProgress {
    /// Assembling and factorising the slab on the given mesh (stage 1 or 2 of 2).
    Factorising { stage: usize },
    /// A branch point on the way to the fold.
    Branch { stage: usize, bulge_height: f64 },
}

/// Runs the solver at the design's A on `mesh` and one refinement finer. `observer`
/// sees the progress and returns `false` to cancel (then the error is
/// `Solver(Cancelled)`).
pub fn verify(
    design: &Design,
    s: &Surrogate,
    mesh: MeshSpec,
    mut observer: impl Observe<VerifyProgress>,
) -> Result<Verification, DesignError> {
    let cut = cutoff(design, s)?;
    let t = Instant::now();
    let geometry = Geometry::axisymmetric(cut.aspect_ratio)?;
    let slab = Slab::compressible(cut.compressibility)?;
    // The one error-bar rule (softfuse_solver::convergence::FoldWithError): verify quotes
    // the reference (finer) mesh's value with |C_h - C_h/2|.
    let pair = fold_with_error_observed(geometry, slab, mesh, |p: &PairProgress<'_>| {
        observer.observe(&match *p {
            PairProgress::Factorising { stage } => VerifyProgress::Factorising { stage },
            PairProgress::Branch { stage, point } => VerifyProgress::Branch {
                stage,
                bulge_height: point.bulge_height,
            },
        })
    })?;
    let (coarse, fine) = (&pair.fold, &pair.reference);
    let solver_c = fine.c_crit;
    let solver_c_error = pair.c_err;
    let sur = cut.critical_constant;
    let difference = sur.value - solver_c;
    Ok(Verification {
        aspect_ratio: cut.aspect_ratio,
        compressibility: cut.compressibility,
        solver_c,
        solver_c_error,
        surrogate_c: sur.value,
        surrogate_c_error: sur.error,
        difference,
        relative_difference: difference / solver_c,
        agrees: difference.abs() <= sur.error + solver_c_error,
        solver_critical_flux: solver_c * cut.flux_scale,
        solver_critical_flux_error: solver_c_error * cut.flux_scale,
        mesh: coarse.mesh.label.clone(),
        reference_mesh: fine.mesh.label.clone(),
        seconds: t.elapsed().as_secs_f64(),
    })
}

/// A time run of the design at a fixed overload: how fast it chokes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientCheck {
    /// `Q/Q_c` of the run (1.05 in `softfuse verify --transient`).
    pub flux_ratio: f64,
    /// The flux of the run (m^3/s): `flux_ratio` times the solver's Q_c on this mesh.
    pub flux: f64,
    /// Time to choke in the solver's unit `t* = 12 mu d^3/(G b^3)` and in seconds.
    pub choke_time_scaled: f64,
    pub choke_time: f64,
    pub time_scale: f64,
    /// The minimum gap (units of b) that counts as choked.
    pub min_gap_threshold: f64,
    pub steps: usize,
    pub mesh: String,
    pub seconds: f64,
}

/// Runs the time evolution of the design at `flux_ratio` times its critical flux (the
/// solver's, on `mesh`) from the undeformed cell, and reports the choke time.
pub fn transient_check(
    design: &Design,
    s: &Surrogate,
    mesh: MeshSpec,
    flux_ratio: f64,
) -> Result<TransientCheck, DesignError> {
    transient_check_observed(
        design,
        s,
        mesh,
        flux_ratio,
        softfuse_solver::observe::unobserved,
    )
}

/// [`transient_check`], showing every accepted step (time in t*, minimum gap in b, ...)
/// to `observer`, which returns `false` to cancel.
pub fn transient_check_observed(
    design: &Design,
    s: &Surrogate,
    mesh: MeshSpec,
    flux_ratio: f64,
    observer: impl Observe<Sample>,
) -> Result<TransientCheck, DesignError> {
    use softfuse_solver::transient::{TransientSettings, choke_time_observed};
    let cut = cutoff(design, s)?;
    let t = Instant::now();
    let problem = SteadyProblem::compressible(
        Geometry::axisymmetric(cut.aspect_ratio)?,
        Slab::compressible(cut.compressibility)?,
        mesh,
    )?;
    let fold = problem.fold()?;
    let settings = TransientSettings::default();
    let point = choke_time_observed(&problem, fold.f_crit, flux_ratio, settings, observer)?;
    let (choke, steps) = (point.choke_time, point.steps);
    let time_scale = design.time_scale();
    Ok(TransientCheck {
        flux_ratio,
        flux: flux_ratio * fold.c_crit * cut.flux_scale,
        choke_time_scaled: choke,
        choke_time: choke * time_scale,
        time_scale,
        min_gap_threshold: settings.choke_gap,
        steps,
        mesh: problem.mesh().label.clone(),
        seconds: t.elapsed().as_secs_f64(),
    })
}
