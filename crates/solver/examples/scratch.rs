use softfuse_solver::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let a: f64 = args[1].parse().unwrap();
    let mesh = MeshSpec::parse(&args[2]).unwrap();
    let g = if a.is_infinite() { Geometry::boundary_layer(10.0).unwrap() } else { Geometry::axisymmetric(a).unwrap() };
    let p = SteadyProblem::new(g, mesh).unwrap();
    println!("{:?}", p.mesh());
    match p.fold() {
        Ok(f) => println!("F_c={:.10} C={:.10} beta={:.6} lbl={:.6} w0={:?} pts={} slope={:.2e} br={:.2e} timing={:?} total={:.3}", f.f_crit, f.c_crit, f.beta_crit, f.l_bl, f.w0, f.branch_points, f.fold_slope, f.fold_bracket, f.timing, f.timing.total()),
        Err(e) => println!("error: {e}"),
    }
}
