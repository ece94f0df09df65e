//! The `DesignReport`: the one JSON schema of a design's result (what `softfuse --json`
//! prints and the TUI exports), and how it is built from an evaluated query.

use crate::calc::{self, Cutoff, Design, Operating, Param, Sizing, ToleranceBand};
use crate::checks::{self, Warning};
use crate::query::{Query, Source};
use crate::units::Kind;
use crate::verify::{TransientCheck, Verification};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// A value with its unit, as reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Valued {
    pub value: f64,
    pub unit: &'static str,
}

fn si(kind: Kind, value: f64) -> Valued {
    Valued {
        value,
        unit: kind.si_unit(),
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputReport {
    pub value: f64,
    pub unit: &'static str,
    pub source: Source,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<&'static str>,
    /// A fluid by composition and temperature, described with its sources.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fluid: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inputs {
    pub radius: InputReport,
    pub depth: InputReport,
    pub gap: InputReport,
    pub modulus: InputReport,
    pub viscosity: InputReport,
    pub density: Valued,
    pub inlet_radius: Valued,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<&'static str>,
}

impl Inputs {
    /// The five design inputs with their parameters, in the order of [`Param::ALL`]'s
    /// display (radius, depth, gap, modulus, viscosity).
    pub fn by_param(&self) -> [(Param, &InputReport); 5] {
        [
            (Param::Radius, &self.radius),
            (Param::Depth, &self.depth),
            (Param::Gap, &self.gap),
            (Param::Modulus, &self.modulus),
            (Param::Viscosity, &self.viscosity),
        ]
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolvedReport {
    pub parameter: Param,
    pub value: f64,
    pub unit: &'static str,
    pub target_flux: Valued,
    /// Other values giving the same target (radius: Q_c is not monotone in R_o).
    pub alternatives: Vec<f64>,
    pub method: &'static str,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalConstantReport {
    pub value: f64,
    pub error: f64,
    pub fit_error: f64,
    pub table_error: f64,
    pub valid_aspect_min: f64,
    /// Below this A the deep-slab limit `C = K/A^2` is used.
    pub tabulated_aspect_min: f64,
    pub valid_aspect_max: softfuse_solver::AspectRatio,
}

impl CriticalConstantReport {
    /// The report of the estimate `c` from the surrogate `s`.
    pub fn new(c: &softfuse_surrogate::Estimate, s: &softfuse_surrogate::Surrogates) -> Self {
        Self {
            value: c.value,
            error: c.error,
            fit_error: c.fit_error,
            table_error: c.table_error,
            valid_aspect_min: 0.0,
            tabulated_aspect_min: s.critical.min_aspect(),
            valid_aspect_max: softfuse_solver::AspectRatio::TwoDimensional,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivities {
    pub radius: f64,
    pub depth: f64,
    pub gap: f64,
    pub modulus: f64,
    pub viscosity: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperatingReport {
    pub flux: Valued,
    pub fsi_parameter: f64,
    pub rim_flux: f64,
    pub flux_ratio: f64,
    pub chokes: bool,
    /// Above the cutoff, a compressible slab trips to a throttled steady state instead of
    /// sealing.
    pub throttles: bool,
    pub bulge_height: Option<Valued>,
    pub min_gap: Option<Valued>,
    pub min_gap_error: Option<Valued>,
    pub inlet_pressure_rigid: Valued,
    /// Above the cutoff: the time to choke (s) with its band, from the surrogate.
    pub choke_time: Option<Valued>,
    pub choke_time_error: Option<Valued>,
    /// `t_choke/t*`.
    pub choke_time_scaled: Option<f64>,
    /// Why there is no time to choke above the cutoff.
    pub choke_time_note: Option<String>,
    /// The throttled state a compressible slab trips to, and its reset.
    pub trip: Option<TripReport>,
    /// Why there is no throttled state from the surrogate.
    pub trip_note: Option<String>,
}

/// The trip of a compressible slab at the operating flux (trip surrogate).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TripReport {
    pub min_gap: Valued,
    pub min_gap_error: Valued,
    pub inlet_pressure: Valued,
    pub inlet_pressure_error: Valued,
    /// The inlet pressure at the cutoff (just below the trip) and the throttled one over it.
    pub pressure_below_trip: Valued,
    pub pressure_ratio: f64,
    /// Below this flux the cell reopens; its band and `Q_r/Q_c`.
    pub reset_flux: Valued,
    pub reset_flux_error: Valued,
    pub reset_ratio: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceEntry {
    pub parameter: Param,
    pub low: f64,
    pub high: f64,
    pub unit: &'static str,
    pub source: &'static str,
    /// How it is sampled (omitted when uniform over the box).
    #[serde(skip_serializing_if = "crate::tolerance::Distribution::is_uniform")]
    pub distribution: crate::tolerance::Distribution,
}

/// One percentile of the sampled Q_c.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PercentileReport {
    pub percent: f64,
    pub critical_flux: Valued,
}

/// The sampled tolerance analysis (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledReport {
    pub samples: usize,
    pub seed: u64,
    pub sequence: &'static str,
    pub critical_flux_mean: Valued,
    pub critical_flux_std_dev: Valued,
    pub critical_flux_min: Valued,
    pub critical_flux_max: Valued,
    pub percentiles: Vec<PercentileReport>,
    /// Fraction of sampled devices that choke at the operating flux.
    pub choke_probability: Option<f64>,
    /// The same with every C(A) at the high and at the low edge of its band.
    pub choke_probability_range: Option<(f64, f64)>,
    pub sensitivity_indices: Vec<crate::sampling::SensitivityIndex>,
    pub sensitivity_method: &'static str,
    /// Samples outside the worst-case band (expected 0).
    pub outside_band: usize,
}

impl SampledReport {
    pub fn new(z: &crate::sampling::Sampled) -> Self {
        let flux = |v: f64| Valued {
            value: v,
            unit: Kind::Flux.si_unit(),
        };
        Self {
            samples: z.samples,
            seed: z.seed,
            sequence: "Halton, Cranley-Patterson shift from the seed (SplitMix64)",
            critical_flux_mean: flux(z.mean),
            critical_flux_std_dev: flux(z.std_dev),
            critical_flux_min: flux(z.min),
            critical_flux_max: flux(z.max),
            percentiles: z
                .percentiles
                .iter()
                .map(|&(p, v)| PercentileReport {
                    percent: p,
                    critical_flux: flux(v),
                })
                .collect(),
            choke_probability: z.choke_probability,
            choke_probability_range: z.choke_probability_range,
            sensitivity_indices: z.sensitivity.clone(),
            sensitivity_method: "first order, binned given-data estimator (Plischke et al. 2013), bias-corrected",
            outside_band: z.outside_band,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceReport {
    pub tolerances: Vec<ToleranceEntry>,
    /// The slab's bulk response over its tolerance: `(stiffest, softest)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slab: Option<(crate::calc::SlabMaterial, crate::calc::SlabMaterial)>,
    /// The inlet offset over its tolerance (m): `(nearest, farthest)` from the centre.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inlet_offset: Option<(f64, f64)>,
    pub critical_flux_min: Valued,
    pub critical_flux_max: Valued,
    pub rated_flux: Valued,
    pub guaranteed_choke_flux: Valued,
    pub evaluations: usize,
}

/// The full result of a query: what `--json` prints and the TUI exports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    pub softfuse_version: &'static str,
    pub units: &'static str,
    pub inputs: Inputs,
    pub solved_for: Option<SolvedReport>,
    pub aspect_ratio: f64,
    pub critical_constant: CriticalConstantReport,
    /// `Q_c*`.
    pub flux_scale: Valued,
    /// `Q_c` and its band from the surrogate.
    pub critical_flux: Valued,
    pub critical_flux_error: Valued,
    pub dlnc_dlna: f64,
    /// `dln Q_c/dln x`.
    pub sensitivities: Sensitivities,
    /// The solver's time unit `12 mu d^3/(G b^3)`.
    pub time_scale: Valued,
    pub operating_point: Option<OperatingReport>,
    pub tolerance: Option<ToleranceReport>,
    /// The tolerances sampled (`--samples`): statistics of Q_c, choke probability,
    /// sensitivity indices.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampled: Option<SampledReport>,
    pub verification: Option<Verification>,
    /// A time run at an overload (`softfuse verify --transient`).
    pub transient: Option<TransientCheck>,
    /// The trip at the operating flux with full solves (`softfuse verify` of a
    /// compressible slab above its cutoff).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trip_check: Option<crate::trip::TripCheck>,
    /// The time-flux curve (time to choke against `Q/Q_c`; the TUI's time run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_flux_curve: Option<crate::timerun::TimeFluxCurve>,
    /// The slab's bulk response and what it does to C.
    pub compressibility: CompressibilityReport,
    /// Where the inlet is and what that does to C.
    pub inlet_offset: InletOffsetReport,
    pub warnings: Vec<Warning>,
    pub notes: Vec<String>,
}

/// What the cutoff assumed about the slab's bulk response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompressibilityReport {
    /// As given (`incompressible` when nothing was given).
    pub slab: crate::calc::SlabMaterial,
    /// `kappa = G/K` used.
    pub kappa: f64,
    /// `delta = C(A, kappa)/C(A, 0) - 1` and its band (0 when incompressible).
    pub shift: f64,
    pub shift_error: f64,
    /// `kappa*(A)`: the compressibility beyond which there is no cutoff (null below the
    /// compressible table's aspect ratios).
    pub kappa_star: Option<f64>,
}

/// What the cutoff took from the inlet's position (the off-centre factor and its checks).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InletOffsetReport {
    /// Distance `e` of the inlet from the centre (m; 0: centred).
    pub offset: Valued,
    /// `eps = e/R_o`.
    pub offset_ratio: f64,
    /// `C(A, eps)/C(A, 0)` (in `critical_constant` already) and its band (1 and 0 when
    /// centred).
    pub factor: f64,
    pub factor_error: f64,
}

/// What a report is made from: the query and everything evaluated for it.
pub(crate) struct ReportInputs<'a> {
    pub(crate) q: &'a Query,
    pub(crate) design: &'a Design,
    pub(crate) cut: &'a Cutoff,
    pub(crate) sizing: Option<&'a Sizing>,
    pub(crate) operating: Option<&'a Operating>,
    pub(crate) band: Option<&'a ToleranceBand>,
    pub(crate) sampled: Option<&'a crate::sampling::Sampled>,
    pub(crate) density: f64,
    pub(crate) inlet: f64,
}

pub(crate) fn build_report(
    r: ReportInputs<'_>,
    s: &Surrogates,
    warnings: Vec<Warning>,
) -> DesignReport {
    let ReportInputs {
        q,
        design,
        cut,
        sizing,
        operating,
        band,
        sampled,
        density,
        inlet,
    } = r;
    let input = |p: Param| {
        let f = q.field(p);
        InputReport {
            value: design.get(p),
            unit: p.kind().si_unit(),
            source: if Some(p) == q.solve_for {
                Source::Solved
            } else {
                f.map_or(Source::Given, |f| f.source)
            },
            material: f.and_then(|f| f.material).map(|m| m.name.as_str()),
            fluid: f.and_then(|f| f.mixture).map(|m| m.describe()),
        }
    };
    let sens = calc::sensitivities(cut);
    let sv = |p: Param| sens.iter().find(|(q, _)| *q == p).map_or(0.0, |x| x.1);
    DesignReport {
        softfuse_version: env!("CARGO_PKG_VERSION"),
        units: "SI: m, Pa, Pa.s, m^3/s, s, kg/m^3",
        inputs: Inputs {
            radius: input(Param::Radius),
            depth: input(Param::Depth),
            gap: input(Param::Gap),
            modulus: input(Param::Modulus),
            viscosity: input(Param::Viscosity),
            density: si(Kind::Density, density),
            inlet_radius: si(Kind::Length, inlet),
            preset: q.preset.map(|p| p.name),
        },
        solved_for: sizing.map(|z| SolvedReport {
            parameter: z.parameter,
            value: z.value,
            unit: z.parameter.kind().si_unit(),
            target_flux: si(Kind::Flux, z.target),
            alternatives: z.alternatives.clone(),
            method: z.method,
        }),
        aspect_ratio: cut.aspect_ratio,
        critical_constant: CriticalConstantReport::new(&cut.critical_constant, s),
        flux_scale: si(Kind::Flux, cut.flux_scale),
        critical_flux: si(Kind::Flux, cut.critical_flux),
        critical_flux_error: si(Kind::Flux, cut.critical_flux_error),
        dlnc_dlna: cut.log_slope,
        sensitivities: Sensitivities {
            radius: sv(Param::Radius),
            depth: sv(Param::Depth),
            gap: sv(Param::Gap),
            modulus: sv(Param::Modulus),
            viscosity: sv(Param::Viscosity),
        },
        time_scale: Valued {
            value: design.time_scale(),
            unit: "s",
        },
        operating_point: operating.map(|o| OperatingReport {
            flux: si(Kind::Flux, o.flux),
            fsi_parameter: o.fsi_parameter,
            rim_flux: o.rim_flux,
            flux_ratio: o.flux_ratio,
            chokes: o.chokes,
            throttles: o.throttles,
            bulge_height: o.bulge_height.map(|v| si(Kind::Length, v)),
            min_gap: o.min_gap.map(|v| si(Kind::Length, v)),
            min_gap_error: o.min_gap_error.map(|v| si(Kind::Length, v)),
            inlet_pressure_rigid: si(Kind::Pressure, o.inlet_pressure_rigid),
            choke_time: o.choke_time.map(|t| Valued {
                value: t.seconds,
                unit: "s",
            }),
            choke_time_error: o.choke_time.map(|t| Valued {
                value: t.error_seconds,
                unit: "s",
            }),
            choke_time_scaled: o.choke_time.map(|t| t.scaled),
            choke_time_note: o.choke_time_note.clone(),
            trip: o.trip.map(|t| TripReport {
                min_gap: si(Kind::Length, t.min_gap),
                min_gap_error: si(Kind::Length, t.min_gap_error),
                inlet_pressure: si(Kind::Pressure, t.inlet_pressure),
                inlet_pressure_error: si(Kind::Pressure, t.inlet_pressure_error),
                pressure_below_trip: si(Kind::Pressure, t.pressure_below_trip),
                pressure_ratio: t.pressure_ratio,
                reset_flux: si(Kind::Flux, t.reset_flux),
                reset_flux_error: si(Kind::Flux, t.reset_flux_error),
                reset_ratio: t.reset_ratio,
            }),
            trip_note: o.trip_note.clone(),
        }),
        tolerance: band.map(|b| ToleranceReport {
            slab: b.slab,
            inlet_offset: b.inlet_offset,
            tolerances: b
                .tolerances
                .iter()
                .map(|t| ToleranceEntry {
                    parameter: t.parameter,
                    low: t.low,
                    high: t.high,
                    unit: t.parameter.kind().si_unit(),
                    source: t.source,
                    distribution: t.distribution,
                })
                .collect(),
            critical_flux_min: si(Kind::Flux, b.critical_flux_min),
            critical_flux_max: si(Kind::Flux, b.critical_flux_max),
            rated_flux: si(Kind::Flux, b.rated_flux),
            guaranteed_choke_flux: si(Kind::Flux, b.guaranteed_choke_flux),
            evaluations: b.evaluations,
        }),
        sampled: sampled.map(SampledReport::new),
        verification: None,
        transient: None,
        trip_check: None,
        time_flux_curve: None,
        compressibility: CompressibilityReport {
            slab: design.slab,
            kappa: cut.compressibility,
            shift: cut.compressibility_shift.map_or(0.0, |s| s.delta),
            shift_error: cut.compressibility_shift.map_or(0.0, |s| s.error),
            kappa_star: {
                let t = s.compressibility;
                (cut.aspect_ratio >= t.aspect_range().0).then(|| t.critical(cut.aspect_ratio).0)
            },
        },
        inlet_offset: InletOffsetReport {
            offset: si(Kind::Length, design.inlet_offset),
            offset_ratio: cut.inlet_offset_ratio,
            factor: cut.offset_factor.map_or(1.0, |f| f.ratio),
            factor_error: cut.offset_factor.map_or(0.0, |f| f.error),
        },
        warnings,
        notes: {
            let mut notes = checks::notes();
            if let Some((e, nu)) = q.youngs_modulus {
                let f = |v: f64| {
                    crate::units::format(Kind::Pressure, v, crate::units::UnitSystem::Engineering)
                };
                notes.push(format!(
                    "the shear modulus G = E/(2(1 + nu)) = {} from the Young's modulus E = {} with nu = {}{}",
                    f(design.modulus),
                    f(e),
                    crate::units::significant(nu, 6),
                    match design.slab {
                        crate::calc::SlabMaterial::Incompressible => {
                            " (incompressible assumed: give --poisson or --bulk-modulus for another)"
                        }
                        crate::calc::SlabMaterial::BulkModulus(_) => " (from the bulk modulus K)",
                        crate::calc::SlabMaterial::Poisson(_) => " (as given)",
                    }
                ));
            }
            notes
        },
    }
}
