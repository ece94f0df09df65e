//! The channel fuse's solver commands: `fold --channel-length L/d --channel-width W/d
//! [--side-walls ...]` (the fold on the requested mesh and, for its error bar, on the next
//! finer one; the limiting flux where it does not fold) and `table --channel` (the table
//! in shards); text or JSON. The one mesh's solve that `verify` and `report` share. No
//! physics: the solver's channel module and the table crate do the work.

use crate::Failure;
use crate::args::{ChannelArgs, FoldArgs};
use crate::report;
use serde::Serialize;
use softfuse_plot::channel::ChannelFigureData;
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChannelOutcome, ChannelPoint, ChannelProblem,
    ChannelProgress, ChannelRunSettings, ChannelSample, ChokeBracket, NoFoldStop, SideWalls,
};
use softfuse_solver::{Slab, SolverError, budget};
use std::fmt::Write as _;
use std::time::Instant;

/// One mesh's result.
#[derive(Debug, Serialize)]
pub(crate) struct MeshResult {
    pub(crate) mesh: String,
    pub(crate) unknowns: usize,
    pub(crate) surface_nodes: usize,
    pub(crate) folds: bool,
    /// `Lambda_c` where the branch folds.
    pub(crate) c_crit: Option<f64>,
    /// The fold's point, or the branch's last point where it does not fold.
    pub(crate) point: ChannelPoint,
    /// Why a branch without a fold stopped.
    pub(crate) stopped: Option<NoFoldStop>,
    pub(crate) newton_iterations: Option<usize>,
    /// Where the branch does not fold: the fluxes at which runs from rest settle and
    /// choke (the limiting flux lies between).
    pub(crate) choke_bracket: Option<ChokeBracket>,
    pub(crate) seconds: f64,
}

impl MeshResult {
    /// "fold NAME = ..." or "no fold up to Lambda = ...", for the text reports.
    pub(crate) fn outcome_text(&self, name: &str) -> String {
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

#[derive(Debug, Serialize)]
struct ChannelFoldJson {
    geometry: &'static str,
    channel_length: f64,
    channel_width: f64,
    side_walls: &'static str,
    /// The slab's `kappa = G/K` (0: incompressible).
    compressibility: f64,
    /// Whether the branch folds on the quoted mesh (and, with the error bar, on both).
    folds: bool,
    /// `C_ch = Lambda_c` quoted: the finer mesh's with the error bar, else the requested
    /// mesh's.
    c_crit: Option<f64>,
    /// `|C_h - C_h/2|`: the error bar of the quoted value (null without --no-error's pair).
    c_err: Option<f64>,
    /// Where no mesh folds: the limiting flux (the middle of the quoted mesh's bracket
    /// between settling and choking runs) and its bar (half the bracket, plus the
    /// difference to the other mesh's middle with the error bar).
    limiting_flux: Option<f64>,
    limiting_flux_err: Option<f64>,
    /// Each mesh's result, requested mesh first.
    meshes: Vec<MeshResult>,
    /// What the tool concludes, in words.
    verdict: String,
}

fn geometry(args: &FoldArgs) -> Result<ChannelGeometry, Failure> {
    let c = &args.channel;
    if args.slab.aspect.is_some() {
        return Err(Failure::Input(
            "invalid --aspect with --channel-length/--channel-width: the channel fuse has no aspect ratio; give one geometry".into(),
        ));
    }
    if args.inlet_offset.is_some() || args.modes.is_some() || args.rays.is_some() {
        return Err(Failure::Input(
            "invalid --inlet-offset/--modes/--rays with the channel fuse: its flux enters across the whole width".into(),
        ));
    }
    if args.slab.far_field.is_some() {
        return Err(Failure::Input(
            "invalid --far-field with the channel fuse: the channel is bounded by its end walls"
                .into(),
        ));
    }
    channel_geometry(c)
}

/// The scaled channel of `--channel-length L/d --channel-width W/d [--side-walls ...]`.
pub(crate) fn channel_geometry(c: &ChannelArgs) -> Result<ChannelGeometry, Failure> {
    let missing = |name: &str| {
        Failure::Input(format!(
            "{name}: missing; the channel fuse needs both --channel-length L/d in [1, 100] and --channel-width W/d in [0.25, 100]"
        ))
    };
    let length = c.channel_length.ok_or_else(|| missing("channel-length"))?;
    let width = c.channel_width.ok_or_else(|| missing("channel-width"))?;
    let walls = match c.side_walls.as_deref() {
        None => SideWalls::Bonded,
        Some(text) => SideWalls::parse(text.trim())?,
    };
    Ok(ChannelGeometry::new(length, width, walls)?)
}

/// Relative width to which the limiting flux of a branch without a fold is bracketed.
const BRACKET_TOLERANCE: f64 = 2e-3;

/// What the limiting flux's bar leaves out (measured in docs/channel.md, "Time runs").
pub(crate) const LIMITING_FLUX_CAVEAT: &str = "its bar covers the mesh spacing, not the corner's grading, which moved it by up to 3 % at L/d = 8, W/d = 2: docs/channel.md";

pub(crate) fn solve(
    mesh: ChannelMesh,
    slab: Slab,
    progress: &crate::progress::Progress,
    stage: &str,
    bracket: bool,
) -> Result<(MeshResult, ChannelFigureData), Failure> {
    let t0 = Instant::now();
    let label = mesh.spec.label();
    let surface_nodes = mesh.surface_nodes();
    let geometry = mesh.geometry;
    let problem = ChannelProblem::on_mesh(mesh, slab)?;
    let mut observer = |e: &ChannelProgress| {
        if let ChannelProgress::Point(p) = e {
            progress.say(format!(
                "{stage}: Lambda = {:.5}, bulge {:.4} b",
                p.flux, p.bulge_height
            ));
        }
        !crate::call::cancelled()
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
        .ok_or_else(|| Failure::Solver("the channel branch has no point".into()))?;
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
                progress.say(format!(
                    "{stage}: runs above Lambda = {:.5}: t = {:.3e} t*, minimum gap {:.4} b",
                    point.flux, sample.time, sample.min_gap
                ));
                !crate::call::cancelled()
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
pub(crate) fn requested_meshes(
    geometry: ChannelGeometry,
    mesh: Option<&str>,
    error_bar: bool,
) -> Result<Vec<ChannelMesh>, Failure> {
    let spec = ChannelMeshSpec::parse(mesh.unwrap_or("default").trim())?;
    let mut specs = vec![spec];
    if error_bar {
        specs.push(spec.refined(1));
    }
    checked_meshes(geometry, &specs)
}

/// The meshes of `specs` for `geometry`, each built and checked against the run's budget
/// before any work.
pub(crate) fn checked_meshes(
    geometry: ChannelGeometry,
    specs: &[ChannelMeshSpec],
) -> Result<Vec<ChannelMesh>, Failure> {
    let meshes = specs
        .iter()
        .map(|s| ChannelMesh::new(geometry, *s))
        .collect::<Result<Vec<_>, SolverError>>()?;
    for m in &meshes {
        m.check_within(budget::budget())?;
    }
    Ok(meshes)
}

pub(crate) fn fold(args: &FoldArgs) -> Result<(), Failure> {
    let geometry = geometry(args)?;
    let slab = args.slab.slab()?;
    if args.channel.limiting_flux && !slab.is_incompressible() {
        return Err(Failure::Input(
            "invalid --limiting-flux with a compressible slab: the channel's time runs are of the incompressible slab only; drop --compressibility/--poisson or --limiting-flux".into(),
        ));
    }
    let meshes = requested_meshes(geometry, args.slab.mesh.as_deref(), !args.no_error)?;
    // The figure's format is checked before any work.
    if let Some(p) = &args.channel.plot {
        crate::figures_cli::check_figure_path(&p.display().to_string())?;
    }
    let progress = crate::progress::Progress::start("fold", args.json);
    let n = meshes.len();
    let mut results = Vec::with_capacity(n);
    let mut figure = None;
    for (k, m) in meshes.into_iter().enumerate() {
        let stage = format!("{}/{n}: channel mesh {}", k + 1, m.spec.label());
        let (result, data) = solve(m, slab, &progress, &stage, args.channel.limiting_flux)?;
        results.push(result);
        figure = Some(data);
    }
    drop(progress);
    if let (Some(path), Some(data)) = (&args.channel.plot, &figure) {
        // The quoted (finest) mesh's result.
        crate::figures_cli::write_figure(
            &softfuse_plot::channel::channel_figure(data),
            &path.display().to_string(),
        )?;
    }
    let quoted = results.last().expect("at least one mesh");
    let all_fold = results.iter().all(|r| r.folds);
    let none_fold = results.iter().all(|r| !r.folds);
    let c_crit = all_fold.then_some(quoted.c_crit).flatten();
    let c_err = (all_fold && n == 2)
        .then(|| Some((results[0].c_crit? - results[1].c_crit?).abs()))
        .flatten();
    let brackets: Option<Vec<ChokeBracket>> = results.iter().map(|r| r.choke_bracket).collect();
    let limiting = brackets.filter(|_| none_fold).map(|b| {
        let mid = |b: &ChokeBracket| 0.5 * (b.settles + b.chokes);
        let q = &b[b.len() - 1];
        let half = 0.5 * (q.chokes - q.settles);
        let mesh = if b.len() == 2 {
            (mid(&b[0]) - mid(q)).abs()
        } else {
            0.0
        };
        (mid(q), half + mesh)
    });
    let verdict = if all_fold {
        match c_err {
            Some(e) => format!(
                "the branch folds: C_ch = {:.6} ± {e:.1e}",
                c_crit.unwrap_or(f64::NAN)
            ),
            None => format!(
                "the branch folds: C_ch = {:.6} (no error bar: --no-error)",
                c_crit.unwrap_or(f64::NAN)
            ),
        }
    } else if none_fold {
        match limiting {
            Some((m, e)) => format!(
                "no steady fold: the flux saturates as the gap closes (bulge {:.4} b at Lambda = {:.5}); runs from rest settle below and choke above the limiting flux Lambda_lim = {m:.5} ± {e:.1e}{}: the channel's cutoff, reached through a nearly closed, throttled state ({LIMITING_FLUX_CAVEAT})",
                quoted.point.bulge_height,
                quoted.point.flux,
                if n == 2 {
                    ""
                } else {
                    " (no mesh error: --no-error)"
                }
            ),
            None if args.channel.limiting_flux => format!(
                "no fold: the flux still rises at bulge height {:.4} b (minimum gap {:.4} b, Lambda = {:.5}), and no run up to twice that flux was found to choke",
                quoted.point.bulge_height,
                1.0 - quoted.point.bulge_height,
                quoted.point.flux
            ),
            None => format!(
                "no steady fold: the flux still rises at bulge height {:.4} b (minimum gap {:.4} b, Lambda = {:.5}); the cell throttles to a nearly closed gap (`--limiting-flux` brackets the flux above which runs from rest choke)",
                quoted.point.bulge_height,
                1.0 - quoted.point.bulge_height,
                quoted.point.flux
            ),
        }
    } else {
        "undecided: the branch folds on one mesh and not on the other; refine the mesh".into()
    };
    let doc = ChannelFoldJson {
        geometry: "channel",
        channel_length: geometry.length,
        channel_width: geometry.width,
        side_walls: geometry.side_walls.label(),
        compressibility: slab.compressibility,
        folds: all_fold,
        c_crit,
        c_err,
        limiting_flux: limiting.map(|l| l.0),
        limiting_flux_err: limiting.map(|l| l.1),
        meshes: results,
        verdict,
    };
    if args.json {
        report::print_json(&doc)?;
    } else {
        print!("{}", text(&doc, args.timing));
    }
    Ok(())
}

fn text(doc: &ChannelFoldJson, timing: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "channel fuse L/d = {}, W/d = {}, {} side walls{} (Q_c = C_ch G b^4 W/(12 mu d^2))",
        doc.channel_length,
        doc.channel_width,
        doc.side_walls,
        if doc.compressibility == 0.0 {
            String::new()
        } else {
            format!(", slab G/K = {:.4e}", doc.compressibility)
        }
    );
    for r in &doc.meshes {
        let p = &r.point;
        let what = r.outcome_text("Lambda_c");
        let _ = write!(
            s,
            "  mesh {:<8} {what}; bulge {:.4} b at x = {:.4}, y = {:.4} (from the centre plane); gap at the side wall {:.4} b; {} unknowns, {} surface nodes",
            r.mesh, p.bulge_height, p.bulge_x, p.bulge_y, p.wall_gap, r.unknowns, r.surface_nodes
        );
        if timing {
            let _ = write!(s, "; {:.2} s", r.seconds);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "{}", doc.verdict);
    s
}

/// `softfuse table --channel [--shard i/n | --merge FILES]`.
pub(crate) fn table(args: &crate::args::TableArgs) -> Result<(), Failure> {
    use softfuse_table::channel::{ChannelRun, Shard, merge, write_merged};
    let failed = |e: softfuse_table::TableRunError| Failure::Output(e.into());
    if !args.merge.is_empty() {
        let rows = merge(&args.merge).map_err(failed)?;
        let path = write_merged(&args.out, &rows).map_err(failed)?;
        if !args.quiet {
            eprintln!("{} rows merged into {}", rows.len(), path.display());
        }
        return Ok(());
    }
    let mesh = ChannelMeshSpec::parse(args.mesh.trim())?;
    let shard = match args.shard.as_deref() {
        None => Shard::WHOLE,
        Some(text) => Shard::parse(text).map_err(Failure::Input)?,
    };
    let quiet = args.quiet;
    let progress = crate::table_progress(quiet);
    let run = ChannelRun::new(mesh, shard);
    let tables = run.run(progress).map_err(failed)?;
    let paths = tables.write(&args.out, shard).map_err(failed)?;
    if !quiet {
        for p in paths {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}
