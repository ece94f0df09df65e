//! Eq. 5 of the paper and everything derived from it: the cutoff flux of a design, the
//! operating point at a flux, back-solves for any one parameter, sensitivities and the
//! worst-case tolerance band. SI throughout.
//!
//! ```text
//! Q_c = C(A) Q_c*,   Q_c* = 2 pi G b^4 R_o / (12 mu d^2),   A = R_o / d
//! ```

use crate::error::DesignError;
use crate::units::{self, Kind, UnitSystem};
use serde::Serialize;
/// The solver's slab material (its compressibility), what [`SlabMaterial::to_solver`] gives.
pub use softfuse_solver::Slab;
use softfuse_surrogate::{Estimate, Surrogates};
use std::f64::consts::PI;

pub use crate::choke_time::{ChokeTimeAt, choke_time, time_current_curve};

/// A design parameter of Eq. 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// Slab radius `R_o`.
    Radius,
    /// Slab depth `d`.
    Depth,
    /// Gap `b` between slab and roof.
    Gap,
    /// Shear modulus `G` of the slab.
    Modulus,
    /// Fluid viscosity `mu`.
    Viscosity,
}

impl Param {
    pub const ALL: [Param; 5] = [
        Param::Radius,
        Param::Depth,
        Param::Gap,
        Param::Modulus,
        Param::Viscosity,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Param::Radius => "radius",
            Param::Depth => "depth",
            Param::Gap => "gap",
            Param::Modulus => "modulus",
            Param::Viscosity => "viscosity",
        }
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Param::Radius => "R_o",
            Param::Depth => "d",
            Param::Gap => "b",
            Param::Modulus => "G",
            Param::Viscosity => "mu",
        }
    }

    pub fn kind(self) -> Kind {
        match self {
            Param::Radius | Param::Depth | Param::Gap => Kind::Length,
            Param::Modulus => Kind::Pressure,
            Param::Viscosity => Kind::Viscosity,
        }
    }

    pub fn parse(name: &str) -> Option<Param> {
        let n = name.trim().to_ascii_lowercase();
        Param::ALL
            .into_iter()
            .find(|p| p.name() == n || p.symbol().eq_ignore_ascii_case(&n))
    }
}

/// How compressible the slab is: not given (incompressible assumed, as in the paper),
/// or its bulk modulus or Poisson ratio.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(rename_all = "snake_case", tag = "given", content = "value")]
pub enum SlabMaterial {
    /// Not given: incompressible (`nu = 1/2`) assumed.
    #[default]
    Incompressible,
    /// Bulk modulus `K` (Pa); `kappa = G/K` follows the shear modulus.
    BulkModulus(f64),
    /// Poisson ratio `nu`; `kappa = 3 (1 - 2 nu)/(2 (1 + nu))`, whatever `G`.
    Poisson(f64),
}

impl SlabMaterial {
    /// The compressibility `kappa = G/K` for shear modulus `modulus` (unchecked; see
    /// [`SlabMaterial::to_solver`]).
    pub fn compressibility(&self, modulus: f64) -> f64 {
        match *self {
            SlabMaterial::Incompressible => 0.0,
            SlabMaterial::BulkModulus(k) => modulus / k,
            SlabMaterial::Poisson(nu) => softfuse_solver::material::compressibility_of_poisson(nu),
        }
    }

    /// The solver's slab for shear modulus `modulus`: the one way a design's bulk response
    /// reaches the solver (radial and channel alike), refused in the design's terms (the
    /// field given, the range it must lie in) when `G/K` is outside the solver's range.
    pub fn to_solver(&self, modulus: f64) -> Result<Slab, DesignError> {
        let kappa = self.compressibility(modulus);
        let max = softfuse_solver::material::MAX_COMPRESSIBILITY;
        match *self {
            SlabMaterial::BulkModulus(k) if !(k.is_finite() && kappa <= max) => {
                return Err(DesignError::Input {
                    field: "bulk-modulus",
                    given: units::format(Kind::Pressure, k, UnitSystem::Engineering),
                    reason: format!(
                        "must be at least {max_inv} times the shear modulus ({}), i.e. G/K <= {max}",
                        units::format(
                            Kind::Pressure,
                            modulus * (1.0 / max),
                            UnitSystem::Engineering
                        ),
                        max_inv = 1.0 / max
                    ),
                });
            }
            SlabMaterial::Poisson(nu) if !(nu.is_finite() && nu <= 0.5 && kappa <= max) => {
                return Err(DesignError::Input {
                    field: "poisson",
                    given: format!("{nu}"),
                    reason: format!(
                        "must lie in [{:.4}, 0.5] (G/K <= {max}; 0.5 = incompressible)",
                        softfuse_solver::material::min_poisson()
                    ),
                });
            }
            _ => {}
        }
        Ok(Slab::compressible(kappa)?)
    }
}

/// The five inputs of Eq. 5, in SI, and the slab's compressibility.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Design {
    /// `R_o` (m).
    pub radius: f64,
    /// `d` (m).
    pub depth: f64,
    /// `b` (m).
    pub gap: f64,
    /// `G` (Pa).
    pub modulus: f64,
    /// `mu` (Pa s).
    pub viscosity: f64,
    /// Bulk modulus or Poisson ratio of the slab, if given.
    pub slab: SlabMaterial,
    /// Distance `e` of the inlet from the centre (m); 0: the centred cell of Eq. 5.
    pub inlet_offset: f64,
}

impl Design {
    /// `eps = e/R_o`, the inlet offset over the radius.
    pub fn offset_ratio(&self) -> f64 {
        self.inlet_offset / self.radius
    }

    /// `kappa = G/K` of the slab (0 when incompressibility is assumed).
    pub fn compressibility(&self) -> f64 {
        self.slab.compressibility(self.modulus)
    }

    pub fn get(&self, p: Param) -> f64 {
        match p {
            Param::Radius => self.radius,
            Param::Depth => self.depth,
            Param::Gap => self.gap,
            Param::Modulus => self.modulus,
            Param::Viscosity => self.viscosity,
        }
    }

    pub fn set(&mut self, p: Param, v: f64) {
        match p {
            Param::Radius => self.radius = v,
            Param::Depth => self.depth = v,
            Param::Gap => self.gap = v,
            Param::Modulus => self.modulus = v,
            Param::Viscosity => self.viscosity = v,
        }
    }

    pub fn with(mut self, p: Param, v: f64) -> Self {
        self.set(p, v);
        self
    }

    /// `A = R_o/d`.
    pub fn aspect_ratio(&self) -> f64 {
        self.radius / self.depth
    }

    /// `Q_c* = 2 pi G b^4 R_o / (12 mu d^2)` (m^3/s).
    pub fn flux_scale(&self) -> f64 {
        2.0 * PI * self.modulus * self.gap.powi(4) * self.radius
            / (12.0 * self.viscosity * self.depth * self.depth)
    }

    /// The FSI parameter `F = 12 mu Q d / (2 pi G b^4)` at flux `q`.
    pub fn fsi_parameter(&self, q: f64) -> f64 {
        12.0 * self.viscosity * q * self.depth / (2.0 * PI * self.modulus * self.gap.powi(4))
    }

    /// Time unit of the solver `t* = 12 mu d^3/(G b^3)` (s).
    pub fn time_scale(&self) -> f64 {
        12.0 * self.viscosity * self.depth.powi(3) / (self.modulus * self.gap.powi(3))
    }

    /// Every value positive and finite.
    pub fn validate(&self) -> Result<(), DesignError> {
        for p in Param::ALL {
            let v = self.get(p);
            if !(v.is_finite() && v > 0.0) {
                return Err(DesignError::Input {
                    field: p.name(),
                    given: format!("{v}"),
                    reason: "must be a finite value greater than zero".into(),
                });
            }
        }
        if !(self.inlet_offset.is_finite() && self.inlet_offset >= 0.0) {
            return Err(DesignError::Input {
                field: "inlet-offset",
                given: format!("{}", self.inlet_offset),
                reason: "must be a finite distance >= 0 of the inlet from the centre".into(),
            });
        }
        self.slab.to_solver(self.modulus)?;
        Ok(())
    }
}

/// The cutoff of a design: Eq. 5 evaluated with the surrogate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cutoff {
    /// `A = R_o/d`.
    pub aspect_ratio: f64,
    /// `C(A)` with its band.
    pub critical_constant: Estimate,
    /// `Q_c*` (m^3/s).
    pub flux_scale: f64,
    /// `Q_c = C(A) Q_c*` (m^3/s).
    pub critical_flux: f64,
    /// Band of `Q_c` from the surrogate's band of `C` (m^3/s).
    pub critical_flux_error: f64,
    /// `dln C/dln A` (with an inlet offset, of `C(A) C(A, eps)/C(A, 0)` at fixed `eps`).
    pub log_slope: f64,
    /// `dln C/dln eps` at fixed A (0 centred); the radius's sensitivity carries minus it.
    pub offset_log_slope: f64,
    /// `dln C/dln G` through the slab: for a slab given by its bulk modulus `K`,
    /// `kappa = G/K` moves with `G` (0 for an incompressible slab or a Poisson ratio).
    pub modulus_log_slope: f64,
    /// The critical FSI parameter `F_c = C A`.
    pub critical_fsi: f64,
    /// Compressibility `kappa = G/K` used (0: incompressible).
    pub compressibility: f64,
    /// The shift of `C` by compressibility, `C = C(A, 0) (1 + delta)` (None: incompressible).
    pub compressibility_shift: Option<softfuse_surrogate::compressibility::Shift>,
    /// `eps = e/R_o` of the inlet (0: centred).
    pub inlet_offset_ratio: f64,
    /// The off-centre factor `C(A, eps)/C(A, 0)` with its band, folded into
    /// `critical_constant` (None for the centred inlet).
    pub offset_factor: Option<softfuse_surrogate::offcentre::OffCentreRatio>,
}

pub use crate::compressible::critical_constant;
use crate::compressible::{
    compressibility_shift, shift_log_slopes, shifted_constant, shifted_estimate,
};

/// Q_c of a design (the design must be valid).
pub fn cutoff(design: &Design, s: &Surrogates) -> Result<Cutoff, DesignError> {
    design.validate()?;
    let a = design.aspect_ratio();
    let shift = compressibility_shift(design, a, s)?;
    let offset = crate::offset::factor(design, a, s)?;
    let c = crate::offset::estimate(
        shifted_estimate(s.critical.critical_constant(a)?, shift),
        offset,
    );
    let q_star = design.flux_scale();
    let (offset_a, offset_eps) = crate::offset::log_slopes(design, a, s)?;
    let (shift_a, shift_kappa) = shift_log_slopes(design, a, s);
    Ok(Cutoff {
        aspect_ratio: a,
        critical_constant: c,
        flux_scale: q_star,
        critical_flux: c.value * q_star,
        critical_flux_error: c.error * q_star,
        log_slope: s.critical.log_slope(a)? + offset_a + shift_a,
        offset_log_slope: offset_eps,
        modulus_log_slope: match design.slab {
            SlabMaterial::BulkModulus(_) => shift_kappa,
            _ => 0.0,
        },
        critical_fsi: c.value * a,
        compressibility: design.compressibility(),
        compressibility_shift: shift,
        inlet_offset_ratio: design.offset_ratio(),
        offset_factor: offset,
    })
}

/// `dln Q_c/dln x` for each parameter (docs/calculator.md; `eps = e/R_o` moves with R_o).
pub fn sensitivities(cut: &Cutoff) -> Vec<(Param, f64)> {
    let s = cut.log_slope;
    vec![
        (Param::Radius, 1.0 + s - cut.offset_log_slope),
        (Param::Depth, -2.0 - s),
        (Param::Gap, 4.0),
        (Param::Modulus, 1.0 + cut.modulus_log_slope),
        (Param::Viscosity, -1.0),
    ]
}

/// The steady state at an operating flux.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Operating {
    /// Operating flux `Q` (m^3/s).
    pub flux: f64,
    /// FSI parameter `F`.
    pub fsi_parameter: f64,
    /// `Lambda = Q/Q_c*`.
    pub rim_flux: f64,
    /// `Q/Q_c`.
    pub flux_ratio: f64,
    /// Whether the cell chokes (`Q > Q_c`: no steady state).
    pub chokes: bool,
    /// Above the cutoff with a compressible slab (`0 < G/K < kappa*`): the cell trips to a
    /// throttled steady state, a nearly closed gap that still passes the whole flux.
    pub throttles: bool,
    /// Bulge height (m) and minimum gap (m) on the stable branch, when it exists.
    pub bulge_height: Option<f64>,
    pub min_gap: Option<f64>,
    /// Band of the minimum gap (m).
    pub min_gap_error: Option<f64>,
    /// Pressure drop from the inlet port to the rim in the undeformed (rigid) gap,
    /// `6 mu Q ln(R_o/r_in)/(pi b^3)` (Pa). An estimate: the deformed gap is wider near
    /// the centre (lower) and narrower near the rim (higher).
    pub inlet_pressure_rigid: f64,
    pub inlet_radius: f64,
    /// Above the cutoff: the time to choke from the time-current surrogate (s).
    pub choke_time: Option<ChokeTimeAt>,
    /// Above the cutoff, why there is no time to choke (outside the table, or a
    /// compressible slab, which may throttle instead of choking).
    pub choke_time_note: Option<String>,
    /// Above the cutoff with a compressible slab: its trip (trip surrogate), or why none.
    pub trip: Option<crate::trip::TripAt>,
    pub trip_note: Option<String>,
}

impl Operating {
    /// `(Q/Q_c, t_choke (s))` above the cutoff, when the surrogate gives a time to choke:
    /// the operating point of a time-current curve.
    pub fn choke_point(&self) -> Option<(f64, f64)> {
        self.choke_time.map(|t| (self.flux_ratio, t.seconds))
    }
}

/// The operating point at flux `q` with an inlet port of radius `inlet_radius`.
pub fn operating_point(
    design: &Design,
    cut: &Cutoff,
    q: f64,
    inlet_radius: f64,
    s: &Surrogates,
) -> Result<Operating, DesignError> {
    if !(inlet_radius.is_finite() && inlet_radius > 0.0 && inlet_radius < design.radius) {
        return Err(DesignError::Conflict {
            field: "inlet-radius",
            reason: format!(
                "{} must be greater than zero and smaller than the radius ({})",
                units::format(Kind::Length, inlet_radius, UnitSystem::Engineering),
                units::format(Kind::Length, design.radius, UnitSystem::Engineering)
            ),
        });
    }
    let ratio = q / cut.critical_flux;
    let chokes = ratio > 1.0;
    let (bulge, gap, err) = if chokes {
        (None, None, None)
    } else {
        let p = s.critical.operating_point(cut.aspect_ratio, ratio)?;
        (
            Some(p.bulge_height * design.gap),
            Some(p.min_gap * design.gap),
            Some(p.error * design.gap),
        )
    };
    let (choke_time, choke_time_note) = if chokes {
        match choke_time(design, cut, ratio, s) {
            Ok(t) => (Some(t), None),
            Err(note) => (None, Some(note)),
        }
    } else {
        (None, None)
    };
    let throttles = chokes && design.compressibility() > 0.0;
    let (trip, trip_note) = if throttles {
        match crate::trip::trip_at(design, cut, q, inlet_radius, s) {
            Ok(t) => (Some(t), None),
            Err(note) => (None, Some(note)),
        }
    } else {
        (None, None)
    };
    Ok(Operating {
        choke_time,
        choke_time_note,
        trip,
        trip_note,
        flux: q,
        fsi_parameter: design.fsi_parameter(q),
        rim_flux: q / cut.flux_scale,
        flux_ratio: ratio,
        chokes,
        throttles,
        bulge_height: bulge,
        min_gap: gap,
        min_gap_error: err,
        inlet_pressure_rigid: 6.0 * design.viscosity * q * (design.radius / inlet_radius).ln()
            / (PI * design.gap.powi(3)),
        inlet_radius,
    })
}

/// Range of aspect ratios back-solves search: down to deep slabs (below the table the
/// deep-slab limit `C = K/A^2` holds, and `Q_c` no longer depends on the depth), up to the
/// solver's limit, so every answer can be verified.
pub const SEARCH_ASPECT: (f64, f64) = (0.01, softfuse_solver::mesh::ASPECT_RATIO_RANGE.1);

/// How a back-solve over [`SEARCH_ASPECT`] found its root, as a report says it (its
/// bounds written out; a test holds them to the constant).
const BRACKETED_SEARCH: &str =
    "bracketed root of ln Q_c(A) = ln target over A from 0.01 to 1000, bisection";

/// A back-solved parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sizing {
    pub parameter: Param,
    /// The value that gives the target (SI).
    pub value: f64,
    /// Other values that also give the target (Q_c is not monotone in R_o).
    pub alternatives: Vec<f64>,
    pub target: f64,
    /// The completed design.
    pub design: Design,
    /// How it was found.
    pub method: &'static str,
}

fn flux_text(q: f64) -> String {
    units::format(Kind::Flux, q, UnitSystem::Engineering)
}

/// The shift of `C` by the slab's compressibility at aspect ratio `a`, `C = C(A, 0)
/// (1 + delta)`; `None` when incompressibility is assumed (nothing given).
/// Solves for `p` so that `Q_c = target`, the other four parameters taken from `base`
/// (its value of `p` is ignored).
pub fn size(base: &Design, p: Param, target: f64, s: &Surrogates) -> Result<Sizing, DesignError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(DesignError::Input {
            field: "target",
            given: format!("{target}"),
            reason: "must be a flux greater than zero".into(),
        });
    }
    // Any valid placeholder for p leaves validate() checking exactly the other four.
    base.with(p, 1.0).validate()?;
    match p {
        Param::Gap | Param::Modulus | Param::Viscosity => {
            // A does not involve p: Eq. 5 inverts in closed form, Q_c ~ p^n. With a given
            // bulk modulus, kappa = G/K moves with the modulus, so C(A, kappa) is updated
            // by fixed-point iteration (the shift is a few per cent at most: it converges
            // in a handful of steps); otherwise one step is exact.
            let a = base.radius / base.depth;
            let n = match p {
                Param::Gap => 4.0,
                Param::Modulus => 1.0,
                _ => -1.0,
            };
            let unit_scale = base.with(p, 1.0).flux_scale();
            let mut value = 1.0;
            let mut design = base.with(p, value);
            for _ in 0..50 {
                let q1 = shifted_constant(&design, a, s)? * unit_scale;
                let next = (target / q1).powf(1.0 / n);
                let done = (next - value).abs() <= 1e-14 * next;
                value = next;
                design = base.with(p, value);
                if done {
                    break;
                }
            }
            // The solved value must itself be computable: the user typed only the other
            // four, so an overflow or underflow is said as what the target would need.
            let (lo, hi) = p.kind().computable_range();
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(DesignError::NoSolution {
                    field: p.name(),
                    target: units::format(Kind::Flux, target, UnitSystem::Engineering),
                    reason: format!(
                        "it would need {} = {value:.3e} {}, outside the range softfuse computes with ({lo:e} to {hi:e} {}); change the other inputs",
                        p.name(),
                        p.kind().si_unit(),
                        p.kind().si_unit()
                    ),
                });
            }
            design.validate()?;
            Ok(Sizing {
                parameter: p,
                value,
                alternatives: vec![],
                target,
                design,
                method: "closed form (A does not change)",
            })
        }
        Param::Radius | Param::Depth => size_through_aspect(base, p, target, s),
    }
}

/// Radius or depth: A changes with them, so `ln Q_c(A) - ln target` is scanned on a
/// logarithmic grid of A for sign changes, each refined by bisection.
fn size_through_aspect(
    base: &Design,
    p: Param,
    target: f64,
    s: &Surrogates,
) -> Result<Sizing, DesignError> {
    let (a_lo, a_hi) = SEARCH_ASPECT;
    // The design at aspect ratio A with the other length held.
    let at = |a: f64| -> Design {
        match p {
            Param::Radius => base.with(Param::Radius, a * base.depth),
            _ => base.with(Param::Depth, base.radius / a),
        }
    };
    // NaN where the design has no cutoff at this A (compressible slab beyond kappa*).
    let g = |a: f64| -> f64 {
        let d = at(a);
        let c = shifted_constant(&d, a, s).unwrap_or(f64::NAN);
        (c * d.flux_scale()).ln() - target.ln()
    };
    const N: usize = 600;
    let grid: Vec<f64> = (0..=N)
        .map(|k| (a_lo.ln() + (a_hi / a_lo).ln() * k as f64 / N as f64).exp())
        .collect();
    let values: Vec<f64> = grid.iter().map(|&a| g(a)).collect();
    let mut roots = Vec::new();
    for k in 0..N {
        let (g0, g1) = (values[k], values[k + 1]);
        if g0 == 0.0 {
            roots.push(grid[k]);
            continue;
        }
        if g0.is_finite() && g1.is_finite() && g0.signum() != g1.signum() && g1 != 0.0 {
            let (mut lo, mut hi, mut glo) = (grid[k].ln(), grid[k + 1].ln(), g0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                let gm = g(mid.exp());
                if gm == 0.0 {
                    lo = mid;
                    hi = mid;
                    break;
                }
                if gm.signum() == glo.signum() {
                    lo = mid;
                    glo = gm;
                } else {
                    hi = mid;
                }
                if hi - lo < 1e-15 {
                    break;
                }
            }
            roots.push((0.5 * (lo + hi)).exp());
        }
    }
    if let Some(&last) = values.last()
        && last == 0.0
    {
        roots.push(a_hi);
    }
    if roots.is_empty() {
        // The nearest reachable Q_c in the search range.
        let (k_min, _) = values
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |b, (i, v)| {
                if v.abs() < b.1 { (i, v.abs()) } else { b }
            });
        let nearest = at(grid[k_min]);
        let q_near = s.critical.critical_constant_value(grid[k_min]) * nearest.flux_scale();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        return Err(DesignError::NoSolution {
            field: p.name(),
            target: flux_text(target),
            reason: format!(
                "with A = R_o/d in [{a_lo}, {a_hi}] the other inputs give Q_c from {} to {}; nearest reachable: {} = {} (A = {:.4}) with Q_c = {}",
                flux_text(target * lo.exp()),
                flux_text(target * hi.exp()),
                p.name(),
                units::format(Kind::Length, nearest.get(p), UnitSystem::Engineering),
                grid[k_min],
                flux_text(q_near)
            ),
        });
    }
    // The primary answer: the largest A (for the radius, the branch where Q_c grows with
    // R_o, as in the paper's cells; for the depth, the thinnest slab).
    roots.sort_by(f64::total_cmp);
    let primary = *roots.last().unwrap_or(&a_hi);
    let design = at(primary);
    let alternatives = roots[..roots.len() - 1]
        .iter()
        .map(|&a| at(a).get(p))
        .collect();
    Ok(Sizing {
        parameter: p,
        value: design.get(p),
        alternatives,
        target,
        design,
        method: BRACKETED_SEARCH,
    })
}

pub use crate::tolerance::{
    SlabTolerance, Tolerance, ToleranceBand, ToleranceSpec, parse_slab_tolerance, parse_tolerance,
    slab_range, tolerance_band, tolerance_band_with_slab,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_says_its_own_bounds() {
        let bounds = format!("from {} to {}", SEARCH_ASPECT.0, SEARCH_ASPECT.1);
        assert!(BRACKETED_SEARCH.contains(&bounds), "{BRACKETED_SEARCH}");
        assert!(!BRACKETED_SEARCH.contains("::"), "no internal name");
    }
}
