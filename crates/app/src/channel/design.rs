//! The channel fuse's design commands: `qc` (the cutoff from the channel surrogate, with
//! `--tol` its worst case and `--samples` its sampled spread) and `verify` (the design
//! re-solved on a mesh pair against the surrogate, the limiting flux where the branch
//! does not fold); the refusal of the radial cell's inputs the channel commands share.

use super::{LIMITING_FLUX_CAVEAT, MeshResult, checked_meshes, solve};
use crate::inputs::DesignInputs;
use crate::requests::VerifyRequest;
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::DesignError;
use softfuse_design::channel::ChannelCutoff;
use softfuse_design::channel_tolerance::{
    ChannelToleranceBand, channel_samples, channel_tolerance_band, parse_channel_tolerances,
};
use softfuse_design::sampling::{DEFAULT_SEED, SampleSpec, Sampled};
use softfuse_design::units::{Kind, UnitSystem};
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChokeBracket, SideWalls,
};

/// `qc` of the channel fuse: its cutoff, the tolerances' worst case and sampled spread.
#[derive(Debug, Serialize)]
pub struct ChannelCutoffOutput {
    pub geometry: &'static str,
    pub side_walls: &'static str,
    pub cutoff: ChannelCutoff,
    pub tolerance: Option<ChannelToleranceBand>,
    pub sampled: Option<Sampled>,
    pub warnings: Vec<String>,
    pub units: &'static str,
    /// The design as given (what the text report lists).
    #[serde(skip)]
    pub design: softfuse_design::channel::ChannelDesign,
}

/// `verify` of the channel fuse: the solver's fold on two meshes against the surrogate.
#[derive(Debug, Serialize)]
pub struct ChannelVerifyOutput {
    pub geometry: &'static str,
    pub channel_length: f64,
    pub channel_width: f64,
    pub side_walls: &'static str,
    pub compressibility: f64,
    pub surrogate: Option<ChannelCutoff>,
    pub surrogate_refusal: Option<String>,
    pub solver_c_crit: Option<f64>,
    pub solver_c_err: Option<f64>,
    pub solver_cutoff: Option<f64>,
    pub meshes: Vec<MeshResult>,
    pub verdict: String,
    pub units: &'static str,
    /// `G b^4 W/(12 mu d^2)`, the scale of the solver's cutoff.
    #[serde(skip)]
    pub flux_scale: f64,
}

/// The meshes a channel design is verified on: the requested one (at least the default)
/// and the next coarser, each built and checked against the budget before any work.
pub fn verification_meshes(
    geometry: ChannelGeometry,
    mesh: &str,
) -> Result<Vec<ChannelMesh>, AppError> {
    let requested = ChannelMeshSpec::parse(mesh.trim())?;
    let quoted = ChannelMeshSpec {
        level: requested.level.max(1),
        ..requested
    };
    let coarser = ChannelMeshSpec {
        level: quoted.level - 1,
        ..quoted
    };
    checked_meshes(geometry, &[coarser, quoted])
}

/// What a channel command takes beyond the channel's six inputs.
#[derive(Clone, Copy, Default)]
pub struct Takes {
    /// `--tol`, `--samples`, `--seed`.
    pub tolerances: bool,
    /// `--bulk-modulus`, `--poisson` (the slab's compressibility).
    pub slab: bool,
}

/// Refuses the radial cell's design flags (and what `takes` does not list) with the
/// channel fuse's flags: `what` says what the command takes besides its geometry.
pub fn refuse_radial_flags(a: &DesignInputs, takes: Takes, what: &str) -> Result<(), DesignError> {
    let takes_tolerances = takes.tolerances;
    for (flag, given) in [
        ("radius", a.radius.is_some()),
        ("preset", a.preset.is_some()),
        ("inlet-offset", a.inlet_offset.is_some()),
        ("inlet-radius", a.inlet_radius.is_some()),
        ("bulk-modulus", !takes.slab && a.bulk_modulus.is_some()),
        ("poisson", !takes.slab && a.poisson.is_some()),
        ("flux", a.flux.is_some()),
        ("tol", !takes_tolerances && !a.tol.is_empty()),
        ("samples", !takes_tolerances && a.samples.is_some()),
        ("seed", !takes_tolerances && a.seed.is_some()),
    ] {
        if given {
            return Err(DesignError::Conflict {
                field: flag,
                reason: format!(
                    "--{flag} is not taken here with --channel-length/--channel-width: {what} --channel-length, --channel-width, --depth, --gap, --modulus and --viscosity (bonded side walls; an incompressible slab, except in `verify`, which takes --bulk-modulus or --poisson)"
                ),
            });
        }
    }
    Ok(())
}

/// The channel design of the design flags and the embedded channel surrogate; the radial
/// cell's flags (and the query options the channel does not take yet) are refused.
pub fn channel_inputs(
    a: &DesignInputs,
    takes: Takes,
) -> Result<
    (
        softfuse_design::channel::ChannelDesign,
        &'static softfuse_design::surrogate::channel::ChannelSurrogate,
    ),
    AppError,
> {
    use softfuse_design::channel::{ChannelDesign, ChannelText};
    refuse_radial_flags(
        a,
        takes,
        "the channel fuse's cutoff takes --tol, --samples and --seed (with qc) and",
    )?;
    let design = ChannelDesign::parse(&ChannelText {
        length: a.channel_length.as_deref(),
        width: a.channel_width.as_deref(),
        depth: a.depth.as_deref(),
        gap: a.gap.as_deref(),
        modulus: a.modulus.as_deref(),
        viscosity: a.viscosity.as_deref(),
    })?;
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| AppError::Solver(e.to_string()))?;
    Ok((design, surrogate))
}

/// `softfuse qc --channel-length L --channel-width W --depth D --gap B --modulus G
/// --viscosity MU`: the channel fuse's cutoff from the channel surrogate, or why there is
/// none.
pub fn qc(a: &DesignInputs) -> Result<ChannelCutoffOutput, AppError> {
    let (design, surrogate) = channel_inputs(
        a,
        Takes {
            tolerances: true,
            ..Takes::default()
        },
    )?;
    let cut = design.cutoff(surrogate)?;
    let warnings = cut.warnings();
    let band = if a.tol.is_empty() {
        None
    } else {
        let tolerances = parse_channel_tolerances(&a.tol, &design)?;
        Some((
            channel_tolerance_band(&design, &tolerances, surrogate)?,
            tolerances,
        ))
    };
    if a.samples.is_some() && band.is_none() {
        return Err(DesignError::Missing {
            field: "tol (sampling needs at least one tolerance)",
        }
        .into());
    }
    let sampled = match (&band, a.samples) {
        (Some((b, tolerances)), Some(n)) => Some(channel_samples(
            &design,
            tolerances,
            b,
            SampleSpec {
                samples: n,
                seed: a.seed.unwrap_or(DEFAULT_SEED),
            },
            surrogate,
        )?),
        _ => None,
    };
    Ok(ChannelCutoffOutput {
        geometry: "channel",
        side_walls: "bonded",
        cutoff: cut,
        tolerance: band.map(|(b, _)| b),
        sampled,
        warnings,
        units: "SI (m, Pa, Pa s, m^3/s)",
        design,
    })
}

/// `softfuse verify --channel-length L --channel-width W ...`: the channel design's
/// fold solved at its `(L/d, W/d)` on the requested mesh and the next coarser one (the
/// table's rule: `--mesh default`, the table's own pair, is the default), against the
/// channel surrogate's answer.
pub fn verify(args: &VerifyRequest, run: Run<'_>) -> Result<ChannelVerifyOutput, AppError> {
    let a = &args.design;
    let (design, surrogate) = channel_inputs(
        a,
        Takes {
            slab: true,
            ..Takes::default()
        },
    )?;
    let material =
        softfuse_design::query::parse_slab_flags(a.bulk_modulus.as_deref(), a.poisson.as_deref())?;
    let slab = design.slab(material)?;
    let kappa = slab.compressibility;
    let served = design.cutoff(surrogate);
    let (l, w) = design.ratios();
    let geometry = ChannelGeometry::new(l, w, SideWalls::Bonded)?;
    let meshes = verification_meshes(geometry, &args.mesh)?;
    let mut results = Vec::new();
    for (k, m) in meshes.into_iter().enumerate() {
        let stage = format!("{}/2: channel mesh {}", k + 1, m.spec.label());
        // The limiting flux's runs are of the incompressible slab only.
        results.push(solve(m, slab, run, &stage, kappa == 0.0)?.0);
    }
    let (c, f) = (&results[0], &results[1]);
    let solver = match (c.c_crit, f.c_crit) {
        (Some(x), Some(y)) => Some((y, (x - y).abs())),
        _ => None,
    };
    let scale = design.flux_scale();
    let verdict = if kappa > 0.0 {
        compressible_verdict(&served, solver, kappa)
    } else {
        incompressible_verdict(&served, solver, c, f, scale, a.units.system())
    };
    Ok(ChannelVerifyOutput {
        geometry: "channel",
        channel_length: l,
        channel_width: w,
        side_walls: "bonded",
        compressibility: kappa,
        surrogate_refusal: served.as_ref().err().map(ToString::to_string),
        surrogate: served.ok(),
        solver_c_crit: solver.map(|s| s.0),
        solver_c_err: solver.map(|s| s.1),
        solver_cutoff: solver.map(|s| s.0 * scale),
        meshes: results,
        verdict,
        units: "SI (m^3/s)",
        flux_scale: scale,
    })
}

type Served = Result<softfuse_design::channel::ChannelCutoff, DesignError>;

/// The incompressible slab's verdict: the solver's fold (or its absence and limiting
/// flux) against the channel surrogate's answer.
fn incompressible_verdict(
    served: &Served,
    solver: Option<(f64, f64)>,
    c: &MeshResult,
    f: &MeshResult,
    scale: f64,
    sys: UnitSystem,
) -> String {
    match (served, solver) {
        (Ok(cut), Some((v, e))) => {
            let diff = (cut.constant.c_crit - v).abs();
            let agree = diff <= e + cut.constant.error;
            format!(
                "solver C_ch = {v:.6} ± {e:.1e} against the surrogate's {:.6} ± {:.1e}: difference {diff:.1e}, {}",
                cut.constant.c_crit,
                cut.constant.error,
                if agree {
                    "within the bars"
                } else {
                    "NOT within the bars"
                }
            )
        }
        (Ok(cut), None) => format!(
            "the surrogate serves C_ch = {:.6}, but the solver's branch does not fold on both meshes ({}): do not use the surrogate's cutoff here",
            cut.constant.c_crit,
            if f.folds {
                "the coarser one does not"
            } else {
                "the quoted one does not"
            }
        ),
        (Err(e), Some((v, err))) => format!(
            "the surrogate refuses ({e}); the solver folds at C_ch = {v:.6} ± {err:.1e} on these meshes"
        ),
        (Err(e), None) => match (c.choke_bracket, f.choke_bracket) {
            (Some(bc), Some(bf)) => {
                let mid = |b: ChokeBracket| 0.5 * (b.settles + b.chokes);
                let err = 0.5 * (bf.chokes - bf.settles) + (mid(bc) - mid(bf)).abs();
                format!(
                    "the surrogate refuses ({e}); the solver agrees there is no steady fold on both meshes, and its runs from rest choke above the limiting flux Lambda_lim = {:.5} ± {err:.1e}, Q_lim = {} ({LIMITING_FLUX_CAVEAT})",
                    mid(bf),
                    softfuse_design::units::format_with_error(
                        Kind::Flux,
                        mid(bf) * scale,
                        err * scale,
                        sys
                    )
                )
            }
            _ => format!("the surrogate refuses ({e}); the solver agrees: no fold on both meshes"),
        },
    }
}

/// A compressible slab's verdict: the table serves the incompressible slab, so the solver's
/// `C_ch(kappa)` is the answer and its shift from the table's value is reported.
fn compressible_verdict(served: &Served, solver: Option<(f64, f64)>, kappa: f64) -> String {
    let table = match served {
        Ok(cut) => format!(
            "the table's incompressible C_ch = {:.6} ± {:.1e}",
            cut.constant.c_crit, cut.constant.error
        ),
        Err(e) => format!("the table refuses the incompressible slab here ({e})"),
    };
    match (solver, served) {
        (Some((v, e)), Ok(cut)) => format!(
            "at G/K = {kappa:.3e} the solver folds at C_ch = {v:.6} ± {e:.1e}, {:+.2} % from {table}: use the solver's cutoff (the table covers kappa = 0 only)",
            100.0 * (v / cut.constant.c_crit - 1.0)
        ),
        (Some((v, e)), Err(_)) => {
            format!("at G/K = {kappa:.3e} the solver folds at C_ch = {v:.6} ± {e:.1e}; {table}")
        }
        (None, _) => format!(
            "at G/K = {kappa:.3e} the branch does not fold on both meshes (the slab is past the channel's critical compressibility, or the channel is too narrow to fold): no steady cutoff; the cell throttles to a nearly closed gap as the flux rises; {table}"
        ),
    }
}
