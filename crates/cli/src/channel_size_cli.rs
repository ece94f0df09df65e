//! `softfuse size PARAM --target Q --channel-length L --channel-width W ...`: the channel
//! fuse's gap, modulus, viscosity, depth, width or length for a target cutoff, every
//! solution with its band. No physics: softfuse-design's `channel_size` does the work.

use crate::Failure;
use crate::args::SizeArgs;
use crate::design_cli::{f, with_error};
use crate::report;
use softfuse_design::DesignError;
use softfuse_design::channel::{ChannelDesign, ChannelText};
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::units::{self, Kind};
use std::fmt::Write as _;

pub(crate) fn size(args: &SizeArgs) -> Result<(), Failure> {
    let a = &args.design;
    let param = args.parameter.channel().ok_or(DesignError::Conflict {
        field: "radius",
        reason: "the channel fuse has no radius: size gap, modulus, viscosity, depth, channel-width or channel-length".into(),
    })?;
    crate::channel_cli::refuse_radial_flags(a, false, "sizing the channel fuse takes --target,")?;
    let target = units::parse("target", Kind::Flux, &args.target)?;
    let given = |p: ChannelParam, v: Option<&'static str>, text: Option<&str>| -> Option<String> {
        text.map(str::to_string)
            .or_else(|| (p == param).then(|| v.unwrap_or_default().to_string()))
    };
    let ph = Some(param.stand_in());
    let texts = [
        given(ChannelParam::Length, ph, a.channel_length.as_deref()),
        given(ChannelParam::Width, ph, a.channel_width.as_deref()),
        given(ChannelParam::Depth, ph, a.depth.as_deref()),
        given(ChannelParam::Gap, ph, a.gap.as_deref()),
        given(ChannelParam::Modulus, ph, a.modulus.as_deref()),
        given(ChannelParam::Viscosity, ph, a.viscosity.as_deref()),
    ];
    let design = ChannelDesign::parse(&ChannelText {
        length: texts[0].as_deref(),
        width: texts[1].as_deref(),
        depth: texts[2].as_deref(),
        gap: texts[3].as_deref(),
        modulus: texts[4].as_deref(),
        viscosity: texts[5].as_deref(),
    })?;
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| Failure::Solver(e.to_string()))?;
    let sizing = design.size(param, target, surrogate)?;
    if a.json {
        report::print_json(&serde_json::json!({
            "geometry": "channel",
            "side_walls": "bonded",
            "sizing": sizing,
            "units": "SI (m, Pa, Pa s, m^3/s)",
        }))?;
        return Ok(());
    }
    let sys = a.units.system();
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
    print!("{s}");
    Ok(())
}
