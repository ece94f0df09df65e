//! Time runs of a design in its units: `simulate` and `characteristic` without `aspect`,
//! through softfuse-design's `timerun`; SI throughout.

use crate::requests::{CharacteristicRequest, SimulateRequest};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::calc::Design;
use softfuse_design::timerun::{self, CurveProgress, Drive, Sample, TimeFluxCurve, TimeRun};
use softfuse_design::units::{self, Kind};

/// The units of every JSON number of the design-mode time runs.
pub const SI_UNITS: &str = "SI: s, m, m^3/s, m^3, Pa";

/// `simulate` of a design: the design and its run.
#[derive(Debug, Serialize)]
pub struct DesignRun {
    pub units: &'static str,
    pub design: Design,
    pub run: TimeRun,
}

/// `characteristic` of a design: the design and its time-flux curve.
#[derive(Debug, Serialize)]
pub struct DesignCurve {
    pub units: &'static str,
    pub design: Design,
    pub curve: TimeFluxCurve,
}

pub fn simulate_design(args: &SimulateRequest, run: Run<'_>) -> Result<DesignRun, AppError> {
    let cell = &args.cell;
    let design = cell.design()?;
    for (given, scaled) in [
        (args.fsi_parameter.is_some(), "fsi-parameter"),
        (args.scaled_pressure_drop.is_some(), "scaled-pressure-drop"),
    ] {
        if given {
            return Err(AppError::Input(format!(
                "--{scaled}: scaled mode only (give --aspect); a design takes --flux, --flux-ratio or --pressure-drop in units"
            )));
        }
    }
    let parse = |field, kind, text: &str| units::parse(field, kind, text);
    // The port: where a pressure drop is applied, and where every run reads its pressure.
    let port = match &cell.design.inlet_radius {
        Some(r) => Some(parse("inlet-radius", Kind::Length, r)?),
        None => None,
    };
    let supply = args.supply.as_deref().map(str::trim);
    let refuse = |flag: &str, needs: &str| -> Result<(), AppError> {
        Err(AppError::Input(format!(
            "--{flag}: only with --supply {needs}"
        )))
    };
    if supply != Some("syringe") {
        if args.compliance.is_some() {
            refuse("compliance", "syringe")?;
        }
        if args.stall_pressure.is_some() {
            refuse("stall-pressure", "syringe")?;
        }
    }
    if supply != Some("source") && args.resistance.is_some() {
        refuse("resistance", "source")?;
    }
    let port_or_default = port.unwrap_or(softfuse_design::query::DEFAULT_INLET_RADIUS);
    let drive = match supply {
        None | Some("flux") => None,
        Some("syringe") => {
            let (Some(q), None, None) = (&cell.design.flux, args.flux_ratio, &args.pressure_drop)
            else {
                return Err(AppError::Input(
                    "--supply syringe: give the pump's --flux in units (e.g. 30mL/min), not --flux-ratio or --pressure-drop".into(),
                ));
            };
            let Some(c) = &args.compliance else {
                return Err(AppError::Input(
                    "--supply syringe: give --compliance, the syringe and tubing's dV/dp (e.g. 2uL/kPa; an ideal pump is --supply flux)".into(),
                ));
            };
            Some(Drive::Syringe {
                flux: parse("flux", Kind::Flux, q)?,
                compliance: parse("compliance", Kind::Compliance, c)?,
                stall_pressure: match &args.stall_pressure {
                    Some(p) => Some(parse("stall-pressure", Kind::Pressure, p)?),
                    None => None,
                },
                inlet_radius: port_or_default,
            })
        }
        Some("source") => {
            let (Some(p), None, None) = (&args.pressure_drop, args.flux_ratio, &cell.design.flux)
            else {
                return Err(AppError::Input(
                    "--supply source: give the source's --pressure-drop in units (e.g. 20kPa), not --flux or --flux-ratio".into(),
                ));
            };
            Some(Drive::Source {
                pressure: parse("pressure-drop", Kind::Pressure, p)?,
                resistance: match &args.resistance {
                    Some(r) => units::parse_non_negative("resistance", Kind::Resistance, r)?,
                    None => 0.0,
                },
                inlet_radius: port_or_default,
            })
        }
        Some(other) => {
            return Err(AppError::Input(format!(
                "invalid supply = `{}`: expected flux, syringe or source",
                softfuse_solver::error::sanitised(other)
            )));
        }
    };
    let drive = match (
        drive,
        args.flux_ratio,
        &cell.design.flux,
        &args.pressure_drop,
    ) {
        (Some(d), ..) => d,
        (None, Some(flux_ratio), _, _) => Drive::FluxRatio { flux_ratio },
        (None, None, Some(q), _) => Drive::Flux {
            flux: parse("flux", Kind::Flux, q)?,
        },
        (None, None, None, Some(p)) => Drive::PressureDrop {
            pressure_drop: parse("pressure-drop", Kind::Pressure, p)?,
            inlet_radius: port.unwrap_or(softfuse_design::query::DEFAULT_INLET_RADIUS),
        },
        (None, None, None, None) => {
            return Err(AppError::Input(
                "simulate: give --flux (e.g. 30mL/min), --flux-ratio or --pressure-drop (e.g. 2kPa)"
                    .into(),
            ));
        }
    };
    let mut limits = cell.run.limits(
        match &args.end_time {
            Some(t) => Some(parse("end-time", Kind::Time, t)?),
            None => None,
        },
        port,
    );
    limits.start_flux = match &args.from_flux {
        Some(q) => Some(parse("from-flux", Kind::Flux, q)?),
        None => None,
    };
    let sys = cell.design.units.system();
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    run.say("assembling and factorising the slab");
    let result = timerun::time_run(
        &design,
        surrogate,
        cell.mesh_spec()?,
        drive,
        limits,
        |p: &Sample| {
            run.say(format!(
                "t = {}, minimum gap {}",
                units::format_digits(Kind::Time, p.time, sys, 4),
                units::format_digits(Kind::Length, p.min_gap, sys, 4)
            ));
            run.go_on()
        },
    )?;
    Ok(DesignRun {
        units: SI_UNITS,
        design,
        run: result,
    })
}

pub fn characteristic_design(
    args: &CharacteristicRequest,
    run: Run<'_>,
) -> Result<DesignCurve, AppError> {
    let cell = &args.cell;
    if cell.design.inlet_radius.is_some() {
        return Err(AppError::Input(
            "--inlet-radius: not used by characteristic (simulate --pressure-drop takes it)".into(),
        ));
    }
    let design = cell.design()?;
    let sys = cell.design.units.system();
    let operating = match &cell.design.flux {
        Some(q) => Some(units::parse("flux", Kind::Flux, q)?),
        None => None,
    };
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    let curve = timerun::time_flux_curve(
        &design,
        surrogate,
        cell.mesh_spec()?,
        &args.ratios,
        operating,
        cell.run.limits(None, None),
        |p: &CurveProgress| {
            match p {
                CurveProgress::Fold => run.say("the fold (the cutoff the ratios refer to)"),
                CurveProgress::Step {
                    index,
                    runs,
                    flux_ratio,
                    sample,
                } => run.say(format!(
                    "run {} of {runs} at Q/Q_c = {}: t = {}, minimum gap {}",
                    index + 1,
                    units::significant(*flux_ratio, 4),
                    units::format_digits(Kind::Time, sample.time, sys, 4),
                    units::format_digits(Kind::Length, sample.min_gap, sys, 4)
                )),
                CurveProgress::Point(p) => run.row(&format!(
                    "  Q/Q_c = {}: chokes after {}",
                    units::significant(p.flux_ratio, 4),
                    units::format_digits(Kind::Time, p.choke_time, sys, 6)
                )),
            }
            run.go_on()
        },
    )?;
    Ok(DesignCurve {
        units: SI_UNITS,
        design,
        curve,
    })
}
