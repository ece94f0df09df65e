//! The factorisation of the slab operator: the sparse `L B L^T` of the symmetric
//! indefinite matrix (AMD ordering, Bunch–Kaufman pivoting within supernodes), checked by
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
    /// faer's supernodal `L B L^T` with AMD ordering and Bunch–Kaufman pivoting within
    /// supernodes (the lower triangle only).
    Lblt,
}

/// The factorised operator: faer's sparse LU (partial pivoting, COLAMD), or the
/// symmetric indefinite `L B L^T` (AMD ordering, Bunch–Kaufman pivoting within
/// supernodes) of the same symmetric matrix.
pub(super) enum Factor {
    Lu(Lu<usize, f64>),
    Lblt {
        symbolic: faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
        values: Vec<f64>,
        subdiag: Vec<f64>,
        perm_fwd: Vec<usize>,
        perm_inv: Vec<usize>,
    },
}

/// The lower triangle of the symmetric operator as a compressed sparse matrix; the
/// triplets (with their duplicates) are freed as soon as it exists.
fn lower_matrix(
    n: usize,
    lower: Vec<Triplet<usize, usize, f64>>,
) -> Result<SparseColMat<usize, f64>, String> {
    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &lower)
        .map_err(|e| format!("{e:?}"))?;
    drop(lower);
    Ok(matrix)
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
fn lblt_factor(matrix: &SparseColMat<usize, f64>) -> Result<Factor, String> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::sparse::linalg::cholesky::{
        CholeskySymbolicParams, SymmetricOrdering, factorize_symbolic_cholesky,
    };
    let n = matrix.nrows();
    // Supernodal always: its Bunch–Kaufman pivoting handles the zero pressure diagonal,
    // which the simplicial LDL^T (no pivoting) cannot.
    let symbolic = factorize_symbolic_cholesky(
        matrix.symbolic(),
        faer::Side::Lower,
        SymmetricOrdering::Amd,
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
        let norm = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let x_norm = (0..n).fold(0.0f64, |m, i| m.max(x[(i, 0)].abs()));
        let e = norm(&r) / (norm(&row_sum) * x_norm + norm(&b));
        if e.is_finite() { e } else { f64::INFINITY }
    }

    /// Bytes of the factor's values (0 for the LU, whose storage faer keeps private).
    pub(super) fn value_bytes(&self) -> usize {
        match self {
            Factor::Lu(_) => 0,
            Factor::Lblt { values, .. } => 8 * values.len(),
        }
    }

    pub(super) fn solve_in_place(&self, rhs: faer::MatMut<'_, f64>) {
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

/// The factor by `kind` of the symmetric matrix whose lower triangle `lower` gives
/// (duplicates summed). An `L B L^T` whose pivoting, confined to supernodes, leaves one
/// solve's backward error above 1e-10 gives way to the LU (full partial pivoting). Errors
/// are faer's, debug-formatted (the caller words out-of-memory).
pub(super) fn factorise(
    kind: Factorisation,
    n: usize,
    lower: Vec<Triplet<usize, usize, f64>>,
) -> Result<Factor, String> {
    let matrix = lower_matrix(n, lower)?;
    match kind {
        Factorisation::Lu => lu_factor(&matrix),
        Factorisation::Lblt => {
            let f = lblt_factor(&matrix)?;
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
        }
    }
}
