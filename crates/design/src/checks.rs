//! Validity checks of a design against the assumptions behind Eq. 5: lubrication, small
//! strain and small deflection, the tabulated aspect ratios, negligible inertia, and
//! the supply type. Each check returns a warning with a stable code.

use crate::calc::{Cutoff, Design, Operating, ToleranceBand};
use crate::units::{self, Kind, UnitSystem};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// Something the user should know before trusting the number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// Stable identifier (`lubrication`, `small_strain`, ...).
    pub code: &'static str,
    pub message: String,
}

/// Thresholds: beyond these the model's assumptions are visibly strained.
pub const MAX_GAP_OVER_RADIUS: f64 = 0.01;
pub const MAX_GAP_OVER_DEPTH: f64 = 0.1;
pub const MAX_DEFLECTION_OVER_DEPTH: f64 = 0.1;
pub const MAX_REDUCED_REYNOLDS: f64 = 0.5;
/// A solved-for parameter whose `|dln Q_c/dln x|` is below this is ill-determined.
pub const MIN_SOLVED_SENSITIVITY: f64 = 0.25;

/// The checks that apply to `design` at its cutoff (and at the operating flux if given).
pub fn check(
    design: &Design,
    cut: &Cutoff,
    operating: Option<&Operating>,
    density: f64,
    s: &Surrogates,
) -> Vec<Warning> {
    let mut w = Vec::new();
    let b_over_r = design.gap / design.radius;
    if b_over_r > MAX_GAP_OVER_RADIUS {
        w.push(Warning {
            code: "lubrication",
            message: format!(
                "gap/radius b/R_o = {:.3} > {MAX_GAP_OVER_RADIUS}: the lubrication approximation needs a gap much thinner than the cell",
                b_over_r
            ),
        });
    }
    let b_over_d = design.gap / design.depth;
    if b_over_d > MAX_GAP_OVER_DEPTH {
        w.push(Warning {
            code: "small_strain",
            message: format!(
                "gap/depth b/d = {:.3} > {MAX_GAP_OVER_DEPTH}: the bulge (about b high) strains the slab by ~b/d, beyond linear elasticity; the boundary layer (~d wide) is also no longer long against b",
                b_over_d
            ),
        });
    }
    if let Some(per_f) = s.critical.central_deflection_per_flux(cut.aspect_ratio) {
        // w(0) at the cutoff, in metres: (w0/F) F_c b.
        let w0 = (per_f * cut.critical_fsi).abs() * design.gap;
        if w0 > MAX_DEFLECTION_OVER_DEPTH * design.depth {
            w.push(Warning {
                code: "small_deflection",
                message: format!(
                    "central deflection at cutoff w(0) = {} is {:.2} of the depth (> {MAX_DEFLECTION_OVER_DEPTH}): linear elasticity is strained at the centre",
                    units::format(Kind::Length, w0, UnitSystem::Engineering),
                    w0 / design.depth
                ),
            });
        }
    }
    if let Some(f) = cut.offset_factor {
        // The centred cutoff's band, against what the offset moves it by.
        let c = cut.critical_constant;
        let centred_band = (c.error - c.value / f.ratio * f.error) / c.value;
        if (f.ratio - 1.0).abs() > centred_band {
            w.push(Warning {
                code: "inlet_offset",
                message: format!(
                    "the inlet offset e/R_o = {:.3} moves Q_c by {:+.2} % (C(A, eps)/C(A, 0) = {:.5} ± {:.1e}), more than the centred surrogate's band ({:.2} %): keep the inlet position as a tolerance",
                    cut.inlet_offset_ratio,
                    100.0 * (f.ratio - 1.0),
                    f.ratio,
                    f.error,
                    100.0 * centred_band
                ),
            });
        }
        if operating.is_some() {
            w.push(Warning {
                code: "inlet_offset_operating_point",
                message: "the operating point (bulge, minimum gap, time to choke) is the centred cell's at the same Q/Q_c; `softfuse profile` solves the off-centre cell's rim bulge".into(),
            });
        }
    }
    let a = cut.aspect_ratio;
    if a < s.critical.min_aspect() {
        w.push(Warning {
            code: "deep_slab",
            message: format!(
                "A = {a:.4} lies below the table (A >= {}): the deep-slab limit C = {:.5}/A^2 is used, where Q_c = C A^2 2 pi G b^4/(12 mu R_o) no longer depends on the depth",
                s.critical.min_aspect(),
                s.critical.deep_slab_constant().value
            ),
        });
    }
    let max_tab = s.critical.max_finite_aspect();
    if a > max_tab {
        w.push(Warning {
            code: "aspect_ratio",
            message: format!(
                "A = {a:.4} lies beyond the last tabulated finite A = {max_tab}: C(A) is interpolated towards the tabulated 2D limit (A = inf); `softfuse verify` checks it"
            ),
        });
    }
    if a > crate::calc::SEARCH_ASPECT.1 {
        w.push(Warning {
            code: "unverifiable",
            message: format!(
                "A = {a:.1} exceeds the full solver's range (A <= {}): verify cannot check this design",
                crate::calc::SEARCH_ASPECT.1
            ),
        });
    }
    // Inertia over the boundary layer at the rim, at the cutoff flux (or the operating
    // flux if larger): the reduced Reynolds number rho U b^2/(mu d) with the mean rim
    // velocity U = Q/(2 pi R_o b).
    let q = operating.map_or(cut.critical_flux, |o| o.flux.max(cut.critical_flux));
    let re = density * q * design.gap
        / (2.0 * std::f64::consts::PI * design.radius * design.viscosity * design.depth);
    if re > MAX_REDUCED_REYNOLDS {
        w.push(Warning {
            code: "reynolds",
            message: format!(
                "reduced gap Reynolds number at the rim rho Q b/(2 pi R_o mu d) = {} > {MAX_REDUCED_REYNOLDS} (density {}): fluid inertia is not negligible and Eq. 5 assumes Stokes flow",
                units::significant(re, 3),
                units::format(Kind::Density, density, UnitSystem::Engineering)
            ),
        });
    }
    w.extend(compressibility(design, cut, s));
    if let Some(o) = operating
        && o.throttles
    {
        w.push(Warning {
            code: "trips",
            message: format!(
                "the operating flux is {:.3} Q_c: no open steady state exists and the cell trips to a throttled one (a nearly closed gap, a much higher inlet pressure); `softfuse simulate` with the design and --flux gives that state, `softfuse characteristic` with --flux or F6 in the TUI the time to trip",
                o.flux_ratio
            ),
        });
    } else if let Some(o) = operating
        && o.chokes
    {
        w.push(Warning {
            code: "chokes",
            message: format!(
                "the operating flux is {:.3} Q_c: no steady state exists, the cell chokes ({}; `softfuse verify --transient` checks it with full runs, `softfuse characteristic` with the design and --flux or F6 in the TUI run the whole curve)",
                o.flux_ratio,
                if o.choke_time.is_some() {
                    "its time to choke is under the operating point"
                } else {
                    "the operating point says why the surrogate gives no time to choke"
                }
            ),
        });
    }
    w
}

/// An operating flux above the rated flux (the lowest cutoff the tolerances allow, less
/// its band) but below Q_c: the nominal design holds, but within the tolerances the fuse
/// may choke at its operating point. Above Q_c the `chokes` warning says more.
pub fn above_rated(operating: Option<&Operating>, band: Option<&ToleranceBand>) -> Option<Warning> {
    let (o, b) = (operating?, band?);
    (!o.chokes && o.flux > b.rated_flux).then(|| Warning {
        code: "above_rated",
        message: format!(
            "the operating flux {} is above the rated flux {} (the lowest cutoff within the tolerances, less its band): within the tolerances the fuse may choke at its operating point",
            units::format(Kind::Flux, o.flux, UnitSystem::Engineering),
            units::format(Kind::Flux, b.rated_flux, UnitSystem::Engineering),
        ),
    })
}

/// The slab's compressibility: what assuming incompressibility hides, or what the given
/// bulk modulus does to the cutoff. Every number comes from the compressible-slab tables
/// (`data/compressibility.csv`, `data/critical_compressibility.csv`); none is a material
/// property.
pub fn compressibility(design: &Design, cut: &Cutoff, s: &Surrogates) -> Vec<Warning> {
    let table = s.compressibility;
    let a = cut.aspect_ratio;
    let (kappa_star, _) = table.critical(a);
    let pa = |v: f64| units::format(Kind::Pressure, v, UnitSystem::Engineering);
    let mut w = Vec::new();
    match (design.slab, cut.compressibility_shift) {
        (crate::calc::SlabMaterial::Incompressible, _) if a < table.aspect_range().0 => {
            w.push(Warning {
                code: "compressibility_assumed",
                message: format!(
                    "the slab is assumed incompressible (nu = 1/2); this deep cell (A = {a:.3}) is more sensitive to compressibility than the tabulated ones: the cutoff disappears below G/K = {:.2e} already at A = {} and at a smaller G/K here",
                    table.critical_rows()[0].1,
                    table.aspect_range().0
                ),
            });
        }
        (crate::calc::SlabMaterial::Incompressible, _) => {
            // d(delta)/d(kappa) near 0 from the table: the cost of the assumption.
            let per = table
                .shift(a, 1e-5)
                .map(|s| s.delta / 1e-5)
                .unwrap_or(f64::NAN);
            w.push(Warning {
                code: "compressibility_assumed",
                message: format!(
                    "incompressible slab assumed: a bulk modulus K raises Q_c by {:.2} % per 1e-4 of G/K, and there is no cutoff once G/K > {kappa_star:.2e} (G = {}: K < {}); give the slab's bulk modulus or Poisson ratio",
                    per * 1e-4 * 100.0,
                    pa(design.modulus),
                    pa(design.modulus / kappa_star)
                ),
            });
        }
        (_, Some(shift)) => {
            let band = cut.critical_constant.error / cut.critical_constant.value;
            if shift.delta > band {
                w.push(Warning {
                    code: "compressibility",
                    message: format!(
                        "compressibility G/K = {:.2e} raises Q_c by {:.3} % (± {:.3} %), beyond the surrogate band; no cutoff past G/K = {kappa_star:.2e}; above Q_c this slab does not seal but throttles in a nearly closed steady state (README: compressible slab)",
                        cut.compressibility,
                        100.0 * shift.delta,
                        100.0 * shift.error,
                    ),
                });
            }
            if cut.compressibility > 0.5 * kappa_star {
                w.push(Warning {
                    code: "near_no_cutoff",
                    message: format!(
                        "G/K = {:.2e} is {:.0} % of kappa* = {kappa_star:.2e}, where the cutoff disappears: a softer bulk response (K below {}) leaves a cell that throttles instead of choking",
                        cut.compressibility,
                        100.0 * cut.compressibility / kappa_star,
                        pa(design.modulus / kappa_star)
                    ),
                });
            }
            if shift.extrapolated_in_aspect {
                w.push(Warning {
                    code: "compressibility_aspect",
                    message: format!(
                        "A = {a:.4} lies outside the compressible table's aspect ratios {:?}: the shift of the nearest tabulated A is used",
                        table.aspect_range()
                    ),
                });
            }
        }
        _ => {}
    }
    w
}

/// Notes that always apply.
pub fn notes() -> Vec<String> {
    vec![
        "Eq. 5 is for a constant imposed flux (a syringe pump); with a pressure-driven supply the cell approaches a steady state for every pressure drop and does not choke in theory (the paper's conclusion)".into(),
        "the inlet pressure is the rigid-gap estimate 6 mu Q ln(R_o/r_in)/(pi b^3)".into(),
    ]
}
