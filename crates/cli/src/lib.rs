//! `softfuse`: the command-line front end (the `softfuse` binary is `main.rs`, one call
//! into [`main_with`]; the Python package calls [`json_of`]).
//!
//! Owns argument parsing, the one-line error contract (a message naming the argument and
//! what it accepts, exit code 2; a failed computation, exit code 1) and the formatting of
//! results as text, CSV, Markdown or JSON. It computes no physics: the design queries
//! (`qc`, `size`, `verify`, `profile`, the time runs of a design) are softfuse-design's,
//! the raw solver commands (`fold`, `branch`, `convergence`, `critical-compressibility`,
//! the scaled `simulate` and `characteristic`) call softfuse-solver, `table` runs
//! softfuse-table, `surrogate` reports softfuse-surrogate's fits, and the figures are
//! drawn by softfuse-plot.

mod args;
pub mod call;
mod channel_cli;
mod channel_compressibility_cli;
mod channel_design_cli;
mod channel_report;
mod channel_size_cli;
mod channel_time_cli;
mod design_cli;
mod figures_cli;
mod offcentre_cli;
mod progress;
mod report;
mod report_md;
mod solver_cli;
mod surrogate_report;
mod transient_cli;

use clap::Parser;
use softfuse_design::DesignError;
use softfuse_solver::SolverError;
use softfuse_solver::mesh::MeshSpec;
use std::process::ExitCode;

use args::{Cli, Command, TableArgs};
pub use call::{CallError, CallErrorKind, json_of};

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
            eprintln!("{}", clap_error_line(&e));
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(Failure::Solver(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
        Err(Failure::Output(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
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

/// The run's budget from `--memory-budget`/`--time-budget`, else the environment
/// (`SOFTFUSE_MEMORY_BUDGET`, `SOFTFUSE_TIME_BUDGET`), else the solver's default.
fn run_budget(
    memory: Option<&str>,
    time: Option<&str>,
) -> Result<softfuse_solver::budget::Budget, Failure> {
    use softfuse_solver::budget::Budget;
    let from_env = |name: &str| std::env::var(name).ok();
    let memory = memory
        .map(String::from)
        .or_else(|| from_env("SOFTFUSE_MEMORY_BUDGET"));
    let time = time
        .map(String::from)
        .or_else(|| from_env("SOFTFUSE_TIME_BUDGET"));
    let mut b = Budget::DEFAULT;
    if let Some(text) = memory {
        b.bytes = parse_bytes(&text).ok_or_else(|| {
            Failure::Input(format!(
                "invalid memory-budget `{}`: expected a size such as 8GB, 500MB, 2GiB, or inf",
                softfuse_solver::error::sanitised(&text)
            ))
        })?;
    }
    if let Some(text) = time {
        b.seconds = if text.trim() == "inf" {
            f64::INFINITY
        } else {
            softfuse_design::units::parse("time-budget", softfuse_design::units::Kind::Time, &text)?
        };
    }
    Ok(b)
}

/// `8GB`, `500 MB`, `2GiB`, `inf` in bytes.
fn parse_bytes(text: &str) -> Option<f64> {
    let t = text.trim();
    if t == "inf" {
        return Some(f64::INFINITY);
    }
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E'))?;
    let (number, unit) = t.split_at(split);
    let factor = match unit.trim() {
        "B" => 1.0,
        "kB" | "KB" => 1e3,
        "MB" => 1e6,
        "GB" => 1e9,
        "TB" => 1e12,
        "KiB" => 1024.0,
        "MiB" => 1024.0 * 1024.0,
        "GiB" => 1024.0 * 1024.0 * 1024.0,
        _ => return None,
    };
    let v: f64 = number.parse().ok()?;
    (v.is_finite() && v > 0.0).then_some(v * factor)
}

/// Why a command failed: bad input (exit 2), a computation that failed (exit 1), or
/// output that could not be written (exit 1).
pub(crate) enum Failure {
    Input(String),
    Solver(String),
    Output(anyhow::Error),
}

impl From<SolverError> for Failure {
    fn from(e: SolverError) -> Self {
        if e.is_input() {
            Self::Input(e.to_string())
        } else {
            Self::Solver(e.to_string())
        }
    }
}

impl From<DesignError> for Failure {
    fn from(e: DesignError) -> Self {
        if e.is_input() {
            Self::Input(e.to_string())
        } else {
            Self::Solver(e.to_string())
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

/// Evaluates a design query and prints it.
fn design_query(
    args: &design_cli::DesignArgs,
    solve: Option<(softfuse_design::Param, &str)>,
    verify_mesh: Option<(&str, bool)>,
    title: &str,
) -> Result<(), Failure> {
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    let query = args.query(solve)?;
    let mut eval = softfuse_design::evaluate(&query, surrogate)?;
    if let Some((mesh, transient)) = verify_mesh {
        verify_evaluation(&mut eval, mesh, transient, args.json)?;
    }
    if args.json {
        report::print_json(&eval.report)?;
    } else {
        print!(
            "{}",
            design_cli::text(&eval.report, args.units.system(), title)
        );
    }
    Ok(())
}

/// Verifies an evaluated design with the full solver on `mesh` (and with `transient` a
/// time run), the results put in its report; progress on stderr unless `quiet`.
pub(crate) fn verify_evaluation(
    eval: &mut softfuse_design::Evaluation,
    mesh: &str,
    transient: bool,
    quiet: bool,
) -> Result<(), Failure> {
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    {
        let spec = MeshSpec::parse(mesh.trim())?;
        use softfuse_design::verify::VerifyProgress;
        let progress = progress::Progress::start("verify", quiet);
        let v = softfuse_design::verify::verify(&eval.design, surrogate, spec, |p: &_| {
            progress.say(match *p {
                VerifyProgress::Factorising { stage } => progress::fold_message(stage, 2, None),
                VerifyProgress::Branch {
                    stage,
                    bulge_height,
                } => format!("mesh {stage}/2: branch at bulge {bulge_height:.3} b"),
                VerifyProgress::OffCentre { stage } => format!("off-centre {}", stage.progress()),
            });
            !crate::call::cancelled()
        })?;
        eval.report.verification = Some(v);
        if transient {
            // At the operating flux when it chokes (the surrogate's time is then in the
            // report to compare with), else at 1.05 Q_c.
            let ratio = eval
                .operating
                .as_ref()
                .map(|o| o.flux_ratio)
                .filter(|r| *r > 1.0)
                .unwrap_or(1.05);
            progress.say(format!(
                "time evolution at {ratio:.4} Q_c from the undeformed cell"
            ));
            eval.report.transient = Some(softfuse_design::verify::transient_check_observed(
                &eval.design,
                surrogate,
                spec,
                ratio,
                |p: &softfuse_solver::transient::Sample| {
                    progress.say(format!(
                        "time runs at {ratio:.4} Q_c: t = {} t*, min gap {:.4} b",
                        softfuse_design::units::significant(p.time, 4),
                        p.min_gap
                    ));
                    !crate::call::cancelled()
                },
            )?);
        }
        drop(progress);
    }
    Ok(())
}

/// A run's own options: its budget and its number of worker threads (0: rayon's default,
/// the number of cores or RAYON_NUM_THREADS).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunOptions {
    pub(crate) budget: softfuse_solver::budget::Budget,
    pub(crate) threads: usize,
}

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
    let budget = run_budget(cli.memory_budget.as_deref(), cli.time_budget.as_deref())?;
    Ok(RunOptions { budget, threads })
}

/// A pool of the run's `threads` workers, each carrying the run's budget.
pub(crate) fn pool_builder(options: RunOptions) -> rayon::ThreadPoolBuilder {
    let budget = options.budget;
    rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .start_handler(move |_| softfuse_solver::budget::adopt(budget))
}

/// The binary's one run: its pool is the process's (one run per process), the command
/// runs on the main thread with the run's budget.
pub(crate) fn run(cli: Cli) -> Result<(), Failure> {
    let options = run_options(&cli)?;
    pool_builder(options)
        .build_global()
        .map_err(|e| Failure::Output(anyhow::anyhow!("thread pool: {e}")))?;
    softfuse_solver::budget::with_budget(options.budget, || dispatch(cli))?
}

pub(crate) fn dispatch(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Qc(args) if args.design.channel() => channel_design_cli::qc(&args.design)?,
        Command::Qc(args) => {
            design_query(
                &args.design,
                None,
                None,
                "cutoff flux of the design (Eq. 5)",
            )?;
        }
        Command::Size(args) if args.design.channel() => channel_size_cli::size(&args)?,
        Command::Size(args) => {
            let p = args.parameter.radial()?;
            design_query(
                &args.design,
                Some((p, args.target.as_str())),
                None,
                &format!("sizing the {} for a target cutoff flux", p.name()),
            )?;
        }
        Command::Verify(args) if args.design.channel() => channel_design_cli::verify(&args)?,
        Command::Verify(args) => {
            design_query(
                &args.design,
                None,
                Some((&args.mesh, args.transient)),
                "verification of the design with the full solver",
            )?;
        }
        Command::Simulate(args) => transient_cli::simulate(args)?,
        Command::Characteristic(args) => transient_cli::characteristic(args)?,
        Command::Profile(args) => design_cli::profile(args)?,
        Command::Fold(args) => solver_cli::fold(args)?,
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
        Command::Report(args) if args.design.channel() => channel_report::report(&args)?,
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
