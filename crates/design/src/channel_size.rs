//! Sizing a channel fuse: the gap, modulus, viscosity, depth, width or length that gives
//! a target cutoff `Q_c = C_ch(L/d, W/d) G b^4 W/(12 mu d^2)`, with the band of the
//! sized value from the cutoff's band.
//!
//! The gap, the modulus and the viscosity leave `L/d` and `W/d` alone, so they follow in
//! closed form. The depth, the width and the length move the design across the channel
//! table: the cutoff is scanned over the tabulated range of the parameter (on a log grid,
//! where the surrogate serves it) and every crossing of the target is closed by
//! bisection, so that several solutions are all reported. A sweep evaluates the cutoff
//! over given values of one input.

use crate::channel::{ChannelCutoff, ChannelDesign};
use crate::error::DesignError;
use serde::Serialize;
use softfuse_surrogate::channel::ChannelSurrogate;

/// A channel input to size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChannelParam {
    Gap,
    Modulus,
    Viscosity,
    Depth,
    Width,
    Length,
}

impl ChannelParam {
    /// The input of a flag's name (`channel-width` or `width`, ...).
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name.trim().to_ascii_lowercase().as_str() {
            "gap" => Self::Gap,
            "modulus" => Self::Modulus,
            "viscosity" => Self::Viscosity,
            "depth" => Self::Depth,
            "channel-width" | "width" => Self::Width,
            "channel-length" | "length" => Self::Length,
            _ => return None,
        })
    }

    /// What the input is measured in.
    pub fn kind(self) -> crate::units::Kind {
        use crate::units::Kind;
        match self {
            Self::Modulus => Kind::Pressure,
            Self::Viscosity => Kind::Viscosity,
            _ => Kind::Length,
        }
    }

    /// The radial cell's input of the same kind, whose grammar (tolerances, sweep ranges)
    /// the channel's input is read with: the depth for the channel's length and width.
    pub fn radial_name(self) -> &'static str {
        match self {
            Self::Length | Self::Width => "depth",
            other => other.name(),
        }
    }

    /// The flag's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Gap => "gap",
            Self::Modulus => "modulus",
            Self::Viscosity => "viscosity",
            Self::Depth => "depth",
            Self::Width => "channel-width",
            Self::Length => "channel-length",
        }
    }

    /// A stand-in value, as typed, for the sized input when none is given: when sizing,
    /// the input's own value only orders the solutions (the closest first).
    pub fn stand_in(self) -> &'static str {
        match self {
            Self::Gap => "100um",
            Self::Modulus => "1kPa",
            Self::Viscosity => "1mPa.s",
            Self::Depth => "1mm",
            Self::Width | Self::Length => "10mm",
        }
    }

    /// The input's value in `d` (SI).
    pub fn value_of(self, d: &ChannelDesign) -> f64 {
        match self {
            Self::Gap => d.gap,
            Self::Modulus => d.modulus,
            Self::Viscosity => d.viscosity,
            Self::Depth => d.depth,
            Self::Width => d.width,
            Self::Length => d.length,
        }
    }

    /// `d` with the input set to `v` (SI).
    pub fn with_value(self, d: &ChannelDesign, v: f64) -> ChannelDesign {
        let mut out = *d;
        match self {
            Self::Gap => out.gap = v,
            Self::Modulus => out.modulus = v,
            Self::Viscosity => out.viscosity = v,
            Self::Depth => out.depth = v,
            Self::Width => out.width = v,
            Self::Length => out.length = v,
        }
        out
    }
}

/// One solution of a sizing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelSolution {
    /// The sized value (SI) and its band from the cutoff's band.
    pub value: f64,
    pub band: f64,
    /// The design's cutoff there.
    pub cutoff: ChannelCutoff,
}

/// The result of a sizing: every solution, the first the closest to the given value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelSizing {
    pub parameter: ChannelParam,
    pub target: f64,
    pub solutions: Vec<ChannelSolution>,
}

/// Points of the scan over the parameter's tabulated range.
const SCAN_POINTS: usize = 400;

impl ChannelDesign {
    /// The value of `param` that gives the cutoff `target` (m^3/s), the other inputs as
    /// in `self` (the sized one's value only orders the solutions).
    pub fn size(
        &self,
        param: ChannelParam,
        target: f64,
        s: &ChannelSurrogate,
    ) -> Result<ChannelSizing, DesignError> {
        if !(target.is_finite() && target > 0.0) {
            return Err(DesignError::Input {
                field: "target",
                given: format!("{target:e}"),
                reason: "must be a positive finite flux".into(),
            });
        }
        let solutions = match param {
            ChannelParam::Gap | ChannelParam::Modulus | ChannelParam::Viscosity => {
                let now = self.cutoff(s)?;
                // Q_c is b^4 G / mu times what the ratios fix.
                let ratio = target / now.cutoff;
                let (exponent, current) = match param {
                    ChannelParam::Gap => (0.25, self.gap),
                    ChannelParam::Modulus => (1.0, self.modulus),
                    _ => (-1.0, self.viscosity),
                };
                let value = current * ratio.powf(exponent);
                let design = param.with_value(self, value);
                let cutoff = design.cutoff(s)?;
                // dv/v = exponent dQ/Q.
                let band = (exponent * cutoff.cutoff_error / cutoff.cutoff).abs() * value;
                vec![ChannelSolution {
                    value,
                    band,
                    cutoff,
                }]
            }
            ChannelParam::Depth | ChannelParam::Width | ChannelParam::Length => {
                self.scan(param, target, s)?
            }
        };
        Ok(ChannelSizing {
            parameter: param,
            target,
            solutions,
        })
    }

    /// The values of `param` (depth, width or length) within the table's range.
    fn table_range(&self, param: ChannelParam, s: &ChannelSurrogate) -> (f64, f64) {
        let ((lmin, lmax), (wmin, wmax)) = s.ranges();
        match param {
            ChannelParam::Depth => (
                (self.length / lmax).max(self.width / wmax),
                (self.length / lmin).min(self.width / wmin),
            ),
            ChannelParam::Width => (wmin * self.depth, wmax * self.depth),
            _ => (lmin * self.depth, lmax * self.depth),
        }
    }

    fn scan(
        &self,
        param: ChannelParam,
        target: f64,
        s: &ChannelSurrogate,
    ) -> Result<Vec<ChannelSolution>, DesignError> {
        let (lo, hi) = self.table_range(param, s);
        let no_solution = |reason: String| DesignError::NoSolution {
            field: param.name(),
            target: format!("{target:.6e} m^3/s"),
            reason,
        };
        if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
            return Err(no_solution(format!(
                "the other inputs put every {} outside the channel table",
                param.name()
            )));
        }
        let q = |v: f64| {
            param
                .with_value(self, v)
                .cutoff(s)
                .ok()
                .map(|c| c.cutoff - target)
        };
        let grid: Vec<f64> = (0..SCAN_POINTS)
            .map(|k| lo * (hi / lo).powf(k as f64 / (SCAN_POINTS - 1) as f64))
            .collect();
        let values: Vec<Option<f64>> = grid.iter().map(|v| q(*v)).collect();
        let mut solutions = Vec::new();
        let (mut reach_lo, mut reach_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..SCAN_POINTS - 1 {
            for v in [values[k], values[k + 1]].into_iter().flatten() {
                reach_lo = reach_lo.min(v + target);
                reach_hi = reach_hi.max(v + target);
            }
            let (Some(fa), Some(fb)) = (values[k], values[k + 1]) else {
                continue;
            };
            if fa == 0.0 || fa.signum() != fb.signum() {
                let (mut a, mut b, mut fa) = (grid[k], grid[k + 1], fa);
                for _ in 0..100 {
                    let m = (a * b).sqrt();
                    let Some(fm) = q(m) else { break };
                    if fm.signum() == fa.signum() {
                        a = m;
                        fa = fm;
                    } else {
                        b = m;
                    }
                    if (b - a) <= 1e-12 * b {
                        break;
                    }
                }
                let value = (a * b).sqrt();
                let cutoff = param.with_value(self, value).cutoff(s)?;
                // The band of the value: the cutoff's band over the local slope dQ/dv.
                let h = 1e-4 * value;
                let slope = match (q(value + h), q(value - h)) {
                    (Some(up), Some(down)) => (up - down) / (2.0 * h),
                    _ => f64::NAN,
                };
                let band = (cutoff.cutoff_error / slope).abs();
                solutions.push(ChannelSolution {
                    value,
                    band: if band.is_finite() {
                        band
                    } else {
                        f64::INFINITY
                    },
                    cutoff,
                });
            }
        }
        if solutions.is_empty() {
            return Err(no_solution(if reach_lo.is_finite() {
                format!(
                    "over the channel table's range of the {} ({lo:.4e} to {hi:.4e} m), where the channel folds, Q_c runs from {reach_lo:.4e} to {reach_hi:.4e} m^3/s",
                    param.name()
                )
            } else {
                format!(
                    "the channel does not fold anywhere in the table's range of the {} ({lo:.4e} to {hi:.4e} m)",
                    param.name()
                )
            }));
        }
        let current = param.value_of(self);
        solutions.sort_by(|a, b| {
            (a.value / current)
                .ln()
                .abs()
                .total_cmp(&(b.value / current).ln().abs())
        });
        Ok(solutions)
    }
}

/// One point of a channel sweep: the input's value and the cutoff there, or why the
/// surrogate does not serve it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelSweepPoint {
    pub value: f64,
    pub cutoff: Option<ChannelCutoff>,
    pub error: Option<String>,
}

impl ChannelDesign {
    /// The cutoff with `param` set to each of `values` (the other inputs as in `self`).
    pub fn sweep(
        &self,
        param: ChannelParam,
        values: &[f64],
        s: &ChannelSurrogate,
    ) -> Vec<ChannelSweepPoint> {
        values
            .iter()
            .map(|v| match param.with_value(self, *v).cutoff(s) {
                Ok(c) => ChannelSweepPoint {
                    value: *v,
                    cutoff: Some(c),
                    error: None,
                },
                Err(e) => ChannelSweepPoint {
                    value: *v,
                    cutoff: None,
                    error: Some(e.to_string()),
                },
            })
            .collect()
    }
}
