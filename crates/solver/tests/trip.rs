//! The trip of a compressible slab: the throttled branch above the cutoff, its lower
//! turning point (the reset), the steady pressure they are reported with, and the time
//! run that settles on the same state.

use softfuse_solver::transient::{Outcome, Supply, TransientSettings, simulate};
use softfuse_solver::trip::{PORT_FRACTIONS, trip_branch};
use softfuse_solver::{Geometry, MeshSpec, Slab, SolverError, SteadyProblem};

fn problem(aspect: f64, kappa: f64, mesh: MeshSpec) -> SteadyProblem {
    SteadyProblem::compressible(
        Geometry::axisymmetric(aspect).expect("a valid aspect ratio"),
        Slab::compressible(kappa).expect("a valid compressibility"),
        mesh,
    )
    .expect("the problem assembles")
}

/// In the undeformed gap the steady pressure per unit flux is `ln(A/r)` exactly.
#[test]
fn the_rigid_gap_pressure_is_the_logarithm() {
    let p = problem(8.57, 2e-4, MeshSpec::coarse());
    let w = vec![0.0; p.nodes().len()];
    for r in [0.01, 0.1, 0.7, 3.3] {
        let got = p.pressure_drop_per_flux(&w, r).unwrap();
        let exact = (8.57_f64 / r).ln();
        assert!(
            (got - exact).abs() < 1e-8 * exact,
            "r = {r}: {got} vs {exact}"
        );
    }
    assert!(p.pressure_drop_per_flux(&w, 0.0).is_none());
    assert!(p.pressure_drop_per_flux(&w, 8.57).is_none());
}

/// The branch folds, turns up again a little below the fold (the reset) and rises on the
/// throttled branch; the states are ordered as the physics says and the reset ratio is
/// mesh-converged.
#[test]
fn the_branch_trips_above_the_fold_and_resets_just_below_it() {
    let ratios = [1.05, 1.5];
    let coarse = trip_branch(&problem(8.57, 2e-4, MeshSpec::coarse()), &ratios).unwrap();
    let default = trip_branch(&problem(8.57, 2e-4, MeshSpec::default_mesh()), &ratios).unwrap();
    for t in [&coarse, &default] {
        let r = t.reset_ratio();
        assert!(r > 0.99 && r < 1.0, "reset ratio {r}");
        // The reset state is more closed than the fold, less than any throttled one.
        assert!(t.reset.min_gap < t.fold.min_gap);
        let [low, high] = [&t.throttled[0], &t.throttled[1]];
        assert!((low.flux_ratio - 1.05).abs() < 1e-12 && (high.flux_ratio - 1.5).abs() < 1e-12);
        assert!(low.min_gap < t.reset.min_gap && high.min_gap < low.min_gap);
        // The pressure jumps at the trip: many times the fold's at every port.
        for k in 0..PORT_FRACTIONS.len() {
            assert!(low.pressure(k) > 3.0 * t.fold.pressure(k), "port {k}");
            assert!(high.pressure(k) > low.pressure(k));
        }
        // The hysteresis loop: up to the fold, back down to the reset, up again.
        let top = t.points.iter().map(|p| p.flux).fold(0.0, f64::max);
        assert!(top >= 1.5 * t.fold.flux * (1.0 - 1e-9));
    }
    // Measured: 0.997064 (default) and 0.997163 (fine), 0.997170 (xfine).
    assert!((coarse.reset_ratio() - default.reset_ratio()).abs() < 1e-3);
    // The throttled pressure converges fast (the gap at the neck does not: it is the
    // minimum of a sharp profile).
    let k = 3;
    let rel = (coarse.throttled[1].pressure(k) / default.throttled[1].pressure(k) - 1.0).abs();
    assert!(rel < 0.01, "pressure at 1.5 F_c: coarse vs default {rel}");
}

/// The throttled state is the state a time run settles in: from the undeformed cell at
/// 1.05 F_c the run ends steady at the state the trip gives, and its inlet pressure,
/// read from the run's own pressure field, is the steady one.
#[test]
fn a_time_run_above_the_cutoff_settles_in_the_throttled_state() {
    let p = problem(8.57, 2e-4, MeshSpec::coarse());
    let trip = trip_branch(&p, &[1.05]).unwrap();
    let state = &trip.throttled[0];
    let k = PORT_FRACTIONS.iter().position(|r| *r == 0.05).unwrap();
    let settings = TransientSettings {
        pressure_radius: Some(PORT_FRACTIONS[k] * 8.57),
        ..Default::default()
    };
    let run = simulate(&p, Supply::Flux(state.flux), settings).unwrap();
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    let diff = run
        .deflection
        .iter()
        .zip(&state.deflection)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-4, "time run vs trip state: {diff}");
    let last = run.samples.last().unwrap();
    let read = last.inlet_pressure.unwrap();
    assert!(
        (read / state.pressure(k) - 1.0).abs() < 1e-4,
        "run's pressure {read} vs steady {}",
        state.pressure(k)
    );
    // The pressure rose to it without overshooting (by more than 1e-5 of itself:
    // measured 1.3e-6 on the way in).
    let peak = run
        .samples
        .iter()
        .filter_map(|s| s.inlet_pressure)
        .fold(0.0, f64::max);
    assert!(peak <= read * (1.0 + 1e-5), "peak {peak} vs final {read}");
}

/// No throttled branch where there is none: the incompressible slab chokes, a slab past
/// kappa* has no fold, and the requested overloads are checked.
#[test]
fn the_trip_is_refused_where_the_slab_has_no_throttled_branch() {
    let g = Geometry::axisymmetric(8.57).unwrap();
    let incompressible = SteadyProblem::new(g, MeshSpec::coarse()).unwrap();
    let e = trip_branch(&incompressible, &[1.05]).unwrap_err();
    assert!(matches!(e, SolverError::NoThrottledState { .. }), "{e}");
    assert!(e.to_string().contains("chokes"), "{e}");
    let soft = problem(8.57, 1e-3, MeshSpec::coarse());
    let e = trip_branch(&soft, &[1.05]).unwrap_err();
    assert!(matches!(e, SolverError::NoFold { .. }), "{e}");
    let p = problem(8.57, 2e-4, MeshSpec::coarse());
    for bad in [1.0, 0.5, f64::NAN, 25.0] {
        let e = trip_branch(&p, &[bad]).unwrap_err();
        assert!(e.is_input() && e.to_string().contains("flux-ratio"), "{e}");
    }
}

/// The hysteresis loop with time runs started on the throttled branch: lowered to a flux
/// between the reset and the fold the cell stays throttled (the branch is stable there),
/// lowered below the reset it reopens onto the open branch.
#[test]
fn the_throttled_branch_holds_down_to_the_reset_and_reopens_below_it() {
    use softfuse_solver::transient::Transient;
    let p = problem(8.57, 2e-4, MeshSpec::coarse());
    let trip = trip_branch(&p, &[1.05]).unwrap();
    let (fc, r) = (trip.fold.flux, trip.reset_ratio());
    let start = &trip.throttled[0];
    let run_to = |ratio: f64| {
        Transient::new(&p, Supply::Flux(ratio * fc), TransientSettings::default())
            .unwrap()
            .starting_from(&start.deflection, start.flux)
            .unwrap()
            .run()
            .unwrap()
    };
    for share in [0.2, 0.8] {
        let ratio = r + share * (1.0 - r);
        let run = run_to(ratio);
        assert!(
            matches!(run.outcome, Outcome::Steady { .. }),
            "{:?}",
            run.outcome
        );
        let gap = run.samples.last().unwrap().min_gap;
        assert!(
            gap < trip.reset.min_gap,
            "at {ratio} F_c: throttled gap {gap}"
        );
        // The balance holds from the start's volume: injected = outflow + change.
        let last = run.samples.last().unwrap();
        let balance = last.injected - last.outflow - last.gap_volume_change;
        assert!(balance.abs() < 1e-6 * last.injected, "balance {balance}");
    }
    let below = 0.99 * r;
    let run = run_to(below);
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    let open = p.open_state(below * fc).unwrap();
    let diff = run
        .deflection
        .iter()
        .zip(&open.deflection)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-4, "reopened state vs the open branch: {diff}");
    assert!(run.samples.last().unwrap().min_gap > trip.reset.min_gap);
    // Started full: no front, and the first sample is the start.
    assert!(run.samples.iter().all(|s| s.front.is_none()));
    assert!((run.samples[0].min_gap - start.min_gap).abs() < 1e-12);
}

/// The open branch below the trip (the law's lower branch): at `F = 0` the rigid gap's
/// `ln(R_o/r_in)`, the same fold as the trip's, a pressure that rises with the flux all
/// the way to the fold (a pressure supply can hold every state of it), the incompressible
/// slab served too, and mesh-converged pressures.
#[test]
fn the_open_branch_rises_in_pressure_up_to_the_fold() {
    use softfuse_solver::trip::open_branch;
    let ratios = [0.0, 0.5, 0.9, 0.99, 1.0];
    let p = problem(8.57, 2e-4, MeshSpec::coarse());
    let open = open_branch(&p, &ratios).unwrap();
    let trip = trip_branch(&p, &[1.05]).unwrap();
    assert_eq!(open.fold.flux, trip.fold.flux);
    assert_eq!(open.open.len(), ratios.len());
    for (k, r) in PORT_FRACTIONS.iter().enumerate() {
        let rigid = (1.0 / r).ln();
        let got = open.open[0].pressure_per_flux[k];
        assert!((got - rigid).abs() < 1e-9 * rigid, "port {r}: {got}");
        let fold = open.open[4].pressure_per_flux[k];
        assert_eq!(fold, trip.fold.pressure_per_flux[k]);
        for w in open.open.windows(2) {
            assert!(w[1].pressure(k) > w[0].pressure(k), "port {r}");
            assert!(w[1].min_gap < w[0].min_gap);
        }
    }
    for (s, r) in open.open.iter().zip(ratios) {
        assert_eq!(s.flux_ratio, r);
        assert!((s.flux - r * open.fold.flux).abs() <= 1e-12 * open.fold.flux);
    }
    // Refined twice, the pressure at 0.99 F_c converges: each refinement moves it by
    // under half the previous move (the loop table's bars are such differences).
    let at = |mesh| {
        open_branch(&problem(8.57, 2e-4, mesh), &[0.99])
            .unwrap()
            .open[0]
            .pressure_per_flux[4]
    };
    let (c, d, f) = (
        open.open[3].pressure_per_flux[4],
        at(MeshSpec::default_mesh()),
        at(MeshSpec::default_mesh().refined(1)),
    );
    assert!((f - d).abs() < 0.5 * (d - c).abs(), "{c} {d} {f}");
    assert!((f / d - 1.0).abs() < 1e-2, "{d} vs {f}");
    let g = Geometry::axisymmetric(8.57).unwrap();
    let incompressible = SteadyProblem::new(g, MeshSpec::coarse()).unwrap();
    let open = open_branch(&incompressible, &[0.5, 1.0]).unwrap();
    assert!(open.open[1].pressure(4) > open.open[0].pressure(4));
    for bad in [-0.1, 1.01, f64::NAN] {
        let e = open_branch(&p, &[bad]).unwrap_err();
        assert!(e.is_input() && e.to_string().contains("flux-ratio"), "{e}");
    }
}
