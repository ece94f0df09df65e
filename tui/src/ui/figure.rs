//! A softfuse-plot figure drawn in the terminal: the figure's series and marks are the
//! data (the same figure F9 writes as SVG), the terminal maps them to braille lines and
//! block points with three ticks per axis. A log axis is drawn in log10 of its values and
//! labelled in the values (plus the axis's label offset, as the SVG is).

use super::*;
use softfuse_plot::{Mark, Panel, Style as PlotStyle};

/// A chart panel with a line of text instead of data (solving, unavailable, no figure).
pub(super) fn empty_chart(frame: &mut Frame, title: String, text: String, area: Rect) {
    frame.render_widget(
        Paragraph::new(text)
            .wrap(Wrap { trim: true })
            .style(Style::default().fg(Color::DarkGray))
            .block(Block::bordered().title(title)),
        area,
    );
}

/// A tick label: three significant figures without trailing zeros (`0.5`, `-2`, `1.37`),
/// so that labels stay short enough not to be cut.
fn tick(v: f64) -> String {
    let s = units::significant(v, 3);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A palette index of softfuse-plot (0 blue, 1 orange, 2 green, 3 red, 4 purple, 5 grey)
/// as a terminal colour.
fn colour(index: usize) -> Color {
    match index {
        0 => Color::Cyan,
        1 => Color::Yellow,
        2 => Color::Green,
        3 => Color::Red,
        4 => Color::Magenta,
        _ => Color::DarkGray,
    }
}

/// How a layer is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Draw {
    Line,
    Points,
}

/// One layer of the chart, in the axes' drawn coordinates.
struct Layer {
    points: Vec<(f64, f64)>,
    colour: Color,
    draw: Draw,
    name: Option<String>,
}

/// A value on `axis` in drawn coordinates (log10 on a log axis; none where a log axis
/// has no place for it).
fn place(axis: &softfuse_plot::Axis, v: f64) -> Option<f64> {
    match axis.log {
        true if v > 0.0 => Some(v.log10()),
        true => None,
        false => v.is_finite().then_some(v),
    }
}

/// What a tick at drawn coordinate `v` reads.
fn label(axis: &softfuse_plot::Axis, v: f64) -> Line<'static> {
    let value = if axis.log { 10f64.powf(v) } else { v };
    Line::raw(tick(value + axis.label_offset))
}

/// The range drawn on `axis`: its own when it has one, else the data's (the y range
/// padded by 8 %, not below zero for data that is not), never empty.
fn range(axis: &softfuse_plot::Axis, data: impl Iterator<Item = f64>, pad: bool) -> [f64; 2] {
    if let Some((lo, hi)) = axis.range
        && let (Some(lo), Some(hi)) = (place(axis, lo), place(axis, hi))
        && hi > lo
    {
        return [lo, hi];
    }
    let (lo, hi) = data
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return [0.0, 1.0];
    }
    if hi <= lo {
        return [lo - 0.5, lo + 0.5];
    }
    let p = if pad { 0.08 * (hi - lo) } else { 0.0 };
    // Data that is never negative (a flux, a bulge from zero) keeps its axis at zero.
    let floor = if lo >= 0.0 { 0.0 } else { f64::NEG_INFINITY };
    [(lo - p).max(floor), hi + p]
}

/// Draws `chart` in `area` under `title` (the figure's own title when `None`).
pub(super) fn draw_chart_panel(
    frame: &mut Frame,
    chart: &softfuse_plot::Chart,
    title: Option<String>,
    area: Rect,
) {
    let (x, y) = (&chart.x, &chart.y);
    let mapped = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter()
            .filter_map(|&(a, b)| Some((place(x, a)?, place(y, b)?)))
            .collect()
    };
    let mut layers: Vec<Layer> = Vec::new();
    for s in &chart.series {
        let draw = match s.style {
            PlotStyle::Line | PlotStyle::Dashed | PlotStyle::Band { .. } => Draw::Line,
            PlotStyle::Points | PlotStyle::ErrorBars(_) | PlotStyle::Bars { .. } => Draw::Points,
        };
        if let PlotStyle::Band { low, high } = &s.style {
            // The band as its two edges, faint.
            for edge in [low, high] {
                let pts: Vec<(f64, f64)> =
                    s.points.iter().zip(edge).map(|(p, e)| (p.0, *e)).collect();
                layers.push(Layer {
                    points: mapped(&pts),
                    colour: Color::DarkGray,
                    draw: Draw::Line,
                    name: None,
                });
            }
        }
        layers.push(Layer {
            points: mapped(&s.points),
            colour: colour(s.colour),
            draw,
            name: s.label.clone(),
        });
    }
    for m in &chart.marks {
        if let Mark::Point {
            x: px,
            y: py,
            label,
            colour: c,
        } = m
        {
            layers.push(Layer {
                points: mapped(&[(*px, *py)]),
                colour: colour(*c),
                draw: Draw::Points,
                name: Some(label.clone()),
            });
        }
    }
    let data = || layers.iter().flat_map(|l| l.points.iter().copied());
    let lines = |k: fn(&Mark) -> Option<f64>| chart.marks.iter().filter_map(k).collect::<Vec<_>>();
    let horizontal = lines(|m| match m {
        Mark::Horizontal { y, .. } => Some(*y),
        _ => None,
    });
    let vertical = lines(|m| match m {
        Mark::Vertical { x, .. } => Some(*x),
        _ => None,
    });
    let xb = range(
        x,
        data()
            .map(|p| p.0)
            .chain(vertical.iter().filter_map(|v| place(x, *v))),
        false,
    );
    let yb = range(
        y,
        data()
            .map(|p| p.1)
            .chain(horizontal.iter().filter_map(|v| place(y, *v))),
        true,
    );
    // The straight marks span the drawn range.
    for m in &chart.marks {
        let (points, c) = match m {
            Mark::Horizontal {
                y: v, colour: c, ..
            } => match place(y, *v) {
                Some(v) => (vec![(xb[0], v), (xb[1], v)], *c),
                None => continue,
            },
            Mark::Vertical {
                x: v, colour: c, ..
            } => match place(x, *v) {
                Some(v) => (vec![(v, yb[0]), (v, yb[1])], *c),
                None => continue,
            },
            Mark::Point { .. } => continue,
        };
        layers.insert(
            0,
            Layer {
                points,
                colour: colour(c),
                draw: Draw::Line,
                name: None,
            },
        );
    }
    let datasets: Vec<Dataset> = layers
        .iter()
        .map(|l| {
            let d = Dataset::default()
                .marker(match l.draw {
                    Draw::Line => Marker::Braille,
                    Draw::Points => Marker::Block,
                })
                .graph_type(match l.draw {
                    Draw::Line => GraphType::Line,
                    Draw::Points => GraphType::Scatter,
                })
                .style(Style::default().fg(l.colour))
                .data(&l.points);
            match &l.name {
                Some(n) => d.name(n.clone()),
                None => d,
            }
        })
        .collect();
    let ticks = |axis: &softfuse_plot::Axis, b: [f64; 2]| -> Vec<Line<'static>> {
        [b[0], 0.5 * (b[0] + b[1]), b[1]]
            .iter()
            .map(|v| label(axis, *v))
            .collect()
    };
    let title = title.unwrap_or_else(|| format!(" {} ", chart.title));
    let widget = Chart::new(datasets)
        .block(Block::bordered().title(title))
        .x_axis(Axis::default().bounds(xb).labels(ticks(x, xb)))
        .y_axis(Axis::default().bounds(yb).labels(ticks(y, yb)));
    frame.render_widget(widget, area);
}

/// Draws the panels of `figure` side by side in `area` (their widths in the figure's
/// ratio), each under its title in `titles` (the figure's own where `None` or absent).
pub(super) fn draw_figure(
    frame: &mut Frame,
    figure: &softfuse_plot::Figure,
    titles: Vec<Option<String>>,
    area: Rect,
) {
    let n = figure.panels.len().max(1);
    let weights: Vec<u32> = if figure.weights.len() == figure.panels.len() {
        figure.weights.clone()
    } else {
        vec![1; n]
    };
    let total: u32 = weights.iter().sum::<u32>().max(1);
    let areas =
        Layout::horizontal(weights.iter().map(|&w| Constraint::Ratio(w, total))).split(area);
    let mut titles = titles.into_iter();
    for (panel, a) in figure.panels.iter().zip(areas.iter()) {
        let title = titles.next().flatten();
        match panel {
            Panel::Chart(c) => draw_chart_panel(frame, c, title, *a),
            Panel::HeatMap(h) => empty_chart(
                frame,
                title.unwrap_or_else(|| format!(" {} ", h.title)),
                "a heat map: F9 writes it as SVG".into(),
                *a,
            ),
        }
    }
}
