//! The trip surrogate: exact at the table's nodes, its band bounding the error of the
//! interpolation where a node is left out, and clear refusals outside the table.

use softfuse_data::files::{TRIP_CSV, TRIP_RESET_CSV};
use softfuse_data::table::{self, ResetRow, TRIP_PORTS, TripRow};
use softfuse_surrogate::trip::{TripError, TripSurrogate};

fn rows() -> (Vec<TripRow>, Vec<ResetRow>) {
    (
        table::read("trip.csv", TRIP_CSV).expect("the embedded table"),
        table::read("trip_reset.csv", TRIP_RESET_CSV).expect("the embedded table"),
    )
}

/// The surrogate of the tables without the rows `drop` selects.
fn without(drop: impl Fn(f64, f64, Option<f64>) -> bool) -> TripSurrogate {
    let (states, resets) = rows();
    let states: Vec<TripRow> = states
        .into_iter()
        .filter(|r| !drop(r.aspect, r.kappa_fraction, Some(r.flux_ratio)))
        .collect();
    let resets: Vec<ResetRow> = resets
        .into_iter()
        .filter(|r| !drop(r.aspect, r.kappa_fraction, None))
        .collect();
    TripSurrogate::from_tables(
        &table::write(&states).expect("rows write"),
        &table::write(&resets).expect("rows write"),
    )
    .expect("the reduced table builds")
}

const PORT: f64 = 0.05;

#[test]
fn at_the_nodes_the_surrogate_is_the_table() {
    let s = TripSurrogate::embedded();
    let (states, resets) = rows();
    assert!(TRIP_PORTS.contains(&PORT));
    for r in &states {
        let t = s
            .throttled(r.aspect, r.kappa_fraction, r.flux_ratio, PORT)
            .expect("a node is served");
        assert!((t.min_gap.value / r.min_gap - 1.0).abs() < 1e-12, "{r:?}");
        assert!(
            (t.pressure_per_flux.value / r.p_005 - 1.0).abs() < 1e-12,
            "{r:?}"
        );
        assert!(t.min_gap.error >= r.min_gap_err * (1.0 - 1e-12));
    }
    for r in &resets {
        let reset = s
            .reset(r.aspect, r.kappa_fraction)
            .expect("a node is served");
        assert!((reset.value - r.reset_ratio).abs() < 1e-12);
        assert!(
            reset.error >= r.reset_err * (1.0 - 1e-12),
            "{r:?}: {reset:?}"
        );
    }
}

/// Leave out an interior node along each axis in turn and predict it: the band of the
/// reduced surrogate must cover the error (its value against the table's, whose own
/// error bar is added).
#[test]
fn the_band_bounds_the_interpolation_error_where_a_node_is_left_out() {
    let (states, resets) = rows();
    let aspects: Vec<f64> = {
        let mut v: Vec<f64> = resets.iter().map(|r| r.aspect).collect();
        v.dedup();
        v
    };
    let fractions: Vec<f64> = {
        let mut v: Vec<f64> = resets.iter().map(|r| r.kappa_fraction).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let ratios: Vec<f64> = {
        let mut v: Vec<f64> = states.iter().map(|r| r.flux_ratio).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let mut worst = [0.0_f64; 3];
    let mut check = |axis: usize, s: &TripSurrogate, r: &TripRow| {
        let Ok(t) = s.throttled(r.aspect, r.kappa_fraction, r.flux_ratio, PORT) else {
            return;
        };
        let e_gap = (t.min_gap.value - r.min_gap).abs();
        let e_p = (t.pressure_per_flux.value - r.p_005).abs();
        let bar_gap = t.min_gap.error + r.min_gap_err;
        let bar_p = t.pressure_per_flux.error + r.pressure_err * r.p_005;
        worst[axis] = worst[axis].max(e_gap / bar_gap).max(e_p / bar_p);
        if e_gap > bar_gap || e_p > bar_p {
            eprintln!(
                "axis {axis}, A {} f {} q {}: gap {:.3} of band, P {:.3}",
                r.aspect,
                r.kappa_fraction,
                r.flux_ratio,
                e_gap / bar_gap,
                e_p / bar_p
            );
        }
    };
    // Along A the rows of one kappa/kappa* have different kappa (kappa* varies with A, and
    // its table's own error shows in them): the left-out row is predicted at its own
    // kappa, over kappa* interpolated in ln A from its neighbours as the design's is.
    let kappa_star = |a: f64| -> f64 {
        resets
            .iter()
            .find(|r| r.aspect == a)
            .map_or(f64::NAN, |r| r.kappa / r.kappa_fraction)
    };
    for w in aspects.windows(3) {
        let (lo, a, hi) = (w[0], w[1], w[2]);
        let x = (a.ln() - lo.ln()) / (hi.ln() - lo.ln());
        let star = kappa_star(lo) + x * (kappa_star(hi) - kappa_star(lo));
        let s = without(|y, _, _| y == a);
        for r in states.iter().filter(|r| r.aspect == a) {
            let mut moved = *r;
            moved.kappa_fraction = r.kappa / star;
            check(0, &s, &moved);
        }
    }
    for &f in &fractions[1..fractions.len() - 1] {
        let s = without(|_, y, _| y == f);
        states
            .iter()
            .filter(|r| r.kappa_fraction == f)
            .for_each(|r| check(1, &s, r));
    }
    for &q in &ratios[1..ratios.len() - 1] {
        let s = without(|_, _, z| z == Some(q));
        states
            .iter()
            .filter(|r| r.flux_ratio == q)
            .for_each(|r| check(2, &s, r));
    }
    eprintln!("largest error over band, leaving out A, kappa/kappa*, Q/Q_c: {worst:?}");
    assert!(worst.iter().all(|w| *w <= 1.0), "{worst:?}");
}

#[test]
fn outside_the_table_it_refuses_and_says_why() {
    let s = TripSurrogate::embedded();
    let [a, f, q] = s.ranges();
    for (aspect, fraction, ratio, port, needle) in [
        (0.5 * a.0, 0.5, 1.5, PORT, "A ="),
        (2.0 * a.1, 0.5, 1.5, PORT, "A ="),
        (8.57, 0.5 * f.0, 1.5, PORT, "kappa*"),
        (8.57, 0.5 * (f.1 + 1.0), 1.5, PORT, "kappa*"),
        (8.57, 0.5, 2.0 * q.1, PORT, "Q/Q_c"),
        (8.57, 0.5, 1.0, PORT, "Q/Q_c"),
        (8.57, 0.5, 1.5, 0.9, "inlet port"),
        (8.57, 0.5, 1.5, 1e-4, "inlet port"),
    ] {
        let e = s
            .throttled(aspect, fraction, ratio, port)
            .expect_err("refused");
        assert!(matches!(e, TripError::Outside { .. }), "{e}");
        let text = e.to_string();
        assert!(text.contains(needle) && text.contains("verify"), "{text}");
    }
}
