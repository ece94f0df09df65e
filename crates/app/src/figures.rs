//! `sweep`, `plot` and `report`: the design queries of softfuse-design over a grid, as
//! figures (softfuse-plot) and as a report folder (Markdown, its figures, its JSON).
//! Gathers computed data; no physics.

use crate::channel::report::ChannelReportOutput;
use crate::channel::sweep::ChannelSweepOutput;
use crate::figure_file::write_figure;
use crate::inputs::{DesignInputs, Parameter};
use crate::requests::{PlotKind, PlotRequest, ReportRequest, SweepAxes, SweepRequest};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::calc::Param;
use softfuse_design::series;
use softfuse_design::sweep::{self, OUTPUTS, Sweep, SweepAxis, SweepInput};
use softfuse_design::units::{Kind, UnitSystem};
use softfuse_design::{DesignReport, Evaluation, Query};
use softfuse_plot::figures::{self, Branch, ConstantRow};
use softfuse_plot::{Figure, Format};

/// `sweep`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum SweepOutput {
    Radial(Box<RadialSweep>),
    Channel(Box<ChannelSweepOutput>),
}

/// The radial cell's sweep: the grid's outputs (its JSON document), the parameter solved
/// at each point and the figure written.
#[derive(Debug)]
pub struct RadialSweep {
    pub sweep: Sweep,
    pub solved: Option<Param>,
    pub figure: Option<String>,
}

impl Serialize for RadialSweep {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.sweep.serialize(s)
    }
}

/// `plot`'s answer: the file written and its format.
#[derive(Debug, Serialize)]
pub struct PlotOutput {
    pub figure: String,
    pub format: &'static str,
}

/// `report`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum ReportOutput {
    Radial(Box<RadialReport>),
    Channel(Box<ChannelReportOutput>),
}

/// The radial cell's report: the design report (what `report.json` holds) and where
/// `report.md` is.
#[derive(Debug)]
pub struct RadialReport {
    pub report: DesignReport,
    pub markdown: std::path::PathBuf,
}

impl Serialize for RadialReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.report.serialize(s)
    }
}

/// The fluxes a cutoff sweep marks: the operating flux and the target, when given.
fn levels(q: &softfuse_design::query::Query) -> Vec<(f64, String)> {
    [(q.flux, "operating flux Q ="), (q.target, "target Q_c =")]
        .into_iter()
        .filter_map(|(v, label)| v.map(|v| (v, label.to_string())))
        .collect()
}

/// `sweep` of the radial cell or, with the channel's inputs, of the channel fuse.
pub fn sweep(args: &SweepRequest) -> Result<SweepOutput, AppError> {
    if args.design.channel() {
        return Ok(SweepOutput::Channel(Box::new(
            crate::channel::sweep::sweep(args)?,
        )));
    }
    let (query, result, name) = run_sweep(&args.design, &args.axes, args.output.as_deref())?;
    let sys = args.design.units.system();
    if let Some(path) = &args.plot {
        write_figure(
            &figures::sweep(&result, &name, query.solve_for, sys, None, &levels(&query)),
            path,
        )?;
    }
    Ok(SweepOutput::Radial(Box::new(RadialSweep {
        sweep: result,
        solved: query.solve_for,
        figure: args.plot.clone(),
    })))
}

/// Samples drawn for a tolerance figure or a report when `--samples` is not given.
const DEFAULT_SAMPLES: usize = 100_000;

/// Points of the time–current curve drawn.
const CURVE_POINTS: usize = 80;

/// The query and axes of a sweep.
pub fn sweep_setup(
    design: &DesignInputs,
    axes: &SweepAxes,
) -> Result<(Query, Vec<SweepAxis>), AppError> {
    if axes.vary.is_empty() || axes.vary.len() > 2 {
        return Err(AppError::Input(
            "invalid vary: give one or two --vary NAME=LOW..HIGH (e.g. --vary gap=50um..200um)"
                .into(),
        ));
    }
    let parsed: Vec<SweepAxis> = axes
        .vary
        .iter()
        .map(|v| sweep::parse_axis(v, axes.steps, axes.log))
        .collect::<Result<_, _>>()?;
    let target_axis = parsed.iter().find(|a| a.input == SweepInput::Target);
    let solve = axes.solve.map(Parameter::radial).transpose()?;
    let target_text = match (&axes.target, target_axis) {
        (Some(t), _) => Some(t.clone()),
        (None, Some(a)) => Some(format!("{}m^3/s", a.low)),
        (None, None) => None,
    };
    let query = match (solve, target_text.as_deref()) {
        (Some(p), Some(t)) => design.query(Some((p, t)))?,
        (Some(_), None) => {
            return Err(AppError::Input(
                "missing target: --solve needs --target Q_c or --vary target=LOW..HIGH".into(),
            ));
        }
        (None, _) => design.query(None)?,
    };
    Ok((query, parsed))
}

/// The sweep of `design` over `axes`, its query and the output to draw (`output`, or the
/// default: the solved value of a back-solve, else Q_c).
pub fn run_sweep(
    design: &DesignInputs,
    axes: &SweepAxes,
    output: Option<&str>,
) -> Result<(Query, Sweep, String), AppError> {
    let (query, axes) = sweep_setup(design, axes)?;
    let name = output.map_or_else(|| default_output(&query).to_string(), str::to_string);
    check_output(&name)?;
    let result = sweep::sweep(
        &query,
        &axes,
        softfuse_design::surrogate::Surrogates::embedded(),
    )?;
    Ok((query, result, name))
}

fn default_output(query: &Query) -> &'static str {
    if query.solve_for.is_some() {
        "solved"
    } else {
        "critical-flux"
    }
}

fn check_output(name: &str) -> Result<(), AppError> {
    if OUTPUTS.contains(&name) {
        Ok(())
    } else {
        Err(AppError::Input(format!(
            "invalid output `{}`: expected one of {}",
            softfuse_solver::error::sanitised(name),
            OUTPUTS.join(", ")
        )))
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), AppError> {
    let bad = || {
        AppError::Input(format!(
            "invalid size `{}`: expected WIDTHxHEIGHT in pixels, each 200 to 4000 (e.g. 900x560)",
            softfuse_solver::error::sanitised(text)
        ))
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !((200..=4000).contains(&w) && (150..=4000).contains(&h)) {
        return Err(bad());
    }
    Ok((w, h))
}

/// The design query of `args`, sampling its tolerances on [`DEFAULT_SAMPLES`] when `sample`
/// asks for it and it has tolerances but no `--samples`.
fn design_query(args: &DesignInputs, sample: bool) -> Result<Query, AppError> {
    let mut q = args.query(None)?;
    if sample && q.samples.is_none() && q.has_tolerances() {
        q.samples = Some(softfuse_design::sampling::SampleSpec {
            samples: DEFAULT_SAMPLES,
            seed: softfuse_design::sampling::DEFAULT_SEED,
        });
    }
    Ok(q)
}

/// [`design_query`] evaluated.
fn evaluate(args: &DesignInputs, sample: bool) -> Result<Evaluation, AppError> {
    let q = design_query(args, sample)?;
    Ok(softfuse_design::evaluate(
        &q,
        softfuse_design::surrogate::Surrogates::embedded(),
    )?)
}

/// Points of a drawn branch.
const BRANCH_POINTS: usize = 100;

/// The branches at `aspects` from the operating-point surrogate, the design's (at its own
/// A, with its C(A, kappa), so its operating point lies on it) for an aspect ratio equal
/// to its own.
fn branches(aspects: &[f64], design: Option<&Evaluation>) -> Result<Vec<Branch>, AppError> {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    aspects
        .iter()
        .map(|&a| {
            let c = match design.filter(|ev| (ev.cutoff.aspect_ratio / a - 1.0).abs() < 1e-9) {
                Some(ev) => ev.cutoff.critical_constant.value,
                None => {
                    s.critical
                        .critical_constant(a)
                        .map_err(|e| AppError::Input(e.to_string()))?
                        .value
                }
            };
            let points = series::bulge_branch(a, c, BRANCH_POINTS, s);
            let fold = points.last().copied().unwrap_or((c, 0.0));
            Ok(Branch {
                aspect_ratio: a,
                points,
                fold,
            })
        })
        .collect()
}

/// The critical-constant figure's data: the table's finite rows, the surrogate on a log
/// grid over them, and the 2D row; with a design, its A and C(A) (with its slab's shift
/// and offset) marked.
fn constant_figure(design: Option<&Evaluation>) -> Figure {
    let s = softfuse_design::surrogate::Surrogate::embedded();
    let rows: Vec<ConstantRow> = s
        .rows()
        .iter()
        .filter(|r| r.aspect.is_finite())
        .map(|r| {
            (
                r.aspect,
                r.c_crit,
                r.c_err,
                s.critical_constant_value(r.aspect),
            )
        })
        .collect();
    let (lo, hi) = (s.min_aspect(), s.max_finite_aspect());
    let curve: Vec<(f64, f64)> = (0..=300)
        .map(|k| {
            let a = lo * (hi / lo).powf(k as f64 / 300.0);
            (a, s.critical_constant_value(a))
        })
        .collect();
    let two_d = s
        .rows()
        .iter()
        .find(|r| r.aspect.is_infinite())
        .map(|r| (r.c_crit, r.c_err));
    let mark = design.map(|ev| {
        (
            ev.cutoff.aspect_ratio,
            ev.cutoff.critical_constant.value,
            format!(
                "the design: A = {}, C = {}",
                softfuse_design::units::significant(ev.cutoff.aspect_ratio, 5),
                softfuse_design::units::significant(ev.cutoff.critical_constant.value, 6)
            ),
        )
    });
    figures::constant(&rows, &curve, two_d, mark)
}

fn time_current_figure(ev: &Evaluation, sys: UnitSystem) -> Result<Figure, AppError> {
    let curve = softfuse_design::calc::time_current_curve(
        &ev.design,
        &ev.cutoff,
        CURVE_POINTS,
        softfuse_design::surrogate::Surrogates::embedded(),
    )
    .map_err(AppError::Input)?;
    let operating = ev.operating.as_ref().and_then(|o| o.choke_point());
    Ok(figures::time_current(
        &curve,
        &[],
        &ev.cutoff,
        operating,
        sys,
    ))
}

fn profile_figure(ev: &Evaluation, mesh: &str, sys: UnitSystem) -> Result<Figure, AppError> {
    let o = ev.operating.as_ref().ok_or_else(|| {
        AppError::Input("missing flux: the profile is the steady state at --flux".into())
    })?;
    if o.chokes {
        return Err(AppError::Input(format!(
            "invalid flux: Q/Q_c = {:.4} is above the cutoff, where there is no steady profile (plot time-current instead)",
            o.flux_ratio
        )));
    }
    let spec = softfuse_solver::MeshSpec::parse(mesh.trim())?;
    if ev.design.inlet_offset > 0.0 {
        let r = softfuse_design::profile::design_rim_bulge(ev, spec)?;
        return Ok(figures::rim_bulge(&r, &ev.design, o.flux_ratio, sys));
    }
    let p = softfuse_design::profile::design_profile(ev, spec)?;
    Ok(figures::profile(&p, &ev.design, o.flux_ratio, sys))
}

fn tolerance_figure(ev: &Evaluation, sys: UnitSystem) -> Result<Figure, AppError> {
    let (Some(z), Some(band)) = (&ev.sampled, &ev.band) else {
        return Err(AppError::Input(
            "missing tol: the tolerance figure samples the tolerances; give --tol NAME=VALUE"
                .into(),
        ));
    };
    Ok(figures::tolerance(
        z,
        band,
        ev.operating.as_ref().map(|o| o.flux),
        sys,
    ))
}

fn branch_figure(args: &PlotRequest) -> Result<Figure, AppError> {
    let design = match evaluate(&args.design, false) {
        Ok(ev) => Some(ev),
        // Without a design only the --aspects are drawn; with neither, the design's error.
        Err(e) if args.aspects.is_empty() => return Err(e),
        Err(_) => None,
    };
    let aspects = match &design {
        Some(ev) if args.aspects.is_empty() => vec![ev.cutoff.aspect_ratio],
        _ => args.aspects.clone(),
    };
    let design = design.as_ref();
    // The operating point only on the design's own branch.
    let operating = design
        .filter(|ev| {
            aspects
                .iter()
                .any(|b| (ev.cutoff.aspect_ratio / b - 1.0).abs() < 1e-9)
        })
        .and_then(|ev| {
            series::operating_bulge(ev, softfuse_design::surrogate::Surrogates::embedded())
        });
    Ok(figures::branch(&branches(&aspects, design)?, operating))
}

/// `plot KIND`: the figure written to `out`.
pub fn plot(args: &PlotRequest) -> Result<PlotOutput, AppError> {
    let sys = args.design.units.system();
    // The format first: a bad file name fails before any work.
    Format::from_path(&args.out).map_err(|e| AppError::Input(e.to_string()))?;
    let size = args.size.as_deref().map(parse_size).transpose()?;
    let mut figure = match args.kind {
        PlotKind::Constant => {
            // The design is marked when one is given (and must then be valid).
            let design = if args.design.any_given() {
                Some(evaluate(&args.design, false)?)
            } else {
                None
            };
            constant_figure(design.as_ref())
        }
        PlotKind::Branch => branch_figure(args)?,
        PlotKind::Profile => profile_figure(&evaluate(&args.design, false)?, &args.mesh, sys)?,
        PlotKind::TimeCurrent => time_current_figure(&evaluate(&args.design, false)?, sys)?,
        PlotKind::Tolerance => tolerance_figure(&evaluate(&args.design, true)?, sys)?,
        PlotKind::Sweep => {
            let (query, s, name) = run_sweep(&args.design, &args.axes, args.output.as_deref())?;
            figures::sweep(&s, &name, query.solve_for, sys, None, &levels(&query))
        }
    };
    if let Some((w, h)) = size {
        figure = figure.sized(w, h);
    }
    write_figure(&figure, &args.out)?;
    let format = if args.out.to_ascii_lowercase().ends_with(".png") {
        "png"
    } else {
        "svg"
    };
    Ok(PlotOutput {
        figure: args.out.clone(),
        format,
    })
}

/// `report`: report.md, report.json and the figures in `out`.
pub fn report(args: &ReportRequest, run: Run<'_>) -> Result<ReportOutput, AppError> {
    if args.design.channel() {
        return Ok(ReportOutput::Channel(Box::new(
            crate::channel::report::report(args, run)?,
        )));
    }
    let sys = args.design.units.system();
    let query = design_query(&args.design, true)?;
    let mut ev =
        softfuse_design::evaluate(&query, softfuse_design::surrogate::Surrogates::embedded())?;
    if args.verify {
        let transient = ev.operating.as_ref().is_some_and(|o| o.chokes);
        crate::design::verify_evaluation(
            &mut ev,
            softfuse_design::surrogate::Surrogates::embedded(),
            &args.mesh,
            transient,
            run,
        )?;
    }
    let dir = &args.out;
    std::fs::create_dir_all(dir)
        .map_err(|e| AppError::Output(format!("cannot create {}: {e}", dir.display())))?;
    let mut figs: Vec<(&str, String, Result<Figure, AppError>)> = vec![
        (
            "profile.svg",
            if ev.design.inlet_offset > 0.0 {
                "Rim bulge by angle at the operating flux (off-centre solver)".into()
            } else {
                "Steady deflection at the operating flux (full solver)".into()
            },
            profile_figure(&ev, &args.mesh, sys),
        ),
        (
            "branch.svg",
            "Steady branch up to the fold".into(),
            Ok(figures::branch(
                &branches(&[ev.cutoff.aspect_ratio], Some(&ev))?,
                series::operating_bulge(&ev, softfuse_design::surrogate::Surrogates::embedded()),
            )),
        ),
        (
            "time-current.svg",
            "Time to choke against the overload".into(),
            time_current_figure(&ev, sys),
        ),
        (
            "tolerance.svg",
            "Cutoff flux over the tolerances (sampled)".into(),
            tolerance_figure(&ev, sys),
        ),
    ];
    let gap_sweep = {
        let g = ev.design.gap;
        let axis = SweepAxis {
            input: SweepInput::Param(Param::Gap),
            low: 0.8 * g,
            high: 1.25 * g,
            steps: 31,
            log: true,
            unit: Kind::Length.si_unit(),
        };
        // (A sweep does not repeat the query's sampling at its points.)
        sweep::sweep(
            &query,
            &[axis],
            softfuse_design::surrogate::Surrogates::embedded(),
        )
        .map(|s| {
            figures::sweep(
                &s,
                "critical-flux",
                None,
                sys,
                Some((g, ev.cutoff.critical_flux)),
                &levels(&query),
            )
        })
        .map_err(AppError::from)
    };
    figs.push((
        "sweep-gap.svg",
        "Cutoff flux against the gap (-20 % to +25 %)".into(),
        gap_sweep,
    ));
    figs.push((
        "constant.svg",
        "The critical constant C(A) behind Eq. 5".into(),
        Ok(constant_figure(Some(&ev))),
    ));
    let mut written = Vec::new();
    for (file, caption, fig) in figs {
        match fig.and_then(|f| {
            softfuse_plot::render(&f, Format::Svg).map_err(|e| AppError::Output(e.to_string()))
        }) {
            Ok(bytes) => {
                std::fs::write(dir.join(file), bytes).map_err(AppError::from)?;
                written.push((file, caption, None));
            }
            Err(AppError::Input(why)) | Err(AppError::Solver(why)) => {
                written.push((file, caption, Some(why)));
            }
            Err(e) => return Err(e),
        }
    }
    let markdown = crate::report_md::markdown(&ev, &written, sys);
    std::fs::write(dir.join("report.md"), markdown).map_err(AppError::from)?;
    let json =
        serde_json::to_string_pretty(&ev.report).map_err(|e| AppError::Output(e.to_string()))?;
    std::fs::write(dir.join("report.json"), json + "\n").map_err(AppError::from)?;
    Ok(ReportOutput::Radial(Box::new(RadialReport {
        report: ev.report,
        markdown: dir.join("report.md"),
    })))
}
