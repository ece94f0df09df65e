//! A design report as text in chosen units: what `qc`, `size` and `verify` print. Renders
//! softfuse-design's report view (the same content `report.md` renders as Markdown):
//! each section under its title, labelled values aligned, tables in columns, sentences
//! marked by tone. Presentation of computed results only.

use softfuse_design::DesignReport;
use softfuse_design::report_view::{Item, Section, Tone, report_view};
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

/// `rows` of cells as lines in columns two spaces apart, each column as wide as its
/// widest cell; numbers read best aligned to the right (`right`), words to the left.
pub fn columns(rows: &[Vec<String>], right: bool) -> Vec<String> {
    let count = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..count)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|t| t.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    rows.iter()
        .map(|r| {
            r.iter()
                .zip(&widths)
                .map(|(t, w)| {
                    if right {
                        format!("{t:>w$}")
                    } else {
                        format!("{t:<w$}")
                    }
                })
                .collect::<Vec<_>>()
                .join("  ")
        })
        .collect()
}

/// The widest label a section aligns its values to (longer labels keep one space).
const LABEL_WIDTH: usize = 28;

/// One section as text.
fn section_text(s: &mut String, section: &Section) {
    let _ = writeln!(s, "{}:", section.title);
    let width = section
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Value { label, .. } if label.len() <= LABEL_WIDTH => Some(label.len()),
            _ => None,
        })
        .max()
        .unwrap_or(0);
    for item in &section.items {
        match item {
            Item::Value { label, value, .. } => {
                let _ = writeln!(s, "  {label:<width$}  {value}");
            }
            Item::Table { header, rows } => {
                let cells = std::iter::once(header.iter().map(|h| h.to_string()).collect())
                    .chain(rows.iter().cloned())
                    .collect::<Vec<Vec<String>>>();
                for line in columns(&cells, false) {
                    let _ = writeln!(s, "  {}", line.trim_end());
                }
            }
            Item::Sentence { text, tone } => {
                let mark = match tone {
                    Tone::Warning => "! ",
                    Tone::Plain => "- ",
                    Tone::Key | Tone::Good | Tone::Bad => "",
                };
                let _ = writeln!(s, "  {mark}{text}");
            }
        }
    }
}

/// The human-readable report under `title`: every section of the report's view that has
/// something to say.
pub fn text(r: &DesignReport, sys: UnitSystem, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{title}");
    for section in report_view(r, sys) {
        if !section.items.is_empty() {
            section_text(&mut s, &section);
        }
    }
    s
}
