//! The channel fuse: `C_ch(L/d, W/d)` of `Q_c = C_ch G b^4 W/(12 mu d^2)` from
//! `data/channel_constant.csv` (`softfuse table --channel`), with its band, and the
//! refusals where the table says the bonded channel does not fold.
//!
//! Owns the interpolant, its range, its band and what it refuses. Bonded side walls: in
//! each tabulated width, a monotone piecewise-cubic (Fritsch–Carlson) interpolant in
//! `ln(L/d)` through that width's folding rows; between widths, linear in `d/W` (the fold
//! approaches plane strain like `d/W`). It answers only where the four table rows around
//! the point fold, none of them a high fold near the side wall ([`NEAR_WALL_FOLD`]). Where none of them folds it refuses: the channel throttles without a
//! cutoff, and the flux its branch reached is a lower bound. Where some fold and some do
//! not it refuses too: the fold's return lies in that cell, and a full solve decides.
//! Frictionless walls: the plane-strain rows, the same interpolant in `ln(L/d)`.
//!
//! The band is the largest table error bar among the rows around the point, plus the
//! interpolant's leave-one-out error (relative, times the value): in length, the largest
//! at the two tabulated lengths around the point over every width; in width, the largest
//! over the table. Each leave-one-out is taken at twice the table's spacing, so it
//! bounds the error at the table's own spacing.

use crate::offcentre::{hermite, slopes};
use softfuse_data::files::CHANNEL_CONSTANT_CSV;
use softfuse_data::table::{self, ChannelRow, TableError};
use std::sync::OnceLock;

/// A fold within this distance of the side wall (slab depths) with a bulge above
/// [`NEAR_WALL_BULGE`] is not served: such a fold depends on the grading into the corner
/// of the loaded surface and the bonded wall. At `(L/d, W/d) = (8, 14)` (0.65 d from the
/// wall, bulge 0.74 b) and `(16, 12)` (0.43 d, 0.85 b), the default mesh folds and the
/// same mesh with its corners graded twice as densely does not. Folds away from the wall,
/// or near it with a moderate bulge, keep their fold and value under that refinement:
/// `(2, 8)` 0.56 d and 0.69 b, 3.766 against 3.748; `(2, 16)` 3.579 against 3.567;
/// `(4, 24)` 1.8776 against 1.8793 (docs/channel.md).
pub const NEAR_WALL_FOLD: f64 = 1.0;
/// See [`NEAR_WALL_FOLD`].
pub const NEAR_WALL_BULGE: f64 = 0.7;

/// Whether a bonded row's fold is served: it folds, away from the side wall or with a
/// moderate bulge.
fn served(r: &ChannelRow) -> bool {
    r.folds && (r.bulge_from_wall >= NEAR_WALL_FOLD || r.beta <= NEAR_WALL_BULGE)
}

/// Why the channel surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChannelError {
    #[error(
        "channel length L/d = {} is outside the channel table [{min}, {max}]: run `softfuse fold --channel-length L/d --channel-width W/d` for a full solve",
        ratio(*value)
    )]
    Length { value: f64, min: f64, max: f64 },
    #[error(
        "channel width W/d = {} is outside the channel table [{min}, {max}]: run `softfuse fold --channel-length L/d --channel-width W/d` for a full solve",
        ratio(*value)
    )]
    Width { value: f64, min: f64, max: f64 },
    #[error(
        "a bonded channel of L/d = {l}, W/d = {w} has no steady fold: it throttles to a nearly closed gap (its branch still rises at a bulge of {bulge:.2} b, flux parameter {flux_reached:.3}) and chokes only above a limiting flux that the table does not serve; `softfuse verify` (or `fold --channel-length {l} --channel-width {w} --limiting-flux`) brackets it with a full solve",
        l = ratio(*length),
        w = ratio(*width)
    )]
    NoFold {
        length: f64,
        width: f64,
        flux_reached: f64,
        bulge: f64,
    },
    #[error(
        "a bonded channel of L/d = {l}, W/d = {w} lies where the fold returns (between table rows that fold and rows that do not, or where a high fold sits within one depth of the side wall and depends on the corner's grading): run `softfuse fold --channel-length {l} --channel-width {w} --mesh fine` to decide",
        l = ratio(*length),
        w = ratio(*width)
    )]
    Undecided { length: f64, width: f64 },
    #[error(transparent)]
    Table(#[from] TableError),
}

/// A ratio as messages quote it: four decimals at most, trailing zeros dropped (no
/// `2.0000000000000018`).
fn ratio(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let t = format!("{v:.4}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `C_ch` at one point with its band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ChannelConstant {
    pub c_crit: f64,
    /// Its band (absolute): table error bar plus interpolation error.
    pub error: f64,
    pub table_error: f64,
    pub fit_error: f64,
}

/// How good the interpolant is, for reports.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ChannelQuality {
    /// Largest leave-one-length-out error over the interior rows that fold (relative).
    pub loo_length_max: f64,
    /// Largest leave-one-width-out error over the interior widths (relative).
    pub loo_width_max: f64,
    pub rows: usize,
}

/// The channel table as an interpolant.
#[derive(Debug, Clone)]
pub struct ChannelSurrogate {
    lengths: Vec<f64>,
    widths: Vec<f64>,
    /// `bonded[i][j]`: the row at `lengths[i]`, `widths[j]`.
    bonded: Vec<Vec<ChannelRow>>,
    /// The plane-strain row of each length.
    plane: Vec<ChannelRow>,
    /// The largest leave-one-length-out error (relative) at each length, over the widths
    /// and the plane-strain row (the end lengths take their neighbour's).
    loo_at_length: Vec<f64>,
    quality: ChannelQuality,
}

/// The interpolant in `ln L` through the points `(ln L, C)`, at `ln_l`.
fn in_length(points: &[(f64, f64)], ln_l: f64) -> f64 {
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
    hermite(&xs, &ys, &slopes(&xs, &ys), ln_l)
}

impl ChannelSurrogate {
    /// Parses the table (every `(L, W)` of its grid once, sorted as written).
    pub fn from_csv(file: &str, text: &str) -> Result<Self, TableError> {
        let rows: Vec<ChannelRow> = table::read(file, text)?;
        let bad = |reason: String| TableError::Malformed {
            file: file.into(),
            reason,
        };
        let mut lengths: Vec<f64> = rows.iter().map(|r| r.channel_length).collect();
        lengths.dedup();
        let mut widths: Vec<f64> = rows
            .iter()
            .filter(|r| r.bonded)
            .map(|r| r.channel_width)
            .collect();
        widths.sort_by(f64::total_cmp);
        widths.dedup();
        if lengths.len() < 2 || widths.len() < 2 {
            return Err(bad(
                "the channel table needs two lengths and two widths at least".into(),
            ));
        }
        let mut bonded = Vec::new();
        let mut plane = Vec::new();
        for &l in &lengths {
            let of_length: Vec<&ChannelRow> =
                rows.iter().filter(|r| r.channel_length == l).collect();
            let p = of_length
                .iter()
                .find(|r| !r.bonded)
                .ok_or_else(|| bad(format!("no plane-strain row at L/d = {l}")))?;
            plane.push(**p);
            let mut column = Vec::new();
            for &w in &widths {
                let r = of_length
                    .iter()
                    .find(|r| r.bonded && r.channel_width == w)
                    .ok_or_else(|| bad(format!("no bonded row at L/d = {l}, W/d = {w}")))?;
                column.push(**r);
            }
            bonded.push(column);
        }
        let mut s = Self {
            lengths,
            widths,
            bonded,
            plane,
            loo_at_length: Vec::new(),
            quality: ChannelQuality {
                loo_length_max: 0.0,
                loo_width_max: 0.0,
                rows: rows.len(),
            },
        };
        let (quality, loo_at_length) = s.cross_validate();
        s.quality = quality;
        s.loo_at_length = loo_at_length;
        Ok(s)
    }

    /// The embedded table, parsed once.
    pub fn embedded() -> &'static Result<ChannelSurrogate, TableError> {
        static S: OnceLock<Result<ChannelSurrogate, TableError>> = OnceLock::new();
        S.get_or_init(|| Self::from_csv("channel_constant.csv", CHANNEL_CONSTANT_CSV))
    }

    pub fn quality(&self) -> ChannelQuality {
        self.quality
    }

    /// The tabulated ranges of `L/d` and `W/d`.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let r = |v: &[f64]| (v[0], v[v.len() - 1]);
        (r(&self.lengths), r(&self.widths))
    }

    /// The folding rows of width `j` as `(ln L, C)`, leaving out length `skip`.
    fn column(&self, j: usize, skip: Option<usize>) -> Vec<(f64, f64)> {
        (0..self.lengths.len())
            .filter(|i| Some(*i) != skip && served(&self.bonded[*i][j]))
            .map(|i| (self.lengths[i].ln(), self.bonded[i][j].c_crit))
            .collect()
    }

    /// The value of width column `j` at `ln_l` (leaving out length `skip`).
    fn column_value(&self, j: usize, ln_l: f64, skip: Option<usize>) -> f64 {
        in_length(&self.column(j, skip), ln_l)
    }

    fn cross_validate(&self) -> (ChannelQuality, Vec<f64>) {
        let (nl, nw) = (self.lengths.len(), self.widths.len());
        let mut at_length = vec![0.0f64; nl];
        // The leave-one-out at length i reads lengths i - 1 and i + 1.
        #[allow(clippy::needless_range_loop)]
        for i in 1..nl.saturating_sub(1) {
            for j in 0..nw {
                let folds = |k: usize| served(&self.bonded[k][j]);
                if folds(i - 1) && folds(i) && folds(i + 1) {
                    let v = self.column_value(j, self.lengths[i].ln(), Some(i));
                    let c = self.bonded[i][j].c_crit;
                    at_length[i] = at_length[i].max(((v - c) / c).abs());
                }
            }
            // The plane-strain rows too.
            let pts: Vec<(f64, f64)> = (0..nl)
                .filter(|k| *k != i)
                .map(|k| (self.lengths[k].ln(), self.plane[k].c_crit))
                .collect();
            let v = in_length(&pts, self.lengths[i].ln());
            let c = self.plane[i].c_crit;
            at_length[i] = at_length[i].max(((v - c) / c).abs());
        }
        if nl > 2 {
            at_length[0] = at_length[1];
            at_length[nl - 1] = at_length[nl - 2];
        }
        let mut loo_width = 0.0f64;
        for i in 0..nl {
            for j in 1..nw.saturating_sub(1) {
                let row = |k: usize| &self.bonded[i][k];
                if served(row(j - 1)) && served(row(j)) && served(row(j + 1)) {
                    let (v0, v1) = (1.0 / self.widths[j - 1], 1.0 / self.widths[j + 1]);
                    let t = (1.0 / self.widths[j] - v0) / (v1 - v0);
                    let v = row(j - 1).c_crit + t * (row(j + 1).c_crit - row(j - 1).c_crit);
                    let c = row(j).c_crit;
                    loo_width = loo_width.max(((v - c) / c).abs());
                }
            }
        }
        (
            ChannelQuality {
                loo_length_max: at_length.iter().copied().fold(0.0, f64::max),
                loo_width_max: loo_width,
                rows: self.quality.rows,
            },
            at_length,
        )
    }

    /// The leave-one-length-out error (relative) of the interval of lengths around
    /// `length`: the larger of its two ends'.
    fn loo_near(&self, length: f64) -> f64 {
        let n = self.lengths.len();
        let k = self
            .lengths
            .partition_point(|v| *v <= length)
            .clamp(1, n - 1);
        self.loo_at_length[k - 1].max(self.loo_at_length[k])
    }

    fn check_length(&self, length: f64) -> Result<(), ChannelError> {
        let ((lo, hi), _) = self.ranges();
        if !(length.is_finite() && (lo..=hi).contains(&length)) {
            return Err(ChannelError::Length {
                value: length,
                min: lo,
                max: hi,
            });
        }
        Ok(())
    }

    /// `C_ch` of the plane-strain channel (frictionless side walls) at `L/d`.
    pub fn plane_strain(&self, length: f64) -> Result<ChannelConstant, ChannelError> {
        self.check_length(length)?;
        let pts: Vec<(f64, f64)> = self
            .lengths
            .iter()
            .zip(&self.plane)
            .map(|(l, r)| (l.ln(), r.c_crit))
            .collect();
        let c = in_length(&pts, length.ln());
        let k = self
            .lengths
            .partition_point(|v| *v <= length)
            .clamp(1, self.lengths.len() - 1);
        let table_error = self.plane[k - 1].c_err.max(self.plane[k].c_err);
        let fit_error = if self.lengths.contains(&length) {
            0.0
        } else {
            self.loo_near(length) * c
        };
        Ok(ChannelConstant {
            c_crit: c,
            error: table_error + fit_error,
            table_error,
            fit_error,
        })
    }

    /// `C_ch` of the bonded channel at `(L/d, W/d)`, or why there is none.
    pub fn bonded(&self, length: f64, width: f64) -> Result<ChannelConstant, ChannelError> {
        self.check_length(length)?;
        let (_, (wlo, whi)) = self.ranges();
        if !(width.is_finite() && (wlo..=whi).contains(&width)) {
            return Err(ChannelError::Width {
                value: width,
                min: wlo,
                max: whi,
            });
        }
        let bracket = |v: &[f64], x: f64| {
            let k = v.partition_point(|t| *t <= x).clamp(1, v.len() - 1);
            (k - 1, k)
        };
        let (i0, i1) = bracket(&self.lengths, length);
        let (j0, j1) = bracket(&self.widths, width);
        // On a grid line only its own rows matter.
        let is = if length == self.lengths[i0] {
            vec![i0]
        } else if length == self.lengths[i1] {
            vec![i1]
        } else {
            vec![i0, i1]
        };
        let js = if width == self.widths[j0] {
            vec![j0]
        } else if width == self.widths[j1] {
            vec![j1]
        } else {
            vec![j0, j1]
        };
        let corners: Vec<&ChannelRow> = is
            .iter()
            .flat_map(|i| js.iter().map(move |j| (*i, *j)))
            .map(|(i, j)| &self.bonded[i][j])
            .collect();
        if corners.iter().all(|r| !r.folds) {
            let lowest = corners
                .iter()
                .min_by(|a, b| a.c_crit.total_cmp(&b.c_crit))
                .expect("corners exist");
            return Err(ChannelError::NoFold {
                length,
                width,
                flux_reached: lowest.c_crit,
                bulge: lowest.beta,
            });
        }
        if corners.iter().any(|r| !served(r)) {
            return Err(ChannelError::Undecided { length, width });
        }
        let ln_l = length.ln();
        let value = |j: usize| self.column_value(j, ln_l, None);
        let c = if js.len() == 1 {
            value(js[0])
        } else {
            let (v0, v1) = (1.0 / self.widths[j0], 1.0 / self.widths[j1]);
            let t = (1.0 / width - v0) / (v1 - v0);
            value(j0) + t * (value(j1) - value(j0))
        };
        let table_error = corners.iter().map(|r| r.c_err).fold(0.0, f64::max);
        // On a tabulated length (width) nothing is interpolated along it.
        let along_length = if is.len() == 1 {
            0.0
        } else {
            self.loo_near(length)
        };
        let along_width = if js.len() == 1 {
            0.0
        } else {
            self.quality.loo_width_max
        };
        let fit_error = along_length.max(along_width) * c;
        Ok(ChannelConstant {
            c_crit: c,
            error: table_error + fit_error,
            table_error,
            fit_error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small table: lengths 2, 4, 8; plane-strain rows; bonded widths 1, 4, 16 where the
    /// narrowest never folds and 4 folds only at L/d = 2.
    fn synthetic() -> String {
        let mut rows = Vec::new();
        for (l, plane) in [(2.0, 3.4), (4.0, 1.8), (8.0, 1.45)] {
            rows.push(ChannelRow {
                channel_length: l,
                channel_width: 1.0,
                bonded: false,
                folds: true,
                c_crit: plane,
                c_err: 1e-3,
                beta: 0.6,
                bulge_from_outlet: 0.2,
                bulge_from_wall: 0.5,
                inlet_pressure: 20.0,
            });
            for w in [1.0, 4.0, 16.0] {
                let folds = w > 10.0 || (w > 2.0 && l < 3.0);
                rows.push(ChannelRow {
                    channel_length: l,
                    channel_width: w,
                    bonded: true,
                    folds,
                    c_crit: if folds { plane + 1.8 / w } else { 3.0 * plane },
                    c_err: 2e-3,
                    beta: if folds { 0.7 } else { 0.97 },
                    bulge_from_outlet: 0.2,
                    bulge_from_wall: 0.5 * w,
                    inlet_pressure: 30.0,
                });
            }
        }
        table::write(&rows).expect("writes")
    }

    #[test]
    fn the_table_is_matched_at_its_rows_and_refuses_where_it_does_not_fold() {
        let s = ChannelSurrogate::from_csv("t", &synthetic()).expect("parses");
        // At a row: the row's value, its band the row's error plus the interpolation's.
        let c = s.bonded(8.0, 16.0).expect("folds");
        assert!((c.c_crit - (1.45 + 1.8 / 16.0)).abs() < 1e-12);
        assert!((c.table_error - 2e-3).abs() < 1e-15 && c.error >= c.table_error);
        // Between widths: linear in d/W, which this table is exactly.
        let c = s.bonded(2.0, 8.0).expect("folds");
        assert!((c.c_crit - (3.4 + 1.8 / 8.0)).abs() < 1e-12, "{c:?}");
        // Narrow: no fold, with the flux reached.
        match s.bonded(8.0, 2.0) {
            Err(ChannelError::NoFold { flux_reached, .. }) => assert!(flux_reached > 4.0),
            other => panic!("{other:?}"),
        }
        // Between a folding and a throttling row: undecided.
        assert!(matches!(
            s.bonded(3.0, 4.0),
            Err(ChannelError::Undecided { .. })
        ));
        // Outside the table.
        assert!(matches!(
            s.bonded(1.5, 4.0),
            Err(ChannelError::Length { .. })
        ));
        assert!(matches!(
            s.bonded(4.0, 20.0),
            Err(ChannelError::Width { .. })
        ));
        assert!(matches!(
            s.bonded(f64::NAN, 4.0),
            Err(ChannelError::Length { .. })
        ));
        // The plane-strain channel at a row.
        assert!((s.plane_strain(4.0).expect("in range").c_crit - 1.8).abs() < 1e-12);
        // Messages name the geometry and the way out.
        let e = s.bonded(8.0, 2.0).expect_err("no fold").to_string();
        assert!(
            e.contains("has no steady fold") && e.contains("W/d = 2"),
            "{e}"
        );
    }

    #[test]
    fn the_embedded_table_is_matched_at_its_served_rows_and_refuses_the_rest() {
        let s = ChannelSurrogate::embedded()
            .as_ref()
            .expect("the committed table parses");
        let rows: Vec<ChannelRow> =
            table::read("channel_constant.csv", CHANNEL_CONSTANT_CSV).expect("rows");
        let (mut served_rows, mut refused) = (0, 0);
        for r in rows.iter().filter(|r| r.bonded) {
            match s.bonded(r.channel_length, r.channel_width) {
                Ok(c) => {
                    assert!(served(r), "{r:?} answered");
                    assert!((c.c_crit - r.c_crit).abs() < 1e-12, "{r:?}: {c:?}");
                    assert!((c.table_error - r.c_err).abs() < 1e-15 && c.fit_error == 0.0);
                    served_rows += 1;
                }
                Err(ChannelError::NoFold { .. }) => {
                    assert!(!r.folds, "{r:?}");
                    refused += 1;
                }
                Err(ChannelError::Undecided { .. }) => {
                    assert!(!served(r), "{r:?}");
                    refused += 1;
                }
                Err(e) => panic!("{r:?}: {e}"),
            }
        }
        assert!(
            served_rows > 20 && refused > 20,
            "{served_rows} served, {refused} refused"
        );
        let q = s.quality();
        assert!(
            q.loo_length_max.is_finite() && q.loo_width_max.is_finite(),
            "{q:?}"
        );
        // The plane-strain rows at their lengths.
        for r in rows.iter().filter(|r| !r.bonded) {
            let c = s.plane_strain(r.channel_length).expect("in range");
            assert!((c.c_crit - r.c_crit).abs() < 1e-12);
        }
    }

    #[test]
    fn a_table_missing_a_row_is_refused_with_the_row() {
        let text = synthetic();
        let cut: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with("4.000,4.000,1"))
            .collect();
        let e = ChannelSurrogate::from_csv("t", &(cut.join("\n") + "\n")).expect_err("missing");
        assert!(e.to_string().contains("L/d = 4, W/d = 4"), "{e}");
    }
}
