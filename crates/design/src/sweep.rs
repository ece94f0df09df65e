//! Parameter sweeps: a design query evaluated over a grid of one or two inputs (any of the
//! five design inputs, the operating flux, or the target cutoff of a back-solve), with the
//! design outputs at every point. Each point is the same [`evaluate`] a single query runs,
//! so a sweep's value equals the `qc` (or `size`) answer at that input.

use crate::calc::Param;
use crate::error::DesignError;
use crate::query::{Field, Query, Source, evaluate};
use crate::units::{self, Kind};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// Most points in one sweep (all axes together).
pub const MAX_POINTS: usize = 1_000_000;

/// Most steps along one axis.
pub const MAX_STEPS: usize = 100_000;

/// What a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepInput {
    /// One of the five design inputs.
    Param(Param),
    /// The operating flux `Q`.
    Flux,
    /// The target cutoff of a back-solve (`size`).
    Target,
}

impl SweepInput {
    pub fn name(self) -> &'static str {
        match self {
            SweepInput::Param(p) => p.name(),
            SweepInput::Flux => "flux",
            SweepInput::Target => "target",
        }
    }

    pub fn kind(self) -> Kind {
        match self {
            SweepInput::Param(p) => p.kind(),
            SweepInput::Flux | SweepInput::Target => Kind::Flux,
        }
    }
}

/// One swept axis: `steps` values from `low` to `high`, evenly spaced or (`log`) evenly
/// spaced in the logarithm.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepAxis {
    pub input: SweepInput,
    pub low: f64,
    pub high: f64,
    pub steps: usize,
    pub log: bool,
    /// SI unit of the values.
    pub unit: &'static str,
}

impl SweepAxis {
    /// The axis's values (exactly `low` and `high` at the ends).
    pub fn values(&self) -> Vec<f64> {
        let n = self.steps;
        (0..n)
            .map(|k| {
                if k == 0 {
                    return self.low;
                }
                if k + 1 == n {
                    return self.high;
                }
                let t = k as f64 / (n - 1) as f64;
                if self.log {
                    (self.low.ln() + t * (self.high.ln() - self.low.ln())).exp()
                } else {
                    self.low + t * (self.high - self.low)
                }
            })
            .collect()
    }
}

/// Parses `name=LOW..HIGH` (`gap=50um..200um`, `flux=10mL/min..40mL/min`,
/// `target=20mL/min..30mL/min`) into an axis of `steps` points.
pub fn parse_axis(text: &str, steps: usize, log: bool) -> Result<SweepAxis, DesignError> {
    let bad = |reason: String| DesignError::Input {
        field: "vary",
        given: units::clip(text),
        reason,
    };
    let (name, range) = text
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=LOW..HIGH, e.g. gap=50um..200um".into()))?;
    let name = name.trim().to_ascii_lowercase();
    let input = match name.as_str() {
        "flux" | "q" => SweepInput::Flux,
        "target" => SweepInput::Target,
        other => SweepInput::Param(Param::parse(other).ok_or_else(|| {
            bad(format!(
                "unknown input `{}`; expected radius, depth, gap, modulus, viscosity, flux or target",
                units::clip(other)
            ))
        })?),
    };
    let (lo, hi) = range
        .split_once("..")
        .ok_or_else(|| bad("expected a range LOW..HIGH, e.g. 50um..200um".into()))?;
    let kind = input.kind();
    let low = units::parse("vary", kind, lo.trim())?;
    let high = units::parse("vary", kind, hi.trim())?;
    if !(low > 0.0 && high > low && high.is_finite()) {
        return Err(bad(
            "the range must have 0 < LOW < HIGH (finite, in the input's units)".into(),
        ));
    }
    if !(2..=MAX_STEPS).contains(&steps) {
        return Err(DesignError::Input {
            field: "steps",
            given: steps.to_string(),
            reason: format!("must be an integer from 2 to {MAX_STEPS}"),
        });
    }
    Ok(SweepAxis {
        input,
        low,
        high,
        steps,
        log,
        unit: kind.si_unit(),
    })
}

/// The design outputs at one grid point (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointOutputs {
    pub aspect_ratio: f64,
    pub critical_constant: f64,
    /// `Q_c` and its band (m^3/s).
    pub critical_flux: f64,
    pub critical_flux_error: f64,
    /// The back-solved parameter's value (SI), for a `size` sweep.
    pub solved: Option<f64>,
    /// At the operating flux: `Q/Q_c`, the minimum gap (m) and bulge (m) below the cutoff,
    /// the time to choke (s) and its band above it.
    pub flux_ratio: Option<f64>,
    pub min_gap: Option<f64>,
    pub bulge_height: Option<f64>,
    pub choke_time: Option<f64>,
    pub choke_time_error: Option<f64>,
    /// With tolerances: the rated and guaranteed-choke fluxes (m^3/s).
    pub rated_flux: Option<f64>,
    pub guaranteed_choke_flux: Option<f64>,
    /// Warnings the query raised at this point (codes).
    pub warnings: Vec<&'static str>,
}

/// One grid point: the inputs (one per axis, SI) and the outputs or why there are none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    pub inputs: Vec<f64>,
    pub outputs: Option<PointOutputs>,
    pub error: Option<String>,
}

/// A sweep: its axes and the points (the first axis varying fastest).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    pub axes: Vec<SweepAxis>,
    pub points: Vec<SweepPoint>,
}

/// `q` with `input` set to `value`.
fn with_input(q: &Query, input: SweepInput, value: f64) -> Query {
    let mut q = q.clone();
    match input {
        SweepInput::Param(p) => q.set(
            p,
            Some(Field {
                value,
                source: Source::Given,
                material: None,
                mixture: None,
            }),
        ),
        SweepInput::Flux => q.flux = Some(value),
        SweepInput::Target => q.target = Some(value),
    }
    q
}

/// Evaluates `q` over the grid of `axes` (one or two). A point whose query fails (outside
/// the surrogate's range, say) keeps its error and the sweep goes on; a sweep that cannot
/// be set up (a swept input that is also solved for, a target without a back-solve) is an
/// error. Sampling (`q.samples`) is not repeated per point.
pub fn sweep(q: &Query, axes: &[SweepAxis], s: &Surrogates) -> Result<Sweep, DesignError> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(DesignError::Input {
            field: "vary",
            given: axes.len().to_string(),
            reason: "give one or two --vary axes".into(),
        });
    }
    if axes.len() == 2 && axes[0].input == axes[1].input {
        return Err(DesignError::Conflict {
            field: "vary",
            reason: format!("{} is varied twice", axes[0].input.name()),
        });
    }
    let total: usize = axes.iter().map(|a| a.steps).product();
    if total > MAX_POINTS {
        return Err(DesignError::Input {
            field: "steps",
            given: total.to_string(),
            reason: format!("a sweep has at most {MAX_POINTS} points in all"),
        });
    }
    for a in axes {
        match a.input {
            SweepInput::Param(p) if q.solve_for == Some(p) => {
                return Err(DesignError::Conflict {
                    field: "vary",
                    reason: format!(
                        "the {} is solved for; sweep the target instead (target=LOW..HIGH)",
                        p.name()
                    ),
                });
            }
            SweepInput::Target if q.solve_for.is_none() => {
                return Err(DesignError::Conflict {
                    field: "vary",
                    reason: "a target sweep needs a parameter to solve for (--solve PARAMETER)"
                        .into(),
                });
            }
            _ => {}
        }
    }
    let mut base = q.clone();
    base.samples = None;
    let values: Vec<Vec<f64>> = axes.iter().map(SweepAxis::values).collect();
    let mut points = Vec::with_capacity(total);
    for k in 0..total {
        let (i, j) = (k % axes[0].steps, k / axes[0].steps);
        let mut point = with_input(&base, axes[0].input, values[0][i]);
        let mut inputs = vec![values[0][i]];
        if axes.len() == 2 {
            point = with_input(&point, axes[1].input, values[1][j]);
            inputs.push(values[1][j]);
        }
        points.push(match evaluate(&point, s) {
            Ok(ev) => SweepPoint {
                inputs,
                outputs: Some(PointOutputs {
                    aspect_ratio: ev.cutoff.aspect_ratio,
                    critical_constant: ev.cutoff.critical_constant.value,
                    critical_flux: ev.cutoff.critical_flux,
                    critical_flux_error: ev.cutoff.critical_flux_error,
                    solved: ev.sizing.as_ref().map(|z| z.value),
                    flux_ratio: ev.operating.as_ref().map(|o| o.flux_ratio),
                    min_gap: ev.operating.as_ref().and_then(|o| o.min_gap),
                    bulge_height: ev.operating.as_ref().and_then(|o| o.bulge_height),
                    choke_time: ev
                        .operating
                        .as_ref()
                        .and_then(|o| o.choke_time.map(|t| t.seconds)),
                    choke_time_error: ev
                        .operating
                        .as_ref()
                        .and_then(|o| o.choke_time.map(|t| t.error_seconds)),
                    rated_flux: ev.band.as_ref().map(|b| b.rated_flux),
                    guaranteed_choke_flux: ev.band.as_ref().map(|b| b.guaranteed_choke_flux),
                    warnings: ev.report.warnings.iter().map(|w| w.code).collect(),
                }),
                error: None,
            },
            Err(e) => SweepPoint {
                inputs,
                outputs: None,
                error: Some(e.to_string()),
            },
        });
    }
    Ok(Sweep {
        axes: axes.to_vec(),
        points,
    })
}

/// The outputs a sweep can plot or tabulate, by name.
pub const OUTPUTS: [&str; 10] = [
    "critical-flux",
    "critical-constant",
    "aspect-ratio",
    "solved",
    "flux-ratio",
    "min-gap",
    "bulge-height",
    "choke-time",
    "rated-flux",
    "guaranteed-choke-flux",
];

/// The named output of a point (SI), if it has one; the unit kind for display.
pub fn output(p: &PointOutputs, name: &str) -> Option<f64> {
    match name {
        "critical-flux" => Some(p.critical_flux),
        "critical-constant" => Some(p.critical_constant),
        "aspect-ratio" => Some(p.aspect_ratio),
        "solved" => p.solved,
        "flux-ratio" => p.flux_ratio,
        "min-gap" => p.min_gap,
        "bulge-height" => p.bulge_height,
        "choke-time" => p.choke_time,
        "rated-flux" => p.rated_flux,
        "guaranteed-choke-flux" => p.guaranteed_choke_flux,
        _ => None,
    }
}

/// The kind of quantity an output is (None: dimensionless).
pub fn output_kind(name: &str, solved: Option<Param>) -> Option<Kind> {
    match name {
        "critical-flux" | "rated-flux" | "guaranteed-choke-flux" => Some(Kind::Flux),
        "min-gap" | "bulge-height" => Some(Kind::Length),
        "choke-time" => Some(Kind::Time),
        "solved" => solved.map(Param::kind),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn query() -> Query {
        let mut q = Query::default();
        q.apply_preset(crate::materials::preset("pnas-small").expect("preset"));
        q.flux = Some(20e-6 / 60.0);
        q
    }

    #[test]
    fn each_point_is_the_single_query_at_its_inputs() {
        let s = crate::surrogate::Surrogates::embedded();
        let q = query();
        let axes = [
            parse_axis("gap=60um..140um", 5, true).expect("axis"),
            parse_axis("depth=1mm..3mm", 3, false).expect("axis"),
        ];
        let sw = sweep(&q, &axes, s).expect("sweep");
        assert_eq!(sw.points.len(), 15);
        for p in &sw.points {
            let single = evaluate(
                &with_input(
                    &with_input(&q, axes[0].input, p.inputs[0]),
                    axes[1].input,
                    p.inputs[1],
                ),
                s,
            )
            .expect("query");
            let o = p.outputs.as_ref().expect("outputs");
            assert_eq!(o.critical_flux, single.cutoff.critical_flux);
            assert_eq!(o.critical_flux_error, single.cutoff.critical_flux_error);
            assert_eq!(
                o.flux_ratio,
                single.operating.as_ref().map(|x| x.flux_ratio)
            );
            assert_eq!(o.min_gap, single.operating.as_ref().and_then(|x| x.min_gap));
            assert_eq!(
                o.choke_time,
                single
                    .operating
                    .as_ref()
                    .and_then(|x| x.choke_time.map(|t| t.seconds))
            );
        }
        // The axis ends are exactly the range as parsed; log steps have a constant ratio.
        let v = axes[0].values();
        assert_eq!((v[0], v[4]), (axes[0].low, axes[0].high));
        assert!((v[0] / 60e-6 - 1.0).abs() < 1e-15);
        assert!((v[2] / v[1] - v[1] / v[0]).abs() < 1e-12);
    }

    #[test]
    fn a_point_outside_the_range_keeps_its_error_and_the_rest_go_on() {
        let s = crate::surrogate::Surrogates::embedded();
        // A = R_o/d from 0.05 to 15: the smallest radii are below the solver's range.
        let axes = [parse_axis("radius=0.1mm..30mm", 4, true).expect("axis")];
        let sw = sweep(&query(), &axes, s).expect("sweep");
        assert!(sw.points.iter().any(|p| p.outputs.is_some()));
        for p in &sw.points {
            assert_eq!(p.outputs.is_none(), p.error.is_some());
        }
    }
}
