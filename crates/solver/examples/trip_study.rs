//! The trip of a compressible slab on nested meshes: fold, reset and throttled states.
//!
//! `cargo run --release -p softfuse-solver --example trip_study -- A KAPPA MESH[,MESH...] [RATIO...]`

use softfuse_solver::trip::{PORT_FRACTIONS, trip_branch};
use softfuse_solver::{Geometry, MeshSpec, Slab, SteadyProblem};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let aspect: f64 = args.first().ok_or("A")?.parse()?;
    let kappa: f64 = args.get(1).ok_or("kappa")?.parse()?;
    let meshes = args.get(2).map_or("default", String::as_str);
    let ratios: Vec<f64> = if args.len() > 3 {
        args[3..]
            .iter()
            .map(|r| r.parse())
            .collect::<Result<_, _>>()?
    } else {
        vec![1.05, 1.5]
    };
    let k_in = PORT_FRACTIONS.iter().position(|r| *r == 0.05).unwrap_or(0);
    for name in meshes.split(',') {
        let t = Instant::now();
        let problem = SteadyProblem::compressible(
            Geometry::axisymmetric(aspect)?,
            Slab::compressible(kappa)?,
            MeshSpec::parse(name)?,
        )?;
        let trip = trip_branch(&problem, &ratios)?;
        if let Some(why) = &trip.stopped {
            println!("  not reached: {:?}: {why}", trip.unreached);
        }
        println!(
            "{name}: F_c = {:.8} (C = {:.8}), reset F_r/F_c = {:.8} (min gap {:.6}), {} points, switched at {:?}, {:.2} s",
            trip.fold.flux,
            trip.fold.flux / aspect,
            trip.reset_ratio(),
            trip.reset.min_gap,
            trip.points.len(),
            trip.switched_to_flux_at,
            t.elapsed().as_secs_f64()
        );
        println!(
            "  fold: min gap {:.6}, P(0.05 R_o)/F {:.6}, g0 {:.6}",
            trip.fold.min_gap, trip.fold.pressure_per_flux[k_in], trip.fold.central_gap
        );
        for s in &trip.throttled {
            println!(
                "  F/F_c {:.3}: min gap {:.6} at A-r {:.5}, g0 {:.6}, P/F {:?}, P(0.05 R_o)/P_fold {:.4}",
                s.flux_ratio,
                s.min_gap,
                s.distance_from_rim,
                s.central_gap,
                s.pressure_per_flux
                    .iter()
                    .map(|v| format!("{v:.5}"))
                    .collect::<Vec<_>>(),
                s.pressure(k_in) / trip.fold.pressure(k_in)
            );
        }
    }
    Ok(())
}
