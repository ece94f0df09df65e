//! The off-centre inlet: the cutoff ratio `C(A, eps)/C(A, 0)` from
//! `data/offcentre.csv` (`softfuse table --offcentre`), so that any design's cutoff with
//! a misaligned inlet is the centred surrogate's `C(A)` times this ratio.
//!
//! Owns the interpolant, its range and its band. The ratio is interpolated, not fitted:
//! at large A it falls by 1 % within `eps < 0.05` and then barely moves (the quadratic
//! start is confined to `eps <~ 1/A`), which no low series in `eps^2` follows. At each
//! tabulated A, `(ratio - 1)(1 - eps^2)` is a monotone piecewise-cubic (Fritsch–Carlson)
//! interpolant in `eps^2` (so even in `eps`, and starting as `eps^2`); between tabulated
//! A the values are interpolated the same way in `ln A`. So the ratio is exactly 1 at `eps = 0` (the
//! centred surrogate's C(A) is matched exactly).
//!
//! The band is absolute on the ratio: the largest table error bar among the four rows
//! around the point, plus the larger of the leave-one-A-out and leave-one-offset-out
//! errors over the interior rows (each at twice the table's spacing there, so upper
//! bounds at its own); below the first tabulated offset, that band at it scaled by
//! `(eps/eps_1)^2`, so that the band grows continuously from 0 at the centre.

use softfuse_data::files::OFFCENTRE_CSV;
use softfuse_data::table::{self, OffCentreRow, TableError};
use std::sync::OnceLock;

/// Why the off-centre surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OffCentreError {
    #[error(
        "inlet offset e/R_o = {value:.4} is not in [0, {max}] (the off-centre table): run `softfuse fold --aspect A --inlet-offset EPS` for a full solve up to 0.9"
    )]
    Offset { value: f64, max: f64 },
    #[error(
        "aspect ratio A = {value} is outside the off-centre table [{min}, {max}]: run `softfuse fold --aspect A --inlet-offset EPS` for a full solve"
    )]
    Aspect { value: f64, min: f64, max: f64 },
}

/// The ratio at one point with its band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OffCentreRatio {
    /// `C(A, eps)/C(A, 0)`.
    pub ratio: f64,
    /// Its band (absolute).
    pub error: f64,
}

/// How good the interpolant is, for reports.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OffCentreQuality {
    /// Largest leave-one-A-out error of the ratio over the interior A (relative).
    pub loo_aspect_max: f64,
    /// Largest leave-one-offset-out error over the interior offsets (relative).
    pub loo_offset_max: f64,
    /// Largest error bar of the table's ratios.
    pub table_error_max: f64,
    pub aspects: usize,
    /// Rows of the table (each A has its own offsets: denser near 0 at large A).
    pub rows: usize,
}

/// The off-centre surrogate.
#[derive(Debug, Clone)]
pub struct OffCentreSurrogate {
    /// Tabulated A (ascending) and `ln A`.
    aspects: Vec<f64>,
    log_aspects: Vec<f64>,
    /// The largest offset, the same at every A.
    offset_max: f64,
    /// Per A, the interpolant of `ratio - 1` in the offset (at that A's own offsets, the
    /// first 0); the error bars per A, per offset.
    columns: Vec<Column>,
    errors: Vec<Vec<f64>>,
    quality: OffCentreQuality,
    loo_aspect: Vec<(f64, f64, f64)>,
    loo_offset: Vec<(f64, f64, f64)>,
}

/// The slopes of the monotone piecewise-cubic interpolant of `(xs, ys)` (Fritsch–Carlson:
/// zero where the data turn, a weighted harmonic mean of the secants elsewhere; at the
/// ends the one-sided three-point slope, kept to the secant's sign and to three times
/// it where the data turn, as in Moler's `pchip`). With the end secants instead, leaving
/// out A = 1.25 at eps = 0.5 (next to the table's end) missed by 1.3e-3 instead of 9.9e-4.
pub(crate) fn slopes(xs: &[f64], ys: &[f64]) -> Vec<f64> {
    let n = xs.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let secant: Vec<f64> = (0..n - 1)
        .map(|i| (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]))
        .collect();
    let mut d = vec![0.0; n];
    d[0] = secant[0];
    d[n - 1] = secant[n - 2];
    if n > 2 {
        let end = |h0: f64, h1: f64, s0: f64, s1: f64| {
            let v = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
            if v * s0 <= 0.0 {
                0.0
            } else if s0 * s1 <= 0.0 && v.abs() > 3.0 * s0.abs() {
                3.0 * s0
            } else {
                v
            }
        };
        d[0] = end(xs[1] - xs[0], xs[2] - xs[1], secant[0], secant[1]);
        d[n - 1] = end(
            xs[n - 1] - xs[n - 2],
            xs[n - 2] - xs[n - 3],
            secant[n - 2],
            secant[n - 3],
        );
    }
    for i in 1..n - 1 {
        d[i] = if secant[i - 1] * secant[i] <= 0.0 {
            0.0
        } else {
            // The weighted harmonic mean (Fritsch–Butland), which keeps monotone data
            // monotone.
            let (h0, h1) = (xs[i] - xs[i - 1], xs[i + 1] - xs[i]);
            let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w0 + w1) / (w0 / secant[i - 1] + w1 / secant[i])
        };
    }
    d
}

/// The interpolant of `(xs, ys)` with slopes `d` at `x` (clamped to the ends).
pub(crate) fn hermite(xs: &[f64], ys: &[f64], d: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if n == 1 {
        return ys[0];
    }
    let k = xs.partition_point(|v| *v <= x).clamp(1, n - 1) - 1;
    let h = xs[k + 1] - xs[k];
    let t = ((x - xs[k]) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    ys[k] * (2.0 * t3 - 3.0 * t2 + 1.0)
        + d[k] * h * (t3 - 2.0 * t2 + t)
        + ys[k + 1] * (-2.0 * t3 + 3.0 * t2)
        + d[k + 1] * h * (t3 - t2)
}

/// One A's column as its interpolant in `eps`: `(ratio - 1)(1 - eps^2)` against `eps^2`
/// with its monotone slopes, so that it is even and starts as `eps^2`. The factor `1 -
/// eps^2` is the rigid pressure's total over the disc relative to the centred cell's,
/// which sets the steep rise at small A; taking it out halves the leave-one-offset-out
/// error there (measured: 9.9e-3 to 5e-3 at A = 1, eps = 0.4). Built once per column (the
/// slopes do not depend on the offset asked for).
#[derive(Debug, Clone)]
struct Column {
    offsets: Vec<f64>,
    squares: Vec<f64>,
    scaled: Vec<f64>,
    slopes: Vec<f64>,
}

impl Column {
    /// The column of `ratio - 1` values `ys` at offsets `xs` (the first 0).
    fn new(xs: &[f64], ys: &[f64]) -> Self {
        let squares: Vec<f64> = xs.iter().map(|x| x * x).collect();
        let scaled: Vec<f64> = ys
            .iter()
            .zip(&squares)
            .map(|(y, s)| y * (1.0 - s))
            .collect();
        let slopes = slopes(&squares, &scaled);
        Self {
            offsets: xs.to_vec(),
            squares,
            scaled,
            slopes,
        }
    }

    /// `ratio - 1` at `eps`.
    fn at(&self, eps: f64) -> f64 {
        hermite(&self.squares, &self.scaled, &self.slopes, eps * eps) / (1.0 - eps * eps)
    }
}

/// `ratio - 1` at `(ln A, eps)` from the `columns` at `log_aspects`.
fn interpolate<'a>(
    log_aspects: &[f64],
    columns: impl Iterator<Item = &'a Column>,
    la: f64,
    eps: f64,
) -> f64 {
    let at: Vec<f64> = columns.map(|col| col.at(eps)).collect();
    hermite(log_aspects, &at, &slopes(log_aspects, &at), la)
}

impl OffCentreSurrogate {
    /// The surrogate of the table's rows (every A with 3 offsets or more from 0 to the
    /// same largest offset).
    pub fn from_rows(rows: &[OffCentreRow]) -> Result<Self, TableError> {
        let mut aspects: Vec<f64> = rows.iter().map(|r| r.aspect).collect();
        aspects.sort_by(f64::total_cmp);
        aspects.dedup();
        let malformed = |reason: String| TableError::Malformed {
            file: "data/offcentre.csv".into(),
            reason,
        };
        if aspects.len() < 3 {
            return Err(malformed("the off-centre table needs 3 A or more".into()));
        }
        let mut offsets: Vec<Vec<f64>> = Vec::with_capacity(aspects.len());
        let mut excess: Vec<Vec<f64>> = Vec::with_capacity(aspects.len());
        let mut errors: Vec<Vec<f64>> = Vec::with_capacity(aspects.len());
        for &a in &aspects {
            let mut c: Vec<&OffCentreRow> = rows.iter().filter(|r| r.aspect == a).collect();
            c.sort_by(|x, y| x.inlet_offset.total_cmp(&y.inlet_offset));
            let eps: Vec<f64> = c.iter().map(|r| r.inlet_offset).collect();
            let distinct = eps.windows(2).all(|w| w[0] < w[1]);
            if eps.len() < 3 || eps[0] != 0.0 || !distinct {
                return Err(malformed(format!(
                    "A = {a} needs 3 distinct offsets or more from 0"
                )));
            }
            offsets.push(eps);
            excess.push(c.iter().map(|r| r.ratio - 1.0).collect());
            errors.push(c.iter().map(|r| r.ratio_err).collect());
        }
        let offset_max = offsets[0].last().copied().unwrap_or(0.0);
        if let Some(i) = offsets.iter().position(|e| e.last() != Some(&offset_max)) {
            return Err(malformed(format!(
                "A = {} does not reach the first A's largest offset {offset_max}",
                aspects[i]
            )));
        }
        let log_aspects: Vec<f64> = aspects.iter().map(|a| a.ln()).collect();
        let columns: Vec<Column> = offsets
            .iter()
            .zip(&excess)
            .map(|(eps, col)| Column::new(eps, col))
            .collect();
        let table_error_max = errors.iter().flatten().fold(0.0_f64, |m, v| m.max(*v));
        // Each interior A left out and interpolated from the others, at each of its
        // offsets.
        let loo_aspect: Vec<(f64, f64, f64)> = (1..aspects.len() - 1)
            .flat_map(|i| {
                let la: Vec<f64> = log_aspects
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != i)
                    .map(|(_, l)| *l)
                    .collect();
                let (excess, log_aspects, aspects, columns) =
                    (&excess, &log_aspects, &aspects, &columns);
                let eps = &columns[i].offsets;
                (1..eps.len()).map(move |k| {
                    let others = columns
                        .iter()
                        .enumerate()
                        .filter(|(j, _)| *j != i)
                        .map(|(_, c)| c);
                    let p = interpolate(&la, others, log_aspects[i], eps[k]);
                    (
                        aspects[i],
                        eps[k],
                        (p - excess[i][k]).abs() / (1.0 + excess[i][k]),
                    )
                })
            })
            .collect();
        // Each interior offset left out of its A's column.
        let loo_offset: Vec<(f64, f64, f64)> = aspects
            .iter()
            .zip(offsets.iter().zip(&excess))
            .flat_map(|(&a, (eps, col))| {
                (1..eps.len() - 1).map(move |k| {
                    let (xs, ys): (Vec<f64>, Vec<f64>) = eps
                        .iter()
                        .zip(col)
                        .enumerate()
                        .filter(|(j, _)| *j != k)
                        .map(|(_, (x, y))| (*x, *y))
                        .unzip();
                    let e = (Column::new(&xs, &ys).at(eps[k]) - col[k]).abs() / (1.0 + col[k]);
                    (a, eps[k], e)
                })
            })
            .collect();
        let max = |v: &[(f64, f64, f64)]| v.iter().fold(0.0_f64, |m, x| m.max(x.2));
        let (loo_aspect_max, loo_offset_max) = (max(&loo_aspect), max(&loo_offset));
        let quality = OffCentreQuality {
            loo_aspect_max,
            loo_offset_max,
            table_error_max,
            aspects: aspects.len(),
            rows: offsets.iter().map(Vec::len).sum(),
        };
        Ok(Self {
            aspects,
            log_aspects,
            offset_max,
            columns,
            errors,
            quality,
            loo_aspect,
            loo_offset,
        })
    }

    /// The leave-one-A-out errors `(A, eps, relative error)`.
    pub fn leave_one_aspect_out(&self) -> &[(f64, f64, f64)] {
        &self.loo_aspect
    }

    /// The leave-one-offset-out errors `(A, eps, relative error)`.
    pub fn leave_one_offset_out(&self) -> &[(f64, f64, f64)] {
        &self.loo_offset
    }

    pub fn quality(&self) -> &OffCentreQuality {
        &self.quality
    }

    /// The tabulated range: `(A_min, A_max, eps_max)`.
    pub fn range(&self) -> (f64, f64, f64) {
        let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
        (
            self.aspects.first().copied().unwrap_or(f64::NAN),
            last(&self.aspects),
            self.offset_max,
        )
    }

    /// `C(A, eps)/C(A, 0)` with its band (`eps` of either sign: the ratio is even).
    pub fn ratio(&self, aspect: f64, offset: f64) -> Result<OffCentreRatio, OffCentreError> {
        let (a_min, a_max, eps_max) = self.range();
        let eps = offset.abs();
        if eps.is_nan() || eps > eps_max {
            return Err(OffCentreError::Offset {
                value: offset,
                max: eps_max,
            });
        }
        if !(aspect >= a_min && aspect <= a_max) {
            return Err(OffCentreError::Aspect {
                value: aspect,
                min: a_min,
                max: a_max,
            });
        }
        if eps == 0.0 {
            return Ok(OffCentreRatio {
                ratio: 1.0,
                error: 0.0,
            });
        }
        // Below the first tabulated offset the band shrinks with eps^2: C(A, eps) is even
        // in eps and the off-centre solve is the centred one at eps = 0, so the error of
        // the ratio (its discrete eps^2 coefficient's) vanishes like eps^2 too; the band
        // there is the band at that offset scaled by (eps/eps_1)^2, continuous from 0.
        let first = self
            .columns
            .iter()
            .filter_map(|c| c.offsets.get(1).copied())
            .fold(f64::INFINITY, f64::min);
        if eps < first {
            let la = aspect.ln();
            let excess = interpolate(&self.log_aspects, self.columns.iter(), la, eps);
            let at_first = self.ratio(aspect, first)?;
            return Ok(OffCentreRatio {
                ratio: 1.0 + excess,
                error: at_first.error * (eps / first).powi(2),
            });
        }
        let la = aspect.ln();
        let excess = interpolate(&self.log_aspects, self.columns.iter(), la, eps);
        // The table's bars around the point.
        let i = self
            .aspects
            .partition_point(|a| *a <= aspect)
            .clamp(1, self.aspects.len() - 1);
        let table = [i - 1, i]
            .iter()
            .flat_map(|&ii| {
                let eps_of = &self.columns[ii].offsets;
                let k = eps_of
                    .partition_point(|e| *e <= eps)
                    .clamp(1, eps_of.len() - 1);
                [k - 1, k].map(|kk| self.errors[ii][kk])
            })
            .fold(0.0_f64, f64::max);
        let ratio = 1.0 + excess;
        let q = &self.quality;
        Ok(OffCentreRatio {
            ratio,
            error: table + ratio * q.loo_aspect_max.max(q.loo_offset_max),
        })
    }
}

impl OffCentreSurrogate {
    /// `(dln rho/dln A, dln rho/dln eps)` of the ratio `rho` at `(aspect, offset)`, by
    /// central differences of the interpolant (relative step 1e-4, one-sided at the
    /// table's ends; `(0, 0)` at the centre, where the ratio is flat).
    pub fn log_slopes(&self, aspect: f64, offset: f64) -> Result<(f64, f64), OffCentreError> {
        let eps = offset.abs();
        let at = |a: f64, e: f64| self.ratio(a, e).map(|r| r.ratio.ln());
        let centre = at(aspect, eps)?;
        if eps == 0.0 {
            return Ok((0.0, 0.0));
        }
        let (a_min, a_max, eps_max) = self.range();
        let h: f64 = 1e-4;
        let slope = |lo: f64, hi: f64, f: &dyn Fn(f64) -> Result<f64, OffCentreError>| {
            // `lo`, `hi`: the log steps down and up that stay in the table.
            let (down, up) = (f(-lo)?, f(hi)?);
            Ok::<f64, OffCentreError>((up - down) / (lo + hi))
        };
        let room = |x: f64, max: f64| if x * h.exp() <= max { h } else { 0.0 };
        let along_a = slope(
            if aspect * (-h).exp() >= a_min { h } else { 0.0 },
            room(aspect, a_max),
            &|d| {
                if d == 0.0 {
                    Ok(centre)
                } else {
                    at(aspect * d.exp(), eps)
                }
            },
        )?;
        let along_eps = slope(h, room(eps, eps_max), &|d| {
            if d == 0.0 {
                Ok(centre)
            } else {
                at(aspect, eps * d.exp())
            }
        })?;
        Ok((along_a, along_eps))
    }
}

impl OffCentreSurrogate {
    /// The surrogate of the embedded table.
    pub fn embedded() -> &'static OffCentreSurrogate {
        static CELL: OnceLock<OffCentreSurrogate> = OnceLock::new();
        CELL.get_or_init(|| {
            // The build script builds this very interpolant from this very text with this
            // very code and fails the build if it cannot, so this cannot fail here.
            table::read("data/offcentre.csv", OFFCENTRE_CSV)
                .and_then(|rows: Vec<OffCentreRow>| OffCentreSurrogate::from_rows(&rows))
                .unwrap_or_else(|e| panic!("embedded off-centre table: {e}"))
        })
    }
}
