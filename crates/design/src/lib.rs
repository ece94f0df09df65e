//! softfuse-design: sizing a soft fluidic fuse.
//!
//! Owns SI quantities and unit parsing ([`units`]), Eq. 5 of the paper forward and
//! backward with sensitivities ([`calc`]), worst-case tolerances ([`tolerance`]), the validity checks
//! of its assumptions ([`checks`]), the paper's devices and named materials
//! ([`materials`]), the query both front ends evaluate and its report schema
//! ([`query`]), verification with the full solver ([`verify`]) and time runs in the
//! designer's units ([`timerun`]). No terminal code:
//! the CLI and the TUI only collect inputs and present [`query::DesignReport`]s.

pub mod calc;
pub mod checks;
pub mod error;
pub mod fluids;
pub mod materials;
mod offset;
pub mod profile;
pub mod query;
pub mod report;
pub mod sampling;
pub mod series;
pub mod sweep;
pub mod timerun;
pub mod tolerance;
pub mod units;
pub mod verify;

pub use calc::{Cutoff, Design, Param};
pub use error::DesignError;
pub use query::{DesignReport, Evaluation, Query, evaluate};
/// The surrogate the calculator evaluates (re-exported so front ends need only this crate).
pub use softfuse_surrogate as surrogate;
