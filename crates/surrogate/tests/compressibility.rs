//! The compressible-slab surrogate against its own table: exact at kappa = 0 and at the
//! tabulated points, cross-validated, refusing beyond kappa*.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_surrogate::compressibility::{self, CompressibilityError, leave_one_out};

#[test]
fn exact_at_zero_and_at_the_tabulated_points() {
    let c = compressibility::Compressibility::embedded();
    for (a, star, _) in c.critical_rows() {
        assert_eq!(c.shift(a, 0.0).unwrap().delta, 0.0);
        for (kappa, delta, err) in c.shift_rows(a).unwrap().into_iter().skip(1) {
            let s = c.shift(a, kappa).unwrap();
            assert!(
                (s.delta - delta).abs() <= 1e-12 * delta,
                "A {a}, kappa {kappa}: {} vs {delta}",
                s.delta
            );
            assert!(s.error >= err, "the band includes the table's error");
            assert!(kappa < star);
        }
    }
}

#[test]
fn cross_validation_error_in_c_is_below_1e_3() {
    let c = compressibility::Compressibility::embedded();
    let errs = leave_one_out(c);
    let max = errs.iter().fold(0.0_f64, |m, e| m.max(e.0));
    let max_abs = errs.iter().fold(0.0_f64, |m, e| m.max(e.1));
    let rms = (errs.iter().map(|e| e.0 * e.0).sum::<f64>() / errs.len() as f64).sqrt();
    eprintln!(
        "leave-one-out over {} points: relative to delta max {max:.3e}, rms {rms:.3e}; in C (absolute delta) max {max_abs:.3e}",
        errs.len()
    );
    assert!(errs.len() > 100);
    // The shift is itself at most ~2 %: the interpolation error in C stays below 1e-3,
    // the cross-validation limit of C(A) itself.
    assert!(max_abs < 1e-3, "{max_abs}");
    assert!(max < 0.1, "{max}");
    assert_eq!(c.loo_relative(), max);
}

#[test]
fn beyond_kappa_star_there_is_no_cutoff() {
    let c = compressibility::Compressibility::embedded();
    for a in [1.0, 4.0, 8.57, 11.0, 50.0] {
        let (star, _) = c.critical(a);
        match c.shift(a, 1.2 * star) {
            Err(CompressibilityError::NoCutoff { kappa_star, .. }) => assert_eq!(kappa_star, star),
            other => panic!("A {a}: {other:?}"),
        }
    }
    // kappa* grows with A from the deep cells to the wide ones (8e-5 at A = 1, ~4e-4 at 50).
    let rows = c.critical_rows();
    assert!(rows.first().unwrap().1 < 0.5 * rows.last().unwrap().1);
    assert!(c.shift(8.57, -1e-6).is_err() && c.shift(8.57, f64::NAN).is_err());
    // Below the table kappa* keeps falling: a compressible slab is refused there, an
    // incompressible one is not.
    assert!(matches!(
        c.shift(0.5, 1e-5),
        Err(CompressibilityError::BelowTable { .. })
    ));
    assert_eq!(c.shift(0.5, 0.0).unwrap().delta, 0.0);
}
