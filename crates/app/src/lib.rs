//! softfuse's commands as a library. Each command is a request type (its inputs and
//! options as data: [`requests`], [`inputs`]) and a function that runs it with a [`Run`]
//! (its progress and cancel token) and returns a `Serialize` output, whose serialisation
//! is the command's JSON document. The CLI parses its arguments into requests (the `cli`
//! feature derives `clap::Args` on them) and renders the outputs; the Python module
//! deserialises requests from keyword arguments ([`call`]); the TUI runs the same design
//! functions. No physics here: the design crate and the solver do the work.

pub mod branch;
pub mod call;
pub mod channel;
pub mod design;
pub mod design_text;
mod error;
pub mod figure_file;
pub mod figures;
pub mod fold;
pub mod inputs;
pub mod law;
pub mod profile;
mod report_md;
pub mod requests;
mod run;
pub mod time;

pub use error::AppError;
pub use run::{Cancel, Progress, Run, RunOptions, Silent, fold_message, run_budget};
pub use softfuse_solver::budget::{Budget, return_large_blocks_to_the_system};
