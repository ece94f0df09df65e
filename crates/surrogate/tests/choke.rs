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
        assert!(t.error >= r.t_err, "the band includes the table's error");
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
        (8.57, 6.0),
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
