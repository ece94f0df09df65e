//! The off-centre cell's steady state at a given flux below its fold (an operating
//! point): the branch traced from rest past the flux, then the state at exactly that flux
//! by an Illinois iteration on the continuation parameter; what the designer draws as the
//! rim bulge against angle.

use super::*;

/// Relative tolerance of the state's flux on the target flux.
const FLUX_TOLERANCE: f64 = 1e-10;

/// A steady state of the off-centre cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffCentreState {
    pub aspect_ratio: f64,
    /// `eps = e/R_o`.
    pub inlet_offset: f64,
    pub resolution: AngularResolution,
    pub mesh: String,
    /// FSI parameter `F` of the state.
    pub flux: f64,
    /// `F/A` (`Q/Q_c*`).
    pub rim_flux: f64,
    /// Largest bulge `-min w` (units of `b`).
    pub bulge_height: f64,
    /// The angle (rad) of the ray where the bulge is largest.
    pub bulge_angle: f64,
    /// The rays' angles and the bulge `-min_r w` on each.
    pub rim_bulge: Vec<(f64, f64)>,
    /// The rim flux per radian over `F` on each ray (mean 1 over the angle).
    pub rim_flux_by_angle: Vec<f64>,
}

impl OffCentreProblem {
    /// The steady state on the stable branch at FSI parameter `flux` (`F = Q/Q_c* A`),
    /// continued from rest. Above the fold the error is [`SolverError::AboveFold`].
    pub fn state_at_flux(&self, flux: f64) -> Result<OffCentreState, SolverError> {
        if !(flux.is_finite() && flux >= 0.0) {
            return Err(SolverError::InvalidParameter {
                name: "flux",
                value: flux,
                accepted: "F >= 0".into(),
            });
        }
        let size = self.n() * self.resolution.modes;
        if flux == 0.0 {
            return Ok(self.state(&vec![0.0; size], 0.0));
        }
        let first = self.first_point()?;
        let rest = End {
            tau: 0.0,
            value: -flux,
            flux: 0.0,
            w: vec![0.0; size],
            lu: None,
        };
        let (lo, hi, node) = if first.flux >= flux {
            let node = first.node;
            let hi = self.end(&first, node, first.flux - flux);
            (rest, hi, node)
        } else {
            match self.trace_to(first, self.settings.initial_step, Some(flux))? {
                Traced::Passed { below, above, node } => {
                    let lo = self.end(&below, node, below.flux - flux);
                    let hi = self.end(&above, node, above.flux - flux);
                    (lo, hi, node)
                }
                Traced::Fold(fold, _) => {
                    if fold.flux < flux {
                        return Err(SolverError::AboveFold {
                            flux,
                            fold: fold.flux,
                            c_crit: fold.flux / self.aspect_ratio,
                        });
                    }
                    // The flux lies in the last step below the fold: bracket it between
                    // the fold and a point lower on the branch at the fold's node.
                    let node = fold.node;
                    let hi = self.end(&fold, node, fold.flux - flux);
                    let mut tau = hi.tau;
                    let lo = loop {
                        tau *= 0.5;
                        let p = self.correct(
                            fold.w.iter().map(|v| v * tau / hi.tau).collect(),
                            fold.flux,
                            node,
                            tau,
                            Some(fold.lu.clone()),
                        )?;
                        if p.flux < flux {
                            break self.end(&p, node, p.flux - flux);
                        }
                        if tau < 1e-6 {
                            break rest;
                        }
                    };
                    (lo, hi, node)
                }
            }
        };
        let p = self.settle(lo, hi, node, flux)?;
        Ok(self.state(&p.0, p.1))
    }

    /// The point with flux `target` between `lo` (below it) and `hi` (at or above), by
    /// the Illinois iteration on the deflection at `node`.
    fn settle(
        &self,
        lo: End,
        hi: End,
        node: (usize, usize),
        target: f64,
    ) -> Result<(Vec<f64>, f64), SolverError> {
        if hi.value.abs() <= FLUX_TOLERANCE * target {
            return Ok((hi.w, hi.flux));
        }
        let residual = |p: &Point| p.flux - target;
        let done = |_: &Point, r: f64, _: f64, _: f64| r.abs() <= FLUX_TOLERANCE * target;
        match self.illinois(lo, hi, node, residual, done)? {
            (p, true) => Ok((p.w, p.flux)),
            (p, false) => Err(SolverError::NewtonFailed {
                context: format!("settling the off-centre state at F = {target:.6}"),
                residual: (p.flux - target).abs(),
                iterations: ILLINOIS_ITERATIONS,
            }),
        }
    }

    /// What is reported about the state `w` at `flux`.
    fn state(&self, w: &[f64], flux: f64) -> OffCentreState {
        let rim_bulge = self.rim_bulge(w);
        let (bulge_angle, bulge_height) = continuation::largest(&rim_bulge);
        OffCentreState {
            aspect_ratio: self.aspect_ratio,
            inlet_offset: self.offset,
            resolution: self.resolution,
            mesh: self.mesh.clone(),
            flux,
            rim_flux: flux / self.aspect_ratio,
            bulge_height,
            bulge_angle,
            rim_bulge,
            rim_flux_by_angle: self.rim_flux_by_ray(w),
        }
    }
}
