//! `softfuse`: the command-line front end.
//!
//! Owns argument parsing, the one-line error contract (a message naming the argument and
//! what it accepts, exit code 2) and the formatting of results as text, CSV or JSON. It
//! computes no physics: every number comes from softfuse-solver.

mod design_cli;
mod report;
mod solver_cli;
mod surrogate_report;
mod transient_cli;

use clap::{Args, Parser, Subcommand};
use softfuse_design::DesignError;
use softfuse_solver::aspect::AspectParseError;
use softfuse_solver::mesh::{DEFAULT_FAR_FIELD_LENGTH, Geometry, MeshSpec};
use softfuse_solver::{AspectRatio, Slab, SolverError, SteadyProblem};
use std::process::ExitCode;

/// Design tool for soft fluidic fuses (compliant Hele-Shaw cells that choke above a
/// critical flux).
#[derive(Debug, Parser)]
#[command(name = "softfuse", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Worker threads for the parallel work (compliance solves, table runs)
    /// [default: the number of cores].
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Cutoff flux Q_c of a design (Eq. 5 with the surrogate's C(A)); --flux adds the
    /// operating point, --tol the worst-case band.
    Qc(QcArgs),
    /// Size one parameter for a target cutoff flux: gap, modulus, viscosity (closed form),
    /// depth or radius (root find, since A changes with them).
    Size(SizeArgs),
    /// Check a design with the full solver: solver C(A) against the surrogate's.
    Verify(VerifyArgs),
    /// Fold of the steady branch: the critical constant C(A) = F_c/A (Lambda_c for A = inf).
    Fold(FoldArgs),
    /// The steady branch from F = 0 through the fold (F, Lambda, bulge height, w(0), L_BL).
    Branch(BranchArgs),
    /// Mesh-convergence study of the fold: observed order, Richardson estimate, error bars.
    Convergence(ConvergenceArgs),
    /// The slab compressibility kappa* = G/K at which the fold (the cutoff) disappears, with
    /// its error bar from the next finer mesh.
    CriticalCompressibility(CriticalCompressibilityArgs),
    /// Time evolution from the undeformed cell at a constant flux (or pressure drop):
    /// w(0), minimum gap, front r_f and outflux against time; steady state or choke time.
    Simulate(SimulateArgs),
    /// Time to choke against the overload Q/Q_c (the fuse's time-flux curve).
    Characteristic(CharacteristicArgs),
    /// Regenerate data/: the critical-constant table C(A), its metadata and the branches
    /// (--compressible: the shift of C with the slab compressibility and kappa*(A)).
    Table(TableArgs),
    /// The fitted surrogates: model, coefficients, cross-validated errors, table residuals.
    Surrogate(SurrogateArgs),
}

#[derive(Debug, Args)]
struct SurrogateArgs {
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct SimulateArgs {
    #[command(flatten)]
    slab: SlabArgs,
    /// Constant flux as a multiple of the critical flux, Q/Q_c (needs the fold first).
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["flux", "pressure_drop"])]
    flux_ratio: Option<f64>,
    /// Constant FSI parameter F (Lambda for A = inf).
    #[arg(long, allow_negative_numbers = true, conflicts_with = "pressure_drop")]
    flux: Option<f64>,
    /// Constant pressure drop (units of G b/d) from the inlet radius to the rim instead of
    /// a constant flux.
    #[arg(long, allow_negative_numbers = true)]
    pressure_drop: Option<f64>,
    /// Inlet radius for --pressure-drop (slab depths; snapped to a mesh vertex).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    inlet_radius: f64,
    /// End time (units of t* = 12 mu d^3/(G b^3)).
    #[arg(long, default_value_t = 1e6, allow_negative_numbers = true)]
    end_time: f64,
    /// Minimum gap (units of b) that counts as choked.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    choke_gap: f64,
    /// Print every step as CSV.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct CharacteristicArgs {
    #[command(flatten)]
    slab: SlabArgs,
    /// Overloads Q/Q_c (each > 1), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0], allow_negative_numbers = true)]
    ratios: Vec<f64>,
    /// Minimum gap (units of b) that counts as choked.
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    choke_gap: f64,
    /// Print CSV.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct QcArgs {
    #[command(flatten)]
    design: design_cli::DesignArgs,
}

#[derive(Debug, Args)]
struct SizeArgs {
    /// The parameter to solve for.
    #[arg(value_enum)]
    parameter: design_cli::ParamArg,
    /// The cutoff flux Q_c the design must have (e.g. 25mL/min).
    #[arg(long, allow_hyphen_values = true)]
    target: String,
    #[command(flatten)]
    design: design_cli::DesignArgs,
}

#[derive(Debug, Args)]
struct VerifyArgs {
    #[command(flatten)]
    design: design_cli::DesignArgs,
    /// Mesh of the solve (the error estimate uses the next finer one).
    #[arg(long, default_value = "default")]
    mesh: String,
    /// Also run the time evolution at 1.05 Q_c and report the choke time.
    #[arg(long)]
    transient: bool,
}

#[derive(Debug, Args)]
struct TableArgs {
    /// Directory the three files are written to.
    #[arg(long, default_value = "data")]
    out: std::path::PathBuf,
    /// Mesh of every solve (the error estimate uses the next finer one).
    #[arg(long, default_value = "default")]
    mesh: String,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
    /// Generate the compressible-slab tables instead (shift of C with kappa = G/K and
    /// the critical compressibility kappa*(A)); a few minutes on 2 cores.
    #[arg(long)]
    compressible: bool,
}

/// What every solver command needs: the slab and the mesh.
#[derive(Debug, Args)]
struct SlabArgs {
    /// Slab aspect ratio A = R_o/d, or `inf` for the 2D rim boundary layer.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    aspect: String,
    /// Mesh: coarse, default, fine, xfine, or a mapped spacing in [0.02, 1]
    /// [default: default; for convergence, the first (coarsest) mesh: coarse].
    #[arg(long)]
    mesh: Option<String>,
    /// Far-field truncation length of the 2D boundary layer (slab depths; A = inf only).
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    far_field: Option<f64>,
    /// Slab compressibility kappa = G/K (shear over bulk modulus) in [0, 0.1]
    /// [default: 0, incompressible]. Finite A only.
    #[arg(
        long,
        value_name = "KAPPA",
        allow_negative_numbers = true,
        conflicts_with = "poisson"
    )]
    compressibility: Option<f64>,
    /// Poisson ratio of the slab in [0.4516, 0.5], instead of --compressibility.
    #[arg(long, value_name = "NU", allow_negative_numbers = true)]
    poisson: Option<f64>,
}

impl SlabArgs {
    fn geometry(&self) -> Result<Geometry, SolverError> {
        let (lo, hi) = softfuse_solver::mesh::ASPECT_RATIO_RANGE;
        let aspect: AspectRatio =
            self.aspect
                .parse()
                .map_err(|e: AspectParseError| SolverError::Unparsable {
                    name: "aspect",
                    given: e.given,
                    accepted: format!("a number in [{lo}, {hi}] or inf"),
                })?;
        let AspectRatio::Finite(value) = aspect else {
            return Geometry::boundary_layer(self.far_field.unwrap_or(DEFAULT_FAR_FIELD_LENGTH));
        };
        if self.far_field.is_some() {
            return Err(SolverError::InvalidParameter {
                name: "far-field",
                value: self.far_field.unwrap_or(f64::NAN),
                accepted: "no value unless --aspect inf (the cell is bounded by its wall)".into(),
            });
        }
        Geometry::axisymmetric(value)
    }

    fn mesh(&self, default: &str) -> Result<MeshSpec, SolverError> {
        MeshSpec::parse(self.mesh.as_deref().unwrap_or(default).trim())
    }

    fn slab(&self) -> Result<Slab, SolverError> {
        match (self.compressibility, self.poisson) {
            (Some(kappa), _) => Slab::compressible(kappa),
            (None, Some(nu)) => Slab::from_poisson(nu),
            (None, None) => Ok(Slab::INCOMPRESSIBLE),
        }
    }

    /// The steady problem these arguments describe, on `default` unless `--mesh` is given.
    fn problem(&self, default: &str) -> Result<SteadyProblem, SolverError> {
        // Check every argument before paying for the factorisation.
        let (geometry, slab, mesh) = (self.geometry()?, self.slab()?, self.mesh(default)?);
        SteadyProblem::compressible(geometry, slab, mesh)
    }
}

#[derive(Debug, Args)]
struct FoldArgs {
    #[command(flatten)]
    slab: SlabArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Report the wall time of each phase.
    #[arg(long)]
    timing: bool,
    /// Skip the error estimate (the solve on the next finer mesh); c_err is then null.
    #[arg(long)]
    no_error: bool,
}

#[derive(Debug, Args)]
struct BranchArgs {
    #[command(flatten)]
    slab: SlabArgs,
    /// Trace until the bulge height (units of b) reaches this value.
    #[arg(long, default_value_t = 0.85, allow_negative_numbers = true)]
    max_bulge: f64,
    /// Print CSV (header + one row per branch point).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct CriticalCompressibilityArgs {
    /// Slab aspect ratio A = R_o/d (finite).
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    aspect: String,
    /// Mesh (the error bar uses the next finer one) [default: default].
    #[arg(long)]
    mesh: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct ConvergenceArgs {
    #[command(flatten)]
    slab: SlabArgs,
    /// Number of nested meshes, each with half the spacing of the one before.
    #[arg(long, default_value_t = 4)]
    levels: usize,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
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
            // One line: clap's message up to its usage block, joined.
            let text = e.render().to_string();
            let line: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!(
                "{}",
                if line.is_empty() {
                    "error: invalid arguments".to_string()
                } else {
                    line.join(" ")
                }
            );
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

/// Why a command failed: bad input (exit 2), a computation that failed (exit 1), or
/// output that could not be written (exit 1).
enum Failure {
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
    let surrogate = softfuse_design::surrogate::embedded();
    let query = args.query(solve)?;
    let mut eval = softfuse_design::evaluate(&query, surrogate)?;
    if let Some((mesh, transient)) = verify_mesh {
        let spec = MeshSpec::parse(mesh.trim())?;
        let quiet = args.json;
        let v = softfuse_design::verify::verify(&eval.design, surrogate, spec, |p: &_| {
            if !quiet && let softfuse_design::verify::VerifyProgress::Factorising { stage } = *p {
                eprintln!("  verify: solving the fold on mesh {stage} of 2 ...");
            }
            true
        })?;
        eval.report.verification = Some(v);
        if transient {
            if !quiet {
                eprintln!("  verify: time evolution at 1.05 Q_c ...");
            }
            eval.report.transient = Some(softfuse_design::verify::transient_check(
                &eval.design,
                surrogate,
                spec,
                1.05,
            )?);
        }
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

fn run(cli: Cli) -> Result<(), Failure> {
    if let Some(n) = cli.threads {
        if n == 0 {
            return Err(Failure::Input(
                "invalid threads = 0: expected a whole number of at least 1".into(),
            ));
        }
        // The one pool every parallel part of the run shares.
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| Failure::Output(anyhow::anyhow!("thread pool: {e}")))?;
    }
    match cli.command {
        Command::Qc(args) => {
            design_query(
                &args.design,
                None,
                None,
                "cutoff flux of the design (Eq. 5)",
            )?;
        }
        Command::Size(args) => {
            let p = args.parameter.param();
            design_query(
                &args.design,
                Some((p, args.target.as_str())),
                None,
                &format!("sizing the {} for a target cutoff flux", p.name()),
            )?;
        }
        Command::Verify(args) => {
            design_query(
                &args.design,
                None,
                Some((&args.mesh, args.transient)),
                "verification of the design with the full solver",
            )?;
        }
        Command::Simulate(args) => {
            use softfuse_solver::transient::{Supply, TransientSettings, simulate};
            let problem = args.slab.problem("default")?;
            let settings = TransientSettings {
                end_time: args.end_time,
                choke_gap: args.choke_gap,
                ..Default::default()
            };
            let mut critical = None;
            let supply = match (args.flux_ratio, args.flux, args.pressure_drop) {
                (Some(r), _, _) => {
                    if !(r.is_finite() && r > 0.0) {
                        return Err(Failure::Input(format!(
                            "invalid flux-ratio = {r}: expected a ratio Q/Q_c > 0"
                        )));
                    }
                    let fc = problem.fold()?.f_crit;
                    critical = Some(fc);
                    Supply::Flux(r * fc)
                }
                (None, Some(f), _) => Supply::Flux(f),
                (None, None, Some(p)) => Supply::PressureDrop {
                    drop: p,
                    inlet_radius: args.inlet_radius,
                },
                (None, None, None) => {
                    return Err(Failure::Input(
                        "simulate: give --flux-ratio, --flux or --pressure-drop".into(),
                    ));
                }
            };
            let run = simulate(&problem, supply, settings)?;
            let label = problem.mesh().label.clone();
            if args.csv {
                print!("{}", transient_cli::csv(&run));
            } else if args.json {
                report::print_json(&transient_cli::json(&run, critical, &label))?;
            } else {
                print!("{}", transient_cli::text(&run, critical, &label));
            }
        }
        Command::Characteristic(args) => {
            use softfuse_solver::transient::{TransientSettings, characteristic};
            let problem = args.slab.problem("default")?;
            let fc = problem.fold()?.f_crit;
            let settings = TransientSettings {
                choke_gap: args.choke_gap,
                ..Default::default()
            };
            let points = characteristic(&problem, fc, &args.ratios, settings)?;
            let label = problem.mesh().label.clone();
            if args.csv {
                print!("{}", transient_cli::characteristic_csv(&points));
            } else if args.json {
                report::print_json(&transient_cli::CharacteristicJson {
                    aspect: problem.geometry().aspect(),
                    mesh: &label,
                    critical_fsi_parameter: fc,
                    min_gap_threshold: args.choke_gap,
                    time_unit: transient_cli::TIME_UNIT,
                    points: &points,
                })?;
            } else {
                print!(
                    "{}",
                    transient_cli::characteristic_text(
                        &points,
                        &args.slab.aspect,
                        &label,
                        args.choke_gap
                    )
                );
            }
        }
        Command::Fold(args) => solver_cli::fold(args)?,
        Command::Branch(args) => solver_cli::branch(args)?,
        Command::Convergence(args) => solver_cli::convergence(args)?,
        Command::CriticalCompressibility(args) => solver_cli::critical_compressibility(args)?,
        Command::Surrogate(args) => {
            let s = softfuse_surrogate::embedded();
            if args.json {
                report::print_json(&surrogate_report::json(s).map_err(Failure::Output)?)?;
            } else {
                print!("{}", surrogate_report::text(s).map_err(Failure::Output)?);
            }
        }
        Command::Table(args) => table(args)?,
    }
    Ok(())
}

/// `softfuse table`: runs the pipeline of softfuse-table on the global pool (`--threads`),
/// progress on stderr, the paths written on stdout.
fn table(args: TableArgs) -> Result<(), Failure> {
    let mesh = MeshSpec::parse(args.mesh.trim())?;
    let quiet = args.quiet;
    let progress = |p: &softfuse_table::Progress| {
        if !quiet {
            eprintln!(
                "[{:>3}/{}] {} ({:.2} s, {:.1} s elapsed)",
                p.done, p.total, p.summary, p.seconds, p.elapsed
            );
        }
        true
    };
    let failed = |e: softfuse_table::TableRunError| Failure::Output(e.into());
    let paths = if args.compressible {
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
