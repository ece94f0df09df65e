//! `profile`: the steady deflection of a design at its operating flux from the full
//! solver (`w/b` against `r/R_o`), or for an off-centre inlet the rim bulge by angle.
//! softfuse-design does the work.

use crate::requests::ProfileRequest;
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::profile::{Profile, RimBulge};
use softfuse_design::surrogate::Surrogates;

/// `profile`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum ProfileOutput {
    Radial(Box<RadialProfile>),
    RimBulge(Box<RimBulgeProfile>),
}

/// The radial deflection profile, with the scales that put it in SI.
#[derive(Debug, Serialize)]
pub struct RadialProfile {
    pub profile: Profile,
    pub radius_m: f64,
    pub gap_m: f64,
    /// `Q/Q_c` of the operating flux (NaN, written null, without one).
    pub flux_ratio: f64,
}

/// The off-centre cell's rim bulge by angle from the inlet's side.
#[derive(Debug, Serialize)]
pub struct RimBulgeProfile {
    pub rim_bulge: RimBulge,
    pub gap_m: f64,
    pub flux_ratio: f64,
}

/// `profile`.
pub fn profile(
    request: &ProfileRequest,
    surrogates: &Surrogates,
    run: Run<'_>,
) -> Result<ProfileOutput, AppError> {
    request.design.check()?;
    let eval = softfuse_design::evaluate(&request.design.query(None)?, surrogates)?;
    let mesh = softfuse_solver::MeshSpec::parse(request.mesh.trim())?;
    run.say(format!(
        "steady state at the operating flux on the {} mesh",
        mesh.label()
    ));
    let flux_ratio = eval.operating.as_ref().map_or(f64::NAN, |o| o.flux_ratio);
    let gap_m = eval.design.gap;
    if eval.design.inlet_offset > 0.0 {
        return Ok(ProfileOutput::RimBulge(Box::new(RimBulgeProfile {
            rim_bulge: softfuse_design::profile::design_rim_bulge(&eval, mesh)?,
            gap_m,
            flux_ratio,
        })));
    }
    Ok(ProfileOutput::Radial(Box::new(RadialProfile {
        profile: softfuse_design::profile::design_profile(&eval, mesh)?,
        radius_m: eval.design.radius,
        gap_m,
        flux_ratio,
    })))
}
