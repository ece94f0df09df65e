//! `softfuse size PARAM --target Q --channel-length L --channel-width W ...` as text (the
//! channel fuse's gap, modulus, viscosity, depth, width or length for a target cutoff,
//! every solution with its band; softfuse-app sizes it); and `softfuse sweep --vary NAME=LOW..HIGH` with the channel's
//! flags, its cutoff over one input. No physics: softfuse-design's `channel_size` does
//! the work.

use crate::Failure;
use crate::design_cli::{f, with_error};
use softfuse_app::design::{ChannelSizeOutput, channel_design_sizing as design_sizing};
use softfuse_design::DesignError;
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::units::{self, Kind};
use std::fmt::Write as _;

/// The channel sizing as text.
pub(crate) fn size_text(
    out: &ChannelSizeOutput,
    sys: softfuse_design::units::UnitSystem,
) -> String {
    let (param, target, sizing) = (out.parameter, out.target, &out.sizing);
    let kind = match param {
        ChannelParam::Modulus => Kind::Pressure,
        ChannelParam::Viscosity => Kind::Viscosity,
        _ => Kind::Length,
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "sizing the channel fuse's {} for a cutoff Q_c = {} (bonded side walls)",
        param.name(),
        f(Kind::Flux, target, sys)
    );
    for (k, sol) in sizing.solutions.iter().enumerate() {
        let c = &sol.cutoff;
        let _ = writeln!(
            s,
            "{} {:<14} = {}   (L/d = {:.4}, W/d = {:.4}, C_ch = {} ± {}, Q_c = {})",
            if k == 0 { "solution" } else { "another " },
            param.name(),
            with_error(kind, sol.value, sol.band, sys),
            c.length_ratio,
            c.width_ratio,
            units::significant(c.constant.c_crit, 6),
            units::sci(c.constant.error, 2),
            with_error(Kind::Flux, c.cutoff, c.cutoff_error, sys)
        );
        for w in c.warnings() {
            let _ = writeln!(s, "  ! {w}");
        }
        if sol.band > 0.5 * sol.value {
            let _ = writeln!(
                s,
                "  ! the cutoff barely depends on the {} here (its band is {:.0} % of the value): set the cutoff with another input",
                param.name(),
                100.0 * sol.band / sol.value
            );
        }
    }
    s
}

/// `softfuse sweep --vary NAME=LOW..HIGH --channel-length L --channel-width W ...`: the
/// channel fuse's cutoff over one input (text, CSV or JSON; `--plot` draws `Q_c` with its
/// band). Points the surrogate does not serve carry its reason.
pub(crate) fn sweep(args: &crate::args::SweepArgs) -> Result<(), Failure> {
    use softfuse_design::sweep::parse_axis;
    let a = &args.design;
    softfuse_app::channel::design::refuse_radial_flags(
        a,
        softfuse_app::channel::design::Takes::default(),
        "a channel sweep takes --vary and",
    )?;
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
        softfuse_app::figure_file::check_figure_path(p)?;
    }
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| Failure::Solver(e.to_string()))?;
    let points = design.sweep(param, &values, surrogate);
    let sys = a.units.system();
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
        softfuse_app::figure_file::write_figure(&Figure::single(Panel::Chart(chart)), path)?;
    }
    if a.json {
        crate::report::print_json(&serde_json::json!({
            "geometry": "channel",
            "side_walls": "bonded",
            "input": param,
            "points": points,
            "units": "SI (m, Pa, Pa s, m^3/s)",
        }))?;
        return Ok(());
    }
    let mut s = String::new();
    if args.csv {
        let _ = writeln!(
            s,
            "{}_{},length_ratio,width_ratio,c_ch,c_ch_error,cutoff_m3_per_s,cutoff_error_m3_per_s,error",
            param.name().replace('-', "_"),
            kind.si_unit().replace(['.', '^', '/'], "_")
        );
        for p in &points {
            match (&p.cutoff, &p.error) {
                (Some(c), _) => {
                    let _ = writeln!(
                        s,
                        "{:.10e},{:.10e},{:.10e},{:.10e},{:.6e},{:.10e},{:.6e},",
                        p.value,
                        c.length_ratio,
                        c.width_ratio,
                        c.constant.c_crit,
                        c.constant.error,
                        c.cutoff,
                        c.cutoff_error
                    );
                }
                (None, e) => {
                    let _ = writeln!(
                        s,
                        "{:.10e},,,,,,,\"{}\"",
                        p.value,
                        e.as_deref().unwrap_or_default().replace('"', "'")
                    );
                }
            }
        }
        print!("{s}");
        return Ok(());
    }
    let _ = writeln!(
        s,
        "channel fuse (bonded side walls): Q_c against the {} ({} points)",
        param.name(),
        points.len()
    );
    for p in &points {
        match (&p.cutoff, &p.error) {
            (Some(c), _) => {
                let _ = writeln!(
                    s,
                    "  {:<14} L/d = {:>8.4}  W/d = {:>8.4}  C_ch = {} ± {}  Q_c = {}",
                    f(kind, p.value, sys),
                    c.length_ratio,
                    c.width_ratio,
                    units::significant(c.constant.c_crit, 6),
                    units::sci(c.constant.error, 2),
                    with_error(Kind::Flux, c.cutoff, c.cutoff_error, sys)
                );
            }
            (None, e) => {
                let _ = writeln!(
                    s,
                    "  {:<14} not served: {}",
                    f(kind, p.value, sys),
                    e.as_deref().unwrap_or_default()
                );
            }
        }
    }
    print!("{s}");
    Ok(())
}
