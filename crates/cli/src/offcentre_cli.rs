//! The off-centre cell: `branch --inlet-offset` (its branch from rest to the fold) and the
//! text of `fold --inlet-offset` (softfuse-app runs it). No physics.

use crate::args::BranchArgs;
use crate::{Failure, report};

use serde::Serialize;
use softfuse_app::fold::{OFFCENTRE_METHOD, OffCentreReport, checked_offcentre};
use softfuse_solver::offcentre::{AngularResolution, OffCentreFold, OffCentreProblem};
use std::fmt::Write as _;

/// `softfuse branch --inlet-offset`: the off-centre branch from rest to its fold.
pub(super) fn branch(args: BranchArgs) -> Result<(), Failure> {
    let (offset, aspect_ratio) = checked_offcentre(args.inlet_offset, &args.slab)?;
    let mesh = args.slab.mesh("default")?;
    let progress = crate::progress::Progress::start("branch", args.json || args.csv);
    progress.say("the off-centre branch from rest".to_string());
    let fold = OffCentreProblem::new(aspect_ratio, offset, mesh, AngularResolution::DEFAULT)?
        .fold_from_rest()?;
    drop(progress);
    if args.json {
        #[derive(Serialize)]
        struct BranchJson<'a> {
            aspect: f64,
            inlet_offset: f64,
            points: &'a [softfuse_solver::offcentre::OffCentreBranchPoint],
            fold: &'a OffCentreFold,
        }
        report::print_json(&BranchJson {
            aspect: aspect_ratio,
            inlet_offset: offset,
            points: &fold.branch,
            fold: &fold,
        })?;
        return Ok(());
    }
    let mut s = String::new();
    if !args.csv {
        let _ = writeln!(
            s,
            "off-centre branch, A = {aspect_ratio}, e/R_o = {offset}, mesh {}, {} modes on {} rays: from rest to the fold (the last row), C = {:.7}",
            fold.mesh, fold.resolution.modes, fold.resolution.rays, fold.c_crit
        );
    }
    let _ = writeln!(s, "flux,rim_flux,bulge_height,bulge_angle");
    for p in &fold.branch {
        let _ = writeln!(
            s,
            "{:.8},{:.8},{:.6},{:.4}",
            p.flux, p.rim_flux, p.bulge_height, p.bulge_angle
        );
    }
    print!("{s}");
    Ok(())
}

/// The off-centre fold as text.
pub(crate) fn fold_text(report: &OffCentreReport, timing: bool) -> String {
    let f = &report.fold;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "fold of the steady branch, off-centre inlet: A = {}, e/R_o = {}",
        f.aspect_ratio, f.inlet_offset
    );
    let _ = writeln!(
        s,
        "mesh {}, {} cosine modes on {} rays",
        f.mesh, f.resolution.modes, f.resolution.rays
    );
    match &report.error {
        Some(e) => {
            let _ = writeln!(
                s,
                "  critical constant   C = F_c/A = {:.7} ± {:.1e}",
                f.c_crit, e.c_err
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  critical constant   C = F_c/A = {:.7} (no error estimate)",
                f.c_crit
            );
        }
    }
    let _ = writeln!(s, "  critical FSI param  F_c       = {:.7}", f.f_crit);
    if let Some(c0) = f.centred_c_crit {
        let _ = writeln!(
            s,
            "  centred cell        C(A, 0)   = {c0:.7} on the same mesh: C(A, eps)/C(A, 0) = {:.6}",
            f.c_crit / c0
        );
    }
    let _ = writeln!(
        s,
        "  largest bulge       beta      = {:.5} b at theta = {:.0} deg (0: the inlet's side)",
        f.beta_crit,
        f.bulge_angle.to_degrees()
    );
    let _ = writeln!(
        s,
        "  at the fold, by angle (deg): rim bulge (b), rim flux per radian / F (its mean is 1)"
    );
    for (i, (theta, bulge)) in f.rim_bulge.iter().enumerate() {
        if i % 2 == 0 || i + 1 == f.rim_bulge.len() {
            let q = f.rim_flux.get(i).copied().unwrap_or(f64::NAN);
            let _ = writeln!(s, "    {:5.1}  {bulge:.5}  {q:.4}", theta.to_degrees());
        }
    }
    if let Some(e) = &report.error {
        let _ = writeln!(
            s,
            "  error estimate: {OFFCENTRE_METHOD}; the {} mesh gives C = {:.9}, {} modes on {} rays C = {:.9}",
            e.requested.mesh,
            e.requested.c_crit,
            e.doubled.resolution.modes,
            e.doubled.resolution.rays,
            e.doubled.c_crit
        );
    }
    if timing {
        let t = &f.timing;
        let _ = writeln!(
            s,
            "timing: modes {:.2} s, continuation {:.2} s ({} branch points; {} Jacobians {:.2} s; {} GMRES iterations)",
            t.modes, t.continuation, f.branch_points, f.jacobians, t.jacobians, f.krylov_iterations
        );
    }
    s
}
