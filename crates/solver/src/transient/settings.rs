//! The tolerances and limits of a time run ([`TransientSettings`]) and the ranges a run
//! accepts, each with why it is what it is.

use serde::{Deserialize, Serialize};

/// Tolerances and limits of a time run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TransientSettings {
    /// First step (time unit `t* = 12 mu d^3/(G b^3)`): tiny, to resolve the early
    /// `t^(1/3)` spreading.
    pub first_step: f64,
    /// A step that fails below this size ends the run with an error.
    pub min_step: f64,
    pub max_step: f64,
    /// Local error per step, relative to `min(max|w|, min gap)` (default
    /// [`DEFAULT_TOLERANCE`]).
    pub tolerance: f64,
    /// Order of the variable-step BDF formula (1 to [`MAX_ORDER`]); the first steps use
    /// the orders their history allows.
    pub order: usize,
    pub end_time: f64,
    /// Steady when `max|dw/dt| <= steady_rate * max|w|` and the steady residual is below
    /// [`STEADY_RESIDUAL`].
    pub steady_rate: f64,
    /// Choked when the minimum gap (units of b) falls below this.
    pub choke_gap: f64,
    pub max_steps: usize,
    pub newton_tolerance: f64,
    pub max_newton_iterations: usize,
    /// The imposed flux (or a pressure supply's pressure) ramps linearly from 0 over this
    /// time (0: switched on at once).
    /// The 2D layer needs a ramp: its far-field displacement profile is proportional to
    /// the flux, and switching it on instantly makes the initial `dw/dt` singular; when
    /// this is 0 there, [`BOUNDARY_LAYER_RAMP`] is used.
    pub ramp_time: f64,
    /// Radius (slab depths) at which a flux-driven run reads its inlet pressure
    /// ([`super::Sample::inlet_pressure`]); `None`:
    /// [`DEFAULT_PRESSURE_RADIUS`] of the cell's radius.
    #[serde(default)]
    pub pressure_radius: Option<f64>,
}

/// The inlet radius a flux-driven run reads its pressure at when none is given, as a
/// fraction of the cell's radius: the paper's 1.5 mm port in its 30 mm cell.
pub const DEFAULT_PRESSURE_RADIUS: f64 = 0.05;

/// Default flux ramp of the 2D boundary layer (units of t*): slow enough that the far field
/// does not displace the solid faster than the fluid relaxes (a much shorter ramp chokes
/// the layer below its fold), short beside the times of its steady states and chokes
/// (`docs/measurements.md`).
pub const BOUNDARY_LAYER_RAMP: f64 = 1.0;

/// Default ramp of a pressure-driven supply on a compressible slab (units of t*; a
/// pressure, or a pump's flux, switched on over it): applied at once, a pressure of 100
/// G b/d or more, and any pump into a compliance, fails the first steps (at t ~ 1e-10 t*,
/// the solid compressing under the sudden load before any fluid has moved); switched on
/// over this time, short beside the runs' times of 1 to 1000 t*, every run tried settles
/// (tests in `crates/solver/tests/supply.rs`).
pub const COMPRESSIBLE_PRESSURE_RAMP: f64 = 1e-3;

/// Highest BDF order offered (BDF5 and above lose too much of their stability region).
pub const MAX_ORDER: usize = 4;

/// The default local tolerance of a run: it keeps the time-step error in the time to choke
/// near 1e-4 relative from 1.02 to 5 Q_c, which looser tolerances exceed (the study is in
/// `docs/measurements.md` and the README, "Time evolution and choking").
pub const DEFAULT_TOLERANCE: f64 = 3e-5;

/// Local tolerances accepted: both ends were run (to choke, in 2D and to a steady state;
/// `docs/measurements.md`); nothing outside was tried.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-8, 1e-2);

/// The default BDF order (chosen by the same study as [`DEFAULT_TOLERANCE`]).
pub const DEFAULT_ORDER: usize = 4;

/// Largest overload `Q/Q_c` a run is accepted at: up to a thousandfold overload the first
/// implicit steps resolve the collapse; far beyond, the gap closes inside the first Newton
/// iterate.
pub const MAX_FLUX_RATIO: f64 = 1000.0;

/// Largest pressure drop (units of `G b/d`) a run is accepted at: the largest tested over
/// the range of A (at ten times more the first steps fail at large A;
/// `docs/measurements.md`).
pub const MAX_PRESSURE_DROP: f64 = 1e3;

impl Default for TransientSettings {
    fn default() -> Self {
        Self {
            first_step: 1e-10,
            min_step: 1e-16,
            max_step: 1e4,
            tolerance: DEFAULT_TOLERANCE,
            order: DEFAULT_ORDER,
            end_time: 1e6,
            steady_rate: 1e-9,
            choke_gap: 1e-3,
            max_steps: 200_000,
            newton_tolerance: 1e-9,
            max_newton_iterations: 12,
            ramp_time: 0.0,
            pressure_radius: None,
        }
    }
}
