// The solver's tables as data: one schema per file, a row struct with serde derives, read
// and written with the csv crate. `softfuse-table` writes the files with [`write`]; the
// surrogate's build script (which fails the build on a bad table) and the library (which
// loads them at run time) read them with [`read`] and the `parse_*` functions, so writer
// and readers share one definition of every column and reject exactly the same files.
//
// A row's `Serialize` is the file's format: each number is written with the digits the
// table has always carried (`serialize_with`), so regenerating a table from the same
// solver gives the same bytes.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

mod rows;
#[cfg(test)]
mod tests;

use rows::FLAG;
pub use rows::{
    BranchRow, ChannelRow, ChokeRow, CriticalRow, CuspRow, LawRow, OffCentreRow, ResetRow,
    ShiftRow, TripRow,
};
// The build script compiles this module too, without a use for the ports.
#[allow(unused_imports)]
pub use rows::TRIP_PORTS;

/// Why a table was rejected. Every message names the file, and where it applies the
/// line (1-based, the header is line 1) and the column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    #[error("{file}: the table is empty (no header line)")]
    Empty { file: String },
    #[error("{file}: missing column `{column}` in the header")]
    MissingColumn { file: String, column: &'static str },
    #[error(
        "{file}, line {line}: {found} fields where the header has {expected} (truncated or malformed row)"
    )]
    FieldCount {
        file: String,
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("{file}, line {line}, column `{column}`: `{given}` is not {accepted}")]
    BadValue {
        file: String,
        line: usize,
        column: String,
        given: String,
        accepted: &'static str,
    },
    #[error("{file}: {rows} data rows, at least {needed} are needed")]
    TooFewRows {
        file: String,
        rows: usize,
        needed: usize,
    },
    #[error(
        "{file}, line {line}: aspect {aspect} is not above the previous row's (rows must be sorted by A, each A once)"
    )]
    Unsorted {
        file: String,
        line: usize,
        aspect: f64,
    },
    #[error("{file}: {reason}")]
    Malformed { file: String, reason: String },
}

/// A column of a table: its header name and what it holds.
pub type Column = (&'static str, &'static str);

/// The header names of a schema, in file order.
pub fn column_names<T: TableRow>() -> impl Iterator<Item = &'static str> {
    T::COLUMNS.iter().map(|(name, _)| *name)
}

/// A schema's columns as a JSON-style map, name to meaning, in file order (for metadata).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnDocs(pub &'static [Column]);

impl Serialize for ColumnDocs {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, meaning) in self.0 {
            map.serialize_entry(name, meaning)?;
        }
        map.end()
    }
}

/// A table file's schema: its rows, its columns and what each column accepts.
pub trait TableRow: Serialize + DeserializeOwned {
    /// The columns in file order, each with what it holds: the struct's fields (a test
    /// checks they agree). The tables' metadata quotes the meanings.
    const COLUMNS: &'static [Column];
    /// What `column` accepts, as a message says it.
    fn accepted(column: &str) -> &'static str;
    /// The first column whose value is outside what it accepts.
    fn invalid_column(&self) -> Option<&'static str>;
}

/// The 1-based line a csv position names (0 when csv does not know it).
fn line_of(position: Option<&csv::Position>) -> usize {
    position.map_or(0, |p| usize::try_from(p.line()).unwrap_or(usize::MAX))
}

/// Reads every row of a table, checking the header, the field counts and every value.
pub fn read<T: TableRow>(file: &str, text: &str) -> Result<Vec<T>, TableError> {
    let malformed = |e: csv::Error| TableError::Malformed {
        file: file.to_string(),
        reason: e.to_string(),
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = reader.headers().map_err(malformed)?.clone();
    if headers.iter().all(str::is_empty) {
        return Err(TableError::Empty {
            file: file.to_string(),
        });
    }
    if let Some(column) = column_names::<T>().find(|c| !headers.iter().any(|h| h == *c)) {
        return Err(TableError::MissingColumn {
            file: file.to_string(),
            column,
        });
    }
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| match e.kind() {
            csv::ErrorKind::UnequalLengths {
                pos,
                expected_len,
                len,
            } => TableError::FieldCount {
                file: file.to_string(),
                line: line_of(pos.as_ref()),
                expected: usize::try_from(*expected_len).unwrap_or(usize::MAX),
                found: usize::try_from(*len).unwrap_or(usize::MAX),
            },
            _ => malformed(e),
        })?;
        let line = line_of(record.position());
        let bad = |index: Option<usize>, column: Option<&str>| {
            let index = index.or_else(|| column.and_then(|c| headers.iter().position(|h| h == c)));
            let column = index
                .and_then(|i| headers.get(i))
                .unwrap_or("?")
                .to_string();
            TableError::BadValue {
                file: file.to_string(),
                line,
                given: index.and_then(|i| record.get(i)).unwrap_or("").to_string(),
                accepted: T::accepted(&column),
                column,
            }
        };
        let row: T = record
            .deserialize(Some(&headers))
            .map_err(|e| match e.kind() {
                csv::ErrorKind::Deserialize { err, .. } => {
                    // csv names the field of a value it could not parse; a refusal by a
                    // field's own deserializer (the 0/1 flags) carries no field, so the
                    // flag column holding something else is the one.
                    let index = err
                        .field()
                        .and_then(|f| usize::try_from(f).ok())
                        .or_else(|| {
                            headers.iter().zip(record.iter()).position(|(h, v)| {
                                T::accepted(h) == FLAG && !matches!(v, "0" | "1")
                            })
                        });
                    bad(index, None)
                }
                _ => malformed(e),
            })?;
        if let Some(column) = row.invalid_column() {
            return Err(bad(None, Some(column)));
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Writes rows as the table file (header first, one line per row, `\n` line ends).
pub fn write<T: TableRow>(rows: &[T]) -> Result<String, TableError> {
    let failed = |e: &dyn std::fmt::Display| TableError::Malformed {
        file: "(writing)".into(),
        reason: e.to_string(),
    };
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    writer
        .write_record(column_names::<T>())
        .map_err(|e| failed(&e))?;
    for row in rows {
        writer.serialize(row).map_err(|e| failed(&e))?;
    }
    let bytes = writer.into_inner().map_err(|e| failed(&e))?;
    String::from_utf8(bytes).map_err(|e| failed(&e))
}

/// Rows a table needs before anything is fitted to it.
const MIN_ROWS: usize = 8;

fn enough_rows<T>(file: &str, rows: Vec<T>) -> Result<Vec<T>, TableError> {
    if rows.len() < MIN_ROWS {
        return Err(TableError::TooFewRows {
            file: file.to_string(),
            rows: rows.len(),
            needed: MIN_ROWS,
        });
    }
    Ok(rows)
}

/// Parses and validates `critical_constant.csv` (rows sorted by A, at least 8 of them).
pub fn parse_critical(file: &str, text: &str) -> Result<Vec<CriticalRow>, TableError> {
    let rows: Vec<CriticalRow> = read(file, text)?;
    // Data lines are numbered from 2 (after the header); the csv reader skips no line in
    // the files `write` produces.
    for (k, pair) in rows.windows(2).enumerate() {
        if pair[1].aspect <= pair[0].aspect {
            return Err(TableError::Unsorted {
                file: file.to_string(),
                line: k + 3,
                aspect: pair[1].aspect,
            });
        }
    }
    enough_rows(file, rows)
}

/// Parses and validates `branches.csv`.
pub fn parse_branches(file: &str, text: &str) -> Result<Vec<BranchRow>, TableError> {
    enough_rows(file, read(file, text)?)
}

/// The provenance every generated table's metadata carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The command line that regenerates the files.
    pub command: String,
    /// `softfuse_solver::SOLVER_VERSION` of the run.
    pub solver_version: String,
    /// The source commit (`-dirty` when the checkout had changes), if known.
    pub git_commit: Option<String>,
    /// When the run ended, ISO 8601 UTC.
    pub date_utc: String,
    /// Wall time of the run.
    pub run_time_s: f64,
    /// Peak resident memory of the run's process (bytes; Linux's `VmHWM`), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_rss_bytes: Option<u64>,
    /// Worker threads.
    pub threads: usize,
    /// The table mesh (the reference mesh of the error-bar rule).
    pub mesh: String,
    /// The error mesh (the requested one, one halving coarser).
    pub error_mesh: String,
}
