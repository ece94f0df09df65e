//! `softfuse table`: offline generation of the critical-constant table, its metadata and
//! the steady branches, for the surrogate (docs/calculator.md).
//!
//! Owns the choice of tabulated aspect ratios, the work split over the cores, progress
//! on stderr and the file formats. Every number is a solver result. Each row holds the
//! fold on the *reference* mesh (one refinement beyond the requested one: `fine` for the
//! default) and, as its error bar, the difference to the requested mesh,
//! `c_err = |C_h - C_h/2|`: at the observed orders (3 to 5) that bounds the reference
//! value's error by a factor of 8 or more, and it stays an upper bound at order 1. The
//! requested mesh's value is kept as `c_default` (what `softfuse fold --aspect A` prints).

use rayon::prelude::*;
use serde_json::json;
use softfuse_solver::steady::{BranchPoint, FoldResult};
use softfuse_solver::{Geometry, MeshSpec, SOLVER_VERSION, SolverError, SteadyProblem};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Tabulated aspect ratios: dense at small A, where C(A) falls like A^-2 and changes
/// fastest, thinning out logarithmically towards the 2D limit (added separately).
pub const TABLE_ASPECTS: &[f64] = &[
    0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5, 1.65, 1.8, 2.0, 2.25, 2.5,
    2.75, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 8.0, 8.57, 10.0, 12.0, 14.0, 17.0, 20.0, 25.0,
    30.0, 40.0, 50.0, 65.0, 80.0, 100.0, 130.0, 160.0, 200.0,
];

/// Aspect ratios whose steady branches are written to `branches.csv` (plus the 2D limit).
pub const BRANCH_ASPECTS: &[f64] = &[0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.57, 15.0, 30.0, 100.0, 200.0];

/// Bulge height up to which each branch is traced (beyond the fold).
pub const BRANCH_MAX_BULGE: f64 = 0.85;

/// One job of the table run.
#[derive(Debug, Clone, Copy)]
enum Job {
    Fold(Geometry),
    Branch(Geometry),
}

/// One table row: the fold on the reference mesh and on the requested (coarser) one.
pub struct Row {
    pub reference: FoldResult,
    pub requested: FoldResult,
}

impl Row {
    pub fn c_err(&self) -> f64 {
        (self.reference.c_crit - self.requested.c_crit).abs()
    }
}

/// What a job produced.
enum Output {
    Fold(Box<Row>),
    Branch(Geometry, Vec<BranchPoint>, f64),
}

/// Everything a table run needs to know.
pub struct TableRun {
    pub out_dir: PathBuf,
    pub mesh: MeshSpec,
    pub threads: usize,
    pub quiet: bool,
}

fn aspect_cell(g: Geometry) -> String {
    g.aspect().to_string()
}

fn sort_key(g: Geometry) -> f64 {
    match g {
        Geometry::Axisymmetric { aspect_ratio } => aspect_ratio,
        Geometry::BoundaryLayer { .. } => f64::INFINITY,
    }
}

fn run_job(job: Job, mesh: MeshSpec) -> Result<Output, SolverError> {
    match job {
        Job::Fold(g) => {
            // The one error-bar rule (softfuse_solver::convergence::FoldWithError): the
            // table quotes the reference (finer) mesh's value.
            let e = softfuse_solver::convergence::fold_with_error(g, mesh)?;
            Ok(Output::Fold(Box::new(Row {
                reference: e.reference,
                requested: e.fold,
            })))
        }
        Job::Branch(g) => {
            let problem = SteadyProblem::new(g, mesh)?;
            let (points, fold) = problem.branch(BRANCH_MAX_BULGE)?;
            let fold = fold.ok_or(SolverError::NoFold {
                bulge_height: BRANCH_MAX_BULGE,
                flux: points.last().map_or(0.0, |p| p.flux),
            })?;
            // The fold itself joins the branch (flux ratio exactly 1), between the last
            // point before it and the first beyond.
            let mut points = points;
            let at = points
                .iter()
                .position(|p| p.bulge_height > fold.beta_crit)
                .unwrap_or(points.len());
            points.insert(at, problem.describe(fold.f_crit, &fold.deflection));
            Ok(Output::Branch(g, points, fold.c_crit))
        }
    }
}

impl TableRun {
    /// Runs every job over `threads` workers and writes the three files.
    pub fn run(&self) -> anyhow::Result<Vec<PathBuf>> {
        let mut jobs: Vec<Job> = Vec::new();
        let bl = Geometry::boundary_layer(softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH)?;
        // Largest jobs first so the two workers finish together.
        for &a in TABLE_ASPECTS.iter().rev() {
            jobs.push(Job::Fold(Geometry::axisymmetric(a)?));
        }
        jobs.push(Job::Fold(bl));
        for &a in BRANCH_ASPECTS.iter().rev() {
            jobs.push(Job::Branch(Geometry::axisymmetric(a)?));
        }
        jobs.push(Job::Branch(bl));

        // The source state, read before the run writes into data/ (which would make the
        // checkout look dirty).
        let commit = git_commit();
        let start = Instant::now();
        let done = AtomicUsize::new(0);
        let total = jobs.len();
        // One rayon pool of `threads` workers: the jobs and the compliance solves inside
        // them share it (no nested oversubscription). `par_bridge` hands the jobs out in
        // order, largest first, so the workers finish together.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads.max(1))
            .build()?;
        let results: Vec<Output> = pool.install(|| {
            jobs.iter()
                .par_bridge()
                .map(|&job| -> anyhow::Result<Output> {
                    let t = Instant::now();
                    let out = run_job(job, self.mesh).map_err(|e| {
                        let label = match job {
                            Job::Fold(g) => format!("fold at A = {}", aspect_cell(g)),
                            Job::Branch(g) => format!("branch at A = {}", aspect_cell(g)),
                        };
                        anyhow::anyhow!("{label}: {e}")
                    })?;
                    let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                    if !self.quiet {
                        let what = match &out {
                            Output::Fold(f) => format!(
                                "fold   A = {:<6} C = {:.7} +/- {:.1e}",
                                aspect_cell(f.reference.geometry),
                                f.reference.c_crit,
                                f.c_err()
                            ),
                            Output::Branch(g, p, _) => {
                                format!("branch A = {:<6} {} points", aspect_cell(*g), p.len())
                            }
                        };
                        eprintln!(
                            "[{k:>2}/{total}] {what} ({:.2} s, {:.1} s elapsed)",
                            t.elapsed().as_secs_f64(),
                            start.elapsed().as_secs_f64()
                        );
                    }
                    Ok(out)
                })
                .collect::<anyhow::Result<Vec<_>>>()
        })?;
        let mut folds: Vec<Row> = Vec::new();
        let mut branches: Vec<(Geometry, Vec<BranchPoint>, f64)> = Vec::new();
        for r in results {
            match r {
                Output::Fold(f) => folds.push(*f),
                Output::Branch(g, p, c) => branches.push((g, p, c)),
            }
        }
        folds.sort_by(|a, b| {
            sort_key(a.reference.geometry).total_cmp(&sort_key(b.reference.geometry))
        });
        branches.sort_by(|a, b| sort_key(a.0).total_cmp(&sort_key(b.0)));
        let seconds = start.elapsed().as_secs_f64();

        std::fs::create_dir_all(&self.out_dir)?;
        let table_path = self.out_dir.join("critical_constant.csv");
        let meta_path = self.out_dir.join("critical_constant.meta.json");
        let branch_path = self.out_dir.join("branches.csv");
        write(&table_path, &table_csv(&folds))?;
        write(&branch_path, &branches_csv(&branches))?;
        write(
            &meta_path,
            &(serde_json::to_string_pretty(&self.meta(&folds, seconds, commit))? + "\n"),
        )?;
        if !self.quiet {
            eprintln!(
                "wrote {} rows and {} branches in {seconds:.1} s on {} threads",
                folds.len(),
                branches.len(),
                self.threads
            );
        }
        Ok(vec![table_path, meta_path, branch_path])
    }

    fn meta(&self, folds: &[Row], seconds: f64, commit: Option<String>) -> serde_json::Value {
        let settings = softfuse_solver::steady::SteadySettings::default();
        let grading = softfuse_solver::Grading::default();
        let max_rel = folds
            .iter()
            .map(|f| f.c_err() / f.reference.c_crit)
            .fold(0.0, f64::max);
        json!({
            "generated_by": "softfuse table",
            "command": format!("softfuse table --mesh {} --threads {}", self.mesh.label(), self.threads),
            "solver_version": SOLVER_VERSION,
            "git_commit": commit,
            "date_utc": utc_now(),
            "run_time_s": seconds,
            "threads": self.threads,
            "mesh": self.mesh.refined(1).label(),
            "mesh_spacing": self.mesh.refined(1).spacing(),
            "error_mesh": self.mesh.label(),
            "grading": serde_json::to_value(grading).unwrap_or(serde_json::Value::Null),
            "steady_settings": serde_json::to_value(settings).unwrap_or(serde_json::Value::Null),
            "far_field_length_2d": softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH,
            "c_err_method": "|C_h - C_h/2|: difference between the error mesh and the table mesh (one halving finer); an upper bound on the table value's error for any convergence order of at least 1",
            "c_err_max_relative": max_rel,
            "rows": folds.len(),
            "columns": {
                "aspect": "slab aspect ratio A = R_o/d (inf: 2D rim boundary layer)",
                "c_crit": "critical constant C(A) = F_c/A (Lambda_c for inf)",
                "c_err": "error estimate of c_crit (see c_err_method)",
                "f_crit": "critical FSI parameter F_c = 12 mu Q_c d/(2 pi G b^4)",
                "beta_crit": "bulge height at the fold (units of b)",
                "l_bl": "boundary-layer width A - r_bulge at the fold (slab depths)",
                "w0_over_f": "central deflection per unit F at the fold, w(0)/F_c (empty for inf)",
                "c_default": "critical constant on the error mesh (what `softfuse fold --aspect A` prints)",
            },
            "branches": {
                "file": "branches.csv",
                "mesh": self.mesh.label(),
                "aspects": BRANCH_ASPECTS,
                "includes_inf": true,
                "max_bulge": BRANCH_MAX_BULGE,
                "columns": {
                    "aspect": "A (inf: boundary layer)",
                    "c_crit": "C(A) of this branch's fold on the same mesh",
                    "flux": "FSI parameter F (Lambda for inf)",
                    "rim_flux": "Lambda = F/A = Q/Q_c*",
                    "flux_ratio": "Lambda/C(A) = Q/Q_c",
                    "bulge_height": "beta = -min w (units of b)",
                    "min_gap": "1 - beta (units of b)",
                    "w0": "central deflection w(0) (units of b; empty for inf)",
                    "l_bl": "A - r_bulge (slab depths)",
                    "stable": "1 up to and including the fold (the lower, stable branch; the fold row has flux_ratio 1), 0 beyond it",
                },
            },
        })
    }
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    std::fs::write(path, text).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}

pub fn table_csv(folds: &[Row]) -> String {
    let mut s = String::from("aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f,c_default\n");
    for f in folds {
        let r = &f.reference;
        let w0 =
            r.w0.map_or(String::new(), |w| format!("{:.10e}", w / r.f_crit));
        let _ = writeln!(
            s,
            "{},{:.10},{:.3e},{:.10},{:.8},{:.8},{w0},{:.10}",
            aspect_cell(r.geometry),
            r.c_crit,
            f.c_err(),
            r.f_crit,
            r.beta_crit,
            r.l_bl,
            f.requested.c_crit
        );
    }
    s
}

fn branches_csv(branches: &[(Geometry, Vec<BranchPoint>, f64)]) -> String {
    let mut s = String::from(
        "aspect,c_crit,flux,rim_flux,flux_ratio,bulge_height,min_gap,w0,l_bl,stable\n",
    );
    for (g, points, c) in branches {
        let mut stable = true;
        let mut prev = f64::NEG_INFINITY;
        for p in points {
            // The fold (the largest flux) is the last stable point.
            if p.rim_flux < prev {
                stable = false;
            }
            prev = p.rim_flux;
            let _ = writeln!(
                s,
                "{},{c:.10},{:.10},{:.10},{:.10},{:.10},{:.10},{},{:.8},{}",
                aspect_cell(*g),
                p.flux,
                p.rim_flux,
                p.rim_flux / c,
                p.bulge_height,
                p.min_gap,
                p.central_deflection
                    .map_or(String::new(), |w| format!("{w:.10}")),
                p.boundary_layer_width,
                u8::from(stable)
            );
        }
    }
    s
}

pub(crate) fn git_commit() -> Option<String> {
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

/// The current UTC time as ISO 8601, from the system clock (no date crate needed).
pub(crate) fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil from days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}
