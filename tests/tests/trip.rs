//! The trip surrogate against full solves: the throttled state and the reset of a
//! compressible slab, each on a closure mesh and one finer (the table's rule), at points
//! between the table's nodes in kappa/kappa*. The issue's whole set (A = 4, 8.57, 30;
//! kappa = 1e-4, 2e-4, 0.9 kappa*; 1.05 and 1.5 Q_c) is the ignored test, run with
//! `cargo test --release -p softfuse-tests --test trip -- --ignored --nocapture`
//! (`docs/measurements.md` has its output); CI runs one point of it. The law surrogate's
//! open branch below the trip (and the incompressible slab's) is checked the same way.

use softfuse_solver::trip::{PORT_FRACTIONS, open_branch, trip_branch};
use softfuse_solver::{Geometry, MeshSpec, Slab, SteadyProblem};
use softfuse_surrogate::Surrogates;

/// The port the pressures are compared at: the paper's, 0.05 of the radius.
const PORT: usize = 4;

fn check(aspect: f64, kappa: f64, ratios: &[f64]) {
    assert_eq!(PORT_FRACTIONS[PORT], 0.05);
    let s = Surrogates::embedded();
    let (kappa_star, _) = s.compressibility.critical(aspect);
    let fraction = kappa / kappa_star;
    let coarse = MeshSpec::parse("default-closure").expect("a named mesh");
    let solve = |mesh: MeshSpec| {
        let problem = SteadyProblem::compressible(
            Geometry::axisymmetric(aspect).expect("a valid A"),
            Slab::compressible(kappa).expect("a valid kappa"),
            mesh,
        )
        .expect("the problem assembles");
        trip_branch(&problem, ratios).expect("the trip is traced")
    };
    let (c, f) = (solve(coarse), solve(coarse.refined(1)));
    assert!(f.unreached.is_empty() && c.unreached.is_empty());
    let reset = s.trip.reset(aspect, fraction).expect("inside the table");
    let reset_bar = (f.reset_ratio() - c.reset_ratio()).abs();
    eprintln!(
        "A = {aspect}, kappa = {kappa:.3e} ({fraction:.3} kappa*): reset solver {:.6} ± {reset_bar:.1e}, surrogate {:.6} ± {:.1e}",
        f.reset_ratio(),
        reset.value,
        reset.error
    );
    assert!(
        (reset.value - f.reset_ratio()).abs() <= reset.error + reset_bar,
        "reset ratio"
    );
    for (k, &ratio) in ratios.iter().enumerate() {
        let (sf, sc) = (&f.throttled[k], &c.throttled[k]);
        let t = s
            .trip
            .throttled(aspect, fraction, ratio, PORT_FRACTIONS[PORT])
            .expect("inside the table");
        let gap_bar = (sf.min_gap - sc.min_gap).abs();
        let (pf, pc) = (sf.pressure_per_flux[PORT], sc.pressure_per_flux[PORT]);
        let p_bar = (pf - pc).abs();
        eprintln!(
            "  {ratio} Q_c: min gap solver {:.5} ± {gap_bar:.1e}, surrogate {:.5} ± {:.1e}; P/F solver {pf:.5} ± {p_bar:.1e}, surrogate {:.5} ± {:.1e}",
            sf.min_gap,
            t.min_gap.value,
            t.min_gap.error,
            t.pressure_per_flux.value,
            t.pressure_per_flux.error
        );
        assert!(
            (t.min_gap.value - sf.min_gap).abs() <= t.min_gap.error + gap_bar,
            "min gap at {ratio}"
        );
        assert!(
            (t.pressure_per_flux.value - pf).abs() <= t.pressure_per_flux.error + p_bar,
            "pressure at {ratio}"
        );
        let fold = f.fold.pressure_per_flux[PORT];
        assert!(
            (t.fold_pressure_per_flux.value - fold).abs()
                <= t.fold_pressure_per_flux.error + (fold - c.fold.pressure_per_flux[PORT]).abs(),
            "the pressure just below the trip"
        );
    }
}

/// The open branch at `ratios` (in [0, 1]) of the slab `kappa` (0: incompressible)
/// solved on default-closure and one finer, against the law surrogate.
fn check_open(aspect: f64, kappa: f64, ratios: &[f64]) {
    let s = Surrogates::embedded();
    let (kappa_star, _) = s.compressibility.critical(aspect);
    let fraction = kappa / kappa_star;
    let coarse = MeshSpec::parse("default-closure").expect("a named mesh");
    let solve = |mesh: MeshSpec| {
        let g = Geometry::axisymmetric(aspect).expect("a valid A");
        let problem = if kappa == 0.0 {
            SteadyProblem::new(g, mesh)
        } else {
            SteadyProblem::compressible(g, Slab::compressible(kappa).expect("a valid kappa"), mesh)
        }
        .expect("the problem assembles");
        open_branch(&problem, ratios).expect("the open branch is traced")
    };
    let (c, f) = (solve(coarse), solve(coarse.refined(1)));
    eprintln!("A = {aspect}, kappa = {kappa:.3e} ({fraction:.3} kappa*), open branch:");
    for (k, &ratio) in ratios.iter().enumerate() {
        let (sf, sc) = (&f.open[k], &c.open[k]);
        let t = s
            .law
            .open(aspect, fraction, ratio, PORT_FRACTIONS[PORT])
            .expect("inside the table");
        let gap_bar = (sf.min_gap - sc.min_gap).abs();
        let (pf, pc) = (sf.pressure_per_flux[PORT], sc.pressure_per_flux[PORT]);
        let p_bar = (pf - pc).abs();
        eprintln!(
            "  {ratio} Q_c: min gap solver {:.6} ± {gap_bar:.1e}, surrogate {:.6} ± {:.1e}; P/F solver {pf:.6} ± {p_bar:.1e}, surrogate {:.6} ± {:.1e}",
            sf.min_gap,
            t.min_gap.value,
            t.min_gap.error,
            t.pressure_per_flux.value,
            t.pressure_per_flux.error
        );
        assert!(
            (t.min_gap.value - sf.min_gap).abs() <= t.min_gap.error + gap_bar,
            "min gap at {ratio}"
        );
        assert!(
            (t.pressure_per_flux.value - pf).abs() <= t.pressure_per_flux.error + p_bar,
            "pressure at {ratio}"
        );
    }
}

/// One point off the table's nodes (kappa = 1e-4 is 0.305 kappa* at A = 4).
#[test]
fn the_trip_surrogate_agrees_with_full_solves_between_its_nodes() {
    check(4.0, 1e-4, &[1.05, 1.5]);
}

/// The law's open branch off the table's nodes (A = 4 lies between 3 and 5; 0.5 and 0.9
/// between the tabulated Q/Q_c), compressible and incompressible.
#[test]
fn the_law_surrogate_agrees_with_full_solves_between_its_nodes() {
    check_open(4.0, 1e-4, &[0.5, 0.9, 0.99]);
    check_open(4.0, 0.0, &[0.5, 0.9]);
}

/// The whole set of the issue (several minutes).
#[test]
#[ignore]
fn the_trip_surrogate_agrees_with_full_solves_over_the_issues_set() {
    for aspect in [4.0, 8.57, 30.0] {
        let (star, _) = Surrogates::embedded().compressibility.critical(aspect);
        for kappa in [1e-4, 2e-4, 0.9 * star] {
            check(aspect, kappa, &[1.05, 1.5]);
        }
        for kappa in [0.0, 1e-4, 2e-4, 0.9 * star] {
            check_open(aspect, kappa, &[0.5, 0.9, 0.99]);
        }
    }
}
