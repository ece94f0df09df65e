//! Benchmark of the whole fold solve on the default mesh (`cargo bench -p softfuse-solver`):
//! median and spread over repeated runs of each phase (mesh, factorisation, compliance,
//! continuation) for the 2D boundary layer and the paper's A = 8.57 cell.
//!
//! Plain `std::time` over `SOFTFUSE_BENCH_RUNS` runs (default 15): the phases are reported
//! by the solver itself, so no harness is needed.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::steady::PhaseTiming;
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    // `cargo bench` passes --bench; a filter argument (as cargo test would) is ignored.
    let runs: usize = std::env::var("SOFTFUSE_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(15);
    let cases = [
        (
            "A = inf (2D layer)",
            Geometry::boundary_layer(10.0).expect("valid"),
        ),
        ("A = 8.57", Geometry::axisymmetric(8.57).expect("valid")),
    ];
    println!("fold on the default mesh, {runs} runs each: median [min, max] in ms");
    for (name, geometry) in cases {
        let mut timings: Vec<PhaseTiming> = Vec::with_capacity(runs);
        let mut walls = Vec::with_capacity(runs);
        let mut c = 0.0;
        for _ in 0..runs {
            let t = std::time::Instant::now();
            let problem = SteadyProblem::new(geometry, MeshSpec::default_mesh()).expect("builds");
            let fold = problem.fold().expect("folds");
            walls.push(t.elapsed().as_secs_f64());
            c = fold.c_crit;
            timings.push(fold.timing);
        }
        let stat = |f: &dyn Fn(&PhaseTiming) -> f64| {
            let v: Vec<f64> = timings.iter().map(f).collect();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, 0.0_f64), |(l, h), x| (l.min(*x), h.max(*x)));
            format!(
                "{:7.2} [{:6.2}, {:6.2}]",
                1e3 * median(v),
                1e3 * lo,
                1e3 * hi
            )
        };
        println!("{name}: C = {c:.9}");
        println!("  mesh          {}", stat(&|t| t.mesh));
        println!("  factorisation {}", stat(&|t| t.factorisation));
        println!("  compliance    {}", stat(&|t| t.compliance));
        println!("  continuation  {}", stat(&|t| t.continuation));
        println!("  phases total  {}", stat(&|t| t.total()));
        let (lo, hi) = walls
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), x| (l.min(*x), h.max(*x)));
        println!(
            "  wall          {:7.2} [{:6.2}, {:6.2}]",
            1e3 * median(walls.clone()),
            1e3 * lo,
            1e3 * hi
        );
    }
}
