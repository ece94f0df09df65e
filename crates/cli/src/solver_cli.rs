//! The raw solver commands of `softfuse` (`fold`, `branch`, `convergence`,
//! `critical-compressibility`): their arguments turned into solver calls, the results
//! formatted by `report`. No physics.

use crate::args::{BranchRequest, ConvergenceArgs, CriticalCompressibilityArgs, SlabInputs};
use crate::{Failure, report};
use softfuse_solver::Slab;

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
                true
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

/// `softfuse branch`: the app's branch as CSV, JSON or text.
pub(super) fn branch(args: BranchRequest) -> Result<(), Failure> {
    use softfuse_app::branch::BranchOutput;
    let out = crate::with_run("branch", args.json || args.csv, |run| {
        softfuse_app::branch::branch(&args, run)
    })?;
    if args.json && !args.csv {
        report::print_json(&out)?;
        return Ok(());
    }
    match &out {
        BranchOutput::OffCentre(b) => print!("{}", crate::offcentre_cli::branch_text(b, args.csv)),
        BranchOutput::Radial(b) => match &b.trace {
            _ if args.csv => print!("{}", report::branch_csv(&b.points)),
            None => print!(
                "{}",
                report::branch_text(b.geometry, &b.mesh, &b.points, b.fold.as_ref())
            ),
            Some(trace) => {
                // The generic "did not reach its fold" line is replaced by the verdict
                // below.
                let text = report::branch_text(b.geometry, &b.mesh, &b.points, b.fold.as_ref());
                for line in text
                    .lines()
                    .filter(|l| !l.contains("did not reach its fold"))
                {
                    println!("{line}");
                }
                println!(
                    "compressibility G/K = {:.3e}: {}",
                    trace.compressibility,
                    if b.fold.is_some() {
                        "the branch folds, then rises again to near contact (above Q_c the cell throttles)"
                    } else {
                        "no fold: the flux rises monotonically with the bulge (no cutoff)"
                    }
                );
                if let Some(h) = trace.continued_in_flux_from_bulge {
                    println!("continued with the flux as parameter from bulge height {h:.4}");
                }
                println!("stopped: {}", trace.stopped);
            }
        },
    }
    Ok(())
}
