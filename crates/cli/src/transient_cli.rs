//! `softfuse simulate` and `softfuse characteristic`: the time-dependent runs, of a
//! design in its units (softfuse-design's `timerun`) or of the scaled slab (`--aspect`),
//! and their presentation (text, CSV, JSON). No physics here.

use crate::args::{CharacteristicArgs, SimulateArgs, SlabArgs, TimeCellArgs};
use crate::{Failure, progress, report};
use serde::Serialize;
use softfuse_design::calc::Design;
use softfuse_design::timerun::{
    self, ChokePoint, CurveProgress, Drive, TimeFluxCurve, TimeLimits, TimeOutcome, TimeRun,
    TimeSample,
};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_solver::AspectRatio;
use softfuse_solver::transient::{CharacteristicPoint, Outcome, Supply, TransientRun};
use std::fmt::Write as _;

impl TimeCellArgs {
    /// The scaled slab of `--aspect`, or `None` for a design.
    fn scaled(&self) -> Result<Option<SlabArgs>, Failure> {
        let Some(aspect) = &self.aspect else {
            return Ok(None);
        };
        let poisson = match self.design.poisson.as_deref() {
            None => None,
            Some(text) => Some(text.trim().parse::<f64>().map_err(|_| {
                Failure::Input(format!(
                    "invalid poisson = `{}`: expected a number in [0.4516, 0.5]",
                    softfuse_solver::error::sanitised(text)
                ))
            })?),
        };
        Ok(Some(SlabArgs {
            aspect: aspect.clone(),
            mesh: self.mesh.clone(),
            far_field: self.far_field,
            compressibility: self.compressibility,
            poisson,
        }))
    }

    /// The design of the design flags; the flags a time run has no use for are refused.
    fn design(&self) -> Result<Design, Failure> {
        for (given, name) in [
            (!self.design.tol.is_empty(), "tol"),
            (self.design.density.is_some(), "density"),
        ] {
            if given {
                return Err(Failure::Input(format!(
                    "--{name}: not used by the time runs (simulate, characteristic); qc and size take it"
                )));
            }
        }
        let surrogate = softfuse_design::surrogate::embedded();
        Ok(softfuse_design::evaluate(&self.design.query(None)?, surrogate)?.design)
    }

    fn mesh_spec(&self) -> Result<softfuse_solver::MeshSpec, Failure> {
        Ok(softfuse_solver::MeshSpec::parse(
            self.mesh.as_deref().unwrap_or("default").trim(),
        )?)
    }

    fn quiet(&self) -> bool {
        self.design.json || self.run.csv
    }
}

/// `softfuse simulate`.
pub fn simulate(args: SimulateArgs) -> Result<(), Failure> {
    match args.cell.scaled()? {
        Some(slab) => simulate_scaled(&args, &slab),
        None => simulate_design(&args),
    }
}

fn simulate_design(args: &SimulateArgs) -> Result<(), Failure> {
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
    let limits = TimeLimits {
        end_time: match &args.end_time {
            Some(t) => Some(parse("end-time", Kind::Time, t)?),
            None => None,
        },
        choke_gap: cell.run.choke_gap,
    };
    let progress = progress::Progress::start("simulate", cell.quiet());
    let sys = cell.design.units.system();
    let surrogate = softfuse_design::surrogate::embedded();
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
            true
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

fn outcome_text(o: &Outcome) -> String {
    match o {
        Outcome::Steady { time } => format!(
            "reached a steady state at t = {} t*",
            units::significant(*time, 7)
        ),
        Outcome::Choked { time, threshold } => {
            format!(
                "CHOKED: minimum gap {threshold} b at t_choke = {} t*",
                units::significant(*time, 7)
            )
        }
        Outcome::EndTime { time } => format!(
            "still evolving at the end time t = {} t*",
            units::significant(*time, 7)
        ),
    }
}

/// How a run ended, in the JSON of `simulate` and `verify --transient`.
#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum OutcomeJson {
    Steady {
        time: f64,
    },
    Choked {
        choke_time: f64,
        min_gap_threshold: f64,
    },
    EndTime {
        time: f64,
    },
}

impl From<&Outcome> for OutcomeJson {
    fn from(o: &Outcome) -> Self {
        match *o {
            Outcome::Steady { time } => Self::Steady { time },
            Outcome::Choked { time, threshold } => Self::Choked {
                choke_time: time,
                min_gap_threshold: threshold,
            },
            Outcome::EndTime { time } => Self::EndTime { time },
        }
    }
}

/// How the fluid was supplied.
#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum SupplyJson {
    Flux {
        fsi_parameter: f64,
        flux_ratio: Option<f64>,
    },
    PressureDrop {
        drop: f64,
        inlet_radius: Option<f64>,
    },
}

/// One accepted step.
#[derive(Debug, Serialize)]
struct SampleJson {
    t: f64,
    w0: Option<f64>,
    min_gap: f64,
    r_f: Option<f64>,
    flux_in: f64,
    outflux: f64,
    injected: f64,
    outflow: f64,
    gap_volume_change: f64,
}

/// `softfuse simulate --json`.
#[derive(Debug, Serialize)]
pub struct SimulateJson<'a> {
    aspect: AspectRatio,
    supply: SupplyJson,
    critical_fsi_parameter: Option<f64>,
    mesh: &'a str,
    time_unit: &'static str,
    outcome: OutcomeJson,
    /// A "steady" outcome above the fold of an incompressible slab: the run stopped
    /// moving in the slow passage past the fold.
    inconclusive: bool,
    steps: usize,
    rejected_steps: usize,
    newton_iterations: usize,
    stagnant_steps: usize,
    seconds: f64,
    samples: Vec<SampleJson>,
}

/// The unit of every time the transient commands print.
pub const TIME_UNIT: &str = "12 mu d^3/(G b^3)";

pub fn csv(run: &TransientRun) -> String {
    samples_csv(
        "t,w0,min_gap,min_gap_distance_from_rim,r_f,flux_in,outflux,injected,outflow,gap_volume_change",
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

/// The ten sample columns of both time-run CSVs (scaled or SI) under `header`: ten
/// significant figures, the rim distance and the gap volume change (differences of
/// nearly equal numbers) seven; an absent value is an empty field.
fn samples_csv(header: &str, rows: impl Iterator<Item = [Option<f64>; 10]>) -> String {
    let mut s = format!("{header}\n");
    for row in rows {
        let fields: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, v)| match (k, v) {
                (_, None) => String::new(),
                (3 | 9, Some(x)) => format!("{x:.6e}"),
                (_, Some(x)) => format!("{x:.10e}"),
            })
            .collect();
        let _ = writeln!(s, "{}", fields.join(","));
    }
    s
}

pub fn json<'a>(
    run: &TransientRun,
    critical_flux: Option<f64>,
    mesh: &'a str,
    inconclusive: bool,
) -> SimulateJson<'a> {
    SimulateJson {
        aspect: run.geometry.aspect(),
        supply: match run.supply {
            Supply::Flux(f) => SupplyJson::Flux {
                fsi_parameter: f,
                flux_ratio: critical_flux.map(|c| f / c),
            },
            Supply::PressureDrop { drop, .. } => SupplyJson::PressureDrop {
                drop,
                inlet_radius: run.inlet_radius,
            },
        },
        critical_fsi_parameter: critical_flux,
        mesh,
        time_unit: TIME_UNIT,
        outcome: OutcomeJson::from(&run.outcome),
        inconclusive,
        steps: run.steps,
        rejected_steps: run.rejected_steps,
        newton_iterations: run.newton_iterations,
        stagnant_steps: run.stagnant_steps,
        seconds: run.seconds,
        samples: run
            .samples
            .iter()
            .map(|p| SampleJson {
                t: p.time,
                w0: p.central_deflection,
                min_gap: p.min_gap,
                r_f: p.front,
                flux_in: p.flux_in,
                outflux: p.outflux,
                injected: p.injected,
                outflow: p.outflow,
                gap_volume_change: p.gap_volume_change,
            })
            .collect(),
    }
}

/// `softfuse characteristic --json`.
#[derive(Debug, Serialize)]
pub struct CharacteristicJson<'a> {
    pub aspect: AspectRatio,
    pub mesh: &'a str,
    pub critical_fsi_parameter: f64,
    pub min_gap_threshold: f64,
    pub time_unit: &'static str,
    pub points: &'a [CharacteristicPoint],
}

pub fn text(
    run: &TransientRun,
    critical_flux: Option<f64>,
    mesh: &str,
    inconclusive: bool,
) -> String {
    let mut s = String::new();
    let what = match run.supply {
        Supply::Flux(f) => match critical_flux {
            Some(c) => format!(
                "constant flux F = {f:.6} (Q/Q_c = {:.4}, F_c = {c:.6})",
                f / c
            ),
            None => format!("constant flux F = {f:.6}"),
        },
        Supply::PressureDrop { drop, .. } => format!(
            "constant pressure drop {drop:.6} G b/d from r_in = {:.4} d to the rim",
            run.inlet_radius.unwrap_or(f64::NAN)
        ),
    };
    let _ = writeln!(
        s,
        "time evolution from the undeformed cell, {what}, mesh {mesh}"
    );
    let _ = writeln!(s, "{}", outcome_text(&run.outcome));
    if inconclusive {
        let _ = writeln!(s, "{INCONCLUSIVE}");
    }
    let _ = writeln!(
        s,
        "{}",
        steps_line(
            run.steps,
            run.rejected_steps,
            run.newton_iterations,
            run.seconds,
            run.stagnant_steps
        )
    );
    let _ = writeln!(
        s,
        "{:>13} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "t [t*]", "w(0) [b]", "min gap", "r_f [d]", "flux in", "outflux"
    );
    let n = run.samples.len();
    let every = n.div_ceil(30).max(1);
    for (k, p) in run.samples.iter().enumerate() {
        if k % every != 0 && k + 1 != n {
            continue;
        }
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.5}"));
        let _ = writeln!(
            s,
            "{:>13} {:>11} {:>11.6} {:>11} {:>11.6} {:>11.6}",
            units::significant(p.time, 6),
            opt(p.central_deflection),
            p.min_gap,
            opt(p.front),
            p.flux_in,
            p.outflux
        );
    }
    s
}

pub fn characteristic_text(
    points: &[CharacteristicPoint],
    aspect: &str,
    mesh: &str,
    gap: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "time-flux characteristic, A = {aspect}, mesh {mesh}: time to choke (minimum gap {gap} b) in units of t* = 12 mu d^3/(G b^3)"
    );
    let _ = writeln!(
        s,
        "{:>8} {:>14} {:>7} {:>9}",
        "Q/Q_c", "t_choke [t*]", "steps", "time (s)"
    );
    for p in points {
        let _ = writeln!(
            s,
            "{:>8.4} {:>14} {:>7} {:>9.3}",
            p.flux_ratio,
            units::significant(p.choke_time, 7),
            p.steps,
            p.seconds
        );
    }
    s
}

pub fn characteristic_csv(points: &[CharacteristicPoint]) -> String {
    let mut s = String::from("flux_ratio,choke_time,steps,seconds\n");
    for p in points {
        let _ = writeln!(
            s,
            "{},{:.10e},{},{:.4}",
            p.flux_ratio, p.choke_time, p.steps, p.seconds
        );
    }
    s
}

/// What a "steady" end above the fold of an incompressible slab means.
const INCONCLUSIVE: &str = "INCONCLUSIVE: above the fold no steady state exists; the deflection all but stopped in the slow passage past it (take Q/Q_c further from 1, or a longer end time)";

/// The cost of a run in one line.
fn steps_line(
    steps: usize,
    rejected: usize,
    newton: usize,
    seconds: f64,
    stagnant: usize,
) -> String {
    let mut s = format!(
        "{steps} steps ({rejected} rejected), {newton} Newton iterations, {seconds:.3} s wall"
    );
    if stagnant > 0 {
        let _ = write!(
            s,
            "; {stagnant} steps accepted with Newton stagnating at roundoff within 1000x its tolerance"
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

/// `softfuse simulate --aspect ...`: the scaled slab, every number dimensionless.
fn simulate_scaled(args: &SimulateArgs, slab: &SlabArgs) -> Result<(), Failure> {
    use softfuse_solver::transient::{Sample, Transient, TransientSettings};
    let cell = &args.cell;
    let problem = slab.problem("default")?;
    let settings = TransientSettings {
        end_time: args.scaled_end_time,
        choke_gap: cell.run.choke_gap,
        ..Default::default()
    };
    let mut critical = None;
    let supply = match (
        args.flux_ratio,
        args.fsi_parameter,
        args.scaled_pressure_drop,
    ) {
        (Some(r), _, _) => {
            // Up to a thousandfold overload the first implicit steps resolve the
            // collapse; far beyond, the gap closes inside the first Newton iterate.
            if !(r.is_finite() && r > 0.0 && r <= 1000.0) {
                return Err(Failure::Input(format!(
                    "invalid flux-ratio = {r}: expected a ratio Q/Q_c in (0, 1000]"
                )));
            }
            let fc = problem.fold()?.f_crit;
            critical = Some(fc);
            Supply::Flux(r * fc)
        }
        (None, Some(f), _) => Supply::Flux(f),
        (None, None, Some(p)) => {
            // Tested from A = 0.5 to 200 on the coarse mesh up to 1e3 (at A = 200 a
            // two-minute run); at 1e4 the first steps fail at large A.
            if !(p.is_finite() && p > 0.0 && p <= 1e3) {
                return Err(Failure::Input(format!(
                    "invalid scaled-pressure-drop = {p}: expected a drop in (0, 1e3] (units of G b/d; beyond it the first steps fail)"
                )));
            }
            Supply::PressureDrop {
                drop: p,
                inlet_radius: args.scaled_inlet_radius,
            }
        }
        (None, None, None) => {
            return Err(Failure::Input(
                "simulate --aspect: give --flux-ratio, --fsi-parameter or --scaled-pressure-drop"
                    .into(),
            ));
        }
    };
    let progress = progress::Progress::start("simulate", cell.quiet());
    let run = Transient::new(&problem, supply, settings)?.run_observed(|p: &Sample| {
        progress.say(format!(
            "t = {} t*, minimum gap {:.4} b",
            units::significant(p.time, 4),
            p.min_gap
        ));
        true
    })?;
    drop(progress);
    let label = problem.mesh().label.clone();
    let inconclusive = critical.is_some_and(|fc| {
        softfuse_solver::transient::steady_above_the_fold(&run, fc, problem.slab())
    });
    if cell.run.csv {
        print!("{}", csv(&run));
    } else if cell.design.json {
        report::print_json(&json(&run, critical, &label, inconclusive))?;
    } else {
        print!("{}", text(&run, critical, &label, inconclusive));
    }
    Ok(())
}

/// `softfuse characteristic`.
pub fn characteristic(args: CharacteristicArgs) -> Result<(), Failure> {
    match args.cell.scaled()? {
        Some(slab) => characteristic_scaled(&args, &slab),
        None => characteristic_design(&args),
    }
}

fn characteristic_design(args: &CharacteristicArgs) -> Result<(), Failure> {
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
    let surrogate = softfuse_design::surrogate::embedded();
    let curve = timerun::time_flux_curve(
        &design,
        surrogate,
        cell.mesh_spec()?,
        &args.ratios,
        operating,
        cell.run.choke_gap,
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
            true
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

/// `softfuse characteristic --aspect ...`: times in t*.
fn characteristic_scaled(args: &CharacteristicArgs, slab: &SlabArgs) -> Result<(), Failure> {
    use softfuse_solver::transient::{Sample, TransientSettings, choke_time_observed};
    let cell = &args.cell;
    let problem = slab.problem("default")?;
    let fc = problem.fold()?.f_crit;
    let settings = TransientSettings {
        choke_gap: cell.run.choke_gap,
        ..Default::default()
    };
    // One run per ratio, each row shown as it finishes (on a terminal).
    let progress = progress::Progress::start("characteristic", cell.quiet());
    let mut points = Vec::with_capacity(args.ratios.len());
    for (k, &ratio) in args.ratios.iter().enumerate() {
        let point = choke_time_observed(&problem, fc, ratio, settings, |p: &Sample| {
            progress.say(format!(
                "run {} of {} at Q/Q_c = {ratio}: t = {} t*, min gap {:.4} b",
                k + 1,
                args.ratios.len(),
                units::significant(p.time, 4),
                p.min_gap
            ));
            true
        })?;
        progress.row(&format!(
            "  Q/Q_c = {ratio}: chokes at t = {:.7} t*",
            point.choke_time
        ));
        points.push(point);
    }
    drop(progress);
    let label = problem.mesh().label.clone();
    if cell.run.csv {
        print!("{}", characteristic_csv(&points));
    } else if cell.design.json {
        report::print_json(&CharacteristicJson {
            aspect: problem.geometry().aspect(),
            mesh: &label,
            critical_fsi_parameter: fc,
            min_gap_threshold: cell.run.choke_gap,
            time_unit: TIME_UNIT,
            points: &points,
        })?;
    } else {
        print!(
            "{}",
            characteristic_text(&points, &slab.aspect, &label, cell.run.choke_gap)
        );
    }
    Ok(())
}
