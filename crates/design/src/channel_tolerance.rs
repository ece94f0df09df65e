//! The channel fuse's worst case over its tolerances (`--tol gap=5um --tol
//! channel-width=2%`): the cutoff at every corner of the tolerance box (and at the
//! nominal value of the inputs that move `L/d` and `W/d`, where `C_ch` can have an
//! interior extremum), the rated flux (no device in the box cuts off below it, even at
//! the low edge of the surrogate's band) and the flux above which every device does;
//! and the same box sampled (`--samples`) by the radial cell's seeded Halton sequence.

use crate::channel::{ChannelCutoff, ChannelDesign};
use crate::channel_size::ChannelParam;
use crate::error::DesignError;
use crate::sampling::{SampleSpec, Sampled, checked_shifts, draw_between, halton};
use crate::tolerance::{Distribution, parse_tolerance};
use crate::units;
use serde::Serialize;
use softfuse_surrogate::channel::ChannelSurrogate;

/// Bounds of one channel input (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelTolerance {
    pub parameter: ChannelParam,
    pub low: f64,
    pub high: f64,
    /// How it is sampled (`--samples`); the worst case uses `[low, high]`.
    pub distribution: Distribution,
}

/// The worst case of the channel's cutoff over the tolerance box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelToleranceBand {
    pub tolerances: Vec<ChannelTolerance>,
    /// Smallest and largest `Q_c` over the box (m^3/s) and where they occur.
    pub cutoff_min: ChannelCutoff,
    pub cutoff_max: ChannelCutoff,
    /// Below this flux no device in the box cuts off, even at the low edge of the band.
    pub rated_flux: f64,
    /// Above this flux every device in the box cuts off, even at the high edge.
    pub guaranteed_choke_flux: f64,
    pub evaluations: usize,
}

/// A channel tolerance as typed, `NAME=SPEC` with the names of the channel's inputs
/// (`channel-length`, `channel-width`, `depth`, `gap`, `modulus`, `viscosity`) and the
/// radial cell's specs (`5um`, `±5um`, `10%`, `normal:2um`: a normal one's box is its
/// three standard deviations).
pub fn parse_channel_tolerance(
    text: &str,
    design: &ChannelDesign,
) -> Result<ChannelTolerance, DesignError> {
    let bad = |reason: String| DesignError::Input {
        field: "tol",
        given: units::clip(text),
        reason,
    };
    let (name, spec) = text
        .split_once('=')
        .ok_or_else(|| bad("expected name=value, e.g. gap=5um or channel-width=2%".into()))?;
    let parameter = ChannelParam::parse(name).ok_or_else(|| {
        bad(format!(
            "unknown parameter `{}` for the channel fuse; expected channel-length, channel-width, depth, gap, modulus or viscosity",
            units::clip(name.trim())
        ))
    })?;
    // The spec's grammar is the radial cell's; a length's is read as the depth's.
    let (_, spec) =
        parse_tolerance(&format!("{}={spec}", parameter.radial_name())).map_err(|e| match e {
            DesignError::Input { reason, .. } => bad(reason),
            other => other,
        })?;
    let nominal = parameter.value_of(design);
    let (delta, distribution) = crate::tolerance::spread_of(spec, nominal);
    if !(delta.is_finite() && delta >= 0.0 && delta < nominal) {
        return Err(bad(format!(
            "the tolerance must be smaller than the nominal {} ({nominal:.4e} SI)",
            parameter.name()
        )));
    }
    Ok(ChannelTolerance {
        parameter,
        low: nominal - delta,
        high: nominal + delta,
        distribution,
    })
}

/// Every `--tol` entry (each a comma list) read as a channel tolerance of `design`.
pub fn parse_channel_tolerances(
    entries: &[String],
    design: &ChannelDesign,
) -> Result<Vec<ChannelTolerance>, DesignError> {
    entries
        .iter()
        .flat_map(|t| t.split(','))
        .map(|t| parse_channel_tolerance(t.trim(), design))
        .collect()
}

/// The worst case over the box of `tolerances` (one per input; a repeated input is
/// refused). Every design in the box must be served by the channel surrogate: where one is
/// not (a corner that does not fold, or leaves the table), the band is refused with it.
pub fn channel_tolerance_band(
    design: &ChannelDesign,
    tolerances: &[ChannelTolerance],
    s: &ChannelSurrogate,
) -> Result<ChannelToleranceBand, DesignError> {
    for (k, t) in tolerances.iter().enumerate() {
        if tolerances[..k].iter().any(|u| u.parameter == t.parameter) {
            return Err(DesignError::Conflict {
                field: "tol",
                reason: format!("{} is toleranced twice", t.parameter.name()),
            });
        }
    }
    // The levels of each input: its ends, and its nominal value where it moves the ratios.
    let levels: Vec<Vec<f64>> = tolerances
        .iter()
        .map(|t| match t.parameter {
            ChannelParam::Depth | ChannelParam::Width | ChannelParam::Length => {
                vec![t.low, t.parameter.value_of(design), t.high]
            }
            _ => vec![t.low, t.high],
        })
        .collect();
    let total: usize = levels.iter().map(Vec::len).product();
    let nominal = design.cutoff(s)?;
    let (mut lo, mut hi) = (nominal, nominal);
    let (mut rated, mut guaranteed) = (
        nominal.cutoff - nominal.cutoff_error,
        nominal.cutoff + nominal.cutoff_error,
    );
    for index in 0..total {
        let mut d = *design;
        let mut rest = index;
        for (t, l) in tolerances.iter().zip(&levels) {
            d = t.parameter.with_value(&d, l[rest % l.len()]);
            rest /= l.len();
        }
        let c = d.cutoff(s).map_err(|e| DesignError::Conflict {
            field: "tol",
            reason: format!(
                "within the tolerances the channel fuse has no served cutoff (at L/d = {:.3}, W/d = {:.3}: {e})",
                d.ratios().0,
                d.ratios().1
            ),
        })?;
        if c.cutoff < lo.cutoff {
            lo = c;
        }
        if c.cutoff > hi.cutoff {
            hi = c;
        }
        rated = rated.min(c.cutoff - c.cutoff_error);
        guaranteed = guaranteed.max(c.cutoff + c.cutoff_error);
    }
    Ok(ChannelToleranceBand {
        tolerances: tolerances.to_vec(),
        cutoff_min: lo,
        cutoff_max: hi,
        rated_flux: rated,
        guaranteed_choke_flux: guaranteed,
        evaluations: total,
    })
}

/// Draws `spec.samples` designs from the tolerances' distributions (uniform over the
/// box, or normal truncated at it) and evaluates each with the channel surrogate. A
/// sampled design the surrogate does not serve is refused with it.
pub fn channel_samples(
    design: &ChannelDesign,
    tolerances: &[ChannelTolerance],
    band: &ChannelToleranceBand,
    spec: SampleSpec,
    s: &ChannelSurrogate,
) -> Result<Sampled, DesignError> {
    let samples = spec.samples;
    let shifts = checked_shifts(spec, tolerances.len())?;
    let mut inputs: Vec<Vec<f64>> = vec![Vec::with_capacity(samples); tolerances.len()];
    let mut values = Vec::with_capacity(samples);
    for k in 0..samples {
        let mut d = *design;
        for (j, u) in halton(k as u64 + 1, &shifts).enumerate() {
            let t = &tolerances[j];
            let v = draw_between(
                t.low,
                t.high,
                t.distribution,
                t.parameter.value_of(design),
                u,
            );
            d = t.parameter.with_value(&d, v);
            inputs[j].push(v);
        }
        let c = d.cutoff(s).map_err(|e| DesignError::Conflict {
            field: "tol",
            reason: format!("a sampled channel fuse has no served cutoff ({e})"),
        })?;
        values.push(c.cutoff);
    }
    let names = tolerances.iter().map(|t| t.parameter.name());
    Ok(Sampled::of_draws(
        spec,
        values,
        names.zip(inputs).collect(),
        Some((band.cutoff_min.cutoff, band.cutoff_max.cutoff)),
        None,
    ))
}
