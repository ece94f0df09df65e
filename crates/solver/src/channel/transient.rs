//! The channel cell in time: a constant flux `Lambda` switched on at `t = 0` over a gap
//! at rest, run to a steady state or to choking (the minimum gap reaching a threshold).
//!
//! Mass in the gap, tested with the pressure's basis functions, is
//! `M dw/dt + A(1 + w) P = Lambda b` (`M` the consistent mass from the surface nodes to
//! the pressure unknowns, `A` the Reynolds operator, `b` the inflow), and the slab is
//! quasi-static, `w = K M P`. In the pressure unknowns that is
//! `S dP/dt + A P = Lambda b` with `S = M^T K M` (dense, built once). Time is in
//! `t* = 12 mu d^3/(G b^3)`, as for the radial cell.
//!
//! Each step is variable-step BDF2 (BDF1 on the first), solved by Newton with the chord
//! Jacobian `(a0/h) S + A + D K M`, kept while it contracts and the step size is within
//! a fifth of the one it was built for. The step size comes from Milne's estimate of the
//! local error in `w` (the corrector against the extrapolation of the last states),
//! relative to `min(max |w|, min gap)` so that steps shrink as the gap closes. The run
//! stops at a steady state (`max |dw/dt| <= steady_rate max |w|`, checked by a steady
//! solve at the run's final inlet pressure), at choking (the
//! minimum gap, over the nodes and the interpolant at the Gauss points, below
//! `choke_gap`; the crossing time is interpolated), or at `end_time`.

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use serde::{Deserialize, Serialize};
use std::time::Instant;

use super::branch::ChannelState;
use super::steady::ChannelProblem;
use crate::SolverError;
use crate::observe::Observe;

/// Tolerances and limits of a channel time run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelRunSettings {
    /// Local error per step, relative to `min(max |w|, min gap)`.
    pub tolerance: f64,
    /// First step (units of `t*`), the smallest a failing step may shrink to, the largest.
    pub first_step: f64,
    pub min_step: f64,
    pub max_step: f64,
    pub end_time: f64,
    /// Choked when the minimum gap (units of `b`; [`ChannelSample::min_gap`]) falls
    /// below this.
    pub choke_gap: f64,
    /// Steady when `max |dw/dt| <= steady_rate * max |w|` (per `t*`).
    pub steady_rate: f64,
    pub max_steps: usize,
    /// Newton's relative tolerance on the pressure update.
    pub newton_tolerance: f64,
}

/// The default local tolerance of a channel run (its time-step error in the time to
/// choke is measured in the channel tests and `docs/channel.md`).
pub const CHANNEL_RUN_TOLERANCE: f64 = 1e-4;

/// The minimum gap (units of `b`) at which a channel run counts as choked.
pub const CHANNEL_CHOKE_GAP: f64 = 1e-2;

/// A Newton update this small (relative) that a fresh Jacobian no longer halves is
/// rounding.
const ROUND_OFF_FLOOR: f64 = 1e-6;

impl Default for ChannelRunSettings {
    fn default() -> Self {
        Self {
            tolerance: CHANNEL_RUN_TOLERANCE,
            first_step: 1e-6,
            min_step: 1e-14,
            max_step: 1e4,
            end_time: 1e6,
            choke_gap: CHANNEL_CHOKE_GAP,
            steady_rate: 1e-8,
            max_steps: 20_000,
            newton_tolerance: 1e-10,
        }
    }
}

/// The state after an accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelSample {
    /// Time (units of `t*`).
    pub time: f64,
    /// The smallest gap (units of `b`; over the nodes and the interpolant at the Gauss
    /// points) and the node where the nodal gap is smallest (slab depths; `y` from the
    /// centre plane).
    pub min_gap: f64,
    pub min_gap_x: f64,
    pub min_gap_y: f64,
    /// The gap at the side wall at the minimum's `x`.
    pub wall_gap: f64,
    /// The inlet pressure averaged over the width (units of `G b/d`).
    pub inlet_pressure: f64,
    /// `int w dA` over the half channel: zero for an incompressible slab.
    pub deflection_volume: f64,
    /// `max |dw/dt|` and the step that reached this sample.
    pub rate: f64,
    pub step_size: f64,
}

/// How a channel run ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum ChannelRunOutcome {
    /// The deflection stopped changing.
    Steady { time: f64 },
    /// The minimum gap crossed `threshold` at `time` (interpolated between steps).
    Choked { time: f64, threshold: f64 },
    /// The deflection all but stopped, yet the steady equations at the run's inlet
    /// pressure give another flux (relative difference `flux_mismatch`): a slow passage
    /// near a turning point, not a steady state.
    Stalled { time: f64, flux_mismatch: f64 },
    /// `end_time` was reached first.
    EndTime { time: f64 },
}

/// Largest relative difference between the imposed flux and the steady flux at the run's
/// final inlet pressure for a run that stopped moving to count as steady (measured:
/// 1e-8 to 1e-9 in the tests).
pub const STEADY_FLUX_MISMATCH: f64 = 1e-6;

/// A whole channel run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChannelRun {
    /// The imposed `Lambda`.
    pub flux: f64,
    pub outcome: ChannelRunOutcome,
    pub samples: Vec<ChannelSample>,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub factorisations: usize,
    pub seconds: f64,
    /// The last state.
    #[serde(skip)]
    pub state: Option<ChannelState>,
}

impl ChannelRun {
    /// The time the minimum gap first fell to `threshold`, interpolated between the two
    /// samples around it (`None` if it never did).
    pub fn gap_crossing_time(&self, threshold: f64) -> Option<f64> {
        self.samples.windows(2).find_map(|s| {
            let (a, b) = (&s[0], &s[1]);
            (a.min_gap > threshold && b.min_gap <= threshold).then(|| {
                a.time + (b.time - a.time) * (a.min_gap - threshold) / (a.min_gap - b.min_gap)
            })
        })
    }
}

/// The step Jacobian, factorised, with the `a0/h` it was built for.
struct StepJacobian {
    lu: PartialPivLu<f64>,
    alpha: f64,
}

impl ChannelProblem {
    /// `S = M^T K M`: the rate of the gap volume tested with each pressure basis function,
    /// per unit rate of each pressure unknown.
    fn storage(&self) -> Mat<f64> {
        let n_p = self.grid.n_pressures();
        let mut s = Mat::<f64>::zeros(n_p, n_p);
        for (node, row, v) in self.grid.load_triplets() {
            if let Some(wi) = self.w_index[node] {
                for c in 0..n_p {
                    s[(row, c)] += v * self.km[(wi, c)];
                }
            }
        }
        s
    }

    /// Runs the cell at the constant flux `flux` (`Lambda`) from rest. `observer` sees
    /// every accepted step and returns `false` to cancel.
    pub fn run(
        &self,
        flux: f64,
        settings: ChannelRunSettings,
        mut observer: impl Observe<ChannelSample>,
    ) -> Result<ChannelRun, SolverError> {
        check_settings(flux, &settings)?;
        let start = Instant::now();
        let storage = self.storage();
        let n_p = self.grid.n_pressures();
        // History: (time, pressure unknowns), newest last; at most three kept.
        let mut history: Vec<(f64, Vec<f64>)> = vec![(0.0, vec![0.0; n_p])];
        let mut samples = Vec::new();
        let mut h = settings.first_step;
        let mut jac: Option<StepJacobian> = None;
        let mut run = ChannelRun {
            flux,
            outcome: ChannelRunOutcome::EndTime { time: 0.0 },
            samples: Vec::new(),
            steps: 0,
            rejected_steps: 0,
            newton_iterations: 0,
            factorisations: 0,
            seconds: 0.0,
            state: None,
        };
        let outcome = loop {
            let (t, _) = history.last().expect("history is never empty");
            let t = *t;
            if t >= settings.end_time {
                break ChannelRunOutcome::EndTime { time: t };
            }
            if run.steps >= settings.max_steps {
                return Err(self.step_failed(t, &history, &run, &settings, "too many steps"));
            }
            let h_step = h.min(settings.end_time - t).min(settings.max_step);
            let (coeffs, order) = bdf_coefficients(&history, h_step);
            let guess = extrapolate(&history, t + h_step);
            let solved = self.newton_step(
                &storage, &history, h_step, &coeffs, flux, &guess, &settings, &mut jac, &mut run,
            );
            let p = match solved {
                Ok(p) => p,
                Err(reason) => {
                    run.rejected_steps += 1;
                    jac = None;
                    h = 0.25 * h_step;
                    if h < settings.min_step {
                        return Err(self.step_failed(t, &history, &run, &settings, &reason));
                    }
                    continue;
                }
            };
            // Milne's estimate of the local error in w (first step: none, accepted).
            let w = self.deflection_of(&p);
            let (error, scale) = if history.len() > order {
                let wg = self.deflection_of(&guess);
                let diff = w
                    .iter()
                    .zip(&wg)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                let constant = if order == 1 { 1.0 / 3.0 } else { 2.0 / 11.0 };
                let max_w = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let min_gap = w.iter().fold(f64::INFINITY, |m, v| m.min(1.0 + v));
                (constant * diff, max_w.min(min_gap).max(1e-12))
            } else {
                (0.0, 1.0)
            };
            let ratio = error / (settings.tolerance * scale);
            if ratio > 1.0 {
                run.rejected_steps += 1;
                h = h_step * (0.9 * ratio.powf(-1.0 / (order as f64 + 1.0))).clamp(0.1, 0.9);
                if h < settings.min_step {
                    return Err(self.step_failed(t, &history, &run, &settings, "local error"));
                }
                continue;
            }
            run.steps += 1;
            let t_new = t + h_step;
            let rate = {
                let (_, prev) = history.last().expect("history is never empty");
                let wp = self.deflection_of(prev);
                w.iter()
                    .zip(&wp)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                    / h_step
            };
            let sample = self.sample(t_new, &p, &w, rate, h_step);
            if !observer.observe(&sample) {
                return Err(SolverError::Cancelled);
            }
            let prev_gap = samples.last().map_or(1.0, |s: &ChannelSample| s.min_gap);
            samples.push(sample);
            history.push((t_new, p));
            if history.len() > 3 {
                history.remove(0);
            }
            if sample.min_gap <= settings.choke_gap {
                let a = samples.len().checked_sub(2).map(|i| samples[i]);
                let time = match a {
                    Some(a) => {
                        a.time
                            + (t_new - a.time) * (prev_gap - settings.choke_gap)
                                / (prev_gap - sample.min_gap)
                    }
                    None => t_new,
                };
                break ChannelRunOutcome::Choked {
                    time,
                    threshold: settings.choke_gap,
                };
            }
            let max_w = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if run.steps > 3 && rate <= settings.steady_rate * max_w {
                break ChannelRunOutcome::Steady { time: t_new };
            }
            let factor = if ratio > 0.0 {
                0.9 * ratio.powf(-1.0 / (order as f64 + 1.0))
            } else {
                2.0
            };
            h = h_step * factor.clamp(0.2, 2.0);
        };
        let (_, p) = history.last().expect("history is never empty");
        let (point, state) = self.describe(p, flux);
        // A steady end is checked against the steady equations at its inlet pressure.
        let outcome = match outcome {
            ChannelRunOutcome::Steady { time } => {
                let steady = self
                    .state_at_inlet_pressure(point.inlet_pressure, &state)
                    .map(|(q, _)| q.flux);
                let flux_mismatch = steady.map_or(f64::INFINITY, |q| ((q - flux) / flux).abs());
                if flux_mismatch <= STEADY_FLUX_MISMATCH {
                    outcome
                } else {
                    ChannelRunOutcome::Stalled {
                        time,
                        flux_mismatch,
                    }
                }
            }
            other => other,
        };
        run.outcome = outcome;
        run.samples = samples;
        run.state = Some(state);
        run.seconds = start.elapsed().as_secs_f64();
        Ok(run)
    }

    /// Newton on one BDF step: the pressure unknowns at the new time, or why not.
    #[allow(clippy::too_many_arguments)]
    fn newton_step(
        &self,
        storage: &Mat<f64>,
        history: &[(f64, Vec<f64>)],
        h: f64,
        coeffs: &[f64],
        flux: f64,
        guess: &[f64],
        settings: &ChannelRunSettings,
        jac: &mut Option<StepJacobian>,
        run: &mut ChannelRun,
    ) -> Result<Vec<f64>, String> {
        let n_p = self.grid.n_pressures();
        let alpha = coeffs[0] / h;
        // The history's part of a0 P + sum_j a_j P_j, over h.
        let mut past = vec![0.0; n_p];
        for (k, (_, p)) in history.iter().rev().enumerate().take(coeffs.len() - 1) {
            for i in 0..n_p {
                past[i] += coeffs[k + 1] * p[i] / h;
            }
        }
        let past_rate = storage * Mat::from_fn(n_p, 1, |i, _| past[i]);
        let mut p = guess.to_vec();
        let mut gap = self.gap_of(&p);
        if !self.grid.gap_is_open(&gap) {
            return Err("the predicted gap is closed".into());
        }
        let mut a = Mat::<f64>::zeros(n_p, n_p);
        let mut deriv = Vec::new();
        let mut last = f64::INFINITY;
        if jac
            .as_ref()
            .is_some_and(|j| (j.alpha / alpha - 1.0).abs() > 0.2)
        {
            *jac = None;
        }
        for _ in 0..12 {
            let nodal = self.nodal_pressure(&p);
            self.grid
                .assemble(&gap, &nodal, &mut a, &mut deriv)
                .ok_or("the gap closed between nodes")?;
            let fresh = jac.is_none();
            if fresh {
                let mut m = Mat::<f64>::zeros(n_p, n_p);
                for c in 0..n_p {
                    for r in 0..n_p {
                        m[(r, c)] = a[(r, c)] + alpha * storage[(r, c)];
                    }
                    for &(r, nd, v) in &deriv {
                        if let Some(wi) = self.w_index[nd] {
                            m[(r, c)] += v * self.km[(wi, c)];
                        }
                    }
                }
                *jac = Some(StepJacobian {
                    lu: m.partial_piv_lu(),
                    alpha,
                });
                run.factorisations += 1;
            }
            let pm = Mat::from_fn(n_p, 1, |i, _| p[i]);
            let ap = &a * &pm;
            let sp = storage * &pm;
            let rhs = Mat::from_fn(n_p, 1, |r, _| {
                flux * self.inflow[r] - ap[(r, 0)] - alpha * sp[(r, 0)] - past_rate[(r, 0)]
            });
            let dx = jac.as_ref().expect("factorised above").lu.solve(rhs);
            run.newton_iterations += 1;
            let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
            let dmax = (0..n_p).fold(0.0f64, |m, i| m.max(dx[(i, 0)].abs()));
            if !dmax.is_finite() {
                return Err("the Newton update is not finite".into());
            }
            let trial: Vec<f64> = (0..n_p).map(|i| p[i] + dx[(i, 0)]).collect();
            let g = self.gap_of(&trial);
            if !self.grid.gap_is_open(&g) {
                return Err("a Newton update closes the gap".into());
            }
            p = trial;
            gap = g;
            let update = dmax / scale;
            if update <= settings.newton_tolerance {
                return Ok(p);
            }
            if update > 0.5 * last {
                // A fresh Jacobian's update that no longer halves below ROUND_OFF_FLOOR is
                // the rounding level of the system (ill-conditioned as the gap closes).
                if fresh && update <= ROUND_OFF_FLOOR {
                    return Ok(p);
                }
                if fresh && update > last {
                    return Err(format!("Newton diverged (update {update:.2e})"));
                }
                // The chord no longer contracts: a fresh Jacobian.
                *jac = None;
            }
            last = update;
        }
        Err(format!(
            "Newton did not converge in 12 iterations (last update {last:.2e})"
        ))
    }

    fn sample(&self, time: f64, p: &[f64], w: &[f64], rate: f64, step: f64) -> ChannelSample {
        let (point, _) = self.describe(p, 0.0);
        let gap: Vec<f64> = w.iter().map(|v| 1.0 + v).collect();
        ChannelSample {
            time,
            min_gap: self.grid.min_gap(&gap),
            min_gap_x: point.bulge_x,
            min_gap_y: point.bulge_y,
            wall_gap: point.wall_gap,
            inlet_pressure: point.inlet_pressure,
            deflection_volume: self.deflection_volume(w),
            rate,
            step_size: step,
        }
    }

    fn step_failed(
        &self,
        time: f64,
        history: &[(f64, Vec<f64>)],
        run: &ChannelRun,
        settings: &ChannelRunSettings,
        reason: &str,
    ) -> SolverError {
        let (_, p) = history.last().expect("history is never empty");
        let min_gap = self
            .deflection_of(p)
            .iter()
            .fold(f64::INFINITY, |m, v| m.min(1.0 + v));
        SolverError::TimeStepFailed {
            time,
            step: run.steps,
            min_gap,
            min_step: settings.min_step,
            reason: reason.to_string(),
        }
    }
}

fn check_settings(flux: f64, s: &ChannelRunSettings) -> Result<(), SolverError> {
    let bad = |name: &'static str, value: f64, accepted: &str| SolverError::InvalidParameter {
        name,
        value,
        accepted: accepted.into(),
    };
    if !(flux.is_finite() && flux > 0.0 && flux <= 1e3) {
        return Err(bad("flux Lambda", flux, "a value in (0, 1000]"));
    }
    if !(s.tolerance.is_finite() && (1e-8..=1e-2).contains(&s.tolerance)) {
        return Err(bad("tolerance", s.tolerance, "a value in [1e-8, 1e-2]"));
    }
    if !(s.end_time.is_finite() && s.end_time > 0.0) {
        return Err(bad("end time", s.end_time, "a positive time (units of t*)"));
    }
    if !(s.choke_gap > 0.0 && s.choke_gap < 1.0) {
        return Err(bad("choke gap", s.choke_gap, "a value in (0, 1)"));
    }
    Ok(())
}

/// Variable-step BDF coefficients `a_0, a_1, ...` of `dP/dt ~ (a_0 P_new + a_1 P_n +
/// a_2 P_n-1)/h` (BDF2; BDF1 while the history has one state), and the order.
fn bdf_coefficients(history: &[(f64, Vec<f64>)], h: f64) -> (Vec<f64>, usize) {
    if history.len() < 2 {
        return (vec![1.0, -1.0], 1);
    }
    let n = history.len();
    let h_prev = history[n - 1].0 - history[n - 2].0;
    let w = h / h_prev;
    (
        vec![(1.0 + 2.0 * w) / (1.0 + w), -(1.0 + w), w * w / (1.0 + w)],
        2,
    )
}

/// The polynomial through the history's states (up to three: the predictor of BDF2),
/// evaluated at `t`.
fn extrapolate(history: &[(f64, Vec<f64>)], t: f64) -> Vec<f64> {
    let n = history[0].1.len();
    let mut out = vec![0.0; n];
    for (k, (tk, pk)) in history.iter().enumerate() {
        let mut l = 1.0;
        for (m, (tm, _)) in history.iter().enumerate() {
            if m != k {
                l *= (t - tm) / (tk - tm);
            }
        }
        for i in 0..n {
            out[i] += l * pk[i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bdf2_is_exact_for_quadratics_at_variable_steps() {
        // P(t) = t^2 at t = 0.3, 1.0 and the new time 1.5: (a0 P_new + a1 P_n + a2 P_n-1)/h = 2 t.
        let history = vec![(0.3, vec![0.09]), (1.0, vec![1.0])];
        let (c, order) = bdf_coefficients(&history, 0.5);
        assert_eq!(order, 2);
        let d = (c[0] * 2.25 + c[1] * 1.0 + c[2] * 0.09) / 0.5;
        assert!((d - 3.0).abs() < 1e-12, "{d}");
        let e = extrapolate(&history, 1.5);
        assert!((e[0] - (0.09 + (1.5 - 0.3) * (1.0 - 0.09) / 0.7)).abs() < 1e-12);
    }
}
