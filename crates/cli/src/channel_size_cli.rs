//! The channel fuse's `size` and `sweep` as text: the gap, modulus, viscosity, depth,
//! width or length for a target cutoff (every solution with its band), and the cutoff
//! over one input (text or CSV). softfuse-app runs both; no physics.

use crate::design_cli::{f, with_error};
use softfuse_app::channel::sweep::ChannelSweepOutput;
use softfuse_app::design::ChannelSizeOutput;
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// The channel sizing as text.
pub(crate) fn size_text(out: &ChannelSizeOutput, sys: UnitSystem) -> String {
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

/// The channel sweep as CSV or text.
pub(crate) fn sweep_text(out: &ChannelSweepOutput, csv: bool, sys: UnitSystem) -> String {
    let (param, points) = (out.input, &out.points);
    let kind = param.kind();
    let mut s = String::new();
    if csv {
        let _ = writeln!(
            s,
            "{}_{},length_ratio,width_ratio,c_ch,c_ch_error,cutoff_m3_per_s,cutoff_error_m3_per_s,error",
            param.name().replace('-', "_"),
            kind.si_unit().replace(['.', '^', '/'], "_")
        );
        for p in points {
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
        return s;
    }
    let _ = writeln!(
        s,
        "channel fuse (bonded side walls): Q_c against the {} ({} points)",
        param.name(),
        points.len()
    );
    for p in points {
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
    s
}
