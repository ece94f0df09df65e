//! softfuse-tests: end-to-end checks across crates, in `tests/`: the source paper's claims
//! reproduced by the solver (`paper.rs`), the committed table in `data/` against fresh
//! solves (`table.rs`), and the error bars that `fold`, `verify` and the table quote
//! against three-mesh Richardson values (`error_bars.rs`). The CLI's end-to-end runs live
//! in `crates/cli/tests`, where Cargo provides the `softfuse` binary. This library is
//! intentionally empty.
