//! The off-centre cell through its public path: the centred inlet reproduces
//! the axisymmetric fold on the same mesh, the inlet at `theta = pi` gives the same cutoff
//! as at `theta = 0`, and the cutoff starts quadratically in the offset.

// A test that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::offcentre::{AngularResolution, OffCentreProblem};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

const SMALL: AngularResolution = AngularResolution { modes: 4, rays: 9 };

fn fold_on(a: f64, eps: f64, spec: MeshSpec, resolution: AngularResolution) -> f64 {
    OffCentreProblem::new(a, eps, spec, resolution)
        .unwrap()
        .fold()
        .unwrap()
        .c_crit
}

fn fold(a: f64, eps: f64, resolution: AngularResolution) -> f64 {
    fold_on(a, eps, MeshSpec::coarse(), resolution)
}

/// `eps = 0` through the rays, the modes and the off-centre continuation gives the
/// axisymmetric fold of the same mesh to 1e-8, traced from rest and from the warm start.
#[test]
fn the_centred_inlet_reproduces_the_axisymmetric_fold() {
    for a in [2.0, 8.57] {
        let axisymmetric =
            SteadyProblem::new(Geometry::axisymmetric(a).unwrap(), MeshSpec::coarse())
                .unwrap()
                .fold()
                .unwrap()
                .c_crit;
        let problem = OffCentreProblem::new(a, 0.0, MeshSpec::coarse(), SMALL).unwrap();
        for (how, c) in [
            ("from rest", problem.fold_from_rest().unwrap().c_crit),
            ("warm", problem.fold().unwrap().c_crit),
        ] {
            let error = (c / axisymmetric - 1.0).abs();
            eprintln!("A = {a}, {how}: {c:.12} against {axisymmetric:.12} ({error:.1e})");
            assert!(
                error < 1e-8,
                "A = {a}, {how}: {c} against {axisymmetric} ({error:e})"
            );
        }
    }
}

/// The inlet on `theta = pi` is the inlet on `theta = 0` turned over: the same cutoff to
/// the fold's tolerance, so `C(A, eps)` is even in `eps`.
#[test]
fn the_inlet_opposite_gives_the_same_cutoff() {
    let a = 4.0;
    let (plus, minus) = (fold(a, 0.3, SMALL), fold(a, -0.3, SMALL));
    eprintln!("theta = 0: {plus:.12}, theta = pi: {minus:.12}");
    assert!((plus / minus - 1.0).abs() < 1e-9, "{plus} against {minus}");
    // And it is not the centred cell's.
    assert!((plus / fold(a, 0.0, SMALL) - 1.0).abs() > 1e-3);
}

/// The fold is smooth and even in `eps`: `C(eps) - C(0)` grows as `eps^2` (halving the
/// offset quarters the change, to within 3 %; measured 4.005). On the default mesh: on
/// the coarse one the ratios are 3.84 (0.05/0.025) and 4.36 (0.1/0.05), its error in the
/// change (about 1e-4 of C, measured against the default mesh) being comparable with the
/// change itself at these offsets (1e-3 to 1e-2 of C).
#[test]
fn the_cutoff_starts_quadratically_in_the_offset() {
    let a = 4.0;
    let spec = MeshSpec::default_mesh();
    let c0 = fold_on(a, 0.0, spec, SMALL);
    let d1 = fold_on(a, 0.05, spec, SMALL) - c0;
    let d2 = fold_on(a, 0.025, spec, SMALL) - c0;
    let ratio = d1 / d2;
    eprintln!(
        "C(0) = {c0:.10}, C(0.05) - C(0) = {d1:.4e}, C(0.025) - C(0) = {d2:.4e}, ratio {ratio:.4}"
    );
    assert!(
        (ratio / 4.0 - 1.0).abs() < 0.1,
        "ratio {ratio} (changes {d1:e}, {d2:e})"
    );
}

/// The steady state at a flux: with the centred inlet it is the axisymmetric branch's
/// point at that flux (its bulge, the same on every ray); with the inlet off centre the
/// state solved at a branch point's flux has that point's bulge and angle, and the flux
/// is hit to its tolerance; above the fold there is none.
#[test]
fn the_state_at_a_flux_lies_on_the_branch() {
    let a = 4.0;
    let geometry = Geometry::axisymmetric(a).unwrap();
    let axisymmetric = SteadyProblem::new(geometry, MeshSpec::coarse()).unwrap();
    // Below the fold's bulge (0.67 b at A = 4): the rising branch only.
    let (branch, _) = axisymmetric.branch(0.6).unwrap();
    let centred = OffCentreProblem::new(a, 0.0, MeshSpec::coarse(), SMALL).unwrap();
    for p in branch.iter().step_by(5) {
        let s = centred.state_at_flux(p.flux).unwrap();
        let spread = s
            .rim_bulge
            .iter()
            .fold(0.0_f64, |m, (_, b)| m.max((b - s.bulge_height).abs()));
        eprintln!(
            "F = {:.6}: bulge {:.10} against {:.10}, spread over the rays {spread:.1e}",
            p.flux, s.bulge_height, p.bulge_height
        );
        assert!((s.bulge_height - p.bulge_height).abs() < 1e-8);
        assert!(spread < 1e-10);
        assert!((s.flux / p.flux - 1.0).abs() < 1e-9);
    }

    let off = centred.at_offset(0.3).unwrap();
    let off_fold = off.fold_from_rest().unwrap();
    let points = &off_fold.branch;
    for p in points[..points.len() - 1].iter().step_by(4) {
        let s = off.state_at_flux(p.flux).unwrap();
        eprintln!(
            "eps = 0.3, F = {:.6}: bulge {:.10} at {:.1} deg against {:.10} at {:.1} deg",
            p.flux,
            s.bulge_height,
            s.bulge_angle.to_degrees(),
            p.bulge_height,
            p.bulge_angle.to_degrees()
        );
        assert!((s.flux / p.flux - 1.0).abs() < 1e-9);
        assert!((s.bulge_height - p.bulge_height).abs() < 1e-7);
        assert!((s.bulge_angle - p.bulge_angle).abs() < 1e-12);
    }
    let above = off.state_at_flux(1.001 * off_fold.f_crit);
    assert!(
        matches!(above, Err(softfuse_solver::SolverError::AboveFold { .. })),
        "{above:?}"
    );
    // Just below the fold (within the last step) the state is still found.
    let near = off.state_at_flux(0.9999 * off_fold.f_crit).unwrap();
    assert!(near.bulge_height < off_fold.beta_crit + 1e-9);
    assert!(off.state_at_flux(f64::NAN).is_err());
}

/// The inlet's representation: the fold with the source spread over a disc or a ring of
/// radius `r_in` tends to the point source's as `r_in^2` (A = 4, eps = 0.3, coarse mesh:
/// +7.4e-6 and +2.9e-5 of C at r_in/R_o = 0.005 and 0.01 for the disc, twice that for
/// the ring, whose second moment about its centre is twice the disc's), so the point
/// source is the limit and not a choice that moves C.
#[test]
fn the_fold_does_not_depend_on_how_a_small_inlet_is_represented() {
    use softfuse_solver::offcentre::InletShape;
    let point = OffCentreProblem::new(4.0, 0.3, MeshSpec::coarse(), SMALL).unwrap();
    let c0 = point.fold().unwrap().c_crit;
    let change = |shape| point.with_inlet(shape).unwrap().fold().unwrap().c_crit / c0 - 1.0;
    let (disc_small, disc) = (
        change(InletShape::Disc(0.005)),
        change(InletShape::Disc(0.01)),
    );
    let ring = change(InletShape::Ring(0.01));
    eprintln!(
        "C point {c0:.10}; disc {disc_small:+.3e} (0.005), {disc:+.3e} (0.01); ring {ring:+.3e} (0.01)"
    );
    assert!(disc.abs() < 1e-4 && disc > 0.0);
    assert!(
        (disc / disc_small / 4.0 - 1.0).abs() < 0.05,
        "{disc} {disc_small}"
    );
    assert!((ring / disc / 2.0 - 1.0).abs() < 0.05, "{ring} {disc}");
    // An inlet reaching the axis or the rim is refused, naming the field.
    let e = point
        .with_inlet(InletShape::Disc(0.35))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("inlet-radius"), "{e}");
}

/// A fold started from a nearby fold (another offset's with its factorised Jacobian, in
/// either direction, or the same offset's at half the modes and rays) is the fold traced
/// from the centred cell's warm start, to the fold's tolerance.
#[test]
fn a_fold_started_from_a_nearby_fold_is_the_same_fold() {
    let a = 8.57;
    let spec = MeshSpec::coarse();
    let first = OffCentreProblem::new(a, 0.2, spec, SMALL).unwrap();
    let (near, chord) = first.fold_after(None, None).unwrap();
    for eps in [0.25, 0.1] {
        let problem = first.at_offset(eps).unwrap();
        let (warm, _) = problem
            .fold_after(Some(&near), Some(chord.clone()))
            .unwrap();
        let cold = fold(a, eps, SMALL);
        eprintln!(
            "eps = {eps} from 0.2: {:.12} ({} points, {} Jacobians) against {cold:.12}",
            warm.c_crit, warm.branch_points, warm.jacobians
        );
        assert!(
            (warm.c_crit / cold - 1.0).abs() < 1e-9,
            "{} against {cold}",
            warm.c_crit
        );
    }
    let doubled = AngularResolution { modes: 8, rays: 17 };
    let problem = OffCentreProblem::new(a, 0.2, spec, doubled).unwrap();
    let warm = problem.fold_near(Some(&near)).unwrap();
    let cold = fold(a, 0.2, doubled);
    eprintln!(
        "8 modes from 4: {:.12} ({} points) against {cold:.12}",
        warm.c_crit, warm.branch_points
    );
    assert!(
        (warm.c_crit / cold - 1.0).abs() < 1e-9,
        "{} against {cold}",
        warm.c_crit
    );
    // Started at the fold, not traced from the centred cell's start.
    assert!(warm.branch_points <= 4, "{} points", warm.branch_points);
}
