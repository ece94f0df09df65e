//! Drawing a [`Figure`] on any plotters backend: the figure's panels side by side (a chart
//! here, a heat map in `heat_map`), the fonts and text sizes, and the SVG and PNG output.
//! Log axes are drawn as linear axes in `log10` of the data with the tick labels in data
//! values (`axes`), so both backends and both axis kinds share one coordinate type.

use crate::axes::{Chart2d, framed, plot_range, to_plot, usable};
use crate::heat_map::draw_heat_map;
use crate::{Chart, Figure, Legend, Mark, Panel, PlotError, Series, Style};
use plotters::coord::Shift;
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

pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

pub(crate) const FONT: &str = "sans-serif";
/// Text sizes (pixels) at the default figure height; smaller figures scale them down to
/// 70 % (`Sizes::for_height`).
const TITLE_SIZE: u32 = 22;
const LABEL_SIZE: u32 = 18;
const TICK_SIZE: u32 = 15;
const NOTE_SIZE: u32 = 14;

/// The text sizes of one figure.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sizes {
    pub(crate) title: u32,
    pub(crate) label: u32,
    pub(crate) tick: u32,
    pub(crate) note: u32,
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

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> PlotError {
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
    let mut chart = framed(area, &c.title, (&c.x, x_range), (&c.y, y_range), sz, true)?;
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
