//! `law`: the fuse's law of a design (its inlet pressure against the flux through the
//! trip) from a full solve; softfuse-design does the work.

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
    let port = match &d.inlet_radius {
        Some(r) => units::parse("inlet-radius", Kind::Length, r)?,
        None => softfuse_design::query::DEFAULT_INLET_RADIUS,
    };
    let mesh = softfuse_solver::MeshSpec::parse(request.mesh.trim())?;
    if let Some(path) = &request.plot {
        crate::figure_file::check_figure_path(path)?;
    }
    run.say(format!(
        "the branch through the trip on the {} mesh",
        mesh.label()
    ));
    let law =
        softfuse_design::law::fuse_law(&eval.design, surrogates, mesh, port, request.max_ratio)?;
    if let Some(path) = &request.plot {
        let figure = softfuse_plot::figures::law(&law, d.units.system());
        crate::figure_file::write_figure(&figure, path)?;
    }
    Ok(law)
}
