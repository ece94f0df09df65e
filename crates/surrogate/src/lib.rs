//! softfuse-surrogate: fast regression models of the solver's tables.
//!
//! Owns the critical-constant surrogate `C(A)` (and `beta_c(A)`, `L_BL(A)`), the
//! operating-point surrogate (steady bulge height at a flux below the fold), their
//! cross-validated errors and the range they are valid in. The tables in `data/` are the
//! only thing it shares with the solver (docs/calculator.md): the build script validates them
//! and fits them with linfa ([`fit`]); this crate embeds the tables and the fitted
//! coefficients, so an evaluation is a few dozen floating-point operations.
//!
//! * [`choke`]: the time to choke over `(A, Q/Q_c)` (the time–current curve);
//! * [`compressibility`]: the shift of `C` with the slab's compressibility and `kappa*(A)`;
//! * [`offcentre`]: the ratio `C(A, eps)/C(A, 0)` of an off-centre inlet;
//! * [`trip`], [`trip_law`]: the trip of a compressible slab (throttled states, reset) and
//!   the fuse's law below it (open states of any slab);
//! * [`channel`]: the channel fuse's `C_ch(L/d, W/d)` and where it does not fold;
//! * [`data`], [`fit`]: the tables (softfuse-data: schema, embedded files) and the
//!   series models (softfuse-fit), re-exported.
//!
//! softfuse-data's build script checks every file against its schema; this crate's
//! fits the models and builds the compressible and off-centre interpolants from the
//! embedded texts, so none of them can fail at run time.

pub mod channel;
pub mod choke;
pub mod compressibility;
pub mod offcentre;
pub mod trip;
pub mod trip_law;
pub use softfuse_data as data;
use softfuse_data::table;
pub use softfuse_fit::fit;

use fit::{BranchModel, SeriesModel};
use std::sync::OnceLock;
use table::CriticalRow;

use softfuse_data::files::CRITICAL_CONSTANT_CSV;

/// A fitted series as the build script writes it.
pub(crate) struct EmbeddedSeries {
    shift: f64,
    t_min: f64,
    t_max: f64,
    coefficients: &'static [f64],
    loo_max_relative: f64,
    loo_rms_relative: f64,
    residual_max_relative: f64,
}

/// The fitted branch model as the build script writes it.
pub(crate) struct EmbeddedBranch {
    shift: f64,
    t_min: f64,
    t_max: f64,
    degree_u: usize,
    degree_t: usize,
    coefficients: &'static [f64],
    lobo_max_interior: f64,
    lobo_max_all: f64,
    residual_max: f64,
    points: usize,
    branches: usize,
}

include!(concat!(env!("OUT_DIR"), "/fitted.rs"));

impl choke::ChokeSurrogate {
    /// The time-to-choke surrogate of the embedded `data/choke_time.csv` (fitted by the
    /// build script, which also validated the table).
    pub fn embedded() -> &'static choke::ChokeSurrogate {
        static CELL: OnceLock<choke::ChokeSurrogate> = OnceLock::new();
        CELL.get_or_init(|| {
            // The build script parsed this very text with this very parser.
            choke::ChokeSurrogate::from_embedded(&CHOKE_TIME)
                .unwrap_or_else(|e| panic!("embedded time-to-choke table: {e}"))
        })
    }
}

/// The embedded surrogates of the radial cell, one bundle passed explicitly to what
/// answers a design: the critical constant (and the fold's bulge, layer and operating
/// point), the compressible slab's shift and `kappa*`, the time to choke and the
/// off-centre factor.
#[derive(Debug, Clone)]
pub struct Surrogates {
    pub critical: &'static Surrogate,
    pub compressibility: &'static compressibility::Compressibility,
    pub choke: &'static choke::ChokeSurrogate,
    pub offcentre: &'static offcentre::OffCentreSurrogate,
    pub trip: &'static trip::TripSurrogate,
    pub law: &'static trip_law::LawSurrogate,
}

impl Surrogates {
    /// The bundle of the embedded tables (each fitted once, on first use).
    pub fn embedded() -> &'static Surrogates {
        static CELL: OnceLock<Surrogates> = OnceLock::new();
        CELL.get_or_init(|| Surrogates {
            critical: Surrogate::embedded(),
            compressibility: compressibility::Compressibility::embedded(),
            choke: choke::ChokeSurrogate::embedded(),
            offcentre: offcentre::OffCentreSurrogate::embedded(),
            trip: trip::TripSurrogate::embedded(),
            law: trip_law::LawSurrogate::embedded(),
        })
    }
}

/// Why the surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurrogateError {
    #[error("aspect ratio A = R_o/d = {value} is not a number > 0")]
    InvalidAspect { value: f64 },
    #[error(
        "flux ratio Q/Q_c = {value:.4} is not in [0, 1]: no steady state exists above the fold"
    )]
    FluxRatio { value: f64 },
    #[error(transparent)]
    Table(#[from] table::TableError),
}

/// A surrogate value with its error band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    pub value: f64,
    /// Absolute error band: `fit + table`.
    pub error: f64,
    /// The fit's share: its largest leave-one-out relative error times the value.
    pub fit_error: f64,
    /// The table's share: the solver's error estimate, interpolated between rows.
    pub table_error: f64,
}

impl Estimate {
    pub fn relative_error(&self) -> f64 {
        self.error / self.value.abs()
    }
}

/// The steady state at a flux below the fold, from the operating-point surrogate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OperatingPoint {
    /// `Q/Q_c`.
    pub flux_ratio: f64,
    /// Bulge height `beta` (units of b).
    pub bulge_height: f64,
    /// Minimum gap `1 - beta` (units of b).
    pub min_gap: f64,
    /// Error band of the bulge height (cross-validated, units of b).
    pub error: f64,
}

/// How good a fitted series is, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SeriesQuality {
    pub quantity: &'static str,
    pub shift: f64,
    pub degree: usize,
    pub coefficients: Vec<f64>,
    pub loo_max_relative: f64,
    pub loo_rms_relative: f64,
    pub residual_max_relative: f64,
}

/// The surrogates fitted to one table.
#[derive(Debug, Clone)]
pub struct Surrogate {
    rows: Vec<CriticalRow>,
    critical: SeriesModel,
    critical_quality: SeriesQuality,
    bulge: SeriesModel,
    bulge_quality: SeriesQuality,
    layer: SeriesModel,
    layer_quality: SeriesQuality,
    branch: BranchModel,
    branch_error: f64,
    branch_quality: BranchQuality,
}

/// How good the operating-point fit is, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BranchQuality {
    pub degree_u: usize,
    pub degree_t: usize,
    pub coefficients: usize,
    /// Largest error in `beta/beta_c` with each interior branch left out of the fit.
    pub leave_one_branch_out_max_interior: f64,
    /// The same over every branch (the end ones are extrapolations).
    pub leave_one_branch_out_max_all: f64,
    pub residual_max: f64,
    pub points: usize,
    pub branches: usize,
}

fn series_from(e: &EmbeddedSeries, quantity: &'static str) -> (SeriesModel, SeriesQuality) {
    (
        SeriesModel {
            shift: e.shift,
            t_min: e.t_min,
            t_max: e.t_max,
            coefficients: e.coefficients.to_vec(),
        },
        SeriesQuality {
            quantity,
            shift: e.shift,
            degree: e.coefficients.len() - 1,
            coefficients: e.coefficients.to_vec(),
            loo_max_relative: e.loo_max_relative,
            loo_rms_relative: e.loo_rms_relative,
            residual_max_relative: e.residual_max_relative,
        },
    )
}

impl Surrogate {
    /// The surrogate of the embedded tables (fitted by the build script).
    pub fn embedded() -> &'static Surrogate {
        static CELL: OnceLock<Surrogate> = OnceLock::new();
        CELL.get_or_init(|| {
            // The build script parses this very text with this very parser and fails the
            // build if it is bad, so this cannot fail here; it never yields an empty table.
            let rows = table::parse_critical("data/critical_constant.csv", CRITICAL_CONSTANT_CSV)
                .unwrap_or_else(|e| panic!("embedded critical-constant table: {e}"));
            let (critical, critical_quality) = series_from(&CRITICAL_CONSTANT, "c_crit");
            let (bulge, bulge_quality) = series_from(&BULGE_AT_FOLD, "beta_crit");
            let (layer, layer_quality) = series_from(&LAYER_WIDTH, "l_bl");
            let b = &OPERATING_POINT;
            Surrogate {
                rows,
                critical,
                critical_quality,
                bulge,
                bulge_quality,
                layer,
                layer_quality,
                branch: BranchModel {
                    shift: b.shift,
                    t_min: b.t_min,
                    t_max: b.t_max,
                    degree_u: b.degree_u,
                    degree_t: b.degree_t,
                    coefficients: b.coefficients.to_vec(),
                },
                branch_error: b.lobo_max_interior,
                branch_quality: BranchQuality {
                    degree_u: b.degree_u,
                    degree_t: b.degree_t,
                    coefficients: b.coefficients.len(),
                    leave_one_branch_out_max_interior: b.lobo_max_interior,
                    leave_one_branch_out_max_all: b.lobo_max_all,
                    residual_max: b.residual_max,
                    points: b.points,
                    branches: b.branches,
                },
            }
        })
    }
}

impl Surrogate {
    /// Fits every surrogate at run time to tables given as text (e.g. a re-tabulation);
    /// `file` names them in messages. Needs the `refit` feature (linfa).
    #[cfg(feature = "refit")]
    pub fn fit(
        critical_file: &str,
        critical_csv: &str,
        branches_file: &str,
        branches_csv: &str,
    ) -> Result<Self, FitFailure> {
        let rows = table::parse_critical(critical_file, critical_csv)?;
        let branch_rows = table::parse_branches(branches_file, branches_csv)?;
        let fit::TableFits {
            critical: c,
            bulge: beta,
            layer,
            operating: op,
        } = fit::fit_tables(&rows, &branch_rows)?;
        let quality = |f: &fit::SeriesFit| SeriesQuality {
            quantity: f.quantity,
            shift: f.model.shift,
            degree: f.degree,
            coefficients: f.model.coefficients.clone(),
            loo_max_relative: f.loo_max_relative,
            loo_rms_relative: f.loo_rms_relative,
            residual_max_relative: f.residual_max_relative,
        };
        Ok(Self {
            rows,
            critical_quality: quality(&c),
            bulge_quality: quality(&beta),
            layer_quality: quality(&layer),
            critical: c.model,
            bulge: beta.model,
            layer: layer.model,
            branch_error: op.lobo_max_interior,
            branch_quality: BranchQuality {
                degree_u: op.model.degree_u,
                degree_t: op.model.degree_t,
                coefficients: op.model.coefficients.len(),
                leave_one_branch_out_max_interior: op.lobo_max_interior,
                leave_one_branch_out_max_all: op.lobo_max_all,
                residual_max: op.residual_max,
                points: op.points,
                branches: op.branches,
            },
            branch: op.model,
        })
    }

    /// The smallest aspect ratio the surrogates answer for (the table's first row); they
    /// are valid up to and including the 2D limit `A = inf`, which is tabulated.
    pub fn min_aspect(&self) -> f64 {
        self.rows.first().map_or(f64::INFINITY, |r| r.aspect)
    }

    /// The largest finite tabulated aspect ratio (between it and `inf` the series
    /// interpolates in `1/(A + k)`).
    pub fn max_finite_aspect(&self) -> f64 {
        self.rows
            .iter()
            .rev()
            .find(|r| r.aspect.is_finite())
            .map_or(0.0, |r| r.aspect)
    }

    /// The table the surrogates were fitted to.
    pub fn rows(&self) -> &[CriticalRow] {
        &self.rows
    }

    fn check(&self, aspect: f64) -> Result<(), SurrogateError> {
        if aspect.is_nan() || aspect <= 0.0 {
            return Err(SurrogateError::InvalidAspect { value: aspect });
        }
        Ok(())
    }

    /// Below the table (deep slab, `A < min_aspect`), the scale `m = min_aspect / A` by
    /// which lengths in slab depths grow; `None` inside the table.
    ///
    /// For a slab deeper than about its radius the depth drops out: every length scales
    /// with `R_o`, so `C A^2` tends to a constant (the table gives `C A^2 = 13.86080` at
    /// A = 0.5, 0.55 and 0.6 within 4e-6 relative, and solver folds at A = 0.25, 0.3, 0.4
    /// agree within 1e-6), the bulge height and the relative operating point stop changing,
    /// and `L_BL/d` and `w(0)/F` (both measured in slab depths) shrink in proportion to `A`
    /// (the table shows both proportional to A from 0.5 to 0.6). Everything is scaled from
    /// the first row's series values, so the limit joins the table continuously.
    fn deep(&self, aspect: f64) -> Option<f64> {
        // Rows are written to 10 significant figures; allow that rounding at the ends.
        (aspect < self.min_aspect() * (1.0 - 1e-12)).then(|| self.min_aspect() / aspect)
    }

    /// The deep-slab limit constant `lim_{A -> 0} C A^2`, with its band: the first row's
    /// (fit + table error) and the remaining A-dependence of `C A^2` between the first two
    /// rows as a bound on how far the limit still is.
    pub fn deep_slab_constant(&self) -> Estimate {
        let a0 = self.min_aspect();
        let c = self.critical.value(a0);
        let fit_error = self.critical_quality.loo_max_relative * c * a0 * a0;
        let next = self.rows.get(1).map_or(a0, |r| r.aspect);
        let drift = (self.critical.value(next) * next * next - c * a0 * a0).abs();
        let table_error = self.table_error(a0) * a0 * a0 + drift;
        Estimate {
            value: c * a0 * a0,
            error: fit_error + table_error,
            fit_error,
            table_error,
        }
    }

    /// The solver's error estimate of `C` interpolated linearly in `1/A` between rows.
    fn table_error(&self, aspect: f64) -> f64 {
        match bracket(&self.rows, aspect) {
            Some((k, s)) => {
                let (a, b) = (self.rows[k].c_err, self.rows[k + 1].c_err);
                a + s * (b - a)
            }
            None => self.rows.last().map_or(0.0, |r| r.c_err),
        }
    }

    /// Central deflection per unit FSI parameter at the fold, `w(0)/F_c` (units of b),
    /// interpolated linearly in `1/A` between table rows (it varies by a few per cent
    /// between rows; used for the small-deflection check, not for Q_c). `None` in 2D.
    pub fn central_deflection_per_flux(&self, aspect: f64) -> Option<f64> {
        if !(aspect.is_finite() && aspect > 0.0) {
            return None;
        }
        if let Some(m) = self.deep(aspect) {
            // w(0)/F shrinks in proportion to A below the table.
            return self.rows.first().and_then(|r| r.w0_over_f).map(|w| w / m);
        }
        // The rows are sorted, so the finite ones come first.
        let finite = &self.rows[..self
            .rows
            .iter()
            .take_while(|r| r.aspect.is_finite())
            .count()];
        match bracket(finite, aspect) {
            Some((k, s)) => {
                let (a, b) = (finite[k].w0_over_f?, finite[k + 1].w0_over_f?);
                Some(a + s * (b - a))
            }
            None => finite.last().and_then(|r| r.w0_over_f),
        }
    }

    /// The critical constant `C(A)` of Eq. 5 with its error band.
    pub fn critical_constant(&self, aspect: f64) -> Result<Estimate, SurrogateError> {
        self.check(aspect)?;
        if self.deep(aspect).is_some() {
            let k = self.deep_slab_constant();
            let scale = 1.0 / (aspect * aspect);
            return Ok(Estimate {
                value: k.value * scale,
                error: k.error * scale,
                fit_error: k.fit_error * scale,
                table_error: k.table_error * scale,
            });
        }
        let value = self.critical.value(aspect);
        let fit_error = self.critical_quality.loo_max_relative * value;
        let table_error = self.table_error(aspect);
        Ok(Estimate {
            value,
            error: fit_error + table_error,
            fit_error,
            table_error,
        })
    }

    /// `C(A)` without checks or band: the hot path for root finders that have already
    /// checked the range.
    #[inline]
    pub fn critical_constant_value(&self, aspect: f64) -> f64 {
        match self.deep(aspect) {
            Some(m) => self.critical.value(self.min_aspect()) * m * m,
            None => self.critical.value(aspect),
        }
    }

    /// `dln C/dln A`, for the design sensitivities (`dln Q_c/dln R_o = 1 + dlnC/dlnA`).
    pub fn log_slope(&self, aspect: f64) -> Result<f64, SurrogateError> {
        self.check(aspect)?;
        Ok(match self.deep(aspect) {
            Some(_) => -2.0,
            None => self.critical.log_slope(aspect),
        })
    }

    /// Bulge height at the fold `beta_c(A)` (units of b), with its relative LOO error.
    pub fn bulge_at_fold(&self, aspect: f64) -> Result<(f64, f64), SurrogateError> {
        self.check(aspect)?;
        let v = self.bulge.value(aspect.max(self.min_aspect()));
        Ok((v, self.bulge_quality.loo_max_relative * v))
    }

    /// Boundary-layer width at the fold `L_BL(A)` (slab depths), with its LOO error.
    pub fn layer_width_at_fold(&self, aspect: f64) -> Result<(f64, f64), SurrogateError> {
        self.check(aspect)?;
        let m = self.deep(aspect).unwrap_or(1.0);
        let v = self.layer.value(aspect.max(self.min_aspect())) / m;
        Ok((v, self.layer_quality.loo_max_relative * v))
    }

    /// The steady bulge height at `Q/Q_c = flux_ratio` on the stable branch.
    pub fn operating_point(
        &self,
        aspect: f64,
        flux_ratio: f64,
    ) -> Result<OperatingPoint, SurrogateError> {
        self.check(aspect)?;
        if !(0.0..=1.0).contains(&flux_ratio) {
            return Err(SurrogateError::FluxRatio { value: flux_ratio });
        }
        let at = aspect.max(self.min_aspect());
        let beta_c = self.bulge.value(at);
        let relative = self.branch.relative_bulge(at, flux_ratio).clamp(0.0, 1.0);
        let bulge_height = relative * beta_c;
        Ok(OperatingPoint {
            flux_ratio,
            bulge_height,
            min_gap: 1.0 - bulge_height,
            error: self.branch_error * beta_c + self.bulge_quality.loo_max_relative * bulge_height,
        })
    }

    /// Per table row, the relative error of `C` predicted without that row (refits the
    /// selected series once per row: milliseconds). Needs the `refit` feature (linfa).
    #[cfg(feature = "refit")]
    pub fn critical_leave_one_out(&self) -> Result<Vec<f64>, fit::FitError> {
        let aspects: Vec<f64> = self.rows.iter().map(|r| r.aspect).collect();
        let values: Vec<f64> = self.rows.iter().map(|r| r.c_crit).collect();
        fit::leave_one_out_errors("c_crit", &aspects, &values, &self.critical)
    }

    pub fn critical_quality(&self) -> &SeriesQuality {
        &self.critical_quality
    }
    pub fn bulge_quality(&self) -> &SeriesQuality {
        &self.bulge_quality
    }
    pub fn layer_quality(&self) -> &SeriesQuality {
        &self.layer_quality
    }
    pub fn branch_quality(&self) -> &BranchQuality {
        &self.branch_quality
    }

    /// Per table row: aspect, tabulated C, fitted C, relative residual.
    pub fn residuals(&self) -> Vec<(f64, f64, f64, f64)> {
        self.rows
            .iter()
            .map(|r| {
                let fitted = self.critical.value(r.aspect);
                (r.aspect, r.c_crit, fitted, fitted / r.c_crit - 1.0)
            })
            .collect()
    }
}

/// The consecutive rows `k, k + 1` whose `1/A` brackets `1/aspect`, and how far along
/// from row `k` (linearly in `1/A`) it lies; `None` outside the rows.
fn bracket(rows: &[CriticalRow], aspect: f64) -> Option<(usize, f64)> {
    let x = 1.0 / aspect;
    rows.windows(2).enumerate().find_map(|(k, w)| {
        let (x0, x1) = (1.0 / w[0].aspect, 1.0 / w[1].aspect);
        (x <= x0 && x >= x1).then(|| (k, if x0 > x1 { (x0 - x) / (x0 - x1) } else { 0.0 }))
    })
}

/// Why a run-time fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitFailure {
    #[error(transparent)]
    Table(#[from] table::TableError),
    #[error(transparent)]
    Fit(#[from] fit::FitError),
}
