//! The channel slab's Taylor–Hood operator in 3D: triquadratic (Q2, 27-node) displacement
//! and trilinear (Q1) pressure on the box elements of a [`ChannelMesh`], the mixed form
//!
//! ```text
//! int 2 eps(u) : eps(v) - int p div v = int_{z=0} P v_z        (every v)
//! - int q div u - (G/lambda) int q p = 0                       (every q)
//! ```
//!
//! (`sigma = -p I + grad u + grad u^T`; the load is the normal pressure `P` pushing the
//! surface `z = 0` into the slab). Essential conditions: `u = 0` on the bonded base
//! `z = 1` and the end walls `x = 0, L`; `u_y = 0` on the symmetry plane `y = 0`; on the
//! side wall `y = W/2`, `u = 0` (bonded) or `u_y = 0` (frictionless). Element integrals
//! by the 3x3x3 Gauss rule (exact: the integrands are of degree at most 4 per direction).
//! One sparse symmetric indefinite factorisation (`L B L^T`, the solver's
//! [`factorise`](crate::elastic::factor)) in a nested-dissection order of the tensor
//! mesh with the surface deflections last, whose trailing block gives the surface
//! compliance `K` (`w = K f`, `f` the consistent nodal loads) in `O(n_s^3)`.

use faer::Mat;
use faer::sparse::SparseColMat;
use faer::sparse::SymbolicSparseColMat;

use super::mesh::{ChannelMesh, SideWalls};
use crate::SolverError;
use crate::elastic::factor::{Factor, Factorisation, factorise};
use crate::elastic::{quadratic_basis, quadratic_basis_derivative};
use crate::material::Slab;
use crate::quadrature::GaussRule;

/// Local unknowns of one element: 27 nodes x 3 displacements, then 8 vertex pressures.
const LOCAL: usize = 89;

/// Global numbering of the channel slab's unknowns.
#[derive(Debug, Clone)]
pub(crate) struct Numbering {
    /// Q2 nodes along x, y, z.
    pub(crate) nq: [usize; 3],
    /// Elements along x, y, z.
    pub(crate) ne: [usize; 3],
    pub(crate) n_u: usize,
    pub(crate) n_total: usize,
}

impl Numbering {
    fn new(mesh: &ChannelMesh) -> Self {
        let ne = mesh.elements();
        let nq = [2 * ne[0] + 1, 2 * ne[1] + 1, 2 * ne[2] + 1];
        let n_u = 3 * nq[0] * nq[1] * nq[2];
        let n_total = n_u + (ne[0] + 1) * (ne[1] + 1) * (ne[2] + 1);
        Self {
            nq,
            ne,
            n_u,
            n_total,
        }
    }

    /// Index of Q2 node `(i, j, k)`.
    #[inline]
    pub(crate) fn node(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.nq[1] + j) * self.nq[0] + i
    }

    /// Global unknown of displacement component `c` at node `(i, j, k)`.
    #[inline]
    pub(crate) fn u(&self, i: usize, j: usize, k: usize, c: usize) -> usize {
        3 * self.node(i, j, k) + c
    }

    /// Global unknown of the pressure at vertex `(I, J, K)`.
    #[inline]
    pub(crate) fn p(&self, vi: usize, vj: usize, vk: usize) -> usize {
        self.n_u + (vk * (self.ne[1] + 1) + vj) * (self.ne[0] + 1) + vi
    }

    /// The global unknowns of element `(ex, ey, ez)` in local order.
    fn element(&self, ex: usize, ey: usize, ez: usize) -> [usize; LOCAL] {
        let mut out = [0; LOCAL];
        for c3 in 0..3 {
            for b in 0..3 {
                for a in 0..3 {
                    let l = (c3 * 3 + b) * 3 + a;
                    for c in 0..3 {
                        out[3 * l + c] = self.u(2 * ex + a, 2 * ey + b, 2 * ez + c3, c);
                    }
                }
            }
        }
        for c3 in 0..2 {
            for b in 0..2 {
                for a in 0..2 {
                    out[81 + (c3 * 2 + b) * 2 + a] = self.p(ex + a, ey + b, ez + c3);
                }
            }
        }
        out
    }
}

/// The reference element's values at the 27 Gauss points, from which each box element's
/// matrix is scaled.
struct Reference {
    weights: [f64; 27],
    /// `phi[q][l]` and `dphi[q][l][c]` (derivative along reference direction c) of the 27
    /// triquadratic basis functions.
    phi: Vec<[f64; 27]>,
    dphi: Vec<[[f64; 3]; 27]>,
    /// Trilinear pressure basis values `psi[q][m]`.
    psi: Vec<[f64; 8]>,
}

impl Reference {
    fn new() -> Self {
        let rule = GaussRule::new(3);
        let mut weights = [0.0; 27];
        let mut phi = Vec::with_capacity(27);
        let mut dphi = Vec::with_capacity(27);
        let mut psi = Vec::with_capacity(27);
        for qz in 0..3 {
            for qy in 0..3 {
                for qx in 0..3 {
                    let q = (qz * 3 + qy) * 3 + qx;
                    let (s, t, u) = (rule.points[qx], rule.points[qy], rule.points[qz]);
                    weights[q] = rule.weights[qx] * rule.weights[qy] * rule.weights[qz];
                    let (bs, bt, bu) = (quadratic_basis(s), quadratic_basis(t), quadratic_basis(u));
                    let (ds, dt, du) = (
                        quadratic_basis_derivative(s),
                        quadratic_basis_derivative(t),
                        quadratic_basis_derivative(u),
                    );
                    let mut v = [0.0; 27];
                    let mut d = [[0.0; 3]; 27];
                    for c in 0..3 {
                        for b in 0..3 {
                            for a in 0..3 {
                                let l = (c * 3 + b) * 3 + a;
                                v[l] = bs[a] * bt[b] * bu[c];
                                d[l] = [
                                    ds[a] * bt[b] * bu[c],
                                    bs[a] * dt[b] * bu[c],
                                    bs[a] * bt[b] * du[c],
                                ];
                            }
                        }
                    }
                    let lin = |x: f64| [1.0 - x, x];
                    let (ls, lt, lu) = (lin(s), lin(t), lin(u));
                    let mut p = [0.0; 8];
                    for c in 0..2 {
                        for b in 0..2 {
                            for a in 0..2 {
                                p[(c * 2 + b) * 2 + a] = ls[a] * lt[b] * lu[c];
                            }
                        }
                    }
                    phi.push(v);
                    dphi.push(d);
                    psi.push(p);
                }
            }
        }
        Self {
            weights,
            phi,
            dphi,
            psi,
        }
    }

    /// The element matrix of a box of sizes `h` (symmetric, full), with the pressure
    /// block `-(G/lambda) int q p`.
    fn element_matrix(&self, h: [f64; 3], inverse_lame: f64, out: &mut [[f64; LOCAL]; LOCAL]) {
        for row in out.iter_mut() {
            row.fill(0.0);
        }
        let vol = h[0] * h[1] * h[2];
        for q in 0..27 {
            let w = self.weights[q] * vol;
            let mut g = [[0.0; 3]; 27];
            for l in 0..27 {
                for c in 0..3 {
                    g[l][c] = self.dphi[q][l][c] / h[c];
                }
            }
            for a in 0..27 {
                for b in 0..27 {
                    let dot = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
                    for c in 0..3 {
                        for d in 0..3 {
                            let mut v = g[a][d] * g[b][c];
                            if c == d {
                                v += dot;
                            }
                            out[3 * a + c][3 * b + d] += w * v;
                        }
                    }
                }
                // - int q div v.
                for m in 0..8 {
                    let pm = self.psi[q][m];
                    for c in 0..3 {
                        let v = -w * pm * g[a][c];
                        out[3 * a + c][81 + m] += v;
                        out[81 + m][3 * a + c] += v;
                    }
                }
            }
            if inverse_lame != 0.0 {
                for m in 0..8 {
                    for n in 0..8 {
                        out[81 + m][81 + n] -= w * inverse_lame * self.psi[q][m] * self.psi[q][n];
                    }
                }
            }
        }
    }
}

/// A displacement–pressure field of the channel slab: `u` at the Q2 nodes (three
/// components each) and `p` at the vertices, numbered as [`ChannelSlab`]'s unknowns.
#[derive(Debug, Clone)]
pub struct ChannelField {
    pub nodes: [usize; 3],
    pub values: Vec<f64>,
    n_u: usize,
}

impl ChannelField {
    /// Displacement at Q2 node `(i, j, k)`.
    pub fn displacement(&self, i: usize, j: usize, k: usize) -> [f64; 3] {
        let n = (k * self.nodes[1] + j) * self.nodes[0] + i;
        [
            self.values[3 * n],
            self.values[3 * n + 1],
            self.values[3 * n + 2],
        ]
    }

    /// The solid pressure unknowns (at the vertices).
    pub fn pressure(&self) -> &[f64] {
        &self.values[self.n_u..]
    }
}

/// The assembled and factorised channel slab.
pub struct ChannelSlab {
    mesh: ChannelMesh,
    numbering: Numbering,
    slab: Slab,
    free_index: Vec<Option<usize>>,
    n_free: usize,
    /// Free index of each surface deflection unknown, in surface-node order
    /// (`j * nq_x + i`); `None` where the deflection is held (end walls, bonded wall).
    surface_free: Vec<Option<usize>>,
    factor: Factor,
}

impl std::fmt::Debug for ChannelSlab {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChannelSlab")
            .field("n_free", &self.n_free)
            .finish_non_exhaustive()
    }
}

impl ChannelSlab {
    /// Assembles and factorises the operator of `slab` on `mesh`.
    pub fn new(mesh: ChannelMesh, slab: Slab) -> Result<Self, SolverError> {
        let numbering = Numbering::new(&mesh);
        let nb = &numbering;
        let [nqx, nqy, nqz] = nb.nq;
        let bonded = mesh.geometry.side_walls == SideWalls::Bonded;
        let mut constrained = vec![false; nb.n_total];
        for k in 0..nqz {
            for j in 0..nqy {
                for i in 0..nqx {
                    let wall = k == nqz - 1 || i == 0 || i == nqx - 1 || (bonded && j == nqy - 1);
                    for c in 0..3 {
                        let held = wall || (c == 1 && (j == 0 || j == nqy - 1));
                        if held {
                            constrained[nb.u(i, j, k, c)] = true;
                        }
                    }
                }
            }
        }
        let mut free_index = vec![None; nb.n_total];
        let mut n_free = 0;
        for (g, c) in constrained.iter().enumerate() {
            if !c {
                free_index[g] = Some(n_free);
                n_free += 1;
            }
        }
        let surface_free: Vec<Option<usize>> = (0..nqy)
            .flat_map(|j| (0..nqx).map(move |i| (i, j)))
            .map(|(i, j)| free_index[nb.u(i, j, 0, 2)])
            .collect();

        let lower = assemble_lower(&mesh, nb, &free_index, n_free, slab.inverse_lame_ratio())
            .ok_or_else(|| {
                SolverError::Factorisation(format!(
                    "out of memory assembling {n_free} unknowns: take a coarser channel mesh"
                ))
            })?;
        let order = nested_dissection(nb, &free_index, &surface_free);
        let factor = factorise(Factorisation::Lblt, lower, Some(order)).map_err(|what| {
            SolverError::Factorisation(if what.contains("OutOfMemory") {
                format!("out of memory for {n_free} unknowns: take a coarser channel mesh")
            } else {
                what
            })
        })?;
        Ok(Self {
            mesh,
            numbering,
            slab,
            free_index,
            n_free,
            surface_free,
            factor,
        })
    }

    pub fn mesh(&self) -> &ChannelMesh {
        &self.mesh
    }

    pub fn slab(&self) -> Slab {
        self.slab
    }

    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// Q2 nodes along x and y (the surface grid).
    pub fn surface_shape(&self) -> [usize; 2] {
        [self.numbering.nq[0], self.numbering.nq[1]]
    }

    /// Whether each surface node's deflection is free (in surface-node order).
    pub fn surface_deflection_free(&self) -> Vec<bool> {
        self.surface_free.iter().map(Option::is_some).collect()
    }

    /// Bytes of the factor's values.
    pub fn factor_bytes(&self) -> usize {
        self.factor.value_bytes()
    }

    /// The surface compliance `K` over the free surface deflections (in surface-node
    /// order): `w_i = sum_j K_ij f_j` for consistent nodal loads `f`. From the inverse of
    /// the factor's trailing block when the surface deflections are its last supernode,
    /// else one solve per surface node.
    pub fn surface_compliance(&self) -> Mat<f64> {
        let surface: Vec<usize> = self.surface_free.iter().flatten().copied().collect();
        let m = surface.len();
        if let Some((order, t)) = self.factor.trailing_inverse() {
            let mut pos = vec![usize::MAX; self.n_free];
            for (r, &f) in order.iter().enumerate() {
                pos[f] = r;
            }
            if surface.iter().all(|&f| pos[f] != usize::MAX) {
                return Mat::from_fn(m, m, |a, b| t[(pos[surface[a]], pos[surface[b]])]);
            }
        }
        self.surface_compliance_by_solves()
    }

    /// [`surface_compliance`](Self::surface_compliance) by one solve per surface node
    /// (the check of the trailing-block route).
    pub fn surface_compliance_by_solves(&self) -> Mat<f64> {
        let surface: Vec<usize> = self.surface_free.iter().flatten().copied().collect();
        let m = surface.len();
        let mut out = Mat::<f64>::zeros(m, m);
        for chunk in (0..m).collect::<Vec<_>>().chunks(64) {
            let mut rhs = Mat::<f64>::zeros(self.n_free, chunk.len());
            for (c, &b) in chunk.iter().enumerate() {
                rhs[(surface[b], c)] = 1.0;
            }
            self.factor.solve_in_place(rhs.as_mut());
            for (c, &b) in chunk.iter().enumerate() {
                for a in 0..m {
                    out[(a, b)] = rhs[(surface[a], c)];
                }
            }
        }
        out
    }

    /// Solves with a body force `body(x, y, z)`, a traction `traction(x, y)` on the surface
    /// `z = 0` and the essential values `essential(x, y, z)` on the held components (the
    /// manufactured-solution check). The loads are integrated by the 3x3x3 (3x3) Gauss rule.
    pub fn solve_with(
        &self,
        body: impl Fn(f64, f64, f64) -> [f64; 3],
        traction: impl Fn(f64, f64) -> [f64; 3],
        essential: impl Fn(f64, f64, f64) -> [f64; 3],
    ) -> ChannelField {
        let nb = &self.numbering;
        let (xs, ys, zs) = (
            self.mesh.x_nodes(),
            self.mesh.y_nodes(),
            self.mesh.z_nodes(),
        );
        // Essential values on every held unknown.
        let mut held = vec![0.0; nb.n_total];
        for k in 0..nb.nq[2] {
            for j in 0..nb.nq[1] {
                for i in 0..nb.nq[0] {
                    let e = essential(xs[i], ys[j], zs[k]);
                    for c in 0..3 {
                        let g = nb.u(i, j, k, c);
                        if self.free_index[g].is_none() {
                            held[g] = e[c];
                        }
                    }
                }
            }
        }
        let mut rhs = vec![0.0; self.n_free];
        let reference = Reference::new();
        let rule = GaussRule::new(3);
        let mut local = Box::new([[0.0; LOCAL]; LOCAL]);
        let [ex_n, ey_n, ez_n] = nb.ne;
        let (xv, yv, zv) = (
            &self.mesh.x_vertices,
            &self.mesh.y_vertices,
            &self.mesh.z_vertices,
        );
        for ez in 0..ez_n {
            for ey in 0..ey_n {
                for ex in 0..ex_n {
                    let h = self.mesh.element_size(ex, ey, ez);
                    let dofs = nb.element(ex, ey, ez);
                    reference.element_matrix(h, self.slab.inverse_lame_ratio(), &mut local);
                    // Body force.
                    let vol = h[0] * h[1] * h[2];
                    for q in 0..27 {
                        let (qx, qy, qz) = (q % 3, (q / 3) % 3, q / 9);
                        let f = body(
                            xv[ex] + h[0] * rule.points[qx],
                            yv[ey] + h[1] * rule.points[qy],
                            zv[ez] + h[2] * rule.points[qz],
                        );
                        for l in 0..27 {
                            for c in 0..3 {
                                if let Some(r) = self.free_index[dofs[3 * l + c]] {
                                    rhs[r] +=
                                        reference.weights[q] * vol * reference.phi[q][l] * f[c];
                                }
                            }
                        }
                    }
                    // Lifting of the essential values.
                    for a in 0..LOCAL {
                        let Some(r) = self.free_index[dofs[a]] else {
                            continue;
                        };
                        for b in 0..LOCAL {
                            if self.free_index[dofs[b]].is_none() {
                                rhs[r] -= local[a][b] * held[dofs[b]];
                            }
                        }
                    }
                    // Surface traction on the elements at z = 0.
                    if ez == 0 {
                        for qy in 0..3 {
                            for qx in 0..3 {
                                let (s, t) = (rule.points[qx], rule.points[qy]);
                                let w = rule.weights[qx] * rule.weights[qy] * h[0] * h[1];
                                let tr = traction(xv[ex] + h[0] * s, yv[ey] + h[1] * t);
                                let (bs, bt) = (quadratic_basis(s), quadratic_basis(t));
                                for b in 0..3 {
                                    for a in 0..3 {
                                        for c in 0..3 {
                                            let g = nb.u(2 * ex + a, 2 * ey + b, 0, c);
                                            if let Some(r) = self.free_index[g] {
                                                rhs[r] += w * bs[a] * bt[b] * tr[c];
                                            }
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        let mut x = Mat::<f64>::zeros(self.n_free, 1);
        for (i, v) in rhs.iter().enumerate() {
            x[(i, 0)] = *v;
        }
        self.factor.solve_in_place(x.as_mut());
        let mut values = held;
        for (g, f) in self.free_index.iter().enumerate() {
            if let Some(f) = f {
                values[g] = x[(*f, 0)];
            }
        }
        ChannelField {
            nodes: nb.nq,
            values,
            n_u: nb.n_u,
        }
    }
}

/// The lower triangle of the operator over the free unknowns, in compressed columns:
/// the pattern from the elements' connectivity, then the element matrices added.
/// `None` when an allocation fails.
fn assemble_lower(
    mesh: &ChannelMesh,
    nb: &Numbering,
    free_index: &[Option<usize>],
    n_free: usize,
    inverse_lame: f64,
) -> Option<SparseColMat<usize, f64>> {
    let [ex_n, ey_n, ez_n] = nb.ne;
    let incompressible = inverse_lame == 0.0;
    let local_free = |dofs: &[usize; LOCAL]| -> Vec<(usize, usize)> {
        (0..LOCAL)
            .filter_map(|a| free_index[dofs[a]].map(|f| (a, f)))
            .collect()
    };
    // Column patterns (rows >= column), as u32 to halve the temporary.
    let mut cols: Vec<Vec<u32>> = vec![Vec::new(); n_free];
    for ez in 0..ez_n {
        for ey in 0..ey_n {
            for ex in 0..ex_n {
                let dofs = nb.element(ex, ey, ez);
                let lf = local_free(&dofs);
                for &(a, fa) in &lf {
                    for &(b, fb) in &lf {
                        if fb >= fa && !(incompressible && a >= 81 && b >= 81 && a != b) {
                            cols[fa].push(fb as u32);
                        }
                    }
                }
            }
        }
        // Deduplicate as we go, to bound the temporary.
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
        }
    }
    let mut col_ptr = Vec::with_capacity(n_free + 1);
    col_ptr.push(0usize);
    let nnz: usize = cols.iter().map(Vec::len).sum();
    let mut row_idx = Vec::new();
    row_idx.try_reserve_exact(nnz).ok()?;
    for c in &cols {
        row_idx.extend(c.iter().map(|&r| r as usize));
        col_ptr.push(row_idx.len());
    }
    drop(cols);
    let mut values = Vec::new();
    values.try_reserve_exact(nnz).ok()?;
    values.resize(nnz, 0.0);
    let reference = Reference::new();
    let mut local = Box::new([[0.0; LOCAL]; LOCAL]);
    for ez in 0..ez_n {
        for ey in 0..ey_n {
            for ex in 0..ex_n {
                let h = mesh.element_size(ex, ey, ez);
                reference.element_matrix(h, inverse_lame, &mut local);
                let dofs = nb.element(ex, ey, ez);
                let lf = local_free(&dofs);
                for &(a, fa) in &lf {
                    for &(b, fb) in &lf {
                        if fb < fa {
                            continue;
                        }
                        let v = local[b][a];
                        if v == 0.0 {
                            continue;
                        }
                        let rows = &row_idx[col_ptr[fa]..col_ptr[fa + 1]];
                        if let Ok(pos) = rows.binary_search(&fb) {
                            values[col_ptr[fa] + pos] += v;
                        }
                    }
                }
            }
        }
    }
    let symbolic = SymbolicSparseColMat::new_checked(n_free, n_free, col_ptr, None, row_idx);
    Some(SparseColMat::new(symbolic, values))
}

/// Elimination order of the free unknowns: nested dissection of the element grid (each
/// box cut across its longest direction along a plane of vertices; each region and cut
/// lists its displacements before its pressures, so no pressure is pivoted before a
/// displacement it couples to), with the free surface deflections last, so that they are
/// the factor's trailing block.
fn nested_dissection(
    nb: &Numbering,
    free_index: &[Option<usize>],
    surface_free: &[Option<usize>],
) -> Vec<usize> {
    let [nqx, nqy, nqz] = nb.nq;
    let mut assigned = vec![false; nqx * nqy * nqz];
    let mut order = Vec::with_capacity(free_index.iter().flatten().count());
    let mut is_surface = vec![false; free_index.len()];
    for k in 0..1 {
        for j in 0..nqy {
            for i in 0..nqx {
                is_surface[nb.u(i, j, k, 2)] = true;
            }
        }
    }
    // Emits the unknowns of the listed nodes: displacements, then vertex pressures.
    let emit = |nodes: &[(usize, usize, usize)], order: &mut Vec<usize>| {
        for &(i, j, k) in nodes {
            for c in 0..3 {
                let g = nb.u(i, j, k, c);
                if !is_surface[g] {
                    order.extend(free_index[g]);
                }
            }
        }
        for &(i, j, k) in nodes {
            if i % 2 == 0 && j % 2 == 0 && k % 2 == 0 {
                order.extend(free_index[nb.p(i / 2, j / 2, k / 2)]);
            }
        }
    };
    // Iterative stack of boxes: (element ranges, phase). Phase 0: split or emit a leaf;
    // phase 1: emit the reserved separator after both halves.
    enum Task {
        Box([usize; 6]),
        Separator(Vec<(usize, usize, usize)>),
    }
    let [ex, ey, ez] = nb.ne;
    let mut stack = vec![Task::Box([0, ex, 0, ey, 0, ez])];
    while let Some(task) = stack.pop() {
        match task {
            Task::Separator(nodes) => emit(&nodes, &mut order),
            Task::Box([x0, x1, y0, y1, z0, z1]) => {
                let sizes = [x1 - x0, y1 - y0, z1 - z0];
                let (dim, &longest) = sizes
                    .iter()
                    .enumerate()
                    .max_by_key(|&(d, s)| (*s, 3 - d))
                    .expect("three directions");
                let node_box = [2 * x0, 2 * x1, 2 * y0, 2 * y1, 2 * z0, 2 * z1];
                let mut collect = |rng: [usize; 6]| {
                    let mut nodes = Vec::new();
                    for k in rng[4]..=rng[5] {
                        for j in rng[2]..=rng[3] {
                            for i in rng[0]..=rng[1] {
                                let n = nb.node(i, j, k);
                                if !assigned[n] {
                                    assigned[n] = true;
                                    nodes.push((i, j, k));
                                }
                            }
                        }
                    }
                    nodes
                };
                if longest <= 2 {
                    let nodes = collect(node_box);
                    emit(&nodes, &mut order);
                    continue;
                }
                let mid = [x0, y0, z0][dim] + longest / 2;
                let mut sep = node_box;
                sep[2 * dim] = 2 * mid;
                sep[2 * dim + 1] = 2 * mid;
                let sep_nodes = collect(sep);
                let mut lo = [x0, x1, y0, y1, z0, z1];
                let mut hi = lo;
                lo[2 * dim + 1] = mid;
                hi[2 * dim] = mid;
                stack.push(Task::Separator(sep_nodes));
                stack.push(Task::Box(hi));
                stack.push(Task::Box(lo));
            }
        }
    }
    order.extend(surface_free.iter().flatten());
    order
}
