//! A channel time run with its error bar: the same run on the requested mesh and on the
//! next finer one, the finer one also at a tenth of the tolerance.
//!
//! * **time**: `|t_f(tau) - t_f(tau/10)|` on the finer mesh bounds the time-step error
//!   of `t_f(tau/10)` (the error falls about 4.3 times per decade of tolerance, measured);
//! * **mesh**: `|t_r(tau) - t_f(tau)|`, the requested against the finer mesh at the same
//!   tolerance, bounds the finer mesh's error (as the fold's bar does);
//! * **threshold**: a run counts as choked at a minimum gap of [`super::transient::CHANNEL_CHOKE_GAP`]; the
//!   time from a gap of three times that, `|t(3 g) - t(g)|`, bounds the rest of the
//!   closure (its rate grows as the gap closes).
//!
//! The quoted value is the finer mesh's run at `tau/10`. A run that settles is quoted by
//! its final minimum gap and inlet pressure, with the difference between the meshes as
//! their bars. Where the meshes disagree (one chokes, one settles) the study says so.
//! With a flux ratio, each mesh runs at that multiple of its own fold.

use serde::{Deserialize, Serialize};

use super::branch::{ChannelOutcome, ChannelProgress};
use super::mesh::{ChannelGeometry, ChannelMesh, ChannelMeshSpec};
use super::steady::ChannelProblem;
use super::transient::{ChannelRun, ChannelRunOutcome, ChannelRunSettings, ChannelSample};
use crate::SolverError;
use crate::material::Slab;
use crate::observe::Observe;

/// How a channel run is driven.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "drive", content = "value", rename_all = "snake_case")]
pub enum ChannelDrive {
    /// A constant `Lambda`.
    Flux(f64),
    /// A constant multiple of the fold's `Lambda_c` on each mesh.
    FluxRatio(f64),
}

/// What a channel run or study reports as it goes.
#[derive(Debug, Clone, Copy)]
pub enum ChannelRunProgress {
    /// The fold of a mesh (for a flux ratio) is being traced.
    Fold(ChannelProgress),
    /// A step of run `run` (1-based) of `runs`.
    Step {
        run: usize,
        runs: usize,
        sample: ChannelSample,
    },
}

/// One run of a study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyRun {
    pub mesh: String,
    pub tolerance: f64,
    /// The `Lambda` it ran at, and the mesh's fold where the drive is a ratio.
    pub flux: f64,
    pub fold: Option<f64>,
    pub run: ChannelRun,
}

impl StudyRun {
    pub fn choke_time(&self) -> Option<f64> {
        match self.run.outcome {
            ChannelRunOutcome::Choked { time, .. } => Some(time),
            _ => None,
        }
    }
}

/// The verdict of a study with its bars.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "verdict", rename_all = "snake_case")]
pub enum ChannelTimeVerdict {
    /// Every run choked: the time to choke (units of `t*`) with its bar and parts.
    Chokes {
        time: f64,
        error: f64,
        time_error: f64,
        mesh_error: f64,
        threshold_error: f64,
    },
    /// Every run settled: the final minimum gap (units of `b`) and inlet pressure (units
    /// of `G b/d`), each with the two meshes' difference as its bar.
    Settles {
        min_gap: f64,
        min_gap_error: f64,
        inlet_pressure: f64,
        inlet_pressure_error: f64,
    },
    /// The runs do not agree on what the cell does (or one reached its end time).
    Undecided,
}

/// The three runs of a study and their verdict.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChannelTimeStudy {
    pub drive: ChannelDrive,
    /// Requested mesh at `tau`, finer mesh at `tau`, finer mesh at `tau/10`.
    pub runs: Vec<StudyRun>,
    pub verdict: ChannelTimeVerdict,
}

/// Runs `drive` on the mesh `spec` of `geometry` (one run without `error_bar`, else the
/// three runs of this module's rule). `observer` sees the folds' points and every step
/// and returns `false` to cancel.
pub fn channel_time_study(
    geometry: ChannelGeometry,
    spec: ChannelMeshSpec,
    slab: Slab,
    drive: ChannelDrive,
    settings: ChannelRunSettings,
    error_bar: bool,
    mut observer: impl Observe<ChannelRunProgress>,
) -> Result<ChannelTimeStudy, SolverError> {
    let tau = settings.tolerance;
    let plan: Vec<(ChannelMeshSpec, f64)> = if error_bar {
        vec![
            (spec, tau),
            (spec.refined(1), tau),
            (spec.refined(1), tau / 10.0),
        ]
    } else {
        vec![(spec, tau)]
    };
    let runs_total = plan.len();
    let mut runs = Vec::with_capacity(runs_total);
    let mut problem: Option<(ChannelMeshSpec, ChannelProblem, Option<f64>)> = None;
    for (k, (mesh_spec, tolerance)) in plan.into_iter().enumerate() {
        if problem.as_ref().is_none_or(|(s, _, _)| *s != mesh_spec) {
            let p = ChannelProblem::on_mesh(ChannelMesh::new(geometry, mesh_spec)?, slab)?;
            let fold = match drive {
                ChannelDrive::Flux(_) => None,
                ChannelDrive::FluxRatio(_) => {
                    let outcome = p.fold(&mut |e: &ChannelProgress| {
                        observer.observe(&ChannelRunProgress::Fold(*e))
                    })?;
                    match outcome {
                        ChannelOutcome::Fold(f) => Some(f.point.flux),
                        ChannelOutcome::NoFold { .. } => {
                            return Err(SolverError::InvalidParameter {
                                name: "flux ratio",
                                value: match drive {
                                    ChannelDrive::FluxRatio(r) | ChannelDrive::Flux(r) => r,
                                },
                                accepted: format!(
                                    "a flux Lambda instead: the channel's steady branch has no fold on mesh {}",
                                    mesh_spec.label()
                                ),
                            });
                        }
                    }
                }
            };
            problem = Some((mesh_spec, p, fold));
        }
        let (_, p, fold) = problem.as_ref().expect("built above");
        let flux = match drive {
            ChannelDrive::Flux(f) => f,
            ChannelDrive::FluxRatio(r) => r * fold.expect("a ratio has its fold"),
        };
        let run = p.run(
            flux,
            ChannelRunSettings {
                tolerance,
                ..settings
            },
            |s: &ChannelSample| {
                observer.observe(&ChannelRunProgress::Step {
                    run: k + 1,
                    runs: runs_total,
                    sample: *s,
                })
            },
        )?;
        runs.push(StudyRun {
            mesh: mesh_spec.label(),
            tolerance,
            flux,
            fold: *fold,
            run,
        });
    }
    let verdict = verdict(&runs, settings.choke_gap);
    Ok(ChannelTimeStudy {
        drive,
        runs,
        verdict,
    })
}

fn verdict(runs: &[StudyRun], choke_gap: f64) -> ChannelTimeVerdict {
    let quoted = runs.last().expect("at least one run");
    let chokes: Option<Vec<f64>> = runs.iter().map(StudyRun::choke_time).collect();
    if let Some(t) = chokes {
        let threshold_error = quoted
            .run
            .gap_crossing_time(3.0 * choke_gap)
            .map_or(0.0, |t3| (t[t.len() - 1] - t3).abs());
        let (time_error, mesh_error) = if t.len() == 3 {
            ((t[1] - t[2]).abs(), (t[0] - t[1]).abs())
        } else {
            (0.0, 0.0)
        };
        return ChannelTimeVerdict::Chokes {
            time: t[t.len() - 1],
            error: time_error + mesh_error + threshold_error,
            time_error,
            mesh_error,
            threshold_error,
        };
    }
    let settled = runs
        .iter()
        .all(|r| matches!(r.run.outcome, ChannelRunOutcome::Steady { .. }));
    if settled {
        let end = |r: &StudyRun| r.run.samples.last().copied();
        let (Some(q), Some(first)) = (end(quoted), end(&runs[0])) else {
            return ChannelTimeVerdict::Undecided;
        };
        return ChannelTimeVerdict::Settles {
            min_gap: q.min_gap,
            min_gap_error: (q.min_gap - first.min_gap).abs(),
            inlet_pressure: q.inlet_pressure,
            inlet_pressure_error: (q.inlet_pressure - first.inlet_pressure).abs(),
        };
    }
    ChannelTimeVerdict::Undecided
}

/// The limiting flux of a channel whose steady branch rises to near contact without a
/// resolved fold: runs settle below it and choke above it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChokeBracket {
    /// The largest `Lambda` at which a run from rest settled.
    pub settles: f64,
    /// The smallest `Lambda` at which a run choked.
    pub chokes: f64,
    /// Runs made, and whether the bisection reached its tolerance (else it stopped at a
    /// run that neither settled nor choked within the mesh's resolution).
    pub runs: usize,
    pub converged: bool,
}

impl ChannelProblem {
    /// Bisects on `Lambda` between a run that settles and one that chokes, to a relative
    /// width `tolerance`: from `settles` (the branch's last point) upwards in 5 % steps
    /// until a run chokes, or, where a run there already chokes, downwards in 2 % steps
    /// until one settles. `None` when no run up to twice `settles` chokes, none down to
    /// half of it settles, or a run neither settles nor chokes before the bracket closes.
    pub fn choke_bracket(
        &self,
        settles: f64,
        tolerance: f64,
        settings: ChannelRunSettings,
        mut observer: impl Observe<ChannelSample>,
    ) -> Result<Option<ChokeBracket>, SolverError> {
        let mut runs = 0;
        // What a run at `flux` does: Some(true) chokes, Some(false) settles, None neither.
        let mut probe = |flux: f64| -> Result<Option<bool>, SolverError> {
            runs += 1;
            match self.run(flux, settings, |s: &ChannelSample| observer.observe(s)) {
                Ok(r) => Ok(match r.outcome {
                    ChannelRunOutcome::Choked { .. } => Some(true),
                    ChannelRunOutcome::Steady { .. } => Some(false),
                    _ => None,
                }),
                Err(SolverError::TimeStepFailed { .. }) => Ok(None),
                Err(e) => Err(e),
            }
        };
        // The branch's last point has a steady state, but a run from rest there may still
        // reach the choke threshold (the interpolated gap of a state that close to contact
        // dips below it): the lower end is a run that settled.
        let mut lo = settles;
        let mut hi = None;
        let mut down = 0;
        loop {
            match probe(lo)? {
                Some(false) => break,
                Some(true) => {
                    hi = Some(lo);
                    lo /= 1.02;
                    down += 1;
                    if down > 35 {
                        return Ok(None);
                    }
                }
                None => return Ok(None),
            }
        }
        let mut trial = lo * 1.05;
        while hi.is_none() && trial <= 2.0 * settles {
            match probe(trial)? {
                Some(true) => {
                    hi = Some(trial);
                    break;
                }
                Some(false) => lo = trial,
                None => break,
            }
            trial *= 1.05;
        }
        let Some(mut hi) = hi else {
            return Ok(None);
        };
        let mut converged = true;
        while hi - lo > tolerance * hi {
            let mid = 0.5 * (lo + hi);
            match probe(mid)? {
                Some(true) => hi = mid,
                Some(false) => lo = mid,
                None => {
                    converged = false;
                    break;
                }
            }
        }
        Ok(Some(ChokeBracket {
            settles: lo,
            chokes: hi,
            runs,
            converged,
        }))
    }
}
