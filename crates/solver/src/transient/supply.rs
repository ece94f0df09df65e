//! What drives the cell: an ideal flux, a pressure drop, a pressure source behind a
//! resistance, or a pump into the compliance of its syringe and tubing.

use serde::{Deserialize, Serialize};

/// How fluid is supplied.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Supply {
    /// A constant flux `F` (the rim flux `Lambda` for the boundary layer) from `t = 0`.
    Flux(f64),
    /// A constant pressure drop (units of `G b/d`) between the inlet radius (slab depths;
    /// snapped to the nearest surface vertex) and the rim.
    PressureDrop { drop: f64, inlet_radius: f64 },
    /// A pressure source `pressure` (units of `G b/d`) behind a series resistance
    /// `resistance` (`G b/d` per unit `F`: tubing, a restrictor), applied at the inlet
    /// radius as [`Supply::PressureDrop`] is: the cell sees `pressure - resistance F`.
    Source {
        pressure: f64,
        resistance: f64,
        inlet_radius: f64,
    },
    /// A pump (a syringe pump) delivering `flux` into the compliance `compliance` of its
    /// syringe and tubing (`dV/dp`, units of `F t*` per `G b/d`) ahead of the inlet
    /// radius, so the cell takes `flux - compliance dp/dt`; it stops (stalls) once the
    /// inlet pressure reaches `stall` (units of `G b/d`; `None`: never).
    Pump {
        flux: f64,
        compliance: f64,
        stall: Option<f64>,
        inlet_radius: f64,
    },
}

impl Supply {
    /// Whether the flux into the cell is an unknown of the run (every supply but an ideal
    /// flux), fixed by a pressure condition at the inlet radius.
    pub fn pressure_driven(&self) -> bool {
        !matches!(self, Supply::Flux(_))
    }

    /// The inlet radius of a pressure-driven supply.
    pub fn inlet_radius(&self) -> Option<f64> {
        match *self {
            Supply::Flux(_) => None,
            Supply::PressureDrop { inlet_radius, .. }
            | Supply::Source { inlet_radius, .. }
            | Supply::Pump { inlet_radius, .. } => Some(inlet_radius),
        }
    }
}
