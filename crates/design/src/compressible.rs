//! The compressible slab's part of Eq. 5: the shift of `C` by `kappa = G/K` from the
//! compressibility surrogate, `C(A, kappa)` with its band, and the shift's own slopes in
//! A and in `kappa` (for the sensitivities).

use crate::calc::{Design, SlabMaterial};
use crate::error::DesignError;
use softfuse_surrogate::{Estimate, Surrogates};

/// `dln(1 + delta)/dln A` at fixed `kappa` and `dln(1 + delta)/dln kappa` of the design's
/// compressibility shift, by central differences of the surrogate (one-sided at its
/// edges); `(0, 0)` for an incompressible slab.
pub(crate) fn shift_log_slopes(design: &Design, a: f64, s: &Surrogates) -> (f64, f64) {
    if matches!(design.slab, SlabMaterial::Incompressible) {
        return (0.0, 0.0);
    }
    let kappa = design.compressibility();
    let ln_shift = |a: f64, k: f64| {
        s.compressibility
            .shift(a, k)
            .ok()
            .map(|x| (1.0 + x.delta).ln())
    };
    // A step of 1e-3 in the logarithm: the interpolant is piecewise smooth on far
    // coarser nodes.
    let h = 1e-3_f64;
    let slope = |f: &dyn Fn(f64) -> Option<f64>| -> f64 {
        let (up, down, here) = (f(h.exp()), f((-h).exp()), f(1.0));
        match (down, here, up) {
            (Some(d), _, Some(u)) => (u - d) / (2.0 * h),
            (None, Some(c), Some(u)) => (u - c) / h,
            (Some(d), Some(c), None) => (c - d) / h,
            _ => 0.0,
        }
    };
    (
        slope(&|x| ln_shift(a * x, kappa)),
        slope(&|x| ln_shift(a, kappa * x)),
    )
}

pub(crate) fn compressibility_shift(
    design: &Design,
    a: f64,
    s: &Surrogates,
) -> Result<Option<softfuse_surrogate::compressibility::Shift>, DesignError> {
    Ok(match design.slab {
        SlabMaterial::Incompressible => None,
        _ => Some(s.compressibility.shift(a, design.compressibility())?),
    })
}

/// `C(A, kappa)` with its band: the surrogate's `C0(A)` at `a`, shifted by the slab
/// compressibility `kappa = G/K` when given (`None`: incompressible assumed, no shift).
/// What [`cutoff`] uses; exposed for callers that have an aspect ratio but no design.
pub fn critical_constant(
    a: f64,
    compressibility: Option<f64>,
    s: &Surrogates,
) -> Result<Estimate, DesignError> {
    let shift = match compressibility {
        None => None,
        Some(kappa) => Some(s.compressibility.shift(a, kappa)?),
    };
    Ok(shifted_estimate(s.critical.critical_constant(a)?, shift))
}

/// `C = C0 (1 + delta)`: the band carries both C0's and delta's.
pub(crate) fn shifted_estimate(
    c0: Estimate,
    shift: Option<softfuse_surrogate::compressibility::Shift>,
) -> Estimate {
    match shift {
        None => c0,
        Some(sh) => {
            let table_error = c0.table_error * (1.0 + sh.delta) + c0.value * sh.error;
            let fit_error = c0.fit_error * (1.0 + sh.delta);
            Estimate {
                value: c0.value * (1.0 + sh.delta),
                error: fit_error + table_error,
                fit_error,
                table_error,
            }
        }
    }
}

/// `C(A, kappa)` of `design` at aspect ratio `a` without the band.
pub(crate) fn shifted_constant(
    design: &Design,
    a: f64,
    s: &Surrogates,
) -> Result<f64, DesignError> {
    let c0 = s.critical.critical_constant_value(a);
    let shifted = match compressibility_shift(design, a, s)? {
        None => c0,
        Some(sh) => c0 * (1.0 + sh.delta),
    };
    Ok(shifted * crate::offset::factor(design, a, s)?.map_or(1.0, |f| f.ratio))
}
