//! Verification of the steady coupled solver: linear response, solid volume, the 2D fold
//! against the published constant, far-field independence, mesh convergence of radial
//! folds and their large-A limit.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::mesh::{Geometry, MeshSpec};
use softfuse_solver::steady::{SteadyProblem, Step};

fn problem(geometry: Geometry, mesh: MeshSpec) -> SteadyProblem {
    SteadyProblem::new(geometry, mesh).expect("problem builds")
}

fn axi(a: f64) -> Geometry {
    Geometry::axisymmetric(a).unwrap()
}

fn layer() -> Geometry {
    Geometry::boundary_layer(10.0).unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

#[test]
fn deflection_is_linear_in_flux_as_flux_vanishes() {
    let p = problem(axi(6.0), MeshSpec::coarse());
    let n = p.nodes().len();
    let linear = p.response_per_flux(&vec![0.0; n]).unwrap();
    let deviation = |f: f64| {
        let w = p.solve_at_flux(f, None).unwrap().deflection;
        let d: Vec<f64> = w.iter().zip(&linear).map(|(wi, li)| wi / f - li).collect();
        max_abs(&d) / max_abs(&linear)
    };
    let (d1, d2, d4) = (deviation(1e-3), deviation(2e-3), deviation(4e-3));
    eprintln!("relative deviation of w/F from the linear response: {d1:.3e} {d2:.3e} {d4:.3e}");
    // w/F -> K h(0) with a first-order correction: the deviation halves with F.
    assert!(d1 < 1e-2);
    assert!(
        (d2 / d1 - 2.0).abs() < 0.05 && (d4 / d2 - 2.0).abs() < 0.05,
        "{d1} {d2} {d4}"
    );
}

#[test]
fn solid_volume_is_conserved_along_the_branch() {
    // Confined cell: int w r dr = 0 at every state.
    let p = problem(axi(4.0), MeshSpec::coarse());
    let mut cont = p.continuation().unwrap();
    let mut checked = 0;
    while cont.current().bulge_height < 0.8 {
        if let Step::Point(pt) = cont.step().unwrap() {
            let w = cont.deflection();
            let scale: f64 = p
                .nodes()
                .iter()
                .zip(w)
                .map(|(s, v)| s * v.abs())
                .sum::<f64>()
                / w.len() as f64
                * p.geometry().length();
            let vol = p.deflection_volume(w);
            assert!(
                vol.abs() < 1e-10 * scale,
                "volume {vol} at bulge {} (scale {scale})",
                pt.bulge_height
            );
            checked += 1;
        }
    }
    assert!(checked > 10);
    // Truncated 2D layer: the far-field profile carries solid in: int w dx = -Lambda/3.
    let p = problem(layer(), MeshSpec::coarse());
    let mut cont = p.continuation().unwrap();
    while cont.current().bulge_height < 0.8 {
        if let Step::Point(pt) = cont.step().unwrap() {
            let vol = p.deflection_volume(cont.deflection());
            let expected = -pt.flux / 3.0;
            assert!(
                (vol - expected).abs() < 1e-10 * pt.flux,
                "2D volume {vol} vs {expected}"
            );
        }
    }
}

#[test]
fn two_dimensional_fold_is_near_the_published_constant() {
    let fold = problem(layer(), MeshSpec::coarse()).fold().unwrap();
    eprintln!(
        "coarse Lambda_c = {:.6}, beta = {:.4}, L_BL = {:.4}",
        fold.c_crit, fold.beta_crit, fold.l_bl
    );
    // The paper quotes Q_2D ~ 1.4 G b^4 / (12 mu d^2) (two figures).
    assert!(
        (fold.c_crit - 1.4).abs() < 0.05,
        "Lambda_c = {}",
        fold.c_crit
    );
    assert!(fold.w0.is_none());
    // The fold is a genuine maximum: located to a vanishing slope and a tight bracket.
    assert!(
        fold.fold_slope.abs() < 1e-6,
        "dF/dtau at the fold {}",
        fold.fold_slope
    );
    assert!(fold.beta_crit > 0.3 && fold.beta_crit < 0.95);
}

#[test]
fn two_dimensional_fold_does_not_depend_on_the_far_field_length() {
    let at = |l: f64| {
        problem(Geometry::boundary_layer(l).unwrap(), MeshSpec::coarse())
            .fold()
            .unwrap()
            .c_crit
    };
    let (c10, c20) = (at(10.0), at(20.0));
    eprintln!(
        "Lambda_c: L = 10: {c10:.10}, L = 20: {c20:.10}, relative change {:.2e}",
        (c10 - c20).abs() / c20
    );
    assert!((c10 - c20).abs() < 1e-5 * c20);
}

#[test]
fn radial_folds_converge_under_refinement() {
    let geometry = axi(6.0);
    let c: Vec<f64> = (0..3)
        .map(|k| {
            problem(geometry, MeshSpec::coarse().refined(k))
                .fold()
                .unwrap()
                .c_crit
        })
        .collect();
    let (d1, d2) = ((c[0] - c[1]).abs(), (c[1] - c[2]).abs());
    eprintln!(
        "C(6) on coarse/default/fine: {c:?}; differences {d1:.3e} {d2:.3e}, order {:.2}",
        (d1 / d2).log2()
    );
    // Refinement by 2 must shrink the change by well over the first-order factor 2.
    assert!(d2 < d1 / 4.0, "not converging: {d1} then {d2}");
    assert!(d2 < 1e-3 * c[2]);
}

#[test]
fn radial_folds_approach_the_two_dimensional_constant_at_large_aspect_ratio() {
    let mesh = MeshSpec::coarse();
    let lambda_c = problem(layer(), mesh).fold().unwrap().c_crit;
    let gap = |a: f64| (problem(axi(a), mesh).fold().unwrap().c_crit - lambda_c).abs() / lambda_c;
    let (g4, g30, g100) = (gap(4.0), gap(30.0), gap(100.0));
    eprintln!("|C(A) - Lambda_c| / Lambda_c: A = 4: {g4:.3e}, 30: {g30:.3e}, 100: {g100:.3e}");
    // Not necessarily monotonic in A (docs/solver.md, last paragraph), but the large-A limit is the 2D layer.
    assert!(
        g4 > 0.1,
        "at A = 4 the central deflection reaches the rim: {g4}"
    );
    assert!(
        g100 < g30 && g100 < 0.01,
        "C(100) does not approach Lambda_c: {g100}"
    );
}

#[test]
fn the_fold_is_the_maximum_flux_of_the_branch_and_none_exists_beyond() {
    let p = problem(layer(), MeshSpec::coarse());
    let (points, fold) = p.branch(0.85).unwrap();
    let fold = fold.expect("the branch folds before bulge 0.85");
    let f_max = points.iter().fold(0.0_f64, |m, q| m.max(q.flux));
    let last = points.last().unwrap();
    eprintln!(
        "fold F = {:.12}, max over {} branch points {:.12}, last point F = {:.6} at bulge {:.3}",
        fold.f_crit,
        points.len(),
        f_max,
        last.flux,
        last.bulge_height
    );
    // The located fold is above every traced point, and the branch turns back after it.
    assert!(fold.f_crit >= f_max * (1.0 - 1e-12));
    assert!(last.bulge_height >= 0.85 && last.flux < 0.99 * fold.f_crit);
    // Bulge height grows monotonically along the branch.
    assert!(
        points
            .windows(2)
            .all(|w| w[1].bulge_height > w[0].bulge_height)
    );
    // Below the fold Newton from the linear response finds the lower (stable) state ...
    let below = p.solve_at_flux(0.9 * fold.f_crit, None).unwrap();
    assert!(p.describe(below.flux, &below.deflection).bulge_height < fold.beta_crit);
    // ... above it, Newton finds nothing from either start, and says so.
    for guess in [None, Some(fold.deflection.as_slice())] {
        let err = p.solve_at_flux(1.02 * fold.f_crit, guess).unwrap_err();
        eprintln!("above the fold: {err}");
    }
}
