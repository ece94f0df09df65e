//! The steady deflection profile of a design at an operating flux, from the full solver
//! on a given mesh (coarse is a few milliseconds): what the TUI draws as `-w/b` against
//! `r/R_o`. Continuation from F = 0 reaches the flux (Newton alone can miss the stable
//! branch near the fold).

use crate::error::DesignError;
use softfuse_solver::steady::Step;
use softfuse_solver::{Geometry, MeshSpec, Slab, SolverError, SteadyProblem};

/// The surface deflection at one flux.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Profile {
    pub aspect_ratio: f64,
    /// `Lambda = Q/Q_c*` the profile was solved at.
    pub rim_flux: f64,
    /// `r/R_o` at the surface nodes.
    pub radius: Vec<f64>,
    /// `w/b` at the surface nodes (positive widens the gap).
    pub deflection: Vec<f64>,
    /// Minimum gap `1 + min w` (units of b).
    pub min_gap: f64,
    pub mesh: String,
}

/// Solves the steady state at `rim_flux = Q/Q_c*` for aspect ratio `aspect`. Above the
/// fold the error says the cell chokes.
pub fn steady_profile(aspect: f64, rim_flux: f64, mesh: MeshSpec) -> Result<Profile, DesignError> {
    ProfileProblem::new(aspect, 0.0, mesh)?.profile(rim_flux)
}

/// The deflection profile of an evaluated design at its operating flux (the query's
/// `--flux`), with its slab's compressibility, on `mesh`.
pub fn design_profile(ev: &crate::Evaluation, mesh: MeshSpec) -> Result<Profile, DesignError> {
    let o = ev
        .operating
        .as_ref()
        .ok_or(DesignError::Missing { field: "flux" })?;
    if ev.design.inlet_offset > 0.0 {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: "the deflection profile is the centred cell's (the off-centre cell's is the rim bulge by angle of `softfuse fold --inlet-offset`); clear the inlet offset".into(),
        });
    }
    ProfileProblem::new(ev.cutoff.aspect_ratio, ev.cutoff.compressibility, mesh)?
        .profile(o.rim_flux)
}

/// A factorised slab for repeated profiles at one aspect ratio (front ends keep one and
/// reuse it while only the flux changes).
pub struct ProfileProblem {
    aspect: f64,
    compressibility: f64,
    problem: SteadyProblem,
}

impl ProfileProblem {
    /// The slab of aspect ratio `aspect` and compressibility `G/K` (0: incompressible).
    pub fn new(aspect: f64, compressibility: f64, mesh: MeshSpec) -> Result<Self, DesignError> {
        let geometry = Geometry::axisymmetric(aspect)?;
        let slab = Slab::compressible(compressibility)?;
        Ok(Self {
            aspect,
            compressibility,
            problem: SteadyProblem::compressible(geometry, slab, mesh)?,
        })
    }

    pub fn aspect_ratio(&self) -> f64 {
        self.aspect
    }

    /// The slab's compressibility `G/K` the problem was built for.
    pub fn compressibility(&self) -> f64 {
        self.compressibility
    }

    /// The profile at `rim_flux = Q/Q_c*`.
    pub fn profile(&self, rim_flux: f64) -> Result<Profile, DesignError> {
        profile_on(&self.problem, self.aspect, rim_flux)
    }
}

/// [`steady_profile`] on an already factorised problem.
fn profile_on(problem: &SteadyProblem, aspect: f64, rim_flux: f64) -> Result<Profile, DesignError> {
    if !(rim_flux.is_finite() && rim_flux >= 0.0) {
        return Err(SolverError::InvalidParameter {
            name: "flux",
            value: rim_flux,
            accepted: "Q/Q_c* >= 0".into(),
        }
        .into());
    }
    let target = rim_flux * aspect;
    let n = problem.nodes().len();
    let mut guess = vec![0.0; n];
    if target > 0.0 {
        let mut cont = problem.continuation()?;
        loop {
            let before = cont.deflection().to_vec();
            match cont.step()? {
                Step::Fold(f) => {
                    if f.flux() < target {
                        return Err(DesignError::Conflict {
                            field: "flux",
                            reason: format!(
                                "Q/Q_c* = {rim_flux:.4} is above the fold C(A) = {:.4}: no steady state, the cell chokes",
                                f.flux() / aspect
                            ),
                        });
                    }
                }
                Step::Point(p) => {
                    if p.flux >= target {
                        guess = before;
                        break;
                    }
                }
            }
        }
    }
    let state = problem.solve_at_flux(target, Some(&guess))?;
    let nodes = problem.nodes();
    let min = state
        .deflection
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    Ok(Profile {
        aspect_ratio: aspect,
        rim_flux,
        radius: nodes.iter().map(|s| s / aspect).collect(),
        deflection: state.deflection,
        min_gap: 1.0 + min.min(0.0),
        mesh: problem.mesh().label.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_conserves_volume_and_matches_the_surrogate_gap() {
        let s = softfuse_surrogate::embedded();
        let a = 8.57;
        let c = s.critical_constant(a).unwrap().value;
        let p = steady_profile(a, 0.7 * c, MeshSpec::coarse()).unwrap();
        // Confined slab: int w r dr = 0 (trapezoid on the nodes, loose).
        let mut vol = 0.0;
        let mut scale = 0.0;
        for i in 1..p.radius.len() {
            let dr = p.radius[i] - p.radius[i - 1];
            let f0 = p.deflection[i - 1] * p.radius[i - 1];
            let f1 = p.deflection[i] * p.radius[i];
            vol += 0.5 * (f0 + f1) * dr;
            scale += 0.5 * (f0.abs() + f1.abs()) * dr;
        }
        assert!(vol.abs() < 0.02 * scale, "{vol} vs {scale}");
        // Depressed centre, bulge near the rim.
        assert!(p.deflection[0] > 0.0);
        let op = s.operating_point(a, 0.7).unwrap();
        assert!(
            (p.min_gap - op.min_gap).abs() < 0.02,
            "{} vs {}",
            p.min_gap,
            op.min_gap
        );
        // Above the fold: a clear refusal.
        let e = steady_profile(a, 1.05 * c, MeshSpec::coarse())
            .unwrap_err()
            .to_string();
        assert!(e.contains("chokes"), "{e}");
    }
}
