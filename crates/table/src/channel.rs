//! The channel table: the channel fuse's critical constant `C_ch(L/d, W/d)` with bonded
//! side walls over the grid below, and the plane-strain channel (frictionless walls) per
//! length (`channel_constant.csv`, `channel_constant.meta.json`).
//!
//! Owns the grid, the row rule and the shards. Each row solves the branch on the table
//! mesh and on the next coarser (error) mesh. Where both fold, the row quotes the table
//! mesh's `Lambda_c` with `|C_h - C_2h|`. Otherwise it records that the branch does not
//! fold and gives the largest flux reached, with the same difference. A run can be split
//! into shards (`--shard i/n` takes every n-th row from the i-th). Shards write their own
//! files, and `merge` checks that every row of the grid is there exactly once before it
//! writes the table.

use crate::{Progress, Reporter, TableRunError, json_text, write_file};
use serde::Serialize;
use softfuse_data::table::{self, ChannelRow, ColumnDocs, Provenance, TableRow};
use softfuse_solver::Observe;
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChannelOutcome, ChannelProblem, SideWalls,
};
use softfuse_solver::{Slab, budget};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Slab lengths `L/d`: short channels, where the inlet wall's confinement reaches the
/// outlet's boundary layer, to long ones, where the plane-strain constant is the 2D
/// layer's.
pub const CHANNEL_LENGTHS: &[f64] = &[2.0, 4.0, 8.0, 16.0, 32.0, 50.0];

/// Widths `W/d`: narrow channels (no fold at `L/d = 8` up to 12) to wide ones, dense
/// where the fold returns.
pub const CHANNEL_WIDTHS: &[f64] = &[
    0.5, 1.0, 2.0, 4.0, 8.0, 10.0, 12.0, 13.0, 14.0, 16.0, 20.0, 24.0, 32.0, 50.0,
];

/// The width of the frictionless (plane-strain) rows: any width gives the same fold.
const PLANE_STRAIN_WIDTH: f64 = 1.0;

/// One job of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelJob {
    pub length: f64,
    pub width: f64,
    pub walls: SideWalls,
}

/// Every job of the table, in file order: per length, the plane-strain row, then the
/// bonded widths.
pub fn channel_jobs() -> Vec<ChannelJob> {
    let mut jobs = Vec::new();
    for &length in CHANNEL_LENGTHS {
        jobs.push(ChannelJob {
            length,
            width: PLANE_STRAIN_WIDTH,
            walls: SideWalls::Frictionless,
        });
        for &width in CHANNEL_WIDTHS {
            jobs.push(ChannelJob {
                length,
                width,
                walls: SideWalls::Bonded,
            });
        }
    }
    jobs
}

/// A shard: the jobs `index, index + count, ...` (0-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// `i/n` with `1 <= i <= n`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let refused = || format!("invalid shard `{text}`: expected i/n with 1 <= i <= n, e.g. 2/8");
        let (i, n) = text.split_once('/').ok_or_else(refused)?;
        let (i, n): (usize, usize) = (
            i.trim().parse().map_err(|_| refused())?,
            n.trim().parse().map_err(|_| refused())?,
        );
        if n == 0 || i == 0 || i > n {
            return Err(refused());
        }
        Ok(Self {
            index: i - 1,
            count: n,
        })
    }

    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    fn file_name(&self) -> String {
        if self.count == 1 {
            "channel_constant.csv".into()
        } else {
            format!(
                "channel_constant.shard-{}-of-{}.csv",
                self.index + 1,
                self.count
            )
        }
    }
}

/// The channel run: the error mesh (the table mesh is one halving finer) and the shard.
#[derive(Debug, Clone)]
pub struct ChannelRun {
    pub mesh: ChannelMeshSpec,
    pub shard: Shard,
}

/// `channel_constant.meta.json` (or a shard's).
#[derive(Debug, Clone, Serialize)]
pub struct ChannelMeta {
    pub generated_by: &'static str,
    pub provenance: Provenance,
    pub shard: String,
    pub lengths: Vec<f64>,
    pub widths: Vec<f64>,
    pub error_method: &'static str,
    pub columns: ColumnDocs,
    /// Rows whose branch folds on one mesh and not on the other (undecided).
    pub undecided: Vec<(f64, f64)>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct ChannelTables {
    pub rows: Vec<ChannelRow>,
    pub meta: ChannelMeta,
}

const ERROR_METHOD: &str = "each row on the table mesh and the next coarser one: where both fold, c_crit is the table mesh's Lambda_c and c_err = |C_h - C_2h|; where neither folds, c_crit is the largest flux the table mesh's branch reached (the branch rose to a bulge of 0.97 b, or to where the mesh no longer resolves the closing gap beyond 0.85 b) and c_err the same difference; rows that fold on one mesh only are marked folds = 0 and listed as undecided";

impl ChannelRun {
    pub fn new(mesh: ChannelMeshSpec, shard: Shard) -> Self {
        Self { mesh, shard }
    }

    /// The jobs of this shard.
    pub fn jobs(&self) -> Vec<ChannelJob> {
        channel_jobs()
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % self.shard.count == self.shard.index)
            .map(|(_, j)| j)
            .collect()
    }

    /// Solves the shard's rows in turn (each solve uses the machine's cores), every mesh
    /// checked against the budget before the first solve.
    pub fn run(&self, observer: impl Observe<Progress>) -> Result<ChannelTables, TableRunError> {
        let start = Instant::now();
        let commit = crate::git_commit();
        let jobs = self.jobs();
        let table_mesh = self.mesh.refined(1);
        for j in &jobs {
            let g = ChannelGeometry::new(j.length, j.width, j.walls)?;
            for spec in [self.mesh, table_mesh] {
                ChannelMesh::new(g, spec)?.check_within(budget::budget())?;
            }
        }
        let reporter = Reporter::new(observer, jobs.len(), start);
        let mut rows = Vec::with_capacity(jobs.len());
        let mut undecided = Vec::new();
        for j in &jobs {
            let job_start = Instant::now();
            let label = format!(
                "L/d = {}, W/d = {} ({})",
                j.length,
                j.width,
                j.walls.label()
            );
            let failed = |source| TableRunError::Solver {
                job: label.clone(),
                source,
            };
            let g = ChannelGeometry::new(j.length, j.width, j.walls)?;
            let solve = |spec: ChannelMeshSpec| -> Result<ChannelOutcome, TableRunError> {
                ChannelProblem::new(g, spec, Slab::INCOMPRESSIBLE)
                    .and_then(|p| p.fold(&mut softfuse_solver::observe::unobserved))
                    .map_err(failed)
            };
            let coarse = solve(self.mesh)?;
            let fine = solve(table_mesh)?;
            let end = |o: &ChannelOutcome| o.end_point().expect("a branch has its first point");
            let (pc, pf) = (end(&coarse), end(&fine));
            let folds = coarse.fold().is_some() && fine.fold().is_some();
            if coarse.fold().is_some() != fine.fold().is_some() {
                undecided.push((j.length, j.width));
            }
            let row = ChannelRow {
                channel_length: j.length,
                channel_width: j.width,
                bonded: j.walls == SideWalls::Bonded,
                folds,
                c_crit: pf.flux,
                c_err: (pf.flux - pc.flux).abs(),
                beta: pf.bulge_height,
                bulge_from_outlet: (j.length - pf.bulge_x).max(0.0),
                bulge_from_wall: (0.5 * j.width - pf.bulge_y).max(0.0),
                inlet_pressure: pf.inlet_pressure,
            };
            reporter.finished(
                format!(
                    "{label}: {} {:.6} ± {:.1e} (bulge {:.4})",
                    if folds {
                        "C_ch ="
                    } else {
                        "no fold, flux reached"
                    },
                    row.c_crit,
                    row.c_err,
                    row.beta
                ),
                job_start,
            )?;
            rows.push(row);
        }
        let threads = rayon::current_num_threads();
        let shard = if self.shard.count == 1 {
            String::new()
        } else {
            format!("--shard {}/{} ", self.shard.index + 1, self.shard.count)
        };
        let meta = ChannelMeta {
            generated_by: "softfuse table --channel",
            provenance: Provenance {
                command: format!(
                    "softfuse table --channel {shard}--mesh {}",
                    self.mesh.label()
                ),
                solver_version: softfuse_solver::SOLVER_VERSION.to_string(),
                git_commit: commit,
                date_utc: crate::utc_now(),
                run_time_s: start.elapsed().as_secs_f64(),
                peak_rss_bytes: crate::peak_rss_bytes(),
                threads,
                mesh: table_mesh.label(),
                error_mesh: self.mesh.label(),
            },
            shard: format!("{}/{}", self.shard.index + 1, self.shard.count),
            lengths: CHANNEL_LENGTHS.to_vec(),
            widths: CHANNEL_WIDTHS.to_vec(),
            error_method: ERROR_METHOD,
            columns: ColumnDocs(ChannelRow::COLUMNS),
            undecided,
        };
        Ok(ChannelTables { rows, meta })
    }
}

impl ChannelTables {
    /// Writes the shard's (or the whole table's) CSV and metadata into `dir`.
    pub fn write(&self, dir: &Path, shard: Shard) -> Result<Vec<PathBuf>, TableRunError> {
        let csv_name = shard.file_name();
        let meta_name = csv_name.replace(".csv", ".meta.json");
        Ok(vec![
            write_file(dir, &csv_name, &table::write(&self.rows)?)?,
            write_file(dir, &meta_name, &json_text(&self.meta)?)?,
        ])
    }
}

/// Merges shard files into the whole table: every job of the grid exactly once, in file
/// order. Names the first missing or repeated row.
pub fn merge(files: &[PathBuf]) -> Result<Vec<ChannelRow>, TableRunError> {
    let mut rows: Vec<ChannelRow> = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f).map_err(|source| TableRunError::Write {
            path: f.clone(),
            source,
        })?;
        rows.extend(table::read::<ChannelRow>(&f.display().to_string(), &text)?);
    }
    let key = |l: f64, w: f64, bonded: bool| (l.to_bits(), w.to_bits(), bonded);
    let mut out = Vec::new();
    for j in channel_jobs() {
        let bonded = j.walls == SideWalls::Bonded;
        let mut found = rows.iter().filter(|r| {
            key(r.channel_length, r.channel_width, r.bonded) == key(j.length, j.width, bonded)
        });
        let first = found.next().ok_or_else(|| {
            TableRunError::Merge(format!(
                "no row for L/d = {}, W/d = {} ({}) in the shards",
                j.length,
                j.width,
                j.walls.label()
            ))
        })?;
        if found.next().is_some() {
            return Err(TableRunError::Merge(format!(
                "two rows for L/d = {}, W/d = {} ({}) in the shards",
                j.length,
                j.width,
                j.walls.label()
            )));
        }
        out.push(*first);
    }
    if out.len() != rows.len() {
        return Err(TableRunError::Merge(format!(
            "{} rows in the shards, {} in the grid: some are not the grid's",
            rows.len(),
            out.len()
        )));
    }
    Ok(out)
}

/// Writes a merged table into `dir`.
pub fn write_merged(dir: &Path, rows: &[ChannelRow]) -> Result<PathBuf, TableRunError> {
    write_file(dir, "channel_constant.csv", &table::write(rows)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row per job, as a shard would write it (values made up; only the keys matter).
    fn rows_of(jobs: &[ChannelJob]) -> Vec<ChannelRow> {
        jobs.iter()
            .map(|j| ChannelRow {
                channel_length: j.length,
                channel_width: j.width,
                bonded: j.walls == SideWalls::Bonded,
                folds: true,
                c_crit: 1.5,
                c_err: 1e-3,
                beta: 0.7,
                bulge_from_outlet: 0.2,
                bulge_from_wall: 0.5 * j.width,
                inlet_pressure: 20.0,
            })
            .collect()
    }

    #[test]
    fn merging_shards_needs_every_row_of_the_grid_once() {
        let dir = std::env::temp_dir().join(format!("softfuse-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let write = |name: &str, rows: &[ChannelRow]| {
            let path = dir.join(name);
            std::fs::write(&path, table::write(rows).expect("writes")).expect("written");
            path
        };
        let shards: Vec<PathBuf> = (1..=3)
            .map(|i| {
                let run = ChannelRun::new(
                    ChannelMeshSpec::coarse(),
                    Shard::parse(&format!("{i}/3")).expect("valid"),
                );
                write(&format!("s{i}.csv"), &rows_of(&run.jobs()))
            })
            .collect();
        // All three: the whole grid in file order.
        let merged = merge(&shards).expect("complete");
        let keys: Vec<(f64, f64)> = merged
            .iter()
            .map(|r| (r.channel_length, r.channel_width))
            .collect();
        let grid: Vec<(f64, f64)> = channel_jobs().iter().map(|j| (j.length, j.width)).collect();
        assert_eq!(keys, grid);
        // A shard missing: the first absent row is named.
        let e = merge(&shards[..2]).expect_err("incomplete").to_string();
        assert!(e.contains("no row for"), "{e}");
        // A shard given twice: the repeated row is named.
        let twice = [
            shards[0].clone(),
            shards[0].clone(),
            shards[1].clone(),
            shards[2].clone(),
        ];
        let e = merge(&twice).expect_err("repeated").to_string();
        assert!(e.contains("two rows for"), "{e}");
        // A row that is not the grid's.
        let mut extra = rows_of(&[ChannelJob {
            length: 3.0,
            width: 3.0,
            walls: SideWalls::Bonded,
        }]);
        extra.extend(rows_of(&channel_jobs()));
        let e = merge(&[write("extra.csv", &extra)])
            .expect_err("foreign")
            .to_string();
        assert!(e.contains("not the grid's"), "{e}");
        std::fs::remove_dir_all(&dir).expect("removed");
    }

    #[test]
    fn shards_cover_the_grid_once() {
        let n = 5;
        let mut all: Vec<ChannelJob> = (1..=n)
            .flat_map(|i| {
                ChannelRun::new(
                    ChannelMeshSpec::coarse(),
                    Shard::parse(&format!("{i}/{n}")).expect("valid"),
                )
                .jobs()
            })
            .collect();
        assert_eq!(all.len(), channel_jobs().len());
        let key = |j: &ChannelJob| (j.length.to_bits(), j.width.to_bits(), j.walls as u8);
        all.sort_by_key(key);
        all.dedup_by_key(|j| key(j));
        assert_eq!(all.len(), channel_jobs().len());
        for bad in ["0/3", "4/3", "1/0", "x/2", "3"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
