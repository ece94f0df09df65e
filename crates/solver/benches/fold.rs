//! The fold solve on the default mesh, with divan (`cargo bench -p softfuse-solver --bench
//! fold`; divan prints the median, mean and extremes of each): building the problem
//! (mesh, `L B L^T` factorisation of the slab, surface compliance), the continuation to the fold on a
//! built problem, and the whole solve, for the 2D boundary layer, the paper's A = 8.57
//! cell and the long cells A = 30 and 200 (about a minute in all). A = 1000 takes seconds
//! per solve: `softfuse fold --aspect 1000 --no-error --timing` breaks one solve into its
//! phases (as for any A).

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use divan::Bencher;
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    divan::main();
}

const CASES: [&str; 4] = ["inf", "8.57", "30", "200"];

fn geometry(aspect: &str) -> Geometry {
    match aspect {
        "inf" => Geometry::boundary_layer(10.0).unwrap(),
        a => Geometry::axisymmetric(a.parse().unwrap()).unwrap(),
    }
}

/// Mesh, factorisation and compliance.
#[divan::bench(args = CASES, sample_count = 15, sample_size = 1)]
fn build(aspect: &str) -> SteadyProblem {
    SteadyProblem::new(geometry(aspect), MeshSpec::default_mesh()).unwrap()
}

/// The continuation to the fold on a built problem.
#[divan::bench(args = CASES, sample_count = 15, sample_size = 1)]
fn continuation(bencher: Bencher, aspect: &str) {
    let problem = SteadyProblem::new(geometry(aspect), MeshSpec::default_mesh()).unwrap();
    bencher.bench_local(|| problem.fold().unwrap().c_crit);
}

/// The whole fold solve.
#[divan::bench(args = CASES, sample_count = 15, sample_size = 1)]
fn whole_fold(aspect: &str) -> f64 {
    SteadyProblem::new(geometry(aspect), MeshSpec::default_mesh())
        .unwrap()
        .fold()
        .unwrap()
        .c_crit
}
