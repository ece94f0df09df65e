//! The one error of a command: bad input, a computation that failed, a cancelled run, or
//! output that could not be written; each with the one-line message a front end shows.

use softfuse_design::DesignError;
use softfuse_solver::SolverError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// Bad input: a value, unit or combination the command refuses (the CLI's exit 2).
    #[error("{0}")]
    Input(String),
    /// A computation failed: a solver that did not converge, a budget (the CLI's exit 1).
    #[error("{0}")]
    Solver(String),
    /// The run's cancel token stopped it.
    #[error("cancelled")]
    Cancelled,
    /// A file or document could not be written.
    #[error("{0}")]
    Output(String),
}

impl AppError {
    /// Whether the input is at fault (the CLI's exit code 2).
    pub fn is_input(&self) -> bool {
        matches!(self, Self::Input(_))
    }
}

impl From<SolverError> for AppError {
    fn from(e: SolverError) -> Self {
        if e.is_input() {
            Self::Input(e.to_string())
        } else {
            Self::Solver(e.to_string())
        }
    }
}

impl From<DesignError> for AppError {
    fn from(e: DesignError) -> Self {
        if e.is_input() {
            Self::Input(e.to_string())
        } else {
            Self::Solver(e.to_string())
        }
    }
}

impl From<std::io::Error> for AppError {
    fn from(e: std::io::Error) -> Self {
        Self::Output(e.to_string())
    }
}
