//! Lubrication flow in the gap and the load it puts on the slab surface.
//!
//! Owns the map from the surface deflection `w` (piecewise quadratic on the surface nodes)
//! to the consistent nodal load `f_i = int_0^S P phi_i m ds`, for the steady pressure
//! `dP/ds = -F omega(s) / g^3`, `P(S) = 0`, with gap `g = 1 + w` (units of `b`),
//! `omega = 1/r`, `m = r` for the radial source and `omega = m = 1` for the 2D layer.
//! The log singularity of `P` at the axis is removed by integrating by parts:
//!
//! ```text
//!   f_i = F int_0^S omega(s) g(s)^-3 Phi_i(s) ds,   Phi_i(s) = int_0^s phi_i(t) m(t) dt,
//! ```
//!
//! `Phi_i` is regular at `s = 0` and constant (`= M_i`) beyond the support of `phi_i`, so
//! `f = F h(w)` with `h` evaluated in `O(n)` and its Jacobian `dh/dw` in `O(n^2)`, both by
//! an `n_q`-point Gauss rule per surface element.

use crate::elastic::quadratic_basis;
use crate::mesh::Geometry;
use crate::quadrature::GaussRule;
use faer::Mat;

/// Gauss points per surface element for the load integrals (the integrand `g^-3` is
/// sharp under the bulge).
const SURFACE_POINTS: usize = 8;

/// The piecewise-quadratic surface deflection `w` at a point of surface element `e` whose
/// quadratic basis values there are `b` (the one place the surface is interpolated).
#[inline]
pub(crate) fn deflection_on_element(w: &[f64], e: usize, b: &[f64; 3]) -> f64 {
    w[2 * e] * b[0] + w[2 * e + 1] * b[1] + w[2 * e + 2] * b[2]
}

/// The gap `g = 1 + w` there (written out, not as `1 + deflection_on_element`, to keep
/// the rounding of every earlier result).
#[inline]
pub(crate) fn gap_on_element(w: &[f64], e: usize, b: &[f64; 3]) -> f64 {
    1.0 + w[2 * e] * b[0] + w[2 * e + 1] * b[1] + w[2 * e + 2] * b[2]
}

/// Precomputed surface quadrature for the lubrication load.
#[derive(Debug, Clone)]
pub(crate) struct SurfaceCoupling {
    nodes: Vec<f64>,
    /// Per element, per point: `W_q * omega(s_q)` (weight, element length and flux weight).
    weight: Vec<Vec<f64>>,
    /// Basis values `phi_a(t_q)` per point.
    basis: Vec<[f64; 3]>,
    /// Per element, per point, per local node: `Phi` restricted to this element,
    /// including the left-neighbour part for the element's first vertex.
    partial: Vec<Vec<[f64; 3]>>,
    /// `M_i = int phi_i m ds`, the full moment of each node's basis function.
    moment: Vec<f64>,
}

impl SurfaceCoupling {
    /// Builds the quadrature for the surface nodes `nodes` (Q2: vertices and midpoints).
    pub(crate) fn new(geometry: Geometry, nodes: &[f64]) -> Self {
        let n_el = (nodes.len() - 1) / 2;
        let rule = GaussRule::new(SURFACE_POINTS);
        let sub = GaussRule::new(4); // exact for the degree-3 integrands phi_a * m
        let basis: Vec<[f64; 3]> = rule.points.iter().map(|t| quadratic_basis(*t)).collect();
        let mut weight = Vec::with_capacity(n_el);
        let mut partial = Vec::with_capacity(n_el);
        let mut moment = vec![0.0; nodes.len()];
        let mut left_part = 0.0; // moment of the current first vertex from the element before
        for e in 0..n_el {
            let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
            let h = s1 - s0;
            // int_{s0}^{s0 + h t} phi_a m ds, by a Gauss rule on [0, t].
            let moments_to = |t: f64| -> [f64; 3] {
                let mut out = [0.0; 3];
                for (u, wu) in sub.points.iter().zip(&sub.weights) {
                    let tt = t * u;
                    let b = quadratic_basis(tt);
                    let m = geometry.measure(s0 + h * tt);
                    for a in 0..3 {
                        out[a] += wu * t * h * b[a] * m;
                    }
                }
                out
            };
            let whole = moments_to(1.0);
            for a in 0..3 {
                moment[2 * e + a] += whole[a];
            }
            weight.push(
                rule.points
                    .iter()
                    .zip(&rule.weights)
                    .map(|(t, w)| w * h * geometry.flux_weight(s0 + h * t))
                    .collect(),
            );
            partial.push(
                rule.points
                    .iter()
                    .map(|t| {
                        let mut m = moments_to(*t);
                        m[0] += left_part;
                        m
                    })
                    .collect(),
            );
            left_part = whole[2];
        }
        Self {
            nodes: nodes.to_vec(),
            weight,
            basis,
            partial,
            moment,
        }
    }

    pub(crate) fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    fn n_elements(&self) -> usize {
        self.weight.len()
    }

    /// Gap `g = 1 + w` at point `q` of element `e`.
    #[inline]
    fn gap_at(&self, w: &[f64], e: usize, q: usize) -> f64 {
        gap_on_element(w, e, &self.basis[q])
    }

    /// Smallest gap over the quadrature points (`<= 0` means the surface touches the roof).
    pub(crate) fn min_gap_at_points(&self, w: &[f64]) -> f64 {
        let mut g_min = f64::INFINITY;
        for e in 0..self.n_elements() {
            for q in 0..self.basis.len() {
                g_min = g_min.min(self.gap_at(w, e, q));
            }
        }
        g_min
    }

    /// Load per unit flux, `h_i(w) = int omega g^-3 Phi_i ds` (so `f = F h`).
    /// Returns `None` if the gap is not positive at some quadrature point.
    pub(crate) fn load_per_flux(&self, w: &[f64]) -> Option<Vec<f64>> {
        let n_el = self.n_elements();
        let mut h = vec![0.0; self.nodes.len()];
        // Element integrals of omega g^-3, then tail sums.
        let mut elem = vec![0.0; n_el];
        for e in 0..n_el {
            for q in 0..self.basis.len() {
                let g = self.gap_at(w, e, q);
                if g.is_nan() || g <= 0.0 {
                    return None;
                }
                let c = self.weight[e][q] / (g * g * g);
                elem[e] += c;
                for a in 0..3 {
                    h[2 * e + a] += c * self.partial[e][q][a];
                }
            }
        }
        self.add_moment_times_tail(&elem, &mut h);
        Some(h)
    }

    /// [`add_moment_times_tail`] with this coupling's moments.
    fn add_moment_times_tail(&self, per_element: &[f64], out: &mut [f64]) {
        add_moment_times_tail(&self.moment, per_element, out);
    }

    /// The pieces of `H = dh/dw` that element `e` contributes: `T_a = -3 int_e omega g^-4
    /// phi_a` (multiplying `moment[i]` in the rows `i < 2e`) and its 3 x 3 block
    /// `block[b][a]` (row `2e + b`, column `2e + a`).
    fn element_jacobian(&self, w: &[f64], e: usize) -> ([f64; 3], [[f64; 3]; 3]) {
        let mut total = [0.0; 3];
        let mut block = [[0.0; 3]; 3];
        for q in 0..self.basis.len() {
            let g = self.gap_at(w, e, q);
            let c = -3.0 * self.weight[e][q] / (g * g * g * g);
            for a in 0..3 {
                let d = c * self.basis[q][a];
                total[a] += d;
                for (b, row) in block.iter_mut().enumerate() {
                    row[a] += d * self.partial[e][q][b];
                }
            }
        }
        (total, block)
    }

    /// (The dense reference the structured products are tested against.)
    #[cfg(test)]
    pub(crate) fn load_jacobian(&self, w: &[f64]) -> Mat<f64> {
        let n = self.nodes.len();
        let mut jac = Mat::<f64>::zeros(n, n);
        for e in 0..self.n_elements() {
            let (total, block) = self.element_jacobian(w, e);
            for a in 0..3 {
                let j = 2 * e + a;
                for (b, row) in block.iter().enumerate() {
                    jac[(2 * e + b, j)] += row[a];
                }
                for i in 0..2 * e {
                    jac[(i, j)] += self.moment[i] * total[a];
                }
            }
        }
        jac
    }

    /// `H v` (`H = dh/dw`) in `O(n)`, from the same structure as
    /// [`add_compliance_times_load_jacobian`](Self::add_compliance_times_load_jacobian): each
    /// element's 3 x 3 block, plus `moment[i]` times the sum of `T_j v_j` over the columns
    /// `j` of the elements beyond node `i`.
    pub(crate) fn load_jacobian_times(&self, w: &[f64], v: &[f64]) -> Vec<f64> {
        let n_el = self.n_elements();
        let mut out = vec![0.0; self.nodes.len()];
        let mut tv = vec![0.0; n_el];
        for e in 0..n_el {
            let (total, block) = self.element_jacobian(w, e);
            let ve = [v[2 * e], v[2 * e + 1], v[2 * e + 2]];
            tv[e] = (0..3).map(|a| total[a] * ve[a]).sum();
            for (b, row) in block.iter().enumerate() {
                out[2 * e + b] += (0..3).map(|a| row[a] * ve[a]).sum::<f64>();
            }
        }
        self.add_moment_times_tail(&tv, &mut out);
        out
    }

    /// `K H` as a new matrix (the tests' view of
    /// [`add_compliance_times_load_jacobian`](Self::add_compliance_times_load_jacobian)).
    #[cfg(test)]
    pub(crate) fn compliance_times_load_jacobian(&self, k: &Mat<f64>, w: &[f64]) -> Mat<f64> {
        let n = self.nodes.len();
        let mut out = Mat::<f64>::zeros(n, n);
        self.add_compliance_times_load_jacobian(k, w, 1.0, out.as_mut());
        out
    }

    /// `out += scale K H` for a dense `n x n` matrix `k` (the surface compliance),
    /// `H = dh/dw`, in `O(n^2)` instead of the `O(n^3)` product: `H` is each element's
    /// 3 x 3 block (rows and columns of its nodes) plus, in column `j` of element `e`,
    /// `moment[i] * T_j` for every `i < 2e` (`T_j = -3 int_e omega g^-4 phi_j`), so
    /// `(K H)[:, j]` is `k`'s three columns of the element times the block plus `T_j` times
    /// the prefix sum `S[:, 2e] = sum_{i < 2e} k[:, i] moment[i]`. Written into the first
    /// `n` rows and columns of `out` with `O(n)` scratch: the prefix sum is carried along
    /// the elements, which come in order.
    pub(crate) fn add_compliance_times_load_jacobian(
        &self,
        k: &Mat<f64>,
        w: &[f64],
        scale: f64,
        mut out: faer::MatMut<'_, f64>,
    ) {
        let n = self.nodes.len();
        // prefix = sum_{i < 2e} k[:, i] moment[i] for the element e being processed.
        let mut prefix = vec![0.0; n];
        for e in 0..self.n_elements() {
            if e > 0 {
                for m in [2 * e - 2, 2 * e - 1] {
                    let (km, c) = (k.col_as_slice(m), self.moment[m]);
                    for (p, v) in prefix.iter_mut().zip(km) {
                        *p += v * c;
                    }
                }
            }
            let (total, block) = self.element_jacobian(w, e);
            let (k0, k1, k2) = (
                k.col_as_slice(2 * e),
                k.col_as_slice(2 * e + 1),
                k.col_as_slice(2 * e + 2),
            );
            for a in 0..3 {
                let (b0, b1, b2, t) = (
                    scale * block[0][a],
                    scale * block[1][a],
                    scale * block[2][a],
                    scale * total[a],
                );
                let j = 2 * e + a;
                for r in 0..n {
                    out[(r, j)] += k0[r] * b0 + k1[r] * b1 + k2[r] * b2 + prefix[r] * t;
                }
            }
        }
    }
}

/// `out[i] += moment[i] * sum_{e > i/2} per_element[e]`: what the elements entirely beyond
/// the support of node `i` contribute (the pressure they carry acts on it as a constant),
/// for the steady load and its Jacobian and for the time-dependent load `Phi^T v`.
pub(crate) fn add_moment_times_tail(moment: &[f64], per_element: &[f64], out: &mut [f64]) {
    let n_el = per_element.len();
    let mut tail = vec![0.0; n_el + 1];
    for e in (0..n_el).rev() {
        tail[e] = tail[e + 1] + per_element[e];
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o += moment[i] * tail[(i / 2 + 1).min(n_el)];
    }
}

/// The surface quadrature spelled out point by point, for the time-dependent problem:
/// `f_i = sum_p W_p q_p g_p^-3 Phi_i(s_p)` with `q_p` the local flux.
#[derive(Debug, Clone)]
pub(crate) struct PointQuadrature {
    /// Position `s_p` of each point.
    pub position: Vec<f64>,
    /// `W_p`: Gauss weight times element length times the flux weight `omega(s_p)`.
    pub weight: Vec<f64>,
    /// Element of each point (its nodes are `2e, 2e + 1, 2e + 2`).
    pub element: Vec<usize>,
    /// The three basis values at each point.
    pub basis: Vec<[f64; 3]>,
    /// `Phi_j(s_p) = int_0^{s_p} phi_j m ds` at the three nodes of the point's own element
    /// (`j = 2e + a`): the partial moments. The rest of `Phi_j(s_p)` is the whole moment
    /// `M_j` for the nodes before the element and zero beyond it (see
    /// [`PointQuadrature::cumulative`]).
    pub partial: Vec<[f64; 3]>,
    /// `M_j = Phi_j(S)`, the moment of each basis function.
    pub moment: Vec<f64>,
}

impl SurfaceCoupling {
    /// The quadrature behind [`load_per_flux`](Self::load_per_flux), point by point.
    pub(crate) fn point_quadrature(&self) -> PointQuadrature {
        let n_el = self.n_elements();
        let nq = self.basis.len();
        let rule = GaussRule::new(SURFACE_POINTS);
        let mut q = PointQuadrature {
            position: Vec::with_capacity(n_el * nq),
            weight: Vec::with_capacity(n_el * nq),
            element: Vec::with_capacity(n_el * nq),
            basis: Vec::with_capacity(n_el * nq),
            partial: Vec::with_capacity(n_el * nq),
            moment: self.moment.clone(),
        };
        for e in 0..n_el {
            let (s0, s1) = (self.nodes[2 * e], self.nodes[2 * e + 2]);
            for k in 0..nq {
                q.position.push(s0 + (s1 - s0) * rule.points[k]);
                q.weight.push(self.weight[e][k]);
                q.element.push(e);
                q.basis.push(self.basis[k]);
                q.partial.push(self.partial[e][k]);
            }
        }
        q
    }
}

#[cfg(test)]
impl PointQuadrature {
    /// `Phi_j(s_p)` as a dense `n_points x n_nodes` matrix: the whole moments of the
    /// nodes before each point's element, the partial ones at its own nodes, zero beyond.
    pub(crate) fn cumulative(&self) -> Mat<f64> {
        let n = self.moment.len();
        let mut phi = Mat::zeros(self.position.len(), n);
        for (p, &e) in self.element.iter().enumerate() {
            for j in 0..2 * e {
                phi[(p, j)] = self.moment[j];
            }
            for a in 0..3 {
                phi[(p, 2 * e + a)] = self.partial[p][a];
            }
        }
        phi
    }
}

/// Value and position of the minimum of the piecewise-quadratic deflection `w` on `nodes`
/// (the bulge: `beta = -min w`, `r_bulge`).
pub(crate) fn deflection_minimum(nodes: &[f64], w: &[f64]) -> (f64, f64) {
    let mut best = (w[0], nodes[0]);
    for e in 0..(nodes.len() - 1) / 2 {
        let (w0, w1, w2) = (w[2 * e], w[2 * e + 1], w[2 * e + 2]);
        let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
        let mut consider = |t: f64| {
            let b = quadratic_basis(t);
            let v = w0 * b[0] + w1 * b[1] + w2 * b[2];
            if v < best.0 {
                best = (v, s0 + (s1 - s0) * t);
            }
        };
        consider(0.0);
        consider(1.0);
        let curvature = w0 - 2.0 * w1 + w2;
        if curvature > 0.0 {
            let t = (3.0 * w0 - 4.0 * w1 + w2) / (4.0 * curvature);
            if (0.0..=1.0).contains(&t) {
                consider(t);
            }
        }
    }
    best
}

/// `int_0^S w m ds` for the piecewise-quadratic `w` (exact: Gauss on each element).
pub(crate) fn deflection_volume(geometry: &Geometry, nodes: &[f64], w: &[f64]) -> f64 {
    let rule = GaussRule::new(3);
    let mut v = 0.0;
    for e in 0..(nodes.len() - 1) / 2 {
        let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
        for (t, wt) in rule.points.iter().zip(&rule.weights) {
            let b = quadratic_basis(*t);
            let val = deflection_on_element(w, e, &b);
            v += wt * (s1 - s0) * val * geometry.measure(s0 + (s1 - s0) * t);
        }
    }
    v
}

/// The steady pressure drop per unit flux from radius `from` to the rim, `P(from)/F =
/// int_from^S omega g^-3 ds` (units of `G b/d` per unit `F`), for the piecewise-quadratic
/// `w` on `nodes`. `None` where the gap has closed or `from` is outside `[0, S)` (at the
/// axis the radial integral diverges: `from > 0` there).
pub(crate) fn pressure_drop_per_flux(
    geometry: &Geometry,
    nodes: &[f64],
    w: &[f64],
    from: f64,
) -> Option<f64> {
    let length = *nodes.last()?;
    let inside = if geometry.is_axisymmetric() {
        from > 0.0
    } else {
        from >= 0.0
    };
    if !(inside && from < length) {
        return None;
    }
    gap_integral(geometry, nodes, w, from, length)
}

/// `int_a^b omega g^-3 ds` (signed: negative for `b < a`) for the piecewise-quadratic `w`
/// on `nodes`: the load's Gauss rule on the part of each element inside the interval.
/// `None` where the gap has closed there.
pub(crate) fn gap_integral(
    geometry: &Geometry,
    nodes: &[f64],
    w: &[f64],
    a: f64,
    b: f64,
) -> Option<f64> {
    if b < a {
        return gap_integral(geometry, nodes, w, b, a).map(|v| -v);
    }
    let rule = GaussRule::new(SURFACE_POINTS);
    let mut total = 0.0;
    for e in 0..(nodes.len() - 1) / 2 {
        let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
        if s1 <= a || s0 >= b {
            continue;
        }
        // The part of the element inside [a, b], as a reference interval [t0, t1].
        let t0 = ((a - s0) / (s1 - s0)).max(0.0);
        let t1 = ((b - s0) / (s1 - s0)).min(1.0);
        for (u, wt) in rule.points.iter().zip(&rule.weights) {
            let t = t0 + (t1 - t0) * u;
            let g = gap_on_element(w, e, &quadratic_basis(t));
            if g.is_nan() || g <= 0.0 {
                return None;
            }
            let s = s0 + (s1 - s0) * t;
            total += wt * (t1 - t0) * (s1 - s0) * geometry.flux_weight(s) / (g * g * g);
        }
    }
    Some(total)
}
