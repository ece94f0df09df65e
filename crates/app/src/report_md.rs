//! The Markdown of `softfuse report`: the design and where each value came from, the
//! cutoff with its band, the operating point, tolerances (worst case and sampled),
//! warnings, what the model leaves out, the verification, the figures beside it and the
//! provenance. Formats an evaluated design; no physics.

use softfuse_design::Evaluation;
use softfuse_design::report_view::{Item, Section, Tone, report_view};
use softfuse_design::units::UnitSystem;
use std::fmt::Write as _;

/// One section of the report's view as Markdown: a heading, labelled values as a list
/// (headline numbers bold), tables as tables, sentences as list items.
fn section_markdown(s: &mut String, section: &Section) {
    let mut title = section.title.clone();
    if let Some(first) = title.get(0..1) {
        title.replace_range(0..1, &first.to_uppercase());
    }
    let _ = writeln!(s, "## {title}\n");
    let last = section.items.len().saturating_sub(1);
    for (k, item) in section.items.iter().enumerate() {
        match item {
            Item::Value { label, value, tone } => {
                let line = format!("{label}: {value}");
                let _ = match tone {
                    Tone::Key => writeln!(s, "- **{line}**"),
                    _ => writeln!(s, "- {line}"),
                };
            }
            Item::Table { header, rows } => {
                // A table is set off from the list items around it by blank lines.
                if k > 0 {
                    let _ = writeln!(s);
                }
                let _ = writeln!(s, "| {} |", header.join(" | "));
                let _ = writeln!(s, "|{}", "---|".repeat(header.len()));
                for row in rows {
                    let _ = writeln!(s, "| {} |", row.join(" | "));
                }
                if k < last {
                    let _ = writeln!(s);
                }
            }
            Item::Sentence { text, tone } => {
                let _ = match tone {
                    Tone::Warning | Tone::Bad | Tone::Good => writeln!(s, "- **{text}**"),
                    _ => writeln!(s, "- {text}"),
                };
            }
        }
    }
    let _ = writeln!(s);
}

/// A figure written beside the report: file, caption, and why it was not drawn (if not).
pub(crate) type Written<'a> = (&'a str, String, Option<String>);

/// What the model behind the report's numbers leaves out, said from what the tool
/// computes (the off-centre table's reach, the slab as given), so that the list never
/// contradicts the report above it.
fn left_out(ev: &Evaluation) -> Vec<String> {
    let r = &ev.report;
    let (_, _, eps_max) = softfuse_design::surrogate::Surrogates::embedded()
        .offcentre
        .range();
    let slab = if r.compressibility.kappa > 0.0 {
        format!(
            "**Slabs softer in bulk than the given one.** The cutoff above is for G/K = {:.3e}; it rises with G/K and disappears beyond kappa*{} (see the warnings), so a slab of lower bulk modulus needs its own numbers.",
            r.compressibility.kappa,
            r.compressibility
                .kappa_star
                .map_or(String::new(), |k| format!(" = {k:.3e}"))
        )
    } else {
        "**A compressible slab.** No bulk modulus or Poisson ratio was given, so the slab is taken as incompressible; the cutoff is sensitive to slight compressibility (see the warnings) and disappears beyond kappa*: give `--bulk-modulus` or `--poisson`.".to_string()
    };
    vec![
        "**Pressure-driven supply.** Eq. 5 is for a constant imposed flux (a syringe pump). Fed at a constant pressure the cell reaches a steady state for every pressure drop and does not choke in theory.".to_string(),
        format!(
            "**Inlets further off-centre than e/R_o = {eps_max}.** The off-centre table (its C(A, eps)/C(A, 0) is in the cutoff above; this design: e/R_o = {:.3}) ends there; `softfuse fold --aspect A --inlet-offset EPS` solves up to 0.9.",
            r.inlet_offset.offset_ratio
        ),
        slab,
        "**Large strain.** Linear elasticity: the bulge (at most the gap) must be small beside the slab depth.".to_string(),
        "**Inertia.** Lubrication flow: the gap Reynolds number must stay small (checked above).".to_string(),
        "**Ageing, viscoelasticity, adhesion at contact, and anything after the seal.** The time to choke is from the undeformed cell to a gap of 1e-3 b.".to_string(),
    ]
}

/// The report's Markdown.
pub(crate) fn markdown(ev: &Evaluation, figures: &[Written<'_>], sys: UnitSystem) -> String {
    let r = &ev.report;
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

    let view = report_view(r, sys);
    let has = |prefix: &str| view.iter().any(|v| v.title.starts_with(prefix));
    for section in &view {
        section_markdown(&mut s, section);
        // What a reader of the file needs to know of a part that is not there.
        if section.title == "cutoff" {
            if !has("operating point") {
                let _ = writeln!(
                    s,
                    "## Operating point\n\nNo operating flux given (`--flux`).\n"
                );
            }
            if !has("tolerances (") {
                let _ = writeln!(s, "## Tolerances\n\nNo tolerances given (`--tol`).\n");
            }
        }
        if section.title.starts_with("validity checks") && section.items.is_empty() {
            let _ = writeln!(
                s,
                "No warnings: every check of the model's assumptions passed.\n"
            );
        }
    }
    if r.verification.is_none() {
        let _ = writeln!(
            s,
            "## Verification with the full solver\n\nNot run for this report (the values above are the surrogate's, fitted to solver runs with the stated band). Run `softfuse report ... --verify` to add it.\n"
        );
    }

    let _ = writeln!(s, "## Figures\n");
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
    for line in left_out(ev) {
        let _ = writeln!(s, "- {line}");
    }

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

#[cfg(test)]
mod tests {
    use super::*;
    use softfuse_design::query::{InputText, evaluate, parse_inputs};
    use softfuse_design::report_view::{Item, report_view};
    use softfuse_design::sampling::SampleSpec;

    /// The text and the Markdown render one content: every value, table cell and
    /// sentence of the report's view appears in both.
    #[test]
    fn the_text_and_the_markdown_say_the_same_things() {
        let text = InputText {
            preset: Some("pnas-small"),
            flux: Some("24mL/min"),
            tolerances: vec!["gap=normal:2um", "modulus=10%"],
            ..Default::default()
        };
        let (mut q, errors) = parse_inputs(&text);
        assert!(errors.is_empty(), "{errors:?}");
        q.samples = Some(SampleSpec {
            samples: 500,
            seed: 1,
        });
        let ev = evaluate(&q, softfuse_design::surrogate::Surrogates::embedded()).unwrap();
        let sys = UnitSystem::Engineering;
        let plain = crate::design_text::text(&ev.report, sys, "softfuse qc");
        let md = markdown(&ev, &[], sys);
        let mut seen = 0;
        for section in report_view(&ev.report, sys) {
            let mut pieces: Vec<String> = Vec::new();
            for item in section.items {
                match item {
                    Item::Value { label, value, .. } => pieces.extend([label, value]),
                    Item::Table { rows, .. } => pieces.extend(rows.into_iter().flatten()),
                    Item::Sentence { text, .. } => pieces.push(text),
                }
            }
            for p in pieces {
                assert!(plain.contains(&p), "`{p}` not in the text:\n{plain}");
                assert!(md.contains(&p), "`{p}` not in the Markdown:\n{md}");
                seen += 1;
            }
        }
        // The design, cutoff, operating point, both tolerance parts, warnings and notes.
        assert!(seen > 40, "{seen}");
        assert!(md.contains("## Tolerances sampled (500 designs"));
    }
}
