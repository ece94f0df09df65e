//! `softfuse sweep`, `plot` and `report`: the design queries of softfuse-design over a
//! grid, as figures (softfuse-plot) and as a report folder. Gathers computed data and
//! formats it; no physics.

use crate::Failure;
use crate::args::{PlotArgs, PlotKind, ReportArgs, SweepArgs, SweepAxesArgs};
use crate::design_cli::DesignInputs;
use softfuse_app::inputs::Parameter;
use softfuse_design::calc::Param;
use softfuse_design::series;
use softfuse_design::sweep::{self, OUTPUTS, Sweep, SweepAxis, SweepInput};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::{Evaluation, Query};
use softfuse_plot::figures::{self, Branch, ConstantRow};
use softfuse_plot::{Figure, Format};
use std::fmt::Write as _;

/// Samples drawn for a tolerance figure or a report when `--samples` is not given.
const DEFAULT_SAMPLES: usize = 100_000;

/// Points of the time–current curve drawn.
const CURVE_POINTS: usize = 80;

/// The query and axes of a sweep.
fn sweep_setup(
    design: &DesignInputs,
    axes: &SweepAxesArgs,
) -> Result<(Query, Vec<SweepAxis>), Failure> {
    if axes.vary.is_empty() || axes.vary.len() > 2 {
        return Err(Failure::Input(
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
            return Err(Failure::Input(
                "missing target: --solve needs --target Q_c or --vary target=LOW..HIGH".into(),
            ));
        }
        (None, _) => design.query(None)?,
    };
    Ok((query, parsed))
}

/// The sweep of `design` over `axes`, its query and the output to draw (`output`, or the
/// default: the solved value of a back-solve, else Q_c).
fn run_sweep(
    design: &DesignInputs,
    axes: &SweepAxesArgs,
    output: Option<&str>,
) -> Result<(Query, Sweep, String), Failure> {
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

fn check_output(name: &str) -> Result<(), Failure> {
    if OUTPUTS.contains(&name) {
        Ok(())
    } else {
        Err(Failure::Input(format!(
            "invalid output `{}`: expected one of {}",
            softfuse_solver::error::sanitised(name),
            OUTPUTS.join(", ")
        )))
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), Failure> {
    let bad = || {
        Failure::Input(format!(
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

/// Writes `figure` to `path` in the format its extension names.
pub(crate) fn write_figure(figure: &Figure, path: &str) -> Result<(), Failure> {
    Ok(softfuse_app::figure_file::write_figure(figure, path)?)
}

/// `softfuse sweep`.
pub(crate) fn sweep(args: SweepArgs) -> Result<(), Failure> {
    if args.design.channel() {
        return crate::channel_size_cli::sweep(&args);
    }
    let (query, result, name) = run_sweep(&args.design, &args.axes, args.output.as_deref())?;
    let sys = args.design.units.system();
    if let Some(path) = &args.plot {
        write_figure(
            &figures::sweep(&result, &name, query.solve_for, sys, None),
            path,
        )?;
    }
    if args.design.json {
        crate::report::print_json(&result)?;
    } else if args.csv {
        print!("{}", sweep_csv(&result, query.solve_for));
    } else {
        print!("{}", sweep_text(&result, query.solve_for, sys));
        if let Some(path) = &args.plot {
            println!("figure: {path}");
        }
    }
    Ok(())
}

fn axis_name(a: &SweepAxis) -> String {
    format!(
        "{}_{}",
        a.input.name(),
        a.unit.replace('^', "").replace('/', "_per_")
    )
}

/// The sweep as CSV (SI units; empty cells where an output does not apply).
pub(crate) fn sweep_csv(s: &Sweep, solved: Option<Param>) -> String {
    let mut out = String::new();
    let inputs: Vec<String> = s.axes.iter().map(axis_name).collect();
    let solved_col = solved.map_or("solved".to_string(), |p| {
        format!(
            "solved_{}_{}",
            p.name(),
            p.kind().si_unit().replace('.', "_")
        )
    });
    let _ = writeln!(
        out,
        "{},aspect_ratio,critical_constant,critical_flux_m3_per_s,critical_flux_error_m3_per_s,{solved_col},flux_ratio,min_gap_m,bulge_height_m,choke_time_s,choke_time_error_s,rated_flux_m3_per_s,guaranteed_choke_flux_m3_per_s,warnings,error",
        inputs.join(",")
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.9e}"));
    for p in &s.points {
        let ins: Vec<String> = p.inputs.iter().map(|v| format!("{v:.9e}")).collect();
        match &p.outputs {
            Some(o) => {
                let _ = writeln!(
                    out,
                    "{},{:.9e},{:.9e},{:.9e},{:.9e},{},{},{},{},{},{},{},{},{},",
                    ins.join(","),
                    o.aspect_ratio,
                    o.critical_constant,
                    o.critical_flux,
                    o.critical_flux_error,
                    opt(o.solved),
                    opt(o.flux_ratio),
                    opt(o.min_gap),
                    opt(o.bulge_height),
                    opt(o.choke_time),
                    opt(o.choke_time_error),
                    opt(o.rated_flux),
                    opt(o.guaranteed_choke_flux),
                    o.warnings.join(";"),
                );
            }
            None => {
                let err = p.error.clone().unwrap_or_default().replace(['"', ','], " ");
                let _ = writeln!(out, "{},,,,,,,,,,,,,,\"{err}\"", ins.join(","));
            }
        }
    }
    out
}

/// The sweep as an aligned text table in `sys` units.
fn sweep_text(s: &Sweep, solved: Option<Param>, sys: UnitSystem) -> String {
    let mut out = String::new();
    let shape: Vec<String> = s
        .axes
        .iter()
        .map(|a| {
            format!(
                "{} {} in {} {} steps",
                a.input.name(),
                units::format_range(a.input.kind(), a.low, a.high, sys),
                a.steps,
                if a.log { "log" } else { "linear" }
            )
        })
        .collect();
    let _ = writeln!(out, "sweep: {}", shape.join(" x "));
    let any = |f: &dyn Fn(&sweep::PointOutputs) -> bool| {
        s.points.iter().any(|p| p.outputs.as_ref().is_some_and(f))
    };
    let (has_op, has_gap, has_time, has_band) = (
        any(&|o| o.flux_ratio.is_some()),
        any(&|o| o.min_gap.is_some()),
        any(&|o| o.choke_time.is_some()),
        any(&|o| o.rated_flux.is_some()),
    );
    let mut header: Vec<String> = s.axes.iter().map(|a| a.input.name().to_string()).collect();
    header.extend(["A".into(), "Q_c".into(), "± band".into()]);
    if let Some(p) = solved {
        header.push(p.name().into());
    }
    if has_op {
        header.push("Q/Q_c".into());
    }
    if has_gap {
        header.push("min gap".into());
    }
    if has_time {
        header.push("chokes in".into());
    }
    if has_band {
        header.extend(["rated".into(), "sure choke".into()]);
    }
    let mut rows = vec![header];
    let mut errors = Vec::new();
    for p in &s.points {
        let mut row: Vec<String> = s
            .axes
            .iter()
            .zip(&p.inputs)
            .map(|(a, v)| units::format(a.input.kind(), *v, sys))
            .collect();
        match &p.outputs {
            Some(o) => {
                let opt =
                    |k: Kind, v: Option<f64>| v.map_or("-".into(), |v| units::format(k, v, sys));
                row.push(format!("{:.4}", o.aspect_ratio));
                row.push(units::format(Kind::Flux, o.critical_flux, sys));
                row.push(units::format(Kind::Flux, o.critical_flux_error, sys));
                if let Some(par) = solved {
                    row.push(opt(par.kind(), o.solved));
                }
                if has_op {
                    row.push(o.flux_ratio.map_or("-".into(), |r| format!("{r:.4}")));
                }
                if has_gap {
                    row.push(opt(Kind::Length, o.min_gap));
                }
                if has_time {
                    row.push(opt(Kind::Time, o.choke_time));
                }
                if has_band {
                    row.push(opt(Kind::Flux, o.rated_flux));
                    row.push(opt(Kind::Flux, o.guaranteed_choke_flux));
                }
            }
            None => {
                row.push("-".into());
                row.push("(see below)".into());
                errors.push((
                    row[..s.axes.len()].join(", "),
                    p.error.clone().unwrap_or_default(),
                ));
            }
        }
        rows.push(row);
    }
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|t| t.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for r in &rows {
        let cells: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(t, w)| format!("{t:>w$}"))
            .collect();
        let _ = writeln!(out, "  {}", cells.join("  "));
    }
    for (at, e) in errors {
        let _ = writeln!(out, "  at {at}: {e}");
    }
    out
}

/// The design query of `args`, sampling its tolerances on [`DEFAULT_SAMPLES`] when `sample`
/// asks for it and it has tolerances but no `--samples`.
fn design_query(args: &DesignInputs, sample: bool) -> Result<Query, Failure> {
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
fn evaluate(args: &DesignInputs, sample: bool) -> Result<Evaluation, Failure> {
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
fn branches(aspects: &[f64], design: Option<&Evaluation>) -> Result<Vec<Branch>, Failure> {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    aspects
        .iter()
        .map(|&a| {
            let c = match design.filter(|ev| (ev.cutoff.aspect_ratio / a - 1.0).abs() < 1e-9) {
                Some(ev) => ev.cutoff.critical_constant.value,
                None => {
                    s.critical
                        .critical_constant(a)
                        .map_err(|e| Failure::Input(e.to_string()))?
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
/// grid over them, and the 2D row.
fn constant_figure() -> Figure {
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
    figures::constant(&rows, &curve, two_d)
}

fn time_current_figure(ev: &Evaluation, sys: UnitSystem) -> Result<Figure, Failure> {
    let curve = softfuse_design::calc::time_current_curve(
        &ev.design,
        &ev.cutoff,
        CURVE_POINTS,
        softfuse_design::surrogate::Surrogates::embedded(),
    )
    .map_err(Failure::Input)?;
    let operating = ev.operating.as_ref().and_then(|o| o.choke_point());
    Ok(figures::time_current(
        &curve,
        &[],
        &ev.cutoff,
        operating,
        sys,
    ))
}

fn profile_figure(ev: &Evaluation, mesh: &str, sys: UnitSystem) -> Result<Figure, Failure> {
    let o = ev.operating.as_ref().ok_or_else(|| {
        Failure::Input("missing flux: the profile is the steady state at --flux".into())
    })?;
    if o.chokes {
        return Err(Failure::Input(format!(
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

fn tolerance_figure(ev: &Evaluation, sys: UnitSystem) -> Result<Figure, Failure> {
    let (Some(z), Some(band)) = (&ev.sampled, &ev.band) else {
        return Err(Failure::Input(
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

fn branch_figure(args: &PlotArgs) -> Result<Figure, Failure> {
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

/// `softfuse plot KIND`.
pub(crate) fn plot(args: PlotArgs) -> Result<(), Failure> {
    let sys = args.design.units.system();
    // The format first: a bad file name fails before any work.
    Format::from_path(&args.out).map_err(|e| Failure::Input(e.to_string()))?;
    let size = args.size.as_deref().map(parse_size).transpose()?;
    let mut figure = match args.kind {
        PlotKind::Constant => constant_figure(),
        PlotKind::Branch => branch_figure(&args)?,
        PlotKind::Profile => profile_figure(&evaluate(&args.design, false)?, &args.mesh, sys)?,
        PlotKind::TimeCurrent => time_current_figure(&evaluate(&args.design, false)?, sys)?,
        PlotKind::Tolerance => tolerance_figure(&evaluate(&args.design, true)?, sys)?,
        PlotKind::Sweep => {
            let (query, s, name) = run_sweep(&args.design, &args.axes, args.output.as_deref())?;
            figures::sweep(&s, &name, query.solve_for, sys, None)
        }
    };
    if let Some((w, h)) = size {
        figure = figure.sized(w, h);
    }
    write_figure(&figure, &args.out)?;
    if args.design.json {
        #[derive(serde::Serialize)]
        struct Written<'a> {
            figure: &'a str,
            format: &'a str,
        }
        let format = if args.out.to_ascii_lowercase().ends_with(".png") {
            "png"
        } else {
            "svg"
        };
        crate::report::print_json(&Written {
            figure: &args.out,
            format,
        })?;
    } else {
        println!("{}", args.out);
    }
    Ok(())
}

/// `softfuse report`: report.md, report.json and the figures in `--out`.
pub(crate) fn report(args: ReportArgs) -> Result<(), Failure> {
    let sys = args.design.units.system();
    let query = design_query(&args.design, true)?;
    let mut ev =
        softfuse_design::evaluate(&query, softfuse_design::surrogate::Surrogates::embedded())?;
    if args.verify {
        let transient = ev.operating.as_ref().is_some_and(|o| o.chokes);
        crate::with_run("verify", args.design.json, |run| {
            softfuse_app::design::verify_evaluation(
                &mut ev,
                softfuse_design::surrogate::Surrogates::embedded(),
                &args.mesh,
                transient,
                run,
            )
        })?;
    }
    let dir = &args.out;
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Output(anyhow::anyhow!("cannot create {}: {e}", dir.display())))?;
    let mut figs: Vec<(&str, String, Result<Figure, Failure>)> = vec![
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
            )
        })
        .map_err(Failure::from)
    };
    figs.push((
        "sweep-gap.svg",
        "Cutoff flux against the gap (-20 % to +25 %)".into(),
        gap_sweep,
    ));
    figs.push((
        "constant.svg",
        "The critical constant C(A) behind Eq. 5".into(),
        Ok(constant_figure()),
    ));
    let mut written = Vec::new();
    for (file, caption, fig) in figs {
        match fig.and_then(|f| {
            softfuse_plot::render(&f, Format::Svg).map_err(|e| Failure::Output(e.into()))
        }) {
            Ok(bytes) => {
                std::fs::write(dir.join(file), bytes).map_err(Failure::from)?;
                written.push((file, caption, None));
            }
            Err(Failure::Input(why)) | Err(Failure::Solver(why)) => {
                written.push((file, caption, Some(why)));
            }
            Err(e) => return Err(e),
        }
    }
    let markdown = crate::report_md::markdown(&ev, &written, args.verify, sys);
    std::fs::write(dir.join("report.md"), markdown).map_err(Failure::from)?;
    let json = serde_json::to_string_pretty(&ev.report)?;
    std::fs::write(dir.join("report.json"), json + "\n").map_err(Failure::from)?;
    if args.design.json {
        // The report's JSON document (what report.json holds) on stdout too.
        crate::report::print_json(&ev.report)?;
    } else {
        println!("{}", dir.join("report.md").display());
    }
    Ok(())
}
