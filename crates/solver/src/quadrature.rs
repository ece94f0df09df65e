//! Gauss–Legendre quadrature rules on the reference interval [0, 1].
//!
//! Owns the one-dimensional rules from which every element integral in the solver is built
//! (tensor products for the slab, plain rules for the surface load).

/// A quadrature rule on [0, 1]: `points[k]` with weights `weights[k]` (summing to 1).
#[derive(Debug, Clone)]
pub(crate) struct GaussRule {
    pub(crate) points: Vec<f64>,
    pub(crate) weights: Vec<f64>,
}

impl GaussRule {
    /// The `n`-point Gauss–Legendre rule on [0, 1], exact for polynomials of degree `2n - 1`.
    ///
    /// Nodes are found by Newton's method on the Legendre polynomial `P_n` from the
    /// Chebyshev-like initial guesses `cos(pi (k + 3/4) / (n + 1/2))`; cost `O(n^2)`.
    pub(crate) fn new(n: usize) -> Self {
        assert!(n >= 1, "a quadrature rule needs at least one point");
        let mut points = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for k in 0..n {
            let mut x = (std::f64::consts::PI * (k as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                // Evaluate P_n(x) and P_n'(x) by the three-term recurrence.
                let (mut p0, mut p1) = (1.0, x);
                for j in 2..=n {
                    let p2 = ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let pn = if n == 1 { x } else { p1 };
                let pnm1 = if n == 1 { 1.0 } else { p0 };
                dp = n as f64 * (x * pn - pnm1) / (x * x - 1.0);
                let dx = pn / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            // Map [-1, 1] -> [0, 1].
            points[n - 1 - k] = 0.5 * (x + 1.0);
            weights[n - 1 - k] = 1.0 / ((1.0 - x * x) * dp * dp);
        }
        Self { points, weights }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rules_integrate_polynomials_exactly() {
        for n in 1..=8 {
            let rule = GaussRule::new(n);
            assert!((rule.weights.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            for deg in 0..(2 * n) {
                let q: f64 = rule
                    .points
                    .iter()
                    .zip(&rule.weights)
                    .map(|(x, w)| w * x.powi(deg as i32))
                    .sum();
                let exact = 1.0 / (deg as f64 + 1.0);
                assert!((q - exact).abs() < 1e-14, "n={n} deg={deg}: {q} vs {exact}");
            }
            // And not exact one degree higher (the rule is Gauss, not something better; the
            // defect shrinks fast with n, so check where it is measurable).
            if n > 4 {
                continue;
            }
            let deg = 2 * n;
            let q: f64 = rule
                .points
                .iter()
                .zip(&rule.weights)
                .map(|(x, w)| w * x.powi(deg as i32))
                .sum();
            assert!((q - 1.0 / (deg as f64 + 1.0)).abs() > 1e-8);
        }
    }
}
