//! The interior coarsening of wide cells (`Grading::axis_growth`): it leaves every mesh of
//! A below about 11 exactly as the capped grading made it, it does not move the fold of a
//! wide cell beyond a small fraction of its error bar, every named mesh folds at the rim
//! and converges (a too-fast growth gave a spurious bulge-up near the axis, on which the
//! continuation started and failed), and the element count grows like `log A`.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::mesh::{Geometry, Grading, Mesh, MeshSpec};
use softfuse_solver::steady::{SteadyProblem, SteadySettings};

/// The grading before the interior coarsening: relative size capped at `far_size`.
fn capped() -> Grading {
    Grading {
        axis_growth: f64::INFINITY,
        ..Grading::default()
    }
}

fn axi(a: f64) -> Geometry {
    Geometry::axisymmetric(a).unwrap()
}

fn fold(a: f64, spec: MeshSpec, grading: &Grading) -> (f64, usize) {
    let p = SteadyProblem::with_settings(axi(a), spec, grading, SteadySettings::default()).unwrap();
    let f = p.fold().unwrap();
    (f.c_crit, p.nodes().len())
}

#[test]
fn narrow_cells_keep_their_mesh_exactly() {
    for a in [0.25, 0.5, 1.0, 4.0, 8.57, 10.0, 10.9] {
        for level in 0..4 {
            let spec = MeshSpec::coarse().refined(level);
            let new = Mesh::new(axi(a), spec, &Grading::default()).unwrap();
            let old = Mesh::new(axi(a), spec, &capped()).unwrap();
            assert_eq!(new.s_vertices, old.s_vertices, "A = {a}, level {level}");
            assert_eq!(new.z_vertices, old.z_vertices, "A = {a}, level {level}");
        }
    }
    // The 2D boundary layer at its default far field: the growth from the wall stays
    // below the cap, so its mesh is the capped one too.
    let layer = Geometry::boundary_layer(10.0).unwrap();
    for level in 0..4 {
        let spec = MeshSpec::coarse().refined(level);
        let new = Mesh::new(layer, spec, &Grading::default()).unwrap();
        let old = Mesh::new(layer, spec, &capped()).unwrap();
        assert_eq!(new.s_vertices, old.s_vertices, "2D, level {level}");
    }
}

#[test]
fn wide_cells_fold_where_the_capped_mesh_folds() {
    // (A, mesh, its error bar: |C_default - C_fine| from data/, and at A = 1000
    // |C_coarse - C_default| = 2.44e-3 measured, rounded down).
    for (a, spec, error_bar) in [
        (30.0, MeshSpec::default_mesh(), 3.3e-5),
        (200.0, MeshSpec::default_mesh(), 3.2e-5),
        (1000.0, MeshSpec::coarse(), 2.4e-3),
    ] {
        let (c_new, n_new) = fold(a, spec, &Grading::default());
        let (c_old, n_old) = fold(a, spec, &capped());
        let change = (c_new - c_old).abs() / c_old;
        eprintln!(
            "A = {a} ({}): C = {c_new:.12} on {n_new} surface nodes, {c_old:.12} on {n_old} capped: change {change:.2e} relative",
            spec.label()
        );
        assert!(n_new < n_old, "A = {a}: no coarsening");
        // Measured 2.1e-9 (A = 30), 4.5e-10 (A = 200) and 2.4e-9 (A = 1000, coarse): far
        // below the mesh error the error bar carries.
        assert!(change < 1e-8, "A = {a}: changed by {change:e}");
        assert!(change * c_old < 1e-3 * error_bar, "A = {a}");
    }
}

#[test]
fn every_named_mesh_folds_at_the_rim_and_converges() {
    // The long interior elements of the coarse mesh deepen the interior dip of the linear
    // response beyond the rim's at A = 1000 (a too-fast growth did the same on the
    // default mesh); the continuation starts at the rim's dip, and the folds converge.
    for a in [12.0, 30.0, 100.0, 200.0, 500.0, 1000.0] {
        let c: Vec<f64> = (0..3)
            .map(|level| {
                let spec = MeshSpec::coarse().refined(level);
                let f = SteadyProblem::new(axi(a), spec).unwrap().fold().unwrap();
                assert!(
                    f.l_bl < 1.0,
                    "A = {a}, {}: the bulge is {} depths from the rim",
                    spec.label(),
                    f.l_bl
                );
                f.c_crit
            })
            .collect();
        let (d1, d2) = ((c[0] - c[1]).abs(), (c[1] - c[2]).abs());
        eprintln!("A = {a}: C = {c:?}, differences {d1:.2e} {d2:.2e}");
        // Measured ratios 76 to 89.
        assert!(d1 > 10.0 * d2, "A = {a}: {d1:e} then {d2:e}");
    }
}

#[test]
fn the_element_count_grows_like_log_a() {
    let count = |a: f64| {
        Mesh::new(axi(a), MeshSpec::default_mesh(), &Grading::default())
            .unwrap()
            .n_s()
    };
    let (n30, n200, n1000) = (count(30.0), count(200.0), count(1000.0));
    eprintln!("elements along r: A = 30: {n30}, 200: {n200}, 1000: {n1000}");
    // log(1000/200) / log(200/30) = 0.85: the step from 200 to 1000 adds no more
    // elements than the step from 30 to 200 (a linear growth would add 3.5 times more).
    assert!(n1000 - n200 <= n200 - n30, "{n30} {n200} {n1000}");
}
