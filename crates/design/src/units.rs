//! Physical quantities and units: parsing what engineers type (`100um`, `0.1 mm`,
//! `1.2 kPa`, `1 mPa.s`, `20 mL/min`, `3.3e-7 m^3/s`) into SI values, and formatting SI
//! values in readable engineering units. Everything inside softfuse-design is SI.

use crate::error::DesignError;
use serde::Serialize;

/// What kind of quantity a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Metres.
    Length,
    /// Pascals (shear modulus, pressure).
    Pressure,
    /// Pascal seconds.
    Viscosity,
    /// Cubic metres per second.
    Flux,
    /// Kilograms per cubic metre.
    Density,
    /// Seconds (times of the time runs).
    Time,
    /// Cubic metres per pascal: the compliance `dV/dp` of a syringe and its tubing.
    Compliance,
    /// Pascal seconds per cubic metre: a series hydraulic resistance `dp/dQ`.
    Resistance,
}

impl Kind {
    /// The SI unit symbol.
    pub fn si_unit(self) -> &'static str {
        match self {
            Kind::Length => "m",
            Kind::Pressure => "Pa",
            Kind::Viscosity => "Pa.s",
            Kind::Flux => "m^3/s",
            Kind::Density => "kg/m^3",
            Kind::Time => "s",
            Kind::Compliance => "m^3/Pa",
            Kind::Resistance => "Pa.s/m^3",
        }
    }

    /// The SI range of values softfuse accepts, chosen so that Eq. 5, its scales (Q_c*,
    /// t*, F) and the aspect ratio stay finite and non-zero in double precision for any
    /// combination (the extreme combination gives Q_c between ~1e-63 and ~1e52 m^3/s), and
    /// wide enough for any device: lengths from 1 nm to 1 km, moduli from 1 mPa to
    /// 1 TPa, viscosities from 0.1 µPa.s to 1 GPa.s, fluxes from 1e-24 to 1e3 m^3/s,
    /// densities from 1e-3 to 1e5 kg/m^3.
    pub fn computable_range(self) -> (f64, f64) {
        match self {
            Kind::Length => (1e-9, 1e3),
            Kind::Pressure => (1e-3, 1e12),
            Kind::Viscosity => (1e-7, 1e9),
            Kind::Flux => (1e-24, 1e3),
            Kind::Density => (1e-3, 1e5),
            // A picosecond to thirty thousand years: any run a device can need.
            Kind::Time => (1e-12, 1e12),
            // A femtolitre per kPa (a stiff glass syringe, nearly ideal) to a litre per Pa.
            Kind::Compliance => (1e-24, 1e-3),
            Kind::Resistance => (1e-3, 1e24),
        }
    }

    /// What a user may type, for messages.
    pub fn accepted(self) -> &'static str {
        match self {
            Kind::Length => "a length such as 100um, 0.1 mm, 2e-3 m (units m, cm, mm, um/µm, nm)",
            Kind::Pressure => {
                "a modulus or pressure such as 880Pa, 1.2 kPa (units Pa, kPa, MPa, bar, mbar, psi)"
            }
            Kind::Viscosity => {
                "a viscosity such as 1mPa.s, 0.5 Pa*s, 1 cP (units Pa.s, Pa*s, mPa.s, cP, P)"
            }
            Kind::Flux => {
                "a flux such as 20mL/min, 3.3e-7 m^3/s (units m^3/s, L/min, L/h, mL/min, mL/h, mL/s, uL/min, uL/s, uL/h)"
            }
            Kind::Density => {
                "a density such as 1000kg/m^3, 1.26 g/cm^3 (units kg/m^3, g/cm^3, g/mL)"
            }
            Kind::Time => "a time such as 10s, 250 ms, 5 min (units s, ms, us/µs, min, h)",
            Kind::Compliance => {
                "a compliance such as 2uL/kPa, 0.5 mL/bar (units m^3/Pa, uL/kPa, mL/kPa, uL/bar, mL/bar)"
            }
            Kind::Resistance => {
                "a resistance such as 10kPa/(mL/min), 2e12 Pa.s/m^3 (units Pa.s/m^3, kPa/(mL/min), Pa/(uL/min), kPa/(uL/min), bar/(mL/min))"
            }
        }
    }

    fn noun(self) -> &'static str {
        match self {
            Kind::Length => "a length",
            Kind::Pressure => "a modulus/pressure",
            Kind::Viscosity => "a viscosity",
            Kind::Flux => "a flux",
            Kind::Density => "a density",
            Kind::Time => "a time",
            Kind::Compliance => "a compliance",
            Kind::Resistance => "a resistance",
        }
    }
}

/// Every unit the parser knows: spelling, kind, factor to SI.
const UNITS: &[(&str, Kind, f64)] = &[
    ("m", Kind::Length, 1.0),
    ("cm", Kind::Length, 1e-2),
    ("mm", Kind::Length, 1e-3),
    ("um", Kind::Length, 1e-6),
    ("µm", Kind::Length, 1e-6),
    ("μm", Kind::Length, 1e-6),
    ("micron", Kind::Length, 1e-6),
    ("microns", Kind::Length, 1e-6),
    ("nm", Kind::Length, 1e-9),
    ("Pa", Kind::Pressure, 1.0),
    ("kPa", Kind::Pressure, 1e3),
    ("MPa", Kind::Pressure, 1e6),
    ("GPa", Kind::Pressure, 1e9),
    ("bar", Kind::Pressure, 1e5),
    ("mbar", Kind::Pressure, 1e2),
    ("psi", Kind::Pressure, 6894.757293168361),
    ("Pa.s", Kind::Viscosity, 1.0),
    ("Pa*s", Kind::Viscosity, 1.0),
    ("Pa·s", Kind::Viscosity, 1.0),
    ("Pas", Kind::Viscosity, 1.0),
    ("mPa.s", Kind::Viscosity, 1e-3),
    ("mPa*s", Kind::Viscosity, 1e-3),
    ("mPa·s", Kind::Viscosity, 1e-3),
    ("mPas", Kind::Viscosity, 1e-3),
    ("cP", Kind::Viscosity, 1e-3),
    ("cp", Kind::Viscosity, 1e-3),
    ("P", Kind::Viscosity, 0.1),
    ("m^3/s", Kind::Flux, 1.0),
    ("m3/s", Kind::Flux, 1.0),
    ("m³/s", Kind::Flux, 1.0),
    ("L/min", Kind::Flux, 1e-3 / 60.0),
    ("L/h", Kind::Flux, 1e-3 / 3600.0),
    ("L/s", Kind::Flux, 1e-3),
    ("mL/min", Kind::Flux, 1e-6 / 60.0),
    ("mL/h", Kind::Flux, 1e-6 / 3600.0),
    ("mL/s", Kind::Flux, 1e-6),
    ("uL/min", Kind::Flux, 1e-9 / 60.0),
    ("uL/h", Kind::Flux, 1e-9 / 3600.0),
    ("uL/s", Kind::Flux, 1e-9),
    ("µL/min", Kind::Flux, 1e-9 / 60.0),
    ("µL/h", Kind::Flux, 1e-9 / 3600.0),
    ("µL/s", Kind::Flux, 1e-9),
    ("μL/min", Kind::Flux, 1e-9 / 60.0),
    ("μL/h", Kind::Flux, 1e-9 / 3600.0),
    ("μL/s", Kind::Flux, 1e-9),
    ("m^3/Pa", Kind::Compliance, 1.0),
    ("m3/Pa", Kind::Compliance, 1.0),
    ("uL/kPa", Kind::Compliance, 1e-12),
    ("µL/kPa", Kind::Compliance, 1e-12),
    ("mL/kPa", Kind::Compliance, 1e-9),
    ("uL/bar", Kind::Compliance, 1e-14),
    ("µL/bar", Kind::Compliance, 1e-14),
    ("mL/bar", Kind::Compliance, 1e-11),
    ("Pa.s/m^3", Kind::Resistance, 1.0),
    ("Pa.s/m3", Kind::Resistance, 1.0),
    ("kPa/(mL/min)", Kind::Resistance, 1e3 * 60e6),
    ("Pa/(uL/min)", Kind::Resistance, 60e9),
    ("Pa/(µL/min)", Kind::Resistance, 60e9),
    ("kPa/(uL/min)", Kind::Resistance, 1e3 * 60e9),
    ("kPa/(µL/min)", Kind::Resistance, 1e3 * 60e9),
    ("bar/(mL/min)", Kind::Resistance, 1e5 * 60e6),
    ("kg/m^3", Kind::Density, 1.0),
    ("kg/m3", Kind::Density, 1.0),
    ("kg/m³", Kind::Density, 1.0),
    ("g/cm^3", Kind::Density, 1e3),
    ("g/cm3", Kind::Density, 1e3),
    ("g/mL", Kind::Density, 1e3),
    ("g/ml", Kind::Density, 1e3),
    ("s", Kind::Time, 1.0),
    ("ms", Kind::Time, 1e-3),
    ("us", Kind::Time, 1e-6),
    ("µs", Kind::Time, 1e-6),
    ("μs", Kind::Time, 1e-6),
    ("min", Kind::Time, 60.0),
    ("h", Kind::Time, 3600.0),
];

/// Looks a unit up; `l`/`L` for litres are both accepted (`ml/min`, `uL/s`).
fn unit(text: &str) -> Option<(Kind, f64)> {
    UNITS
        .iter()
        .find(|(u, _, _)| *u == text)
        .or_else(|| {
            // Litre spelled with a lower-case l.
            let litre = text.replace('l', "L");
            UNITS
                .iter()
                .find(|(u, k, _)| *k == Kind::Flux && *u == litre)
        })
        .map(|(_, k, f)| (*k, *f))
}

/// Longest leading part of `s` that reads as a floating-point number.
fn split_number(s: &str) -> (&str, &str) {
    let bytes = s.as_bytes();
    let mut end = 0;
    let mut seen_digit = false;
    let mut seen_dot = false;
    let mut i = 0;
    if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
        i += 1;
    }
    while i < bytes.len() {
        match bytes[i] {
            b'0'..=b'9' => {
                seen_digit = true;
                i += 1;
                end = i;
            }
            b'.' if !seen_dot => {
                seen_dot = true;
                i += 1;
                if seen_digit {
                    end = i;
                }
            }
            b'e' | b'E' if seen_digit => {
                // An exponent only if digits follow (so `5 e` stays a unit error).
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                let start = j;
                while j < bytes.len() && bytes[j].is_ascii_digit() {
                    j += 1;
                }
                if j > start {
                    end = j;
                }
                break;
            }
            _ => break,
        }
    }
    s.split_at(end)
}

/// Parses `text` as a quantity of `kind` for the input `field`, returning SI. Refuses
/// a missing or unknown unit, a unit of another kind, and non-positive or non-finite
/// values, each with one line naming the field and what it accepts.
pub fn parse(field: &'static str, kind: Kind, text: &str) -> Result<f64, DesignError> {
    parse_from(field, kind, text, false)
}

/// [`parse`] for a quantity that may be zero (a distance from a position, as the inlet's
/// offset from the centre): `0mm` is zero, a negative value is refused.
pub fn parse_non_negative(field: &'static str, kind: Kind, text: &str) -> Result<f64, DesignError> {
    parse_from(field, kind, text, true)
}

fn parse_from(
    field: &'static str,
    kind: Kind,
    text: &str,
    zero_allowed: bool,
) -> Result<f64, DesignError> {
    let t = text.trim();
    let bad = |reason: String| DesignError::Input {
        field,
        given: clip(text),
        reason,
    };
    if t.is_empty() {
        return Err(bad(format!("empty; expected {}", kind.accepted())));
    }
    let (number, rest) = split_number(t);
    if number.is_empty() {
        return Err(bad(format!("no number; expected {}", kind.accepted())));
    }
    let value: f64 = number.parse().map_err(|_| {
        bad(format!(
            "`{number}` is not a number; expected {}",
            kind.accepted()
        ))
    })?;
    let symbol = rest.trim();
    if symbol.is_empty() {
        return Err(bad(format!(
            "no unit; expected {} (softfuse never guesses units)",
            kind.accepted()
        )));
    }
    let (found, factor) = match unit(symbol) {
        Some(u) => u,
        None => {
            return Err(bad(format!(
                "unknown unit `{}`; expected {}",
                clip(symbol),
                kind.accepted()
            )));
        }
    };
    if found != kind {
        return Err(bad(format!(
            "`{symbol}` is {}, but {field} needs {}",
            found.noun(),
            kind.accepted()
        )));
    }
    let si = value * factor;
    // A mantissa with a non-zero digit that parsed to zero underflowed: it is positive.
    let mantissa = number.split(['e', 'E']).next().unwrap_or("");
    let underflowed = value == 0.0 && mantissa.chars().any(|c| ('1'..='9').contains(&c));
    if zero_allowed && value == 0.0 && !underflowed {
        return Ok(0.0);
    }
    if value <= 0.0 && !underflowed {
        return Err(bad(if zero_allowed {
            "must be zero or greater".into()
        } else {
            "must be greater than zero".into()
        }));
    }
    let (lo, hi) = kind.computable_range();
    if !(si.is_finite() && (lo..=hi).contains(&si)) {
        return Err(bad(format!(
            "outside the range softfuse computes with, {lo:e} to {hi:e} {} (beyond it the cutoff and its scales overflow or underflow)",
            kind.si_unit()
        )));
    }
    Ok(si)
}

/// At most 40 characters of user input, for messages (pasted novels stay one line).
pub fn clip(text: &str) -> String {
    let one_line: String = text
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    if one_line.chars().count() > 40 {
        let head: String = one_line.chars().take(37).collect();
        format!("{head}...")
    } else {
        one_line
    }
}

/// How results are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnitSystem {
    /// Readable engineering units (µm for gaps, mL/min for flux, ...).
    #[default]
    Engineering,
    /// Plain SI.
    Si,
}

/// `value` (SI) of `kind` as a number and a unit, for display.
pub fn display(kind: Kind, value: f64, system: UnitSystem) -> (f64, &'static str) {
    if system == UnitSystem::Si || !value.is_finite() {
        return (value, kind.si_unit());
    }
    let a = value.abs();
    match kind {
        Kind::Length => {
            if a < 1e-6 {
                (value * 1e9, "nm")
            } else if a < 1e-3 {
                (value * 1e6, "µm")
            } else if a < 1.0 {
                (value * 1e3, "mm")
            } else {
                (value, "m")
            }
        }
        Kind::Pressure => {
            if a < 1e4 {
                (value, "Pa")
            } else if a < 1e7 {
                (value * 1e-3, "kPa")
            } else {
                (value * 1e-6, "MPa")
            }
        }
        Kind::Viscosity => {
            if a < 0.1 {
                (value * 1e3, "mPa.s")
            } else {
                (value, "Pa.s")
            }
        }
        Kind::Flux => {
            let ml_min = value * 60e6;
            if ml_min.abs() < 0.1 {
                (value * 60e9, "µL/min")
            } else if ml_min.abs() < 1e4 {
                (ml_min, "mL/min")
            } else {
                (value * 60e3, "L/min")
            }
        }
        Kind::Density => (value, "kg/m^3"),
        Kind::Compliance => (value * 1e12, "µL/kPa"),
        Kind::Resistance => (value / (1e3 * 60e6), "kPa/(mL/min)"),
        Kind::Time => {
            if a < 1e-3 {
                (value * 1e6, "µs")
            } else if a < 1.0 {
                (value * 1e3, "ms")
            } else if a < 600.0 {
                (value, "s")
            } else if a < 36000.0 {
                (value / 60.0, "min")
            } else {
                (value / 3600.0, "h")
            }
        }
    }
}

/// `value` (SI) expressed in `unit` (one the parser knows, e.g. a unit [`display`]
/// chose); an unknown unit leaves the value in SI.
pub fn value_in(value: f64, unit: &str) -> f64 {
    self::unit(unit).map_or(value, |(_, factor)| value / factor)
}

/// `value` (SI) formatted with five significant figures and its display unit.
pub fn format(kind: Kind, value: f64, system: UnitSystem) -> String {
    format_digits(kind, value, system, 5)
}

/// A range `low .. high unit` in one unit (the one `high` displays in), so that both
/// ends read alike (`90.103 .. 134.51 µL/min`, never `90.103 µL/min .. 0.13451 mL/min`).
pub fn format_range(kind: Kind, low: f64, high: f64, system: UnitSystem) -> String {
    format_range_like(
        kind,
        low,
        high,
        if high != 0.0 { high } else { low },
        system,
    )
}

/// `value` (SI) with five significant figures in the display unit of `reference`, so that
/// the quantities of one block share a unit (`78.802 µL/min` beside `393.82 µL/min`, never
/// beside `0.39382 mL/min`).
pub fn format_like(kind: Kind, value: f64, reference: f64, system: UnitSystem) -> String {
    if reference == 0.0 || !reference.is_finite() {
        return format(kind, value, system);
    }
    let (r, unit) = display(kind, reference, system);
    format!("{} {unit}", significant(value * r / reference, 5))
}

/// A range `low .. high unit` in the display unit of `reference` (a tolerance's range in
/// its nominal value's unit: `92.077 .. 102.08 mPa.s` beside a nominal 97.077 mPa.s).
pub fn format_range_like(
    kind: Kind,
    low: f64,
    high: f64,
    reference: f64,
    system: UnitSystem,
) -> String {
    let (r, unit) = display(kind, reference, system);
    let scale = if reference != 0.0 && reference.is_finite() {
        r / reference
    } else {
        1.0
    };
    format!(
        "{} .. {} {unit}",
        significant(low * scale, 5),
        significant(high * scale, 5)
    )
}

/// `value ± error unit` (SI in) with the error in the value's display unit.
pub fn format_with_error(kind: Kind, value: f64, error: f64, system: UnitSystem) -> String {
    let (x, unit) = display(kind, value, system);
    let scale = if value != 0.0 { x / value } else { 1.0 };
    format!("{} ± {} {unit}", significant(x, 6), sci(error * scale, 2))
}

/// `value` (SI) with `digits` significant figures and its display unit.
pub fn format_digits(kind: Kind, value: f64, system: UnitSystem, digits: usize) -> String {
    let (v, u) = display(kind, value, system);
    format!("{} {u}", significant(v, digits))
}

/// `v` in scientific notation with `decimals` decimals, softfuse's one style for error
/// bars and small quantities: `5.1e-3`, `2.5e4`, never `1.5e0` (shown as `1.5`) or
/// `0e0` (shown as `0`).
pub fn sci(v: f64, decimals: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let s = format!("{v:.decimals$e}");
    match s.strip_suffix("e0") {
        Some(mantissa) => mantissa.to_string(),
        None => s,
    }
}

/// `v` to `digits` significant figures, without exponent for moderate magnitudes.
pub fn significant(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(kind: Kind, text: &str) -> f64 {
        parse("x", kind, text).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs()
    }

    #[test]
    fn parses_what_engineers_type() {
        assert!(close(ok(Kind::Length, "100um"), 1e-4));
        assert!(close(ok(Kind::Length, "100 µm"), 1e-4));
        assert!(close(ok(Kind::Length, "100μm"), 1e-4));
        assert!(close(ok(Kind::Length, "0.1 mm"), 1e-4));
        assert!(close(ok(Kind::Length, " 2e-3m "), 2e-3));
        assert!(close(ok(Kind::Length, "30mm"), 0.03));
        assert!(close(ok(Kind::Length, "500nm"), 5e-7));
        assert!(close(ok(Kind::Pressure, "880Pa"), 880.0));
        assert!(close(ok(Kind::Pressure, "1.2 kPa"), 1200.0));
        assert!(close(ok(Kind::Pressure, "0.5MPa"), 5e5));
        assert!(close(ok(Kind::Pressure, "1 bar"), 1e5));
        assert!(close(ok(Kind::Pressure, "1psi"), 6894.757293168361));
        assert!(close(ok(Kind::Viscosity, "1 mPa.s"), 1e-3));
        assert!(close(ok(Kind::Viscosity, "0.5 Pa*s"), 0.5));
        assert!(close(ok(Kind::Viscosity, "1cP"), 1e-3));
        assert!(close(ok(Kind::Viscosity, "1.2Pa.s"), 1.2));
        assert!(close(ok(Kind::Flux, "20 mL/min"), 20e-6 / 60.0));
        assert!(close(ok(Kind::Flux, "20ml/min"), 20e-6 / 60.0));
        assert!(close(ok(Kind::Flux, "3.3e-7 m^3/s"), 3.3e-7));
        assert!(close(ok(Kind::Flux, "5 uL/s"), 5e-9));
        assert!(close(ok(Kind::Flux, "60 mL/h"), 1e-6 / 60.0));
        assert!(close(ok(Kind::Flux, "1 L/min"), 1e-3 / 60.0));
        assert!(close(ok(Kind::Flux, "90uL/min"), 1.5e-9));
        assert!(close(ok(Kind::Flux, ".5mL/min"), 0.5e-6 / 60.0));
        assert!(close(ok(Kind::Time, "10s"), 10.0));
        assert!(close(ok(Kind::Time, "250 ms"), 0.25));
        assert!(close(ok(Kind::Time, "5min"), 300.0));
        assert!(close(ok(Kind::Time, "2 h"), 7200.0));
        assert!(close(ok(Kind::Time, "40µs"), 4e-5));
    }

    #[test]
    fn one_number_style() {
        assert_eq!(sci(1.4866e0, 4), "1.4866");
        assert_eq!(sci(5.12e-3, 1), "5.1e-3");
        assert_eq!(sci(0.0, 3), "0");
        assert_eq!(sci(2.5e4, 1), "2.5e4");
        assert_eq!(significant(1.2107293, 7), "1.210729");
        // Every unit `display` chooses reads back through the parser (`value_in`).
        for kind in [
            Kind::Length,
            Kind::Pressure,
            Kind::Viscosity,
            Kind::Flux,
            Kind::Density,
            Kind::Time,
        ] {
            for v in [1e-10, 1e-7, 1e-5, 1e-3, 0.5, 1.0, 42.0, 1e4, 1e6, 1e9] {
                for system in [UnitSystem::Engineering, UnitSystem::Si] {
                    let (x, u) = display(kind, v, system);
                    assert!(
                        (value_in(v, u) / x - 1.0).abs() < 1e-12,
                        "{kind:?} {v}: {x} {u}"
                    );
                }
            }
        }
    }

    #[test]
    fn refuses_with_a_reason() {
        let e = |kind, text| parse("gap", kind, text).unwrap_err().to_string();
        assert!(e(Kind::Length, "5 Pa").contains("is a modulus/pressure, but gap needs a length"));
        assert!(e(Kind::Length, "100").contains("no unit"));
        assert!(e(Kind::Length, "100 furlongs").contains("unknown unit `furlongs`"));
        assert!(e(Kind::Length, "-1mm").contains("greater than zero"));
        assert!(e(Kind::Length, "0 mm").contains("greater than zero"));
        assert!(e(Kind::Length, "NaN mm").contains("no number"));
        assert!(e(Kind::Length, "inf mm").contains("no number"));
        assert!(e(Kind::Length, "1e999 mm").contains("outside the range softfuse computes with"));
        assert!(e(Kind::Length, "1e-400 mm").contains("1e-9 to 1e3 m"));
        assert!(e(Kind::Length, "").contains("empty"));
        assert!(e(Kind::Length, "mm").contains("no number"));
        // MPa is not mPa: case matters for prefixes.
        assert!(e(Kind::Viscosity, "1 MPa.s").contains("unknown unit"));
        let long = "9".repeat(500) + "mm";
        let msg = e(Kind::Length, &long);
        assert!(msg.len() < 300 && !msg.contains('\n'), "{msg}");
    }

    #[test]
    fn a_range_is_shown_in_one_unit() {
        let (lo, hi) = (90.103e-9 / 60.0, 134.51e-9 / 60.0);
        assert_eq!(
            format_range(Kind::Flux, lo, hi, UnitSystem::Engineering),
            "0.090103 .. 0.13451 mL/min"
        );
        assert_eq!(
            format_range(Kind::Length, 95e-6, 105e-6, UnitSystem::Engineering),
            "95.000 .. 105.00 µm"
        );
    }

    #[test]
    fn displays_in_readable_units() {
        assert_eq!(
            format(Kind::Length, 1e-4, UnitSystem::Engineering),
            "100.00 µm"
        );
        assert_eq!(
            format(Kind::Length, 0.03, UnitSystem::Engineering),
            "30.000 mm"
        );
        assert_eq!(
            format(Kind::Flux, 25e-6 / 60.0, UnitSystem::Engineering),
            "25.000 mL/min"
        );
        assert_eq!(format(Kind::Flux, 1e-6, UnitSystem::Si), "1.0000e-6 m^3/s");
        assert_eq!(
            format(Kind::Viscosity, 1e-3, UnitSystem::Engineering),
            "1.0000 mPa.s"
        );
        // Round trip through the parser.
        for (kind, v) in [
            (Kind::Length, 1.234e-5),
            (Kind::Flux, 7.7e-8),
            (Kind::Pressure, 1.7e4),
        ] {
            let text = format(kind, v, UnitSystem::Engineering);
            let back = parse("x", kind, &text).unwrap();
            assert!((back / v - 1.0).abs() < 1e-4, "{text}");
        }
    }
}
