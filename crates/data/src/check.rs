//! The check of one file of `data/` by its name: a table parsed with its row schema
//! (errors name file, line and column), the material file with its entry rules, and a
//! table's metadata against its table (the provenance present; the documented columns
//! exactly the header's, the stated row count the file's). The build script runs it on
//! every file, and refuses a file it has no check for.

use crate::table::{self, Provenance};
use serde_json::{Map, Value};

/// Checks `data/<name>` (`text`) against its schema; `others` finds another file of
/// `data/` by name (what a metadata file documents).
pub fn check(
    name: &str,
    text: &str,
    others: &dyn Fn(&str) -> Option<String>,
) -> Result<(), String> {
    let file = format!("data/{name}");
    let e = |e: table::TableError| e.to_string();
    match name {
        "critical_constant.csv" => table::parse_critical(&file, text).map(drop).map_err(e),
        "branches.csv" => table::parse_branches(&file, text).map(drop).map_err(e),
        "compressibility.csv" => rows::<table::ShiftRow>(&file, text),
        "critical_compressibility.csv" => rows::<table::CuspRow>(&file, text),
        "choke_time.csv" => rows::<table::ChokeRow>(&file, text),
        "offcentre.csv" => rows::<table::OffCentreRow>(&file, text),
        "channel_constant.csv" => rows::<table::ChannelRow>(&file, text),
        "trip.csv" => rows::<table::TripRow>(&file, text),
        "trip_reset.csv" => rows::<table::ResetRow>(&file, text),
        "trip_law.csv" => rows::<table::LawRow>(&file, text),
        "materials.json" => crate::materials::parse_materials(text).map(drop),
        _ if name.ends_with(".meta.json") => meta(&file, name, text, others),
        _ => Err(format!(
            "{file}: no schema knows this file (add it to softfuse-data's files and check)"
        )),
    }
}

fn rows<T: table::TableRow>(file: &str, text: &str) -> Result<(), String> {
    table::read::<T>(file, text)
        .map(drop)
        .map_err(|e| e.to_string())
}

/// A metadata file: JSON, with the run's provenance (at the top or under `provenance`),
/// and every section that names its `file` (the top level names `<stem>.csv`)
/// documenting exactly that file's columns and, where it states one, its row count.
fn meta(
    file: &str,
    name: &str,
    text: &str,
    others: &dyn Fn(&str) -> Option<String>,
) -> Result<(), String> {
    let doc: Map<String, Value> =
        serde_json::from_str(text).map_err(|e| format!("{file}: not a JSON object: {e}"))?;
    let provenance = doc
        .get("provenance")
        .cloned()
        .unwrap_or(Value::Object(doc.clone()));
    serde_json::from_value::<Provenance>(provenance)
        .map_err(|e| format!("{file}: the provenance is incomplete: {e}"))?;
    let stem = name.trim_end_matches(".meta.json");
    let mut sections = vec![(format!("{stem}.csv"), &doc)];
    for v in doc.values() {
        if let Value::Object(m) = v
            && let Some(Value::String(f)) = m.get("file")
        {
            sections.push((f.clone(), m));
        }
    }
    if let Some(Value::String(f)) = doc.get("file") {
        sections[0].0 = f.clone();
    }
    for (documented, section) in sections {
        let Some(columns) = section.get("columns") else {
            continue;
        };
        let Value::Object(columns) = columns else {
            return Err(format!(
                "{file}: `columns` of {documented} is not an object"
            ));
        };
        let table = others(&documented)
            .ok_or_else(|| format!("{file}: documents data/{documented}, which does not exist"))?;
        let header: Vec<&str> = table.lines().next().unwrap_or("").split(',').collect();
        let mut listed: Vec<&str> = columns.keys().map(String::as_str).collect();
        let mut found = header.clone();
        listed.sort_unstable();
        found.sort_unstable();
        if listed != found {
            return Err(format!(
                "{file}: documents the columns {listed:?} of data/{documented}, whose header has {found:?}"
            ));
        }
        if let Some(rows) = section.get("rows").and_then(Value::as_u64) {
            let lines = table
                .lines()
                .skip(1)
                .filter(|l| !l.trim().is_empty())
                .count();
            if lines as u64 != rows {
                return Err(format!(
                    "{file}: states {rows} rows of data/{documented}, which has {lines}"
                ));
            }
        }
    }
    Ok(())
}
