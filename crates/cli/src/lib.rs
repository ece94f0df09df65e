//! `softfuse`: the command-line front end (the `softfuse` binary is `main.rs`, one call
//! into [`main_with`]).
//!
//! Owns argument parsing (clap, into softfuse-app's request types where the app serves the
//! command: `qc`, `size`, `verify`, `fold`), the one-line error contract (a message naming
//! the argument and what it accepts, exit code 2; a failed computation, exit code 1) and
//! the rendering of outputs as text, CSV, Markdown or JSON. It computes no physics: the
//! app's commands, softfuse-design (`profile`, `sweep`, the time runs of a design) and
//! softfuse-solver (`branch`, `convergence`, `critical-compressibility`, the scaled
//! `simulate` and `characteristic`) do the work, `table` runs softfuse-table, `surrogate`
//! reports softfuse-surrogate's fits and softfuse-plot draws the figures.

mod args;
mod channel_cli;
mod channel_compressibility_cli;
mod channel_design_cli;
mod channel_size_cli;
mod channel_time_cli;
mod design_cli;
mod figures_cli;
mod offcentre_cli;
mod progress;
mod report;

mod solver_cli;
mod surrogate_report;
mod transient_cli;

use clap::Parser;
use softfuse_design::DesignError;
use softfuse_solver::SolverError;
use softfuse_solver::mesh::MeshSpec;
use std::process::ExitCode;

use args::{Cli, Command, TableArgs};

/// The whole `softfuse` program on the process's arguments: parse, run, print, and the
/// exit code (0 done, 1 a computation or output failed, 2 bad input).
pub fn main_with() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            let line = clap_error_line(&e);
            return failed("input", line.trim_start_matches("error: "), 2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => failed("input", &e.to_string(), 2),
        Err(Failure::Solver(e)) => failed("solver", &e.to_string(), 1),
        Err(Failure::Output(e)) => failed("output", &format!("{e:#}"), 1),
    }
}

/// Says why the command failed: the line on stderr and, when `--json` was asked for, a
/// JSON document on stdout too (`{"error": {"kind", "message", "exit_code"}}`), so that a
/// script parses the failure as it parses a result. `kind` is `input` (exit 2: the
/// arguments), `solver` (exit 1: a computation) or `output` (exit 1: writing).
fn failed(kind: &str, message: &str, code: u8) -> ExitCode {
    eprintln!("error: {message}");
    if std::env::args_os().skip(1).any(|a| a == "--json") {
        let doc = serde_json::json!({
            "error": { "kind": kind, "message": message, "exit_code": code }
        });
        println!("{doc}");
    }
    ExitCode::from(code)
}

/// A clap error in one line: its message up to the usage block, joined, with anything a
/// terminal would interpret removed.
pub(crate) fn clap_error_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let line: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    if line.is_empty() {
        "error: invalid arguments".to_string()
    } else {
        line.join(" ").chars().filter(|c| !c.is_control()).collect()
    }
}

#[cfg(test)]
mod fuzz;

/// Why a command failed: bad input (exit 2), a computation that failed (exit 1), or
/// output that could not be written (exit 1).
pub(crate) enum Failure {
    Input(String),
    Solver(String),
    Output(anyhow::Error),
}

impl From<SolverError> for Failure {
    fn from(e: SolverError) -> Self {
        softfuse_app::AppError::from(e).into()
    }
}

impl From<DesignError> for Failure {
    fn from(e: DesignError) -> Self {
        softfuse_app::AppError::from(e).into()
    }
}

impl From<softfuse_app::AppError> for Failure {
    fn from(e: softfuse_app::AppError) -> Self {
        use softfuse_app::AppError as E;
        match e {
            E::Input(m) => Self::Input(m),
            E::Solver(m) => Self::Solver(m),
            E::Cancelled => Self::Solver("cancelled".into()),
            E::Output(m) => Self::Output(anyhow::anyhow!(m)),
        }
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Self::Output(e.into())
    }
}

impl From<serde_json::Error> for Failure {
    fn from(e: serde_json::Error) -> Self {
        Self::Output(e.into())
    }
}

/// Runs `work` with a spinner labelled `what` (none when `quiet`). The binary's run has no
/// cancel token of its own (Ctrl-C ends the process), so its token is never set.
pub(crate) fn with_run<T>(
    what: &str,
    quiet: bool,
    work: impl FnOnce(softfuse_app::Run<'_>) -> Result<T, softfuse_app::AppError>,
) -> Result<T, Failure> {
    let progress = progress::Progress::start(what, quiet);
    let cancel = softfuse_app::Cancel::default();
    let out = work(softfuse_app::Run::new(&progress, &cancel));
    drop(progress);
    out.map_err(Failure::from)
}

/// The radial design report, or the channel's document, as the command prints it.
fn print_design(
    out: &impl serde::Serialize,
    json: bool,
    text: impl FnOnce() -> String,
) -> Result<(), Failure> {
    if json {
        report::print_json(out)?;
    } else {
        print!("{}", text());
    }
    Ok(())
}

use softfuse_app::RunOptions;

/// The run's options from `--threads`, `--memory-budget` and `--time-budget`.
pub(crate) fn run_options(cli: &Cli) -> Result<RunOptions, Failure> {
    let threads = match cli.threads {
        Some(0) => {
            return Err(Failure::Input(
                "invalid threads = 0: expected a whole number of at least 1".into(),
            ));
        }
        n => n.unwrap_or(0),
    };
    let budget =
        softfuse_app::run_budget(cli.memory_budget.as_deref(), cli.time_budget.as_deref())?;
    Ok(RunOptions { budget, threads })
}

/// The binary's one run: its pool is the process's (one run per process), the command
/// runs on the main thread with the run's budget.
pub(crate) fn run(cli: Cli) -> Result<(), Failure> {
    let options = run_options(&cli)?;
    options
        .pool_builder()
        .build_global()
        .map_err(|e| Failure::Output(anyhow::anyhow!("thread pool: {e}")))?;
    softfuse_solver::budget::with_budget(options.budget, || dispatch(cli))?
}

pub(crate) fn dispatch(cli: Cli) -> Result<(), Failure> {
    use softfuse_app::design::{QcOutput, SizeOutput, VerifyOutput};
    let surrogates = softfuse_design::surrogate::Surrogates::embedded();
    match cli.command {
        Command::Qc(r) => {
            let out = softfuse_app::design::qc(&r, surrogates)?;
            let sys = r.design.units.system();
            print_design(&out, r.design.json, || match &out {
                QcOutput::Radial(report) => {
                    design_cli::text(report, sys, "cutoff flux of the design (Eq. 5)")
                }
                QcOutput::Channel(c) => channel_design_cli::qc_text(c, sys),
            })?;
        }
        Command::Size(r) => {
            let out = softfuse_app::design::size(&r, surrogates)?;
            let sys = r.design.units.system();
            print_design(&out, r.design.json, || match &out {
                SizeOutput::Radial(report) => {
                    let name = r.parameter.param().map_or("", |p| p.name());
                    design_cli::text(
                        report,
                        sys,
                        &format!("sizing the {name} for a target cutoff flux"),
                    )
                }
                SizeOutput::Channel(c) => channel_size_cli::size_text(c, sys),
            })?;
        }
        Command::Verify(r) => {
            let out = with_run("verify", r.design.json, |run| {
                softfuse_app::design::verify(&r, surrogates, run)
            })?;
            let sys = r.design.units.system();
            print_design(&out, r.design.json, || match &out {
                VerifyOutput::Radial(report) => design_cli::text(
                    report,
                    sys,
                    "verification of the design with the full solver",
                ),
                VerifyOutput::Channel(c) => channel_design_cli::verify_text(c, sys),
            })?;
        }
        Command::Fold(r) => {
            use softfuse_app::fold::FoldOutput;
            let out = with_run("fold", r.json, |run| softfuse_app::fold::fold(&r, run))?;
            print_design(&out, r.json, || match &out {
                FoldOutput::Radial(f) => report::fold_text(&f.report, r.timing),
                FoldOutput::OffCentre(f) => offcentre_cli::fold_text(&f.report, r.timing),
                FoldOutput::Channel(c) => channel_cli::fold_text(c, r.timing),
            })?;
        }
        Command::Simulate(args) => transient_cli::simulate(args)?,
        Command::Characteristic(args) => transient_cli::characteristic(args)?,
        Command::Profile(args) => design_cli::profile(args)?,
        Command::Law(args) => design_cli::law(args)?,
        Command::Branch(args) => solver_cli::branch(args)?,
        Command::Convergence(args) => solver_cli::convergence(args)?,
        Command::CriticalCompressibility(args) => solver_cli::critical_compressibility(args)?,
        Command::Surrogate(args) => {
            let s = softfuse_surrogate::Surrogates::embedded();
            if args.json {
                report::print_json(&surrogate_report::json(s).map_err(Failure::Output)?)?;
            } else {
                print!("{}", surrogate_report::text(s).map_err(Failure::Output)?);
            }
        }
        Command::Table(args) => table(args)?,
        Command::Sweep(args) => figures_cli::sweep(args)?,
        Command::Plot(args) => figures_cli::plot(args)?,
        Command::Report(args) => figures_cli::report(args)?,
    }
    Ok(())
}

/// The table runs' progress: one line per finished job on stderr (none when `quiet`).
pub(crate) fn table_progress(quiet: bool) -> impl FnMut(&softfuse_table::Progress) -> bool {
    move |p: &softfuse_table::Progress| {
        if !quiet {
            eprintln!(
                "[{:>3}/{}] {} ({:.2} s, {:.1} s elapsed)",
                p.done, p.total, p.summary, p.seconds, p.elapsed
            );
        }
        true
    }
}

/// `softfuse table`: runs the pipeline of softfuse-table on the global pool (`--threads`),
/// progress on stderr, the paths written on stdout.
fn table(args: TableArgs) -> Result<(), Failure> {
    if args.channel {
        return channel_cli::table(&args);
    }
    let mesh = MeshSpec::parse(args.mesh.trim())?;
    let quiet = args.quiet;
    let progress = table_progress(quiet);
    let failed = |e: softfuse_table::TableRunError| Failure::Output(e.into());
    let paths = if args.offcentre {
        let tables = softfuse_table::offcentre::OffCentreRun::new(mesh)
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} off-centre rows in {:.1} s on {} threads (largest ratio error {:.1e})",
                tables.rows.len(),
                tables.meta.provenance.run_time_s,
                tables.meta.provenance.threads,
                tables.meta.ratio_err_max
            );
        }
        tables.write(&args.out).map_err(failed)?
    } else if args.choke {
        let tables = softfuse_table::choke::ChokeRun::new(mesh)
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} choke-time rows in {:.1} s on {} threads (largest relative error {:.1e})",
                tables.rows.len(),
                tables.meta.provenance.run_time_s,
                tables.meta.provenance.threads,
                tables.meta.t_err_max_relative
            );
        }
        tables.write(&args.out).map_err(failed)?
    } else if args.trip_law {
        let table = softfuse_table::trip_law::LawRun { mesh }
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} law states in {:.1} s on {} threads (largest errors: gap {:.1e}, pressure {:.1e})",
                table.rows.len(),
                table.meta.provenance.run_time_s,
                table.meta.provenance.threads,
                table.meta.min_gap_err_max,
                table.meta.pressure_err_max
            );
        }
        table.write(&args.out).map_err(failed)?
    } else if args.trip {
        let tables = softfuse_table::trip::TripRun { mesh }
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} throttled states and {} resets in {:.1} s on {} threads ({} overloads not reached)",
                tables.states.len(),
                tables.resets.len(),
                tables.meta.provenance.run_time_s,
                tables.meta.provenance.threads,
                tables.meta.unreached.len()
            );
        }
        tables.write(&args.out).map_err(failed)?
    } else if args.compressible {
        let tables = softfuse_table::compressible::CompressibleRun { mesh }
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} shift rows and {} kappa* rows in {:.1} s on {} threads",
                tables.shifts.len(),
                tables.cusps.len(),
                tables.meta.provenance.run_time_s,
                tables.meta.provenance.threads
            );
        }
        tables.write(&args.out).map_err(failed)?
    } else {
        let tables = softfuse_table::critical::CriticalRun::new(mesh)
            .run(progress)
            .map_err(failed)?;
        if !quiet {
            eprintln!(
                "{} rows and {} branches in {:.1} s on {} threads",
                tables.critical.len(),
                tables.branch_count(),
                tables.meta.provenance.run_time_s,
                tables.meta.provenance.threads
            );
        }
        tables.write(&args.out).map_err(failed)?
    };
    for path in paths {
        println!("{}", path.display());
    }
    Ok(())
}
