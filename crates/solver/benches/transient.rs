//! Benchmark of whole time runs at A = 8.57 on the default mesh: to a steady state
//! (Q/Q_c = 0.7) and to choking (Q/Q_c = 1.2), reusing one factorised slab. Median wall
//! time and step count over `SOFTFUSE_BENCH_RUNS` runs (default 7).
//! `cargo bench -p softfuse-solver --bench transient`

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::transient::{Supply, TransientSettings, simulate};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};
use std::time::Instant;

fn main() {
    let runs: usize = std::env::var("SOFTFUSE_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7);
    let t = Instant::now();
    let problem = SteadyProblem::new(
        Geometry::axisymmetric(8.57).expect("valid"),
        MeshSpec::default_mesh(),
    )
    .expect("builds");
    let fc = problem.fold().expect("folds").f_crit;
    println!(
        "A = 8.57, default mesh: slab, compliance and fold in {:.1} ms (done once, reused)",
        1e3 * t.elapsed().as_secs_f64()
    );
    for (label, ratio) in [
        ("to steady state, Q/Q_c = 0.7", 0.7),
        ("to choke, Q/Q_c = 1.2", 1.2),
    ] {
        let mut walls = Vec::new();
        let mut steps = 0;
        let mut outcome = None;
        for _ in 0..runs {
            let t = Instant::now();
            let run = simulate(
                &problem,
                Supply::Flux(ratio * fc),
                TransientSettings::default(),
            )
            .expect("runs");
            walls.push(t.elapsed().as_secs_f64());
            steps = run.steps;
            outcome = Some(run.outcome);
        }
        walls.sort_by(f64::total_cmp);
        println!(
            "  {label:<30} median {:7.1} ms [{:.1}, {:.1}], {steps} steps, {:?}",
            1e3 * walls[walls.len() / 2],
            1e3 * walls[0],
            1e3 * walls[walls.len() - 1],
            outcome
        );
    }
}
