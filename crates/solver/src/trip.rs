//! What a compressible slab does when it trips and when it resets: the steady branch
//! through the fold, its lower turning point, and the throttled states above the cutoff.
//!
//! For `0 < kappa < kappa*` the branch folds at `F_c`, falls to a lower turning point
//! `F_r` and then rises without bound on a nearly closed upper branch (README, compressible
//! slab). Above `F_c` only that branch exists: the cell trips onto it and throttles.
//! Lowering the flux it can stay there down to `F_r`, below which only the open lower
//! branch is left: the reset, and `F_r/F_c` the reset ratio. [`trip_branch`] traces the
//! branch with the bulge-parameter continuation (both turning points located by false
//! position on `dF/dtau`), continues the upper branch by natural continuation in `F`
//! where the bulge parameter stalls (the bulge sliding into the rim corner), and solves
//! the state at each requested `F/F_c` by Newton from the interpolated bracket. Whether a
//! state is stable is not decided here: time runs check it.

use crate::error::SolverError;
use crate::steady::{BranchPoint, SteadyProblem, Step};
use serde::{Deserialize, Serialize};

/// Inlet port radii, as fractions `r_in/R_o` of the cell's radius, at which a state's
/// pressure is given: the steady pressure per unit flux is nearly linear in `ln r_in`
/// (exactly, with slope `-g(0)^-3`, where the gap is flat near the axis), so these nodes
/// let a table serve any port from 0.002 to 0.5 of the radius (the paper's is 0.05).
pub const PORT_FRACTIONS: [f64; 8] = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5];

/// Largest overload `F/F_c` a trip is traced to.
pub const MAX_TRIP_RATIO: f64 = 20.0;

/// Bulge height beyond which the upper branch is not followed (the gap under a thousandth
/// of `b`: the mesh no longer resolves the neck).
const MAX_BULGE: f64 = 0.999;

/// Most natural-continuation steps on the upper branch.
const MAX_FLUX_STEPS: usize = 5000;

/// A steady state of the branch, as a trip reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchState {
    /// FSI parameter `F`.
    pub flux: f64,
    /// `F/F_c`, `F_c` the fold on the same mesh.
    pub flux_ratio: f64,
    /// Minimum gap `1 + min w` (units of b).
    pub min_gap: f64,
    /// Where the minimum gap is, `A - r` (slab depths).
    pub distance_from_rim: f64,
    /// Gap at the axis `1 + w(0)` (units of b).
    pub central_gap: f64,
    /// Pressure per unit flux, `P(r_in)/F`, at each port of [`PORT_FRACTIONS`] (units of
    /// `G b/d` per unit `F`, the rim at zero).
    pub pressure_per_flux: Vec<f64>,
    /// Surface deflection (at the surface nodes).
    #[serde(skip)]
    pub deflection: Vec<f64>,
}

impl BranchState {
    fn of(problem: &SteadyProblem, flux: f64, fold_flux: f64, w: &[f64]) -> Self {
        let p = problem.describe(flux, w);
        Self {
            flux,
            flux_ratio: flux / fold_flux,
            min_gap: p.min_gap,
            distance_from_rim: p.boundary_layer_width,
            central_gap: 1.0 + w[0],
            pressure_per_flux: PORT_FRACTIONS
                .iter()
                .map(|r| {
                    problem
                        .pressure_drop_per_flux(w, r * problem.geometry().length())
                        .unwrap_or(f64::NAN)
                })
                .collect(),
            deflection: w.to_vec(),
        }
    }

    /// The pressure `P(r_in)` (units of `G b/d`) at the `k`-th port of [`PORT_FRACTIONS`].
    pub fn pressure(&self, k: usize) -> f64 {
        self.flux * self.pressure_per_flux[k]
    }
}

/// The trip and the reset of one slab on one mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TripBranch {
    /// The fold: the last open state before the trip (`F_c`).
    pub fold: BranchState,
    /// The lower turning point (`F_r`): the smallest flux at which the throttled branch
    /// exists; below it the cell resets to the open branch.
    pub reset: BranchState,
    /// The throttled states at the requested `F/F_c` that the branch reached, in the
    /// order asked.
    pub throttled: Vec<BranchState>,
    /// The requested `F/F_c` it did not reach, and why (the gap too nearly closed for the
    /// mesh first); empty when every one was reached.
    pub unreached: Vec<f64>,
    pub stopped: Option<String>,
    /// The traced branch from `F = 0` to the highest throttled state: the hysteresis loop
    /// (open branch up to the fold, back along the unstable middle branch to the reset,
    /// up the throttled branch).
    pub points: Vec<BranchPoint>,
    /// `P/F` at the law's port at each of `points` ([`fuse_law`]; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_pressures: Vec<f64>,
    /// Bulge height at which the bulge-parameter continuation stalled and the flux took
    /// over as parameter (None if it never stalled).
    pub switched_to_flux_at: Option<f64>,
}

impl TripBranch {
    /// `F_r/F_c`: the reset flux as a fraction of the cutoff.
    pub fn reset_ratio(&self) -> f64 {
        self.reset.flux / self.fold.flux
    }
}

/// The trip of the compressible slab of `problem` at each `F/F_c` of `ratios` (each in
/// `(1, MAX_TRIP_RATIO]`), with its fold and reset. Overloads the branch does not reach
/// (its gap too nearly closed for the mesh first) are listed in
/// [`TripBranch::unreached`] with the reason. An incompressible slab has no
/// throttled branch (its branch folds again near a bulge of 0.92 b and the gap closes:
/// contact is outside the model), nor has a slab at or past `kappa*` a fold: both are
/// errors that say so.
pub fn trip_branch(problem: &SteadyProblem, ratios: &[f64]) -> Result<TripBranch, SolverError> {
    trace(problem, ratios, None)
}

/// The fuse's law: the steady pressure at the port `port` (slab depths) along the whole
/// branch, every traced point with the part of the branch it is on, up to
/// `max_ratio F_c` on the throttled branch of a compressible slab; for an incompressible
/// slab up to where its branch turns back again (the gap then closes: contact is outside
/// the model). [`TripBranch::point_pressures`] holds `P/F` at each of
/// [`TripBranch::points`].
pub fn fuse_law(
    problem: &SteadyProblem,
    port: f64,
    max_ratio: f64,
) -> Result<TripBranch, SolverError> {
    let length = problem.geometry().length();
    if !(port.is_finite() && port > 0.0 && port < length) {
        return Err(SolverError::InvalidParameter {
            name: "inlet-radius",
            value: port,
            accepted: format!("a port radius in (0, {length}) slab depths"),
        });
    }
    trace(problem, &[max_ratio], Some(port))
}

/// The part of the branch a point of [`TripBranch::points`] is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchPart {
    /// From `F = 0` up to the fold: the open cell below the cutoff.
    Open,
    /// From the fold back down to the lower turning point: never reached (unstable).
    Unstable,
    /// From the lower turning point up: the throttled cell (for an incompressible slab the
    /// stretch up to its second turn, below the cutoff and not reached from the open cell).
    Throttled,
}

impl TripBranch {
    /// The part of the branch of each point (by the turning points' fluxes and the order
    /// of the points).
    pub fn parts(&self) -> Vec<BranchPart> {
        let mut part = BranchPart::Open;
        let mut out = Vec::with_capacity(self.points.len());
        for (k, b) in self.points.iter().enumerate() {
            if let Some(a) = k.checked_sub(1).map(|j| &self.points[j]) {
                if part == BranchPart::Open && b.flux < a.flux {
                    part = BranchPart::Unstable;
                } else if part == BranchPart::Unstable && b.flux > a.flux {
                    part = BranchPart::Throttled;
                }
            }
            out.push(part);
        }
        out
    }
}

/// [`trip_branch`], with `P/F` at `port` (slab depths) recorded at every point when given
/// (the fuse's law; an incompressible slab is then traced too, to where it turns back).
fn trace(
    problem: &SteadyProblem,
    ratios: &[f64],
    port: Option<f64>,
) -> Result<TripBranch, SolverError> {
    if !problem.geometry().is_axisymmetric() {
        return Err(SolverError::InvalidParameter {
            name: "geometry",
            value: f64::NAN,
            accepted: "the axisymmetric cell (the trip of the 2D layer is not computed)".into(),
        });
    }
    if let Some(&r) = ratios
        .iter()
        .find(|r| !(r.is_finite() && **r > 1.0 && **r <= MAX_TRIP_RATIO))
    {
        return Err(SolverError::InvalidParameter {
            name: "flux-ratio",
            value: r,
            accepted: format!(
                "Q/Q_c in (1, {MAX_TRIP_RATIO}] (at or below 1 the cell has not tripped)"
            ),
        });
    }
    if problem.slab().is_incompressible() && port.is_none() {
        return Err(SolverError::NoThrottledState {
            reason: "an incompressible slab has no throttled branch: beyond its fold the branch turns again near a bulge of 0.92 b and the gap closes (contact is outside the model), so it chokes".into(),
        });
    }
    let mut cont = problem.continuation()?.locating_lower_turn();
    let mut points = vec![cont.current()];
    let pressure_at =
        |w: &[f64]| port.map(|r| problem.pressure_drop_per_flux(w, r).unwrap_or(f64::NAN));
    let mut point_pressures: Vec<f64> = pressure_at(cont.deflection()).into_iter().collect();
    let mut previous = (points[0].flux, cont.deflection().to_vec());
    let mut fold: Option<BranchState> = None;
    let mut reset: Option<BranchState> = None;
    let mut throttled: Vec<Option<BranchState>> = vec![None; ratios.len()];
    let mut switched_to_flux_at = None;
    let mut stopped: Option<String> = None;
    // Solves every requested state whose flux lies in [previous.0, flux] on the rising
    // upper branch, from the bracket's interpolated deflection.
    let fill = |throttled: &mut Vec<Option<BranchState>>,
                fc: f64,
                (f0, w0): (f64, &[f64]),
                (f1, w1): (f64, &[f64])|
     -> Result<(), SolverError> {
        for (slot, ratio) in throttled.iter_mut().zip(ratios) {
            let target = ratio * fc;
            if slot.is_none() && target <= f1 && target >= f0 && f1 > f0 {
                let x = (target - f0) / (f1 - f0);
                let guess: Vec<f64> = w0.iter().zip(w1).map(|(a, b)| a + x * (b - a)).collect();
                let state = problem.solve_at_flux(target, Some(&guess))?;
                let mut at = BranchState::of(problem, target, fc, &state.deflection);
                // The ratio as asked (`target / fc` may differ from it in the last bit).
                at.flux_ratio = *ratio;
                *slot = Some(at);
            }
        }
        Ok(())
    };
    let done = |throttled: &Vec<Option<BranchState>>| throttled.iter().all(Option::is_some);
    // The bulge-parameter continuation through the fold and the lower turn.
    // A turning point is reported after the first point past it: it goes into the trace
    // before that point, so that the trace turns exactly there.
    let insert_turn = |points: &mut Vec<BranchPoint>, pressures: &mut Vec<f64>, w: &[f64], flux| {
        let turn = problem.describe(flux, w);
        let at = match points.last() {
            Some(last) if last.bulge_height > turn.bulge_height => points.len() - 1,
            _ => points.len(),
        };
        points.insert(at, turn);
        if let Some(p) = pressure_at(w) {
            pressures.insert(at.min(pressures.len()), p);
        }
    };
    loop {
        match cont.step() {
            Ok(Step::Fold(f)) => {
                fold = Some(BranchState::of(problem, f.flux(), f.flux(), f.deflection()));
                insert_turn(&mut points, &mut point_pressures, f.deflection(), f.flux());
            }
            Ok(Step::LowerTurn(f)) => {
                let fc = fold.as_ref().map_or(f.flux(), |s| s.flux);
                reset = Some(BranchState::of(problem, f.flux(), fc, f.deflection()));
                insert_turn(&mut points, &mut point_pressures, f.deflection(), f.flux());
            }
            Ok(Step::Point(p)) => {
                let w = cont.deflection().to_vec();
                points.push(p);
                point_pressures.extend(pressure_at(&w));
                if fold.is_none() && p.bulge_height > 0.995 {
                    return Err(SolverError::NoFold {
                        bulge_height: p.bulge_height,
                        flux: p.flux,
                    });
                }
                if let (Some(fc), true) = (fold.as_ref().map(|s| s.flux), reset.is_some()) {
                    if p.flux < previous.0 {
                        stopped = Some(format!(
                            "the branch turns back again at F/F_c = {:.4} (bulge {:.4} b)",
                            previous.0 / fc,
                            p.bulge_height
                        ));
                        break;
                    }
                    fill(&mut throttled, fc, (previous.0, &previous.1), (p.flux, &w))?;
                    if done(&throttled) {
                        break;
                    }
                }
                previous = (p.flux, w);
                if p.bulge_height >= MAX_BULGE {
                    stopped = Some(format!(
                        "the gap closed to {:.1e} b at F = {:.6}: too nearly closed for the mesh",
                        1.0 - p.bulge_height,
                        p.flux
                    ));
                    break;
                }
            }
            Err(SolverError::ContinuationStalled { .. }) => {
                switched_to_flux_at = points.last().map(|p| p.bulge_height);
                break;
            }
            Err(e) => return Err(e),
        }
    }
    let found_fold = fold.is_some();
    let (Some(fold), Some(reset)) = (fold, reset) else {
        let last = points.last().copied().unwrap_or(points[0]);
        if !found_fold {
            return Err(SolverError::NoFold {
                bulge_height: last.bulge_height,
                flux: last.flux,
            });
        }
        return Err(SolverError::NoThrottledState {
            reason: format!(
                "the branch was followed to a bulge of {:.4} b (F = {:.6}) without turning up again after its fold",
                last.bulge_height, last.flux
            ),
        });
    };
    // Natural continuation in F up the throttled branch (secant predictor).
    let fc = fold.flux;
    let mut last_two = (previous.clone(), previous);
    let mut df = 0.005 * last_two.1.0;
    let mut steps = 0;
    while stopped.is_none() && !done(&throttled) {
        steps += 1;
        let (f, w) = (last_two.1.0, last_two.1.1.clone());
        let top = points.last().map_or(0.0, |p| p.bulge_height);
        if steps > MAX_FLUX_STEPS || top >= MAX_BULGE {
            stopped = Some(format!(
                "the throttled branch was followed to F/F_c = {:.4} (bulge {top:.4} b): the gap is too nearly closed for the mesh",
                f / fc
            ));
            break;
        }
        let next = f + df;
        let (f_prev, w_prev) = (&last_two.0.0, &last_two.0.1);
        let guess: Vec<f64> = if f > *f_prev {
            let x = df / (f - f_prev);
            w.iter().zip(w_prev).map(|(a, b)| a + x * (a - b)).collect()
        } else {
            w.clone()
        };
        match problem.solve_at_flux(next, Some(&guess)) {
            Ok(state) => {
                points.push(problem.describe(next, &state.deflection));
                point_pressures.extend(pressure_at(&state.deflection));
                fill(&mut throttled, fc, (f, &w), (next, &state.deflection))?;
                last_two = (last_two.1, (next, state.deflection));
                df *= 1.25;
            }
            Err(_) if df > 1e-7 * f => df *= 0.5,
            Err(e) => {
                stopped = Some(format!(
                    "no steady state on the throttled branch beyond F/F_c = {:.4}: {e}",
                    f / fc
                ));
            }
        }
    }
    let unreached: Vec<f64> = ratios
        .iter()
        .zip(&throttled)
        .filter(|(_, s)| s.is_none())
        .map(|(r, _)| *r)
        .collect();
    if unreached.is_empty() {
        stopped = None;
    }
    Ok(TripBranch {
        fold,
        reset,
        throttled: throttled.into_iter().flatten().collect(),
        unreached,
        stopped,
        points,
        point_pressures,
        switched_to_flux_at,
    })
}

/// The open branch of one slab on one mesh: its fold and its states below it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenBranch {
    /// The fold (`F_c`): the last open state, where the branch turns back.
    pub fold: BranchState,
    /// The open states at the requested `F/F_c`, in the order asked.
    pub open: Vec<BranchState>,
}

/// The open branch of `problem` (any axisymmetric slab, incompressible included) at each
/// `F/F_c` of `ratios` (each in `[0, 1]`; 0 is the undeformed cell, 1 the fold): the
/// bulge-parameter continuation up to the fold, then Newton at each requested flux from
/// the traced bracket's interpolated deflection. These are the states a cell below its
/// cutoff sits in, with their pressures: the lower branch of the fuse's law.
pub fn open_branch(problem: &SteadyProblem, ratios: &[f64]) -> Result<OpenBranch, SolverError> {
    if !problem.geometry().is_axisymmetric() {
        return Err(SolverError::InvalidParameter {
            name: "geometry",
            value: f64::NAN,
            accepted: "the axisymmetric cell (the open branch of the 2D layer is the fold table's)"
                .into(),
        });
    }
    if let Some(&r) = ratios
        .iter()
        .find(|r| !(r.is_finite() && **r >= 0.0 && **r <= 1.0))
    {
        return Err(SolverError::InvalidParameter {
            name: "flux-ratio",
            value: r,
            accepted: "Q/Q_c in [0, 1] (the open branch ends at the fold)".into(),
        });
    }
    let mut cont = problem.continuation()?;
    // The undeformed cell at F = 0, then the continuation's first point (past it).
    let mut traced: Vec<(f64, Vec<f64>)> = vec![(0.0, vec![0.0; problem.nodes().len()])];
    if cont.current().flux > 0.0 {
        traced.push((cont.current().flux, cont.deflection().to_vec()));
    }
    let fold = loop {
        match cont.step()? {
            Step::Fold(f) => {
                traced.push((f.flux(), f.deflection().to_vec()));
                break BranchState::of(problem, f.flux(), f.flux(), f.deflection());
            }
            Step::Point(p) => {
                if p.bulge_height > 0.995 {
                    return Err(SolverError::NoFold {
                        bulge_height: p.bulge_height,
                        flux: p.flux,
                    });
                }
                traced.push((p.flux, cont.deflection().to_vec()));
            }
            _ => {}
        }
    };
    let fc = fold.flux;
    let mut open = Vec::with_capacity(ratios.len());
    for &ratio in ratios {
        let target = ratio * fc;
        let mut state = if ratio == 1.0 {
            fold.clone()
        } else if target == 0.0 {
            BranchState::of(problem, 0.0, fc, &traced[0].1)
        } else {
            // The traced branch rises monotonically in F up to the fold.
            let k = traced
                .windows(2)
                .position(|w| w[0].0 <= target && target <= w[1].0)
                .ok_or(SolverError::InvalidParameter {
                    name: "flux-ratio",
                    value: ratio,
                    accepted: "a flux the traced open branch brackets".into(),
                })?;
            let ((f0, w0), (f1, w1)) = (&traced[k], &traced[k + 1]);
            let x = if f1 > f0 {
                (target - f0) / (f1 - f0)
            } else {
                0.0
            };
            let guess: Vec<f64> = w0.iter().zip(w1).map(|(a, b)| a + x * (b - a)).collect();
            let solved = problem.solve_at_flux(target, Some(&guess))?;
            BranchState::of(problem, target, fc, &solved.deflection)
        };
        state.flux_ratio = ratio;
        open.push(state);
    }
    Ok(OpenBranch { fold, open })
}

/// A steady state to start a time run from, at flux `F`: on the open branch up to the
/// fold, and above it (a compressible slab) the throttled state. Returns the deflection
/// and whether it is throttled. Above the fold of an incompressible slab there is none.
pub fn steady_start(problem: &SteadyProblem, flux: f64) -> Result<(Vec<f64>, bool), SolverError> {
    match problem.open_state(flux) {
        Ok(state) => Ok((state.deflection, false)),
        Err(SolverError::AboveFold { fold, .. }) if !problem.slab().is_incompressible() => {
            let trip = trip_branch(problem, &[flux / fold])?;
            let state =
                trip.throttled
                    .into_iter()
                    .next()
                    .ok_or_else(|| SolverError::NoThrottledState {
                        reason: trip
                            .stopped
                            .unwrap_or_else(|| "the branch did not reach the flux".into()),
                    })?;
            Ok((state.deflection, true))
        }
        Err(e) => Err(e),
    }
}
