//! softfuse-tests: end-to-end checks across crates (paper reproduction; later the table
//! against the solver). The tests live in `tests/`; this library is intentionally empty.
