//! The compressible-slab tables: the shift of the critical constant with the slab's
//! compressibility (`compressibility.csv`), where the fold disappears
//! (`critical_compressibility.csv`), and `compressibility.meta.json`.
//!
//! Owns the (A, kappa) grid. Every number is a solver result:
//!
//! * `delta = C(A, kappa)/C(A, 0) - 1` on the reference mesh (one refinement beyond the
//!   requested one, `fine` for the default), with `C(A, 0)` on the same mesh, and as its
//!   error bar `|delta_h/2 - delta_h|` (the difference to the requested mesh; the same
//!   rule as the incompressible table's `c_err`);
//! * `kappa*(A)` by [`softfuse_solver::compressibility::critical_compressibility`] on both
//!   meshes, the reference value tabulated with `|kappa*_h/2 - kappa*_h|` as its error.
//!
//! The kappa grid stops below `0.97 kappa*` of either mesh: closer to the cusp the fold
//! and the minimum after it merge and the fold is no longer a robust number.

use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, ColumnDocs, CuspRow, Provenance, ShiftRow, TableRow};
use softfuse_solver::compressibility::critical_compressibility;
use softfuse_solver::convergence::fold_with_error;
use softfuse_solver::{FoldResult, Geometry, MeshSpec, Observe, Slab};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Aspect ratios of the compressible table (the shift hardly depends on A above ~4).
pub const COMPRESSIBLE_ASPECTS: &[f64] = &[
    1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.57, 12.0, 15.0, 20.0, 30.0, 50.0,
];

/// Compressibilities `kappa = G/K` tabulated (those below `0.97 kappa*(A)`).
pub const COMPRESSIBLE_KAPPAS: &[f64] = &[
    1e-6, 3e-6, 1e-5, 2e-5, 3e-5, 5e-5, 7e-5, 1e-4, 1.25e-4, 1.5e-4, 1.75e-4, 2e-4, 2.25e-4,
    2.5e-4, 2.75e-4, 3e-4, 3.2e-4, 3.4e-4, 3.6e-4,
];

/// Fraction of `kappa*` (the smaller of the two meshes') below which the shift is tabulated.
pub const KAPPA_LIMIT: f64 = 0.97;

/// Relative tolerance of the kappa* root on each mesh.
pub const KAPPA_STAR_TOLERANCE: f64 = 1e-5;

/// The compressible run: the requested mesh (the tables hold one refinement beyond).
#[derive(Debug, Clone, Copy)]
pub struct CompressibleRun {
    pub mesh: MeshSpec,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct CompressibleTables {
    /// Sorted by A, then kappa; each A starts at kappa = 0 (delta = 0).
    pub shifts: Vec<ShiftRow>,
    /// Sorted by A.
    pub cusps: Vec<CuspRow>,
    pub meta: CompressibleMeta,
}

/// `compressibility.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct CompressibleMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    pub kappa: &'static str,
    pub shift: ShiftMeta,
    pub critical: CuspMeta,
}

#[derive(Debug, Clone, Serialize)]
pub struct ShiftMeta {
    pub file: &'static str,
    pub columns: ColumnDocs,
    pub kappa_grid: &'static [f64],
    pub kappa_limit: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct CuspMeta {
    pub file: &'static str,
    pub columns: ColumnDocs,
    pub root_tolerance: f64,
    pub method: &'static str,
}

impl CompressibleRun {
    /// Runs both tables on the current rayon pool: first kappa*(A) on both meshes, then
    /// the folds of the (A, kappa) grid below it.
    pub fn run(
        &self,
        observer: impl Observe<Progress> + Send,
    ) -> Result<CompressibleTables, TableRunError> {
        let commit = crate::git_commit();
        let start = Instant::now();
        let reference = self.mesh.refined(1);
        // 1. kappa*(A) on both meshes.
        let mut reporter = Reporter::new(observer, COMPRESSIBLE_ASPECTS.len(), start);
        let mut cusps: Vec<(CuspRow, f64)> = COMPRESSIBLE_ASPECTS
            .par_iter()
            .rev()
            .map(|&a| -> Result<(CuspRow, f64), TableRunError> {
                let t = Instant::now();
                let job = |source| TableRunError::Solver {
                    job: format!("kappa* at A = {a}"),
                    source,
                };
                let g = Geometry::axisymmetric(a)?;
                let fine =
                    critical_compressibility(g, reference, KAPPA_STAR_TOLERANCE).map_err(job)?;
                let coarse =
                    critical_compressibility(g, self.mesh, KAPPA_STAR_TOLERANCE).map_err(job)?;
                let row = CuspRow {
                    aspect: a,
                    kappa_star: fine.kappa_star,
                    kappa_star_err: (fine.kappa_star - coarse.kappa_star).abs(),
                    beta_cusp: fine.bulge_height,
                    lambda_cusp: fine.rim_flux,
                };
                reporter.finished(
                    format!(
                        "kappa*  A = {a:<5} {:.5e} +/- {:.1e}",
                        row.kappa_star, row.kappa_star_err
                    ),
                    t,
                )?;
                Ok((row, coarse.kappa_star))
            })
            .collect::<Result<_, _>>()?;
        cusps.sort_by(|a, b| a.0.aspect.total_cmp(&b.0.aspect));

        // 2. The folds of the (A, kappa) grid below the limit, kappa = 0 included.
        let mut jobs: Vec<(f64, f64)> = Vec::new();
        for (c, coarse_star) in &cusps {
            let limit = KAPPA_LIMIT * c.kappa_star.min(*coarse_star);
            jobs.push((c.aspect, 0.0));
            jobs.extend(
                COMPRESSIBLE_KAPPAS
                    .iter()
                    .filter(|&&k| k < limit)
                    .map(|&k| (c.aspect, k)),
            );
        }
        jobs.sort_by(|a, b| b.0.total_cmp(&a.0));
        reporter.stage(jobs.len());
        let folds: Vec<(f64, f64, FoldResult, FoldResult)> = jobs
            .par_iter()
            .map(|&(a, k)| -> Result<_, TableRunError> {
                let t = Instant::now();
                // The one error-bar rule (softfuse_solver::convergence::FoldWithError).
                let pair = fold_with_error(
                    Geometry::axisymmetric(a)?,
                    Slab::compressible(k)?,
                    self.mesh,
                    |_: &softfuse_solver::convergence::PairProgress<'_>| true,
                )
                .map_err(|source| TableRunError::Solver {
                    job: format!("fold at A = {a}, kappa = {k:e}"),
                    source,
                })?;
                reporter.finished(
                    format!(
                        "fold    A = {a:<5} kappa = {k:.2e} C = {:.7}",
                        pair.reference.c_crit
                    ),
                    t,
                )?;
                Ok((a, k, pair.reference, pair.fold))
            })
            .collect::<Result<_, _>>()?;
        let mut shifts = Vec::new();
        for (a, k, reference, requested) in &folds {
            let Some((_, _, zero_reference, zero_requested)) =
                folds.iter().find(|f| f.0 == *a && f.1 == 0.0)
            else {
                continue;
            };
            let delta = reference.c_crit / zero_reference.c_crit - 1.0;
            let delta_requested = requested.c_crit / zero_requested.c_crit - 1.0;
            shifts.push(ShiftRow {
                aspect: *a,
                kappa: *k,
                delta,
                delta_err: (delta - delta_requested).abs(),
                c_crit: reference.c_crit,
                beta_crit: reference.beta_crit,
                l_bl: reference.l_bl,
            });
        }
        shifts.sort_by(|a, b| {
            a.aspect
                .total_cmp(&b.aspect)
                .then(a.kappa.total_cmp(&b.kappa))
        });
        let meta = CompressibleMeta {
            generated_by: "softfuse table --compressible",
            provenance: provenance("--compressible ", commit, start, self.mesh),
            kappa: "compressibility G/K of the slab (1 - 2 nu = 3 kappa/(3 + kappa))",
            shift: ShiftMeta {
                file: "compressibility.csv",
                columns: ColumnDocs(ShiftRow::COLUMNS),
                kappa_grid: COMPRESSIBLE_KAPPAS,
                kappa_limit: format!("rows only below {KAPPA_LIMIT} kappa*(A) on both meshes"),
            },
            critical: CuspMeta {
                file: "critical_compressibility.csv",
                columns: ColumnDocs(CuspRow::COLUMNS),
                root_tolerance: KAPPA_STAR_TOLERANCE,
                method: "root of the smallest slope dLambda/dbeta of the branch over 0.5 <= beta <= 0.9 (softfuse_solver::compressibility)",
            },
        };
        Ok(CompressibleTables {
            shifts,
            cusps: cusps.into_iter().map(|(c, _)| c).collect(),
            meta,
        })
    }
}

impl CompressibleTables {
    /// Writes the three files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "compressibility.csv", &table::write(&self.shifts)?)?,
            write_file(
                dir,
                "critical_compressibility.csv",
                &table::write(&self.cusps)?,
            )?,
            write_file(dir, "compressibility.meta.json", &json_text(&self.meta)?)?,
        ])
    }
}
