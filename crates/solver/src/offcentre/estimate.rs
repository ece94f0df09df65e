//! The off-centre fold with its error bar: the quoted value and what it was compared with.
//!
//! Owns the rule. The quoted `C(A, eps)` is the fold on the next finer mesh (as for
//! `C(A)`, [`crate::convergence`]) at the requested angular resolution; its bar is the
//! change from the requested mesh to the finer one plus the change from the requested
//! angular resolution to twice as many modes and rays (measured on the requested mesh).
//! At A = 8.57, eps = 0.2 (docs/offcentre.md) the mesh term is 1.4e-4 of C and the
//! angular one 3.5e-6.

use super::{AngularResolution, OffCentreFold, OffCentreProblem};
use crate::error::SolverError;
use crate::mesh::MeshSpec;
use serde::{Deserialize, Serialize};

/// The quoted off-centre fold and its error bar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffCentreFoldWithError {
    /// The quoted fold: the finer mesh's, at the requested angular resolution.
    pub quoted: OffCentreFold,
    /// The error bar of `quoted.c_crit`: `mesh_change + angular_change`.
    pub c_err: f64,
    /// `|C(finer mesh) - C(requested mesh)|`.
    pub mesh_change: f64,
    /// `|C(2M, 2N - 1) - C(M, N)|` on the requested mesh.
    pub angular_change: f64,
    /// The fold on the requested mesh.
    pub requested: OffCentreFold,
    /// The fold on the requested mesh with twice the modes and rays.
    pub doubled: OffCentreFold,
}

/// What an error-bar run is doing, for a progress line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EstimateStage {
    /// The requested mesh and resolution.
    Requested,
    /// Twice the modes and rays.
    Doubled,
    /// The next finer mesh.
    Finer,
}

impl EstimateStage {
    /// How many stages an error-bar run has.
    pub const COUNT: usize = 3;

    /// The stage's place in the run, 1 to [`Self::COUNT`].
    pub fn number(self) -> usize {
        match self {
            Self::Requested => 1,
            Self::Doubled => 2,
            Self::Finer => 3,
        }
    }

    /// `n/3: what it solves`, for a progress line.
    pub fn progress(self) -> String {
        format!("{}/{}: {}", self.number(), Self::COUNT, self.describe())
    }

    /// What the stage solves, for a progress line.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Requested => "the fold on the requested mesh",
            Self::Doubled => "the fold with twice the modes and rays",
            Self::Finer => "the fold on the next finer mesh",
        }
    }
}

/// The fold at `(aspect_ratio, offset)` on `spec` and `resolution` with its error bar;
/// `progress` hears each stage as it starts.
pub fn fold_with_error(
    aspect_ratio: f64,
    offset: f64,
    spec: MeshSpec,
    resolution: AngularResolution,
    mut progress: impl FnMut(EstimateStage),
) -> Result<OffCentreFoldWithError, SolverError> {
    let doubled_resolution = AngularResolution {
        modes: 2 * resolution.modes,
        rays: 2 * resolution.rays - 1,
    };
    // Check every argument before the first solve.
    doubled_resolution.check()?;
    progress(EstimateStage::Requested);
    let requested = OffCentreProblem::new(aspect_ratio, offset, spec, resolution)?.fold()?;
    progress(EstimateStage::Doubled);
    // Started just below the requested resolution's fold (its higher modes zero).
    let doubled = OffCentreProblem::new(aspect_ratio, offset, spec, doubled_resolution)?
        .fold_near(Some(&requested))?;
    progress(EstimateStage::Finer);
    let quoted =
        OffCentreProblem::new(aspect_ratio, offset, spec.refined(1), resolution)?.fold()?;
    let mesh_change = (quoted.c_crit - requested.c_crit).abs();
    let angular_change = (doubled.c_crit - requested.c_crit).abs();
    Ok(OffCentreFoldWithError {
        quoted,
        c_err: mesh_change + angular_change,
        mesh_change,
        angular_change,
        requested,
        doubled,
    })
}
