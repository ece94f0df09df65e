//! The slab aspect ratio `A = R_o/d` as one type: a finite value, or the 2D rim boundary
//! layer (`A -> infinity`). It is written `inf` in text and in JSON (a number otherwise),
//! parsed from `inf`, `infinity` or `2d` (any case) or a number, and is the one place
//! that formats and parses the 2D limit.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// `A = R_o/d`, or the 2D limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AspectRatio {
    /// A cell of finite aspect ratio (a positive, finite number).
    Finite(f64),
    /// The 2D rim boundary layer, `A -> infinity`.
    TwoDimensional,
}

impl AspectRatio {
    /// `A` as a number (`f64::INFINITY` for the 2D limit).
    pub fn value(self) -> f64 {
        match self {
            Self::Finite(a) => a,
            Self::TwoDimensional => f64::INFINITY,
        }
    }

    /// From a number: `+inf` is the 2D limit.
    pub fn from_value(a: f64) -> Self {
        if a == f64::INFINITY {
            Self::TwoDimensional
        } else {
            Self::Finite(a)
        }
    }

    pub fn is_two_dimensional(self) -> bool {
        matches!(self, Self::TwoDimensional)
    }
}

impl fmt::Display for AspectRatio {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Finite(a) => write!(f, "{a}"),
            Self::TwoDimensional => f.write_str("inf"),
        }
    }
}

/// Why a text is not an aspect ratio.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "`{given}` is not an aspect ratio: expected a positive finite number, or inf for the 2D limit"
)]
pub struct AspectParseError {
    /// The text, sanitised (control characters dropped) and shortened to 40 characters.
    pub given: String,
}

impl FromStr for AspectRatio {
    type Err = AspectParseError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let t = text.trim();
        if ["inf", "infinity", "2d"]
            .iter()
            .any(|w| t.eq_ignore_ascii_case(w))
        {
            return Ok(Self::TwoDimensional);
        }
        match t.parse::<f64>() {
            Ok(a) if a.is_finite() && a > 0.0 => Ok(Self::Finite(a)),
            _ => Err(AspectParseError {
                given: crate::error::sanitised(t),
            }),
        }
    }
}

impl Serialize for AspectRatio {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Finite(a) => s.serialize_f64(*a),
            Self::TwoDimensional => s.serialize_str("inf"),
        }
    }
}

impl<'de> Deserialize<'de> for AspectRatio {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(a) if a.is_finite() && a > 0.0 => Ok(Self::Finite(a)),
            Raw::Number(a) => Err(serde::de::Error::custom(format!(
                "aspect ratio {a} is not a positive finite number"
            ))),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_formats_and_round_trips_through_json() {
        for (text, want) in [
            ("8.57", AspectRatio::Finite(8.57)),
            (" inf ", AspectRatio::TwoDimensional),
            ("Infinity", AspectRatio::TwoDimensional),
            ("2D", AspectRatio::TwoDimensional),
        ] {
            let a: AspectRatio = text.parse().unwrap();
            assert_eq!(a, want);
            let json = serde_json::to_string(&a).unwrap();
            let back: AspectRatio = serde_json::from_str(&json).unwrap();
            assert_eq!(back, a);
            assert_eq!(a.to_string().parse::<AspectRatio>().unwrap(), a);
        }
        assert_eq!(
            serde_json::to_string(&AspectRatio::TwoDimensional).unwrap(),
            "\"inf\""
        );
        assert_eq!(
            AspectRatio::from_value(f64::INFINITY),
            AspectRatio::TwoDimensional
        );
        for bad in ["0", "-3", "nan", "1e309", "abc\ndef", "\u{1b}[2J"] {
            let e = bad.parse::<AspectRatio>().unwrap_err();
            assert!(
                !e.to_string().contains('\n') && !e.given.contains('\u{1b}'),
                "{e}"
            );
        }
        assert!(serde_json::from_str::<AspectRatio>("-1").is_err());
    }
}
