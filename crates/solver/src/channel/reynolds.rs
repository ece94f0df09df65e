//! The lubrication flow on the channel's surface: the Reynolds equation
//! `div (g^3 grad P) = 0` on the half channel `0 <= x <= L, 0 <= y <= W/2` in biquadratic
//! (Q2) finite elements on the slab's surface nodes, with the weak form
//!
//! ```text
//! int g^3 grad P . grad v dA = Lambda int_{x=0} v dy        (v = 0 at x = L)
//! ```
//!
//! (flux `Lambda` per unit width in at the inlet `x = 0`, `P = 0` at the outlet `x = L`,
//! no flux through the symmetry plane and the side wall). `g = 1 + w` is the gap, `w`
//! interpolated from its nodal values. Integrals by the 4x4 Gauss rule per element. It
//! also gives the consistent nodal loads `f_i = int P phi_i dA` (the surface mass
//! matrix) and the derivative of the discrete operator with respect to the nodal gap.

use faer::Mat;

use crate::elastic::{quadratic_basis, quadratic_basis_derivative};
use crate::mesh::quadratic_nodes;
use crate::quadrature::GaussRule;

/// The surface grid: Q2 nodes along x and y, numbered `j * nqx + i`.
#[derive(Debug, Clone)]
pub(crate) struct SurfaceGrid {
    pub(crate) x_vertices: Vec<f64>,
    pub(crate) y_vertices: Vec<f64>,
    pub(crate) xs: Vec<f64>,
    pub(crate) ys: Vec<f64>,
    rule: GaussRule,
}

/// One element's basis at one Gauss point: weight, values and x/y derivatives of its 9
/// nodes (local `3 b + a`).
struct Point {
    w: f64,
    phi: [f64; 9],
    dx: [f64; 9],
    dy: [f64; 9],
}

impl SurfaceGrid {
    pub(crate) fn new(x_vertices: Vec<f64>, y_vertices: Vec<f64>) -> Self {
        Self {
            xs: quadratic_nodes(&x_vertices),
            ys: quadratic_nodes(&y_vertices),
            x_vertices,
            y_vertices,
            rule: GaussRule::new(4),
        }
    }

    pub(crate) fn nqx(&self) -> usize {
        self.xs.len()
    }
    pub(crate) fn nqy(&self) -> usize {
        self.ys.len()
    }
    pub(crate) fn n_nodes(&self) -> usize {
        self.nqx() * self.nqy()
    }

    /// Pressure unknown of surface node `(i, j)` (`None` at the outlet, `P = 0`).
    #[inline]
    pub(crate) fn pressure_index(&self, i: usize, j: usize) -> Option<usize> {
        (i + 1 < self.nqx()).then(|| j * (self.nqx() - 1) + i)
    }

    pub(crate) fn n_pressures(&self) -> usize {
        (self.nqx() - 1) * self.nqy()
    }

    /// Surface node indices of element `(ex, ey)` in local order.
    fn element_nodes(&self, ex: usize, ey: usize) -> [(usize, usize); 9] {
        let mut out = [(0, 0); 9];
        for b in 0..3 {
            for a in 0..3 {
                out[3 * b + a] = (2 * ex + a, 2 * ey + b);
            }
        }
        out
    }

    fn points(&self, ex: usize, ey: usize) -> impl Iterator<Item = Point> + '_ {
        let hx = self.x_vertices[ex + 1] - self.x_vertices[ex];
        let hy = self.y_vertices[ey + 1] - self.y_vertices[ey];
        let n = self.rule.points.len();
        (0..n * n).map(move |q| {
            let (qx, qy) = (q % n, q / n);
            let (s, t) = (self.rule.points[qx], self.rule.points[qy]);
            let (bs, bt) = (quadratic_basis(s), quadratic_basis(t));
            let (ds, dt) = (quadratic_basis_derivative(s), quadratic_basis_derivative(t));
            let mut p = Point {
                w: self.rule.weights[qx] * self.rule.weights[qy] * hx * hy,
                phi: [0.0; 9],
                dx: [0.0; 9],
                dy: [0.0; 9],
            };
            for b in 0..3 {
                for a in 0..3 {
                    p.phi[3 * b + a] = bs[a] * bt[b];
                    p.dx[3 * b + a] = ds[a] * bt[b] / hx;
                    p.dy[3 * b + a] = bs[a] * dt[b] / hy;
                }
            }
            p
        })
    }

    fn elements(&self) -> impl Iterator<Item = (usize, usize)> {
        let (ex, ey) = (self.x_vertices.len() - 1, self.y_vertices.len() - 1);
        (0..ey).flat_map(move |j| (0..ex).map(move |i| (i, j)))
    }

    /// The inflow vector `b_i = int_{x=0} phi_i dy` (per unit `Lambda`).
    pub(crate) fn inflow(&self) -> Vec<f64> {
        let mut b = vec![0.0; self.n_pressures()];
        let rule = GaussRule::new(3);
        for ey in 0..self.y_vertices.len() - 1 {
            let hy = self.y_vertices[ey + 1] - self.y_vertices[ey];
            for (t, w) in rule.points.iter().zip(&rule.weights) {
                let bt = quadratic_basis(*t);
                for (bb, v) in bt.iter().enumerate() {
                    let pi = self
                        .pressure_index(0, 2 * ey + bb)
                        .expect("inlet is not the outlet");
                    b[pi] += w * hy * v;
                }
            }
        }
        b
    }

    /// The consistent-load matrix `M_ik = int phi_i phi_k dA` from the pressure unknowns
    /// `k` to the surface nodes `i`, as `(node, pressure, value)` triplets (summed).
    pub(crate) fn load_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for (ex, ey) in self.elements() {
            let nodes = self.element_nodes(ex, ey);
            let mut m = [[0.0; 9]; 9];
            for p in self.points(ex, ey) {
                for a in 0..9 {
                    for b in 0..9 {
                        m[a][b] += p.w * p.phi[a] * p.phi[b];
                    }
                }
            }
            for a in 0..9 {
                let (ia, ja) = nodes[a];
                for b in 0..9 {
                    let (ib, jb) = nodes[b];
                    if let Some(k) = self.pressure_index(ib, jb) {
                        out.push((ja * self.nqx() + ia, k, m[a][b]));
                    }
                }
            }
        }
        out
    }

    /// `int phi_i dA` of every surface node (the volume functional).
    pub(crate) fn node_areas(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.n_nodes()];
        for (ex, ey) in self.elements() {
            let nodes = self.element_nodes(ex, ey);
            for p in self.points(ex, ey) {
                for a in 0..9 {
                    let (i, j) = nodes[a];
                    out[j * self.nqx() + i] += p.w * p.phi[a];
                }
            }
        }
        out
    }

    /// The smallest of the nodal gaps `gap` and of their interpolant at the Gauss points
    /// (the interpolant of a sharp bulge dips below its nodes).
    pub(crate) fn min_gap(&self, gap: &[f64]) -> f64 {
        let nqx = self.nqx();
        let nodal = gap.iter().fold(f64::INFINITY, |m, g| m.min(*g));
        self.elements().fold(nodal, |m, (ex, ey)| {
            let nodes = self.element_nodes(ex, ey);
            self.points(ex, ey).fold(m, |m, p| {
                m.min(
                    (0..9)
                        .map(|l| gap[nodes[l].1 * nqx + nodes[l].0] * p.phi[l])
                        .sum::<f64>(),
                )
            })
        })
    }

    /// Whether the gap interpolated from its nodal values `gap` is positive at every
    /// Gauss point.
    pub(crate) fn gap_is_open(&self, gap: &[f64]) -> bool {
        let nqx = self.nqx();
        self.elements().all(|(ex, ey)| {
            let nodes = self.element_nodes(ex, ey);
            self.points(ex, ey).all(|p| {
                (0..9)
                    .map(|l| gap[nodes[l].1 * nqx + nodes[l].0] * p.phi[l])
                    .sum::<f64>()
                    > 0.0
            })
        })
    }

    /// The Reynolds operator at the nodal gap `gap` (every surface node) into the dense
    /// `a` (pressure unknowns squared, overwritten), its product with the nodal pressure
    /// `pressure` (every node, 0 at the outlet) and the derivative of that product with
    /// respect to each node's gap, `d(A P)_r / d g_n = int 3 g^2 phi_n grad phi_r . grad P`,
    /// as `(pressure row, node, value)` triplets. `None` where the interpolated gap is not
    /// positive at a Gauss point (a closed gap).
    pub(crate) fn assemble(
        &self,
        gap: &[f64],
        pressure: &[f64],
        a: &mut Mat<f64>,
        derivative: &mut Vec<(usize, usize, f64)>,
    ) -> Option<()> {
        a.fill(0.0);
        derivative.clear();
        let nqx = self.nqx();
        for (ex, ey) in self.elements() {
            let nodes = self.element_nodes(ex, ey);
            let gl: [f64; 9] = std::array::from_fn(|l| gap[nodes[l].1 * nqx + nodes[l].0]);
            let pl: [f64; 9] = std::array::from_fn(|l| pressure[nodes[l].1 * nqx + nodes[l].0]);
            let mut ka = [[0.0; 9]; 9];
            let mut kd = [[0.0; 9]; 9];
            for p in self.points(ex, ey) {
                let g: f64 = (0..9).map(|l| gl[l] * p.phi[l]).sum();
                if g.is_nan() || g <= 0.0 {
                    return None;
                }
                let (px, py) = (
                    (0..9).map(|l| pl[l] * p.dx[l]).sum::<f64>(),
                    (0..9).map(|l| pl[l] * p.dy[l]).sum::<f64>(),
                );
                let g3 = g * g * g;
                let g2 = 3.0 * g * g;
                for r in 0..9 {
                    for c in 0..9 {
                        ka[r][c] += p.w * g3 * (p.dx[r] * p.dx[c] + p.dy[r] * p.dy[c]);
                    }
                    let flux = p.dx[r] * px + p.dy[r] * py;
                    for n in 0..9 {
                        kd[r][n] += p.w * g2 * p.phi[n] * flux;
                    }
                }
            }
            for r in 0..9 {
                let Some(pr) = self.pressure_index(nodes[r].0, nodes[r].1) else {
                    continue;
                };
                for c in 0..9 {
                    if let Some(pc) = self.pressure_index(nodes[c].0, nodes[c].1) {
                        a[(pr, pc)] += ka[r][c];
                    }
                    derivative.push((pr, nodes[c].1 * nqx + nodes[c].0, kd[r][c]));
                }
            }
        }
        Some(())
    }
}
