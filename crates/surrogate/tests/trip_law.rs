//! The law surrogate (the open branch below the trip and the reset): exact at the table's
//! nodes, consistent with the trip tables it extends, its band bounding the error of the
//! interpolation where a node is left out, and clear refusals outside the table.

use softfuse_data::files::{TRIP_LAW_CSV, TRIP_RESET_CSV};
use softfuse_data::table::{self, LawRow, ResetRow};
use softfuse_surrogate::trip::TripError;
use softfuse_surrogate::trip_law::LawSurrogate;

fn rows() -> Vec<LawRow> {
    table::read("trip_law.csv", TRIP_LAW_CSV).expect("the embedded table")
}

fn without(drop: impl Fn(&LawRow) -> bool) -> LawSurrogate {
    let kept: Vec<LawRow> = rows().into_iter().filter(|r| !drop(r)).collect();
    LawSurrogate::from_table(&table::write(&kept).expect("rows write"))
        .expect("the reduced table builds")
}

const PORT: f64 = 0.05;

#[test]
fn at_the_nodes_the_surrogate_is_the_table() {
    let s = LawSurrogate::embedded();
    for r in rows() {
        let t = if r.throttled {
            s.reset(r.aspect, r.kappa_fraction, PORT)
        } else {
            s.open(r.aspect, r.kappa_fraction, r.flux_ratio, PORT)
        }
        .expect("a node is served");
        assert!((t.flux_ratio.value - r.flux_ratio).abs() < 1e-12, "{r:?}");
        assert!((t.min_gap.value / r.min_gap - 1.0).abs() < 1e-12, "{r:?}");
        assert!((t.pressure_per_flux.value / r.p_005 - 1.0).abs() < 1e-12);
        assert!(t.min_gap.error >= r.min_gap_err * (1.0 - 1e-12));
    }
}

/// The law table's fold and reset are the trip table's (the same solves on the same
/// meshes), and at `Q = 0` every port reads the rigid gap's `ln(R_o/r_in)`.
#[test]
fn the_law_table_meets_the_trip_table_and_the_rigid_limit() {
    let resets: Vec<ResetRow> =
        table::read("trip_reset.csv", TRIP_RESET_CSV).expect("the embedded table");
    let law = rows();
    for r in &resets {
        let at = |throttled: bool, q: Option<f64>| {
            law.iter()
                .find(|l| {
                    l.aspect == r.aspect
                        && l.kappa_fraction == r.kappa_fraction
                        && l.throttled == throttled
                        && q.is_none_or(|q| l.flux_ratio == q)
                })
                .copied()
                .expect("the law table has the row")
        };
        let fold = at(false, Some(1.0));
        assert_eq!(fold.pressures(), r.pressures(), "A {}", r.aspect);
        assert!((fold.min_gap - r.fold_min_gap).abs() < 1e-6);
        let reset = at(true, None);
        assert!((reset.flux_ratio - r.reset_ratio).abs() < 1e-9);
        assert!((reset.min_gap - r.reset_min_gap).abs() < 1e-6);
    }
    for l in law.iter().filter(|l| l.flux_ratio == 0.0) {
        for (p, port) in l.pressures().iter().zip(table::TRIP_PORTS) {
            assert!((p - (1.0 / port).ln()).abs() < 1e-9, "{l:?}");
        }
    }
}

/// Leave out an interior node along A, `kappa/kappa*` and `Q/Q_c` in turn and predict it:
/// the reduced surrogate's band (plus the table's own bar) covers the error.
#[test]
fn the_band_bounds_the_interpolation_error_where_a_node_is_left_out() {
    let all = rows();
    let nodes = |f: fn(&LawRow) -> f64, open_only: bool| {
        let mut v: Vec<f64> = all
            .iter()
            .filter(|r| !(open_only && r.throttled))
            .map(f)
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let aspects = nodes(|r| r.aspect, false);
    let fractions = nodes(|r| r.kappa_fraction, false);
    let ratios = nodes(|r| r.flux_ratio, true);
    let mut worst = [0.0_f64; 3];
    let mut check = |axis: usize, s: &LawSurrogate, r: &LawRow| {
        let t = if r.throttled {
            s.reset(r.aspect, r.kappa_fraction, PORT)
        } else {
            s.open(r.aspect, r.kappa_fraction, r.flux_ratio, PORT)
        };
        let Ok(t) = t else { return };
        let e_gap = (t.min_gap.value - r.min_gap).abs();
        let e_p = (t.pressure_per_flux.value - r.p_005).abs();
        let bar_gap = t.min_gap.error + r.min_gap_err + 1e-15;
        let bar_p = t.pressure_per_flux.error + r.pressure_err * r.p_005 + 1e-15;
        let mut w = (e_gap / bar_gap).max(e_p / bar_p);
        if r.throttled {
            let e_q = (t.flux_ratio.value - r.flux_ratio).abs();
            w = w.max(e_q / (t.flux_ratio.error + 1e-15));
        }
        if w > 1.0 {
            eprintln!(
                "axis {axis}, A {} f {} q {} reset {}: {w:.3} of band",
                r.aspect, r.kappa_fraction, r.flux_ratio, r.throttled
            );
        }
        worst[axis] = worst[axis].max(w);
    };
    // Along A at the row's own kappa/kappa* (a design's query is at its fraction).
    for w in aspects.windows(3) {
        let s = without(|r| r.aspect == w[1]);
        all.iter()
            .filter(|r| r.aspect == w[1])
            .for_each(|r| check(0, &s, r));
    }
    for &f in &fractions[1..fractions.len() - 1] {
        let s = without(|r| r.kappa_fraction == f);
        all.iter()
            .filter(|r| r.kappa_fraction == f)
            .for_each(|r| check(1, &s, r));
    }
    for &q in &ratios[1..ratios.len() - 1] {
        let s = without(|r| !r.throttled && r.flux_ratio == q);
        all.iter()
            .filter(|r| !r.throttled && r.flux_ratio == q)
            .for_each(|r| check(2, &s, r));
    }
    eprintln!("largest error over band, leaving out A, kappa/kappa*, Q/Q_c: {worst:?}");
    assert!(worst.iter().all(|w| *w <= 1.0), "{worst:?}");
}

#[test]
fn outside_the_table_it_refuses_and_says_why() {
    let s = LawSurrogate::embedded();
    let [a, f, _] = s.ranges();
    for (aspect, fraction, ratio, port, needle) in [
        (0.5 * a.0, 0.5, 0.5, PORT, "A ="),
        (2.0 * a.1, 0.5, 0.5, PORT, "A ="),
        (8.57, 0.5 * (f.1 + 1.0), 0.5, PORT, "kappa*"),
        (8.57, 0.5, 1.01, PORT, "Q/Q_c"),
        (8.57, 0.5, -0.1, PORT, "Q/Q_c"),
        (8.57, 0.5, 0.5, 0.9, "inlet port"),
    ] {
        let e = s.open(aspect, fraction, ratio, port).expect_err("refused");
        assert!(matches!(e, TripError::Outside { .. }), "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
    // An incompressible slab (and one below the trip table's least kappa/kappa*) has no
    // tabulated reset.
    for fraction in [0.0, 0.05] {
        let e = s.reset(8.57, fraction, PORT).expect_err("refused");
        assert!(e.to_string().contains("compressible"), "{e}");
    }
}
