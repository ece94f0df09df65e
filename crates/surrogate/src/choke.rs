//! The time–current curve: the time to choke `t_choke/t*` at an overload `Q/Q_c`, from
//! the model fitted to `data/choke_time.csv` (`softfuse table --choke`) with the
//! saddle-node bottleneck factor and the cutoff's scale taken out ([`ChokeModel`]: a
//! series in `(Q/Q_c - 1)^(1/4)` at each tabulated A, fitted by linfa, cubic in `ln A`
//! between them).
//!
//! Owns the range it answers in and its band. The band is relative: the table's largest
//! relative error among the rows the value comes from, plus the larger of the
//! leave-one-A-out and the leave-one-overload-out errors over the interior rows (each A's
//! curve interpolated from the other A, each overload's column predicted by the fits to
//! the others: both at twice the table's spacing, so upper bounds at its own spacing).
//! The 2D row of the table (a flux ramped over 1 t*) is not part of the fit: the surrogate
//! answers for finite A and overloads in the tabulated range (1.001 Q_c up, the slow
//! passage past the ghost of the fold computed, not extrapolated), incompressible slabs.
//! The fit covers the overloads up to [`FITTED_MAX_RATIO`]; above it, up to the table's
//! largest (20: a short circuit), the rows themselves are interpolated, linearly in
//! `(ln Q/Q_c, ln t)` at each A and in `ln A` between them (the time there follows the
//! large-overload law `t ~ (Q/Q_c*)^(-3/2)` within 10 %), the band the rows' errors plus
//! the interpolation's (the quadratic-minus-linear difference through the next node, times
//! 5 along the overload and 10 along A, never below half the chord's spread).

use crate::fit::ChokeModel;
use softfuse_data::files::CHOKE_TIME_CSV;
use softfuse_data::table::{self, ChokeRow, TableError};

/// The smallest overload served: the table's smallest (where the interpolation stencil
/// reaches small-A rows whose runs settle there, the smallest that chokes at all of them).
/// Closer to the rating the time diverges like `K(A) (Q/Q_c - 1)^(-1/2)`.
pub const MIN_FLUX_RATIO: f64 = 1.001;

/// The largest overload the fitted model covers (the build script fits the rows up to
/// it); above it the table's rows are interpolated.
pub const FITTED_MAX_RATIO: f64 = 5.0;

/// The factors on the quadratic-minus-linear estimate above [`FITTED_MAX_RATIO`], along
/// the overload and along A.
const LARGE_OVERLOAD_SAFETY: [f64; 2] = [5.0, 10.0];

/// Linear interpolation of `ys` over the sorted `xs` at `x` (inside their range) and its
/// error estimate: `safety` times the difference to the quadratic through the next node
/// (either side), never below half the chord's spread.
fn interpolate(xs: &[f64], ys: &[f64], x: f64, safety: f64) -> (f64, f64) {
    let n = xs.len();
    if n == 1 {
        return (ys[0], 0.0);
    }
    let k = xs.partition_point(|v| *v <= x).clamp(1, n - 1) - 1;
    let (x0, x1, y0, y1) = (xs[k], xs[k + 1], ys[k], ys[k + 1]);
    let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
    let lin = y0 + t * (y1 - y0);
    if t == 0.0 || t == 1.0 {
        return (lin, 0.0);
    }
    let quadratic = |m: usize| {
        let (x2, y2) = (xs[m], ys[m]);
        y0 * (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2))
            + y1 * (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2))
            + y2 * (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1))
    };
    let mut spread: f64 = 0.0;
    if k + 2 < n {
        spread = spread.max((quadratic(k + 2) - lin).abs());
    }
    if k >= 1 {
        spread = spread.max((quadratic(k - 1) - lin).abs());
    }
    let floor = 0.5 * (y1 - y0).abs() * t * (1.0 - t);
    (lin, (safety * spread).max(floor))
}

/// Why the time-to-choke surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChokeError {
    #[error(
        "flux ratio Q/Q_c = {value:.4} is not in [{min}, {max}] (the time-current table at A = {aspect:.4}): below the cutoff the cell does not choke; closer to it than {min} the time diverges like (Q/Q_c - 1)^(-1/2), or (at small A) the cell may settle in a nearly closed steady state instead of choking; above {max} run `softfuse characteristic` with the design (at large overloads t_choke ~ 1.05 t* (Q/Q_c*)^(-3/2))"
    )]
    FluxRatio {
        value: f64,
        min: f64,
        max: f64,
        aspect: f64,
    },
    #[error(
        "aspect ratio A = {value} is outside the time-current table [{min}, {max}]: run `softfuse characteristic` with the design for a full solve"
    )]
    Aspect { value: f64, min: f64, max: f64 },
    #[error(transparent)]
    Table(#[from] TableError),
}

/// A time to choke from the surrogate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ChokeTime {
    /// `Q/Q_c`.
    pub flux_ratio: f64,
    /// `t_choke/t*`.
    pub choke_time: f64,
    /// Its band (units of t*).
    pub error: f64,
}

/// The fitted model with its cross-validation, as the build script writes it.
pub(crate) struct EmbeddedChoke {
    pub(crate) aspects: &'static [f64],
    pub(crate) log_c: &'static [f64],
    pub(crate) min_ratio: &'static [f64],
    pub(crate) s_max: f64,
    pub(crate) degree: usize,
    pub(crate) coefficients: &'static [f64],
    pub(crate) loo_aspect_max_interior: f64,
    pub(crate) loo_aspect_max_all: f64,
    pub(crate) loo_ratio_max_interior: f64,
    pub(crate) loo_ratio_max_all: f64,
    pub(crate) residual_max: f64,
    pub(crate) points: usize,
}

/// How good the time-to-choke fit is, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChokeQuality {
    /// Degree of the series in `sqrt(Q/Q_c - 1)` at each A.
    pub degree: usize,
    pub loo_aspect_max_interior: f64,
    pub loo_aspect_max_all: f64,
    pub loo_ratio_max_interior: f64,
    pub loo_ratio_max_all: f64,
    pub residual_max: f64,
    pub table_error_max_relative: f64,
    pub points: usize,
}

/// The time–current surrogate.
#[derive(Debug, Clone)]
pub struct ChokeSurrogate {
    model: ChokeModel,
    rows: Vec<ChokeRow>,
    /// Per modelled A (the model's order): `(Q/Q_c, t_err/t_choke)` of its rows, sorted.
    errors: Vec<Vec<(f64, f64)>>,
    quality: ChokeQuality,
}

impl ChokeSurrogate {
    pub(crate) fn from_embedded(e: &EmbeddedChoke) -> Result<Self, TableError> {
        let rows: Vec<ChokeRow> = table::read("data/choke_time.csv", CHOKE_TIME_CSV)?;
        // The table's error over the rows the model is fitted to: finite A, from the
        // smallest overload fitted there on.
        let table_error_max_relative = e
            .aspects
            .iter()
            .zip(e.min_ratio)
            .flat_map(|(a, from)| {
                rows.iter()
                    .filter(move |r| r.aspect == *a && r.flux_ratio >= *from)
            })
            .map(|r| r.t_err / r.t_choke)
            .fold(0.0, f64::max);
        let errors = e
            .aspects
            .iter()
            .map(|&a| {
                let mut v: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.aspect == a)
                    .map(|r| (r.flux_ratio, r.t_err / r.t_choke))
                    .collect();
                v.sort_by(|x, y| x.0.total_cmp(&y.0));
                v
            })
            .collect();
        Ok(Self {
            errors,
            model: ChokeModel {
                aspects: e.aspects.to_vec(),
                log_c: e.log_c.to_vec(),
                min_ratio: e.min_ratio.to_vec(),
                s_max: e.s_max,
                degree: e.degree,
                coefficients: e.coefficients.to_vec(),
            },
            quality: ChokeQuality {
                degree: e.degree,
                loo_aspect_max_interior: e.loo_aspect_max_interior,
                loo_aspect_max_all: e.loo_aspect_max_all,
                loo_ratio_max_interior: e.loo_ratio_max_interior,
                loo_ratio_max_all: e.loo_ratio_max_all,
                residual_max: e.residual_max,
                table_error_max_relative,
                points: e.points,
            },
            rows,
        })
    }

    /// The tabulated rows (the 2D ones, and those below the served overloads, included).
    pub fn rows(&self) -> &[ChokeRow] {
        &self.rows
    }

    /// Whether a tabulated row is one the model is fitted to and serves.
    pub fn serves(&self, row: &ChokeRow) -> bool {
        row.aspect.is_finite()
            && self.model.aspects.contains(&row.aspect)
            && row.flux_ratio >= self.model.served_from(row.aspect)
    }

    pub fn quality(&self) -> &ChokeQuality {
        &self.quality
    }

    /// `(min, max)` of the finite aspect ratios and of the overloads the model is fitted
    /// to.
    pub fn aspect_range(&self) -> (f64, f64) {
        let a = &self.model.aspects;
        (a[0], a[a.len() - 1])
    }
    pub fn ratio_range(&self) -> (f64, f64) {
        (
            self.model
                .min_ratio
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min),
            self.errors
                .iter()
                .flat_map(|rows| rows.last())
                .map(|r| r.0)
                .fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// The overloads served at `aspect`: from the smallest the neighbouring rows are backed
    /// by (at small A runs close to the rating may settle instead of choking) to the
    /// largest tabulated.
    pub fn ratio_range_at(&self, aspect: f64) -> (f64, f64) {
        (self.model.served_from(aspect), self.ratio_range().1)
    }

    /// The table's relative error where a value at `(A, Q/Q_c)` comes from: the largest
    /// over the rows it is interpolated from (the A of the stencil, the overloads that
    /// bracket `flux_ratio`).
    fn table_error(&self, aspect: f64, flux_ratio: f64) -> f64 {
        self.model
            .stencil_rows(aspect)
            .into_iter()
            .map(|i| {
                let rows = &self.errors[i];
                let j = rows.partition_point(|r| r.0 < flux_ratio);
                let below = rows[j.saturating_sub(1).min(rows.len() - 1)].1;
                let above = rows[j.min(rows.len() - 1)].1;
                below.max(above)
            })
            .fold(0.0, f64::max)
    }

    /// The time to choke at `(A, Q/Q_c)` with its band.
    pub fn choke_time(&self, aspect: f64, flux_ratio: f64) -> Result<ChokeTime, ChokeError> {
        let (a_min, a_max) = self.aspect_range();
        if !(aspect.is_finite() && (a_min..=a_max).contains(&aspect)) {
            return Err(ChokeError::Aspect {
                value: aspect,
                min: a_min,
                max: a_max,
            });
        }
        let (r_min, r_max) = self.ratio_range_at(aspect);
        if !(flux_ratio.is_finite() && (r_min..=r_max).contains(&flux_ratio)) {
            return Err(ChokeError::FluxRatio {
                value: flux_ratio,
                min: r_min,
                max: r_max,
                aspect,
            });
        }
        if flux_ratio > FITTED_MAX_RATIO {
            return Ok(self.large_overload(aspect, flux_ratio));
        }
        let relative = self.table_error(aspect, flux_ratio)
            + self
                .quality
                .loo_aspect_max_interior
                .max(self.quality.loo_ratio_max_interior);
        let t = self.model.choke_time(aspect, flux_ratio);
        Ok(ChokeTime {
            flux_ratio,
            choke_time: t,
            error: relative * t,
        })
    }
}

impl ChokeSurrogate {
    /// Above [`FITTED_MAX_RATIO`]: the table's rows interpolated (see the module's doc).
    fn large_overload(&self, aspect: f64, flux_ratio: f64) -> ChokeTime {
        let x = flux_ratio.ln();
        // At each modelled A: ln t at the overload, its interpolation error and the rows'
        // largest relative error.
        let at_aspect = |a: f64| -> (f64, f64, f64) {
            let mut nodes: Vec<(f64, f64, f64)> = self
                .rows
                .iter()
                .filter(|r| r.aspect == a && r.flux_ratio >= FITTED_MAX_RATIO)
                .map(|r| (r.flux_ratio.ln(), r.t_choke.ln(), r.t_err / r.t_choke))
                .collect();
            nodes.sort_by(|p, q| p.0.total_cmp(&q.0));
            let xs: Vec<f64> = nodes.iter().map(|n| n.0).collect();
            let ys: Vec<f64> = nodes.iter().map(|n| n.1).collect();
            let (v, e) = interpolate(&xs, &ys, x, LARGE_OVERLOAD_SAFETY[0]);
            let table = nodes.iter().map(|n| n.2).fold(0.0, f64::max);
            (v, e, table)
        };
        let aspects = &self.model.aspects;
        let per: Vec<(f64, f64, f64)> = aspects.iter().map(|&a| at_aspect(a)).collect();
        let ln_a: Vec<f64> = aspects.iter().map(|a| a.ln()).collect();
        let values: Vec<f64> = per.iter().map(|p| p.0).collect();
        let (ln_t, e_a) = interpolate(&ln_a, &values, aspect.ln(), LARGE_OVERLOAD_SAFETY[1]);
        // The errors of the two A the value comes from.
        let k = ln_a
            .partition_point(|v| *v <= aspect.ln())
            .clamp(1, ln_a.len().max(2) - 1)
            - 1;
        let used = &per[k..(k + 2).min(per.len())];
        let e_q = used.iter().map(|p| p.1).fold(0.0, f64::max);
        let table = used.iter().map(|p| p.2).fold(0.0, f64::max);
        let t = ln_t.exp();
        ChokeTime {
            flux_ratio,
            choke_time: t,
            error: t * ((e_a + e_q).exp_m1() + table),
        }
    }
}
