//! Convergence of the time to choke in the time-step tolerance, the mesh and the closure
//! threshold:
//! `cargo run --release -p softfuse-solver --example choke_convergence -- A RATIO...`
//! (`A = inf` for the 2D limit) prints, for each mesh in `$MESHES` (default
//! `default fine`) and tolerance in `$TOLS` (default `1e-4 1e-5`), the times at which the
//! minimum gap reaches 0.3, 0.1, 3e-2, 1e-2, 1e-3 and 1e-4 (where in the run a mesh's
//! error is made), the linear extrapolation to zero gap, the steps and the wall time of
//! the run (BDF order `$ORDER`, default 4), and how often the
//! minimum gap rose in the last stage of closure. `$CORNER_OFFSET`, `$CORNER_LENGTH`,
//! `$SURFACE_OFFSET` and `$SURFACE_LENGTH` override the rim-corner and surface grading
//! (`Grading::corner_offset`, `corner_length`, `surface_offset`, `surface_length`: a
//! longer length is a denser geometric grading, elements of `(distance + offset)/length`
//! spacings), for the closure's dependence on the mesh there.

// An example unwraps: a failure should stop it on the spot.
#![allow(clippy::unwrap_used)]

use softfuse_solver::steady::SteadySettings;
use softfuse_solver::transient::{
    ClosureResolution, Supply, TransientSettings, gap_crossing_time, simulate, zero_gap_time,
};
use softfuse_solver::{Geometry, Grading, MeshSpec, SteadyProblem};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: f64 = args[0].parse().unwrap();
    let geometry = Geometry::of_aspect(a).unwrap();
    let list = |name: &str, default: &str| -> Vec<String> {
        std::env::var(name)
            .unwrap_or_else(|_| default.into())
            .split_whitespace()
            .map(String::from)
            .collect()
    };
    let order = std::env::var("ORDER").map_or(4, |o| o.parse().unwrap());
    for mesh in list("MESHES", "default fine") {
        let mut grading = Grading::default();
        if let Ok(v) = std::env::var("CORNER_OFFSET") {
            grading.corner_offset = v.parse().unwrap();
        }
        if let Ok(v) = std::env::var("CORNER_LENGTH") {
            grading.corner_length = v.parse().unwrap();
        }
        if let Ok(v) = std::env::var("SURFACE_OFFSET") {
            grading.surface_offset = v.parse().unwrap();
        }
        if let Ok(v) = std::env::var("SURFACE_LENGTH") {
            grading.surface_length = v.parse().unwrap();
        }
        let problem = SteadyProblem::with_settings(
            geometry,
            MeshSpec::parse(&mesh).unwrap(),
            &grading,
            SteadySettings::default(),
        )
        .unwrap();
        eprintln!("mesh {mesh}: {} surface nodes", problem.nodes().len());
        let fc = problem.fold().unwrap().f_crit;
        for ratio in &args[1..] {
            let ratio: f64 = ratio.parse().unwrap();
            for tol in list("TOLS", "1e-4 1e-5") {
                let settings = TransientSettings {
                    tolerance: tol.parse().unwrap(),
                    order,
                    choke_gap: 1e-4,
                    ..Default::default()
                };
                let start = std::time::Instant::now();
                let run = simulate(&problem, Supply::Flux(ratio * fc), settings).unwrap();
                let seconds = start.elapsed().as_secs_f64();
                let at = |g: f64| gap_crossing_time(&run.samples, g).unwrap_or(f64::NAN);
                let closure = ClosureResolution::of(&run.samples);
                println!(
                    "A {a} ratio {ratio} mesh {mesh} tol {tol}: t(0.3) {:.7} t(1e-1) {:.7} t(3e-2) {:.7} t(1e-2) {:.7} t(1e-3) {:.7} t(1e-4) {:.7} t(0) {:.7} steps {} {seconds:.2} s; min-gap rises below 0.05 b: {} (largest {:.0} %)",
                    at(0.3),
                    at(1e-1),
                    at(3e-2),
                    at(1e-2),
                    at(1e-3),
                    at(1e-4),
                    zero_gap_time(&run.samples).unwrap_or(f64::NAN),
                    run.steps,
                    closure.rises,
                    100.0 * closure.largest_rise,
                );
            }
        }
    }
}
