//! Time runs of a design in its own units: the evolution from the undeformed cell at a
//! constant flux or pressure drop, and the fuse's time-flux curve (time to choke against
//! `Q/Q_c`, in seconds). Owns only the conversion between SI and the solver's scales
//! (`t* = 12 mu d^3/(G b^3)`, `F = 12 mu Q d/(2 pi G b^4)`, pressures in `G b/d`, radii
//! in `d`, deflections in `b`); the time stepping is the solver's.

use crate::calc::{Cutoff, Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
use softfuse_solver::transient::{
    ClosureResolution, MAX_FLUX_RATIO, MAX_PRESSURE_DROP, Supply, TRIP_PRESSURE_FRACTION,
    Transient, TransientSettings, choke_time_observed, steady_above_the_fold,
};
/// A design's run gives the solver's step and outcome in SI: times in s, the gaps, the
/// deflection and the distances in m, fluxes in m^3/s, volumes in m^3, the rate in m/s.
pub use softfuse_solver::transient::{Outcome, Sample};

/// The SI unit of each of [`Sample::COLUMNS`], as a CSV header writes it (`t_s`, ...).
pub const SAMPLE_SI_UNITS: [&str; 11] = [
    "s", "m", "m", "m", "m", "m3_s", "m3_s", "m3", "m3", "m3", "Pa",
];
use softfuse_solver::{Geometry, MeshSpec, Observe, SteadyProblem};
use softfuse_surrogate::Surrogates;
use std::time::Instant;

/// What drives a time run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Drive {
    /// A constant flux `Q` (m^3/s).
    Flux { flux: f64 },
    /// A constant flux `Q/Q_c` times the solver's cutoff on the run's mesh.
    FluxRatio { flux_ratio: f64 },
    /// A constant pressure drop (Pa) from `inlet_radius` (m) to the rim.
    PressureDrop {
        pressure_drop: f64,
        inlet_radius: f64,
    },
    /// A syringe pump at `flux` (m^3/s) into the compliance of its syringe and tubing
    /// (m^3/Pa), which stops when the inlet pressure reaches `stall_pressure` (Pa; `None`:
    /// never), at the port `inlet_radius` (m).
    Syringe {
        flux: f64,
        compliance: f64,
        stall_pressure: Option<f64>,
        inlet_radius: f64,
    },
    /// A pressure source (Pa) behind a series resistance (Pa s/m^3), at the port.
    Source {
        pressure: f64,
        resistance: f64,
        inlet_radius: f64,
    },
}

/// The run's limits in the designer's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeLimits {
    /// The run stops here if it has neither choked nor settled (s); `None`: `1e6 t*`.
    pub end_time: Option<f64>,
    /// The minimum gap that counts as choked, as a fraction of the gap `b`, in (0, 0.5].
    pub choke_gap: f64,
    /// The local tolerance of the time steps (the solver's `TOLERANCE_RANGE`).
    pub tolerance: f64,
    /// The inlet port's radius (m), where the inlet pressure is read; `None`: the default
    /// port ([`crate::query::DEFAULT_INLET_RADIUS`]) where it fits within half the cell's
    /// radius, else a twentieth of that radius.
    pub inlet_radius: Option<f64>,
    /// Start from the steady state at this flux (m^3/s) instead of the undeformed cell:
    /// on the open branch below the cutoff, above it (a compressible slab) the throttled
    /// state; the run's own drive switches on at `t = 0`.
    pub start_flux: Option<f64>,
}

impl Default for TimeLimits {
    fn default() -> Self {
        Self {
            end_time: None,
            choke_gap: TransientSettings::default().choke_gap,
            tolerance: TransientSettings::default().tolerance,
            inlet_radius: None,
            start_flux: None,
        }
    }
}

/// A design's time run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeRun {
    pub aspect_ratio: f64,
    pub compressibility: f64,
    pub drive: Drive,
    /// The constant flux of a flux-driven run (m^3/s) and its ratio to the solver's
    /// cutoff on this mesh.
    pub flux: Option<f64>,
    pub flux_ratio: Option<f64>,
    /// The solver's cutoff `Q_c` on this mesh (m^3/s; flux-driven runs only).
    pub critical_flux: Option<f64>,
    /// The inlet radius the pressure drop was applied at, snapped to a mesh vertex (m).
    pub inlet_radius_used: Option<f64>,
    /// Where the samples' inlet pressure is read (m).
    pub pressure_radius: Option<f64>,
    /// When a syringe pump stalled (s; None: it did not, or no pump).
    pub stalled_at: Option<f64>,
    /// The highest inlet pressure of the run (Pa).
    pub peak_pressure: Option<f64>,
    /// A compressible slab that settled throttled above its cutoff: the time to trip (s),
    /// when the inlet pressure first reached 90 % of its final value.
    pub trip_time: Option<f64>,
    /// The flux of the steady state the run started from (m^3/s; None: the undeformed
    /// cell) and whether that state was throttled.
    pub start_flux: Option<f64>,
    pub started_throttled: Option<bool>,
    pub outcome: Outcome,
    /// A "steady" end above the fold of an incompressible slab: the run stopped moving in
    /// the slow passage past the fold, it did not settle.
    pub inconclusive: bool,
    /// How the last stage of a choke showed on the mesh (choked runs only): rises of the
    /// minimum gap say the neck was narrower than the elements.
    pub closure: Option<ClosureResolution>,
    /// `t* = 12 mu d^3/(G b^3)` (s).
    pub time_scale: f64,
    pub mesh: String,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub stagnant_steps: usize,
    /// Wall time of the run (s).
    pub seconds: f64,
    /// Every accepted step, SI.
    pub samples: Vec<Sample>,
}

/// The solver's scales of one design.
#[derive(Debug, Clone, Copy)]
struct Scales {
    /// s per t*.
    time: f64,
    /// m^3/s per unit of `F`.
    flux: f64,
    /// Pa per `G b/d`.
    pressure: f64,
    /// m per slab depth `d` and per gap `b`.
    depth: f64,
    gap: f64,
    /// `A = R_o/d`.
    aspect: f64,
}

impl Scales {
    fn of(design: &Design, cut: &Cutoff) -> Self {
        Self {
            time: design.time_scale(),
            // F = A Q/Q_c*, so one unit of F is Q_c*/A.
            flux: cut.flux_scale / cut.aspect_ratio,
            pressure: design.modulus * design.gap / design.depth,
            depth: design.depth,
            gap: design.gap,
            aspect: cut.aspect_ratio,
        }
    }

    fn sample(&self, p: &Sample) -> Sample {
        // The volumes share one unit, F t* (the solver's balance
        // injected = outflow + gap volume change holds in it).
        let volume = self.flux * self.time;
        Sample {
            time: p.time * self.time,
            flux_in: p.flux_in * self.flux,
            outflux: p.outflux * self.flux,
            central_deflection: p.central_deflection.map(|w| w * self.gap),
            min_gap: p.min_gap * self.gap,
            min_gap_distance_from_rim: p.min_gap_distance_from_rim * self.depth,
            front: p.front.map(|r| r * self.depth),
            injected: p.injected * volume,
            outflow: p.outflow * volume,
            gap_volume_change: p.gap_volume_change * volume,
            inner_volume: p.inner_volume * volume,
            inner_outflow: p.inner_outflow * volume,
            rate: p.rate * self.gap / self.time,
            step_size: p.step_size * self.time,
            inlet_pressure: p.inlet_pressure.map(|v| v * self.pressure),
        }
    }

    fn outcome(&self, o: Outcome) -> Outcome {
        match o {
            Outcome::Steady { time } => Outcome::Steady {
                time: time * self.time,
            },
            Outcome::Choked { time, threshold } => Outcome::Choked {
                time: time * self.time,
                threshold: threshold * self.gap,
            },
            Outcome::EndTime { time } => Outcome::EndTime {
                time: time * self.time,
            },
        }
    }
}

/// The design's slab problem on `mesh`, its cutoff and its scales.
fn prepare(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
) -> Result<(SteadyProblem, Cutoff, Scales), DesignError> {
    if design.inlet_offset > 0.0 {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: "the time runs are of the centred cell (the off-centre cell has its steady fold only); clear the inlet offset for a time run".into(),
        });
    }
    let cut = cutoff(design, s)?;
    let problem = centred_problem(design, &cut, mesh)?;
    let scales = Scales::of(design, &cut);
    Ok((problem, cut, scales))
}

/// The solver's problem of the centred cell of `design` (its A from `cut`, its slab) on
/// `mesh`: what the time runs, the trip and the law solve.
pub(crate) fn centred_problem(
    design: &Design,
    cut: &Cutoff,
    mesh: MeshSpec,
) -> Result<SteadyProblem, DesignError> {
    Ok(SteadyProblem::compressible(
        Geometry::axisymmetric(cut.aspect_ratio)?,
        design.slab.to_solver(design.modulus)?,
        mesh,
    )?)
}

fn settings(limits: TimeLimits, scales: &Scales) -> Result<TransientSettings, DesignError> {
    let mut settings = TransientSettings {
        choke_gap: limits.choke_gap,
        tolerance: limits.tolerance,
        ..Default::default()
    };
    if let Some(end) = limits.end_time {
        if !(end.is_finite() && end > 0.0) {
            return Err(DesignError::Input {
                field: "end-time",
                given: format!("{end} s"),
                reason: "expected a time greater than zero".into(),
            });
        }
        settings.end_time = end / scales.time;
    }
    let cell_radius = scales.depth * scales.aspect;
    let length = |v| {
        crate::units::format(
            crate::units::Kind::Length,
            v,
            crate::units::UnitSystem::Engineering,
        )
    };
    let port = match limits.inlet_radius {
        Some(r) if !(r.is_finite() && r > 0.0 && r < 0.5 * cell_radius) => {
            return Err(DesignError::Input {
                field: "inlet-radius",
                given: length(r),
                reason: format!(
                    "expected a port radius above 0 and below half the cell's radius ({})",
                    length(0.5 * cell_radius)
                ),
            });
        }
        Some(r) => r,
        None if crate::query::DEFAULT_INLET_RADIUS < 0.5 * cell_radius => {
            crate::query::DEFAULT_INLET_RADIUS
        }
        None => 0.05 * cell_radius,
    };
    settings.pressure_radius = Some(port / scales.depth);
    Ok(settings)
}

/// Runs the design from the undeformed cell under `drive` on `mesh`; `observer` sees
/// every accepted step (SI) and returns `false` to cancel.
pub fn time_run(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
    drive: Drive,
    limits: TimeLimits,
    mut observer: impl Observe<Sample>,
) -> Result<TimeRun, DesignError> {
    let start = Instant::now();
    let (problem, cut, scales) = prepare(design, s, mesh)?;
    let settings = settings(limits, &scales)?;
    let (supply, critical) = match drive {
        Drive::Flux { flux } => {
            positive("flux", flux, "m^3/s")?;
            let fold = problem.fold()?;
            (Supply::Flux(flux / scales.flux), Some(fold.f_crit))
        }
        Drive::FluxRatio { flux_ratio } => {
            if !(flux_ratio.is_finite() && flux_ratio > 0.0 && flux_ratio <= MAX_FLUX_RATIO) {
                return Err(DesignError::Input {
                    field: "flux-ratio",
                    given: format!("{flux_ratio}"),
                    reason: format!("expected a ratio Q/Q_c in (0, {MAX_FLUX_RATIO}]"),
                });
            }
            let fold = problem.fold()?;
            (Supply::Flux(flux_ratio * fold.f_crit), Some(fold.f_crit))
        }
        Drive::PressureDrop {
            pressure_drop,
            inlet_radius,
        } => {
            positive("pressure-drop", pressure_drop, "Pa")?;
            positive("inlet-radius", inlet_radius, "m")?;
            let drop = pressure_drop / scales.pressure;
            if drop > MAX_PRESSURE_DROP {
                return Err(DesignError::Input {
                    field: "pressure-drop",
                    given: format!("{pressure_drop} Pa"),
                    reason: format!(
                        "is {drop:.3e} G b/d; expected at most {MAX_PRESSURE_DROP:e} G b/d = {:.4e} Pa for this design (beyond it the first steps fail)",
                        MAX_PRESSURE_DROP * scales.pressure
                    ),
                });
            }
            let supply = Supply::PressureDrop {
                drop,
                inlet_radius: inlet_radius / scales.depth,
            };
            (supply, None)
        }
        Drive::Syringe {
            flux,
            compliance,
            stall_pressure,
            inlet_radius,
        } => {
            positive("flux", flux, "m^3/s")?;
            positive("compliance", compliance, "m^3/Pa")?;
            positive("inlet-radius", inlet_radius, "m")?;
            if let Some(p) = stall_pressure {
                positive("stall-pressure", p, "Pa")?;
            }
            let fold = problem.fold()?;
            let supply = Supply::Pump {
                flux: flux / scales.flux,
                // dV/dp in F t* per G b/d.
                compliance: compliance * scales.pressure / (scales.flux * scales.time),
                stall: stall_pressure.map(|p| p / scales.pressure),
                inlet_radius: inlet_radius / scales.depth,
            };
            (supply, Some(fold.f_crit))
        }
        Drive::Source {
            pressure,
            resistance,
            inlet_radius,
        } => {
            positive("pressure-drop", pressure, "Pa")?;
            positive("inlet-radius", inlet_radius, "m")?;
            if !(resistance.is_finite() && resistance >= 0.0) {
                return Err(DesignError::Input {
                    field: "resistance",
                    given: format!("{resistance} Pa.s/m^3"),
                    reason: "must be zero or greater".into(),
                });
            }
            let supply = Supply::Source {
                pressure: pressure / scales.pressure,
                // G b/d per unit F.
                resistance: resistance * scales.flux / scales.pressure,
                inlet_radius: inlet_radius / scales.depth,
            };
            (supply, None)
        }
    };
    let mut transient = Transient::new(&problem, supply, settings)?;
    let mut started_throttled = None;
    if let Some(q0) = limits.start_flux {
        positive("from-flux", q0, "m^3/s")?;
        let f0 = q0 / scales.flux;
        let (state, throttled) =
            softfuse_solver::trip::steady_start(&problem, f0).map_err(|e| match e {
                softfuse_solver::SolverError::AboveFold { fold, .. } => DesignError::Conflict {
                    field: "from-flux",
                    reason: format!(
                        "{} is above the cutoff {} of this mesh, where an incompressible slab has no steady state to start from",
                        crate::units::format(crate::units::Kind::Flux, q0, crate::units::UnitSystem::Engineering),
                        crate::units::format(crate::units::Kind::Flux, fold * scales.flux, crate::units::UnitSystem::Engineering)
                    ),
                },
                other => other.into(),
            })?;
        transient = transient.starting_from(&state, f0)?;
        started_throttled = Some(throttled);
    }
    let run = transient.run_observed(|p: &Sample| observer.observe(&scales.sample(p)))?;
    let inconclusive = critical.is_some_and(|fc| steady_above_the_fold(&run, fc, problem.slab()));
    // Settled above the fold with a compressible slab (the flux into the cell at the end
    // above the fold's): it tripped onto the throttled branch.
    let throttled_end = !problem.slab().is_incompressible()
        && started_throttled != Some(true)
        && matches!(run.outcome, Outcome::Steady { .. })
        && critical
            .zip(run.samples.last())
            .is_some_and(|(fc, s)| s.flux_in > fc);
    let flux = match run.supply {
        Supply::Flux(f) => Some(f * scales.flux),
        _ => None,
    };
    Ok(TimeRun {
        aspect_ratio: cut.aspect_ratio,
        compressibility: cut.compressibility,
        drive,
        flux,
        flux_ratio: match (run.supply, critical) {
            (Supply::Flux(f), Some(fc)) => Some(f / fc),
            _ => None,
        },
        critical_flux: critical.map(|fc| fc * scales.flux),
        inlet_radius_used: run.inlet_radius.map(|r| r * scales.depth),
        pressure_radius: run.pressure_radius.map(|r| r * scales.depth),
        start_flux: limits.start_flux,
        started_throttled,
        stalled_at: run.stalled_at.map(|t| t * scales.time),
        peak_pressure: run
            .samples
            .iter()
            .filter_map(|p| p.inlet_pressure)
            .reduce(f64::max)
            .map(|p| p * scales.pressure),
        trip_time: throttled_end
            .then(|| softfuse_solver::transient::trip_time_of(&run.samples))
            .flatten()
            .map(|t| t * scales.time),
        outcome: scales.outcome(run.outcome),
        inconclusive,
        closure: ClosureResolution::of_run(&run),
        time_scale: scales.time,
        mesh: problem.mesh().label.clone(),
        steps: run.steps,
        rejected_steps: run.rejected_steps,
        newton_iterations: run.newton_iterations,
        stagnant_steps: run.stagnant_steps,
        seconds: start.elapsed().as_secs_f64(),
        samples: run.samples.iter().map(|p| scales.sample(p)).collect(),
    })
}

fn positive(field: &'static str, v: f64, unit: &str) -> Result<(), DesignError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(DesignError::Input {
            field,
            given: format!("{v} {unit}"),
            reason: "must be greater than zero".into(),
        })
    }
}

/// One point of the time-flux curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChokePoint {
    /// `Q/Q_c` with the solver's `Q_c` on the run's mesh.
    pub flux_ratio: f64,
    /// The run's flux (m^3/s).
    pub flux: f64,
    /// Time to choke (s) and in units of `t*`; for a slab that throttles instead
    /// ([`Self::throttled`]) the time to trip (its minimum gap within
    /// [`TRIP_PRESSURE_FRACTION`] of the throttled state's inlet pressure).
    pub choke_time: f64,
    pub choke_time_scaled: f64,
    /// The throttled steady state a compressible slab settled in instead of choking.
    pub throttled: Option<ThrottledPoint>,
    /// Whether this is the operating flux the designer gave.
    pub operating: bool,
    pub steps: usize,
    /// Wall time of the run (s).
    pub seconds: f64,
}

/// The throttled steady state a run above the cutoff settled in (a compressible slab).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThrottledPoint {
    /// Minimum gap (m) and in units of b.
    pub min_gap: f64,
    pub min_gap_ratio: f64,
    /// Inlet pressure (Pa) at the port.
    pub inlet_pressure: f64,
    /// When the run was steady (s).
    pub settle_time: f64,
}

impl ChokePoint {
    /// What the cell did at this overload, as a verb: `chokes` or `trips` (to a throttled
    /// state).
    pub fn verb(&self) -> &'static str {
        if self.throttled.is_some() {
            "trips"
        } else {
            "chokes"
        }
    }
}

/// The fuse's time-flux curve: how fast the design chokes above its cutoff.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeFluxCurve {
    pub aspect_ratio: f64,
    pub compressibility: f64,
    /// The solver's cutoff on this mesh (m^3/s), which the ratios are relative to.
    pub critical_flux: f64,
    /// `t* = 12 mu d^3/(G b^3)` (s).
    pub time_scale: f64,
    /// The minimum gap that counts as choked (m) and as a fraction of `b`.
    pub min_gap_threshold: f64,
    pub min_gap_threshold_ratio: f64,
    pub mesh: String,
    /// By increasing `Q/Q_c`.
    pub points: Vec<ChokePoint>,
    /// The operating flux when it does not choke (at or below the solver's cutoff), so
    /// it has no point.
    pub operating_below_cutoff: Option<f64>,
    /// Wall time of the whole curve (s).
    pub seconds: f64,
}

impl TimeFluxCurve {
    /// What the curve's times measure: the time to choke (the minimum gap at the
    /// threshold) or, for a slab that throttles instead, the time to trip.
    pub fn criterion(&self, sys: crate::units::UnitSystem) -> String {
        let threshold =
            crate::units::format_digits(crate::units::Kind::Length, self.min_gap_threshold, sys, 3);
        if self.points.iter().any(|p| p.throttled.is_some()) {
            format!(
                "time to trip (the inlet pressure first at {:.0} % of the throttled steady state's the cell settles in; a run that chokes: the minimum gap at {threshold})",
                100.0 * TRIP_PRESSURE_FRACTION
            )
        } else {
            format!("time to choke (minimum gap {threshold})")
        }
    }
}

/// What the curve's observer sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CurveProgress {
    /// The fold is being solved (the cutoff every ratio refers to).
    Fold,
    /// Run `index` (0-based) of `runs`, at `flux_ratio`, reached `sample`.
    Step {
        index: usize,
        runs: usize,
        flux_ratio: f64,
        sample: Sample,
    },
    /// A point is done.
    Point(ChokePoint),
}

/// Time to choke at each overload `ratios` (each > 1) and, when `operating_flux` (m^3/s)
/// lies above the solver's cutoff, at the operating flux too; on `mesh`, from the
/// undeformed cell. `observer` returns `false` to cancel.
pub fn time_flux_curve(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
    ratios: &[f64],
    operating_flux: Option<f64>,
    limits: TimeLimits,
    mut observer: impl Observe<CurveProgress>,
) -> Result<TimeFluxCurve, DesignError> {
    let start = Instant::now();
    let (problem, cut, scales) = prepare(design, s, mesh)?;
    let settings = settings(
        TimeLimits {
            end_time: None,
            ..limits
        },
        &scales,
    )?;
    if !observer.observe(&CurveProgress::Fold) {
        return Err(softfuse_solver::SolverError::Cancelled.into());
    }
    let fold = problem.fold()?;
    let critical_flux = fold.f_crit * scales.flux;
    let mut runs: Vec<(f64, bool)> = ratios.iter().map(|&r| (r, false)).collect();
    let mut operating_below_cutoff = None;
    if let Some(q) = operating_flux {
        positive("flux", q, "m^3/s")?;
        if q > critical_flux {
            runs.push((q / critical_flux, true));
        } else {
            operating_below_cutoff = Some(q);
        }
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let count = runs.len();
    let mut points = Vec::with_capacity(count);
    for (index, &(flux_ratio, operating)) in runs.iter().enumerate() {
        let p = choke_time_observed(&problem, fold.f_crit, flux_ratio, settings, |p: &Sample| {
            observer.observe(&CurveProgress::Step {
                index,
                runs: count,
                flux_ratio,
                sample: scales.sample(p),
            })
        })?;
        let point = ChokePoint {
            flux_ratio,
            flux: flux_ratio * critical_flux,
            choke_time: p.choke_time * scales.time,
            choke_time_scaled: p.choke_time,
            throttled: p.throttled.map(|t| ThrottledPoint {
                min_gap: t.min_gap * scales.gap,
                min_gap_ratio: t.min_gap,
                inlet_pressure: t.inlet_pressure * scales.pressure,
                settle_time: t.settled_at * scales.time,
            }),
            operating,
            steps: p.steps,
            seconds: p.seconds,
        };
        if !observer.observe(&CurveProgress::Point(point)) {
            return Err(softfuse_solver::SolverError::Cancelled.into());
        }
        points.push(point);
    }
    Ok(TimeFluxCurve {
        aspect_ratio: cut.aspect_ratio,
        compressibility: cut.compressibility,
        critical_flux,
        time_scale: scales.time,
        min_gap_threshold: limits.choke_gap * scales.gap,
        min_gap_threshold_ratio: limits.choke_gap,
        mesh: problem.mesh().label.clone(),
        points,
        operating_below_cutoff,
        seconds: start.elapsed().as_secs_f64(),
    })
}
