//! `fold`: the fold of the steady branch (the critical constant) of the scaled radial
//! cell, with its error bar from the next finer mesh; of the off-centre cell
//! (`inlet_offset`); or of the channel fuse (its channel inputs). The JSON keys of the
//! radial fold are the column names of the critical-constant table (`aspect, f_crit,
//! c_crit, c_err, beta_crit, l_bl, w0`), and `A` is written the one way `AspectRatio`
//! serialises (a number, or the string "inf" for the boundary layer).

use crate::channel::fold::ChannelFoldOutput;
use crate::inputs::SlabInputs;
use crate::requests::FoldRequest;
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_solver::convergence::{FoldWithError, PairProgress};
use softfuse_solver::offcentre::estimate::{
    EstimateStage, OffCentreFoldWithError, fold_with_error,
};
use softfuse_solver::offcentre::{AngularResolution, OffCentreFold, OffCentreProblem};
use softfuse_solver::steady::{FoldResult, MeshSummary, PhaseTiming};
use softfuse_solver::{AspectRatio, Geometry, SOLVER_VERSION};

/// `fold`'s answer.
#[derive(Serialize)]
#[serde(untagged)]
pub enum FoldOutput {
    Radial(Box<RadialFoldOutput>),
    OffCentre(Box<OffCentreFoldOutput>),
    Channel(Box<ChannelFoldOutput>),
}

/// The radial cell's fold, with the phase timings when asked for.
pub struct RadialFoldOutput {
    pub report: FoldReport,
    pub timing: bool,
}

impl Serialize for RadialFoldOutput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.report.json(self.timing).serialize(s)
    }
}

/// The off-centre cell's fold.
pub struct OffCentreFoldOutput {
    pub report: OffCentreReport,
    pub timing: bool,
}

impl Serialize for OffCentreFoldOutput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.report.json().serialize(s)
    }
}

/// `fold`.
pub fn fold(args: &FoldRequest, run: Run<'_>) -> Result<FoldOutput, AppError> {
    if args.channel.selected() {
        return Ok(FoldOutput::Channel(Box::new(crate::channel::fold::fold(
            args, run,
        )?)));
    }
    if args.inlet_offset.is_some() || args.modes.is_some() || args.rays.is_some() {
        return Ok(FoldOutput::OffCentre(Box::new(OffCentreFoldOutput {
            report: offcentre_fold(args, run)?,
            timing: args.timing,
        })));
    }
    let report = if args.no_error {
        run.say(crate::fold_message(1, 1, None));
        let problem = args.slab.problem("default")?;
        FoldReport::without_error(problem.fold_observed(|p: &softfuse_solver::BranchPoint| {
            run.say(crate::fold_message(1, 1, Some(p)));
            run.go_on()
        })?)
    } else {
        let (geometry, slab) = (args.slab.geometry()?, args.slab.slab()?);
        let mesh = args.slab.mesh("default")?;
        FoldReport::with_error(softfuse_solver::convergence::fold_with_error(
            geometry,
            slab,
            mesh,
            |e: &PairProgress<'_>| {
                run.say(match e {
                    PairProgress::Factorising { stage } => crate::fold_message(*stage, 2, None),
                    PairProgress::Branch { stage, point } => {
                        crate::fold_message(*stage, 2, Some(point))
                    }
                });
                run.go_on()
            },
        )?)
    };
    Ok(FoldOutput::Radial(Box::new(RadialFoldOutput {
        report,
        timing: args.timing,
    })))
}

/// Seconds per phase of a solve.
#[derive(Debug, Serialize)]
pub struct TimingJson {
    mesh_s: f64,
    factorisation_s: f64,
    compliance_s: f64,
    continuation_s: f64,
    total_s: f64,
    /// The reference solve of the error bar, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    error_estimate_s: Option<f64>,
}

impl TimingJson {
    fn new(t: &PhaseTiming, error_estimate_s: Option<f64>) -> Self {
        Self {
            mesh_s: t.mesh,
            factorisation_s: t.factorisation,
            compliance_s: t.compliance,
            continuation_s: t.continuation,
            total_s: t.total(),
            error_estimate_s,
        }
    }
}

/// `softfuse fold --json`.
#[derive(Debug, Serialize)]
pub struct FoldJson<'a> {
    aspect: AspectRatio,
    f_crit: f64,
    c_crit: f64,
    /// `|C_h - C_h/2|` (null without an error estimate).
    c_err: Option<f64>,
    beta_crit: f64,
    l_bl: f64,
    w0: Option<f64>,
    w0_over_f: Option<f64>,
    min_gap: f64,
    fold_slope: f64,
    compressibility: f64,
    mesh: &'a MeshSummary,
    solver_version: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    far_field_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    c_err_method: Option<&'a str>,
    /// The other mesh of the error bar's pair (the requested one when the value is the
    /// finer mesh's), and its constant.
    #[serde(skip_serializing_if = "Option::is_none")]
    error_mesh: Option<&'a MeshSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error_mesh_c_crit: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    timing: Option<TimingJson>,
}

/// A fold and, when computed, its error estimate.
pub struct FoldReport {
    pub fold: FoldResult,
    pub error: Option<FoldWithError>,
}

impl FoldReport {
    pub fn without_error(fold: FoldResult) -> Self {
        Self { fold, error: None }
    }

    /// The quoted fold of the pair (`FoldWithError::quoted`: the finer mesh's) with the
    /// pair's error bar.
    pub fn with_error(e: FoldWithError) -> Self {
        Self {
            fold: e.quoted().0.clone(),
            error: Some(e),
        }
    }

    /// The error bar of the quoted value and the other fold of the pair.
    pub fn pair(&self) -> Option<(f64, &FoldResult, &FoldWithError)> {
        self.error.as_ref().map(|e| {
            let (_, bar, other) = e.quoted();
            (bar, other, e)
        })
    }

    pub fn json(&self, timing: bool) -> FoldJson<'_> {
        let f = &self.fold;
        let pair = self.pair();
        FoldJson {
            aspect: f.geometry.aspect(),
            f_crit: f.f_crit,
            c_crit: f.c_crit,
            c_err: pair.map(|(bar, _, _)| bar),
            beta_crit: f.beta_crit,
            l_bl: f.l_bl,
            w0: f.w0,
            w0_over_f: f.w0.map(|w| w / f.f_crit),
            min_gap: 1.0 - f.beta_crit,
            fold_slope: f.fold_slope,
            compressibility: f.compressibility,
            mesh: &f.mesh,
            solver_version: SOLVER_VERSION,
            far_field_length: match f.geometry {
                Geometry::BoundaryLayer { far_field_length } => Some(far_field_length),
                Geometry::Axisymmetric { .. } => None,
            },
            c_err_method: pair.map(|(_, _, e)| e.method.as_str()),
            error_mesh: pair.map(|(_, other, _)| &other.mesh),
            error_mesh_c_crit: pair.map(|(_, other, _)| other.c_crit),
            timing: timing
                .then(|| TimingJson::new(&f.timing, pair.map(|(_, o, _)| o.timing.total()))),
        }
    }
}

/// Offsets the command accepts (the solver's range is symmetric: the inlet on `theta =
/// pi` is this cell turned over).
const OFFSET_RANGE: (f64, f64) = (0.0, softfuse_solver::offcentre::OFFSET_RANGE.1);

/// The offset and the aspect ratio, checked (one line naming the field and the range).
pub fn checked_offcentre(offset: Option<f64>, slab: &SlabInputs) -> Result<(f64, f64), AppError> {
    let offset = offset.unwrap_or(0.0);
    if !(offset.is_finite() && offset >= OFFSET_RANGE.0 && offset < OFFSET_RANGE.1) {
        return Err(AppError::Input(format!(
            "invalid inlet-offset = {offset}: expected e/R_o in [{}, {}) (the inlet's distance from the centre over the cell radius)",
            OFFSET_RANGE.0, OFFSET_RANGE.1
        )));
    }
    let softfuse_solver::Geometry::Axisymmetric { aspect_ratio } = slab.geometry()? else {
        return Err(AppError::Input(
            "invalid aspect = inf with --inlet-offset: expected a finite A (the 2D layer has no centre)".into(),
        ));
    };
    if !slab.slab()?.is_incompressible() {
        return Err(AppError::Input(
            "invalid compressibility with --inlet-offset: the off-centre cell is solved for an incompressible slab only".into(),
        ));
    }
    Ok((offset, aspect_ratio))
}

fn offcentre_fold(args: &FoldRequest, run: Run<'_>) -> Result<OffCentreReport, AppError> {
    let (offset, aspect_ratio) = checked_offcentre(args.inlet_offset, &args.slab)?;
    let resolution = AngularResolution {
        modes: args.modes.unwrap_or(AngularResolution::DEFAULT.modes),
        rays: args.rays.unwrap_or(AngularResolution::DEFAULT.rays),
    };
    let mesh = args.slab.mesh("default")?;
    Ok(if args.no_error {
        run.say("the off-centre fold");
        OffCentreReport {
            fold: OffCentreProblem::new(aspect_ratio, offset, mesh, resolution)?.fold()?,
            error: None,
        }
    } else {
        let e = fold_with_error(aspect_ratio, offset, mesh, resolution, |stage| {
            run.say(format!(
                "{} ({} of {})",
                stage.describe(),
                stage.number(),
                EstimateStage::COUNT
            ));
        })?;
        OffCentreReport {
            fold: e.quoted.clone(),
            error: Some(e),
        }
    })
}

/// The off-centre fold and, when computed, its error estimate.
pub struct OffCentreReport {
    pub fold: OffCentreFold,
    pub error: Option<OffCentreFoldWithError>,
}

#[derive(Serialize)]
pub struct OffCentreFoldJson<'a> {
    aspect: f64,
    inlet_offset: f64,
    c_crit: f64,
    c_err: Option<f64>,
    c_err_method: Option<&'static str>,
    mesh_change: Option<f64>,
    angular_change: Option<f64>,
    centred_c_crit: Option<f64>,
    f_crit: f64,
    beta_crit: f64,
    bulge_angle: f64,
    min_gap: f64,
    modes: usize,
    rays: usize,
    mesh: &'a str,
    rim_bulge: Vec<[f64; 2]>,
    rim_flux: &'a [f64],
    solver_version: &'static str,
    fold: &'a OffCentreFold,
}

/// How the bar is made, in words.
pub const OFFCENTRE_METHOD: &str =
    "the finer mesh's fold; bar = |C(finer mesh) - C(mesh)| + |C(2M modes, 2N-1 rays) - C(M, N)|";

impl OffCentreReport {
    pub fn json(&self) -> OffCentreFoldJson<'_> {
        let f = &self.fold;
        OffCentreFoldJson {
            aspect: f.aspect_ratio,
            inlet_offset: f.inlet_offset,
            c_crit: f.c_crit,
            c_err: self.error.as_ref().map(|e| e.c_err),
            c_err_method: self.error.as_ref().map(|_| OFFCENTRE_METHOD),
            mesh_change: self.error.as_ref().map(|e| e.mesh_change),
            angular_change: self.error.as_ref().map(|e| e.angular_change),
            centred_c_crit: f.centred_c_crit,
            f_crit: f.f_crit,
            beta_crit: f.beta_crit,
            bulge_angle: f.bulge_angle,
            min_gap: 1.0 - f.beta_crit,
            modes: f.resolution.modes,
            rays: f.resolution.rays,
            mesh: &f.mesh,
            rim_bulge: f.rim_bulge.iter().map(|(t, b)| [*t, *b]).collect(),
            rim_flux: &f.rim_flux,
            solver_version: softfuse_solver::SOLVER_VERSION,
            fold: f,
        }
    }
}
