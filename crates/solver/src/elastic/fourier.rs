//! The slab's response to a surface load that varies round the axis: one azimuthal
//! Fourier mode `m` of the axisymmetric slab (what `offcentre` loads it with).
//!
//! The slab is axisymmetric, so a load `P(r) cos(m theta)` on its surface gives the
//! displacement `(U_r(r, z) cos m theta, U_theta(r, z) sin m theta, U_z(r, z) cos m theta)`
//! and pressure `Pi(r, z) cos m theta`, and each mode is a 2D problem in `(r, z)` with
//! three displacement components on the same graded Taylor–Hood Q2–Q1 mesh. With those
//! fields the strains are
//!
//! ```text
//!   e_rr = U_r,r   e_thth = (U_r + m U_th)/r   e_zz = U_z,z      (times cos m theta)
//!   2 e_rz = U_r,z + U_z,r                                        (times cos m theta)
//!   2 e_rth = U_th,r - (U_th + m U_r)/r   2 e_thz = U_th,z - m U_z/r   (times sin m theta)
//!   div u = U_r,r + (U_r + m U_th)/r + U_z,z                      (times cos m theta)
//! ```
//!
//! and the weak form is the axisymmetric one of [`super`] (`int 2 e(u):e(v) r dr dz -
//! int p div v r dr dz`, the common factor `int cos^2 = int sin^2` of every term dropped,
//! as the load vector drops it), with `2 e:e = 2 (e_rr^2 + e_thth^2 + e_zz^2) + (2 e_rz)^2
//! + (2 e_rth)^2 + (2 e_thz)^2`.
//!
//! Axis conditions, from the regularity of the Cartesian field at `r = 0`:
//! * `m = 0`: `U_r = 0` and `U_theta = 0` (the torsion `U_theta` decouples and carries no
//!   load); `U_z` free. This is the operator of [`super::SlabOperator`] exactly.
//! * `m = 1`: `u_x = U_r cos^2 - U_th sin^2` and `u_y = (U_r + U_th) sin cos` must not
//!   depend on `theta` at the axis, so `U_theta = -U_r` there (one shared unknown); `U_z =
//!   0` (a `cos theta` profile is single-valued only if it vanishes).
//! * `m >= 2`: `U_r = U_theta = U_z = 0`.
//!
//! The base `z = 1` and the wall `r = R` are clamped (every component zero); the surface
//! `z = 0` carries the load. The operator is factorised as the axisymmetric one is: the
//! symmetric `L B L^T` in the tensor mesh's nested-dissection order with the surface
//! deflections `U_z(r, 0)` last, so the compliance is the inverse of the factor's
//! trailing block (with faer's sparse LU and one solve per surface node as the fallback
//! when the pivoting's backward error is too large).

use super::assembly::nested_dissection;
use super::factor::{Factor, Factorisation, factorise};
use super::{quadratic_basis, quadratic_basis_derivative};
use crate::error::SolverError;
use crate::material::Slab;
use crate::mesh::Mesh;
use crate::quadrature::GaussRule;
use faer::Mat;
use faer::sparse::{SparseColMat, Triplet};

/// Displacement components per node: `U_r`, `U_theta`, `U_z`.
const COMPONENTS: usize = 3;
/// Unknowns of one element: 9 nodes x 3 components, then the 4 vertex pressures.
const ELEMENT_DOFS: usize = 9 * COMPONENTS + 4;

/// Where a global unknown of the unconstrained layout goes in the factorised system.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// A free unknown, times a sign (the `m = 1` axis node's `U_theta` is `-U_r`).
    Free(usize, f64),
    /// Prescribed (its value moves to the right-hand side).
    Fixed,
}

/// One azimuthal mode of the slab operator, assembled and factorised.
pub struct ModeOperator {
    mesh: Mesh,
    mode: u32,
    s_nodes: Vec<f64>,
    z_nodes: Vec<f64>,
    slots: Vec<Slot>,
    n_free: usize,
    /// Entries coupling free rows to prescribed columns: `(row, global col, value)` (as
    /// [`super::SlabOperator`] keeps them), for the essential values' right-hand side.
    constrained_coupling: Vec<(usize, usize, f64)>,
    factor: Factor,
}

impl std::fmt::Debug for ModeOperator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModeOperator")
            .field("mode", &self.mode)
            .field("n_free", &self.n_free)
            .finish_non_exhaustive()
    }
}

impl ModeOperator {
    /// Assembles mode `mode` of the slab `slab` on the axisymmetric `mesh` and factorises
    /// it.
    pub fn new(mesh: Mesh, mode: u32, slab: Slab) -> Result<Self, SolverError> {
        if !mesh.geometry.is_axisymmetric() {
            return Err(SolverError::InvalidParameter {
                name: "mode",
                value: f64::from(mode),
                accepted: "azimuthal modes of the axisymmetric cell only (a finite aspect)".into(),
            });
        }
        let s_nodes = mesh.s_nodes();
        let z_nodes = mesh.z_nodes();
        let (n_qs, n_qz) = (s_nodes.len(), z_nodes.len());
        let (ns, nz) = (mesh.n_s(), mesh.n_z());
        let n_u = COMPONENTS * n_qs * n_qz;
        let n_total = n_u + (ns + 1) * (nz + 1);
        // Essential conditions and the m = 1 axis tie.
        let mut slots = vec![Slot::Free(usize::MAX, 1.0); n_total];
        let mut n_free = 0;
        let mut tied_r = None;
        for (g, slot) in slots.iter_mut().enumerate() {
            let (node, c) = (g / COMPONENTS, g % COMPONENTS);
            let (i, j) = (node % n_qs, node / n_qs);
            let clamped = g < n_u && (j == n_qz - 1 || i == n_qs - 1);
            let axis = g < n_u && i == 0 && !clamped;
            let fixed = clamped
                || (axis
                    && match mode {
                        0 => c != 2,
                        1 => c == 2,
                        _ => true,
                    });
            *slot = if fixed {
                Slot::Fixed
            } else if axis && mode == 1 && c == 1 {
                match tied_r {
                    Some(k) => Slot::Free(k, -1.0),
                    None => return Err(SolverError::Factorisation("axis tie".into())),
                }
            } else {
                n_free += 1;
                if axis && mode == 1 && c == 0 {
                    tied_r = Some(n_free - 1);
                }
                Slot::Free(n_free - 1, 1.0)
            };
        }
        let kernel = ModeKernel {
            mode: f64::from(mode),
            inverse_lame: slab.inverse_lame_ratio(),
            rule: GaussRule::new(4),
        };
        let mut constrained_coupling = Vec::new();
        let mut free = Vec::new();
        let mut local = [[0.0; ELEMENT_DOFS]; ELEMENT_DOFS];
        for ez in 0..nz {
            for es in 0..ns {
                kernel.stiffness(
                    [mesh.s_vertices[es], mesh.s_vertices[es + 1]],
                    [mesh.z_vertices[ez], mesh.z_vertices[ez + 1]],
                    &mut local,
                );
                let dofs = element_dofs(es, ez, n_qs, ns, n_u);
                for (a, &ga) in dofs.iter().enumerate() {
                    for (b, &gb) in dofs.iter().enumerate() {
                        let v = local[a][b];
                        if v == 0.0 {
                            continue;
                        }
                        match (slots[ga], slots[gb]) {
                            (Slot::Free(ra, sa), Slot::Free(rb, sb)) if ra >= rb => {
                                free.push(Triplet::new(ra, rb, sa * sb * v));
                            }
                            (Slot::Free(ra, sa), Slot::Fixed) => {
                                constrained_coupling.push((ra, gb, sa * v));
                            }
                            _ => {}
                        }
                    }
                }
            }
        }
        let failed = |e: String| SolverError::Factorisation(format!("mode {mode}: {e}"));
        let lower = SparseColMat::<usize, f64>::try_new_from_triplets(n_free, n_free, &free)
            .map_err(|e| failed(format!("{e:?}")))?;
        // The ordering sees each free unknown once: the tied axis U_theta is U_r's.
        let free_index: Vec<Option<usize>> = slots
            .iter()
            .map(|slot| match slot {
                Slot::Free(k, sign) if *sign > 0.0 => Some(*k),
                _ => None,
            })
            .collect();
        let order = nested_dissection(n_qs, n_qz, ns, n_u, &free_index, COMPONENTS);
        let factor = factorise(Factorisation::Lblt, lower, Some(order)).map_err(failed)?;
        Ok(Self {
            mesh,
            mode,
            s_nodes,
            z_nodes,
            slots,
            n_free,
            constrained_coupling,
            factor,
        })
    }

    /// The azimuthal mode `m`.
    pub fn mode(&self) -> u32 {
        self.mode
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Positions of the surface nodes (the Q2 nodes along `r`).
    pub fn surface_nodes(&self) -> &[f64] {
        &self.s_nodes
    }

    /// Number of free unknowns of the factorised system.
    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// Global index of component `c` (0: `U_r`, 1: `U_theta`, 2: `U_z`) at the Q2 node
    /// `(i, j)` (`i` along `r`, `j` along `z` from the surface).
    pub fn displacement_index(&self, i: usize, j: usize, c: usize) -> usize {
        COMPONENTS * (j * self.s_nodes.len() + i) + c
    }

    /// Number of global unknowns (before the essential conditions).
    pub fn n_total(&self) -> usize {
        self.slots.len()
    }

    /// The Q2 node positions along `r` and `z`.
    pub fn nodes(&self) -> (&[f64], &[f64]) {
        (&self.s_nodes, &self.z_nodes)
    }

    /// Consistent load vector (over all global unknowns) of a body force `f(r, z)` (mode
    /// coefficients `[F_r, F_theta, F_z]`) and a surface traction `t(r)` on `z = 0`.
    pub fn load_vector(
        &self,
        body: impl Fn(f64, f64) -> [f64; 3],
        traction: impl Fn(f64) -> [f64; 3],
    ) -> Vec<f64> {
        super::consistent_load(&self.mesh, self.n_total(), [5, 5], body, traction)
    }

    /// The essential values of a displacement field `u(r, z) = [U_r, U_theta, U_z]` (zero
    /// elsewhere; pressures zero), for [`Self::solve`].
    pub fn essential_values(&self, u: impl Fn(f64, f64) -> [f64; 3]) -> Vec<f64> {
        super::nodal_values(&self.s_nodes, &self.z_nodes, self.n_total(), u)
    }

    /// Solves for the whole field under `load` (global layout), with the prescribed
    /// unknowns at `essential` (global layout; `None`: zero). Returns every global
    /// unknown: the free ones solved, the prescribed ones as given, the tied axis
    /// `U_theta` as `-U_r`.
    pub fn solve(&self, load: &[f64], essential: Option<&[f64]>) -> Vec<f64> {
        let mut rhs = Mat::<f64>::zeros(self.n_free, 1);
        for (g, slot) in self.slots.iter().enumerate() {
            if let Slot::Free(k, sign) = slot {
                rhs[(*k, 0)] += sign * load[g];
            }
        }
        if let Some(values) = essential {
            // Move the prescribed columns to the right-hand side.
            for &(row, col, v) in &self.constrained_coupling {
                rhs[(row, 0)] -= v * values[col];
            }
        }
        let mut x = rhs;
        self.factor.solve_in_place(x.as_mut());
        self.slots
            .iter()
            .enumerate()
            .map(|(g, slot)| match slot {
                Slot::Free(k, sign) => sign * x[(*k, 0)],
                Slot::Fixed => essential.map_or(0.0, |v| v[g]),
            })
            .collect()
    }

    /// The dense surface compliance of the mode: column `i` is the normal deflection
    /// `U_z` of the surface nodes under a unit force on the `U_z` of surface node `i`
    /// (zero rows and columns at clamped or axis-fixed nodes). For `m = 0` it is
    /// [`super::SlabOperator::surface_compliance`].
    pub fn surface_compliance(&self) -> Mat<f64> {
        let n = self.s_nodes.len();
        let surface = self.surface_unknowns();
        // The surface deflections are eliminated last: the inverse of the factor's
        // trailing block is the compliance.
        if let Some((order, inverse)) = self.factor.trailing_inverse() {
            let mut position = vec![usize::MAX; self.n_free];
            for (p, &f) in order.iter().enumerate() {
                position[f] = p;
            }
            if surface.iter().flatten().all(|&k| position[k] != usize::MAX) {
                return Mat::from_fn(n, n, |row, col| match (surface[row], surface[col]) {
                    (Some(a), Some(b)) => inverse[(position[a], position[b])],
                    _ => 0.0,
                });
            }
        }
        self.surface_compliance_by_solves()
    }

    /// [`Self::surface_compliance`] by one solve per surface node (the fallback, and the
    /// check of the trailing-block inverse).
    pub fn surface_compliance_by_solves(&self) -> Mat<f64> {
        let n = self.s_nodes.len();
        let surface = self.surface_unknowns();
        let mut x = Mat::<f64>::zeros(self.n_free, n);
        for (i, k) in surface.iter().enumerate() {
            if let Some(k) = k {
                x[(*k, i)] = 1.0;
            }
        }
        self.factor.solve_in_place(x.as_mut());
        Mat::from_fn(n, n, |row, col| match (surface[row], surface[col]) {
            (Some(k), Some(_)) => x[(k, col)],
            _ => 0.0,
        })
    }

    /// The free index of each surface node's `U_z` (`None` where it is fixed).
    fn surface_unknowns(&self) -> Vec<Option<usize>> {
        (0..self.s_nodes.len())
            .map(|i| match self.slots[COMPONENTS * i + 2] {
                Slot::Free(k, _) => Some(k),
                Slot::Fixed => None,
            })
            .collect()
    }
}

/// The global unknowns of element `(es, ez)`: its 9 nodes' three components, then its 4
/// vertex pressures.
fn element_dofs(es: usize, ez: usize, n_qs: usize, ns: usize, n_u: usize) -> [usize; ELEMENT_DOFS] {
    let mut dofs = [0; ELEMENT_DOFS];
    for bz in 0..3 {
        for bs in 0..3 {
            let a = bs + 3 * bz;
            let node = (2 * ez + bz) * n_qs + 2 * es + bs;
            for c in 0..COMPONENTS {
                dofs[COMPONENTS * a + c] = COMPONENTS * node + c;
            }
        }
    }
    for cz in 0..2 {
        for cs in 0..2 {
            dofs[9 * COMPONENTS + cs + 2 * cz] = n_u + (ez + cz) * (ns + 1) + es + cs;
        }
    }
    dofs
}

/// The element integrals of mode `m` on one rectangle, by a tensor Gauss rule (4 x 4
/// points: the `1/r` of the hoop and shear terms makes the integrands rational, so no
/// rule is exact; the axisymmetric kernel's 4 x 3 is exact only for `m = 0`'s `r`-weighted
/// polynomials up to the hoop term).
pub(crate) struct ModeKernel {
    pub(crate) mode: f64,
    pub(crate) inverse_lame: f64,
    pub(crate) rule: GaussRule,
}

impl ModeKernel {
    /// The element matrix (`ELEMENT_DOFS` square, in [`element_dofs`] order).
    pub(crate) fn stiffness(
        &self,
        s: [f64; 2],
        z: [f64; 2],
        out: &mut [[f64; ELEMENT_DOFS]; ELEMENT_DOFS],
    ) {
        for row in out.iter_mut() {
            row.fill(0.0);
        }
        let m = self.mode;
        let (hs, hz) = (s[1] - s[0], z[1] - z[0]);
        let pu = 9 * COMPONENTS;
        for (ts, ws) in self.rule.points.iter().zip(&self.rule.weights) {
            let (ls, dls) = (quadratic_basis(*ts), quadratic_basis_derivative(*ts));
            let r = s[0] + hs * ts;
            for (tz, wz) in self.rule.points.iter().zip(&self.rule.weights) {
                let (lz, dlz) = (quadratic_basis(*tz), quadratic_basis_derivative(*tz));
                let dv = ws * wz * hs * hz * r;
                // Strain rows (e_rr, e_thth, e_zz, 2e_rz, 2e_rth, 2e_thz) and the
                // divergence of each element unknown's field.
                let mut strain = [[0.0; 6]; 9 * COMPONENTS];
                let mut div = [0.0; 9 * COMPONENTS];
                for bz in 0..3 {
                    for bs in 0..3 {
                        let a = bs + 3 * bz;
                        let n = ls[bs] * lz[bz];
                        let nr = dls[bs] / hs * lz[bz];
                        let nzz = ls[bs] * dlz[bz] / hz;
                        // U_r = N
                        strain[3 * a] = [nr, n / r, 0.0, nzz, -m * n / r, 0.0];
                        div[3 * a] = nr + n / r;
                        // U_theta = N
                        strain[3 * a + 1] = [0.0, m * n / r, 0.0, 0.0, nr - n / r, nzz];
                        div[3 * a + 1] = m * n / r;
                        // U_z = N
                        strain[3 * a + 2] = [0.0, 0.0, nzz, nr, 0.0, -m * n / r];
                        div[3 * a + 2] = nzz;
                    }
                }
                const WEIGHT: [f64; 6] = [2.0, 2.0, 2.0, 1.0, 1.0, 1.0];
                for a in 0..pu {
                    for b in 0..pu {
                        let e: f64 = (0..6)
                            .map(|k| WEIGHT[k] * strain[a][k] * strain[b][k])
                            .sum();
                        out[a][b] += e * dv;
                    }
                }
                let pm = [
                    (1.0 - ts) * (1.0 - tz),
                    ts * (1.0 - tz),
                    (1.0 - ts) * tz,
                    ts * tz,
                ];
                for (k, q) in pm.iter().enumerate() {
                    for a in 0..pu {
                        let v = -q * div[a] * dv;
                        out[pu + k][a] += v;
                        out[a][pu + k] += v;
                    }
                    if self.inverse_lame != 0.0 {
                        for (l, p) in pm.iter().enumerate() {
                            out[pu + k][pu + l] -= self.inverse_lame * q * p * dv;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Rigid motions of mode 1 strain nothing: the translation along x (`U_r = 1`,
    /// `U_theta = -1`) and the rotation about y (`U_r = z`, `U_theta = -z`, `U_z = -r`),
    /// element by element, on elements at the axis and away from it.
    #[test]
    fn mode_one_rigid_motions_strain_nothing() {
        let kernel = ModeKernel {
            mode: 1.0,
            inverse_lame: 0.0,
            rule: GaussRule::new(4),
        };
        let mut k = [[0.0; ELEMENT_DOFS]; ELEMENT_DOFS];
        for (s, z) in [([0.0, 0.3], [0.0, 0.2]), ([1.7, 2.1], [0.4, 0.9])] {
            kernel.stiffness(s, z, &mut k);
            let scale = k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
            let nodes = |t: f64, x: [f64; 2]| x[0] + t * (x[1] - x[0]);
            for motion in 0..2 {
                let mut u = [0.0; ELEMENT_DOFS];
                for bz in 0..3 {
                    for bs in 0..3 {
                        let a = bs + 3 * bz;
                        let (r, zz) = (nodes(0.5 * bs as f64, s), nodes(0.5 * bz as f64, z));
                        let f = if motion == 0 {
                            [1.0, -1.0, 0.0]
                        } else {
                            [zz, -zz, -r]
                        };
                        u[3 * a..3 * a + 3].copy_from_slice(&f);
                    }
                }
                for row in &k {
                    let f: f64 = row.iter().zip(&u).map(|(a, b)| a * b).sum();
                    assert!(f.abs() <= 1e-12 * scale, "motion {motion}: {f:e}");
                }
            }
        }
    }
}
