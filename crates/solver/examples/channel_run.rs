use softfuse_solver::channel::*;
use softfuse_solver::material::Slab;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let l: f64 = a[1].parse().unwrap();
    let w: f64 = a[2].parse().unwrap();
    let walls = SideWalls::parse(&a[3]).unwrap();
    let mesh = ChannelMeshSpec::parse(&a[4]).unwrap();
    let ratio: f64 = a[5].parse().unwrap();
    let tol: f64 = a.get(6).map(|s| s.parse().unwrap()).unwrap_or(1e-4);
    let g = ChannelGeometry::new(l, w, walls).unwrap();
    let pb = ChannelProblem::new(g, mesh, Slab::INCOMPRESSIBLE).unwrap();
    let t0 = std::time::Instant::now();
    let out = pb.fold(&mut |_: &ChannelProgress| true).unwrap();
    let lam = match &out {
        ChannelOutcome::Fold(f) => f.point.flux,
        _ => {
            eprintln!("nofold");
            1.0
        }
    };
    if ratio <= 0.0 {
        let last = out.end_point().unwrap().flux;
        eprintln!("last steady {:?}", out.end_point());
        let t1 = std::time::Instant::now();
        let gap: f64 = a.get(7).map(|s| s.parse().unwrap()).unwrap_or(1e-2);
        let st = ChannelRunSettings {
            choke_gap: gap,
            ..ChannelRunSettings::default()
        };
        let b = pb.choke_bracket(last, 2e-3, st, |_: &ChannelSample| true);
        eprintln!("bracket {:?} ({:.1}s)", b, t1.elapsed().as_secs_f64());
        return;
    }
    eprintln!(
        "fold {lam:.7} ({:.1}s) n_p {:?}",
        t0.elapsed().as_secs_f64(),
        pb.surface_shape()
    );
    let gap: f64 = a.get(7).map(|s| s.parse().unwrap()).unwrap_or(1e-2);
    let s = ChannelRunSettings {
        tolerance: tol,
        choke_gap: gap,
        ..Default::default()
    };
    let mut n = 0;
    let run = pb.run(ratio * lam, s, |x: &ChannelSample| {
        n += 1;
        if n % 20 == 0 {
            eprintln!(
                "  t {:.5e} gap {:.4} at ({:.2},{:.2}) p {:.3} dt {:.2e} vol {:.1e}",
                x.time,
                x.min_gap,
                x.min_gap_x,
                x.min_gap_y,
                x.inlet_pressure,
                x.step_size,
                x.deflection_volume
            );
        }
        true
    });
    match run {
        Ok(r) => {
            eprintln!(
                "{:?} steps {} rej {} newton {} lu {} {:.1}s",
                r.outcome,
                r.steps,
                r.rejected_steps,
                r.newton_iterations,
                r.factorisations,
                r.seconds
            );
            for th in [0.1, 0.03, 0.01, 0.003, 0.001] {
                eprintln!("  t(gap {th}) = {:?}", r.gap_crossing_time(th));
            }
            let last = r.samples.last().unwrap();
            let mut worst = (0.0f64, 0.0f64);
            for w in r.samples.windows(2) {
                let d = w[1].min_gap - w[0].min_gap;
                if d > worst.0 {
                    worst = (d, w[1].time);
                }
            }
            eprintln!(
                "  largest rise of the min gap {:.3e} at t {:.4e}",
                worst.0, worst.1
            );
            eprintln!("  last {:?}", last);
            if let ChannelRunOutcome::Steady { .. } = r.outcome {
                let st = r.state.as_ref().unwrap();
                let (pt, _) = pb.state_at_inlet_pressure(last.inlet_pressure, st).unwrap();
                eprintln!(
                    "  steady check: Lambda {:.9} vs {:.9}; bulge {:.7} vs {:.7}",
                    pt.flux,
                    ratio * lam,
                    pt.bulge_height,
                    1.0 - last.min_gap
                );
            }
        }
        Err(e) => eprintln!("error: {e}"),
    }
}
