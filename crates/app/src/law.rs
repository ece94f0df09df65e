//! `law`: the fuse's law of a design (its inlet pressure against the flux through the
//! trip) from the surrogates or, with `--full`, a full solve; softfuse-design does the
//! work.

use crate::requests::LawRequest;
use crate::{AppError, Run};
use softfuse_design::law::FuseLaw;
use softfuse_design::surrogate::Surrogates;
use softfuse_design::units::{self, Kind};

/// `law`.
pub fn law(
    request: &LawRequest,
    surrogates: &Surrogates,
    run: Run<'_>,
) -> Result<FuseLaw, AppError> {
    let d = &request.design;
    d.check()?;
    if d.flux.is_some() {
        return Err(AppError::Input(
            "--flux: law traces every flux (give --max-ratio for how far above the cutoff)".into(),
        ));
    }
    let eval = softfuse_design::evaluate(&d.query(None)?, surrogates)?;
    if eval.design.inlet_offset > 0.0 {
        return Err(AppError::Input(
            "--inlet-offset: law is the centred cell's (give 0 or leave it out)".into(),
        ));
    }
    if !(request.max_ratio.is_finite() && request.max_ratio > 1.0) {
        return Err(AppError::Input(format!(
            "--max-ratio: `{}`: give an overload Q/Q_c above 1",
            request.max_ratio
        )));
    }
    let port = match &d.inlet_radius {
        Some(r) => units::parse("inlet-radius", Kind::Length, r)?,
        None => softfuse_design::query::DEFAULT_INLET_RADIUS,
    };
    let mesh = softfuse_solver::MeshSpec::parse(request.mesh.trim())?;
    if let Some(path) = &request.plot {
        crate::figure_file::check_figure_path(path)?;
    }
    let law = if request.full {
        run.say(format!(
            "the branch through the trip on the {} mesh",
            mesh.label()
        ));
        softfuse_design::law::fuse_law(&eval.design, surrogates, mesh, port, request.max_ratio)?
    } else {
        softfuse_design::law::law_from_surrogate(&eval.design, surrogates, port, request.max_ratio)?
    };
    if let Some(path) = &request.plot {
        let figure = softfuse_plot::trip::law(&law, d.units.system());
        crate::figure_file::write_figure(&figure, path)?;
    }
    Ok(law)
}
