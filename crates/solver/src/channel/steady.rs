//! The channel cell's steady states: the slab's surface compliance coupled to the
//! Reynolds flow on its surface, continued from rest in the bulge height, and the fold.
//!
//! Unknowns are the nodal surface pressures `P` (the outlet's held at 0) and the flux
//! `Lambda` per unit width. The deflection is linear in the pressure, `w = K M P` (`K`
//! the compliance over the free surface deflections, `M` the consistent-load matrix),
//! and the residual is the discrete Reynolds equation `A(1 + K M P) P - Lambda b = 0`.
//! Its Jacobian `A + D (K M)` (`D` the derivative of `A P` in the nodal gap) is dense,
//! of the size of the surface grid. The branch is continued in the bulge height `beta`,
//! the deflection `-w` at the current minimum-gap node (re-selected every step), by the
//! bordered system `{R = 0, w_k + beta = 0}`; the fold (the largest `Lambda`) is
//! bracketed by the sign change of `dLambda/dbeta` and located by false position on it.

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};

pub use super::branch::{
    ChannelFold, ChannelOutcome, ChannelPoint, ChannelProgress, ChannelSettings, ChannelState,
    NoFoldStop,
};
use super::elastic::ChannelSlab;
use super::mesh::{ChannelGeometry, ChannelMesh, ChannelMeshSpec};
use super::reynolds::SurfaceGrid;
use crate::SolverError;
use crate::material::Slab;
use crate::observe::Observe;

/// Most Newton iterations at one point.
const MAX_NEWTON: usize = 60;
/// A chord iteration must shrink the update by this factor, else the Jacobian is
/// factorised afresh.
const CHORD_CONTRACTION: f64 = 0.25;
/// An update this small that a fresh Newton step no longer halves is rounding.
const ROUND_OFF_FLOOR: f64 = 1e-8;
/// Below this fraction of the slope at rest, continuation points get exact tangents.
const NEAR_FOLD_SLOPE: f64 = 0.3;

/// The channel cell on one mesh: compliance, surface grid and the coupled problem.
pub struct ChannelProblem {
    mesh: ChannelMesh,
    slab: Slab,
    pub(super) grid: SurfaceGrid,
    /// Free-deflection index of each surface node.
    pub(super) w_index: Vec<Option<usize>>,
    /// `K M`: free deflections by pressure unknowns.
    pub(super) km: Mat<f64>,
    pub(super) inflow: Vec<f64>,
    areas: Vec<f64>,
    unknowns: usize,
    settings: ChannelSettings,
}

impl std::fmt::Debug for ChannelProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChannelProblem")
            .field("geometry", &self.mesh.geometry)
            .field("unknowns", &self.unknowns)
            .finish_non_exhaustive()
    }
}

/// Newton's converged point with the factorised bordered Jacobian there.
struct Converged {
    pressure: Vec<f64>,
    flux: f64,
    iterations: usize,
    /// `dP/dbeta` and `dLambda/dbeta` along the branch at this point.
    tangent: (Vec<f64>, f64),
}

impl ChannelProblem {
    /// Builds the problem on the mesh `spec` of `geometry` for `slab`.
    pub fn new(
        geometry: ChannelGeometry,
        spec: ChannelMeshSpec,
        slab: Slab,
    ) -> Result<Self, SolverError> {
        Self::on_mesh(ChannelMesh::new(geometry, spec)?, slab)
    }

    pub fn on_mesh(mesh: ChannelMesh, slab: Slab) -> Result<Self, SolverError> {
        let op = ChannelSlab::new(mesh.clone(), slab)?;
        let k = op.surface_compliance();
        let free = op.surface_deflection_free();
        let unknowns = op.n_free();
        drop(op);
        let grid = SurfaceGrid::new(mesh.x_vertices.clone(), mesh.y_vertices.clone());
        let mut w_index = vec![None; grid.n_nodes()];
        let mut n_w = 0;
        for (n, f) in free.iter().enumerate() {
            if *f {
                w_index[n] = Some(n_w);
                n_w += 1;
            }
        }
        let n_p = grid.n_pressures();
        // K M, column by column of M's entries.
        let mut km = Mat::<f64>::zeros(n_w, n_p);
        for (node, p, v) in grid.load_triplets() {
            if let Some(wi) = w_index[node] {
                for r in 0..n_w {
                    km[(r, p)] += k[(r, wi)] * v;
                }
            }
        }
        let inflow = grid.inflow();
        let areas = grid.node_areas();
        Ok(Self {
            mesh,
            slab,
            grid,
            w_index,
            km,
            inflow,
            areas,
            unknowns,
            settings: ChannelSettings::default(),
        })
    }

    pub fn with_settings(mut self, settings: ChannelSettings) -> Self {
        self.settings = settings;
        self
    }

    pub fn mesh(&self) -> &ChannelMesh {
        &self.mesh
    }

    pub fn slab(&self) -> Slab {
        self.slab
    }

    pub fn unknowns(&self) -> usize {
        self.unknowns
    }

    /// Surface nodes along x and y.
    pub fn surface_shape(&self) -> [usize; 2] {
        [self.grid.nqx(), self.grid.nqy()]
    }

    /// Surface node coordinates along x and y.
    pub fn surface_nodes(&self) -> (&[f64], &[f64]) {
        (&self.grid.xs, &self.grid.ys)
    }

    /// The deflection (every surface node) under the nodal pressure unknowns `p`.
    pub(super) fn deflection_of(&self, p: &[f64]) -> Vec<f64> {
        let free = &self.km * Mat::from_fn(p.len(), 1, |i, _| p[i]);
        let mut w = vec![0.0; self.grid.n_nodes()];
        for (n, wi) in self.w_index.iter().enumerate() {
            if let Some(wi) = wi {
                w[n] = free[(*wi, 0)];
            }
        }
        w
    }

    /// The nodal pressure (every surface node, 0 at the outlet) of the unknowns `p`.
    pub(super) fn nodal_pressure(&self, p: &[f64]) -> Vec<f64> {
        let (nqx, nqy) = (self.grid.nqx(), self.grid.nqy());
        let mut out = vec![0.0; nqx * nqy];
        for j in 0..nqy {
            for i in 0..nqx {
                if let Some(k) = self.grid.pressure_index(i, j) {
                    out[j * nqx + i] = p[k];
                }
            }
        }
        out
    }

    /// `int w dA` over the half channel: zero for an incompressible slab (fully confined).
    pub fn deflection_volume(&self, w: &[f64]) -> f64 {
        w.iter().zip(&self.areas).map(|(a, b)| a * b).sum()
    }

    /// The steady state of the rigid cell (`w = 0`): the Reynolds solve alone, per unit flux.
    pub fn rigid_pressure(&self) -> Result<Vec<f64>, SolverError> {
        let n_p = self.grid.n_pressures();
        let mut a = Mat::<f64>::zeros(n_p, n_p);
        let mut d = Vec::new();
        let ones = vec![1.0; self.grid.n_nodes()];
        let zeros = vec![0.0; self.grid.n_nodes()];
        self.grid
            .assemble(&ones, &zeros, &mut a, &mut d)
            .ok_or_else(|| closed("in the rigid cell", 1.0))?;
        let rhs = Mat::from_fn(n_p, 1, |i, _| self.inflow[i]);
        let x = a.partial_piv_lu().solve(rhs);
        Ok(self.nodal_pressure(&(0..n_p).map(|i| x[(i, 0)]).collect::<Vec<_>>()))
    }

    /// Newton on the bordered system `{R = 0, e . P = dp}` at the inlet pressure `dp`
    /// (`e . P` the width average of the inlet pressure), from `(p, flux)`: chord
    /// iterations on the last factorised Jacobian while they contract by at least
    /// [`CHORD_CONTRACTION`] per iteration, a fresh factorisation otherwise. An update
    /// that would close the gap at a Gauss point is halved until it does not. With
    /// `exact_tangent` the tangent `d(P, Lambda)/d(dp)` comes from the Jacobian at the
    /// converged point (the fold's bracket needs its sign); else from the last
    /// factorisation (a predictor).
    fn solve_at_pressure(
        &self,
        dp: f64,
        mut p: Vec<f64>,
        mut flux: f64,
        exact_tangent: bool,
    ) -> Result<Converged, SolverError> {
        let n_p = self.grid.n_pressures();
        let n = n_p + 1;
        let mut a = Mat::<f64>::zeros(n_p, n_p);
        let mut deriv = Vec::new();
        let tol = self.settings.tolerance;
        let mut last_update = f64::INFINITY;
        let mut lu: Option<PartialPivLu<f64>> = None;
        let mut fresh = false;
        let mut refactor = true;
        let width: f64 = self.inflow.iter().sum();
        let mut gap = self.gap_of(&p);
        for it in 0..MAX_NEWTON {
            let nodal = self.nodal_pressure(&p);
            self.grid
                .assemble(&gap, &nodal, &mut a, &mut deriv)
                .ok_or_else(|| closed(&format!("at inlet pressure {dp:.4}"), min_of(&gap)))?;
            if last_update <= tol {
                if exact_tangent && !fresh {
                    lu = Some(self.bordered_jacobian(&a, &deriv, width).partial_piv_lu());
                }
                let mut t = Mat::<f64>::zeros(n, 1);
                t[(n_p, 0)] = 1.0;
                let t = lu.as_ref().expect("factorised before any update").solve(t);
                return Ok(Converged {
                    tangent: ((0..n_p).map(|i| t[(i, 0)]).collect(), t[(n_p, 0)]),
                    pressure: p,
                    flux,
                    iterations: it,
                });
            }
            if refactor || lu.is_none() {
                lu = Some(self.bordered_jacobian(&a, &deriv, width).partial_piv_lu());
                fresh = true;
            } else {
                fresh = false;
            }
            let pm = Mat::from_fn(n_p, 1, |i, _| p[i]);
            let ap = &a * &pm;
            let mut rhs = Mat::<f64>::zeros(n, 1);
            for r in 0..n_p {
                rhs[(r, 0)] = flux * self.inflow[r] - ap[(r, 0)];
            }
            let mean: f64 = (0..n_p).map(|c| self.inflow[c] * p[c]).sum::<f64>() / width;
            rhs[(n_p, 0)] = dp - mean;
            let dx = lu.as_ref().expect("factorised above").solve(rhs);
            let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
            let dmax = (0..n_p).fold(0.0f64, |m, i| m.max(dx[(i, 0)].abs()));
            if !dmax.is_finite() {
                if fresh {
                    break;
                }
                refactor = true;
                continue;
            }
            // Damped: the largest fraction 2^-k of the update that keeps the gap open.
            let mut fraction = 1.0;
            let (next_p, next_gap) = loop {
                let trial: Vec<f64> = (0..n_p).map(|i| p[i] + fraction * dx[(i, 0)]).collect();
                let g = self.gap_of(&trial);
                if self.grid.gap_is_open(&g) {
                    break (trial, g);
                }
                fraction *= 0.5;
                if fraction < 1e-3 {
                    return Err(closed(&format!("at inlet pressure {dp:.4}"), min_of(&g)));
                }
            };
            p = next_p;
            gap = next_gap;
            flux += fraction * dx[(n_p, 0)];
            let update = (dmax / scale).max(dx[(n_p, 0)].abs() / flux.abs().max(1e-300));
            // A chord step that contracts too slowly (or was damped) is followed by a
            // fresh factorisation.
            refactor = fraction < 1.0 || update > CHORD_CONTRACTION * last_update.min(1.0);
            // A full Newton step (fresh factorisation) that no longer contracts below
            // ROUND_OFF_FLOOR has reached the rounding level of the (long, ill-conditioned)
            // system: converged.
            let floored =
                fresh && fraction == 1.0 && update <= ROUND_OFF_FLOOR && update > 0.5 * last_update;
            last_update = if fraction < 1.0 {
                f64::INFINITY
            } else if floored {
                0.0
            } else {
                update
            };
        }
        Err(SolverError::NewtonFailed {
            context: format!("for the channel at inlet pressure {dp:.4}"),
            residual: last_update,
            iterations: MAX_NEWTON,
        })
    }

    /// The steady state at the width-averaged inlet pressure `inlet_pressure`, by Newton
    /// from `guess` (a state of the same mesh): the check of a time run's end state.
    pub fn state_at_inlet_pressure(
        &self,
        inlet_pressure: f64,
        guess: &ChannelState,
    ) -> Result<(ChannelPoint, ChannelState), SolverError> {
        let nqx = self.grid.nqx();
        let p: Vec<f64> = (0..self.grid.n_pressures())
            .map(|k| guess.pressure[(k / (nqx - 1)) * nqx + k % (nqx - 1)])
            .collect();
        let c = self.solve_at_pressure(inlet_pressure, p, guess.flux, false)?;
        Ok(self.describe(&c.pressure, c.flux))
    }

    /// The bordered Jacobian `[[A + D K M, -b], [e, 0]]` from the assembled Reynolds
    /// operator `a` and its gap derivative `deriv`.
    fn bordered_jacobian(
        &self,
        a: &Mat<f64>,
        deriv: &[(usize, usize, f64)],
        width: f64,
    ) -> Mat<f64> {
        let n_p = self.grid.n_pressures();
        let mut jac = Mat::<f64>::zeros(n_p + 1, n_p + 1);
        for c in 0..n_p {
            for r in 0..n_p {
                jac[(r, c)] = a[(r, c)];
            }
            for &(r, nd, v) in deriv {
                if let Some(wi) = self.w_index[nd] {
                    jac[(r, c)] += v * self.km[(wi, c)];
                }
            }
            jac[(n_p, c)] = self.inflow[c] / width;
            jac[(c, n_p)] = -self.inflow[c];
        }
        jac
    }

    /// The nodal gap `1 + w` (every surface node) under the pressure unknowns `p`.
    pub(super) fn gap_of(&self, p: &[f64]) -> Vec<f64> {
        self.deflection_of(p).iter().map(|v| 1.0 + v).collect()
    }

    pub(super) fn describe(&self, p: &[f64], flux: f64) -> (ChannelPoint, ChannelState) {
        let w = self.deflection_of(p);
        let nodal = self.nodal_pressure(p);
        let nqx = self.grid.nqx();
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (n, v) in w.iter().enumerate() {
            if *v < best {
                best = *v;
                at = n;
            }
        }
        let (bi, bj) = (at % nqx, at / nqx);
        let nqy = self.grid.nqy();
        // The width average `int p dy / (W/2)` at the inlet: the continuation's `e . P`.
        let width: f64 = self.inflow.iter().sum();
        let inlet = p.iter().zip(&self.inflow).map(|(p, b)| p * b).sum::<f64>() / width;
        let point = ChannelPoint {
            flux,
            bulge_height: -best,
            bulge_x: self.grid.xs[bi],
            bulge_y: self.grid.ys[bj],
            wall_gap: 1.0 + w[(nqy - 1) * nqx + bi],
            inlet_pressure: inlet,
        };
        (
            point,
            ChannelState {
                flux,
                pressure: nodal,
                deflection: w,
            },
        )
    }

    /// Continues the branch from rest in the inlet pressure (monotone along the branch:
    /// a pressure-driven cell has one steady state for each pressure drop) and returns
    /// its fold, the largest flux, or what it did instead.
    pub fn fold(
        &self,
        observer: &mut impl Observe<ChannelProgress>,
    ) -> Result<ChannelOutcome, SolverError> {
        let s = self.settings;
        if !observer.observe(&ChannelProgress::Compliance {
            unknowns: self.unknowns,
            surface_nodes: self.grid.n_nodes(),
        }) {
            return Err(SolverError::Cancelled);
        }
        // The rigid cell's pressure per unit flux starts the branch.
        let rigid = self.rigid_pressure()?;
        let nqx = self.grid.nqx();
        let p_unit: Vec<f64> = (0..self.grid.n_pressures())
            .map(|k| rigid[(k / (nqx - 1)) * nqx + k % (nqx - 1)])
            .collect();
        let width: f64 = self.inflow.iter().sum();
        let dp_unit: f64 = p_unit
            .iter()
            .zip(&self.inflow)
            .map(|(p, b)| p * b)
            .sum::<f64>()
            / width;
        let flux0 = s.first_flux;
        let mut dp = flux0 * dp_unit;
        let mut guess_p: Vec<f64> = p_unit.iter().map(|v| v * flux0).collect();
        let mut guess_flux = flux0;
        let mut ratio = s.first_ratio;
        let mut branch = Vec::new();
        let mut prev: Option<(f64, Converged, ChannelPoint)> = None;
        // Earlier points (inlet pressure, pressures, flux), for a fold that the exact
        // slopes place before the bracket the predictors found.
        let mut earlier: Vec<(f64, Vec<f64>, f64)> = Vec::new();
        // dLambda/d(dp) of the rigid cell: the branch's slope at rest.
        let first_slope = 1.0 / dp_unit;
        let mut iterations = 0;
        loop {
            // Near the fold (the slope below a third of the first one) every point gets its
            // exact tangent, so that the bracket is found by exact slopes.
            let near_fold = prev
                .as_ref()
                .is_some_and(|(_, pc, _)| pc.tangent.1 < NEAR_FOLD_SLOPE * first_slope);
            let conv = match self.solve_at_pressure(dp, guess_p.clone(), guess_flux, near_fold) {
                Ok(c) => c,
                Err(e) => {
                    let Some((pdp, pc, _)) = prev.as_ref() else {
                        return Err(e);
                    };
                    ratio *= 0.5;
                    if ratio < s.min_ratio {
                        let (point, state) = self.describe(&pc.pressure, pc.flux);
                        if point.bulge_height >= s.resolved_bulge {
                            // Near contact the closing gap is narrower than the mesh
                            // resolves (its interpolant closes between nodes): the branch
                            // rose up to here without a fold.
                            return Ok(ChannelOutcome::NoFold {
                                branch,
                                last: Box::new(state),
                                max_bulge: point.bulge_height,
                                stopped: NoFoldStop::Unresolved,
                            });
                        }
                        return Err(SolverError::ContinuationStalled {
                            bulge_height: point.bulge_height,
                            flux: pc.flux,
                            min_step: s.min_ratio,
                        });
                    }
                    dp = pdp * (1.0 + ratio);
                    let step = dp - pdp;
                    guess_p = pc
                        .pressure
                        .iter()
                        .zip(&pc.tangent.0)
                        .map(|(p, t)| p + step * t)
                        .collect();
                    guess_flux = pc.flux + step * pc.tangent.1;
                    continue;
                }
            };
            iterations += conv.iterations;
            let (point, _) = self.describe(&conv.pressure, conv.flux);
            branch.push(point);
            if !observer.observe(&ChannelProgress::Point(point)) {
                return Err(SolverError::Cancelled);
            }
            if let Some((pdp, pc, _)) = prev.as_ref() {
                if pc.tangent.1 > 0.0 && conv.tangent.1 <= 0.0 {
                    let fold =
                        self.refine_fold(&earlier, (*pdp, pc), (dp, &conv), &mut iterations)?;
                    let (point, state) = self.describe(&fold.pressure, fold.flux);
                    branch.push(point);
                    return Ok(ChannelOutcome::Fold(Box::new(ChannelFold {
                        point,
                        state,
                        branch,
                        newton_iterations: iterations,
                    })));
                }
            }
            if point.bulge_height >= s.max_bulge {
                let (_, state) = self.describe(&conv.pressure, conv.flux);
                return Ok(ChannelOutcome::NoFold {
                    branch,
                    last: Box::new(state),
                    max_bulge: point.bulge_height,
                    stopped: NoFoldStop::MaxBulge,
                });
            }
            // The next step: the bulge grows by at most `bulge_step` and the remaining
            // gap shrinks by at most a fifth.
            if let Some((_, _, pp)) = prev.as_ref() {
                let grew = (point.bulge_height - pp.bulge_height).max(1e-12);
                let remaining = (1.0 - point.bulge_height).max(1e-12);
                let limit = (s.bulge_step / grew).min(0.2 * remaining / grew);
                ratio = (ratio * limit.clamp(0.25, 2.0)).min(s.max_ratio);
            }
            let step = dp * ratio;
            guess_p = conv
                .pressure
                .iter()
                .zip(&conv.tangent.0)
                .map(|(p, t)| p + step * t)
                .collect();
            guess_flux = conv.flux + step * conv.tangent.1;
            if let Some((pdp, pc, _)) = prev.take() {
                earlier.push((pdp, pc.pressure, pc.flux));
            }
            prev = Some((dp, conv, point));
            dp += step;
        }
    }

    /// False position on `dLambda/d(dp)` between `lo` (rising) and `hi` (falling), both
    /// `(inlet pressure, converged point)`.
    fn refine_fold(
        &self,
        earlier: &[(f64, Vec<f64>, f64)],
        lo: (f64, &Converged),
        hi: (f64, &Converged),
        iterations: &mut usize,
    ) -> Result<Converged, SolverError> {
        // The continuation's tangents are predictors; the bracket's ends get exact ones.
        // Where the lower end's exact slope is not rising, the fold lies before it: the
        // bracket moves back through the earlier points until it rises.
        let exact =
            |dp: f64, p: &[f64], flux: f64| self.solve_at_pressure(dp, p.to_vec(), flux, true);
        let (mut b_dp, mut b) = (hi.0, exact(hi.0, &hi.1.pressure, hi.1.flux)?);
        let (mut a_dp, mut a) = (lo.0, exact(lo.0, &lo.1.pressure, lo.1.flux)?);
        let mut back = earlier.iter().rev();
        while a.tangent.1 <= 0.0 {
            let Some((dp, p, flux)) = back.next() else {
                break;
            };
            (b_dp, b) = (a_dp, a);
            (a_dp, a) = (*dp, exact(*dp, p, *flux)?);
        }
        if !(a.tangent.1 > 0.0 && b.tangent.1 <= 0.0) {
            return Err(SolverError::NewtonFailed {
                context: format!(
                    "for the channel's fold between inlet pressures {a_dp:.4} and {b_dp:.4}: the exact slopes {:.3e}, {:.3e} do not bracket it",
                    a.tangent.1, b.tangent.1
                ),
                residual: 0.0,
                iterations: 0,
            });
        }
        let mut side = 0i32;
        for _ in 0..60 {
            let (mut fa, mut fb) = (a.tangent.1, b.tangent.1);
            if side == -1 {
                fa *= 0.5;
            } else if side == 1 {
                fb *= 0.5;
            }
            let m_dp = (a_dp * fb - b_dp * fa) / (fb - fa);
            let t = (m_dp - a_dp) / (b_dp - a_dp);
            let guess_p: Vec<f64> = a
                .pressure
                .iter()
                .zip(&b.pressure)
                .map(|(x, y)| x + t * (y - x))
                .collect();
            let guess_flux = a.flux + t * (b.flux - a.flux);
            let m = self.solve_at_pressure(m_dp, guess_p, guess_flux, true)?;
            *iterations += m.iterations;
            if m.tangent.1 > 0.0 {
                a_dp = m_dp;
                a = m;
                side = 1;
            } else {
                b_dp = m_dp;
                b = m;
                side = -1;
            }
            if (b_dp - a_dp) < self.settings.fold_tolerance * b_dp {
                break;
            }
        }
        Ok(if a.flux >= b.flux { a } else { b })
    }
}

fn min_of(v: &[f64]) -> f64 {
    v.iter().fold(f64::INFINITY, |m, x| m.min(*x))
}

fn closed(context: &str, min_gap: f64) -> SolverError {
    SolverError::GapClosed {
        context: context.to_string(),
        min_gap,
    }
}
