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
//! answers for finite A and overloads in the tabulated range (1.001 to 5 Q_c, the slow
//! passage past the ghost of the fold computed, not extrapolated), incompressible slabs.

use crate::fit::ChokeModel;
use softfuse_data::files::CHOKE_TIME_CSV;
use softfuse_data::table::{self, ChokeRow, TableError};

/// The smallest overload served: the table's smallest (where the interpolation stencil
/// reaches small-A rows whose runs settle there, the smallest that chokes at all of them).
/// Closer to the rating the time diverges like `K(A) (Q/Q_c - 1)^(-1/2)`.
pub const MIN_FLUX_RATIO: f64 = 1.001;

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
