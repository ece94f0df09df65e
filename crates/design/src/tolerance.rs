//! The tolerance analysis: tolerances as typed (`gap=5um`, `modulus=10%`, and the slab's
//! `bulk-modulus=20%` / `poisson=0.00005`), their bounds, and the worst-case band of Q_c
//! over the tolerance box (every corner, the middle too for radius and depth).

use crate::calc::{Design, Param, SlabMaterial, cutoff};
use crate::error::DesignError;
use crate::units::{self, Kind, UnitSystem};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// Bounds of one input for the tolerance analysis (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    pub parameter: Param,
    pub low: f64,
    pub high: f64,
    /// Where it came from (`--tol`, or a named material's range).
    pub source: &'static str,
    /// How it is distributed for sampling (`--samples`); the worst case uses `[low, high]`.
    pub distribution: Distribution,
}

/// The distribution of a toleranced input when designs are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Distribution {
    /// Uniform over `[low, high]` (the box; what `gap=5um` means).
    #[default]
    Uniform,
    /// Normal about the nominal value with standard deviation `sigma` (SI), truncated at
    /// `+/- 3 sigma`, which is also the worst-case box (`gap=normal:2um`).
    Normal { sigma: f64 },
}

impl Distribution {
    pub fn is_uniform(&self) -> bool {
        matches!(self, Distribution::Uniform)
    }
}

/// Standard deviations at which a normal tolerance is truncated; the worst-case box is
/// the nominal value `+/- NORMAL_TRUNCATION sigma` (99.73 % of the untruncated law).
pub const NORMAL_TRUNCATION: f64 = 3.0;

/// How a tolerance was written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ToleranceSpec {
    /// `+/- x %` of the nominal value.
    Relative(f64),
    /// `+/- x` in SI.
    Absolute(f64),
    /// Normal with a standard deviation of `x` times the nominal value (`modulus=normal:5%`).
    NormalRelative(f64),
    /// Normal with a standard deviation of `x` in SI (`gap=normal:2um`).
    NormalAbsolute(f64),
}

/// A tolerance on the slab's bulk response, as typed: on the bulk modulus (relative or in
/// pascals) or on the Poisson ratio (absolute).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlabTolerance {
    BulkModulus(ToleranceSpec),
    Poisson(f64),
}

/// A tolerance on the slab's bulk modulus or Poisson ratio: `bulk-modulus=20%`,
/// `bulk-modulus=0.2GPa`, `poisson=0.00005`. `None` if `text` names another parameter.
pub fn parse_slab_tolerance(text: &str) -> Option<Result<SlabTolerance, DesignError>> {
    let (name, value) = text.split_once('=')?;
    let name = name.trim().to_ascii_lowercase().replace('_', "-");
    let bad = |reason: String| DesignError::Input {
        field: "tol",
        given: units::clip(text),
        reason,
    };
    let v = value.trim();
    let spec = match name.as_str() {
        "bulk-modulus" | "k" => match v.strip_suffix('%') {
            Some(p) => p
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| (0.0..100.0).contains(x))
                .map(|x| SlabTolerance::BulkModulus(ToleranceSpec::Relative(x / 100.0)))
                .ok_or_else(|| bad("a relative tolerance must be in [0, 100) %".into())),
            None => units::parse("tol", Kind::Pressure, v)
                .map(|x| SlabTolerance::BulkModulus(ToleranceSpec::Absolute(x))),
        },
        "poisson" | "nu" => v
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && (0.0..0.05).contains(x))
            .map(SlabTolerance::Poisson)
            .ok_or_else(|| {
                bad("a Poisson-ratio tolerance is a number in [0, 0.05), e.g. 0.00005".into())
            }),
        _ => return None,
    };
    Some(spec)
}

/// The range of the slab's material under a tolerance: `(stiffest, softest)` bulk response.
/// The tolerance must be on the quantity the slab was given by.
pub fn slab_range(
    design: &Design,
    tolerance: SlabTolerance,
) -> Result<(SlabMaterial, SlabMaterial), DesignError> {
    let needs = |what: &str| DesignError::Conflict {
        field: "tol",
        reason: match design.slab {
            SlabMaterial::Incompressible => {
                format!("a {what} tolerance needs --{what} (the nominal value)")
            }
            _ => format!(
                "a {what} tolerance needs the slab given by --{what}, not by the other of --bulk-modulus and --poisson"
            ),
        },
    };
    match (design.slab, tolerance) {
        (SlabMaterial::BulkModulus(k), SlabTolerance::BulkModulus(s)) => {
            let d = match s {
                // The slab's tolerance is parsed as a half-width only (no normal law).
                ToleranceSpec::Relative(r) | ToleranceSpec::NormalRelative(r) => r * k,
                ToleranceSpec::Absolute(x) | ToleranceSpec::NormalAbsolute(x) => x,
            };
            if d >= k {
                return Err(DesignError::Input {
                    field: "tol",
                    given: units::format(Kind::Pressure, d, UnitSystem::Engineering),
                    reason: "the bulk-modulus tolerance must be smaller than the bulk modulus"
                        .into(),
                });
            }
            Ok((
                SlabMaterial::BulkModulus(k + d),
                SlabMaterial::BulkModulus(k - d),
            ))
        }
        (SlabMaterial::Poisson(nu), SlabTolerance::Poisson(d)) => Ok((
            SlabMaterial::Poisson((nu + d).min(0.5)),
            SlabMaterial::Poisson(nu - d),
        )),
        (_, SlabTolerance::BulkModulus(_)) => Err(needs("bulk-modulus")),
        (_, SlabTolerance::Poisson(_)) => Err(needs("poisson")),
    }
}

/// Parses `name=value` where value is `5%` or a quantity (`5um`): plus or minus that,
/// uniform for sampling; `uniform:5um` says the same explicitly; `normal:2um` (or
/// `normal:5%`) is a normal law with that standard deviation, truncated at 3 sigma.
pub fn parse_tolerance(text: &str) -> Result<(Param, ToleranceSpec), DesignError> {
    let bad = |reason: String| DesignError::Input {
        field: "tol",
        given: units::clip(text),
        reason,
    };
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| bad("expected name=value, e.g. gap=5um or modulus=10%".into()))?;
    let p = Param::parse(name).ok_or_else(|| {
        bad(format!(
            "unknown parameter `{}`; expected radius, depth, gap, modulus or viscosity",
            units::clip(name.trim())
        ))
    })?;
    // `gap=5um`, `gap=±5um`, `gap=+-5um` and `gap=+/-5um` all mean plus or minus 5 µm.
    let v = value.trim();
    let v = ["±", "+/-", "+-"]
        .iter()
        .find_map(|sign| v.strip_prefix(sign))
        .unwrap_or(v)
        .trim();
    let lower = v.to_ascii_lowercase();
    let (normal, v) = if lower.starts_with("normal:") {
        (true, v["normal:".len()..].trim())
    } else if lower.starts_with("uniform:") {
        (false, v["uniform:".len()..].trim())
    } else if let Some((shape, _)) = v.split_once(':') {
        return Err(bad(format!(
            "unknown distribution `{}`; expected uniform:HALF-WIDTH or normal:SIGMA (e.g. gap=normal:2um)",
            units::clip(shape.trim())
        )));
    } else {
        (false, v)
    };
    if let Some(pct) = v.strip_suffix('%') {
        let x: f64 = pct
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{}` is not a percentage", units::clip(v))))?;
        if !(0.0..100.0).contains(&x) {
            return Err(bad("a relative tolerance must be in [0, 100) %".into()));
        }
        return Ok((
            p,
            if normal {
                ToleranceSpec::NormalRelative(x / 100.0)
            } else {
                ToleranceSpec::Relative(x / 100.0)
            },
        ));
    }
    let x = units::parse("tol", p.kind(), v).map_err(|e| match e {
        DesignError::Input { reason, .. } => {
            bad(format!("{} (or a percentage such as 10%)", reason))
        }
        other => other,
    })?;
    Ok((
        p,
        if normal {
            ToleranceSpec::NormalAbsolute(x)
        } else {
            ToleranceSpec::Absolute(x)
        },
    ))
}

/// The half-width of the band a tolerance `spec` puts around `nominal`, and how a sample
/// is drawn within it (a normal tolerance is truncated at [`NORMAL_TRUNCATION`] sigma).
pub(crate) fn spread_of(spec: ToleranceSpec, nominal: f64) -> (f64, Distribution) {
    match spec {
        ToleranceSpec::Relative(r) => (r * nominal, Distribution::Uniform),
        ToleranceSpec::Absolute(x) => (x, Distribution::Uniform),
        ToleranceSpec::NormalRelative(r) => (
            NORMAL_TRUNCATION * r * nominal,
            Distribution::Normal { sigma: r * nominal },
        ),
        ToleranceSpec::NormalAbsolute(x) => {
            (NORMAL_TRUNCATION * x, Distribution::Normal { sigma: x })
        }
    }
}

impl Tolerance {
    pub fn from_spec(p: Param, spec: ToleranceSpec, nominal: f64) -> Result<Self, DesignError> {
        let (delta, distribution) = spread_of(spec, nominal);
        if delta >= nominal {
            return Err(DesignError::Input {
                field: "tol",
                given: format!(
                    "{}={}",
                    p.name(),
                    units::format(p.kind(), delta, UnitSystem::Engineering)
                ),
                reason: format!(
                    "the tolerance{} must be smaller than the nominal {} ({})",
                    if distribution.is_uniform() {
                        ""
                    } else {
                        " (3 standard deviations for a normal one)"
                    },
                    p.name(),
                    units::format(p.kind(), nominal, UnitSystem::Engineering)
                ),
            });
        }
        Ok(Self {
            parameter: p,
            low: nominal - delta,
            high: nominal + delta,
            source: "--tol",
            distribution,
        })
    }
}

/// The worst case of Q_c over the tolerances.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceBand {
    pub tolerances: Vec<Tolerance>,
    /// The slab's bulk response varied over `(stiffest, softest)`, if a tolerance was given.
    pub slab: Option<(SlabMaterial, SlabMaterial)>,
    /// The inlet offset varied over `(nearest, farthest)` from the centre (m), if a
    /// tolerance was given.
    pub inlet_offset: Option<(f64, f64)>,
    /// Smallest and largest Q_c over the tolerance box (m^3/s).
    pub critical_flux_min: f64,
    pub critical_flux_max: f64,
    /// The designs where they occur.
    pub design_min: Design,
    pub design_max: Design,
    /// Below this flux no design in the box chokes, even at the low edge of the
    /// surrogate's band (m^3/s).
    pub rated_flux: f64,
    /// Above this flux every design in the box chokes, even at the high edge (m^3/s).
    pub guaranteed_choke_flux: f64,
    /// Designs evaluated.
    pub evaluations: usize,
}

/// Worst case over the box: every corner, plus the middle for radius and depth (Q_c can
/// have an interior extremum in them through C(A)).
pub fn tolerance_band(
    design: &Design,
    tolerances: &[Tolerance],
    s: &Surrogates,
) -> Result<ToleranceBand, DesignError> {
    tolerance_band_with_slab(design, tolerances, None, s)
}

/// [`tolerance_band`] with the slab's bulk response also varied over `slab` (its two
/// ends: `C(A, kappa)` is monotone in `kappa`). Beyond `kappa*` anywhere in the box the
/// design is refused: some device within the tolerances would not cut off.
pub fn tolerance_band_with_slab(
    design: &Design,
    tolerances: &[Tolerance],
    slab: Option<(SlabMaterial, SlabMaterial)>,
    s: &Surrogates,
) -> Result<ToleranceBand, DesignError> {
    tolerance_band_with(design, tolerances, slab, None, s)
}

/// Points at which an inlet offset's range is scanned: C(A, eps) need not be monotone in
/// eps (at A = 30 it has a minimum near eps = 0.3), so the ends alone could miss the
/// worst case; 11 points resolve the tabulated curves' extrema to within 1e-4 of C.
pub const OFFSET_SCAN: usize = 11;

/// [`tolerance_band_with_slab`] with the inlet offset also varied over `offset` (m,
/// nearest and farthest from the centre), scanned at [`OFFSET_SCAN`] points.
pub fn tolerance_band_with(
    design: &Design,
    tolerances: &[Tolerance],
    slab: Option<(SlabMaterial, SlabMaterial)>,
    offset: Option<(f64, f64)>,
    s: &Surrogates,
) -> Result<ToleranceBand, DesignError> {
    let slabs: Vec<SlabMaterial> = match slab {
        Some((a, b)) => vec![a, b],
        None => vec![design.slab],
    };
    let offsets: Vec<f64> = match offset {
        Some((lo, hi)) => (0..OFFSET_SCAN)
            .map(|i| lo + (hi - lo) * i as f64 / (OFFSET_SCAN - 1) as f64)
            .collect(),
        None => vec![design.inlet_offset],
    };
    let levels: Vec<Vec<f64>> = tolerances
        .iter()
        .map(|t| match t.parameter {
            Param::Radius | Param::Depth => vec![t.low, design.get(t.parameter), t.high],
            _ => vec![t.low, t.high],
        })
        .collect();
    let corners: usize = levels.iter().map(Vec::len).product();
    let per_offset = corners * slabs.len();
    let total = per_offset * offsets.len();
    let mut best_min = (f64::INFINITY, *design, 0.0);
    let mut best_max = (f64::NEG_INFINITY, *design, 0.0);
    for k in 0..total {
        let mut d = *design;
        d.slab = slabs[(k % per_offset) / corners];
        d.inlet_offset = offsets[k / per_offset];
        d.validate()?;
        let mut idx = k % corners;
        for (t, l) in tolerances.iter().zip(&levels) {
            d.set(t.parameter, l[idx % l.len()]);
            idx /= l.len();
        }
        let cut = cutoff(&d, s).map_err(|e| match e {
            DesignError::Compressibility(c) => DesignError::Conflict {
                field: "tol",
                reason: format!("a device within the tolerances has {c}"),
            },
            e => e,
        })?;
        let q = cut.critical_flux;
        let rel = cut.critical_constant.relative_error();
        if q < best_min.0 {
            best_min = (q, d, rel);
        }
        if q > best_max.0 {
            best_max = (q, d, rel);
        }
    }
    Ok(ToleranceBand {
        slab,
        inlet_offset: offset,
        tolerances: tolerances.to_vec(),
        critical_flux_min: best_min.0,
        critical_flux_max: best_max.0,
        design_min: best_min.1,
        design_max: best_max.1,
        rated_flux: best_min.0 * (1.0 - best_min.2),
        guaranteed_choke_flux: best_max.0 * (1.0 + best_max.2),
        evaluations: total,
    })
}
