//! The time to choke with its error bar: the rule that covers the time-step error, the
//! mesh error and the closure threshold (chosen by the choke-time convergence study of
//! the README, "Time evolution and choking").
//!
//! At `Q/Q_c = ratio` (each mesh at its own fold):
//!
//! * **time**: three runs on the requested mesh `h` at local tolerances `10 tau`, `tau`,
//!   `tau/10` give a Richardson extrapolation in the tolerance (ratio 10, the observed
//!   order; [`Richardson`]); its correction to the `tau` value, `c_t`, is the time-step
//!   error of a `tau` run. It is the same on the finer mesh to a few per cent (measured:
//!   2 % at A = 8.57, 1.02 Q_c), so it is carried over, with an allowance of a tenth of
//!   itself: `err_t = err(Richardson) + |c_t|/10`;
//! * **mesh**: one run on the next finer mesh `h/2` at `tau`: the value is that run's
//!   `t_h/2 + c_t`, and its mesh error is bounded by `|t_h/2 - t_h|` (a bound for any
//!   order of at least 1; the observed ratios of successive differences are 3 to 15);
//! * **threshold**: the choke time is the time the minimum gap reaches
//!   [`CHOKE_THRESHOLD`] `= 1e-3 b`; the finer run goes on to the linear extrapolation to
//!   zero gap, and the difference (up to 6e-5 relative: the last stage of closure into
//!   the rim corner is fast) joins the bar, so the value bounds both definitions.
//!
//! `error = err_t + |t_h/2 - t_h| + |t_h/2(0) - t_h/2(1e-3)|`. Checked against converged
//! values (default, fine and xfine runs extrapolated in the tolerance, then in the mesh)
//! at A = 8.57 and in 2D, 1.02 to 5 Q_c: the value is within 9.1e-5 relative and inside
//! its bar in every case (README, "Choke times with error bars").

use super::*;
use crate::convergence::Richardson;

/// The minimum gap (units of `b`) at which a run counts as choked for a quoted choke time.
pub const CHOKE_THRESHOLD: f64 = 1e-3;

/// The local tolerance of the runs a quoted choke time comes from (`tau`).
pub const ESTIMATE_TOLERANCE: f64 = 1e-5;

/// A time to choke with its error bar, by the rule of this module.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChokeTimeWithError {
    /// `Q/Q_c = F/F_c` (each mesh at its own fold).
    pub flux_ratio: f64,
    /// The time to choke (units of `t*`): the finer mesh's time to a minimum gap of
    /// [`CHOKE_THRESHOLD`], corrected for the time-step error.
    pub choke_time: f64,
    /// Its error bar: `time_error + mesh_error + threshold_error`.
    pub error: f64,
    pub time_error: f64,
    pub mesh_error: f64,
    pub threshold_error: f64,
    /// The time-step correction `c_t` added to the finer run's value.
    pub time_correction: f64,
    /// The requested mesh's time at `tau` and the finer mesh's (both uncorrected), and
    /// the finer mesh's times at a minimum gap of 1e-2 and extrapolated to zero gap
    /// (corrected by `time_correction`, like `choke_time`).
    pub requested_time: f64,
    pub finer_time: f64,
    pub time_at_gap_1e2: f64,
    pub time_at_zero_gap: f64,
    /// Observed order in the tolerance (None when the three values are not asymptotic).
    pub tolerance_order: Option<f64>,
    /// Accepted steps of the four runs, and their wall time.
    pub steps: usize,
    pub seconds: f64,
}

/// The two meshes of a [`choke_time_with_error`] study, each with its fold, prepared once
/// for all the overloads of a characteristic.
pub struct ChokeStudy<'a> {
    pub requested: &'a SteadyProblem,
    pub requested_flux: f64,
    pub finer: &'a SteadyProblem,
    pub finer_flux: f64,
}

/// The study's second mesh by its rule: the same cell (geometry and slab) on the next
/// finer mesh than the requested one, with its fold. The one place that picks it.
pub struct ChokeReference {
    pub problem: SteadyProblem,
    pub fold: crate::steady::FoldResult,
}

impl ChokeReference {
    /// The reference of `requested`, built on `requested_spec` (its mesh).
    pub fn of(
        requested: &SteadyProblem,
        requested_spec: crate::mesh::MeshSpec,
    ) -> Result<Self, SolverError> {
        let problem = SteadyProblem::compressible(
            requested.geometry(),
            requested.slab(),
            requested_spec.refined(1),
        )?;
        let fold = problem.fold()?;
        Ok(Self { problem, fold })
    }
}

impl<'a> ChokeStudy<'a> {
    /// The study of `requested` (its fold at `requested_flux`) against `reference`.
    pub fn new(
        requested: &'a SteadyProblem,
        requested_flux: f64,
        reference: &'a ChokeReference,
    ) -> Self {
        Self {
            requested,
            requested_flux,
            finer: &reference.problem,
            finer_flux: reference.fold.f_crit,
        }
    }
}

/// The run at `ratio` on `problem` at tolerance `tolerance`, to a minimum gap of
/// `stop_gap`: its samples and steps.
fn run_to_choke(
    problem: &SteadyProblem,
    critical_flux: f64,
    ratio: f64,
    tolerance: f64,
    stop_gap: f64,
    observer: &mut impl Observe<Sample>,
) -> Result<(Vec<Sample>, usize), SolverError> {
    let settings = TransientSettings {
        tolerance,
        choke_gap: stop_gap,
        ..TransientSettings::default()
    };
    let mut samples = Vec::new();
    choke_time_observed(problem, critical_flux, ratio, settings, |s: &Sample| {
        samples.push(*s);
        observer.observe(s)
    })
    .map(|point| (samples, point.steps))
}

fn crossing(samples: &[Sample], threshold: f64) -> Result<f64, SolverError> {
    gap_crossing_time(samples, threshold).ok_or_else(|| SolverError::NotChoked {
        reason: format!("the minimum gap never crossed {threshold} b"),
    })
}

/// The time to choke at `Q/Q_c = ratio` with its error bar (this module's rule).
/// `observer` sees every accepted step of the four runs and returns `false` to cancel.
pub fn choke_time_with_error(
    study: &ChokeStudy<'_>,
    ratio: f64,
    mut observer: impl Observe<Sample>,
) -> Result<ChokeTimeWithError, SolverError> {
    let start = Instant::now();
    let tau = ESTIMATE_TOLERANCE;
    let mut steps = 0;
    let mut requested = Vec::with_capacity(3);
    for tolerance in [10.0 * tau, tau, 0.1 * tau] {
        let (samples, n) = run_to_choke(
            study.requested,
            study.requested_flux,
            ratio,
            tolerance,
            CHOKE_THRESHOLD,
            &mut observer,
        )?;
        steps += n;
        requested.push(crossing(&samples, CHOKE_THRESHOLD)?);
    }
    let richardson = Richardson::new(&requested, 10.0).ok_or_else(|| SolverError::NotChoked {
        reason: "the choke times at three tolerances are not finite".into(),
    })?;
    let time_correction = richardson.extrapolated - requested[1];
    let time_error = richardson.extrapolation_error + 0.1 * time_correction.abs();
    // The finer run goes on below the threshold, for the extrapolation to zero gap.
    let (samples, n) = run_to_choke(
        study.finer,
        study.finer_flux,
        ratio,
        tau,
        0.1 * CHOKE_THRESHOLD,
        &mut observer,
    )?;
    steps += n;
    let finer_time = crossing(&samples, CHOKE_THRESHOLD)?;
    // The other thresholds' times, corrected by the same time-step correction.
    let time_at_zero_gap = zero_gap_time(&samples).unwrap_or(finer_time) + time_correction;
    let time_at_gap_1e2 = crossing(&samples, 1e-2)? + time_correction;
    let mesh_error = (finer_time - requested[1]).abs();
    let threshold_error = (time_at_zero_gap - time_correction - finer_time).abs();
    Ok(ChokeTimeWithError {
        flux_ratio: ratio,
        choke_time: finer_time + time_correction,
        error: time_error + mesh_error + threshold_error,
        time_error,
        mesh_error,
        threshold_error,
        time_correction,
        requested_time: requested[1],
        finer_time,
        time_at_gap_1e2,
        time_at_zero_gap,
        tolerance_order: richardson.observed_order,
        steps,
        seconds: start.elapsed().as_secs_f64(),
    })
}
