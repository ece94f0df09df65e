//! The fuse's law table of a slab (`trip_law.csv`, `trip_law.meta.json`): the open states
//! below the trip at fixed `Q/Q_c` and the reset state, over the trip tables' `(A,
//! kappa/kappa*)` grid and the incompressible slab (`kappa/kappa*` 0). With `trip.csv`
//! (the throttled branch above the cutoff) it is the law `Delta p(Q)` a surrogate can
//! serve for any design.
//!
//! Each `(A, kappa)` is one [`softfuse_solver::trip::open_branch`] and, for a compressible
//! slab, one [`softfuse_solver::trip::trip_branch`] to its first overload (for the reset),
//! on the table mesh (one refinement beyond the requested one) and on the requested mesh;
//! the error bars are `|table - error mesh|` for the gaps and the largest relative
//! difference over the ports for the pressures, as in [`crate::trip`].

use crate::trip::{FLUX_RATIOS, KAPPA_FRACTIONS, pressure_err, pressures};
use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, ColumnDocs, CuspRow, LawRow, Provenance, TableRow};
use softfuse_solver::trip::{BranchState, open_branch, trip_branch};
use softfuse_solver::{Geometry, MeshSpec, Observe, Slab, SteadyProblem};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The open branch's `Q/Q_c` tabulated: evenly spaced in `sqrt(1 - Q/Q_c)` (the open
/// branch's pressure has a square-root tangent at the fold), 1 being the fold itself.
pub const OPEN_RATIOS: &[f64] = &[0.0, 0.2, 0.4, 0.6, 0.75, 0.85, 0.92, 0.96, 0.99, 1.0];

/// The law run: the requested (error) mesh; the table holds one refinement beyond.
#[derive(Debug, Clone, Copy)]
pub struct LawRun {
    pub mesh: MeshSpec,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct LawTable {
    /// Sorted by A, then kappa, then the reset after the open states by `Q/Q_c`.
    pub rows: Vec<LawRow>,
    pub meta: LawMeta,
}

/// `trip_law.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct LawMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    pub kappa_fractions: Vec<f64>,
    pub open_ratios: &'static [f64],
    pub ports: &'static [f64],
    pub columns: ColumnDocs,
    pub rows: usize,
    /// Largest `min_gap_err` and `pressure_err` over the rows.
    pub min_gap_err_max: f64,
    pub pressure_err_max: f64,
}

/// One slab's states on one mesh: its open states and its reset (compressible only).
type States = (Vec<BranchState>, Option<BranchState>);

fn row(a: f64, f: f64, k: f64, throttled: bool, s: &BranchState, e: &BranchState) -> LawRow {
    LawRow {
        aspect: a,
        kappa_fraction: f,
        kappa: k,
        throttled,
        flux_ratio: s.flux_ratio,
        min_gap: s.min_gap,
        min_gap_err: (s.min_gap - e.min_gap).abs(),
        pressure_err: pressure_err(s, e),
        ..Default::default()
    }
    .with_pressures(pressures(s))
}

impl LawRun {
    /// Runs the table on the current rayon pool.
    pub fn run(&self, observer: impl Observe<Progress> + Send) -> Result<LawTable, TableRunError> {
        let commit = crate::git_commit();
        let start = Instant::now();
        let reference = self.mesh.refined(1);
        let cusps: Vec<CuspRow> = table::read(
            "critical_compressibility.csv",
            softfuse_data::files::CRITICAL_COMPRESSIBILITY_CSV,
        )?;
        let fractions: Vec<f64> = std::iter::once(0.0)
            .chain(KAPPA_FRACTIONS.iter().copied())
            .collect();
        let mut jobs: Vec<(f64, f64, f64)> = Vec::new();
        for c in &cusps {
            for &f in &fractions {
                jobs.push((c.aspect, f, f * c.kappa_star));
            }
        }
        jobs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let reporter = Reporter::new(observer, jobs.len(), start);
        let done: Vec<(f64, f64, f64, States, States)> = jobs
            .par_iter()
            .map(|&(a, f, k)| -> Result<_, TableRunError> {
                let t = Instant::now();
                let job = |source| TableRunError::Solver {
                    job: format!("law at A = {a}, kappa = {k:.4e} ({f} kappa*)"),
                    source,
                };
                let states = |mesh| -> Result<States, TableRunError> {
                    let g = Geometry::axisymmetric(a)?;
                    let problem = if k == 0.0 {
                        SteadyProblem::new(g, mesh)
                    } else {
                        SteadyProblem::compressible(g, Slab::compressible(k)?, mesh)
                    }
                    .map_err(job)?;
                    let open = open_branch(&problem, OPEN_RATIOS).map_err(job)?.open;
                    let reset = if k == 0.0 {
                        None
                    } else {
                        Some(trip_branch(&problem, &FLUX_RATIOS[..1]).map_err(job)?.reset)
                    };
                    Ok((open, reset))
                };
                let fine = states(reference)?;
                let coarse = states(self.mesh)?;
                reporter.finished(
                    format!(
                        "law A = {a:<5} kappa = {k:.3e} fold P/F {:.4} at r_in = 0.05 R_o",
                        fine.0.last().map_or(f64::NAN, |s| s.pressure_per_flux[4])
                    ),
                    t,
                )?;
                Ok((a, f, k, fine, coarse))
            })
            .collect::<Result<_, _>>()?;
        let mut rows = Vec::new();
        for (a, f, k, (open, reset), (open_e, reset_e)) in &done {
            for (s, e) in open.iter().zip(open_e) {
                rows.push(row(*a, *f, *k, false, s, e));
            }
            if let (Some(s), Some(e)) = (reset, reset_e) {
                rows.push(row(*a, *f, *k, true, s, e));
            }
        }
        rows.sort_by(|x, y| {
            x.aspect
                .total_cmp(&y.aspect)
                .then(x.kappa_fraction.total_cmp(&y.kappa_fraction))
                .then(x.throttled.cmp(&y.throttled))
                .then(x.flux_ratio.total_cmp(&y.flux_ratio))
        });
        let max = |v: fn(&LawRow) -> f64| rows.iter().map(v).fold(0.0, f64::max);
        let meta = LawMeta {
            generated_by: "softfuse table --trip-law",
            provenance: provenance("--trip-law ", commit, start, self.mesh),
            kappa_fractions: fractions,
            open_ratios: OPEN_RATIOS,
            ports: &table::TRIP_PORTS,
            columns: ColumnDocs(LawRow::COLUMNS),
            rows: rows.len(),
            min_gap_err_max: max(|r| r.min_gap_err),
            pressure_err_max: max(|r| r.pressure_err),
        };
        Ok(LawTable { rows, meta })
    }
}

impl LawTable {
    /// Writes the two files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "trip_law.csv", &table::write(&self.rows)?)?,
            write_file(dir, "trip_law.meta.json", &json_text(&self.meta)?)?,
        ])
    }
}
