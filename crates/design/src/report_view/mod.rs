//! The design report as a view: what a front end shows of a [`DesignReport`], in order,
//! in one unit system, with one wording. Sections of labelled values, tables and
//! sentences, each with a tone (a headline number, a pass, a warning, a failure), so
//! that the CLI's text and the report's Markdown render one content and say the same
//! thing in the same units. Presentation only: every number comes from the report.

use crate::calc::SlabMaterial;
use crate::query::Source;
use crate::report::{DesignReport, SampledReport, ToleranceReport};
use crate::tolerance::Distribution;
use crate::units::{self, Kind, UnitSystem};

mod summary;
pub use summary::{Part, SummaryLine, summary};

/// How an item reads: plain, a headline number, a check that passed, a warning, a
/// failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    Plain,
    Key,
    Good,
    Warning,
    Bad,
}

/// One item of a section.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A labelled value (`label` names the quantity with its symbol).
    Value {
        label: String,
        value: String,
        tone: Tone,
    },
    /// Rows of cells under a header.
    Table {
        header: Vec<&'static str>,
        rows: Vec<Vec<String>>,
    },
    /// A sentence: a verdict, a warning, a note.
    Sentence { text: String, tone: Tone },
}

/// A titled part of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    pub title: String,
    pub items: Vec<Item>,
}

fn value(label: impl Into<String>, value: impl Into<String>) -> Item {
    Item::Value {
        label: label.into(),
        value: value.into(),
        tone: Tone::Plain,
    }
}

fn key(label: impl Into<String>, value: impl Into<String>) -> Item {
    Item::Value {
        label: label.into(),
        value: value.into(),
        tone: Tone::Key,
    }
}

fn sentence(text: impl Into<String>, tone: Tone) -> Item {
    Item::Sentence {
        text: text.into(),
        tone,
    }
}

/// The report's sections in `sys`: the design, the cutoff, the operating point, the
/// tolerances (worst case and sampled), the verification and the time run when present,
/// the warnings and the notes.
pub fn report_view(r: &DesignReport, sys: UnitSystem) -> Vec<Section> {
    let f = |k: Kind, v: f64| units::format(k, v, sys);
    let mut out = vec![design(r, sys), cutoff(r, sys)];
    if let Some(o) = &r.operating_point {
        let mut items = vec![value(
            "flux Q",
            format!(
                "{} (Q/Q_c = {}, Q/Q_c* = {}, F = {})",
                f(Kind::Flux, o.flux.value),
                units::significant(o.flux_ratio, 4),
                units::significant(o.rim_flux, 5),
                units::significant(o.fsi_parameter, 5)
            ),
        )];
        match (&o.min_gap, &o.bulge_height) {
            (Some(g), Some(b)) => items.push(value(
                "steady minimum gap",
                format!(
                    "{} ± {} (bulge {})",
                    f(Kind::Length, g.value),
                    o.min_gap_error
                        .map_or("-".into(), |e| f(Kind::Length, e.value)),
                    f(Kind::Length, b.value)
                ),
            )),
            _ if o.throttles => {
                items.push(sentence(
                    format!(
                        "TRIPS at Q_c: this slab (G/K = {:.3e}) does not seal; the cell snaps to a throttled steady state, a nearly closed gap that still passes the whole flux (`softfuse simulate` with the design and --flux runs it, `softfuse characteristic` gives the time to trip)",
                        r.compressibility.kappa
                    ),
                    Tone::Bad,
                ));
                match &o.trip {
                    Some(t) => {
                        items.push(key(
                            "throttled minimum gap",
                            format!(
                                "{} ± {} (trip surrogate)",
                                f(Kind::Length, t.min_gap.value),
                                f(Kind::Length, t.min_gap_error.value)
                            ),
                        ));
                        items.push(key(
                            format!(
                                "throttled inlet pressure (r_in = {})",
                                f(Kind::Length, r.inputs.inlet_radius.value)
                            ),
                            format!(
                                "{} ± {} ({} times the {} just below the trip)",
                                f(Kind::Pressure, t.inlet_pressure.value),
                                f(Kind::Pressure, t.inlet_pressure_error.value),
                                units::significant(t.pressure_ratio, 3),
                                f(Kind::Pressure, t.pressure_below_trip.value)
                            ),
                        ));
                        items.push(value(
                            "reset flux Q_r (the cell reopens below it)",
                            format!(
                                "{} ± {} (Q_r/Q_c = {})",
                                f(Kind::Flux, t.reset_flux.value),
                                f(Kind::Flux, t.reset_flux_error.value),
                                units::significant(t.reset_ratio, 5)
                            ),
                        ));
                    }
                    None => {
                        if let Some(note) = &o.trip_note {
                            items.push(sentence(note.clone(), Tone::Plain));
                        }
                    }
                }
            }
            _ => {
                items.push(sentence(
                    "CHOKES: above the cutoff there is no steady state",
                    Tone::Bad,
                ));
                match (&o.choke_time, &o.choke_time_error) {
                    (Some(t), Some(e)) => items.push(key(
                        "time to choke",
                        format!(
                            "{} ± {} (t/t* = {}; time-current surrogate, from the undeformed cell)",
                            f(Kind::Time, t.value),
                            f(Kind::Time, e.value),
                            units::significant(o.choke_time_scaled.unwrap_or(f64::NAN), 5)
                        ),
                    )),
                    _ => {
                        if let Some(note) = &o.choke_time_note {
                            items.push(sentence(note.clone(), Tone::Plain));
                        }
                    }
                }
            }
        }
        items.push(value(
            format!(
                "inlet pressure (rigid-gap estimate, r_in = {})",
                f(Kind::Length, r.inputs.inlet_radius.value)
            ),
            f(Kind::Pressure, o.inlet_pressure_rigid.value),
        ));
        out.push(Section {
            title: "operating point".into(),
            items,
        });
    }
    if let Some(t) = &r.tolerance {
        out.push(tolerance(t, sys));
    }
    if let Some(z) = &r.sampled {
        out.push(sampled(z, sys));
    }
    if let Some(v) = &r.verification {
        out.push(Section {
            title: format!(
                "verification with the full solver ({} and {} meshes, {:.2} s)",
                v.mesh, v.reference_mesh, v.seconds
            ),
            items: vec![
                value(
                    "solver C(A)",
                    format!("{:.7} ± {:.1e}", v.solver_c, v.solver_c_error),
                ),
                value(
                    "surrogate C(A)",
                    format!("{:.7} ± {:.1e}", v.surrogate_c, v.surrogate_c_error),
                ),
                value(
                    "difference",
                    format!(
                        "{:+.2e} ({:+.2e} relative)",
                        v.difference, v.relative_difference
                    ),
                ),
                if v.agrees {
                    sentence("they agree within the error bars", Tone::Good)
                } else {
                    sentence("they DISAGREE beyond the error bars", Tone::Bad)
                },
                value(
                    "Q_c (solver)",
                    units::format_with_error(
                        Kind::Flux,
                        v.solver_critical_flux,
                        v.solver_critical_flux_error,
                        sys,
                    ),
                ),
            ],
        });
    }
    if let Some(t) = &r.transient {
        let meshes = match &t.reference_mesh {
            Some(fine) => format!("{} and {} meshes", t.mesh, fine),
            None => format!("{} mesh", t.mesh),
        };
        let bar = t
            .choke_time_error
            .map_or(String::new(), |e| format!(" ± {}", f(Kind::Time, e)));
        let verb = if r.compressibility.kappa > 0.0 {
            "time to trip (or choke)"
        } else {
            "time to choke"
        };
        let mut items = vec![key(
            format!(
                "{verb} at {} Q_c = {} (minimum gap {:.0e} b)",
                units::significant(t.flux_ratio, 4),
                f(Kind::Flux, t.flux),
                t.min_gap_threshold
            ),
            format!(
                "{}{bar} = {} t*",
                f(Kind::Time, t.choke_time),
                units::significant(t.choke_time_scaled, 5)
            ),
        )];
        if let (Some(sur), Some(e), Some(agrees)) = (
            t.surrogate_choke_time,
            t.surrogate_choke_time_error,
            t.agrees,
        ) {
            items.push(value(
                "surrogate",
                format!(
                    "{} ± {}, difference {:+.3} %",
                    f(Kind::Time, sur),
                    f(Kind::Time, e),
                    100.0 * (sur / t.choke_time - 1.0)
                ),
            ));
            items.push(if agrees {
                sentence("they agree within the error bars", Tone::Good)
            } else {
                sentence("they DISAGREE beyond the error bars", Tone::Bad)
            });
        }
        out.push(Section {
            title: format!(
                "time run from the undeformed cell ({meshes}, {} steps, {:.2} s)",
                t.steps, t.seconds
            ),
            items,
        });
    }
    if let Some(t) = &r.trip_check {
        out.push(trip_section(t, &f));
    }
    out.push(Section {
        title: "validity checks and warnings".into(),
        items: r
            .warnings
            .iter()
            .map(|w| sentence(w.message.clone(), Tone::Warning))
            .collect(),
    });
    out.push(Section {
        title: "notes".into(),
        items: r
            .notes
            .iter()
            .map(|n| sentence(n.clone(), Tone::Plain))
            .collect(),
    });
    out
}

/// Where an input came from.
fn source(r: &DesignReport, s: Source, material: Option<&str>, fluid: Option<&str>) -> String {
    let base = match (s, r.inputs.preset) {
        (Source::Given, _) => "given".to_string(),
        (Source::Preset, Some(p)) => format!("preset {p}"),
        (Source::Preset, None) => "preset".to_string(),
        (Source::Material, _) => "named material".to_string(),
        (Source::Solved, _) => "solved for".to_string(),
        (Source::YoungsModulus, _) => "from Young's modulus (notes)".to_string(),
    };
    match fluid.or(material) {
        Some(m) => format!("{base}: {m}"),
        None => base,
    }
}

fn slab_text(m: SlabMaterial, sys: UnitSystem) -> String {
    match m {
        SlabMaterial::Incompressible => "incompressible".into(),
        SlabMaterial::BulkModulus(k) => format!("K = {}", units::format(Kind::Pressure, k, sys)),
        SlabMaterial::Poisson(nu) => format!("nu = {nu}"),
    }
}

fn design(r: &DesignReport, sys: UnitSystem) -> Section {
    let mut rows: Vec<Vec<String>> = r
        .inputs
        .by_param()
        .into_iter()
        .map(|(p, i)| {
            vec![
                p.name().to_string(),
                p.symbol().to_string(),
                units::format(p.kind(), i.value, sys),
                source(r, i.source, i.material, i.fluid.as_deref()),
            ]
        })
        .collect();
    let c = &r.compressibility;
    rows.push(vec![
        "slab".into(),
        "K".into(),
        slab_text(c.slab, sys),
        if c.kappa > 0.0 {
            format!("given; G/K = {:.3e}", c.kappa)
        } else {
            "assumed (not given)".into()
        },
    ]);
    let mut items = vec![Item::Table {
        header: vec!["input", "symbol", "value", "from"],
        rows,
    }];
    if let Some(z) = &r.solved_for {
        items.push(key(
            format!(
                "solved {} for Q_c = {}",
                z.parameter.name(),
                units::format(Kind::Flux, z.target_flux.value, sys)
            ),
            format!(
                "{} = {} ({})",
                z.parameter.symbol(),
                units::format(z.parameter.kind(), z.value, sys),
                z.method
            ),
        ));
        for alt in &z.alternatives {
            items.push(sentence(
                format!(
                    "another solution: {} = {} (Q_c is not monotone in it)",
                    z.parameter.name(),
                    units::format(z.parameter.kind(), *alt, sys)
                ),
                Tone::Warning,
            ));
        }
    }
    Section {
        title: "design".into(),
        items,
    }
}

fn cutoff(r: &DesignReport, sys: UnitSystem) -> Section {
    let c = &r.critical_constant;
    let z = &r.sensitivities;
    let mut items = vec![
        key(
            "cutoff flux Q_c",
            units::format_with_error(
                Kind::Flux,
                r.critical_flux.value,
                r.critical_flux_error.value,
                sys,
            ),
        ),
        value(
            "aspect ratio A = R_o/d",
            units::significant(r.aspect_ratio, 5),
        ),
        value(
            "critical constant C(A)",
            format!(
                "{} ± {:.1e} (surrogate fit {:.1e} + solver table {:.1e})",
                units::significant(c.value, 6),
                c.error,
                c.fit_error,
                c.table_error
            ),
        ),
    ];
    let o = &r.inlet_offset;
    if o.offset_ratio > 0.0 {
        items.push(value(
            "inlet offset e",
            format!(
                "{} (e/R_o = {:.4}): C(A, eps)/C(A, 0) = {:.5} ± {:.1e} from the off-centre table, included in C(A) above and in the sensitivities (e held in length: e/R_o falls as R_o grows)",
                units::format(Kind::Length, o.offset.value, sys),
                o.offset_ratio,
                o.factor,
                o.factor_error
            ),
        ));
    }
    if r.compressibility.kappa > 0.0 {
        items.push(value(
            "compressibility shift of C",
            format!(
                "{:+.3} % ± {:.1e}",
                100.0 * r.compressibility.shift,
                r.compressibility.shift_error
            ),
        ));
    }
    items.push(value(
        "flux scale Q_c*",
        units::format(Kind::Flux, r.flux_scale.value, sys),
    ));
    items.push(value(
        "sensitivity dln Q_c/dln x",
        format!(
            "gap {:+.2}, modulus {:+.2}, viscosity {:+.2}, depth {:+.3}, radius {:+.3} (dlnC/dlnA = {:+.3})",
            z.gap, z.modulus, z.viscosity, z.depth, z.radius, r.dlnc_dlna
        ),
    ));
    items.push(value(
        "time unit t* = 12 mu d^3/(G b^3)",
        units::format(Kind::Time, r.time_scale.value, sys),
    ));
    Section {
        title: "cutoff".into(),
        items,
    }
}

fn tolerance(t: &ToleranceReport, sys: UnitSystem) -> Section {
    let f = |k: Kind, v: f64| units::format(k, v, sys);
    let mut rows: Vec<Vec<String>> = t
        .tolerances
        .iter()
        .map(|e| {
            let k = e.parameter.kind();
            vec![
                e.parameter.name().to_string(),
                // In the unit of the range's middle, the nominal value's.
                units::format_range_like(k, e.low, e.high, 0.5 * (e.low + e.high), sys),
                e.source.to_string(),
                match e.distribution {
                    Distribution::Normal { sigma } => {
                        format!("normal, sigma {}, truncated at 3 sigma", f(k, sigma))
                    }
                    Distribution::Uniform => "uniform".into(),
                },
            ]
        })
        .collect();
    if let Some((stiff, soft)) = t.slab {
        rows.push(vec![
            match stiff {
                SlabMaterial::Poisson(_) => "poisson".into(),
                _ => "bulk modulus".into(),
            },
            match (soft, stiff) {
                (SlabMaterial::BulkModulus(lo), SlabMaterial::BulkModulus(hi)) => {
                    units::format_range(Kind::Pressure, lo, hi, sys)
                }
                _ => format!("{} .. {}", slab_text(soft, sys), slab_text(stiff, sys)),
            },
            "--tol".into(),
            "uniform".into(),
        ]);
    }
    Section {
        title: format!("tolerances (worst case over {} designs)", t.evaluations),
        items: vec![
            Item::Table {
                header: vec!["input", "range", "from", "sampled as"],
                rows,
            },
            value(
                "Q_c over the tolerances",
                units::format_range(
                    Kind::Flux,
                    t.critical_flux_min.value,
                    t.critical_flux_max.value,
                    sys,
                ),
            ),
            // Both in the unit of the band's top.
            key(
                "rated flux (no device chokes below it)",
                units::format_like(
                    Kind::Flux,
                    t.rated_flux.value,
                    t.critical_flux_max.value,
                    sys,
                ),
            ),
            key(
                "guaranteed choke above",
                units::format_like(
                    Kind::Flux,
                    t.guaranteed_choke_flux.value,
                    t.critical_flux_max.value,
                    sys,
                ),
            ),
        ],
    }
}

fn sampled(z: &SampledReport, sys: UnitSystem) -> Section {
    // Every flux of the block in the unit of the sampled maximum.
    let q = |v: f64| units::format_like(Kind::Flux, v, z.critical_flux_max.value, sys);
    let mut items = vec![
        value(
            "Q_c mean, standard deviation",
            format!(
                "{}, {} ({:.2} %)",
                q(z.critical_flux_mean.value),
                q(z.critical_flux_std_dev.value),
                100.0 * z.critical_flux_std_dev.value / z.critical_flux_mean.value
            ),
        ),
        value(
            "percentiles",
            z.percentiles
                .iter()
                .map(|p| format!("P{} {}", p.percent, q(p.critical_flux.value)))
                .collect::<Vec<_>>()
                .join(", "),
        ),
        value(
            "sampled range",
            format!(
                "{} ({})",
                units::format_range(
                    Kind::Flux,
                    z.critical_flux_min.value,
                    z.critical_flux_max.value,
                    sys
                ),
                if z.outside_band == 0 {
                    "inside the worst case".to_string()
                } else {
                    format!("{} outside the worst case", z.outside_band)
                }
            ),
        ),
    ];
    if let (Some(p), Some((lo, hi))) = (z.choke_probability, z.choke_probability_range) {
        items.push(key(
            "chokes at the operating flux",
            format!(
                "{:.3} % of devices ({:.3} to {:.3} % over the C(A) band)",
                100.0 * p,
                100.0 * lo,
                100.0 * hi
            ),
        ));
    }
    items.push(value(
        format!("share of the variance ({})", z.sensitivity_method),
        z.sensitivity_indices
            .iter()
            .map(|i| format!("{} {:.3}", i.input, i.first_order))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    Section {
        title: format!(
            "tolerances sampled ({} designs, seed {}, {})",
            z.samples, z.seed, z.sequence
        ),
        items,
    }
}

/// The trip checked with full solves, against the trip surrogate.
fn trip_section(t: &crate::trip::TripCheck, f: &dyn Fn(Kind, f64) -> String) -> Section {
    let mut items = vec![
        key(
            format!(
                "throttled minimum gap at {} Q_c",
                units::significant(t.flux_ratio, 4)
            ),
            format!(
                "{} ± {}",
                f(Kind::Length, t.min_gap),
                f(Kind::Length, t.min_gap_error)
            ),
        ),
        key(
            "throttled inlet pressure",
            format!(
                "{} ± {}",
                f(Kind::Pressure, t.inlet_pressure),
                f(Kind::Pressure, t.inlet_pressure_error)
            ),
        ),
        value(
            "reset Q_r/Q_c",
            format!(
                "{} ± {:.1e}",
                units::significant(t.reset_ratio, 6),
                t.reset_ratio_error
            ),
        ),
    ];
    match (&t.surrogate, t.agrees) {
        (Some(s), Some(agrees)) => {
            items.push(value(
                "surrogate",
                format!(
                    "minimum gap {} ± {}, inlet pressure {} ± {}, Q_r/Q_c = {}",
                    f(Kind::Length, s.min_gap),
                    f(Kind::Length, s.min_gap_error),
                    f(Kind::Pressure, s.inlet_pressure),
                    f(Kind::Pressure, s.inlet_pressure_error),
                    units::significant(s.reset_ratio, 6)
                ),
            ));
            items.push(if agrees {
                sentence("they agree within the error bars", Tone::Good)
            } else {
                sentence("they DISAGREE beyond the error bars", Tone::Bad)
            });
        }
        _ => {
            if let Some(note) = &t.surrogate_note {
                items.push(sentence(note.clone(), Tone::Plain));
            }
        }
    }
    Section {
        title: format!(
            "the trip with full solves ({} and {} meshes, {:.1} s)",
            t.mesh, t.reference_mesh, t.seconds
        ),
        items,
    }
}
