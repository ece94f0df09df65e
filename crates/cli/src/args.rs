//! The command line as clap sees it: every command, its arguments and their help, and
//! the solver arguments' conversion to a problem (`SlabInputs`). What each command does is
//! in `main` and the `*_cli` modules.

use clap::{Args, Parser, Subcommand};
pub use softfuse_app::inputs::{ChannelInputs, SlabInputs};
use softfuse_app::requests::units_help;
pub use softfuse_app::requests::{
    BranchRequest, CharacteristicRequest, FoldRequest, LawRequest, PlotRequest, ProfileRequest,
    QcRequest, ReportRequest, SimulateRequest, SizeRequest, SweepRequest, VerifyRequest,
};

/// Design tool for soft fluidic fuses (compliant Hele-Shaw cells that choke above a
/// critical flux).
#[derive(Debug, Parser)]
#[command(name = "softfuse", version, about, long_about = None, after_help = units_help(
    "Example: softfuse qc --preset pnas-small --flux 20mL/min --tol gap=5um,modulus=10%"
))]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Worker threads for the parallel work (compliance solves, table runs)
    /// [default: the number of cores].
    #[arg(long, global = true, value_name = "N")]
    pub threads: Option<usize>,
    /// Largest estimated peak memory of one solve (e.g. 8GB, 500MB, inf); a solve
    /// estimated above it is refused before it starts [default: 4GB, or
    /// SOFTFUSE_MEMORY_BUDGET].
    #[arg(long, global = true, value_name = "SIZE")]
    pub memory_budget: Option<String>,
    /// Longest estimated wall time of one solve (e.g. 30min, 90s, inf) [default: 10min,
    /// or SOFTFUSE_TIME_BUDGET].
    #[arg(long, global = true, value_name = "TIME")]
    pub time_budget: Option<String>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Cutoff flux Q_c of a design (Eq. 5 with the surrogate's C(A)); --flux adds the
    /// operating point, --tol the worst-case band.
    #[command(after_help = units_help(
        "Example: softfuse qc --radius 30mm --depth 2mm --gap 100um --modulus 880Pa --viscosity water --flux 20mL/min"
    ))]
    Qc(QcRequest),
    /// Size one parameter for a target cutoff flux: gap, modulus, viscosity (closed form),
    /// depth or radius (root find, since A changes with them).
    #[command(after_help = units_help(
        "Example: softfuse size gap --target 25mL/min --preset pnas-small --tol gap=5um"
    ))]
    Size(SizeRequest),
    /// The steady deflection profile of a design at its operating flux (--flux), from the
    /// full solver: w/b and the gap against r/R_o (what the TUI draws).
    Profile(ProfileRequest),
    /// The fuse's law of a design: its inlet pressure against the flux through the trip
    /// (open branch, unstable middle, throttled branch), from a full solve; --csv for a
    /// circuit simulator.
    #[command(after_help = units_help(
        "Example: softfuse law --preset pnas-small --gap 95um --poisson 0.4999 --csv"
    ))]
    Law(LawRequest),
    /// Check a design with the full solver: solver C(A) against the surrogate's.
    #[command(after_help = units_help(
        "Example: softfuse verify --preset pnas-small --gap 50um --transient"
    ))]
    Verify(VerifyRequest),
    /// Fold of the steady branch: the critical constant C(A) = F_c/A (Lambda_c for A = inf).
    Fold(FoldRequest),
    /// The steady branch from F = 0 through the fold (F, Lambda, bulge height, w(0), L_BL).
    Branch(BranchRequest),
    /// Mesh-convergence study of the fold: observed order, Richardson estimate, error bars.
    Convergence(ConvergenceArgs),
    /// The slab compressibility kappa* = G/K at which the fold (the cutoff) disappears, with
    /// its error bar from the next finer mesh.
    CriticalCompressibility(CriticalCompressibilityArgs),
    /// Time evolution from the undeformed cell at a constant flux (or pressure drop):
    /// w(0), minimum gap, front r_f and outflux against time; steady state or choke time.
    Simulate(SimulateRequest),
    /// Time to choke against the overload Q/Q_c (the fuse's time-flux curve).
    Characteristic(CharacteristicRequest),
    /// Regenerate data/: the critical-constant table C(A), its metadata and the branches
    /// (--compressible: the shift of C with the slab compressibility and kappa*(A)).
    Table(TableArgs),
    /// The fitted surrogates: model, coefficients, cross-validated errors, table residuals.
    Surrogate(SurrogateArgs),
    /// Q_c and the other design outputs over a grid of one or two inputs (a design input,
    /// the operating flux, or with --solve the target cutoff of a back-solve).
    #[command(after_help = units_help(
        "Example: softfuse sweep --preset pnas-small --vary gap=50um..200um --steps 31 --log --csv"
    ))]
    Sweep(SweepRequest),
    /// A figure to an SVG or PNG file (the format from --out's extension).
    #[command(after_help = units_help(
        "Example: softfuse plot time-current --preset pnas-small --flux 40mL/min --out tc.svg"
    ))]
    Plot(PlotRequest),
    /// A design report a designer can hand on: Markdown with its figures (SVG) in a folder.
    #[command(after_help = units_help(
        "Example: softfuse report --preset pnas-small --flux 20mL/min --tol gap=normal:2um --samples 100000 --verify --out report"
    ))]
    Report(ReportRequest),
}

#[derive(Debug, Args)]
pub struct SurrogateArgs {
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct TableArgs {
    /// Directory the three files are written to.
    #[arg(long, default_value = "data")]
    pub out: std::path::PathBuf,
    /// Mesh of every solve (the error estimate uses the next finer one).
    #[arg(long, default_value = "default")]
    pub mesh: String,
    /// No progress on stderr.
    #[arg(long)]
    pub quiet: bool,
    /// Generate the compressible-slab tables instead (shift of C with kappa = G/K and
    /// the critical compressibility kappa*(A)); a few minutes on 2 cores.
    #[arg(long, conflicts_with = "choke")]
    pub compressible: bool,
    /// Generate the time-current table instead (time to choke over A and Q/Q_c with
    /// error bars, `choke_time.csv`); about 20 minutes on 2 cores.
    #[arg(long, conflicts_with = "offcentre")]
    pub choke: bool,
    /// Generate the off-centre table instead (C(A, eps) over A and the inlet offset with
    /// error bars, `offcentre.csv`); about 15 minutes on 2 cores.
    #[arg(long, conflicts_with = "compressible")]
    pub offcentre: bool,
    /// Generate the channel fuse's table instead (C_ch over L/d and W/d, bonded side
    /// walls, and the plane-strain channel per length; `channel_constant.csv`); --mesh is
    /// the error mesh (coarse, default), the table mesh one halving finer.
    #[arg(long, conflicts_with_all = ["compressible", "choke", "offcentre"])]
    pub channel: bool,
    /// Generate the compressible slab's trip tables instead (its throttled states over A,
    /// kappa/kappa* and Q/Q_c, its fold and reset; `trip.csv`, `trip_reset.csv`); use
    /// `--mesh default-closure` (the table on fine-closure); about half an hour on 2 cores.
    #[arg(long, conflicts_with_all = ["compressible", "choke", "offcentre", "channel"])]
    pub trip: bool,
    /// Generate the fuse's law table instead (the open states below the trip at fixed
    /// Q/Q_c and the reset, over the trip grid and the incompressible slab;
    /// `trip_law.csv`); use `--mesh default-closure`.
    #[arg(long, conflicts_with_all = ["compressible", "choke", "offcentre", "channel", "trip"])]
    pub trip_law: bool,
    /// With --channel: solve only shard i of n (every n-th row from the i-th), written to
    /// `channel_constant.shard-i-of-n.csv`, for spreading the run over machines.
    #[arg(long, value_name = "i/n", requires = "channel")]
    pub shard: Option<String>,
    /// With --channel: merge these shard files into `channel_constant.csv` in --out
    /// (every row of the grid exactly once) instead of solving.
    #[arg(long, value_name = "FILE", num_args = 1.., requires = "channel", conflicts_with = "shard")]
    pub merge: Vec<std::path::PathBuf>,
}

#[derive(Debug, Args)]
pub struct CriticalCompressibilityArgs {
    /// Slab aspect ratio A = R_o/d (finite); or the channel flags.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub aspect: Option<String>,
    #[command(flatten)]
    pub channel: ChannelInputs,
    /// The channel only: bracket on the requested mesh alone (no error bar).
    #[arg(long)]
    pub no_error: bool,
    /// Mesh (the error bar uses the next finer one) [default: default].
    #[arg(long)]
    pub mesh: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
#[command(mut_arg("mesh", |a| a.help(
    "The first (coarsest) of the nested meshes: coarse, default, fine, xfine, or a mapped spacing in [0.02, 0.5] [default: coarse]"
)))]
pub struct ConvergenceArgs {
    #[command(flatten)]
    pub slab: SlabInputs,
    /// Number of nested meshes, each with half the spacing of the one before.
    #[arg(long, default_value_t = 4)]
    pub levels: usize,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}
