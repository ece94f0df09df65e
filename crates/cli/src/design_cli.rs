//! `profile` rendered as CSV, JSON or text; the design report's text is softfuse-app's
//! (`design_text`). No physics.

pub use softfuse_app::design_text::{f, text, with_error};
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// `softfuse profile`: the app's profile as CSV, JSON or text.
pub fn profile(args: softfuse_app::requests::ProfileRequest) -> Result<(), crate::Failure> {
    use softfuse_app::profile::ProfileOutput;
    let surrogates = softfuse_design::surrogate::Surrogates::embedded();
    let out = crate::with_run("profile", args.design.json || args.csv, |run| {
        softfuse_app::profile::profile(&args, surrogates, run)
    })?;
    if args.design.json && !args.csv {
        crate::report::print_json(&out)?;
        return Ok(());
    }
    let sys = args.design.units.system();
    match &out {
        ProfileOutput::Radial(p) => print!("{}", radial_profile_text(p, args.csv, sys)),
        ProfileOutput::RimBulge(r) => print!("{}", rim_bulge_text(r, args.csv, sys)),
    }
    Ok(())
}

/// `law`: the fuse's law as text (every few points) or CSV (every point).
pub fn law(args: softfuse_app::requests::LawRequest) -> Result<(), crate::Failure> {
    use softfuse_design::law::BranchPart;
    let surrogates = softfuse_design::surrogate::Surrogates::embedded();
    let out = crate::with_run("law", args.design.json || args.csv, |run| {
        softfuse_app::law::law(&args, surrogates, run)
    })?;
    if args.design.json && !args.csv {
        crate::report::print_json(&out)?;
        return Ok(());
    }
    let name = |p: BranchPart| match p {
        BranchPart::Open => "open",
        BranchPart::Unstable => "unstable",
        BranchPart::Throttled => "throttled",
    };
    let mut s = String::new();
    if args.csv {
        s.push_str(
            "part,flux_m3_s,flux_ratio,pressure_Pa,min_gap_m,flux_err_m3_s,pressure_err_Pa,min_gap_err_m\n",
        );
        let band = |v: Option<f64>| v.map_or(String::new(), |e| format!("{e:.3e}"));
        for p in &out.points {
            let _ = writeln!(
                s,
                "{},{:.10e},{:.10e},{:.10e},{:.10e},{},{},{}",
                name(p.part),
                p.flux,
                p.flux_ratio,
                p.pressure,
                p.min_gap,
                band(p.flux_error),
                band(p.pressure_error),
                band(p.min_gap_error)
            );
        }
        print!("{s}");
        return Ok(());
    }
    let sys = args.design.units.system();
    let f = |k: Kind, v: f64| units::format(k, v, sys);
    let _ = writeln!(
        s,
        "the fuse's law ({}, mesh {}, {:.2} s): inlet pressure at r_in = {} against the flux; Q_c = {}{}",
        out.source,
        out.mesh,
        out.seconds,
        f(Kind::Length, out.inlet_radius),
        f(Kind::Flux, out.critical_flux),
        out.reset_flux.map_or(
            "; an incompressible slab chokes above Q_c (no throttled state)".to_string(),
            |q| format!(", reset Q_r = {}", f(Kind::Flux, q))
        )
    );
    let _ = writeln!(
        s,
        "{:>10} {:>14} {:>8} {:>24} {:>24}",
        "part", "Q", "Q/Q_c", "p_in", "min gap"
    );
    let banded = |k: Kind, v: f64, e: Option<f64>| match e {
        Some(e) => format!("{} ± {}", f(k, v), units::format(k, e, sys)),
        None => f(k, v),
    };
    let n = out.points.len();
    let every = n.div_ceil(40).max(1);
    for (k, p) in out.points.iter().enumerate() {
        if k % every != 0 && k + 1 != n {
            continue;
        }
        let _ = writeln!(
            s,
            "{:>10} {:>14} {:>8} {:>24} {:>24}",
            name(p.part),
            f(Kind::Flux, p.flux),
            units::significant(p.flux_ratio, 4),
            banded(Kind::Pressure, p.pressure, p.pressure_error),
            banded(Kind::Length, p.min_gap, p.min_gap_error)
        );
    }
    if let Some(why) = &out.stopped {
        let _ = writeln!(s, "the trace stopped: {why}");
    }
    if let Some(note) = &out.note {
        let _ = writeln!(s, "note: {note}");
    }
    print!("{s}");
    Ok(())
}

/// The radial profile as CSV or text.
fn radial_profile_text(
    out: &softfuse_app::profile::RadialProfile,
    csv: bool,
    sys: UnitSystem,
) -> String {
    let (p, radius, gap) = (&out.profile, out.radius_m, out.gap_m);
    let mut s = String::new();
    if csv {
        s.push_str("r_over_R,w_over_b,gap_over_b,r_m,gap_m\n");
        for (r, w) in p.radius.iter().zip(&p.deflection) {
            let _ = writeln!(
                s,
                "{r:.8},{w:.8},{:.8},{:.6e},{:.6e}",
                1.0 + w,
                r * radius,
                (1.0 + w) * gap
            );
        }
        return s;
    }
    let _ = writeln!(
        s,
        "steady deflection at Q/Q_c = {:.4} (A = {:.4}, {} mesh): minimum gap {:.4} b = {}",
        out.flux_ratio,
        p.aspect_ratio,
        p.mesh,
        p.min_gap,
        f(Kind::Length, p.min_gap * gap, sys)
    );
    let _ = writeln!(s, "{:>10} {:>12} {:>10}", "r/R_o", "w/b", "gap/b");
    let every = p.radius.len().div_ceil(40).max(1);
    for (k, (r, w)) in p.radius.iter().zip(&p.deflection).enumerate() {
        if k % every == 0 || k + 1 == p.radius.len() {
            let _ = writeln!(s, "{r:>10.5} {w:>12.6} {:>10.6}", 1.0 + w);
        }
    }
    s
}

/// The off-centre cell's rim bulge by angle from the inlet's side, as CSV or text (it has
/// no single radial profile).
fn rim_bulge_text(
    out: &softfuse_app::profile::RimBulgeProfile,
    csv: bool,
    sys: UnitSystem,
) -> String {
    let (r, gap, flux_ratio) = (&out.rim_bulge, out.gap_m, out.flux_ratio);
    let rows = r.angle_deg.iter().zip(&r.bulge).zip(&r.rim_flux_by_angle);
    let mut s = String::new();
    if csv {
        s.push_str("angle_deg,bulge_over_b,min_gap_over_b,min_gap_m,rim_flux_over_mean\n");
        for ((t, b), q) in rows {
            let _ = writeln!(
                s,
                "{t:.6},{b:.8},{:.8},{:.6e},{q:.8}",
                1.0 - b,
                (1.0 - b) * gap
            );
        }
        return s;
    }
    let _ = writeln!(
        s,
        "rim bulge at Q/Q_c = {flux_ratio:.4} (A = {:.4}, e/R_o = {:.4}, {} mesh, {} modes on {} rays): largest {:.4} b at {:.1} deg from the inlet's side, minimum gap {}",
        r.aspect_ratio,
        r.inlet_offset,
        r.mesh,
        r.modes,
        r.rays,
        r.bulge_height,
        r.bulge_angle_deg,
        f(Kind::Length, r.min_gap * gap, sys)
    );
    let _ = writeln!(
        s,
        "{:>10} {:>10} {:>10} {:>12}",
        "angle/deg", "bulge/b", "gap/b", "rim flux/mean"
    );
    for ((t, b), q) in rows {
        let _ = writeln!(s, "{t:>10.2} {b:>10.6} {:>10.6} {q:>12.6}", 1.0 - b);
    }
    s
}
