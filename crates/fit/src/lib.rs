//! softfuse-fit: the surrogate's models and their fits, shared by the surrogate and its
//! build script.
//!
//! * [`fit`]: the series models the surrogate evaluates (Chebyshev series in
//!   `t = 1/(A + k)`, the operating-point tensor series, the time-to-choke model) and,
//!   with the `fit` feature, their least-squares fits by linfa with selection by
//!   leave-one-out, to the rows of softfuse-data's tables.
//!
//! The surrogate depends on this crate without `fit` (evaluation only) and builds with it
//! (its build script fits the embedded models), so front ends carry linfa only when they
//! refit at run time (the surrogate's `refit` feature) or regenerate the tables.

pub mod fit;
