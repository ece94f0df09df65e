//! `branch`: the steady branch of the scaled slab from rest through its fold (an
//! incompressible slab's up to `max_bulge`; a compressible slab's on to near contact,
//! continued in the flux where the bulge stalls; the off-centre cell's from rest to its
//! fold). The solver does the work.

use crate::fold::checked_offcentre;
use crate::requests::{BranchRequest, DEFAULT_MAX_BULGE as INCOMPRESSIBLE_MAX_BULGE};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_solver::offcentre::{
    AngularResolution, OffCentreBranchPoint, OffCentreFold, OffCentreProblem,
};
use softfuse_solver::steady::{BranchPoint, FoldResult, MeshSummary};
use softfuse_solver::{AspectRatio, Geometry, SolverError};

/// `branch`'s answer.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum BranchOutput {
    Radial(Box<RadialBranch>),
    OffCentre(Box<OffCentreBranch>),
}

/// The radial cell's branch.
#[derive(Debug)]
pub struct RadialBranch {
    pub geometry: Geometry,
    pub mesh: MeshSummary,
    pub points: Vec<BranchPoint>,
    pub fold: Option<FoldResult>,
    /// How a compressible slab's branch was traced.
    pub trace: Option<CompressibleTraceJson>,
}

impl Serialize for RadialBranch {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        branch_json(
            self.geometry,
            &self.points,
            self.fold.as_ref(),
            self.trace.clone(),
        )
        .serialize(s)
    }
}

/// The off-centre cell's branch from rest to its fold.
#[derive(Debug, Serialize)]
pub struct OffCentreBranch {
    pub aspect: f64,
    pub inlet_offset: f64,
    pub points: Vec<OffCentreBranchPoint>,
    pub fold: OffCentreFold,
}

/// `branch`.
pub fn branch(args: &BranchRequest, run: Run<'_>) -> Result<BranchOutput, AppError> {
    if args.inlet_offset.is_some() {
        let (offset, aspect_ratio) = checked_offcentre(args.inlet_offset, &args.slab)?;
        let mesh = args.slab.mesh("default")?;
        run.say("the off-centre branch from rest");
        let fold = OffCentreProblem::new(aspect_ratio, offset, mesh, AngularResolution::DEFAULT)?
            .fold_from_rest()?;
        return Ok(BranchOutput::OffCentre(Box::new(OffCentreBranch {
            aspect: aspect_ratio,
            inlet_offset: offset,
            points: fold.branch.clone(),
            fold,
        })));
    }
    let geometry = args.slab.geometry()?;
    // Refuse a bad bulge height before paying for the factorisation.
    if !(args.max_bulge.is_finite() && args.max_bulge > 0.0 && args.max_bulge < 0.99) {
        return Err(AppError::Input(format!(
            "invalid max-bulge = {}: expected a bulge height in (0, 0.99)",
            args.max_bulge
        )));
    }
    run.say("assembling and factorising the slab");
    let problem = args.slab.problem("default")?;
    if problem.slab().is_incompressible() && args.max_bulge > INCOMPRESSIBLE_MAX_BULGE {
        return Err(AppError::Input(format!(
            "invalid max-bulge = {}: expected at most {INCOMPRESSIBLE_MAX_BULGE} for an incompressible slab (beyond it the continuation in the bulge height stalls in the rim corner, between 0.86 and 0.90 depending on A and the mesh)",
            args.max_bulge
        )));
    }
    if !problem.slab().is_incompressible() {
        // A compressible slab's branch goes on rising (or rises again) to near
        // contact: trace it by the study's continuation, in F once the bulge
        // parameter stalls in the rim corner.
        // Up to Lambda = 1000 (a thousand times the rim-flux scale): beyond any
        // design, and far past where a compressible branch has shown what it does.
        run.say("tracing the compressible branch to near contact");
        let trace =
            softfuse_solver::compressibility::trace_branch(&problem, args.max_bulge, 1000.0)?;
        run.say("locating the fold");
        let fold = match problem.fold() {
            Ok(f) => Some(f),
            Err(SolverError::NoFold { .. }) => None,
            Err(e) => return Err(e.into()),
        };
        return Ok(BranchOutput::Radial(Box::new(RadialBranch {
            geometry,
            mesh: problem.mesh().clone(),
            points: trace.points,
            fold,
            trace: Some(CompressibleTraceJson {
                compressibility: problem.slab().compressibility,
                continued_in_flux_from_bulge: trace.switched_to_flux_at,
                stopped: trace.stopped.to_string(),
            }),
        })));
    }
    let (points, fold) = problem.branch_observed(args.max_bulge, |p: &BranchPoint| {
        run.say(crate::fold_message(1, 1, Some(p)));
        run.go_on()
    })?;
    Ok(BranchOutput::Radial(Box::new(RadialBranch {
        geometry,
        mesh: problem.mesh().clone(),
        points,
        fold,
        trace: None,
    })))
}

/// One point of a steady branch in `softfuse branch --json`.
#[derive(Debug, Serialize)]
#[allow(non_snake_case)] // the keys are the paper's symbols
pub struct BranchPointJson {
    F: f64,
    Lambda: f64,
    beta: f64,
    w0: Option<f64>,
    L_BL: f64,
    min_gap: f64,
}

/// The fold of a branch in `softfuse branch --json`.
#[derive(Debug, Serialize)]
pub struct BranchFoldJson {
    f_crit: f64,
    c_crit: f64,
    beta_crit: f64,
    l_bl: f64,
    w0: Option<f64>,
}

/// How a compressible slab's branch was traced (`softfuse branch --compressibility`).
#[derive(Debug, Clone, Serialize)]
pub struct CompressibleTraceJson {
    pub compressibility: f64,
    /// Bulge height at which the trace switched to the flux as parameter.
    pub continued_in_flux_from_bulge: Option<f64>,
    pub stopped: String,
}

/// `softfuse branch --json`.
#[derive(Debug, Serialize)]
pub struct BranchJson {
    aspect: AspectRatio,
    points: Vec<BranchPointJson>,
    fold: Option<BranchFoldJson>,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    trace: Option<CompressibleTraceJson>,
}

pub fn branch_json(
    g: Geometry,
    points: &[BranchPoint],
    fold: Option<&FoldResult>,
    trace: Option<CompressibleTraceJson>,
) -> BranchJson {
    BranchJson {
        aspect: g.aspect(),
        points: points
            .iter()
            .map(|p| BranchPointJson {
                F: p.flux,
                Lambda: p.rim_flux,
                beta: p.bulge_height,
                w0: p.central_deflection,
                L_BL: p.boundary_layer_width,
                min_gap: p.min_gap,
            })
            .collect(),
        fold: fold.map(|f| BranchFoldJson {
            f_crit: f.f_crit,
            c_crit: f.c_crit,
            beta_crit: f.beta_crit,
            l_bl: f.l_bl,
            w0: f.w0,
        }),
        trace,
    }
}
