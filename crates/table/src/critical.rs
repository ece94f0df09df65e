//! The critical-constant table and the steady branches: which aspect ratios are
//! tabulated, the jobs that solve them, and `critical_constant.csv`, `branches.csv` and
//! `critical_constant.meta.json`.
//!
//! Each row holds the fold on the *reference* mesh (one refinement beyond the requested
//! one: `fine` for the default) and, as its error bar, the difference to the requested
//! mesh, `c_err = |C_h - C_h/2|` (the solver's one rule,
//! `softfuse_solver::convergence::FoldWithError`): at the observed orders (3 to 5) that
//! bounds the reference value's error by a factor of 8 or more, and it stays an upper
//! bound at order 1. The requested mesh's value is kept as `c_default` (what
//! `softfuse fold --aspect A` prints).

use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, BranchRow, ColumnDocs, CriticalRow, Provenance, TableRow};
use softfuse_solver::AspectRatio;
use softfuse_solver::steady::{BranchPoint, SteadySettings};
use softfuse_solver::{Geometry, Grading, MeshSpec, Observe, SolverError, SteadyProblem};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Tabulated aspect ratios: dense at small A, where C(A) falls like A^-2 and changes
/// fastest, thinning out logarithmically towards the 2D limit (added separately) and on
/// to A = 1000, the largest the solver accepts, so that the surrogate interpolates
/// everywhere it is used (83 rows with the 2D limit).
pub const TABLE_ASPECTS: &[f64] = &[
    0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7,
    1.8, 1.9, 2.0, 2.2, 2.4, 2.6, 2.8, 3.0, 3.2, 3.4, 3.6, 3.8, 4.0, 4.25, 4.5, 4.75, 5.0, 5.25,
    5.5, 5.75, 6.0, 6.5, 7.0, 7.5, 8.0, 8.57, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0,
    18.0, 20.0, 22.5, 25.0, 27.5, 30.0, 35.0, 40.0, 45.0, 50.0, 57.5, 65.0, 72.5, 80.0, 90.0,
    100.0, 115.0, 130.0, 145.0, 160.0, 180.0, 200.0, 250.0, 300.0, 400.0, 500.0, 650.0, 800.0,
    1000.0,
];

/// Aspect ratios whose steady branches are written to `branches.csv` (plus the 2D limit).
pub const BRANCH_ASPECTS: &[f64] = &[0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.57, 15.0, 30.0, 100.0, 200.0];

/// Bulge height up to which each branch is traced (beyond the fold).
pub const BRANCH_MAX_BULGE: f64 = 0.85;

/// One job of the run.
#[derive(Debug, Clone, Copy)]
enum Job {
    Fold(Geometry),
    Branch(Geometry),
}

impl Job {
    fn label(self) -> String {
        match self {
            Job::Fold(g) => format!("fold at A = {}", g.aspect()),
            Job::Branch(g) => format!("branch at A = {}", g.aspect()),
        }
    }
}

/// What a job produced.
enum Output {
    Fold(CriticalRow),
    Branch(Vec<BranchRow>),
}

/// The critical-constant run: the requested mesh (the table holds one refinement beyond)
/// and the aspect ratios solved (the 2D limit is always added to both lists).
#[derive(Debug, Clone)]
pub struct CriticalRun {
    pub mesh: MeshSpec,
    /// Aspect ratios of `critical_constant.csv` (ascending).
    pub aspects: Vec<f64>,
    /// Aspect ratios whose branches go to `branches.csv` (ascending).
    pub branch_aspects: Vec<f64>,
}

impl CriticalRun {
    /// The table `data/` holds: [`TABLE_ASPECTS`] and [`BRANCH_ASPECTS`] on `mesh`.
    pub fn new(mesh: MeshSpec) -> Self {
        Self {
            mesh,
            aspects: TABLE_ASPECTS.to_vec(),
            branch_aspects: BRANCH_ASPECTS.to_vec(),
        }
    }
}

/// What a run produced: the rows of both files and the metadata.
#[derive(Debug, Clone)]
pub struct CriticalTables {
    /// Sorted by A, the 2D limit last.
    pub critical: Vec<CriticalRow>,
    /// Branch after branch, sorted by A, each in the order traced.
    pub branches: Vec<BranchRow>,
    pub meta: CriticalMeta,
}

/// `critical_constant.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    /// Element size of the table mesh near the rim.
    pub mesh_spacing: f64,
    pub grading: Grading,
    pub steady_settings: SteadySettings,
    pub far_field_length_2d: f64,
    pub c_err_method: &'static str,
    pub c_err_max_relative: f64,
    pub rows: usize,
    pub columns: ColumnDocs,
    pub branches: BranchesMeta,
}

/// The branches' part of the metadata.
#[derive(Debug, Clone, Serialize)]
pub struct BranchesMeta {
    pub file: &'static str,
    pub mesh: String,
    pub aspects: Vec<f64>,
    pub includes_inf: bool,
    pub max_bulge: f64,
    pub columns: ColumnDocs,
}

/// The row of a fold: the reference mesh's values, `c_err` by the one rule.
fn critical_row(geometry: Geometry, mesh: MeshSpec) -> Result<CriticalRow, SolverError> {
    let e = softfuse_solver::convergence::fold_with_error(
        geometry,
        softfuse_solver::Slab::INCOMPRESSIBLE,
        mesh,
        |_: &softfuse_solver::convergence::PairProgress<'_>| true,
    )?;
    let r = &e.reference;
    Ok(CriticalRow {
        aspect: geometry.aspect().value(),
        c_crit: r.c_crit,
        c_err: e.c_err,
        f_crit: r.f_crit,
        beta_crit: r.beta_crit,
        l_bl: r.l_bl,
        w0_over_f: r.w0.map(|w| w / r.f_crit),
        c_default: e.fold.c_crit,
    })
}

/// The branch on `mesh` to `BRANCH_MAX_BULGE`, with its fold inserted (flux ratio exactly
/// 1) between the last point before it and the first beyond.
fn branch_rows(geometry: Geometry, mesh: MeshSpec) -> Result<Vec<BranchRow>, SolverError> {
    let problem = SteadyProblem::new(geometry, mesh)?;
    let (mut points, fold) = problem.branch(BRANCH_MAX_BULGE)?;
    let fold = fold.ok_or(SolverError::NoFold {
        bulge_height: BRANCH_MAX_BULGE,
        flux: points.last().map_or(0.0, |p| p.flux),
    })?;
    let at = points
        .iter()
        .position(|p| p.bulge_height > fold.beta_crit)
        .unwrap_or(points.len());
    points.insert(at, problem.describe(fold.f_crit, &fold.deflection));
    let c = fold.c_crit;
    let mut stable = true;
    let mut previous = f64::NEG_INFINITY;
    Ok(points
        .iter()
        .map(|p: &BranchPoint| {
            // The fold (the largest flux) is the last stable point.
            if p.rim_flux < previous {
                stable = false;
            }
            previous = p.rim_flux;
            BranchRow {
                aspect: geometry.aspect().value(),
                c_crit: c,
                flux: p.flux,
                rim_flux: p.rim_flux,
                flux_ratio: p.rim_flux / c,
                bulge_height: p.bulge_height,
                min_gap: p.min_gap,
                w0: p.central_deflection,
                l_bl: p.boundary_layer_width,
                stable,
            }
        })
        .collect())
}

fn run_job(job: Job, mesh: MeshSpec) -> Result<Output, SolverError> {
    match job {
        Job::Fold(g) => critical_row(g, mesh).map(Output::Fold),
        Job::Branch(g) => branch_rows(g, mesh).map(Output::Branch),
    }
}

impl CriticalRun {
    /// Every job, largest first so that the workers finish together.
    fn jobs(&self) -> Result<Vec<Job>, SolverError> {
        let layer = Geometry::boundary_layer(softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH)?;
        let mut jobs = Vec::new();
        for &a in self.aspects.iter().rev() {
            jobs.push(Job::Fold(Geometry::axisymmetric(a)?));
        }
        jobs.push(Job::Fold(layer));
        for &a in self.branch_aspects.iter().rev() {
            jobs.push(Job::Branch(Geometry::axisymmetric(a)?));
        }
        jobs.push(Job::Branch(layer));
        Ok(jobs)
    }

    /// Runs every job on the current rayon pool; `observer` sees each finished job and
    /// returns `false` to cancel the run.
    pub fn run(
        &self,
        observer: impl Observe<Progress> + Send,
    ) -> Result<CriticalTables, TableRunError> {
        let jobs = self.jobs()?;
        // The source state, read before anything is written.
        let commit = crate::git_commit();
        let start = Instant::now();
        let reporter = Reporter::new(observer, jobs.len(), start);
        // `par_bridge` hands the jobs out in order, largest first.
        let outputs: Vec<Output> = jobs
            .iter()
            .par_bridge()
            .map(|&job| -> Result<Output, TableRunError> {
                let t = Instant::now();
                let out = run_job(job, self.mesh).map_err(|source| TableRunError::Solver {
                    job: job.label(),
                    source,
                })?;
                let summary = match &out {
                    Output::Fold(r) => format!(
                        "fold   A = {:<6} C = {:.7} +/- {:.1e}",
                        AspectRatio::from_value(r.aspect).to_string(),
                        r.c_crit,
                        r.c_err
                    ),
                    Output::Branch(rows) => format!(
                        "branch A = {:<6} {} points",
                        AspectRatio::from_value(rows.first().map_or(0.0, |r| r.aspect)).to_string(),
                        rows.len()
                    ),
                };
                reporter.finished(summary, t)?;
                Ok(out)
            })
            .collect::<Result<_, _>>()?;
        let mut critical = Vec::new();
        let mut branches: Vec<Vec<BranchRow>> = Vec::new();
        for out in outputs {
            match out {
                Output::Fold(r) => critical.push(r),
                Output::Branch(b) => branches.push(b),
            }
        }
        critical.sort_by(|a, b| a.aspect.total_cmp(&b.aspect));
        branches.sort_by(|a, b| {
            let key = |rows: &[BranchRow]| rows.first().map_or(0.0, |r| r.aspect);
            key(a).total_cmp(&key(b))
        });
        let meta = CriticalMeta {
            generated_by: "softfuse table",
            provenance: provenance("", commit, start, self.mesh),
            mesh_spacing: self.mesh.refined(1).spacing(),
            grading: Grading::default(),
            steady_settings: SteadySettings::default(),
            far_field_length_2d: softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH,
            c_err_method: "|C_h - C_h/2|: difference between the error mesh and the table mesh (one halving finer); an upper bound on the table value's error for any convergence order of at least 1",
            c_err_max_relative: critical
                .iter()
                .map(|r| r.c_err / r.c_crit)
                .fold(0.0, f64::max),
            rows: critical.len(),
            columns: ColumnDocs(CriticalRow::COLUMNS),
            branches: BranchesMeta {
                file: "branches.csv",
                mesh: self.mesh.label(),
                aspects: self.branch_aspects.clone(),
                includes_inf: true,
                max_bulge: BRANCH_MAX_BULGE,
                columns: ColumnDocs(BranchRow::COLUMNS),
            },
        };
        Ok(CriticalTables {
            critical,
            branches: branches.into_iter().flatten().collect(),
            meta,
        })
    }
}

impl CriticalTables {
    /// Writes the three files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "critical_constant.csv", &table::write(&self.critical)?)?,
            write_file(dir, "critical_constant.meta.json", &json_text(&self.meta)?)?,
            write_file(dir, "branches.csv", &table::write(&self.branches)?)?,
        ])
    }

    /// Number of branches (distinct aspect ratios in `branches`).
    pub fn branch_count(&self) -> usize {
        let mut n = 0;
        let mut last = None;
        for r in &self.branches {
            if last != Some(r.aspect) {
                n += 1;
                last = Some(r.aspect);
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use softfuse_solver::convergence::fold_with_error;

    /// A small run on the coarse mesh: every row is the one error-bar rule's result for its
    /// geometry, the branch carries its fold with flux ratio 1 and the stable flag, the
    /// files read back through the schema, and an observer that says stop cancels.
    #[test]
    fn a_small_run_gives_the_rules_rows_and_files_that_read_back() {
        let run = CriticalRun {
            mesh: MeshSpec::coarse(),
            aspects: vec![2.0, 8.57],
            branch_aspects: vec![4.0],
        };
        let mut seen = Vec::new();
        let tables = run
            .run(|p: &Progress| {
                seen.push((p.done, p.total));
                true
            })
            .unwrap();
        assert_eq!(seen.len(), 5);
        assert!(seen.iter().all(|&(_, total)| total == 5));
        let aspects: Vec<f64> = tables.critical.iter().map(|r| r.aspect).collect();
        assert_eq!(aspects, vec![2.0, 8.57, f64::INFINITY]);
        for r in &tables.critical {
            let g = if r.aspect.is_finite() {
                Geometry::axisymmetric(r.aspect).unwrap()
            } else {
                Geometry::boundary_layer(softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH).unwrap()
            };
            let e = fold_with_error(
                g,
                softfuse_solver::Slab::INCOMPRESSIBLE,
                MeshSpec::coarse(),
                |_: &softfuse_solver::convergence::PairProgress<'_>| true,
            )
            .unwrap();
            assert_eq!(r.c_crit, e.reference.c_crit);
            assert_eq!(r.c_default, e.fold.c_crit);
            assert_eq!(r.c_err, (e.reference.c_crit - e.fold.c_crit).abs());
        }
        assert_eq!(tables.branch_count(), 2);
        let fold_rows: Vec<&BranchRow> = tables
            .branches
            .iter()
            .filter(|r| r.flux_ratio == 1.0)
            .collect();
        assert_eq!(fold_rows.len(), 2, "one fold row per branch");
        assert!(fold_rows.iter().all(|r| r.stable));
        for branch in [4.0, f64::INFINITY] {
            let rows: Vec<&BranchRow> = tables
                .branches
                .iter()
                .filter(|r| r.aspect == branch)
                .collect();
            // Stable up to the fold, unstable after it, nothing stable again.
            let first_unstable = rows.iter().position(|r| !r.stable).unwrap();
            assert!(rows[first_unstable..].iter().all(|r| !r.stable));
            assert_eq!(rows[first_unstable - 1].flux_ratio, 1.0);
        }

        let dir = std::env::temp_dir().join(format!("softfuse-table-test-{}", std::process::id()));
        let paths = tables.write(&dir).unwrap();
        // The files hold the digits of the schema: what is read back is the run's rows to
        // those digits, and writes again to the same text.
        let text = std::fs::read_to_string(&paths[0]).unwrap();
        let back: Vec<CriticalRow> = table::read("t", &text).unwrap();
        assert_eq!(back.len(), tables.critical.len());
        for (b, r) in back.iter().zip(&tables.critical) {
            assert_eq!(b.aspect, r.aspect);
            assert!(
                (b.c_crit - r.c_crit).abs() <= 5e-11 && (b.c_default - r.c_default).abs() <= 5e-11
            );
            assert!((b.c_err / r.c_err - 1.0).abs() <= 1e-3);
        }
        assert_eq!(table::write(&back).unwrap(), text);
        let text = std::fs::read_to_string(&paths[2]).unwrap();
        let back: Vec<BranchRow> = table::read("b", &text).unwrap();
        assert_eq!(back.len(), tables.branches.len());
        assert_eq!(table::write(&back).unwrap(), text);
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&paths[1]).unwrap()).unwrap();
        assert_eq!(meta["rows"], 3);
        assert_eq!(meta["mesh"], "default");
        assert_eq!(meta["error_mesh"], "coarse");
        assert_eq!(meta["columns"]["c_err"], CriticalRow::COLUMNS[2].1);
        let _ = std::fs::remove_dir_all(&dir);

        let stopped = run.run(|_: &Progress| false);
        assert!(
            matches!(stopped, Err(TableRunError::Cancelled)),
            "{stopped:?}"
        );
    }
}
