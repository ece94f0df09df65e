//! The continuation of the steady branch: a state machine a caller steps, observes and may
//! stop at any point (`Continuation::step -> Step::{Point, Fold}`), with the bulge
//! parameter re-selected every step and the fold located by false position on `dF/dtau`.

use super::*;

/// How close to the wall (slab depths) the continuation looks first for its start: the
/// boundary layer's width is below one depth at every A (`l_bl` in data/), the mesh's
/// unit-size layer three.
const RIM_START_DEPTHS: f64 = 3.0;

/// Pseudo-arclength continuation in the bulge parameter, steppable by the caller.
pub struct Continuation<'a> {
    problem: &'a SteadyProblem,
    current: Solved,
    step: f64,
    pending_fold: Option<FoldState>,
    fold_found: bool,
    /// Whether the lower turning point after the fold (the minimum of `F`) is located too,
    /// and reported as [`Step::LowerTurn`].
    lower_turn: LowerTurn,
    pending_lower_turn: Option<FoldState>,
    /// Points accepted so far.
    pub points: Vec<BranchPoint>,
}

impl<'a> Continuation<'a> {
    pub(super) fn new(problem: &'a SteadyProblem) -> Result<Self, SolverError> {
        let n = problem.nodes().len();
        let linear = problem
            .response_per_flux(&vec![0.0; n])
            .expect("the undeformed gap is open");
        // Start at the deepest node of the rim's bulge: within `RIM_START_DEPTHS` of the
        // wall when the linear response dips there (it always does: the bulge that folds
        // is the rim's), else anywhere. The interior of a wide cell has a dip of its own
        // (3 % of the rim's on the default mesh at A = 200 and 1000, converged), which the
        // long interior elements of a coarse mesh deepen (46 % at A = 1000 on the default
        // mesh, 190 % on the coarse one): the fold is the same from either start (2e-9),
        // but a start on the interior dip is a detour.
        let wall = problem.geometry().length();
        let near_rim: Vec<f64> = problem
            .nodes()
            .iter()
            .zip(&linear)
            .map(|(s, w)| {
                if wall - s <= RIM_START_DEPTHS {
                    *w
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let (node, w_min) = match argmin(&near_rim) {
            (node, w) if w < 0.0 => (node, w),
            _ => argmin(&linear),
        };
        if w_min.is_nan() || w_min >= 0.0 {
            return Err(SolverError::NoFold {
                bulge_height: 0.0,
                flux: 0.0,
            });
        }
        let s = &problem.settings;
        let tau = s.initial_step;
        let f0 = tau / -w_min;
        let guess: Vec<f64> = linear.iter().map(|v| f0 * v).collect();
        let current = problem.solve_at_node(node, tau, &guess, f0)?;
        Ok(Self::from_point(problem, current))
    }

    /// The continuation whose first point is `current`.
    fn from_point(problem: &'a SteadyProblem, current: Solved) -> Self {
        let s = &problem.settings;
        let points = vec![problem.describe(current.flux, &current.w)];
        Self {
            problem,
            current,
            step: s.max_step.min(2.0 * s.initial_step),
            pending_fold: None,
            fold_found: false,
            lower_turn: LowerTurn::Off,
            pending_lower_turn: None,
            points,
        }
    }

    /// A continuation that starts near another mesh's fold `near`: at
    /// [`WARM_START_FRACTION`] of its bulge parameter, at the deepest node of its
    /// deflection interpolated onto this mesh, from that deflection scaled alike and its
    /// flux. `None` when the corrector does not converge there or the point is not on the
    /// rising part of the branch (the caller then starts from `F = 0`).
    pub(super) fn near_fold(problem: &'a SteadyProblem, near: &WarmStart) -> Option<Self> {
        let guess = near.interpolated(problem.nodes());
        let (node, w_min) = argmin(&guess);
        if w_min.is_nan() || w_min >= 0.0 {
            return None;
        }
        let tau = -WARM_START_FRACTION * w_min;
        let scaled: Vec<f64> = guess.iter().map(|v| WARM_START_FRACTION * v).collect();
        let current = problem.solve_at_node(node, tau, &scaled, near.flux).ok()?;
        // On the rising side only (a NaN slope is not).
        if current.tangent_f.is_nan() || current.tangent_f <= 0.0 {
            return None;
        }
        Some(Self::from_point(problem, current))
    }

    /// Also locates the lower turning point beyond the fold (where `F` has its minimum and
    /// the branch turns up again), reported once as [`Step::LowerTurn`].
    pub fn locating_lower_turn(mut self) -> Self {
        self.lower_turn = LowerTurn::Watching;
        self
    }

    /// The current (last accepted) point.
    pub fn current(&self) -> BranchPoint {
        self.problem.describe(self.current.flux, &self.current.w)
    }

    /// The current deflection.
    pub fn deflection(&self) -> &[f64] {
        &self.current.w
    }

    /// Slope `dF/dtau` of the branch at the current point, `tau` the bulge parameter
    /// (the deflection at the current minimum node): positive while the flux rises with
    /// the bulge, zero at a turning point.
    pub fn slope(&self) -> f64 {
        self.current.tangent_f
    }

    /// Advances by one accepted point (or reports the fold once, when it is passed).
    pub fn step(&mut self) -> Result<Step, SolverError> {
        if let Some(f) = self.pending_fold.take() {
            return Ok(Step::Fold(f));
        }
        if let Some(f) = self.pending_lower_turn.take() {
            return Ok(Step::LowerTurn(f));
        }
        let p = self.problem;
        let s = p.settings;
        // Re-select the parameter node: the current minimum.
        let (node, _) = argmin(&self.current.w);
        let base = if node == self.current.node {
            self.current.clone()
        } else {
            p.solve_at_node(
                node,
                -self.current.w[node],
                &self.current.w,
                self.current.flux,
            )?
        };
        loop {
            let tau = -base.w[node] + self.step;
            let guess: Vec<f64> = base
                .w
                .iter()
                .zip(&base.tangent_w)
                .map(|(w, t)| w + self.step * t)
                .collect();
            let f_guess = base.flux + self.step * base.tangent_f;
            match p.solve_at_node_from(node, tau, &guess, f_guess, Some(&base)) {
                Ok(next) => {
                    if !self.fold_found && base.tangent_f > 0.0 && next.tangent_f <= 0.0 {
                        self.pending_fold = Some(self.locate_fold(&base, &next)?);
                        self.fold_found = true;
                    } else if self.fold_found
                        && self.lower_turn == LowerTurn::Watching
                        && base.tangent_f < 0.0
                        && next.tangent_f >= 0.0
                    {
                        self.pending_lower_turn = Some(self.locate_fold(&base, &next)?);
                        self.lower_turn = LowerTurn::Found;
                    }
                    self.current = next;
                    self.step = (self.step * 1.5).min(s.max_step);
                    let point = p.describe(self.current.flux, &self.current.w);
                    self.points.push(point);
                    return Ok(Step::Point(point));
                }
                Err(e) => {
                    self.step *= 0.5;
                    if self.step < s.min_step {
                        let point = self.current();
                        let _ = e;
                        return Err(SolverError::ContinuationStalled {
                            bulge_height: point.bulge_height,
                            flux: point.flux,
                            min_step: s.min_step,
                        });
                    }
                }
            }
        }
    }

    /// Locates the turning point between `a` and `b` (`dF/dtau` of opposite signs), both
    /// solved at one node.
    fn locate_fold(&self, a: &Solved, b: &Solved) -> Result<FoldState, SolverError> {
        let p = self.problem;
        let node = a.node;
        let (mut ta, mut fa) = (-a.w[node], a.tangent_f);
        let (mut tb, mut fb) = (-b.w[node], b.tangent_f);
        let (wa, wb) = (a.w.clone(), b.w.clone());
        let (flux_a, flux_b) = (a.flux, b.flux);
        let (t0, t1) = (ta, tb);
        let mut best = if fa.abs() < fb.abs() {
            a.clone()
        } else {
            b.clone()
        };
        let mut side = 0i8;
        let mut last = b.clone();
        for _ in 0..100 {
            if (tb - ta).abs() < p.settings.fold_tolerance * tb.abs().max(1.0) {
                break;
            }
            let mut t = (ta * fb - tb * fa) / (fb - fa);
            if !(t > ta.min(tb) && t < ta.max(tb)) {
                t = 0.5 * (ta + tb);
            }
            // Guess by interpolating the bracket's end states.
            let x = (t - t0) / (t1 - t0);
            let guess: Vec<f64> = wa.iter().zip(&wb).map(|(u, v)| u + x * (v - u)).collect();
            let f_guess = flux_a + x * (flux_b - flux_a);
            // The chord matrix of the last point solved (the nearest, as the bracket
            // closes).
            let mid = p.solve_at_node_from(node, t, &guess, f_guess, Some(&last))?;
            let fm = mid.tangent_f;
            last = mid.clone();
            if fm.abs() < best.tangent_f.abs() {
                best = mid.clone();
            }
            if fm == 0.0 {
                ta = t;
                tb = t;
                break;
            }
            if (fm > 0.0) == (fa > 0.0) {
                ta = t;
                fa = fm;
                if side == -1 {
                    fb *= 0.5; // Illinois: halve the retained end
                }
                side = -1;
            } else {
                tb = t;
                fb = fm;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        Ok(FoldState {
            state: best,
            bracket: (tb - ta).abs(),
        })
    }
}

/// Whether a continuation looks for the lower turning point beyond the fold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LowerTurn {
    Off,
    Watching,
    Found,
}

fn argmin(v: &[f64]) -> (usize, f64) {
    v.iter().enumerate().fold(
        (0, f64::INFINITY),
        |(bi, bv), (i, &x)| if x < bv { (i, x) } else { (bi, bv) },
    )
}
