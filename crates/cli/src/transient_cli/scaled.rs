//! Time runs of the scaled slab (`--aspect`): every input and output dimensionless,
//! times in `t* = 12 mu d^3/(G b^3)`, straight from softfuse-solver's `transient`.

use super::{INCONCLUSIVE, closure_note, samples_csv, steps_line};
use crate::args::{CharacteristicArgs, SimulateArgs, SlabInputs};
use crate::{Failure, progress, report};
use std::fmt::Write as _;

use serde::Serialize;
use softfuse_design::units;
use softfuse_solver::AspectRatio;
use softfuse_solver::SolverError;
use softfuse_solver::transient::{
    CharacteristicPoint, ClosureResolution, MAX_FLUX_RATIO, MAX_PRESSURE_DROP, Outcome, Sample,
    Supply, TransientRun,
};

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
    /// How the last stage of a choke showed on the mesh (choked runs only).
    closure: Option<ClosureResolution>,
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
        closure: ClosureResolution::of_run(run),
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
    if let Some(note) = closure_note(ClosureResolution::of_run(run).as_ref()) {
        let _ = writeln!(s, "{note}");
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

/// `softfuse simulate --aspect ...`: the scaled slab, every number dimensionless.
pub(super) fn simulate_scaled(args: &SimulateArgs, slab: &SlabInputs) -> Result<(), Failure> {
    use softfuse_solver::transient::{Sample, Transient, TransientSettings};
    let cell = &args.cell;
    let problem = slab.problem("default")?;
    let settings = TransientSettings {
        end_time: args.scaled_end_time,
        ..cell.run.settings()
    };
    let mut critical = None;
    let supply = match (
        args.flux_ratio,
        args.fsi_parameter,
        args.scaled_pressure_drop,
    ) {
        (Some(r), _, _) => {
            if !(r.is_finite() && r > 0.0 && r <= MAX_FLUX_RATIO) {
                return Err(Failure::Input(format!(
                    "invalid flux-ratio = {r}: expected a ratio Q/Q_c in (0, {MAX_FLUX_RATIO}]"
                )));
            }
            let fc = problem.fold()?.f_crit;
            critical = Some(fc);
            Supply::Flux(r * fc)
        }
        (None, Some(f), _) => Supply::Flux(f),
        (None, None, Some(p)) => {
            if !(p.is_finite() && p > 0.0 && p <= MAX_PRESSURE_DROP) {
                return Err(Failure::Input(format!(
                    "invalid scaled-pressure-drop = {p}: expected a drop in (0, {MAX_PRESSURE_DROP:e}] (units of G b/d; beyond it the first steps fail)"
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
        !crate::call::cancelled()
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

/// One solve per overload, in parallel on the global pool (`--threads`; the solves share
/// the factorised problems), the spinner showing each step's time and gap and each
/// finished row (`row`). `solve(ratio, observer)` runs one overload; the caller's
/// cancellation goes with the pool's threads.
fn over_overloads<T: Send>(
    ratios: &[f64],
    quiet: bool,
    solve: impl Fn(f64, &mut dyn FnMut(&Sample) -> bool) -> Result<T, SolverError> + Sync,
    row: impl Fn(f64, &T) -> String + Sync,
) -> Result<Vec<T>, Failure> {
    use rayon::prelude::*;
    let progress = progress::Progress::start("characteristic", quiet);
    let cancelled = crate::call::canceller();
    let points = ratios
        .par_iter()
        .enumerate()
        .map(|(k, &ratio)| {
            let mut observer = |p: &Sample| {
                progress.say(format!(
                    "run {} of {} at Q/Q_c = {ratio}: t = {} t*, min gap {:.4} b",
                    k + 1,
                    ratios.len(),
                    units::significant(p.time, 4),
                    p.min_gap
                ));
                !cancelled()
            };
            let point = solve(ratio, &mut observer)?;
            progress.row(&row(ratio, &point));
            Ok(point)
        })
        .collect();
    drop(progress);
    points
}

/// `softfuse characteristic --aspect ... --error-bar`: each overload's choke time with the
/// error bar of `choke_time_with_error`, the overloads in parallel.
fn characteristic_with_error_bars(
    args: &CharacteristicArgs,
    slab: &SlabInputs,
) -> Result<(), Failure> {
    use softfuse_solver::transient::{
        CHOKE_THRESHOLD, ChokeReference, ChokeStudy, choke_time_with_error,
    };
    let cell = &args.cell;
    let requested = slab.problem("default")?;
    if !requested.slab().is_incompressible() {
        return Err(Failure::Input(
            "--error-bar: the choke-time error bar is for incompressible slabs (a compressible one may throttle instead of choking); drop --compressibility or --error-bar".into(),
        ));
    }
    if cell.run.choke_gap != CHOKE_THRESHOLD {
        return Err(Failure::Input(format!(
            "--error-bar quotes the time to a minimum gap of {CHOKE_THRESHOLD} b (the rule's threshold); drop --choke-gap"
        )));
    }
    let reference = ChokeReference::of(&requested, slab.mesh("default")?)?;
    let study = ChokeStudy::new(&requested, requested.fold()?.f_crit, &reference);
    let points = over_overloads(
        &args.ratios,
        cell.quiet(),
        |ratio, observer| choke_time_with_error(&study, ratio, observer),
        |ratio, e| {
            format!(
                "  Q/Q_c = {ratio}: chokes at t = {:.7} ± {:.1e} t*",
                e.choke_time, e.error
            )
        },
    )?;
    let (mesh, reference) = (
        requested.mesh().label.clone(),
        reference.problem.mesh().label.clone(),
    );
    if cell.run.csv {
        let mut s = String::from(
            "flux_ratio,choke_time,error,time_error,mesh_error,threshold_error,time_at_gap_1e2,time_at_zero_gap,steps,seconds\n",
        );
        for e in &points {
            let _ = writeln!(
                s,
                "{},{:.10e},{:.3e},{:.3e},{:.3e},{:.3e},{:.10e},{:.10e},{},{:.4}",
                e.flux_ratio,
                e.choke_time,
                e.error,
                e.time_error,
                e.mesh_error,
                e.threshold_error,
                e.time_at_gap_1e2,
                e.time_at_zero_gap,
                e.steps,
                e.seconds
            );
        }
        print!("{s}");
    } else if cell.design.json {
        report::print_json(&serde_json::json!({
            "aspect": requested.geometry().aspect(),
            "mesh": mesh,
            "reference_mesh": reference,
            "min_gap_threshold": CHOKE_THRESHOLD,
            "time_unit": TIME_UNIT,
            "points": points,
        }))?;
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "time-flux characteristic with error bars, A = {}, meshes {mesh} and {reference}: time to choke (minimum gap {CHOKE_THRESHOLD} b) in units of t* = 12 mu d^3/(G b^3); bar = time step + mesh + threshold",
            slab.aspect.as_deref().unwrap_or_default()
        );
        let _ = writeln!(
            s,
            "{:>8} {:>14} {:>9} {:>9} {:>9} {:>9} {:>7} {:>9}",
            "Q/Q_c", "t_choke [t*]", "± bar", "time", "mesh", "thresh.", "steps", "time (s)"
        );
        for e in &points {
            let _ = writeln!(
                s,
                "{:>8.4} {:>14} {:>9.2e} {:>9.1e} {:>9.1e} {:>9.1e} {:>7} {:>9.3}",
                e.flux_ratio,
                units::significant(e.choke_time, 7),
                e.error,
                e.time_error,
                e.mesh_error,
                e.threshold_error,
                e.steps,
                e.seconds
            );
        }
        print!("{s}");
    }
    Ok(())
}

/// `softfuse characteristic --aspect ...`: times in t*.
pub(super) fn characteristic_scaled(
    args: &CharacteristicArgs,
    slab: &SlabInputs,
) -> Result<(), Failure> {
    if args.error_bar {
        return characteristic_with_error_bars(args, slab);
    }
    use softfuse_solver::transient::choke_time_observed;
    let cell = &args.cell;
    let problem = slab.problem("default")?;
    let fc = problem.fold()?.f_crit;
    let settings = cell.run.settings();
    let points = over_overloads(
        &args.ratios,
        cell.quiet(),
        |ratio, observer| choke_time_observed(&problem, fc, ratio, settings, observer),
        |ratio, point| {
            format!(
                "  Q/Q_c = {ratio}: chokes at t = {:.7} t*",
                point.choke_time
            )
        },
    )?;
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
            characteristic_text(
                &points,
                slab.aspect.as_deref().unwrap_or_default(),
                &label,
                cell.run.choke_gap
            )
        );
    }
    Ok(())
}
