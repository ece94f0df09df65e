//! The time to choke with its error bar (`ChokeTimeWithError`) at several overloads:
//! `cargo run --release -p softfuse-solver --example choke_estimate -- A RATIO...`
//! (`A = inf` for the 2D limit; the requested mesh from `$MESH`, default `default`).

// An example unwraps: a failure should stop it on the spot.
#![allow(clippy::unwrap_used)]

use softfuse_solver::transient::{ChokeStudy, choke_time_with_error};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: f64 = args[0].parse().unwrap();
    let geometry = Geometry::of_aspect(a).unwrap();
    let mesh =
        MeshSpec::parse(&std::env::var("MESH").unwrap_or_else(|_| "default".into())).unwrap();
    let requested = SteadyProblem::new(geometry, mesh).unwrap();
    let finer = SteadyProblem::new(geometry, mesh.refined(1)).unwrap();
    let study = ChokeStudy {
        requested_flux: requested.fold().unwrap().f_crit,
        requested: &requested,
        finer_flux: finer.fold().unwrap().f_crit,
        finer: &finer,
    };
    for ratio in &args[1..] {
        let ratio: f64 = ratio.parse().unwrap();
        let e = choke_time_with_error(&study, ratio, softfuse_solver::observe::unobserved).unwrap();
        println!(
            "A {a} ratio {ratio}: t_choke {:.7} +/- {:.2e} ({:.1e} rel; time {:.1e} mesh {:.1e} threshold {:.1e}; order {:?}) t(1e-2) {:.7} t(0) {:.7} steps {} {:.2} s",
            e.choke_time,
            e.error,
            e.error / e.choke_time,
            e.time_error,
            e.mesh_error,
            e.threshold_error,
            e.tolerance_order.map(|p| (p * 100.0).round() / 100.0),
            e.time_at_gap_1e2,
            e.time_at_zero_gap,
            e.steps,
            e.seconds
        );
    }
}
