//! The fuse's law of a design: the inlet pressure against the flux along the steady
//! branch, in SI; a table another circuit simulator can take as the fuse's element.
//! [`law_from_surrogate`] serves it from the law and trip tables (the open branch up to
//! the fold, the reset and the throttled branch, each point with its band);
//! [`fuse_law`] traces it with a full solve, the unstable middle branch included (or, for
//! an incompressible slab, up to where its branch turns back and the gap closes).

use crate::calc::{Design, cutoff};
use crate::error::DesignError;
use serde::Serialize;
use softfuse_solver::MeshSpec;
pub use softfuse_solver::trip::BranchPart;
use softfuse_solver::trip::fuse_law as solve_law;
use softfuse_surrogate::Surrogates;
use softfuse_surrogate::trip::{Banded, TripError};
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
    /// The bands of flux, pressure and minimum gap (served from the surrogate; a full
    /// solve's trace has none).
    pub flux_error: Option<f64>,
    pub pressure_error: Option<f64>,
    pub min_gap_error: Option<f64>,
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
    /// What the law is missing, when served from the surrogate (the unstable middle
    /// branch is not tabulated; the throttled branch outside the trip table).
    pub note: Option<String>,
    /// Where it comes from: `surrogate` or `full solve`, and the mesh.
    pub source: &'static str,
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
            flux_error: None,
            pressure_error: None,
            min_gap_error: None,
        })
        .collect();
    Ok(FuseLaw {
        critical_flux: fc * flux_unit,
        reset_flux: (!problem.slab().is_incompressible()).then_some(law.reset.flux * flux_unit),
        inlet_radius,
        points,
        stopped: law.stopped,
        note: None,
        source: "full solve",
        mesh: problem.mesh().label.clone(),
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The tables' flux ratios of the throttled branch (`data/trip.csv`) at or below
/// `max_ratio`.
fn throttled_ratios(s: &Surrogates, max_ratio: f64) -> Vec<f64> {
    s.trip
        .flux_ratios()
        .iter()
        .copied()
        .filter(|q| *q <= max_ratio * (1.0 + 1e-12))
        .collect()
}

/// The law of `design` with the port `inlet_radius` (m) from the surrogates, up to
/// `max_ratio Q_c` on the throttled branch: the open states at the law table's `Q/Q_c`
/// (0 to the fold), then for a compressible slab the reset and the throttled states at
/// the trip table's overloads. Each point carries its band: the flux the cutoff's, the
/// pressure the table's and the interpolation's plus the cutoff's (the pressure at a
/// fixed `Q/Q_c` scales with `Q_c`).
pub fn law_from_surrogate(
    design: &Design,
    s: &Surrogates,
    inlet_radius: f64,
    max_ratio: f64,
) -> Result<FuseLaw, DesignError> {
    let start = Instant::now();
    let cut = cutoff(design, s)?;
    let port = inlet_radius / design.radius;
    let fraction = match cut.compressibility_shift {
        Some(shift) if cut.compressibility > 0.0 => cut.compressibility / shift.kappa_star,
        _ => 0.0,
    };
    let refuse = |e: TripError| DesignError::Conflict {
        field: "law",
        reason: format!("{e}; `softfuse law --full` solves it"),
    };
    let (qc, qc_err) = (cut.critical_flux, cut.critical_flux_error);
    let pressure_unit = design.modulus * design.gap / design.depth;
    let point = |part: BranchPart, ratio: Banded, gap: Banded, per_flux: Banded| {
        let flux = ratio.value * qc;
        let at = design.fsi_parameter(flux) * pressure_unit;
        let pressure = at * per_flux.value;
        LawPoint {
            part,
            flux,
            flux_ratio: ratio.value,
            pressure,
            min_gap: gap.value * design.gap,
            flux_error: Some(ratio.error * qc + ratio.value * qc_err),
            pressure_error: Some(
                at * per_flux.error
                    + pressure * (qc_err / qc + ratio.error / ratio.value.max(1e-300)),
            ),
            min_gap_error: Some(gap.error * design.gap),
        }
    };
    let mut points = Vec::new();
    for &q in s.law.flux_ratios() {
        let st = s
            .law
            .open(cut.aspect_ratio, fraction, q, port)
            .map_err(refuse)?;
        points.push(point(
            BranchPart::Open,
            st.flux_ratio,
            st.min_gap,
            st.pressure_per_flux,
        ));
    }
    let note;
    let mut reset_flux = None;
    if fraction == 0.0 {
        note = Some(
            "an incompressible slab chokes at Q_c: beyond its fold the gap closes (contact is outside the model), so the law ends there"
                .to_string(),
        );
    } else {
        let throttled = s.law.reset(cut.aspect_ratio, fraction, port).and_then(|r| {
            let mut out = vec![point(
                BranchPart::Throttled,
                r.flux_ratio,
                r.min_gap,
                r.pressure_per_flux,
            )];
            for q in throttled_ratios(s, max_ratio) {
                let t = s.trip.throttled(cut.aspect_ratio, fraction, q, port)?;
                let exact = Banded {
                    value: q,
                    error: 0.0,
                };
                out.push(point(
                    BranchPart::Throttled,
                    exact,
                    t.min_gap,
                    t.pressure_per_flux,
                ));
            }
            Ok((r.flux_ratio.value, out))
        });
        match throttled {
            Ok((ratio, out)) => {
                reset_flux = Some(ratio * qc);
                points.extend(out);
                note = Some(
                    "the unstable middle branch (from the fold back to the reset) is not tabulated; `softfuse law --full` traces it"
                        .to_string(),
                );
            }
            Err(e) => {
                note = Some(format!(
                    "the throttled branch is not served: {e}; `softfuse law --full` solves it"
                ));
            }
        }
    }
    Ok(FuseLaw {
        critical_flux: qc,
        reset_flux,
        inlet_radius,
        points,
        stopped: None,
        note,
        source: "surrogate",
        mesh: "fine-closure".to_string(),
        seconds: start.elapsed().as_secs_f64(),
    })
}
