//! The off-centre surrogate against its own table: the tabulated rows exactly, 1 at the
//! centre, even in the offset, smooth between the tabulated points, the cross-validation
//! figures, and refusals outside the range.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_surrogate::data::files::OFFCENTRE_CSV;
use softfuse_surrogate::data::table::{self, OffCentreRow};
use softfuse_surrogate::offcentre::{OffCentreError, OffCentreSurrogate};

fn rows() -> Vec<OffCentreRow> {
    table::read("offcentre.csv", OFFCENTRE_CSV).unwrap()
}

/// An interpolant: every tabulated ratio is returned to rounding, its band at least the
/// table's bar.
#[test]
fn the_tabulated_rows_are_reproduced() {
    let s = OffCentreSurrogate::embedded();
    for r in rows() {
        let p = s.ratio(r.aspect, r.inlet_offset).unwrap();
        assert!((p.ratio - r.ratio).abs() < 1e-12, "{r:?}: {}", p.ratio);
        assert!(p.error >= r.ratio_err, "{r:?}: band {}", p.error);
    }
}

/// `C(A, 0)` is the centred surrogate's exactly (ratio 1, no band of its own), and the
/// ratio is even in the offset.
#[test]
fn the_ratio_is_one_at_the_centre_and_even() {
    let s = OffCentreSurrogate::embedded();
    for a in [1.0, 3.3, 8.57, 41.0, 100.0] {
        let centre = s.ratio(a, 0.0).unwrap();
        assert_eq!((centre.ratio, centre.error), (1.0, 0.0));
        for eps in [0.01, 0.13, 0.37, 0.5] {
            assert_eq!(s.ratio(a, eps).unwrap(), s.ratio(a, -eps).unwrap());
        }
    }
}

/// Between tabulated points the ratio moves smoothly: on a fine sweep in eps at an
/// untabulated A its second differences stay small against its range, and near the
/// centre it starts quadratically (the ratio of the changes at 0.02 and 0.01 is 4 to
/// within 10 %).
#[test]
fn the_interpolant_is_smooth_and_starts_quadratically() {
    let s = OffCentreSurrogate::embedded();
    for a in [2.5, 10.0] {
        let r: Vec<f64> = (0..=100)
            .map(|i| s.ratio(a, 0.005 * i as f64).unwrap().ratio)
            .collect();
        let range = r.iter().fold(0.0_f64, |m, v| m.max((v - 1.0).abs()));
        for w in r.windows(3) {
            let second = (w[0] - 2.0 * w[1] + w[2]).abs();
            assert!(
                second < 0.02 * range,
                "A = {a}: {second:e} against {range:e}"
            );
        }
        let (d1, d2) = (
            s.ratio(a, 0.02).unwrap().ratio - 1.0,
            s.ratio(a, 0.01).unwrap().ratio - 1.0,
        );
        assert!((d1 / d2 / 4.0 - 1.0).abs() < 0.1, "A = {a}: {d1:e} {d2:e}");
    }
}

/// The cross-validation figures the README quotes, recomputed.
#[test]
fn cross_validation_is_reported() {
    let s = OffCentreSurrogate::embedded();
    let q = s.quality();
    eprintln!("{q:?}");
    for (what, list) in [
        ("leave-one-A-out", s.leave_one_aspect_out()),
        ("leave-one-offset-out", s.leave_one_offset_out()),
    ] {
        let mut worst: Vec<(f64, f64, f64)> = list.to_vec();
        worst.sort_by(|a, b| b.2.total_cmp(&a.2));
        eprintln!("{what}, largest: {:?}", &worst[..6.min(worst.len())]);
    }
    // The required accuracy: leave-one-out within 0.1 % both ways.
    assert!(q.loo_aspect_max > 0.0 && q.loo_aspect_max <= 1e-3, "{q:?}");
    assert!(q.loo_offset_max > 0.0 && q.loo_offset_max <= 1e-3, "{q:?}");
    assert!(q.aspects >= 10 && q.rows >= 80);
}

#[test]
fn outside_the_table_it_refuses_with_the_range() {
    let s = OffCentreSurrogate::embedded();
    assert!(matches!(
        s.ratio(8.57, 0.6),
        Err(OffCentreError::Offset { .. })
    ));
    assert!(matches!(
        s.ratio(0.5, 0.1),
        Err(OffCentreError::Aspect { .. })
    ));
    assert!(matches!(
        s.ratio(300.0, 0.1),
        Err(OffCentreError::Aspect { .. })
    ));
    assert!(matches!(
        s.ratio(8.57, f64::NAN),
        Err(OffCentreError::Offset { .. })
    ));
    let e = s.ratio(8.57, 0.6).unwrap_err().to_string();
    assert!(e.contains("inlet offset") && e.contains("[0, 0.5]"), "{e}");
}

/// A row of a synthetic table: the ratio `1 + g eps^2/(1 + 4 eps^2)`, `g = ln(A) - 1`.
fn synthetic(aspect: f64, inlet_offset: f64) -> OffCentreRow {
    let ratio =
        1.0 + (aspect.ln() - 1.0) * inlet_offset.powi(2) / (1.0 + 4.0 * inlet_offset.powi(2));
    OffCentreRow {
        aspect,
        inlet_offset,
        c_crit: ratio,
        c_err: 1e-6,
        ratio,
        ratio_err: 1e-6,
        ratio_err_mesh: 1e-6,
        ratio_err_angle: 0.0,
        c_centred: 1.0,
        c_centred_err: 0.0,
        beta_crit: 0.7,
        bulge_angle: 0.0,
        rim_flux_inlet: 1.0,
        rim_flux_opposite: 1.0,
    }
}

/// Each A may have its own offsets (the table's are denser near the centre at large A):
/// the rows are reproduced, the cross-validation runs at each column's own offsets, and
/// a column that stops short of the others' largest offset is refused.
#[test]
fn each_aspect_may_have_its_own_offsets() {
    use softfuse_surrogate::offcentre::OffCentreSurrogate;
    let grids: [(f64, &[f64]); 4] = [
        (1.0, &[0.0, 0.1, 0.2, 0.3, 0.4, 0.5]),
        (3.0, &[0.0, 0.05, 0.15, 0.25, 0.5]),
        (10.0, &[0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5]),
        (30.0, &[0.0, 0.02, 0.1, 0.5]),
    ];
    let rows: Vec<OffCentreRow> = grids
        .iter()
        .flat_map(|(a, eps)| eps.iter().map(|e| synthetic(*a, *e)))
        .collect();
    let s = OffCentreSurrogate::from_rows(&rows).unwrap();
    for r in &rows {
        let p = s.ratio(r.aspect, r.inlet_offset).unwrap().ratio;
        assert!((p - r.ratio).abs() < 1e-12, "{r:?}: {p}");
    }
    let q = s.quality();
    assert_eq!((q.aspects, q.rows), (4, rows.len()));
    // Left out at A = 3 and 10, each at its own offsets.
    let at: Vec<(f64, f64)> = s
        .leave_one_aspect_out()
        .iter()
        .map(|x| (x.0, x.1))
        .collect();
    assert_eq!(at.len(), 4 + 7);
    assert!(at.contains(&(3.0, 0.15)) && at.contains(&(10.0, 0.01)));
    assert!(!at.contains(&(3.0, 0.01)));
    // Between the offsets the interpolant follows the smooth function.
    let e = (s.ratio(10.0, 0.15).unwrap().ratio - synthetic(10.0, 0.15).ratio).abs();
    assert!(e < 1e-3, "{e:e}");
    let mut short = rows.clone();
    short.retain(|r| !(r.aspect == 30.0 && r.inlet_offset == 0.5));
    let err = OffCentreSurrogate::from_rows(&short)
        .unwrap_err()
        .to_string();
    assert!(err.contains("A = 30") && err.contains("0.5"), "{err}");
}

/// The band grows continuously from 0 at the centre: below the first tabulated offset it
/// is the band there scaled by `(eps/eps_1)^2` (the ratio's error is even in eps and 0 at
/// the centre), so a micrometre of offset no longer multiplies the centred band twentyfold.
#[test]
fn the_band_is_continuous_in_the_offset() {
    let s = OffCentreSurrogate::embedded();
    let first = rows()
        .iter()
        .map(|r| r.inlet_offset)
        .filter(|e| *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    for a in [1.0, 3.3, 8.57, 41.0, 100.0] {
        let at_first = s.ratio(a, first).unwrap().error;
        let mut last = 0.0;
        for k in 1..=100 {
            let eps = first * f64::from(k) / 100.0;
            let e = s.ratio(a, eps).unwrap().error;
            assert!(e >= last, "A {a}: the band falls at {eps}");
            assert!(
                e <= at_first * (1.0 + 1e-12),
                "A {a} at {eps}: {e} > {at_first}"
            );
            last = e;
        }
        let tiny = s.ratio(a, first * 1e-3).unwrap().error;
        assert!(tiny <= 1e-6 * at_first * (1.0 + 1e-9), "A {a}: {tiny}");
        // Just above the first offset the usual band takes over without a jump.
        let above = s.ratio(a, first * (1.0 + 1e-9)).unwrap().error;
        assert!(
            (above - at_first).abs() <= 1e-6 * at_first,
            "A {a}: {above} vs {at_first}"
        );
    }
}
