//! The Markdown of `softfuse report`: the design and where each value came from, the
//! cutoff with its band, the operating point, tolerances (worst case and sampled),
//! warnings, what the model leaves out, the verification, the figures beside it and the
//! provenance. Formats an evaluated design; no physics.

use softfuse_design::Evaluation;
use softfuse_design::query::Source;
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// A figure written beside the report: file, caption, and why it was not drawn (if not).
pub(crate) type Written<'a> = (&'a str, String, Option<String>);

fn source_text(
    source: Source,
    preset: Option<&str>,
    material: Option<&str>,
    fluid: Option<&str>,
) -> String {
    let base = match (source, preset) {
        (Source::Given, _) => "given".to_string(),
        (Source::Preset, Some(p)) => format!("preset `{p}`"),
        (Source::Preset, None) => "preset".to_string(),
        (Source::Material, _) => "named material".to_string(),
        (Source::Solved, _) => "back-solved for the target".to_string(),
    };
    match (material, fluid) {
        (_, Some(f)) => format!("{base}: {f}"),
        (Some(m), None) => format!("{base}: {m}"),
        (None, None) => base,
    }
}

/// The report's Markdown.
pub(crate) fn markdown(
    ev: &Evaluation,
    figures: &[Written<'_>],
    verified: bool,
    sys: UnitSystem,
) -> String {
    let r = &ev.report;
    let f = |k: Kind, v: f64| units::format(k, v, sys);
    let mut s = String::new();
    let meta: serde_json::Value =
        serde_json::from_str(softfuse_design::surrogate::data::files::CRITICAL_CONSTANT_META)
            .unwrap_or_default();
    let commit = meta["git_commit"].as_str().unwrap_or("unknown");
    let table_date = meta["date_utc"].as_str().unwrap_or("unknown");
    let _ = writeln!(s, "# Soft fluidic fuse: design report\n");
    let _ = writeln!(
        s,
        "softfuse {} · C(A) table from commit `{commit}` ({table_date}) · report written {}\n",
        r.softfuse_version,
        written_at()
    );
    let _ = writeln!(
        s,
        "A constant flux `Q` injected at the centre of a gap `b` above an elastomer slab (radius `R_o`, depth `d`, shear modulus `G`) of fluid of viscosity `mu`: above the cutoff `Q_c` the slab bulges up at the rim, touches the roof and chokes the flow. `Q_c = C(A) 2 pi G b^4 R_o / (12 mu d^2)` (Eq. 5 of the paper), `A = R_o/d`.\n"
    );

    let _ = writeln!(s, "## Design\n");
    let _ = writeln!(s, "| input | value | where it came from |\n|---|---|---|");
    for (p, i) in r.inputs.by_param() {
        let _ = writeln!(
            s,
            "| {} `{}` | {} | {} |",
            p.name(),
            p.symbol(),
            f(p.kind(), i.value),
            source_text(i.source, r.inputs.preset, i.material, i.fluid.as_deref())
        );
    }
    let _ = writeln!(
        s,
        "| slab bulk response | {} | {} |",
        match ev.design.slab {
            softfuse_design::calc::SlabMaterial::Incompressible => "incompressible".to_string(),
            softfuse_design::calc::SlabMaterial::BulkModulus(k) =>
                format!("K = {}", f(Kind::Pressure, k)),
            softfuse_design::calc::SlabMaterial::Poisson(nu) => format!("nu = {nu}"),
        },
        if r.compressibility.kappa > 0.0 {
            format!("given; G/K = {:.3e}", r.compressibility.kappa)
        } else {
            "assumed (not given)".into()
        }
    );
    if let Some(p) = r.inputs.preset {
        let _ = writeln!(s, "\nPreset: `{p}`.");
    }
    if let Some(z) = &r.solved_for {
        let _ = writeln!(
            s,
            "\nBack-solved: the {} for the target cutoff {}.",
            z.parameter.name(),
            f(
                Kind::Flux,
                ev.sizing.as_ref().map_or(f64::NAN, |x| x.target)
            )
        );
    }

    let c = &r.critical_constant;
    let _ = writeln!(s, "\n## Cutoff\n");
    let _ = writeln!(
        s,
        "- **cutoff flux `Q_c` = {} ± {}** (the band is the critical constant's)",
        f(Kind::Flux, r.critical_flux.value),
        f(Kind::Flux, r.critical_flux_error.value)
    );
    let _ = writeln!(
        s,
        "- aspect ratio `A` = {:.4}; critical constant `C(A)` = {:.6} ± {:.1e} (surrogate fit {:.1e} + solver table {:.1e})",
        r.aspect_ratio, c.value, c.error, c.fit_error, c.table_error
    );
    let _ = writeln!(
        s,
        "- flux scale `Q_c*` = {}; time unit `t*` = {}",
        f(Kind::Flux, r.flux_scale.value),
        f(Kind::Time, r.time_scale.value)
    );
    let se = &r.sensitivities;
    let _ = writeln!(
        s,
        "- sensitivities `dln Q_c/dln x`: gap {:+.2}, modulus {:+.2}, viscosity {:+.2}, depth {:+.3}, radius {:+.3}",
        se.gap, se.modulus, se.viscosity, se.depth, se.radius
    );
    if r.compressibility.kappa > 0.0 {
        let _ = writeln!(
            s,
            "- compressibility shift of C: {:+.3} % ± {:.1e}",
            100.0 * r.compressibility.shift,
            r.compressibility.shift_error
        );
    }

    let _ = writeln!(s, "\n## Operating point\n");
    match &r.operating_point {
        None => {
            let _ = writeln!(s, "No operating flux given (`--flux`).");
        }
        Some(o) => {
            let _ = writeln!(
                s,
                "- flux `Q` = {} (`Q/Q_c` = {:.4}, `F` = {:.4})",
                f(Kind::Flux, o.flux.value),
                o.flux_ratio,
                o.fsi_parameter
            );
            if o.chokes {
                match (&o.choke_time, &o.choke_time_error) {
                    (Some(t), Some(e)) => {
                        let _ = writeln!(
                            s,
                            "- **above the cutoff: chokes in {} ± {}** (time-current surrogate, from the undeformed cell)",
                            f(Kind::Time, t.value),
                            f(Kind::Time, e.value)
                        );
                    }
                    _ => {
                        let _ = writeln!(
                            s,
                            "- **above the cutoff: chokes**; {}",
                            o.choke_time_note.as_deref().unwrap_or("no time to choke")
                        );
                    }
                }
            } else if let (Some(g), Some(e)) = (&o.min_gap, &o.min_gap_error) {
                let _ = writeln!(
                    s,
                    "- steady: minimum gap {} ± {} at the rim",
                    f(Kind::Length, g.value),
                    f(Kind::Length, e.value)
                );
            }
            let _ = writeln!(
                s,
                "- inlet pressure (rigid-gap estimate): {}",
                f(Kind::Pressure, o.inlet_pressure_rigid.value)
            );
        }
    }

    let _ = writeln!(s, "\n## Tolerances\n");
    match &r.tolerance {
        None => {
            let _ = writeln!(s, "No tolerances given (`--tol`).");
        }
        Some(t) => {
            let _ = writeln!(
                s,
                "Worst case over the tolerance box ({} designs: every corner, and the middle of radius and depth):\n",
                t.evaluations
            );
            let _ = writeln!(
                s,
                "| input | range | from | sampled as |\n|---|---|---|---|"
            );
            for e in &t.tolerances {
                let law = match e.distribution {
                    softfuse_design::tolerance::Distribution::Normal { sigma } => format!(
                        "normal, sigma {}, truncated at 3 sigma",
                        f(e.parameter.kind(), sigma)
                    ),
                    softfuse_design::tolerance::Distribution::Uniform => "uniform".into(),
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {law} |",
                    e.parameter.name(),
                    units::format_range(e.parameter.kind(), e.low, e.high, sys),
                    e.source
                );
            }
            let _ = writeln!(
                s,
                "\n- `Q_c` over the box: {}\n- **rated flux (no device chokes below it): {}**\n- **guaranteed choke above: {}**",
                units::format_range(
                    Kind::Flux,
                    t.critical_flux_min.value,
                    t.critical_flux_max.value,
                    sys
                ),
                f(Kind::Flux, t.rated_flux.value),
                f(Kind::Flux, t.guaranteed_choke_flux.value)
            );
        }
    }
    if let Some(z) = &r.sampled {
        let _ = writeln!(
            s,
            "\nSampled: {} designs (seed {}; {}).\n",
            z.samples, z.seed, z.sequence
        );
        let _ = writeln!(
            s,
            "- mean `Q_c` {}, standard deviation {} ({:.2} %)",
            f(Kind::Flux, z.critical_flux_mean.value),
            f(Kind::Flux, z.critical_flux_std_dev.value),
            100.0 * z.critical_flux_std_dev.value / z.critical_flux_mean.value
        );
        let _ = writeln!(
            s,
            "- sampled range {} ({} outside the worst-case band)",
            units::format_range(
                Kind::Flux,
                z.critical_flux_min.value,
                z.critical_flux_max.value,
                sys
            ),
            z.outside_band
        );
        if let (Some(p), Some((lo, hi))) = (z.choke_probability, z.choke_probability_range) {
            let _ = writeln!(
                s,
                "- **chokes at the operating flux: {:.3} % of devices** ({:.3} to {:.3} % with C(A) at the edges of its band)",
                100.0 * p,
                100.0 * lo,
                100.0 * hi
            );
        }
        let _ = writeln!(s, "\n| percentile | `Q_c` |\n|---|---|");
        for p in &z.percentiles {
            let _ = writeln!(
                s,
                "| P{} | {} |",
                p.percent,
                f(Kind::Flux, p.critical_flux.value)
            );
        }
        let _ = writeln!(
            s,
            "\nShare of the variance of `Q_c` ({}):\n\n| input | first-order index |\n|---|---|",
            z.sensitivity_method
        );
        for i in &z.sensitivity_indices {
            let _ = writeln!(s, "| {} | {:.3} |", i.input, i.first_order);
        }
    }

    let _ = writeln!(s, "\n## Validity checks and warnings\n");
    if r.warnings.is_empty() {
        let _ = writeln!(
            s,
            "No warnings: every check of the model's assumptions passed."
        );
    }
    for w in &r.warnings {
        let _ = writeln!(s, "- **{}**: {}", w.code, w.message);
    }
    for n in &r.notes {
        let _ = writeln!(s, "- note: {n}");
    }

    let _ = writeln!(s, "\n## Verification with the full solver\n");
    match (&r.verification, verified) {
        (Some(v), _) => {
            let _ = writeln!(
                s,
                "The fold solved from the governing equations on the {} mesh, its error bar from the {} mesh ({:.2} s):\n\n- solver `C(A)` = {:.7} ± {:.1e}\n- surrogate `C(A)` = {:.7} ± {:.1e}\n- difference {:+.2e} relative: **{}**\n- `Q_c` with the solver's constant: {} ± {}",
                v.mesh,
                v.reference_mesh,
                v.seconds,
                v.solver_c,
                v.solver_c_error,
                v.surrogate_c,
                v.surrogate_c_error,
                v.relative_difference,
                if v.agrees {
                    "they agree within the error bars"
                } else {
                    "they DISAGREE beyond the error bars"
                },
                f(Kind::Flux, v.solver_critical_flux),
                f(Kind::Flux, v.solver_critical_flux_error)
            );
        }
        (None, _) => {
            let _ = writeln!(
                s,
                "Not run for this report (the values above are the surrogate's, fitted to solver runs with the stated band). Run `softfuse report ... --verify` to add it."
            );
        }
    }
    if let Some(t) = &r.transient {
        let _ = writeln!(
            s,
            "\nTime run at `Q/Q_c` = {:.4} from the undeformed cell ({} mesh, {} steps, {:.2} s): chokes in {}{}{}.",
            t.flux_ratio,
            t.mesh,
            t.steps,
            t.seconds,
            f(Kind::Time, t.choke_time),
            t.choke_time_error
                .map(|e| format!(" ± {}", f(Kind::Time, e)))
                .unwrap_or_default(),
            match (t.surrogate_choke_time, t.agrees) {
                (Some(st), Some(a)) => format!(
                    "; the surrogate says {} ({})",
                    f(Kind::Time, st),
                    if a { "agree" } else { "DISAGREE" }
                ),
                _ => String::new(),
            }
        );
    }

    let _ = writeln!(s, "\n## Figures\n");
    for (file, caption, why) in figures {
        match why {
            None => {
                let _ = writeln!(s, "### {caption}\n\n![{caption}]({file})\n");
            }
            Some(why) => {
                let _ = writeln!(s, "### {caption}\n\nNot drawn: {why}\n");
            }
        }
    }

    let _ = writeln!(s, "## Do not use for\n");
    let _ = writeln!(
        s,
        "The model behind these numbers leaves out the following; a device that depends on them needs its own test.\n"
    );
    for line in [
        "**Pressure-driven supply.** Eq. 5 is for a constant imposed flux (a syringe pump). Fed at a constant pressure the cell reaches a steady state for every pressure drop and does not choke in theory.",
        "**Off-centre inlets.** The cell is axisymmetric with the inlet at the centre; a punched inlet off the axis moves the cutoff, which this tool does not compute yet.",
        "**Compressible slabs beyond the given bulk modulus.** With no bulk modulus or Poisson ratio given the slab is taken as incompressible; the cutoff is sensitive to slight compressibility (see the warnings) and disappears beyond kappa*.",
        "**Large strain.** Linear elasticity: the bulge (at most the gap) must be small beside the slab depth.",
        "**Inertia.** Lubrication flow: the gap Reynolds number must stay small (checked above).",
        "**Ageing, viscoelasticity, adhesion at contact, and anything after the seal.** The time to choke is from the undeformed cell to a gap of 1e-3 b.",
    ] {
        let _ = writeln!(s, "- {line}");
    }

    let _ = writeln!(s, "\n## The calculator's full output\n");
    let _ = writeln!(
        s,
        "```text\n{}```",
        crate::design_text::text(r, sys, "softfuse qc")
    );
    s
}

/// Now, UTC, to the second: when the report was written.
fn written_at() -> String {
    let format =
        time::macros::format_description!("[year]-[month]-[day]T[hour]:[minute]:[second]Z");
    time::OffsetDateTime::now_utc()
        .format(&format)
        .unwrap_or_else(|_| "unknown".into())
}
