// The regression models: Chebyshev series in a mapped inverse aspect ratio, fitted by
// linfa's ordinary least squares, with the basis chosen by cross-validation. Shared by
// the build script (which fits the embedded tables) and the library (run-time fits).
//
// Feature variable. C(A) runs from ~55 at A = 0.5 (C ~ A^-2 for shallow-walled cells)
// to ~1.40 at A = inf (C ~ Lambda_c - 0.84/A), with a shallow minimum near A = 17. A
// polynomial in `1/A` alone packs all of A > 5 into the last tenth of its interval; the
// variable `t = 1/(A + k)` keeps the `1/A` behaviour at large A but spreads the small-A
// rows out. The shift `k` and the degree are chosen together by leave-one-out error.
// Values are fitted in logarithm (all tabulated quantities are positive), so errors are
// relative errors.

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("{quantity}: {points} points are too few for any candidate basis")]
    TooFewPoints {
        quantity: &'static str,
        points: usize,
    },
    #[error("{quantity}: least squares failed ({reason})")]
    LeastSquares {
        quantity: &'static str,
        reason: String,
    },
    #[error("{reason}")]
    Branches { reason: String },
    #[error("{quantity}: value {value} at A = {aspect} is not positive (fits are in logarithm)")]
    NotPositive {
        quantity: &'static str,
        aspect: f64,
        value: f64,
    },
}

/// The mapped feature variable `t = 1/(A + k)` (`0` for the 2D limit).
pub(crate) fn inverse_shifted(aspect: f64, shift: f64) -> f64 {
    if aspect.is_infinite() {
        0.0
    } else {
        1.0 / (aspect + shift)
    }
}

/// `sum c_k T_k(x)` by Clenshaw's recurrence.
pub(crate) fn clenshaw(c: &[f64], x: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c.iter().skip(1).rev() {
        let b0 = 2.0 * x * b1 - b2 + ck;
        b2 = b1;
        b1 = b0;
    }
    c.first().copied().unwrap_or(0.0) + x * b1 - b2
}

/// `d/dx sum c_k T_k(x) = sum k c_k U_{k-1}(x)`.
pub(crate) fn clenshaw_derivative(c: &[f64], x: f64) -> f64 {
    let (mut u_prev, mut u) = (0.0, 1.0); // U_{-1}, U_0
    let mut sum = 0.0;
    for (k, &ck) in c.iter().enumerate().skip(1) {
        sum += k as f64 * ck * u;
        let next = 2.0 * x * u - u_prev;
        u_prev = u;
        u = next;
    }
    sum
}

/// A fitted one-dimensional model `ln y(A) = sum c_k T_k(map(t(A)))`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SeriesModel {
    /// Shift `k` of `t = 1/(A + k)`.
    pub shift: f64,
    /// The fitted rows' range of `t`, mapped onto [-1, 1].
    pub t_min: f64,
    pub t_max: f64,
    /// Chebyshev coefficients of `ln y`.
    pub coefficients: Vec<f64>,
}

impl SeriesModel {
    fn x(&self, aspect: f64) -> f64 {
        let t = inverse_shifted(aspect, self.shift);
        2.0 * (t - self.t_min) / (self.t_max - self.t_min) - 1.0
    }

    /// `y(A)`.
    #[inline]
    pub fn value(&self, aspect: f64) -> f64 {
        clenshaw(&self.coefficients, self.x(aspect)).exp()
    }

    /// `dln y/dln A` (zero in the 2D limit, where `y` tends to a constant like `1/A`).
    pub fn log_slope(&self, aspect: f64) -> f64 {
        if aspect.is_infinite() {
            return 0.0;
        }
        let t = inverse_shifted(aspect, self.shift);
        let dx_dt = 2.0 / (self.t_max - self.t_min);
        let dt_da = -t * t;
        clenshaw_derivative(&self.coefficients, self.x(aspect)) * dx_dt * dt_da * aspect
    }
}

/// What was tried and what it gave, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    pub shift: f64,
    pub degree: usize,
    pub loo_max_relative: f64,
}

/// A fitted series and how well it fits.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SeriesFit {
    pub quantity: &'static str,
    pub model: SeriesModel,
    pub degree: usize,
    /// Largest and root-mean-square relative leave-one-out error (each row predicted by
    /// the fit to all the others).
    pub loo_max_relative: f64,
    pub loo_rms_relative: f64,
    /// Largest relative residual of the fit on its own rows.
    pub residual_max_relative: f64,
    /// Per row: aspect, value, fitted value, relative residual, relative LOO error.
    pub rows: Vec<[f64; 5]>,
    /// The best few candidates, by leave-one-out error.
    pub candidates: Vec<Candidate>,
}

/// A fitted two-dimensional model of the stable branch:
/// `beta/beta_c = sum c_ij T_i(2u - 1) T_j(map(t(A)))`, `u = sqrt(1 - Q/Q_c)`.
///
/// On the stable branch `1 - Q/Q_c` vanishes quadratically at the fold, so `beta` is a
/// smooth function of `u`, while it has a square-root singularity in `Q/Q_c` itself.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BranchModel {
    pub shift: f64,
    pub t_min: f64,
    pub t_max: f64,
    pub degree_u: usize,
    pub degree_t: usize,
    /// Row-major: `coefficients[i * (degree_t + 1) + j]`.
    pub coefficients: Vec<f64>,
}

impl BranchModel {
    /// `beta/beta_c` at `Q/Q_c = flux_ratio` in [0, 1].
    pub fn relative_bulge(&self, aspect: f64, flux_ratio: f64) -> f64 {
        let u = (1.0 - flux_ratio).max(0.0).sqrt();
        let xu = 2.0 * u - 1.0;
        let t = inverse_shifted(aspect, self.shift);
        let xt = 2.0 * (t - self.t_min) / (self.t_max - self.t_min) - 1.0;
        // Clenshaw in t for each u-coefficient, then in u.
        let mut cu = [0.0; 24];
        let m = self.degree_t + 1;
        for (i, c) in cu.iter_mut().enumerate().take(self.degree_u + 1) {
            *c = clenshaw(&self.coefficients[i * m..(i + 1) * m], xt);
        }
        clenshaw(&cu[..=self.degree_u], xu)
    }
}

/// The branch fit and its cross-validated error.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BranchFit {
    pub model: BranchModel,
    /// Leave-one-branch-out: each branch (one A) predicted by the fit to the others; the
    /// largest error in `beta/beta_c`, over the interior branches (the end branches
    /// would be extrapolations) and over all.
    pub lobo_max_interior: f64,
    pub lobo_max_all: f64,
    /// Largest residual in `beta/beta_c` of the fit on its own points.
    pub residual_max: f64,
    pub points: usize,
    pub branches: usize,
}

/// Every surrogate fitted to one pair of tables.
#[derive(Debug, Clone, PartialEq)]
pub struct TableFits {
    pub critical: SeriesFit,
    pub bulge: SeriesFit,
    pub layer: SeriesFit,
    pub operating: BranchFit,
}

/// A fitted model of the time to choke over `(A, Q/Q_c)` with the saddle-node bottleneck
/// factor and the cutoff's scale taken out: at each tabulated A,
/// `y = ln(t_choke sqrt(mu) C(A)^(3/2)) = sum_k c_k T_k(2 sqrt(s/s_max) - 1)`,
/// `s = sqrt(mu)`, `mu = Q/Q_c - 1`, and between tabulated A, `y` and `ln C` are
/// interpolated by the cubic through the four nearest rows in `ln A`. The series variable
/// is `u = sqrt(s) = mu^(1/4)`: at small A the bottleneck region is narrow in `s`, and a
/// series in `s` itself misses it by 1-4 % (measured on the table); `y = K + B s + ...`
/// is a series in `u` as well.
///
/// Close to the rating the passage past the ghost of the fold takes
/// `K(A) (Q/Q_c - 1)^(-1/2)` (saddle-node normal form) and the rest of the run is regular
/// in `s`, so `t sqrt(mu)` is smooth in `s` down to `s = 0`, where it is `K(A)`. At large
/// overloads the closure is local to the rim corner and `t ~ kappa (Q/Q_c C)^(-3/2)`, which
/// the factor `C^(3/2)` takes out of the A dependence. A global series in
/// A does not reach 1e-3 on the tabulated A (the A dependence near the fold has structure
/// at 10 < A < 70), hence the interpolation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChokeModel {
    /// The tabulated finite A (ascending), `ln C` at each, and the smallest overload
    /// tabulated there (runs that settle instead of choking close to the rating at small
    /// A leave the lowest overloads out).
    pub aspects: Vec<f64>,
    pub log_c: Vec<f64>,
    pub min_ratio: Vec<f64>,
    /// `u = sqrt(s)` is mapped from `[0, sqrt(s_max)]` onto `[-1, 1]`.
    pub s_max: f64,
    pub degree: usize,
    /// Row after row (one per A), `degree + 1` Chebyshev coefficients of `y` each.
    pub coefficients: Vec<f64>,
}

impl ChokeModel {
    /// The rows and weights of the cubic Lagrange interpolation in `ln A` at `aspect`
    /// (the four nearest rows; fewer when fewer are tabulated), clamped to the table.
    fn stencil(&self, aspect: f64) -> Vec<(usize, f64)> {
        let n = self.aspects.len();
        let m = n.min(4);
        let x = aspect.ln();
        let j = self.aspects.partition_point(|a| *a < aspect);
        let lo = j.saturating_sub(2).min(n - m);
        let nodes: Vec<f64> = (lo..lo + m).map(|i| self.aspects[i].ln()).collect();
        (0..m)
            .map(|i| {
                let w: f64 = (0..m)
                    .filter(|k| *k != i)
                    .map(|k| (x - nodes[k]) / (nodes[i] - nodes[k]))
                    .product();
                (lo + i, w)
            })
            .collect()
    }

    /// `y` of row `i` at `s`.
    fn row_value(&self, i: usize, s: f64) -> f64 {
        let d = self.degree + 1;
        clenshaw(
            &self.coefficients[i * d..(i + 1) * d],
            2.0 * (s / self.s_max).sqrt() - 1.0,
        )
    }

    /// `ln(t sqrt(mu))` at `(A, s)`.
    fn log_scaled(&self, aspect: f64, s: f64) -> f64 {
        self.stencil(aspect)
            .iter()
            .map(|&(i, w)| w * (self.row_value(i, s) - 1.5 * self.log_c[i]))
            .sum()
    }

    /// `t_choke/t*` at `Q/Q_c = flux_ratio > 1`.
    pub fn choke_time(&self, aspect: f64, flux_ratio: f64) -> f64 {
        let s = (flux_ratio - 1.0).max(0.0).sqrt();
        self.log_scaled(aspect, s).exp() / s
    }

    /// The smallest overload a value at `aspect` is backed by: the largest of the
    /// smallest tabulated overloads of the rows it is interpolated from.
    pub fn served_from(&self, aspect: f64) -> f64 {
        self.stencil(aspect)
            .iter()
            .map(|&(i, _)| self.min_ratio[i])
            .fold(1.0, f64::max)
    }

    /// The rows (indices into `aspects`) a value at `aspect` is interpolated from.
    pub fn stencil_rows(&self, aspect: f64) -> Vec<usize> {
        self.stencil(aspect).iter().map(|&(i, _)| i).collect()
    }

    /// The model without row `k` (for leave-one-A-out).
    pub fn without_row(&self, k: usize) -> Self {
        let d = self.degree + 1;
        let mut m = self.clone();
        m.aspects.remove(k);
        m.log_c.remove(k);
        m.min_ratio.remove(k);
        m.coefficients.drain(k * d..(k + 1) * d);
        m
    }
}

/// The time-to-choke fit and its cross-validated errors (relative, in `t_choke`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChokeFit {
    pub model: ChokeModel,
    /// Leave one A out (each A's curve predicted by interpolation from the other A, so at
    /// twice the table's spacing: an upper bound on the interpolation error at the table's
    /// own spacing): the largest error over the interior A and over all.
    pub loo_aspect_max_interior: f64,
    pub loo_aspect_max_all: f64,
    /// Leave one overload out (each overload's column predicted by the fit to the
    /// others): the largest error over the interior overloads and over all.
    pub loo_ratio_max_interior: f64,
    pub loo_ratio_max_all: f64,
    /// Largest relative residual of the fit on its own points.
    pub residual_max: f64,
    pub points: usize,
}

#[cfg(feature = "fit")]
mod fitting;
#[cfg(feature = "fit")]
pub use fitting::{
    CHOKE_S_BRANCH_ASPECT, CHOKE_S_BRANCH_RATIO, CHOKE_SERVED_ERROR, fit_choke, fit_tables,
    leave_one_out_errors,
};
