//! Drawing a [`Figure`] on any plotters backend: panels side by side, each a chart or a
//! heat map. Log axes are drawn as linear axes in `log10` of the data with the tick labels
//! in data values, so both backends and both axis kinds share one coordinate type.

use crate::ticks::{format_tick, nice_ticks};
use crate::{Axis, Chart, Figure, HeatMap, Legend, Mark, Panel, PlotError, Series, Style};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use std::sync::OnceLock;

/// The palette: blue, orange, green, red, purple, grey (colour-blind safe, Okabe–Ito-like).
const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
    RGBColor(110, 110, 110),
];

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

const FONT: &str = "sans-serif";
/// Text sizes (pixels) at the default figure height; smaller figures scale them down to
/// 70 % (`Sizes::for_height`).
const TITLE_SIZE: u32 = 22;
const LABEL_SIZE: u32 = 18;
const TICK_SIZE: u32 = 15;
const NOTE_SIZE: u32 = 14;

/// The text sizes of one figure.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    title: u32,
    label: u32,
    tick: u32,
    note: u32,
}

impl Sizes {
    fn for_height(height: u32) -> Self {
        let k = (height as f64 / crate::DEFAULT_SIZE.1 as f64).clamp(0.7, 1.0);
        let px = |s: u32| (s as f64 * k).round() as u32;
        Self {
            title: px(TITLE_SIZE),
            label: px(LABEL_SIZE),
            tick: px(TICK_SIZE),
            note: px(NOTE_SIZE),
        }
    }
}

/// The embedded DejaVu Sans registered once for the ab_glyph text renderer (both backends
/// measure text with it; the PNG backend also draws with it).
fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw("the embedded font did not load".into()))
    }
}

fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError::Draw(format!("{e:?}"))
}

/// Refuses figures with nothing finite to draw or non-positive data on a log axis.
pub(crate) fn check(figure: &Figure) -> Result<(), PlotError> {
    if figure.panels.is_empty() {
        return Err(PlotError::Empty("no panel".into()));
    }
    if figure.width < 200 || figure.height < 150 {
        return Err(PlotError::Draw(format!(
            "size {}x{} is too small (at least 200x150 pixels)",
            figure.width, figure.height
        )));
    }
    for p in &figure.panels {
        match p {
            Panel::Chart(c) => {
                let any = c
                    .series
                    .iter()
                    .flat_map(|s| &s.points)
                    .any(|&(x, y)| usable(&c.x, x) && usable(&c.y, y));
                if !any {
                    return Err(PlotError::Empty(format!(
                        "`{}` has no finite points",
                        c.title
                    )));
                }
            }
            Panel::HeatMap(h) => {
                if h.xs.len() < 2 || h.ys.len() < 2 {
                    return Err(PlotError::Empty(format!(
                        "`{}` needs at least 2 x 2 grid points",
                        h.title
                    )));
                }
            }
        }
    }
    Ok(())
}

fn usable(axis: &Axis, v: f64) -> bool {
    v.is_finite() && (!axis.log || v > 0.0)
}

/// Data value to plotting coordinate.
fn to_plot(axis: &Axis, v: f64) -> f64 {
    if axis.log { v.log10() } else { v }
}

/// Plotted range of an axis over `values`: its fixed range, or the data's padded by 4 %
/// (in the plotting coordinate), a degenerate range widened.
fn plot_range(axis: &Axis, values: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some((a, b)) = axis.range {
        return (to_plot(axis, a), to_plot(axis, b));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| usable(axis, *v)) {
        let p = to_plot(axis, v);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let w = if axis.log {
            0.1
        } else {
            0.05 * hi.abs().max(1e-12)
        };
        return (lo - w, hi + w);
    }
    let pad = 0.04 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Key points (ticks) of an axis over a plotted range, in plotting coordinates.
fn keys(axis: &Axis, (lo, hi): (f64, f64)) -> (Vec<f64>, Vec<f64>) {
    let data: Vec<f64> = if axis.log {
        nice_ticks(10f64.powf(lo), 10f64.powf(hi), true)
    } else {
        nice_ticks(lo, hi, false)
    };
    let plot = data.iter().map(|v| to_plot(axis, *v)).collect();
    (plot, data)
}

/// A linear coordinate in plotting units whose ticks are the ones computed here.
#[derive(Debug, Clone)]
struct Keyed {
    low: f64,
    high: f64,
    ticks: Vec<f64>,
}

impl Ranged for Keyed {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.low) / (self.high - self.low);
        let px = limit.0 as f64 + t * (limit.1 - limit.0) as f64;
        px.round().clamp(-1e6, 1e6) as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.low..self.high
    }
}

fn keyed(axis: &Axis, range: (f64, f64)) -> (Keyed, Vec<f64>) {
    let (plot, data) = keys(axis, range);
    let k = Keyed {
        low: range.0,
        high: range.1,
        ticks: plot,
    };
    (k, data)
}

fn label_for(axis: &Axis, data: &[f64], v: f64) -> String {
    let value = if axis.log { 10f64.powf(v) } else { v };
    // Snap to the tick it stands for so rounding in log10 does not show.
    let snapped = data
        .iter()
        .copied()
        .min_by(|a, b| {
            (a - value)
                .abs()
                .partial_cmp(&(b - value).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(value);
    if axis.label_offset == 0.0 {
        format_tick(snapped, data)
    } else {
        let shifted: Vec<f64> = data.iter().map(|v| v + axis.label_offset).collect();
        format_tick(snapped + axis.label_offset, &shifted)
    }
}

pub(crate) fn svg(figure: &Figure) -> Result<String, PlotError> {
    register_font()?;
    let mut out = String::new();
    {
        let root =
            SVGBackend::with_string(&mut out, (figure.width, figure.height)).into_drawing_area();
        draw_figure(&root, figure)?;
        root.present().map_err(err)?;
    }
    Ok(out)
}

pub(crate) fn png(figure: &Figure) -> Result<Vec<u8>, PlotError> {
    register_font()?;
    let (w, h) = (figure.width, figure.height);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw_figure(&root, figure)?;
        root.present().map_err(err)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(err)?;
        writer.write_image_data(&rgb).map_err(err)?;
    }
    Ok(out)
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let n = figure.panels.len();
    let weights: Vec<u32> = if figure.weights.len() == n {
        figure.weights.clone()
    } else {
        vec![1; n]
    };
    let total: u32 = weights.iter().sum::<u32>().max(1);
    let mut areas = Vec::new();
    let mut rest = root.clone();
    for (k, w) in weights.iter().enumerate() {
        if k + 1 == n {
            areas.push(rest.clone());
        } else {
            let px = (figure.width as u64 * *w as u64 / total as u64) as i32;
            let (a, b) = rest.split_horizontally(px);
            areas.push(a);
            rest = b;
        }
    }
    let sizes = Sizes::for_height(figure.height);
    for (area, panel) in areas.iter().zip(&figure.panels) {
        match panel {
            Panel::Chart(c) => draw_chart(area, c, sizes)?,
            Panel::HeatMap(h) => draw_heat_map(area, h, sizes)?,
        }
    }
    Ok(())
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    sz: Sizes,
) -> Result<(), PlotError> {
    let xs = c
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .chain(c.marks.iter().filter_map(|m| match m {
            Mark::Vertical { x, .. } | Mark::Point { x, .. } => Some(*x),
            Mark::Horizontal { .. } => None,
        }));
    let x_range = plot_range(&c.x, xs);
    let mut ys: Vec<f64> = Vec::new();
    for s in &c.series {
        for (k, p) in s.points.iter().enumerate() {
            ys.push(p.1);
            match &s.style {
                Style::ErrorBars(e) => {
                    if let Some(e) = e.get(k) {
                        ys.push(p.1 + e);
                        ys.push(p.1 - e);
                    }
                }
                Style::Bars { .. } => ys.push(0.0),
                Style::Band { low, high } => {
                    ys.extend(low.get(k));
                    ys.extend(high.get(k));
                }
                _ => {}
            }
        }
    }
    ys.extend(c.marks.iter().filter_map(|m| match m {
        Mark::Horizontal { y, .. } | Mark::Point { y, .. } => Some(*y),
        Mark::Vertical { .. } => None,
    }));
    let mut y_range = plot_range(&c.y, ys.into_iter());
    // Head room for a legend at the top: its lines take this share of the plot's height
    // (about 1.6 text lines each, plus the box), kept clear above the data.
    let entries = c.series.iter().filter(|s| s.label.is_some()).count() + c.marks.len();
    if c.y.range.is_none()
        && entries > 0
        && matches!(c.legend, Legend::UpperLeft | Legend::UpperRight)
    {
        let plot_px = (area.dim_in_pixel().1 as f64 - 110.0).max(60.0);
        let share = ((entries as f64 * 1.6 + 1.0) * sz.note as f64 / plot_px).min(0.6);
        let span = y_range.1 - y_range.0;
        y_range.1 += span * share / (1.0 - share);
    }
    let (xk, x_data) = keyed(&c.x, x_range);
    let (yk, y_data) = keyed(&c.y, y_range);
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, (FONT, sz.title))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(xk, yk)
        .map_err(err)?;
    let x_fmt = |v: &f64| label_for(&c.x, &x_data, *v);
    let y_fmt = |v: &f64| label_for(&c.y, &y_data, *v);
    chart
        .configure_mesh()
        .x_desc(&c.x.label)
        .y_desc(&c.y.label)
        .axis_desc_style((FONT, sz.label))
        .label_style((FONT, sz.tick))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(err)?;
    let (px, py) = (|v: f64| to_plot(&c.x, v), |v: f64| to_plot(&c.y, v));
    let inside = |x: f64, y: f64| usable(&c.x, x) && usable(&c.y, y);
    for s in &c.series {
        draw_series(&mut chart, c, s, &px, &py, &inside)?;
    }
    for m in &c.marks {
        match m {
            Mark::Vertical {
                x,
                label,
                colour: k,
            } => {
                let (x, col) = (px(*x), colour(*k));
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(x, y_range.0), (x, y_range.1)],
                        6,
                        4,
                        col.stroke_width(2),
                    ))
                    .map_err(err)?
                    .label(label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                    });
            }
            Mark::Horizontal {
                y,
                label,
                colour: k,
            } => {
                let (y, col) = (py(*y), colour(*k));
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(x_range.0, y), (x_range.1, y)],
                        6,
                        4,
                        col.stroke_width(2),
                    ))
                    .map_err(err)?
                    .label(label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                    });
            }
            Mark::Point {
                x,
                y,
                label,
                colour: k,
            } => {
                if !inside(*x, *y) {
                    continue;
                }
                let col = colour(*k);
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (px(*x), py(*y)),
                        7,
                        col.filled(),
                    )))
                    .map_err(err)?
                    .label(label.clone())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 6, col.filled()));
            }
        }
    }
    let position = match c.legend {
        Legend::UpperRight => Some(SeriesLabelPosition::UpperRight),
        Legend::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        Legend::LowerRight => Some(SeriesLabelPosition::LowerRight),
        Legend::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        Legend::None => None,
    };
    let labelled = c.series.iter().any(|s| s.label.is_some()) || !c.marks.is_empty();
    if let (Some(pos), true) = (position, labelled) {
        chart
            .configure_series_labels()
            .position(pos)
            .label_font((FONT, sz.note))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<Keyed, Keyed>>;

fn draw_series<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, DB>,
    c: &Chart,
    s: &Series,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
    inside: &dyn Fn(f64, f64) -> bool,
) -> Result<(), PlotError> {
    let col = colour(s.colour);
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .filter(|p| inside(p.0, p.1))
        .map(|p| (px(p.0), py(p.1)))
        .collect();
    let legend_line =
        move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3));
    let ann = match &s.style {
        Style::Line => chart
            .draw_series(LineSeries::new(pts, col.stroke_width(3)))
            .map_err(err)?,
        Style::Dashed => chart
            .draw_series(DashedLineSeries::new(pts, 8, 5, col.stroke_width(2)))
            .map_err(err)?,
        Style::Points => chart
            .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, col.filled())))
            .map_err(err)?,
        Style::ErrorBars(e) => {
            let bars: Vec<_> = s
                .points
                .iter()
                .zip(e)
                .filter(|(p, _)| inside(p.0, p.1))
                .map(|(p, e)| {
                    let lo = if c.y.log && p.1 - e <= 0.0 {
                        py(p.1) - 1.0
                    } else {
                        py(p.1 - e)
                    };
                    ErrorBar::new_vertical(px(p.0), lo, py(p.1), py(p.1 + e), col.filled(), 8)
                })
                .collect();
            chart.draw_series(bars).map_err(err)?
        }
        Style::Bars { width } => {
            let base = if c.y.log { py(f64::MIN_POSITIVE) } else { 0.0 };
            chart
                .draw_series(s.points.iter().filter(|p| inside(p.0, p.1)).map(|p| {
                    Rectangle::new(
                        [
                            (px(p.0 - width / 2.0), base),
                            (px(p.0 + width / 2.0), py(p.1)),
                        ],
                        col.mix(0.75).filled(),
                    )
                }))
                .map_err(err)?
        }
        Style::Band { low, high } => {
            let mut poly: Vec<(f64, f64)> = Vec::new();
            for (p, l) in s.points.iter().zip(low) {
                if inside(p.0, *l) {
                    poly.push((px(p.0), py(*l)));
                }
            }
            for (p, h) in s.points.iter().zip(high).rev() {
                if inside(p.0, *h) {
                    poly.push((px(p.0), py(*h)));
                }
            }
            chart
                .draw_series(std::iter::once(Polygon::new(poly, col.mix(0.25).filled())))
                .map_err(err)?;
            chart
                .draw_series(LineSeries::new(pts, col.stroke_width(3)))
                .map_err(err)?
        }
    };
    if let Some(label) = &s.label {
        let ann = ann.label(label.clone());
        match s.style {
            Style::Points | Style::ErrorBars(_) => {
                ann.legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
            }
            Style::Bars { .. } => {
                ann.legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], col.mix(0.75).filled())
                });
            }
            _ => {
                ann.legend(legend_line);
            }
        }
    }
    Ok(())
}

/// Viridis at `t` in [0, 1] (five stops, linear in between).
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |u: f64, v: f64| (u + (v - u) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Edges of cells centred on `centres` (plotting coordinates).
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for k in 0..n - 1 {
        e.push(0.5 * (centres[k] + centres[k + 1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

fn draw_heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    h: &HeatMap,
    sz: Sizes,
) -> Result<(), PlotError> {
    let bar_width = 130;
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 as i32 - bar_width);
    let xs: Vec<f64> = h.xs.iter().map(|v| to_plot(&h.x, *v)).collect();
    let ys: Vec<f64> = h.ys.iter().map(|v| to_plot(&h.y, *v)).collect();
    let (xe, ye) = (edges(&xs), edges(&ys));
    let x_range = (xe[0], xe[xe.len() - 1]);
    let y_range = (ye[0], ye[ye.len() - 1]);
    let bar_axis = if h.log_values {
        Axis::log(h.value_label.clone())
    } else {
        Axis::linear(h.value_label.clone())
    };
    let colour_value = |v: f64| {
        if usable(&bar_axis, v) {
            to_plot(&bar_axis, v)
        } else {
            f64::NAN
        }
    };
    let finite: Vec<f64> = h
        .values
        .iter()
        .flatten()
        .map(|v| colour_value(*v))
        .filter(|v| v.is_finite())
        .collect();
    let (vmin, vmax) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (vmin, vmax) = if vmin.is_finite() && vmax > vmin {
        (vmin, vmax)
    } else if vmin.is_finite() {
        (
            vmin - 0.5 * vmin.abs().max(1e-12),
            vmax + 0.5 * vmax.abs().max(1e-12),
        )
    } else {
        (0.0, 1.0)
    };
    let (xk, x_data) = keyed(&h.x, x_range);
    let (yk, y_data) = keyed(&h.y, y_range);
    let mut chart = ChartBuilder::on(&main)
        .caption(&h.title, (FONT, sz.title))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(xk, yk)
        .map_err(err)?;
    let x_fmt = |v: &f64| label_for(&h.x, &x_data, *v);
    let y_fmt = |v: &f64| label_for(&h.y, &y_data, *v);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&h.x.label)
        .y_desc(&h.y.label)
        .axis_desc_style((FONT, sz.label))
        .label_style((FONT, sz.tick))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(err)?;
    let mut cells = Vec::new();
    for (j, row) in h.values.iter().enumerate().take(ys.len()) {
        for (i, v) in row.iter().enumerate().take(xs.len()) {
            let v = colour_value(*v);
            let fill = if v.is_finite() {
                viridis((v - vmin) / (vmax - vmin))
            } else {
                RGBColor(190, 190, 190)
            };
            cells.push(Rectangle::new(
                [(xe[i], ye[j]), (xe[i + 1], ye[j + 1])],
                fill.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    for m in &h.marks {
        if let Mark::Point { x, y, label, .. } = m {
            let p = (to_plot(&h.x, *x), to_plot(&h.y, *y));
            chart
                .draw_series(std::iter::once(Circle::new(p, 7, WHITE.stroke_width(3))))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    p,
                    (FONT, sz.note).into_font().color(&WHITE),
                )))
                .map_err(err)?;
        }
    }
    // The colour bar.
    let (bk, b_data) = keyed(&bar_axis, (vmin, vmax));
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(46)
        .margin_bottom(64)
        .margin_right(8)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, bk)
        .map_err(err)?;
    let b_fmt = |v: &f64| label_for(&bar_axis, &b_data, *v);
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&h.value_label)
        .axis_desc_style((FONT, sz.note))
        .label_style((FONT, sz.tick))
        .y_label_formatter(&b_fmt)
        .draw()
        .map_err(err)?;
    let steps = 64;
    cb.draw_series((0..steps).map(|k| {
        let a = vmin + (vmax - vmin) * k as f64 / steps as f64;
        let b = vmin + (vmax - vmin) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((k as f64 + 0.5) / steps as f64).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}
