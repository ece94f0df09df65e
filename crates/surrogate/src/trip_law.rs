//! The fuse's law below the trip and at the reset, served from `data/trip_law.csv`
//! (written by `softfuse table --trip-law`): the open states of any slab (the
//! incompressible one at `kappa/kappa*` 0) at `Q/Q_c` from 0 to the fold, and the reset
//! state of a compressible slab. With the throttled states of [`crate::trip`] it is the
//! law `Delta p(Q)` of a design.
//!
//! Owns the interpolation over `(ln A, kappa/kappa*, -sqrt(1 - Q/Q_c))` (the open
//! branch's pressure has a square-root tangent at the fold, which that coordinate makes
//! smooth) and the port `ln(r_in/R_o)`, with the bands of [`crate::trip`]: the table's
//! error at the corners plus the interpolation's own.

use crate::trip::{
    Banded, Brackets, Grid, TripError, at_port, bracket, brackets, interpolate, nodes, outside,
    spans,
};
use softfuse_data::table::{self, LawRow, TRIP_PORTS};
use std::sync::OnceLock;

/// A state of the law at one design (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LawState {
    /// `Q/Q_c` (exact for an open state; the reset's with its band).
    pub flux_ratio: Banded,
    /// Minimum gap (units of b).
    pub min_gap: Banded,
    /// Inlet pressure per unit FSI parameter at the port, `P(r_in)/F` (units of `G b/d`).
    pub pressure_per_flux: Banded,
}

/// The law surrogate.
#[derive(Debug, Clone, PartialEq)]
pub struct LawSurrogate {
    aspects: Vec<f64>,
    /// Including 0 (the incompressible slab).
    fractions: Vec<f64>,
    ratios: Vec<f64>,
    /// `open[i][j][q]`: aspect `i`, fraction `j`, ratio `q`.
    open: Vec<Vec<Vec<Option<LawRow>>>>,
    /// `reset[i][j]` (`None` at fraction 0).
    reset: Vec<Vec<Option<LawRow>>>,
}

/// The open branch's interpolation coordinate of `Q/Q_c`.
fn open_coordinate(q: f64) -> f64 {
    -(1.0 - q).max(0.0).sqrt()
}

impl LawSurrogate {
    /// Reads the table (as `softfuse table --trip-law` writes it).
    pub fn from_table(csv: &str) -> Result<Self, TripError> {
        let rows: Vec<LawRow> = table::read("data/trip_law.csv", csv)?;
        let open_rows = || rows.iter().filter(|r| !r.throttled);
        let aspects = nodes(rows.iter().map(|r| r.aspect));
        let fractions = nodes(rows.iter().map(|r| r.kappa_fraction));
        let ratios = nodes(open_rows().map(|r| r.flux_ratio));
        let incomplete = |reason: String| TripError::Incomplete {
            file: "data/trip_law.csv",
            reason,
        };
        if aspects.len() < 2 || fractions.len() < 3 || ratios.len() < 2 {
            return Err(incomplete("fewer nodes than an axis needs".into()));
        }
        let mut open = Vec::new();
        let mut reset = Vec::new();
        for &a in &aspects {
            let (mut o, mut r) = (Vec::new(), Vec::new());
            for &f in &fractions {
                let cell = |q: f64| {
                    open_rows()
                        .find(|s| s.aspect == a && s.kappa_fraction == f && s.flux_ratio == q)
                        .copied()
                };
                let states: Vec<Option<LawRow>> = ratios.iter().map(|&q| cell(q)).collect();
                if states.iter().any(Option::is_none) {
                    return Err(incomplete(format!(
                        "an open state is missing at A = {a}, kappa/kappa* = {f}"
                    )));
                }
                o.push(states);
                let at = rows
                    .iter()
                    .find(|s| s.throttled && s.aspect == a && s.kappa_fraction == f)
                    .copied();
                if f > 0.0 && at.is_none() {
                    return Err(incomplete(format!(
                        "no reset at A = {a}, kappa/kappa* = {f}"
                    )));
                }
                r.push(at);
            }
            open.push(o);
            reset.push(r);
        }
        Ok(Self {
            aspects,
            fractions,
            ratios,
            open,
            reset,
        })
    }

    /// The tabulated open-branch `Q/Q_c` (0 to 1, the fold).
    pub fn flux_ratios(&self) -> &[f64] {
        &self.ratios
    }

    /// The tabulated ranges: A, `kappa/kappa*` (0 the incompressible slab) and `Q/Q_c`.
    pub fn ranges(&self) -> [(f64, f64); 3] {
        spans(&self.aspects, &self.fractions, &self.ratios)
    }

    fn outside(what: &'static str, value: f64, range: (f64, f64)) -> TripError {
        outside(what, value, range)
    }

    fn brackets(&self, aspect: f64, kappa_fraction: f64) -> Result<Brackets, TripError> {
        brackets(&self.aspects, &self.fractions, aspect, kappa_fraction)
    }

    /// A state from `row(aspect, fraction, ratio index)` at `port_fraction`.
    fn state(
        &self,
        b: Brackets,
        ratio: Option<(usize, f64)>,
        row: &dyn Fn(usize, usize, usize) -> Option<LawRow>,
        port_fraction: f64,
    ) -> Option<LawState> {
        let coords: Vec<f64> = self.ratios.iter().map(|q| open_coordinate(*q)).collect();
        let grid = Grid {
            aspects: &self.aspects,
            fractions: &self.fractions,
            ratios: &coords,
        };
        let of = |v: &dyn Fn(&LawRow) -> Option<f64>| {
            interpolate(&grid, b, ratio, &|i, j, q| row(i, j, q).and_then(|r| v(&r)))
        };
        let logged = |ln: (f64, f64), rel_table: f64| {
            let v = ln.0.exp();
            Banded {
                value: v,
                error: v * (ln.1.exp_m1() + rel_table),
            }
        };
        let port_ln = |r: &LawRow| at_port(r.pressures().map(f64::ln), port_fraction);
        let ratio_value = of(&|r| Some(r.flux_ratio))?;
        let gap = of(&|r| Some(r.min_gap.ln()))?;
        let gap_rel = of(&|r| Some(r.min_gap_err / r.min_gap))?;
        let pressure = of(&|r| port_ln(r).map(|p| p.0))?;
        let port_err = of(&|r| port_ln(r).map(|p| p.1))?;
        let p_rel = of(&|r| Some(r.pressure_err))?;
        Some(LawState {
            flux_ratio: Banded {
                value: ratio_value.0,
                error: ratio_value.1,
            },
            min_gap: logged(gap, gap_rel.0.abs()),
            pressure_per_flux: logged((pressure.0, pressure.1 + port_err.0.abs()), p_rel.0.abs()),
        })
    }

    fn check_port(port_fraction: f64) -> Result<(), TripError> {
        if at_port([1.0; 8], port_fraction).is_none() {
            let rp = (TRIP_PORTS[0], TRIP_PORTS[TRIP_PORTS.len() - 1]);
            return Err(Self::outside("the inlet port r_in/R_o", port_fraction, rp));
        }
        Ok(())
    }

    /// The open state at `(A, kappa/kappa*, Q/Q_c)`, `Q/Q_c` in `[0, 1]` (1 the fold), and
    /// an inlet port at `port_fraction = r_in/R_o`.
    pub fn open(
        &self,
        aspect: f64,
        kappa_fraction: f64,
        flux_ratio: f64,
        port_fraction: f64,
    ) -> Result<LawState, TripError> {
        let b = self.brackets(aspect, kappa_fraction)?;
        Self::check_port(port_fraction)?;
        let rq = self.ranges()[2];
        let q = bracket(&self.ratios, flux_ratio, open_coordinate)
            .ok_or_else(|| Self::outside("Q/Q_c", flux_ratio, rq))?;
        self.state(b, Some(q), &|i, j, k| self.open[i][j][k], port_fraction)
            .ok_or_else(|| Self::outside("A", aspect, self.ranges()[0]))
    }

    /// The reset state (the throttled branch's lowest) of a compressible slab at `(A,
    /// kappa/kappa*)` and the port: its `Q_r/Q_c`, minimum gap and pressure.
    pub fn reset(
        &self,
        aspect: f64,
        kappa_fraction: f64,
        port_fraction: f64,
    ) -> Result<LawState, TripError> {
        let compressible = (self.fractions[1], self.ranges()[1].1);
        if kappa_fraction < compressible.0 {
            return Err(Self::outside(
                "G/K over kappa*(A) (the reset of a compressible slab)",
                kappa_fraction,
                compressible,
            ));
        }
        let b = self.brackets(aspect, kappa_fraction)?;
        Self::check_port(port_fraction)?;
        self.state(b, None, &|i, j, _| self.reset[i][j], port_fraction)
            .ok_or_else(|| Self::outside("A", aspect, self.ranges()[0]))
    }

    /// The surrogate built from the embedded table.
    pub fn embedded() -> &'static LawSurrogate {
        static S: OnceLock<LawSurrogate> = OnceLock::new();
        S.get_or_init(|| {
            // The build script parses this very string with this very function and fails
            // the build (naming file and line) if it is bad, so this cannot fail here.
            LawSurrogate::from_table(softfuse_data::files::TRIP_LAW_CSV)
                .unwrap_or_else(|e| panic!("embedded law table: {e}"))
        })
    }
}
