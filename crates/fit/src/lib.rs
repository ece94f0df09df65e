//! softfuse-fit: what the surrogate and its build script share.
//!
//! * [`table`]: the schema of `data/critical_constant.csv` and `data/branches.csv` and
//!   their validating parser (errors name file, line and column);
//! * [`fit`]: the series models the surrogate evaluates (Chebyshev series in
//!   `t = 1/(A + k)`, the operating-point tensor series) and, with the `fit` feature, their
//!   least-squares fits by linfa with selection by leave-one-out.
//!
//! The surrogate depends on this crate without `fit` (evaluation only) and builds with it
//! (its build script fits the embedded models), so front ends carry linfa only when they
//! refit at run time (the surrogate's `refit` feature).

pub mod fit;
pub mod table;
