//! Verification of a design with the full solver: the fold at the design's aspect ratio
//! on the default and the fine mesh, against the surrogate's C(A).

use crate::calc::{Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
pub use softfuse_solver::MeshSpec;
use softfuse_solver::convergence::{PairProgress, fold_with_error};
pub use softfuse_solver::offcentre::estimate::EstimateStage;
pub use softfuse_solver::transient::Sample;
use softfuse_solver::{Geometry, Observe};
use softfuse_surrogate::Surrogates;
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
    /// The off-centre cell's error-bar run starting a stage (the requested mesh, twice
    /// the modes and rays, the finer mesh).
    OffCentre { stage: EstimateStage },
}

/// Runs the solver at the design's A on `mesh` and one refinement finer. `observer`
/// sees the progress and returns `false` to cancel (then the error is
/// `Solver(Cancelled)`).
pub fn verify(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
    mut observer: impl Observe<VerifyProgress>,
) -> Result<Verification, DesignError> {
    let cut = cutoff(design, s)?;
    let t = Instant::now();
    if design.inlet_offset > 0.0 {
        return verify_off_centre(design, &cut, mesh, observer, t);
    }
    let geometry = Geometry::axisymmetric(cut.aspect_ratio)?;
    let slab = design.slab.to_solver(design.modulus)?;
    // The one error-bar rule (softfuse_solver::convergence::FoldWithError).
    let pair = fold_with_error(geometry, slab, mesh, |p: &PairProgress<'_>| {
        observer.observe(&match *p {
            PairProgress::Factorising { stage } => VerifyProgress::Factorising { stage },
            PairProgress::Branch { stage, point } => VerifyProgress::Branch {
                stage,
                bulge_height: point.bulge_height,
            },
        })
    })?;
    // The quoted value: the finer mesh's with |C_h - C_h/2| (with the fallback to a
    // coarser reference, the requested mesh's with |C_h - C_2h|).
    let (quoted, solver_c_error, _) = pair.quoted();
    let solver_c = quoted.c_crit;
    let (coarse, fine) = (&pair.fold, &pair.reference);
    Ok(Verification::of(
        &cut,
        (solver_c, solver_c_error),
        (coarse.mesh.label.clone(), fine.mesh.label.clone()),
        t,
    ))
}

impl Verification {
    /// The solver's `C` with its bar (on `meshes`: requested, reference) against the
    /// surrogate's in `cut`, `t` the start of the solve.
    fn of(
        cut: &crate::calc::Cutoff,
        (solver_c, solver_c_error): (f64, f64),
        (mesh, reference_mesh): (String, String),
        t: Instant,
    ) -> Self {
        let sur = cut.critical_constant;
        let difference = sur.value - solver_c;
        Self {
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
            mesh,
            reference_mesh,
            seconds: t.elapsed().as_secs_f64(),
        }
    }
}

/// [`verify`] for an off-centre inlet: the non-axisymmetric solver's fold with its bar
/// (`softfuse_solver::offcentre::estimate`: the next finer mesh, plus the change to twice
/// the modes and rays; stages 1 to 3 in the progress) against the surrogate's
/// `C(A) C(A, eps)/C(A, 0)`.
fn verify_off_centre(
    design: &Design,
    cut: &crate::calc::Cutoff,
    mesh: MeshSpec,
    mut observer: impl Observe<VerifyProgress>,
    t: Instant,
) -> Result<Verification, DesignError> {
    use softfuse_solver::offcentre::AngularResolution;
    use softfuse_solver::offcentre::estimate::fold_with_error;
    let mut cancelled = false;
    let e = fold_with_error(
        cut.aspect_ratio,
        design.offset_ratio(),
        mesh,
        AngularResolution::DEFAULT,
        |stage| {
            cancelled |= !observer.observe(&VerifyProgress::OffCentre { stage });
        },
    )?;
    if cancelled {
        return Err(softfuse_solver::SolverError::Cancelled.into());
    }
    Ok(Verification::of(
        cut,
        (e.quoted.c_crit, e.c_err),
        (e.requested.mesh.clone(), e.quoted.mesh.clone()),
        t,
    ))
}

/// A time run of the design at an overload: how fast it chokes, with the error bar of
/// the solver's rule, against the time-current surrogate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientCheck {
    /// `Q/Q_c` of the run (the operating flux's when it chokes, else 1.05).
    pub flux_ratio: f64,
    /// The flux of the run (m^3/s): `flux_ratio` times the solver's Q_c on this mesh.
    pub flux: f64,
    /// Time to choke in the solver's unit `t* = 12 mu d^3/(G b^3)` and in seconds, with
    /// its error bar (`ChokeTimeWithError`: time step, mesh pair and closure threshold;
    /// None for a compressible slab, which is run once on the requested mesh).
    pub choke_time_scaled: f64,
    pub choke_time: f64,
    pub choke_time_error: Option<f64>,
    pub time_scale: f64,
    /// The surrogate's time to choke (s) and its band, when it answers for the design.
    pub surrogate_choke_time: Option<f64>,
    pub surrogate_choke_time_error: Option<f64>,
    /// Whether the two agree within their bars combined (when both exist).
    pub agrees: Option<bool>,
    /// The minimum gap (units of b) that counts as choked.
    pub min_gap_threshold: f64,
    pub steps: usize,
    pub mesh: String,
    /// The finer mesh of the error bar (None for a single run).
    pub reference_mesh: Option<String>,
    pub seconds: f64,
}

/// Runs the time evolution of the design at `flux_ratio` times its critical flux (the
/// solver's, on `mesh`) from the undeformed cell, and reports the choke time.
pub fn transient_check(
    design: &Design,
    s: &Surrogates,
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
/// to `observer`, which returns `false` to cancel. An incompressible slab gets the time to
/// choke with its error bar (four runs on `mesh` and the next finer one, by
/// `softfuse_solver::transient::choke_time_with_error`) and the comparison with the
/// surrogate; a compressible one a single run on `mesh`.
pub fn transient_check_observed(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
    flux_ratio: f64,
    mut observer: impl Observe<Sample>,
) -> Result<TransientCheck, DesignError> {
    use softfuse_solver::transient::{
        CHOKE_THRESHOLD, ChokeReference, ChokeStudy, TransientSettings, choke_time_observed,
        choke_time_with_error,
    };
    let cut = cutoff(design, s)?;
    let t = Instant::now();
    if design.inlet_offset > 0.0 {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: "the time runs (verify --transient) are of the centred cell; verify without --transient checks the off-centre cutoff".into(),
        });
    }
    let problem = crate::timerun::centred_problem(design, &cut, mesh)?;
    let fold = problem.fold()?;
    let time_scale = design.time_scale();
    let flux = flux_ratio * fold.c_crit * cut.flux_scale;
    if cut.compressibility > 0.0 {
        let settings = TransientSettings::default();
        let point = choke_time_observed(&problem, fold.f_crit, flux_ratio, settings, observer)?;
        return Ok(TransientCheck {
            flux_ratio,
            flux,
            choke_time_scaled: point.choke_time,
            choke_time: point.choke_time * time_scale,
            choke_time_error: None,
            time_scale,
            surrogate_choke_time: None,
            surrogate_choke_time_error: None,
            agrees: None,
            min_gap_threshold: settings.choke_gap,
            steps: point.steps,
            mesh: problem.mesh().label.clone(),
            reference_mesh: None,
            seconds: t.elapsed().as_secs_f64(),
        });
    }
    let reference = ChokeReference::of(&problem, mesh)?;
    let study = ChokeStudy::new(&problem, fold.f_crit, &reference);
    let e = choke_time_with_error(&study, flux_ratio, |p: &Sample| observer.observe(p))?;
    let surrogate = crate::calc::choke_time(design, &cut, flux_ratio, s).ok();
    let (solver, solver_err) = (e.choke_time * time_scale, e.error * time_scale);
    Ok(TransientCheck {
        flux_ratio,
        flux,
        choke_time_scaled: e.choke_time,
        choke_time: solver,
        choke_time_error: Some(solver_err),
        time_scale,
        surrogate_choke_time: surrogate.map(|c| c.seconds),
        surrogate_choke_time_error: surrogate.map(|c| c.error_seconds),
        agrees: surrogate.map(|c| (c.seconds - solver).abs() <= c.error_seconds + solver_err),
        min_gap_threshold: CHOKE_THRESHOLD,
        steps: e.steps,
        mesh: problem.mesh().label.clone(),
        reference_mesh: Some(reference.problem.mesh().label.clone()),
        seconds: t.elapsed().as_secs_f64(),
    })
}
