//! The channel's critical compressibility: the `kappa* = G/K` beyond which its steady
//! branch no longer folds. For `kappa < kappa*` the branch folds and then turns back up
//! (as the radial cell's, see [`crate::compressibility`]); the two turning points merge
//! at `kappa*`. Each slab is a fresh operator (the pressure block depends on `kappa`), so
//! the root is bracketed by bisection in `log kappa` on whether the branch folds, between
//! a slab that folds and one that does not. The fold's detection is the continuation's
//! (a sign change of `dLambda/dP`): a fold shallower than one continuation step near the
//! cusp would be missed, so the search steps finer than the fold does ([`cusp_settings`]).

use super::mesh::ChannelMesh;
use super::steady::{ChannelOutcome, ChannelProblem, ChannelProgress, ChannelSettings};
use crate::error::SolverError;
use crate::material::{MAX_COMPRESSIBILITY, Slab};
use crate::observe::Observe;
use serde::{Deserialize, Serialize};

/// The continuation's settings for the search: a quarter of the fold's bulge step, so
/// that the shallow fold near the cusp is not stepped over (a smaller step still does
/// not move the bracket: the solver's test, docs/channel.md).
pub fn cusp_settings() -> ChannelSettings {
    ChannelSettings {
        bulge_step: 0.01,
        ..ChannelSettings::default()
    }
}

/// First compressibility tried above the incompressible slab (where every channel that
/// folds at `kappa = 0` measured so far has lost its fold: docs/channel.md).
const FIRST_UPPER: f64 = 1e-3;

/// The bracket of `kappa*` on one mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompressibilityBracket {
    /// The mesh's label.
    pub mesh: String,
    /// The largest `kappa` tried whose branch folds (0: only the incompressible slab).
    pub folds_at: f64,
    /// `Lambda_c` there, and where its bulge sits across the width (`y` from the centre
    /// plane, slab depths; the half-width is the side wall).
    pub fold_flux: f64,
    pub fold_bulge_y: f64,
    /// The smallest `kappa` tried whose branch does not fold.
    pub no_fold_at: f64,
    /// Every slab tried: `(kappa, Lambda_c or None)`, in the order tried.
    pub tried: Vec<(f64, Option<f64>)>,
}

impl CompressibilityBracket {
    /// The bracket's geometric middle (its upper end's tenth when the lower end is 0).
    pub fn middle(&self) -> f64 {
        if self.folds_at > 0.0 {
            (self.folds_at * self.no_fold_at).sqrt()
        } else {
            0.1 * self.no_fold_at
        }
    }
}

/// What the search reports while it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CompressibilityProgress {
    /// The slab `kappa` is being traced.
    Trying(f64),
    /// A point of its branch (the flux and the bulge height there).
    Point { kappa: f64, flux: f64, bulge: f64 },
    /// Its branch folds (at `Lambda_c`) or does not.
    Traced { kappa: f64, fold: Option<f64> },
}

/// Brackets `kappa*` on `mesh` (with the continuation's `settings`) until the bracket's ratio is below `1 + tolerance`
/// (`tolerance` in `[1e-3, 1]`). `Ok(None)` if the incompressible slab does not fold;
/// an error if the branch still folds at the largest compressibility the solver takes.
pub fn critical_compressibility(
    mesh: &ChannelMesh,
    settings: ChannelSettings,
    tolerance: f64,
    observer: &mut impl Observe<CompressibilityProgress>,
) -> Result<Option<CompressibilityBracket>, SolverError> {
    if !(tolerance.is_finite() && (1e-3..=1.0).contains(&tolerance)) {
        return Err(SolverError::InvalidParameter {
            name: "tolerance",
            value: tolerance,
            accepted: "a relative bracket width in [1e-3, 1]".into(),
        });
    }
    let mut tried = Vec::new();
    let mut fold_at = |kappa: f64| -> Result<Option<(f64, f64)>, SolverError> {
        if !observer.observe(&CompressibilityProgress::Trying(kappa)) {
            return Err(SolverError::Cancelled);
        }
        let problem = ChannelProblem::on_mesh(mesh.clone(), Slab::compressible(kappa)?)?
            .with_settings(settings);
        let outcome = problem.fold(&mut |e: &ChannelProgress| match e {
            ChannelProgress::Point(p) => observer.observe(&CompressibilityProgress::Point {
                kappa,
                flux: p.flux,
                bulge: p.bulge_height,
            }),
            ChannelProgress::Compliance { .. } => true,
        })?;
        let fold = match outcome {
            ChannelOutcome::Fold(f) => Some((f.point.flux, f.point.bulge_y)),
            ChannelOutcome::NoFold { .. } => None,
        };
        let flux = fold.map(|f| f.0);
        tried.push((kappa, flux));
        if !observer.observe(&CompressibilityProgress::Traced { kappa, fold: flux }) {
            return Err(SolverError::Cancelled);
        }
        Ok(fold)
    };
    let Some(mut fold) = fold_at(0.0)? else {
        return Ok(None);
    };
    let mut lo = 0.0;
    let mut hi = FIRST_UPPER;
    // Raise the upper end until its branch does not fold.
    loop {
        match fold_at(hi)? {
            None => break,
            Some(f) if hi < MAX_COMPRESSIBILITY => {
                (lo, fold) = (hi, f);
                hi = (10.0 * hi).min(MAX_COMPRESSIBILITY);
            }
            Some(_) => return Err(SolverError::FoldsThroughout { kappa: hi }),
        }
    }
    while lo == 0.0 || hi / lo > 1.0 + tolerance {
        let mid = if lo == 0.0 {
            hi / 10.0
        } else {
            (lo * hi).sqrt()
        };
        match fold_at(mid)? {
            Some(f) => (lo, fold) = (mid, f),
            None => hi = mid,
        }
        // Below 1e-8 the slab is incompressible to every digit quoted.
        if lo == 0.0 && hi < 1e-8 {
            break;
        }
    }
    Ok(Some(CompressibilityBracket {
        mesh: mesh.spec.label(),
        folds_at: lo,
        fold_flux: fold.0,
        fold_bulge_y: fold.1,
        no_fold_at: hi,
        tried,
    }))
}
