//! The channel fuse's commands: `fold --channel-length L/d --channel-width W/d
//! [--side-walls ...]` (the fold on the requested mesh and, for its error bar, on the next
//! finer one), `table --channel` (the table in shards) and `qc --channel-length L
//! --channel-width W ...` (the cutoff from the channel surrogate); text or JSON. No
//! physics: the solver's channel module, the table crate and the design crate do the work.

use crate::Failure;
use crate::args::FoldArgs;
use crate::design_cli::{DesignArgs, f, with_error};
use crate::report;
use serde::Serialize;
use softfuse_design::DesignError;
use softfuse_design::channel_tolerance::{
    channel_samples, channel_tolerance_band, parse_channel_tolerance,
};
use softfuse_design::sampling::{DEFAULT_SEED, SampleSpec};
use softfuse_design::units::{self, Kind};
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
    fn outcome_text(&self, name: &str) -> String {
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
    if args.slab.compressibility.is_some_and(|k| k != 0.0)
        || args.slab.poisson.is_some_and(|n| n != 0.5)
    {
        return Err(Failure::Input(
            "invalid compressibility for the channel fuse: only the incompressible slab (kappa = 0, Poisson 0.5) is solved in the channel so far".into(),
        ));
    }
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
const LIMITING_FLUX_CAVEAT: &str = "its bar covers the mesh spacing, not the corner's grading, which moved it by up to 3 % at L/d = 8, W/d = 2: docs/channel.md";

pub(crate) fn solve(
    mesh: ChannelMesh,
    progress: &crate::progress::Progress,
    stage: &str,
    bracket: bool,
) -> Result<(MeshResult, ChannelFigureData), Failure> {
    let t0 = Instant::now();
    let label = mesh.spec.label();
    let surface_nodes = mesh.surface_nodes();
    let geometry = mesh.geometry;
    let problem = ChannelProblem::on_mesh(mesh, Slab::INCOMPRESSIBLE)?;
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

pub(crate) fn fold(args: &FoldArgs) -> Result<(), Failure> {
    let geometry = geometry(args)?;
    let spec = ChannelMeshSpec::parse(args.slab.mesh.as_deref().unwrap_or("default").trim())?;
    let mut specs = vec![spec];
    if !args.no_error {
        specs.push(spec.refined(1));
    }
    // Every mesh is built and checked against the budget before any work.
    let meshes = specs
        .iter()
        .map(|s| ChannelMesh::new(geometry, *s))
        .collect::<Result<Vec<_>, SolverError>>()?;
    for m in &meshes {
        m.check_within(budget::budget())?;
    }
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
        let (result, data) = solve(m, &progress, &stage, args.channel.limiting_flux)?;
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
        "channel fuse L/d = {}, W/d = {}, {} side walls (Q_c = C_ch G b^4 W/(12 mu d^2))",
        doc.channel_length, doc.channel_width, doc.side_walls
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

/// Refuses the radial cell's design flags (and `--tol` unless `takes_tolerances`) with
/// the channel fuse's flags: `what` says what the command takes besides its geometry.
pub(crate) fn refuse_radial_flags(
    a: &DesignArgs,
    takes_tolerances: bool,
    what: &str,
) -> Result<(), DesignError> {
    for (flag, given) in [
        ("radius", a.radius.is_some()),
        ("preset", a.preset.is_some()),
        ("inlet-offset", a.inlet_offset.is_some()),
        ("inlet-radius", a.inlet_radius.is_some()),
        ("bulk-modulus", a.bulk_modulus.is_some()),
        ("poisson", a.poisson.is_some()),
        ("flux", a.flux.is_some()),
        ("tol", !takes_tolerances && !a.tol.is_empty()),
        ("samples", !takes_tolerances && a.samples.is_some()),
        ("seed", !takes_tolerances && a.seed.is_some()),
    ] {
        if given {
            return Err(DesignError::Conflict {
                field: flag,
                reason: format!(
                    "--{flag} is not taken here with --channel-length/--channel-width: {what} --channel-length, --channel-width, --depth, --gap, --modulus and --viscosity (an incompressible slab, bonded side walls)"
                ),
            });
        }
    }
    Ok(())
}

/// The channel design of the design flags and the embedded channel surrogate; the radial
/// cell's flags (and the query options the channel does not take yet) are refused.
pub(crate) fn channel_inputs(
    a: &DesignArgs,
    takes_tolerances: bool,
) -> Result<
    (
        softfuse_design::channel::ChannelDesign,
        &'static softfuse_design::surrogate::channel::ChannelSurrogate,
    ),
    crate::Failure,
> {
    use softfuse_design::channel::{ChannelDesign, ChannelText};
    refuse_radial_flags(
        a,
        takes_tolerances,
        "the channel fuse's cutoff takes --tol, --samples and --seed (with qc) and",
    )?;
    let design = ChannelDesign::parse(&ChannelText {
        length: a.channel_length.as_deref(),
        width: a.channel_width.as_deref(),
        depth: a.depth.as_deref(),
        gap: a.gap.as_deref(),
        modulus: a.modulus.as_deref(),
        viscosity: a.viscosity.as_deref(),
    })?;
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| crate::Failure::Solver(e.to_string()))?;
    Ok((design, surrogate))
}

/// `softfuse qc --channel-length L --channel-width W --depth D --gap B --modulus G
/// --viscosity MU`: the channel fuse's cutoff from the channel surrogate, or why there is
/// none.
pub(crate) fn qc(a: &DesignArgs) -> Result<(), crate::Failure> {
    let (design, surrogate) = channel_inputs(a, true)?;
    let cut = design.cutoff(surrogate)?;
    let warnings = cut.warnings();
    let band = if a.tol.is_empty() {
        None
    } else {
        let tolerances = a
            .tol
            .iter()
            .flat_map(|t| t.split(','))
            .map(|t| parse_channel_tolerance(t.trim(), &design))
            .collect::<Result<Vec<_>, _>>()?;
        Some((
            channel_tolerance_band(&design, &tolerances, surrogate)?,
            tolerances,
        ))
    };
    if a.samples.is_some() && band.is_none() {
        return Err(DesignError::Missing {
            field: "tol (sampling needs at least one tolerance)",
        }
        .into());
    }
    let sampled = match (&band, a.samples) {
        (Some((b, tolerances)), Some(n)) => Some(channel_samples(
            &design,
            tolerances,
            b,
            SampleSpec {
                samples: n,
                seed: a.seed.unwrap_or(DEFAULT_SEED),
            },
            surrogate,
        )?),
        _ => None,
    };
    let band = band.map(|(b, _)| b);
    if a.json {
        crate::report::print_json(&serde_json::json!({
            "geometry": "channel",
            "side_walls": "bonded",
            "cutoff": cut,
            "tolerance": band,
            "sampled": sampled,
            "warnings": warnings,
            "units": "SI (m, Pa, Pa s, m^3/s)",
        }))?;
        return Ok(());
    }
    let sys = a.units.system();
    let mut s = String::new();
    let _ = writeln!(s, "cutoff flux of the channel fuse (bonded side walls)");
    for (name, sym, kind, v) in [
        ("length", "L", Kind::Length, design.length),
        ("width", "W", Kind::Length, design.width),
        ("depth", "d", Kind::Length, design.depth),
        ("gap", "b", Kind::Length, design.gap),
        ("modulus", "G", Kind::Pressure, design.modulus),
        ("viscosity", "mu", Kind::Viscosity, design.viscosity),
    ] {
        let _ = writeln!(s, "  {name:<10} {sym:<3} = {}", f(kind, v, sys));
    }
    let _ = writeln!(
        s,
        "aspect ratios      L/d = {:.4}, W/d = {:.4}",
        cut.length_ratio, cut.width_ratio
    );
    let _ = writeln!(
        s,
        "critical constant  C_ch      = {} ± {} (table {} + interpolation {})",
        units::significant(cut.constant.c_crit, 6),
        units::sci(cut.constant.error, 2),
        units::sci(cut.constant.table_error, 2),
        units::sci(cut.constant.fit_error, 2)
    );
    let _ = writeln!(
        s,
        "flux scale         G b^4 W/(12 mu d^2) = {}",
        f(Kind::Flux, cut.flux_scale, sys)
    );
    let _ = writeln!(
        s,
        "cutoff flux        Q_c       = {}",
        with_error(Kind::Flux, cut.cutoff, cut.cutoff_error, sys)
    );
    if let Some(b) = &band {
        let _ = writeln!(
            s,
            "over the tolerances ({} designs): Q_c from {} to {}",
            b.evaluations,
            f(Kind::Flux, b.cutoff_min.cutoff, sys),
            f(Kind::Flux, b.cutoff_max.cutoff, sys)
        );
        let _ = writeln!(
            s,
            "rated flux         no device in the box cuts off below {}",
            f(Kind::Flux, b.rated_flux, sys)
        );
        let _ = writeln!(
            s,
            "guaranteed cutoff  every device in the box cuts off above {}",
            f(Kind::Flux, b.guaranteed_choke_flux, sys)
        );
    }
    if let Some(m) = &sampled {
        let _ = writeln!(
            s,
            "sampled            {} designs (seed {}): Q_c = {} ± {} (mean ± standard deviation)",
            m.samples,
            m.seed,
            f(Kind::Flux, m.mean, sys),
            f(Kind::Flux, m.std_dev, sys)
        );
        let percentiles: Vec<String> = m
            .percentiles
            .iter()
            .map(|(p, q)| format!("P{p} {}", f(Kind::Flux, *q, sys)))
            .collect();
        let _ = writeln!(s, "                   {}", percentiles.join(", "));
        let shares: Vec<String> = m
            .sensitivity
            .iter()
            .map(|i| format!("{} {:.2}", i.input, i.first_order))
            .collect();
        let _ = writeln!(
            s,
            "variance shares    {} (first-order indices)",
            shares.join(", ")
        );
        if m.outside_band > 0 {
            let _ = writeln!(
                s,
                "  ! {} sampled designs lie outside the worst-case band",
                m.outside_band
            );
        }
    }
    if !warnings.is_empty() {
        let _ = writeln!(s, "warnings:");
        for w in &warnings {
            let _ = writeln!(s, "  ! {w}");
        }
    }
    print!("{s}");
    Ok(())
}

/// `softfuse verify --channel-length L --channel-width W ...`: the channel design's
/// fold solved at its `(L/d, W/d)` on the requested mesh and the next coarser one (the
/// table's rule: `--mesh default`, the table's own pair, is the default), against the
/// channel surrogate's answer.
pub(crate) fn verify(args: &crate::args::VerifyArgs) -> Result<(), Failure> {
    let a = &args.design;
    let (design, surrogate) = channel_inputs(a, false)?;
    let served = design.cutoff(surrogate);
    let (l, w) = design.ratios();
    let geometry = ChannelGeometry::new(l, w, SideWalls::Bonded)?;
    let requested = ChannelMeshSpec::parse(args.mesh.trim())?;
    let quoted = ChannelMeshSpec {
        level: requested.level.max(1),
        ..requested
    };
    let coarser = ChannelMeshSpec {
        level: quoted.level - 1,
        ..quoted
    };
    let meshes = [coarser, quoted]
        .iter()
        .map(|s| ChannelMesh::new(geometry, *s))
        .collect::<Result<Vec<_>, SolverError>>()?;
    for m in &meshes {
        m.check_within(budget::budget())?;
    }
    let progress = crate::progress::Progress::start("verify", a.json);
    let mut results = Vec::new();
    for (k, m) in meshes.into_iter().enumerate() {
        let stage = format!("{}/2: channel mesh {}", k + 1, m.spec.label());
        results.push(solve(m, &progress, &stage, true)?.0);
    }
    drop(progress);
    let (c, f) = (&results[0], &results[1]);
    let solver = match (c.c_crit, f.c_crit) {
        (Some(x), Some(y)) => Some((y, (x - y).abs())),
        _ => None,
    };
    let scale = design.flux_scale();
    let verdict = match (&served, solver) {
        (Ok(cut), Some((v, e))) => {
            let diff = (cut.constant.c_crit - v).abs();
            let agree = diff <= e + cut.constant.error;
            format!(
                "solver C_ch = {v:.6} ± {e:.1e} against the surrogate's {:.6} ± {:.1e}: difference {diff:.1e}, {}",
                cut.constant.c_crit,
                cut.constant.error,
                if agree {
                    "within the bars"
                } else {
                    "NOT within the bars"
                }
            )
        }
        (Ok(cut), None) => format!(
            "the surrogate serves C_ch = {:.6}, but the solver's branch does not fold on both meshes ({}): do not use the surrogate's cutoff here",
            cut.constant.c_crit,
            if f.folds {
                "the coarser one does not"
            } else {
                "the quoted one does not"
            }
        ),
        (Err(e), Some((v, err))) => format!(
            "the surrogate refuses ({e}); the solver folds at C_ch = {v:.6} ± {err:.1e} on these meshes"
        ),
        (Err(e), None) => match (c.choke_bracket, f.choke_bracket) {
            (Some(bc), Some(bf)) => {
                let mid = |b: ChokeBracket| 0.5 * (b.settles + b.chokes);
                let err = 0.5 * (bf.chokes - bf.settles) + (mid(bc) - mid(bf)).abs();
                format!(
                    "the surrogate refuses ({e}); the solver agrees there is no steady fold on both meshes, and its runs from rest choke above the limiting flux Lambda_lim = {:.5} ± {err:.1e}, Q_lim = {} ({LIMITING_FLUX_CAVEAT})",
                    mid(bf),
                    with_error(Kind::Flux, mid(bf) * scale, err * scale, a.units.system())
                )
            }
            _ => format!("the surrogate refuses ({e}); the solver agrees: no fold on both meshes"),
        },
    };
    if a.json {
        report::print_json(&serde_json::json!({
            "geometry": "channel",
            "channel_length": l,
            "channel_width": w,
            "side_walls": "bonded",
            "surrogate": served.as_ref().ok(),
            "surrogate_refusal": served.as_ref().err().map(ToString::to_string),
            "solver_c_crit": solver.map(|s| s.0),
            "solver_c_err": solver.map(|s| s.1),
            "solver_cutoff": solver.map(|s| s.0 * scale),
            "meshes": results,
            "verdict": verdict,
            "units": "SI (m^3/s)",
        }))?;
        return Ok(());
    }
    let sys = a.units.system();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "verification of the channel fuse with the full solver (L/d = {l:.4}, W/d = {w:.4}, bonded side walls)"
    );
    for r in &results {
        let what = r.outcome_text("C_ch");
        let _ = writeln!(
            s,
            "  mesh {:<8} {what}; bulge {:.4} b",
            r.mesh, r.point.bulge_height
        );
    }
    if let Some((v, e)) = solver {
        let _ = writeln!(
            s,
            "solver cutoff      Q_c       = {}",
            with_error(Kind::Flux, v * scale, e * scale, sys)
        );
    }
    let _ = writeln!(s, "{verdict}");
    print!("{s}");
    Ok(())
}
