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

const POSITIVE: &str = "a positive finite number";
const NON_NEGATIVE: &str = "a finite number >= 0";
const FINITE: &str = "a finite number";
const OPTIONAL: &str = "a finite number or empty";
const UNIT: &str = "a number in (0, 1)";
const ASPECT: &str = "a positive number or `inf`";
const FLAG: &str = "0 or 1";

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}
fn unit_interval(v: f64) -> bool {
    v > 0.0 && v < 1.0
}
fn aspect_ok(v: f64) -> bool {
    v > 0.0 && !v.is_nan()
}
fn optional_ok(v: Option<f64>) -> bool {
    v.is_none_or(f64::is_finite)
}

/// The first failing `(column, ok)` pair.
fn first_invalid(checks: &[(&'static str, bool)]) -> Option<&'static str> {
    checks.iter().find(|(_, ok)| !ok).map(|(c, _)| *c)
}

/// How the numbers are written: fixed or scientific with a set number of digits.
mod digits {
    use serde::{Deserialize, Deserializer, Serializer};

    /// `A`: as typed (`0.5`, `8.57`, `200`), `inf` for the 2D limit.
    pub(super) fn aspect<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_infinite() {
            s.serialize_str("inf")
        } else {
            s.collect_str(v)
        }
    }
    /// `N` digits after the point.
    pub(super) fn fixed<const N: usize, S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:.N$}"))
    }
    /// Scientific, `N` digits after the point.
    pub(super) fn sci<const N: usize, S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:.N$e}"))
    }
    /// Scientific, the shortest exact form (`1e-6`, `0e0`).
    pub(super) fn shortest_sci<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:e}"))
    }
    pub(super) fn optional_fixed<const N: usize, S: Serializer>(
        v: &Option<f64>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => fixed::<N, S>(v, s),
            None => s.serialize_none(),
        }
    }
    pub(super) fn optional_sci<const N: usize, S: Serializer>(
        v: &Option<f64>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => sci::<N, S>(v, s),
            None => s.serialize_none(),
        }
    }
    /// A flag as `0` or `1`.
    pub(super) fn flag<S: Serializer>(v: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*v))
    }
    pub(super) fn read_flag<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        match u8::deserialize(d)? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(serde::de::Error::custom("not 0 or 1")),
        }
    }
}

/// One row of `critical_constant.csv`: the fold at one aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalRow {
    /// Slab aspect ratio `A = R_o/d` (infinite for the 2D boundary layer).
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// Critical constant `C(A) = F_c/A` on the table (reference) mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Error estimate of `c_crit`: `|C_h - C_h/2|` (the solver's one error-bar rule).
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub c_err: f64,
    /// Critical FSI parameter `F_c`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub f_crit: f64,
    /// Bulge height at the fold `beta_c` (units of b).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub beta_crit: f64,
    /// Boundary-layer width at the fold `L_BL` (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
    /// `w(0)/F_c` at the fold (cell only).
    #[serde(serialize_with = "digits::optional_sci::<10, _>")]
    pub w0_over_f: Option<f64>,
    /// `C(A)` on the error (requested) mesh: what `softfuse fold --aspect A` prints.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_default: f64,
}

impl TableRow for CriticalRow {
    const COLUMNS: &'static [Column] = &[
        (
            "aspect",
            "slab aspect ratio A = R_o/d (inf: 2D rim boundary layer)",
        ),
        (
            "c_crit",
            "critical constant C(A) = F_c/A (Lambda_c for inf) on the table mesh",
        ),
        (
            "c_err",
            "error estimate of c_crit: |C_h - C_h/2|, the table mesh against the error mesh",
        ),
        (
            "f_crit",
            "critical FSI parameter F_c = 12 mu Q_c d/(2 pi G b^4)",
        ),
        ("beta_crit", "bulge height at the fold (units of b)"),
        (
            "l_bl",
            "boundary-layer width A - r_bulge at the fold (slab depths)",
        ),
        (
            "w0_over_f",
            "central deflection per unit F at the fold, w(0)/F_c (empty for inf)",
        ),
        (
            "c_default",
            "critical constant on the error mesh (what `softfuse fold --aspect A` prints)",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "c_err" => NON_NEGATIVE,
            "beta_crit" => UNIT,
            "w0_over_f" => OPTIONAL,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", aspect_ok(self.aspect)),
            ("c_crit", positive(self.c_crit)),
            ("c_err", non_negative(self.c_err)),
            ("f_crit", positive(self.f_crit)),
            ("beta_crit", unit_interval(self.beta_crit)),
            ("l_bl", positive(self.l_bl)),
            ("w0_over_f", optional_ok(self.w0_over_f)),
            ("c_default", positive(self.c_default)),
        ])
    }
}

/// One point of a steady branch in `branches.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchRow {
    /// `A` (infinite for the boundary layer).
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `C(A)` of the branch's own fold, on the branch's mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// FSI parameter `F` (`Lambda` for the boundary layer).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub flux: f64,
    /// Rim flux `Lambda = F/A = Q/Q_c*`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub rim_flux: f64,
    /// `Q/Q_c = Lambda/C(A)`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub flux_ratio: f64,
    /// Bulge height `beta = -min w` (units of b).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub bulge_height: f64,
    /// Narrowest gap `1 - beta` (units of b).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub min_gap: f64,
    /// Central deflection `w(0)` (units of b; cell only).
    #[serde(serialize_with = "digits::optional_fixed::<10, _>")]
    pub w0: Option<f64>,
    /// Boundary-layer width `A - r_bulge` (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
    /// On the stable (lower) branch, up to and including the fold.
    #[serde(
        serialize_with = "digits::flag",
        deserialize_with = "digits::read_flag"
    )]
    pub stable: bool,
}

impl TableRow for BranchRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A (inf: boundary layer)"),
        ("c_crit", "C(A) of this branch's fold on the same mesh"),
        ("flux", "FSI parameter F (Lambda for inf)"),
        ("rim_flux", "Lambda = F/A = Q/Q_c*"),
        ("flux_ratio", "Lambda/C(A) = Q/Q_c"),
        ("bulge_height", "beta = -min w (units of b)"),
        ("min_gap", "1 - beta (units of b)"),
        ("w0", "central deflection w(0) (units of b; empty for inf)"),
        ("l_bl", "A - r_bulge (slab depths)"),
        (
            "stable",
            "1 up to and including the fold (the lower, stable branch; the fold row has flux_ratio 1), 0 beyond it",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "bulge_height" | "min_gap" => UNIT,
            "w0" => OPTIONAL,
            "stable" => FLAG,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", aspect_ok(self.aspect)),
            ("c_crit", positive(self.c_crit)),
            ("flux", positive(self.flux)),
            ("rim_flux", positive(self.rim_flux)),
            ("flux_ratio", positive(self.flux_ratio)),
            ("bulge_height", unit_interval(self.bulge_height)),
            ("min_gap", unit_interval(self.min_gap)),
            ("w0", optional_ok(self.w0)),
            ("l_bl", positive(self.l_bl)),
        ])
    }
}

/// One row of `compressibility.csv`: the shift of the fold at one `(A, kappa)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShiftRow {
    /// `A = R_o/d`.
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// Slab compressibility `kappa = G/K`.
    #[serde(serialize_with = "digits::shortest_sci")]
    pub kappa: f64,
    /// `delta = C(A, kappa)/C(A, 0) - 1`, both on the table mesh.
    #[serde(serialize_with = "digits::sci::<9, _>")]
    pub delta: f64,
    /// `|delta(table mesh) - delta(error mesh)|`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub delta_err: f64,
    /// `C(A, kappa)` on the table mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Bulge height at the fold (units of b).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub beta_crit: f64,
    /// `A - r_bulge` at the fold (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
}

impl TableRow for ShiftRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d"),
        ("kappa", "G/K"),
        ("delta", "C(A, kappa)/C(A, 0) - 1, both on the table mesh"),
        ("delta_err", "|delta(table mesh) - delta(error mesh)|"),
        ("c_crit", "C(A, kappa) on the table mesh"),
        ("beta_crit", "bulge height at the fold (units of b)"),
        ("l_bl", "A - r_bulge at the fold (slab depths)"),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => POSITIVE,
            "kappa" | "delta_err" => NON_NEGATIVE,
            "delta" => FINITE,
            "beta_crit" => UNIT,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa", non_negative(self.kappa)),
            ("delta", self.delta.is_finite()),
            ("delta_err", non_negative(self.delta_err)),
            ("c_crit", positive(self.c_crit)),
            ("beta_crit", unit_interval(self.beta_crit)),
            ("l_bl", positive(self.l_bl)),
        ])
    }
}

/// One row of `critical_compressibility.csv`: where the fold disappears at one A.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CuspRow {
    /// `A = R_o/d`.
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `kappa*(A)`: the compressibility at which the fold disappears in a cusp.
    #[serde(serialize_with = "digits::sci::<7, _>")]
    pub kappa_star: f64,
    /// `|kappa*(table mesh) - kappa*(error mesh)|`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub kappa_star_err: f64,
    /// Bulge height at the cusp (units of b).
    #[serde(serialize_with = "digits::fixed::<6, _>")]
    pub beta_cusp: f64,
    /// Rim flux `F/A` at the cusp.
    #[serde(serialize_with = "digits::fixed::<7, _>")]
    pub lambda_cusp: f64,
}

impl TableRow for CuspRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d"),
        (
            "kappa_star",
            "compressibility at which the fold (cutoff) disappears in a cusp",
        ),
        (
            "kappa_star_err",
            "|kappa*(table mesh) - kappa*(error mesh)|",
        ),
        ("beta_cusp", "bulge height at the cusp (units of b)"),
        ("lambda_cusp", "rim flux F/A at the cusp"),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "kappa_star_err" => NON_NEGATIVE,
            "beta_cusp" => UNIT,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa_star", positive(self.kappa_star)),
            ("kappa_star_err", non_negative(self.kappa_star_err)),
            ("beta_cusp", unit_interval(self.beta_cusp)),
            ("lambda_cusp", positive(self.lambda_cusp)),
        ])
    }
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
    /// Worker threads.
    pub threads: usize,
    /// The table mesh (the reference mesh of the error-bar rule).
    pub mesh: String,
    /// The error mesh (the requested one, one halving coarser).
    pub error_mesh: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f,c_default\n";

    fn table(rows: &[&str]) -> String {
        let mut s = HEADER.to_string();
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    fn good_rows() -> Vec<String> {
        (1..=9)
            .map(|k| format!("{k},1.5,1e-4,{},0.66,0.17,0.1,1.5001", 1.5 * k as f64))
            .chain(std::iter::once(
                "inf,1.4,1e-4,1.4,0.66,0.17,,1.4001".to_string(),
            ))
            .collect()
    }

    #[test]
    fn accepts_a_well_formed_table() {
        let rows = good_rows();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let t = parse_critical("t.csv", &table(&refs)).expect("valid");
        assert_eq!(t.len(), 10);
        assert!(t[9].aspect.is_infinite());
        assert_eq!(t[9].w0_over_f, None);
    }

    #[test]
    fn names_file_line_and_column_of_a_nan_and_of_text() {
        let mut rows = good_rows();
        rows[3] = "4,NaN,1e-4,6,0.66,0.17,0.1,1.5".into();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv, line 5, column `c_crit`: `NaN` is not a positive finite number"
        );
        rows[3] = "4,1.5,1e-4,6,big,0.17,0.1,1.5".into();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv, line 5, column `beta_crit`: `big` is not a number in (0, 1)"
        );
    }

    #[test]
    fn rejects_truncated_rows_missing_columns_and_disorder() {
        let mut rows = good_rows();
        rows[2] = "3,1.5,1e-4".into();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
        assert!(
            matches!(
                e,
                TableError::FieldCount {
                    line: 4,
                    found: 3,
                    expected: 8,
                    ..
                }
            ),
            "{e}"
        );

        let e = parse_critical("t.csv", "aspect,c_crit\n1,2\n").unwrap_err();
        assert!(
            matches!(
                e,
                TableError::MissingColumn {
                    column: "c_err",
                    ..
                }
            ),
            "{e}"
        );

        let mut rows = good_rows();
        rows.swap(1, 2);
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
        assert!(matches!(e, TableError::Unsorted { line: 4, .. }), "{e}");

        let e = parse_critical("t.csv", "").unwrap_err();
        assert!(matches!(e, TableError::Empty { .. }), "{e}");
        let e = parse_critical("t.csv", &table(&["1,1.5,1e-4,1.5,0.66,0.17,0.1,1.5"])).unwrap_err();
        assert!(matches!(e, TableError::TooFewRows { rows: 1, .. }), "{e}");
    }

    #[test]
    fn a_branch_flag_other_than_0_or_1_is_refused() {
        let mut text = column_names::<BranchRow>().collect::<Vec<_>>().join(",");
        text.push_str("\n2,4.2,8.4,4.2,1.0,0.66,0.34,0.5,0.1,2\n");
        let e = read::<BranchRow>("b.csv", &text).unwrap_err();
        assert_eq!(
            e.to_string(),
            "b.csv, line 2, column `stable`: `2` is not 0 or 1"
        );
    }

    /// The declared columns are the struct's fields: a row written with serde's own
    /// header has the header `write` puts first.
    fn serde_header<T: TableRow>(row: &T) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(row).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        text.lines().next().unwrap().to_string()
    }

    #[test]
    fn every_schema_writes_what_it_reads() {
        let critical = CriticalRow {
            aspect: 8.57,
            c_crit: 1.4356960123,
            c_err: 5.9e-5,
            f_crit: 12.3039148254,
            beta_crit: 0.66,
            l_bl: 0.17,
            w0_over_f: None,
            c_default: 1.43575,
        };
        assert_eq!(
            serde_header(&critical),
            column_names::<CriticalRow>().collect::<Vec<_>>().join(",")
        );
        let text = write(&[critical]).unwrap();
        assert_eq!(
            text,
            "aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f,c_default\n8.57,1.4356960123,5.900e-5,12.3039148254,0.66000000,0.17000000,,1.4357500000\n"
        );
        assert_eq!(read::<CriticalRow>("t", &text).unwrap(), vec![critical]);

        let branch = BranchRow {
            aspect: f64::INFINITY,
            c_crit: 1.2,
            flux: 0.6,
            rim_flux: 0.6,
            flux_ratio: 0.5,
            bulge_height: 0.25,
            min_gap: 0.75,
            w0: Some(0.125),
            l_bl: 0.5,
            stable: true,
        };
        assert_eq!(
            serde_header(&branch),
            column_names::<BranchRow>().collect::<Vec<_>>().join(",")
        );
        let text = write(&[branch]).unwrap();
        assert!(text.ends_with("\ninf,1.2000000000,0.6000000000,0.6000000000,0.5000000000,0.2500000000,0.7500000000,0.1250000000,0.50000000,1\n"), "{text}");
        assert_eq!(read::<BranchRow>("t", &text).unwrap(), vec![branch]);

        let shift = ShiftRow {
            aspect: 1.0,
            kappa: 1e-6,
            delta: 1.25e-4,
            delta_err: 5.5e-7,
            c_crit: 13.9,
            beta_crit: 0.67,
            l_bl: 0.0575,
        };
        assert_eq!(
            serde_header(&shift),
            column_names::<ShiftRow>().collect::<Vec<_>>().join(",")
        );
        let text = write(&[shift]).unwrap();
        assert!(
            text.ends_with(
                "\n1,1e-6,1.250000000e-4,5.500e-7,13.9000000000,0.67000000,0.05750000\n"
            ),
            "{text}"
        );
        assert_eq!(read::<ShiftRow>("t", &text).unwrap(), vec![shift]);

        let cusp = CuspRow {
            aspect: 2.0,
            kappa_star: 2.0624432e-4,
            kappa_star_err: 9.756e-7,
            beta_cusp: 0.71655,
            lambda_cusp: 4.2331737,
        };
        assert_eq!(
            serde_header(&cusp),
            column_names::<CuspRow>().collect::<Vec<_>>().join(",")
        );
        let text = write(&[cusp]).unwrap();
        assert!(
            text.ends_with("\n2,2.0624432e-4,9.756e-7,0.716550,4.2331737\n"),
            "{text}"
        );
        assert_eq!(read::<CuspRow>("t", &text).unwrap(), vec![cusp]);
    }

    /// The committed tables are exactly what the schema writes: reading and writing them
    /// again gives the same bytes (so `softfuse table` and the readers agree on every
    /// column and every digit).
    #[test]
    fn the_committed_tables_are_what_the_schema_writes() {
        fn same<T: TableRow>(file: &str, text: &str) {
            let rows: Vec<T> = read(file, text).unwrap();
            assert!(rows.len() >= MIN_ROWS, "{file}");
            assert_eq!(write(&rows).unwrap(), text, "{file}");
        }
        same::<CriticalRow>(
            "critical_constant.csv",
            include_str!("../../../data/critical_constant.csv"),
        );
        same::<BranchRow>("branches.csv", include_str!("../../../data/branches.csv"));
        same::<ShiftRow>(
            "compressibility.csv",
            include_str!("../../../data/compressibility.csv"),
        );
        same::<CuspRow>(
            "critical_compressibility.csv",
            include_str!("../../../data/critical_compressibility.csv"),
        );
    }
}
