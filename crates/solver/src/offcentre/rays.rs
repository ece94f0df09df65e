//! Lubrication on the disc with an off-centre inlet, discretised along rays:
//! owns the pressure and radial flux of every ray for a given gap, the load they put on
//! the slab surface, and the derivatives of both in the gap.
//!
//! The disc `r < A` is cut into `N` rays `theta_j = j pi/(N - 1)` on the half disc (the
//! inlet lies on `theta = 0` or `pi`, so everything is even in `theta`), each the middle
//! of a wedge of width `c_j` (`pi/(N - 1)`, half that at the two ends). On ray `j`, with
//! `Q_j = -r g^3 dP/dr` the radial flux per radian and `J` the angular flux per unit
//! radius between neighbouring wedges,
//!
//! ```text
//!   dP_j/dr = -Q_j / (r g_j^3),                         P_j(A) = 0,
//!   c_j dQ_j/dr = -(J_{j+1/2} - J_{j-1/2}),   J_{j+1/2} = -G_{j+1/2} (P_{j+1} - P_j)/(r dtheta),
//! ```
//!
//! `G_{j+1/2} = (g_j^3 + g_{j+1}^3)/2`. Both are integrated over each interval between
//! neighbouring surface nodes with `P_j` and `Q_j` the slab's piecewise-quadratic
//! interpolants (one equation each per interval and ray); the pressure at the axis is one
//! unknown shared by every ray, and the net flux out of the axis is the source there (all
//! of it for the central inlet, none otherwise). The inlet at `(e, 0)` is a point source
//! in the end wedge: `Q_0` jumps by `pi/c_0` per unit `F` at `r = e` (the half disc
//! carries `pi F`), written as the known `jump H(r - e)` added to the interpolated part,
//! and integrated exactly across `e`.
//!
//! The load is the axisymmetric coupling's, ray by ray: `f_i = int Q_j g_j^-3 Phi_i dr/r`
//! (the pressure integrated by parts, [`crate::lubrication`]), on the same quadrature
//! points. For an axisymmetric gap and the central inlet, `Q_j = F` solves the equations
//! exactly and the load is the axisymmetric one (the check that `eps = 0` reproduces the
//! axisymmetric fold through this code).

use super::dual::{Dual, Num};
use crate::elastic::quadratic_basis;
use crate::error::SolverError;
use crate::lubrication::PointQuadrature;
use crate::quadrature::GaussRule;
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use std::f64::consts::PI;

mod inlet;
pub(crate) use inlet::Inlet;
pub use inlet::InletShape;
use inlet::Source;

/// Gauss points on each interval between neighbouring nodes.
const INTERVAL_POINTS: usize = 8;

/// The ray discretisation of the Reynolds equation on the slab's surface nodes: the grid
/// and its equations ([`RayGrid`]) with their sparsity, computed once.
pub(crate) struct Rays {
    grid: RayGrid,
    pattern: Pattern,
}

impl std::ops::Deref for Rays {
    type Target = RayGrid;
    fn deref(&self) -> &RayGrid {
        &self.grid
    }
}

/// The rays, the inlet and the quadratures: what the equations are written on.
pub(crate) struct RayGrid {
    nodes: Vec<f64>,
    angles: Vec<f64>,
    widths: Vec<f64>,
    spacing: f64,
    inlet: Inlet,
    interval: GaussRule,
    moment_rule: GaussRule,
    load: PointQuadrature,
    /// Per element, the first point of the load quadrature (points of element `e` are
    /// `first[e]..first[e + 1]`).
    first: Vec<usize>,
}

/// The sparsity of the ray system, shared by every gap.
struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    order: Argsort<usize>,
    lu: SymbolicLu<usize>,
    entries: usize,
}

/// The pressures and fluxes of every ray, with the factorised system that gave them.
pub(crate) struct Flow {
    pub(crate) unknowns: Vec<f64>,
    pub(crate) lu: Lu<usize, f64>,
}

impl Rays {
    /// Rays for the surface `nodes` (Q2: vertices and midpoints), `rays >= 2`, the inlet
    /// at signed radius `offset` on `theta = 0` (`offset < 0`: on `theta = pi`) with its
    /// flux spread as `shape` (its radius below the offset's size, the inlet inside the
    /// rim), and `load` the surface coupling's quadrature.
    pub(crate) fn with_inlet(
        nodes: &[f64],
        rays: usize,
        offset: f64,
        shape: InletShape,
        load: PointQuadrature,
    ) -> Result<Self, SolverError> {
        let rim = nodes.last().copied().unwrap_or(0.0);
        let a = shape.radius();
        if !(a.is_finite() && a >= 0.0 && (a == 0.0 || a < offset.abs()) && offset.abs() + a < rim)
        {
            return Err(SolverError::InvalidParameter {
                name: "inlet-radius",
                value: a,
                accepted: format!(
                    "an inlet radius below the offset ({:.4}) and inside the rim (slab depths)",
                    offset.abs()
                ),
            });
        }
        let spacing = PI / (rays - 1) as f64;
        let angles = (0..rays).map(|j| j as f64 * spacing).collect();
        let widths = (0..rays)
            .map(|j| {
                if j == 0 || j == rays - 1 {
                    0.5 * spacing
                } else {
                    spacing
                }
            })
            .collect();
        let inlet = if offset == 0.0 {
            Inlet::Axis
        } else if offset > 0.0 {
            Inlet::Ray {
                ray: 0,
                radius: offset,
                shape,
            }
        } else {
            Inlet::Ray {
                ray: rays - 1,
                radius: -offset,
                shape,
            }
        };
        let n_el = (nodes.len() - 1) / 2;
        let mut first = vec![0; n_el + 1];
        for &e in &load.element {
            first[e + 1] += 1;
        }
        for e in 0..n_el {
            first[e + 1] += first[e];
        }
        let grid = RayGrid {
            nodes: nodes.to_vec(),
            angles,
            widths,
            spacing,
            inlet,
            interval: GaussRule::new(INTERVAL_POINTS),
            moment_rule: GaussRule::new(4),
            load,
            first,
        };
        let pattern = grid.pattern()?;
        Ok(Self { grid, pattern })
    }

    /// Pressures and fluxes at unit `F` for the gap `gap` (`n_nodes x n_rays`,
    /// node-major, every value positive).
    pub(crate) fn flow(&self, gap: &[f64]) -> Result<Flow, SolverError> {
        let size = self.n_unknowns();
        let fail = |e: String| SolverError::Factorisation(format!("ray lubrication: {e}"));
        let mut values = Vec::with_capacity(self.pattern.entries);
        let rhs = self.system(gap, |_, _, v| values.push(v));
        let matrix = SparseColMat::new_from_argsort(
            self.pattern.symbolic.clone(),
            &self.pattern.order,
            &values,
        )
        .map_err(|e| fail(format!("{e:?}")))?;
        let lu = Lu::try_new_with_symbolic(self.pattern.lu.clone(), matrix.as_ref())
            .map_err(|e| fail(format!("{e:?}")))?;
        let x = lu.solve(Mat::from_fn(size, 1, |i, _| rhs[i]));
        let unknowns: Vec<f64> = (0..size).map(|i| x[(i, 0)]).collect();
        if unknowns.iter().any(|v| !v.is_finite()) {
            return Err(fail("the pressure is not finite".into()));
        }
        Ok(Flow { unknowns, lu })
    }
}

impl RayGrid {
    #[cfg(test)]
    pub(crate) fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    pub(crate) fn n_rays(&self) -> usize {
        self.angles.len()
    }

    pub(crate) fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Trapezoidal weights `c_j` of the rays (they sum to `pi`).
    pub(crate) fn widths(&self) -> &[f64] {
        &self.widths
    }

    fn n_elements(&self) -> usize {
        (self.nodes.len() - 1) / 2
    }

    /// Index of `P(k, j)` (`None` at the rim, where `P = 0`; the axis is one unknown).
    fn pressure(&self, k: usize, j: usize) -> Option<usize> {
        let n = self.nodes.len();
        if k == 0 {
            Some(0)
        } else if k == n - 1 {
            None
        } else {
            Some(1 + (k - 1) * self.n_rays() + j)
        }
    }

    /// Index of `Q(k, j)`.
    fn flux(&self, k: usize, j: usize) -> usize {
        1 + (self.nodes.len() - 2) * self.n_rays() + k * self.n_rays() + j
    }

    pub(crate) fn n_unknowns(&self) -> usize {
        1 + (2 * self.nodes.len() - 2) * self.n_rays()
    }

    /// The equations of element `e` (its two intervals, every ray): `emit(row, Some(col),
    /// a)` for a coefficient, `emit(row, None, b)` for a right-hand side, with `gap(k, j)`
    /// the gap at node `k` of ray `j`.
    fn element_equations<T: Num>(
        &self,
        e: usize,
        gap: &impl Fn(usize, usize) -> T,
        emit: &mut impl FnMut(usize, Option<usize>, T),
    ) {
        let nr = self.n_rays();
        let n = self.nodes.len();
        let (s0, s2) = (self.nodes[2 * e], self.nodes[2 * e + 2]);
        let h = s2 - s0;
        let gap_at = |j: usize, b: &[f64; 3]| {
            gap(2 * e, j) * b[0] + gap(2 * e + 1, j) * b[1] + gap(2 * e + 2, j) * b[2]
        };
        // On the inlet's ray the pressure has a kink where the source enters (its slope
        // `-Q/(r g^3)` jumps with `Q`), which the quadratic interpolant of the element's
        // nodal pressures misses: at the angular fluxes' points it is corrected by the
        // jump's own pressure `K(r) = -jump int_{s0}^r phi g^-3 ds/s` less its quadratic
        // interpolant (zero at the nodes; without it the cutoff wobbles by 1e-3 with where
        // the inlet falls in its element at small A).
        let kink: Option<(usize, Source, [T; 3])> = (0..nr).find_map(|j| {
            let source = self.jump(j)?;
            if !(s0 < source.to && source.from < s2) {
                return None;
            }
            let nodal = [s0, self.nodes[2 * e + 1], s2]
                .map(|r| self.jump_pressure(&source, s0, r, h, &|b| gap_at(j, b)));
            Some((j, source, nodal))
        });
        let kink_at = |j: usize, s: f64, b: &[f64; 3]| -> Option<T> {
            let (ray, source, nodal) = kink.as_ref().filter(|k| k.0 == j)?;
            let exact = self.jump_pressure(source, s0, s, h, &|bb| gap_at(*ray, bb));
            Some(exact - (nodal[0] * b[0] + nodal[1] * b[1] + nodal[2] * b[2]))
        };
        for half in 0..2 {
            let k = 2 * e + half;
            let radial_row = k * nr;
            let mass_row = (n - 1) * nr + k * nr;
            for j in 0..nr {
                let row = radial_row + j;
                if let Some(c) = self.pressure(k, j) {
                    emit(row, Some(c), T::c(1.0));
                }
                if let Some(c) = self.pressure(k + 1, j) {
                    emit(row, Some(c), T::c(-1.0));
                }
                let row_m = mass_row + j;
                emit(row_m, Some(self.flux(k + 1, j)), T::c(self.widths[j]));
                emit(row_m, Some(self.flux(k, j)), T::c(-self.widths[j]));
            }
            for (t, dt) in self.interval_points(half, s0, h) {
                let s = s0 + h * t;
                let b = quadratic_basis(t);
                let weight = h * dt / s;
                let cubes: Vec<T> = (0..nr)
                    .map(|j| {
                        let g = gap_at(j, &b);
                        g * g * g
                    })
                    .collect();
                for j in 0..nr {
                    let inv = T::c(weight) / cubes[j];
                    for a in 0..3 {
                        emit(
                            radial_row + j,
                            Some(self.flux(2 * e + a, j)),
                            T::c(-b[a]) * inv,
                        );
                    }
                    // Angular flux to the next ray: +int J_{j+1/2} in row j, - in j + 1.
                    if j + 1 < nr {
                        let conductance =
                            (cubes[j] + cubes[j + 1]) * T::c(0.5 * weight / self.spacing);
                        for a in 0..3 {
                            let Some(pa_next) = self.pressure(2 * e + a, j + 1) else {
                                continue;
                            };
                            let pa = self.pressure(2 * e + a, j).unwrap_or(pa_next);
                            let c = conductance * T::c(b[a]);
                            // int J = -c (P_{j+1} - P_j)
                            emit(mass_row + j, Some(pa_next), T::c(0.0) - c);
                            emit(mass_row + j, Some(pa), c);
                            emit(mass_row + j + 1, Some(pa_next), c);
                            emit(mass_row + j + 1, Some(pa), T::c(0.0) - c);
                        }
                        // The kink's part of `P_{j+1} - P_j`, known: on the right.
                        let (kj, kn) = (kink_at(j, s, &b), kink_at(j + 1, s, &b));
                        if kj.is_some() || kn.is_some() {
                            let zero = T::c(0.0);
                            let d = kn.unwrap_or(zero) - kj.unwrap_or(zero);
                            emit(mass_row + j, None, conductance * d);
                            emit(mass_row + j + 1, None, zero - conductance * d);
                        }
                    }
                }
            }
            // The inlet's flux, integrated exactly across where it enters.
            for j in 0..nr {
                let Some(source) = self.jump(j) else {
                    continue;
                };
                let points = self.source_points(&source, self.nodes[k], self.nodes[k + 1]);
                if points.is_empty() {
                    continue;
                }
                let mut integral = T::c(0.0);
                for (s, w) in points {
                    let g = gap_at(j, &quadratic_basis((s - s0) / h));
                    integral = integral + T::c(w / s) / (g * g * g);
                }
                emit(radial_row + j, None, integral * T::c(source.jump));
            }
        }
    }

    /// The system for the gap `gap` (`n_nodes x n_rays`, node-major), at unit `F`:
    /// `entry(row, col, value)` in an order that does not depend on the gap, and the
    /// right-hand side.
    fn system(&self, gap: &[f64], mut entry: impl FnMut(usize, usize, f64)) -> Vec<f64> {
        let nr = self.n_rays();
        let size = self.n_unknowns();
        let mut rhs = vec![0.0; size];
        let g = |k: usize, j: usize| gap[k * nr + j];
        for e in 0..self.n_elements() {
            self.element_equations(e, &g, &mut |row, col, v: f64| match col {
                Some(c) => entry(row, c, v),
                None => rhs[row] += v,
            });
        }
        let axis = size - 1;
        for j in 0..nr {
            entry(axis, self.flux(0, j), self.widths[j]);
        }
        if self.inlet == Inlet::Axis {
            rhs[axis] = PI;
        }
        rhs
    }

    /// The system's sparsity, its value order and its symbolic LU (the same for every
    /// gap: computed once).
    fn pattern(&self) -> Result<Pattern, SolverError> {
        let size = self.n_unknowns();
        let mut pairs = Vec::new();
        let ones = vec![1.0; self.nodes.len() * self.n_rays()];
        self.system(&ones, |row, col, _| pairs.push(Pair { row, col }));
        let fail = |e: String| SolverError::Factorisation(format!("ray lubrication: {e}"));
        let (symbolic, order) = SymbolicSparseColMat::try_new_from_indices(size, size, &pairs)
            .map_err(|e| fail(format!("{e:?}")))?;
        let lu = SymbolicLu::try_new(symbolic.as_ref()).map_err(|e| fail(format!("{e:?}")))?;
        Ok(Pattern {
            symbolic,
            order,
            lu,
            entries: pairs.len(),
        })
    }

    /// The pressure at node `k` of ray `j` (unit `F`).
    #[cfg(test)]
    pub(crate) fn pressure_at(&self, flow: &Flow, k: usize, j: usize) -> f64 {
        self.pressure(k, j).map_or(0.0, |c| flow.unknowns[c])
    }

    /// The radial flux per radian through the rim on ray `j` (unit `F`).
    pub(crate) fn rim_flux(&self, flow: &Flow, j: usize) -> f64 {
        let k = self.nodes.len() - 1;
        flow.unknowns[self.flux(k, j)] + self.jump(j).map_or(0.0, |source| source.jump)
    }

    /// `int_{s0}^{s0 + h t} phi_a r dr` over element `e`, `a = 0, 1, 2`.
    fn element_moments(&self, e: usize, t: f64) -> [f64; 3] {
        let (s0, h) = (self.nodes[2 * e], self.nodes[2 * e + 2] - self.nodes[2 * e]);
        let mut out = [0.0; 3];
        for (u, wu) in self
            .moment_rule
            .points
            .iter()
            .zip(&self.moment_rule.weights)
        {
            let tt = t * u;
            let b = quadratic_basis(tt);
            for a in 0..3 {
                out[a] += wu * t * h * b[a] * (s0 + h * tt);
            }
        }
        out
    }

    /// The load per unit `F` on every ray (`n_nodes x n_rays`, node-major): `h_i = int
    /// Q_j g_j^-3 Phi_i dr/r`, over the elements `elements` only, with the flux `flux(k,
    /// j)` at the nodes (plus the inlet's jump when `with_jump`).
    fn load_generic<T: Num>(
        &self,
        gap: &impl Fn(usize, usize) -> T,
        flux: &impl Fn(usize, usize) -> T,
        elements: std::ops::Range<usize>,
        with_jump: bool,
    ) -> Vec<T> {
        let n = self.nodes.len();
        let nr = self.n_rays();
        let n_el = self.n_elements();
        let mut out = vec![T::c(0.0); n * nr];
        let q = &self.load;
        for j in 0..nr {
            let jump = if with_jump { self.jump(j) } else { None };
            let mut per_element = vec![T::c(0.0); n_el];
            for e in elements.clone() {
                let (s0, s2) = (self.nodes[2 * e], self.nodes[2 * e + 2]);
                let at = |b: &[f64; 3], f: &dyn Fn(usize, usize) -> T| {
                    f(2 * e, j) * b[0] + f(2 * e + 1, j) * b[1] + f(2 * e + 2, j) * b[2]
                };
                let uniform_jump = jump
                    .as_ref()
                    .map_or(0.0, |v| if s0 >= v.to { v.jump } else { 0.0 });
                for p in self.first[e]..self.first[e + 1] {
                    let b = &q.basis[p];
                    let g = at(b, gap);
                    let c = T::c(q.weight[p]) * (at(b, flux) + T::c(uniform_jump)) / (g * g * g);
                    per_element[e] = per_element[e] + c;
                    for a in 0..3 {
                        let i = 2 * e + a;
                        out[i * nr + j] = out[i * nr + j] + c * T::c(q.partial[p][a]);
                    }
                }
                // The source inside this element: from where it starts to the element's
                // end.
                if let Some(v) = &jump
                    && s0 < v.to
                    && v.from < s2
                {
                    let h = s2 - s0;
                    let left = q.moment[2 * e] - self.element_moments(e, 1.0)[0];
                    for (s, w) in self.source_points(v, s0, s2) {
                        let t = (s - s0) / h;
                        let b = quadratic_basis(t);
                        let g = at(&b, gap);
                        let c = T::c(v.jump * w / s) / (g * g * g);
                        per_element[e] = per_element[e] + c;
                        let mut partial = self.element_moments(e, t);
                        partial[0] += left;
                        for a in 0..3 {
                            let i = 2 * e + a;
                            out[i * nr + j] = out[i * nr + j] + c * T::c(partial[a]);
                        }
                    }
                }
            }
            // Elements wholly beyond a node's support act on it through its moment.
            let mut tail = T::c(0.0);
            let mut tails = vec![T::c(0.0); n_el + 1];
            for e in (0..n_el).rev() {
                tail = tail + per_element[e];
                tails[e] = tail;
            }
            for i in 0..n {
                let t = tails[(i / 2 + 1).min(n_el)];
                out[i * nr + j] = out[i * nr + j] + T::c(q.moment[i]) * t;
            }
        }
        out
    }

    /// The flux `Q(k, j)` of `unknowns` (without the inlet's jump).
    fn nodal_flux<'a>(&'a self, unknowns: &'a [f64]) -> impl Fn(usize, usize) -> f64 + 'a {
        move |k, j| unknowns[self.flux(k, j)]
    }

    /// The load per unit `F` on every ray for the gap `gap` and its flow.
    pub(crate) fn load(&self, gap: &[f64], flow: &Flow) -> Vec<f64> {
        let nr = self.n_rays();
        self.load_generic(
            &|k, j| gap[k * nr + j],
            &self.nodal_flux(&flow.unknowns),
            0..self.n_elements(),
            true,
        )
    }

    /// The elements whose gap node `k` moves.
    pub(crate) fn elements_of(&self, k: usize) -> std::ops::Range<usize> {
        (k / 2).saturating_sub(usize::from(k % 2 == 0))..(k / 2 + 1).min(self.n_elements())
    }

    pub(crate) fn all_elements(&self) -> std::ops::Range<usize> {
        0..self.n_elements()
    }

    /// Minus the change of the equations' residual at the fixed flow `x` when the gap
    /// moves by `dgap(k, j)` (nonzero only on `elements`): the right-hand side whose
    /// solution is the flow's change.
    pub(crate) fn equation_change(
        &self,
        gap: &[f64],
        x: &[f64],
        dgap: &impl Fn(usize, usize) -> f64,
        elements: std::ops::Range<usize>,
        change: &mut [f64],
    ) {
        let nr = self.n_rays();
        let dual_gap = |k: usize, j: usize| Dual {
            v: gap[k * nr + j],
            d: dgap(k, j),
        };
        for e in elements {
            self.element_equations(e, &dual_gap, &mut |row, col, v: Dual| match col {
                Some(c) => change[row] -= v.d * x[c],
                None => change[row] += v.d,
            });
        }
    }

    /// The load's change (every ray, node-major) when the gap moves by `dgap` (nonzero
    /// only on `elements`) and the flow by `dx`.
    pub(crate) fn load_change(
        &self,
        gap: &[f64],
        x: &[f64],
        dx: &[f64],
        dgap: &impl Fn(usize, usize) -> f64,
        elements: std::ops::Range<usize>,
    ) -> Vec<f64> {
        let nr = self.n_rays();
        let dual_gap = |k: usize, j: usize| Dual {
            v: gap[k * nr + j],
            d: dgap(k, j),
        };
        let fixed_flux = |k: usize, j: usize| Dual {
            v: x[self.flux(k, j)],
            d: 0.0,
        };
        let mut out: Vec<f64> = self
            .load_generic(&dual_gap, &fixed_flux, elements, true)
            .into_iter()
            .map(|v| v.d)
            .collect();
        let from_flow = self.load_generic(
            &|k, j| gap[k * nr + j],
            &self.nodal_flux(dx),
            self.all_elements(),
            false,
        );
        for (o, v) in out.iter_mut().zip(from_flow) {
            *o += v;
        }
        out
    }
}

impl Rays {
    /// The derivative of the load (every ray, node-major) when the gap moves by
    /// `dgap(k, j)` (nonzero only on `elements`), the flow adjusting to it.
    pub(crate) fn load_derivative(
        &self,
        gap: &[f64],
        flow: &Flow,
        dgap: &impl Fn(usize, usize) -> f64,
        elements: std::ops::Range<usize>,
    ) -> Vec<f64> {
        let x = &flow.unknowns;
        let mut change = vec![0.0; self.n_unknowns()];
        self.equation_change(gap, x, dgap, elements.clone(), &mut change);
        let dx = flow
            .lu
            .solve(Mat::from_fn(change.len(), 1, |i, _| change[i]));
        let dx: Vec<f64> = (0..change.len()).map(|i| dx[(i, 0)]).collect();
        self.load_change(gap, x, &dx, dgap, elements)
    }
}
