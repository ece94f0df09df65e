//! The off-centre cutoff over offsets at one aspect ratio, each fold started from the
//! previous offset's, with the ratios `docs/offcentre.md` compares: `cargo run --release -p
//! softfuse-solver --example offcentre_sweep -- A MESH MODES RAYS EPS...`.
//!
//! Prints per offset `C(A, eps)`, `C/C(A, 0)` (the centred cell on the same mesh),
//! `C/[C(A, 0)(1 - eps)/(1 + eps)]` (the rigid local-flux estimate), the bulge and the
//! angle where it is largest, the rim flux at `theta = 0` and `pi` over `F`, seconds, and
//! the branch points, Jacobians and GMRES iterations of the fold.

use softfuse_solver::MeshSpec;
use softfuse_solver::offcentre::{AngularResolution, Chord, OffCentreFold, OffCentreProblem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 5 {
        return Err("usage: A MESH MODES RAYS EPS...".into());
    }
    let a: f64 = args[0].parse()?;
    let spec = MeshSpec::parse(&args[1])?;
    let resolution = AngularResolution {
        modes: args[2].parse()?,
        rays: args[3].parse()?,
    };
    let mut previous: Option<OffCentreFold> = None;
    let mut chord: Option<Chord> = None;
    let mut problem: Option<OffCentreProblem> = None;
    println!("A eps C C/C0 C/local beta theta_bulge q(0) q(pi) seconds points jacobians gmres");
    for eps in &args[4..] {
        let eps: f64 = eps.parse()?;
        let t = std::time::Instant::now();
        // The slab's modes are built once and serve every offset.
        let next = match &problem {
            Some(p) => p.at_offset(eps)?,
            None => OffCentreProblem::new(a, eps, spec, resolution)?,
        };
        let (fold, its_chord) = next.fold_after(previous.as_ref(), chord.take())?;
        chord = Some(its_chord);
        problem = Some(next);
        let c0 = fold.centred_c_crit.unwrap_or(f64::NAN);
        let local = c0 * (1.0 - eps) / (1.0 + eps);
        println!(
            "{a} {eps} {:.8} {:.6} {:.5} {:.4} {:.3} {:.4} {:.4} {:.1} {} {} {}",
            fold.c_crit,
            fold.c_crit / c0,
            fold.c_crit / local,
            fold.beta_crit,
            fold.bulge_angle,
            fold.rim_flux.first().copied().unwrap_or(f64::NAN),
            fold.rim_flux.last().copied().unwrap_or(f64::NAN),
            t.elapsed().as_secs_f64(),
            fold.branch_points,
            fold.jacobians,
            fold.krylov_iterations
        );
        previous = Some(fold);
    }
    Ok(())
}
