//! softfuse-data: the data the tool ships. Owns the schema of every file in `data/`
//! ([`table`]: one row struct per solver table, the validating reader and the writer that
//! `softfuse-table` regenerates them with; [`materials`]: the named elastomers and
//! fluids), the files themselves ([`files`], embedded at compile time), and [`check`],
//! which the build script runs on every file of `data/` (a malformed or unknown file
//! fails the build, naming file, line and column), so the embedded texts always parse.
//! Fitting lives in softfuse-fit, evaluation in softfuse-surrogate.

pub mod check;
pub mod files;
pub mod materials;
pub mod table;

#[cfg(test)]
mod tests;
