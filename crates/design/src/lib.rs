//! softfuse-design: sizing a soft fluidic fuse.
//!
//! Owns SI quantities and unit parsing ([`units`]), Eq. 5 of the paper forward and
//! backward with sensitivities ([`calc`]; the off-centre inlet's factor in the private
//! `offset`), worst-case and sampled tolerances ([`tolerance`], [`sampling`]), sweeps
//! ([`sweep`]), the validity checks of its assumptions ([`checks`]), the paper's devices
//! and named materials ([`materials`]) and fluids ([`fluids`]), the query both front ends
//! evaluate ([`query`]: `parse_inputs`, `evaluate`) and its one report schema
//! ([`report`]), the curves a front end draws ([`series`]), verification with the full
//! solver ([`verify`]), the steady deflection profile ([`profile`]) and time runs in the
//! designer's units ([`timerun`]), and the channel fuse's cutoff and scales
//! ([`channel`]), its sizing ([`channel_size`]) and worst case ([`channel_tolerance`]). No terminal code: the CLI, the TUI
//! and the Python package only collect inputs and present [`DesignReport`]s.

pub mod calc;
pub mod channel;
pub mod channel_size;
pub mod channel_tolerance;
pub mod checks;
mod choke_time;
mod compressible;
pub mod error;
pub mod fluids;
pub mod law;
pub mod materials;
mod offset;
pub mod profile;
pub mod query;
pub mod report;
pub mod report_view;
pub mod sampling;
pub mod series;
mod slab_input;
pub mod sweep;
pub mod timerun;
pub mod tolerance;
pub mod trip;
pub mod units;
pub mod verify;

pub use calc::{Cutoff, Design, Param};
pub use error::DesignError;
pub use query::{DesignReport, Evaluation, Query, evaluate};
/// The surrogate the calculator evaluates (re-exported so front ends need only this crate).
pub use softfuse_surrogate as surrogate;
