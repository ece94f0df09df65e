//! A continuation started near another mesh's fold (`SteadyProblem::fold_observed_from`,
//! what the error bar's reference solve does) finds the mesh's own fold, to 1e-10, in
//! fewer branch points; from a poor start (another cell's fold) it falls back to the
//! start at F = 0 and finds it too.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

#[test]
fn a_warm_start_from_anywhere_finds_the_meshs_own_fold() {
    // (the cell, the mesh solved, the mesh and cell whose fold starts it)
    let (coarse, default) = (MeshSpec::coarse(), MeshSpec::default_mesh());
    let axi = |a: f64| Geometry::axisymmetric(a).unwrap();
    let layer = Geometry::boundary_layer(10.0).unwrap();
    for (geometry, spec, from_geometry, from_spec) in [
        (axi(8.57), default, axi(8.57), coarse),
        (axi(8.57), coarse, axi(8.57), default),
        (axi(0.5), default, axi(0.5), coarse),
        (axi(200.0), default, axi(200.0), coarse),
        (layer, default, layer, coarse),
        // Another cell's fold: a poor start, from which the fold must still be found.
        (axi(8.57), coarse, axi(0.5), coarse),
        (axi(0.5), coarse, axi(200.0), coarse),
    ] {
        let from = SteadyProblem::new(from_geometry, from_spec).unwrap();
        let near = from.warm_start(&from.fold().unwrap());
        let problem = SteadyProblem::new(geometry, spec).unwrap();
        let cold = problem.fold().unwrap();
        let warm = problem
            .fold_observed_from(Some(&near), softfuse_solver::observe::unobserved)
            .unwrap();
        let change = (warm.c_crit - cold.c_crit).abs() / cold.c_crit;
        eprintln!(
            "{:?} {}: C {:.12} cold ({} points), warm {:.2e} apart ({} points)",
            geometry.aspect(),
            spec.label(),
            cold.c_crit,
            cold.branch_points,
            change,
            warm.branch_points
        );
        assert!(change < 1e-10, "{change:e}");
        if from_geometry == geometry {
            assert!(warm.branch_points < cold.branch_points);
        }
    }
}
