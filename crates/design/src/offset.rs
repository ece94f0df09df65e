//! The off-centre inlet in the calculator: the factor `C(A, eps)/C(A, 0)` the
//! off-centre surrogate puts on C(A), and the checks of where the inlet port may be.

use crate::calc::{Design, SlabMaterial};
use crate::error::DesignError;
use crate::units::{self, Kind};
use softfuse_surrogate::Estimate;

/// The off-centre factor `C(A, eps)/C(A, 0)` of `design` at aspect ratio `a`
/// (`None` for the centred inlet). The off-centre table is of incompressible slabs: an
/// offset with a given bulk modulus or Poisson ratio is refused rather than combined.
pub(crate) fn factor(
    design: &Design,
    a: f64,
    s: &softfuse_surrogate::Surrogates,
) -> Result<Option<softfuse_surrogate::offcentre::OffCentreRatio>, DesignError> {
    if design.inlet_offset == 0.0 {
        return Ok(None);
    }
    if design.slab != SlabMaterial::Incompressible {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: "an off-centre inlet is tabulated for an incompressible slab only; drop --bulk-modulus/--poisson or the offset".into(),
        });
    }
    Ok(Some(s.offcentre.ratio(a, design.offset_ratio())?))
}

/// `(dln rho/dln A, dln rho/dln eps)` of the off-centre factor of `design` at `a`
/// (`(0, 0)` for the centred inlet).
pub(crate) fn log_slopes(
    design: &Design,
    a: f64,
    s: &softfuse_surrogate::Surrogates,
) -> Result<(f64, f64), DesignError> {
    if design.inlet_offset == 0.0 || design.slab != SlabMaterial::Incompressible {
        return Ok((0.0, 0.0));
    }
    Ok(s.offcentre.log_slopes(a, design.offset_ratio())?)
}

/// `C = C(A) rho`: the band carries both (`rho`'s band to the table's share).
pub(crate) fn estimate(
    c: Estimate,
    factor: Option<softfuse_surrogate::offcentre::OffCentreRatio>,
) -> Estimate {
    match factor {
        None => c,
        Some(f) => {
            let table_error = c.table_error * f.ratio + c.value * f.error;
            let fit_error = c.fit_error * f.ratio;
            Estimate {
                value: c.value * f.ratio,
                error: fit_error + table_error,
                fit_error,
                table_error,
            }
        }
    }
}

/// The inlet port (radius `inlet`) of an off-centre design must lie inside the cell.
pub(crate) fn check_port(design: &Design, inlet: f64) -> Result<(), DesignError> {
    if design.inlet_offset > 0.0 && design.inlet_offset + inlet >= design.radius {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: format!(
                "{} puts the inlet port (radius {}) outside the cell: the offset must be below R_o - r_in = {}",
                units::format(
                    Kind::Length,
                    design.inlet_offset,
                    units::UnitSystem::Engineering
                ),
                units::format(Kind::Length, inlet, units::UnitSystem::Engineering),
                units::format(
                    Kind::Length,
                    design.radius - inlet,
                    units::UnitSystem::Engineering
                )
            ),
        });
    }
    Ok(())
}

/// The range of distances from the centre an inlet-offset tolerance `tolerance` allows
/// around the design's offset (on either side of the centre: C is even in the offset),
/// checked against the cell.
pub(crate) fn tolerance_range(
    design: &Design,
    tolerance: Option<f64>,
    inlet: f64,
) -> Result<Option<(f64, f64)>, DesignError> {
    let Some(t) = tolerance else {
        return Ok(None);
    };
    let e = design.inlet_offset;
    let (near, far) = ((e - t).max(0.0), e + t);
    if far + inlet >= design.radius {
        return Err(DesignError::Conflict {
            field: "tol",
            reason: format!(
                "the inlet-offset tolerance reaches {} from the centre, beyond R_o - r_in = {}",
                units::format(Kind::Length, far, units::UnitSystem::Engineering),
                units::format(
                    Kind::Length,
                    design.radius - inlet,
                    units::UnitSystem::Engineering
                )
            ),
        });
    }
    Ok(Some((near, far)))
}
