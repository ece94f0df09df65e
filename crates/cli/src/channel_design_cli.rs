//! The channel fuse's design commands as text: `qc --channel-length L --channel-width W
//! ...` (the cutoff, its worst case over `--tol` and its sampled spread) and `verify`
//! (the solver's fold on a mesh pair against the surrogate). softfuse-app runs them.

use crate::design_cli::{f, with_error};
use softfuse_app::channel::design::{ChannelCutoffOutput, ChannelVerifyOutput};
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// The channel cutoff as text.
pub(crate) fn qc_text(out: &ChannelCutoffOutput, sys: UnitSystem) -> String {
    let (design, cut, warnings) = (&out.design, &out.cutoff, &out.warnings);
    let (band, sampled) = (&out.tolerance, &out.sampled);
    let mut s = String::new();
    let _ = writeln!(s, "cutoff flux of the channel fuse (bonded side walls)");
    for (name, sym, kind, v) in [
        ("length", "L", Kind::Length, design.length),
        ("width", "W", Kind::Length, design.width),
        ("depth", "d", Kind::Length, design.depth),
        ("gap", "b", Kind::Length, design.gap),
        ("modulus", "G", Kind::Pressure, design.modulus),
        ("viscosity", "mu", Kind::Viscosity, design.viscosity),
    ] {
        let _ = writeln!(s, "  {name:<10} {sym:<3} = {}", f(kind, v, sys));
    }
    let _ = writeln!(
        s,
        "aspect ratios      L/d = {:.4}, W/d = {:.4}",
        cut.length_ratio, cut.width_ratio
    );
    let _ = writeln!(
        s,
        "critical constant  C_ch      = {} ± {} (table {} + interpolation {})",
        units::significant(cut.constant.c_crit, 6),
        units::sci(cut.constant.error, 2),
        units::sci(cut.constant.table_error, 2),
        units::sci(cut.constant.fit_error, 2)
    );
    let _ = writeln!(
        s,
        "flux scale         G b^4 W/(12 mu d^2) = {}",
        f(Kind::Flux, cut.flux_scale, sys)
    );
    let _ = writeln!(
        s,
        "cutoff flux        Q_c       = {}",
        with_error(Kind::Flux, cut.cutoff, cut.cutoff_error, sys)
    );
    if let Some(b) = &band {
        let _ = writeln!(
            s,
            "over the tolerances ({} designs): Q_c from {} to {}",
            b.evaluations,
            f(Kind::Flux, b.cutoff_min.cutoff, sys),
            f(Kind::Flux, b.cutoff_max.cutoff, sys)
        );
        let _ = writeln!(
            s,
            "rated flux         no device in the box cuts off below {}",
            f(Kind::Flux, b.rated_flux, sys)
        );
        let _ = writeln!(
            s,
            "guaranteed cutoff  every device in the box cuts off above {}",
            f(Kind::Flux, b.guaranteed_choke_flux, sys)
        );
    }
    if let Some(m) = &sampled {
        let _ = writeln!(
            s,
            "sampled            {} designs (seed {}): Q_c = {} ± {} (mean ± standard deviation)",
            m.samples,
            m.seed,
            f(Kind::Flux, m.mean, sys),
            f(Kind::Flux, m.std_dev, sys)
        );
        let percentiles: Vec<String> = m
            .percentiles
            .iter()
            .map(|(p, q)| format!("P{p} {}", f(Kind::Flux, *q, sys)))
            .collect();
        let _ = writeln!(s, "                   {}", percentiles.join(", "));
        let shares: Vec<String> = m
            .sensitivity
            .iter()
            .map(|i| format!("{} {:.2}", i.input, i.first_order))
            .collect();
        let _ = writeln!(
            s,
            "variance shares    {} (first-order indices)",
            shares.join(", ")
        );
        if m.outside_band > 0 {
            let _ = writeln!(
                s,
                "  ! {} sampled designs lie outside the worst-case band",
                m.outside_band
            );
        }
    }
    if !warnings.is_empty() {
        let _ = writeln!(s, "warnings:");
        for w in warnings {
            let _ = writeln!(s, "  ! {w}");
        }
    }
    s
}

/// The channel verification as text.
pub(crate) fn verify_text(out: &ChannelVerifyOutput, sys: UnitSystem) -> String {
    let (l, w, kappa, results, verdict) = (
        out.channel_length,
        out.channel_width,
        out.compressibility,
        &out.meshes,
        &out.verdict,
    );
    let scale = out.flux_scale;
    let solver = out.solver_c_crit.zip(out.solver_c_err);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "verification of the channel fuse with the full solver (L/d = {l:.4}, W/d = {w:.4}, bonded side walls{})",
        if kappa > 0.0 {
            format!(", slab G/K = {kappa:.4e}")
        } else {
            String::new()
        }
    );
    for r in results {
        let what = r.outcome_text("C_ch");
        let _ = writeln!(
            s,
            "  mesh {:<8} {what}; bulge {:.4} b",
            r.mesh, r.point.bulge_height
        );
    }
    if let Some((v, e)) = solver {
        let _ = writeln!(
            s,
            "solver cutoff      Q_c       = {}",
            with_error(Kind::Flux, v * scale, e * scale, sys)
        );
    }
    let _ = writeln!(s, "{verdict}");
    s
}
