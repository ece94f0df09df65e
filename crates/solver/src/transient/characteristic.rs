//! The run to choke at an overload and the fuse's time-flux curve built from it.

use super::*;

/// A compressible slab (`0 < kappa < kappa*`) has tripped once its inlet pressure first
/// reaches this fraction of the throttled steady state's: the pressure rises through the
/// collapse onto the throttled branch and settles slowly, so this marks the collapse, not
/// the slow tail. The pressure, an integral over the gap, rises monotonically in the runs
/// tried, where the minimum gap undershoots its final value by up to 16 % as the neck
/// crosses nodes, which made a criterion on the gap jump with the overload.
pub const TRIP_PRESSURE_FRACTION: f64 = 0.9;

/// How a run above the cutoff that did not choke ended: settled in the throttled steady
/// state of a compressible slab.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrottledEnd {
    /// Minimum gap of the throttled steady state (units of b).
    pub min_gap: f64,
    /// Its inlet pressure (units of `G b/d`, at the run's pressure radius).
    pub inlet_pressure: f64,
    /// When the run was steady (units of `t*`).
    pub settled_at: f64,
}

/// One point of the time-flux characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CharacteristicPoint {
    /// `Q/Q_c = F/F_c`.
    pub flux_ratio: f64,
    /// Time to choke (units of `t*`) at the stated minimum-gap threshold; for a slab that
    /// throttles ([`Self::throttled`]) the time to trip ([`TRIP_PRESSURE_FRACTION`]).
    pub choke_time: f64,
    /// The throttled state a compressible slab settled in instead of choking.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub throttled: Option<ThrottledEnd>,
    pub steps: usize,
    pub newton_iterations: usize,
    /// Newton Jacobians built and factorised during the run.
    pub jacobian_builds: usize,
    pub factorisations: usize,
    pub seconds: f64,
}

/// The time to choke at `Q/Q_c = ratio` (> 1) from the undeformed cell: the run at
/// `ratio * critical_flux` until the minimum gap reaches `settings.choke_gap`. `observer`
/// sees every accepted step and returns `false` to cancel ([`SolverError::Cancelled`]).
/// A compressible slab that settles in a throttled steady state instead has tripped: the
/// point gives its time to trip and the state ([`CharacteristicPoint::throttled`]). A run
/// that neither chokes nor throttles (an incompressible slab that stalls near the fold, or
/// the end time) is [`SolverError::NotChoked`] with what it did.
pub fn choke_time_observed(
    problem: &SteadyProblem,
    critical_flux: f64,
    ratio: f64,
    settings: TransientSettings,
    mut observer: impl Observe<Sample>,
) -> Result<CharacteristicPoint, SolverError> {
    if !(ratio.is_finite() && ratio > 1.0) {
        return Err(SolverError::InvalidParameter {
            name: "flux-ratio",
            value: ratio,
            accepted: "Q/Q_c > 1 (below the fold the cell reaches a steady state)".into(),
        });
    }
    let start = Instant::now();
    let mut run = Transient::new(problem, Supply::Flux(ratio * critical_flux), settings)?;
    let (mut steps, mut min_gap) = (0, 1.0);
    // The inlet pressure against time, for the time to trip of a slab that throttles.
    let mut pressures: Vec<(f64, f64)> = Vec::new();
    let outcome = loop {
        match run.step()? {
            TimeStep::Accepted(sample) => {
                steps += 1;
                min_gap = sample.min_gap;
                if let Some(p) = sample.inlet_pressure {
                    pressures.push((sample.time, p));
                }
                if !observer.observe(&sample) {
                    return Err(SolverError::Cancelled);
                }
            }
            TimeStep::Finished(o) => break o,
        }
    };
    let point = |time: f64, throttled: Option<ThrottledEnd>| CharacteristicPoint {
        flux_ratio: ratio,
        choke_time: time,
        throttled,
        steps,
        newton_iterations: run.newton_iterations,
        jacobian_builds: run.jacobian_builds,
        factorisations: run.factorisations,
        seconds: start.elapsed().as_secs_f64(),
    };
    match outcome {
        Outcome::Choked { time, .. } => Ok(point(time, None)),
        // An incompressible slab has no steady state above its fold: a run that stopped
        // moving there is in the slow passage past the fold, not at rest.
        Outcome::Steady { time } if problem.slab().is_incompressible() => {
            Err(SolverError::NotChoked {
                reason: format!(
                    "at Q/Q_c = {ratio} the run is inconclusive: the deflection all but stopped at t = {time:.4} t* (minimum gap {min_gap:.4} b), but no steady state exists above the fold; this close to it the passage past the fold is too slow to resolve (take Q/Q_c further from 1)"
                ),
            })
        }
        // A compressible slab above its fold settles on the throttled branch: it tripped.
        Outcome::Steady { time } => {
            let last = pressures.last().map_or(f64::NAN, |p| p.1);
            let trip = trip_time(&pressures, TRIP_PRESSURE_FRACTION * last).unwrap_or(time);
            Ok(point(
                trip,
                Some(ThrottledEnd {
                    min_gap,
                    inlet_pressure: last,
                    settled_at: time,
                }),
            ))
        }
        Outcome::EndTime { time } => Err(SolverError::NotChoked {
            reason: format!(
                "at Q/Q_c = {ratio} the end time t = {time:.4} t* came first (minimum gap {min_gap:.4} b)"
            ),
        }),
    }
}

/// The time to trip of a run that settled throttled: when its inlet pressure first reached
/// [`TRIP_PRESSURE_FRACTION`] of its final value (`None` without pressures).
pub fn trip_time_of(samples: &[Sample]) -> Option<f64> {
    let pressures: Vec<(f64, f64)> = samples
        .iter()
        .filter_map(|s| s.inlet_pressure.map(|p| (s.time, p)))
        .collect();
    let last = pressures.last()?.1;
    trip_time(&pressures, TRIP_PRESSURE_FRACTION * last)
}

/// The first time the pressure of `pressures` (`(t, p)` in time order, from the open
/// cell at zero) reaches `threshold`, linear in time between the two samples around it.
fn trip_time(pressures: &[(f64, f64)], threshold: f64) -> Option<f64> {
    let mut before = (0.0, 0.0);
    for &(t, p) in pressures {
        if p >= threshold {
            let (t0, p0) = before;
            let frac = if p > p0 {
                (threshold - p0) / (p - p0)
            } else {
                1.0
            };
            return Some(t0 + frac.clamp(0.0, 1.0) * (t - t0));
        }
        before = (t, p);
    }
    None
}

/// `t_choke` against `Q/Q_c` for each ratio (all above 1), on the problem's mesh; the
/// runs share the factorised problem and run in parallel on the current rayon pool.
pub fn characteristic(
    problem: &SteadyProblem,
    critical_flux: f64,
    ratios: &[f64],
    settings: TransientSettings,
) -> Result<Vec<CharacteristicPoint>, SolverError> {
    use rayon::prelude::*;
    ratios
        .par_iter()
        .map(|&ratio| {
            choke_time_observed(
                problem,
                critical_flux,
                ratio,
                settings,
                crate::observe::unobserved,
            )
        })
        .collect()
}

/// The first time the minimum gap of `samples` (in time order) reaches `threshold`,
/// linear in time between the two samples around the crossing; `None` if it never does.
pub fn gap_crossing_time(samples: &[Sample], threshold: f64) -> Option<f64> {
    samples.windows(2).find_map(|pair| {
        let (a, b) = (&pair[0], &pair[1]);
        (a.min_gap > threshold && b.min_gap <= threshold).then(|| {
            let frac = (a.min_gap - threshold) / (a.min_gap - b.min_gap);
            a.time + frac * (b.time - a.time)
        })
    })
}

/// Below this minimum gap (units of b) a rise of the minimum gap between steps counts as
/// a sign of the under-resolved neck ([`ClosureResolution`]).
pub const CLOSURE_STAGE_GAP: f64 = 0.05;

/// How the last stage of a closure shows on the mesh: at a constant flux above the fold
/// the minimum gap should only fall, but where the neck is narrower than the elements the
/// minimum of the piecewise-quadratic surface rises as the neck crosses nodes (on every
/// mesh, 2 to 13 % at A = 8.57 with converged time steps; README, "Time evolution and
/// choking"). The time to choke still converges on nested meshes; the rises say the
/// profile at the neck is not resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosureResolution {
    /// Steps below [`CLOSURE_STAGE_GAP`] at which the minimum gap rose.
    pub rises: usize,
    /// The largest rise relative to the gap before it.
    pub largest_rise: f64,
}

impl ClosureResolution {
    /// The rises of the minimum gap of `samples` (in time order) below
    /// [`CLOSURE_STAGE_GAP`].
    pub fn of(samples: &[Sample]) -> Self {
        let (mut rises, mut largest_rise) = (0, 0.0f64);
        for pair in samples.windows(2) {
            let (a, b) = (pair[0].min_gap, pair[1].min_gap);
            if a < CLOSURE_STAGE_GAP && a > 0.0 && b > a {
                rises += 1;
                largest_rise = largest_rise.max(b / a - 1.0);
            }
        }
        Self {
            rises,
            largest_rise,
        }
    }

    /// The closure diagnostics of a run that choked (`None` for any other end).
    pub fn of_run(run: &TransientRun) -> Option<Self> {
        matches!(run.outcome, Outcome::Choked { .. }).then(|| Self::of(&run.samples))
    }

    /// Whether the closure was under-resolved (the minimum gap rose at all).
    pub fn under_resolved(&self) -> bool {
        self.rises > 0
    }
}

/// The time the minimum gap would reach zero, extrapolated linearly from the last two
/// samples with an open gap (the final collapse takes a few steps of ~1e-6 t*).
pub fn zero_gap_time(samples: &[Sample]) -> Option<f64> {
    let open: Vec<&Sample> = samples.iter().filter(|s| s.min_gap > 0.0).collect();
    let [.., a, b] = open.as_slice() else {
        return None;
    };
    (b.min_gap < a.min_gap && b.time > a.time)
        .then(|| b.time + b.min_gap * (b.time - a.time) / (a.min_gap - b.min_gap))
}
