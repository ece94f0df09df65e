//! The channel cell in time: a run below the fold settles on the steady branch, one above
//! it chokes, the fold divides the two, the time to choke converges with the tolerance,
//! and a narrow bonded channel settles (throttles) well above the plane-strain cutoff.

use softfuse_solver::channel::{
    ChannelGeometry, ChannelMeshSpec, ChannelOutcome, ChannelProblem, ChannelProgress, ChannelRun,
    ChannelRunOutcome, ChannelRunSettings, ChannelSample, SideWalls,
};
use softfuse_solver::material::Slab;

fn problem(length: f64, width: f64, walls: SideWalls, mesh: &str) -> ChannelProblem {
    let g = ChannelGeometry::new(length, width, walls).expect("geometry");
    let spec = ChannelMeshSpec::parse(mesh).expect("mesh");
    ChannelProblem::new(g, spec, Slab::INCOMPRESSIBLE).expect("problem")
}

fn fold_flux(p: &ChannelProblem) -> f64 {
    match p.fold(&mut |_: &ChannelProgress| true).expect("fold") {
        ChannelOutcome::Fold(f) => f.point.flux,
        ChannelOutcome::NoFold { .. } => panic!("expected a fold"),
    }
}

fn run(p: &ChannelProblem, flux: f64, tolerance: f64) -> ChannelRun {
    let settings = ChannelRunSettings {
        tolerance,
        ..ChannelRunSettings::default()
    };
    p.run(flux, settings, |_: &ChannelSample| true)
        .expect("run")
}

fn choke_time(r: &ChannelRun) -> f64 {
    match r.outcome {
        ChannelRunOutcome::Choked { time, .. } => time,
        other => panic!("expected a choke, got {other:?}"),
    }
}

/// The run's end state satisfies the steady equations: the steady solve at the run's
/// final inlet pressure gives back the run's flux.
fn assert_settled_on_branch(p: &ChannelProblem, r: &ChannelRun, flux: f64) {
    assert!(
        matches!(r.outcome, ChannelRunOutcome::Steady { .. }),
        "expected a steady state, got {:?}",
        r.outcome
    );
    let last = r.samples.last().expect("samples");
    let state = r.state.as_ref().expect("final state");
    let (point, _) = p
        .state_at_inlet_pressure(last.inlet_pressure, state)
        .expect("steady solve");
    assert!(
        ((point.flux - flux) / flux).abs() < 1e-6,
        "steady flux {} at the run's inlet pressure, run at {flux}",
        point.flux
    );
}

#[test]
fn below_the_fold_a_run_settles_on_the_steady_branch_and_conserves_the_slab_volume() {
    let p = problem(8.0, 0.5, SideWalls::Frictionless, "default");
    let fold = fold_flux(&p);
    let r = run(&p, 0.9 * fold, 1e-4);
    assert_settled_on_branch(&p, &r, 0.9 * fold);
    // The incompressible, fully confined slab displaces no volume at any time.
    let worst = r
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.deflection_volume.abs()));
    assert!(worst < 1e-12, "slab volume change {worst:e}");
    // The gap closes monotonically towards the steady bulge, to within the local
    // tolerance (measured: a largest rise of 3.9e-6 b in the slow approach).
    let rise = r
        .samples
        .windows(2)
        .fold(0.0f64, |m, s| m.max(s[1].min_gap - s[0].min_gap));
    assert!(rise < 1e-4, "the minimum gap rose by {rise:e}");
}

#[test]
fn the_fold_divides_the_runs_that_settle_from_those_that_choke() {
    let p = problem(8.0, 0.5, SideWalls::Frictionless, "default");
    let fold = fold_flux(&p);
    let below = run(&p, 0.98 * fold, 1e-4);
    assert_settled_on_branch(&p, &below, 0.98 * fold);
    let above = run(&p, 1.02 * fold, 1e-4);
    assert!(choke_time(&above) > 0.0);
    // Just above the fold the run lingers near the fold's state before it closes, so it
    // takes longer than at a larger overload.
    let faster = run(&p, 1.1 * fold, 1e-4);
    assert!(choke_time(&faster) < choke_time(&above));
}

#[test]
fn the_time_to_choke_converges_with_the_tolerance() {
    let p = problem(8.0, 0.5, SideWalls::Frictionless, "default");
    let fold = fold_flux(&p);
    let t: Vec<f64> = [1e-4, 1e-5, 1e-6]
        .iter()
        .map(|tol| choke_time(&run(&p, 1.1 * fold, *tol)))
        .collect();
    let (d1, d2) = ((t[1] - t[0]).abs(), (t[2] - t[1]).abs());
    // BDF2 with the step from a tolerance tau: a global error of order tau^(2/3), a
    // ratio of 10^(2/3) = 4.6 per decade (measured 4.3).
    assert!(d2 < d1 / 3.0, "differences {d1:e}, {d2:e} of {t:?}");
    assert!(d2 / t[2] < 1e-3, "{t:?}");
}

#[test]
fn a_narrow_bonded_channel_settles_at_twice_the_plane_strain_cutoff() {
    // The plane-strain channel of the same length folds at 1.4510 (default mesh); the
    // bonded channel two depths wide has no fold and throttles.
    let strain = problem(8.0, 0.5, SideWalls::Frictionless, "default");
    let flux = 2.0 * fold_flux(&strain);
    let p = problem(8.0, 2.0, SideWalls::Bonded, "default");
    let r = run(&p, flux, 1e-4);
    assert_settled_on_branch(&p, &r, flux);
    let last = r.samples.last().expect("samples");
    assert!(last.min_gap > 0.1 && last.min_gap < 0.3, "{last:?}");
    // The side wall pins the surface: the gap along it stays open.
    assert!((last.wall_gap - 1.0).abs() < 1e-12, "{last:?}");
}

#[test]
fn bad_run_settings_are_refused_with_the_accepted_range() {
    let p = problem(8.0, 0.5, SideWalls::Frictionless, "coarse");
    let bad = ChannelRunSettings {
        tolerance: 0.5,
        ..ChannelRunSettings::default()
    };
    let e = p
        .run(1.0, bad, |_: &ChannelSample| true)
        .expect_err("tolerance 0.5");
    assert!(e.to_string().contains("tolerance"), "{e}");
    let e = p
        .run(
            f64::NAN,
            ChannelRunSettings::default(),
            |_: &ChannelSample| true,
        )
        .expect_err("NaN flux");
    assert!(e.to_string().contains("flux"), "{e}");
}

#[test]
fn a_study_with_its_error_bar_quotes_the_finer_mesh_and_bounds_the_difference() {
    use softfuse_solver::channel::{ChannelDrive, ChannelTimeVerdict, channel_time_study};
    let g = ChannelGeometry::new(8.0, 2.0, SideWalls::Bonded).expect("geometry");
    let coarse = ChannelMeshSpec::parse("coarse").expect("mesh");
    let study = channel_time_study(
        g,
        coarse,
        Slab::INCOMPRESSIBLE,
        ChannelDrive::Flux(2.5),
        ChannelRunSettings::default(),
        true,
        |_: &_| true,
    )
    .expect("study");
    assert_eq!(study.runs.len(), 3);
    assert_eq!(study.runs[0].mesh, "coarse");
    assert_eq!(study.runs[2].mesh, "default");
    assert!((study.runs[2].tolerance - study.runs[1].tolerance / 10.0).abs() < 1e-18);
    let gap = |k: usize| study.runs[k].run.samples.last().expect("samples").min_gap;
    match study.verdict {
        ChannelTimeVerdict::Settles {
            min_gap,
            min_gap_error,
            ..
        } => {
            assert_eq!(min_gap, gap(2));
            assert!((min_gap_error - (gap(2) - gap(0)).abs()).abs() < 1e-15);
            // The two tolerances on the finer mesh agree far inside the mesh's bar.
            assert!((gap(2) - gap(1)).abs() < 0.1 * min_gap_error, "{study:?}");
        }
        other => panic!("expected a settling channel, got {other:?}"),
    }
}

#[test]
fn the_limiting_flux_of_a_narrow_channel_is_bracketed_by_runs_that_settle_and_choke() {
    let p = problem(8.0, 2.0, SideWalls::Bonded, "coarse");
    let last = match p.fold(&mut |_: &ChannelProgress| true).expect("branch") {
        ChannelOutcome::NoFold { branch, .. } => branch.last().expect("points").flux,
        ChannelOutcome::Fold(_) => panic!("the narrow bonded channel has no steady fold"),
    };
    let b = p
        .choke_bracket(
            last,
            2e-3,
            ChannelRunSettings::default(),
            |_: &ChannelSample| true,
        )
        .expect("runs")
        .expect("a bracket");
    // On the coarse mesh a run from rest at the branch's last point already reaches the
    // choke threshold, so the bracket lies just below it.
    assert!(b.converged && b.settles < b.chokes && b.chokes <= last && b.settles > 0.9 * last);
    assert!((b.chokes - b.settles) / b.chokes <= 2e-3, "{b:?}");
    // Either side of it, the runs do what the bracket says.
    assert!(matches!(
        run(&p, b.settles * 0.995, 1e-4).outcome,
        ChannelRunOutcome::Steady { .. }
    ));
    assert!(matches!(
        run(&p, b.chokes * 1.005, 1e-4).outcome,
        ChannelRunOutcome::Choked { .. }
    ));
}
