// The fits themselves (feature `fit`): least squares by linfa on a Chebyshev basis,
// leave-one-out selection of the shift and the degree, and the operating-point tensor fit
// with leave-one-branch-out. Evaluating the fitted models (`super`) does not need them.

use super::*;
use linfa::Dataset;
use linfa::traits::Fit;
use linfa_linear::LinearRegression;
use ndarray::{Array1, Array2};

/// Chebyshev polynomials `T_0..T_degree` at `x` in [-1, 1], into `out`.
fn chebyshev_row(x: f64, degree: usize, out: &mut [f64]) {
    out[0] = 1.0;
    if degree >= 1 {
        out[1] = x;
    }
    for k in 2..=degree {
        out[k] = 2.0 * x * out[k - 1] - out[k - 2];
    }
}

/// Least squares by linfa (no intercept: `T_0` is a feature).
fn least_squares(
    quantity: &'static str,
    features: Array2<f64>,
    targets: Array1<f64>,
) -> Result<Vec<f64>, FitError> {
    let data = Dataset::new(features, targets);
    let model = LinearRegression::new()
        .with_intercept(false)
        .fit(&data)
        .map_err(|e| FitError::LeastSquares {
            quantity,
            reason: e.to_string(),
        })?;
    let params = model.params().to_vec();
    if params.iter().any(|p| !p.is_finite()) {
        return Err(FitError::LeastSquares {
            quantity,
            reason: "non-finite coefficients".into(),
        });
    }
    Ok(params)
}

fn design_matrix(xs: &[f64], degree: usize, skip: Option<usize>) -> Array2<f64> {
    let n = xs.len() - usize::from(skip.is_some());
    let mut m = Array2::zeros((n, degree + 1));
    let mut row = vec![0.0; degree + 1];
    let mut r = 0;
    for (i, &x) in xs.iter().enumerate() {
        if Some(i) == skip {
            continue;
        }
        chebyshev_row(x, degree, &mut row);
        for (k, v) in row.iter().enumerate() {
            m[(r, k)] = *v;
        }
        r += 1;
    }
    m
}

fn targets(ys: &[f64], skip: Option<usize>) -> Array1<f64> {
    ys.iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != skip)
        .map(|(_, y)| *y)
        .collect()
}

/// The rows' feature values mapped onto [-1, 1], and the range of `t` that maps there.
fn mapped(aspects: &[f64], shift: f64) -> (Vec<f64>, f64, f64) {
    let ts: Vec<f64> = aspects.iter().map(|&a| inverse_shifted(a, shift)).collect();
    let t_min = ts.iter().copied().fold(f64::INFINITY, f64::min);
    let t_max = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xs = ts
        .iter()
        .map(|t| 2.0 * (t - t_min) / (t_max - t_min) - 1.0)
        .collect();
    (xs, t_min, t_max)
}

/// Relative error of each row predicted by the fit to all the other rows.
fn leave_one_out(
    quantity: &'static str,
    xs: &[f64],
    ys: &[f64],
    degree: usize,
) -> Result<Vec<f64>, FitError> {
    (0..xs.len())
        .map(|i| {
            let c = least_squares(
                quantity,
                design_matrix(xs, degree, Some(i)),
                targets(ys, Some(i)),
            )?;
            Ok(((clenshaw(&c, xs[i]) - ys[i]).exp() - 1.0).abs())
        })
        .collect()
}

/// Per-row leave-one-out relative errors of a given series (its shift and degree), for
/// reports of an already selected model.
pub fn leave_one_out_errors(
    quantity: &'static str,
    aspects: &[f64],
    values: &[f64],
    model: &SeriesModel,
) -> Result<Vec<f64>, FitError> {
    let (xs, _, _) = mapped(aspects, model.shift);
    let ys: Vec<f64> = values.iter().map(|v| v.ln()).collect();
    leave_one_out(
        quantity,
        &xs,
        &ys,
        model.coefficients.len().saturating_sub(1),
    )
}

/// The shifts `k` tried for `t = 1/(A + k)`.
pub(crate) const SHIFTS: &[f64] = &[1.0, 1.5, 2.0, 2.5, 3.0, 4.0];

/// Fits `ln y(A)` for every shift in `shifts` and degree up to `max_degree` (and at most
/// `n - 8`, so each leave-one-out fit stays overdetermined), keeping the candidate with
/// the smallest maximum leave-one-out error.
pub(crate) fn fit_series(
    quantity: &'static str,
    aspects: &[f64],
    values: &[f64],
    shifts: &[f64],
    max_degree: usize,
) -> Result<SeriesFit, FitError> {
    let n = aspects.len();
    for (&a, &v) in aspects.iter().zip(values) {
        if !(v > 0.0 && v.is_finite()) {
            return Err(FitError::NotPositive {
                quantity,
                aspect: a,
                value: v,
            });
        }
    }
    let top = max_degree.min(n.saturating_sub(8));
    if top < 2 {
        return Err(FitError::TooFewPoints {
            quantity,
            points: n,
        });
    }
    let ys: Vec<f64> = values.iter().map(|v| v.ln()).collect();
    let mut candidates: Vec<(Candidate, SeriesModel, Vec<f64>)> = Vec::new();
    for &shift in shifts {
        let (xs, t_min, t_max) = mapped(aspects, shift);
        for degree in 2..=top {
            let loo = leave_one_out(quantity, &xs, &ys, degree)?;
            let coefficients = least_squares(
                quantity,
                design_matrix(&xs, degree, None),
                targets(&ys, None),
            )?;
            candidates.push((
                Candidate {
                    shift,
                    degree,
                    loo_max_relative: loo.iter().copied().fold(0.0, f64::max),
                },
                SeriesModel {
                    shift,
                    t_min,
                    t_max,
                    coefficients,
                },
                loo,
            ));
        }
    }
    candidates.sort_by(|a, b| a.0.loo_max_relative.total_cmp(&b.0.loo_max_relative));
    let (best, model, loo) = candidates.first().cloned().ok_or(FitError::TooFewPoints {
        quantity,
        points: n,
    })?;
    let rows: Vec<[f64; 5]> = (0..n)
        .map(|i| {
            let fitted = model.value(aspects[i]);
            [
                aspects[i],
                values[i],
                fitted,
                fitted / values[i] - 1.0,
                loo[i],
            ]
        })
        .collect();
    Ok(SeriesFit {
        quantity,
        degree: best.degree,
        loo_max_relative: best.loo_max_relative,
        loo_rms_relative: (loo.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt(),
        residual_max_relative: rows.iter().map(|r| r[3].abs()).fold(0.0, f64::max),
        rows,
        candidates: candidates.iter().take(5).map(|c| c.0.clone()).collect(),
        model,
    })
}

/// One point of branch data for the fit.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BranchSample {
    pub aspect: f64,
    pub flux_ratio: f64,
    /// `beta/beta_c` of the branch.
    pub relative_bulge: f64,
}

fn branch_features(
    samples: &[&BranchSample],
    shift: f64,
    t_min: f64,
    t_max: f64,
    du: usize,
    dt: usize,
) -> Array2<f64> {
    let mut m = Array2::zeros((samples.len(), (du + 1) * (dt + 1)));
    let mut ru = vec![0.0; du + 1];
    let mut rt = vec![0.0; dt + 1];
    for (r, s) in samples.iter().enumerate() {
        let u = (1.0 - s.flux_ratio).max(0.0).sqrt();
        chebyshev_row(2.0 * u - 1.0, du, &mut ru);
        let t = inverse_shifted(s.aspect, shift);
        chebyshev_row(2.0 * (t - t_min) / (t_max - t_min) - 1.0, dt, &mut rt);
        for i in 0..=du {
            for j in 0..=dt {
                m[(r, i * (dt + 1) + j)] = ru[i] * rt[j];
            }
        }
    }
    m
}

/// Fits the branch model with degrees chosen by leave-one-branch-out error over the
/// interior branches.
pub(crate) fn fit_branches(samples: &[BranchSample], shift: f64) -> Result<BranchFit, FitError> {
    const QUANTITY: &str = "operating point";
    let mut aspects: Vec<f64> = samples.iter().map(|s| s.aspect).collect();
    aspects.sort_by(f64::total_cmp);
    aspects.dedup();
    if aspects.len() < 4 || samples.len() < 40 {
        return Err(FitError::TooFewPoints {
            quantity: QUANTITY,
            points: samples.len(),
        });
    }
    let ts: Vec<f64> = aspects.iter().map(|&a| inverse_shifted(a, shift)).collect();
    let t_min = ts.iter().copied().fold(f64::INFINITY, f64::min);
    let t_max = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let fit = |train: &[&BranchSample], du: usize, dt: usize| -> Result<BranchModel, FitError> {
        let x = branch_features(train, shift, t_min, t_max, du, dt);
        let y: Array1<f64> = train.iter().map(|s| s.relative_bulge).collect();
        Ok(BranchModel {
            shift,
            t_min,
            t_max,
            degree_u: du,
            degree_t: dt,
            coefficients: least_squares(QUANTITY, x, y)?,
        })
    };
    let max_dt = (aspects.len() - 3).min(6);
    let mut best: Option<(f64, f64, usize, usize)> = None;
    for du in 3..=9 {
        for dt in 1..=max_dt {
            let mut interior: f64 = 0.0;
            let mut all: f64 = 0.0;
            for (k, &a) in aspects.iter().enumerate() {
                let train: Vec<&BranchSample> = samples.iter().filter(|s| s.aspect != a).collect();
                let model = fit(&train, du, dt)?;
                let err = samples
                    .iter()
                    .filter(|s| s.aspect == a)
                    .map(|s| {
                        (model.relative_bulge(s.aspect, s.flux_ratio) - s.relative_bulge).abs()
                    })
                    .fold(0.0, f64::max);
                all = all.max(err);
                if k > 0 && k + 1 < aspects.len() {
                    interior = interior.max(err);
                }
            }
            if best.is_none_or(|b| interior < b.0) {
                best = Some((interior, all, du, dt));
            }
        }
    }
    let (interior, all, du, dt) = best.ok_or(FitError::TooFewPoints {
        quantity: QUANTITY,
        points: samples.len(),
    })?;
    let refs: Vec<&BranchSample> = samples.iter().collect();
    let model = fit(&refs, du, dt)?;
    let residual_max = samples
        .iter()
        .map(|s| (model.relative_bulge(s.aspect, s.flux_ratio) - s.relative_bulge).abs())
        .fold(0.0, f64::max);
    Ok(BranchFit {
        model,
        lobo_max_interior: interior,
        lobo_max_all: all,
        residual_max,
        points: samples.len(),
        branches: aspects.len(),
    })
}

/// The stable part of each branch as `beta/beta_c` against `Q/Q_c`, with the origin.
pub(crate) fn branch_samples(
    rows: &[softfuse_data::table::BranchRow],
) -> Result<Vec<BranchSample>, FitError> {
    let fail = |reason: String| FitError::Branches { reason };
    let mut aspects: Vec<f64> = rows.iter().map(|r| r.aspect).collect();
    aspects.dedup();
    let mut out = Vec::new();
    for a in aspects {
        let branch: Vec<&softfuse_data::table::BranchRow> =
            rows.iter().filter(|r| r.aspect == a && r.stable).collect();
        let fold = branch
            .iter()
            .max_by(|x, y| x.flux_ratio.total_cmp(&y.flux_ratio))
            .ok_or_else(|| fail(format!("branches: no stable points for A = {a}")))?;
        if (fold.flux_ratio - 1.0).abs() > 1e-9 {
            return Err(fail(format!(
                "branches: the stable branch at A = {a} ends at Q/Q_c = {} instead of at its fold (1)",
                fold.flux_ratio
            )));
        }
        out.push(BranchSample {
            aspect: a,
            flux_ratio: 0.0,
            relative_bulge: 0.0,
        });
        for r in &branch {
            out.push(BranchSample {
                aspect: a,
                flux_ratio: r.flux_ratio,
                relative_bulge: r.bulge_height / fold.bulge_height,
            });
        }
    }
    Ok(out)
}

/// Fits `C(A)`, `beta_c(A)`, `L_BL(A)` and the operating point: the one recipe behind
/// both the embedded models (build script) and run-time refits.
pub fn fit_tables(
    critical: &[softfuse_data::table::CriticalRow],
    branches: &[softfuse_data::table::BranchRow],
) -> Result<TableFits, FitError> {
    let aspects: Vec<f64> = critical.iter().map(|r| r.aspect).collect();
    let column = |f: fn(&softfuse_data::table::CriticalRow) -> f64| {
        critical.iter().map(f).collect::<Vec<_>>()
    };
    let critical_fit = fit_series("c_crit", &aspects, &column(|r| r.c_crit), SHIFTS, 24)?;
    let bulge = fit_series("beta_crit", &aspects, &column(|r| r.beta_crit), SHIFTS, 16)?;
    let layer = fit_series("l_bl", &aspects, &column(|r| r.l_bl), SHIFTS, 16)?;
    let operating = fit_branches(&branch_samples(branches)?, critical_fit.model.shift)?;
    Ok(TableFits {
        critical: critical_fit,
        bulge,
        layer,
        operating,
    })
}

/// The overloads' `s = sqrt(Q/Q_c - 1)` span `[0, CHOKE_S_MAX]` (up to 5 Q_c).
const CHOKE_S_MAX: f64 = 2.0;

/// At each A the model is fitted to (and served over) the overloads from the smallest
/// one above which every tabulated error bar is at most this, relative: closer to the
/// rating at small A the time is mesh-sensitive (an S-shaped steady branch; 1 to 6 % bars
/// at 1.001 to 1.005 Q_c for A <= 1.8) or the run settles instead of choking.
pub const CHOKE_SERVED_ERROR: f64 = 1e-2;

/// Below this A the model is fitted to (and served over) overloads from
/// [`CHOKE_S_BRANCH_RATIO`] only: there the steady branch turns back up after its fold (an
/// S-shape), runs at 1.001 and 1.002 Q_c settle instead of choking (A <= 1.5), the error
/// bars reach 1 to 6 % below 1.02 (A <= 1.8), and `t sqrt(Q/Q_c - 1)` rises steeply
/// towards the rating (threefold between 1.02 and 1.005 at A = 0.5), which no smooth
/// series in the overload follows.
pub const CHOKE_S_BRANCH_ASPECT: f64 = 2.0;
/// See [`CHOKE_S_BRANCH_ASPECT`].
pub const CHOKE_S_BRANCH_RATIO: f64 = 1.02;

/// `y = ln(t sqrt(mu) C^(3/2))` of a row.
fn choke_target(r: &softfuse_data::table::ChokeRow) -> f64 {
    (r.t_choke * (r.flux_ratio - 1.0).sqrt() * r.c_crit.powf(1.5)).ln()
}

/// Chebyshev coefficients of `y(u)`, `u = sqrt(s)`, of degree `degree` through `rows`
/// (one A), by linfa.
fn choke_row_fit(
    rows: &[&softfuse_data::table::ChokeRow],
    degree: usize,
) -> Result<Vec<f64>, FitError> {
    let mut x = Array2::zeros((rows.len(), degree + 1));
    let mut cheb = vec![0.0; degree + 1];
    for (k, r) in rows.iter().enumerate() {
        let s = (r.flux_ratio - 1.0).sqrt();
        chebyshev_row(2.0 * (s / CHOKE_S_MAX).sqrt() - 1.0, degree, &mut cheb);
        for (j, v) in cheb.iter().enumerate() {
            x[(k, j)] = *v;
        }
    }
    let y: Array1<f64> = rows.iter().map(|r| choke_target(r)).collect();
    least_squares("t_choke", x, y)
}

/// Fits the time-to-choke model to the finite-A rows of `choke_time.csv` (those served,
/// [`CHOKE_SERVED_ERROR`]): at each A a
/// Chebyshev series in `u = sqrt(s)`, of the degree (the same at every A) with the smallest
/// leave-one-overload-out error over the interior overloads; cubic interpolation in
/// `ln A` between them (no free parameter), cross-validated by leaving each A out.
pub fn fit_choke(rows: &[softfuse_data::table::ChokeRow]) -> Result<ChokeFit, FitError> {
    const QUANTITY: &str = "t_choke";
    let rows: Vec<&softfuse_data::table::ChokeRow> = rows
        .iter()
        .filter(|r| {
            r.aspect.is_finite()
                && !(r.aspect < CHOKE_S_BRANCH_ASPECT && r.flux_ratio < CHOKE_S_BRANCH_RATIO)
                && rows
                    .iter()
                    .filter(|o| o.aspect == r.aspect && o.flux_ratio >= r.flux_ratio)
                    .all(|o| o.t_err <= CHOKE_SERVED_ERROR * o.t_choke)
        })
        .collect();
    let mut aspects: Vec<f64> = rows.iter().map(|r| r.aspect).collect();
    aspects.sort_by(f64::total_cmp);
    aspects.dedup();
    let mut ratios: Vec<f64> = rows.iter().map(|r| r.flux_ratio).collect();
    ratios.sort_by(f64::total_cmp);
    ratios.dedup();
    let too_few = || FitError::TooFewPoints {
        quantity: QUANTITY,
        points: rows.len(),
    };
    if aspects.len() < 4 || ratios.len() < 5 {
        return Err(too_few());
    }
    let per_aspect: Vec<Vec<&softfuse_data::table::ChokeRow>> = aspects
        .iter()
        .map(|&a| {
            let mut v: Vec<&softfuse_data::table::ChokeRow> =
                rows.iter().copied().filter(|r| r.aspect == a).collect();
            v.sort_by(|x, y| x.flux_ratio.total_cmp(&y.flux_ratio));
            v
        })
        .collect();
    let fewest = per_aspect.iter().map(Vec::len).min().unwrap_or(0);
    let error = |model: &ChokeModel, r: &softfuse_data::table::ChokeRow| {
        (model.choke_time(r.aspect, r.flux_ratio) / r.t_choke - 1.0).abs()
    };
    let model_of = |degree: usize, skip_ratio: Option<f64>| -> Result<ChokeModel, FitError> {
        let mut coefficients = Vec::with_capacity(aspects.len() * (degree + 1));
        let mut log_c = Vec::with_capacity(aspects.len());
        let mut min_ratio = Vec::with_capacity(aspects.len());
        for group in &per_aspect {
            let train: Vec<&softfuse_data::table::ChokeRow> = group
                .iter()
                .copied()
                .filter(|r| Some(r.flux_ratio) != skip_ratio)
                .collect();
            coefficients.extend(choke_row_fit(&train, degree)?);
            log_c.push(group[0].c_crit.ln());
            min_ratio.push(group[0].flux_ratio);
        }
        Ok(ChokeModel {
            aspects: aspects.clone(),
            log_c,
            min_ratio,
            s_max: CHOKE_S_MAX,
            degree,
            coefficients,
        })
    };
    // Leave one overload out: (interior, all).
    let leave_ratio_out = |degree: usize| -> Result<(f64, f64), FitError> {
        let (mut interior, mut all) = (0.0f64, 0.0f64);
        for (k, &ratio) in ratios.iter().enumerate() {
            let model = model_of(degree, Some(ratio))?;
            let err = rows
                .iter()
                .filter(|r| r.flux_ratio == ratio)
                .map(|r| error(&model, r))
                .fold(0.0, f64::max);
            all = all.max(err);
            if k > 0 && k + 1 < ratios.len() {
                interior = interior.max(err);
            }
        }
        Ok((interior, all))
    };
    let mut best: Option<(f64, f64, usize)> = None;
    for degree in 2..=(fewest.saturating_sub(4)).min(9) {
        let (interior, all) = leave_ratio_out(degree)?;
        if best.is_none_or(|b| interior < b.0) {
            best = Some((interior, all, degree));
        }
    }
    let (ratio_interior, ratio_all, degree) = best.ok_or_else(too_few)?;
    let model = model_of(degree, None)?;
    let (mut aspect_interior, mut aspect_all) = (0.0f64, 0.0f64);
    for (k, group) in per_aspect.iter().enumerate() {
        let reduced = model.without_row(k);
        // Only where the neighbours are backed by rows (no extrapolation in the overload).
        let from = reduced.served_from(aspects[k]);
        let err = group
            .iter()
            .filter(|r| r.flux_ratio >= from)
            .map(|r| error(&reduced, r))
            .fold(0.0, f64::max);
        aspect_all = aspect_all.max(err);
        if k > 0 && k + 1 < aspects.len() {
            aspect_interior = aspect_interior.max(err);
        }
    }
    let residual_max = rows.iter().map(|r| error(&model, r)).fold(0.0, f64::max);
    Ok(ChokeFit {
        model,
        loo_aspect_max_interior: aspect_interior,
        loo_aspect_max_all: aspect_all,
        loo_ratio_max_interior: ratio_interior,
        loo_ratio_max_all: ratio_all,
        residual_max,
        points: rows.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clenshaw_matches_the_recurrence_and_its_derivative() {
        let c = [0.3, -1.2, 0.7, 0.05, -0.4];
        for &x in &[-1.0, -0.3, 0.0, 0.6, 1.0] {
            let mut row = vec![0.0; 5];
            chebyshev_row(x, 4, &mut row);
            let direct: f64 = row.iter().zip(&c).map(|(t, c)| t * c).sum();
            assert!((clenshaw(&c, x) - direct).abs() < 1e-14);
            let h = 1e-6;
            let xm = (x - h).max(-1.0);
            let xp = (x + h).min(1.0);
            let fd = (clenshaw(&c, xp) - clenshaw(&c, xm)) / (xp - xm);
            // One-sided at the ends: O(h) truncation there.
            assert!((clenshaw_derivative(&c, x) - fd).abs() < 1e-4, "{x}");
        }
    }

    #[test]
    fn recovers_a_time_to_choke_it_can_represent() {
        // y = ln(t sqrt(mu) C^1.5) = ln K(A) + 0.3 s - 0.05 s^2 with ln K = 0.1 + 0.2 ln A
        // (a cubic in ln A interpolates it exactly) and C = 2/A: every overload's time must
        // come back to rounding, at tabulated and at untabulated A, and K(A) at s = 0.
        let ratios = [1.02, 1.05, 1.1, 1.2, 1.5, 2.0, 3.0, 5.0];
        let aspects = [
            0.5,
            1.0,
            2.0,
            3.0,
            5.0,
            8.0,
            12.0,
            20.0,
            40.0,
            100.0,
            f64::INFINITY,
        ];
        let log_k = |a: f64| 0.1 + 0.2 * a.ln();
        let time = |a: f64, r: f64| {
            let s = (r - 1.0_f64).sqrt();
            (log_k(a) + 0.3 * s - 0.05 * s * s).exp() / s / (2.0 / a).powf(1.5)
        };
        let mut rows = Vec::new();
        for &a in &aspects {
            for &r in &ratios {
                rows.push(softfuse_data::table::ChokeRow {
                    aspect: a,
                    flux_ratio: r,
                    c_crit: if a.is_finite() { 2.0 / a } else { 1.4 },
                    t_choke: if a.is_finite() { time(a, r) } else { 1.0 },
                    t_err: 0.0,
                    t_err_time: 0.0,
                    t_err_mesh: 0.0,
                    t_err_threshold: 0.0,
                    t_gap_1e2: 1.0,
                    t_gap_0: 1.0,
                });
            }
        }
        let fit = fit_choke(&rows).expect("fit");
        assert!(fit.residual_max < 1e-10, "{}", fit.residual_max);
        assert!(
            fit.loo_ratio_max_interior < 1e-8,
            "{}",
            fit.loo_ratio_max_interior
        );
        // ln K is linear and ln C linear in ln A: the cubic reproduces both exactly.
        assert!(
            fit.loo_aspect_max_interior < 1e-8,
            "{}",
            fit.loo_aspect_max_interior
        );
        // The 2D rows are left out of the fit (a ramped flux there).
        assert_eq!(fit.points, 10 * ratios.len());
        for a in [0.7, 6.0, 60.0] {
            for r in [1.001, 1.3, 4.0] {
                let t = fit.model.choke_time(a, r);
                assert!((t / time(a, r) - 1.0).abs() < 1e-8, "A = {a}, {r}: {t}");
            }
        }
    }

    #[test]
    fn recovers_a_series_it_can_represent() {
        // ln y = 0.2 + 0.5 t - 3 t^2 in t = 1/(A + 2): the fit must find it to rounding.
        let aspects: Vec<f64> = (1..=30)
            .map(|k| 0.5 * k as f64)
            .chain([f64::INFINITY])
            .collect();
        let values: Vec<f64> = aspects
            .iter()
            .map(|&a| {
                let t = inverse_shifted(a, 2.0);
                (0.2 + 0.5 * t - 3.0 * t * t).exp()
            })
            .collect();
        let fit = fit_series("test", &aspects, &values, &[2.0], 6).expect("fit");
        assert!(
            fit.residual_max_relative < 1e-12,
            "{}",
            fit.residual_max_relative
        );
        assert!(fit.loo_max_relative < 1e-10, "{}", fit.loo_max_relative);
        // dln y/dln A = A (0.5 - 6 t) dt/dA, dt/dA = -t^2.
        let a = 3.0;
        let t = inverse_shifted(a, 2.0);
        let exact = a * (0.5 - 6.0 * t) * (-t * t);
        assert!((fit.model.log_slope(a) - exact).abs() < 1e-9);
    }

    #[test]
    fn rejects_non_positive_values() {
        let e = fit_series("q", &[1.0, 2.0], &[1.0, -1.0], &[2.0], 4).unwrap_err();
        assert!(matches!(e, FitError::NotPositive { .. }));
    }
}
