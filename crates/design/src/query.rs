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
use crate::report::{ReportInputs, build_report};
pub use crate::slab_input::{parse_slab, parse_slab_flags, shear_from_youngs};
use crate::units::{self, Kind};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

pub use crate::report::{
    CompressibilityReport, CriticalConstantReport, DesignReport, InputReport, Inputs,
    OperatingReport, Sensitivities, SolvedReport, ToleranceEntry, ToleranceReport, Valued,
};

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
    /// The shear modulus from a given Young's modulus and the slab's Poisson ratio.
    YoungsModulus,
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

/// Parses a field typed by the user: a quantity with units, or a material name for the
/// modulus and the viscosity.
pub fn parse_field(p: Param, text: &str) -> Result<Field, DesignError> {
    // A Young's modulus, `E=1.8MPa`: converted to G once the slab is known.
    if p == Param::Modulus
        && let Some(e) = text
            .trim()
            .strip_prefix("E=")
            .or_else(|| text.trim().strip_prefix("e="))
    {
        return Ok(Field {
            value: units::parse("modulus", Kind::Pressure, e)?,
            source: Source::YoungsModulus,
            material: None,
            mixture: None,
        });
    }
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
                .filter(|m| materials::kind_of(m) == p.kind())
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

/// The text of every input a front end collects, as typed (a form's fields or the
/// command line's flags). `None` or blank: not given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InputText<'a> {
    /// Indexed like [`Param::ALL`].
    pub fields: [Option<&'a str>; 5],
    /// A named design filling the fields not given.
    pub preset: Option<&'a str>,
    /// The parameter sized for `target` (its field must not be given).
    pub solve_for: Option<Param>,
    pub target: Option<&'a str>,
    /// Operating flux.
    pub flux: Option<&'a str>,
    /// Each a tolerance or a comma list of them.
    pub tolerances: Vec<&'a str>,
    /// The slab's bulk response as a form takes it: a bulk modulus (`2GPa`) or
    /// `nu=0.4999`.
    pub slab: Option<&'a str>,
    /// A bulk modulus only (the CLI's `--bulk-modulus`).
    pub bulk_modulus: Option<&'a str>,
    /// A Poisson ratio only (the CLI's `--poisson`, a bare number).
    pub poisson: Option<&'a str>,
    pub inlet_radius: Option<&'a str>,
    /// Distance of the inlet from the centre (none: centred).
    pub inlet_offset: Option<&'a str>,
    pub density: Option<&'a str>,
}

/// Which input an error belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Field(Param),
    Preset,
    Target,
    Flux,
    Tolerances,
    Slab,
    InletRadius,
    InletOffset,
    Density,
}

/// The one way from typed inputs to a [`Query`], for the CLI and the TUI: the query of
/// everything that parsed, and the error of every input that did not (in the order of
/// [`InputText`]'s fields). A front end may evaluate without the tolerances when only
/// they failed (the TUI does).
pub fn parse_inputs(t: &InputText<'_>) -> (Query, Vec<(Input, DesignError)>) {
    fn given(s: Option<&str>) -> Option<&str> {
        s.map(str::trim).filter(|s| !s.is_empty())
    }
    let mut q = Query::default();
    let mut errors = Vec::new();
    for (p, text) in Param::ALL.into_iter().zip(t.fields) {
        let Some(text) = given(text) else { continue };
        if t.solve_for == Some(p) {
            errors.push((
                Input::Field(p),
                DesignError::Conflict {
                    field: p.name(),
                    reason: format!(
                        "--{} conflicts with `size {}`: it is the value being solved for",
                        p.name(),
                        p.name()
                    ),
                },
            ));
            continue;
        }
        match parse_field(p, text) {
            Ok(f) => q.set(p, Some(f)),
            Err(e) => errors.push((Input::Field(p), e)),
        }
    }
    if let Some(name) = given(t.preset) {
        match materials::preset(name) {
            Some(preset) => q.apply_preset(preset),
            None => errors.push((
                Input::Preset,
                DesignError::Input {
                    field: "preset",
                    given: units::clip(name),
                    reason: format!(
                        "unknown preset; expected one of {}",
                        materials::PRESETS
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                },
            )),
        }
    }
    if let Some(p) = t.solve_for {
        q.set(p, None);
        q.solve_for = Some(p);
        match given(t.target).map(|x| units::parse("target", Kind::Flux, x)) {
            Some(Ok(v)) => q.target = Some(v),
            Some(Err(e)) => errors.push((Input::Target, e)),
            None => errors.push((Input::Target, DesignError::Missing { field: "target" })),
        }
    }
    let mut parse =
        |input: Input,
         text: Option<&str>,
         f: &mut dyn FnMut(&mut Query, &str) -> Result<(), DesignError>| {
            if let Some(x) = given(text)
                && let Err(e) = f(&mut q, x)
            {
                errors.push((input, e));
            }
        };
    parse(Input::Flux, t.flux, &mut |q, x| {
        q.flux = Some(units::parse("flux", Kind::Flux, x)?);
        Ok(())
    });
    for tol in &t.tolerances {
        parse(Input::Tolerances, Some(tol), &mut |q, x| {
            add_tolerances(q, x)
        });
    }
    parse(Input::Slab, t.slab, &mut |q, x| {
        q.slab = parse_slab(x)?;
        Ok(())
    });
    parse(Input::Slab, t.bulk_modulus, &mut |q, x| {
        q.slab = parse_slab_flags(Some(x), None)?;
        Ok(())
    });
    parse(Input::Slab, t.poisson, &mut |q, x| {
        q.slab = parse_slab_flags(None, Some(x))?;
        Ok(())
    });
    parse(Input::InletRadius, t.inlet_radius, &mut |q, x| {
        q.inlet_radius = Some(units::parse("inlet-radius", Kind::Length, x)?);
        Ok(())
    });
    parse(Input::InletOffset, t.inlet_offset, &mut |q, x| {
        q.inlet_offset = Some(units::parse_non_negative("inlet-offset", Kind::Length, x)?);
        Ok(())
    });
    parse(Input::Density, t.density, &mut |q, x| {
        q.density = Some(units::parse("density", Kind::Density, x)?);
        Ok(())
    });
    if let Some(f) = q.field(Param::Modulus)
        && f.source == Source::YoungsModulus
    {
        match shear_from_youngs(f.value, q.slab) {
            Ok((g, nu)) => {
                q.youngs_modulus = Some((f.value, nu));
                q.set(Param::Modulus, Some(Field { value: g, ..f }));
            }
            Err(e) => {
                q.set(Param::Modulus, None);
                errors.push((Input::Field(Param::Modulus), e));
            }
        }
    }
    (q, errors)
}

/// Adds the tolerances of `text` to `q`: one or a comma- (or semicolon-) separated list of
/// `name=value` (`gap=5um, modulus=10%`, `gap=±5um`, `bulk-modulus=20%`,
/// `poisson=0.00005`). The CLI's `--tol` flags and the TUI's tolerance field both come
/// here.
pub fn add_tolerances(q: &mut Query, text: &str) -> Result<(), DesignError> {
    for t in text
        .split([',', ';'])
        .map(str::trim)
        .filter(|t| !t.is_empty())
    {
        if let Some(v) = t
            .to_ascii_lowercase()
            .strip_prefix("inlet-offset=")
            .map(|v| {
                v.trim()
                    .trim_start_matches(['±', '+'])
                    .trim_start_matches("-")
                    .to_string()
            })
        {
            let value = units::parse("tol", Kind::Length, &v)?;
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Input {
                    field: "tol",
                    given: units::clip(t),
                    reason: "an inlet-offset tolerance is a distance > 0 (e.g. inlet-offset=0.5mm): the inlet lies within it of its nominal position".into(),
                });
            }
            q.offset_tolerance = Some(value);
            continue;
        }
        match crate::tolerance::parse_slab_tolerance(t) {
            Some(spec) => q.slab_tolerance = Some(spec?),
            None => q.tolerances.push(crate::tolerance::parse_tolerance(t)?),
        }
    }
    Ok(())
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
    /// Distance of the inlet from the centre (m; none: centred).
    pub inlet_offset: Option<f64>,
    pub density: Option<f64>,
    pub preset: Option<&'static Preset>,
    /// The slab's bulk modulus or Poisson ratio, if given.
    pub slab: crate::calc::SlabMaterial,
    /// A tolerance on it (`--tol bulk-modulus=20%`, `--tol poisson=0.00005`).
    pub slab_tolerance: Option<crate::tolerance::SlabTolerance>,
    /// A tolerance on the inlet offset (m): the inlet lies within it of its nominal
    /// position (`--tol inlet-offset=0.5mm`).
    pub offset_tolerance: Option<f64>,
    /// Sample the tolerances (`--samples N --seed S`) besides the worst case.
    pub samples: Option<crate::sampling::SampleSpec>,
    /// The Young's modulus `E` (Pa) the shear modulus was given as (`E=1.8MPa`), and the
    /// Poisson ratio it was converted with.
    pub youngs_modulus: Option<(f64, f64)>,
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

    /// Whether [`evaluate`] gives the query a worst-case band (known before evaluating
    /// it): typed tolerances, a tolerance on the slab, or a named material's range on an
    /// input that is not solved for.
    pub fn has_tolerances(&self) -> bool {
        !self.tolerances.is_empty()
            || self.slab_tolerance.is_some()
            || self.offset_tolerance.is_some()
            || Param::ALL.iter().any(|&p| {
                Some(p) != self.solve_for && self.field(p).is_some_and(|f| f.range().is_some())
            })
    }

    /// Fills every unset field (and the density) from a preset.
    pub fn apply_preset(&mut self, preset: &'static Preset) {
        let d = preset.design();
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

/// The evaluated query with the typed results kept for front ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub design: Design,
    pub cutoff: Cutoff,
    pub sizing: Option<Sizing>,
    pub operating: Option<Operating>,
    pub band: Option<ToleranceBand>,
    /// The sampled tolerance analysis, when asked for.
    pub sampled: Option<crate::sampling::Sampled>,
    pub report: DesignReport,
}

/// Evaluates a query: back-solve if asked, Q_c, operating point, tolerances, checks.
pub fn evaluate(q: &Query, s: &Surrogates) -> Result<Evaluation, DesignError> {
    // A tolerance on the solved parameter applies around the solved value (the machining
    // tolerance of a back-solved gap is what a designer wants to see).
    if q.solve_for.is_some() {
        if q.target.is_none() {
            return Err(DesignError::Missing { field: "target" });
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
        inlet_offset: q.inlet_offset.unwrap_or(0.0),
    };
    for p in Param::ALL {
        match q.field(p) {
            Some(f) => base.set(p, f.value),
            None if Some(p) == q.solve_for => {}
            None => return Err(DesignError::Missing { field: p.name() }),
        }
    }
    let inlet = q.inlet_radius.unwrap_or(DEFAULT_INLET_RADIUS);
    let sizing = match (q.solve_for, q.target) {
        (Some(p), Some(t)) => {
            let mut z = calc::size(&base, p, t, s)?;
            // A radius inside the inlet port is no device: not offered as a solution.
            if p == Param::Radius {
                z.alternatives.retain(|r| *r > inlet);
            }
            Some(z)
        }
        _ => None,
    };
    let design = sizing.as_ref().map_or(base, |z| z.design);
    crate::offset::check_port(&design, inlet)?;
    let cut = calc::cutoff(&design, s)?;
    if inlet >= design.radius {
        return Err(DesignError::Conflict {
            field: "inlet-radius",
            reason: format!(
                "{}{} must be smaller than the radius ({}); give a smaller --inlet-radius",
                units::format(Kind::Length, inlet, units::UnitSystem::Engineering),
                if q.inlet_radius.is_none() {
                    " (the default: the paper's inlet port)"
                } else {
                    ""
                },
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
            // A fluid's range comes from its temperature tolerance, a material's from its
            // data sheet.
            let from_temperature = q
                .field(p)
                .is_some_and(|f| f.material.is_none() && f.mixture.is_some());
            tols.push(Tolerance {
                parameter: p,
                low: lo,
                high: hi,
                source: if from_temperature {
                    "temperature tolerance"
                } else {
                    "material range"
                },
                distribution: Default::default(),
            });
        }
    }
    let slab_range = match q.slab_tolerance {
        Some(spec) => Some(calc::slab_range(&design, spec)?),
        None => None,
    };
    let offset_range = crate::offset::tolerance_range(&design, q.offset_tolerance, inlet)?;
    let band = if tols.is_empty() && slab_range.is_none() && offset_range.is_none() {
        None
    } else {
        Some(crate::tolerance::tolerance_band_with(
            &design,
            &tols,
            slab_range,
            offset_range,
            s,
        )?)
    };
    let sampled = match q.samples {
        None => None,
        Some(_) if offset_range.is_some() => {
            return Err(DesignError::Conflict {
                field: "samples",
                reason: "sampling an inlet-offset tolerance is not supported yet: its worst case is given without --samples".into(),
            });
        }
        Some(spec) => {
            if band.is_none() {
                return Err(DesignError::Conflict {
                    field: "samples",
                    reason: "draws designs within the tolerances: give at least one --tol".into(),
                });
            }
            Some(crate::sampling::sample(
                &design,
                &tols,
                slab_range,
                band.as_ref(),
                q.flux,
                spec,
                s,
            )?)
        }
    };
    let density = q.density();
    let mut warnings = checks::check(&design, &cut, operating.as_ref(), density, s);
    warnings.extend(checks::above_rated(operating.as_ref(), band.as_ref()));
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
    if let Some(z) = sampled.as_ref().filter(|z| z.outside_band > 0) {
        warnings.push(Warning {
            code: "sample-outside-band",
            message: format!(
                "{} of {} sampled designs fall outside the worst-case band: Q_c has an extremum inside the tolerance box that the corners miss; trust the sampled range",
                z.outside_band, z.samples
            ),
        });
    }
    let report = build_report(
        ReportInputs {
            q,
            design: &design,
            cut: &cut,
            sizing: sizing.as_ref(),
            operating: operating.as_ref(),
            band: band.as_ref(),
            sampled: sampled.as_ref(),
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
        sampled,
        report,
    })
}

#[cfg(test)]
mod input_tests {
    use super::*;

    #[test]
    fn has_tolerances_says_whether_evaluate_gives_a_band() {
        let s = crate::surrogate::Surrogates::embedded();
        let preset = crate::materials::preset("pnas-small").expect("preset");
        for (tolerances, modulus, solve) in [
            (None, None, None),
            (Some("gap=5um"), None, None),
            (Some("gap=normal:2um"), None, None),
            (None, Some("sylgard527"), None),
            (None, Some("sylgard527"), Some(Param::Gap)),
            (None, None, Some(Param::Gap)),
        ] {
            let text = InputText {
                fields: [None, None, None, modulus, None],
                preset: Some(preset.name),
                solve_for: solve,
                target: solve.map(|_| "25mL/min"),
                tolerances: tolerances.into_iter().collect(),
                ..Default::default()
            };
            let (q, errors) = parse_inputs(&text);
            assert!(errors.is_empty(), "{errors:?}");
            let ev = evaluate(&q, s).expect("evaluates");
            assert_eq!(
                q.has_tolerances(),
                ev.band.is_some(),
                "{tolerances:?} {modulus:?} {solve:?}"
            );
        }
    }

    #[test]
    fn every_bad_input_is_reported_with_its_field_and_the_rest_parses() {
        let text = InputText {
            fields: [
                Some("30mm"),
                Some("two"),
                None,
                Some("880Pa"),
                Some("1mPa.s"),
            ],
            solve_for: Some(Param::Gap),
            target: Some("25mL/min"),
            flux: Some("fast"),
            tolerances: vec!["gap=5um, modulus=10%"],
            ..Default::default()
        };
        let (q, errors) = parse_inputs(&text);
        let which: Vec<Input> = errors.iter().map(|(i, _)| *i).collect();
        assert_eq!(which, vec![Input::Field(Param::Depth), Input::Flux]);
        assert!(
            errors[0].1.to_string().starts_with("depth"),
            "{}",
            errors[0].1
        );
        assert_eq!(q.solve_for, Some(Param::Gap));
        assert_eq!(q.tolerances.len(), 2);
        assert!(q.field(Param::Radius).is_some() && q.field(Param::Depth).is_none());
        // The solved parameter's own value is a conflict, a missing target an error.
        let text = InputText {
            fields: [None, None, Some("100um"), None, None],
            solve_for: Some(Param::Gap),
            ..Default::default()
        };
        let (_, errors) = parse_inputs(&text);
        let which: Vec<Input> = errors.iter().map(|(i, _)| *i).collect();
        assert_eq!(which, vec![Input::Field(Param::Gap), Input::Target]);
    }
}
