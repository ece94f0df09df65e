//! `softfuse sweep`, `plot` and `report` rendered: the sweep as text, CSV or JSON, the
//! paths written. softfuse-app runs them (the channel fuse's sweep and report are
//! `channel_size_cli` and `channel_report`); no physics.

use crate::Failure;
use crate::args::{PlotRequest, ReportRequest, SweepRequest};
use softfuse_design::calc::Param;
use softfuse_design::sweep::{self, Sweep, SweepAxis};
use softfuse_design::units::{self, Kind, UnitSystem};
use std::fmt::Write as _;

/// `softfuse sweep`.
pub(crate) fn sweep(args: SweepRequest) -> Result<(), Failure> {
    use softfuse_app::figures::SweepOutput;
    let out = softfuse_app::figures::sweep(&args)?;
    if args.design.json {
        crate::report::print_json(&out)?;
        return Ok(());
    }
    let sys = args.design.units.system();
    match &out {
        SweepOutput::Channel(c) => {
            print!("{}", crate::channel_size_cli::sweep_text(c, args.csv, sys));
        }
        SweepOutput::Radial(r) if args.csv => print!("{}", sweep_csv(&r.sweep, r.solved)),
        SweepOutput::Radial(r) => {
            print!("{}", sweep_text(&r.sweep, r.solved, sys));
            if let Some(path) = &r.figure {
                println!("figure: {path}");
            }
        }
    }
    Ok(())
}

/// `softfuse plot KIND`.
pub(crate) fn plot(args: PlotRequest) -> Result<(), Failure> {
    let out = softfuse_app::figures::plot(&args)?;
    if args.design.json {
        crate::report::print_json(&out)?;
    } else {
        println!("{}", out.figure);
    }
    Ok(())
}

/// `softfuse report`: report.md, report.json and the figures in `--out`.
pub(crate) fn report(args: ReportRequest) -> Result<(), Failure> {
    use softfuse_app::figures::ReportOutput;
    let out = crate::with_run("report", args.design.json, |run| {
        softfuse_app::figures::report(&args, run)
    })?;
    if args.design.json {
        // The report's JSON document (what report.json holds) on stdout too.
        crate::report::print_json(&out)?;
        return Ok(());
    }
    match &out {
        ReportOutput::Radial(r) => println!("{}", r.markdown.display()),
        ReportOutput::Channel(c) => eprintln!(
            "wrote {} (report.md, report.json and {} figures)",
            c.dir.display(),
            c.figures
        ),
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
    header.extend(["A".into(), "Q_c ± band".into()]);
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
                // The band in the cutoff's own unit.
                row.push(units::format_with_error(
                    Kind::Flux,
                    o.critical_flux,
                    o.critical_flux_error,
                    sys,
                ));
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
    for line in softfuse_app::design_text::columns(&rows, true) {
        let _ = writeln!(out, "  {line}");
    }
    for (at, e) in errors {
        let _ = writeln!(out, "  at {at}: {e}");
    }
    // The validity warnings (the CSV's `warnings` column), each with where it applies.
    let mut warned: Vec<(String, Vec<String>)> = Vec::new();
    for p in &s.points {
        let Some(o) = &p.outputs else { continue };
        let at: Vec<String> = s
            .axes
            .iter()
            .zip(&p.inputs)
            .map(|(a, v)| {
                format!(
                    "{} = {}",
                    a.input.name(),
                    units::format(a.input.kind(), *v, sys)
                )
            })
            .collect();
        for w in &o.warnings {
            match warned.iter_mut().find(|(name, _)| name == w) {
                Some((_, points)) => points.push(at.join(", ")),
                None => warned.push((w.to_string(), vec![at.join(", ")])),
            }
        }
    }
    let evaluated = s.points.iter().filter(|p| p.outputs.is_some()).count();
    for (name, points) in warned {
        let wherever = if points.len() == evaluated {
            "at every point".to_string()
        } else {
            format!("at {}", points.join("; "))
        };
        let _ = writeln!(
            out,
            "  ! {name} {wherever} (`softfuse qc` at a point says why)"
        );
    }
    out
}
