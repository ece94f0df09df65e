//! The factorisation of the slab operator: the sparse `L B L^T` of the symmetric
//! indefinite matrix (the caller's elimination order, else AMD; Bunch–Kaufman pivoting
//! within supernodes) and the inverse of its trailing block (the compliance), checked by
//! the backward error of one solve, with faer's sparse LU as the fallback and as the
//! reference the `L B L^T` is tested against.

use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Lu;
use faer::sparse::{SparseColMat, Triplet};

/// Which factorisation of the symmetric indefinite operator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Factorisation {
    /// faer's sparse LU with partial pivoting and a COLAMD column ordering.
    Lu,
    /// faer's supernodal `L B L^T` in the caller's order (else AMD) and Bunch–Kaufman
    /// pivoting within supernodes (the lower triangle only).
    Lblt,
}

/// The factorised operator: faer's sparse LU (partial pivoting, COLAMD), or the
/// symmetric indefinite `L B L^T` (given order or AMD, Bunch–Kaufman pivoting within
/// supernodes) of the same symmetric matrix.
pub(crate) enum Factor {
    Lu(Lu<usize, f64>),
    Lblt {
        symbolic: faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
        values: Vec<f64>,
        subdiag: Vec<f64>,
        perm_fwd: Vec<usize>,
        perm_inv: Vec<usize>,
    },
}

/// Calls `f(row, col, value)` for every stored entry of the lower triangle `lower`.
fn for_each_lower(lower: &SparseColMat<usize, f64>, mut f: impl FnMut(usize, usize, f64)) {
    for j in 0..lower.ncols() {
        let rows = lower.symbolic().row_idx_of_col_raw(j);
        for (&i, &v) in rows.iter().zip(lower.val_of_col(j)) {
            f(i, j, v);
        }
    }
}

/// faer's sparse LU of the whole symmetric matrix, rebuilt from its lower triangle.
fn lu_factor(lower: &SparseColMat<usize, f64>) -> Result<Factor, String> {
    let n = lower.nrows();
    let mut full = Vec::new();
    full.try_reserve_exact(2 * lower.compute_nnz())
        .map_err(|_| "OutOfMemory".to_string())?;
    for_each_lower(lower, |i, j, v| {
        full.push(Triplet::new(i, j, v));
        if i != j {
            full.push(Triplet::new(j, i, v));
        }
    });
    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &full)
        .map_err(|e| format!("{e:?}"))?;
    drop(full);
    Ok(Factor::Lu(matrix.sp_lu().map_err(|e| format!("{e:?}"))?))
}

/// The `L B L^T` factor of the symmetric matrix whose lower triangle is `matrix`.
/// Errors are faer's, debug-formatted (the caller words out-of-memory).
fn lblt_factor(
    matrix: &SparseColMat<usize, f64>,
    order: Option<&[usize]>,
) -> Result<Factor, String> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::sparse::linalg::cholesky::{
        CholeskySymbolicParams, SymmetricOrdering, factorize_symbolic_cholesky,
    };
    let n = matrix.nrows();
    let inv: Option<Vec<usize>> = order.map(|fwd| {
        let mut inv = vec![0usize; n];
        for (k, &f) in fwd.iter().enumerate() {
            inv[f] = k;
        }
        inv
    });
    let ordering = match (order, &inv) {
        (Some(fwd), Some(inv)) => {
            SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(fwd, inv, n))
        }
        _ => SymmetricOrdering::Amd,
    };
    // Supernodal always: its Bunch–Kaufman pivoting handles the zero pressure diagonal,
    // which the simplicial LDL^T (no pivoting) cannot.
    let symbolic = factorize_symbolic_cholesky(
        matrix.symbolic(),
        faer::Side::Lower,
        ordering,
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold:
                faer::sparse::linalg::SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        },
    )
    .map_err(|e| format!("{e:?}"))?;
    // The factor is the big allocation: made fallibly, so that running out of memory is
    // an error with the size, not an abort.
    let zeros = |len: usize| -> Result<Vec<f64>, String> {
        let mut v = Vec::new();
        v.try_reserve_exact(len)
            .map_err(|_| "OutOfMemory".to_string())?;
        v.resize(len, 0.0);
        Ok(v)
    };
    let mut values = zeros(symbolic.len_val())?;
    let mut subdiag = zeros(n)?;
    let (mut perm_fwd, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
    let par = faer::Par::Seq;
    let mut mem = MemBuffer::try_new(
        symbolic.factorize_numeric_intranode_lblt_scratch::<f64>(par, Default::default()),
    )
    .map_err(|_| "OutOfMemory".to_string())?;
    symbolic.factorize_numeric_intranode_lblt(
        &mut values,
        &mut subdiag,
        &mut perm_fwd,
        &mut perm_inv,
        matrix.as_ref(),
        faer::Side::Lower,
        par,
        MemStack::new(&mut mem),
        Default::default(),
    );
    Ok(Factor::Lblt {
        symbolic,
        values,
        subdiag,
        perm_fwd,
        perm_inv,
    })
}

impl Factor {
    /// Backward error of one solve, `|A x - b|_inf / (|A|_inf |x|_inf + |b|_inf)` for a
    /// fixed right-hand side (infinite if anything is not finite), `A` the symmetric
    /// matrix whose lower triangle is `lower`.
    fn residual(&self, lower: &SparseColMat<usize, f64>) -> f64 {
        let n = lower.nrows();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64 / 7.0).collect();
        let mut x = Mat::<f64>::zeros(n, 1);
        for (i, v) in b.iter().enumerate() {
            x[(i, 0)] = *v;
        }
        self.solve_in_place(x.as_mut());
        let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
        let mut row_sum = vec![0.0; n];
        for_each_lower(lower, |i, j, v| {
            r[i] += v * x[(j, 0)];
            row_sum[i] += v.abs();
            if i != j {
                r[j] += v * x[(i, 0)];
                row_sum[j] += v.abs();
            }
        });
        // A non-finite solution fails outright (`f64::max` would pass over a NaN).
        if (0..n).any(|i| !x[(i, 0)].is_finite()) {
            return f64::INFINITY;
        }
        let norm = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let x_norm = (0..n).fold(0.0f64, |m, i| m.max(x[(i, 0)].abs()));
        let e = norm(&r) / (norm(&row_sum) * x_norm + norm(&b));
        if e.is_finite() { e } else { f64::INFINITY }
    }

    /// The inverse of the factor's last supernode block, `(L_22 B_22 L_22^T)^{-1}`, which
    /// is the trailing block of the inverse of the whole matrix, with the free index of
    /// each of its rows (in the order of the block). `None` for the LU, a simplicial
    /// factor, or a last supernode with rows below it.
    pub(crate) fn trailing_inverse(&self) -> Option<(Vec<usize>, Mat<f64>)> {
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;
        use faer::sparse::linalg::cholesky::supernodal::SupernodalIntranodeLbltRef;
        let Factor::Lblt {
            symbolic,
            values,
            subdiag,
            perm_fwd,
            perm_inv,
        } = self
        else {
            return None;
        };
        let SymbolicCholeskyRaw::Supernodal(sup) = symbolic.raw() else {
            return None;
        };
        let n = symbolic.nrows();
        let pivots = faer::perm::PermRef::new_checked(perm_fwd, perm_inv, n);
        let f = SupernodalIntranodeLbltRef::new(sup, values, subdiag, pivots);
        let s = f.supernode(sup.n_supernodes().checked_sub(1)?);
        if !s.pattern().is_empty() {
            return None;
        }
        let (p0, m) = (s.start(), n - s.start());
        // Position i of the factor is the free index fill[pivot[i]] (as in faer's solve).
        let fill = symbolic.perm().map(|p| p.arrays().0);
        let order: Vec<usize> = (p0..n)
            .map(|i| fill.map_or(perm_fwd[i], |f| f[perm_fwd[i]]))
            .collect();
        let block = s.val();
        // W = L_22^{-1}.
        let mut w = Mat::<f64>::identity(m, m);
        faer::linalg::triangular_solve::solve_unit_lower_triangular_in_place(
            block,
            w.as_mut(),
            faer::Par::Seq,
        );
        // Z = B_22^{-1} W, with B's 1x1 and 2x2 pivots as faer's solve applies them.
        let mut z = w.clone();
        let mut idx = 0;
        while idx < m {
            let sub = subdiag[p0 + idx];
            if sub == 0.0 {
                let d = 1.0 / block[(idx, idx)];
                for j in 0..m {
                    z[(idx, j)] *= d;
                }
                idx += 1;
            } else {
                let d21 = 1.0 / sub;
                let d11 = d21 * block[(idx, idx)];
                let d22 = d21 * block[(idx + 1, idx + 1)];
                let denom = 1.0 / (d11 * d22 - 1.0);
                for j in 0..m {
                    let xk = z[(idx, j)] * d21;
                    let xk1 = z[(idx + 1, j)] * d21;
                    z[(idx, j)] = (d22 * xk - xk1) * denom;
                    z[(idx + 1, j)] = (d11 * xk1 - xk) * denom;
                }
                idx += 2;
            }
        }
        // T = W^T Z.
        let mut t = Mat::<f64>::zeros(m, m);
        faer::linalg::matmul::matmul(
            t.as_mut(),
            faer::Accum::Replace,
            w.transpose(),
            z.as_ref(),
            1.0,
            faer::Par::Seq,
        );
        Some((order, t))
    }

    /// Bytes of the factor's values (0 for the LU, whose storage faer keeps private).
    pub(crate) fn value_bytes(&self) -> usize {
        match self {
            Factor::Lu(_) => 0,
            Factor::Lblt { values, .. } => 8 * values.len(),
        }
    }

    pub(crate) fn solve_in_place(&self, rhs: faer::MatMut<'_, f64>) {
        match self {
            Factor::Lu(lu) => lu.solve_in_place(rhs),
            Factor::Lblt {
                symbolic,
                values,
                subdiag,
                perm_fwd,
                perm_inv,
            } => {
                use faer::dyn_stack::{MemBuffer, MemStack};
                use faer::sparse::linalg::cholesky::IntranodeLbltRef;
                let n = symbolic.nrows();
                let perm = faer::perm::PermRef::new_checked(perm_fwd, perm_inv, n);
                let f = IntranodeLbltRef::new(symbolic, values, subdiag, perm);
                let k = rhs.ncols();
                let mut mem = MemBuffer::new(f.solve_in_place_scratch::<f64>(k, faer::Par::Seq));
                f.solve_in_place_with_conj(
                    faer::Conj::No,
                    rhs,
                    faer::Par::Seq,
                    MemStack::new(&mut mem),
                );
            }
        }
    }
}

/// The factor by `kind` of the symmetric matrix whose lower triangle is `matrix`, in the
/// elimination `order` (free indices, first eliminated first; AMD when `None`). An
/// `L B L^T` whose pivoting, confined to supernodes, leaves one solve's backward error
/// above 1e-10 gives way to the LU (full partial pivoting). Errors are faer's,
/// debug-formatted (the caller words out-of-memory).
pub(crate) fn factorise(
    kind: Factorisation,
    matrix: SparseColMat<usize, f64>,
    order: Option<Vec<usize>>,
) -> Result<Factor, String> {
    match kind {
        Factorisation::Lu => lu_factor(&matrix),
        Factorisation::Lblt => {
            let f = lblt_factor(&matrix, order.as_deref())?;
            if f.residual(&matrix) <= 1e-10 {
                Ok(f)
            } else {
                lu_factor(&matrix)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elastic::SlabOperator;
    use crate::material::Slab;
    use crate::mesh::Mesh;
    use crate::mesh::{Geometry, Grading, MeshSpec};

    #[test]
    fn lblt_and_lu_give_the_same_compliance() {
        let incompressible = Slab::INCOMPRESSIBLE;
        let compressible = Slab::compressible(1e-3).unwrap();
        for (geometry, slab, spec) in [
            (
                Geometry::axisymmetric(8.57).unwrap(),
                incompressible,
                MeshSpec::default_mesh(),
            ),
            (
                Geometry::axisymmetric(0.5).unwrap(),
                incompressible,
                MeshSpec::default_mesh(),
            ),
            (
                Geometry::axisymmetric(200.0).unwrap(),
                incompressible,
                MeshSpec::coarse(),
            ),
            (
                Geometry::axisymmetric(8.57).unwrap(),
                compressible,
                MeshSpec::default_mesh(),
            ),
            (
                Geometry::boundary_layer(8.0).unwrap(),
                incompressible,
                MeshSpec::default_mesh(),
            ),
        ] {
            let a = geometry.aspect();
            let mesh = Mesh::new(geometry, spec, &Grading::default()).unwrap();
            let lu_op =
                SlabOperator::with_factorisation(mesh.clone(), slab, Factorisation::Lu).unwrap();
            let lblt_op =
                SlabOperator::with_factorisation(mesh, slab, Factorisation::Lblt).unwrap();
            assert!(
                matches!(lblt_op.factor, Factor::Lblt { .. }),
                "A = {a}: fell back to LU"
            );
            let (lu, lblt) = (lu_op.surface_compliance(), lblt_op.surface_compliance());
            // (f64::max passes over a NaN: every entry must be a number first.)
            for m in [&lu, &lblt] {
                assert!(
                    (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)].is_finite())),
                    "A = {a}: a compliance entry is not finite"
                );
            }
            // The L B L^T compliance comes from the inverse of the factor's trailing block;
            // one solve per surface node (the way it was computed before) gives the same.
            let by_solves = lblt_op.surface_compliance_by_solves();
            let trailing = lblt_op
                .factor
                .trailing_inverse()
                .expect("the surface deflections are the last supernode");
            assert!(trailing.0.len() + 1 >= lblt.nrows(), "A = {a}");
            let scale = (0..lu.nrows())
                .map(|i| lu[(i, i)].abs())
                .fold(0.0, f64::max);
            let (mut diff, mut asym_lu, mut asym_lblt) = (0.0f64, 0.0f64, 0.0f64);
            for i in 0..lu.nrows() {
                for j in 0..lu.ncols() {
                    diff = diff.max((lu[(i, j)] - lblt[(i, j)]).abs());
                    asym_lu = asym_lu.max((lu[(i, j)] - lu[(j, i)]).abs());
                    asym_lblt = asym_lblt.max((lblt[(i, j)] - lblt[(j, i)]).abs());
                }
            }
            eprintln!(
                "A = {a}: max |K_lu - K_lblt| / max K_ii = {:.2e}; asymmetry {:.2e} (LU), {:.2e} (LBLT)",
                diff / scale,
                asym_lu / scale,
                asym_lblt / scale
            );
            assert!(diff <= 1e-10 * scale, "A = {a}: {}", diff / scale);
            let mut by_solves_diff = 0.0f64;
            for i in 0..lblt.nrows() {
                for j in 0..lblt.ncols() {
                    by_solves_diff = by_solves_diff.max((lblt[(i, j)] - by_solves[(i, j)]).abs());
                }
            }
            eprintln!(
                "A = {a}: trailing block against solves {:.2e} (block of {})",
                by_solves_diff / scale,
                trailing.0.len()
            );
            assert!(
                by_solves_diff <= 1e-12 * scale,
                "A = {a}: {}",
                by_solves_diff / scale
            );
        }
    }
}
