//! The raw solver commands of `softfuse` (`fold`, `branch`, `convergence`,
//! `critical-compressibility`): their arguments turned into solver calls, the results
//! formatted by `report`. No physics.

use crate::args::{BranchArgs, ConvergenceArgs, CriticalCompressibilityArgs, SlabInputs};
use crate::{Failure, report};
use softfuse_solver::{Slab, SolverError};

use softfuse_solver::BranchPoint;

/// Bulge height up to which an incompressible branch is traced reliably (the table's).
const INCOMPRESSIBLE_MAX_BULGE: f64 = 0.85;

pub(super) fn branch(args: BranchArgs) -> Result<(), Failure> {
    if args.inlet_offset.is_some() {
        return crate::offcentre_cli::branch(args);
    }
    let geometry = args.slab.geometry()?;
    // Refuse a bad bulge height before paying for the factorisation.
    if !(args.max_bulge.is_finite() && args.max_bulge > 0.0 && args.max_bulge < 0.99) {
        return Err(Failure::Input(format!(
            "invalid max-bulge = {}: expected a bulge height in (0, 0.99)",
            args.max_bulge
        )));
    }
    let progress = crate::progress::Progress::start("branch", args.json || args.csv);
    progress.say("assembling and factorising the slab");
    let problem = args.slab.problem("default")?;
    if problem.slab().is_incompressible() && args.max_bulge > INCOMPRESSIBLE_MAX_BULGE {
        return Err(Failure::Input(format!(
            "invalid max-bulge = {}: expected at most {INCOMPRESSIBLE_MAX_BULGE} for an incompressible slab (beyond it the continuation in the bulge height stalls in the rim corner, between 0.86 and 0.90 depending on A and the mesh)",
            args.max_bulge
        )));
    }
    if !problem.slab().is_incompressible() {
        // A compressible slab's branch goes on rising (or rises again) to near
        // contact: trace it by the study's continuation, in F once the bulge
        // parameter stalls in the rim corner.
        // Up to Lambda = 1000 (a thousand times the rim-flux scale): beyond any
        // design, and far past where a compressible branch has shown what it does.
        progress.say("tracing the compressible branch to near contact");
        let trace =
            softfuse_solver::compressibility::trace_branch(&problem, args.max_bulge, 1000.0)?;
        progress.say("locating the fold");
        let fold = match problem.fold() {
            Ok(f) => Some(f),
            Err(SolverError::NoFold { .. }) => None,
            Err(e) => return Err(e.into()),
        };
        drop(progress);
        if args.csv {
            print!("{}", report::branch_csv(&trace.points));
        } else if args.json {
            report::print_json(&report::branch_json(
                geometry,
                &trace.points,
                fold.as_ref(),
                Some(report::CompressibleTraceJson {
                    compressibility: problem.slab().compressibility,
                    continued_in_flux_from_bulge: trace.switched_to_flux_at,
                    stopped: trace.stopped.to_string(),
                }),
            ))?;
        } else {
            // The generic "did not reach its fold" line is replaced by the verdict below.
            let text = report::branch_text(geometry, problem.mesh(), &trace.points, fold.as_ref());
            for line in text
                .lines()
                .filter(|l| !l.contains("did not reach its fold"))
            {
                println!("{line}");
            }
            println!(
                "compressibility G/K = {:.3e}: {}",
                problem.slab().compressibility,
                if fold.is_some() {
                    "the branch folds, then rises again to near contact (above Q_c the cell throttles)"
                } else {
                    "no fold: the flux rises monotonically with the bulge (no cutoff)"
                }
            );
            if let Some(b) = trace.switched_to_flux_at {
                println!("continued with the flux as parameter from bulge height {b:.4}");
            }
            println!("stopped: {}", trace.stopped);
        }
        return Ok(());
    }
    let (points, fold) = problem.branch_observed(args.max_bulge, |p: &BranchPoint| {
        progress.say(crate::progress::fold_message(1, 1, Some(p)));
        !crate::call::cancelled()
    })?;
    drop(progress);
    if args.csv {
        print!("{}", report::branch_csv(&points));
    } else if args.json {
        report::print_json(&report::branch_json(geometry, &points, fold.as_ref(), None))?;
    } else {
        print!(
            "{}",
            report::branch_text(geometry, problem.mesh(), &points, fold.as_ref())
        );
    }
    Ok(())
}

pub(super) fn convergence(args: ConvergenceArgs) -> Result<(), Failure> {
    let geometry = args.slab.geometry()?;
    let mesh = args.slab.mesh("coarse")?;
    let progress = crate::progress::Progress::start("convergence", args.json);
    progress.say(format!("mesh 1 of {}", args.levels));
    let study = softfuse_solver::convergence::FoldStudy::run_for(
        geometry,
        args.slab.slab()?,
        mesh,
        args.levels,
        {
            let progress = &progress;
            let mut k = 0;
            move |l: &softfuse_solver::convergence::StudyLevel| {
                k += 1;
                progress.row(&format!(
                    "  mesh {k} of {}: {} ({} unknowns) C = {:.9} in {:.2} s",
                    args.levels,
                    l.mesh.label,
                    l.mesh.unknowns,
                    l.fold.c_crit,
                    l.fold.timing.total()
                ));
                progress.say(format!("mesh {} of {}", k + 1, args.levels));
                !crate::call::cancelled()
            }
        },
    )?;
    if args.json {
        report::print_json(&study)?;
    } else {
        print!("{}", report::convergence_text(&study));
    }
    Ok(())
}

pub(super) fn critical_compressibility(args: CriticalCompressibilityArgs) -> Result<(), Failure> {
    if args.channel.selected() {
        return crate::channel_compressibility_cli::critical_compressibility(&args);
    }
    if args.no_error {
        return Err(Failure::Input(
            "invalid --no-error without --channel-length/--channel-width: the radial cell's kappa* always comes with its error bar".into(),
        ));
    }
    let Some(aspect) = args.aspect.clone() else {
        return Err(Failure::Input(
            "aspect: missing; give --aspect A (the radial cell) or --channel-length L/d --channel-width W/d (the channel fuse)".into(),
        ));
    };
    let slab = SlabInputs {
        aspect: Some(aspect),
        mesh: args.mesh.clone(),
        far_field: None,
        compressibility: None,
        poisson: None,
    };
    let geometry = slab.geometry()?;
    if !geometry.is_axisymmetric() {
        return Err(Failure::Input(
                "invalid aspect = inf: expected a finite aspect ratio (the 2D layer is incompressible only)".into(),
            ));
    }
    let mesh = slab.mesh("default")?;
    use softfuse_solver::compressibility::critical_compressibility;
    if !args.json {
        eprintln!(
            "  tracing branches on the {} and {} meshes (about 10 s at A = 8.57) ...",
            mesh.refined(1).label(),
            mesh.label()
        );
    }
    let fine = critical_compressibility(geometry, mesh.refined(1), 1e-5)?;
    let here = critical_compressibility(geometry, mesh, 1e-5)?;
    let err = (fine.kappa_star - here.kappa_star).abs();
    let nu = Slab {
        compressibility: fine.kappa_star,
    }
    .poisson();
    if args.json {
        /// `softfuse critical-compressibility --json`.
        #[derive(serde::Serialize)]
        struct CriticalCompressibilityJson<'a> {
            aspect: softfuse_solver::AspectRatio,
            kappa_star: f64,
            kappa_star_err: f64,
            kappa_star_err_method: &'static str,
            poisson_at_kappa_star: f64,
            mesh: &'a str,
            error_mesh: &'a str,
            bulge_at_cusp: f64,
            rim_flux_at_cusp: f64,
            /// `(kappa, min dLambda/dbeta)` of every branch traced.
            samples: &'a [(f64, f64)],
        }
        report::print_json(&CriticalCompressibilityJson {
            aspect: geometry.aspect(),
            kappa_star: fine.kappa_star,
            kappa_star_err: err,
            kappa_star_err_method: "|kappa*_h/2 - kappa*_h| (next finer mesh)",
            poisson_at_kappa_star: nu,
            mesh: &fine.mesh,
            error_mesh: &here.mesh,
            bulge_at_cusp: fine.bulge_height,
            rim_flux_at_cusp: fine.rim_flux,
            samples: &fine.samples,
        })?;
    } else {
        println!(
            "critical compressibility, A = {}: the fold (cutoff) disappears at",
            geometry.aspect_ratio()
        );
        println!(
            "  kappa* = G/K = {:.5e} ± {err:.1e}   (Poisson ratio {nu:.7}; {} mesh, error from {})",
            fine.kappa_star, fine.mesh, here.mesh
        );
        println!(
            "  at the cusp: bulge {:.4} b, Lambda = F/A = {:.5}",
            fine.bulge_height, fine.rim_flux
        );
        println!(
            "  a slab of shear modulus G has no cutoff if its bulk modulus is below G/kappa* = {:.1} G",
            1.0 / fine.kappa_star
        );
    }
    Ok(())
}
