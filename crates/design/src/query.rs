//! A design query as a front end collects it (values typed with units, a preset, named
//! materials, what to solve for, tolerances), its evaluation, and the report both front
//! ends print or export: one schema for `softfuse --json` and the TUI's export.

use crate::calc::{
    self, Cutoff, Design, Operating, Param, Sizing, Tolerance, ToleranceBand, ToleranceSpec,
};
use crate::checks::{self, Warning};
use crate::error::DesignError;
use crate::fluids::{self, Mixture};
use crate::materials::{self, Material, Preset};
use crate::units::{self, Kind};
use crate::verify::{TransientCheck, Verification};
use serde::Serialize;
use softfuse_surrogate::Surrogate;

/// Default inlet port radius: the paper's 1.5 mm port.
pub const DEFAULT_INLET_RADIUS: f64 = 1.5e-3;
/// Default fluid density (water), used only in the Reynolds-number check.
pub const DEFAULT_DENSITY: f64 = 998.0;

/// Where an input's value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    Given,
    Preset,
    Material,
    Solved,
}

/// One parsed input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    pub value: f64,
    pub source: Source,
    /// A named material's range (the tolerance unless `--tol` sets one).
    pub material: Option<&'static Material>,
    /// A fluid given by composition and temperature (viscosity only).
    pub mixture: Option<Mixture>,
}

impl Field {
    /// The range the value is known to lie in (a named material's, or a mixture's over
    /// its temperature tolerance): the tolerance unless `--tol` sets one.
    pub fn range(&self) -> Option<(f64, f64)> {
        self.material
            .and_then(|m| m.range)
            .or_else(|| self.mixture.and_then(|m| m.viscosity_range()))
    }
}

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

/// Parses a field typed by the user: a quantity with units, or a material name for the
/// modulus and the viscosity.
pub fn parse_field(p: Param, text: &str) -> Result<Field, DesignError> {
    if let Some(m) = materials::material(p.kind(), text) {
        return Ok(Field {
            value: m.nominal,
            source: Source::Material,
            material: Some(m),
            mixture: None,
        });
    }
    if p == Param::Viscosity
        && let Some(m) = fluids::parse_fluid(text)?
    {
        return Ok(Field {
            value: m.viscosity(),
            source: Source::Material,
            material: None,
            mixture: Some(m),
        });
    }
    let value = units::parse(p.name(), p.kind(), text).map_err(|e| match (e, p) {
        (
            DesignError::Input {
                field,
                given,
                reason,
            },
            Param::Modulus | Param::Viscosity,
        ) => {
            let names: Vec<&str> = materials::materials()
                .iter()
                .filter(|m| m.kind() == p.kind())
                .map(|m| m.name.as_str())
                .collect();
            DesignError::Input {
                field,
                given,
                reason: format!("{reason}; or a material: {}", names.join(", ")),
            }
        }
        (e, _) => e,
    })?;
    Ok(Field {
        value,
        source: Source::Given,
        material: None,
        mixture: None,
    })
}

/// Everything a query can say.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Query {
    /// Indexed like [`Param::ALL`].
    pub fields: [Option<Field>; 5],
    /// Solve for this parameter so that `Q_c = target`.
    pub solve_for: Option<Param>,
    pub target: Option<f64>,
    /// Operating flux.
    pub flux: Option<f64>,
    pub tolerances: Vec<(Param, ToleranceSpec)>,
    pub inlet_radius: Option<f64>,
    pub density: Option<f64>,
    pub preset: Option<&'static Preset>,
    /// The slab's bulk modulus or Poisson ratio, if given.
    pub slab: crate::calc::SlabMaterial,
    /// A tolerance on it (`--tol bulk-modulus=20%`, `--tol poisson=0.00005`).
    pub slab_tolerance: Option<crate::tolerance::SlabTolerance>,
}

fn index(p: Param) -> usize {
    Param::ALL.iter().position(|q| *q == p).unwrap_or(0)
}

impl Query {
    pub fn field(&self, p: Param) -> Option<Field> {
        self.fields[index(p)]
    }

    pub fn set(&mut self, p: Param, f: Option<Field>) {
        self.fields[index(p)] = f;
    }

    /// Fills every unset field (and the density) from a preset.
    pub fn apply_preset(&mut self, preset: &'static Preset) {
        let d = Design {
            radius: preset.radius,
            depth: preset.depth,
            gap: preset.gap,
            modulus: preset.modulus,
            viscosity: preset.viscosity,
            slab: Default::default(),
        };
        for p in Param::ALL {
            if self.field(p).is_none() {
                self.set(
                    p,
                    Some(Field {
                        value: d.get(p),
                        source: Source::Preset,
                        material: None,
                        mixture: None,
                    }),
                );
            }
        }
        self.preset = Some(preset);
    }

    fn density(&self) -> f64 {
        self.density
            .or_else(|| {
                self.field(Param::Viscosity).and_then(|f| {
                    f.material
                        .and_then(|m| m.density)
                        .or(f.mixture.map(|m| m.density()))
                })
            })
            .or(self.preset.map(|p| p.density))
            .unwrap_or(DEFAULT_DENSITY)
    }
}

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
    pub bulge_height: Option<Valued>,
    pub min_gap: Option<Valued>,
    pub min_gap_error: Option<Valued>,
    pub inlet_pressure_rigid: Valued,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceEntry {
    pub parameter: Param,
    pub low: f64,
    pub high: f64,
    pub unit: &'static str,
    pub source: &'static str,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceReport {
    pub tolerances: Vec<ToleranceEntry>,
    /// The slab's bulk response over its tolerance: `(stiffest, softest)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slab: Option<(crate::calc::SlabMaterial, crate::calc::SlabMaterial)>,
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
    pub verification: Option<Verification>,
    /// A time run at an overload (`softfuse verify --transient`).
    pub transient: Option<TransientCheck>,
    /// The slab's bulk response and what it does to C.
    pub compressibility: CompressibilityReport,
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

/// The evaluated query with the typed results kept for front ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub design: Design,
    pub cutoff: Cutoff,
    pub sizing: Option<Sizing>,
    pub operating: Option<Operating>,
    pub band: Option<ToleranceBand>,
    pub report: DesignReport,
}

/// Evaluates a query: back-solve if asked, Q_c, operating point, tolerances, checks.
pub fn evaluate(q: &Query, s: &Surrogate) -> Result<Evaluation, DesignError> {
    if let Some(p) = q.solve_for {
        if q.target.is_none() {
            return Err(DesignError::Missing { field: "target" });
        }
        if q.tolerances.iter().any(|(t, _)| *t == p) {
            return Err(DesignError::Conflict {
                field: "tol",
                reason: format!(
                    "{} is being solved for; it cannot also carry a tolerance",
                    p.name()
                ),
            });
        }
    } else if q.target.is_some() {
        return Err(DesignError::Conflict {
            field: "target",
            reason: "a target cutoff needs a parameter to solve for (softfuse size <parameter>)"
                .into(),
        });
    }
    let mut base = Design {
        radius: f64::NAN,
        depth: f64::NAN,
        gap: f64::NAN,
        modulus: f64::NAN,
        viscosity: f64::NAN,
        slab: q.slab,
    };
    for p in Param::ALL {
        match q.field(p) {
            Some(f) => base.set(p, f.value),
            None if Some(p) == q.solve_for => {}
            None => return Err(DesignError::Missing { field: p.name() }),
        }
    }
    let sizing = match (q.solve_for, q.target) {
        (Some(p), Some(t)) => Some(calc::size(&base, p, t, s)?),
        _ => None,
    };
    let design = sizing.as_ref().map_or(base, |z| z.design);
    let cut = calc::cutoff(&design, s)?;
    let inlet = q.inlet_radius.unwrap_or(DEFAULT_INLET_RADIUS);
    if inlet >= design.radius {
        return Err(DesignError::Conflict {
            field: "inlet-radius",
            reason: format!(
                "{} must be smaller than the radius ({})",
                units::format(Kind::Length, inlet, units::UnitSystem::Engineering),
                units::format(Kind::Length, design.radius, units::UnitSystem::Engineering)
            ),
        });
    }
    let operating = match q.flux {
        Some(f) => Some(calc::operating_point(&design, &cut, f, inlet, s)?),
        None => None,
    };
    // Tolerances: explicit ones, then named materials' ranges for the rest.
    let mut tols: Vec<Tolerance> = Vec::new();
    for &(p, spec) in &q.tolerances {
        if tols.iter().any(|t| t.parameter == p) {
            return Err(DesignError::Conflict {
                field: "tol",
                reason: format!("{} has two tolerances", p.name()),
            });
        }
        tols.push(Tolerance::from_spec(p, spec, design.get(p))?);
    }
    for p in Param::ALL {
        if tols.iter().any(|t| t.parameter == p) || Some(p) == q.solve_for {
            continue;
        }
        if let Some((lo, hi)) = q.field(p).and_then(|f| f.range()) {
            tols.push(Tolerance {
                parameter: p,
                low: lo,
                high: hi,
                source: "material range",
            });
        }
    }
    let slab_range = match q.slab_tolerance {
        Some(spec) => Some(calc::slab_range(&design, spec)?),
        None => None,
    };
    let band = if tols.is_empty() && slab_range.is_none() {
        None
    } else {
        Some(calc::tolerance_band_with_slab(
            &design, &tols, slab_range, s,
        )?)
    };
    let density = q.density();
    let mut warnings = checks::check(&design, &cut, operating.as_ref(), density, s);
    if let Some(z) = &sizing {
        let sens = calc::sensitivities(&cut)
            .into_iter()
            .find(|(p, _)| *p == z.parameter)
            .map_or(1.0, |(_, v)| v);
        if sens.abs() < checks::MIN_SOLVED_SENSITIVITY {
            warnings.push(Warning {
                code: "insensitive",
                message: format!(
                    "Q_c hardly depends on the {} here (dln Q_c/dln {} = {sens:+.3}): a small error in the target or the other inputs moves the answer a lot",
                    z.parameter.name(),
                    z.parameter.symbol()
                ),
            });
        }
    }
    let report = build_report(
        ReportInputs {
            q,
            design: &design,
            cut: &cut,
            sizing: sizing.as_ref(),
            operating: operating.as_ref(),
            band: band.as_ref(),
            density,
            inlet,
        },
        s,
        warnings,
    );
    Ok(Evaluation {
        design,
        cutoff: cut,
        sizing,
        operating,
        band,
        report,
    })
}

/// What a report is made from: the query and everything evaluated for it.
struct ReportInputs<'a> {
    q: &'a Query,
    design: &'a Design,
    cut: &'a Cutoff,
    sizing: Option<&'a Sizing>,
    operating: Option<&'a Operating>,
    band: Option<&'a ToleranceBand>,
    density: f64,
    inlet: f64,
}

fn build_report(r: ReportInputs<'_>, s: &Surrogate, warnings: Vec<Warning>) -> DesignReport {
    let ReportInputs {
        q,
        design,
        cut,
        sizing,
        operating,
        band,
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
        critical_constant: CriticalConstantReport {
            value: cut.critical_constant.value,
            error: cut.critical_constant.error,
            fit_error: cut.critical_constant.fit_error,
            table_error: cut.critical_constant.table_error,
            valid_aspect_min: 0.0,
            tabulated_aspect_min: s.min_aspect(),
            valid_aspect_max: softfuse_solver::AspectRatio::TwoDimensional,
        },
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
            bulge_height: o.bulge_height.map(|v| si(Kind::Length, v)),
            min_gap: o.min_gap.map(|v| si(Kind::Length, v)),
            min_gap_error: o.min_gap_error.map(|v| si(Kind::Length, v)),
            inlet_pressure_rigid: si(Kind::Pressure, o.inlet_pressure_rigid),
        }),
        tolerance: band.map(|b| ToleranceReport {
            slab: b.slab,
            tolerances: b
                .tolerances
                .iter()
                .map(|t| ToleranceEntry {
                    parameter: t.parameter,
                    low: t.low,
                    high: t.high,
                    unit: t.parameter.kind().si_unit(),
                    source: t.source,
                })
                .collect(),
            critical_flux_min: si(Kind::Flux, b.critical_flux_min),
            critical_flux_max: si(Kind::Flux, b.critical_flux_max),
            rated_flux: si(Kind::Flux, b.rated_flux),
            guaranteed_choke_flux: si(Kind::Flux, b.guaranteed_choke_flux),
            evaluations: b.evaluations,
        }),
        verification: None,
        transient: None,
        compressibility: CompressibilityReport {
            slab: design.slab,
            kappa: cut.compressibility,
            shift: cut.compressibility_shift.map_or(0.0, |s| s.delta),
            shift_error: cut.compressibility_shift.map_or(0.0, |s| s.error),
            kappa_star: {
                let t = softfuse_surrogate::compressibility::embedded();
                (cut.aspect_ratio >= t.aspect_range().0).then(|| t.critical(cut.aspect_ratio).0)
            },
        },
        warnings,
        notes: checks::notes(),
    }
}
