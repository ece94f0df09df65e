//! The off-centre fold at one aspect ratio, offset, mesh and angular resolution, with
//! its phases: `cargo run --release -p softfuse-solver --example offcentre_fold -- A EPS
//! MESH MODES RAYS`.

use softfuse_solver::offcentre::{AngularResolution, OffCentreProblem};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let a: f64 = get(0, "8.57").parse()?;
    let eps: f64 = get(1, "0.2").parse()?;
    let spec = MeshSpec::parse(&get(2, "default"))?;
    let modes: usize = get(3, "8").parse()?;
    let rays: usize = get(4, "17").parse()?;
    let t = std::time::Instant::now();
    let problem = OffCentreProblem::new(a, eps, spec, AngularResolution { modes, rays })?;
    let fold = problem.fold()?;
    println!(
        "A = {a}, eps = {eps}, {} mesh, M = {modes}, N = {rays}: C = {:.10}, beta = {:.5} at theta = {:.3}, {} points, {} Jacobians, {} GMRES iterations; modes {:.2} s, continuation {:.2} s (Jacobians {:.2} s), total {:.2} s",
        fold.mesh,
        fold.c_crit,
        fold.beta_crit,
        fold.bulge_angle,
        fold.branch_points,
        fold.jacobians,
        fold.krylov_iterations,
        fold.timing.modes,
        fold.timing.continuation,
        fold.timing.jacobians,
        t.elapsed().as_secs_f64()
    );
    if std::env::var_os("PROFILE").is_some() {
        println!("first surface nodes: {:?}", &problem.nodes()[..7]);
        println!("theta, rim bulge, rim flux/F, Poisson kernel");
        for (j, (theta, bulge)) in fold.rim_bulge.iter().enumerate() {
            let kernel = (1.0 - eps * eps) / (1.0 - 2.0 * eps * theta.cos() + eps * eps);
            println!(
                "{theta:.4} {bulge:.5} {:.5} {kernel:.5}",
                fold.rim_flux.get(j).copied().unwrap_or(f64::NAN)
            );
        }
    }
    if eps == 0.0 {
        let axi = SteadyProblem::new(Geometry::axisymmetric(a)?, spec)?.fold()?;
        println!(
            "axisymmetric C = {:.12}, off-centre path C = {:.12}, relative difference {:.2e}",
            axi.c_crit,
            fold.c_crit,
            (fold.c_crit / axi.c_crit - 1.0).abs()
        );
    }
    Ok(())
}
