//! The design calculator's typed errors: every message is one line naming the input at
//! fault and what is accepted.

use softfuse_solver::SolverError;
use softfuse_surrogate::SurrogateError;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// A value the user typed cannot be used.
    #[error("{field}: `{given}`: {reason}")]
    Input {
        field: &'static str,
        given: String,
        reason: String,
    },
    /// A required input is absent.
    #[error("{field}: missing; give --{field} <value with unit> (or a --preset that sets it)")]
    Missing { field: &'static str },
    /// Two inputs contradict each other.
    #[error("{field}: {reason}")]
    Conflict { field: &'static str, reason: String },
    /// The design lies outside what the surrogate covers.
    #[error("{0}")]
    Surrogate(#[from] SurrogateError),
    /// The slab's compressibility leaves no cutoff, or one too close to vanishing.
    #[error("bulk-modulus: {0}")]
    Compressibility(#[from] softfuse_surrogate::compressibility::CompressibilityError),
    /// The inlet offset lies outside what the off-centre surrogate covers.
    #[error("inlet-offset: {0}")]
    OffCentre(#[from] softfuse_surrogate::offcentre::OffCentreError),
    /// The channel fuse lies outside its table, or does not fold there.
    #[error("channel: {0}")]
    Channel(#[from] softfuse_surrogate::channel::ChannelError),
    /// No design in the valid range reaches the target.
    #[error("{field}: no value gives Q_c = {target}: {reason}")]
    NoSolution {
        field: &'static str,
        target: String,
        reason: String,
    },
    /// The full solver failed while verifying.
    #[error("verify: {0}")]
    Solver(#[from] SolverError),
}

impl DesignError {
    /// Whether the fault is in the input (exit code 2) rather than in a computation.
    pub fn is_input(&self) -> bool {
        match self {
            DesignError::Solver(e) => e.is_input(),
            _ => true,
        }
    }
}
