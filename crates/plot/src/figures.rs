//! The figures of a design, built from what the design calculator (or the solver, through
//! it) computed: deflection profile, steady branch, critical constant, time–current
//! curve, sweep and sampled tolerance histogram. Each takes computed data and returns a
//! [`Figure`]; units come from softfuse-design's formatting (engineering units by
//! default), one unit per axis.

use crate::{Axis, Chart, Figure, HeatMap, Legend, Mark, Panel, Series, Style};
use softfuse_design::calc::{Cutoff, Design};
use softfuse_design::profile::{Profile, RimBulge};
use softfuse_design::sampling::Sampled;
use softfuse_design::sweep::{Sweep, SweepInput, output, output_kind};
use softfuse_design::tolerance::ToleranceBand;
use softfuse_design::units::{self, Kind, UnitSystem};

/// The unit of `kind` for values around `reference` and the factor from SI to it.
pub fn unit_for(kind: Kind, reference: f64, system: UnitSystem) -> (f64, &'static str) {
    let (shown, unit) = units::display(kind, reference, system);
    let factor = if reference != 0.0 && reference.is_finite() {
        shown / reference
    } else {
        1.0
    };
    (factor, unit)
}

/// The steady deflection `-w/b` against `r/R_o` at the operating flux, the roof (`-w/b =
/// 1`, gap closed) and the minimum gap marked, beside a close-up of the last four slab
/// depths at the rim.
pub fn profile(p: &Profile, design: &Design, flux_ratio: f64, system: UnitSystem) -> Figure {
    let pts: Vec<(f64, f64)> = p
        .radius
        .iter()
        .zip(&p.deflection)
        .map(|(r, w)| (*r, -w))
        .collect();
    let (at, height) =
        pts.iter().copied().fold(
            (1.0, f64::NEG_INFINITY),
            |m, q| if q.1 > m.1 { q } else { m },
        );
    let gap = units::format(Kind::Length, p.min_gap * design.gap, system);
    let mark = |colour| Mark::Point {
        x: at,
        y: height,
        label: format!("minimum gap {:.3} b = {gap} at r/R_o = {at:.4}", p.min_gap),
        colour,
    };
    let roof = Mark::Horizontal {
        y: 1.0,
        label: "roof (-w/b = 1: gap closed)".into(),
        colour: 3,
    };
    let y = "slab surface height -w/b";
    let mut whole = Chart::new(
        format!(
            "deflection at Q/Q_c = {flux_ratio:.3} (A = {:.3}, {} mesh)",
            p.aspect_ratio, p.mesh
        ),
        Axis::linear("radius r/R_o"),
        Axis::linear(y),
    );
    whole.legend = Legend::UpperLeft;
    whole
        .series
        .push(Series::new("-w/b (full solver)", pts.clone(), Style::Line));
    whole.marks.push(roof.clone());
    whole.marks.push(mark(1));
    let start = (1.0 - 4.0 / p.aspect_ratio).max(0.0);
    let near: Vec<(f64, f64)> = pts.iter().copied().filter(|q| q.0 >= start).collect();
    let mut rim = Chart::new(
        "rim close-up (last 4 depths)",
        Axis::linear("radius r/R_o").with_range(start, 1.0),
        Axis::linear(y),
    );
    rim.legend = Legend::None;
    rim.series.push(Series::new("-w/b", near, Style::Line));
    rim.marks.push(roof);
    rim.marks.push(mark(1));
    Figure {
        panels: vec![Panel::Chart(whole), Panel::Chart(rim)],
        weights: vec![3, 2],
        width: 1100,
        height: 520,
    }
}

/// The off-centre cell at the operating flux: the rim bulge `-min_r w/b` against the
/// angle from the inlet's side (the roof and the largest bulge marked), beside the rim
/// flux over its mean with the rigid gap's (the Poisson kernel) for comparison.
pub fn rim_bulge(r: &RimBulge, design: &Design, flux_ratio: f64, system: UnitSystem) -> Figure {
    let bulge = r.bulge_by_angle();
    let gap = units::format(Kind::Length, r.min_gap * design.gap, system);
    let angle = || Axis::linear("angle from the inlet's side [deg]").with_range(0.0, 180.0);
    let mut left = Chart::new(
        format!(
            "rim bulge at Q/Q_c = {flux_ratio:.3} (A = {}, e/R_o = {}, {} mesh)",
            units::significant(r.aspect_ratio, 4),
            units::significant(r.inlet_offset, 3),
            r.mesh
        ),
        angle(),
        Axis::linear("bulge -min w/b along the ray"),
    );
    left.legend = Legend::UpperRight;
    left.series
        .push(Series::new("bulge (full solver)", bulge, Style::Line));
    left.marks.push(Mark::Horizontal {
        y: 1.0,
        label: "roof (gap closed)".into(),
        colour: 3,
    });
    left.marks.push(Mark::Point {
        x: r.bulge_angle_deg,
        y: r.bulge_height,
        label: format!("largest {:.3} b (minimum gap {gap})", r.bulge_height),
        colour: 1,
    });
    let eps = r.inlet_offset;
    let flux = r.flux_by_angle();
    let kernel: Vec<(f64, f64)> = (0..=90)
        .map(|k| {
            let t = 2.0 * k as f64;
            let c = t.to_radians().cos();
            (t, (1.0 - eps * eps) / (1.0 - 2.0 * eps * c + eps * eps))
        })
        .collect();
    let mut right = Chart::new(
        "rim flux per radian over its mean",
        angle(),
        Axis::linear("q/mean"),
    );
    right.legend = Legend::UpperRight;
    right
        .series
        .push(Series::new("deformed (full solver)", flux, Style::Line));
    right
        .series
        .push(Series::new("rigid gap (Poisson kernel)", kernel, Style::Dashed).colour(2));
    Figure {
        panels: vec![Panel::Chart(left), Panel::Chart(right)],
        weights: vec![3, 2],
        width: 1100,
        height: 520,
    }
}

/// One steady branch: its aspect ratio, `(Lambda = Q/Q_c*, beta/b)` up to the fold, and
/// the fold `(Lambda_c, beta_c)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub aspect_ratio: f64,
    pub points: Vec<(f64, f64)>,
    pub fold: (f64, f64),
}

/// Bulge height against `Q/Q_c*` up to the fold for each branch, folds marked, and the
/// operating point `(Lambda, beta)` if given.
pub fn branch(branches: &[Branch], operating: Option<(f64, f64)>) -> Figure {
    let mut c = Chart::new(
        "steady branch up to the fold",
        Axis::linear("rim flux Q/Q_c* (= Lambda)"),
        Axis::linear("bulge height beta/b"),
    );
    c.legend = Legend::UpperLeft;
    for (k, b) in branches.iter().enumerate() {
        c.series.push(
            Series::new(
                format!("A = {}", units::significant(b.aspect_ratio, 4)),
                b.points.clone(),
                Style::Line,
            )
            .colour(k),
        );
        c.marks.push(Mark::Point {
            x: b.fold.0,
            y: b.fold.1,
            label: format!(
                "fold: Q_c/Q_c* = C = {:.5}, beta = {:.3} b",
                b.fold.0, b.fold.1
            ),
            colour: k,
        });
    }
    if let Some((x, y)) = operating {
        c.marks.push(Mark::Point {
            x,
            y,
            label: format!("operating point (Q/Q_c* = {x:.4})"),
            colour: 5,
        });
    }
    Figure::single(Panel::Chart(c))
}

/// A table row of the critical constant: `(A, C, error bar of C, the surrogate's C at A)`.
pub type ConstantRow = (f64, f64, f64, f64);

/// C(A) from the table with its error bars and the surrogate's curve (log A), the 2D limit
/// as an asymptote; beside it the table's departure from the surrogate at each row,
/// relative, with the error bars (at the left panel's scale they are smaller than the
/// markers).
pub fn constant(
    rows: &[ConstantRow],
    curve: &[(f64, f64)],
    two_d: Option<(f64, f64)>,
    design: Option<(f64, f64, String)>,
) -> Figure {
    let mut c = Chart::new(
        "critical constant C(A) = F_c/A",
        Axis::log("aspect ratio A = R_o/d"),
        Axis::log("C(A)"),
    );
    c.series
        .push(Series::new("surrogate", curve.to_vec(), Style::Line));
    c.series.push(
        Series::new(
            "solver table (error bars)",
            rows.iter().map(|r| (r.0, r.1)).collect(),
            Style::ErrorBars(rows.iter().map(|r| r.2).collect()),
        )
        .colour(3),
    );
    if let Some((lambda, _)) = two_d {
        c.marks.push(Mark::Horizontal {
            y: lambda,
            label: format!("2D limit A -> inf: Lambda_c = {lambda:.5}"),
            colour: 5,
        });
    }
    if let Some((a, value, label)) = design {
        c.marks.push(Mark::Point {
            x: a,
            y: value,
            label,
            colour: 1,
        });
    }
    let rel: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.0, 1e6 * (r.1 / r.3 - 1.0)))
        .collect();
    let bars: Vec<f64> = rows.iter().map(|r| 1e6 * r.2 / r.1).collect();
    let mut d = Chart::new(
        "table against surrogate",
        Axis::log("aspect ratio A = R_o/d"),
        Axis::linear("(C_table/C_surrogate - 1) x 1e6"),
    );
    d.legend = Legend::LowerRight;
    d.series
        .push(Series::new("table +/- its error bar", rel, Style::ErrorBars(bars)).colour(3));
    d.marks.push(Mark::Horizontal {
        y: 0.0,
        label: "surrogate".into(),
        colour: 0,
    });
    Figure {
        panels: vec![Panel::Chart(c), Panel::Chart(d)],
        weights: vec![1, 1],
        width: 1200,
        height: 520,
    }
}

/// The design's time to choke against `Q/Q_c` (log time against log overload
/// `Q/Q_c - 1`, ticks labelled in `Q/Q_c`) with the surrogate's band, the operating point
/// marked.
///
/// `runs` are full-solver times `(Q/Q_c, t_choke (s))` drawn as points over it (the TUI's
/// F6 runs; empty for none).
pub fn time_current(
    curve: &[(f64, f64, f64)],
    runs: &[(f64, f64)],
    cut: &Cutoff,
    operating: Option<(f64, f64)>,
    system: UnitSystem,
) -> Figure {
    let reference = curve
        .iter()
        .map(|p| p.1)
        .chain(runs.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    let (k, unit) = unit_for(Kind::Time, reference, system);
    let pts: Vec<(f64, f64)> = curve.iter().map(|p| (p.0 - 1.0, k * p.1)).collect();
    let low = curve.iter().map(|p| k * (p.1 - p.2)).collect();
    let high = curve.iter().map(|p| k * (p.1 + p.2)).collect();
    let mut c = Chart::new(
        format!(
            "time to choke (Q_c = {}, A = {})",
            units::format(Kind::Flux, cut.critical_flux, system),
            units::significant(cut.aspect_ratio, 4)
        ),
        // Spaced in log(Q/Q_c - 1), so that the divergence at the rating is resolved, and
        // labelled in Q/Q_c.
        Axis::log("flux ratio Q/Q_c (log scale of the overload Q/Q_c - 1)").with_label_offset(1.0),
        Axis::log(format!("time to choke ({unit})")),
    );
    c.series.push(Series::new(
        "surrogate (band: its error bar)",
        pts,
        Style::Band { low, high },
    ));
    if !runs.is_empty() {
        c.series.push(
            Series::new(
                "full solver",
                runs.iter().map(|p| (p.0 - 1.0, k * p.1)).collect(),
                Style::Points,
            )
            .colour(3),
        );
    }
    if let Some((ratio, t)) = operating {
        c.marks.push(Mark::Point {
            x: ratio - 1.0,
            y: k * t,
            label: format!(
                "operating point: Q/Q_c = {ratio:.4}, {}",
                units::format(Kind::Time, t, system)
            ),
            colour: 1,
        });
    }
    Figure::single(Panel::Chart(c))
}

fn input_label(input: SweepInput, unit: &str) -> String {
    match input {
        SweepInput::Param(p) => format!("{} {} ({unit})", p.name(), p.symbol()),
        SweepInput::Flux => format!("operating flux Q ({unit})"),
        SweepInput::Target => format!("target cutoff Q_c ({unit})"),
    }
}

fn output_label(name: &str, unit: Option<&str>) -> String {
    let what = match name {
        "critical-flux" => "cutoff flux Q_c",
        "critical-constant" => "critical constant C(A)",
        "aspect-ratio" => "aspect ratio A",
        "solved" => "solved value",
        "flux-ratio" => "Q/Q_c",
        "min-gap" => "minimum gap",
        "bulge-height" => "bulge height",
        "choke-time" => "time to choke",
        "rated-flux" => "rated flux",
        "guaranteed-choke-flux" => "guaranteed-choke flux",
        other => other,
    };
    match unit {
        Some(u) => format!("{what} ({u})"),
        None => what.to_string(),
    }
}

/// A sweep's output `name` against its input (one axis: a line, with the band for
/// `critical-flux`; two axes: a heat map), with `design` `(input, output)` in SI marked
/// on a one-input sweep when given, and on it: `levels` (fluxes in SI with their labels:
/// the operating flux, the target) across a `critical-flux` sweep, and where the
/// operating flux crosses the cutoff (`Q/Q_c = 1`: the design chokes on one side).
pub fn sweep(
    s: &Sweep,
    name: &str,
    solved: Option<softfuse_design::Param>,
    system: UnitSystem,
    design: Option<(f64, f64)>,
    levels: &[(f64, String)],
) -> Figure {
    let values: Vec<Option<f64>> = s
        .points
        .iter()
        .map(|p| p.outputs.as_ref().and_then(|o| output(o, name)))
        .collect();
    let reference = values.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let (ky, y_unit) = match output_kind(name, solved) {
        Some(kind) => {
            let (k, u) = unit_for(kind, reference, system);
            (k, Some(u))
        }
        None => (1.0, None),
    };
    let axis_unit = |a: &softfuse_design::sweep::SweepAxis| {
        unit_for(a.input.kind(), a.high.abs().max(a.low.abs()), system)
    };
    let (kx, x_unit) = axis_unit(&s.axes[0]);
    let x_axis = |a: &softfuse_design::sweep::SweepAxis, unit: &str| {
        let label = input_label(a.input, unit);
        if a.log {
            Axis::log(label)
        } else {
            Axis::linear(label)
        }
    };
    if s.axes.len() == 1 {
        let mut c = Chart::new(
            format!("sweep: {}", output_label(name, None)),
            x_axis(&s.axes[0], x_unit),
            Axis::linear(output_label(name, y_unit)),
        );
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .zip(&values)
            .filter_map(|(p, v)| v.map(|v| (kx * p.inputs[0], ky * v)))
            .collect();
        if name == "critical-flux" {
            let errs: Vec<f64> = s
                .points
                .iter()
                .filter_map(|p| p.outputs.as_ref().map(|o| ky * o.critical_flux_error))
                .collect();
            let low = pts.iter().zip(&errs).map(|(p, e)| p.1 - e).collect();
            let high = pts.iter().zip(&errs).map(|(p, e)| p.1 + e).collect();
            c.series.push(Series::new(
                "Q_c (band: surrogate error)",
                pts,
                Style::Band { low, high },
            ));
        } else {
            c.series
                .push(Series::new(output_label(name, None), pts, Style::Line));
        }
        if let Some((x, y)) = design {
            c.marks.push(Mark::Point {
                x: kx * x,
                y: ky * y,
                label: format!(
                    "design: {}",
                    units::format(s.axes[0].input.kind(), x, system)
                ),
                colour: 1,
            });
        }
        if name == "critical-flux" {
            for (k, (q, label)) in levels.iter().enumerate() {
                c.marks.push(Mark::Horizontal {
                    y: ky * q,
                    label: format!("{label} {}", units::format(Kind::Flux, *q, system)),
                    colour: 2 + k,
                });
            }
        }
        // Where Q/Q_c crosses 1 between two points (linearly in the input): the cutoff.
        let ratios: Vec<(f64, Option<f64>)> = s
            .points
            .iter()
            .map(|p| (p.inputs[0], p.outputs.as_ref().and_then(|o| o.flux_ratio)))
            .collect();
        for w in ratios.windows(2) {
            if let ((x0, Some(r0)), (x1, Some(r1))) = (w[0], w[1])
                && (r0 - 1.0) * (r1 - 1.0) < 0.0
            {
                let x = x0 + (1.0 - r0) / (r1 - r0) * (x1 - x0);
                c.marks.push(Mark::Vertical {
                    x: kx * x,
                    label: format!(
                        "Q = Q_c at {} (chokes on the side where Q/Q_c > 1)",
                        units::format(s.axes[0].input.kind(), x, system)
                    ),
                    colour: 3,
                });
            }
        }
        c.legend = Legend::UpperLeft;
        return Figure::single(Panel::Chart(c));
    }
    let (n0, n1) = (s.axes[0].steps, s.axes[1].steps);
    let (ky2, y2_unit) = axis_unit(&s.axes[1]);
    let xs: Vec<f64> = s.axes[0].values().iter().map(|v| kx * v).collect();
    let ys: Vec<f64> = s.axes[1].values().iter().map(|v| ky2 * v).collect();
    let grid: Vec<Vec<f64>> = (0..n1)
        .map(|j| {
            (0..n0)
                .map(|i| values[j * n0 + i].map_or(f64::NAN, |v| ky * v))
                .collect()
        })
        .collect();
    let (lo, hi) = grid
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    Figure::single(Panel::HeatMap(HeatMap {
        log_values: lo > 0.0 && hi / lo > 10.0,
        title: format!("sweep: {}", output_label(name, None)),
        x: x_axis(&s.axes[0], x_unit),
        y: x_axis(&s.axes[1], y2_unit),
        xs,
        ys,
        values: grid,
        value_label: output_label(name, y_unit),
        marks: Vec::new(),
    }))
}

/// Histogram of the sampled Q_c with the worst-case band's rated and guaranteed-choke
/// fluxes, the percentiles P1 and P99, and the operating flux marked.
pub fn tolerance(
    z: &Sampled,
    band: &ToleranceBand,
    flux: Option<f64>,
    system: UnitSystem,
) -> Figure {
    let (k, unit) = unit_for(Kind::Flux, band.critical_flux_max, system);
    let (lo, hi) = (band.critical_flux_min * k, band.critical_flux_max * k);
    let bins = ((z.samples as f64).sqrt().round() as usize).clamp(10, 60);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0usize; bins];
    for v in &z.values {
        let b = (((v * k) - lo) / width).floor();
        let b = if b.is_finite() {
            b.max(0.0) as usize
        } else {
            0
        };
        counts[b.min(bins - 1)] += 1;
    }
    let density: Vec<(f64, f64)> = counts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            (
                lo + (i as f64 + 0.5) * width,
                100.0 * *c as f64 / z.samples as f64,
            )
        })
        .collect();
    let mut c = Chart::new(
        format!(
            "cutoff flux over the tolerances ({} sampled designs)",
            z.samples
        ),
        Axis::linear(format!("cutoff flux Q_c ({unit})")),
        // Head room above the tallest bar for the legend.
        Axis::linear("share of devices per bin (%)")
            .with_range(0.0, 1.55 * density.iter().map(|d| d.1).fold(0.0, f64::max)),
    );
    c.series.push(Series::new(
        format!(
            "sampled: mean {}, sd {}",
            units::format(Kind::Flux, z.mean, system),
            units::format(Kind::Flux, z.std_dev, system)
        ),
        density,
        Style::Bars { width },
    ));
    let mut mark = |x: f64, label: String, colour| {
        c.marks.push(Mark::Vertical {
            x: x * k,
            label: format!("{label} {}", units::format(Kind::Flux, x, system)),
            colour,
        })
    };
    mark(band.rated_flux, "rated (worst case)".into(), 2);
    mark(band.guaranteed_choke_flux, "guaranteed choke".into(), 3);
    let pct = |p: f64| {
        z.percentiles
            .iter()
            .find(|q| (q.0 - p).abs() < 1e-9)
            .map(|q| q.1)
    };
    if let Some(v) = pct(1.0) {
        mark(v, "P1".into(), 4);
    }
    if let Some(v) = pct(99.0) {
        mark(v, "P99".into(), 4);
    }
    if let Some(q) = flux {
        let share = z
            .choke_probability
            .map(|p| format!(" ({:.2} % choke)", 100.0 * p))
            .unwrap_or_default();
        mark(q, format!("operating flux{share}"), 1);
    }
    c.legend = Legend::UpperRight;
    Figure::single(Panel::Chart(c))
}

/// Q_c against one design input (`(value, Q_c)` in SI), the design's own value marked.
pub fn cutoff_sweep(
    points: &[(f64, f64)],
    parameter: softfuse_design::Param,
    design_value: f64,
    critical_flux: f64,
    system: UnitSystem,
) -> Figure {
    let (kx, x_unit) = unit_for(parameter.kind(), design_value, system);
    let (ky, y_unit) = unit_for(Kind::Flux, critical_flux, system);
    let mut c = Chart::new(
        format!("cutoff flux against the {}", parameter.name()),
        Axis::linear(format!(
            "{} {} ({x_unit})",
            parameter.name(),
            parameter.symbol()
        )),
        Axis::linear(format!("cutoff flux Q_c ({y_unit})")),
    );
    c.legend = Legend::UpperLeft;
    c.series.push(Series::new(
        "Q_c (Eq. 5, surrogate C(A))",
        points.iter().map(|p| (kx * p.0, ky * p.1)).collect(),
        Style::Line,
    ));
    c.marks.push(Mark::Point {
        x: kx * design_value,
        y: ky * critical_flux,
        label: format!(
            "design: {}, Q_c = {}",
            units::format(parameter.kind(), design_value, system),
            units::format(Kind::Flux, critical_flux, system)
        ),
        colour: 1,
    });
    Figure::single(Panel::Chart(c))
}
