//! The channel fuse as a design: a slab of depth `d` in a rectangular mould of length `L`
//! and width `W` under a straight gap `b`, its cutoff flux
//! `Q_c = C_ch(L/d, W/d) G b^4 W/(12 mu d^2)` from the channel surrogate, with its band,
//! and the refusal where the table says the channel does not fold (it throttles instead).
//! Only the bonded side walls are served here (a slab cured in its mould); the
//! frictionless walls' plane-strain channel is the solver's check.

use crate::calc::{Param, SlabMaterial};
use crate::error::DesignError;
use crate::query::parse_field;
use crate::units::{self, Kind};
use serde::Serialize;
use softfuse_surrogate::channel::{ChannelConstant, ChannelSurrogate};

/// The channel fuse's inputs in SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelDesign {
    /// Slab length `L` along the flow (m).
    pub length: f64,
    /// Channel width `W` (m).
    pub width: f64,
    /// Slab depth `d` (m).
    pub depth: f64,
    /// Gap `b` (m).
    pub gap: f64,
    /// Shear modulus `G` (Pa).
    pub modulus: f64,
    /// Viscosity `mu` (Pa s).
    pub viscosity: f64,
}

/// The text of the channel fuse's inputs, as typed.
#[derive(Debug, Clone, Copy, Default)]
pub struct ChannelText<'a> {
    pub length: Option<&'a str>,
    pub width: Option<&'a str>,
    pub depth: Option<&'a str>,
    pub gap: Option<&'a str>,
    pub modulus: Option<&'a str>,
    pub viscosity: Option<&'a str>,
}

/// The cutoff of a channel fuse.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelCutoff {
    pub design: ChannelDesign,
    /// `L/d` and `W/d`.
    pub length_ratio: f64,
    pub width_ratio: f64,
    pub constant: ChannelConstant,
    /// `G b^4 W/(12 mu d^2)` (m^3/s).
    pub flux_scale: f64,
    /// `Q_c` and its band (m^3/s).
    pub cutoff: f64,
    pub cutoff_error: f64,
}

impl ChannelDesign {
    /// Parses the inputs: lengths with units, the modulus and viscosity as the radial
    /// designer takes them (a value with unit, or a named material or fluid).
    pub fn parse(t: &ChannelText<'_>) -> Result<Self, DesignError> {
        let need = |field: &'static str, v: Option<&str>| {
            v.map(str::trim)
                .filter(|s| !s.is_empty())
                .map(str::to_string)
                .ok_or(DesignError::Missing { field })
        };
        let length = units::parse(
            "channel-length",
            Kind::Length,
            &need("channel-length", t.length)?,
        )?;
        let width = units::parse(
            "channel-width",
            Kind::Length,
            &need("channel-width", t.width)?,
        )?;
        let field = |p: Param, v: Option<&str>| -> Result<f64, DesignError> {
            Ok(parse_field(p, &need(p.name(), v)?)?.value)
        };
        let d = Self {
            length,
            width,
            depth: field(Param::Depth, t.depth)?,
            gap: field(Param::Gap, t.gap)?,
            modulus: field(Param::Modulus, t.modulus)?,
            viscosity: field(Param::Viscosity, t.viscosity)?,
        };
        for (name, v) in [
            ("channel-length", d.length),
            ("channel-width", d.width),
            ("depth", d.depth),
            ("gap", d.gap),
            ("modulus", d.modulus),
            ("viscosity", d.viscosity),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(DesignError::Input {
                    field: name,
                    given: format!("{v}"),
                    reason: "must be a positive finite value".into(),
                });
            }
        }
        Ok(d)
    }

    /// `(L/d, W/d)`.
    pub fn ratios(&self) -> (f64, f64) {
        (self.length / self.depth, self.width / self.depth)
    }

    /// The flux scale `G b^4 W/(12 mu d^2)` (m^3/s): `Q_c = C_ch` times it.
    pub fn flux_scale(&self) -> f64 {
        self.modulus * self.gap.powi(4) * self.width
            / (12.0 * self.viscosity * self.depth * self.depth)
    }

    /// The time scale `t* = 12 mu d^3/(G b^3)` (s) of the channel's time runs.
    pub fn time_scale(&self) -> f64 {
        12.0 * self.viscosity * self.depth.powi(3) / (self.modulus * self.gap.powi(3))
    }

    /// The pressure scale `G b/d` (Pa) of the solver's pressures.
    pub fn pressure_scale(&self) -> f64 {
        self.modulus * self.gap / self.depth
    }

    /// The flux parameter `Lambda = 12 mu (Q/W) d^2/(G b^4)` of the flux `flux` (m^3/s).
    pub fn flux_parameter(&self, flux: f64) -> f64 {
        flux / self.flux_scale()
    }

    /// The solver's slab of this design for the bulk response `material` (the radial
    /// design's rule and refusals: [`SlabMaterial::to_solver`]).
    pub fn slab(&self, material: SlabMaterial) -> Result<softfuse_solver::Slab, DesignError> {
        material.to_solver(self.modulus)
    }

    /// `Q_c` from the channel surrogate, or why the channel has none.
    pub fn cutoff(&self, s: &ChannelSurrogate) -> Result<ChannelCutoff, DesignError> {
        let (l, w) = self.ratios();
        let constant = s.bonded(l, w)?;
        let flux_scale = self.flux_scale();
        Ok(ChannelCutoff {
            design: *self,
            length_ratio: l,
            width_ratio: w,
            constant,
            flux_scale,
            cutoff: constant.c_crit * flux_scale,
            cutoff_error: constant.error * flux_scale,
        })
    }
}

/// The compressibilities that keep and that remove a bonded channel's fold at the one
/// size measured, `L/d = 8`, `W/d = 16`: the fine mesh folds at `G/K = 3.5e-5` and not at
/// 5e-5 (docs/channel.md, "A compressible slab"; wider channels keep it longer).
pub const FOLD_KEPT_COMPRESSIBILITY: f64 = 3.5e-5;
pub const FOLD_LOST_COMPRESSIBILITY: f64 = 5e-5;

impl ChannelCutoff {
    /// Validity warnings: the lubrication and small-strain assumptions, and the
    /// incompressible slab the table assumes.
    pub fn warnings(&self) -> Vec<String> {
        let d = &self.design;
        let mut out = vec![format!(
            "incompressible slab assumed: at L/d = 8, W/d = 16 (the size measured) G/K = {FOLD_LOST_COMPRESSIBILITY:.1e} takes the fold away and {FOLD_KEPT_COMPRESSIBILITY:.1e} keeps it, so keep K above {} for this G (docs/channel.md); `softfuse verify --bulk-modulus K` solves the real slab",
            units::format(
                Kind::Pressure,
                d.modulus / FOLD_KEPT_COMPRESSIBILITY,
                units::UnitSystem::Engineering
            )
        )];
        if d.width / d.gap < 20.0 {
            out.push(format!(
                "W/b = {:.1}: the gap is not thin against the width; lubrication assumes W/b >> 1",
                d.width / d.gap
            ));
        }
        if d.gap / d.depth > 0.1 {
            out.push(format!(
                "b/d = {:.3}: the bulge is not a small strain of the slab (linear elasticity assumes b/d << 1)",
                d.gap / d.depth
            ));
        }
        out
    }
}
