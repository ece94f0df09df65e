//! The command line as clap sees it: every command, its arguments and their help, and
//! the solver arguments' conversion to a problem (`SlabInputs`). What each command does is
//! in `main` and the `*_cli` modules.

use clap::{Args, Parser, Subcommand};
pub use softfuse_app::inputs::{ChannelInputs, DesignInputs, SlabInputs};
pub use softfuse_app::requests::{
    BranchRequest, FoldRequest, PlotRequest, ProfileRequest, QcRequest, ReportRequest, SizeRequest,
    SweepRequest, VerifyRequest,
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
    Simulate(SimulateArgs),
    /// Time to choke against the overload Q/Q_c (the fuse's time-flux curve).
    Characteristic(CharacteristicArgs),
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

/// The cell of a time run: a design in units (the design flags, as for `qc`), or with
/// `--aspect` the solver's scaled slab, whose inputs and outputs are all dimensionless.
#[derive(Debug, Args)]
pub struct TimeCellArgs {
    #[command(flatten)]
    pub design: DesignInputs,
    /// Scaled mode: the slab aspect ratio A = R_o/d (or `inf`, the 2D rim layer) instead
    /// of a design; times then in t* = 12 mu d^3/(G b^3), fluxes as F.
    #[arg(
        long,
        value_name = "A",
        allow_negative_numbers = true,
        conflicts_with_all = ["preset", "radius", "depth", "gap", "modulus", "viscosity", "bulk_modulus", "flux", "inlet_radius", "inlet_offset", "density", "tol"]
    )]
    pub aspect: Option<String>,
    /// Mesh: coarse, default, fine, xfine, closure (the coarse mesh with the fine mesh's
    /// rim corner and surface: one run to choke within 2e-4 of converged; also
    /// default-closure, ...), or a mapped spacing in [0.02, 0.5] [default: default].
    #[arg(long)]
    pub mesh: Option<String>,
    /// Far-field truncation length of the 2D boundary layer (slab depths; --aspect inf).
    #[arg(
        long,
        value_name = "L",
        allow_negative_numbers = true,
        requires = "aspect"
    )]
    pub far_field: Option<f64>,
    /// Scaled mode: slab compressibility kappa = G/K in [0, 0.1] (a design takes
    /// --bulk-modulus or --poisson).
    #[arg(
        long,
        value_name = "KAPPA",
        allow_negative_numbers = true,
        requires = "aspect",
        conflicts_with = "poisson"
    )]
    pub compressibility: Option<f64>,
    /// The channel fuse's side walls (with --channel-length/--channel-width): bonded or,
    /// scaled only, frictionless (the plane-strain channel) [default: bonded].
    #[arg(long, value_name = "WALLS")]
    pub side_walls: Option<String>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Debug, Args)]
#[command(after_help = units_help(
    "Examples:\n  softfuse simulate --preset pnas-small --flux 30mL/min\n  softfuse simulate --preset pnas-small --pressure-drop 2kPa --end-time 10min\n  softfuse simulate --aspect 8.57 --flux-ratio 1.2   (scaled: t*, F)"
))]
#[command(mut_arg("flux", |a| a.help("The run's constant flux Q (e.g. 30mL/min)")))]
#[command(mut_arg("inlet_radius", |a| a.help(
    "Radius the --pressure-drop is applied from [default: 1.5mm, the paper's port]"
)))]
#[command(mut_arg("tol", |a| a.hide(true)), mut_arg("density", |a| a.hide(true)))]
pub struct SimulateArgs {
    #[command(flatten)]
    pub cell: TimeCellArgs,
    /// Constant flux as a multiple of the solver's cutoff, Q/Q_c (either mode). A design's
    /// constant flux in units is --flux.
    #[arg(long, allow_negative_numbers = true, conflicts_with_all = ["flux", "fsi_parameter", "pressure_drop", "scaled_pressure_drop"])]
    pub flux_ratio: Option<f64>,
    /// Constant pressure drop from the inlet to the rim, with units (e.g. 2kPa); the inlet
    /// is --inlet-radius [default: 1.5mm, the paper's port].
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["flux", "aspect"])]
    pub pressure_drop: Option<String>,
    /// Stop at this time if the cell has neither choked nor settled, with units (e.g.
    /// 10min) [default: 1e6 t*].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "aspect")]
    pub end_time: Option<String>,
    /// Scaled mode: constant FSI parameter F = 12 mu Q d/(2 pi G b^4) (Lambda for A = inf
    /// and for the channel fuse, Lambda = 12 mu (Q/W) d^2/(G b^4)).
    #[arg(
        long,
        allow_negative_numbers = true,
        conflicts_with = "scaled_pressure_drop"
    )]
    pub fsi_parameter: Option<f64>,
    /// Scaled mode: constant pressure drop (units of G b/d) from --scaled-inlet-radius to
    /// the rim.
    #[arg(long, allow_negative_numbers = true, requires = "aspect")]
    pub scaled_pressure_drop: Option<f64>,
    /// Scaled mode: inlet radius of the pressure drop (slab depths; snapped to a vertex).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub scaled_inlet_radius: f64,
    /// Scaled mode: end time in units of t* = 12 mu d^3/(G b^3).
    #[arg(long, default_value_t = 1e6, allow_negative_numbers = true)]
    pub scaled_end_time: f64,
    /// The channel fuse: the run's error bar (the next finer mesh, and it at a tenth of
    /// the tolerance). The radial cell's is `characteristic --error-bar`.
    #[arg(long)]
    pub error_bar: bool,
    /// The channel fuse: draw the runs to this file (.svg or .png): the minimum gap and
    /// the inlet pressure against time.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<std::path::PathBuf>,
}

#[derive(Debug, Args)]
#[command(after_help = units_help(
    "Examples:\n  softfuse characteristic --preset pnas-small --flux 40mL/min\n  softfuse characteristic --aspect 15 --ratios 1.1,2   (scaled: t*)"
))]
#[command(mut_arg("flux", |a| a.help(
    "Operating flux Q: added to the curve when it lies above the cutoff (e.g. 40mL/min)"
)))]
#[command(
    mut_arg("tol", |a| a.hide(true)),
    mut_arg("density", |a| a.hide(true)),
    mut_arg("inlet_radius", |a| a.hide(true))
)]
pub struct CharacteristicArgs {
    #[command(flatten)]
    pub cell: TimeCellArgs,
    /// Overloads Q/Q_c (each > 1), comma-separated; a design's --flux above its cutoff
    /// adds the operating point.
    #[arg(long, value_delimiter = ',', value_parser = parse_overload, default_values_t = [1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0], allow_negative_numbers = true)]
    pub ratios: Vec<f64>,
    /// Each overload's time to choke with its error bar (scaled cell, incompressible
    /// slab): three runs on the mesh at tolerances 1e-4, 1e-5, 1e-6 and one on the next
    /// finer mesh (`softfuse_solver::transient::choke_time_with_error`); about ten times
    /// the cost of the plain curve.
    #[arg(long)]
    pub error_bar: bool,
}

/// The radial cell's default choke threshold (units of b): the choke-time study's.
pub const RADIAL_CHOKE_GAP: f64 = softfuse_solver::transient::CHOKE_THRESHOLD;

/// What the time runs share: the choke threshold and the output format (`--json` is the
/// design flags').
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Minimum gap (units of b) that counts as choked, in (0, 0.5] (the channel fuse's
    /// runs: 1e-2 unless given).
    #[arg(long, default_value_t = RADIAL_CHOKE_GAP, allow_negative_numbers = true)]
    pub choke_gap: f64,
    /// Local error per time step, relative to the deflection and the gap, in [1e-8, 1e-2]
    /// (3e-5: the time to choke's time-step error within 1.2e-4; `characteristic
    /// --error-bar` sets its own)
    #[arg(long, default_value_t = softfuse_solver::transient::DEFAULT_TOLERANCE, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Print CSV (simulate: every step; characteristic: one row per overload).
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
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

/// The units every quantity accepts (from the design crate's parser) and an example.
fn units_help(example: &str) -> String {
    use softfuse_design::units::Kind;
    let mut s = String::from("Values take units:\n");
    for (what, kind) in [
        ("lengths", Kind::Length),
        ("moduli", Kind::Pressure),
        ("viscosities", Kind::Viscosity),
        ("fluxes", Kind::Flux),
        ("densities", Kind::Density),
    ] {
        s.push_str(&format!("  {what:<12} {}\n", kind.accepted()));
    }
    s.push('\n');
    s.push_str(example);
    s
}

/// One overload `Q/Q_c` of `--ratios`: a number (the range is the solver's to check).
fn parse_overload(text: &str) -> Result<f64, String> {
    if text.trim().is_empty() {
        return Err(
            "an empty entry (two commas in a row?): expected overloads Q/Q_c > 1 separated by commas, e.g. 1.05,1.5,2"
                .into(),
        );
    }
    text.trim().parse::<f64>().map_err(|_| {
        format!(
            "`{}` is not a number: expected overloads Q/Q_c > 1 separated by commas, e.g. 1.05,1.5,2",
            softfuse_solver::error::sanitised(text)
        )
    })
}
