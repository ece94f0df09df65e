//! The trip of a compressible slab: its throttled steady state above the cutoff and its
//! reset, served from `data/trip.csv` and `data/trip_reset.csv` (written by `softfuse
//! table --trip`).
//!
//! Owns the interpolation over the grid `(ln A, kappa/kappa*(A), ln Q/Q_c)` and the port
//! `ln(r_in/R_o)`: multilinear in the logarithms of the minimum gap and of the pressures
//! (both positive and close to power laws in the overload), linear in the reset ratio.
//! The band of each answer is the table's error at the cell's corners plus the
//! interpolation's own, estimated along each axis by the difference between the linear
//! and the three-point quadratic interpolant through the next node. A query outside the
//! grid, or in a cell with an overload the branch did not reach on both meshes (the gap
//! too nearly closed), is refused with the reason.

use softfuse_data::table::{self, ResetRow, TRIP_PORTS, TableError, TripRow};
use std::sync::OnceLock;

/// Why the trip surrogate will not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TripError {
    #[error(
        "{what} = {value} is outside the trip table ({min} to {max}); `softfuse verify` computes the trip with a full solve"
    )]
    Outside {
        what: &'static str,
        value: String,
        min: String,
        max: String,
    },
    #[error(
        "the trip table does not reach Q/Q_c = {flux_ratio:.4} at A = {aspect:.4}, G/K = {kappa_fraction:.2} kappa*: the throttled gap there is too nearly closed for the table's meshes; `softfuse verify` tries a full solve"
    )]
    Unreached {
        aspect: f64,
        kappa_fraction: f64,
        flux_ratio: f64,
    },
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{file}: {reason}")]
    Incomplete { file: &'static str, reason: String },
}

/// A value with its band.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Banded {
    pub value: f64,
    pub error: f64,
}

/// The throttled steady state at one design and overload (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Throttled {
    /// Minimum gap (units of b).
    pub min_gap: Banded,
    /// Inlet pressure per unit FSI parameter at the port, `P(r_in)/F` (units of `G b/d`).
    pub pressure_per_flux: Banded,
    /// The same at the fold (the open state just below the trip), at the same port.
    pub fold_pressure_per_flux: Banded,
}

/// The reset at one design: `Q_r/Q_c` with its band.
pub type Reset = Banded;

/// One `(A, kappa/kappa*)` of the grid: its reset row and its states by overload.
#[derive(Debug, Clone, PartialEq)]
struct Cell {
    reset: ResetRow,
    /// Indexed like [`TripSurrogate::ratios`]; `None` where not reached.
    states: Vec<Option<TripRow>>,
}

/// The trip surrogate.
#[derive(Debug, Clone, PartialEq)]
pub struct TripSurrogate {
    aspects: Vec<f64>,
    fractions: Vec<f64>,
    ratios: Vec<f64>,
    /// `cells[i][j]`: aspect `i`, fraction `j`.
    cells: Vec<Vec<Cell>>,
}

/// The first and last node along each of three axes.
pub(crate) fn spans(a: &[f64], f: &[f64], q: &[f64]) -> [(f64, f64); 3] {
    let span = |v: &[f64]| (v[0], v[v.len() - 1]);
    [span(a), span(f), span(q)]
}

/// The refusal of a query outside the table along one axis.
pub(crate) fn outside(what: &'static str, value: f64, range: (f64, f64)) -> TripError {
    TripError::Outside {
        what,
        value: format!("{value:.4}"),
        min: format!("{}", range.0),
        max: format!("{}", range.1),
    }
}

/// The brackets of `(aspect, kappa_fraction)` in `aspects` (by `ln A`) and `fractions`.
pub(crate) fn brackets(
    aspects: &[f64],
    fractions: &[f64],
    aspect: f64,
    kappa_fraction: f64,
) -> Result<Brackets, TripError> {
    let span = |v: &[f64]| (v[0], v[v.len() - 1]);
    let a = bracket(aspects, aspect, f64::ln).ok_or_else(|| outside("A", aspect, span(aspects)))?;
    let f = bracket(fractions, kappa_fraction, id)
        .ok_or_else(|| outside("G/K over kappa*(A)", kappa_fraction, span(fractions)))?;
    Ok((a, f))
}

/// Sorted distinct values of `v`.
pub(crate) fn nodes(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = v.collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// The bracket of `x` in `grid` (by `map`, e.g. `ln`): lower index and weight of the upper.
pub(crate) fn bracket(grid: &[f64], x: f64, map: fn(f64) -> f64) -> Option<(usize, f64)> {
    let n = grid.len();
    let tol = 1e-12 * x.abs().max(1.0);
    if n < 2 || !(x >= grid[0] - tol && x <= grid[n - 1] + tol) {
        return None;
    }
    let k = grid.partition_point(|g| *g <= x).clamp(1, n - 1) - 1;
    let (a, b) = (map(grid[k]), map(grid[k + 1]));
    Some((k, ((map(x) - a) / (b - a)).clamp(0.0, 1.0)))
}

/// The factors on the quadratic-minus-linear estimate of the interpolation error along A,
/// `kappa/kappa*` and `Q/Q_c` (and the port, like the fraction), with [`CHORD_SHARE`] as
/// the least error. Along A the rows of one `kappa/kappa*` carry the kinks of the
/// tabulated `kappa*(A)` (its own mesh error), which no smooth estimate sees; along
/// `Q/Q_c` the pressure flattens towards a maximum near 3 Q_c. Leaving out an interior
/// node along each axis and predicting it (the test
/// `the_band_bounds_the_interpolation_error_where_a_node_is_left_out`, at twice the
/// table's spacing), the largest error is 0.66, 0.57 and 0.81 of the band.
pub const INTERPOLATION_SAFETY: [f64; 3] = [10.0, 4.0, 5.0];

/// The least interpolation error, as a share of `|v1 - v0| t (1 - t)` (see [`along`]).
pub const CHORD_SHARE: f64 = 0.5;

/// The brackets `(lower index, weight of the upper)` in A and in `kappa/kappa*`.
pub(crate) type Brackets = ((usize, f64), (usize, f64));

pub(crate) fn id(x: f64) -> f64 {
    x
}

/// Along one axis: the linear value between nodes `k`, `k+1` at weight `t`, and the
/// difference to the quadratic through the next node (`values[k+2]`, or `values[k-1]`),
/// as its interpolation error. `coords` are the mapped node positions.
fn along(
    values: &[Option<f64>],
    coords: &[f64],
    k: usize,
    t: f64,
    safety: f64,
) -> Option<(f64, f64)> {
    // At a node only that node is needed.
    if t == 0.0 {
        return values[k].map(|v| (v, 0.0));
    }
    if t == 1.0 {
        return values[k + 1].map(|v| (v, 0.0));
    }
    let (v0, v1) = (values[k]?, values[k + 1]?);
    let lin = v0 + t * (v1 - v0);
    let x = coords[k] + t * (coords[k + 1] - coords[k]);
    let (x0, x1) = (coords[k], coords[k + 1]);
    // The quadratic through the bracket and one more node, on either side where it
    // exists; the larger difference to the linear value, times the safety factor.
    let quadratic = |m: usize| -> Option<f64> {
        let (x2, v2) = (coords[m], values[m]?);
        Some(
            v0 * (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2))
                + v1 * (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2))
                + v2 * (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1)),
        )
    };
    let right = (k + 2 < values.len()).then(|| quadratic(k + 2)).flatten();
    let left = (k >= 1).then(|| quadratic(k - 1)).flatten();
    let spread = [right, left]
        .iter()
        .flatten()
        .fold(None, |m: Option<f64>, q| {
            Some(m.unwrap_or(0.0).max((q - lin).abs()))
        });
    // At least the deviation from the chord of a function whose slope varies by half the
    // chord's slope across the interval: where the curvature itself changes (the
    // pressure's maximum over the overload, the kinks of kappa*(A)) the quadratics miss it.
    let floor = CHORD_SHARE * (v1 - v0).abs() * t * (1.0 - t);
    Some((lin, spread.map_or(floor, |e| (safety * e).max(floor))))
}

/// The larger inner error of the nodes an interpolation at weight `t` between `k` and
/// `k + 1` uses (one node at a node).
fn used_error(vals: &[Option<(f64, f64)>], k: usize, t: f64) -> Option<f64> {
    if t == 0.0 {
        return vals[k].map(|v| v.1);
    }
    if t == 1.0 {
        return vals[k + 1].map(|v| v.1);
    }
    Some(vals[k]?.1.max(vals[k + 1]?.1))
}

/// The nodes of a grid: A, `kappa/kappa*` and the flux-ratio axis (already mapped to
/// the coordinate it is interpolated in).
pub(crate) struct Grid<'a> {
    pub aspects: &'a [f64],
    pub fractions: &'a [f64],
    pub ratios: &'a [f64],
}

/// Interpolates `value(aspect index, fraction index, ratio index)` (a logarithm or a plain
/// number) over A, the fraction and, when `ratio` is given, the flux ratio: the
/// multilinear value and the summed per-axis interpolation errors, `None` where a needed
/// node is missing.
pub(crate) fn interpolate(
    grid: &Grid<'_>,
    ((ia, ta), (jf, tf)): Brackets,
    ratio: Option<(usize, f64)>,
    value: &dyn Fn(usize, usize, usize) -> Option<f64>,
) -> Option<(f64, f64)> {
    let ln_a: Vec<f64> = grid.aspects.iter().map(|a| a.ln()).collect();
    // Innermost: along the flux ratio (or the cell's single value).
    let in_cell = |i: usize, j: usize| -> Option<(f64, f64)> {
        match ratio {
            Some((kq, tq)) => {
                let v: Vec<Option<f64>> = (0..grid.ratios.len()).map(|q| value(i, j, q)).collect();
                along(&v, grid.ratios, kq, tq, INTERPOLATION_SAFETY[2])
            }
            None => value(i, j, 0).map(|v| (v, 0.0)),
        }
    };
    // Along the fraction at each needed aspect, then along A.
    let at_aspect = |i: usize| -> Option<(f64, f64)> {
        let vals: Vec<Option<(f64, f64)>> =
            (0..grid.fractions.len()).map(|j| in_cell(i, j)).collect();
        let v: Vec<Option<f64>> = vals.iter().map(|x| x.map(|p| p.0)).collect();
        let (lin, e_f) = along(&v, grid.fractions, jf, tf, INTERPOLATION_SAFETY[1])?;
        Some((lin, e_f + used_error(&vals, jf, tf)?))
    };
    let per_aspect: Vec<Option<(f64, f64)>> = (0..grid.aspects.len())
        .map(|i| {
            if i + 2 >= ia && i <= ia + 2 {
                at_aspect(i)
            } else {
                None
            }
        })
        .collect();
    let v: Vec<Option<f64>> = per_aspect.iter().map(|x| x.map(|p| p.0)).collect();
    let (lin, e_a) = along(&v, &ln_a, ia, ta, INTERPOLATION_SAFETY[0])?;
    Some((lin, e_a + used_error(&per_aspect, ia, ta)?))
}

/// The value at a port fraction from the eight tabulated ports: linear in `ln r_in`, the
/// quadratic difference as its error.
pub(crate) fn at_port(values: [f64; 8], port: f64) -> Option<(f64, f64)> {
    let coords: Vec<f64> = TRIP_PORTS.iter().map(|p| p.ln()).collect();
    let (k, t) = bracket(&TRIP_PORTS, port, f64::ln)?;
    let v: Vec<Option<f64>> = values.iter().map(|x| Some(*x)).collect();
    along(&v, &coords, k, t, INTERPOLATION_SAFETY[1])
}

impl TripSurrogate {
    /// Reads the two tables (as `softfuse table --trip` writes them).
    pub fn from_tables(trip_csv: &str, reset_csv: &str) -> Result<Self, TripError> {
        let states: Vec<TripRow> = table::read("data/trip.csv", trip_csv)?;
        let resets: Vec<ResetRow> = table::read("data/trip_reset.csv", reset_csv)?;
        let aspects = nodes(resets.iter().map(|r| r.aspect));
        let fractions = nodes(resets.iter().map(|r| r.kappa_fraction));
        let ratios = nodes(states.iter().map(|r| r.flux_ratio));
        let incomplete = |reason: String| TripError::Incomplete {
            file: "data/trip_reset.csv",
            reason,
        };
        if aspects.len() < 2 || fractions.len() < 2 || ratios.len() < 2 {
            return Err(incomplete("fewer than two nodes along an axis".into()));
        }
        let mut cells = Vec::with_capacity(aspects.len());
        for &a in &aspects {
            let mut row = Vec::with_capacity(fractions.len());
            for &f in &fractions {
                let reset = *resets
                    .iter()
                    .find(|r| r.aspect == a && r.kappa_fraction == f)
                    .ok_or_else(|| incomplete(format!("no row at A = {a}, kappa/kappa* = {f}")))?;
                let states = ratios
                    .iter()
                    .map(|&q| {
                        states
                            .iter()
                            .find(|s| s.aspect == a && s.kappa_fraction == f && s.flux_ratio == q)
                            .copied()
                    })
                    .collect();
                row.push(Cell { reset, states });
            }
            cells.push(row);
        }
        Ok(Self {
            aspects,
            fractions,
            ratios,
            cells,
        })
    }

    /// The tabulated overloads `Q/Q_c`.
    pub fn flux_ratios(&self) -> &[f64] {
        &self.ratios
    }

    /// The tabulated ranges: A, `kappa/kappa*` and `Q/Q_c`.
    pub fn ranges(&self) -> [(f64, f64); 3] {
        spans(&self.aspects, &self.fractions, &self.ratios)
    }

    fn outside(what: &'static str, value: f64, range: (f64, f64)) -> TripError {
        outside(what, value, range)
    }

    /// The brackets in A and `kappa/kappa*`.
    fn brackets(&self, aspect: f64, kappa_fraction: f64) -> Result<Brackets, TripError> {
        brackets(&self.aspects, &self.fractions, aspect, kappa_fraction)
    }

    /// Interpolates `value(cell, ratio index)` over A, the fraction and, when `ratio` is
    /// given, the overload (see [`interpolate`]).
    fn interpolate(
        &self,
        b: Brackets,
        ratio: Option<(usize, f64)>,
        value: &dyn Fn(&Cell, usize) -> Option<f64>,
    ) -> Option<(f64, f64)> {
        let ln_q: Vec<f64> = self.ratios.iter().map(|q| q.ln()).collect();
        let grid = Grid {
            aspects: &self.aspects,
            fractions: &self.fractions,
            ratios: &ln_q,
        };
        interpolate(&grid, b, ratio, &|i, j, q| value(&self.cells[i][j], q))
    }

    /// The reset ratio `Q_r/Q_c` at `(A, kappa/kappa*)` with its band.
    pub fn reset(&self, aspect: f64, kappa_fraction: f64) -> Result<Reset, TripError> {
        let b = self.brackets(aspect, kappa_fraction)?;
        let (value, interp) = self
            .interpolate(b, None, &|c, _| Some(c.reset.reset_ratio))
            .ok_or_else(|| Self::outside("A", aspect, self.ranges()[0]))?;
        let (table, _) = self
            .interpolate(b, None, &|c, _| Some(c.reset.reset_err))
            .unwrap_or((0.0, 0.0));
        Ok(Banded {
            value,
            error: interp + table.abs(),
        })
    }

    /// The throttled state at `(A, kappa/kappa*, Q/Q_c)` and an inlet port at
    /// `port_fraction = r_in/R_o`.
    pub fn throttled(
        &self,
        aspect: f64,
        kappa_fraction: f64,
        flux_ratio: f64,
        port_fraction: f64,
    ) -> Result<Throttled, TripError> {
        let b = self.brackets(aspect, kappa_fraction)?;
        let [_, _, rq] = self.ranges();
        let q = bracket(&self.ratios, flux_ratio, f64::ln)
            .ok_or_else(|| Self::outside("Q/Q_c", flux_ratio, rq))?;
        let rp = (TRIP_PORTS[0], TRIP_PORTS[TRIP_PORTS.len() - 1]);
        if at_port([1.0; 8], port_fraction).is_none() {
            return Err(Self::outside("the inlet port r_in/R_o", port_fraction, rp));
        }
        let unreached = TripError::Unreached {
            aspect,
            kappa_fraction,
            flux_ratio,
        };
        // A log-interpolated value's band: its log error as a relative one, plus the table's.
        let logged = |ln: (f64, f64), rel_table: f64| {
            let v = ln.0.exp();
            Banded {
                value: v,
                error: v * (ln.1.exp_m1() + rel_table),
            }
        };
        let gap = self
            .interpolate(b, Some(q), &|c, k| c.states[k].map(|s| s.min_gap.ln()))
            .ok_or(unreached.clone())?;
        let gap_rel = self
            .interpolate(b, Some(q), &|c, k| {
                c.states[k].map(|s| s.min_gap_err / s.min_gap)
            })
            .ok_or(unreached.clone())?;
        let port_ln = |v: [f64; 8]| at_port(v.map(f64::ln), port_fraction);
        let pressure = self
            .interpolate(b, Some(q), &|c, k| {
                c.states[k]
                    .and_then(|s| port_ln(s.pressures()))
                    .map(|p| p.0)
            })
            .ok_or(unreached.clone())?;
        let port_err = self
            .interpolate(b, Some(q), &|c, k| {
                c.states[k]
                    .and_then(|s| port_ln(s.pressures()))
                    .map(|p| p.1)
            })
            .ok_or(unreached.clone())?;
        let p_rel = self
            .interpolate(b, Some(q), &|c, k| c.states[k].map(|s| s.pressure_err))
            .ok_or(unreached)?;
        let fold = self
            .interpolate(b, None, &|c, _| port_ln(c.reset.pressures()).map(|p| p.0))
            .ok_or_else(|| Self::outside("A", aspect, self.ranges()[0]))?;
        let fold_port = self
            .interpolate(b, None, &|c, _| port_ln(c.reset.pressures()).map(|p| p.1))
            .unwrap_or((0.0, 0.0));
        let fold_rel = self
            .interpolate(b, None, &|c, _| Some(c.reset.pressure_err))
            .unwrap_or((0.0, 0.0));
        Ok(Throttled {
            min_gap: logged(gap, gap_rel.0.abs()),
            pressure_per_flux: logged((pressure.0, pressure.1 + port_err.0.abs()), p_rel.0.abs()),
            fold_pressure_per_flux: logged((fold.0, fold.1 + fold_port.0.abs()), fold_rel.0.abs()),
        })
    }
}

impl TripSurrogate {
    /// The surrogate built from the embedded tables.
    pub fn embedded() -> &'static TripSurrogate {
        static S: OnceLock<TripSurrogate> = OnceLock::new();
        S.get_or_init(|| {
            // The build script parses these very strings with this very function and fails
            // the build (naming file and line) if they are bad, so this cannot fail here.
            TripSurrogate::from_tables(
                softfuse_data::files::TRIP_CSV,
                softfuse_data::files::TRIP_RESET_CSV,
            )
            .unwrap_or_else(|e| panic!("embedded trip table: {e}"))
        })
    }
}
