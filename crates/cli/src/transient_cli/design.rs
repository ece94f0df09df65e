//! Time runs of a design as text in the user's units and as CSV in SI.

use super::{INCONCLUSIVE, closure_note, samples_csv, steps_line};
use softfuse_design::timerun::{
    ChokePoint, Drive, Outcome, SAMPLE_SI_UNITS, Sample, TimeFluxCurve, TimeRun,
};
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

fn design_outcome_text(o: &Outcome, sys: UnitSystem) -> String {
    let t = |v| units::format_digits(Kind::Time, v, sys, 6);
    match *o {
        Outcome::Steady { time } => format!("reached a steady state at t = {}", t(time)),
        Outcome::Choked { time, threshold } => format!(
            "CHOKED: minimum gap {} at t_choke = {}",
            units::format_digits(Kind::Length, threshold, sys, 3),
            t(time)
        ),
        Outcome::EndTime { time } => format!("still evolving at the end time t = {}", t(time)),
    }
}

pub(super) fn design_text(run: &TimeRun, sys: UnitSystem) -> String {
    let mut s = String::new();
    let q = |v| units::format(Kind::Flux, v, sys);
    let what = match run.drive {
        Drive::PressureDrop {
            pressure_drop,
            inlet_radius,
        } => format!(
            "constant pressure drop {} from r_in = {} (used {}) to the rim",
            units::format(Kind::Pressure, pressure_drop, sys),
            units::format(Kind::Length, inlet_radius, sys),
            run.inlet_radius_used
                .map_or("-".into(), |r| units::format(Kind::Length, r, sys))
        ),
        _ => format!(
            "constant flux Q = {} (Q/Q_c = {}, solver Q_c = {})",
            run.flux.map_or("-".into(), q),
            run.flux_ratio
                .map_or("-".into(), |r| units::significant(r, 5)),
            run.critical_flux.map_or("-".into(), q)
        ),
    };
    let _ = writeln!(
        s,
        "time evolution from the undeformed cell (A = {}), {what}, mesh {}",
        units::significant(run.aspect_ratio, 5),
        run.mesh
    );
    let _ = writeln!(s, "{}", design_outcome_text(&run.outcome, sys));
    if run.inconclusive {
        let _ = writeln!(s, "{INCONCLUSIVE}");
    }
    if let Some(note) = closure_note(run.closure.as_ref()) {
        let _ = writeln!(s, "{note}");
    }
    let _ = writeln!(
        s,
        "{}; t* = 12 mu d^3/(G b^3) = {}",
        steps_line(
            run.steps,
            run.rejected_steps,
            run.newton_iterations,
            run.seconds,
            run.stagnant_steps
        ),
        units::format_digits(Kind::Time, run.time_scale, sys, 4)
    );
    // One unit per column, from the run's typical magnitudes.
    let last = run.samples.last().copied();
    let first = run.samples.first().copied();
    let typical = |f: fn(&Sample) -> f64, s: Option<Sample>| s.map_or(1.0, |p| f(&p));
    let tu = units::display(Kind::Time, typical(|p| p.time, last), sys).1;
    let gu = units::display(Kind::Length, typical(|p| p.min_gap, first), sys).1;
    let fu = units::display(
        Kind::Length,
        run.samples
            .iter()
            .filter_map(|p| p.front)
            .fold(0.0, f64::max),
        sys,
    )
    .1;
    let qu = units::display(
        Kind::Flux,
        run.samples
            .iter()
            .map(|p| p.flux_in.abs())
            .fold(0.0, f64::max),
        sys,
    )
    .1;
    let _ = writeln!(
        s,
        "{:>13} {:>12} {:>13} {:>12} {:>12} {:>12}",
        format!("t [{tu}]"),
        format!("w(0) [{gu}]"),
        format!("min gap [{gu}]"),
        format!("r_f [{fu}]"),
        format!("in [{qu}]"),
        format!("out [{qu}]")
    );
    let col = |v: f64, unit: &str| units::significant(units::value_in(v, unit), 5);
    let n = run.samples.len();
    let every = n.div_ceil(30).max(1);
    for (k, p) in run.samples.iter().enumerate() {
        if k % every != 0 && k + 1 != n {
            continue;
        }
        let _ = writeln!(
            s,
            "{:>13} {:>12} {:>13} {:>12} {:>12} {:>12}",
            col(p.time, tu),
            p.central_deflection.map_or("-".into(), |w| col(w, gu)),
            col(p.min_gap, gu),
            p.front.map_or("-".into(), |r| col(r, fu)),
            col(p.flux_in, qu),
            col(p.outflux, qu)
        );
    }
    s
}

/// Every step of a design's run, SI columns named with their units.
pub(super) fn design_csv(run: &TimeRun) -> String {
    let header: Vec<String> = Sample::COLUMNS
        .iter()
        .zip(SAMPLE_SI_UNITS)
        .map(|(name, unit)| format!("{name}_{unit}"))
        .collect();
    samples_csv(&header.join(","), run.samples.iter().map(Sample::columns))
}

/// The time-flux curve of a design, in the user's units.
pub(super) fn curve_text(c: &TimeFluxCurve, sys: UnitSystem) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "time-flux characteristic (A = {}, mesh {}): time to choke (minimum gap {}) from the undeformed cell; solver Q_c = {}, t* = {}",
        units::significant(c.aspect_ratio, 5),
        c.mesh,
        units::format_digits(Kind::Length, c.min_gap_threshold, sys, 3),
        units::format_digits(Kind::Flux, c.critical_flux, sys, 6),
        units::format_digits(Kind::Time, c.time_scale, sys, 4)
    );
    let qu = units::display(Kind::Flux, c.critical_flux, sys).1;
    let tu = units::display(
        Kind::Time,
        c.points.first().map_or(1.0, |p| p.choke_time),
        sys,
    )
    .1;
    let _ = writeln!(
        s,
        "{:>8} {:>12} {:>14} {:>13} {:>7} {:>9}",
        "Q/Q_c",
        format!("Q [{qu}]"),
        format!("t_choke [{tu}]"),
        "t_choke [t*]",
        "steps",
        "wall (s)"
    );
    for p in &c.points {
        let _ = writeln!(
            s,
            "{:>8} {:>12} {:>14} {:>13} {:>7} {:>9.3}{}",
            units::significant(p.flux_ratio, 4),
            units::significant(units::value_in(p.flux, qu), 5),
            units::significant(units::value_in(p.choke_time, tu), 5),
            units::significant(p.choke_time_scaled, 5),
            p.steps,
            p.seconds,
            if p.operating {
                "  <- the operating flux"
            } else {
                ""
            }
        );
    }
    if let Some(q) = c.operating_below_cutoff {
        let _ = writeln!(
            s,
            "the operating flux {} is at or below the solver's cutoff: it does not choke",
            units::format(Kind::Flux, q, sys)
        );
    }
    s
}

pub(super) fn curve_csv(points: &[ChokePoint]) -> String {
    let mut s = String::from(
        "flux_ratio,flux_m3_s,choke_time_s,choke_time_t_star,operating,steps,seconds\n",
    );
    for p in points {
        let _ = writeln!(
            s,
            "{},{:.10e},{:.10e},{:.10e},{},{},{:.4}",
            p.flux_ratio,
            p.flux,
            p.choke_time,
            p.choke_time_scaled,
            p.operating,
            p.steps,
            p.seconds
        );
    }
    s
}
