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
//! (`assembly::nested_dissection`): the factor's last supernode is then the surface Schur
//! complement, and the compliance is its inverse (a dense inverse of the surface size)
//! instead of a pair of triangular solves per surface node (faster, and the compliance
//! agrees with the solves to roundoff). The sparse LU with partial pivoting and COLAMD is
//! kept as [`Factorisation::Lu`], the checked fallback and the reference of the
//! equivalence tests in `elastic::factor`; it takes more memory and time, and its
//! compliance is only as symmetric as the LU (`docs/measurements.md`).
//!
//! Compressible slab ([`crate::material`]): the second row becomes
//! `-int q (div u + (G/lambda) p) m dV = 0`, i.e. the element matrix gains the pressure
//! block `C = -(G/lambda) int q_k q_l m dV` (bilinear pressure mass, same Gauss rule). It
//! is added only when `kappa > 0`, so the incompressible operator is unchanged bit for bit.
//!
//! Boundary conditions: `u = 0` at `z = 1` and at the wall `s = S`; at `s = 0`,
//! `u_r = 0` on the axis (axisymmetric) or the prescribed far-field profile (plane);
//! `z = 0` is a traction boundary (the fluid load).

mod assembly;
pub(crate) mod factor;
pub mod fourier;

use crate::error::SolverError;
use crate::material::Slab;
use crate::mesh::Mesh;
use crate::quadrature::GaussRule;
use assembly::{ElementGrid, ElementKernel, assemble_lower, nested_dissection};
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
        let order = Some(nested_dissection(n_qs, n_qz, ns, n_u, &free_index, 2));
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
        consistent_load(&self.mesh, self.free_index.len(), [4, 6], body, traction)
    }

    /// Values of the essential conditions (over all global unknowns) from a prescribed
    /// displacement `u(s, z)`; only the constrained entries are used by [`Self::solve`].
    pub fn essential_values(&self, u: impl Fn(f64, f64) -> [f64; 2]) -> Vec<f64> {
        nodal_values(&self.s_nodes, &self.z_nodes, self.free_index.len(), u)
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
        let surface = self.surface_deflections();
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
        self.compliance_by_solves(&self.surface_deflections())
    }

    /// `(surface node, free index)` of every free surface deflection `u_z(s, 0)`.
    fn surface_deflections(&self) -> Vec<(usize, usize)> {
        (0..self.s_nodes.len())
            .filter_map(|i| self.free_index[2 * i + 1].map(|f| (i, f)))
            .collect()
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

/// The consistent load vector (over `n_total` global unknowns, `C` displacement components
/// a Q2 node, node-major) of a body force `f(s, z)` and a surface traction `t(s)` on
/// `z = 0`, by tensor Gauss rules of `points[0]` points a direction in the elements and
/// `points[1]` along the surface, with the geometry's measure: [`SlabOperator`]'s
/// `(u_s, u_z)` and [`fourier::ModeOperator`]'s `(U_r, U_theta, U_z)`.
fn consistent_load<const C: usize>(
    mesh: &Mesh,
    n_total: usize,
    points: [usize; 2],
    body: impl Fn(f64, f64) -> [f64; C],
    traction: impl Fn(f64) -> [f64; C],
) -> Vec<f64> {
    let g = mesh.geometry;
    let (ns, nz) = (mesh.n_s(), mesh.n_z());
    let n_qs = 2 * ns + 1;
    let (sv, zv) = (&mesh.s_vertices, &mesh.z_vertices);
    let mut load = vec![0.0; n_total];
    let rule = GaussRule::new(points[0]);
    for ez in 0..nz {
        let (z0, hz) = (zv[ez], zv[ez + 1] - zv[ez]);
        for es in 0..ns {
            let (s0, hs) = (sv[es], sv[es + 1] - sv[es]);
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
                            let k = C * ((2 * ez + bz) * n_qs + 2 * es + bs);
                            let n = ns_[bs] * nz_[bz] * dv;
                            for (c, fc) in f.iter().enumerate() {
                                load[k + c] += fc * n;
                            }
                        }
                    }
                }
            }
        }
    }
    let surf = GaussRule::new(points[1]);
    for es in 0..ns {
        let (s0, hs) = (sv[es], sv[es + 1] - sv[es]);
        for (t, w) in surf.points.iter().zip(&surf.weights) {
            let s = s0 + hs * t;
            let tr = traction(s);
            let basis = quadratic_basis(*t);
            for (b, phi) in basis.iter().enumerate() {
                let k = C * (2 * es + b);
                for (c, tc) in tr.iter().enumerate() {
                    load[k + c] += tc * phi * w * hs * g.measure(s);
                }
            }
        }
    }
    load
}

/// A displacement field `u(s, z)` (`C` components) at every Q2 node, as values over
/// `n_total` global unknowns (pressures zero): the essential values of both operators.
fn nodal_values<const C: usize>(
    s_nodes: &[f64],
    z_nodes: &[f64],
    n_total: usize,
    u: impl Fn(f64, f64) -> [f64; C],
) -> Vec<f64> {
    let n_qs = s_nodes.len();
    let mut values = vec![0.0; n_total];
    for (j, &z) in z_nodes.iter().enumerate() {
        for (i, &s) in s_nodes.iter().enumerate() {
            let k = C * (j * n_qs + i);
            values[k..k + C].copy_from_slice(&u(s, z));
        }
    }
    values
}
