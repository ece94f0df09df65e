//! What a compressible slab does to the fold: the whole steady branch up to near
//! contact, its flattest point, and the critical compressibility `kappa*` at which the
//! fold disappears.
//!
//! Owns two computations built on [`crate::steady`]:
//!
//! * [`trace_branch`]: the branch from `F = 0` by the bulge-parameter continuation of
//!   [`crate::steady::Continuation`], continued by natural continuation in `F` once that
//!   stalls. The bulge parameter (the deflection at the current minimum node) degenerates
//!   when the bulge slides into the rim corner faster than it grows (`dF/dtau -> inf`);
//!   there the flux rises monotonically with the bulge and is itself a good parameter.
//! * [`critical_compressibility`]: for `kappa < kappa*` the branch has a fold (a maximum
//!   of `F`) followed by a minimum; they approach as `kappa` grows and merge in a cusp at
//!   `kappa*`, beyond which `F` rises monotonically with the bulge height. The smallest
//!   slope `m(kappa) = min dF/dbeta` over the branch (by differences of the traced points,
//!   refined by a parabola through the three around the minimum) is negative below
//!   `kappa*`, zero at it and positive above; `kappa*` is its root, found by a sign scan
//!   in `log kappa` and Illinois (modified false position).

use crate::error::SolverError;
use crate::material::Slab;
use crate::mesh::{Geometry, Grading, MeshSpec};
use crate::steady::{BranchPoint, COMPRESSIBLE_MAX_STEP, SteadyProblem, SteadySettings, Step};
use serde::{Deserialize, Serialize};

/// Bulge heights over which the flattest point is sought: above the linear start, below
/// the corner-squeezed end where the bulge sits within the corner grading.
pub const FLAT_RANGE: (f64, f64) = (0.5, 0.9);
/// Most natural-continuation steps of a trace (the flux grows by up to 25 % a step, so
/// this spans any flux a design can ask for).
const MAX_FLUX_STEPS: usize = 5000;
/// Smallest bulge-height spacing of the points whose differences give `dF/dbeta`.
const MIN_SPACING: f64 = 0.003;

/// A steady branch traced to near contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchTrace {
    pub points: Vec<BranchPoint>,
    /// Bulge height at which the bulge-parameter continuation stalled and the flux took
    /// over as parameter (None if it never stalled).
    pub switched_to_flux_at: Option<f64>,
    /// Why the trace stopped.
    pub stopped: String,
}

/// The problem for the study: the given slab, default grading, and the compressible
/// slab's continuation step ([`COMPRESSIBLE_MAX_STEP`], finer than the fold's default) for
/// every `kappa`, so that the differences `dF/dbeta` resolve the flattest stretch.
pub(crate) fn study_problem(
    geometry: Geometry,
    slab: Slab,
    spec: MeshSpec,
) -> Result<SteadyProblem, SolverError> {
    let settings = SteadySettings {
        max_step: COMPRESSIBLE_MAX_STEP,
        ..SteadySettings::default()
    };
    SteadyProblem::with_slab(geometry, slab, spec, &Grading::default(), settings)
}

/// Traces the branch of `problem` until the bulge reaches `max_bulge` or the flux
/// `max_rim_flux` (as `Lambda = F/A`), whichever comes first.
pub fn trace_branch(
    problem: &SteadyProblem,
    max_bulge: f64,
    max_rim_flux: f64,
) -> Result<BranchTrace, SolverError> {
    if !(max_bulge.is_finite() && max_bulge > 0.0 && max_bulge < 1.0) {
        return Err(SolverError::InvalidParameter {
            name: "max-bulge",
            value: max_bulge,
            accepted: "a bulge height in (0, 1)".into(),
        });
    }
    let mut cont = problem.continuation()?;
    let mut points = vec![cont.current()];
    let mut last_w = cont.deflection().to_vec();
    let mut prev: Option<(f64, Vec<f64>)> = None;
    loop {
        match cont.step() {
            Ok(Step::Fold(_) | Step::LowerTurn(_)) => {}
            Ok(Step::Point(p)) => {
                prev = Some((points.last().map_or(0.0, |q| q.flux), last_w));
                last_w = cont.deflection().to_vec();
                points.push(p);
                if p.bulge_height >= max_bulge || p.rim_flux >= max_rim_flux {
                    return Ok(BranchTrace {
                        points,
                        switched_to_flux_at: None,
                        stopped: "reached the requested bulge height or flux".into(),
                    });
                }
            }
            Err(SolverError::ContinuationStalled { .. }) => break,
            Err(e) => return Err(e),
        }
    }
    // Natural continuation in F from the last two points (secant predictor).
    let start = points.last().map_or(0.0, |p| p.bulge_height);
    let (mut f, mut w) = (points.last().map_or(0.0, |p| p.flux), last_w);
    let (mut f_prev, mut w_prev) = prev.unwrap_or((f, w.clone()));
    let mut df = 0.005 * f.max(1e-3);
    let mut steps = 0;
    let stopped = loop {
        steps += 1;
        if steps > MAX_FLUX_STEPS || !(f + df).is_finite() {
            break format!(
                "stopped after {MAX_FLUX_STEPS} flux steps at F = {f:.6e} (bulge {:.4} b)",
                points.last().map_or(0.0, |p| p.bulge_height)
            );
        }
        let next = f + df;
        let guess: Vec<f64> = if f > f_prev {
            let x = df / (f - f_prev);
            w.iter()
                .zip(&w_prev)
                .map(|(a, b)| a + x * (a - b))
                .collect()
        } else {
            w.clone()
        };
        match problem.solve_at_flux(next, Some(&guess)) {
            Ok(state) => {
                let p = problem.describe(next, &state.deflection);
                (f_prev, w_prev) = (f, std::mem::replace(&mut w, state.deflection));
                f = next;
                points.push(p);
                if p.bulge_height >= max_bulge {
                    break "reached the requested bulge height".to_string();
                }
                if p.rim_flux >= max_rim_flux {
                    let bulge = if p.bulge_height > 0.0 {
                        format!("the bulge at {:.4} b (< {max_bulge})", p.bulge_height)
                    } else {
                        "no bulge left (the surface is pushed down everywhere)".to_string()
                    };
                    break format!(
                        "reached Lambda = F/A = {max_rim_flux} with {bulge}: the flux rises without the gap closing"
                    );
                }
                df *= 1.25;
            }
            Err(_) if df > 1e-7 * f => df *= 0.5,
            Err(e) => {
                break format!(
                    "no steady state beyond F = {f:.6e} (the flux step fell below 1e-7 F): {e}"
                );
            }
        }
    };
    Ok(BranchTrace {
        points,
        switched_to_flux_at: Some(start),
        stopped,
    })
}

/// The flattest point of a branch: the smallest `dF/dbeta` over [`FLAT_RANGE`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlattestPoint {
    /// Bulge height where the slope is smallest.
    pub bulge_height: f64,
    /// Rim flux `Lambda = F/A` there.
    pub rim_flux: f64,
    /// The smallest slope `d Lambda/d beta` (negative: the branch turns back, i.e. folds).
    pub slope: f64,
}

/// Smallest `d Lambda/d beta` along `points` within [`FLAT_RANGE`] (`Lambda = F/A`, or
/// `F` in 2D), by differences refined by a parabola through the three differences around
/// the minimum.
pub(crate) fn flattest_point(points: &[BranchPoint]) -> Option<FlattestPoint> {
    let (lo, hi) = FLAT_RANGE;
    // Differences over nearly coincident points (a re-solve at a new parameter node) are
    // round-off: keep points at least MIN_SPACING apart in bulge height.
    let mut kept: Vec<BranchPoint> = Vec::with_capacity(points.len());
    for p in points {
        if kept
            .last()
            .is_none_or(|q| p.bulge_height - q.bulge_height >= MIN_SPACING)
        {
            kept.push(*p);
        }
    }
    let slopes: Vec<(f64, f64, f64)> = kept
        .windows(2)
        .filter_map(|p| {
            let db = p[1].bulge_height - p[0].bulge_height;
            let mid = 0.5 * (p[1].bulge_height + p[0].bulge_height);
            (lo..=hi).contains(&mid).then(|| {
                (
                    mid,
                    (p[1].rim_flux - p[0].rim_flux) / db,
                    0.5 * (p[1].rim_flux + p[0].rim_flux),
                )
            })
        })
        .collect();
    let (k, &(b, m, lam)) = slopes
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    if k == 0 || k + 1 == slopes.len() {
        return Some(FlattestPoint {
            bulge_height: b,
            rim_flux: lam,
            slope: m,
        });
    }
    // Parabola through (b_{k-1}, m_{k-1}), (b_k, m_k), (b_{k+1}, m_{k+1}).
    let (x0, y0, _) = slopes[k - 1];
    let (x2, y2, _) = slopes[k + 1];
    let d01 = (m - y0) / (b - x0);
    let d12 = (y2 - m) / (x2 - b);
    let curvature = (d12 - d01) / (x2 - x0);
    if curvature > 0.0 {
        // Vertex of the Newton-form parabola y = y0 + d01 (x - x0) + c (x - x0)(x - b).
        let vertex = 0.5 * (x0 + b) - d01 / (2.0 * curvature);
        if vertex > x0 && vertex < x2 {
            let y = y0 + d01 * (vertex - x0) + curvature * (vertex - x0) * (vertex - b);
            return Some(FlattestPoint {
                bulge_height: vertex,
                rim_flux: lam,
                slope: y.min(m),
            });
        }
    }
    Some(FlattestPoint {
        bulge_height: b,
        rim_flux: lam,
        slope: m,
    })
}

/// The flattest point of the branch for compressibility `kappa`.
pub fn flattest_at(
    geometry: Geometry,
    kappa: f64,
    spec: MeshSpec,
) -> Result<FlattestPoint, SolverError> {
    let problem = study_problem(geometry, Slab::compressible(kappa)?, spec)?;
    let trace = trace_branch(&problem, FLAT_RANGE.1 + 0.02, f64::INFINITY)?;
    flattest_point(&trace.points).ok_or(SolverError::NoFold {
        bulge_height: trace.points.last().map_or(0.0, |p| p.bulge_height),
        flux: trace.points.last().map_or(0.0, |p| p.flux),
    })
}

/// The critical compressibility of one cell on one mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalCompressibility {
    pub geometry: Geometry,
    pub mesh: String,
    /// `kappa*`: the fold exists for `kappa < kappa*` and not above.
    pub kappa_star: f64,
    /// Width of the final sign bracket of the root (relative; the false-position estimate
    /// inside it is far more accurate than its width).
    pub bracket: f64,
    /// Bulge height and rim flux `Lambda = F/A` at the cusp.
    pub bulge_height: f64,
    pub rim_flux: f64,
    /// `(kappa, min dLambda/dbeta)` of every branch traced.
    pub samples: Vec<(f64, f64)>,
}

/// Finds `kappa*` for `geometry` on `spec`: scans `kappa` from `1e-5` up by factors of 2
/// for the sign change of the smallest slope, then refines by false position until the
/// estimate moves by less than `rel_tol` (relative).
pub fn critical_compressibility(
    geometry: Geometry,
    spec: MeshSpec,
    rel_tol: f64,
) -> Result<CriticalCompressibility, SolverError> {
    let mut samples = Vec::new();
    let mut eval = |kappa: f64| -> Result<FlattestPoint, SolverError> {
        let p = flattest_at(geometry, kappa, spec)?;
        samples.push((kappa, p.slope));
        Ok(p)
    };
    let mut lo = (1e-5, eval(1e-5)?);
    if lo.1.slope >= 0.0 {
        return Err(SolverError::NoFold {
            bulge_height: lo.1.bulge_height,
            flux: lo.1.rim_flux,
        });
    }
    let mut hi = loop {
        let k = 2.0 * lo.0;
        if k > crate::material::MAX_COMPRESSIBILITY {
            return Err(SolverError::InvalidParameter {
                name: "compressibility",
                value: k,
                accepted: "a cell whose fold disappears below kappa = 0.1".into(),
            });
        }
        let p = eval(k)?;
        if p.slope >= 0.0 {
            break (k, p);
        }
        lo = (k, p);
    };
    // Illinois (modified false position): the slope is nearly linear in kappa near the
    // cusp, so the root converges in a few branches; the retained end's slope is halved
    // when the same end is kept twice.
    let (mut s_lo, mut s_hi) = (lo.1.slope, hi.1.slope);
    let mut side = 0i8;
    let mut last = f64::NAN;
    for _ in 0..40 {
        let k = lo.0 + (hi.0 - lo.0) * (-s_lo) / (s_hi - s_lo);
        if (k - last).abs() <= rel_tol * k || (hi.0 - lo.0) <= rel_tol * hi.0 {
            break;
        }
        last = k;
        let p = eval(k)?;
        if p.slope < 0.0 {
            lo = (k, p);
            s_lo = p.slope;
            if side == -1 {
                s_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = (k, p);
            s_hi = p.slope;
            if side == 1 {
                s_lo *= 0.5;
            }
            side = 1;
        }
    }
    let x = (-lo.1.slope) / (hi.1.slope - lo.1.slope);
    Ok(CriticalCompressibility {
        geometry,
        mesh: spec.label(),
        kappa_star: lo.0 + x * (hi.0 - lo.0),
        bracket: (hi.0 - lo.0) / hi.0,
        bulge_height: lo.1.bulge_height + x * (hi.1.bulge_height - lo.1.bulge_height),
        rim_flux: lo.1.rim_flux + x * (hi.1.rim_flux - lo.1.rim_flux),
        samples,
    })
}
