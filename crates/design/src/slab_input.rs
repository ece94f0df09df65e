//! The slab's elastic inputs as typed: its bulk response (a bulk modulus or a Poisson
//! ratio, from a form's one field or the CLI's two flags) and a Young's modulus converted
//! to the shear modulus with the slab's Poisson ratio.

use crate::error::DesignError;
use crate::units::{self, Kind};

/// Parses the slab's bulk response as typed: empty (incompressible assumed), a bulk
/// modulus with units (`2GPa`), or a Poisson ratio (`nu=0.4999`, `poisson=0.4999`).
pub fn parse_slab(text: &str) -> Result<crate::calc::SlabMaterial, DesignError> {
    use crate::calc::SlabMaterial;
    let t = text.trim();
    if t.is_empty() {
        return Ok(SlabMaterial::Incompressible);
    }
    let lower = t.to_ascii_lowercase();
    if let Some(v) = lower
        .strip_prefix("nu=")
        .or_else(|| lower.strip_prefix("poisson="))
    {
        return v
            .trim()
            .parse::<f64>()
            .map(SlabMaterial::Poisson)
            .map_err(|_| DesignError::Input {
                field: "poisson",
                given: units::clip(t),
                reason: "expected a Poisson ratio in [0.4516, 0.5], e.g. nu=0.4999".into(),
            });
    }
    units::parse("bulk-modulus", Kind::Pressure, t).map(SlabMaterial::BulkModulus)
}

/// The slab's bulk response from the CLI's two flags (`--bulk-modulus` with units,
/// `--poisson` a bare number; at most one; neither: incompressible assumed).
pub fn parse_slab_flags(
    bulk_modulus: Option<&str>,
    poisson: Option<&str>,
) -> Result<crate::calc::SlabMaterial, DesignError> {
    use crate::calc::SlabMaterial;
    match (bulk_modulus, poisson) {
        (Some(_), Some(_)) => Err(DesignError::Conflict {
            field: "poisson",
            reason: "give the slab's compressibility once: --bulk-modulus or --poisson".into(),
        }),
        (Some(k), None) => {
            units::parse("bulk-modulus", Kind::Pressure, k).map(SlabMaterial::BulkModulus)
        }
        (None, Some(nu)) => parse_slab(&format!("nu={nu}")),
        (None, None) => Ok(SlabMaterial::Incompressible),
    }
}

/// The shear modulus `G = E/(2(1 + nu))` of a slab with Young's modulus `e` (Pa), and the
/// Poisson ratio used: the slab's (`nu` given, or from `K`: `G = 3 K E/(9 K - E)`), 0.5
/// for an incompressible one (`G = E/3`).
pub fn shear_from_youngs(
    e: f64,
    slab: crate::calc::SlabMaterial,
) -> Result<(f64, f64), DesignError> {
    use crate::calc::SlabMaterial;
    Ok(match slab {
        SlabMaterial::Incompressible => (e / 3.0, 0.5),
        SlabMaterial::Poisson(nu) => (e / (2.0 * (1.0 + nu)), nu),
        SlabMaterial::BulkModulus(k) => {
            // nu = (3K - E)/(6K) must lie in [0, 0.5]: E at most 3K.
            if !(e > 0.0 && e <= 3.0 * k) {
                return Err(DesignError::Input {
                    field: "modulus",
                    given: format!("E={e}Pa"),
                    reason: format!(
                        "a Young's modulus above 3K = {} gives a negative Poisson ratio",
                        units::format(Kind::Pressure, 3.0 * k, units::UnitSystem::Engineering)
                    ),
                });
            }
            (3.0 * k * e / (9.0 * k - e), (3.0 * k - e) / (6.0 * k))
        }
    })
}
