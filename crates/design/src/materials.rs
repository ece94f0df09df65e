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

/// A named material: a nominal value and, where the source gives one, a range; read from
/// `data/materials.json`, where each entry carries the source of its numbers.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Material {
    pub name: String,
    /// `modulus` (shear modulus G, Pa) or `viscosity` (Pa s).
    #[serde(rename = "kind")]
    pub parameter: String,
    pub nominal: f64,
    /// The range the value is known to lie in; used as the tolerance unless one is given.
    pub range: Option<(f64, f64)>,
    /// Bulk modulus of a slab material (Pa), where a source gives one.
    pub bulk_modulus: Option<f64>,
    /// Density of a fluid (kg/m^3).
    pub density: Option<f64>,
    /// Where every number of the entry comes from.
    pub source: String,
}

impl Material {
    /// The kind of quantity the material gives a value of.
    pub fn kind(&self) -> Kind {
        if self.parameter == "viscosity" {
            Kind::Viscosity
        } else {
            Kind::Pressure
        }
    }
}

#[derive(serde::Deserialize)]
struct MaterialFile {
    materials: Vec<Material>,
}

/// The material data file, embedded at compile time.
pub const MATERIALS_JSON: &str = include_str!("../../../data/materials.json");

/// Parses a material data file, checking every entry (positive finite numbers, an
/// ordered range containing the nominal value, a known kind, a source).
pub fn parse_materials(text: &str) -> Result<Vec<Material>, String> {
    let file: MaterialFile =
        serde_json::from_str(text).map_err(|e| format!("data/materials.json: {e}"))?;
    for m in &file.materials {
        let bad = |why: &str| Err(format!("data/materials.json, material `{}`: {why}", m.name));
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !matches!(m.parameter.as_str(), "modulus" | "viscosity") {
            return bad("kind must be modulus or viscosity");
        }
        if !positive(m.nominal) {
            return bad("nominal must be a positive number");
        }
        if let Some((lo, hi)) = m.range
            && !(positive(lo) && positive(hi) && lo <= m.nominal && m.nominal <= hi)
        {
            return bad("range must be positive and contain the nominal value");
        }
        if m.bulk_modulus.is_some_and(|k| !positive(k)) || m.density.is_some_and(|d| !positive(d)) {
            return bad("bulk_modulus and density must be positive where given");
        }
        if m.source.trim().len() < 20 {
            return bad("every entry needs its source");
        }
    }
    Ok(file.materials)
}

/// The named materials (from [`MATERIALS_JSON`], embedded at compile time; no input
/// reaches it, and the crate's tests parse this very text, so CI fails on a bad file
/// before it can ship; it is never silently emptied).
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
        .find(|m| m.kind() == kind && key(&m.name) == wanted)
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

    #[test]
    fn bad_entries_are_refused_with_the_material_named() {
        let bad = MATERIALS_JSON.replacen("\"nominal\": 1150.0", "\"nominal\": 5000.0", 1);
        let e = parse_materials(&bad).unwrap_err();
        assert!(e.contains("sylgard527") && e.contains("range"), "{e}");
        let no_source = r#"{"materials":[{"name":"x","kind":"modulus","nominal":1.0,"range":null,"bulk_modulus":null,"density":null,"source":""}]}"#;
        assert!(parse_materials(no_source).unwrap_err().contains("source"));
    }
}
