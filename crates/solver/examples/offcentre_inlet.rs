//! The off-centre fold with the inlet represented three ways (a point source, a uniform
//! disc and a uniform ring of radius `r_in`) at several inlet radii: `cargo run --release
//! -p softfuse-solver --example offcentre_inlet -- A EPS MESH MODES RAYS R_IN...` (R_IN in
//! units of R_o). Prints `C` of each and its change from the point source's.

use softfuse_solver::MeshSpec;
use softfuse_solver::offcentre::{AngularResolution, InletShape, OffCentreProblem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let a: f64 = get(0, "8.57").parse()?;
    let eps: f64 = get(1, "0.2").parse()?;
    let spec = MeshSpec::parse(&get(2, "default"))?;
    let modes: usize = get(3, "8").parse()?;
    let rays: usize = get(4, "17").parse()?;
    let radii: Vec<f64> = if args.len() > 5 {
        args[5..]
            .iter()
            .map(|r| r.parse())
            .collect::<Result<_, _>>()?
    } else {
        vec![0.005, 0.01, 0.02, 0.05]
    };
    let point = OffCentreProblem::new(a, eps, spec, AngularResolution { modes, rays })?;
    let c0 = point.fold()?.c_crit;
    println!("A = {a}, eps = {eps}, {spec:?}, M = {modes}, N = {rays}: point source C = {c0:.10}");
    println!("r_in/R_o, C(disc), change, C(ring), change");
    for r in radii {
        let disc = point.with_inlet(InletShape::Disc(r))?.fold()?.c_crit;
        let ring = point.with_inlet(InletShape::Ring(r))?.fold()?.c_crit;
        println!(
            "{r:.4} {disc:.10} {:+.3e} {ring:.10} {:+.3e}",
            disc / c0 - 1.0,
            ring / c0 - 1.0
        );
    }
    Ok(())
}
