//! The channel fuse's figure: the gap over the half channel's surface at the fold (or
//! where the branch stopped) as a heat map, the gap across the width through the point of
//! smallest gap, and the branch (flux parameter against bulge height). Plain data in,
//! a [`Figure`] out: no physics here.

use crate::{Axis, Chart, Figure, HeatMap, Legend, Mark, Panel, Series, Style};

/// What the figure shows, in the solver's scaling (lengths in slab depths, gap in `b`).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelFigureData {
    pub title: String,
    /// Surface nodes along x (0 the inlet, L the outlet) and y (0 the centre plane, W/2
    /// the side wall).
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// The gap `g = 1 + w` at every surface node, row by row (`j * xs.len() + i`).
    pub gap: Vec<f64>,
    /// The branch: `(bulge height, Lambda)` per point.
    pub branch: Vec<(f64, f64)>,
    /// The fold's `(bulge height, Lambda)`, if it folds.
    pub fold: Option<(f64, f64)>,
}

/// The three-panel figure of [`ChannelFigureData`].
pub fn channel_figure(d: &ChannelFigureData) -> Figure {
    let (nx, ny) = (d.xs.len(), d.ys.len());
    let values: Vec<Vec<f64>> = (0..ny)
        .map(|j| (0..nx).map(|i| d.gap[j * nx + i]).collect())
        .collect();
    // The row through the smallest gap, as a function of y.
    let (mut best, mut at) = (f64::INFINITY, 0);
    for (n, g) in d.gap.iter().enumerate() {
        if *g < best {
            best = *g;
            at = n;
        }
    }
    let column = at % nx.max(1);
    let across: Vec<(f64, f64)> = (0..ny).map(|j| (d.ys[j], d.gap[j * nx + column])).collect();
    let heat = HeatMap {
        title: "gap g = 1 + w over the half channel (units of b)".into(),
        x: Axis::linear("x/d (inlet 0, outlet L)"),
        y: Axis::linear("y/d (centre 0, side wall W/2)"),
        xs: d.xs.clone(),
        ys: d.ys.clone(),
        values,
        value_label: "g".into(),
        log_values: false,
        marks: vec![Mark::Point {
            x: d.xs[column],
            y: d.ys[at / nx.max(1)],
            label: format!("smallest gap {best:.3}"),
            colour: 3,
        }],
    };
    let mut width = Chart::new(
        format!("gap across the width at x/d = {:.3}", d.xs[column]),
        Axis::linear("y/d"),
        Axis::linear("gap g (units of b)").with_range(0.0, 1.05),
    );
    width.series.push(Series::new("gap", across, Style::Line));
    width.legend = Legend::None;
    let mut branch = Chart::new(
        "the branch",
        Axis::linear("bulge height (units of b)").with_range(0.0, 1.0),
        Axis::linear("Lambda = 12 mu q d^2/(G b^4)"),
    );
    branch
        .series
        .push(Series::new("steady states", d.branch.clone(), Style::Line));
    if let Some((b, l)) = d.fold {
        branch.marks.push(Mark::Point {
            x: b,
            y: l,
            label: format!("fold {l:.4}"),
            colour: 3,
        });
    }
    branch.legend = Legend::LowerRight;
    Figure {
        panels: vec![
            Panel::HeatMap(heat),
            Panel::Chart(width),
            Panel::Chart(branch),
        ],
        weights: vec![5, 3, 3],
        width: 1500,
        height: 520,
    }
}

/// One time run of the channel fuse: its label and, per accepted step, the time (units
/// of `t*` or s), the minimum gap (units of `b`) and the inlet pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelRunSeries {
    pub label: String,
    pub gap: Vec<(f64, f64)>,
    pub inlet_pressure: Vec<(f64, f64)>,
}

/// What the channel run figure shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelRunFigureData {
    pub title: String,
    /// The time axis's label (with its unit).
    pub time_label: String,
    /// The pressure axis's label (with its unit).
    pub pressure_label: String,
    pub runs: Vec<ChannelRunSeries>,
    /// The choke threshold (units of `b`), marked on the gap panel.
    pub choke_gap: f64,
}

/// Two panels: the minimum gap and the inlet pressure against time (log time), one line
/// per run.
pub fn channel_run_figure(d: &ChannelRunFigureData) -> Figure {
    let mut gap = Chart::new(
        format!("{}: minimum gap", d.title),
        Axis::log(d.time_label.clone()),
        Axis::linear("minimum gap (units of b)").with_range(0.0, 1.05),
    );
    let mut pressure = Chart::new(
        "inlet pressure (width average)",
        Axis::log(d.time_label.clone()),
        Axis::linear(d.pressure_label.clone()),
    );
    for (k, r) in d.runs.iter().enumerate() {
        let positive = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
            v.iter().copied().filter(|(t, _)| *t > 0.0).collect()
        };
        gap.series
            .push(Series::new(r.label.clone(), positive(&r.gap), Style::Line).colour(k));
        pressure
            .series
            .push(Series::new(r.label.clone(), positive(&r.inlet_pressure), Style::Line).colour(k));
    }
    gap.marks.push(Mark::Horizontal {
        y: d.choke_gap,
        label: format!("choked at {} b", d.choke_gap),
        colour: 3,
    });
    gap.legend = Legend::LowerLeft;
    pressure.legend = Legend::UpperLeft;
    Figure {
        panels: vec![Panel::Chart(gap), Panel::Chart(pressure)],
        weights: vec![1, 1],
        width: 1300,
        height: 520,
    }
}
