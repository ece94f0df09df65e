//! The error bars `softfuse fold`, `verify` and the table print bound the real error: at
//! A = 0.5, 4, 15, 200 and in 2D, the fold with its error bar (`fold_with_error`) against
//! the Richardson value of three nested meshes that start at the fold's own mesh (for
//! A = 200 at the coarse mesh, so that the finest solve stays at the fine mesh).
//!
//! Each case checks, with `C*` the Richardson value and `e*` its own error estimate (which
//! must be small beside the bars, or the check would mean nothing):
//! * the requested mesh's value `C_h` within `fold_error` of `C*`;
//! * the reference value `C_h/2` (what `fold`, `verify` and the table quote:
//!   `FoldWithError::quoted`) within `c_err`.

use softfuse_solver::convergence::{FoldStudy, fold_with_error};
use softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH;
use softfuse_solver::{Geometry, MeshSpec};

fn check(geometry: Geometry, first: MeshSpec) {
    let bar = fold_with_error(
        geometry,
        softfuse_solver::Slab::INCOMPRESSIBLE,
        first,
        |_: &softfuse_solver::convergence::PairProgress<'_>| true,
    )
    .expect("the fold and its reference solve");
    let study = FoldStudy::run(geometry, first, 3, |_: &_| true).expect("three nested folds");
    let r = &study.c_crit;
    let a = geometry.aspect();
    // The study's first two levels are the fold and its reference (which the pair starts
    // near the first fold: the same fold to the solver's tolerances).
    assert_eq!(r.values[0], bar.fold.c_crit, "A = {a}");
    let warm = (r.values[1] - bar.reference.c_crit).abs() / r.values[1];
    assert!(warm < 1e-10, "A = {a}: reference {warm:e} from the study's");
    let (quoted, quoted_bar, other) = bar.quoted();
    assert_eq!(
        (quoted.c_crit, quoted_bar, other.c_crit),
        (bar.reference.c_crit, bar.c_err, bar.fold.c_crit),
        "A = {a}: the finer value is the one quoted"
    );
    let exact = r.extrapolated;
    let (err_h, err_ref) = (
        (bar.fold.c_crit - exact).abs(),
        (bar.reference.c_crit - exact).abs(),
    );
    eprintln!(
        "A = {a}: C_h {:.10} ({}) error {err_h:.3e} bar {:.3e} (ratio {:.3}); C_h/2 error \
         {err_ref:.3e} bar {:.3e} (ratio {:.3}); C* {exact:.10} ± {:.1e}, order {:?}",
        bar.fold.c_crit,
        bar.fold.mesh.label,
        bar.fold_error,
        err_h / bar.fold_error,
        bar.c_err,
        err_ref / bar.c_err,
        r.extrapolation_error,
        r.observed_order,
    );
    assert!(
        r.extrapolation_error <= 0.1 * bar.c_err,
        "A = {a}: the Richardson value ({:.1e}) is not accurate enough to check a bar of {:.1e}",
        r.extrapolation_error,
        bar.c_err
    );
    assert!(
        err_h + r.extrapolation_error <= bar.fold_error,
        "A = {a}: C_h off by {err_h:.3e}, its bar {:.3e}",
        bar.fold_error
    );
    assert!(
        err_ref + r.extrapolation_error <= bar.c_err,
        "A = {a}: C_h/2 off by {err_ref:.3e}, its bar {:.3e}",
        bar.c_err
    );
}

#[test]
fn the_error_bars_bound_the_error_at_a_deep_slab() {
    check(
        Geometry::axisymmetric(0.5).unwrap(),
        MeshSpec::default_mesh(),
    );
}

#[test]
fn the_error_bars_bound_the_error_at_a_4() {
    check(
        Geometry::axisymmetric(4.0).unwrap(),
        MeshSpec::default_mesh(),
    );
}

#[test]
fn the_error_bars_bound_the_error_at_a_15() {
    check(
        Geometry::axisymmetric(15.0).unwrap(),
        MeshSpec::default_mesh(),
    );
}

#[test]
fn the_error_bars_bound_the_error_at_a_200() {
    check(Geometry::axisymmetric(200.0).unwrap(), MeshSpec::coarse());
}

#[test]
fn the_error_bars_bound_the_error_in_2d() {
    check(
        Geometry::boundary_layer(DEFAULT_FAR_FIELD_LENGTH).unwrap(),
        MeshSpec::default_mesh(),
    );
}
