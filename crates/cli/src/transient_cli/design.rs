//! Time runs of a design in its units: `simulate` and `characteristic` without
//! `--aspect`, through softfuse-design's `timerun`; text in the user's units, CSV and
//! JSON in SI.

use super::{INCONCLUSIVE, closure_note, samples_csv, steps_line};
use crate::args::{CharacteristicArgs, SimulateArgs};
use crate::{Failure, progress, report};
use std::fmt::Write as _;

use serde::Serialize;
use softfuse_design::calc::Design;
use softfuse_design::timerun::{
    self, ChokePoint, CurveProgress, Drive, TimeFluxCurve, TimeOutcome, TimeRun, TimeSample,
};
use softfuse_design::units::{self, Kind, UnitSystem};

pub(super) fn simulate_design(args: &SimulateArgs) -> Result<(), Failure> {
    let cell = &args.cell;
    let design = cell.design()?;
    for (given, scaled) in [
        (args.fsi_parameter.is_some(), "fsi-parameter"),
        (args.scaled_pressure_drop.is_some(), "scaled-pressure-drop"),
    ] {
        if given {
            return Err(Failure::Input(format!(
                "--{scaled}: scaled mode only (give --aspect); a design takes --flux, --flux-ratio or --pressure-drop in units"
            )));
        }
    }
    if cell.design.inlet_radius.is_some() && args.pressure_drop.is_none() {
        return Err(Failure::Input(
            "--inlet-radius: only with --pressure-drop (the radius the drop is applied from)"
                .into(),
        ));
    }
    let parse = |field, kind, text: &str| units::parse(field, kind, text);
    let drive = match (args.flux_ratio, &cell.design.flux, &args.pressure_drop) {
        (Some(flux_ratio), _, _) => Drive::FluxRatio { flux_ratio },
        (None, Some(q), _) => Drive::Flux {
            flux: parse("flux", Kind::Flux, q)?,
        },
        (None, None, Some(p)) => Drive::PressureDrop {
            pressure_drop: parse("pressure-drop", Kind::Pressure, p)?,
            inlet_radius: match &cell.design.inlet_radius {
                Some(r) => parse("inlet-radius", Kind::Length, r)?,
                None => softfuse_design::query::DEFAULT_INLET_RADIUS,
            },
        },
        (None, None, None) => {
            return Err(Failure::Input(
                "simulate: give --flux (e.g. 30mL/min), --flux-ratio or --pressure-drop (e.g. 2kPa)"
                    .into(),
            ));
        }
    };
    let limits = cell.run.limits(match &args.end_time {
        Some(t) => Some(parse("end-time", Kind::Time, t)?),
        None => None,
    });
    let progress = progress::Progress::start("simulate", cell.quiet());
    let sys = cell.design.units.system();
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    progress.say("assembling and factorising the slab");
    let run = timerun::time_run(
        &design,
        surrogate,
        cell.mesh_spec()?,
        drive,
        limits,
        |p: &TimeSample| {
            progress.say(format!(
                "t = {}, minimum gap {}",
                units::format_digits(Kind::Time, p.time, sys, 4),
                units::format_digits(Kind::Length, p.min_gap, sys, 4)
            ));
            !crate::call::cancelled()
        },
    )?;
    drop(progress);
    if cell.run.csv {
        print!("{}", design_csv(&run));
    } else if cell.design.json {
        report::print_json(&DesignRunJson {
            units: SI_UNITS,
            design: &design,
            run: &run,
        })?;
    } else {
        print!("{}", design_text(&run, sys));
    }
    Ok(())
}

/// The units of every JSON number of the design-mode time runs.
const SI_UNITS: &str = "SI: s, m, m^3/s, m^3, Pa";

#[derive(Serialize)]
struct DesignRunJson<'a> {
    units: &'static str,
    design: &'a Design,
    run: &'a TimeRun,
}

#[derive(Serialize)]
struct DesignCurveJson<'a> {
    units: &'static str,
    design: &'a Design,
    curve: &'a TimeFluxCurve,
}

fn design_outcome_text(o: &TimeOutcome, sys: UnitSystem) -> String {
    let t = |v| units::format_digits(Kind::Time, v, sys, 6);
    match *o {
        TimeOutcome::Steady { time } => format!("reached a steady state at t = {}", t(time)),
        TimeOutcome::Choked {
            choke_time,
            min_gap_threshold,
        } => format!(
            "CHOKED: minimum gap {} at t_choke = {}",
            units::format_digits(Kind::Length, min_gap_threshold, sys, 3),
            t(choke_time)
        ),
        TimeOutcome::EndTime { time } => format!("still evolving at the end time t = {}", t(time)),
    }
}

fn design_text(run: &TimeRun, sys: UnitSystem) -> String {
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
    let typical = |f: fn(&TimeSample) -> f64, s: Option<TimeSample>| s.map_or(1.0, |p| f(&p));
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
fn design_csv(run: &TimeRun) -> String {
    samples_csv(
        "t_s,w0_m,min_gap_m,min_gap_distance_from_rim_m,r_f_m,flux_in_m3_s,outflux_m3_s,injected_m3,outflow_m3,gap_volume_change_m3",
        run.samples.iter().map(|p| {
            [
                Some(p.time),
                p.central_deflection,
                Some(p.min_gap),
                Some(p.min_gap_distance_from_rim),
                p.front,
                Some(p.flux_in),
                Some(p.outflux),
                Some(p.injected),
                Some(p.outflow),
                Some(p.gap_volume_change),
            ]
        }),
    )
}

pub(super) fn characteristic_design(args: &CharacteristicArgs) -> Result<(), Failure> {
    let cell = &args.cell;
    if cell.design.inlet_radius.is_some() {
        return Err(Failure::Input(
            "--inlet-radius: not used by characteristic (simulate --pressure-drop takes it)".into(),
        ));
    }
    let design = cell.design()?;
    let sys = cell.design.units.system();
    let operating = match &cell.design.flux {
        Some(q) => Some(units::parse("flux", Kind::Flux, q)?),
        None => None,
    };
    let progress = progress::Progress::start("characteristic", cell.quiet());
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    let curve = timerun::time_flux_curve(
        &design,
        surrogate,
        cell.mesh_spec()?,
        &args.ratios,
        operating,
        cell.run.limits(None),
        |p: &CurveProgress| {
            match p {
                CurveProgress::Fold => progress.say("the fold (the cutoff the ratios refer to)"),
                CurveProgress::Step {
                    index,
                    runs,
                    flux_ratio,
                    sample,
                } => progress.say(format!(
                    "run {} of {runs} at Q/Q_c = {}: t = {}, minimum gap {}",
                    index + 1,
                    units::significant(*flux_ratio, 4),
                    units::format_digits(Kind::Time, sample.time, sys, 4),
                    units::format_digits(Kind::Length, sample.min_gap, sys, 4)
                )),
                CurveProgress::Point(p) => progress.row(&format!(
                    "  Q/Q_c = {}: chokes after {}",
                    units::significant(p.flux_ratio, 4),
                    units::format_digits(Kind::Time, p.choke_time, sys, 6)
                )),
            }
            !crate::call::cancelled()
        },
    )?;
    drop(progress);
    if cell.run.csv {
        print!("{}", curve_csv(&curve.points));
    } else if cell.design.json {
        report::print_json(&DesignCurveJson {
            units: SI_UNITS,
            design: &design,
            curve: &curve,
        })?;
    } else {
        print!("{}", curve_text(&curve, sys));
    }
    Ok(())
}

/// The time-flux curve of a design, in the user's units.
fn curve_text(c: &TimeFluxCurve, sys: UnitSystem) -> String {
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

fn curve_csv(points: &[ChokePoint]) -> String {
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
