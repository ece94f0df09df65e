//! Time runs of the scaled slab (`aspect`): every input and output dimensionless,
//! times in `t* = 12 mu d^3/(G b^3)`, straight from softfuse-solver's `transient`.

use super::CharacteristicOutput;
use crate::inputs::SlabInputs;
use crate::requests::{CharacteristicRequest, SimulateRequest};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::units;
use softfuse_solver::AspectRatio;
use softfuse_solver::SolverError;
use softfuse_solver::transient::{
    CharacteristicPoint, ChokeTimeWithError, ClosureResolution, MAX_FLUX_RATIO, MAX_PRESSURE_DROP,
    Outcome, Sample, Supply, TransientRun,
};

/// How the fluid was supplied.
#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SupplyJson {
    Flux {
        fsi_parameter: f64,
        flux_ratio: Option<f64>,
    },
    PressureDrop {
        drop: f64,
        inlet_radius: Option<f64>,
    },
    /// A source behind a resistance or a pump into a compliance, as the solver has it.
    Circuit { supply: Supply },
}

/// `softfuse simulate --json`.
#[derive(Debug, Serialize)]
pub struct SimulateJson<'a> {
    aspect: AspectRatio,
    supply: SupplyJson,
    critical_fsi_parameter: Option<f64>,
    mesh: &'a str,
    time_unit: &'static str,
    outcome: Outcome,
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
    samples: &'a [Sample],
}

/// The unit of every time the transient commands print.
pub const TIME_UNIT: &str = "12 mu d^3/(G b^3)";

pub fn json<'a>(
    run: &'a TransientRun,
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
            supply => SupplyJson::Circuit { supply },
        },
        critical_fsi_parameter: critical_flux,
        mesh,
        time_unit: TIME_UNIT,
        outcome: run.outcome,
        inconclusive,
        closure: ClosureResolution::of_run(run),
        steps: run.steps,
        rejected_steps: run.rejected_steps,
        newton_iterations: run.newton_iterations,
        stagnant_steps: run.stagnant_steps,
        seconds: run.seconds,
        samples: &run.samples,
    }
}

/// `characteristic` of the scaled slab: the time to choke at each overload.
#[derive(Debug, Serialize)]
pub struct ScaledCurve {
    pub aspect: AspectRatio,
    pub mesh: String,
    pub critical_fsi_parameter: f64,
    pub min_gap_threshold: f64,
    pub time_unit: &'static str,
    pub points: Vec<CharacteristicPoint>,
    /// `A` as the request gave it (what the text report heads with).
    #[serde(skip)]
    pub aspect_text: String,
}

/// `characteristic --error-bar` of the scaled slab: each overload's time to choke with
/// its error bar.
#[derive(Debug, Serialize)]
pub struct ScaledCurveWithErrors {
    pub aspect: AspectRatio,
    pub mesh: String,
    pub reference_mesh: String,
    pub min_gap_threshold: f64,
    pub time_unit: &'static str,
    pub points: Vec<ChokeTimeWithError>,
    #[serde(skip)]
    pub aspect_text: String,
}

/// `simulate` of the scaled slab: the run, the fold's `F_c` when the supply was a ratio
/// of it, and whether a steady end above the fold is inconclusive.
#[derive(Debug)]
pub struct ScaledRun {
    pub run: TransientRun,
    pub critical: Option<f64>,
    pub mesh: String,
    pub inconclusive: bool,
}

impl Serialize for ScaledRun {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        json(&self.run, self.critical, &self.mesh, self.inconclusive).serialize(s)
    }
}

/// `simulate --aspect ...`: the scaled slab, every number dimensionless.
pub fn simulate_scaled(
    args: &SimulateRequest,
    slab: &SlabInputs,
    run: Run<'_>,
) -> Result<ScaledRun, AppError> {
    use softfuse_solver::transient::{Sample, Transient, TransientSettings};
    if args.from_flux.is_some() {
        return Err(AppError::Input(
            "--from-flux: design runs only (a flux in units; give a design instead of --aspect)"
                .into(),
        ));
    }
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
                return Err(AppError::Input(format!(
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
                return Err(AppError::Input(format!(
                    "invalid scaled-pressure-drop = {p}: expected a drop in (0, {MAX_PRESSURE_DROP:e}] (units of G b/d; beyond it the first steps fail)"
                )));
            }
            Supply::PressureDrop {
                drop: p,
                inlet_radius: args.scaled_inlet_radius,
            }
        }
        (None, None, None) => {
            return Err(AppError::Input(
                "simulate --aspect: give --flux-ratio, --fsi-parameter or --scaled-pressure-drop"
                    .into(),
            ));
        }
    };
    let result = Transient::new(&problem, supply, settings)?.run_observed(|p: &Sample| {
        run.say(format!(
            "t = {} t*, minimum gap {:.4} b",
            units::significant(p.time, 4),
            p.min_gap
        ));
        run.go_on()
    })?;
    let label = problem.mesh().label.clone();
    let inconclusive = critical.is_some_and(|fc| {
        softfuse_solver::transient::steady_above_the_fold(&result, fc, problem.slab())
    });
    Ok(ScaledRun {
        run: result,
        critical,
        mesh: label,
        inconclusive,
    })
}

/// One solve per overload, in parallel on the global pool (`--threads`; the solves share
/// the factorised problems), the spinner showing each step's time and gap and each
/// finished row (`row`). `solve(ratio, observer)` runs one overload; the caller's
/// cancellation goes with the pool's threads.
fn over_overloads<T: Send>(
    ratios: &[f64],
    run: Run<'_>,
    solve: impl Fn(f64, &mut dyn FnMut(&Sample) -> bool) -> Result<T, SolverError> + Sync,
    row: impl Fn(f64, &T) -> String + Sync,
) -> Result<Vec<T>, AppError> {
    use rayon::prelude::*;
    ratios
        .par_iter()
        .enumerate()
        .map(|(k, &ratio)| {
            let mut observer = |p: &Sample| {
                run.say(format!(
                    "run {} of {} at Q/Q_c = {ratio}: t = {} t*, min gap {:.4} b",
                    k + 1,
                    ratios.len(),
                    units::significant(p.time, 4),
                    p.min_gap
                ));
                run.go_on()
            };
            let point = solve(ratio, &mut observer)?;
            run.row(&row(ratio, &point));
            Ok(point)
        })
        .collect()
}

/// `characteristic --aspect ... --error-bar`: each overload's choke time with the
/// error bar of `choke_time_with_error`, the overloads in parallel.
fn characteristic_with_error_bars(
    args: &CharacteristicRequest,
    slab: &SlabInputs,
    run: Run<'_>,
) -> Result<ScaledCurveWithErrors, AppError> {
    use softfuse_solver::transient::{
        CHOKE_THRESHOLD, ChokeReference, ChokeStudy, choke_time_with_error,
    };
    let cell = &args.cell;
    let requested = slab.problem("default")?;
    if !requested.slab().is_incompressible() {
        return Err(AppError::Input(
            "--error-bar: the choke-time error bar is for incompressible slabs (a compressible one may throttle instead of choking); drop --compressibility or --error-bar".into(),
        ));
    }
    if cell.run.choke_gap != CHOKE_THRESHOLD {
        return Err(AppError::Input(format!(
            "--error-bar quotes the time to a minimum gap of {CHOKE_THRESHOLD} b (the rule's threshold); drop --choke-gap"
        )));
    }
    let reference = ChokeReference::of(&requested, slab.mesh("default")?)?;
    let study = ChokeStudy::new(&requested, requested.fold()?.f_crit, &reference);
    let points = over_overloads(
        &args.ratios,
        run,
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
    Ok(ScaledCurveWithErrors {
        aspect: requested.geometry().aspect(),
        mesh,
        reference_mesh: reference,
        min_gap_threshold: CHOKE_THRESHOLD,
        time_unit: TIME_UNIT,
        points,
        aspect_text: slab.aspect.clone().unwrap_or_default(),
    })
}

/// `characteristic --aspect ...`: times in t*.
pub fn characteristic_scaled(
    args: &CharacteristicRequest,
    slab: &SlabInputs,
    run: Run<'_>,
) -> Result<CharacteristicOutput, AppError> {
    if args.error_bar {
        return Ok(CharacteristicOutput::ScaledWithErrors(Box::new(
            characteristic_with_error_bars(args, slab, run)?,
        )));
    }
    use softfuse_solver::transient::choke_time_observed;
    let cell = &args.cell;
    let problem = slab.problem("default")?;
    let fc = problem.fold()?.f_crit;
    let settings = cell.run.settings();
    let points = over_overloads(
        &args.ratios,
        run,
        |ratio, observer| choke_time_observed(&problem, fc, ratio, settings, observer),
        |ratio, point| {
            format!(
                "  Q/Q_c = {ratio}: chokes at t = {:.7} t*",
                point.choke_time
            )
        },
    )?;
    Ok(CharacteristicOutput::Scaled(Box::new(ScaledCurve {
        aspect: problem.geometry().aspect(),
        mesh: problem.mesh().label.clone(),
        critical_fsi_parameter: fc,
        min_gap_threshold: cell.run.choke_gap,
        time_unit: TIME_UNIT,
        points,
        aspect_text: slab.aspect.clone().unwrap_or_default(),
    })))
}
