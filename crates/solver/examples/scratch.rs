use softfuse_solver::*;
use softfuse_solver::steady::SteadySettings;
fn env(k: &str, d: f64) -> f64 { std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d) }
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let a: f64 = args[1].parse().unwrap();
    let mesh = MeshSpec::parse(&args[2]).unwrap();
    let g = if a.is_infinite() { Geometry::boundary_layer(env("L", 10.0)).unwrap() } else { Geometry::axisymmetric(a).unwrap() };
    let mut gr = Grading::default();
    gr.surface_offset = env("SO", gr.surface_offset);
    gr.surface_length = env("SL", gr.surface_length);
    gr.corner_offset = env("CO", gr.corner_offset);
    gr.axis_offset = env("AO", gr.axis_offset);
    gr.far_size = env("FS", gr.far_size);
    let p = SteadyProblem::with_settings(g, mesh, &gr, SteadySettings::default()).unwrap();
    match p.fold() {
        Ok(f) => println!("n={} ns={} nz={} C={:.10} beta={:.6} lbl={:.6} w0={:?} total={:.3} {:?}", f.mesh.unknowns, f.mesh.elements_s, f.mesh.elements_z, f.c_crit, f.beta_crit, f.l_bl, f.w0, f.timing.total(), f.timing),
        Err(e) => println!("error: {e}"),
    }
}
