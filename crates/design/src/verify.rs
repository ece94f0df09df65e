//! Verification of a design with the full solver: the fold at the design's aspect ratio
//! on the default and the fine mesh, against the surrogate's C(A).

use crate::calc::{Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
pub use softfuse_solver::MeshSpec;
use softfuse_solver::{Geometry, SolverError, SteadyProblem};
use softfuse_surrogate::Surrogate;
use std::time::Instant;

/// What the solver found and how it compares.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    pub aspect_ratio: f64,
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
    mut observer: impl FnMut(VerifyProgress) -> bool,
) -> Result<Verification, DesignError> {
    let cut = cutoff(design, s)?;
    let t = Instant::now();
    let geometry = Geometry::axisymmetric(cut.aspect_ratio)?;
    let mut folds = Vec::new();
    for (stage, spec) in [(1, mesh), (2, mesh.refined(1))] {
        if !observer(VerifyProgress::Factorising { stage }) {
            return Err(SolverError::Cancelled.into());
        }
        let problem = SteadyProblem::new(geometry, spec)?;
        let fold = problem.fold_observed(|p| {
            observer(VerifyProgress::Branch {
                stage,
                bulge_height: p.bulge_height,
            })
        })?;
        folds.push(fold);
    }
    let (coarse, fine) = (&folds[0], &folds[1]);
    let solver_c = fine.c_crit;
    let solver_c_error = (coarse.c_crit - fine.c_crit).abs();
    let sur = cut.critical_constant;
    let difference = sur.value - solver_c;
    Ok(Verification {
        aspect_ratio: cut.aspect_ratio,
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
