//! softfuse-solver: the compliant Hele-Shaw cell from first principles.
//!
//! Pure numerics in the dimensionless scaling of docs/solver.md (lengths by the slab depth
//! `d`, displacements by the gap `b`, stresses by `G b/d`, flux parameter
//! `F = 12 mu Q d/(2 pi G b^4)`); no units, no I/O beyond serde types.
//!
//! * [`aspect`]: `AspectRatio`, the one type for `A` (finite, or the 2D limit `inf`);
//! * [`mesh`]: geometry (axisymmetric cell or 2D rim boundary layer) and the graded mesh;
//! * [`budget`]: the memory and time a solve will take, estimated from its mesh, and the
//!   budget every solve is checked against before it starts;
//! * [`material`]: the slab's compressibility `kappa = G/K` (0: incompressible);
//! * [`elastic`]: Taylor–Hood Q2–Q1 slab operator, sparse `L B L^T`, surface compliance
//!   `K`, and one azimuthal Fourier mode of the slab (`elastic::fourier`);
//! * `lubrication` (private): the lubrication load on the surface and its Jacobian;
//! * [`steady`]: Newton on the surface unknowns, continuation of the steady branch, fold;
//! * [`offcentre`]: the cell with an off-centre inlet (cosine modes of the slab, the flow
//!   along rays, its branch, fold and error bar; docs/offcentre.md);
//! * [`channel`]: the channel fuse, a slab in a rectangular mould under a straight gap
//!   (3D Taylor–Hood slab, Reynolds flow on its surface, branch and fold; docs/channel.md);
//! * [`disc`]: the rigid-gap reference of the off-centre flow (the image solution and
//!   finite volumes on the disc);
//! * [`compressibility`]: the branch to near contact, its flattest point, and the
//!   compressibility `kappa*` at which the fold disappears;
//! * [`observe`]: the one observer shape (progress and cancellation) of long computations;
//! * [`convergence`]: mesh-convergence studies with Richardson extrapolation, and the one
//!   error-bar rule of a fold (`FoldWithError`);
//! * [`transient`]: the time-dependent cell (spreading, steady state, choking) and the
//!   error-bar rule of a time to choke (`choke_time_with_error`);
//! * [`error`]: `SolverError`, every message naming the parameter or the state.

// Element kernels index basis functions and local nodes as the formulas in their doc
// comments do; iterator rewrites of those loops obscure the correspondence.
#![allow(clippy::needless_range_loop)]

pub mod aspect;
pub mod budget;
pub mod channel;
pub mod compressibility;
pub mod convergence;
pub mod disc;
pub mod elastic;
pub mod error;
mod lubrication;
pub mod material;
pub mod mesh;
mod newton;
pub mod observe;
pub mod offcentre;
mod quadrature;
pub mod steady;
pub mod transient;
pub mod trip;

pub use aspect::AspectRatio;
pub use error::SolverError;
pub use material::Slab;
pub use mesh::{Geometry, Grading, Mesh, MeshSpec};
pub use observe::Observe;
pub use steady::{BranchPoint, FoldResult, SteadyProblem, SteadyState};

/// Version of the solver, recorded in generated tables.
pub const SOLVER_VERSION: &str = env!("CARGO_PKG_VERSION");
