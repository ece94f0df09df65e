//! The trip tables of a compressible slab: its throttled steady states above the cutoff
//! (`trip.csv`), its fold and reset (`trip_reset.csv`), and `trip.meta.json`.
//!
//! Owns the `(A, kappa/kappa*, Q/Q_c)` grid. Each `(A, kappa)` is one
//! [`softfuse_solver::trip::trip_branch`] on the table mesh (one refinement beyond the
//! requested one) and one on the requested mesh, which gives the error bars:
//! `|table - error mesh|` for the gaps and the reset ratio, the largest relative
//! difference over the ports for the pressures. `kappa*(A)` comes from
//! `critical_compressibility.csv`, so the grid is the compressible surrogate's. The
//! closure meshes (rim corner graded four times as densely) are the ones to use: on the
//! plain meshes the throttled neck falls between nodes (`docs/measurements.md`).
//! Overloads that a branch does not reach on both meshes (the gap too nearly closed)
//! are left out and listed in the metadata.

use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, ColumnDocs, CuspRow, Provenance, ResetRow, TableRow, TripRow};
use softfuse_solver::trip::{BranchState, TripBranch, trip_branch};
use softfuse_solver::{Geometry, MeshSpec, Observe, Slab, SteadyProblem};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Fractions of `kappa*(A)` tabulated.
pub const KAPPA_FRACTIONS: &[f64] = &[0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9];

/// Overloads `Q/Q_c` tabulated.
pub const FLUX_RATIOS: &[f64] = &[1.01, 1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0];

/// The trip run: the requested (error) mesh; the tables hold one refinement beyond.
#[derive(Debug, Clone, Copy)]
pub struct TripRun {
    pub mesh: MeshSpec,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct TripTables {
    /// Sorted by A, then kappa, then Q/Q_c.
    pub states: Vec<TripRow>,
    /// Sorted by A, then kappa.
    pub resets: Vec<ResetRow>,
    pub meta: TripMeta,
}

/// `trip.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct TripMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    pub kappa_fractions: &'static [f64],
    pub flux_ratios: &'static [f64],
    pub ports: &'static [f64],
    pub columns: ColumnDocs,
    pub rows: usize,
    /// `(A, kappa/kappa*, Q/Q_c)` left out: not reached on both meshes.
    pub unreached: Vec<(f64, f64, f64)>,
    pub reset: ResetMeta,
}

#[derive(Debug, Clone, Serialize)]
pub struct ResetMeta {
    pub file: &'static str,
    pub columns: ColumnDocs,
    pub rows: usize,
}

/// The largest relative difference of two states' pressures over the ports.
pub(crate) fn pressure_err(a: &BranchState, b: &BranchState) -> f64 {
    a.pressure_per_flux
        .iter()
        .zip(&b.pressure_per_flux)
        .fold(0.0, |m, (x, y)| m.max((x / y - 1.0).abs()))
}

/// A state's pressures per unit flux at the eight ports, as the rows hold them.
pub(crate) fn pressures(s: &BranchState) -> [f64; 8] {
    let mut out = [f64::NAN; 8];
    for (o, v) in out.iter_mut().zip(&s.pressure_per_flux) {
        *o = *v;
    }
    out
}

impl TripRun {
    /// Runs both tables on the current rayon pool.
    pub fn run(
        &self,
        observer: impl Observe<Progress> + Send,
    ) -> Result<TripTables, TableRunError> {
        let commit = crate::git_commit();
        let start = Instant::now();
        let reference = self.mesh.refined(1);
        let cusps: Vec<CuspRow> = table::read(
            "critical_compressibility.csv",
            softfuse_data::files::CRITICAL_COMPRESSIBILITY_CSV,
        )?;
        let mut jobs: Vec<(f64, f64, f64)> = Vec::new();
        for c in &cusps {
            for &f in KAPPA_FRACTIONS {
                jobs.push((c.aspect, f, f * c.kappa_star));
            }
        }
        // Largest A first: the longest jobs start early.
        jobs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let reporter = Reporter::new(observer, jobs.len(), start);
        let done: Vec<(f64, f64, f64, TripBranch, TripBranch)> = jobs
            .par_iter()
            .map(|&(a, f, k)| -> Result<_, TableRunError> {
                let t = Instant::now();
                let job = |source| TableRunError::Solver {
                    job: format!("trip at A = {a}, kappa = {k:.4e} ({f} kappa*)"),
                    source,
                };
                let branch = |mesh| -> Result<TripBranch, TableRunError> {
                    let problem = SteadyProblem::compressible(
                        Geometry::axisymmetric(a)?,
                        Slab::compressible(k)?,
                        mesh,
                    )
                    .map_err(job)?;
                    trip_branch(&problem, FLUX_RATIOS).map_err(job)
                };
                let fine = branch(reference)?;
                let coarse = branch(self.mesh)?;
                reporter.finished(
                    format!(
                        "trip A = {a:<5} kappa = {k:.3e} reset {:.6} ({} of {} overloads)",
                        fine.reset_ratio(),
                        fine.throttled.len(),
                        FLUX_RATIOS.len()
                    ),
                    t,
                )?;
                Ok((a, f, k, fine, coarse))
            })
            .collect::<Result<_, _>>()?;
        let (mut states, mut resets, mut unreached) = (Vec::new(), Vec::new(), Vec::new());
        for (a, f, k, fine, coarse) in &done {
            resets.push(
                ResetRow {
                    aspect: *a,
                    kappa_fraction: *f,
                    kappa: *k,
                    c_crit: fine.fold.flux / a,
                    reset_ratio: fine.reset_ratio(),
                    reset_err: (fine.reset_ratio() - coarse.reset_ratio()).abs(),
                    fold_min_gap: fine.fold.min_gap,
                    reset_min_gap: fine.reset.min_gap,
                    pressure_err: pressure_err(&fine.fold, &coarse.fold),
                    ..Default::default()
                }
                .with_pressures(pressures(&fine.fold)),
            );
            for &ratio in FLUX_RATIOS {
                let at =
                    |t: &TripBranch| t.throttled.iter().find(|s| s.flux_ratio == ratio).cloned();
                let (Some(s), Some(e)) = (at(fine), at(coarse)) else {
                    unreached.push((*a, *f, ratio));
                    continue;
                };
                states.push(
                    TripRow {
                        aspect: *a,
                        kappa_fraction: *f,
                        kappa: *k,
                        flux_ratio: ratio,
                        min_gap: s.min_gap,
                        min_gap_err: (s.min_gap - e.min_gap).abs(),
                        neck: s.distance_from_rim,
                        central_gap: s.central_gap,
                        pressure_err: pressure_err(&s, &e),
                        ..Default::default()
                    }
                    .with_pressures(pressures(&s)),
                );
            }
        }
        let order = |a: &(f64, f64, f64), b: &(f64, f64, f64)| {
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.total_cmp(&b.2))
        };
        states.sort_by(|x, y| {
            order(
                &(x.aspect, x.kappa_fraction, x.flux_ratio),
                &(y.aspect, y.kappa_fraction, y.flux_ratio),
            )
        });
        resets.sort_by(|x, y| {
            order(
                &(x.aspect, x.kappa_fraction, 0.0),
                &(y.aspect, y.kappa_fraction, 0.0),
            )
        });
        unreached.sort_by(order);
        let meta = TripMeta {
            generated_by: "softfuse table --trip",
            provenance: provenance("--trip ", commit, start, self.mesh),
            kappa_fractions: KAPPA_FRACTIONS,
            flux_ratios: FLUX_RATIOS,
            ports: &table::TRIP_PORTS,
            columns: ColumnDocs(TripRow::COLUMNS),
            rows: states.len(),
            unreached,
            reset: ResetMeta {
                file: "trip_reset.csv",
                columns: ColumnDocs(ResetRow::COLUMNS),
                rows: resets.len(),
            },
        };
        Ok(TripTables {
            states,
            resets,
            meta,
        })
    }
}

impl TripTables {
    /// Writes the three files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "trip.csv", &table::write(&self.states)?)?,
            write_file(dir, "trip_reset.csv", &table::write(&self.resets)?)?,
            write_file(dir, "trip.meta.json", &json_text(&self.meta)?)?,
        ])
    }
}
