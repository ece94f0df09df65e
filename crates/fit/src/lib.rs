//! softfuse-fit: what the surrogate and its build script share.
//!
//! * [`table`]: the schema of every CSV file in `data/` (one row struct per file) and the
//!   validating reader and writer (errors name file, line and column);
//! * [`fit`]: the series models the surrogate evaluates (Chebyshev series in
//!   `t = 1/(A + k)`, the operating-point tensor series, the time-to-choke model) and,
//!   with the `fit` feature, their least-squares fits by linfa with selection by
//!   leave-one-out.
//!
//! The surrogate depends on this crate without `fit` (evaluation only) and builds with it
//! (its build script fits the embedded models), so front ends carry linfa only when they
//! refit at run time (the surrogate's `refit` feature).

pub mod fit;
pub mod table;
