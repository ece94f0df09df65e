//! The time–current table: the time to choke `t_choke/t*` over the slab aspect ratio and
//! the overload `Q/Q_c` (`choke_time.csv`, `choke_time.meta.json`).
//!
//! Owns the (A, Q/Q_c) grid. Every number is a solver result with the error bar of
//! [`softfuse_solver::transient::ChokeTimeWithError`]: three runs on the requested mesh
//! (tolerances 1e-4, 1e-5, 1e-6) and one on the next finer mesh (the table mesh) per
//! point. One job per A: both meshes are factorised once and serve every overload.

use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, ChokeRow, ColumnDocs, Provenance, TableRow};
use softfuse_solver::transient::{
    CHOKE_THRESHOLD, ChokeReference, ChokeStudy, ESTIMATE_TOLERANCE, choke_time_with_error,
};
use softfuse_solver::{Geometry, MeshSpec, Observe, SteadyProblem};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The time–current table stops at this A: a run's cost grows like the cube of the
/// surface nodes (dense Newton solves), and the table mesh at A = 100 already takes about
/// 25 s for the four runs of one overload.
pub const CHOKE_MAX_ASPECT: f64 = 100.0;

/// Aspect ratios of the time–current table: those of `critical_constant.csv` up to
/// [`CHOKE_MAX_ASPECT`], and the 2D boundary layer (`inf`).
pub fn choke_aspects() -> Vec<f64> {
    crate::critical::TABLE_ASPECTS
        .iter()
        .copied()
        .filter(|a| *a <= CHOKE_MAX_ASPECT)
        .chain([f64::INFINITY])
        .collect()
}

/// Overloads `Q/Q_c` tabulated at every A: from 1.001 (the slow passage past the ghost of
/// the fold computed, not extrapolated) to 20 (a short circuit; the large-overload law
/// `t ~ (Q/Q_c*)^(-3/2)` is not exact below it, within 10 % at 5 Q_c).
pub const CHOKE_RATIOS: &[f64] = &[
    1.001, 1.002, 1.005, 1.01, 1.02, 1.03, 1.05, 1.075, 1.1, 1.15, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5,
    3.0, 4.0, 5.0, 7.0, 10.0, 14.0, 20.0,
];

/// The time–current run: the requested mesh (the table holds one refinement beyond).
#[derive(Debug, Clone)]
pub struct ChokeRun {
    pub mesh: MeshSpec,
    pub aspects: Vec<f64>,
    pub ratios: Vec<f64>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct ChokeTables {
    /// Sorted by A (the 2D limit last), then by `Q/Q_c`.
    pub rows: Vec<ChokeRow>,
    pub meta: ChokeMeta,
}

/// `choke_time.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ChokeMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    pub file: &'static str,
    pub choke_threshold: f64,
    pub tolerance: f64,
    pub bdf_order: usize,
    pub t_err_method: &'static str,
    pub t_err_max_relative: f64,
    pub aspects: Vec<f64>,
    pub ratios: Vec<f64>,
    pub rows: usize,
    pub columns: ColumnDocs,
    /// Grid points left out because a run did not choke: close to the rating at small A
    /// the steady branch turns back up after its fold (an S-shaped branch whose upper part
    /// reaches above Q_c on some meshes), and the run settles in a nearly closed state.
    pub not_choked: Vec<NotChoked>,
}

/// A grid point whose run did not choke, and what it did.
#[derive(Debug, Clone, Serialize)]
pub struct NotChoked {
    pub aspect: f64,
    pub flux_ratio: f64,
    pub reason: String,
}

impl ChokeRun {
    /// The table `data/` holds: [`choke_aspects`] by [`CHOKE_RATIOS`] on `mesh`.
    pub fn new(mesh: MeshSpec) -> Self {
        Self {
            mesh,
            aspects: choke_aspects(),
            ratios: CHOKE_RATIOS.to_vec(),
        }
    }

    /// The rows of one A, and the overloads at which a run did not choke (on either
    /// mesh) with what it did instead.
    fn rows_at(
        &self,
        aspect: f64,
    ) -> Result<(Vec<ChokeRow>, Vec<NotChoked>), softfuse_solver::SolverError> {
        let geometry = Geometry::of_aspect(aspect)?;
        let requested = SteadyProblem::new(geometry, self.mesh)?;
        let requested_flux = requested.fold()?.f_crit;
        let reference = ChokeReference::of(&requested, self.mesh)?;
        let study = ChokeStudy::new(&requested, requested_flux, &reference);
        let (mut rows, mut not_choked) = (Vec::new(), Vec::new());
        for &ratio in &self.ratios {
            let e = match choke_time_with_error(&study, ratio, softfuse_solver::observe::unobserved)
            {
                Ok(e) => e,
                Err(softfuse_solver::SolverError::NotChoked { reason }) => {
                    not_choked.push(NotChoked {
                        aspect,
                        flux_ratio: ratio,
                        reason,
                    });
                    continue;
                }
                Err(e) => return Err(e),
            };
            rows.push(ChokeRow {
                aspect,
                flux_ratio: ratio,
                c_crit: reference.fold.c_crit,
                t_choke: e.choke_time,
                t_err: e.error,
                t_err_time: e.time_error,
                t_err_mesh: e.mesh_error,
                t_err_threshold: e.threshold_error,
                t_gap_1e2: e.time_at_gap_1e2,
                t_gap_0: e.time_at_zero_gap,
            });
        }
        Ok((rows, not_choked))
    }

    /// Runs every A on the current rayon pool, the most expensive first; `observer` sees
    /// each finished A and returns `false` to cancel.
    pub fn run(
        &self,
        observer: impl Observe<Progress> + Send,
    ) -> Result<ChokeTables, TableRunError> {
        let commit = crate::git_commit();
        let start = Instant::now();
        let reporter = Reporter::new(observer, self.aspects.len(), start);
        let mut order = self.aspects.clone();
        // The 2D layer costs about as much as A = 8.57; large A costs most.
        order.sort_by(|a, b| {
            let key = |a: f64| if a.is_infinite() { 8.57 } else { a };
            key(*b).total_cmp(&key(*a))
        });
        let per_aspect: Vec<(Vec<ChokeRow>, Vec<NotChoked>)> = order
            .iter()
            .par_bridge()
            .map(|&a| -> Result<(Vec<ChokeRow>, Vec<NotChoked>), TableRunError> {
                let t = Instant::now();
                let (rows, not_choked) =
                    self.rows_at(a).map_err(|source| TableRunError::Solver {
                        job: format!("choke times at A = {a}"),
                        source,
                    })?;
                let worst = rows.iter().map(|r| r.t_err / r.t_choke).fold(0.0, f64::max);
                let settled = if not_choked.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; no choke at Q/Q_c = {:?}",
                        not_choked.iter().map(|n| n.flux_ratio).collect::<Vec<_>>()
                    )
                };
                reporter.finished(
                    format!(
                        "choke  A = {a:<6} {} overloads, largest relative error {worst:.1e}{settled}",
                        rows.len()
                    ),
                    t,
                )?;
                Ok((rows, not_choked))
            })
            .collect::<Result<_, _>>()?;
        let (mut rows, mut not_choked): (Vec<ChokeRow>, Vec<NotChoked>) = (Vec::new(), Vec::new());
        for (r, n) in per_aspect {
            rows.extend(r);
            not_choked.extend(n);
        }
        not_choked.sort_by(|a, b| {
            a.aspect
                .total_cmp(&b.aspect)
                .then(a.flux_ratio.total_cmp(&b.flux_ratio))
        });
        rows.sort_by(|a, b| {
            a.aspect
                .total_cmp(&b.aspect)
                .then(a.flux_ratio.total_cmp(&b.flux_ratio))
        });
        let meta = ChokeMeta {
            generated_by: "softfuse table",
            provenance: provenance("--choke ", commit, start, self.mesh),
            file: "choke_time.csv",
            choke_threshold: CHOKE_THRESHOLD,
            tolerance: ESTIMATE_TOLERANCE,
            bdf_order: softfuse_solver::transient::DEFAULT_ORDER,
            t_err_method: "t_err_time (Richardson over tolerances 1e-4, 1e-5, 1e-6 on the error mesh, plus a tenth of its correction) + t_err_mesh (|t_h/2 - t_h| at 1e-5; a bound for any order >= 1) + t_err_threshold (|t(0) - t(1e-3 b)|); checked against converged values at A = 8.57 and 2D, 1.02 to 5 Q_c (README)",
            t_err_max_relative: rows.iter().map(|r| r.t_err / r.t_choke).fold(0.0, f64::max),
            aspects: self.aspects.clone(),
            ratios: self.ratios.clone(),
            rows: rows.len(),
            columns: ColumnDocs(ChokeRow::COLUMNS),
            not_choked,
        };
        Ok(ChokeTables { rows, meta })
    }
}

impl ChokeTables {
    /// Writes both files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "choke_time.csv", &table::write(&self.rows)?)?,
            write_file(dir, "choke_time.meta.json", &json_text(&self.meta)?)?,
        ])
    }
}
