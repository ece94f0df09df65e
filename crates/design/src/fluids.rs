//! Fluids by composition and temperature: water and glycerol–water mixtures.
//!
//! Owns the viscosity correlation, the density model and the syntax
//! `glycerol:85%@22C` (glycerol mass fraction, then temperature, optionally with a
//! tolerance: `glycerol:85%@22C+-2C`, `water@25C`, `glycerol@20C` for the pure liquid).
//!
//! Viscosity: N.-S. Cheng, "Formula for the viscosity of a glycerol–water mixture",
//! Ind. Eng. Chem. Res. 47 (2008) 3285–3288, Eqs. 3, 5, 6, 10, 11 (T in °C, `c` the
//! glycerol mass fraction, viscosities in mPa s):
//!
//! ```text
//!   mu_w = 1.790 exp((-1230 - T) T / (36100 + 360 T))
//!   mu_g = 12100 exp((-1233 + T) T / (9900 + 70 T))
//!   a = 0.705 - 0.0017 T,   b = (4.9 + 0.036 T) a^2.5
//!   alpha = 1 - c + a b c (1 - c) / (a c + b (1 - c))
//!   mu = mu_w^alpha mu_g^(1 - alpha)
//! ```
//!
//! stated by Cheng for 0–100 °C and the whole composition range.
//!
//! Density: the pure components from A. Volk and C. J. Kähler, "Density model for aqueous
//! glycerol solutions", Exp. Fluids 59 (2018) 75, Eqs. 2–3 (`rho_g = 1273 - 0.612 T`,
//! `rho_w = 1000 (1 - |(T - 4)/622|^1.7)` kg/m^3), mixed by ideal volumes
//! (`1/rho = c/rho_g + (1 - c)/rho_w`). Ideal mixing leaves out the mixture's volume
//! contraction (about 1 % at c = 0.5); the density only enters the gap Reynolds-number
//! check, where that is immaterial.

use crate::error::DesignError;
use serde::Serialize;

/// Temperature range of the correlation (°C).
pub const TEMPERATURE_RANGE: (f64, f64) = (0.0, 100.0);

/// A glycerol–water mixture at a temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mixture {
    /// Glycerol mass fraction `c` (0 = water, 1 = glycerol).
    pub glycerol_mass_fraction: f64,
    /// Temperature (°C).
    pub temperature: f64,
    /// +/- tolerance on the temperature (K), 0 when none was given.
    pub temperature_tolerance: f64,
}

impl Mixture {
    /// Dynamic viscosity (Pa s) at the nominal temperature.
    pub fn viscosity(&self) -> f64 {
        viscosity(self.glycerol_mass_fraction, self.temperature)
    }

    /// Density (kg/m^3) at the nominal temperature.
    pub fn density(&self) -> f64 {
        density(self.glycerol_mass_fraction, self.temperature)
    }

    /// Viscosity range over the temperature tolerance (viscosity falls with temperature),
    /// clamped to the correlation's range. `None` without a tolerance.
    pub fn viscosity_range(&self) -> Option<(f64, f64)> {
        (self.temperature_tolerance > 0.0).then(|| {
            let (lo, hi) = TEMPERATURE_RANGE;
            let t_hi = (self.temperature + self.temperature_tolerance).min(hi);
            let t_lo = (self.temperature - self.temperature_tolerance).max(lo);
            (
                viscosity(self.glycerol_mass_fraction, t_hi),
                viscosity(self.glycerol_mass_fraction, t_lo),
            )
        })
    }

    /// One-line description with the source.
    pub fn describe(&self) -> String {
        let tol = if self.temperature_tolerance > 0.0 {
            format!(" ± {} K", self.temperature_tolerance)
        } else {
            String::new()
        };
        if self.glycerol_mass_fraction == 0.0 {
            return format!(
                "water at {} C{tol} (Cheng 2008 viscosity; Volk & Kahler 2018 density)",
                self.temperature
            );
        }
        format!(
            "glycerol-water, {:.1} % glycerol by mass, at {} C{tol} (Cheng 2008 viscosity; Volk & Kahler 2018 densities, ideal mixing)",
            100.0 * self.glycerol_mass_fraction,
            self.temperature
        )
    }
}

/// Viscosity of water at `t` °C (Pa s), Cheng (2008) Eq. 5.
pub fn water_viscosity(t: f64) -> f64 {
    1.790e-3 * ((-1230.0 - t) * t / (36100.0 + 360.0 * t)).exp()
}

/// Viscosity of glycerol at `t` °C (Pa s), Cheng (2008) Eq. 6.
pub fn glycerol_viscosity(t: f64) -> f64 {
    12.100 * ((-1233.0 + t) * t / (9900.0 + 70.0 * t)).exp()
}

/// Viscosity of a mixture of glycerol mass fraction `c` at `t` °C (Pa s), Cheng (2008).
pub fn viscosity(c: f64, t: f64) -> f64 {
    let a = 0.705 - 0.0017 * t;
    let b = (4.9 + 0.036 * t) * a.powf(2.5);
    let denom = a * c + b * (1.0 - c);
    let alpha = if denom > 0.0 {
        1.0 - c + a * b * c * (1.0 - c) / denom
    } else {
        1.0 - c
    };
    water_viscosity(t).powf(alpha) * glycerol_viscosity(t).powf(1.0 - alpha)
}

/// Density of a mixture of glycerol mass fraction `c` at `t` °C (kg/m^3).
pub fn density(c: f64, t: f64) -> f64 {
    let rho_g = 1273.0 - 0.612 * t;
    let rho_w = 1000.0 * (1.0 - ((t - 4.0) / 622.0).abs().powf(1.7));
    1.0 / (c / rho_g + (1.0 - c) / rho_w)
}

const SYNTAX: &str = "a fluid as glycerol:<mass %>@<T>C[+-<dT>C] or water@<T>C (e.g. glycerol:85%@22C+-2C), T in [0, 100] C";

fn bad(given: &str, reason: String) -> DesignError {
    DesignError::Input {
        field: "viscosity",
        given: given.chars().take(40).collect(),
        reason,
    }
}

/// Parses `glycerol:85%@22C`, `glycerol:0.85@22C+-1C`, `water@20C`, `glycerol@25C`.
/// `Ok(None)` when `text` is not a fluid specification at all (no `@`).
pub fn parse_fluid(text: &str) -> Result<Option<Mixture>, DesignError> {
    let t = text.trim().to_ascii_lowercase().replace(' ', "");
    let Some((name, temp)) = t.split_once('@') else {
        return Ok(None);
    };
    let fraction = match name.split_once(':') {
        None if name == "water" => 0.0,
        None if name == "glycerol" => 1.0,
        Some(("glycerol", f)) => {
            let (num, scale) = match f.strip_suffix('%') {
                Some(p) => (p, 0.01),
                None => (f, 1.0),
            };
            let v: f64 = num.parse().map_err(|_| {
                bad(
                    text,
                    format!("`{f}` is not a mass fraction; expected {SYNTAX}"),
                )
            })?;
            v * scale
        }
        _ => return Err(bad(text, format!("unknown fluid; expected {SYNTAX}"))),
    };
    if !(fraction.is_finite() && (0.0..=1.0).contains(&fraction)) {
        return Err(bad(
            text,
            format!("glycerol mass fraction {fraction} is outside [0, 1] (0 to 100 %)"),
        ));
    }
    let (nominal, tol) = match temp.split_once("+-").or_else(|| temp.split_once('±')) {
        Some((a, b)) => (a, Some(b)),
        None => (temp, None),
    };
    let celsius = |s: &str| -> Result<f64, DesignError> {
        let s = s.strip_suffix('c').unwrap_or(s);
        let s = s.strip_suffix('°').unwrap_or(s);
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                bad(
                    text,
                    format!("`{s}` is not a temperature; expected {SYNTAX}"),
                )
            })
    };
    let temperature = celsius(nominal)?;
    let (lo, hi) = TEMPERATURE_RANGE;
    if !(lo..=hi).contains(&temperature) {
        return Err(bad(
            text,
            format!(
                "temperature {temperature} C is outside the correlation's range [{lo}, {hi}] C"
            ),
        ));
    }
    let temperature_tolerance = match tol {
        Some(s) => {
            let v = celsius(s)?;
            if !(0.0..=50.0).contains(&v) {
                return Err(bad(
                    text,
                    format!("temperature tolerance {v} K is outside [0, 50] K"),
                ));
            }
            v
        }
        None => 0.0,
    };
    Ok(Some(Mixture {
        glycerol_mass_fraction: fraction,
        temperature,
        temperature_tolerance,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cheng_reproduces_published_viscosities_at_20c() {
        // Reference values (Cheng 2008 against the published tables) in mPa s.
        for (c, expected) in [
            (0.0, 1.005),
            (0.5, 6.0),
            (0.8, 60.9),
            (0.9, 224.0),
            (1.0, 1414.0),
        ] {
            let mu = viscosity(c, 20.0) * 1e3;
            let rel = (mu - expected).abs() / expected;
            assert!(rel < 0.01, "c = {c}: {mu} mPa s vs {expected}");
        }
    }

    #[test]
    fn viscosity_falls_with_temperature_and_densities_are_right() {
        for c in [0.0, 0.5, 0.85, 1.0] {
            assert!(viscosity(c, 30.0) < viscosity(c, 20.0));
        }
        assert!((density(0.0, 20.0) - 998.2).abs() < 0.5);
        assert!((density(1.0, 20.0) - 1261.0).abs() < 1.5);
        // 50 wt% at 20 C is 1126 kg/m^3 in the published tables; ideal mixing is ~1 % low.
        let rho = density(0.5, 20.0);
        assert!(rho < 1126.0 && rho > 0.985 * 1126.0, "{rho}");
    }

    #[test]
    fn the_syntax_parses_and_refuses_with_the_field() {
        let m = parse_fluid("glycerol:85%@22C+-2C").unwrap().unwrap();
        assert_eq!(m.glycerol_mass_fraction, 0.85);
        assert_eq!((m.temperature, m.temperature_tolerance), (22.0, 2.0));
        let (lo, hi) = m.viscosity_range().unwrap();
        assert!(lo < m.viscosity() && m.viscosity() < hi);
        assert_eq!(
            parse_fluid("water@25C")
                .unwrap()
                .unwrap()
                .glycerol_mass_fraction,
            0.0
        );
        assert_eq!(
            parse_fluid("glycerol:0.5@20")
                .unwrap()
                .unwrap()
                .glycerol_mass_fraction,
            0.5
        );
        assert!(parse_fluid("1mPa.s").unwrap().is_none());
        for bad in [
            "glycerol:150%@20C",
            "glycerol:85%@120C",
            "honey@20C",
            "glycerol:x@20C",
            "water@20C+-99",
        ] {
            let e = parse_fluid(bad).unwrap_err().to_string();
            assert!(e.contains("viscosity"), "{bad}: {e}");
        }
    }
}
