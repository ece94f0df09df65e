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

impl Preset {
    /// The preset as a design: its five inputs, an incompressible slab and the inlet at
    /// the centre.
    pub fn design(&self) -> crate::calc::Design {
        crate::calc::Design {
            radius: self.radius,
            depth: self.depth,
            gap: self.gap,
            modulus: self.modulus,
            viscosity: self.viscosity,
            slab: Default::default(),
            inlet_offset: 0.0,
        }
    }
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

pub use softfuse_data::files::MATERIALS_JSON;
pub use softfuse_data::materials::{Material, parse_materials};

/// The kind of quantity a material gives a value of.
pub fn kind_of(m: &Material) -> Kind {
    if m.is_viscosity() {
        Kind::Viscosity
    } else {
        Kind::Pressure
    }
}

/// The named materials (from [`MATERIALS_JSON`], embedded at compile time; no input
/// reaches it, and softfuse-data's build script checks this very text, so a bad file
/// fails the build; it is never silently emptied).
pub fn materials() -> &'static [Material] {
    static M: std::sync::OnceLock<Vec<Material>> = std::sync::OnceLock::new();
    M.get_or_init(|| {
        parse_materials(MATERIALS_JSON).unwrap_or_else(|e| panic!("embedded material file: {e}"))
    })
}

/// Finds a material of `kind` by name (case-insensitive; `sylgard 527` and `sylgard-527`
/// also match).
pub fn material(kind: Kind, name: &str) -> Option<&'static Material> {
    let key = |s: &str| -> String {
        s.trim()
            .chars()
            .filter(|c| !matches!(c, ' ' | '-' | '_'))
            .collect::<String>()
            .to_ascii_lowercase()
    };
    let wanted = key(name);
    materials()
        .iter()
        .find(|m| kind_of(m) == kind && key(&m.name) == wanted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_material_file_is_valid_and_every_entry_has_its_source() {
        let all = parse_materials(MATERIALS_JSON).unwrap();
        assert!(all.len() >= 6);
        for m in &all {
            assert!(
                m.source.contains("(") && m.source.contains("20"),
                "{}: {}",
                m.name,
                m.source
            );
        }
        assert_eq!(materials().len(), all.len());
        let g = material(Kind::Pressure, "Sylgard 184").unwrap();
        assert_eq!(g.range, Some((440e3, 990e3)));
        assert!(material(Kind::Viscosity, "sylgard184").is_none());
        assert!(material(Kind::Pressure, "sylgard-527").is_some());
    }
}
