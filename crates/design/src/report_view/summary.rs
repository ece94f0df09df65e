//! The report in a few short lines for a narrow panel (the TUI's results): the same
//! numbers as the full view, fewer words.

use super::Tone;
use crate::report::DesignReport;
use crate::units::{self, Kind, UnitSystem};

/// Which part of the design a summary line is about (a front end may style a part, or
/// put its own newer result in place of one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Sizing,
    Cutoff,
    Constant,
    Operating,
    Tolerance,
    Warning,
}

/// One line of the summary: its part and its pieces, each with a tone (a headline value
/// among plain text).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryLine {
    pub part: Part,
    pub pieces: Vec<(String, Tone)>,
}

fn summary_line(part: Part, pieces: Vec<(String, Tone)>) -> SummaryLine {
    SummaryLine { part, pieces }
}

fn plain_line(part: Part, text: String) -> SummaryLine {
    summary_line(part, vec![(text, Tone::Plain)])
}

/// The report in a few short lines for a narrow panel (the TUI's results): the solved
/// input, `Q_c` with its band, `A`, `C(A)` and `Q_c*`, the operating point, the tolerance
/// band with its inputs and the rated and guaranteed-choke fluxes, the warnings. The same
/// numbers as [`report_view`], fewer words.
pub fn summary(r: &DesignReport, sys: UnitSystem) -> Vec<SummaryLine> {
    let f = |k: Kind, v: f64| units::format(k, v, sys);
    let mut out = Vec::new();
    if let Some(z) = &r.solved_for {
        let p = z.parameter;
        out.push(summary_line(
            Part::Sizing,
            vec![
                (format!("{} {} = ", p.name(), p.symbol()), Tone::Plain),
                (f(p.kind(), z.value), Tone::Key),
                (
                    format!("  for Q_c = {}", f(Kind::Flux, z.target_flux.value)),
                    Tone::Plain,
                ),
            ],
        ));
        for alt in &z.alternatives {
            out.push(plain_line(
                Part::Sizing,
                format!("  also {} = {}", p.name(), f(p.kind(), *alt)),
            ));
        }
    }
    let q = r.critical_flux.value;
    let (shown, unit) = units::display(Kind::Flux, q, sys);
    out.push(summary_line(
        Part::Cutoff,
        vec![
            ("cutoff Q_c = ".into(), Tone::Plain),
            (
                format!("{} {unit}", units::significant(shown, 5)),
                Tone::Key,
            ),
            (
                format!(
                    " ± {} {unit}",
                    units::sci(r.critical_flux_error.value * shown / q, 1)
                ),
                Tone::Plain,
            ),
        ],
    ));
    let c = &r.critical_constant;
    out.push(plain_line(
        Part::Constant,
        format!(
            "A = {}   C(A) = {} ± {:.1e}   Q_c* = {}",
            units::significant(r.aspect_ratio, 5),
            units::significant(c.value, 6),
            c.error,
            f(Kind::Flux, r.flux_scale.value)
        ),
    ));
    if let Some(o) = &r.operating_point {
        let state = match (&o.min_gap, &o.choke_time, &o.choke_time_error) {
            (Some(g), _, _) if r.inlet_offset.offset_ratio > 0.0 => {
                format!("min gap {} (the centred cell's)", f(Kind::Length, g.value))
            }
            (Some(g), _, _) => format!("min gap {}", f(Kind::Length, g.value)),
            _ if o.throttles => match &o.trip {
                Some(t) => format!(
                    "TRIPS: throttled, min gap {}, p_in {} ({}x)",
                    f(Kind::Length, t.min_gap.value),
                    f(Kind::Pressure, t.inlet_pressure.value),
                    units::significant(t.pressure_ratio, 3)
                ),
                None => "TRIPS to a throttled state (F6: its time run)".to_string(),
            },
            (None, Some(t), Some(e)) => format!(
                "CHOKES in {} ± {} (surrogate)",
                f(Kind::Time, t.value),
                f(Kind::Time, e.value)
            ),
            _ => "CHOKES".to_string(),
        };
        out.push(plain_line(
            Part::Operating,
            format!(
                "at Q = {}: Q/Q_c = {:.3}, {state}",
                f(Kind::Flux, o.flux.value),
                o.flux_ratio
            ),
        ));
    }
    if let Some(t) = &r.tolerance {
        out.push(plain_line(
            Part::Tolerance,
            format!(
                "tol: Q_c {}",
                units::format_range(
                    Kind::Flux,
                    t.critical_flux_min.value,
                    t.critical_flux_max.value,
                    sys
                )
            ),
        ));
        // Every tolerance that went into the band, material ranges included.
        for e in &t.tolerances {
            out.push(plain_line(
                Part::Tolerance,
                format!(
                    "  {} {} ({})",
                    e.parameter.name(),
                    units::format_range(e.parameter.kind(), e.low, e.high, sys),
                    e.source
                ),
            ));
        }
        out.push(plain_line(
            Part::Tolerance,
            format!(
                "  rated {}  guaranteed choke {}",
                f(Kind::Flux, t.rated_flux.value),
                f(Kind::Flux, t.guaranteed_choke_flux.value)
            ),
        ));
    }
    for w in &r.warnings {
        out.push(summary_line(
            Part::Warning,
            vec![(format!("! {}", w.message), Tone::Warning)],
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::query::{InputText, evaluate, parse_inputs};
    use crate::report_view::{Item, report_view};

    fn report(flux: &str, tol: &str) -> DesignReport {
        let (q, errors) = parse_inputs(&InputText {
            preset: Some("pnas-small"),
            flux: Some(flux),
            tolerances: vec![tol],
            ..Default::default()
        });
        assert!(errors.is_empty(), "{errors:?}");
        evaluate(&q, crate::surrogate::Surrogates::embedded())
            .unwrap()
            .report
    }

    /// The summary is the full view's numbers in fewer words: the same cutoff, operating
    /// point and tolerance band, in the view's order, with every toleranced input.
    #[test]
    fn the_summary_says_what_the_full_view_says() {
        let sys = UnitSystem::Engineering;
        let r = report("40mL/min", "gap=5um");
        let lines = summary(&r, sys);
        let text = |l: &SummaryLine| l.pieces.iter().map(|p| p.0.as_str()).collect::<String>();
        let parts: Vec<Part> = lines.iter().map(|l| l.part).collect();
        let mut order = parts.clone();
        order.dedup();
        assert_eq!(
            order[..4],
            [
                Part::Cutoff,
                Part::Constant,
                Part::Operating,
                Part::Tolerance
            ]
        );
        let all: Vec<String> = lines.iter().map(text).collect();
        let o = r.operating_point.as_ref().unwrap();
        let t = o.choke_time.as_ref().unwrap();
        assert!(
            all.iter()
                .any(|l| l.contains("CHOKES in")
                    && l.contains(&units::format(Kind::Time, t.value, sys))),
            "{all:?}"
        );
        let view = report_view(&r, sys);
        let band = view
            .iter()
            .find(|s| s.title.starts_with("tolerances ("))
            .unwrap();
        let Item::Table { rows, .. } = &band.items[0] else {
            panic!("the band's table")
        };
        for row in rows {
            assert!(
                all.iter().any(|l| l.contains(&row[1])),
                "{} not in {all:?}",
                row[1]
            );
        }
        let tol = r.tolerance.as_ref().unwrap();
        let rated = units::format(Kind::Flux, tol.rated_flux.value, sys);
        assert!(all.iter().any(|l| l.contains(&rated)), "{all:?}");
        assert!(
            view.iter()
                .flat_map(|s| &s.items)
                .any(|i| matches!(i, Item::Value { value, .. } if value == &rated))
        );
    }
}
