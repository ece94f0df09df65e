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

#[cfg(feature = "fit")]
mod fitting;
#[cfg(feature = "fit")]
pub use fitting::{fit_tables, leave_one_out_errors};
