//! What the channel cell's branch gives: its states and points, the fold or what the
//! branch did instead, the progress a continuation reports and its settings.

use serde::{Deserialize, Serialize};

/// One steady state of the channel cell.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChannelState {
    /// `Lambda = 12 mu q d^2 / (G b^4)`, `q = Q/W` the flux per unit width.
    pub flux: f64,
    /// Nodal surface pressure `P` (in `G b/d`), every surface node (`j * nqx + i`).
    pub pressure: Vec<f64>,
    /// Nodal surface deflection `w` (in `b`; positive into the slab), every node.
    pub deflection: Vec<f64>,
}

/// A summary of one point of the steady branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelPoint {
    pub flux: f64,
    /// `beta = -min w`: the largest bulge height (in `b`) over the surface nodes.
    pub bulge_height: f64,
    /// Where the gap is smallest: `x` and `y` (slab depths; `y` from the centre plane).
    pub bulge_x: f64,
    pub bulge_y: f64,
    /// The gap at the side wall at the bulge's `x` (in `b`): the leak path's height.
    pub wall_gap: f64,
    /// The inlet pressure averaged over the width (in `G b/d`).
    pub inlet_pressure: f64,
}

/// The fold of the channel branch: `Lambda_c` is the channel's critical constant
/// `C_ch(L/d, W/d)` of `Q_c = C_ch G b^4 W / (12 mu d^2)`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChannelFold {
    pub point: ChannelPoint,
    pub state: ChannelState,
    /// Points of the branch from rest to the fold.
    pub branch: Vec<ChannelPoint>,
    pub newton_iterations: usize,
}

/// What the branch did: it folds, or it rose to near contact without folding.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum ChannelOutcome {
    Fold(Box<ChannelFold>),
    /// The flux still rose when the bulge reached `max_bulge`: the cell throttles (its
    /// gap closes towards contact) without a fold up to there.
    NoFold {
        branch: Vec<ChannelPoint>,
        last: Box<ChannelState>,
        max_bulge: f64,
        stopped: NoFoldStop,
    },
}

/// Why a branch without a fold was traced no further.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoFoldStop {
    /// It reached [`ChannelSettings::max_bulge`].
    MaxBulge,
    /// Beyond [`ChannelSettings::resolved_bulge`], the closing gap became narrower than
    /// the mesh resolves (the continuation's steps fell below their minimum).
    Unresolved,
}

impl ChannelOutcome {
    pub fn fold(&self) -> Option<&ChannelFold> {
        match self {
            Self::Fold(f) => Some(f),
            Self::NoFold { .. } => None,
        }
    }

    pub fn branch(&self) -> &[ChannelPoint] {
        match self {
            Self::Fold(f) => &f.branch,
            Self::NoFold { branch, .. } => branch,
        }
    }

    /// The fold's point, or the last point of a branch without a fold (`None` only for
    /// an empty branch, which the continuation never returns).
    pub fn end_point(&self) -> Option<ChannelPoint> {
        match self {
            Self::Fold(f) => Some(f.point),
            Self::NoFold { branch, .. } => branch.last().copied(),
        }
    }
}

/// Progress of a channel fold.
#[derive(Debug, Clone, Copy)]
pub enum ChannelProgress {
    /// The slab is assembled, factorised and its compliance built.
    Compliance {
        unknowns: usize,
        surface_nodes: usize,
    },
    /// A point of the branch.
    Point(ChannelPoint),
}

/// Settings of the continuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelSettings {
    /// Flux of the first point (from the rigid cell's pressure).
    pub first_flux: f64,
    /// First relative step in the inlet pressure, its largest and its smallest (below
    /// which the continuation stalls).
    pub first_ratio: f64,
    pub max_ratio: f64,
    pub min_ratio: f64,
    /// Largest growth of the bulge height per step.
    pub bulge_step: f64,
    /// Bulge height up to which a fold is looked for.
    pub max_bulge: f64,
    /// Bulge height beyond which a stalled continuation is the mesh's resolution limit
    /// near contact rather than a failure: past every fold seen (the channel's folds sit
    /// at bulges of 0.58 to 0.8 on the default mesh), with the flux still rising.
    pub resolved_bulge: f64,
    /// Newton's relative tolerance on the update.
    pub tolerance: f64,
    /// The fold's bracket is closed to this relative width in inlet pressure.
    pub fold_tolerance: f64,
}

impl Default for ChannelSettings {
    fn default() -> Self {
        Self {
            first_flux: 0.05,
            first_ratio: 0.5,
            max_ratio: 1.0,
            min_ratio: 1e-7,
            bulge_step: 0.04,
            max_bulge: 0.97,
            resolved_bulge: 0.85,
            tolerance: 1e-11,
            fold_tolerance: 1e-8,
        }
    }
}
