//! Tolerance analysis by sampling: designs drawn from the tolerances' distributions by a
//! seeded, randomly shifted Halton sequence (quasi-random, reproducible), each evaluated
//! with the surrogate; the statistics of Q_c (mean, standard deviation, percentiles), the
//! probability of choking at the operating flux, and first-order sensitivity indices
//! (each input's share of the variance of Q_c).
//!
//! The sampled box is the worst-case box ([`crate::tolerance::tolerance_band`]): a uniform
//! tolerance is sampled over `[low, high]`, a normal one is truncated at its `+/- 3 sigma`
//! box, and the slab's bulk response (if toleranced) is uniform between its two ends. So
//! every sample lies inside the worst-case band; [`Sampled::outside_band`] counts any that
//! do not, and a front end must say so.

use crate::calc::{Design, Param, SlabMaterial, cutoff};
use crate::error::DesignError;
use crate::tolerance::{Distribution, NORMAL_TRUNCATION, Tolerance, ToleranceBand};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// The percentiles reported (in per cent).
pub const PERCENTILES: [f64; 5] = [0.1, 1.0, 50.0, 99.0, 99.9];

/// Most samples accepted in one analysis.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Fewest samples accepted: below about a hundred the percentiles and the binned indices
/// (at least two bins of four) say nothing.
pub const MIN_SAMPLES: usize = 100;

/// The default seed of `--samples` (any fixed value: the result is reproducible).
pub const DEFAULT_SEED: u64 = 1;

/// Halton bases: the first primes, one per sampled input (five design inputs and the
/// slab's bulk response).
const BASES: [u64; 6] = [2, 3, 5, 7, 11, 13];

/// How many designs to draw, and the seed of the sequence's random shift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SampleSpec {
    pub samples: usize,
    pub seed: u64,
}

/// One sampled input's first-order sensitivity index.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SensitivityIndex {
    /// The input (`gap`, ..., or `slab` for the bulk response).
    pub input: &'static str,
    /// `S_i = Var(E[Q_c | x_i]) / Var(Q_c)`.
    pub first_order: f64,
}

/// The result of sampling the tolerances.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sampled {
    pub samples: usize,
    pub seed: u64,
    /// Mean and standard deviation of Q_c (m^3/s).
    pub mean: f64,
    pub std_dev: f64,
    /// `(percent, Q_c)` for [`PERCENTILES`] (m^3/s).
    pub percentiles: Vec<(f64, f64)>,
    /// Smallest and largest sampled Q_c (m^3/s).
    pub min: f64,
    pub max: f64,
    /// At the operating flux: the fraction of sampled devices whose Q_c is below it (they
    /// choke), and the same fraction with every device's C(A) at the low and at the high
    /// edge of the surrogate's band (`low` uses the high edge: fewest choke).
    pub choke_probability: Option<f64>,
    pub choke_probability_range: Option<(f64, f64)>,
    /// First-order indices, one per sampled input (binned given-data estimator, below).
    pub sensitivity: Vec<SensitivityIndex>,
    /// Samples outside the worst-case band (0 unless the band missed an interior extremum).
    pub outside_band: usize,
    /// Every sampled Q_c (m^3/s), in draw order, for histograms.
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// SplitMix64 (Steele, Lea & Flood 2014): the seed's stream of shifts.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random shifts of the Halton sequence's `dims` coordinates from the spec's seed,
/// after checking the sample count and that there are from one to six inputs.
pub(crate) fn checked_shifts(spec: SampleSpec, dims: usize) -> Result<Vec<f64>, DesignError> {
    let SampleSpec { samples, seed } = spec;
    if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&samples) {
        return Err(DesignError::Input {
            field: "samples",
            given: samples.to_string(),
            reason: format!("must be an integer from {MIN_SAMPLES} to {MAX_SAMPLES}"),
        });
    }
    if dims == 0 {
        return Err(DesignError::Missing {
            field: "tol (sampling needs at least one tolerance)",
        });
    }
    if dims > BASES.len() {
        return Err(DesignError::Conflict {
            field: "tol",
            reason: format!("at most {} toleranced inputs can be sampled", BASES.len()),
        });
    }
    let mut state = seed;
    Ok((0..dims)
        .map(|_| (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64)
        .collect())
}

/// The radical inverse of `index` in `base` (van der Corput).
fn radical_inverse(mut index: u64, base: u64) -> f64 {
    let (mut x, mut f) = (0.0, 1.0 / base as f64);
    while index > 0 {
        x += (index % base) as f64 * f;
        index /= base;
        f /= base as f64;
    }
    x
}

/// Point `index` of the Halton sequence in `dims` dimensions, shifted modulo 1 by
/// `shifts` (Cranley–Patterson rotation) and kept strictly inside (0, 1).
pub(crate) fn halton(index: u64, shifts: &[f64]) -> impl Iterator<Item = f64> + '_ {
    shifts.iter().zip(BASES).map(move |(s, b)| {
        let u = (radical_inverse(index, b) + s).fract();
        u.clamp(1e-15, 1.0 - 1e-15)
    })
}

/// The standard normal quantile (Acklam's rational approximation, relative error below
/// 1.2e-9: P. J. Acklam, "An algorithm for computing the inverse normal cumulative
/// distribution function", 2003).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let low = 0.02425;
    if p < low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -normal_quantile(1.0 - p)
    }
}

/// `Phi(-NORMAL_TRUNCATION)` for `NORMAL_TRUNCATION = 3`, the standard normal's mass below
/// -3 sigma (Abramowitz & Stegun, Table 26.1:
/// `1 - Phi(3) = 1.349898e-3`).
const PHI_MINUS_3: f64 = 1.349_898_031_630_094_5e-3;
const _: () = assert!(NORMAL_TRUNCATION == 3.0, "PHI_MINUS_3 is Phi(-3)");

/// The value of a toleranced input at the unit-interval coordinate `u`.
fn draw(t: &Tolerance, nominal: f64, u: f64) -> f64 {
    draw_between(t.low, t.high, t.distribution, nominal, u)
}

/// The value at the unit-interval coordinate `u` of an input over `[low, high]` with
/// `distribution` about `nominal` (a normal one truncated at its `+/- 3 sigma` box).
pub(crate) fn draw_between(
    low: f64,
    high: f64,
    distribution: Distribution,
    nominal: f64,
    u: f64,
) -> f64 {
    match distribution {
        Distribution::Uniform => low + u * (high - low),
        Distribution::Normal { sigma } => {
            // Truncated at +/- 3 sigma: u maps onto [Phi(-3), Phi(3)].
            let p = PHI_MINUS_3 + u * (1.0 - 2.0 * PHI_MINUS_3);
            (nominal + sigma * normal_quantile(p)).clamp(low, high)
        }
    }
}

/// The slab's bulk response at `u` between its two ends (uniform in the given quantity).
fn draw_slab((a, b): (SlabMaterial, SlabMaterial), u: f64) -> SlabMaterial {
    match (a, b) {
        (SlabMaterial::BulkModulus(x), SlabMaterial::BulkModulus(y)) => {
            SlabMaterial::BulkModulus(x + u * (y - x))
        }
        (SlabMaterial::Poisson(x), SlabMaterial::Poisson(y)) => {
            SlabMaterial::Poisson(x + u * (y - x))
        }
        (a, _) => a,
    }
}

/// The `q`-th quantile (0..1) of sorted `v` (linear between order statistics).
pub(crate) fn quantile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let h = q * (n - 1) as f64;
    let k = (h.floor() as usize).min(n - 2);
    sorted[k] + (h - k as f64) * (sorted[k + 1] - sorted[k])
}

/// First-order index of the input `x` for the output `y` by the binned given-data
/// estimator (Plischke, Borgonovo & Smith 2013): sort by `x`, cut into `M` equal-count
/// bins (`M = sqrt(N)/4`, between 2 and 50), `S = sum_m n_m (mean_m - mean)^2 / (N Var)`,
/// less its expectation for an input that does not matter, `(M - 1)/N`, and clipped to
/// [0, 1]. Uses only the samples already drawn.
pub fn first_order_index(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 8 {
        return f64::NAN;
    }
    let mean = y[..n].iter().sum::<f64>() / n as f64;
    let var = y[..n].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
    if var <= 0.0 {
        return 0.0;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let bins = (((n as f64).sqrt() / 4.0).round() as usize).clamp(2, 50);
    let mut between = 0.0;
    for m in 0..bins {
        let (lo, hi) = (m * n / bins, (m + 1) * n / bins);
        if hi <= lo {
            continue;
        }
        let bin_mean = order[lo..hi].iter().map(|&k| y[k]).sum::<f64>() / (hi - lo) as f64;
        between += (hi - lo) as f64 * (bin_mean - mean).powi(2);
    }
    let s = between / (n as f64 * var) - (bins - 1) as f64 / n as f64;
    s.clamp(0.0, 1.0)
}

/// Samples `spec.samples` designs from the tolerances (and the slab's range) around
/// `design` with `spec.seed`, evaluates Q_c of each with the surrogate, and compares with `band` and the
/// operating flux `flux`.
pub fn sample(
    design: &Design,
    tolerances: &[Tolerance],
    slab: Option<(SlabMaterial, SlabMaterial)>,
    band: Option<&ToleranceBand>,
    flux: Option<f64>,
    spec: SampleSpec,
    s: &Surrogates,
) -> Result<Sampled, DesignError> {
    let samples = spec.samples;
    let dims = tolerances.len() + usize::from(slab.is_some());
    let shifts = checked_shifts(spec, dims)?;
    let mut inputs: Vec<Vec<f64>> = vec![Vec::with_capacity(samples); dims];
    let mut values = Vec::with_capacity(samples);
    let mut rel_err = Vec::with_capacity(samples);
    for k in 0..samples {
        let mut d = *design;
        for (j, u) in halton(k as u64 + 1, &shifts).enumerate() {
            if j < tolerances.len() {
                let t = &tolerances[j];
                let v = draw(t, design.get(t.parameter), u);
                d.set(t.parameter, v);
                inputs[j].push(v);
            } else if let Some(range) = slab {
                d.slab = draw_slab(range, u);
                inputs[j].push(u);
            }
        }
        let cut = cutoff(&d, s).map_err(|e| match e {
            DesignError::Compressibility(c) => DesignError::Conflict {
                field: "tol",
                reason: format!("a sampled device has {c}"),
            },
            e => e,
        })?;
        values.push(cut.critical_flux);
        rel_err.push(cut.critical_constant.relative_error());
    }
    let names = tolerances
        .iter()
        .map(|t| t.parameter.name())
        .chain(slab.map(|_| "slab"));
    Ok(Sampled::of_draws(
        spec,
        values,
        names.zip(inputs).collect(),
        band.map(|b| (b.critical_flux_min, b.critical_flux_max)),
        flux.map(|q| (q, rel_err)),
    ))
}

impl Sampled {
    /// The statistics of `values`, the cutoffs (m^3/s) of the designs drawn by `spec`
    /// from the sampled `inputs` (each by name with its drawn values): the one summary of
    /// the radial and the channel fuse. `band` is the worst case (min, max) the samples
    /// are checked against; `choke`, the operating flux with each sample's relative band
    /// of C, gives the share of devices that choke there.
    pub(crate) fn of_draws(
        spec: SampleSpec,
        values: Vec<f64>,
        inputs: Vec<(&'static str, Vec<f64>)>,
        band: Option<(f64, f64)>,
        choke: Option<(f64, Vec<f64>)>,
    ) -> Sampled {
        let SampleSpec { samples, seed } = spec;
        let n = samples as f64;
        let mean = values.iter().sum::<f64>() / n;
        let std_dev = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        let percentiles = PERCENTILES
            .iter()
            .map(|p| (*p, quantile(&sorted, p / 100.0)))
            .collect();
        let fraction =
            |f: &dyn Fn(usize) -> bool| (0..samples).filter(|&k| f(k)).count() as f64 / n;
        let choke_probability = choke.as_ref().map(|(q, _)| fraction(&|k| values[k] < *q));
        let choke_probability_range = choke.as_ref().map(|(q, rel_err)| {
            (
                fraction(&|k| values[k] * (1.0 + rel_err[k]) < *q),
                fraction(&|k| values[k] * (1.0 - rel_err[k]) < *q),
            )
        });
        let sensitivity = inputs
            .iter()
            .map(|(name, x)| SensitivityIndex {
                input: name,
                first_order: first_order_index(x, &values),
            })
            .collect();
        let outside_band = band.map_or(0, |(lo, hi)| {
            let tol = 1e-12 * hi;
            values
                .iter()
                .filter(|v| **v < lo - tol || **v > hi + tol)
                .count()
        });
        Sampled {
            samples,
            seed,
            mean,
            std_dev,
            percentiles,
            min: sorted[0],
            max: sorted[samples - 1],
            choke_probability,
            choke_probability_range,
            sensitivity,
            outside_band,
            values,
        }
    }
}

/// Which parameter a sensitivity entry names, if a design input.
pub fn sensitivity_param(index: &SensitivityIndex) -> Option<Param> {
    Param::parse(index.input)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normal_quantile_inverts_known_values() {
        // Phi(1.959963985) = 0.975, Phi(-2.326347874) = 0.01, Phi(3) = 1 - 1.349898e-3.
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(0.01) + 2.326_347_874).abs() < 1e-8);
        assert!((normal_quantile(1.0 - PHI_MINUS_3) - 3.0).abs() < 1e-8);
        assert_eq!(normal_quantile(0.5), 0.0);
    }

    #[test]
    fn halton_points_fill_the_square_evenly() {
        // Every cell of an 8 x 8 grid gets 1/64 of 4096 points to within 8 (one standard
        // deviation of independent random points; their worst cell of 64 misses by ~20).
        let shifts = [0.3, 0.7];
        let mut counts = [[0usize; 8]; 8];
        for k in 1..=4096u64 {
            let p: Vec<f64> = halton(k, &shifts).collect();
            counts[(p[0] * 8.0) as usize][(p[1] * 8.0) as usize] += 1;
        }
        for row in counts {
            for c in row {
                assert!((56..=72).contains(&c), "{c}");
            }
        }
    }

    #[test]
    fn first_order_indices_of_a_linear_model() {
        // y = 3 x1 + x2 + 0 x3 with x uniform on [0, 1]: S = 9/10, 1/10, 0.
        let shifts = [0.1, 0.2, 0.3];
        let mut x = vec![Vec::new(); 3];
        let mut y = Vec::new();
        for k in 1..=100_000u64 {
            let p: Vec<f64> = halton(k, &shifts).collect();
            y.push(3.0 * p[0] + p[1]);
            for j in 0..3 {
                x[j].push(p[j]);
            }
        }
        let s: Vec<f64> = x.iter().map(|xi| first_order_index(xi, &y)).collect();
        assert!((s[0] - 0.9).abs() < 0.005, "{s:?}");
        assert!((s[1] - 0.1).abs() < 0.005, "{s:?}");
        assert!(s[2] < 0.005, "{s:?}");
    }
}
