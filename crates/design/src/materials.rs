//! Named designs (presets) and named materials, with where their numbers come from.

use crate::units::Kind;
use serde::Serialize;

/// A complete design from the paper (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Preset {
    pub name: &'static str,
    pub description: &'static str,
    pub radius: f64,
    pub depth: f64,
    pub gap: f64,
    pub modulus: f64,
    pub viscosity: f64,
    /// Fluid density (only for the Reynolds-number check).
    pub density: f64,
}

/// The paper's devices. `pnas-small` is fully specified in the paper (Fig. 4). For the
/// glycerol cells the paper gives R_o = 60 mm and d = 7, 10, 15 mm but only ranges for
/// the rest (0.25 <= b <= 2.5 mm, 770 <= G <= 1720 Pa, 0.33 <= mu <= 1.20 Pa.s): these
/// presets take b = 1 mm, G = 1150 Pa (the range's geometric mean) and mu = 1.0 Pa.s.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "pnas-small",
        description: "the paper's small water device (Fig. 4): R_o = 30 mm, d = 2 mm, b = 100 um, G = 880 Pa, water",
        radius: 30e-3,
        depth: 2e-3,
        gap: 100e-6,
        modulus: 880.0,
        viscosity: 1e-3,
        density: 998.0,
    },
    Preset {
        name: "pnas-glycerol-a4",
        description: "the paper's glycerol cell with d = 15 mm (A = 4); b, G, mu mid-range",
        radius: 60e-3,
        depth: 15e-3,
        gap: 1e-3,
        modulus: 1150.0,
        viscosity: 1.0,
        density: 1260.0,
    },
    Preset {
        name: "pnas-glycerol-a6",
        description: "the paper's glycerol cell with d = 10 mm (A = 6); b, G, mu mid-range",
        radius: 60e-3,
        depth: 10e-3,
        gap: 1e-3,
        modulus: 1150.0,
        viscosity: 1.0,
        density: 1260.0,
    },
    Preset {
        name: "pnas-glycerol-a8.57",
        description: "the paper's glycerol cell with d = 7 mm (A = 8.57); b, G, mu mid-range",
        radius: 60e-3,
        depth: 7e-3,
        gap: 1e-3,
        modulus: 1150.0,
        viscosity: 1.0,
        density: 1260.0,
    },
];

/// Finds a preset by name (case-insensitive).
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS
        .iter()
        .find(|p| p.name.eq_ignore_ascii_case(name.trim()))
}

/// A named material: a nominal value and, where the source gives one, a range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Material {
    pub name: &'static str,
    pub kind: Kind,
    pub nominal: f64,
    /// The range the value is known to lie in; used as the tolerance unless one is given.
    pub range: Option<(f64, f64)>,
    /// Density of a fluid (kg/m^3).
    pub density: Option<f64>,
    pub source: &'static str,
}

pub const MATERIALS: &[Material] = &[
    Material {
        name: "sylgard527",
        kind: Kind::Pressure,
        nominal: 1150.0,
        range: Some((770.0, 1720.0)),
        density: None,
        source: "Sylgard 527 PDMS gel, 1:1, cured 1 week at room temperature: the paper measured 770 <= G <= 1720 Pa; nominal is the geometric mean",
    },
    Material {
        name: "water",
        kind: Kind::Viscosity,
        nominal: 1.0e-3,
        range: Some((0.89e-3, 1.0e-3)),
        density: Some(998.0),
        source: "water, 20 to 25 C (the paper's Fig. 4 uses 1 mPa.s)",
    },
    Material {
        name: "glycerol",
        kind: Kind::Viscosity,
        nominal: 1.0,
        range: Some((0.33, 1.20)),
        density: Some(1260.0),
        source: "glycerol as measured in the paper (0.33 to 1.20 Pa.s, lowered by absorbed water; pure glycerol is 1.41 Pa.s at 20 C)",
    },
];

/// Finds a material of `kind` by name (case-insensitive; `sylgard 527` and `sylgard-527`
/// also match).
pub fn material(kind: Kind, name: &str) -> Option<&'static Material> {
    let key: String = name
        .trim()
        .chars()
        .filter(|c| !matches!(c, ' ' | '-' | '_'))
        .collect::<String>()
        .to_ascii_lowercase();
    MATERIALS.iter().find(|m| m.kind == kind && m.name == key)
}
