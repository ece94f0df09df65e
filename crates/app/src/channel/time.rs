//! `simulate` for the channel fuse: scaled (`--channel-length L/d
//! --channel-width W/d`, plain numbers; times in `t*`, fluxes as `Lambda`) or a design
//! (the same flags with units, with `--depth --gap --modulus --viscosity`; times in s,
//! pressures in Pa). Text, JSON or the quoted run's steps as CSV. No physics: the
//! solver's channel time study and the design crate's scales do the work.

use crate::design_text::f;
use crate::requests::{RADIAL_CHOKE_GAP, SimulateRequest};
use crate::{AppError, Run};
use serde::Serialize;
use softfuse_design::DesignError;
use softfuse_design::channel::{ChannelDesign, ChannelText};
use softfuse_design::units::{Kind, UnitSystem};
use softfuse_plot::channel::{ChannelRunFigureData, ChannelRunSeries, channel_run_figure};
use softfuse_solver::channel::{
    CHANNEL_CHOKE_GAP, CHANNEL_RUN_TOLERANCE, ChannelDrive, ChannelGeometry, ChannelMesh,
    ChannelMeshSpec, ChannelProgress, ChannelRunProgress, ChannelRunSettings, ChannelTimeStudy,
    ChannelTimeVerdict, SideWalls, channel_time_study,
};
use softfuse_solver::{Slab, SolverError, budget};

/// The design's scales, where the run is a design's.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Scales {
    /// `t* = 12 mu d^3/(G b^3)` (s), `G b/d` (Pa), `G b^4 W/(12 mu d^2)` (m^3/s).
    pub time: f64,
    pub pressure: f64,
    pub flux: f64,
}

/// `simulate` of the channel fuse: its runs (the quoted mesh's and, with the error bar,
/// the checks) and the verdict.
#[derive(Debug, Serialize)]
pub struct ChannelSimulateOutput {
    pub geometry: &'static str,
    pub channel_length: f64,
    pub channel_width: f64,
    pub side_walls: &'static str,
    /// The channel's choke threshold (units of b).
    pub choke_gap: f64,
    /// The design's scales (null in scaled mode): multiply the scaled values by them.
    pub scales: Option<Scales>,
    #[serde(flatten)]
    pub study: ChannelTimeStudy,
    pub verdict_text: String,
    /// The geometry solved (what the text report heads with).
    #[serde(skip)]
    pub channel: ChannelGeometry,
}

/// Whether the channel flags select the channel's time run.
pub fn selected(args: &SimulateRequest) -> bool {
    args.cell.design.channel() || args.cell.side_walls.is_some()
}

/// A plain number (a scaled `L/d`) or `None` for a value with units.
fn plain(text: Option<&str>) -> Option<f64> {
    text.and_then(|t| t.trim().parse::<f64>().ok())
}

/// `softfuse simulate --channel-length ... --channel-width ...`.
pub fn simulate(args: &SimulateRequest, run: Run<'_>) -> Result<ChannelSimulateOutput, AppError> {
    let cell = &args.cell;
    let d = &cell.design;
    if cell.aspect.is_some() || d.radius.is_some() || d.preset.is_some() {
        return Err(AppError::Input(
            "invalid --aspect/--radius/--preset with --channel-length/--channel-width: give one geometry".into(),
        ));
    }
    for (given, flag) in [
        (args.pressure_drop.is_some(), "pressure-drop"),
        (args.scaled_pressure_drop.is_some(), "scaled-pressure-drop"),
        (d.inlet_offset.is_some(), "inlet-offset"),
        (d.inlet_radius.is_some(), "inlet-radius"),
        (cell.far_field.is_some(), "far-field"),
        (d.bulk_modulus.is_some(), "bulk-modulus"),
        (d.poisson.is_some(), "poisson"),
        (cell.compressibility.is_some(), "compressibility"),
        (!d.tol.is_empty(), "tol"),
        (d.density.is_some(), "density"),
        (d.samples.is_some(), "samples"),
    ] {
        if given {
            return Err(AppError::Input(format!(
                "--{flag}: not taken by the channel fuse's time run (a constant flux into an incompressible slab: --flux, --flux-ratio or, scaled, --fsi-parameter)"
            )));
        }
    }
    let (l, w) = (d.channel_length.as_deref(), d.channel_width.as_deref());
    let side_walls = match cell.side_walls.as_deref() {
        None => SideWalls::Bonded,
        Some(t) => SideWalls::parse(t.trim())?,
    };
    let scaled = match (plain(l), plain(w)) {
        (Some(l), Some(w)) => Some((l, w)),
        _ if l.is_none() || w.is_none() => {
            return Err(AppError::Input(
                "channel-length: the channel fuse needs both --channel-length and --channel-width (plain numbers L/d, W/d for a scaled run; lengths with units for a design)".into(),
            ));
        }
        (Some(_), None) | (None, Some(_)) => {
            return Err(AppError::Input(
                "channel-length: give --channel-length and --channel-width both as plain numbers (L/d, W/d: a scaled run) or both with units (a design)".into(),
            ));
        }
        (None, None) => None,
    };
    let (geometry, design, drive) = match scaled {
        Some((l, w)) => {
            for (given, flag) in [
                (d.depth.is_some(), "depth"),
                (d.gap.is_some(), "gap"),
                (d.modulus.is_some(), "modulus"),
                (d.viscosity.is_some(), "viscosity"),
                (d.flux.is_some(), "flux"),
                (args.end_time.is_some(), "end-time"),
            ] {
                if given {
                    return Err(AppError::Input(format!(
                        "--{flag}: a scaled channel run (plain --channel-length L/d, --channel-width W/d) takes --flux-ratio or --fsi-parameter; give the channel's lengths with units for a design"
                    )));
                }
            }
            let drive = match (args.flux_ratio, args.fsi_parameter) {
                (Some(r), None) => ChannelDrive::FluxRatio(r),
                (None, Some(x)) => ChannelDrive::Flux(x),
                _ => {
                    return Err(AppError::Input(
                        "simulate: a scaled channel run takes --flux-ratio Q/Q_c or --fsi-parameter Lambda (one of them)".into(),
                    ));
                }
            };
            (ChannelGeometry::new(l, w, side_walls)?, None, drive)
        }
        None => {
            if side_walls != SideWalls::Bonded {
                return Err(AppError::Input(
                    "side-walls: a channel design has bonded side walls (a slab cured in its mould); frictionless walls are the scaled solver's plane-strain check".into(),
                ));
            }
            if args.fsi_parameter.is_some() {
                return Err(AppError::Input(
                    "--fsi-parameter: scaled mode only (plain --channel-length L/d); a design takes --flux or --flux-ratio".into(),
                ));
            }
            let design = ChannelDesign::parse(&ChannelText {
                length: l,
                width: w,
                depth: d.depth.as_deref(),
                gap: d.gap.as_deref(),
                modulus: d.modulus.as_deref(),
                viscosity: d.viscosity.as_deref(),
            })?;
            let drive = match (args.flux_ratio, d.flux.as_deref()) {
                (Some(r), None) => ChannelDrive::FluxRatio(r),
                (None, Some(q)) => ChannelDrive::Flux(
                    design.flux_parameter(softfuse_design::units::parse("flux", Kind::Flux, q)?),
                ),
                _ => {
                    return Err(DesignError::Missing { field: "flux" }.into());
                }
            };
            let (l, w) = design.ratios();
            (
                ChannelGeometry::new(l, w, SideWalls::Bonded)?,
                Some(design),
                drive,
            )
        }
    };
    if let ChannelDrive::FluxRatio(r) = drive {
        if !(r.is_finite() && r > 0.0 && r <= 1e3) {
            return Err(AppError::Input(format!(
                "invalid flux-ratio = {r}: expected a value in (0, 1000]"
            )));
        }
    }
    let scales = design.map(|d| Scales {
        time: d.time_scale(),
        pressure: d.pressure_scale(),
        flux: d.flux_scale(),
    });
    let end_time = match (&args.end_time, scales) {
        (Some(t), Some(s)) => softfuse_design::units::parse("end-time", Kind::Time, t)? / s.time,
        _ => args.scaled_end_time,
    };
    let spec = ChannelMeshSpec::parse(cell.mesh.as_deref().unwrap_or("default").trim())?;
    let mut specs = vec![spec];
    if args.error_bar {
        specs.push(spec.refined(1));
    }
    for s in specs {
        ChannelMesh::new(geometry, s)?.check_within(budget::budget())?;
    }
    // The channel's own closure threshold unless one is asked for.
    let choke_gap = if cell.run.choke_gap == RADIAL_CHOKE_GAP {
        CHANNEL_CHOKE_GAP
    } else {
        cell.run.choke_gap
    };
    let tolerance = if cell.run.tolerance == softfuse_solver::transient::DEFAULT_TOLERANCE {
        CHANNEL_RUN_TOLERANCE
    } else {
        cell.run.tolerance
    };
    let settings = ChannelRunSettings {
        tolerance,
        choke_gap,
        end_time,
        ..ChannelRunSettings::default()
    };
    // The figure's format is checked before any work.
    if let Some(p) = &args.plot {
        crate::figure_file::check_figure_path(&p.display().to_string())?;
    }
    let observer = |e: &ChannelRunProgress| {
        match e {
            ChannelRunProgress::Fold(ChannelProgress::Point(p)) => run.say(format!(
                "fold: Lambda = {:.5}, bulge {:.4} b",
                p.flux, p.bulge_height
            )),
            ChannelRunProgress::Step {
                run: index,
                runs,
                sample,
            } => run.say(format!(
                "run {index}/{runs}: t = {:.4e} t*, minimum gap {:.4} b",
                sample.time, sample.min_gap
            )),
            ChannelRunProgress::Fold(_) => {}
        }
        run.go_on()
    };
    let study = channel_time_study(
        geometry,
        spec,
        Slab::INCOMPRESSIBLE,
        drive,
        settings,
        args.error_bar,
        observer,
    )
    .map_err(|e| match e {
        SolverError::InvalidParameter {
            name: "flux ratio", ..
        } => AppError::Input(format!(
            "{e} (the time run's --fsi-parameter or --flux sets Lambda directly)"
        )),
        other => other.into(),
    })?;
    let sys = d.units.system();
    if let Some(path) = &args.plot {
        let figure = channel_run_figure(&figure_data(&study, geometry, scales, choke_gap));
        crate::figure_file::write_figure(&figure, &path.display().to_string())?;
    }
    let verdict_text = verdict_text(&study, scales, sys);
    Ok(ChannelSimulateOutput {
        geometry: "channel",
        channel_length: geometry.length,
        channel_width: geometry.width,
        side_walls: geometry.side_walls.label(),
        choke_gap,
        scales,
        study,
        verdict_text,
        channel: geometry,
    })
}

/// A time in the design's units, or in `t*`.
pub fn time(t: f64, scales: Option<Scales>, sys: UnitSystem) -> String {
    match scales {
        Some(s) => f(Kind::Time, t * s.time, sys),
        None => format!("{t:.6} t*"),
    }
}

pub fn pressure(p: f64, scales: Option<Scales>, sys: UnitSystem) -> String {
    match scales {
        Some(s) => f(Kind::Pressure, p * s.pressure, sys),
        None => format!("{p:.5} G b/d"),
    }
}

fn verdict_text(study: &ChannelTimeStudy, scales: Option<Scales>, sys: UnitSystem) -> String {
    let bar = study.runs.len() > 1;
    match study.verdict {
        ChannelTimeVerdict::Chokes {
            time: t,
            error,
            time_error,
            mesh_error,
            threshold_error,
        } => {
            if bar {
                format!(
                    "CHOKES at t = {} ± {} (time steps {}, mesh {}, closure {})",
                    time(t, scales, sys),
                    time(error, scales, sys),
                    time(time_error, scales, sys),
                    time(mesh_error, scales, sys),
                    time(threshold_error, scales, sys)
                )
            } else {
                format!(
                    "CHOKES at t = {} (closure to the threshold within {}; no error bar: --error-bar)",
                    time(t, scales, sys),
                    time(threshold_error, scales, sys)
                )
            }
        }
        ChannelTimeVerdict::Settles {
            min_gap,
            min_gap_error,
            inlet_pressure,
            inlet_pressure_error,
        } => {
            let (gap, p) = if bar {
                (
                    format!("{min_gap:.4} ± {min_gap_error:.1e} b"),
                    format!(
                        "{} ± {}",
                        pressure(inlet_pressure, scales, sys),
                        pressure(inlet_pressure_error, scales, sys)
                    ),
                )
            } else {
                (
                    format!("{min_gap:.4} b"),
                    pressure(inlet_pressure, scales, sys),
                )
            };
            format!(
                "SETTLES: a steady state with minimum gap {gap} and inlet pressure {p}: the cell does not choke at this flux{}",
                if bar { "" } else { " (no error bar: --error-bar)" }
            )
        }
        ChannelTimeVerdict::Undecided => "UNDECIDED: the runs do not agree (or one neither settled nor choked); refine the mesh or extend the end time".into(),
    }
}

/// The runs as the figure's series, in the design's SI units or scaled.
fn figure_data(
    study: &ChannelTimeStudy,
    g: ChannelGeometry,
    scales: Option<Scales>,
    choke_gap: f64,
) -> ChannelRunFigureData {
    let (ts, ps) = scales.map_or((1.0, 1.0), |s| (s.time, s.pressure));
    ChannelRunFigureData {
        title: format!(
            "channel L/d = {:.3}, W/d = {:.3}, {} side walls",
            g.length,
            g.width,
            g.side_walls.label()
        ),
        time_label: if scales.is_some() {
            "time (s)"
        } else {
            "time (units of t*)"
        }
        .into(),
        pressure_label: if scales.is_some() {
            "inlet pressure (Pa)"
        } else {
            "inlet pressure (units of G b/d)"
        }
        .into(),
        runs: study
            .runs
            .iter()
            .map(|r| ChannelRunSeries {
                label: format!(
                    "Lambda = {:.4}, mesh {}, tol {:.0e}",
                    r.flux, r.mesh, r.tolerance
                ),
                gap: r
                    .run
                    .samples
                    .iter()
                    .map(|s| (s.time * ts, s.min_gap))
                    .collect(),
                inlet_pressure: r
                    .run
                    .samples
                    .iter()
                    .map(|s| (s.time * ts, s.inlet_pressure * ps))
                    .collect(),
            })
            .collect(),
        choke_gap,
    }
}
