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
    rows: &[crate::table::BranchRow],
) -> Result<Vec<BranchSample>, FitError> {
    let fail = |reason: String| FitError::Branches { reason };
    let mut aspects: Vec<f64> = rows.iter().map(|r| r.aspect).collect();
    aspects.dedup();
    let mut out = Vec::new();
    for a in aspects {
        let branch: Vec<&crate::table::BranchRow> =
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
    critical: &[crate::table::CriticalRow],
    branches: &[crate::table::BranchRow],
) -> Result<TableFits, FitError> {
    let aspects: Vec<f64> = critical.iter().map(|r| r.aspect).collect();
    let column =
        |f: fn(&crate::table::CriticalRow) -> f64| critical.iter().map(f).collect::<Vec<_>>();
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
