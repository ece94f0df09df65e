//! The off-centre cell's text: `branch --inlet-offset` (its branch from rest to the fold)
//! and `fold --inlet-offset`; softfuse-app runs both. No physics.

use softfuse_app::branch::OffCentreBranch;
use softfuse_app::fold::{OFFCENTRE_METHOD, OffCentreReport};
use std::fmt::Write as _;

/// The off-centre branch as CSV, or as text (a heading line, then the CSV rows).
pub(crate) fn branch_text(b: &OffCentreBranch, csv: bool) -> String {
    let fold = &b.fold;
    let mut s = String::new();
    if !csv {
        let _ = writeln!(
            s,
            "off-centre branch, A = {}, e/R_o = {}, mesh {}, {} modes on {} rays: from rest to the fold (the last row), C = {:.7}",
            b.aspect,
            b.inlet_offset,
            fold.mesh,
            fold.resolution.modes,
            fold.resolution.rays,
            fold.c_crit
        );
    }
    let _ = writeln!(s, "flux,rim_flux,bulge_height,bulge_angle");
    for p in &b.points {
        let _ = writeln!(
            s,
            "{:.8},{:.8},{:.6},{:.4}",
            p.flux, p.rim_flux, p.bulge_height, p.bulge_angle
        );
    }
    s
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
