//! `softfuse table --compressible`: offline generation of the compressible-slab tables,
//! `data/compressibility.csv` (the shift of the critical constant with the slab's
//! compressibility) and `data/critical_compressibility.csv` (where the fold disappears),
//! with `data/compressibility.meta.json`.
//!
//! Owns the (A, kappa) grid, the parallel run (rayon) and the file formats. Every number
//! is a solver result:
//!
//! * `delta = C(A, kappa)/C(A, 0) - 1` on the reference mesh (one refinement beyond the
//!   requested one, `fine` for the default), with `C(A, 0)` on the same mesh, and as its
//!   error bar `|delta_h/2 - delta_h|` (the difference to the requested mesh; the same
//!   rule as the incompressible table's `c_err`);
//! * `kappa*(A)` by [`softfuse_solver::compressibility::critical_compressibility`] on both
//!   meshes, the reference value tabulated with `|kappa*_h/2 - kappa*_h|` as its error.
//!
//! The kappa grid stops below `0.97 kappa*` of the reference mesh: closer to the cusp the
//! fold and the minimum after it merge and the fold is no longer a robust number.

use crate::table::{git_commit, utc_now};
use rayon::prelude::*;
use serde_json::json;
use softfuse_solver::compressibility::critical_compressibility;
use softfuse_solver::convergence::fold_with_error_for;
use softfuse_solver::{Geometry, MeshSpec, SOLVER_VERSION, Slab};
use std::fmt::Write as _;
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

/// Relative tolerance of the kappa* root on each mesh.
const KAPPA_STAR_TOLERANCE: f64 = 1e-5;

struct Cusp {
    aspect: f64,
    reference: softfuse_solver::compressibility::CriticalCompressibility,
    requested: f64,
}

struct ShiftRow {
    aspect: f64,
    kappa: f64,
    c_reference: f64,
    c0_reference: f64,
    c_requested: f64,
    c0_requested: f64,
    beta_crit: f64,
    l_bl: f64,
}

impl ShiftRow {
    fn delta(&self) -> f64 {
        self.c_reference / self.c0_reference - 1.0
    }
    fn delta_err(&self) -> f64 {
        (self.delta() - (self.c_requested / self.c0_requested - 1.0)).abs()
    }
}

/// Runs the compressible table on `threads` workers and writes the three files.
pub fn run(
    out_dir: &Path,
    mesh: MeshSpec,
    threads: usize,
    quiet: bool,
) -> anyhow::Result<Vec<PathBuf>> {
    let commit = git_commit();
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let reference = mesh.refined(1);
    let log = |s: String| {
        if !quiet {
            eprintln!("[{:>6.1} s] {s}", start.elapsed().as_secs_f64());
        }
    };
    // 1. kappa*(A) on both meshes.
    let cusps: Vec<Cusp> = pool.install(|| {
        COMPRESSIBLE_ASPECTS
            .par_iter()
            .rev()
            .map(|&a| -> anyhow::Result<Cusp> {
                let g = Geometry::axisymmetric(a)?;
                let fine = critical_compressibility(g, reference, KAPPA_STAR_TOLERANCE)?;
                let coarse = critical_compressibility(g, mesh, KAPPA_STAR_TOLERANCE)?;
                log(format!(
                    "kappa*  A = {a:<5} {:.5e} +/- {:.1e}",
                    fine.kappa_star,
                    (fine.kappa_star - coarse.kappa_star).abs()
                ));
                Ok(Cusp {
                    aspect: a,
                    reference: fine,
                    requested: coarse.kappa_star,
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    let mut cusps = cusps;
    cusps.sort_by(|a, b| a.aspect.total_cmp(&b.aspect));
    // 2. The shift of C on the (A, kappa) grid below 0.97 kappa* (plus kappa = 0).
    let mut jobs: Vec<(f64, f64)> = Vec::new();
    for c in &cusps {
        let limit = 0.97 * c.reference.kappa_star.min(c.requested);
        jobs.push((c.aspect, 0.0));
        jobs.extend(
            COMPRESSIBLE_KAPPAS
                .iter()
                .filter(|&&k| k < limit)
                .map(|&k| (c.aspect, k)),
        );
    }
    jobs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let folds: Vec<(
        f64,
        f64,
        softfuse_solver::FoldResult,
        softfuse_solver::FoldResult,
    )> = pool.install(|| {
        jobs.par_iter()
            .map(|&(a, k)| -> anyhow::Result<_> {
                // The one error-bar rule (softfuse_solver::convergence::FoldWithError).
                let pair =
                    fold_with_error_for(Geometry::axisymmetric(a)?, Slab::compressible(k)?, mesh)
                        .map_err(|e| anyhow::anyhow!("fold at A = {a}, kappa = {k:e}: {e}"))?;
                Ok((a, k, pair.reference, pair.fold))
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    log(format!("{} folds done", folds.len()));
    let zero = |a: f64| folds.iter().find(|f| f.0 == a && f.1 == 0.0);
    let mut rows: Vec<ShiftRow> = Vec::new();
    for (a, k, r, q) in &folds {
        let Some(z) = zero(*a) else { continue };
        rows.push(ShiftRow {
            aspect: *a,
            kappa: *k,
            c_reference: r.c_crit,
            c0_reference: z.2.c_crit,
            c_requested: q.c_crit,
            c0_requested: z.3.c_crit,
            beta_crit: r.beta_crit,
            l_bl: r.l_bl,
        });
    }
    rows.sort_by(|a, b| {
        a.aspect
            .total_cmp(&b.aspect)
            .then(a.kappa.total_cmp(&b.kappa))
    });

    std::fs::create_dir_all(out_dir)?;
    let mut shift = String::from("aspect,kappa,delta,delta_err,c_crit,beta_crit,l_bl\n");
    for r in &rows {
        let _ = writeln!(
            shift,
            "{},{:e},{:.9e},{:.3e},{:.10},{:.8},{:.8}",
            r.aspect,
            r.kappa,
            r.delta(),
            r.delta_err(),
            r.c_reference,
            r.beta_crit,
            r.l_bl
        );
    }
    let mut star = String::from("aspect,kappa_star,kappa_star_err,beta_cusp,lambda_cusp\n");
    for c in &cusps {
        let _ = writeln!(
            star,
            "{},{:.7e},{:.3e},{:.6},{:.7}",
            c.aspect,
            c.reference.kappa_star,
            (c.reference.kappa_star - c.requested).abs(),
            c.reference.bulge_height,
            c.reference.rim_flux
        );
    }
    let shift_path = out_dir.join("compressibility.csv");
    let star_path = out_dir.join("critical_compressibility.csv");
    let meta_path = out_dir.join("compressibility.meta.json");
    std::fs::write(&shift_path, shift)?;
    std::fs::write(&star_path, star)?;
    let meta = json!({
        "solver_version": SOLVER_VERSION,
        "git_commit": commit,
        "generated_utc": utc_now(),
        "run_seconds": start.elapsed().as_secs_f64(),
        "threads": threads,
        "mesh": reference.label(),
        "error_mesh": mesh.label(),
        "kappa": "compressibility G/K of the slab (1 - 2 nu = 3 kappa/(3 + kappa))",
        "files": {
            "compressibility.csv": {
                "columns": {
                    "aspect": "A = R_o/d",
                    "kappa": "G/K",
                    "delta": "C(A, kappa)/C(A, 0) - 1, both on the table mesh",
                    "delta_err": "|delta(table mesh) - delta(error mesh)|",
                    "c_crit": "C(A, kappa) on the table mesh",
                    "beta_crit": "bulge height at the fold (units of b)",
                    "l_bl": "A - r_bulge at the fold (slab depths)"
                },
                "kappa_grid": COMPRESSIBLE_KAPPAS,
                "kappa_limit": "rows only below 0.97 kappa*(A) on both meshes",
            },
            "critical_compressibility.csv": {
                "columns": {
                    "aspect": "A = R_o/d",
                    "kappa_star": "compressibility at which the fold (cutoff) disappears in a cusp",
                    "kappa_star_err": "|kappa*(table mesh) - kappa*(error mesh)|",
                    "beta_cusp": "bulge height at the cusp (units of b)",
                    "lambda_cusp": "rim flux F/A at the cusp"
                },
                "root_tolerance": KAPPA_STAR_TOLERANCE,
                "method": "root of the smallest slope dLambda/dbeta of the branch over 0.5 <= beta <= 0.9 (softfuse_solver::compressibility)"
            }
        }
    });
    std::fs::write(&meta_path, serde_json::to_string_pretty(&meta)? + "\n")?;
    Ok(vec![shift_path, star_path, meta_path])
}
