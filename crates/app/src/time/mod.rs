//! `simulate` and `characteristic`: the time-dependent runs, of a design in its units
//! (`design`, through softfuse-design's `timerun`), of the scaled slab (`scaled`,
//! `aspect`) or of the channel fuse (`channel::time`). This module owns the requests'
//! split into the modes. No physics.

pub mod design;
pub mod scaled;
pub mod supply;

use crate::inputs::SlabInputs;
use crate::requests::{CharacteristicRequest, SimulateRequest, TimeCell, TimeRunOptions};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::calc::Design;

/// `simulate`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum SimulateOutput {
    Scaled(Box<scaled::ScaledRun>),
    Design(Box<design::DesignRun>),
    Channel(Box<crate::channel::time::ChannelSimulateOutput>),
}

/// `characteristic`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum CharacteristicOutput {
    Scaled(Box<scaled::ScaledCurve>),
    ScaledWithErrors(Box<scaled::ScaledCurveWithErrors>),
    Design(Box<design::DesignCurve>),
}

/// `simulate`.
pub fn simulate(args: &SimulateRequest, run: Run<'_>) -> Result<SimulateOutput, AppError> {
    if crate::channel::time::selected(args) {
        return Ok(SimulateOutput::Channel(Box::new(
            crate::channel::time::simulate(args, run)?,
        )));
    }
    if args.error_bar {
        return Err(AppError::Input(
            "--error-bar: the channel fuse's runs take it; the radial cell's time to choke with its error bar is `characteristic --error-bar`".into(),
        ));
    }
    if args.plot.is_some() {
        return Err(AppError::Input(
            "--plot: the channel fuse's runs take it; the radial cell's figures are `softfuse plot profile|branch|time-current`".into(),
        ));
    }
    Ok(match args.cell.scaled()? {
        Some(slab) => SimulateOutput::Scaled(Box::new(scaled::simulate_scaled(args, &slab, run)?)),
        None => SimulateOutput::Design(Box::new(design::simulate_design(args, run)?)),
    })
}

/// `characteristic`.
pub fn characteristic(
    args: &CharacteristicRequest,
    run: Run<'_>,
) -> Result<CharacteristicOutput, AppError> {
    Ok(match args.cell.scaled()? {
        Some(slab) => scaled::characteristic_scaled(args, &slab, run)?,
        None => CharacteristicOutput::Design(Box::new(design::characteristic_design(args, run)?)),
    })
}

impl TimeRunOptions {
    /// The solver's settings of `--choke-gap` and `--tolerance` (the rest default).
    pub fn settings(&self) -> softfuse_solver::transient::TransientSettings {
        softfuse_solver::transient::TransientSettings {
            choke_gap: self.choke_gap,
            tolerance: self.tolerance,
            ..Default::default()
        }
    }

    /// A design run's limits: `--choke-gap`, `--tolerance`, `end_time` (s) and the
    /// inlet port's radius (m) the pressure is read at.
    pub fn limits(
        &self,
        end_time: Option<f64>,
        inlet_radius: Option<f64>,
    ) -> softfuse_design::timerun::TimeLimits {
        softfuse_design::timerun::TimeLimits {
            end_time,
            choke_gap: self.choke_gap,
            tolerance: self.tolerance,
            inlet_radius,
            start_flux: None,
        }
    }
}

impl TimeCell {
    /// The scaled slab of `--aspect`, or `None` for a design.
    pub fn scaled(&self) -> Result<Option<SlabInputs>, AppError> {
        let Some(aspect) = &self.aspect else {
            return Ok(None);
        };
        let poisson = match self.design.poisson.as_deref() {
            None => None,
            Some(text) => Some(text.trim().parse::<f64>().map_err(|_| {
                AppError::Input(format!(
                    "invalid poisson = `{}`: expected a number in [0.4516, 0.5]",
                    softfuse_solver::error::sanitised(text)
                ))
            })?),
        };
        Ok(Some(SlabInputs {
            aspect: Some(aspect.clone()),
            mesh: self.mesh.clone(),
            far_field: self.far_field,
            compressibility: self.compressibility,
            poisson,
        }))
    }

    /// The design of the design flags; the flags a time run has no use for are refused.
    pub fn design(&self) -> Result<Design, AppError> {
        for (given, name) in [
            (!self.design.tol.is_empty(), "tol"),
            (self.design.density.is_some(), "density"),
        ] {
            if given {
                return Err(AppError::Input(format!(
                    "--{name}: not used by the time runs (simulate, characteristic); qc and size take it"
                )));
            }
        }
        if self.design.inlet_offset.is_some() {
            return Err(AppError::Input(
                "--inlet-offset: the time runs (simulate, characteristic) are of the centred cell; qc, size and verify take it".into(),
            ));
        }
        let surrogate = softfuse_design::surrogate::Surrogates::embedded();
        Ok(softfuse_design::evaluate(&self.design.query(None)?, surrogate)?.design)
    }

    pub fn mesh_spec(&self) -> Result<softfuse_solver::MeshSpec, AppError> {
        Ok(softfuse_solver::MeshSpec::parse(
            self.mesh.as_deref().unwrap_or("default").trim(),
        )?)
    }
}
