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
        Drive::Syringe {
            flux,
            compliance,
            stall_pressure,
            inlet_radius,
        } => format!(
            "a syringe pump at {} into a compliance of {}{} at the port r_in = {} (solver Q_c = {})",
            q(flux),
            units::format(Kind::Compliance, compliance, sys),
            stall_pressure.map_or(String::new(), |p| format!(
                ", stalling at {}",
                units::format(Kind::Pressure, p, sys)
            )),
            units::format(Kind::Length, inlet_radius, sys),
            run.critical_flux.map_or("-".into(), q)
        ),
        Drive::Source {
            pressure,
            resistance,
            inlet_radius,
        } => format!(
            "a pressure source of {} behind a resistance of {} at the port r_in = {}",
            units::format(Kind::Pressure, pressure, sys),
            units::format(Kind::Resistance, resistance, sys),
            units::format(Kind::Length, inlet_radius, sys)
        ),
        _ => format!(
            "constant flux Q = {} (Q/Q_c = {}, solver Q_c = {})",
            run.flux.map_or("-".into(), q),
            run.flux_ratio
                .map_or("-".into(), |r| units::significant(r, 5)),
            run.critical_flux.map_or("-".into(), q)
        ),
    };
    let from = match (run.start_flux, run.started_throttled) {
        (Some(q0), Some(throttled)) => format!(
            "the {} steady state at Q0 = {}",
            if throttled { "throttled" } else { "open" },
            q(q0)
        ),
        _ => "the undeformed cell".to_string(),
    };
    let _ = writeln!(
        s,
        "time evolution from {from} (A = {}), {what}, mesh {}",
        units::significant(run.aspect_ratio, 5),
        run.mesh
    );
    let _ = writeln!(s, "{}", design_outcome_text(&run.outcome, sys));
    if let Some(trip) = trip_text(run, sys) {
        let _ = writeln!(s, "{trip}");
    }
    if matches!(run.drive, Drive::Syringe { .. } | Drive::Source { .. })
        && let Some(last) = run.samples.last()
    {
        let peak = run
            .samples
            .iter()
            .filter_map(|p| p.inlet_pressure)
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "supply: peak inlet pressure {}, flux into the cell at the end {}, volume passed {} µL{}",
            units::format(Kind::Pressure, peak, sys),
            q(last.flux_in),
            units::significant(last.outflow * 1e9, 5),
            run.stalled_at.map_or(String::new(), |t| format!(
                "; the pump STALLED at t = {}",
                units::format_digits(Kind::Time, t, sys, 4)
            ))
        );
    }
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
    let pu = units::display(
        Kind::Pressure,
        run.samples
            .iter()
            .filter_map(|p| p.inlet_pressure)
            .fold(0.0, f64::max),
        sys,
    )
    .1;
    if let Some(r) = run.pressure_radius {
        let _ = writeln!(
            s,
            "p_in: the pressure at the inlet port r_in = {} (a mesh vertex) from the run's own pressure field, the rim at zero",
            units::format(Kind::Length, r, sys)
        );
    }
    let _ = writeln!(
        s,
        "{:>13} {:>12} {:>13} {:>12} {:>12} {:>12} {:>12}",
        format!("t [{tu}]"),
        format!("w(0) [{gu}]"),
        format!("min gap [{gu}]"),
        format!("r_f [{fu}]"),
        format!("in [{qu}]"),
        format!("out [{qu}]"),
        format!("p_in [{pu}]")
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
            "{:>13} {:>12} {:>13} {:>12} {:>12} {:>12} {:>12}",
            col(p.time, tu),
            p.central_deflection.map_or("-".into(), |w| col(w, gu)),
            col(p.min_gap, gu),
            p.front.map_or("-".into(), |r| col(r, fu)),
            col(p.flux_in, qu),
            col(p.outflux, qu),
            p.inlet_pressure.map_or("-".into(), |v| col(v, pu))
        );
    }
    s
}

/// What a compressible slab's run above the cutoff did: it tripped into the throttled
/// steady state it settled in (`None` for any other run).
fn trip_text(run: &TimeRun, sys: UnitSystem) -> Option<String> {
    let Outcome::Steady { time } = run.outcome else {
        return None;
    };
    if run.compressibility <= 0.0 || run.inconclusive || run.flux_ratio.is_none_or(|r| r <= 1.0) {
        return None;
    }
    let last = run.samples.last()?;
    let pressure = |v: Option<f64>| v.map_or("-".into(), |p| units::format(Kind::Pressure, p, sys));
    let peak = run
        .samples
        .iter()
        .filter_map(|p| p.inlet_pressure)
        .fold(f64::NAN, f64::max);
    Some(format!(
        "TRIPPED{}: above the cutoff the slab (G/K = {:.3e}) does not seal; the cell settled at t = {} in a throttled steady state: minimum gap {}, inlet pressure {} (peak {}), still passing the whole flux",
        run.trip_time.map_or(String::new(), |t| format!(
            " at t = {} (inlet pressure at 90 % of its final value)",
            units::format_digits(Kind::Time, t, sys, 4)
        )),
        run.compressibility,
        units::format_digits(Kind::Time, time, sys, 4),
        units::format_digits(Kind::Length, last.min_gap, sys, 4),
        pressure(last.inlet_pressure),
        pressure(Some(peak).filter(|p| p.is_finite())),
    ))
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
        "time-flux characteristic (A = {}, mesh {}): {} from the undeformed cell; solver Q_c = {}, t* = {}",
        units::significant(c.aspect_ratio, 5),
        c.mesh,
        c.criterion(sys),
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
    let t = if c.points.iter().any(|p| p.throttled.is_some()) {
        "t_trip"
    } else {
        "t_choke"
    };
    let _ = writeln!(
        s,
        "{:>8} {:>12} {:>14} {:>13} {:>7} {:>9}",
        "Q/Q_c",
        format!("Q [{qu}]"),
        format!("{t} [{tu}]"),
        format!("{t} [t*]"),
        "steps",
        "wall (s)"
    );
    for p in &c.points {
        let throttled = p.throttled.map_or(String::new(), |th| {
            format!(
                "  throttled: minimum gap {} ({} b), inlet pressure {}, steady after {}",
                units::format_digits(Kind::Length, th.min_gap, sys, 4),
                units::significant(th.min_gap_ratio, 4),
                units::format_digits(Kind::Pressure, th.inlet_pressure, sys, 4),
                units::format_digits(Kind::Time, th.settle_time, sys, 4)
            )
        });
        let _ = writeln!(
            s,
            "{:>8} {:>12} {:>14} {:>13} {:>7} {:>9.3}{throttled}{}",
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
        "flux_ratio,flux_m3_s,choke_time_s,choke_time_t_star,operating,steps,seconds,throttled_min_gap_m,settle_time_s\n",
    );
    for p in points {
        let (gap, settle) = p.throttled.map_or((String::new(), String::new()), |t| {
            (
                format!("{:.10e}", t.min_gap),
                format!("{:.10e}", t.settle_time),
            )
        });
        let _ = writeln!(
            s,
            "{},{:.10e},{:.10e},{:.10e},{},{},{:.4},{gap},{settle}",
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
