//! `softfuse critical-compressibility --channel-length L/d --channel-width W/d`: the
//! compressibility `kappa* = G/K` beyond which the channel's branch no longer folds,
//! bracketed on the requested mesh and, for its error bar, on the next finer one; text or
//! JSON. No physics: the solver's `channel::compressibility` does the search.

use crate::Failure;
use crate::args::CriticalCompressibilityArgs;
use crate::report;
use serde::Serialize;
use softfuse_solver::Slab;
use softfuse_solver::channel::compressibility::{
    CompressibilityBracket, CompressibilityProgress, critical_compressibility as bracket_of,
    cusp_settings,
};
use std::fmt::Write as _;

/// Relative width to which each mesh's bracket is narrowed.
const BRACKET_TOLERANCE: f64 = 0.05;

/// `softfuse critical-compressibility --channel-... --json`.
#[derive(Debug, Serialize)]
struct ChannelCriticalJson {
    geometry: &'static str,
    channel_length: f64,
    channel_width: f64,
    side_walls: &'static str,
    /// Whether the incompressible slab folds on every mesh (else there is no kappa*).
    folds_incompressible: bool,
    /// The quoted (finest) mesh's bracket middle, or null.
    kappa_star: Option<f64>,
    /// Half the quoted bracket plus the distance to the other mesh's middle (null with
    /// --no-error).
    kappa_star_err: Option<f64>,
    /// The Poisson ratio at kappa*.
    poisson_at_kappa_star: Option<f64>,
    /// Each mesh's bracket, requested mesh first.
    meshes: Vec<CompressibilityBracket>,
    verdict: String,
}

pub(crate) fn critical_compressibility(args: &CriticalCompressibilityArgs) -> Result<(), Failure> {
    let c = &args.channel;
    if args.aspect.is_some() {
        return Err(Failure::Input(
            "invalid --aspect with --channel-length/--channel-width: give one geometry".into(),
        ));
    }
    if c.plot.is_some() || c.limiting_flux {
        return Err(Failure::Input(
            "invalid --plot/--limiting-flux with critical-compressibility: they belong to `fold`"
                .into(),
        ));
    }
    let geometry = c.geometry()?;
    let meshes =
        softfuse_app::channel::requested_meshes(geometry, args.mesh.as_deref(), !args.no_error)?;
    let progress = crate::progress::Progress::start("critical-compressibility", args.json);
    let n = meshes.len();
    let mut brackets = Vec::with_capacity(n);
    for (k, m) in meshes.iter().enumerate() {
        let stage = format!("{}/{n}: channel mesh {}", k + 1, m.spec.label());
        let mut observer = |e: &CompressibilityProgress| {
            if let CompressibilityProgress::Point { kappa, flux, bulge } = e {
                progress.say(format!(
                    "{stage}: G/K = {kappa:.3e}: Lambda = {flux:.5}, bulge {bulge:.4} b"
                ));
            }
            true
        };
        match bracket_of(m, cusp_settings(), BRACKET_TOLERANCE, &mut observer)? {
            Some(b) => brackets.push(b),
            None => break,
        }
    }
    drop(progress);
    let folds = brackets.len() == n;
    let quoted = brackets.last().filter(|_| folds);
    let kappa_star = quoted.map(CompressibilityBracket::middle);
    let kappa_star_err = quoted.filter(|_| n == 2).map(|q| {
        let half = 0.5 * (q.no_fold_at - q.folds_at);
        half + (brackets[0].middle() - q.middle()).abs()
    });
    let verdict = match (quoted, kappa_star) {
        (Some(q), Some(k)) => format!(
            "the fold disappears between G/K = {:.3e} (folds at Lambda_c = {:.5}, its bulge at y = {:.3} of the half-width {:.3}) and {:.3e} on the {} mesh: kappa* = {k:.2e}{}; a slab of shear modulus G has no steady cutoff here if its bulk modulus is below G/kappa* = {:.0} G",
            q.folds_at,
            q.fold_flux,
            q.fold_bulge_y,
            0.5 * geometry.width,
            q.no_fold_at,
            q.mesh,
            match kappa_star_err {
                Some(e) => format!(" ± {e:.1e}"),
                None => " (no error bar: --no-error)".into(),
            },
            1.0 / k
        ),
        _ => "no kappa*: the incompressible slab's branch does not fold on every mesh (the channel throttles; `fold --limiting-flux` brackets its limiting flux)".into(),
    };
    let doc = ChannelCriticalJson {
        geometry: "channel",
        channel_length: geometry.length,
        channel_width: geometry.width,
        side_walls: geometry.side_walls.label(),
        folds_incompressible: folds,
        kappa_star,
        kappa_star_err,
        poisson_at_kappa_star: kappa_star.map(|k| Slab { compressibility: k }.poisson()),
        meshes: brackets,
        verdict,
    };
    if args.json {
        report::print_json(&doc)?;
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "critical compressibility, channel L/d = {}, W/d = {}, {} side walls",
            doc.channel_length, doc.channel_width, doc.side_walls
        );
        for b in &doc.meshes {
            let tried: Vec<String> = b
                .tried
                .iter()
                .map(|(k, f)| match f {
                    Some(f) => format!("{k:.2e} folds ({f:.5})"),
                    None => format!("{k:.2e} none"),
                })
                .collect();
            let _ = writeln!(s, "  mesh {:<8} {}", b.mesh, tried.join(", "));
        }
        let _ = writeln!(s, "{}", doc.verdict);
        print!("{s}");
    }
    Ok(())
}
