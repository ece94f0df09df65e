//! `softfuse report --channel-length L --channel-width W ... --out DIR [--verify]`: the
//! channel fuse's report in a folder: `report.md` with its figures (SVG) beside it and
//! `report.json`. The cutoff (or the surrogate's refusal), the tolerances and samples when
//! given, the cutoff against the width and the gap, and with `--verify` the full solve on
//! the verification's mesh pair with its figure. What the report does not cover is listed
//! from what the channel solver computes. No physics here.

use super::design::{Takes, channel_inputs, verification_meshes};
use super::{MeshResult, solve};
use crate::design_text::{f, with_error};
use crate::requests::ReportRequest;
use crate::{AppError, Run};
use softfuse_design::channel::ChannelCutoff;
use softfuse_design::channel_size::{ChannelParam, ChannelSweepPoint};
use softfuse_design::channel_tolerance::{channel_tolerance_band, parse_channel_tolerances};
use softfuse_design::units::{self, Kind};
use softfuse_plot::{Axis, Chart, Figure, Panel, Series, Style};
use softfuse_solver::channel::{ChannelGeometry, SideWalls};
use std::fmt::Write as _;

/// mL/min per m^3/s.
const ML_PER_MIN: f64 = 6e7;

/// `Q_c` with its band against one input (served points only), the design marked.
fn sweep_figure(
    param: ChannelParam,
    points: &[ChannelSweepPoint],
    design_value: f64,
) -> Option<Figure> {
    let served: Vec<(f64, ChannelCutoff)> = points
        .iter()
        .filter_map(|p| p.cutoff.map(|c| (p.value, c)))
        .collect();
    if served.len() < 2 {
        return None;
    }
    let unit = param.kind().si_unit();
    let mut chart = Chart::new(
        format!("channel fuse: Q_c against the {}", param.name()),
        Axis::linear(format!("{} ({unit})", param.name())),
        Axis::linear("cutoff flux Q_c (mL/min)"),
    );
    chart.series.push(Series::new(
        "Q_c and its band",
        served
            .iter()
            .map(|(v, c)| (*v, c.cutoff * ML_PER_MIN))
            .collect(),
        Style::Band {
            low: served
                .iter()
                .map(|(_, c)| (c.cutoff - c.cutoff_error) * ML_PER_MIN)
                .collect(),
            high: served
                .iter()
                .map(|(_, c)| (c.cutoff + c.cutoff_error) * ML_PER_MIN)
                .collect(),
        },
    ));
    chart.marks.push(softfuse_plot::Mark::Vertical {
        x: design_value,
        label: "the design".into(),
        colour: 3,
    });
    Some(Figure::single(Panel::Chart(chart)))
}

/// `report` of the channel fuse: what `report.json` holds, the folder and the figures
/// written.
#[derive(Debug)]
pub struct ChannelReportOutput {
    pub document: serde_json::Value,
    pub dir: std::path::PathBuf,
    pub figures: usize,
}

impl serde::Serialize for ChannelReportOutput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.document.serialize(s)
    }
}

/// `report` of the channel fuse.
pub fn report(args: &ReportRequest, run: Run<'_>) -> Result<ChannelReportOutput, AppError> {
    let a = &args.design;
    let (design, surrogate) = channel_inputs(
        a,
        Takes {
            tolerances: true,
            ..Default::default()
        },
    )?;
    if a.samples.is_some() {
        return Err(AppError::Input(
            "--samples: the channel report gives the worst case over --tol; `softfuse qc --channel-length ... --tol ... --samples N` samples it".into(),
        ));
    }
    let sys = a.units.system();
    let served = design.cutoff(surrogate);
    let tolerances = parse_channel_tolerances(&a.tol, &design)?;
    let band = if tolerances.is_empty() {
        None
    } else {
        Some(channel_tolerance_band(&design, &tolerances, surrogate)?)
    };
    // The verification's meshes are checked against the budget before any work.
    let (l, w) = design.ratios();
    let geometry = ChannelGeometry::new(l, w, SideWalls::Bonded)?;
    let meshes = if args.verify {
        verification_meshes(geometry, &args.mesh)?
    } else {
        Vec::new()
    };
    let dir = &args.out;
    std::fs::create_dir_all(dir)
        .map_err(|e| AppError::Output(format!("cannot create {}: {e}", dir.display())))?;
    let mut figures: Vec<(&str, String, Option<Figure>)> = Vec::new();
    let sweep = |param: ChannelParam, lo: f64, hi: f64| {
        let v = param.value_of(&design);
        let values: Vec<f64> = (0..31)
            .map(|k| v * lo * (hi / lo).powf(k as f64 / 30.0))
            .collect();
        let points = design.sweep(param, &values, surrogate);
        sweep_figure(param, &points, v)
    };
    figures.push((
        "sweep-width.svg",
        "Cutoff flux against the channel's width (half to twice the design's)".into(),
        sweep(ChannelParam::Width, 0.5, 2.0),
    ));
    figures.push((
        "sweep-gap.svg",
        "Cutoff flux against the gap (-20 % to +25 %)".into(),
        sweep(ChannelParam::Gap, 0.8, 1.25),
    ));
    let results = {
        let mut results: Vec<MeshResult> = Vec::new();
        let n = meshes.len();
        for (k, m) in meshes.into_iter().enumerate() {
            let stage = format!("{}/{n}: channel mesh {}", k + 1, m.spec.label());
            let (r, data) = solve(m, softfuse_solver::Slab::INCOMPRESSIBLE, run, &stage, true)?;
            if k + 1 == n {
                figures.push((
                    "solver.svg",
                    format!(
                        "The full solve on mesh {}: the gap at the fold (or where the branch stopped), across the width, and the branch",
                        r.mesh
                    ),
                    Some(softfuse_plot::channel::channel_figure(&data)),
                ));
            }
            results.push(r);
        }
        results
    };
    let mut written = Vec::new();
    for (file, caption, fig) in &figures {
        if let Some(fig) = fig {
            crate::figure_file::write_figure(fig, &dir.join(file).display().to_string())?;
            written.push((*file, caption.clone()));
        }
    }
    let scale = design.flux_scale();
    let mut md = String::new();
    let _ = writeln!(md, "# Channel fuse report\n");
    let _ = writeln!(
        md,
        "A slab of depth d in a rectangular mould of length L and width W (bonded to its base, end walls and side walls) under a gap b; `Q_c = C_ch(L/d, W/d) G b^4 W/(12 mu d^2)`.\n"
    );
    let _ = writeln!(md, "## Inputs\n\n| input | value |\n|---|---|");
    for (name, kind, v) in [
        ("length L", Kind::Length, design.length),
        ("width W", Kind::Length, design.width),
        ("depth d", Kind::Length, design.depth),
        ("gap b", Kind::Length, design.gap),
        ("modulus G", Kind::Pressure, design.modulus),
        ("viscosity mu", Kind::Viscosity, design.viscosity),
    ] {
        let _ = writeln!(md, "| {name} | {} |", f(kind, v, sys));
    }
    let _ = writeln!(md, "\n## Cutoff\n");
    let _ = writeln!(md, "- L/d = {l:.4}, W/d = {w:.4}");
    let _ = writeln!(
        md,
        "- flux scale G b^4 W/(12 mu d^2) = {}",
        f(Kind::Flux, scale, sys)
    );
    match &served {
        Ok(c) => {
            let _ = writeln!(
                md,
                "- critical constant C_ch = {} ± {} (the channel table's bar {} and interpolation {})",
                units::significant(c.constant.c_crit, 6),
                units::sci(c.constant.error, 2),
                units::sci(c.constant.table_error, 2),
                units::sci(c.constant.fit_error, 2)
            );
            let _ = writeln!(
                md,
                "- **cutoff flux Q_c = {}**",
                with_error(Kind::Flux, c.cutoff, c.cutoff_error, sys)
            );
            for warning in c.warnings() {
                let _ = writeln!(md, "- ! {warning}");
            }
        }
        Err(e) => {
            let _ = writeln!(md, "- **not served by the surrogate**: {e}");
        }
    }
    if let Some(b) = &band {
        let _ = writeln!(
            md,
            "\n## Tolerances (worst case, {} designs)\n",
            b.evaluations
        );
        for t in &b.tolerances {
            let kind = t.parameter.kind();
            let _ = writeln!(
                md,
                "- {}: {} to {}",
                t.parameter.name(),
                f(kind, t.low, sys),
                f(kind, t.high, sys)
            );
        }
        let _ = writeln!(
            md,
            "- Q_c from {} to {}; no device in the box cuts off below {} (the rated flux) and every one does above {}",
            f(Kind::Flux, b.cutoff_min.cutoff, sys),
            f(Kind::Flux, b.cutoff_max.cutoff, sys),
            f(Kind::Flux, b.rated_flux, sys),
            f(Kind::Flux, b.guaranteed_choke_flux, sys)
        );
    }
    if !results.is_empty() {
        let _ = writeln!(md, "\n## Verification with the full 3D solver\n");
        for r in &results {
            let what = match (r.c_crit, r.choke_bracket) {
                (Some(c), _) => format!("folds at C_ch = {c:.7}"),
                (None, Some(b)) => format!(
                    "no steady fold; runs from rest settle at Lambda = {:.6} and choke at {:.6}",
                    b.settles, b.chokes
                ),
                (None, None) => format!("no fold up to Lambda = {:.6}", r.point.flux),
            };
            let _ = writeln!(
                md,
                "- mesh {}: {what} (bulge {:.4} b at x = {:.4} d, y = {:.4} d from the centre; {:.1} s)",
                r.mesh, r.point.bulge_height, r.point.bulge_x, r.point.bulge_y, r.seconds
            );
        }
        let value = |r: &MeshResult| {
            r.c_crit
                .or_else(|| r.choke_bracket.map(|b| 0.5 * (b.settles + b.chokes)))
        };
        if let (Some(x), Some(y)) = (value(&results[0]), value(&results[1])) {
            let half = results[1]
                .choke_bracket
                .map_or(0.0, |b| 0.5 * (b.chokes - b.settles));
            let err = (x - y).abs() + half;
            let _ = writeln!(
                md,
                "- the solver's {}: {y:.6} ± {err:.1e}, Q = {}{}",
                if results[1].c_crit.is_some() {
                    "C_ch"
                } else {
                    "limiting flux Lambda_lim"
                },
                with_error(Kind::Flux, y * scale, err * scale, sys),
                if results[1].c_crit.is_some() {
                    ""
                } else {
                    " (the bar covers the mesh spacing, not the corner's grading: docs/channel.md)"
                }
            );
        }
    }
    let _ = writeln!(md, "\n## Figures\n");
    for (file, caption) in &written {
        let _ = writeln!(md, "![{caption}]({file})\n\n{caption}.\n");
    }
    let _ = writeln!(md, "## Not covered by this report\n");
    for line in [
        "the slab's compressibility: the channel solver covers the incompressible slab only (a real silicone's G/K shifts the cutoff; the radial cell's `qc --bulk-modulus` shows by how much there)",
        "the time to choke above the cutoff: `softfuse simulate --channel-length ... --flux Q [--error-bar]` runs it",
        "frictionless side walls: the channel design is a slab cured in its mould (bonded walls)",
    ] {
        let _ = writeln!(md, "- {line}");
    }
    std::fs::write(dir.join("report.md"), md).map_err(AppError::from)?;
    let json = serde_json::json!({
        "geometry": "channel",
        "side_walls": "bonded",
        "design": design,
        "cutoff": served.as_ref().ok(),
        "refusal": served.as_ref().err().map(ToString::to_string),
        "tolerance": band,
        "solver": results,
        "figures": written.iter().map(|(f, _)| *f).collect::<Vec<_>>(),
        "units": "SI (m, Pa, Pa s, m^3/s)",
    });
    std::fs::write(
        dir.join("report.json"),
        serde_json::to_string_pretty(&json).map_err(|e| AppError::Output(e.to_string()))?,
    )
    .map_err(AppError::from)?;
    Ok(ChannelReportOutput {
        document: json,
        dir: dir.clone(),
        figures: written.len(),
    })
}
