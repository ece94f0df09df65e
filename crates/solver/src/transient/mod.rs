//! The time-dependent cell (Eq. 3 of the paper): spreading, approach to a steady state,
//! and choking.
//!
//! Owns the method of lines on the surface grid of a [`SteadyProblem`] (its factorised
//! slab and compliance `K` are reused). The slab is quasi-static, `w = K f`, and the
//! fluid obeys `dw/dt = (1/m) d/ds (m g^3 dP/ds)` (docs/solver.md, Equations). Integrating the
//! lubrication equation from the axis gives the local flux
//!
//! ```text
//!   q(s, t) = F - dV/dt (s, t),   V(s, t) = int_0^s w m ds,
//! ```
//!
//! and the load on surface node `i`, by parts as in the steady problem,
//! `f_i = int_0^S omega q g^-3 Phi_i ds` with `Phi_i(s) = int_0^s phi_i m ds`, so that
//! `dV/dt` at a quadrature point is `sum_j Phi_j(s_p) dw_j/dt`. Each implicit step solves
//! `w - K f(w, dw/dt) = 0` by Newton with the analytic Jacobian, built in O(n^2) from the
//! structure of `K` and reused across iterations and steps while it still contracts;
//! `dw/dt` is the variable-step BDF formula of order `order` (default 4; the first steps
//! use the orders their history allows) written in log-time `ln(t + t_0)` (`t_0` the
//! first step: the early spreading is self-similar, and its geometric steps are then
//! constant steps), the step size is chosen from Milne's predictor-corrector estimate of
//! the local error, and Newton failures quarter it.
//!
//! A run stops at a steady state (a small rate of change and a steady residual below
//! [`STEADY_RESIDUAL`]), at choking
//! (the minimum gap below `choke_gap`: `t_choke` is interpolated between the two steps
//! around the crossing), or at `end_time`. With a fixed pressure drop between an inlet
//! radius and the rim instead of a fixed flux, `F(t)` joins the unknowns.
//!
//! Layout: this file holds the types, the state machine (`Transient::new`, `step` with
//! the step-size control, `run`) and `simulate`; [`step`] the implicit step and its
//! Newton; [`jacobian`] the step Jacobian, its storage and its LU; [`control`] the local
//! error estimate and the step-size factor; [`diagnostics`] the fluid front and the
//! volume bookkeeping of a sample;
//! [`characteristic`] the run to choke and the time-flux curve.

use crate::error::SolverError;
use crate::lubrication::{PointQuadrature, deflection_minimum, deflection_volume, gap_on_element};
use crate::material::Slab;
use crate::mesh::Geometry;
use crate::observe::Observe;
use crate::steady::SteadyProblem;
use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};
use std::time::Instant;

mod characteristic;
mod control;
mod diagnostics;
use diagnostics::{beyond, snap_to_vertex};
mod estimate;
mod jacobian;
mod settings;
mod start;
mod step;
mod supply;

pub use characteristic::{
    CLOSURE_STAGE_GAP, CharacteristicPoint, ClosureResolution, TRIP_PRESSURE_FRACTION,
    ThrottledEnd, characteristic, choke_time_observed, gap_crossing_time, trip_time_of,
    zero_gap_time,
};
pub use estimate::{
    CHOKE_THRESHOLD, ChokeReference, ChokeStudy, ChokeTimeWithError, ESTIMATE_TOLERANCE,
    choke_time_with_error,
};
pub use settings::{
    BOUNDARY_LAYER_RAMP, COMPRESSIBLE_PRESSURE_RAMP, DEFAULT_ORDER, DEFAULT_PRESSURE_RADIUS,
    DEFAULT_TOLERANCE, MAX_FLUX_RATIO, MAX_ORDER, MAX_PRESSURE_DROP, TOLERANCE_RANGE,
    TransientSettings,
};
pub use supply::Supply;

/// Whether `run` says "steady" where an incompressible slab has no steady state: at a
/// constant flux above `critical_flux` (the fold on the same mesh). Such a run stopped
/// moving in the slow passage past the fold and is inconclusive, not at rest.
pub fn steady_above_the_fold(run: &TransientRun, critical_flux: f64, slab: Slab) -> bool {
    matches!(run.outcome, Outcome::Steady { .. })
        && slab.is_incompressible()
        && matches!(run.supply, Supply::Flux(f) if f > critical_flux)
}

/// Shortest end time accepted (units of t*): the deflection's first resolved steps take
/// about this long.
pub const MIN_END_TIME: f64 = 1e-6;

/// Largest residual of the steady equations, relative to `max |w|`, at which a run that
/// stopped moving is called steady (the converged steady states of the runs in the
/// tests and the README sit near 1e-9).
pub const STEADY_RESIDUAL: f64 = 1e-5;

/// The state after an accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub time: f64,
    /// Flux in at the axis (`F`, or `Lambda` in 2D; varies for a pressure supply).
    pub flux_in: f64,
    /// Flux out at the rim `q(S)`.
    pub outflux: f64,
    /// Central deflection `w(0)` (cell only).
    pub central_deflection: Option<f64>,
    /// Minimum gap `1 + min w` (units of b) and where it is (`A - r`, slab depths).
    pub min_gap: f64,
    pub min_gap_distance_from_rim: f64,
    /// Front of the injected fluid `r_f` from `int_0^{r_f} r g dr = int F dt` (cell only;
    /// `None` once the front has reached the rim).
    pub front: Option<f64>,
    /// `int F dt`, `int q(S) dt` (trapezoid) and `int w m ds`: the global balance is
    /// `injected = outflow + gap volume change`.
    pub injected: f64,
    pub outflow: f64,
    pub gap_volume_change: f64,
    /// The same balance at mid-radius `s = S/2`: `V(S/2)` and `int q(S/2) dt`.
    pub inner_volume: f64,
    pub inner_outflow: f64,
    /// `max |dw/dt|`.
    pub rate: f64,
    pub step_size: f64,
    /// Pressure at the inlet radius, `P(r_in) = int_{r_in}^S omega q g^-3 ds` (units of
    /// `G b/d`; the rim is at zero), from the run's own pressure field (cell only; the
    /// radius is the pressure supply's or [`TransientSettings::pressure_radius`]).
    #[serde(default)]
    pub inlet_pressure: Option<f64>,
}

impl Sample {
    /// The names of the columns a time series is written with ([`Sample::columns`]), in
    /// order: time, central deflection, minimum gap, its distance from the rim, front,
    /// flux in, flux out, the three volumes of the balance, and the inlet pressure.
    pub const COLUMNS: [&'static str; 11] = [
        "t",
        "w0",
        "min_gap",
        "min_gap_distance_from_rim",
        "r_f",
        "flux_in",
        "outflux",
        "injected",
        "outflow",
        "gap_volume_change",
        "inlet_pressure",
    ];

    /// The values of [`Sample::COLUMNS`] (`None`: not defined for this sample).
    pub fn columns(&self) -> [Option<f64>; 11] {
        [
            Some(self.time),
            self.central_deflection,
            Some(self.min_gap),
            Some(self.min_gap_distance_from_rim),
            self.front,
            Some(self.flux_in),
            Some(self.outflux),
            Some(self.injected),
            Some(self.outflow),
            Some(self.gap_volume_change),
            self.inlet_pressure,
        ]
    }
}

/// How a run ended (in the solver's scales; a design's run gives the same in SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// The deflection stopped changing.
    Steady { time: f64 },
    /// The minimum gap crossed `threshold` at `time`.
    Choked {
        #[serde(rename = "choke_time")]
        time: f64,
        #[serde(rename = "min_gap_threshold")]
        threshold: f64,
    },
    /// `end_time` was reached first.
    EndTime { time: f64 },
}

/// A whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransientRun {
    pub geometry: Geometry,
    pub supply: Supply,
    /// The inlet radius actually used (snapped to a vertex), for a pressure supply.
    pub inlet_radius: Option<f64>,
    /// Where the samples' inlet pressure is read (cell only).
    #[serde(default)]
    pub pressure_radius: Option<f64>,
    /// When a pump stalled (its stall pressure reached; `None`: it did not, or no pump).
    #[serde(default)]
    pub stalled_at: Option<f64>,
    pub outcome: Outcome,
    pub samples: Vec<Sample>,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    /// Steps whose Newton iteration was accepted on stagnation at roundoff (residual
    /// below 1000x the tolerance and no longer falling) rather than at the tolerance.
    pub stagnant_steps: usize,
    /// Newton Jacobians built (each a dense `K Phi^T ...` product) and factorised (one
    /// per build, and one per large change of the step size).
    pub jacobian_builds: usize,
    pub factorisations: usize,
    pub seconds: f64,
    /// Final surface deflection.
    #[serde(skip)]
    pub deflection: Vec<f64>,
}

/// What one call of [`Transient::step`] produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStep {
    Accepted(Sample),
    Finished(Outcome),
}

/// The time-stepping state machine (callers may observe and stop it between steps).
pub struct Transient<'a> {
    problem: &'a SteadyProblem,
    quad: PointQuadrature,
    settings: TransientSettings,
    supply: Supply,
    /// Point mask for the pressure supply (1 outside the inlet, 0 inside).
    active: Vec<f64>,
    inlet_radius: Option<f64>,
    /// Point mask of the inlet pressure's integral (1 beyond the pressure radius; empty
    /// for the 2D layer, which has no inlet), the vertex it starts at, and the radius the
    /// pressure is read at (the stretch between the two is added analytically).
    pressure_mask: Vec<f64>,
    pressure_vertex: f64,
    pressure_radius: Option<f64>,
    far_field: Vec<f64>,
    time: f64,
    w: Vec<f64>,
    /// Earlier accepted states `(t, w)`, the most recent first (at most `order`).
    past: std::collections::VecDeque<(f64, Vec<f64>)>,
    /// The Newton Jacobian, reused across iterations and steps.
    jacobian: Option<jacobian::StepJacobian>,
    jacobian_builds: usize,
    factorisations: usize,
    flux: f64,
    step_size: f64,
    steps: usize,
    rejected: usize,
    newton_iterations: usize,
    stagnant_steps: usize,
    last: Sample,
    finished: Option<Outcome>,
    mid_index: usize,
    /// The 4-point rule of the front's volume integrals (built once, not every step).
    front_rule: crate::quadrature::GaussRule,
    /// `q(S/2)` at the last accepted step.
    last_inner_flux: f64,
    /// The volumes `int w m ds` over the cell and to `S/2` at the start (zero from the
    /// undeformed cell), which the samples' volumes are counted from; and whether the
    /// cell started full (from a steady state: no front to follow).
    volume_origin: (f64, f64),
    started_full: bool,
    /// The inlet pressure `sum c q` of the current state and of the states in `past` (a
    /// pump's compliance takes its rate), for the pressure-driven supplies.
    pressure: f64,
    past_pressure: std::collections::VecDeque<f64>,
    /// A pump's flux now (zero once it stalled) and when it stalled.
    pump_flux: f64,
    stalled_at: Option<f64>,
}

/// One converged implicit step.
struct Solved {
    w: Vec<f64>,
    flux: f64,
    /// The inlet pressure `sum c q` (pressure-driven supplies; 0 otherwise).
    pressure: f64,
    rate: Vec<f64>,
    iterations: usize,
    /// Accepted on stagnation (residual within 1000x the tolerance, no longer falling)
    /// rather than at the tolerance itself.
    stagnant: bool,
}

impl<'a> Transient<'a> {
    /// Starts from the undeformed, fluid-filled cell at `t = 0`.
    pub fn new(
        problem: &'a SteadyProblem,
        supply: Supply,
        settings: TransientSettings,
    ) -> Result<Self, SolverError> {
        let check = |name: &'static str, v: f64, accepted: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SolverError::InvalidParameter {
                    name,
                    value: v,
                    accepted: accepted.into(),
                })
            }
        };
        check(
            "end-time",
            settings.end_time,
            "a time > 0 (units of 12 mu d^3/(G b^3))",
        )?;
        if settings.end_time < MIN_END_TIME {
            return Err(SolverError::InvalidParameter {
                name: "end-time",
                value: settings.end_time,
                accepted: format!(
                    "a time of at least {MIN_END_TIME:e} t* (a shorter run resolves nothing of the evolution)"
                ),
            });
        }
        check(
            "choke-gap",
            settings.choke_gap,
            "a gap in (0, 0.5] (units of b)",
        )?;
        // A threshold near the undeformed gap would call the first step a choke.
        if settings.choke_gap > 0.5 {
            return Err(SolverError::InvalidParameter {
                name: "choke-gap",
                value: settings.choke_gap,
                accepted: "a gap in (0, 0.5] (units of b): a choke closes the gap, and above half of it the first steps would count".into(),
            });
        }
        if !(settings.tolerance.is_finite()
            && (TOLERANCE_RANGE.0..=TOLERANCE_RANGE.1).contains(&settings.tolerance))
        {
            return Err(SolverError::InvalidParameter {
                name: "tolerance",
                value: settings.tolerance,
                accepted: format!(
                    "a local tolerance in [{:e}, {:e}] (default {DEFAULT_TOLERANCE:e})",
                    TOLERANCE_RANGE.0, TOLERANCE_RANGE.1
                ),
            });
        }
        if !(1..=MAX_ORDER).contains(&settings.order) {
            return Err(SolverError::InvalidParameter {
                name: "order",
                value: settings.order as f64,
                accepted: format!("a BDF order from 1 to {MAX_ORDER}"),
            });
        }
        let mut settings = settings;
        if !problem.geometry().is_axisymmetric() && settings.ramp_time == 0.0 {
            settings.ramp_time = BOUNDARY_LAYER_RAMP;
        }
        if supply.pressure_driven()
            && !problem.slab().is_incompressible()
            && settings.ramp_time == 0.0
        {
            settings.ramp_time = COMPRESSIBLE_PRESSURE_RAMP;
        }
        if !(settings.ramp_time.is_finite() && settings.ramp_time >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "ramp-time",
                value: settings.ramp_time,
                accepted: "a time >= 0".into(),
            });
        }
        let quad = problem.coupling().point_quadrature();
        let nodes = problem.nodes();
        let length = problem.geometry().length();
        let (flux, active, inlet_radius) = match supply {
            Supply::Flux(f) => {
                check("flux", f, "a flux F > 0")?;
                let initial = if settings.ramp_time > 0.0 { 0.0 } else { f };
                (initial, vec![1.0; quad.position.len()], None)
            }
            supply => {
                match supply {
                    Supply::PressureDrop { drop, .. } => check(
                        "pressure-drop",
                        drop,
                        "a pressure drop > 0 (units of G b/d)",
                    )?,
                    Supply::Source {
                        pressure,
                        resistance,
                        ..
                    } => {
                        check(
                            "pressure",
                            pressure,
                            "a source pressure > 0 (units of G b/d)",
                        )?;
                        if !(resistance.is_finite() && resistance >= 0.0) {
                            return Err(SolverError::InvalidParameter {
                                name: "resistance",
                                value: resistance,
                                accepted: "a series resistance >= 0 (G b/d per unit F)".into(),
                            });
                        }
                    }
                    Supply::Pump {
                        flux,
                        compliance,
                        stall,
                        ..
                    } => {
                        check("flux", flux, "a pump flux F > 0")?;
                        check(
                            "compliance",
                            compliance,
                            "a compliance dV/dp > 0 (F t* per G b/d; an ideal pump is a flux supply)",
                        )?;
                        if let Some(p) = stall {
                            check("stall-pressure", p, "a stall pressure > 0 (units of G b/d)")?;
                        }
                    }
                    Supply::Flux(_) => {}
                }
                let inlet_radius = supply.inlet_radius().unwrap_or(f64::NAN);
                if !problem.geometry().is_axisymmetric() {
                    return Err(SolverError::InvalidParameter {
                        name: "supply",
                        value: inlet_radius,
                        accepted: "a pressure-driven supply for the axisymmetric cell only".into(),
                    });
                }
                if !(inlet_radius.is_finite() && inlet_radius > 0.0 && inlet_radius < 0.5 * length)
                {
                    return Err(SolverError::InvalidParameter {
                        name: "inlet-radius",
                        value: inlet_radius,
                        accepted: format!("a radius in (0, {}) slab depths", 0.5 * length),
                    });
                }
                let r_in = snap_to_vertex(nodes, inlet_radius);
                (0.0, beyond(&quad.position, r_in), Some(r_in))
            }
        };
        let pressure_radius = if !problem.geometry().is_axisymmetric() {
            None
        } else if let Some(r) = inlet_radius {
            Some(r)
        } else {
            let r = settings
                .pressure_radius
                .unwrap_or(DEFAULT_PRESSURE_RADIUS * length);
            if !(r.is_finite() && r > 0.0 && r < 0.5 * length) {
                return Err(SolverError::InvalidParameter {
                    name: "pressure-radius",
                    value: r,
                    accepted: format!("a radius in (0, {}) slab depths", 0.5 * length),
                });
            }
            Some(r)
        };
        let pressure_vertex = pressure_radius.map_or(0.0, |r| snap_to_vertex(nodes, r));
        let pressure_mask =
            pressure_radius.map_or(Vec::new(), |_| beyond(&quad.position, pressure_vertex));
        let n = nodes.len();
        let far_field = problem.far_field_response().to_vec();
        let mid = nodes
            .iter()
            .enumerate()
            .step_by(2)
            .min_by(|a, b| {
                (a.1 - 0.5 * length)
                    .abs()
                    .total_cmp(&(b.1 - 0.5 * length).abs())
            })
            .map_or(0, |(i, _)| i);
        Ok(Self {
            problem,
            quad,
            settings,
            supply,
            active,
            inlet_radius,
            pressure_mask,
            pressure_vertex,
            pressure_radius,
            far_field,
            time: 0.0,
            w: vec![0.0; n],
            past: std::collections::VecDeque::with_capacity(settings.order + 1),
            jacobian: None,
            jacobian_builds: 0,
            factorisations: 0,
            flux,
            step_size: settings.first_step,
            steps: 0,
            rejected: 0,
            newton_iterations: 0,
            stagnant_steps: 0,
            last: Sample {
                time: 0.0,
                flux_in: flux,
                outflux: 0.0,
                central_deflection: problem.geometry().is_axisymmetric().then_some(0.0),
                min_gap: 1.0,
                min_gap_distance_from_rim: 0.0,
                front: problem.geometry().is_axisymmetric().then_some(0.0),
                injected: 0.0,
                outflow: 0.0,
                gap_volume_change: 0.0,
                inner_volume: 0.0,
                inner_outflow: 0.0,
                rate: 0.0,
                step_size: 0.0,
                inlet_pressure: problem.geometry().is_axisymmetric().then_some(0.0),
            },
            finished: None,
            mid_index: mid,
            front_rule: crate::quadrature::GaussRule::new(4),
            last_inner_flux: flux,
            volume_origin: (0.0, 0.0),
            started_full: false,
            pressure: 0.0,
            past_pressure: std::collections::VecDeque::with_capacity(settings.order + 1),
            pump_flux: match supply {
                Supply::Pump { flux, .. } => flux,
                _ => 0.0,
            },
            stalled_at: None,
        })
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The latest accepted sample (the initial state's before the first step).
    pub fn last_sample(&self) -> Sample {
        self.last
    }

    pub fn deflection(&self) -> &[f64] {
        &self.w
    }

    pub fn inlet_radius(&self) -> Option<f64> {
        self.inlet_radius
    }

    /// Whether the current deflection solves the steady problem, not only stopped moving
    /// (a step too short to move it, or the slow passage near the fold, also gives a small
    /// rate). At constant flux the steady problem is `w = F (K h(w) + w_D)`: its residual,
    /// relative to `max |w|`, must be below [`STEADY_RESIDUAL`]. A pressure supply's steady
    /// states are those of its flux with the inlet masked; the rate criterion alone
    /// decides there.
    fn is_steady_state(&self) -> bool {
        if self.supply.pressure_driven() {
            return true;
        }
        let Some(response) = self.problem.response_per_flux(&self.w) else {
            return false;
        };
        let wmax = self.w.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
        let residual = self
            .w
            .iter()
            .zip(&response)
            .fold(0.0_f64, |m, (w, r)| m.max((w - self.flux * r).abs()));
        wmax > 0.0 && residual <= STEADY_RESIDUAL * wmax
    }

    /// Advances by one accepted step, or reports how the run ended.
    pub fn step(&mut self) -> Result<TimeStep, SolverError> {
        if let Some(o) = self.finished {
            return Ok(TimeStep::Finished(o));
        }
        let s = self.settings;
        if self.time >= s.end_time || self.steps >= s.max_steps {
            let o = Outcome::EndTime { time: self.time };
            self.finished = Some(o);
            return Ok(TimeStep::Finished(o));
        }
        loop {
            let h = self.step_size.min(s.max_step).min(s.end_time - self.time);
            let predicted = self.predict(h);
            match self.solve_step(h, &predicted) {
                Ok(solved) => {
                    self.newton_iterations += solved.iterations;
                    self.stagnant_steps += usize::from(solved.stagnant);
                    let (err, grow, wmax) = self.local_error(&solved, &predicted, h);
                    if err > 1.0 && h > s.min_step {
                        self.rejected += 1;
                        self.step_size = self.scaled_step(h, grow, false);
                        continue;
                    }
                    let next_step = self.scaled_step(h, grow, true);
                    let (sample, inner_flux) = self.sample(&solved, h);
                    let previous_gap = self.last.min_gap;
                    let previous_time = self.time;
                    let before = std::mem::replace(&mut self.w, solved.w);
                    self.past.push_front((self.time, before));
                    self.past.truncate(self.settings.order);
                    self.past_pressure
                        .push_front(std::mem::replace(&mut self.pressure, solved.pressure));
                    self.past_pressure.truncate(self.settings.order);
                    self.flux = solved.flux;
                    self.time += h;
                    self.steps += 1;
                    self.step_size = next_step;
                    self.last = sample;
                    self.last_inner_flux = inner_flux;
                    // A pump stops once the inlet pressure reaches its stall pressure.
                    if let Supply::Pump {
                        stall: Some(stall), ..
                    } = self.supply
                        && self.stalled_at.is_none()
                        && self.pressure >= stall
                    {
                        self.stalled_at = Some(self.time);
                        self.pump_flux = 0.0;
                    }
                    if sample.min_gap <= s.choke_gap {
                        // Linear interpolation of the gap between the two steps.
                        let frac = (previous_gap - s.choke_gap) / (previous_gap - sample.min_gap);
                        let t = previous_time + frac.clamp(0.0, 1.0) * h;
                        self.finished = Some(Outcome::Choked {
                            time: t,
                            threshold: s.choke_gap,
                        });
                    } else if sample.rate <= s.steady_rate * wmax && self.is_steady_state() {
                        self.finished = Some(Outcome::Steady { time: self.time });
                    }
                    return Ok(TimeStep::Accepted(sample));
                }
                Err(reason) => {
                    self.rejected += 1;
                    self.step_size = 0.25 * h;
                    if self.step_size < s.min_step {
                        return Err(SolverError::TimeStepFailed {
                            time: self.time,
                            step: self.steps,
                            min_gap: self.last.min_gap,
                            min_step: s.min_step,
                            reason,
                        });
                    }
                }
            }
        }
    }

    /// Runs to the end, keeping every accepted sample.
    pub fn run(self) -> Result<TransientRun, SolverError> {
        self.run_observed(crate::observe::unobserved)
    }

    /// [`Transient::run`], showing every accepted sample to `observer`, which returns
    /// `false` to cancel ([`SolverError::Cancelled`]).
    pub fn run_observed(
        mut self,
        mut observer: impl Observe<Sample>,
    ) -> Result<TransientRun, SolverError> {
        let start = Instant::now();
        let mut samples = vec![self.last];
        let outcome = loop {
            match self.step()? {
                TimeStep::Accepted(s) => {
                    if !observer.observe(&s) {
                        return Err(SolverError::Cancelled);
                    }
                    samples.push(s)
                }
                TimeStep::Finished(o) => break o,
            }
        };
        Ok(TransientRun {
            geometry: self.problem.geometry(),
            supply: self.supply,
            inlet_radius: self.inlet_radius,
            pressure_radius: self.pressure_radius,
            stalled_at: self.stalled_at,
            outcome,
            samples,
            steps: self.steps,
            rejected_steps: self.rejected,
            newton_iterations: self.newton_iterations,
            stagnant_steps: self.stagnant_steps,
            jacobian_builds: self.jacobian_builds,
            factorisations: self.factorisations,
            seconds: start.elapsed().as_secs_f64(),
            deflection: self.w,
        })
    }
}

/// Runs the transient for `supply` with default settings.
pub fn simulate(
    problem: &SteadyProblem,
    supply: Supply,
    settings: TransientSettings,
) -> Result<TransientRun, SolverError> {
    Transient::new(problem, supply, settings)?.run()
}
