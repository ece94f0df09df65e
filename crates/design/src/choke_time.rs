//! The time to choke of a design above its cutoff, from the time-current surrogate: one
//! overload or the whole curve over the served range, in seconds.

use crate::calc::{Cutoff, Design};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// The time to choke at an operating flux above the cutoff, from the surrogate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChokeTimeAt {
    /// `t_choke` (s) and its band (s).
    pub seconds: f64,
    pub error_seconds: f64,
    /// `t_choke/t*`.
    pub scaled: f64,
}

/// The time to choke of `design` at `Q/Q_c = ratio > 1`, or why there is none.
pub fn choke_time(
    design: &Design,
    cut: &Cutoff,
    ratio: f64,
    s: &Surrogates,
) -> Result<ChokeTimeAt, String> {
    if cut.compressibility > 0.0 {
        return Err(format!(
            "no time to choke: the time-current table is for incompressible slabs, and a compressible one (G/K = {:.2e}) may throttle above its cutoff instead of sealing; run `softfuse characteristic` with the design",
            cut.compressibility
        ));
    }
    let t = s
        .choke
        .choke_time(cut.aspect_ratio, ratio)
        .map_err(|e| format!("no time to choke: {e}"))?;
    let unit = design.time_scale();
    Ok(ChokeTimeAt {
        seconds: t.choke_time * unit,
        error_seconds: t.error * unit,
        scaled: t.choke_time,
    })
}

/// The design's time-current curve from the surrogate: `points` overloads spaced evenly
/// in `ln(Q/Q_c - 1)` over the served range (1.001 to 20), each
/// as `(Q/Q_c, t_choke (s), band (s))`; or why there is none.
pub fn time_current_curve(
    design: &Design,
    cut: &Cutoff,
    points: usize,
    s: &Surrogates,
) -> Result<Vec<(f64, f64, f64)>, String> {
    let (min, max) = s.choke.ratio_range_at(cut.aspect_ratio);
    let (lo, hi) = ((min - 1.0).ln(), (max - 1.0).ln());
    (0..points.max(2))
        .map(|k| {
            let x = lo + (hi - lo) * k as f64 / (points.max(2) - 1) as f64;
            // The end points exactly at the served range (no rounding past it).
            let ratio = if k == 0 {
                min
            } else if k + 1 == points.max(2) {
                max
            } else {
                1.0 + x.exp()
            };
            choke_time(design, cut, ratio, s).map(|t| (ratio, t.seconds, t.error_seconds))
        })
        .collect()
}
