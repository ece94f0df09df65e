//! The time-dependent cell: early similarity spreading, the rigid-cell front, the
//! approach to the steady solver's state below the fold, choking above it, volume
//! balance at every step, and the pressure-driven supply's steady state.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::transient::{Outcome, Supply, Transient, TransientSettings, simulate};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn cell(a: f64, mesh: MeshSpec) -> SteadyProblem {
    SteadyProblem::new(Geometry::axisymmetric(a).unwrap(), mesh).unwrap()
}

#[test]
fn small_flux_front_follows_the_rigid_cell_law() {
    let p = cell(8.57, MeshSpec::coarse());
    let f = 1e-3; // F_c ~ 12: the slab barely moves
    let run = simulate(
        &p,
        Supply::Flux(f),
        TransientSettings {
            end_time: 5e3,
            ..Default::default()
        },
    )
    .unwrap();
    let mut checked = 0;
    for s in &run.samples {
        if let Some(rf) = s.front
            && s.time > 1e-2
        {
            let rigid = (2.0 * f * s.time).sqrt();
            assert!(
                (rf / rigid - 1.0).abs() < 2e-3,
                "t = {}: r_f {rf} vs rigid {rigid}",
                s.time
            );
            checked += 1;
        }
    }
    assert!(checked > 10, "{checked} samples checked");
}

#[test]
fn early_deformation_spreads_like_the_cube_root_of_time() {
    let p = cell(8.57, MeshSpec::default_mesh());
    // Small F: the gap barely changes, the linear (half-space similarity) regime.
    let f = 0.5;
    let mut t = Transient::new(&p, Supply::Flux(f), TransientSettings::default()).unwrap();
    let mut pts = Vec::new();
    while t.time() < 1e-5 {
        match t.step().unwrap() {
            softfuse_solver::transient::TimeStep::Accepted(s) => {
                // Deformed region ~ t^(1/3) slab depths: between ~20 axis elements and
                // well below one depth.
                if s.time >= 1e-8 {
                    pts.push((s.time.ln(), s.central_deflection.unwrap().ln()));
                }
            }
            softfuse_solver::transient::TimeStep::Finished(o) => panic!("{o:?}"),
        }
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    eprintln!(
        "w(0) ~ t^{slope:.4} over t in [1e-8, 1e-5] ({} samples)",
        pts.len()
    );
    assert!((slope - 1.0 / 3.0).abs() < 0.005, "exponent {slope}");
}

#[test]
fn below_the_fold_the_late_state_is_the_steady_solution() {
    let p = cell(8.57, MeshSpec::coarse());
    let fold = p.fold().unwrap();
    let f = 0.8 * fold.f_crit;
    let run = simulate(&p, Supply::Flux(f), TransientSettings::default()).unwrap();
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    let steady = p.solve_at_flux(f, Some(&run.deflection)).unwrap();
    let scale = steady.deflection.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = run
        .deflection
        .iter()
        .zip(&steady.deflection)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!(
        "late-time vs steady: max |dw| = {diff:.2e} (scale {scale:.3}), {} steps",
        run.steps
    );
    assert!(diff <= 1e-6 * scale, "{diff}");
}

#[test]
fn above_the_fold_the_cell_chokes_in_finite_time() {
    let p = cell(8.57, MeshSpec::coarse());
    let fc = p.fold().unwrap().f_crit;
    let run = simulate(&p, Supply::Flux(1.05 * fc), TransientSettings::default()).unwrap();
    let Outcome::Choked { time, threshold } = run.outcome else {
        panic!("{:?}", run.outcome)
    };
    assert!(time > 0.0 && time.is_finite() && threshold == 1e-3);
    // The gap closes into the rim corner.
    let last = run.samples.last().unwrap();
    assert!(last.min_gap <= 1e-3);
    assert!(
        last.min_gap_distance_from_rim < 0.05,
        "{}",
        last.min_gap_distance_from_rim
    );
    // And below the fold the same mesh does not choke (checked above); slightly above
    // it does, later than a larger overload.
    let faster = simulate(&p, Supply::Flux(1.5 * fc), TransientSettings::default()).unwrap();
    let Outcome::Choked { time: t15, .. } = faster.outcome else {
        panic!("{:?}", faster.outcome)
    };
    assert!(t15 < time, "t_choke(1.5) = {t15} vs t_choke(1.05) = {time}");
}

#[test]
fn injected_volume_balances_at_every_step() {
    let p = cell(6.0, MeshSpec::coarse());
    let fc = p.fold().unwrap().f_crit;
    for ratio in [0.6, 1.2] {
        let run = simulate(&p, Supply::Flux(ratio * fc), TransientSettings::default()).unwrap();
        for s in run.samples.iter().skip(1) {
            // Global: injected = outflow + change of gap volume (zero: confined slab).
            let global = s.injected - s.outflow - s.gap_volume_change;
            // (Roundoff: the volume integral sums O(1) terms of both signs.)
            let tol = 1e-13 + 1e-9 * s.injected;
            assert!(
                global.abs() <= tol,
                "t = {}: {global:e} of {}",
                s.time,
                s.injected
            );
            assert!(
                s.gap_volume_change.abs() <= tol,
                "t = {}: {:e}",
                s.time,
                s.gap_volume_change
            );
            // Outflux = influx: exact up to the roundoff of d(volume)/dt ~ 1e-16/h, so
            // checked once the steps are no longer tiny.
            if s.time > 1e-3 {
                assert!(
                    (s.outflux / s.flux_in - 1.0).abs() < 1e-6,
                    "t = {}: {}",
                    s.time,
                    s.outflux
                );
            }
            // Local, at mid-radius: injected = V(S/2) + int q(S/2) dt (trapezoid in time).
            let local = s.injected - s.inner_volume - s.inner_outflow;
            assert!(
                local.abs() <= 2e-3 * s.injected,
                "t = {}: local {local:e} of {}",
                s.time,
                s.injected
            );
        }
    }
}

#[test]
fn a_pressure_driven_supply_reaches_a_steady_state_instead_of_choking() {
    let p = cell(8.57, MeshSpec::coarse());
    let fold = p.fold().unwrap();
    // The pressure drop from r_in to the rim at the fold, from the steady profile.
    let r_in = 0.1;
    let run = simulate(
        &p,
        Supply::PressureDrop {
            drop: 1.0,
            inlet_radius: r_in,
        },
        TransientSettings::default(),
    )
    .unwrap();
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    let f1 = run.samples.last().unwrap().flux_in;
    // Pressures far beyond the one that would push F_c through: still steady, below F_c.
    for drop in [20.0, 100.0, 1000.0] {
        let run = simulate(
            &p,
            Supply::PressureDrop {
                drop,
                inlet_radius: r_in,
            },
            TransientSettings::default(),
        )
        .unwrap();
        let last = run.samples.last().unwrap();
        eprintln!(
            "drop {drop}: {:?}, F = {:.4} (F_c {:.4}), min gap {:.4}",
            run.outcome, last.flux_in, fold.f_crit, last.min_gap
        );
        assert!(
            matches!(run.outcome, Outcome::Steady { .. }),
            "{drop}: {:?}",
            run.outcome
        );
        assert!(last.flux_in < fold.f_crit && last.flux_in > f1);
        assert!(last.min_gap > 0.0);
    }
}

#[test]
fn the_boundary_layer_chokes_above_and_settles_below_its_fold() {
    let p =
        SteadyProblem::new(Geometry::boundary_layer(10.0).unwrap(), MeshSpec::coarse()).unwrap();
    let lc = p.fold().unwrap().f_crit;
    let below = simulate(&p, Supply::Flux(0.8 * lc), TransientSettings::default()).unwrap();
    assert!(
        matches!(below.outcome, Outcome::Steady { .. }),
        "{:?}",
        below.outcome
    );
    let steady = p.solve_at_flux(0.8 * lc, Some(&below.deflection)).unwrap();
    let diff = below
        .deflection
        .iter()
        .zip(&steady.deflection)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-5, "{diff}");
    let above = simulate(&p, Supply::Flux(1.1 * lc), TransientSettings::default()).unwrap();
    assert!(
        matches!(above.outcome, Outcome::Choked { .. }),
        "{:?}",
        above.outcome
    );
}

#[test]
fn bad_input_is_refused() {
    let p = cell(4.0, MeshSpec::coarse());
    for supply in [
        Supply::Flux(0.0),
        Supply::Flux(-1.0),
        Supply::Flux(f64::NAN),
    ] {
        assert!(simulate(&p, supply, TransientSettings::default()).is_err());
    }
    let e = simulate(
        &p,
        Supply::PressureDrop {
            drop: -1.0,
            inlet_radius: 0.1,
        },
        TransientSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("pressure-drop"), "{e}");
    let e = simulate(
        &p,
        Supply::Flux(1.0),
        TransientSettings {
            end_time: 0.0,
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("end-time"), "{e}");
}

/// The choke time's error bar (`choke_time_with_error`: tolerance Richardson on the
/// requested mesh, the mesh pair, the closure threshold) bounds its actual error: on the
/// default/fine pair (the product's) at A = 4, 1.2 Q_c, against a reference on the xfine
/// mesh at tolerance 1e-5 (its own errors, measured in the convergence study at A = 8.57:
/// time 5e-6, mesh ~1e-5 relative; the bar is checked with 5e-5 relative added).
#[test]
fn the_choke_time_error_bar_bounds_its_error() {
    use softfuse_solver::transient::{
        ChokeStudy, choke_time_observed, choke_time_with_error, gap_crossing_time,
    };
    let (default, fine, xfine) = (
        cell(4.0, MeshSpec::default_mesh()),
        cell(4.0, MeshSpec::parse("fine").unwrap()),
        cell(4.0, MeshSpec::parse("xfine").unwrap()),
    );
    let study = ChokeStudy {
        requested_flux: default.fold().unwrap().f_crit,
        requested: &default,
        finer_flux: fine.fold().unwrap().f_crit,
        finer: &fine,
    };
    let e = choke_time_with_error(&study, 1.2, softfuse_solver::observe::unobserved).unwrap();
    let settings = TransientSettings {
        tolerance: 1e-5,
        ..Default::default()
    };
    let mut samples = Vec::new();
    let reference = choke_time_observed(
        &xfine,
        xfine.fold().unwrap().f_crit,
        1.2,
        settings,
        |s: &softfuse_solver::transient::Sample| {
            samples.push(*s);
            true
        },
    )
    .unwrap();
    let at = gap_crossing_time(&samples, 1e-3).unwrap();
    assert!(
        (at - reference.choke_time).abs() < 1e-12 * at,
        "{at} vs {}",
        reference.choke_time
    );
    let error = (e.choke_time - reference.choke_time).abs();
    eprintln!(
        "A = 4, 1.2 Q_c: t = {:.7} +/- {:.1e} (time {:.1e}, mesh {:.1e}, threshold {:.1e}) vs reference {:.7}: error {error:.1e}",
        e.choke_time, e.error, e.time_error, e.mesh_error, e.threshold_error, reference.choke_time
    );
    assert!(
        error <= e.error + 5e-5 * reference.choke_time,
        "{error} > {}",
        e.error
    );
    // A bar, not a blanket: within a few times the actual error here.
    assert!(e.error < 2e-3 * e.choke_time, "{}", e.error);
    assert!(e.time_at_gap_1e2 < e.choke_time && e.choke_time <= e.time_at_zero_gap + e.error);
}

#[test]
fn gap_crossings_interpolate_between_samples() {
    use softfuse_solver::transient::{Sample, gap_crossing_time, zero_gap_time};
    let p = cell(8.57, MeshSpec::coarse());
    let t = Transient::new(&p, Supply::Flux(1.0), TransientSettings::default()).unwrap();
    let template: Sample = t.last_sample();
    let at = |time: f64, min_gap: f64| Sample {
        time,
        min_gap,
        ..template
    };
    let samples = [at(0.0, 1.0), at(1.0, 0.5), at(2.0, 0.1), at(3.0, 0.05)];
    assert_eq!(gap_crossing_time(&samples, 0.3), Some(1.5));
    assert_eq!(gap_crossing_time(&samples, 1e-3), None);
    // From the last two: 0.1 at 2, 0.05 at 3 -> zero at 4.
    assert_eq!(zero_gap_time(&samples), Some(4.0));
    assert_eq!(zero_gap_time(&samples[..1]), None);
    // Closure diagnostics: only rises below 0.05 b count, relative to the gap before.
    use softfuse_solver::transient::ClosureResolution;
    let falling = ClosureResolution::of(&samples);
    assert!(!falling.under_resolved(), "{falling:?}");
    let hopping = [
        at(0.0, 0.1),
        at(1.0, 0.2), // a rise above 0.05 b does not count
        at(2.0, 0.04),
        at(3.0, 0.05),
        at(4.0, 0.01),
        at(5.0, 0.011),
    ];
    let c = ClosureResolution::of(&hopping);
    assert_eq!(c.rises, 2);
    assert!((c.largest_rise - 0.25).abs() < 1e-12, "{c:?}");
}

/// A real run's closure: the minimum gap hops as the neck crosses the nodes of every mesh
/// (README, "Time evolution and choking"), and the diagnostic says so.
#[test]
fn a_choke_reports_its_under_resolved_closure() {
    use softfuse_solver::transient::ClosureResolution;
    let p = cell(8.57, MeshSpec::coarse());
    let fc = p.fold().unwrap().f_crit;
    let run = simulate(&p, Supply::Flux(1.2 * fc), TransientSettings::default()).unwrap();
    assert!(matches!(run.outcome, Outcome::Choked { .. }));
    let c = ClosureResolution::of(&run.samples);
    assert!(c.under_resolved() && c.largest_rise > 0.01, "{c:?}");
}

/// The default tolerance's choke time is within 2e-4 of the time-converged one on its
/// mesh (tolerance 1e-7), near the rating and well above it, and the early spreading is
/// not step-ratio limited: the BDF4 of the log-time `ln(t + t_0)` takes its geometric
/// steps as constant ones (BDF4 in `t` itself may grow its step by at most 1.2 per step,
/// 13 steps a decade: 90 steps from the first step, 1e-10, to 1e-3, where a loose
/// tolerance would allow fewer).
#[test]
fn a_default_run_is_converged_in_time_and_takes_few_early_steps() {
    let p = cell(8.57, MeshSpec::coarse());
    let fc = p.fold().unwrap().f_crit;
    let tight = TransientSettings {
        tolerance: 1e-7,
        ..Default::default()
    };
    for ratio in [1.02, 1.2, 3.0] {
        let run = simulate(&p, Supply::Flux(ratio * fc), TransientSettings::default()).unwrap();
        let converged = simulate(&p, Supply::Flux(ratio * fc), tight).unwrap();
        let (Outcome::Choked { time: t, .. }, Outcome::Choked { time: t_ref, .. }) =
            (run.outcome, converged.outcome)
        else {
            panic!("{:?} {:?}", run.outcome, converged.outcome)
        };
        assert!(
            (t / t_ref - 1.0).abs() <= 2e-4,
            "Q/Q_c = {ratio}: {t} at the default tolerance, {t_ref} converged"
        );
    }
    // Where the step ratio, not the accuracy, would limit the early steps: tolerance 1e-3.
    let loose = TransientSettings {
        tolerance: 1e-3,
        ..Default::default()
    };
    let run = simulate(&p, Supply::Flux(1.2 * fc), loose).unwrap();
    let early = run.samples.iter().filter(|s| s.time <= 1e-3).count();
    assert!(early < 60, "{early} steps to t = 1e-3");
}

/// The `closure` mesh (the coarse mesh with the fine mesh's rim-corner and surface
/// gradings, where every stage of the closure happens) gives one run to choke, at the
/// default tolerance, within 2e-4 of the converged choke time; the default mesh, 8.5e-4
/// early at 1.02 Q_c, does not. Converged: each of the default, fine and xfine meshes
/// extrapolated in the tolerance (1e-4, 1e-5, 1e-6), then in the mesh (README, the
/// choke-time convergence table; `scripts/choke-converged.py`).
#[test]
fn one_run_on_the_closure_mesh_is_within_2e_4_of_the_converged_choke_time() {
    let time = |geometry: Geometry, mesh: MeshSpec, ratio: f64| {
        let p = SteadyProblem::new(geometry, mesh).unwrap();
        let fc = p.fold().unwrap().f_crit;
        let run = simulate(&p, Supply::Flux(ratio * fc), TransientSettings::default()).unwrap();
        let Outcome::Choked { time, .. } = run.outcome else {
            panic!("{:?}", run.outcome)
        };
        time
    };
    let cell = Geometry::axisymmetric(8.57).unwrap();
    let layer = Geometry::of_aspect(f64::INFINITY).unwrap();
    for (geometry, ratio, converged) in [
        (cell, 1.02, 1.860780),
        (cell, 1.05, 1.215972),
        (cell, 5.0, 0.0523816),
        (layer, 1.02, 1.959293),
    ] {
        let t = time(geometry, MeshSpec::closure(), ratio);
        let error = t / converged - 1.0;
        eprintln!(
            "{:?} at {ratio} Q_c: {t:.7} on the closure mesh, {error:+.1e}",
            geometry.aspect()
        );
        assert!(error.abs() <= 2e-4, "{ratio}: {t} against {converged}");
    }
    let t = time(cell, MeshSpec::default_mesh(), 1.02);
    assert!(t / 1.860780 - 1.0 < -4e-4, "the default mesh: {t}");
}
