//! One request per command: its inputs and options as data (what the CLI parses its
//! arguments into and the Python module deserialises from keyword arguments).

use crate::inputs::{ChannelInputs, DesignInputs, Parameter, SlabInputs};

/// Bulge height up to which `branch` traces unless the request says (the table's reach
/// for an incompressible slab).
pub const DEFAULT_MAX_BULGE: f64 = 0.85;

fn default_max_bulge() -> f64 {
    DEFAULT_MAX_BULGE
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
