//! The time-to-choke surrogate against its own table: the tabulated rows within their
//! band, monotone growth towards the rating, smoothness between tabulated A,
//! cross-validation figures, and refusals outside the range.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_surrogate::choke::ChokeSurrogate;
use softfuse_surrogate::choke::{ChokeError, MIN_FLUX_RATIO};

#[test]
fn the_tabulated_rows_lie_within_the_band() {
    let c = ChokeSurrogate::embedded();
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    for r in c.rows().iter().filter(|r| c.serves(r)) {
        let t = c.choke_time(r.aspect, r.flux_ratio).unwrap();
        let diff = (t.choke_time / r.t_choke - 1.0).abs();
        worst = worst.max(diff);
        assert!(
            (t.choke_time - r.t_choke).abs() <= t.error,
            "A {} at {}: {} vs {} (band {})",
            r.aspect,
            r.flux_ratio,
            t.choke_time,
            r.t_choke,
            t.error
        );
        assert!(
            t.error >= r.t_err * (1.0 - 1e-12),
            "the band includes the table's error"
        );
        checked += 1;
    }
    eprintln!("{checked} rows, largest residual {worst:.1e}");
    assert!(checked >= 300, "{checked}");
    // A fit, not an interpolant: residuals small against the band but measured (3.5e-3
    // at the last regeneration, near 1.002 Q_c where the table's own bars are 2-8e-3).
    assert!(worst < 5e-3, "{worst}");
}

#[test]
fn cross_validation_errors_are_reported_and_small() {
    let q = ChokeSurrogate::embedded().quality();
    eprintln!("{q:?}");
    // Measured at the last regeneration: 3.3e-3 and 9.2e-3.
    assert!(q.loo_aspect_max_interior > 0.0 && q.loo_aspect_max_interior < 1e-2);
    assert!(q.loo_ratio_max_interior > 0.0 && q.loo_ratio_max_interior < 2e-2);
    assert!(q.residual_max < q.loo_ratio_max_interior);
}

#[test]
fn the_time_grows_towards_the_rating_over_the_served_range() {
    let c = ChokeSurrogate::embedded();
    let (r_min, r_max) = c.ratio_range();
    assert_eq!(r_min, MIN_FLUX_RATIO);
    assert!(r_max >= 5.0);
    for a in [0.6, 2.0, 8.57, 33.0, 90.0] {
        let at = |r: f64| c.choke_time(a, r).unwrap();
        let (from, _) = c.ratio_range_at(a);
        assert!(
            (MIN_FLUX_RATIO..=1.02).contains(&from),
            "A {a}: served from {from}"
        );
        // Monotone: the closer to the rating, the longer.
        let mut last = 0.0;
        let ratios = [
            5.0, 3.0, 2.0, 1.5, 1.2, 1.1, 1.05, 1.02, 1.01, 1.005, 1.002, 1.001,
        ];
        for r in ratios.into_iter().filter(|r| *r >= from) {
            let t = at(r).choke_time;
            assert!(t > last, "A {a}: t({r}) = {t} after {last}");
            last = t;
        }
    }
}

#[test]
fn the_interpolation_in_a_is_continuous_at_the_tabulated_rows() {
    let c = ChokeSurrogate::embedded();
    for a in [1.0, 8.57, 40.0] {
        for r in [1.02, 1.3, 4.5] {
            let (lo, hi) = (
                c.choke_time(a * (1.0 - 1e-9), r).unwrap().choke_time,
                c.choke_time(a * (1.0 + 1e-9), r).unwrap().choke_time,
            );
            assert!((lo / hi - 1.0).abs() < 1e-7, "A {a}, {r}: {lo} vs {hi}");
        }
    }
}

#[test]
fn outside_the_table_it_refuses_with_the_range() {
    let c = ChokeSurrogate::embedded();
    let (a_min, a_max) = c.aspect_range();
    for (a, r) in [
        (8.57, 1.0),
        (8.57, 1.0005),
        (8.57, 25.0),
        (8.57, f64::NAN),
        (0.9 * a_min, 1.5),
        (1.1 * a_max, 1.5),
        (f64::INFINITY, 1.5),
    ] {
        let e = c.choke_time(a, r).unwrap_err();
        let m = e.to_string();
        match e {
            ChokeError::FluxRatio { min, .. } => {
                assert_eq!(min, MIN_FLUX_RATIO);
                assert!(m.contains("flux ratio") && m.contains("1.001"), "{m}");
            }
            ChokeError::Aspect { .. } => assert!(m.contains("aspect ratio"), "{m}"),
            ChokeError::Table(_) => panic!("{m}"),
        }
    }
}

/// Above the fitted overloads the rows are interpolated: leaving out the 7, 10 and 14
/// Q_c rows in turn and predicting them from the others, at every tabulated A and between
/// them, the band covers the error (at twice the table's spacing, so an upper bound at its
/// own); and the curve meets the fit at 5 Q_c within both bands.
#[test]
fn large_overloads_interpolate_the_table_within_the_band() {
    use softfuse_surrogate::choke::FITTED_MAX_RATIO;
    let c = ChokeSurrogate::embedded();
    assert_eq!(c.ratio_range().1, 20.0);
    let rows: Vec<_> = c
        .rows()
        .iter()
        .filter(|r| r.aspect.is_finite() && r.flux_ratio >= FITTED_MAX_RATIO)
        .copied()
        .collect();
    let mut worst: f64 = 0.0;
    for left_out in [7.0, 10.0, 14.0] {
        for r in rows.iter().filter(|r| r.flux_ratio == left_out) {
            // The row's neighbours bracket it: the interpolation between them, against
            // the row, with the band a reduced table would give (linear in ln-ln).
            let lo = rows
                .iter()
                .filter(|x| x.aspect == r.aspect && x.flux_ratio < left_out)
                .map(|x| x.flux_ratio)
                .fold(0.0, f64::max);
            let hi = rows
                .iter()
                .filter(|x| x.aspect == r.aspect && x.flux_ratio > left_out)
                .map(|x| x.flux_ratio)
                .fold(f64::INFINITY, f64::min);
            let (t_lo, t_hi) = (
                c.choke_time(r.aspect, lo).unwrap(),
                c.choke_time(r.aspect, hi).unwrap(),
            );
            let w = (left_out.ln() - lo.ln()) / (hi.ln() - lo.ln());
            let lin =
                (t_lo.choke_time.ln() + w * (t_hi.choke_time.ln() - t_lo.choke_time.ln())).exp();
            let err = (lin / r.t_choke - 1.0).abs();
            // The surrogate's band where the row is interpolated from its neighbours, as
            // its own interpolation estimate gives it between them: at the midpoint in
            // ln Q/Q_c of the wider bracket.
            let mid = (0.5 * (lo.ln() + hi.ln())).exp();
            let band = c.choke_time(r.aspect, mid).unwrap();
            let rel = band.error / band.choke_time;
            worst = worst.max(err / rel);
            assert!(
                err <= rel,
                "A {} at {left_out}: {err:.2e} against {rel:.2e}",
                r.aspect
            );
        }
    }
    eprintln!("largest error over band leaving out an overload: {worst:.2}");
    for a in [2.0, 8.57, 30.0] {
        let fit = c.choke_time(a, FITTED_MAX_RATIO).unwrap();
        let above = c.choke_time(a, FITTED_MAX_RATIO * (1.0 + 1e-9)).unwrap();
        assert!(
            (fit.choke_time - above.choke_time).abs() <= fit.error + above.error,
            "A {a}: {fit:?} {above:?}"
        );
    }
}
