//! Convergence of the time to choke in the time-step tolerance and the mesh:
//! `cargo run --release -p softfuse-solver --example choke_convergence -- A RATIO MESH TOL...`
//! prints t_choke at each tolerance (BDF order from $ORDER, default 3) with the steps and wall time of the run.

// An example unwraps: a failure should stop it on the spot.
#![allow(clippy::unwrap_used)]

use softfuse_solver::transient::{TransientSettings, choke_time_observed};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: f64 = args[0].parse().unwrap();
    let ratio: f64 = args[1].parse().unwrap();
    let mesh = MeshSpec::parse(&args[2]).unwrap();
    let geometry = if a.is_infinite() {
        Geometry::boundary_layer(softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH).unwrap()
    } else {
        Geometry::axisymmetric(a).unwrap()
    };
    let problem = SteadyProblem::new(geometry, mesh).unwrap();
    let fc = problem.fold().unwrap().f_crit;
    for tol in &args[3..] {
        let tolerance: f64 = tol.parse().unwrap();
        let settings = TransientSettings {
            tolerance,
            order: std::env::var("ORDER").map_or(3, |o| o.parse().unwrap()),
            ..Default::default()
        };
        let point = choke_time_observed(
            &problem,
            fc,
            ratio,
            settings,
            softfuse_solver::observe::unobserved,
        )
        .unwrap();
        println!(
            "tol {tolerance:.1e}  t_choke {:.9}  steps {}  newton {}  builds {}  factorisations {}  {:.3} s",
            point.choke_time,
            point.steps,
            point.newton_iterations,
            point.jacobian_builds,
            point.factorisations,
            point.seconds
        );
    }
}
