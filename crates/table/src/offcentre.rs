//! The off-centre table: the cutoff `C(A, eps)` of the cell with its inlet at
//! `e = eps R_o` from the centre (`offcentre.csv`, `offcentre.meta.json`).
//!
//! Owns the (A, eps) grid and the table's error rule. Per A: the centred fold on the
//! requested (error) mesh and the next finer (table) mesh; the off-centre folds over the
//! offsets on the error mesh and on the next coarser mesh (each started just below the
//! previous offset's fold, with its factorised Jacobian), all with 8 cosine modes on 17
//! rays; and, at the largest offset of each band (`eps <= 0.2`, `<= 0.5`), the fold with
//! 16 modes on 33 rays (started from the 8-mode fold there). At A <= [`FINER_RATIO_BELOW`]
//! every mesh is one level finer (the ratio on the next finer mesh than the requested
//! one, its error against the requested one). The quoted value is
//! the table mesh's `C(A, 0)` times the error mesh's ratio `C(A, eps)/C(A, 0)` (the ratio's
//! mesh error is a few times smaller than C's: at A = 8.57, eps = 0.2, 5.5e-5 against
//! 9.6e-5 from the default to the fine mesh), and its bar the centred bar carried plus
//! the ratio's: the change to the coarser mesh (a bound for any order >= 1) and the
//! change to twice the modes and rays at the top of the row's band.

use crate::{Progress, Reporter, TableRunError, json_text, provenance, write_file};
use rayon::prelude::*;
use serde::Serialize;
use softfuse_data::table::{self, ColumnDocs, OffCentreRow, Provenance, TableRow};
use softfuse_solver::offcentre::{AngularResolution, Chord, OffCentreFold, OffCentreProblem};
use softfuse_solver::{Geometry, MeshSpec, Observe, SteadyProblem};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Aspect ratios of the off-centre table: from a slab as deep as the cell is wide to the
/// thin slab whose choking is a rim boundary layer, about 1.2 to 1.4 apart in A (so that
/// the surrogate's leave-one-A-out, at twice that, stays within 1e-3 at eps = 0.5, where
/// the ratio moves most with A).
pub const OFFCENTRE_ASPECTS: &[f64] = &[
    1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.57, 10.0, 12.0, 15.0, 20.0,
    25.0, 30.0, 40.0, 50.0, 70.0, 100.0,
];

/// Offsets to half the radius: dense at small `eps`, where at large A the ratio drops by
/// 1 % within `eps ~ 1/A` (0.01 apart there; at A = 100 a leave-one-offset-out of 5.5e-4 on
/// a dense sweep against 4.2e-3 with 0.025 apart), and 0.05 apart from 0.2, where at
/// A = 1 it rises steeply.
pub const OFFCENTRE_OFFSETS: &[f64] = &[
    0.0, 0.01, 0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5,
];

/// At and below this A the ratio is solved on the next finer mesh than the requested one
/// (and its mesh error measured against the requested one): in a deep slab the surface
/// elements are long against the cell, and where the inlet falls in its element moves the
/// default mesh's ratio by up to 2e-3 (A = 1, eps = 0.45: 1.32950 against 1.33152 on the
/// fine mesh and 1.33142 on the extra-fine one), noise the surrogate cannot interpolate
/// through.
pub const FINER_RATIO_BELOW: f64 = 3.0;

/// The tops of the bands in which the angular error is measured once.
const ANGLE_BANDS: &[f64] = &[0.2, 0.5];

/// The doubled angular resolution of the angular error.
const DOUBLED: AngularResolution = AngularResolution {
    modes: 16,
    rays: 33,
};

/// The off-centre run: the requested (error) mesh.
#[derive(Debug, Clone)]
pub struct OffCentreRun {
    pub mesh: MeshSpec,
    pub aspects: Vec<f64>,
    pub offsets: Vec<f64>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct OffCentreTables {
    /// Sorted by A, then by `eps`.
    pub rows: Vec<OffCentreRow>,
    pub meta: OffCentreMeta,
}

/// `offcentre.meta.json`.
#[derive(Debug, Clone, Serialize)]
pub struct OffCentreMeta {
    pub generated_by: &'static str,
    #[serde(flatten)]
    pub provenance: Provenance,
    pub file: &'static str,
    /// The meshes by A: the ratio's, its error's and the centred C's.
    pub meshes_by_aspect: String,
    pub modes: usize,
    pub rays: usize,
    pub c_err_method: &'static str,
    pub ratio_err_max: f64,
    pub aspects: Vec<f64>,
    pub offsets: Vec<f64>,
    pub rows: usize,
    pub columns: ColumnDocs,
}

type Solved = Result<Vec<OffCentreFold>, softfuse_solver::SolverError>;

/// A job of the run: one part of one A's folds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Part {
    /// The sweep over the offsets on the requested mesh, then the folds with twice the
    /// modes and rays at the band tops (each started from the sweep's fold there).
    Requested,
    /// The sweep on the next coarser mesh.
    Coarser,
}

impl OffCentreRun {
    /// The table `data/` holds.
    pub fn new(mesh: MeshSpec) -> Self {
        Self {
            mesh,
            aspects: OFFCENTRE_ASPECTS.to_vec(),
            offsets: OFFCENTRE_OFFSETS.to_vec(),
        }
    }

    /// The off-centre folds at `offsets` (each > 0) on `mesh`, each started just below
    /// the previous one's with its factorised Jacobian, on one factorised slab.
    fn sweep(&self, aspect: f64, mesh: MeshSpec, offsets: &[f64]) -> Solved {
        let mut folds: Vec<OffCentreFold> = Vec::with_capacity(offsets.len());
        // The slab's modes are built once and serve every offset.
        let mut problem: Option<OffCentreProblem> = None;
        let mut chord: Option<Chord> = None;
        for &eps in offsets {
            let next = match &problem {
                Some(p) => p.at_offset(eps)?,
                None => OffCentreProblem::new(aspect, eps, mesh, AngularResolution::DEFAULT)?,
            };
            let (fold, its_chord) = next.fold_after(folds.last(), chord.take())?;
            folds.push(fold);
            chord = Some(its_chord);
            problem = Some(next);
        }
        Ok(folds)
    }

    /// The folds with twice the modes and rays at the band tops, each started from the
    /// sweep's fold at that offset (`on_mesh`, at [`Self::positive_offsets`]).
    fn doubled(&self, aspect: f64, on_mesh: &[OffCentreFold]) -> Solved {
        let offsets = self.positive_offsets();
        let mut problem: Option<OffCentreProblem> = None;
        let mut folds = Vec::new();
        for top in self.tops() {
            let near = offsets
                .iter()
                .position(|e| *e == top)
                .and_then(|i| on_mesh.get(i));
            let next = match &problem {
                Some(p) => p.at_offset(top)?,
                None => OffCentreProblem::new(aspect, top, self.ratio_mesh(aspect), DOUBLED)?,
            };
            folds.push(next.fold_near(near)?);
            problem = Some(next);
        }
        Ok(folds)
    }

    /// The mesh of the ratio at `aspect`: the requested one, or the next finer at and
    /// below [`FINER_RATIO_BELOW`].
    fn ratio_mesh(&self, aspect: f64) -> MeshSpec {
        if aspect <= FINER_RATIO_BELOW {
            self.mesh.refined(1)
        } else {
            self.mesh
        }
    }

    /// The coarser mesh of the ratio's mesh error at `aspect`.
    fn coarser_mesh(&self, aspect: f64) -> Result<MeshSpec, softfuse_solver::SolverError> {
        let mesh = self.ratio_mesh(aspect);
        if mesh.level == 0 {
            return Err(softfuse_solver::SolverError::InvalidParameter {
                name: "mesh",
                value: f64::from(mesh.level),
                accepted: "a mesh with a coarser one below it (default or finer): the ratio's mesh error is its change from the coarser mesh".into(),
            });
        }
        Ok(MeshSpec {
            level: mesh.level - 1,
            ..mesh
        })
    }

    /// The offsets of the sweeps (the centred one is the axisymmetric fold).
    fn positive_offsets(&self) -> Vec<f64> {
        self.offsets.iter().copied().filter(|e| *e > 0.0).collect()
    }

    /// The band tops at which the doubled resolution is run.
    fn tops(&self) -> Vec<f64> {
        let offsets = self.positive_offsets();
        ANGLE_BANDS
            .iter()
            .copied()
            .filter(|t| offsets.contains(t))
            .collect()
    }

    /// One job: a part of one A's folds (the requested mesh's sweep, then its doubled
    /// folds at the band tops, last).
    fn part(&self, aspect: f64, part: Part) -> Solved {
        match part {
            Part::Requested => {
                let mesh = self.ratio_mesh(aspect);
                let mut folds = self.sweep(aspect, mesh, &self.positive_offsets())?;
                let doubled = self.doubled(aspect, &folds)?;
                folds.extend(doubled);
                Ok(folds)
            }
            Part::Coarser => {
                self.sweep(aspect, self.coarser_mesh(aspect)?, &self.positive_offsets())
            }
        }
    }

    /// The rows of one A from its parts' folds (`doubled` at [`Self::tops`]).
    fn rows_from(
        &self,
        aspect: f64,
        on_mesh: &[OffCentreFold],
        on_coarser: &[OffCentreFold],
        doubled: &[(f64, OffCentreFold)],
    ) -> Result<Vec<OffCentreRow>, softfuse_solver::SolverError> {
        let geometry = Geometry::of_aspect(aspect)?;
        let offsets = self.positive_offsets();
        if on_mesh.len() != offsets.len() || on_coarser.len() != offsets.len() {
            return Err(softfuse_solver::SolverError::InvalidParameter {
                name: "offsets",
                value: on_mesh.len().min(on_coarser.len()) as f64,
                accepted: format!(
                    "a fold at each of the {} offsets on both meshes",
                    offsets.len()
                ),
            });
        }
        let mesh = self.ratio_mesh(aspect);
        let centred_fold = SteadyProblem::new(geometry, mesh)?.fold()?;
        let centred = centred_fold.c_crit;
        let finer = SteadyProblem::new(geometry, mesh.refined(1))?
            .fold()?
            .c_crit;
        let coarser = SteadyProblem::new(geometry, self.coarser_mesh(aspect)?)?
            .fold()?
            .c_crit;
        let ratio_of = |f: &OffCentreFold, c0: f64| f.c_crit / c0;
        let angle_error_at = |top: f64| -> f64 {
            let i = offsets.iter().position(|e| *e == top);
            let j = doubled.iter().find(|(t, _)| *t == top).map(|(_, f)| f);
            match (i, j) {
                (Some(i), Some(f)) => (ratio_of(f, centred) - ratio_of(&on_mesh[i], centred)).abs(),
                _ => f64::NAN,
            }
        };
        let centred_err = (finer - centred).abs();
        // The centred row: its bulge is the same on every ray.
        let mut rows = vec![OffCentreRow {
            aspect,
            inlet_offset: 0.0,
            c_crit: finer,
            c_err: centred_err,
            ratio: 1.0,
            ratio_err: 0.0,
            ratio_err_mesh: 0.0,
            ratio_err_angle: 0.0,
            c_centred: finer,
            c_centred_err: centred_err,
            beta_crit: centred_fold.beta_crit,
            bulge_angle: 0.0,
            rim_flux_inlet: 1.0,
            rim_flux_opposite: 1.0,
        }];
        for (k, &eps) in offsets.iter().enumerate() {
            let f = &on_mesh[k];
            let ratio = ratio_of(f, centred);
            let mesh_err = (ratio_of(&on_coarser[k], coarser) - ratio).abs();
            let top = ANGLE_BANDS
                .iter()
                .copied()
                .find(|t| eps <= *t)
                .unwrap_or(f64::NAN);
            let angle_err = angle_error_at(top);
            let ratio_err = mesh_err + angle_err;
            rows.push(OffCentreRow {
                aspect,
                inlet_offset: eps,
                c_crit: finer * ratio,
                c_err: ratio * centred_err + finer * ratio_err,
                ratio,
                ratio_err,
                ratio_err_mesh: mesh_err,
                ratio_err_angle: angle_err,
                c_centred: finer,
                c_centred_err: centred_err,
                beta_crit: f.beta_crit,
                bulge_angle: f.bulge_angle,
                rim_flux_inlet: f.rim_flux.first().copied().unwrap_or(f64::NAN),
                rim_flux_opposite: f.rim_flux.last().copied().unwrap_or(f64::NAN),
            });
        }
        Ok(rows)
    }

    /// Runs every A on the current rayon pool, the most expensive first; `observer` sees
    /// each finished A and returns `false` to cancel.
    pub fn run(
        &self,
        observer: impl Observe<Progress> + Send,
    ) -> Result<OffCentreTables, TableRunError> {
        let commit = crate::git_commit();
        let start = Instant::now();
        // Two jobs per A (its sweeps on the two meshes, the doubled folds after the
        // requested mesh's), the most expensive first.
        let mut jobs: Vec<(f64, Part)> = Vec::new();
        for &a in &self.aspects {
            jobs.push((a, Part::Requested));
            jobs.push((a, Part::Coarser));
        }
        jobs.sort_by(|x, y| y.0.total_cmp(&x.0));
        let reporter = Reporter::new(observer, jobs.len(), start);
        let done: Vec<(f64, Part, Vec<OffCentreFold>)> = jobs
            .iter()
            .par_bridge()
            .map(
                |&(a, part)| -> Result<(f64, Part, Vec<OffCentreFold>), TableRunError> {
                    let t = Instant::now();
                    let folds = self.part(a, part).map_err(|source| TableRunError::Solver {
                        job: format!("off-centre folds at A = {a} ({part:?})"),
                        source,
                    })?;
                    let last = folds.last().map_or(f64::NAN, |f| f.c_crit);
                    reporter.finished(
                        format!(
                            "offcentre A = {a:<6} {part:?}: {} folds, the last C = {last:.6}",
                            folds.len()
                        ),
                        t,
                    )?;
                    Ok((a, part, folds))
                },
            )
            .collect::<Result<_, _>>()?;
        let per_aspect: Vec<Vec<OffCentreRow>> = self
            .aspects
            .par_iter()
            .map(|&a| -> Result<Vec<OffCentreRow>, TableRunError> {
                let of = |want: Part| {
                    done.iter()
                        .find(|(b, p, _)| *b == a && *p == want)
                        .map_or(&[][..], |(_, _, f)| f.as_slice())
                };
                let n = self.positive_offsets().len();
                let requested = of(Part::Requested);
                let (on_mesh, doubled) = requested.split_at(n.min(requested.len()));
                let doubled: Vec<(f64, OffCentreFold)> = self
                    .tops()
                    .into_iter()
                    .zip(doubled.iter().cloned())
                    .collect();
                self.rows_from(a, on_mesh, of(Part::Coarser), &doubled)
                    .map_err(|source| TableRunError::Solver {
                        job: format!("off-centre rows at A = {a}"),
                        source,
                    })
            })
            .collect::<Result<_, _>>()?;
        let mut rows: Vec<OffCentreRow> = per_aspect.into_iter().flatten().collect();
        rows.sort_by(|a, b| {
            a.aspect
                .total_cmp(&b.aspect)
                .then(a.inlet_offset.total_cmp(&b.inlet_offset))
        });
        let meta = OffCentreMeta {
            generated_by: "softfuse table",
            provenance: provenance("--offcentre ", commit, start, self.mesh),
            file: "offcentre.csv",
            modes: AngularResolution::DEFAULT.modes,
            rays: AngularResolution::DEFAULT.rays,
            meshes_by_aspect: format!(
                "for A <= {FINER_RATIO_BELOW}: the ratio on the {} mesh, its mesh error against the {} mesh, C(A, 0) on the {} mesh; above: {}, {} and {} (the `mesh` and `error_mesh` fields)",
                self.mesh.refined(1).label(),
                self.mesh.label(),
                self.mesh.refined(2).label(),
                self.mesh.label(),
                self.coarser_mesh(f64::INFINITY)
                    .map_or("none".into(), |m| m.label()),
                self.mesh.refined(1).label()
            ),
            c_err_method: "c_crit = C(A, 0) on the mesh above the ratio's times the ratio C(A, eps)/C(A, 0) (meshes_by_aspect); c_err = ratio |C_h/2(A, 0) - C_h(A, 0)| + C(A, 0) (|ratio_2h - ratio_h| + |ratio(16 modes, 33 rays) - ratio(8, 17)| at the top of the row's band, eps <= 0.2 or <= 0.5)",
            ratio_err_max: rows.iter().map(|r| r.ratio_err).fold(0.0, f64::max),
            aspects: self.aspects.clone(),
            offsets: self.offsets.clone(),
            rows: rows.len(),
            columns: ColumnDocs(OffCentreRow::COLUMNS),
        };
        Ok(OffCentreTables { rows, meta })
    }
}

impl OffCentreTables {
    /// Writes both files into `dir` and returns their paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, TableRunError> {
        Ok(vec![
            write_file(dir, "offcentre.csv", &table::write(&self.rows)?)?,
            write_file(dir, "offcentre.meta.json", &json_text(&self.meta)?)?,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small run: every row's bar is its parts' sum, the centred row is the centred
    /// fold, the quoted value is the table mesh's centred C times the ratio, and the
    /// rows pass the schema (written and read back).
    #[test]
    fn a_small_run_keeps_the_rule_and_the_schema() {
        let run = OffCentreRun {
            mesh: MeshSpec::default_mesh(),
            aspects: vec![2.0],
            offsets: vec![0.0, 0.1, 0.2],
        };
        let tables = run.run(softfuse_solver::observe::unobserved).unwrap();
        let rows = &tables.rows;
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0].ratio, 1.0);
        for r in &rows[1..] {
            assert!((r.ratio_err - r.ratio_err_mesh - r.ratio_err_angle).abs() < 1e-15);
            assert!(r.ratio_err > 0.0 && r.ratio_err < 1e-2, "{r:?}");
            assert!((r.c_crit - r.c_centred * r.ratio).abs() < 1e-12 * r.c_crit);
            // A deep slab's cutoff rises with the offset (docs/offcentre.md).
            assert!(r.ratio - 1.0 > 3.0 * r.ratio_err, "{r:?}");
        }
        let text = table::write(rows).unwrap();
        let back: Vec<OffCentreRow> = table::read("offcentre.csv", &text).unwrap();
        assert_eq!(back.len(), rows.len());
    }
}
