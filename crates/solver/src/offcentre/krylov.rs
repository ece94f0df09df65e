//! GMRES, right-preconditioned: solves the bordered Newton systems with the exact
//! Jacobian's products (one linearised flow each) and an earlier point's factorised
//! Jacobian as the preconditioner, so that a Jacobian is formed only when that
//! preconditioner stops being good enough.

/// What a solve gave: the solution, whether it met the tolerance, the iterations used.
pub(crate) struct Krylov {
    pub(crate) x: Vec<f64>,
    pub(crate) converged: bool,
    pub(crate) iterations: usize,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solves `A x = b` to `|b - A x| <= tolerance |b|` in at most `max_iterations` steps
/// (no restart), with `apply(v) = A v` and `precondition(v) ~ A^-1 v` (on the right:
/// the residual is the true one).
pub(crate) fn gmres(
    apply: impl Fn(&[f64]) -> Vec<f64>,
    precondition: impl Fn(&[f64]) -> Vec<f64>,
    b: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Krylov {
    let n = b.len();
    let beta = norm(b);
    if beta == 0.0 {
        return Krylov {
            x: vec![0.0; n],
            converged: true,
            iterations: 0,
        };
    }
    let mut basis: Vec<Vec<f64>> = vec![b.iter().map(|v| v / beta).collect()];
    let mut preconditioned: Vec<Vec<f64>> = Vec::new();
    // Hessenberg columns (after the rotations), the rotations and the rotated rhs.
    let mut h: Vec<Vec<f64>> = Vec::new();
    let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut g = vec![beta];
    let mut converged = false;
    let mut k = 0;
    while k < max_iterations {
        let z = precondition(&basis[k]);
        let mut w = apply(&z);
        preconditioned.push(z);
        let mut col = vec![0.0; k + 2];
        for (i, v) in basis.iter().enumerate() {
            let d: f64 = w.iter().zip(v).map(|(a, b)| a * b).sum();
            col[i] = d;
            for (wj, vj) in w.iter_mut().zip(v) {
                *wj -= d * vj;
            }
        }
        col[k + 1] = norm(&w);
        for i in 0..k {
            let t = cs[i] * col[i] + sn[i] * col[i + 1];
            col[i + 1] = -sn[i] * col[i] + cs[i] * col[i + 1];
            col[i] = t;
        }
        let r = (col[k] * col[k] + col[k + 1] * col[k + 1]).sqrt();
        let (c, s) = if r == 0.0 {
            (1.0, 0.0)
        } else {
            (col[k] / r, col[k + 1] / r)
        };
        col[k] = r;
        col[k + 1] = 0.0;
        cs.push(c);
        sn.push(s);
        g.push(-s * g[k]);
        g[k] *= c;
        let next_norm = {
            let l = norm(&w);
            if l > 0.0 {
                w.iter_mut().for_each(|v| *v /= l);
            }
            l
        };
        h.push(col);
        basis.push(w);
        k += 1;
        if g[k].abs() <= tolerance * beta || next_norm == 0.0 {
            converged = g[k].abs() <= tolerance * beta;
            break;
        }
    }
    // Back-substitution for the coefficients y, then x = sum y_i z_i.
    let mut y = vec![0.0; k];
    for i in (0..k).rev() {
        let mut v = g[i];
        for j in i + 1..k {
            v -= h[j][i] * y[j];
        }
        y[i] = if h[i][i] != 0.0 { v / h[i][i] } else { 0.0 };
    }
    let mut x = vec![0.0; n];
    for (yi, z) in y.iter().zip(&preconditioned) {
        for (xj, zj) in x.iter_mut().zip(z) {
            *xj += yi * zj;
        }
    }
    Krylov {
        x,
        converged,
        iterations: k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonsymmetric tridiagonal system, preconditioned by its diagonal, is solved to
    /// the tolerance (checked against the true residual).
    #[test]
    fn gmres_solves_a_nonsymmetric_system() {
        let n = 40;
        let apply = |v: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let left = if i > 0 { -1.3 * v[i - 1] } else { 0.0 };
                    let right = if i + 1 < n { -0.6 * v[i + 1] } else { 0.0 };
                    (3.0 + 0.05 * i as f64) * v[i] + left + right
                })
                .collect()
        };
        let precondition =
            |v: &[f64]| -> Vec<f64> { (0..n).map(|i| v[i] / (3.0 + 0.05 * i as f64)).collect() };
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin() + 1.0).collect();
        let k = gmres(apply, precondition, &b, 1e-12, 60);
        assert!(k.converged, "{} iterations", k.iterations);
        let r: Vec<f64> = apply(&k.x).iter().zip(&b).map(|(a, b)| b - a).collect();
        assert!(norm(&r) <= 1e-11 * norm(&b), "{:e}", norm(&r));
    }
}
