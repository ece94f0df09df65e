//! Mesh-convergence studies: the same quantity on nested meshes refined by a fixed ratio,
//! its observed order and a Richardson estimate, with an error bar for each level.
//!
//! Owns the rule by which every tabulated error bar is made:
//!
//! * with the last three values `v0, v1, v2` (ratio `r` between meshes) and the changes
//!   `d1 = v1 - v0`, `d2 = v2 - v1`: if they have one sign and shrink, the observed order
//!   is `p = ln(d1/d2)/ln r`, the extrapolation `v* = v2 + d2/(r^p - 1)`, and the error of
//!   `v*` is taken as the whole correction `|v* - v2|` (conservative: Richardson is usually
//!   far better than its own correction);
//! * otherwise (oscillating or stagnating, i.e. not yet asymptotic) there is no order, the
//!   estimate is the finest value and its error the last change `|d2|`.
//!
//! The error of level `k` is then `|v_k - v*| + err(v*)`.

use crate::error::SolverError;
use crate::material::Slab;
use crate::mesh::{Geometry, MeshSpec};
use crate::observe::Observe;
use crate::steady::{BranchPoint, FoldResult, MeshSummary, SteadyProblem, WarmStart};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// Richardson analysis of one quantity over refined meshes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Richardson {
    pub values: Vec<f64>,
    /// Refinement ratio between consecutive meshes.
    pub ratio: f64,
    /// Observed order from the last three values (None when not asymptotic).
    pub observed_order: Option<f64>,
    /// Extrapolated value `v*`.
    pub extrapolated: f64,
    /// Error estimate of `v*`.
    pub extrapolation_error: f64,
    /// Error estimate of each level's value.
    pub level_errors: Vec<f64>,
}

impl Richardson {
    /// Analyses `values` (coarse to fine, at least 3) refined by `ratio`.
    pub fn new(values: &[f64], ratio: f64) -> Option<Self> {
        let k = values.len();
        if k < 3 || ratio.is_nan() || ratio <= 1.0 || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let (v0, v1, v2) = (values[k - 3], values[k - 2], values[k - 1]);
        let (d1, d2) = (v1 - v0, v2 - v1);
        let (observed_order, extrapolated, extrapolation_error) =
            if d2 != 0.0 && d1 * d2 > 0.0 && d2.abs() < d1.abs() {
                let p = (d1 / d2).ln() / ratio.ln();
                let ext = v2 + d2 / (ratio.powf(p) - 1.0);
                (Some(p), ext, (ext - v2).abs().max(d2.abs()))
            } else {
                (None, v2, d2.abs())
            };
        let level_errors = values
            .iter()
            .map(|v| (v - extrapolated).abs() + extrapolation_error)
            .collect();
        Some(Self {
            values: values.to_vec(),
            ratio,
            observed_order,
            extrapolated,
            extrapolation_error,
            level_errors,
        })
    }
}

/// The fold on one mesh of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyLevel {
    pub mesh: MeshSummary,
    pub fold: FoldResult,
}

/// A convergence study of the fold over nested meshes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldStudy {
    pub geometry: Geometry,
    pub levels: Vec<StudyLevel>,
    /// Critical constant `C` (or `Lambda_c`).
    pub c_crit: Richardson,
    pub beta_crit: Richardson,
    pub l_bl: Richardson,
    /// `w(0)/F` at the fold (cell only).
    pub w0_over_f: Option<Richardson>,
}

impl FoldStudy {
    /// Runs the fold on `count` meshes starting at `first`, each refined once more, showing
    /// each finished level to `progress`, which returns `false` to cancel.
    pub fn run(
        geometry: Geometry,
        first: MeshSpec,
        count: usize,
        progress: impl Observe<StudyLevel>,
    ) -> Result<Self, SolverError> {
        Self::run_for(geometry, Slab::INCOMPRESSIBLE, first, count, progress)
    }

    /// [`run`](Self::run) for a slab of compressibility `slab`.
    pub fn run_for(
        geometry: Geometry,
        slab: Slab,
        first: MeshSpec,
        count: usize,
        mut progress: impl Observe<StudyLevel>,
    ) -> Result<Self, SolverError> {
        if !(3..=6).contains(&count) {
            return Err(SolverError::InvalidParameter {
                name: "levels",
                value: count as f64,
                accepted: "3 to 6 meshes".into(),
            });
        }
        // Every mesh of the study is checked before the first solve.
        for k in 0..count {
            check_mesh(geometry, first.refined(k as u32))?;
        }
        let mut levels = Vec::with_capacity(count);
        for k in 0..count {
            let fold =
                SteadyProblem::compressible(geometry, slab, first.refined(k as u32))?.fold()?;
            let level = StudyLevel {
                mesh: fold.mesh.clone(),
                fold,
            };
            if !progress.observe(&level) {
                return Err(SolverError::Cancelled);
            }
            levels.push(level);
        }
        let series = |f: &dyn Fn(&FoldResult) -> f64| -> Richardson {
            let v: Vec<f64> = levels.iter().map(|l| f(&l.fold)).collect();
            Richardson::new(&v, 2.0).expect("at least three finite values")
        };
        let c_crit = series(&|f| f.c_crit);
        let beta_crit = series(&|f| f.beta_crit);
        let l_bl = series(&|f| f.l_bl);
        let w0_over_f = geometry
            .is_axisymmetric()
            .then(|| series(&|f| f.w0.unwrap_or(f64::NAN) / f.f_crit));
        Ok(Self {
            geometry,
            levels,
            c_crit,
            beta_crit,
            l_bl,
            w0_over_f,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_recovers_a_known_order_and_limit() {
        // v(h) = 2 + 3 h^4 at h = 1, 1/2, 1/4, 1/8.
        let v: Vec<f64> = (0..4).map(|k| 2.0 + 3.0 * 0.5_f64.powi(4 * k)).collect();
        let r = Richardson::new(&v, 2.0).unwrap();
        assert!((r.observed_order.unwrap() - 4.0).abs() < 1e-9);
        assert!((r.extrapolated - 2.0).abs() < 1e-12);
        // Each level's error bar covers its true error.
        for (val, err) in v.iter().zip(&r.level_errors) {
            assert!((val - 2.0).abs() <= *err + 1e-15);
        }
    }

    #[test]
    fn oscillating_sequences_get_no_order_and_a_conservative_bar() {
        let v = [1.0, 1.1, 1.05];
        let r = Richardson::new(&v, 2.0).unwrap();
        assert!(r.observed_order.is_none());
        assert_eq!(r.extrapolated, 1.05);
        assert!((r.extrapolation_error - 0.05).abs() < 1e-15);
        assert!(Richardson::new(&[1.0, 2.0], 2.0).is_none());
        assert!(Richardson::new(&[1.0, f64::NAN, 2.0], 2.0).is_none());
    }
}

/// A fold with the error estimate of its critical constant: **the one error-bar rule** of
/// softfuse.
///
/// The fold is solved on the requested mesh `h` and on the next finer one `h/2`; the error
/// bar is `c_err = |C_h - C_h/2|`. Both values are kept:
///
/// * `fold` (`C_h`, the requested mesh) is what `softfuse fold` prints, with
///   [`fold_error`](FoldWithError::fold_error) `= c_err 2^p/(2^p - 1)` at `p = 2`, i.e.
///   `4/3 c_err`: the error of `C_h` is `|C_h - C_h/2| + |C_h/2 - C|`, and for any order
///   `p >= 2` the second part is at most a third of the first (the observed orders are 3
///   to 9; at A = 8.57 the true error of `C_h` exceeds `|C_h - C_h/2|` by 0.2 %, so the
///   bare difference would not bound it). Checked against Richardson values on finer
///   meshes at A = 0.5, 4, 15, 200 and in 2D (`tests/tests/error_bars.rs`);
/// * `reference` (`C_h/2`) is what the table and `verify` quote, with the same `c_err`: there
///   it is an upper bound on the error by a factor `2^p - 1 >= 7`, and it stays an upper
///   bound for any order of at least 1. They quote the finer value because they pay for it
///   anyway and want the most accurate number.
///
/// When the finer mesh is too large, the next coarser one is the reference instead
/// (`|C_h - C_2h|`, an upper bound on `C_h`'s error once the order exceeds one; then
/// `fold_error = c_err`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldWithError {
    /// The fold on the requested mesh (`C_h`).
    pub fold: FoldResult,
    /// The fold on the reference mesh (`C_h/2`, or `C_2h` when `h/2` is too large).
    pub reference: FoldResult,
    /// `|C_h - C_ref|`: the error bar of the reference value (and of the table's).
    pub c_err: f64,
    /// The error bar of `fold` (`C_h`): `4/3 c_err` when the reference is the finer mesh
    /// (a bound for any convergence order of at least 2), `c_err` when it is the coarser.
    #[serde(default)]
    pub fold_error: f64,
    /// How the error bar of the quoted value ([`quoted`](Self::quoted)) was made, in words.
    pub method: String,
    /// Whether the reference is the finer mesh (else the coarser, the fallback).
    #[serde(default = "finer_by_default")]
    pub reference_is_finer: bool,
}

fn finer_by_default() -> bool {
    true
}

impl FoldWithError {
    /// The value to quote and its error bar: the finer mesh's fold with `c_err` (the
    /// table's and `verify`'s rule: an upper bound for any order of at least 1), i.e. the
    /// reference when it is the finer mesh, else the requested mesh's fold with
    /// `fold_error`. (A coarser reference is never quoted: its own error is not bounded
    /// by `c_err`.) The second fold is the other mesh of the pair.
    pub fn quoted(&self) -> (&FoldResult, f64, &FoldResult) {
        if self.reference_is_finer {
            (&self.reference, self.c_err, &self.fold)
        } else {
            (&self.fold, self.fold_error, &self.reference)
        }
    }
}

/// What a [`fold_with_error`] run is doing, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairProgress<'a> {
    /// Assembling and factorising the slab for solve `stage` (1: requested, 2: reference).
    Factorising { stage: usize },
    /// A branch point of solve `stage` on the way to its fold.
    Branch {
        stage: usize,
        point: &'a BranchPoint,
    },
}

/// The fold of `slab` on `spec` and on the next finer mesh, by the rule of
/// [`FoldWithError`], showing its progress to `observer` (`observe::unobserved` for none),
/// which returns `false` to cancel (then the result is [`SolverError::Cancelled`]).
///
/// The two solves are independent and run at once on two threads when their estimated
/// memory together fits the run's budget and the budget allows it
/// ([`Budget::concurrent_pairs`](crate::budget::Budget::concurrent_pairs)), else one
/// after the other; the observer is called on the caller's thread only, with the events
/// of both solves as they come.
pub fn fold_with_error(
    geometry: Geometry,
    slab: Slab,
    spec: MeshSpec,
    mut observer: impl for<'a> Observe<PairProgress<'a>>,
) -> Result<FoldWithError, SolverError> {
    // Both meshes are checked before the first solve; a finer mesh beyond the limits
    // gives way to the next coarser one as the reference (the upper-bound rule below).
    let own = check_mesh(geometry, spec)?;
    let (reference_spec, reference_cost, finer) = match check_mesh(geometry, spec.refined(1)) {
        Ok(cost) => (spec.refined(1), cost, true),
        Err(SolverError::InvalidMesh { .. } | SolverError::OverBudget { .. }) => {
            let coarser = if spec.level > 0 {
                MeshSpec {
                    level: spec.level - 1,
                    ..spec
                }
            } else {
                MeshSpec {
                    base_spacing: (2.0 * spec.base_spacing).min(crate::mesh::SPACING_RANGE.1),
                    level: 0,
                    ..spec
                }
            };
            let cost = check_mesh(geometry, coarser)?;
            (coarser, cost, false)
        }
        Err(e) => return Err(e),
    };
    let run_budget = crate::budget::budget();
    let together =
        run_budget.concurrent_pairs && own.bytes + reference_cost.bytes <= run_budget.bytes;
    let cancelled = AtomicBool::new(false);
    let (events, inbox) = mpsc::channel::<PairEvent>();
    // One solve of the pair; a failure stops the other (at its next branch point). The
    // first hands its fold to the second (`warm_out`), which, once factorised, waits for
    // it (`warm_in`) and starts its continuation near it (incompressible slabs; a
    // compressible branch near kappa* can fold twice close together).
    let warm_starts = slab.is_incompressible();
    let solve = |stage: usize,
                 spec: MeshSpec,
                 events: mpsc::Sender<PairEvent>,
                 warm_out: Option<mpsc::Sender<WarmStart>>,
                 warm_in: Option<mpsc::Receiver<WarmStart>>| {
        if cancelled.load(Ordering::Relaxed) {
            return Err(SolverError::Cancelled);
        }
        let _ = events.send(PairEvent::Factorising { stage });
        let fold = SteadyProblem::compressible(geometry, slab, spec).and_then(|problem| {
            let near = warm_in.and_then(|r| r.recv().ok());
            let fold = problem.fold_observed_from(near.as_ref(), |point: &BranchPoint| {
                let _ = events.send(PairEvent::Branch {
                    stage,
                    point: *point,
                });
                !cancelled.load(Ordering::Relaxed)
            })?;
            if let Some(out) = warm_out {
                let _ = out.send(problem.warm_start(&fold));
            }
            Ok(fold)
        });
        if fold.is_err() {
            cancelled.store(true, Ordering::Relaxed);
        }
        fold
    };
    // The caller's thread relays the events (and a cancellation) until both solves have
    // dropped their senders.
    let mut relay = |inbox: &mpsc::Receiver<PairEvent>| {
        for event in inbox {
            let go_on = match &event {
                PairEvent::Factorising { stage } => {
                    observer.observe(&PairProgress::Factorising { stage: *stage })
                }
                PairEvent::Branch { stage, point } => observer.observe(&PairProgress::Branch {
                    stage: *stage,
                    point,
                }),
            };
            if !go_on {
                cancelled.store(true, Ordering::Relaxed);
            }
        }
    };
    // The run's budget goes with its solves onto the threads below.
    let solve = |stage: usize,
                 spec: MeshSpec,
                 events: mpsc::Sender<PairEvent>,
                 warm_out: Option<mpsc::Sender<WarmStart>>,
                 warm_in: Option<mpsc::Receiver<WarmStart>>| {
        crate::budget::scoped(run_budget, || solve(stage, spec, events, warm_out, warm_in))
    };
    let (fold, reference) = std::thread::scope(|scope| {
        let (warm_out, warm_in) = if warm_starts {
            let (tx, rx) = mpsc::channel();
            (Some(tx), Some(rx))
        } else {
            (None, None)
        };
        if together {
            let second = events.clone();
            let first = scope.spawn(|| solve(1, spec, events, warm_out, None));
            let other = scope.spawn(|| solve(2, reference_spec, second, None, warm_in));
            relay(&inbox);
            (join(first), join(other))
        } else {
            let first = scope.spawn(|| {
                let fold = solve(1, spec, events.clone(), warm_out, None);
                // One after the other: the reference only once the first has succeeded.
                let reference = match &fold {
                    Ok(_) => solve(2, reference_spec, events, None, warm_in),
                    Err(_) => Err(SolverError::Cancelled),
                };
                (fold, reference)
            });
            relay(&inbox);
            join(first)
        }
    });
    // The first failure that is not the other's stopping is the one to report.
    let (fold, reference) = match (fold, reference) {
        (Ok(f), Ok(r)) => (f, r),
        (Err(SolverError::Cancelled), Err(e)) | (Ok(_), Err(e)) | (Err(e), _) => return Err(e),
    };
    // The words say how the quoted value's bar (`quoted`) was made.
    let (method, bound_factor) = if finer {
        (
            "|C_h - C_h/2|, the difference between the requested mesh and the next finer one, \
             whose value is quoted (an upper bound on its error for any order of at least 1)",
            4.0 / 3.0,
        )
    } else {
        (
            "|C_h - C_2h|, the difference to the next coarser mesh (the finer one is over the \
             limits), an upper bound on the requested mesh's error once the order exceeds 1",
            1.0,
        )
    };
    let c_err = (fold.c_crit - reference.c_crit).abs();
    Ok(FoldWithError {
        c_err,
        fold_error: bound_factor * c_err,
        method: method.to_string(),
        reference_is_finer: finer,
        fold,
        reference,
    })
}

/// A progress event of one solve of the pair, sent to the caller's thread.
enum PairEvent {
    Factorising { stage: usize },
    Branch { stage: usize, point: BranchPoint },
}

/// The result of a scoped solve thread; a panic in it is re-raised on the caller's.
fn join<T>(handle: std::thread::ScopedJoinHandle<'_, T>) -> T {
    match handle.join() {
        Ok(v) => v,
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// Builds the mesh of `spec` (cheap) and checks it against the size limit and the budget.
fn check_mesh(geometry: Geometry, spec: MeshSpec) -> Result<crate::budget::Resources, SolverError> {
    let mesh = crate::mesh::Mesh::new(geometry, spec, &crate::mesh::Grading::default())?;
    crate::budget::check(&mesh)
}
