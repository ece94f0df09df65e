//! The embedded surrogates against the table they were fitted to: residuals, cross-
//! validation, derivative, range checks, the operating point, and bad tables.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_surrogate::data::table;
use softfuse_surrogate::{Surrogate, SurrogateError};

#[test]
fn residual_on_every_row_is_within_five_hundredths_of_a_percent() {
    let s = Surrogate::embedded();
    let rows = s.rows();
    assert!(rows.len() >= 40, "{} rows", rows.len());
    assert!(rows[0].aspect <= 0.5 && rows.last().unwrap().aspect.is_infinite());
    let mut worst: f64 = 0.0;
    for (a, c, fitted, rel) in s.residuals() {
        assert!(
            rel.abs() <= 5e-4,
            "A = {a}: table {c}, surrogate {fitted} ({rel:.2e})"
        );
        worst = worst.max(rel.abs());
    }
    // The reported residual is the one measured here.
    let q = s.critical_quality();
    assert!((q.residual_max_relative - worst).abs() <= 1e-12 + 1e-6 * worst);
}

#[test]
fn leave_one_out_error_is_within_a_tenth_of_a_percent_and_reproducible() {
    let s = Surrogate::embedded();
    assert!(s.critical_quality().loo_max_relative <= 1e-3);
    // Refit at run time from the embedded text: the same selection and coefficients as
    // the build script's (the fit is deterministic).
    let refit = softfuse_surrogate::Surrogate::fit(
        "critical_constant.csv",
        softfuse_surrogate::data::files::CRITICAL_CONSTANT_CSV,
        "branches.csv",
        softfuse_surrogate::data::files::BRANCHES_CSV,
    )
    .expect("the embedded tables fit");
    let (a, b) = (refit.critical_quality(), s.critical_quality());
    assert_eq!(a.degree, b.degree);
    assert_eq!(a.shift, b.shift);
    for (x, y) in a.coefficients.iter().zip(&b.coefficients) {
        assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
    }
    assert!((a.loo_max_relative - b.loo_max_relative).abs() < 1e-12);
}

#[test]
fn log_slope_matches_finite_differences_of_the_table() {
    let s = Surrogate::embedded();
    let rows = s.rows();
    for w in rows.windows(3) {
        if !w[2].aspect.is_finite() {
            continue;
        }
        let (a0, a1, a2) = (w[0].aspect, w[1].aspect, w[2].aspect);
        // Second-order slope of ln C against ln A on the uneven grid.
        let (x0, x1, x2) = (a0.ln(), a1.ln(), a2.ln());
        let (y0, y1, y2) = (w[0].c_crit.ln(), w[1].c_crit.ln(), w[2].c_crit.ln());
        let (h0, h1) = (x1 - x0, x2 - x1);
        let fd =
            -h1 / (h0 * (h0 + h1)) * y0 + (h1 - h0) / (h0 * h1) * y1 + h0 / (h1 * (h0 + h1)) * y2;
        let got = s.log_slope(a1).expect("in range");
        // The three-point difference itself is only second-order accurate on this uneven
        // grid: allow its truncation (a few per cent of the slope) plus 0.005.
        assert!(
            (got - fd).abs() < 0.005 + 0.04 * fd.abs(),
            "A = {a1}: surrogate {got}, table {fd}"
        );
    }
    // Shallow cells: C ~ A^-2 (F_c ~ 1/A); the 2D limit: constant.
    assert!((s.log_slope(0.5).unwrap() + 2.0).abs() < 0.3);
    assert_eq!(s.log_slope(f64::INFINITY).unwrap(), 0.0);
}

#[test]
fn below_the_table_the_deep_slab_limit_holds_and_bad_aspects_are_refused() {
    let s = Surrogate::embedded();
    let k = s.deep_slab_constant();
    let first = s.rows().first().unwrap();
    // C A^2 is constant below the table, continuous with it at the first row.
    for a in [0.01, 0.1, 0.3, 0.49] {
        let c = s.critical_constant(a).unwrap();
        assert!(
            (c.value * a * a - k.value).abs() < 1e-12 * k.value,
            "A = {a}"
        );
        assert!((c.error * a * a - k.error).abs() < 1e-12 * k.error);
        assert_eq!(s.log_slope(a).unwrap(), -2.0);
    }
    let at_row = s.critical_constant(first.aspect).unwrap().value * first.aspect.powi(2);
    assert!((at_row - k.value).abs() < 1e-12 * k.value);
    // The band covers the spread of C A^2 over the first tabulated rows (the A-dependence
    // that is left), and the first row's own error bar.
    for r in s.rows().iter().take(3) {
        assert!(
            (r.c_crit * r.aspect * r.aspect - k.value).abs() <= k.error,
            "{r:?}"
        );
    }
    assert!(k.error >= first.c_err * first.aspect.powi(2));
    eprintln!("deep-slab limit C A^2 = {:.7} +/- {:.1e}", k.value, k.error);
    assert!(matches!(
        s.critical_constant(f64::NAN),
        Err(SurrogateError::InvalidAspect { .. })
    ));
    assert!(matches!(
        s.critical_constant(-2.0),
        Err(SurrogateError::InvalidAspect { .. })
    ));
    assert!(s.critical_constant(0.0).is_err());
    let inf = s.critical_constant(f64::INFINITY).unwrap();
    let row = s.rows().last().unwrap();
    assert!((inf.value / row.c_crit - 1.0).abs() < 5e-4);
    assert!(inf.error > 0.0 && inf.error >= row.c_err);
}

#[test]
fn operating_point_follows_the_tabulated_branches() {
    let s = Surrogate::embedded();
    let rows = table::parse_branches(
        "branches.csv",
        softfuse_surrogate::data::files::BRANCHES_CSV,
    )
    .unwrap();
    for r in rows.iter().filter(|r| r.stable) {
        let p = s.operating_point(r.aspect, r.flux_ratio).unwrap();
        // beta_c from the fine-mesh table against the branch's default mesh: within the
        // fit's band plus the mesh difference of beta (~0.5 %).
        let tol = p.error + 0.006 * r.bulge_height + 2e-3;
        assert!(
            (p.bulge_height - r.bulge_height).abs() <= tol,
            "A = {}, Q/Q_c = {}: surrogate {} vs branch {}",
            r.aspect,
            r.flux_ratio,
            p.bulge_height,
            r.bulge_height
        );
    }
    // Monotone in the flux, zero at zero flux, beta_c at the fold; refuses beyond it.
    for &a in &[0.7, 3.3, 12.0, 75.0, f64::INFINITY] {
        let mut prev = -1.0;
        for k in 0..=50 {
            let q = k as f64 / 50.0;
            let p = s.operating_point(a, q).unwrap();
            assert!(p.bulge_height > prev, "A = {a}, Q/Q_c = {q}");
            prev = p.bulge_height;
        }
        assert!(s.operating_point(a, 0.0).unwrap().bulge_height.abs() < 5e-3);
        let (beta_c, _) = s.bulge_at_fold(a).unwrap();
        assert!((s.operating_point(a, 1.0).unwrap().bulge_height - beta_c).abs() < 5e-3);
        assert!(matches!(
            s.operating_point(a, 1.01),
            Err(SurrogateError::FluxRatio { .. })
        ));
    }
}

#[test]
fn bad_tables_are_refused_with_file_line_and_column() {
    let good = softfuse_surrogate::data::files::CRITICAL_CONSTANT_CSV;
    let fit = |text: &str| {
        softfuse_surrogate::Surrogate::fit(
            "my.csv",
            text,
            "branches.csv",
            softfuse_surrogate::data::files::BRANCHES_CSV,
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    // A NaN in line 4's c_crit.
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let mut fields: Vec<String> = lines[3].split(',').map(String::from).collect();
    fields[1] = "NaN".into();
    lines[3] = fields.join(",");
    assert_eq!(
        fit(&lines.join("\n")),
        format!("my.csv, line 4, column `c_crit`: `NaN` is not a positive finite number")
    );
    // A truncated last row.
    let cut = &good[..good.trim_end().rfind(',').unwrap()];
    let msg = fit(cut);
    assert!(
        msg.starts_with("my.csv, line ") && msg.contains("fields where the header has"),
        "{msg}"
    );
    // A missing column.
    let renamed = good.replacen("beta_crit", "beta", 1);
    assert_eq!(
        fit(&renamed),
        "my.csv: missing column `beta_crit` in the header"
    );
}

#[test]
fn per_row_leave_one_out_agrees_with_the_reported_maximum() {
    let s = Surrogate::embedded();
    let loo = s.critical_leave_one_out().unwrap();
    assert_eq!(loo.len(), s.rows().len());
    let max = loo.iter().copied().fold(0.0, f64::max);
    assert!((max - s.critical_quality().loo_max_relative).abs() <= 1e-9 * max.max(1e-12));
}
