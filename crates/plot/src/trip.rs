//! The trip's figures: the fuse's law (the inlet pressure against the flux through the
//! trip, the hysteresis loop close up, the minimum gap) and a time run's inlet pressure
//! and minimum gap against time (the supply's run), from given series.

use crate::figures::unit_for;
use crate::{Axis, Chart, Figure, Legend, Mark, Panel, Series, Style};
use softfuse_design::timerun::TimeRun;
use softfuse_design::units::{self, Kind, UnitSystem};

/// The fuse's law: the inlet pressure against the flux along the whole branch (open,
/// unstable middle, throttled), the cutoff and the reset marked: the hysteresis loop; and
/// the minimum gap along the same branch.
pub fn law(l: &softfuse_design::law::FuseLaw, system: UnitSystem) -> Figure {
    use softfuse_design::law::BranchPart;
    let top_q = l.points.iter().map(|p| p.flux).fold(0.0, f64::max);
    let top_p = l.points.iter().map(|p| p.pressure).fold(0.0, f64::max);
    let (fq, uq) = unit_for(Kind::Flux, top_q, system);
    let (fp, up) = unit_for(Kind::Pressure, top_p, system);
    let (fg, ug) = unit_for(
        Kind::Length,
        l.points.first().map_or(1.0, |p| p.min_gap),
        system,
    );
    let part = |which: BranchPart, y: &dyn Fn(&softfuse_design::law::LawPoint) -> f64| {
        // Each part with the last point of the one before it on the branch, so a traced
        // curve is unbroken; a served law has no unstable part, and the throttled branch
        // is not joined to the open one.
        let before = |part: BranchPart| match part {
            BranchPart::Open => None,
            BranchPart::Unstable => Some(BranchPart::Open),
            BranchPart::Throttled => Some(BranchPart::Unstable),
        };
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for (k, p) in l.points.iter().enumerate() {
            if p.part == which {
                if let Some(q) = k.checked_sub(1).map(|j| &l.points[j])
                    && pts.is_empty()
                    && Some(q.part) == before(which)
                {
                    pts.push((q.flux * fq, y(q)));
                }
                pts.push((p.flux * fq, y(p)));
            }
        }
        pts
    };
    let marks = || {
        let mut m = vec![Mark::Vertical {
            x: l.critical_flux * fq,
            label: format!(
                "Q_c = {}",
                units::format(Kind::Flux, l.critical_flux, system)
            ),
            colour: 3,
        }];
        if let Some(r) = l.reset_flux {
            m.push(Mark::Vertical {
                x: r * fq,
                label: format!("reset Q_r = {}", units::format(Kind::Flux, r, system)),
                colour: 2,
            });
        }
        m
    };
    let chart = |title: String,
                 ylabel: String,
                 y: &dyn Fn(&softfuse_design::law::LawPoint) -> f64,
                 window: Option<(f64, f64)>| {
        let x = Axis::linear(format!("flux Q [{uq}]"));
        let x = match window {
            Some((lo, hi)) => x.with_range(lo * fq, hi * fq),
            None => x,
        };
        let mut c = Chart::new(title, x, Axis::linear(ylabel));
        c.legend = Legend::UpperLeft;
        for (which, name, style, colour) in [
            (BranchPart::Open, "open (below the cutoff)", Style::Line, 0),
            (
                BranchPart::Unstable,
                "unstable (never reached)",
                Style::Dashed,
                4,
            ),
            (BranchPart::Throttled, "throttled (tripped)", Style::Line, 1),
        ] {
            let pts: Vec<(f64, f64)> = part(which, y)
                .into_iter()
                .filter(|p| window.is_none_or(|(lo, hi)| p.0 >= lo * fq && p.0 <= hi * fq))
                .collect();
            if !pts.is_empty() {
                let mut s = Series::new(name, pts, style);
                s.colour = colour;
                c.series.push(s);
            }
        }
        c.marks.extend(marks());
        c
    };
    let pressure = chart(
        format!(
            "the fuse's law at r_in = {} ({})",
            units::format(Kind::Length, l.inlet_radius, system),
            if l.source == "surrogate" {
                "surrogate".to_string()
            } else {
                format!("{} mesh", l.mesh)
            }
        ),
        format!("inlet pressure [{up}]"),
        &|p| p.pressure * fp,
        None,
    );
    // The loop is narrow (the reset lies within about 1 % of the cutoff): a close-up of
    // three times its width on either side.
    let width = l.reset_flux.map_or(0.01 * l.critical_flux, |r| {
        (l.critical_flux - r).max(1e-4 * l.critical_flux)
    });
    let window = (l.critical_flux - 3.0 * width, l.critical_flux + 3.0 * width);
    let loop_close_up = chart(
        "the hysteresis loop, close up".into(),
        format!("inlet pressure [{up}]"),
        &|p| p.pressure * fp,
        Some(window),
    );
    let gap = chart(
        "minimum gap along the branch".into(),
        format!("minimum gap [{ug}]"),
        &|p| p.min_gap * fg,
        None,
    );
    Figure {
        panels: vec![
            Panel::Chart(pressure),
            Panel::Chart(loop_close_up),
            Panel::Chart(gap),
        ],
        weights: vec![3, 3, 2],
        width: 1400,
        height: 520,
    }
}

/// A time run's inlet pressure and minimum gap against time (every accepted step), with
/// the time to trip and the pump's stall marked when there are any.
pub fn time_run(run: &TimeRun, system: UnitSystem) -> Figure {
    let samples: Vec<(f64, f64, f64)> = run
        .samples
        .iter()
        .filter_map(|s| s.inlet_pressure.map(|p| (s.time, p, s.min_gap)))
        .collect();
    time_series(&samples, run.trip_time, run.stalled_at, system)
}

/// The inlet pressure and minimum gap against time from `(time s, pressure Pa, minimum
/// gap m)` samples (a run's, or a run's so far), the trip and the stall marked.
pub fn time_series(
    samples: &[(f64, f64, f64)],
    trip_time: Option<f64>,
    stalled_at: Option<f64>,
    system: UnitSystem,
) -> Figure {
    let last = samples.last().map_or(1.0, |s| s.0);
    let (ft, ut) = unit_for(Kind::Time, last.max(1e-30), system);
    let peak = samples.iter().map(|s| s.1).fold(0.0, f64::max);
    let (fp, up) = unit_for(Kind::Pressure, peak.max(1e-30), system);
    let first_gap = samples.first().map_or(1.0, |s| s.2);
    let (fg, ug) = unit_for(Kind::Length, first_gap.max(1e-30), system);
    let marks = || {
        let mut m = Vec::new();
        if let Some(t) = trip_time {
            m.push(Mark::Vertical {
                x: t * ft,
                label: format!("trips at {}", units::format(Kind::Time, t, system)),
                colour: 3,
            });
        }
        if let Some(t) = stalled_at {
            m.push(Mark::Vertical {
                x: t * ft,
                label: format!(
                    "the pump stalls at {}",
                    units::format(Kind::Time, t, system)
                ),
                colour: 2,
            });
        }
        m
    };
    // Log time: a trip takes seconds, the settling after it minutes or hours.
    let chart = |title: &str, label: String, name: &str, pts: Vec<(f64, f64)>, colour| {
        // Seven decades before the end (the first steps are far shorter).
        let from = last * ft * 1e-7;
        let pts = pts.into_iter().filter(|p| p.0 > from).collect();
        let mut c = Chart::new(
            title,
            Axis::log(format!("time t [{ut}], log scale")),
            Axis::linear(label),
        );
        c.legend = Legend::UpperLeft;
        c.series
            .push(Series::new(name, pts, Style::Line).colour(colour));
        c.marks.extend(marks());
        Panel::Chart(c)
    };
    Figure {
        panels: vec![
            chart(
                "inlet pressure against time",
                format!("inlet pressure [{up}]"),
                "inlet pressure",
                samples.iter().map(|s| (s.0 * ft, s.1 * fp)).collect(),
                0,
            ),
            chart(
                "minimum gap against time",
                format!("minimum gap [{ug}]"),
                "minimum gap",
                samples.iter().map(|s| (s.0 * ft, s.2 * fg)).collect(),
                1,
            ),
        ],
        weights: vec![1, 1],
        width: 1200,
        height: 480,
    }
}

/// The times of a compressible slab's full-solver runs against the overload: the time to
/// trip (or to choke, where a run choked) at each `(Q/Q_c, time s)`, on the time-current
/// figure's axes; there is no surrogate curve for such a slab.
pub fn trip_times(runs: &[(f64, f64)], critical_flux: f64, system: UnitSystem) -> Figure {
    let reference = runs.iter().map(|p| p.1).fold(0.0, f64::max);
    let (k, unit) = unit_for(Kind::Time, reference.max(1e-30), system);
    let mut c = Chart::new(
        format!(
            "time to trip (Q_c = {}, full solver)",
            units::format(Kind::Flux, critical_flux, system)
        ),
        Axis::log("flux ratio Q/Q_c (log scale of the overload Q/Q_c - 1)").with_label_offset(1.0),
        Axis::log(format!("time to trip ({unit})")),
    );
    c.series.push(
        Series::new(
            "full solver",
            runs.iter().map(|p| (p.0 - 1.0, k * p.1)).collect(),
            Style::Points,
        )
        .colour(3),
    );
    Figure::single(Panel::Chart(c))
}
