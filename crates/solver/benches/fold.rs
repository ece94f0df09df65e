//! The fold solve on the default mesh, with divan (`cargo bench -p softfuse-solver --bench
//! fold`; divan prints the median, mean and extremes of each): building the problem
//! (mesh, `L B L^T` factorisation of the slab, surface compliance), the continuation to the fold on a
//! built problem, and the whole solve, for the 2D boundary layer, the paper's A = 8.57
//! cell and the long cells A = 30, 200 and 1000; and the fold with its error bar
//! (`convergence::fold_with_error`: the default and the fine mesh, at once on two
//! threads), what `softfuse fold --aspect A` runs. About two minutes in all;
//! `softfuse fold --aspect A --timing` breaks one solve into its phases.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use divan::Bencher;
use softfuse_solver::convergence::fold_with_error;
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    divan::main();
}

const CASES: [&str; 5] = ["inf", "8.57", "30", "200", "1000"];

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

/// The fold with its error bar: default and fine mesh, at once.
#[divan::bench(args = CASES, sample_count = 7, sample_size = 1)]
fn fold_with_error_bar(aspect: &str) -> f64 {
    fold_with_error(
        geometry(aspect),
        softfuse_solver::Slab::INCOMPRESSIBLE,
        MeshSpec::default_mesh(),
        |_: &softfuse_solver::convergence::PairProgress<'_>| true,
    )
    .unwrap()
    .c_err
}
