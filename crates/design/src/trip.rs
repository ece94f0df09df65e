//! What a design with a compressible slab does above its cutoff: the throttled steady
//! state it trips to and the flux below which it resets, from the trip surrogate, in SI.

use crate::calc::{Cutoff, Design};
use serde::Serialize;
use softfuse_surrogate::Surrogates;

/// The trip of a design at an operating flux above its cutoff.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TripAt {
    /// Minimum gap of the throttled state and its band (m).
    pub min_gap: f64,
    pub min_gap_error: f64,
    /// Inlet pressure of the throttled state at the port and its band (Pa).
    pub inlet_pressure: f64,
    pub inlet_pressure_error: f64,
    /// Inlet pressure at the cutoff, the open state just below the trip (Pa), and the
    /// throttled pressure over it.
    pub pressure_below_trip: f64,
    pub pressure_ratio: f64,
    /// The reset: below `Q_r` only the open branch exists and the cell reopens (m^3/s),
    /// its band, and `Q_r/Q_c`.
    pub reset_flux: f64,
    pub reset_flux_error: f64,
    pub reset_ratio: f64,
}

/// The trip of `design` at flux `q` above its cutoff with a port of radius
/// `inlet_radius`, or why the surrogate gives none (a full solve: `softfuse verify`).
pub fn trip_at(
    design: &Design,
    cut: &Cutoff,
    q: f64,
    inlet_radius: f64,
    s: &Surrogates,
) -> Result<TripAt, String> {
    let Some(shift) = cut
        .compressibility_shift
        .filter(|_| cut.compressibility > 0.0)
    else {
        return Err("no trip: an incompressible slab chokes above its cutoff".into());
    };
    let fraction = cut.compressibility / shift.kappa_star;
    let ratio = q / cut.critical_flux;
    let port = inlet_radius / design.radius;
    let why = |e: softfuse_surrogate::trip::TripError| format!("no throttled state: {e}");
    let state = s
        .trip
        .throttled(cut.aspect_ratio, fraction, ratio, port)
        .map_err(why)?;
    let reset = s.trip.reset(cut.aspect_ratio, fraction).map_err(why)?;
    // P = F (P/F) G b/d, F the FSI parameter of the flux.
    let pressure_unit = design.modulus * design.gap / design.depth;
    let at = |flux: f64| design.fsi_parameter(flux) * pressure_unit;
    let inlet_pressure = at(q) * state.pressure_per_flux.value;
    let below = at(cut.critical_flux) * state.fold_pressure_per_flux.value;
    Ok(TripAt {
        min_gap: state.min_gap.value * design.gap,
        min_gap_error: state.min_gap.error * design.gap,
        inlet_pressure,
        inlet_pressure_error: at(q) * state.pressure_per_flux.error,
        pressure_below_trip: below,
        pressure_ratio: inlet_pressure / below,
        reset_flux: reset.value * cut.critical_flux,
        // The cutoff's own band moves Q_r with it.
        reset_flux_error: reset.error * cut.critical_flux + reset.value * cut.critical_flux_error,
        reset_ratio: reset.value,
    })
}

/// The trip of a design at an operating flux checked with full solves: the throttled
/// state and the reset on a closure mesh and on one refinement finer (the table's rule),
/// against the trip surrogate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TripCheck {
    /// `Q/Q_c` of the check (the operating flux over the surrogate's cutoff), applied to
    /// the solver's own cutoff on each mesh.
    pub flux_ratio: f64,
    /// The finer mesh's minimum gap (m) and inlet pressure at the port (Pa), each with
    /// `|fine - coarse|` as its error bar.
    pub min_gap: f64,
    pub min_gap_error: f64,
    pub inlet_pressure: f64,
    pub inlet_pressure_error: f64,
    /// `Q_r/Q_c` on the finer mesh and `|fine - coarse|`.
    pub reset_ratio: f64,
    pub reset_ratio_error: f64,
    /// The surrogate's answer (None with the reason when it gives none).
    pub surrogate: Option<TripAt>,
    pub surrogate_note: Option<String>,
    /// Whether each surrogate value lies within the two bars combined (None without one).
    pub agrees: Option<bool>,
    pub mesh: String,
    pub reference_mesh: String,
    pub seconds: f64,
}

/// Progress of a trip check: which mesh (1 or 2 of 2) is being solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TripProgress {
    pub stage: usize,
}

/// The closure version of `mesh` (its rim corner and surface graded four times as
/// densely): the throttled neck lies a few thousandths of a depth from the wall, which
/// the plain meshes do not resolve.
pub fn closure_mesh(mesh: softfuse_solver::MeshSpec) -> softfuse_solver::MeshSpec {
    softfuse_solver::MeshSpec {
        corner_refinement: mesh
            .corner_refinement
            .max(softfuse_solver::MeshSpec::closure().corner_refinement),
        ..mesh
    }
}

/// Solves the trip of `design` at flux `q` (above its cutoff) with a port of radius
/// `inlet_radius` on the closure version of `mesh` and one finer. `observer` sees each
/// stage and returns `false` to cancel.
pub fn trip_check(
    design: &Design,
    s: &Surrogates,
    q: f64,
    inlet_radius: f64,
    mesh: softfuse_solver::MeshSpec,
    mut observer: impl softfuse_solver::Observe<TripProgress>,
) -> Result<TripCheck, crate::error::DesignError> {
    use softfuse_solver::trip::trip_branch;
    let start = std::time::Instant::now();
    let cut = crate::calc::cutoff(design, s)?;
    let ratio = q / cut.critical_flux;
    let coarse_mesh = closure_mesh(mesh);
    let meshes = [coarse_mesh, coarse_mesh.refined(1)];
    let mut out = Vec::with_capacity(2);
    for (stage, m) in meshes.iter().enumerate() {
        if !observer.observe(&TripProgress { stage: stage + 1 }) {
            return Err(softfuse_solver::SolverError::Cancelled.into());
        }
        let problem = crate::timerun::centred_problem(design, &cut, *m)?;
        let trip = trip_branch(&problem, &[ratio])?;
        let Some(state) = trip.throttled.first() else {
            return Err(softfuse_solver::SolverError::NoThrottledState {
                reason: trip
                    .stopped
                    .clone()
                    .unwrap_or_else(|| "the branch did not reach the overload".into()),
            }
            .into());
        };
        let port = inlet_radius / design.depth;
        let per_flux = problem
            .pressure_drop_per_flux(&state.deflection, port)
            .ok_or_else(|| crate::error::DesignError::Conflict {
                field: "inlet-radius",
                reason: "the port lies outside the cell".into(),
            })?;
        let pressure_unit = design.modulus * design.gap / design.depth;
        out.push((
            state.min_gap * design.gap,
            state.flux * per_flux * pressure_unit,
            trip.reset_ratio(),
            problem.mesh().label.clone(),
        ));
    }
    let (coarse, fine) = (&out[0], &out[1]);
    let (gap_err, p_err, r_err) = (
        (fine.0 - coarse.0).abs(),
        (fine.1 - coarse.1).abs(),
        (fine.2 - coarse.2).abs(),
    );
    let surrogate = trip_at(design, &cut, q, inlet_radius, s);
    let agrees = surrogate.as_ref().ok().map(|t| {
        (t.min_gap - fine.0).abs() <= t.min_gap_error + gap_err
            && (t.inlet_pressure - fine.1).abs() <= t.inlet_pressure_error + p_err
            && (t.reset_ratio - fine.2).abs() <= t.reset_flux_error / cut.critical_flux + r_err
    });
    Ok(TripCheck {
        flux_ratio: ratio,
        min_gap: fine.0,
        min_gap_error: gap_err,
        inlet_pressure: fine.1,
        inlet_pressure_error: p_err,
        reset_ratio: fine.2,
        reset_ratio_error: r_err,
        surrogate_note: surrogate.as_ref().err().cloned(),
        surrogate: surrogate.ok(),
        agrees,
        mesh: coarse.3.clone(),
        reference_mesh: fine.3.clone(),
        seconds: start.elapsed().as_secs_f64(),
    })
}
