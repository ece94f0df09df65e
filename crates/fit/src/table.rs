// The solver's tables as data: parsing and validation of `critical_constant.csv` and
// `branches.csv`. Shared by the build script (which fails the build on a bad table) and
// the library (which loads tables at run time), so both reject exactly the same files.

use std::collections::HashMap;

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
        column: &'static str,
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
}

/// One row of `critical_constant.csv`: the fold at one aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CriticalRow {
    /// Slab aspect ratio `A = R_o/d` (infinite for the 2D boundary layer).
    pub aspect: f64,
    /// Critical constant `C(A) = F_c/A`.
    pub c_crit: f64,
    /// Error estimate of `c_crit` from the solver's mesh study.
    pub c_err: f64,
    /// Critical FSI parameter `F_c`.
    pub f_crit: f64,
    /// Bulge height at the fold `beta_c` (units of b).
    pub beta_crit: f64,
    /// Boundary-layer width at the fold `L_BL` (slab depths).
    pub l_bl: f64,
    /// `w(0)/F_c` at the fold (cell only).
    pub w0_over_f: Option<f64>,
}

/// One point of a steady branch in `branches.csv`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BranchRow {
    pub aspect: f64,
    /// `C(A)` of the branch's own fold.
    pub c_crit: f64,
    /// `Q/Q_c = Lambda/C(A)`.
    pub flux_ratio: f64,
    /// Bulge height `beta` (units of b).
    pub bulge_height: f64,
    /// Central deflection `w(0)` (units of b; cell only).
    pub w0: Option<f64>,
    /// On the stable (lower) branch, up to and including the fold.
    pub stable: bool,
}

/// A CSV file split into named columns, with line numbers kept for messages.
struct Csv<'a> {
    file: &'a str,
    columns: HashMap<&'a str, usize>,
    rows: Vec<(usize, Vec<&'a str>)>,
}

impl<'a> Csv<'a> {
    fn parse(file: &'a str, text: &'a str) -> Result<Self, TableError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        let (_, header) = lines.next().ok_or_else(|| TableError::Empty {
            file: file.to_string(),
        })?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let columns = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
        let mut rows = Vec::new();
        for (line, l) in lines {
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(TableError::FieldCount {
                    file: file.to_string(),
                    line,
                    expected: names.len(),
                    found: fields.len(),
                });
            }
            rows.push((line, fields));
        }
        Ok(Self {
            file,
            columns,
            rows,
        })
    }

    fn index(&self, column: &'static str) -> Result<usize, TableError> {
        self.columns
            .get(column)
            .copied()
            .ok_or_else(|| TableError::MissingColumn {
                file: self.file.to_string(),
                column,
            })
    }

    fn bad(
        &self,
        line: usize,
        column: &'static str,
        given: &str,
        accepted: &'static str,
    ) -> TableError {
        TableError::BadValue {
            file: self.file.to_string(),
            line,
            column,
            given: given.to_string(),
            accepted,
        }
    }

    /// A finite number satisfying `ok`.
    fn number(
        &self,
        line: usize,
        fields: &[&str],
        column: &'static str,
        ok: fn(f64) -> bool,
        accepted: &'static str,
    ) -> Result<f64, TableError> {
        let text = fields[self.index(column)?];
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && ok(v) => Ok(v),
            _ => Err(self.bad(line, column, text, accepted)),
        }
    }

    fn optional(
        &self,
        line: usize,
        fields: &[&str],
        column: &'static str,
        accepted: &'static str,
    ) -> Result<Option<f64>, TableError> {
        let text = fields[self.index(column)?];
        if text.is_empty() {
            return Ok(None);
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.bad(line, column, text, accepted)),
        }
    }

    /// `A`: a positive number or `inf`.
    fn aspect(&self, line: usize, fields: &[&str]) -> Result<f64, TableError> {
        let text = fields[self.index("aspect")?];
        if text.eq_ignore_ascii_case("inf") {
            return Ok(f64::INFINITY);
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(self.bad(line, "aspect", text, "a positive number or `inf`")),
        }
    }
}

fn positive(v: f64) -> bool {
    v > 0.0
}
fn non_negative(v: f64) -> bool {
    v >= 0.0
}
fn unit_interval(v: f64) -> bool {
    v > 0.0 && v < 1.0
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
    let csv = Csv::parse(file, text)?;
    for column in [
        "aspect",
        "c_crit",
        "c_err",
        "f_crit",
        "beta_crit",
        "l_bl",
        "w0_over_f",
    ] {
        csv.index(column)?;
    }
    let mut out: Vec<CriticalRow> = Vec::with_capacity(csv.rows.len());
    for (line, f) in &csv.rows {
        let line = *line;
        let row = CriticalRow {
            aspect: csv.aspect(line, f)?,
            c_crit: csv.number(line, f, "c_crit", positive, "a positive finite number")?,
            c_err: csv.number(line, f, "c_err", non_negative, "a finite number >= 0")?,
            f_crit: csv.number(line, f, "f_crit", positive, "a positive finite number")?,
            beta_crit: csv.number(line, f, "beta_crit", unit_interval, "a number in (0, 1)")?,
            l_bl: csv.number(line, f, "l_bl", positive, "a positive finite number")?,
            w0_over_f: csv.optional(line, f, "w0_over_f", "a finite number or empty")?,
        };
        if let Some(prev) = out.last()
            && row.aspect <= prev.aspect
        {
            return Err(TableError::Unsorted {
                file: file.to_string(),
                line,
                aspect: row.aspect,
            });
        }
        out.push(row);
    }
    enough_rows(file, out)
}

/// Parses and validates `branches.csv`.
pub fn parse_branches(file: &str, text: &str) -> Result<Vec<BranchRow>, TableError> {
    let csv = Csv::parse(file, text)?;
    for column in [
        "aspect",
        "c_crit",
        "flux_ratio",
        "bulge_height",
        "w0",
        "stable",
    ] {
        csv.index(column)?;
    }
    let mut out = Vec::with_capacity(csv.rows.len());
    for (line, f) in &csv.rows {
        let line = *line;
        let stable_text = f[csv.index("stable")?];
        let stable = match stable_text {
            "1" => true,
            "0" => false,
            other => return Err(csv.bad(line, "stable", other, "0 or 1")),
        };
        out.push(BranchRow {
            aspect: csv.aspect(line, f)?,
            c_crit: csv.number(line, f, "c_crit", positive, "a positive finite number")?,
            flux_ratio: csv.number(line, f, "flux_ratio", positive, "a positive finite number")?,
            bulge_height: csv.number(
                line,
                f,
                "bulge_height",
                unit_interval,
                "a number in (0, 1)",
            )?,
            w0: csv.optional(line, f, "w0", "a finite number or empty")?,
            stable,
        });
    }
    enough_rows(file, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "aspect,c_crit,c_err,f_crit,beta_crit,l_bl,w0_over_f\n";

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
            .map(|k| format!("{k},1.5,1e-4,{},0.66,0.17,0.1", 1.5 * k as f64))
            .chain(std::iter::once("inf,1.4,1e-4,1.4,0.66,0.17,".to_string()))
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
    fn names_file_line_and_column_of_a_nan() {
        let mut rows = good_rows();
        rows[3] = "4,NaN,1e-4,6,0.66,0.17,0.1".into();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let e = parse_critical("t.csv", &table(&refs)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv, line 5, column `c_crit`: `NaN` is not a positive finite number"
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
        assert!(matches!(e, TableError::Empty { .. }));
        let e = parse_critical("t.csv", &table(&["1,1.5,1e-4,1.5,0.66,0.17,0.1"])).unwrap_err();
        assert!(matches!(e, TableError::TooFewRows { rows: 1, .. }));
    }
}
