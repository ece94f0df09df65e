//! What the channel fuse's commands share: one mesh's solve (the fold, or the limiting
//! flux where the branch does not fold), its result, and the meshes a command runs on,
//! each checked against the run's budget before any work.

use crate::{AppError, Run};
use serde::Serialize;
use softfuse_plot::channel::ChannelFigureData;
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChannelOutcome, ChannelPoint, ChannelProblem,
    ChannelProgress, ChannelRunSettings, ChannelSample, ChokeBracket, NoFoldStop,
};
use softfuse_solver::{Slab, SolverError, budget};
use std::time::Instant;

pub mod design;
pub mod fold;
pub mod report;
pub mod sweep;
pub mod time;

/// One mesh's result.
#[derive(Debug, Serialize)]
pub struct MeshResult {
    pub mesh: String,
    pub unknowns: usize,
    pub surface_nodes: usize,
    pub folds: bool,
    /// `Lambda_c` where the branch folds.
    pub c_crit: Option<f64>,
    /// The fold's point, or the branch's last point where it does not fold.
    pub point: ChannelPoint,
    /// Why a branch without a fold stopped.
    pub stopped: Option<NoFoldStop>,
    pub newton_iterations: Option<usize>,
    /// Where the branch does not fold: the fluxes at which runs from rest settle and
    /// choke (the limiting flux lies between).
    pub choke_bracket: Option<ChokeBracket>,
    pub seconds: f64,
}

impl MeshResult {
    /// "fold NAME = ..." or "no fold up to Lambda = ...", for the text reports.
    pub fn outcome_text(&self, name: &str) -> String {
        match (self.c_crit, self.choke_bracket) {
            (Some(c), _) => format!("fold {name} = {c:.7}"),
            (None, Some(b)) => format!(
                "no steady fold up to Lambda = {:.6}; runs settle at {:.6}, choke at {:.6}",
                self.point.flux, b.settles, b.chokes
            ),
            (None, None) => format!("no fold up to Lambda = {:.6}", self.point.flux),
        }
    }
}

/// Relative width to which the limiting flux of a branch without a fold is bracketed.
const BRACKET_TOLERANCE: f64 = 2e-3;

/// What the limiting flux's bar leaves out (measured in docs/channel.md, "Time runs").
pub const LIMITING_FLUX_CAVEAT: &str = "its bar covers the mesh spacing, not the corner's grading, which moved it by up to 3 % at L/d = 8, W/d = 2: docs/channel.md";

pub fn solve(
    mesh: ChannelMesh,
    slab: Slab,
    run: Run<'_>,
    stage: &str,
    bracket: bool,
) -> Result<(MeshResult, ChannelFigureData), AppError> {
    let t0 = Instant::now();
    let label = mesh.spec.label();
    let surface_nodes = mesh.surface_nodes();
    let geometry = mesh.geometry;
    let problem = ChannelProblem::on_mesh(mesh, slab)?;
    let mut observer = |e: &ChannelProgress| {
        if let ChannelProgress::Point(p) = e {
            run.say(format!(
                "{stage}: Lambda = {:.5}, bulge {:.4} b",
                p.flux, p.bulge_height
            ));
        }
        run.go_on()
    };
    let outcome = problem.fold(&mut observer)?;
    let unknowns = problem.unknowns();
    let (xs, ys) = problem.surface_nodes();
    let (state, fold) = match &outcome {
        ChannelOutcome::Fold(f) => (&f.state, Some(f.point)),
        ChannelOutcome::NoFold { last, .. } => (&**last, None),
    };
    let figure = ChannelFigureData {
        title: format!(
            "channel L/d = {}, W/d = {}, {} side walls, mesh {label}",
            geometry.length,
            geometry.width,
            geometry.side_walls.label()
        ),
        xs: xs.to_vec(),
        ys: ys.to_vec(),
        gap: state.deflection.iter().map(|w| 1.0 + w).collect(),
        branch: outcome
            .branch()
            .iter()
            .map(|p| (p.bulge_height, p.flux))
            .collect(),
        fold: fold.map(|p| (p.bulge_height, p.flux)),
    };
    let point = outcome
        .end_point()
        .ok_or_else(|| AppError::Solver("the channel branch has no point".into()))?;
    let (stopped, newton_iterations) = match &outcome {
        ChannelOutcome::Fold(f) => (None, Some(f.newton_iterations)),
        ChannelOutcome::NoFold { stopped, .. } => (Some(*stopped), None),
    };
    // Without a fold, time runs from rest above the branch's last point find the flux
    // beyond which the cell chokes.
    let choke_bracket = match &outcome {
        ChannelOutcome::NoFold { .. } if bracket => problem.choke_bracket(
            point.flux,
            BRACKET_TOLERANCE,
            ChannelRunSettings::default(),
            |sample: &ChannelSample| {
                run.say(format!(
                    "{stage}: runs above Lambda = {:.5}: t = {:.3e} t*, minimum gap {:.4} b",
                    point.flux, sample.time, sample.min_gap
                ));
                run.go_on()
            },
        )?,
        _ => None,
    };
    let seconds = t0.elapsed().as_secs_f64();
    let result = MeshResult {
        mesh: label,
        unknowns,
        surface_nodes,
        folds: fold.is_some(),
        c_crit: fold.map(|p| p.flux),
        point,
        stopped,
        newton_iterations,
        choke_bracket,
        seconds,
    };
    Ok((result, figure))
}

/// The requested mesh (`--mesh`, default `default`) and, for the error bar, the next
/// finer one, each built and checked against the run's budget before any work.
pub fn requested_meshes(
    geometry: ChannelGeometry,
    mesh: Option<&str>,
    error_bar: bool,
) -> Result<Vec<ChannelMesh>, AppError> {
    let spec = ChannelMeshSpec::parse(mesh.unwrap_or("default").trim())?;
    let mut specs = vec![spec];
    if error_bar {
        specs.push(spec.refined(1));
    }
    checked_meshes(geometry, &specs)
}

/// The meshes of `specs` for `geometry`, each built and checked against the run's budget
/// before any work.
pub fn checked_meshes(
    geometry: ChannelGeometry,
    specs: &[ChannelMeshSpec],
) -> Result<Vec<ChannelMesh>, AppError> {
    let meshes = specs
        .iter()
        .map(|s| ChannelMesh::new(geometry, *s))
        .collect::<Result<Vec<_>, SolverError>>()?;
    for m in &meshes {
        m.check_within(budget::budget())?;
    }
    Ok(meshes)
}
