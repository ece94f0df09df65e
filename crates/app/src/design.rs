//! The design queries: `qc` (the cutoff flux), `size` (one parameter for a target cutoff)
//! and `verify` (the design re-solved with the full solver), of the radial cell or, with
//! the channel's inputs, of the channel fuse. The design crate does the work.

use crate::channel::design::{
    ChannelCutoffOutput, ChannelVerifyOutput, Takes, refuse_radial_flags,
};
use crate::inputs::DesignInputs;
use crate::requests::{QcRequest, SizeRequest, VerifyRequest};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::channel::{ChannelDesign, ChannelText};
use softfuse_design::channel_size::{ChannelParam, ChannelSizing};
use softfuse_design::surrogate::Surrogates;
use softfuse_design::units::{self, Kind};
use softfuse_design::verify::VerifyProgress;
use softfuse_design::{DesignError, DesignReport};
use softfuse_solver::mesh::MeshSpec;

/// `qc`'s answer: the radial cell's report or the channel fuse's cutoff.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum QcOutput {
    Radial(Box<DesignReport>),
    Channel(Box<ChannelCutoffOutput>),
}

/// `size`'s answer: the radial cell's report (its sizing inside) or the channel's sizing.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum SizeOutput {
    Radial(Box<DesignReport>),
    Channel(Box<ChannelSizeOutput>),
}

/// `verify`'s answer: the radial cell's report (its verification inside) or the channel's.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum VerifyOutput {
    Radial(Box<DesignReport>),
    Channel(Box<ChannelVerifyOutput>),
}

/// `size` of the channel fuse: every solution with its band.
#[derive(Debug, Serialize)]
pub struct ChannelSizeOutput {
    pub geometry: &'static str,
    pub side_walls: &'static str,
    pub sizing: ChannelSizing,
    pub units: &'static str,
    /// The parameter sized and the target cutoff (what the text report heads with).
    #[serde(skip)]
    pub parameter: ChannelParam,
    #[serde(skip)]
    pub target: f64,
}

/// `qc`.
pub fn qc(request: &QcRequest, surrogates: &Surrogates) -> Result<QcOutput, AppError> {
    let d = &request.design;
    d.check()?;
    if d.channel() {
        return Ok(QcOutput::Channel(Box::new(crate::channel::design::qc(d)?)));
    }
    let eval = softfuse_design::evaluate(&d.query(None)?, surrogates)?;
    Ok(QcOutput::Radial(Box::new(eval.report)))
}

/// `size`.
pub fn size(request: &SizeRequest, surrogates: &Surrogates) -> Result<SizeOutput, AppError> {
    let d = &request.design;
    d.check()?;
    if d.channel() {
        return Ok(SizeOutput::Channel(Box::new(channel_size(request)?)));
    }
    let p = request.parameter.radial()?;
    let eval =
        softfuse_design::evaluate(&d.query(Some((p, request.target.as_str())))?, surrogates)?;
    Ok(SizeOutput::Radial(Box::new(eval.report)))
}

/// `verify`: the fold with its error bar on the requested mesh pair (and with `transient`
/// a time run), against the surrogate's answer.
pub fn verify(
    request: &VerifyRequest,
    surrogates: &Surrogates,
    run: Run<'_>,
) -> Result<VerifyOutput, AppError> {
    let d = &request.design;
    d.check()?;
    if d.channel() {
        return Ok(VerifyOutput::Channel(Box::new(
            crate::channel::design::verify(request, run)?,
        )));
    }
    let mut eval = softfuse_design::evaluate(&d.query(None)?, surrogates)?;
    verify_evaluation(&mut eval, surrogates, &request.mesh, request.transient, run)?;
    Ok(VerifyOutput::Radial(Box::new(eval.report)))
}

/// Verifies an evaluated design with the full solver on `mesh` (and with `transient` a
/// time run), the results put in its report.
pub fn verify_evaluation(
    eval: &mut softfuse_design::Evaluation,
    surrogates: &Surrogates,
    mesh: &str,
    transient: bool,
    run: Run<'_>,
) -> Result<(), AppError> {
    let spec = MeshSpec::parse(mesh.trim())?;
    let v = softfuse_design::verify::verify(&eval.design, surrogates, spec, |p: &_| {
        run.say(match *p {
            VerifyProgress::Factorising { stage } => crate::fold_message(stage, 2, None),
            VerifyProgress::Branch {
                stage,
                bulge_height,
            } => format!("mesh {stage}/2: branch at bulge {bulge_height:.3} b"),
            VerifyProgress::OffCentre { stage } => format!("off-centre {}", stage.progress()),
        });
        run.go_on()
    })?;
    eval.report.verification = Some(v);
    // A compressible slab above its cutoff: what qc said of the trip, with full solves.
    if let Some(o) = eval.operating.as_ref().filter(|o| o.throttles) {
        let (q, port) = (o.flux, o.inlet_radius);
        eval.report.trip_check = Some(softfuse_design::trip::trip_check(
            &eval.design,
            surrogates,
            q,
            port,
            spec,
            |p: &softfuse_design::trip::TripProgress| {
                run.say(format!("the trip: mesh {}/2", p.stage));
                run.go_on()
            },
        )?);
    }
    if transient {
        // At the operating flux when it chokes (the surrogate's time is then in the
        // report to compare with), else at 1.05 Q_c.
        let ratio = eval
            .operating
            .as_ref()
            .map(|o| o.flux_ratio)
            .filter(|r| *r > 1.0)
            .unwrap_or(1.05);
        run.say(format!(
            "time evolution at {ratio:.4} Q_c from the undeformed cell"
        ));
        eval.report.transient = Some(softfuse_design::verify::transient_check_observed(
            &eval.design,
            surrogates,
            spec,
            ratio,
            |p: &softfuse_solver::transient::Sample| {
                run.say(format!(
                    "time runs at {ratio:.4} Q_c: t = {} t*, min gap {:.4} b",
                    units::significant(p.time, 4),
                    p.min_gap
                ));
                run.go_on()
            },
        )?);
    }
    Ok(())
}

/// The channel design of the inputs with `param` (the input sized or swept) at its
/// stand-in value where it is not given.
pub fn channel_design_sizing(
    a: &DesignInputs,
    param: ChannelParam,
) -> Result<ChannelDesign, DesignError> {
    let given = |p: ChannelParam, text: Option<&str>| -> Option<String> {
        text.map(str::to_string)
            .or_else(|| (p == param).then(|| p.stand_in().to_string()))
    };
    ChannelDesign::parse(&ChannelText {
        length: given(ChannelParam::Length, a.channel_length.as_deref()).as_deref(),
        width: given(ChannelParam::Width, a.channel_width.as_deref()).as_deref(),
        depth: given(ChannelParam::Depth, a.depth.as_deref()).as_deref(),
        gap: given(ChannelParam::Gap, a.gap.as_deref()).as_deref(),
        modulus: given(ChannelParam::Modulus, a.modulus.as_deref()).as_deref(),
        viscosity: given(ChannelParam::Viscosity, a.viscosity.as_deref()).as_deref(),
    })
}

/// `size PARAM --target Q` of the channel fuse.
fn channel_size(args: &SizeRequest) -> Result<ChannelSizeOutput, AppError> {
    let a = &args.design;
    let param = args.parameter.channel().ok_or(DesignError::Conflict {
        field: "radius",
        reason: "the channel fuse has no radius: size gap, modulus, viscosity, depth, channel-width or channel-length".into(),
    })?;
    refuse_radial_flags(
        a,
        Takes::default(),
        "sizing the channel fuse takes --target,",
    )?;
    let target = units::parse("target", Kind::Flux, &args.target)?;
    let design = channel_design_sizing(a, param)?;
    let surrogate = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .map_err(|e| AppError::Solver(e.to_string()))?;
    let sizing = design.size(param, target, surrogate)?;
    Ok(ChannelSizeOutput {
        geometry: "channel",
        side_walls: "bonded",
        sizing,
        units: "SI (m, Pa, Pa s, m^3/s)",
        parameter: param,
        target,
    })
}
