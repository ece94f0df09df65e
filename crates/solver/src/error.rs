//! Typed errors of the solver: bad parameters, failed factorisations, failed Newton
//! iterations and branches that never fold. Every message names what went wrong and where.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolverError {
    #[error("invalid {name} = {}: expected {accepted}", short(*value))]
    InvalidParameter {
        name: &'static str,
        value: f64,
        accepted: String,
    },

    #[error("invalid {name} '{given}': expected {accepted}")]
    Unparsable {
        name: &'static str,
        given: String,
        accepted: String,
    },

    #[error("invalid mesh '{given}': expected {accepted}")]
    InvalidMesh { given: String, accepted: String },

    #[error("factorisation of the slab operator failed: {0}")]
    Factorisation(String),

    #[error(
        "Newton iteration did not converge {context}: residual {residual:.3e} after {iterations} iterations"
    )]
    NewtonFailed {
        context: String,
        residual: f64,
        iterations: usize,
    },

    #[error(
        "continuation stalled at bulge height {bulge_height:.4} (F = {flux:.6}): step fell below {min_step:.1e}"
    )]
    ContinuationStalled {
        bulge_height: f64,
        flux: f64,
        min_step: f64,
    },

    #[error(
        "the steady branch did not fold before bulge height {bulge_height:.4} (F = {flux:.6}, still increasing)"
    )]
    NoFold { bulge_height: f64, flux: f64 },

    /// A steady state asked for above the fold, where the cell chokes.
    #[error(
        "no steady state at F = {flux:.6}: above the fold F_c = {fold:.6} (C = {c_crit:.6}), the cell chokes"
    )]
    AboveFold { flux: f64, fold: f64, c_crit: f64 },

    #[error("the gap closed (minimum gap {min_gap:.3e}) {context}")]
    GapClosed { context: String, min_gap: f64 },
    #[error("cancelled by the caller")]
    Cancelled,
    /// A solve estimated beyond the budget ([`crate::budget`]): `what` is `memory` or
    /// `time`, `message` says the mesh, the estimate, the limit and the remedy.
    #[error("{message}")]
    OverBudget { what: &'static str, message: String },
    /// No throttled steady state above the cutoff (an incompressible slab, a branch that
    /// turns back or closes first).
    #[error("no throttled state: {reason}")]
    NoThrottledState { reason: String },
    #[error("the run above the cutoff did not choke: {reason}")]
    NotChoked { reason: String },
    /// The channel's branch folds at every compressibility the solver takes.
    #[error(
        "the channel's branch still folds at G/K = {kappa}, the largest compressibility the solver takes: its kappa* lies above it"
    )]
    FoldsThroughout { kappa: f64 },
    #[error(
        "time step failed at t = {time:.6e} (step {step}, minimum gap {min_gap:.3e}): {reason}; the step size fell below {min_step:.1e}"
    )]
    TimeStepFailed {
        time: f64,
        step: usize,
        min_gap: f64,
        min_step: f64,
        reason: String,
    },
}

/// A value for a one-line message: as written when it is of ordinary size, in scientific
/// notation with five figures when it is huge or tiny (no 300-digit numbers).
/// A text as messages quote it: control characters (newlines, escapes) dropped, at most
/// 40 characters, so an error stays one harmless line.
pub fn sanitised(text: &str) -> String {
    let clean: String = text.chars().filter(|c| !c.is_control()).collect();
    if clean.chars().count() > 40 {
        clean.chars().take(39).chain(['…']).collect()
    } else {
        clean
    }
}

fn short(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:.4e}")
    } else {
        format!("{v}")
    }
}

impl SolverError {
    /// Whether the fault lies in what the caller asked for (a parameter out of range, an
    /// unparsable value, a mesh too coarse or too large) rather than in a computation.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            SolverError::InvalidParameter { .. }
                | SolverError::InvalidMesh { .. }
                | SolverError::Unparsable { .. }
                | SolverError::OverBudget { .. }
        )
    }
}
