//! `softfuse fold --inlet-offset`: the off-centre cell's fold, its arguments checked and
//! turned into solver calls, the result formatted. No physics.

use crate::args::{BranchArgs, FoldArgs, SlabArgs};
use crate::{Failure, report};

use serde::Serialize;
use softfuse_solver::offcentre::estimate::{
    EstimateStage, OffCentreFoldWithError, fold_with_error,
};
use softfuse_solver::offcentre::{AngularResolution, OffCentreFold, OffCentreProblem};
use std::fmt::Write as _;

/// Offsets the command accepts (the solver's range is symmetric: the inlet on `theta =
/// pi` is this cell turned over).
const OFFSET_RANGE: (f64, f64) = (0.0, softfuse_solver::offcentre::OFFSET_RANGE.1);

/// The offset and the aspect ratio, checked (one line naming the field and the range).
fn checked(offset: Option<f64>, slab: &SlabArgs) -> Result<(f64, f64), Failure> {
    let offset = offset.unwrap_or(0.0);
    if !(offset.is_finite() && offset >= OFFSET_RANGE.0 && offset < OFFSET_RANGE.1) {
        return Err(Failure::Input(format!(
            "invalid inlet-offset = {offset}: expected e/R_o in [{}, {}) (the inlet's distance from the centre over the cell radius)",
            OFFSET_RANGE.0, OFFSET_RANGE.1
        )));
    }
    let softfuse_solver::Geometry::Axisymmetric { aspect_ratio } = slab.geometry()? else {
        return Err(Failure::Input(
            "invalid aspect = inf with --inlet-offset: expected a finite A (the 2D layer has no centre)".into(),
        ));
    };
    if !slab.slab()?.is_incompressible() {
        return Err(Failure::Input(
            "invalid compressibility with --inlet-offset: the off-centre cell is solved for an incompressible slab only".into(),
        ));
    }
    Ok((offset, aspect_ratio))
}

/// `softfuse branch --inlet-offset`: the off-centre branch from rest to its fold.
pub(super) fn branch(args: BranchArgs) -> Result<(), Failure> {
    let (offset, aspect_ratio) = checked(args.inlet_offset, &args.slab)?;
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

pub(super) fn fold(args: FoldArgs) -> Result<(), Failure> {
    let (offset, aspect_ratio) = checked(args.inlet_offset, &args.slab)?;
    let resolution = AngularResolution {
        modes: args.modes.unwrap_or(AngularResolution::DEFAULT.modes),
        rays: args.rays.unwrap_or(AngularResolution::DEFAULT.rays),
    };
    let mesh = args.slab.mesh("default")?;
    let progress = crate::progress::Progress::start("fold", args.json);
    let report = if args.no_error {
        progress.say("the off-centre fold".to_string());
        Report {
            fold: OffCentreProblem::new(aspect_ratio, offset, mesh, resolution)?.fold()?,
            error: None,
        }
    } else {
        let e = fold_with_error(aspect_ratio, offset, mesh, resolution, |stage| {
            progress.say(format!(
                "{} ({} of {})",
                stage.describe(),
                stage.number(),
                EstimateStage::COUNT
            ));
        })?;
        Report {
            fold: e.quoted.clone(),
            error: Some(e),
        }
    };
    drop(progress);
    if args.json {
        report::print_json(&report.json())?;
    } else {
        print!("{}", report.text(args.timing));
    }
    Ok(())
}

struct Report {
    fold: OffCentreFold,
    error: Option<OffCentreFoldWithError>,
}

#[derive(Serialize)]
struct Json<'a> {
    aspect: f64,
    inlet_offset: f64,
    c_crit: f64,
    c_err: Option<f64>,
    c_err_method: Option<&'static str>,
    mesh_change: Option<f64>,
    angular_change: Option<f64>,
    centred_c_crit: Option<f64>,
    f_crit: f64,
    beta_crit: f64,
    bulge_angle: f64,
    min_gap: f64,
    modes: usize,
    rays: usize,
    mesh: &'a str,
    rim_bulge: Vec<[f64; 2]>,
    rim_flux: &'a [f64],
    solver_version: &'static str,
    fold: &'a OffCentreFold,
}

/// How the bar is made, in words.
const METHOD: &str =
    "the finer mesh's fold; bar = |C(finer mesh) - C(mesh)| + |C(2M modes, 2N-1 rays) - C(M, N)|";

impl Report {
    fn json(&self) -> Json<'_> {
        let f = &self.fold;
        Json {
            aspect: f.aspect_ratio,
            inlet_offset: f.inlet_offset,
            c_crit: f.c_crit,
            c_err: self.error.as_ref().map(|e| e.c_err),
            c_err_method: self.error.as_ref().map(|_| METHOD),
            mesh_change: self.error.as_ref().map(|e| e.mesh_change),
            angular_change: self.error.as_ref().map(|e| e.angular_change),
            centred_c_crit: f.centred_c_crit,
            f_crit: f.f_crit,
            beta_crit: f.beta_crit,
            bulge_angle: f.bulge_angle,
            min_gap: 1.0 - f.beta_crit,
            modes: f.resolution.modes,
            rays: f.resolution.rays,
            mesh: &f.mesh,
            rim_bulge: f.rim_bulge.iter().map(|(t, b)| [*t, *b]).collect(),
            rim_flux: &f.rim_flux,
            solver_version: softfuse_solver::SOLVER_VERSION,
            fold: f,
        }
    }

    fn text(&self, timing: bool) -> String {
        let f = &self.fold;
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
        match &self.error {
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
        if let Some(e) = &self.error {
            let _ = writeln!(
                s,
                "  error estimate: {METHOD}; the {} mesh gives C = {:.9}, {} modes on {} rays C = {:.9}",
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
                t.modes,
                t.continuation,
                f.branch_points,
                f.jacobians,
                t.jacobians,
                f.krylov_iterations
            );
        }
        s
    }
}
