//! Whole time runs at A = 8.57 on the default mesh, with divan: to a steady state
//! (Q/Q_c = 0.7) and to choking (Q/Q_c = 1.2), reusing one factorised slab.
//! `cargo bench -p softfuse-solver --bench transient`

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use divan::Bencher;
use softfuse_solver::transient::{Supply, TransientSettings, simulate};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    divan::main();
}

/// `Q/Q_c`: 0.7 runs to a steady state, 1.2 to choking.
#[divan::bench(args = [0.7, 1.2], sample_count = 7, sample_size = 1)]
fn run_at_flux_ratio(bencher: Bencher, ratio: f64) {
    let problem = SteadyProblem::new(
        Geometry::axisymmetric(8.57).unwrap(),
        MeshSpec::default_mesh(),
    )
    .unwrap();
    let fc = problem.fold().unwrap().f_crit;
    bencher.bench_local(|| {
        simulate(
            &problem,
            Supply::Flux(ratio * fc),
            TransientSettings::default(),
        )
        .unwrap()
        .steps
    });
}
