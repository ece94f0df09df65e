//! `fold --channel-length L/d --channel-width W/d [--side-walls ...]`: the channel fuse's
//! fold on the requested mesh and, for its error bar, on the next finer one; where the
//! branch does not fold, the limiting flux bracketed by time runs.

use super::{LIMITING_FLUX_CAVEAT, MeshResult, requested_meshes, solve};
use crate::requests::FoldRequest;
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_solver::channel::{ChannelGeometry, ChokeBracket};

#[derive(Debug, Serialize)]
/// `fold` of the channel fuse: the fold (or the limiting flux) on the requested mesh and,
/// for the error bar, the next finer one.
pub struct ChannelFoldOutput {
    pub geometry: &'static str,
    pub channel_length: f64,
    pub channel_width: f64,
    pub side_walls: &'static str,
    /// The slab's `kappa = G/K` (0: incompressible).
    pub compressibility: f64,
    /// Whether the branch folds on the quoted mesh (and, with the error bar, on both).
    pub folds: bool,
    /// `C_ch = Lambda_c` quoted: the finer mesh's with the error bar, else the requested
    /// mesh's.
    pub c_crit: Option<f64>,
    /// `|C_h - C_h/2|`: the error bar of the quoted value (null without --no-error's pair).
    pub c_err: Option<f64>,
    /// Where no mesh folds: the limiting flux (the middle of the quoted mesh's bracket
    /// between settling and choking runs) and its bar (half the bracket, plus the
    /// difference to the other mesh's middle with the error bar).
    pub limiting_flux: Option<f64>,
    pub limiting_flux_err: Option<f64>,
    /// Each mesh's result, requested mesh first.
    pub meshes: Vec<MeshResult>,
    /// What the tool concludes, in words.
    pub verdict: String,
}

/// The channel fold of `args` (its channel flags selected).
pub fn fold(args: &FoldRequest, run: Run<'_>) -> Result<ChannelFoldOutput, AppError> {
    let geometry = geometry(args)?;
    let slab = args.slab.slab()?;
    if args.channel.limiting_flux && !slab.is_incompressible() {
        return Err(AppError::Input(
            "invalid --limiting-flux with a compressible slab: the channel's time runs are of the incompressible slab only; drop --compressibility/--poisson or --limiting-flux".into(),
        ));
    }
    let meshes = requested_meshes(geometry, args.slab.mesh.as_deref(), !args.no_error)?;
    // The figure's format is checked before any work.
    if let Some(p) = &args.channel.plot {
        crate::figure_file::check_figure_path(&p.display().to_string())?;
    }
    let n = meshes.len();
    let mut results = Vec::with_capacity(n);
    let mut figure = None;
    for (k, m) in meshes.into_iter().enumerate() {
        let stage = format!("{}/{n}: channel mesh {}", k + 1, m.spec.label());
        let (result, data) = solve(m, slab, run, &stage, args.channel.limiting_flux)?;
        results.push(result);
        figure = Some(data);
    }
    if let (Some(path), Some(data)) = (&args.channel.plot, &figure) {
        // The quoted (finest) mesh's result.
        crate::figure_file::write_figure(
            &softfuse_plot::channel::channel_figure(data),
            &path.display().to_string(),
        )?;
    }
    let quoted = results
        .last()
        .ok_or_else(|| AppError::Solver("the channel fold ran on no mesh".into()))?;
    let all_fold = results.iter().all(|r| r.folds);
    let none_fold = results.iter().all(|r| !r.folds);
    let c_crit = all_fold.then_some(quoted.c_crit).flatten();
    let c_err = (all_fold && n == 2)
        .then(|| Some((results[0].c_crit? - results[1].c_crit?).abs()))
        .flatten();
    let brackets: Option<Vec<ChokeBracket>> = results.iter().map(|r| r.choke_bracket).collect();
    let limiting = brackets.filter(|_| none_fold).map(|b| {
        let mid = |b: &ChokeBracket| 0.5 * (b.settles + b.chokes);
        let q = &b[b.len() - 1];
        let half = 0.5 * (q.chokes - q.settles);
        let mesh = if b.len() == 2 {
            (mid(&b[0]) - mid(q)).abs()
        } else {
            0.0
        };
        (mid(q), half + mesh)
    });
    let verdict = if all_fold {
        match c_err {
            Some(e) => format!(
                "the branch folds: C_ch = {:.6} ± {e:.1e}",
                c_crit.unwrap_or(f64::NAN)
            ),
            None => format!(
                "the branch folds: C_ch = {:.6} (no error bar: --no-error)",
                c_crit.unwrap_or(f64::NAN)
            ),
        }
    } else if none_fold {
        match limiting {
            Some((m, e)) => format!(
                "no steady fold: the flux saturates as the gap closes (bulge {:.4} b at Lambda = {:.5}); runs from rest settle below and choke above the limiting flux Lambda_lim = {m:.5} ± {e:.1e}{}: the channel's cutoff, reached through a nearly closed, throttled state ({LIMITING_FLUX_CAVEAT})",
                quoted.point.bulge_height,
                quoted.point.flux,
                if n == 2 {
                    ""
                } else {
                    " (no mesh error: --no-error)"
                }
            ),
            None if args.channel.limiting_flux => format!(
                "no fold: the flux still rises at bulge height {:.4} b (minimum gap {:.4} b, Lambda = {:.5}), and no run up to twice that flux was found to choke",
                quoted.point.bulge_height,
                1.0 - quoted.point.bulge_height,
                quoted.point.flux
            ),
            None => format!(
                "no steady fold: the flux still rises at bulge height {:.4} b (minimum gap {:.4} b, Lambda = {:.5}); the cell throttles to a nearly closed gap (`--limiting-flux` brackets the flux above which runs from rest choke)",
                quoted.point.bulge_height,
                1.0 - quoted.point.bulge_height,
                quoted.point.flux
            ),
        }
    } else {
        "undecided: the branch folds on one mesh and not on the other; refine the mesh".into()
    };
    Ok(ChannelFoldOutput {
        geometry: "channel",
        channel_length: geometry.length,
        channel_width: geometry.width,
        side_walls: geometry.side_walls.label(),
        compressibility: slab.compressibility,
        folds: all_fold,
        c_crit,
        c_err,
        limiting_flux: limiting.map(|l| l.0),
        limiting_flux_err: limiting.map(|l| l.1),
        meshes: results,
        verdict,
    })
}

fn geometry(args: &FoldRequest) -> Result<ChannelGeometry, AppError> {
    if args.slab.aspect.is_some() {
        return Err(AppError::Input(
            "invalid --aspect with --channel-length/--channel-width: the channel fuse has no aspect ratio; give one geometry".into(),
        ));
    }
    if args.inlet_offset.is_some() || args.modes.is_some() || args.rays.is_some() {
        return Err(AppError::Input(
            "invalid --inlet-offset/--modes/--rays with the channel fuse: its flux enters across the whole width".into(),
        ));
    }
    if args.slab.far_field.is_some() {
        return Err(AppError::Input(
            "invalid --far-field with the channel fuse: the channel is bounded by its end walls"
                .into(),
        ));
    }
    args.channel.geometry()
}
