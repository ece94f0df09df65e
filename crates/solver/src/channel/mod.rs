//! The channel fuse: a slab in a rigid rectangular mould (`0 <= x <= L` along the flow,
//! `|y| <= W/2` across it, depth `d`), bonded to its base and end walls and bonded or
//! frictionless at its side walls, under a straight Hele-Shaw gap fed with a flux `q`
//! per unit width at `x = 0` and open at `x = L`. Dimensionless as the radial cell
//! (lengths by `d`, displacements by `b`, stresses by `G b/d`) with the flux parameter
//! `Lambda = 12 mu q d^2/(G b^4)`; the fold `Lambda_c` is the channel's critical
//! constant `C_ch(L/d, W/d)` of `Q_c = C_ch G b^4 W/(12 mu d^2)`.
//!
//! * [`mesh`]: geometry, side walls and the graded tensor mesh of the half channel;
//! * [`elastic`]: the 3D Taylor–Hood slab operator and its surface compliance;
//! * [`reynolds`]: the lubrication flow on the surface;
//! * [`steady`]: the coupled steady states, the branch and its fold (its results in the
//!   private `branch`);
//! * [`transient`]: the cell in time at a constant flux, to a steady state or to choking;
//! * [`estimate`]: a time run with its error bar (the finer mesh, a tenth of the tolerance);
//! * [`compressibility`]: the compressibility `kappa*` beyond which the branch does not fold.

mod branch;
pub mod compressibility;
pub mod elastic;
pub mod estimate;
pub mod mesh;
mod reynolds;
pub mod steady;
pub mod transient;

pub use estimate::{
    ChannelDrive, ChannelRunProgress, ChannelTimeStudy, ChannelTimeVerdict, ChokeBracket, StudyRun,
    channel_time_study,
};
pub use mesh::{ChannelGeometry, ChannelGrading, ChannelMesh, ChannelMeshSpec, SideWalls};
pub use steady::{
    ChannelFold, ChannelOutcome, ChannelPoint, ChannelProblem, ChannelProgress, ChannelSettings,
    ChannelState, NoFoldStop,
};
pub use transient::{
    CHANNEL_CHOKE_GAP, CHANNEL_RUN_TOLERANCE, ChannelRun, ChannelRunOutcome, ChannelRunSettings,
    ChannelSample, STEADY_FLUX_MISMATCH,
};
