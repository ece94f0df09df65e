//! A supply written as one line of text (the TUI's supply field): the pump or source
//! behind the cell and the steady state a run starts from, parsed into softfuse-design's
//! `Drive` and start flux. No physics.
//!
//! Grammar, words separated by spaces or commas: an optional kind (`flux`, the ideal
//! pump, by default; `syringe`; `source`) and `key=value` pairs in units: `C=` (or
//! `compliance=`) and `stall=` for a syringe, `p=` (or `pressure=`) and `R=` (or
//! `resistance=`) for a source, `from=` (any kind) the flux of the steady state it starts
//! from. E.g. `syringe C=2uL/kPa stall=200kPa`, `source p=20kPa R=1kPa/(mL/min)`,
//! `from=0.2mL/min`.

use crate::AppError;
use softfuse_design::timerun::Drive;
use softfuse_design::units::{self, Kind};

/// A parsed supply: the drive of the run and the flux of the steady state it starts from
/// (m^3/s; `None`: the undeformed cell).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupplySpec {
    pub drive: Drive,
    pub start_flux: Option<f64>,
}

const EXPECTED: &str = "expected [flux|syringe|source] with C=, stall= (syringe), p=, R= (source), from= in units, e.g. `syringe C=2uL/kPa stall=200kPa`";

fn bad(reason: String) -> AppError {
    AppError::Input(format!("supply: {reason}"))
}

/// Parses `text` for a design whose pump (the ideal one and the syringe) delivers
/// `flux` (m^3/s, the operating flux), with its pressure read at `inlet_radius` (m).
pub fn parse_supply(
    text: &str,
    flux: Option<f64>,
    inlet_radius: f64,
) -> Result<SupplySpec, AppError> {
    let mut kind = "flux";
    let mut pairs: Vec<(String, String)> = Vec::new();
    for (k, word) in text
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|w| !w.is_empty())
        .enumerate()
    {
        match word.split_once('=') {
            Some((key, value)) => pairs.push((key.trim().to_lowercase(), value.trim().into())),
            None if k == 0 && matches!(word, "flux" | "ideal" | "syringe" | "source") => {
                kind = if word == "ideal" { "flux" } else { word };
            }
            None => {
                return Err(bad(format!(
                    "`{}`: {EXPECTED}",
                    softfuse_solver::error::sanitised(word)
                )));
            }
        }
    }
    let allowed: &[&str] = match kind {
        "syringe" => &["c", "compliance", "stall", "from"],
        "source" => &["p", "pressure", "r", "resistance", "from"],
        _ => &["from"],
    };
    let mut get = |names: &[&str]| -> Option<String> {
        let k = pairs
            .iter()
            .position(|(key, _)| names.contains(&key.as_str()))?;
        Some(pairs.remove(k).1)
    };
    let start_flux = match get(&["from"]) {
        Some(v) => Some(units::parse("supply from", Kind::Flux, &v)?),
        None => None,
    };
    let need_flux = || {
        flux.ok_or_else(|| {
            bad(format!(
                "a {kind} pump needs the operating Q (its flux); a source needs none"
            ))
        })
    };
    let drive = match kind {
        "syringe" => {
            let c = get(&["c", "compliance"]).ok_or_else(|| {
                bad("syringe: give C=, the syringe and tubing's dV/dp (e.g. C=2uL/kPa)".into())
            })?;
            Drive::Syringe {
                flux: need_flux()?,
                compliance: units::parse("supply compliance", Kind::Compliance, &c)?,
                stall_pressure: match get(&["stall"]) {
                    Some(v) => Some(units::parse("supply stall", Kind::Pressure, &v)?),
                    None => None,
                },
                inlet_radius,
            }
        }
        "source" => {
            let p = get(&["p", "pressure"]).ok_or_else(|| {
                bad("source: give p=, the source's pressure (e.g. p=20kPa)".into())
            })?;
            Drive::Source {
                pressure: units::parse("supply pressure", Kind::Pressure, &p)?,
                resistance: match get(&["r", "resistance"]) {
                    Some(v) => {
                        units::parse_non_negative("supply resistance", Kind::Resistance, &v)?
                    }
                    None => 0.0,
                },
                inlet_radius,
            }
        }
        _ => Drive::Flux { flux: need_flux()? },
    };
    if let Some((key, _)) = pairs.first() {
        let known = allowed.join("=, ");
        return Err(bad(format!(
            "`{}=` is not a {kind} supply's (it takes {known}=)",
            softfuse_solver::error::sanitised(key)
        )));
    }
    Ok(SupplySpec { drive, start_flux })
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q: f64 = 0.3e-6 / 60.0;
    const PORT: f64 = 1.5e-3;

    #[test]
    fn every_kind_parses_to_its_drive() {
        let ideal = parse_supply("", Some(Q), PORT).unwrap();
        assert_eq!(ideal.drive, Drive::Flux { flux: Q });
        assert_eq!(ideal.start_flux, None);
        let s = parse_supply(
            "syringe C=2uL/kPa, stall=200kPa from=0.2mL/min",
            Some(Q),
            PORT,
        )
        .unwrap();
        let Drive::Syringe {
            flux,
            compliance,
            stall_pressure,
            inlet_radius,
        } = s.drive
        else {
            panic!("{s:?}")
        };
        assert_eq!((flux, inlet_radius), (Q, PORT));
        assert!((compliance / 2e-12 - 1.0).abs() < 1e-12, "{compliance}");
        assert_eq!(stall_pressure, Some(200e3));
        assert!((s.start_flux.unwrap() / (0.2e-6 / 60.0) - 1.0).abs() < 1e-12);
        let s = parse_supply("source p=20kPa R=1kPa/(mL/min)", None, PORT).unwrap();
        let Drive::Source {
            pressure,
            resistance,
            ..
        } = s.drive
        else {
            panic!("{s:?}")
        };
        assert_eq!(pressure, 20e3);
        assert!((resistance / (1e3 / (1e-6 / 60.0)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_bad_supply_is_refused_naming_what_is_wrong() {
        for (text, flux, needle) in [
            ("pump", Some(Q), "`pump`"),
            ("syringe", Some(Q), "C="),
            ("syringe C=2uL/kPa", None, "operating Q"),
            ("source", None, "p="),
            ("source p=20kPa C=2uL/kPa", None, "`c=` is not a source"),
            ("flux stall=1kPa", Some(Q), "`stall=` is not a flux"),
            ("syringe C=2m", Some(Q), "supply compliance"),
            ("from=fast", Some(Q), "supply from"),
        ] {
            let e = parse_supply(text, flux, PORT).unwrap_err().to_string();
            assert!(e.contains(needle) && !e.contains('\n'), "{text}: {e}");
        }
    }
}
