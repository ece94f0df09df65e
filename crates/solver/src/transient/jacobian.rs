//! The step Jacobian `J = J0 + alpha J1` of the implicit step: its O(n^2) build from the
//! structure of `K` and `Phi`, its storage (kept across the builds of a run) and its
//! sequential LU.

use super::*;

impl Transient<'_> {
    /// The step Jacobian at the point values `c`, `dc` of the current iterate, split as
    /// `J0 + alpha J1`: with `f = Phi^T (c q)` and `q = F - Phi (alpha w + beta)`,
    /// `df/dw = -alpha Phi^T C Phi + Phi^T D` (`C = diag(c)`, `D_pj = dc_p phi_j(s_p)`), so
    /// `J = I - K Phi^T D + alpha K Phi^T C Phi`. Both products with `K` are assembled in
    /// O(n^2) from the structure of `Phi` (a node's whole moment `m_l` at the points beyond
    /// its elements, its partial one inside them) with running sums of `K_il m_l` along
    /// each row of `K`: no dense O(n^3) product. The sums of all rows advance together,
    /// one contiguous column of `K` at a time, each in the order of its own row (the
    /// Jacobian is the same to the bit as built row by row, and twice as fast).
    ///
    /// `storage`, an earlier Jacobian of the same run, lends its matrices and its LU's
    /// storage, which are overwritten: no allocation per build.
    pub(super) fn build_jacobian(
        &self,
        alpha: f64,
        c: &[f64],
        dc: &[f64],
        storage: Option<StepJacobian>,
    ) -> StepJacobian {
        let n = self.w.len();
        let n_el = (n - 1) / 2;
        let kmat = self.problem.compliance();
        let k: MatRef<f64> = kmat.as_ref();
        let phi = &self.quad.partial;
        let moment = &self.quad.moment;
        let pressure_mode = self.supply.pressure_driven();
        let m = n + usize::from(pressure_mode);
        // Per element: sum c, sum c L_a, sum c L_a L_b, sum dc b_a, sum L_a dc b_b, with
        // L_a the partial moments of the element's nodes at the point and b_a its basis.
        let mut c_sum = vec![0.0; n_el + 2];
        let mut c_l = vec![[0.0; 3]; n_el];
        let mut c_ll = vec![[[0.0; 3]; 3]; n_el];
        let mut dc_b = vec![[0.0; 3]; n_el];
        let mut l_dc_b = vec![[[0.0; 3]; 3]; n_el];
        for p in 0..c.len() {
            let e = self.quad.element[p];
            let l = phi[p];
            let basis = self.quad.basis[p];
            c_sum[e] += c[p];
            for a in 0..3 {
                c_l[e][a] += c[p] * l[a];
                dc_b[e][a] += dc[p] * basis[a];
                for b in 0..3 {
                    c_ll[e][a][b] += c[p] * l[a] * l[b];
                    l_dc_b[e][a][b] += l[a] * dc[p] * basis[b];
                }
            }
        }
        // c_beyond[e] = sum of c over elements >= e (Phi^T C Phi_lj holds
        // m_l m_j c_beyond[max(l, j)/2 + 1] from the points beyond both nodes).
        let mut c_beyond = c_sum;
        for e in (0..n_el).rev() {
            c_beyond[e] += c_beyond[e + 1];
        }
        // Column by column, each a sweep over the rows of K at once (its columns are
        // contiguous): the running sums along a row of K are independent across the rows,
        // so a sweep updates them all together, in the same order as one row at a time.
        let (mut per_alpha, mut base, mut before, lu) = match storage {
            Some(j) if j.base.nrows() == m => {
                let (mut per_alpha, mut base) = (j.per_alpha, j.base);
                per_alpha.fill(0.0);
                base.fill(0.0);
                base.diagonal_mut().column_vector_mut().fill(1.0);
                (per_alpha, base, j.before, j.lu)
            }
            _ => (
                Mat::<f64>::zeros(m, m),
                Mat::<f64>::identity(m, m),
                Mat::<f64>::zeros(n, n + 1),
                SequentialLu::with_size(m),
            ),
        };
        // per_alpha: K Phi^T C Phi; base: I - K Phi^T D.
        // before[., l] = sum_{l' < l} K_.l' m_l'.
        before.col_as_slice_mut(0).fill(0.0);
        for l in 0..n {
            let (head, tail) = before.as_mut().split_at_col_mut(l + 1);
            let (previous, next) = (head.col(l), tail.col_mut(0));
            let k_col = kmat.col_as_slice(l);
            for ((nx, pv), kl) in next.iter_mut().zip(previous.iter()).zip(k_col) {
                *nx = pv + kl * moment[l];
            }
        }
        // Downwards in j: after = sum_{l' > j} K_.l' m_l' c_beyond(l'), cross = sum over
        // the elements beyond j's of K_.,2e'+a c_l[e'][a].
        let mut after = vec![0.0; n];
        let mut cross = vec![0.0; n];
        for j in (0..n).rev() {
            // Whole moments on both sides, and a partial moment at j's elements against
            // the whole moments of the nodes before them.
            let beyond = c_beyond[j / 2 + 1];
            let column = &mut per_alpha.col_as_slice_mut(j)[..n];
            for (((out, bf), af), cr) in column
                .iter_mut()
                .zip(before.col_as_slice(j + 1))
                .zip(&after)
                .zip(&cross)
            {
                *out = moment[j] * (beyond * bf + af + cr);
            }
            let k_col = kmat.col_as_slice(j);
            for (af, kl) in after.iter_mut().zip(k_col) {
                *af += kl * moment[j] * beyond;
            }
            if j % 2 == 0 && j / 2 < n_el {
                let e = j / 2;
                let (k0, k1, k2) = (
                    kmat.col_as_slice(j),
                    kmat.col_as_slice(j + 1),
                    kmat.col_as_slice(j + 2),
                );
                for (i, cr) in cross.iter_mut().enumerate() {
                    *cr += k0[i] * c_l[e][0] + k1[i] * c_l[e][1] + k2[i] * c_l[e][2];
                }
            }
        }
        // The partial moments at each element's own points.
        for e in 0..n_el {
            let (k0, k1, k2) = (
                kmat.col_as_slice(2 * e),
                kmat.col_as_slice(2 * e + 1),
                kmat.col_as_slice(2 * e + 2),
            );
            let bf = before.col_as_slice(2 * e);
            // Row i's `first before_i,2e + sum_b K_i,2e+b own[b]`, summed in that order.
            let part = |i: usize, first: f64, own: [f64; 3]| {
                let mut v = first * bf[i];
                v += k0[i] * own[0];
                v += k1[i] * own[1];
                v += k2[i] * own[2];
                v
            };
            for a in 0..3 {
                let alpha_own = [c_ll[e][0][a], c_ll[e][1][a], c_ll[e][2][a]];
                let alpha_col = &mut per_alpha.col_as_slice_mut(2 * e + a)[..n];
                for (i, out) in alpha_col.iter_mut().enumerate() {
                    *out += part(i, c_l[e][a], alpha_own);
                }
                let rest_own = [l_dc_b[e][0][a], l_dc_b[e][1][a], l_dc_b[e][2][a]];
                let rest_col = &mut base.col_as_slice_mut(2 * e + a)[..n];
                for (i, out) in rest_col.iter_mut().enumerate() {
                    *out -= part(i, dc_b[e][a], rest_own);
                }
            }
        }
        if pressure_mode {
            // The flux joins the unknowns: column dR/dF = -K Phi^T c - w_ff; the drop row
            // dR_F/dw_j = sum_p (dc_p phi_j(s_p) - alpha c_p Phi_j(s_p)); dR_F/dF = sum c.
            let mut phic = vec![0.0; n];
            self.add_cumulative_transpose_times(c, &mut phic);
            let kc = k * faer::ColRef::from_slice(&phic);
            for i in 0..n {
                base[(i, n)] = -kc[i] - self.far_field[i];
                per_alpha[(n, i)] = -phic[i];
            }
            for e in 0..n_el {
                for a in 0..3 {
                    base[(n, 2 * e + a)] += dc_b[e][a];
                }
            }
            // The supply's own dependence on F: a source's resistance, a pump's compliance
            // (at this alpha; a later alpha reuses it, an inexact Newton step).
            base[(n, n)] = c.iter().sum::<f64>()
                + match self.supply {
                    Supply::Source { resistance, .. } => resistance,
                    Supply::Pump { compliance, .. } => 1.0 / (compliance * alpha),
                    _ => 0.0,
                };
        }
        let mut lu = lu;
        lu.factorise_sum(&base, alpha, &per_alpha);
        StepJacobian {
            base,
            per_alpha,
            alpha,
            built_alpha: alpha,
            before,
            lu,
            fresh: true,
            usable: true,
        }
    }
}

/// The Jacobian is refactorised when the BDF coefficient `alpha` moved by more than this
/// fraction since its last factorisation (the iteration then still contracts by about
/// this): fewer factorisations for a few more Newton iterations, without moving the choke
/// times beyond the tolerance's time-step error (`docs/measurements.md`).
const ALPHA_DRIFT: f64 = 0.5;

/// The Jacobian of the implicit step `w - K f(w, alpha w + beta) - F w_ff = 0` at a state,
/// kept as `J0 + alpha J1` so a new step size (a new BDF coefficient `alpha`) costs one
/// dense factorisation, not a rebuild; rebuilt when Newton contracts slowly with it.
pub(super) struct StepJacobian {
    /// `J0` and `J1`.
    base: Mat<f64>,
    per_alpha: Mat<f64>,
    /// The alpha it was built at (a pump's row in `J0` holds `1/(C alpha)`).
    built_alpha: f64,
    /// The build's running sums `sum_{l' < l} K_il' m_l'` (column `l`), kept for the next
    /// build's storage.
    before: Mat<f64>,
    /// The `alpha` of the current factorisation.
    alpha: f64,
    lu: SequentialLu,
    /// Built during the current step's Newton iteration.
    pub(super) fresh: bool,
    /// False once Newton failed with it reused: the next iteration builds it again (in
    /// the same storage).
    pub(super) usable: bool,
}

impl StepJacobian {
    pub(super) fn needs_factorisation(&self, alpha: f64) -> bool {
        (alpha / self.alpha - 1.0).abs() > ALPHA_DRIFT
    }

    /// Whether it was built at `alpha` (a pump's row holds `1/(C alpha)`, which a
    /// refactorisation at another alpha would not move).
    pub(super) fn built_at(&self, alpha: f64) -> bool {
        self.built_alpha == alpha
    }

    pub(super) fn factorise(&mut self, alpha: f64) {
        self.lu.factorise_sum(&self.base, alpha, &self.per_alpha);
        self.alpha = alpha;
    }

    /// `J x = rhs` in place, from the LU of `J^T`.
    pub(super) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        self.lu.solve_transpose_in_place(rhs);
    }
}

/// The dense LU with partial pivoting of a step Jacobian (a hundred to a few hundred
/// unknowns), factorised and solved on the calling thread: faer's `PartialPivLu` takes the
/// global parallelism, whose fork-join costs more than it saves at this size (and the
/// runs of a characteristic are parallel already), and copies its two factors out of the
/// one in-place matrix. Its matrix, permutation and scratch are allocated once a run and
/// overwritten by every factorisation.
///
/// The matrix is the top `size` rows of a zeroed [`padded_rows`]`(size)`-row storage, so
/// that the rows below it in each column are zeros. A faer `Mat` pads its columns to the
/// SIMD alignment and leaves the padding uninitialised, and the AVX-512 kernels of the LU's
/// trailing products compute on those rows (masking the results out). Recycled heap memory
/// there often holds subnormal bit patterns (freed index arrays: a small integer read as
/// an `f64` is subnormal), and every FMA on a subnormal takes a microcode assist. That
/// made a run's LU up to about three times as slow, depending on what the process had
/// allocated before, with bit-identical results (`docs/measurements.md`).
pub(super) struct SequentialLu {
    storage: Mat<f64>,
    size: usize,
    forward: Vec<usize>,
    inverse: Vec<usize>,
    scratch: faer::dyn_stack::MemBuffer,
}

impl SequentialLu {
    /// Storage for `size x size` factorisations (nothing factorised yet).
    fn with_size(size: usize) -> Self {
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        let scratch =
            factor::lu_in_place_scratch::<usize, f64>(size, size, faer::Par::Seq, default()).or(
                solve::solve_transpose_in_place_scratch::<usize, f64>(size, 1, faer::Par::Seq),
            );
        Self {
            storage: Mat::zeros(padded_rows(size), size),
            size,
            forward: vec![0; size],
            inverse: vec![0; size],
            scratch: faer::dyn_stack::MemBuffer::new(scratch),
        }
    }

    /// Factorises `(base + alpha per_alpha)^T` (formed in the LU's own storage, row by
    /// row of the sum).
    fn factorise_sum(&mut self, base: &Mat<f64>, alpha: f64, per_alpha: &Mat<f64>) {
        use faer::dyn_stack::MemStack;
        use faer::linalg::lu::partial_pivoting::factor;
        let n = self.size;
        for i in 0..n {
            let out = &mut self.storage.col_as_slice_mut(i)[..n];
            for (j, o) in out.iter_mut().enumerate() {
                *o = base[(i, j)] + alpha * per_alpha[(i, j)];
            }
        }
        factor::lu_in_place(
            self.storage.as_mut().submatrix_mut(0, 0, n, n),
            &mut self.forward,
            &mut self.inverse,
            faer::Par::Seq,
            MemStack::new(&mut self.scratch),
            default(),
        );
    }

    /// `A^T x = rhs` in place (`A` the factorised matrix).
    fn solve_transpose_in_place(&mut self, rhs: &mut [f64]) {
        use faer::dyn_stack::MemStack;
        use faer::linalg::lu::partial_pivoting::solve;
        let n = self.size;
        let perm = faer::perm::PermRef::new_checked(&self.forward, &self.inverse, n);
        // The unit lower factor and the upper one share the in-place matrix; each
        // triangular solve reads only its own triangle.
        let lu = self.storage.as_ref().submatrix(0, 0, n, n);
        solve::solve_transpose_in_place(
            lu,
            lu,
            perm,
            faer::MatMut::from_column_major_slice_mut(rhs, n, 1),
            faer::Par::Seq,
            MemStack::new(&mut self.scratch),
        );
    }
}

/// Rows of the LU's storage for a `size x size` matrix: `size` rounded up to 16 `f64`s
/// (128 bytes, the largest alignment faer pads a column to), so that the padding below
/// the matrix is rows of the zeroed storage (see [`SequentialLu`]).
fn padded_rows(size: usize) -> usize {
    size.next_multiple_of(16)
}

fn default<T: Default>() -> T {
    T::default()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::{Geometry, MeshSpec};

    /// The LU factorises `(base + alpha per_alpha)^T` in the top `size` rows of its storage
    /// (its transposed solve then solves with the sum) and leaves the rows below them (the
    /// columns' padding) zeros, which is what keeps subnormal garbage out of
    /// faer's kernels.
    #[test]
    fn the_sequential_lu_solves_above_zeroed_padding_rows() {
        let n = 21;
        let base = Mat::<f64>::from_fn(n, n, |i, j| {
            if i == j {
                4.0
            } else {
                1.0 / (1.0 + (i + 2 * j) as f64)
            }
        });
        let per_alpha = Mat::<f64>::from_fn(n, n, |i, j| 0.1 * ((i * j) as f64).cos());
        let mut lu = SequentialLu::with_size(n);
        for alpha in [0.5, 2.0] {
            lu.factorise_sum(&base, alpha, &per_alpha);
            assert_eq!(lu.storage.nrows(), 32);
            for j in 0..n {
                assert!(lu.storage.col_as_slice(j)[n..].iter().all(|v| *v == 0.0));
            }
            let a = &base + alpha * &per_alpha;
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 + 1.0).sqrt()).collect();
            let mut x = rhs.clone();
            lu.solve_transpose_in_place(&mut x);
            let residual =
                (&a * faer::ColRef::from_slice(&x) - faer::ColRef::from_slice(&rhs)).norm_max();
            assert!(residual < 1e-13, "{residual:e}");
        }
    }

    /// The structured Jacobian equals the dense product it replaces,
    /// `I - K Phi^T [-alpha C Phi + D]`, at a deformed state.
    #[test]
    fn structured_step_jacobian_equals_the_dense_product() {
        let problem =
            SteadyProblem::new(Geometry::axisymmetric(4.0).unwrap(), MeshSpec::coarse()).unwrap();
        let t = Transient::new(&problem, Supply::Flux(5.0), TransientSettings::default()).unwrap();
        let (n, np) = (t.w.len(), t.quad.position.len());
        let h = 1e-3;
        let (alpha, beta) = t.bdf(h);
        // A bulge near the rim (the rim node stays fixed).
        let nodes = problem.nodes();
        let length = nodes[n - 1];
        let w: Vec<f64> = nodes
            .iter()
            .map(|s| 0.3 * (1.0 - s / length) - 0.5 * (s / length).powi(4) * (1.0 - s / length))
            .collect();
        let rate: Vec<f64> = w.iter().zip(&beta).map(|(w, b)| alpha * w + b).collect();
        let (mut c, mut dc, mut q) = (vec![0.0; np], vec![0.0; np], vec![0.0; np]);
        t.point_values(&w, &rate, 5.0, &mut c, &mut dc, &mut q)
            .unwrap();
        let mut jac = t.build_jacobian(alpha, &c, &dc, None);
        let structured = &jac.base + alpha * &jac.per_alpha;
        let phi = &t.quad.cumulative();
        let mut scaled = Mat::<f64>::zeros(np, n);
        for p in 0..np {
            let e = t.quad.element[p];
            for j in 0..n {
                scaled[(p, j)] = -alpha * c[p] * phi[(p, j)];
            }
            for a in 0..3 {
                scaled[(p, 2 * e + a)] += dc[p] * t.quad.basis[p][a];
            }
        }
        let jf = phi.transpose() * &scaled;
        let k = problem.compliance();
        let dense = Mat::<f64>::identity(n, n) - k * &jf;
        let scale = dense.norm_max();
        let diff = (&structured - &dense).norm_max();
        assert!(diff <= 1e-9 * scale, "{diff:e} of {scale:e}");
        // And its solve (the sequential LU of the transpose) inverts the dense matrix.
        let rhs = Mat::<f64>::from_fn(n, 2, |i, j| ((i * (j + 3)) as f64).sin());
        let mut x = rhs.clone();
        for j in 0..2 {
            jac.solve_in_place(x.col_as_slice_mut(j));
        }
        let residual = (&dense * &x - &rhs).norm_max();
        assert!(
            residual <= 1e-10 * rhs.norm_max() * scale * x.norm_max().max(1.0),
            "{residual:e}"
        );
    }
}
