//! The incompressible elastic slab: Taylor–Hood Q2–Q1 finite elements, the factorised
//! operator, and the dense surface compliance `K`.
//!
//! Weak form (stresses in units of `G b/d`, displacements of `b`, lengths of `d`): find
//! `(u, p)` with
//!
//! ```text
//!   int 2 eps(u):eps(v) m dV - int p div v m dV = int t.v m dS + int f.v m dV
//!  -int q div u m dV                           = 0
//! ```
//!
//! where `m = r` and `eps_thth = u_r/r`, `div u = d_r u_r + u_r/r + d_z u_z` in the
//! axisymmetric case, and `m = 1` without the hoop terms in plane strain. Each element is a
//! rectangle with biquadratic displacement (9 nodes) and bilinear pressure (4 vertices);
//! the element integrals use a tensor Gauss rule (4 x 3 points axisymmetric, 3 x 3 plane),
//! exact for the plane form on rectangles. Essential conditions are eliminated
//! symmetrically, so the assembled matrix is symmetric indefinite; it is factorised once
//! as `P A P^T = L B L^T` (faer's supernodal factorisation of the lower triangle,
//! Bunch–Kaufman pivoting within supernodes), assembled straight into compressed columns,
//! in a nested-dissection order of the tensor mesh with the surface deflections last
//! ([`nested_dissection`]): the factor's last supernode is then the surface Schur
//! complement, and the compliance is its inverse (a dense inverse of the surface size)
//! instead of a pair of triangular solves per surface node. Against AMD and the solves
//! (used before) the fold at A = 8.57 costs 36 ms instead of 99 on the default mesh and
//! 171 ms instead of 440 on the fine one; the compliance agrees with the solves to 1e-15
//! relative (tested in `elastic::factor`). Against the sparse LU with
//! partial pivoting and COLAMD used before (kept as [`Factorisation::Lu`]), the factor
//! takes 2 to 5 times less memory and time, and the compliance agrees to 1e-11 relative
//! (the LU's own asymmetry; the `L B L^T` compliance is symmetric to 1e-16), tested in
//! `elastic::factor` (its tests).
//!
//! Compressible slab ([`crate::material`]): the second row becomes
//! `-int q (div u + (G/lambda) p) m dV = 0`, i.e. the element matrix gains the pressure
//! block `C = -(G/lambda) int q_k q_l m dV` (bilinear pressure mass, same Gauss rule). It
//! is added only when `kappa > 0`, so the incompressible operator is unchanged bit for bit.
//!
//! Boundary conditions: `u = 0` at `z = 1` and at the wall `s = S`; at `s = 0`,
//! `u_r = 0` on the axis (axisymmetric) or the prescribed far-field profile (plane);
//! `z = 0` is a traction boundary (the fluid load).

mod factor;

use crate::error::SolverError;
use crate::material::Slab;
use crate::mesh::Mesh;
use crate::quadrature::GaussRule;
pub use factor::Factorisation;
use factor::{Factor, factorise};
use faer::Mat;

/// Quadratic Lagrange basis on [0, 1] with nodes 0, 1/2, 1: values.
#[inline]
pub fn quadratic_basis(t: f64) -> [f64; 3] {
    [
        (2.0 * t - 1.0) * (t - 1.0),
        4.0 * t * (1.0 - t),
        t * (2.0 * t - 1.0),
    ]
}

/// Derivatives of [`quadratic_basis`] with respect to `t`.
#[inline]
pub fn quadratic_basis_derivative(t: f64) -> [f64; 3] {
    [4.0 * t - 3.0, 4.0 - 8.0 * t, 4.0 * t - 1.0]
}

/// A displacement–pressure field on the mesh: `u` at the Q2 nodes (`2` components each,
/// `u_s` then `u_z`, node `(i, j)` at index `j * n_qs + i`) and `p` at the Q1 vertices.
#[derive(Debug, Clone)]
pub struct SlabField {
    pub n_qs: usize,
    pub n_qz: usize,
    pub displacement: Vec<f64>,
    pub pressure: Vec<f64>,
}

impl SlabField {
    /// Displacement `(u_s, u_z)` at Q2 node `(i, j)`.
    pub fn node_displacement(&self, i: usize, j: usize) -> [f64; 2] {
        let k = 2 * (j * self.n_qs + i);
        [self.displacement[k], self.displacement[k + 1]]
    }

    /// Surface deflection `w = u_z(s, 0)` at every surface node.
    pub fn surface_deflection(&self) -> Vec<f64> {
        (0..self.n_qs)
            .map(|i| self.node_displacement(i, 0)[1])
            .collect()
    }
}

/// The assembled and factorised slab operator on one mesh.
pub struct SlabOperator {
    mesh: Mesh,
    s_nodes: Vec<f64>,
    z_nodes: Vec<f64>,
    /// Free-unknown index of each global unknown (`None` for an essential condition).
    free_index: Vec<Option<usize>>,
    n_free: usize,
    /// Entries of the matrix coupling free rows to constrained columns: `(row, global col, value)`.
    constrained_coupling: Vec<(usize, usize, f64)>,
    factor: Factor,
    slab: Slab,
}

impl std::fmt::Debug for SlabOperator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SlabOperator")
            .field("n_free", &self.n_free)
            .finish_non_exhaustive()
    }
}

impl SlabOperator {
    /// Assembles the incompressible Taylor–Hood operator on `mesh` and factorises it.
    pub fn new(mesh: Mesh) -> Result<Self, SolverError> {
        Self::with_slab(mesh, Slab::INCOMPRESSIBLE)
    }

    /// Assembles the Taylor–Hood operator of the slab `slab` on `mesh` and factorises it.
    ///
    /// Cost: assembly `O(elements)`; the sparse LU is the expensive part (about
    /// `O(n^1.5)` for these 2D meshes).
    pub fn with_slab(mesh: Mesh, slab: Slab) -> Result<Self, SolverError> {
        Self::with_factorisation(mesh, slab, Factorisation::Lblt)
    }

    /// [`with_slab`](Self::with_slab) with the factorisation chosen.
    pub fn with_factorisation(
        mesh: Mesh,
        slab: Slab,
        kind: Factorisation,
    ) -> Result<Self, SolverError> {
        if !mesh.geometry.is_axisymmetric() && !slab.is_incompressible() {
            // The 2D layer's far field is the incompressible lubrication profile; a
            // compressible layer also compresses there by P(L)/(lambda + 2G), with P(L)
            // growing with the truncation length, so the truncated problem is not the
            // boundary layer any more.
            return Err(SolverError::InvalidParameter {
                name: "compressibility",
                value: slab.compressibility,
                accepted: "0 for the 2D boundary layer (aspect inf): its far field is the \
                           incompressible lubrication profile; give a finite aspect ratio"
                    .into(),
            });
        }
        let s_nodes = mesh.s_nodes();
        let z_nodes = mesh.z_nodes();
        let (n_qs, n_qz) = (s_nodes.len(), z_nodes.len());
        let (ns, nz) = (mesh.n_s(), mesh.n_z());
        let n_u = 2 * n_qs * n_qz;
        let n_total = n_u + (ns + 1) * (nz + 1);
        let axisymmetric = mesh.geometry.is_axisymmetric();

        // Essential conditions.
        let mut constrained = vec![false; n_total];
        for j in 0..n_qz {
            for i in 0..n_qs {
                let k = 2 * (j * n_qs + i);
                if j == n_qz - 1 || i == n_qs - 1 {
                    constrained[k] = true;
                    constrained[k + 1] = true;
                } else if i == 0 {
                    constrained[k] = true; // u_r = 0 on the axis; far-field u_s in 2D
                    if !axisymmetric {
                        constrained[k + 1] = true; // far-field u_z = 0
                    }
                }
            }
        }
        let mut free_index = vec![None; n_total];
        let mut n_free = 0;
        for (k, c) in constrained.iter().enumerate() {
            if !c {
                free_index[k] = Some(n_free);
                n_free += 1;
            }
        }

        // The operator is symmetric and both factorisations read its lower triangle only,
        // so only that is assembled, straight into compressed columns: the pattern from the
        // elements' connectivity (every pair of free unknowns sharing an element, without
        // the pressure-pressure pairs of an incompressible slab, which are zero), then the
        // element matrices added at their positions. The big allocations are fallible (out
        // of memory is an error with the size, not an abort).
        let oom = || {
            SolverError::Factorisation(format!(
                "out of memory for {n_free} unknowns: take a coarser --mesh (or a smaller A)"
            ))
        };
        let pressure_block = !slab.is_incompressible();
        let kernel = ElementKernel::new(axisymmetric, slab.inverse_lame_ratio());
        let lower = assemble_lower(
            ElementGrid { ns, nz, n_qs, n_u },
            &free_index,
            n_free,
            pressure_block,
            |es, ez, local| {
                kernel.stiffness(
                    [mesh.s_vertices[es], mesh.s_vertices[es + 1]],
                    [mesh.z_vertices[ez], mesh.z_vertices[ez + 1]],
                    local,
                )
            },
        )
        .ok_or_else(oom)?;
        let (lower, constrained_coupling) = lower;
        // faer's errors are debug-formatted enums; out of memory is the one a user meets
        // (a mesh too fine for the machine), so it is said in words with the size.
        let failed = |what: String| {
            SolverError::Factorisation(if what.contains("OutOfMemory") {
                format!(
                    "out of memory for {n_free} unknowns: take a coarser --mesh (or a smaller A)"
                )
            } else {
                what
            })
        };
        let order = Some(nested_dissection(n_qs, n_qz, ns, n_u, &free_index));
        let factor = factorise(kind, lower, order).map_err(failed)?;
        Ok(Self {
            mesh,
            s_nodes,
            z_nodes,
            free_index,
            n_free,
            constrained_coupling,
            factor,
            slab,
        })
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The slab's material.
    pub fn slab(&self) -> Slab {
        self.slab
    }

    /// Positions of the surface nodes (the Q2 nodes along `s`).
    pub fn surface_nodes(&self) -> &[f64] {
        &self.s_nodes
    }

    /// Number of free unknowns of the factorised system.
    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// Number of global unknowns (displacement components and pressures) before the
    /// essential conditions are eliminated: the length of load and essential vectors.
    pub fn n_total(&self) -> usize {
        self.free_index.len()
    }

    fn n_u(&self) -> usize {
        2 * self.s_nodes.len() * self.z_nodes.len()
    }

    /// Consistent load vector (over all global unknowns) of a body force `f(s, z)` and a
    /// surface traction `t(s)` on `z = 0`, both `(s, z)` components.
    ///
    /// Element integrals by the same tensor Gauss rule as the stiffness (plus 6 points
    /// along the surface).
    pub fn load_vector(
        &self,
        body: impl Fn(f64, f64) -> [f64; 2],
        traction: impl Fn(f64) -> [f64; 2],
    ) -> Vec<f64> {
        let g = self.mesh.geometry;
        let (n_qs, ns, nz) = (self.s_nodes.len(), self.mesh.n_s(), self.mesh.n_z());
        let mut load = vec![0.0; self.n_u() + (ns + 1) * (nz + 1)];
        let rule = GaussRule::new(4);
        for ez in 0..nz {
            let (z0, hz) = (
                self.mesh.z_vertices[ez],
                self.mesh.z_vertices[ez + 1] - self.mesh.z_vertices[ez],
            );
            for es in 0..ns {
                let (s0, hs) = (
                    self.mesh.s_vertices[es],
                    self.mesh.s_vertices[es + 1] - self.mesh.s_vertices[es],
                );
                for (ts, ws) in rule.points.iter().zip(&rule.weights) {
                    let ns_ = quadratic_basis(*ts);
                    let s = s0 + hs * ts;
                    for (tz, wz) in rule.points.iter().zip(&rule.weights) {
                        let nz_ = quadratic_basis(*tz);
                        let z = z0 + hz * tz;
                        let f = body(s, z);
                        let dv = ws * wz * hs * hz * g.measure(s);
                        for bz in 0..3 {
                            for bs in 0..3 {
                                let k = 2 * ((2 * ez + bz) * n_qs + 2 * es + bs);
                                let n = ns_[bs] * nz_[bz] * dv;
                                load[k] += f[0] * n;
                                load[k + 1] += f[1] * n;
                            }
                        }
                    }
                }
            }
        }
        let surf = GaussRule::new(6);
        for es in 0..ns {
            let (s0, hs) = (
                self.mesh.s_vertices[es],
                self.mesh.s_vertices[es + 1] - self.mesh.s_vertices[es],
            );
            for (t, w) in surf.points.iter().zip(&surf.weights) {
                let s = s0 + hs * t;
                let tr = traction(s);
                let basis = quadratic_basis(*t);
                for (b, phi) in basis.iter().enumerate() {
                    let k = 2 * (2 * es + b);
                    load[k] += tr[0] * phi * w * hs * g.measure(s);
                    load[k + 1] += tr[1] * phi * w * hs * g.measure(s);
                }
            }
        }
        load
    }

    /// Values of the essential conditions (over all global unknowns) from a prescribed
    /// displacement `u(s, z)`; only the constrained entries are used by [`Self::solve`].
    pub fn essential_values(&self, u: impl Fn(f64, f64) -> [f64; 2]) -> Vec<f64> {
        let n_qs = self.s_nodes.len();
        let mut values = vec![0.0; self.free_index.len()];
        for (j, z) in self.z_nodes.iter().enumerate() {
            for (i, s) in self.s_nodes.iter().enumerate() {
                let k = 2 * (j * n_qs + i);
                let v = u(*s, *z);
                values[k] = v[0];
                values[k + 1] = v[1];
            }
        }
        values
    }

    /// The far-field lubrication profile at unit rim flux, `u_s = (1 - z^2)/2, u_z = 0`
    /// (`u_x = Lambda (z^2 - 1)/2` in the wall coordinate `x = L - s`), as essential values.
    /// It is zero on every other constrained boundary of the boundary-layer geometry.
    pub fn far_field_values(&self) -> Vec<f64> {
        self.essential_values(|s, z| {
            if s == 0.0 {
                [0.5 * (1.0 - z * z), 0.0]
            } else {
                [0.0, 0.0]
            }
        })
    }

    /// Solves for the field under the load vector `load` with essential values
    /// `essential` (both over all global unknowns).
    pub fn solve(&self, load: &[f64], essential: Option<&[f64]>) -> SlabField {
        let mut rhs = Mat::<f64>::zeros(self.n_free, 1);
        for (k, fi) in self.free_index.iter().enumerate() {
            if let Some(i) = fi {
                rhs[(*i, 0)] = load[k];
            }
        }
        if let Some(values) = essential {
            for &(row, col, v) in &self.constrained_coupling {
                rhs[(row, 0)] -= v * values[col];
            }
        }
        self.factor.solve_in_place(rhs.as_mut());
        let mut full = vec![0.0; self.free_index.len()];
        for (k, fi) in self.free_index.iter().enumerate() {
            full[k] = match fi {
                Some(i) => rhs[(*i, 0)],
                None => essential.map_or(0.0, |v| v[k]),
            };
        }
        let n_u = self.n_u();
        SlabField {
            n_qs: self.s_nodes.len(),
            n_qz: self.z_nodes.len(),
            pressure: full.split_off(n_u),
            displacement: full,
        }
    }

    /// Consistent surface load of a surface pressure `P(s)` at each surface node:
    /// `f_i = int P phi_i m ds` (6-point Gauss per element).
    pub fn surface_load(&self, pressure: impl Fn(f64) -> f64) -> Vec<f64> {
        let loads = self.load_vector(|_, _| [0.0, 0.0], |s| [0.0, pressure(s)]);
        (0..self.s_nodes.len()).map(|i| loads[2 * i + 1]).collect()
    }

    /// The dense surface compliance `K`: `K[(i, j)]` is the deflection `w` at surface node
    /// `i` under a unit load on surface node `j` (zero rows and columns at constrained
    /// surface nodes). Symmetric by reciprocity.
    ///
    /// The surface deflections are the last unknowns eliminated, so the compliance is the
    /// inverse of the factor's trailing block (`(L_22 B_22 L_22^T)^{-1}`, a dense inverse
    /// of the surface size), not a solve per surface node. If that block does not hold
    /// them all (the LU), one pair of triangular solves per free surface node, batched as
    /// multi-right-hand side solves on rayon's pool.
    pub fn surface_compliance(&self) -> Mat<f64> {
        let n = self.s_nodes.len();
        let surface: Vec<(usize, usize)> = (0..n)
            .filter_map(|i| self.free_index[2 * i + 1].map(|f| (i, f)))
            .collect();
        // The surface deflections are eliminated last: the inverse of the factor's
        // trailing block is the compliance, without a solve per surface node.
        match self.compliance_from_trailing_block(&surface) {
            Some(k) => k,
            None => self.compliance_by_solves(&surface),
        }
    }

    /// [`surface_compliance`](Self::surface_compliance) by one solve per surface node (the
    /// LU's way, and the check of the trailing-block inverse).
    pub fn surface_compliance_by_solves(&self) -> Mat<f64> {
        let n = self.s_nodes.len();
        let surface: Vec<(usize, usize)> = (0..n)
            .filter_map(|i| self.free_index[2 * i + 1].map(|f| (i, f)))
            .collect();
        self.compliance_by_solves(&surface)
    }

    fn compliance_by_solves(&self, surface: &[(usize, usize)]) -> Mat<f64> {
        use rayon::prelude::*;
        let n = self.s_nodes.len();
        let threads = rayon::current_num_threads().clamp(1, 8);
        // Each batch's right-hand sides (one batch per worker alive at once) take at most
        // a quarter of the factor's memory, and at least 4 MiB: every batch reads the
        // whole factor, so on large meshes narrow batches are slow (A = 0.5, xfine: 3
        // columns per batch took 7.5 s against 3.1 s), while on long cells wide ones set
        // the peak memory.
        let batch_bytes = (self.factor.value_bytes() / 4).max(4 << 20);
        let max_batch = (batch_bytes / (8 * self.n_free.max(1))).clamp(1, 256);
        // One share of the surface per worker, solved in batches through one buffer (a
        // buffer per batch would be allocated and page-faulted a hundred times on a long
        // cell).
        let per_thread = surface.len().div_ceil(threads).max(1);
        let columns: Vec<Vec<(usize, Vec<f64>)>> = surface
            .par_chunks(per_thread)
            .map(|share| {
                let mut rhs = Mat::<f64>::zeros(self.n_free, max_batch.min(share.len()));
                share
                    .chunks(max_batch)
                    .flat_map(|chunk| self.compliance_columns(chunk, surface, &mut rhs))
                    .collect()
            })
            .collect();
        let mut k = Mat::<f64>::zeros(n, n);
        for (j, col) in columns.into_iter().flatten() {
            for (row, v) in col.into_iter().enumerate() {
                k[(row, j)] = v;
            }
        }
        k
    }

    /// The compliance from the inverse of the factor's trailing block, when that block
    /// holds every surface deflection (`(node, free index)` of `surface`).
    fn compliance_from_trailing_block(&self, surface: &[(usize, usize)]) -> Option<Mat<f64>> {
        let (order, inverse) = self.factor.trailing_inverse()?;
        let mut position = vec![usize::MAX; self.n_free];
        for (k, &f) in order.iter().enumerate() {
            position[f] = k;
        }
        if surface.iter().any(|&(_, f)| position[f] == usize::MAX) {
            return None;
        }
        let n = self.s_nodes.len();
        let mut k = Mat::<f64>::zeros(n, n);
        for &(i, fi) in surface {
            for &(j, fj) in surface {
                k[(i, j)] = inverse[(position[fi], position[fj])];
            }
        }
        Some(k)
    }

    /// Compliance columns for the surface nodes in `chunk`: `(node, w at every surface node)`.
    fn compliance_columns(
        &self,
        chunk: &[(usize, usize)],
        surface: &[(usize, usize)],
        buffer: &mut Mat<f64>,
    ) -> Vec<(usize, Vec<f64>)> {
        let n = self.s_nodes.len();
        let mut rhs = buffer.as_mut().subcols_mut(0, chunk.len());
        rhs.fill(0.0);
        for (c, &(_, f)) in chunk.iter().enumerate() {
            rhs[(f, c)] = 1.0;
        }
        self.factor.solve_in_place(rhs.as_mut());
        chunk
            .iter()
            .enumerate()
            .map(|(c, &(node, _))| {
                let mut col = vec![0.0; n];
                for &(i, f) in surface {
                    col[i] = rhs[(f, c)];
                }
                (node, col)
            })
            .collect()
    }
}

/// The element grid of a mesh, as the assembly indexes it.
#[derive(Debug, Clone, Copy)]
struct ElementGrid {
    ns: usize,
    nz: usize,
    n_qs: usize,
    n_u: usize,
}

/// The lower triangle of the operator in compressed columns (rows sorted in each column)
/// and the couplings of free rows to constrained columns, from `stiffness(es, ez, local)`
/// (each element's 22 x 22 matrix). `None` when out of memory.
#[allow(clippy::type_complexity)]
fn assemble_lower(
    grid: ElementGrid,
    free_index: &[Option<usize>],
    n_free: usize,
    pressure_block: bool,
    mut stiffness: impl FnMut(usize, usize, &mut [[f64; 22]; 22]),
) -> Option<(
    faer::sparse::SparseColMat<usize, f64>,
    Vec<(usize, usize, f64)>,
)> {
    use faer::sparse::{SparseColMat, SymbolicSparseColMat};
    let ElementGrid { ns, nz, n_qs, n_u } = grid;
    let is_pressure = |g: usize| g >= n_u;
    // Pattern: the rows of each column (lower part), gathered then sorted and deduplicated.
    let mut rows: Vec<Vec<usize>> = Vec::new();
    rows.try_reserve_exact(n_free).ok()?;
    rows.resize_with(n_free, Vec::new);
    for ez in 0..nz {
        for es in 0..ns {
            let dofs = element_dofs(es, ez, n_qs, ns, n_u);
            for &gb in &dofs {
                let Some(col) = free_index[gb] else { continue };
                for &ga in &dofs {
                    if !pressure_block && is_pressure(ga) && is_pressure(gb) {
                        continue;
                    }
                    if let Some(row) = free_index[ga]
                        && row >= col
                    {
                        rows[col].push(row);
                    }
                }
            }
        }
    }
    let mut col_ptr = Vec::new();
    col_ptr.try_reserve_exact(n_free + 1).ok()?;
    col_ptr.push(0usize);
    let mut nnz = 0;
    for r in &mut rows {
        r.sort_unstable();
        r.dedup();
        nnz += r.len();
        col_ptr.push(nnz);
    }
    let mut row_idx = Vec::new();
    row_idx.try_reserve_exact(nnz).ok()?;
    for r in &rows {
        row_idx.extend_from_slice(r);
    }
    drop(rows);
    let mut values = Vec::new();
    values.try_reserve_exact(nnz).ok()?;
    values.resize(nnz, 0.0);
    let mut constrained_coupling = Vec::new();
    let mut local = [[0.0; 22]; 22];
    for ez in 0..nz {
        for es in 0..ns {
            let dofs = element_dofs(es, ez, n_qs, ns, n_u);
            stiffness(es, ez, &mut local);
            for (a, &ga) in dofs.iter().enumerate() {
                let Some(row) = free_index[ga] else { continue };
                for (b, &gb) in dofs.iter().enumerate() {
                    let v = local[a][b];
                    if v == 0.0 {
                        continue;
                    }
                    match free_index[gb] {
                        Some(col) if row >= col => {
                            let column = &row_idx[col_ptr[col]..col_ptr[col + 1]];
                            // Every nonzero entry is in the pattern (it comes from the same
                            // element pairs; the pressure block only when assembled).
                            let k = column.binary_search(&row).ok()?;
                            values[col_ptr[col] + k] += v;
                        }
                        Some(_) => {}
                        None => constrained_coupling.push((row, gb, v)),
                    }
                }
            }
        }
    }
    let symbolic = SymbolicSparseColMat::new_checked(n_free, n_free, col_ptr, None, row_idx);
    Some((SparseColMat::new(symbolic, values), constrained_coupling))
}

/// Which unknowns of a node a pass of the ordering takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pass {
    Displacement,
    Pressure,
}

/// The elimination order of the free unknowns: nested dissection on the tensor mesh (the
/// node grid cut recursively along a line of element vertices, which separates the
/// elements on its two sides; the two halves first, the line last; small regions column
/// by column), with the surface deflections `u_z(s, 0)` taken out and put last, so that
/// the factor's trailing block is the surface Schur complement (whose inverse is the
/// compliance). Returns the free indices in elimination order.
pub(crate) fn nested_dissection(
    n_qs: usize,
    n_qz: usize,
    ns: usize,
    n_u: usize,
    free_index: &[Option<usize>],
) -> Vec<usize> {
    let mut node_dofs: Vec<Vec<usize>> = vec![Vec::new(); n_qs * n_qz];
    let mut surface = Vec::new();
    let mut is_pressure = vec![false; free_index.len()];
    for (g, f) in free_index.iter().enumerate() {
        let Some(f) = f else { continue };
        is_pressure[*f] = g >= n_u;
        if g < 2 * n_qs && g % 2 == 1 {
            surface.push(*f);
            continue;
        }
        let node = if g < n_u {
            g / 2
        } else {
            let v = g - n_u;
            let (iv, jv) = (v % (ns + 1), v / (ns + 1));
            2 * jv * n_qs + 2 * iv
        };
        node_dofs[node].push(*f);
    }
    let mut order = Vec::with_capacity(free_index.len());
    let count = |i0: usize, i1: usize, j0: usize, j1: usize| -> usize {
        (j0..=j1)
            .map(|j| {
                (i0..=i1)
                    .map(|i| node_dofs[j * n_qs + i].len())
                    .sum::<usize>()
            })
            .sum()
    };
    // An even index strictly inside (a, b), nearest the middle.
    let cut = |a: usize, b: usize| -> Option<usize> {
        let mid = (a + b) / 2;
        [mid, mid + 1, mid.saturating_sub(1)]
            .into_iter()
            .find(|&m| m > a && m < b && m % 2 == 0)
    };
    fn visit(
        r: (usize, usize, usize, usize),
        count: &dyn Fn(usize, usize, usize, usize) -> usize,
        cut: &dyn Fn(usize, usize) -> Option<usize>,
        emit: &mut dyn FnMut(usize, usize, Pass),
    ) {
        let (i0, i1, j0, j1) = r;
        const LEAF: usize = 48;
        let split = if count(i0, i1, j0, j1) <= LEAF {
            None
        } else if i1 - i0 >= j1 - j0 {
            cut(i0, i1)
                .map(|m| (true, m))
                .or(cut(j0, j1).map(|m| (false, m)))
        } else {
            cut(j0, j1)
                .map(|m| (false, m))
                .or(cut(i0, i1).map(|m| (true, m)))
        };
        match split {
            None => {
                // Displacements before pressures: a pressure (zero on the diagonal) is
                // eliminated after displacements it couples to, so its pivot is not zero
                // (the 2D layer's far-field column has free pressures only).
                for pass in [Pass::Displacement, Pass::Pressure] {
                    for i in i0..=i1 {
                        for j in j0..=j1 {
                            emit(i, j, pass);
                        }
                    }
                }
            }
            Some((true, m)) => {
                visit((i0, m - 1, j0, j1), count, cut, emit);
                visit((m + 1, i1, j0, j1), count, cut, emit);
                for pass in [Pass::Displacement, Pass::Pressure] {
                    for j in j0..=j1 {
                        emit(m, j, pass);
                    }
                }
            }
            Some((false, m)) => {
                visit((i0, i1, j0, m - 1), count, cut, emit);
                visit((i0, i1, m + 1, j1), count, cut, emit);
                for pass in [Pass::Displacement, Pass::Pressure] {
                    for i in i0..=i1 {
                        emit(i, m, pass);
                    }
                }
            }
        }
    }
    visit(
        (0, n_qs - 1, 0, n_qz - 1),
        &count,
        &cut,
        &mut |i, j, pass| {
            let dofs = &node_dofs[j * n_qs + i];
            order.extend(
                dofs.iter()
                    .copied()
                    .filter(|&f| is_pressure[f] == (pass == Pass::Pressure)),
            );
        },
    );
    order.extend(surface);
    order
}

/// Global unknowns of element `(es, ez)`: 18 displacement (`u_s, u_z` at local node
/// `bs + 3 bz`) then 4 pressure (`cs + 2 cz`).
fn element_dofs(es: usize, ez: usize, n_qs: usize, ns: usize, n_u: usize) -> [usize; 22] {
    let mut dofs = [0; 22];
    for bz in 0..3 {
        for bs in 0..3 {
            let a = bs + 3 * bz;
            let node = (2 * ez + bz) * n_qs + 2 * es + bs;
            dofs[2 * a] = 2 * node;
            dofs[2 * a + 1] = 2 * node + 1;
        }
    }
    for cz in 0..2 {
        for cs in 0..2 {
            dofs[18 + cs + 2 * cz] = n_u + (ez + cz) * (ns + 1) + es + cs;
        }
    }
    dofs
}

/// Element integrals of the Taylor–Hood Stokes-like form on one rectangle.
struct ElementKernel {
    axisymmetric: bool,
    /// `G/lambda` (0: incompressible, no pressure block).
    inverse_lame: f64,
    rule_s: GaussRule,
    rule_z: GaussRule,
}

impl ElementKernel {
    fn new(axisymmetric: bool, inverse_lame: f64) -> Self {
        // The hoop term u_r v_r / r is not polynomial: one more point along r.
        Self {
            axisymmetric,
            inverse_lame,
            rule_s: GaussRule::new(if axisymmetric { 4 } else { 3 }),
            rule_z: GaussRule::new(3),
        }
    }

    /// Element matrix `[[A, B^T], [B, C]]` in the order of [`element_dofs`] (`C` is the
    /// compressible pressure block, zero for the incompressible slab).
    fn stiffness(&self, s: [f64; 2], z: [f64; 2], out: &mut [[f64; 22]; 22]) {
        for row in out.iter_mut() {
            row.fill(0.0);
        }
        let (hs, hz) = (s[1] - s[0], z[1] - z[0]);
        for (ts, ws) in self.rule_s.points.iter().zip(&self.rule_s.weights) {
            let (ls, dls) = (quadratic_basis(*ts), quadratic_basis_derivative(*ts));
            let r = s[0] + hs * ts;
            let m = if self.axisymmetric { r } else { 1.0 };
            for (tz, wz) in self.rule_z.points.iter().zip(&self.rule_z.weights) {
                let (lz, dlz) = (quadratic_basis(*tz), quadratic_basis_derivative(*tz));
                let dv = ws * wz * hs * hz * m;
                let mut n = [0.0; 9];
                let mut ns = [0.0; 9];
                let mut nz = [0.0; 9];
                for bz in 0..3 {
                    for bs in 0..3 {
                        let a = bs + 3 * bz;
                        n[a] = ls[bs] * lz[bz];
                        ns[a] = dls[bs] / hs * lz[bz];
                        nz[a] = ls[bs] * dlz[bz] / hz;
                    }
                }
                let pm = [
                    (1.0 - ts) * (1.0 - tz),
                    ts * (1.0 - tz),
                    (1.0 - ts) * tz,
                    ts * tz,
                ];
                let hoop = if self.axisymmetric { 1.0 / r } else { 0.0 };
                for a in 0..9 {
                    for b in 0..9 {
                        // 2 eps(u):eps(v) for u = N_a e_i, v = N_b e_j.
                        let ss =
                            2.0 * ns[a] * ns[b] + nz[a] * nz[b] + 2.0 * hoop * hoop * n[a] * n[b];
                        let zz = 2.0 * nz[a] * nz[b] + ns[a] * ns[b];
                        let sz = nz[a] * ns[b]; // u_s of a against v_z of b
                        out[2 * a][2 * b] += ss * dv;
                        out[2 * a + 1][2 * b + 1] += zz * dv;
                        out[2 * a][2 * b + 1] += sz * dv;
                        out[2 * a + 1][2 * b] += ns[a] * nz[b] * dv;
                    }
                    // -q div v.
                    let div_s = ns[a] + hoop * n[a];
                    for (k, q) in pm.iter().enumerate() {
                        let bs_ = -q * div_s * dv;
                        let bz_ = -q * nz[a] * dv;
                        out[18 + k][2 * a] += bs_;
                        out[2 * a][18 + k] += bs_;
                        out[18 + k][2 * a + 1] += bz_;
                        out[2 * a + 1][18 + k] += bz_;
                    }
                }
                if self.inverse_lame != 0.0 {
                    // -(G/lambda) q p: the relaxed constraint div u + p/lambda = 0.
                    for k in 0..4 {
                        for l in 0..4 {
                            out[18 + k][18 + l] -= self.inverse_lame * pm[k] * pm[l] * dv;
                        }
                    }
                }
            }
        }
    }
}
