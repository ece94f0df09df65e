//! The schema of `data/materials.json`: a named material's nominal value, its range and
//! its source, and the reader that checks every entry.

use serde::{Deserialize, Serialize};

/// A named material: a nominal value and, where the source gives one, a range; each
/// entry carries the source of its numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// Whether the material gives a viscosity (else a shear modulus).
    pub fn is_viscosity(&self) -> bool {
        self.parameter == "viscosity"
    }
}

#[derive(Deserialize)]
struct MaterialFile {
    materials: Vec<Material>,
}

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
