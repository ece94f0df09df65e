//! Tick positions and labels: steps of 1, 2 or 5 times a power of ten on linear axes,
//! decades (with 2 and 5 inside short spans) on log axes; labels with as many digits as the
//! step needs and no more.

/// About this many ticks on an axis.
const TARGET_TICKS: f64 = 6.0;

/// Ticks within `[low, high]` (data coordinates, `low < high`; both positive if `log`).
pub fn nice_ticks(low: f64, high: f64, log: bool) -> Vec<f64> {
    if !(low.is_finite() && high.is_finite() && low < high) {
        return Vec::new();
    }
    // A log axis narrower than half a decade reads best with round linear ticks.
    if log && (high / low).log10() >= 0.5 {
        let (a, b) = (low.log10(), high.log10());
        let decades = b - a;
        let mantissas: &[f64] = if decades > 4.0 {
            &[1.0]
        } else if decades > 1.5 {
            &[1.0, 3.0]
        } else if decades > 0.7 {
            &[1.0, 2.0, 5.0]
        } else {
            &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
        };
        let every = if decades > 12.0 {
            (decades / 6.0).ceil() as i32
        } else {
            1
        };
        let mut ticks = Vec::new();
        for e in (a.floor() as i32)..=(b.ceil() as i32) {
            if e.rem_euclid(every) != 0 {
                continue;
            }
            for m in mantissas {
                let v = m * 10f64.powi(e);
                if v >= low * (1.0 - 1e-9) && v <= high * (1.0 + 1e-9) {
                    ticks.push(v);
                }
            }
        }
        if ticks.len() >= 2 {
            return ticks;
        }
        // A span inside one mantissa step: fall back to linear ticks.
    }
    let step = nice_step((high - low) / TARGET_TICKS);
    let first = (low / step).ceil() as i64;
    let last = (high / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// 1, 2 or 5 times a power of ten, the nearest at or above `raw`.
fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let n = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    n * p
}

/// A tick label: plain decimals between 1e-3 and 1e5 with the digits `ticks` need to tell
/// neighbours apart, otherwise `1e-5` style (mantissa kept only when it is not 1).
pub fn format_tick(v: f64, ticks: &[f64]) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        return if (m.abs() - 1.0).abs() < 1e-9 {
            format!("{}1e{e}", if v < 0.0 { "-" } else { "" })
        } else {
            format!("{}e{e}", trim(&format!("{m:.2}")))
        };
    }
    // Digits after the point: enough for the smallest gap between ticks and for v itself.
    let gap = ticks
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|g| *g > 0.0)
        .fold(f64::INFINITY, f64::min);
    let need = |x: f64| (-(x.log10().floor())).max(0.0) as usize;
    let mut digits = if gap.is_finite() { need(gap) } else { 0 };
    digits = digits.max(need(a).saturating_sub(0));
    let s = format!("{v:.digits$}");
    trim(&s)
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_round_and_inside() {
        let t = nice_ticks(0.13, 0.97, false);
        assert_eq!(t.len(), 4, "{t:?}");
        assert!(
            (t[0] - 0.2).abs() < 1e-12 && (t[3] - 0.8).abs() < 1e-12,
            "{t:?}"
        );
        let t = nice_ticks(-3.0, 47.0, false);
        assert_eq!(t, vec![0.0, 10.0, 20.0, 30.0, 40.0]);
    }

    #[test]
    fn log_ticks_are_decades_or_mantissas() {
        assert_eq!(
            nice_ticks(0.4, 120.0, true),
            vec![1.0, 3.0, 10.0, 30.0, 100.0]
        );
        let t = nice_ticks(1e-3, 1e3, true);
        assert_eq!(t.len(), 7, "{t:?}");
        // Inside one decade: the mantissas, or linear ticks if fewer than two fall inside.
        assert!(nice_ticks(1.1, 1.9, true).len() >= 2);
        // Narrower than half a decade: round linear ticks (80 .. 125: 80, 90, ..., 120).
        assert_eq!(
            nice_ticks(78.0, 127.0, true),
            vec![80.0, 90.0, 100.0, 110.0, 120.0]
        );
    }

    #[test]
    fn labels_carry_the_digits_the_step_needs() {
        let t = [0.2, 0.4, 0.6];
        assert_eq!(format_tick(0.4, &t), "0.4");
        let t = [1.0, 1.5, 2.0];
        assert_eq!(format_tick(1.5, &t), "1.5");
        assert_eq!(format_tick(2.0, &t), "2");
        assert_eq!(format_tick(1e-6, &[1e-6, 1e-5]), "1e-6");
        assert_eq!(format_tick(3e6, &[1e6, 3e6]), "3e6");
        assert_eq!(format_tick(0.0, &[0.0, 1.0]), "0");
    }
}
