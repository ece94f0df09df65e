//! The fuse's law of a design: the inlet pressure against the flux along the whole steady
//! branch (open branch, unstable middle, throttled branch, or where an incompressible
//! slab's branch turns back and the gap closes), from a full solve, in SI. A table another
//! circuit simulator can take as the fuse's element.

use crate::calc::{Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
use softfuse_solver::MeshSpec;
pub use softfuse_solver::trip::BranchPart;
use softfuse_solver::trip::fuse_law as solve_law;
use softfuse_surrogate::Surrogates;
use std::time::Instant;

/// One point of the law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LawPoint {
    pub part: BranchPart,
    /// Flux (m^3/s) and its ratio to the solver's cutoff on the law's mesh.
    pub flux: f64,
    pub flux_ratio: f64,
    /// Inlet pressure at the port (Pa, the rim at zero) and the minimum gap (m).
    pub pressure: f64,
    pub min_gap: f64,
}

/// The law of a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FuseLaw {
    /// The solver's cutoff `Q_c` (m^3/s) and, for a compressible slab, the reset flux
    /// `Q_r` (the lower turning point; `None` for an incompressible slab, which chokes).
    pub critical_flux: f64,
    pub reset_flux: Option<f64>,
    /// The port the pressure is read at (m).
    pub inlet_radius: f64,
    pub points: Vec<LawPoint>,
    /// Where the trace ended and why (an incompressible slab's branch turning back, the
    /// gap too nearly closed for the mesh).
    pub stopped: Option<String>,
    pub mesh: String,
    pub seconds: f64,
}

/// The law of `design` with the port `inlet_radius` (m) on `mesh`, up to `max_ratio Q_c`
/// on the throttled branch.
pub fn fuse_law(
    design: &Design,
    s: &Surrogates,
    mesh: MeshSpec,
    inlet_radius: f64,
    max_ratio: f64,
) -> Result<FuseLaw, DesignError> {
    let start = Instant::now();
    let cut = cutoff(design, s)?;
    let problem = crate::timerun::centred_problem(design, &cut, mesh)?;
    let law = solve_law(&problem, inlet_radius / design.depth, max_ratio)?;
    let fc = law.fold.flux;
    // One unit of F is Q_c*/A; one unit of pressure G b/d.
    let flux_unit = cut.flux_scale / cut.aspect_ratio;
    let pressure_unit = design.modulus * design.gap / design.depth;
    let points = law
        .points
        .iter()
        .zip(&law.point_pressures)
        .zip(law.parts())
        .map(|((p, per_flux), part)| LawPoint {
            part,
            flux: p.flux * flux_unit,
            flux_ratio: p.flux / fc,
            pressure: p.flux * per_flux * pressure_unit,
            min_gap: p.min_gap * design.gap,
        })
        .collect();
    Ok(FuseLaw {
        critical_flux: fc * flux_unit,
        reset_flux: (!problem.slab().is_incompressible()).then_some(law.reset.flux * flux_unit),
        inlet_radius,
        points,
        stopped: law.stopped,
        mesh: problem.mesh().label.clone(),
        seconds: start.elapsed().as_secs_f64(),
    })
}
