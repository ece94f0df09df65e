//! The slab operator's assembly on the tensor mesh: the Taylor–Hood element integrals
//! (`ElementKernel`), each element's global unknowns, the lower triangle assembled straight
//! into compressed columns, and the elimination order (nested dissection with the surface
//! deflections last).

use super::quadratic_basis;
use super::quadratic_basis_derivative;
use crate::quadrature::GaussRule;

/// The element grid of a mesh, as the assembly indexes it.
#[derive(Debug, Clone, Copy)]
pub(super) struct ElementGrid {
    pub(super) ns: usize,
    pub(super) nz: usize,
    pub(super) n_qs: usize,
    pub(super) n_u: usize,
}

/// The lower triangle of the operator in compressed columns (rows sorted in each column)
/// and the couplings of free rows to constrained columns, from `stiffness(es, ez, local)`
/// (each element's 22 x 22 matrix). `None` when out of memory.
#[allow(clippy::type_complexity)]
pub(super) fn assemble_lower(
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
    // Pattern: the rows of each column (lower part), gathered into one flat buffer (a
    // counting pass sizes each column's segment), then each segment sorted and
    // deduplicated into the compressed columns: no allocation per column.
    let for_each_lower_pair = |f: &mut dyn FnMut(usize, usize)| {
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
                            f(row, col);
                        }
                    }
                }
            }
        }
    };
    let mut start = Vec::new();
    start.try_reserve_exact(n_free + 1).ok()?;
    start.resize(n_free + 1, 0usize);
    for_each_lower_pair(&mut |_, col| start[col + 1] += 1);
    for c in 0..n_free {
        start[c + 1] += start[c];
    }
    let mut gathered = Vec::new();
    gathered.try_reserve_exact(start[n_free]).ok()?;
    gathered.resize(start[n_free], 0usize);
    let mut fill = start.clone();
    for_each_lower_pair(&mut |row, col| {
        gathered[fill[col]] = row;
        fill[col] += 1;
    });
    drop(fill);
    let mut col_ptr = Vec::new();
    col_ptr.try_reserve_exact(n_free + 1).ok()?;
    col_ptr.push(0usize);
    let mut row_idx = Vec::new();
    row_idx.try_reserve_exact(start[n_free]).ok()?;
    for c in 0..n_free {
        let segment = &mut gathered[start[c]..start[c + 1]];
        segment.sort_unstable();
        let mut last = None;
        for &r in segment.iter() {
            if last != Some(r) {
                row_idx.push(r);
                last = Some(r);
            }
        }
        col_ptr.push(row_idx.len());
    }
    drop(gathered);
    row_idx.shrink_to_fit();
    let nnz = row_idx.len();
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
/// compliance). `components` displacement components per node, the surface deflection
/// the last of them (2: `(u_s, u_z)`; 3 for an azimuthal mode, `(U_r, U_theta, U_z)`).
/// Returns the free indices in elimination order.
pub(super) fn nested_dissection(
    n_qs: usize,
    n_qz: usize,
    ns: usize,
    n_u: usize,
    free_index: &[Option<usize>],
    components: usize,
) -> Vec<usize> {
    let mut node_dofs: Vec<Vec<usize>> = vec![Vec::new(); n_qs * n_qz];
    let mut surface = Vec::new();
    let mut is_pressure = vec![false; free_index.len()];
    for (g, f) in free_index.iter().enumerate() {
        let Some(f) = f else { continue };
        is_pressure[*f] = g >= n_u;
        if g < components * n_qs && g % components == components - 1 {
            surface.push(*f);
            continue;
        }
        let node = if g < n_u {
            g / components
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
pub(super) struct ElementKernel {
    axisymmetric: bool,
    /// `G/lambda` (0: incompressible, no pressure block).
    inverse_lame: f64,
    rule_s: GaussRule,
    rule_z: GaussRule,
}

impl ElementKernel {
    pub(super) fn new(axisymmetric: bool, inverse_lame: f64) -> Self {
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
    ///
    /// Every integrand is a product of a function of `s` (basis values and derivatives
    /// along `s`, the measure `r` and the hoop factor `1/r`) and one of `z`, and the rule is
    /// the tensor product of a rule in `s` and one in `z`; so each entry is a sum of
    /// products of one-dimensional sums over the same points (sum factorisation): the same
    /// quadrature as point by point (`stiffness_by_quadrature`, tested equal to rounding),
    /// about ten times fewer operations.
    pub(super) fn stiffness(&self, s: [f64; 2], z: [f64; 2], out: &mut [[f64; 22]; 22]) {
        for row in out.iter_mut() {
            row.fill(0.0);
        }
        let (hs, hz) = (s[1] - s[0], z[1] - z[0]);
        // One-dimensional sums along s (with the weight hs m(s) of the measure):
        // dd = int N'_i N'_j, vv = int N_i N_j, hh = int N_i N_j / r^2, vd = int N_i N'_j,
        // and against the linear pressure shapes P_k: pd = int P_k (N'_j + N_j / r),
        // pv = int P_k N_j, pp = int P_k P_l.
        let mut dd = [[0.0; 3]; 3];
        let mut vv = [[0.0; 3]; 3];
        let mut hh = [[0.0; 3]; 3];
        let mut vd = [[0.0; 3]; 3];
        let mut pd = [[0.0; 3]; 2];
        let mut pv = [[0.0; 3]; 2];
        let mut pp = [[0.0; 2]; 2];
        for (ts, ws) in self.rule_s.points.iter().zip(&self.rule_s.weights) {
            let (l, dl0) = (quadratic_basis(*ts), quadratic_basis_derivative(*ts));
            let dl = [dl0[0] / hs, dl0[1] / hs, dl0[2] / hs];
            let r = s[0] + hs * ts;
            let m = if self.axisymmetric { r } else { 1.0 };
            let hoop = if self.axisymmetric { 1.0 / r } else { 0.0 };
            let w = ws * hs * m;
            let p = [1.0 - ts, *ts];
            for i in 0..3 {
                for j in 0..3 {
                    dd[i][j] += w * dl[i] * dl[j];
                    vv[i][j] += w * l[i] * l[j];
                    hh[i][j] += w * hoop * hoop * l[i] * l[j];
                    vd[i][j] += w * l[i] * dl[j];
                }
            }
            for k in 0..2 {
                for j in 0..3 {
                    pd[k][j] += w * p[k] * (dl[j] + hoop * l[j]);
                    pv[k][j] += w * p[k] * l[j];
                }
                for l2 in 0..2 {
                    pp[k][l2] += w * p[k] * p[l2];
                }
            }
        }
        // The same along z (weight hz).
        let mut zdd = [[0.0; 3]; 3];
        let mut zvv = [[0.0; 3]; 3];
        let mut zvd = [[0.0; 3]; 3];
        let mut zpv = [[0.0; 3]; 2];
        let mut zpd = [[0.0; 3]; 2];
        let mut zpp = [[0.0; 2]; 2];
        for (tz, wz) in self.rule_z.points.iter().zip(&self.rule_z.weights) {
            let (l, dl0) = (quadratic_basis(*tz), quadratic_basis_derivative(*tz));
            let dl = [dl0[0] / hz, dl0[1] / hz, dl0[2] / hz];
            let w = wz * hz;
            let p = [1.0 - tz, *tz];
            for i in 0..3 {
                for j in 0..3 {
                    zdd[i][j] += w * dl[i] * dl[j];
                    zvv[i][j] += w * l[i] * l[j];
                    zvd[i][j] += w * l[i] * dl[j];
                }
            }
            for k in 0..2 {
                for j in 0..3 {
                    zpv[k][j] += w * p[k] * l[j];
                    zpd[k][j] += w * p[k] * dl[j];
                }
                for l2 in 0..2 {
                    zpp[k][l2] += w * p[k] * p[l2];
                }
            }
        }
        for az in 0..3 {
            for as_ in 0..3 {
                let a = as_ + 3 * az;
                for bz in 0..3 {
                    for bs in 0..3 {
                        let b = bs + 3 * bz;
                        // 2 eps(u):eps(v) for u = N_a e_i, v = N_b e_j (N_a = N_as(s) N_az(z)).
                        let ds_ds = dd[as_][bs] * zvv[az][bz];
                        let dz_dz = vv[as_][bs] * zdd[az][bz];
                        out[2 * a][2 * b] += 2.0 * ds_ds + dz_dz + 2.0 * hh[as_][bs] * zvv[az][bz];
                        out[2 * a + 1][2 * b + 1] += 2.0 * dz_dz + ds_ds;
                        // d_z N_a d_s N_b, and d_s N_a d_z N_b.
                        out[2 * a][2 * b + 1] += vd[as_][bs] * zvd[bz][az];
                        out[2 * a + 1][2 * b] += vd[bs][as_] * zvd[az][bz];
                    }
                }
                // -q div v, q = P_ks(s) P_kz(z) for pressure k = ks + 2 kz.
                for kz in 0..2 {
                    for ks in 0..2 {
                        let k = ks + 2 * kz;
                        let bs_ = -pd[ks][as_] * zpv[kz][az];
                        let bz_ = -pv[ks][as_] * zpd[kz][az];
                        out[18 + k][2 * a] += bs_;
                        out[2 * a][18 + k] += bs_;
                        out[18 + k][2 * a + 1] += bz_;
                        out[2 * a + 1][18 + k] += bz_;
                    }
                }
            }
        }
        if self.inverse_lame != 0.0 {
            // -(G/lambda) q p: the relaxed constraint div u + p/lambda = 0.
            for kz in 0..2 {
                for ks in 0..2 {
                    for lz in 0..2 {
                        for ls in 0..2 {
                            out[18 + ks + 2 * kz][18 + ls + 2 * lz] -=
                                self.inverse_lame * pp[ks][ls] * zpp[kz][lz];
                        }
                    }
                }
            }
        }
    }

    /// [`stiffness`](Self::stiffness) point by point of the tensor rule: the reference the
    /// factorised sums are tested against.
    #[cfg(test)]
    pub(super) fn stiffness_by_quadrature(
        &self,
        s: [f64; 2],
        z: [f64; 2],
        out: &mut [[f64; 22]; 22],
    ) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The factorised sums equal the point-by-point quadrature to rounding, for the
    /// axisymmetric and the plane kernel, incompressible and compressible, on elements at
    /// the axis, in the corner grading and in a wide cell's long interior elements.
    #[test]
    fn the_factorised_element_matrix_is_the_quadrature_one() {
        let elements = [
            ([0.0, 0.01], [0.0, 0.05]),
            ([8.56, 8.57], [0.0, 1e-3]),
            ([3.0, 3.4], [0.2, 0.3]),
            ([400.0, 430.0], [0.9, 1.0]),
        ];
        let mut worst: f64 = 0.0;
        for axisymmetric in [true, false] {
            for inverse_lame in [0.0, 1e-3] {
                let kernel = ElementKernel::new(axisymmetric, inverse_lame);
                for (s, z) in elements {
                    let (mut fast, mut slow) = ([[0.0; 22]; 22], [[0.0; 22]; 22]);
                    kernel.stiffness(s, z, &mut fast);
                    kernel.stiffness_by_quadrature(s, z, &mut slow);
                    let scale = slow.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
                    for (a, b) in fast.iter().flatten().zip(slow.iter().flatten()) {
                        worst = worst.max((a - b).abs() / scale);
                    }
                    // Symmetric, as the operator is.
                    for i in 0..22 {
                        for j in 0..22 {
                            assert!((fast[i][j] - fast[j][i]).abs() <= 1e-14 * scale);
                        }
                    }
                }
            }
        }
        eprintln!("largest difference {worst:.2e} of the largest entry");
        assert!(worst < 1e-14, "{worst:e}");
    }
}
