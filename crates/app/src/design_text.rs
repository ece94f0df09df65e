//! A design report as text in chosen units: what `qc`, `size` and `verify` print and what
//! the report file (`report.md`) quotes. Presentation of computed results only.

use softfuse_design::DesignReport;
use softfuse_design::calc::SlabMaterial;
use softfuse_design::query;
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// `value` (SI) with its display unit.
pub fn f(kind: Kind, v: f64, sys: UnitSystem) -> String {
    units::format(kind, v, sys)
}

/// `value ± error` with the error's unit matching the value's.
pub fn with_error(kind: Kind, v: f64, e: f64, sys: UnitSystem) -> String {
    units::format_with_error(kind, v, e, sys)
}

/// The sampled tolerance analysis as text.
fn sampled_text(s: &mut String, z: &softfuse_design::report::SampledReport, sys: UnitSystem) {
    let q = |v: f64| f(Kind::Flux, v, sys);
    let _ = writeln!(
        s,
        "tolerances sampled ({} designs, seed {}, quasi-random):",
        z.samples, z.seed
    );
    let _ = writeln!(
        s,
        "  Q_c mean {}, standard deviation {} ({:.2} %)",
        q(z.critical_flux_mean.value),
        q(z.critical_flux_std_dev.value),
        100.0 * z.critical_flux_std_dev.value / z.critical_flux_mean.value
    );
    let pct: Vec<String> = z
        .percentiles
        .iter()
        .map(|p| format!("P{} {}", p.percent, q(p.critical_flux.value)))
        .collect();
    let _ = writeln!(s, "  {}", pct.join(", "));
    let _ = writeln!(
        s,
        "  sampled range {} (inside the worst case: {})",
        units::format_range(
            Kind::Flux,
            z.critical_flux_min.value,
            z.critical_flux_max.value,
            sys
        ),
        if z.outside_band == 0 {
            "yes".to_string()
        } else {
            format!("no, {} outside", z.outside_band)
        }
    );
    if let (Some(p), Some((lo, hi))) = (z.choke_probability, z.choke_probability_range) {
        let _ = writeln!(
            s,
            "  chokes at the operating flux: {:.3} % of devices ({:.3} to {:.3} % over the C(A) band)",
            100.0 * p,
            100.0 * lo,
            100.0 * hi
        );
    }
    let shares: Vec<String> = z
        .sensitivity_indices
        .iter()
        .map(|i| format!("{} {:.3}", i.input, i.first_order))
        .collect();
    let _ = writeln!(
        s,
        "  share of the variance (first-order indices): {}",
        shares.join(", ")
    );
}

/// The human-readable report.
pub fn text(r: &DesignReport, sys: UnitSystem, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{title}");
    for (p, i) in r.inputs.by_param() {
        let origin = match i.source {
            query::Source::Given => String::new(),
            query::Source::Preset => format!("  (preset {})", r.inputs.preset.unwrap_or("?")),
            query::Source::Material => format!(
                "  ({})",
                i.fluid.as_deref().or(i.material).unwrap_or("material")
            ),
            query::Source::Solved => "  <- solved for".to_string(),
        };
        let _ = writeln!(
            s,
            "  {:<10} {:<3} = {}{origin}",
            p.name(),
            p.symbol(),
            f(p.kind(), i.value, sys)
        );
    }
    if let Some(z) = &r.solved_for {
        let _ = writeln!(
            s,
            "solved {} for Q_c = {} ({})",
            z.parameter.name(),
            f(Kind::Flux, z.target_flux.value, sys),
            z.method
        );
        for alt in &z.alternatives {
            let _ = writeln!(
                s,
                "  another solution: {} = {} (Q_c is not monotone in it)",
                z.parameter.name(),
                f(z.parameter.kind(), *alt, sys)
            );
        }
    }
    let c = &r.critical_constant;
    let _ = writeln!(
        s,
        "aspect ratio       A = R_o/d = {}",
        units::significant(r.aspect_ratio, 5)
    );
    let _ = writeln!(
        s,
        "critical constant  C(A)      = {} ± {:.1e} (surrogate fit {:.1e} + solver table {:.1e})",
        units::significant(c.value, 6),
        c.error,
        c.fit_error,
        c.table_error
    );
    let o = &r.inlet_offset;
    if o.offset_ratio > 0.0 {
        let _ = writeln!(
            s,
            "inlet offset       e         = {} (e/R_o = {:.4}): C(A, eps)/C(A, 0) = {:.5} ± {:.1e} from the off-centre table, included in C(A) above and in the sensitivities (e held in length: e/R_o falls as R_o grows)",
            f(Kind::Length, o.offset.value, sys),
            o.offset_ratio,
            o.factor,
            o.factor_error
        );
    }
    let _ = writeln!(
        s,
        "flux scale         Q_c*      = {}",
        f(Kind::Flux, r.flux_scale.value, sys)
    );
    let _ = writeln!(
        s,
        "cutoff flux        Q_c       = {}",
        with_error(
            Kind::Flux,
            r.critical_flux.value,
            r.critical_flux_error.value,
            sys
        )
    );
    let z = &r.sensitivities;
    let _ = writeln!(
        s,
        "sensitivity dln Q_c/dln x: gap {:+.2}, modulus {:+.2}, viscosity {:+.2}, depth {:+.3}, radius {:+.3} (dlnC/dlnA = {:+.3})",
        z.gap, z.modulus, z.viscosity, z.depth, z.radius, r.dlnc_dlna
    );
    let _ = writeln!(
        s,
        "time unit          t* = 12 mu d^3/(G b^3) = {} s",
        units::significant(r.time_scale.value, 4)
    );
    if let Some(o) = &r.operating_point {
        let _ = writeln!(
            s,
            "operating point at Q = {}: F = {}, Q/Q_c* = {}, Q/Q_c = {}",
            f(Kind::Flux, o.flux.value, sys),
            units::significant(o.fsi_parameter, 5),
            units::significant(o.rim_flux, 5),
            units::significant(o.flux_ratio, 4)
        );
        match (&o.min_gap, &o.bulge_height) {
            (Some(g), Some(b)) => {
                let _ = writeln!(
                    s,
                    "  steady: minimum gap {} (bulge {}, ± {})",
                    f(Kind::Length, g.value, sys),
                    f(Kind::Length, b.value, sys),
                    o.min_gap_error
                        .map_or("-".into(), |e| f(Kind::Length, e.value, sys))
                );
            }
            _ => {
                let _ = writeln!(s, "  CHOKES: above the cutoff there is no steady state");
                match (&o.choke_time, &o.choke_time_error) {
                    (Some(t), Some(e)) => {
                        let _ = writeln!(
                            s,
                            "  chokes in {} (± {}; t/t* = {}, time-current surrogate)",
                            f(Kind::Time, t.value, sys),
                            f(Kind::Time, e.value, sys),
                            units::significant(o.choke_time_scaled.unwrap_or(f64::NAN), 5),
                        );
                    }
                    _ => {
                        if let Some(note) = &o.choke_time_note {
                            let _ = writeln!(s, "  {note}");
                        }
                    }
                }
            }
        }
        let _ = writeln!(
            s,
            "  inlet pressure (rigid-gap estimate, r_in = {}): {}",
            f(Kind::Length, r.inputs.inlet_radius.value, sys),
            f(Kind::Pressure, o.inlet_pressure_rigid.value, sys)
        );
    }
    if let Some(t) = &r.tolerance {
        let _ = writeln!(s, "tolerances (worst case over {} designs):", t.evaluations);
        for e in &t.tolerances {
            let k = e.parameter.kind();
            let law = match e.distribution {
                softfuse_design::tolerance::Distribution::Normal { sigma } => format!(
                    ", normal with sigma {}, truncated at 3 sigma",
                    f(k, sigma, sys)
                ),
                softfuse_design::tolerance::Distribution::Uniform => String::new(),
            };
            let _ = writeln!(
                s,
                "  {:<10} {} ({}{law})",
                e.parameter.name(),
                units::format_range(k, e.low, e.high, sys),
                e.source
            );
        }
        if let Some((stiff, soft)) = t.slab {
            let show = |m: SlabMaterial| match m {
                SlabMaterial::BulkModulus(k) => f(Kind::Pressure, k, sys),
                SlabMaterial::Poisson(nu) => format!("nu = {nu}"),
                SlabMaterial::Incompressible => "incompressible".into(),
            };
            let name = match stiff {
                SlabMaterial::Poisson(_) => "poisson",
                _ => "bulk K",
            };
            let _ = writeln!(s, "  {name:<10} {} .. {} (--tol)", show(soft), show(stiff));
        }
        let _ = writeln!(
            s,
            "  Q_c {}",
            units::format_range(
                Kind::Flux,
                t.critical_flux_min.value,
                t.critical_flux_max.value,
                sys
            )
        );
        let _ = writeln!(
            s,
            "  rated (never chokes below) {}; guaranteed choke above {}",
            f(Kind::Flux, t.rated_flux.value, sys),
            f(Kind::Flux, t.guaranteed_choke_flux.value, sys)
        );
    }
    if let Some(z) = &r.sampled {
        sampled_text(&mut s, z, sys);
    }
    if let Some(v) = &r.verification {
        let _ = writeln!(
            s,
            "verification with the full solver ({} and {} meshes, {:.2} s):",
            v.mesh, v.reference_mesh, v.seconds
        );
        let _ = writeln!(
            s,
            "  solver    C(A) = {:.7} ± {:.1e}\n  surrogate C(A) = {:.7} ± {:.1e}\n  difference     = {:+.2e} ({:+.2e} relative): {}",
            v.solver_c,
            v.solver_c_error,
            v.surrogate_c,
            v.surrogate_c_error,
            v.difference,
            v.relative_difference,
            if v.agrees {
                "agree within the error bars"
            } else {
                "DISAGREE beyond the error bars"
            }
        );
        let _ = writeln!(
            s,
            "  Q_c (solver) = {}",
            with_error(
                Kind::Flux,
                v.solver_critical_flux,
                v.solver_critical_flux_error,
                sys
            )
        );
    }
    if let Some(t) = &r.transient {
        let bar = t
            .choke_time_error
            .map_or(String::new(), |e| format!(" ± {}", f(Kind::Time, e, sys)));
        let meshes = match &t.reference_mesh {
            Some(fine) => format!("{} and {} meshes", t.mesh, fine),
            None => format!("{} mesh", t.mesh),
        };
        let _ = writeln!(
            s,
            "time run at {} Q_c = {} ({meshes}, {} steps, {:.2} s): chokes (minimum gap {:.0e} b) after {}{bar} = {} t*, t* = 12 mu d^3/(G b^3) = {} s",
            units::significant(t.flux_ratio, 4),
            f(Kind::Flux, t.flux, sys),
            t.steps,
            t.seconds,
            t.min_gap_threshold,
            f(Kind::Time, t.choke_time, sys),
            units::significant(t.choke_time_scaled, 5),
            units::significant(t.time_scale, 4)
        );
        if let (Some(sur), Some(e), Some(agrees)) = (
            t.surrogate_choke_time,
            t.surrogate_choke_time_error,
            t.agrees,
        ) {
            let _ = writeln!(
                s,
                "  surrogate: {} ± {}, difference {:+.3} % ({})",
                f(Kind::Time, sur, sys),
                f(Kind::Time, e, sys),
                100.0 * (sur / t.choke_time - 1.0),
                if agrees {
                    "agrees within the bars"
                } else {
                    "DISAGREES beyond the bars"
                }
            );
        }
    }
    if !r.warnings.is_empty() {
        let _ = writeln!(s, "warnings:");
        for w in &r.warnings {
            let _ = writeln!(s, "  ! {}", w.message);
        }
    }
    let _ = writeln!(s, "notes:");
    for n in &r.notes {
        let _ = writeln!(s, "  - {n}");
    }
    s
}
