//! `softfuse simulate` and `softfuse characteristic`: the time-dependent runs of the
//! solver and their presentation (text, CSV, JSON). No physics here.

use serde::Serialize;
use softfuse_solver::AspectRatio;
use softfuse_solver::transient::{CharacteristicPoint, Outcome, Supply, TransientRun};
use std::fmt::Write as _;

fn outcome_text(o: &Outcome) -> String {
    match o {
        Outcome::Steady { time } => format!("reached a steady state at t = {time:.6e} t*"),
        Outcome::Choked { time, threshold } => {
            format!("CHOKED: minimum gap {threshold} b at t_choke = {time:.6e} t*")
        }
        Outcome::EndTime { time } => format!("still evolving at the end time t = {time:.6e} t*"),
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
    let mut s = String::from(
        "t,w0,min_gap,min_gap_distance_from_rim,r_f,flux_in,outflux,injected,outflow,gap_volume_change\n",
    );
    for p in &run.samples {
        let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.10e}"));
        let _ = writeln!(
            s,
            "{:.10e},{},{:.10e},{:.6e},{},{:.10e},{:.10e},{:.10e},{:.10e},{:.6e}",
            p.time,
            opt(p.central_deflection),
            p.min_gap,
            p.min_gap_distance_from_rim,
            opt(p.front),
            p.flux_in,
            p.outflux,
            p.injected,
            p.outflow,
            p.gap_volume_change
        );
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
        let _ = writeln!(
            s,
            "INCONCLUSIVE: above the fold no steady state exists; the deflection all but stopped in the slow passage past it (take Q/Q_c further from 1, or a longer --end-time)"
        );
    }
    let _ = writeln!(
        s,
        "{} steps ({} rejected), {} Newton iterations, {:.3} s{}",
        run.steps,
        run.rejected_steps,
        run.newton_iterations,
        run.seconds,
        if run.stagnant_steps > 0 {
            format!(
                "; {} steps accepted with Newton stagnating at roundoff within 1000x its tolerance",
                run.stagnant_steps
            )
        } else {
            String::new()
        }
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
            "{:>13.5e} {:>11} {:>11.6} {:>11} {:>11.6} {:>11.6}",
            p.time,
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
            "{:>8.4} {:>14.6e} {:>7} {:>9.3}",
            p.flux_ratio, p.choke_time, p.steps, p.seconds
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
