//! One request per command: its inputs and options as data (what the CLI parses its
//! arguments into and the Python module deserialises from keyword arguments).

use crate::inputs::{ChannelInputs, DesignInputs, Parameter, SlabInputs};

/// Bulge height up to which `branch` traces unless the request says (the table's reach
/// for an incompressible slab).
pub const DEFAULT_MAX_BULGE: f64 = 0.85;

fn default_max_bulge() -> f64 {
    DEFAULT_MAX_BULGE
}

/// Points along each axis of a sweep unless the request says.
pub const DEFAULT_STEPS: usize = 31;

fn default_steps() -> usize {
    DEFAULT_STEPS
}

/// The mesh a verification runs on unless the request names one.
fn default_mesh() -> String {
    "default".into()
}

/// `qc`: the cutoff flux of a design.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct QcRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
}

/// `size`: one parameter of a design for a target cutoff flux.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct SizeRequest {
    /// The parameter to solve for.
    #[cfg_attr(feature = "cli", arg(value_enum))]
    pub parameter: Parameter,
    /// The cutoff flux Q_c the design must have (e.g. 25mL/min).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub target: String,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
}

/// `verify`: a design checked with the full solver.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct VerifyRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    /// Mesh of the solve (the error estimate uses the next finer one).
    #[cfg_attr(feature = "cli", arg(long, default_value = "default"))]
    #[serde(default = "default_mesh")]
    pub mesh: String,
    /// Also run the time evolution at 1.05 Q_c and report the choke time.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub transient: bool,
}

/// `fold`: the fold of the scaled slab's steady branch (the critical constant).
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct FoldRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub slab: SlabInputs,
    /// Print one JSON object instead of text.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(skip)]
    pub json: bool,
    /// Report the wall time of each phase.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub timing: bool,
    /// Skip the error estimate (the solve on the next finer mesh); c_err is then null.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub no_error: bool,
    /// Inlet offset from the centre, e/R_o in [0, 0.9): the non-axisymmetric cell.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "EPS", allow_negative_numbers = true)
    )]
    pub inlet_offset: Option<f64>,
    /// Cosine modes of the deflection for --inlet-offset [default: 8].
    #[cfg_attr(feature = "cli", arg(long, value_name = "M"))]
    pub modes: Option<usize>,
    /// Rays of the fluid on the half disc for --inlet-offset (more than the modes)
    /// [default: 17].
    #[cfg_attr(feature = "cli", arg(long, value_name = "N"))]
    pub rays: Option<usize>,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub channel: ChannelInputs,
}

/// `profile`: the steady deflection of a design at its operating flux, from the full
/// solver.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct ProfileRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    /// Mesh of the solve: coarse, default, fine, xfine, closure (the coarse mesh with the
    /// fine mesh's rim corner and surface), or a mapped spacing in [0.02, 0.5].
    #[cfg_attr(feature = "cli", arg(long, default_value = "default"))]
    #[serde(default = "default_mesh")]
    pub mesh: String,
    /// Print CSV (r/R_o, w/b, gap/b, r and gap in SI).
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "json"))]
    #[serde(skip)]
    pub csv: bool,
}

/// `branch`: the steady branch of the scaled slab from rest through its fold.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct BranchRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub slab: SlabInputs,
    /// Trace until the bulge height (units of b) reaches this value.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = DEFAULT_MAX_BULGE, allow_negative_numbers = true))]
    #[serde(default = "default_max_bulge")]
    pub max_bulge: f64,
    /// Print CSV (header + one row per branch point).
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "json"))]
    #[serde(skip)]
    pub csv: bool,
    /// Print one JSON object.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(skip)]
    pub json: bool,
    /// Inlet offset e/R_o in [0, 0.9): the off-centre branch, traced from rest to its
    /// fold (8 modes on 17 rays; --max-bulge does not apply).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "EPS", allow_negative_numbers = true)
    )]
    pub inlet_offset: Option<f64>,
}

/// The swept axes of `sweep` and `plot sweep`.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct SweepAxes {
    /// Input and range NAME=LOW..HIGH (gap, radius, depth, modulus, viscosity, flux, or
    /// target with --solve); give it twice for a two-input grid.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "NAME=LOW..HIGH", allow_hyphen_values = true)
    )]
    #[serde(default)]
    pub vary: Vec<String>,
    /// Points along each axis.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = DEFAULT_STEPS))]
    #[serde(default = "default_steps")]
    pub steps: usize,
    /// Space the points evenly in the logarithm.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub log: bool,
    /// Back-solve this parameter at every point (then --vary target=LOW..HIGH sweeps the
    /// target cutoff flux, as `size` would at each value).
    #[cfg_attr(feature = "cli", arg(long, value_enum))]
    pub solve: Option<Parameter>,
    /// The target cutoff flux of the back-solve when the target is not swept.
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_hyphen_values = true, requires = "solve")
    )]
    pub target: Option<String>,
}

/// `sweep`: a design's outputs over a grid of one or two inputs.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct SweepRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub axes: SweepAxes,
    /// Print CSV (SI units, one row per grid point).
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "json"))]
    #[serde(skip)]
    pub csv: bool,
    /// Also draw the sweep to this SVG or PNG file (a line for one input, a heat map for
    /// two).
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    pub plot: Option<String>,
    /// The output drawn by --plot: critical-flux, critical-constant, aspect-ratio, solved,
    /// flux-ratio, min-gap, bulge-height, choke-time, rated-flux, guaranteed-choke-flux
    /// [default: solved with --solve, else critical-flux].
    #[cfg_attr(feature = "cli", arg(long, value_name = "NAME"))]
    pub output: Option<String>,
}

/// Which figure `plot` draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum PlotKind {
    /// Steady deflection -w/b against r/R_o at --flux (full solver), roof and minimum gap
    /// marked, with a rim close-up.
    Profile,
    /// Bulge height against Q/Q_c* up to the fold (--aspects to overlay several A).
    Branch,
    /// C(A) from the table with its error bars and the surrogate, the 2D limit.
    Constant,
    /// Time to choke against the overload for the design, --flux marked.
    TimeCurrent,
    /// A sweep's output against its input(s) (--vary, --output).
    Sweep,
    /// Histogram of the sampled Q_c (--tol, --samples) with the rated and
    /// guaranteed-choke fluxes.
    Tolerance,
}

/// `plot`: one figure of a design to a file.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct PlotRequest {
    /// The figure.
    #[cfg_attr(feature = "cli", arg(value_enum))]
    pub kind: PlotKind,
    /// The file to write (.svg or .png).
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    pub out: String,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub axes: SweepAxes,
    /// The sweep output drawn (see `sweep --output`).
    #[cfg_attr(feature = "cli", arg(long, value_name = "NAME"))]
    pub output: Option<String>,
    /// Aspect ratios of the branches overlaid (comma list, e.g. 4,8.57,30) [default: the
    /// design's].
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "A,A,...", value_delimiter = ',')
    )]
    #[serde(default)]
    pub aspects: Vec<f64>,
    /// Mesh of the profile's solve: coarse, default, fine, xfine, closure, or a mapped
    /// spacing.
    #[cfg_attr(feature = "cli", arg(long, default_value = "default"))]
    #[serde(default = "default_mesh")]
    pub mesh: String,
    /// Width and height in pixels, WxH [default: the figure's own, about 900x560].
    #[cfg_attr(feature = "cli", arg(long, value_name = "WxH"))]
    pub size: Option<String>,
}

/// `report`: a design report (Markdown, its figures, its JSON) in a folder.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct ReportRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    /// Folder the report (report.md) and its figures (SVG) are written to; created if
    /// missing, files in it replaced.
    #[cfg_attr(feature = "cli", arg(long, value_name = "DIR"))]
    pub out: std::path::PathBuf,
    /// Also verify the design with the full solver (the fold with its error bar; with a
    /// --flux above Q_c, a time run too).
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub verify: bool,
    /// Mesh of the verification and the profile.
    #[cfg_attr(feature = "cli", arg(long, default_value = "default"))]
    #[serde(default = "default_mesh")]
    pub mesh: String,
}
