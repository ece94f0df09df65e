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

/// `law`: the fuse's law of a design, its inlet pressure against the flux through the
/// trip, from a full solve.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct LawRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    /// Trace the law with a full solve (the unstable middle branch included) instead of
    /// serving it from the tables.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub full: bool,
    /// Mesh of the full solve (default-closure resolves the throttled neck best).
    #[cfg_attr(
        feature = "cli",
        arg(long, default_value = "default", requires = "full")
    )]
    #[serde(default = "default_mesh")]
    pub mesh: String,
    /// Follow the throttled branch up to this overload Q/Q_c (compressible slab).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = DEFAULT_LAW_RATIO, allow_negative_numbers = true))]
    #[serde(default = "default_law_ratio")]
    pub max_ratio: f64,
    /// Print CSV (part, flux, Q/Q_c, pressure, minimum gap and their bands; SI), every
    /// point.
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "json"))]
    #[serde(skip)]
    pub csv: bool,
    /// Also draw the law (the hysteresis loop of pressure against flux, and the minimum
    /// gap) to this file (.svg or .png).
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    #[serde(default)]
    pub plot: Option<String>,
}

/// The highest overload a law follows by default.
pub const DEFAULT_LAW_RATIO: f64 = 3.0;

fn default_law_ratio() -> f64 {
    DEFAULT_LAW_RATIO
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

/// The radial cell's default choke threshold (units of b): the choke-time study's.
pub const RADIAL_CHOKE_GAP: f64 = softfuse_solver::transient::CHOKE_THRESHOLD;

fn default_choke_gap() -> f64 {
    RADIAL_CHOKE_GAP
}

fn default_tolerance() -> f64 {
    softfuse_solver::transient::DEFAULT_TOLERANCE
}

/// The overloads `Q/Q_c` of a time-flux curve unless the request says.
pub const DEFAULT_OVERLOADS: [f64; 10] = [1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0];

fn default_overloads() -> Vec<f64> {
    DEFAULT_OVERLOADS.to_vec()
}

/// A scaled run's pressure-drop inlet radius (slab depths) unless the request says.
pub const DEFAULT_SCALED_INLET_RADIUS: f64 = 0.1;

fn default_scaled_inlet_radius() -> f64 {
    DEFAULT_SCALED_INLET_RADIUS
}

/// A scaled run's end time (t*) unless the request says.
pub const DEFAULT_SCALED_END_TIME: f64 = 1e6;

fn default_scaled_end_time() -> f64 {
    DEFAULT_SCALED_END_TIME
}

/// The cell of a time run: a design in units (the design flags, as for `qc`), or with
/// `--aspect` the solver's scaled slab, whose inputs and outputs are all dimensionless.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct TimeCell {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub design: DesignInputs,
    /// Scaled mode: the slab aspect ratio A = R_o/d (or `inf`, the 2D rim layer) instead
    /// of a design; times then in t* = 12 mu d^3/(G b^3), fluxes as F.
    #[cfg_attr(feature = "cli", arg(
        long,
        value_name = "A",
        allow_negative_numbers = true,
        conflicts_with_all = ["preset", "radius", "depth", "gap", "modulus", "viscosity", "bulk_modulus", "flux", "inlet_radius", "inlet_offset", "density", "tol"]
    ))]
    pub aspect: Option<String>,
    /// Mesh: coarse, default, fine, xfine, closure (the coarse mesh with the fine mesh's
    /// rim corner and surface: one run to choke within 2e-4 of converged; also
    /// default-closure, ...), or a mapped spacing in [0.02, 0.5] [default: default].
    #[cfg_attr(feature = "cli", arg(long))]
    pub mesh: Option<String>,
    /// Far-field truncation length of the 2D boundary layer (slab depths; --aspect inf).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "L",
            allow_negative_numbers = true,
            requires = "aspect"
        )
    )]
    pub far_field: Option<f64>,
    /// Scaled mode: slab compressibility kappa = G/K in [0, 0.1] (a design takes
    /// --bulk-modulus or --poisson).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "KAPPA",
            allow_negative_numbers = true,
            requires = "aspect",
            conflicts_with = "poisson"
        )
    )]
    pub compressibility: Option<f64>,
    /// The channel fuse's side walls (with --channel-length/--channel-width): bonded or,
    /// scaled only, frictionless (the plane-strain channel) [default: bonded].
    #[cfg_attr(feature = "cli", arg(long, value_name = "WALLS"))]
    pub side_walls: Option<String>,
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub run: TimeRunOptions,
}

/// `simulate`: the time evolution from the undeformed cell at a constant supply.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
#[cfg_attr(feature = "cli", command(after_help = units_help(
    "Examples:\n  softfuse simulate --preset pnas-small --flux 30mL/min\n  softfuse simulate --preset pnas-small --pressure-drop 2kPa --end-time 10min\n  softfuse simulate --aspect 8.57 --flux-ratio 1.2   (scaled: t*, F)"
)))]
#[cfg_attr(feature = "cli", command(mut_arg("flux", |a| a.help("The run's constant flux Q (e.g. 30mL/min)"))))]
#[cfg_attr(feature = "cli", command(mut_arg("inlet_radius", |a| a.help(
    "Radius the --pressure-drop is applied from [default: 1.5mm, the paper's port]"
))))]
#[cfg_attr(feature = "cli", command(mut_arg("tol", |a| a.hide(true)), mut_arg("density", |a| a.hide(true))))]
pub struct SimulateRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub cell: TimeCell,
    /// Constant flux as a multiple of the solver's cutoff, Q/Q_c (either mode). A design's
    /// constant flux in units is --flux.
    #[cfg_attr(feature = "cli", arg(long, allow_negative_numbers = true, conflicts_with_all = ["flux", "fsi_parameter", "pressure_drop", "scaled_pressure_drop"]))]
    pub flux_ratio: Option<f64>,
    /// Constant pressure drop from the inlet to the rim, with units (e.g. 2kPa); the inlet
    /// is --inlet-radius [default: 1.5mm, the paper's port].
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true, conflicts_with_all = ["flux", "aspect"]))]
    pub pressure_drop: Option<String>,
    /// Stop at this time if the cell has neither choked nor settled, with units (e.g.
    /// 10min) [default: 1e6 t*].
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_hyphen_values = true, conflicts_with = "aspect")
    )]
    pub end_time: Option<String>,
    /// Start from the steady state at this flux, with units (e.g. 20mL/min), instead of
    /// the undeformed cell: an overload event on a working device (above the cutoff a
    /// compressible slab starts throttled).
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_hyphen_values = true, conflicts_with = "aspect")
    )]
    #[serde(default)]
    pub from_flux: Option<String>,
    /// What drives the cell: `flux` (an ideal flux, --flux or --flux-ratio; the default),
    /// `syringe` (a syringe pump at --flux into the --compliance of its syringe and
    /// tubing, stopping at --stall-pressure) or `source` (a pressure source of
    /// --pressure-drop behind the series --resistance).
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "aspect"))]
    #[serde(default)]
    pub supply: Option<String>,
    /// With `--supply syringe`: the compliance dV/dp of the syringe and tubing (e.g.
    /// 2uL/kPa).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    #[serde(default)]
    pub compliance: Option<String>,
    /// With `--supply syringe`: the pump stops when the inlet pressure reaches this (e.g.
    /// 200kPa).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    #[serde(default)]
    pub stall_pressure: Option<String>,
    /// With `--supply source`: the series resistance between source and cell (e.g.
    /// 10kPa/(mL/min)).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    #[serde(default)]
    pub resistance: Option<String>,
    /// Scaled mode: constant FSI parameter F = 12 mu Q d/(2 pi G b^4) (Lambda for A = inf
    /// and for the channel fuse, Lambda = 12 mu (Q/W) d^2/(G b^4)).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            allow_negative_numbers = true,
            conflicts_with = "scaled_pressure_drop"
        )
    )]
    pub fsi_parameter: Option<f64>,
    /// Scaled mode: constant pressure drop (units of G b/d) from --scaled-inlet-radius to
    /// the rim.
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_negative_numbers = true, requires = "aspect")
    )]
    pub scaled_pressure_drop: Option<f64>,
    /// Scaled mode: inlet radius of the pressure drop (slab depths; snapped to a vertex).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = DEFAULT_SCALED_INLET_RADIUS, allow_negative_numbers = true))]
    #[serde(default = "default_scaled_inlet_radius")]
    pub scaled_inlet_radius: f64,
    /// Scaled mode: end time in units of t* = 12 mu d^3/(G b^3).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = DEFAULT_SCALED_END_TIME, allow_negative_numbers = true))]
    #[serde(default = "default_scaled_end_time")]
    pub scaled_end_time: f64,
    /// The channel fuse: the run's error bar (the next finer mesh, and it at a tenth of
    /// the tolerance). The radial cell's is `characteristic --error-bar`.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub error_bar: bool,
    /// The channel fuse: draw the runs to this file (.svg or .png): the minimum gap and
    /// the inlet pressure against time.
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    pub plot: Option<std::path::PathBuf>,
}

/// `characteristic`: the time to choke against the overload (the time-flux curve).
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
#[cfg_attr(feature = "cli", command(after_help = units_help(
    "Examples:\n  softfuse characteristic --preset pnas-small --flux 40mL/min\n  softfuse characteristic --aspect 15 --ratios 1.1,2   (scaled: t*)"
)))]
#[cfg_attr(feature = "cli", command(mut_arg("flux", |a| a.help(
    "Operating flux Q: added to the curve when it lies above the cutoff (e.g. 40mL/min)"
))))]
#[cfg_attr(feature = "cli", command(
    mut_arg("tol", |a| a.hide(true)),
    mut_arg("density", |a| a.hide(true)),
    mut_arg("inlet_radius", |a| a.hide(true))
))]
pub struct CharacteristicRequest {
    #[serde(flatten)]
    #[cfg_attr(feature = "cli", command(flatten))]
    pub cell: TimeCell,
    /// Overloads Q/Q_c (each > 1), comma-separated; a design's --flux above its cutoff
    /// adds the operating point.
    #[cfg_attr(feature = "cli", arg(long, value_delimiter = ',', value_parser = parse_overload, default_values_t = DEFAULT_OVERLOADS, allow_negative_numbers = true))]
    #[serde(default = "default_overloads")]
    pub ratios: Vec<f64>,
    /// Each overload's time to choke with its error bar (scaled cell, incompressible
    /// slab): three runs on the mesh at tolerances 1e-4, 1e-5, 1e-6 and one on the next
    /// finer mesh (`softfuse_solver::transient::choke_time_with_error`); about ten times
    /// the cost of the plain curve.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub error_bar: bool,
}

/// What the time runs share: the choke threshold and the output format (`--json` is the
/// design flags').
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct TimeRunOptions {
    /// Minimum gap (units of b) that counts as choked, in (0, 0.5] (the channel fuse's
    /// runs: 1e-2 unless given).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = RADIAL_CHOKE_GAP, allow_negative_numbers = true))]
    #[serde(default = "default_choke_gap")]
    pub choke_gap: f64,
    /// Local error per time step, relative to the deflection and the gap, in [1e-8, 1e-2]
    /// (3e-5: the time to choke's time-step error within 1.2e-4; `characteristic
    /// --error-bar` sets its own)
    #[cfg_attr(feature = "cli", arg(long, default_value_t = softfuse_solver::transient::DEFAULT_TOLERANCE, allow_negative_numbers = true))]
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Print CSV (simulate: every step; characteristic: one row per overload).
    #[cfg_attr(feature = "cli", arg(long, conflicts_with = "json"))]
    #[serde(skip)]
    pub csv: bool,
}

/// The units every quantity accepts (from the design crate's parser) and an example.
pub fn units_help(example: &str) -> String {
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
pub fn parse_overload(text: &str) -> Result<f64, String> {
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
