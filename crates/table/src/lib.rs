//! softfuse-table: the offline pipeline behind `data/`.
//!
//! * [`critical`]: the critical constant `C(A)` with its error bar over the tabulated
//!   aspect ratios, and the steady branches (`critical_constant.csv`, `branches.csv`);
//! * [`compressible`]: the shift of `C` with the slab's compressibility and `kappa*(A)`
//!   (`compressibility.csv`, `critical_compressibility.csv`);
//! * provenance (the source commit, the UTC date) and the files' metadata.
//!
//! Every number is a solver result, with the solver's one error-bar rule
//! (`softfuse_solver::convergence::FoldWithError`). The rows are the schema of
//! `softfuse_fit::table`, written with the csv crate, so the surrogate reads exactly what
//! is written here. The work runs on the caller's rayon pool (the CLI's `--threads`); the
//! solves inside the jobs share it. Progress goes to an observer
//! (`softfuse_solver::Observe<Progress>`); this crate prints nothing.

pub mod compressible;
pub mod critical;

use std::path::{Path, PathBuf};

/// Why a table run failed.
#[derive(Debug, thiserror::Error)]
pub enum TableRunError {
    #[error("{job}: {source}")]
    Solver {
        job: String,
        #[source]
        source: softfuse_solver::SolverError,
    },
    #[error(transparent)]
    Setup(#[from] softfuse_solver::SolverError),
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Schema(#[from] softfuse_fit::table::TableError),
    #[error("metadata: {0}")]
    Meta(#[from] serde_json::Error),
    #[error("cancelled")]
    Cancelled,
}

/// One finished job of a run, for progress displays.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Jobs done so far (this one included) and in all.
    pub done: usize,
    pub total: usize,
    /// What the job found, on one line.
    pub summary: String,
    /// Seconds this job took, and since the run started.
    pub seconds: f64,
    pub elapsed: f64,
}

/// The source state: `git rev-parse HEAD`, with `-dirty` when tracked files changed; read
/// before a run writes into `data/` (which would make the checkout look dirty).
pub fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let mut commit = String::from_utf8(out.stdout).ok()?.trim().to_string();
    let dirty = std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .ok()
        .is_some_and(|o| !o.stdout.is_empty());
    if dirty {
        commit.push_str("-dirty");
    }
    Some(commit)
}

/// The current UTC time, ISO 8601 to the second (`2026-12-15T16:54:31Z`).
pub fn utc_now() -> String {
    let format =
        time::macros::format_description!("[year]-[month]-[day]T[hour]:[minute]:[second]Z");
    time::OffsetDateTime::now_utc()
        .format(&format)
        .unwrap_or_else(|_| "unknown".into())
}

/// Writes `text` to `dir/name`, creating `dir`.
fn write_file(dir: &Path, name: &str, text: &str) -> Result<PathBuf, TableRunError> {
    let path = dir.join(name);
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&path, text))
        .map_err(|source| TableRunError::Write {
            path: path.clone(),
            source,
        })?;
    Ok(path)
}

/// Pretty JSON with a final newline, as the metadata files are written.
fn json_text<T: serde::Serialize>(value: &T) -> Result<String, TableRunError> {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_date_is_iso_8601_utc_to_the_second() {
        let d = super::utc_now();
        assert_eq!(d.len(), 20, "{d}");
        let b = d.as_bytes();
        assert!(
            b[4] == b'-' && b[7] == b'-' && b[10] == b'T' && b[19] == b'Z',
            "{d}"
        );
        let year: i32 = d[..4].parse().unwrap();
        assert!(year >= 2024, "{d}");
    }
}
