//! The compressible slab: the shift of the critical constant with the compressibility
//! `kappa = G/K`, and the compressibility `kappa*(A)` beyond which there is no cutoff.
//!
//! Owns the reading of `data/compressibility.csv` and `data/critical_compressibility.csv`
//! (written by `softfuse table --compressible`) and their interpolation:
//!
//! ```text
//!   C(A, kappa) = C(A) (1 + delta(A, kappa)),   delta(A, 0) = 0 exactly,
//! ```
//!
//! so that `kappa = 0` is the incompressible surrogate bit for bit. Within a tabulated A,
//! `delta/kappa` (finite at `kappa = 0`, where `delta` is linear) is interpolated linearly
//! in `kappa`; between tabulated A, the two neighbours are evaluated at the same
//! `kappa/kappa*(A)` and interpolated linearly in `ln A`, as is `kappa*(A)`. Outside the
//! tabulated A the nearest row is used and the result says so (`delta` varies by a few per
//! cent of itself over the largest tabulated A). Below the smallest tabulated A, where
//! `kappa*` keeps falling, a compressible slab is refused. The band is the table's error plus the
//! interpolation's largest leave-one-out error (measured, see [`leave_one_out`]).

use softfuse_data::files::{COMPRESSIBILITY_CSV, CRITICAL_COMPRESSIBILITY_CSV};
use softfuse_data::table::{self, CuspRow, ShiftRow, TableError};
use std::sync::OnceLock;

/// Why the compressible surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompressibilityError {
    #[error("compressibility G/K = {value} is not a number in [0, 0.1]")]
    Invalid { value: f64 },
    #[error(
        "no cutoff: the slab's compressibility G/K = {kappa:.3e} is at or beyond kappa*(A = {aspect:.4}) = {kappa_star:.3e} (+/- {kappa_star_err:.1e}), where the fold disappears; the gap narrows to a few per cent of b at the rim as the flux grows and the cell throttles instead of choking"
    )]
    NoCutoff {
        kappa: f64,
        aspect: f64,
        kappa_star: f64,
        kappa_star_err: f64,
    },
    #[error(
        "compressibility G/K = {kappa:.3e} is {share_pct:.1} % of kappa*(A = {aspect:.4}) = {kappa_star:.3e}, where the cutoff disappears; the shift table reaches {served_pct:.0} % of kappa* at this A: the cutoff is not a robust number this close"
    )]
    NearCusp {
        kappa: f64,
        aspect: f64,
        kappa_star: f64,
        /// `100 kappa/kappa*`.
        share_pct: f64,
        /// How far the table row that refused reaches, in per cent of its `kappa*`.
        served_pct: f64,
    },
    #[error(
        "the compressible slab is tabulated for A >= {min} and its cutoff disappears at a compressibility that falls with A (kappa* = {kappa_star_min:.2e} at A = {min}); A = {aspect:.4} is below: run `softfuse fold --aspect {aspect:.4} --compressibility <G/K>`"
    )]
    BelowTable {
        aspect: f64,
        min: f64,
        kappa_star_min: f64,
    },
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{file}: {reason}")]
    Incomplete { file: &'static str, reason: String },
}

/// One tabulated aspect ratio.
#[derive(Debug, Clone, PartialEq)]
struct AspectRow {
    aspect: f64,
    kappa_star: f64,
    kappa_star_err: f64,
    /// `(kappa, delta, delta_err)` sorted by kappa, starting at `kappa = 0`.
    shifts: Vec<(f64, f64, f64)>,
}

/// The shift of `C` at one design.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Shift {
    /// `delta = C(A, kappa)/C(A, 0) - 1`.
    pub delta: f64,
    /// Its band (table error + interpolation error).
    pub error: f64,
    /// `kappa*(A)` and its error.
    pub kappa_star: f64,
    pub kappa_star_err: f64,
    /// The A whose rows were used differs from the design's (outside the table).
    pub extrapolated_in_aspect: bool,
}

/// The compressible-slab surrogate.
#[derive(Debug, Clone, PartialEq)]
pub struct Compressibility {
    rows: Vec<AspectRow>,
    /// Largest leave-one-out error of the interpolation, relative to `delta`.
    loo_relative: f64,
}

impl Compressibility {
    /// Reads the two tables (as `softfuse table --compressible` writes them).
    pub fn from_tables(shift_csv: &str, critical_csv: &str) -> Result<Self, CompressibilityError> {
        let stars: Vec<CuspRow> = table::read("data/critical_compressibility.csv", critical_csv)?;
        let shifts: Vec<ShiftRow> = table::read("data/compressibility.csv", shift_csv)?;
        let mut rows: Vec<AspectRow> = stars
            .iter()
            .map(|r| AspectRow {
                aspect: r.aspect,
                kappa_star: r.kappa_star,
                kappa_star_err: r.kappa_star_err,
                shifts: shifts
                    .iter()
                    .filter(|s| s.aspect == r.aspect)
                    .map(|s| (s.kappa, s.delta, s.delta_err))
                    .collect(),
            })
            .collect();
        rows.sort_by(|a, b| a.aspect.total_cmp(&b.aspect));
        for r in &mut rows {
            r.shifts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let ok = r.shifts.len() >= 3
                && r.shifts[0].0 == 0.0
                && r.shifts[0].1 == 0.0
                && r.kappa_star > 0.0;
            if !ok {
                return Err(CompressibilityError::Incomplete {
                    file: "data/compressibility.csv",
                    reason: format!(
                        "A = {}: needs kappa = 0 (delta = 0) and at least two more rows, and kappa* > 0",
                        r.aspect
                    ),
                });
            }
        }
        if rows.len() < 2 {
            return Err(CompressibilityError::Incomplete {
                file: "data/critical_compressibility.csv",
                reason: "fewer than two aspect ratios".into(),
            });
        }
        let mut me = Self {
            rows,
            loo_relative: 0.0,
        };
        me.loo_relative = leave_one_out(&me).into_iter().fold(0.0, |m, e| m.max(e.0));
        Ok(me)
    }

    /// Tabulated aspect-ratio range.
    pub fn aspect_range(&self) -> (f64, f64) {
        (
            self.rows.first().map_or(0.0, |r| r.aspect),
            self.rows.last().map_or(0.0, |r| r.aspect),
        )
    }

    /// Largest leave-one-out error of the interpolation, relative to `delta`.
    pub fn loo_relative(&self) -> f64 {
        self.loo_relative
    }

    /// `(aspect, kappa*, error)` of every tabulated aspect ratio.
    pub fn critical_rows(&self) -> Vec<(f64, f64, f64)> {
        self.rows
            .iter()
            .map(|r| (r.aspect, r.kappa_star, r.kappa_star_err))
            .collect()
    }

    /// `(kappa, delta, delta_err)` tabulated at the aspect ratio `aspect` (exact match).
    pub fn shift_rows(&self, aspect: f64) -> Option<Vec<(f64, f64, f64)>> {
        self.rows
            .iter()
            .find(|r| r.aspect == aspect)
            .map(|r| r.shifts.clone())
    }

    /// Neighbouring rows and the weight of the upper one (in `ln A`), clamped.
    fn bracket(&self, aspect: f64) -> (usize, usize, f64, bool) {
        let n = self.rows.len();
        if aspect <= self.rows[0].aspect {
            return (0, 0, 0.0, aspect < self.rows[0].aspect);
        }
        if aspect >= self.rows[n - 1].aspect {
            return (n - 1, n - 1, 0.0, aspect > self.rows[n - 1].aspect);
        }
        let k = self.rows.partition_point(|r| r.aspect <= aspect) - 1;
        let (a0, a1) = (self.rows[k].aspect.ln(), self.rows[k + 1].aspect.ln());
        (k, k + 1, (aspect.ln() - a0) / (a1 - a0), false)
    }

    /// `kappa*(A)` and its error.
    pub fn critical(&self, aspect: f64) -> (f64, f64) {
        let (i, j, x, _) = self.bracket(aspect);
        let (a, b) = (&self.rows[i], &self.rows[j]);
        (
            a.kappa_star + x * (b.kappa_star - a.kappa_star),
            a.kappa_star_err + x * (b.kappa_star_err - a.kappa_star_err),
        )
    }

    /// The shift of `C` at `(aspect, kappa)`, or why there is none.
    pub fn shift(&self, aspect: f64, kappa: f64) -> Result<Shift, CompressibilityError> {
        if !(kappa.is_finite() && (0.0..=0.1).contains(&kappa)) {
            return Err(CompressibilityError::Invalid { value: kappa });
        }
        let (kappa_star, kappa_star_err) = self.critical(aspect);
        let (i, j, x, extrapolated) = self.bracket(aspect);
        let (min, _) = self.aspect_range();
        // Below the table kappa* keeps falling (roughly like A): the nearest row would not
        // be conservative. Above it kappa* rises slowly, so the last row is.
        if kappa > 0.0 && aspect < min {
            return Err(CompressibilityError::BelowTable {
                aspect,
                min,
                kappa_star_min: self.rows[0].kappa_star,
            });
        }
        if kappa == 0.0 {
            return Ok(Shift {
                delta: 0.0,
                error: 0.0,
                kappa_star,
                kappa_star_err,
                extrapolated_in_aspect: false,
            });
        }
        if kappa >= kappa_star - kappa_star_err {
            return Err(CompressibilityError::NoCutoff {
                kappa,
                aspect,
                kappa_star,
                kappa_star_err,
            });
        }
        let xi = kappa / kappa_star;
        let (ri, rj) = (&self.rows[i], &self.rows[j]);
        let near_cusp = |row: &AspectRow| CompressibilityError::NearCusp {
            kappa,
            aspect,
            kappa_star,
            share_pct: 100.0 * xi,
            served_pct: 100.0 * row.shifts.last().map_or(0.0, |p| p.0) / row.kappa_star,
        };
        let (di, ei) = row_shift(ri, xi * ri.kappa_star).ok_or_else(|| near_cusp(ri))?;
        // At a tabulated A (weight 0) the neighbour is not consulted.
        let (dj, ej) = if x == 0.0 {
            (di, ei)
        } else {
            row_shift(rj, xi * rj.kappa_star).ok_or_else(|| near_cusp(rj))?
        };
        let delta = di + x * (dj - di);
        Ok(Shift {
            delta,
            error: ei + x * (ej - ei) + self.loo_relative * delta.abs(),
            kappa_star,
            kappa_star_err,
            extrapolated_in_aspect: extrapolated,
        })
    }
}

/// `delta` and its table error at `kappa` within one row: `delta/kappa` linear in `kappa`
/// between the tabulated points. `None` beyond the last tabulated kappa.
fn row_shift(row: &AspectRow, kappa: f64) -> Option<(f64, f64)> {
    let s = &row.shifts;
    let last = s.last()?;
    if kappa > last.0 * (1.0 + 1e-12) {
        return None;
    }
    // Ratio q = delta/kappa at the tabulated points; at kappa = 0 extrapolate linearly.
    let q = |k: usize| s[k].1 / s[k].0;
    let k = s.partition_point(|p| p.0 <= kappa).clamp(1, s.len() - 1);
    let (k0, k1) = (k - 1, k);
    let (q0, e0) = if k0 == 0 {
        // q(0) by linear extrapolation from the first two nonzero points.
        let (x1, x2) = (s[1].0, s[2].0);
        (q(1) - x1 * (q(2) - q(1)) / (x2 - x1), 0.0)
    } else {
        (q(k0), s[k0].2)
    };
    let (x0, x1) = (s[k0].0, s[k1].0);
    let t = (kappa - x0) / (x1 - x0);
    let ratio = q0 + t * (q(k1) - q0);
    Some((ratio * kappa, e0 + t * (s[k1].2 - e0)))
}

/// Leave-one-out errors of the interpolation as `(relative to delta, absolute)`; the
/// absolute error in `delta` is the relative error it causes in `C`. Each interior
/// tabulated kappa of each row is predicted from the row without it, and each interior
/// aspect ratio from its neighbours (at the same `kappa/kappa*`).
pub fn leave_one_out(c: &Compressibility) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for r in &c.rows {
        for k in 2..r.shifts.len().saturating_sub(1) {
            let mut reduced = r.clone();
            let (kappa, delta, _) = reduced.shifts.remove(k);
            if let Some((d, _)) = row_shift(&reduced, kappa) {
                out.push(((d - delta).abs() / delta.abs(), (d - delta).abs()));
            }
        }
    }
    for w in c.rows.windows(3) {
        let (lo, mid, hi) = (&w[0], &w[1], &w[2]);
        let x = (mid.aspect.ln() - lo.aspect.ln()) / (hi.aspect.ln() - lo.aspect.ln());
        for &(kappa, delta, _) in mid.shifts.iter().skip(1) {
            let xi = kappa / mid.kappa_star;
            if let (Some((a, _)), Some((b, _))) = (
                row_shift(lo, xi * lo.kappa_star),
                row_shift(hi, xi * hi.kappa_star),
            ) {
                let e = (a + x * (b - a) - delta).abs();
                out.push((e / delta.abs(), e));
            }
        }
    }
    out
}

impl Compressibility {
    /// The surrogate built from the embedded tables.
    pub fn embedded() -> &'static Compressibility {
        static S: OnceLock<Compressibility> = OnceLock::new();
        S.get_or_init(|| {
            // The build script parses these very strings with this very function and fails
            // the build (naming file and line) if they are bad, so this cannot fail here.
            Compressibility::from_tables(COMPRESSIBILITY_CSV, CRITICAL_COMPRESSIBILITY_CSV)
                .unwrap_or_else(|e| panic!("embedded compressibility table: {e}"))
        })
    }
}
