//! `sweep --vary NAME=LOW..HIGH` of the channel fuse: its cutoff over one input (with
//! `plot` a figure of `Q_c` and its band). Points the surrogate does not serve carry its
//! reason. softfuse-design's `channel_size` does the work.

use super::design::{Takes, refuse_radial_flags};
use crate::AppError;
use crate::design::channel_design_sizing as design_sizing;
use crate::requests::SweepRequest;
use serde::Serialize;
use softfuse_design::DesignError;
use softfuse_design::channel_size::{ChannelParam, ChannelSweepPoint};
use softfuse_design::units;

/// The channel's cutoff over one input.
#[derive(Debug, Serialize)]
pub struct ChannelSweepOutput {
    pub geometry: &'static str,
    pub side_walls: &'static str,
    pub input: ChannelParam,
    pub points: Vec<ChannelSweepPoint>,
    pub units: &'static str,
    /// Whether the points are spaced in the logarithm.
    #[serde(skip)]
    pub log: bool,
}

/// `softfuse sweep --vary NAME=LOW..HIGH --channel-length L --channel-width W ...`: the
/// channel fuse's cutoff over one input (text, CSV or JSON; `--plot` draws `Q_c` with its
/// band). Points the surrogate does not serve carry its reason.
pub fn sweep(args: &SweepRequest) -> Result<ChannelSweepOutput, AppError> {
    use softfuse_design::sweep::parse_axis;
    let a = &args.design;
    refuse_radial_flags(a, Takes::default(), "a channel sweep takes --vary and")?;
    let axes = &args.axes;
    if axes.solve.is_some() || axes.target.is_some() || args.output.is_some() {
        return Err(DesignError::Conflict {
            field: "solve",
            reason: "a channel sweep draws the cutoff over one input; --solve, --target and --output are the radial cell's".into(),
        }
        .into());
    }
    let [vary] = axes.vary.as_slice() else {
        return Err(DesignError::Conflict {
            field: "vary",
            reason: "a channel sweep takes one --vary NAME=LOW..HIGH (channel-length, channel-width, depth, gap, modulus or viscosity)".into(),
        }
        .into());
    };
    let (name, range) = vary.split_once('=').unwrap_or((vary.as_str(), ""));
    let param = ChannelParam::parse(name).ok_or_else(|| DesignError::Input {
        field: "vary",
        given: units::clip(vary),
        reason: "expected channel-length, channel-width, depth, gap, modulus or viscosity for the channel fuse".into(),
    })?;
    // The range's grammar is the radial sweep's; a length is read as the depth's.
    let values = parse_axis(
        &format!("{}={range}", param.radial_name()),
        axes.steps,
        axes.log,
    )?
    .values();
    let design = design_sizing(a, param)?;
    if let Some(p) = &args.plot {
        crate::figure_file::check_figure_path(p)?;
    }
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| AppError::Solver(e.to_string()))?;
    let points = design.sweep(param, &values, surrogate);
    let kind = param.kind();
    if let Some(path) = &args.plot {
        use softfuse_plot::{Axis, Chart, Figure, Panel, Series, Style};
        let served: Vec<_> = points
            .iter()
            .filter_map(|p| p.cutoff.map(|c| (p.value, c)))
            .collect();
        let unit = kind.si_unit();
        let mut chart = Chart::new(
            format!("channel fuse: Q_c against the {}", param.name()),
            if axes.log {
                Axis::log(format!("{} ({unit})", param.name()))
            } else {
                Axis::linear(format!("{} ({unit})", param.name()))
            },
            Axis::linear("cutoff flux Q_c (mL/min)"),
        );
        let ml = 6e7;
        chart.series.push(Series::new(
            "Q_c and its band",
            served.iter().map(|(v, c)| (*v, c.cutoff * ml)).collect(),
            Style::Band {
                low: served
                    .iter()
                    .map(|(_, c)| (c.cutoff - c.cutoff_error) * ml)
                    .collect(),
                high: served
                    .iter()
                    .map(|(_, c)| (c.cutoff + c.cutoff_error) * ml)
                    .collect(),
            },
        ));
        crate::figure_file::write_figure(&Figure::single(Panel::Chart(chart)), path)?;
    }
    Ok(ChannelSweepOutput {
        geometry: "channel",
        side_walls: "bonded",
        input: param,
        points,
        units: "SI (m, Pa, Pa s, m^3/s)",
        log: axes.log,
    })
}
