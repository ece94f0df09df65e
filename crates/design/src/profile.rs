//! The steady deflection profile of a design at an operating flux, from the full solver
//! on a given mesh (coarse is a few milliseconds): what the TUI draws as `-w/b` against
//! `r/R_o`. Continuation from F = 0 reaches the flux (Newton alone can miss the stable
//! branch near the fold).

use crate::error::DesignError;
use softfuse_solver::offcentre::{AngularResolution, OffCentreProblem};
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
    ProfileProblem::new(aspect, Slab::INCOMPRESSIBLE, mesh)?.profile(rim_flux)
}

/// The deflection profile of an evaluated design at its operating flux (the query's
/// `--flux`), with its slab's compressibility, on `mesh`. A design with an inlet offset
/// has no axisymmetric profile: its picture is [`design_rim_bulge`].
pub fn design_profile(ev: &crate::Evaluation, mesh: MeshSpec) -> Result<Profile, DesignError> {
    let rim_flux = operating_rim_flux(ev)?;
    if ev.design.inlet_offset > 0.0 {
        return Err(DesignError::Conflict {
            field: "inlet-offset",
            reason: "the deflection profile is the centred cell's (the off-centre cell's is the rim bulge by angle, `softfuse profile` prints it); clear the inlet offset".into(),
        });
    }
    let slab = ev.design.slab.to_solver(ev.design.modulus)?;
    ProfileProblem::new(ev.cutoff.aspect_ratio, slab, mesh)?.profile(rim_flux)
}

/// The off-centre cell's steady state at an operating flux: the rim bulge against the
/// angle from the inlet's side (the half disc; the other half is its mirror).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RimBulge {
    pub aspect_ratio: f64,
    /// `e/R_o`.
    pub inlet_offset: f64,
    /// `Lambda = Q/Q_c*` the state was solved at.
    pub rim_flux: f64,
    /// The rays' angles (degrees; 0 on the inlet's side).
    pub angle_deg: Vec<f64>,
    /// The bulge `-min_r w / b` on each ray.
    pub bulge: Vec<f64>,
    /// The rim flux per radian over its mean on each ray.
    pub rim_flux_by_angle: Vec<f64>,
    /// The largest bulge (units of b) and the angle (degrees) of its ray.
    pub bulge_height: f64,
    pub bulge_angle_deg: f64,
    /// Minimum gap `1 - bulge_height` (units of b).
    pub min_gap: f64,
    pub mesh: String,
    /// Cosine modes of the deflection and rays of the fluid.
    pub modes: usize,
    pub rays: usize,
}

impl RimBulge {
    /// `(angle in degrees, bulge/b)` on each ray.
    pub fn bulge_by_angle(&self) -> Vec<(f64, f64)> {
        self.angle_deg
            .iter()
            .copied()
            .zip(self.bulge.iter().copied())
            .collect()
    }

    /// `(angle in degrees, rim flux over its mean)` on each ray.
    pub fn flux_by_angle(&self) -> Vec<(f64, f64)> {
        self.angle_deg
            .iter()
            .copied()
            .zip(self.rim_flux_by_angle.iter().copied())
            .collect()
    }
}

/// A factorised off-centre slab for repeated rim bulges (front ends keep one while only
/// the flux or the offset changes: the slab's modes are shared across offsets).
pub struct RimBulgeProblem {
    problem: OffCentreProblem,
}

impl RimBulgeProblem {
    /// The incompressible slab of aspect ratio `aspect` with its inlet at `offset = e/R_o`,
    /// at the default angular resolution.
    pub fn new(aspect: f64, offset: f64, mesh: MeshSpec) -> Result<Self, DesignError> {
        Ok(Self {
            problem: OffCentreProblem::new(aspect, offset, mesh, AngularResolution::DEFAULT)?,
        })
    }

    pub fn aspect_ratio(&self) -> f64 {
        self.problem.aspect_ratio()
    }

    pub fn inlet_offset(&self) -> f64 {
        self.problem.inlet_offset()
    }

    /// The same slab with the inlet at `offset` (the modes are not rebuilt).
    pub fn with_offset(&self, offset: f64) -> Result<Self, DesignError> {
        Ok(Self {
            problem: self.problem.at_offset(offset)?,
        })
    }

    /// The rim bulge at `rim_flux = Q/Q_c*`; above the fold the error says the cell
    /// chokes.
    pub fn rim_bulge(&self, rim_flux: f64) -> Result<RimBulge, DesignError> {
        let a = self.problem.aspect_ratio();
        check_rim_flux(rim_flux)?;
        let s = match self.problem.state_at_flux(rim_flux * a) {
            Err(SolverError::AboveFold { c_crit, .. }) => {
                return Err(DesignError::Conflict {
                    field: "flux",
                    reason: format!(
                        "Q/Q_c* = {rim_flux:.4} is above the off-centre fold C(A, e/R_o) = {c_crit:.4}: no steady state, the cell chokes"
                    ),
                });
            }
            other => other?,
        };
        let resolution = self.problem.resolution();
        Ok(RimBulge {
            aspect_ratio: a,
            inlet_offset: s.inlet_offset,
            rim_flux,
            angle_deg: s.rim_bulge.iter().map(|(t, _)| t.to_degrees()).collect(),
            bulge: s.rim_bulge.iter().map(|(_, b)| *b).collect(),
            rim_flux_by_angle: s.rim_flux_by_angle,
            bulge_height: s.bulge_height,
            bulge_angle_deg: s.bulge_angle.to_degrees(),
            min_gap: 1.0 - s.bulge_height,
            mesh: s.mesh,
            modes: resolution.modes,
            rays: resolution.rays,
        })
    }
}

/// The rim bulge of an evaluated design with an inlet offset at its operating flux, on
/// `mesh`.
pub fn design_rim_bulge(ev: &crate::Evaluation, mesh: MeshSpec) -> Result<RimBulge, DesignError> {
    // (An evaluation with an offset is of an incompressible slab: `offset::factor`.)
    RimBulgeProblem::new(ev.cutoff.aspect_ratio, ev.design.offset_ratio(), mesh)?
        .rim_bulge(operating_rim_flux(ev)?)
}

/// `Q/Q_c*` of the evaluation's operating flux (`--flux`), which a steady picture needs.
fn operating_rim_flux(ev: &crate::Evaluation) -> Result<f64, DesignError> {
    ev.operating
        .as_ref()
        .map(|o| o.rim_flux)
        .ok_or(DesignError::Missing { field: "flux" })
}

/// A factorised slab for repeated profiles at one aspect ratio (front ends keep one and
/// reuse it while only the flux changes).
pub struct ProfileProblem {
    aspect: f64,
    slab: Slab,
    problem: SteadyProblem,
}

impl ProfileProblem {
    /// The slab of aspect ratio `aspect` and material `slab`.
    pub fn new(aspect: f64, slab: Slab, mesh: MeshSpec) -> Result<Self, DesignError> {
        let geometry = Geometry::axisymmetric(aspect)?;
        Ok(Self {
            aspect,
            slab,
            problem: SteadyProblem::compressible(geometry, slab, mesh)?,
        })
    }

    pub fn aspect_ratio(&self) -> f64 {
        self.aspect
    }

    /// The slab the problem was built for.
    pub fn slab(&self) -> Slab {
        self.slab
    }

    /// The profile at `rim_flux = Q/Q_c*`.
    pub fn profile(&self, rim_flux: f64) -> Result<Profile, DesignError> {
        profile_on(&self.problem, self.aspect, rim_flux)
    }
}

/// `rim_flux = Q/Q_c*` is a flux a steady state can be solved at (finite, not negative).
fn check_rim_flux(rim_flux: f64) -> Result<(), DesignError> {
    if rim_flux.is_finite() && rim_flux >= 0.0 {
        return Ok(());
    }
    Err(SolverError::InvalidParameter {
        name: "flux",
        value: rim_flux,
        accepted: "Q/Q_c* >= 0".into(),
    }
    .into())
}

/// [`steady_profile`] on an already factorised problem.
fn profile_on(problem: &SteadyProblem, aspect: f64, rim_flux: f64) -> Result<Profile, DesignError> {
    check_rim_flux(rim_flux)?;
    let target = rim_flux * aspect;
    let state = problem.open_state(target).map_err(|e| match e {
        SolverError::AboveFold { fold, .. } => DesignError::Conflict {
            field: "flux",
            reason: format!(
                "Q/Q_c* = {rim_flux:.4} is above the fold C(A) = {:.4}: no steady state, the cell chokes",
                fold / aspect
            ),
        },
        other => other.into(),
    })?;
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
        let s = softfuse_surrogate::Surrogates::embedded();
        let a = 8.57;
        let c = s.critical.critical_constant(a).unwrap().value;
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
        let op = s.critical.operating_point(a, 0.7).unwrap();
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

    /// The off-centre rim bulge: the centred inlet gives the axisymmetric profile's bulge
    /// on every ray; an offset inlet at A = 8.57 bulges most on its own side (as at its
    /// fold, docs/offcentre.md) and the bulge falls off round the rim; above the fold the
    /// refusal says the cell chokes.
    #[test]
    fn the_rim_bulge_follows_the_inlet() {
        let a = 8.57;
        let s = softfuse_surrogate::Surrogates::embedded();
        let c = s.critical.critical_constant(a).unwrap().value;
        let centred = RimBulgeProblem::new(a, 0.0, MeshSpec::coarse()).unwrap();
        let axisymmetric = steady_profile(a, 0.8 * c, MeshSpec::coarse()).unwrap();
        let r = centred.rim_bulge(0.8 * c).unwrap();
        assert_eq!(r.angle_deg.len(), 17);
        for b in &r.bulge {
            // The profile's minimum is at the nodes, the rim bulge's on the quadratics.
            assert!(
                (1.0 - b - axisymmetric.min_gap).abs() < 2e-3,
                "{b} {axisymmetric:?}"
            );
        }
        let off = centred.with_offset(0.3).unwrap();
        assert_eq!(off.inlet_offset(), 0.3);
        let r = off.rim_bulge(0.8 * c).unwrap();
        eprintln!("{:?}", r.bulge);
        assert_eq!(r.bulge_angle_deg, 0.0);
        assert!(r.bulge[0] > r.bulge[16] + 0.01, "{:?}", r.bulge);
        assert!((r.min_gap - (1.0 - r.bulge[0])).abs() < 1e-15);
        let e = off.rim_bulge(1.5 * c).unwrap_err().to_string();
        assert!(e.contains("chokes") && e.contains("flux"), "{e}");
        assert!(off.rim_bulge(f64::NAN).is_err());
    }
}
