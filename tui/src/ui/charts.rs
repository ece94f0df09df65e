//! The charts: the deflection profile with its rim close-up, the bulge branch and the Q_c
//! sweep, drawn from the model's series.

use super::*;

pub(super) fn draw_charts(frame: &mut Frame, app: &App, area: Rect) {
    if area.width >= WIDE {
        let [a, b, c] = Layout::horizontal([Constraint::Ratio(1, 3); 3]).areas(area);
        draw_chart(frame, app, ChartKind::Profile, a);
        draw_chart(frame, app, ChartKind::Bulge, b);
        draw_chart(frame, app, ChartKind::Sweep, c);
    } else {
        draw_chart(frame, app, app.chart, area);
    }
}

fn empty_chart(frame: &mut Frame, title: String, text: String, area: Rect) {
    frame.render_widget(
        Paragraph::new(text)
            .wrap(Wrap { trim: true })
            .style(Style::default().fg(Color::DarkGray))
            .block(Block::bordered().title(title)),
        area,
    );
}

fn bounds(points: &[(f64, f64)]) -> ([f64; 2], [f64; 2]) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    // No points, or all at one x: a unit-wide axis instead of an empty one.
    if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        x0 = if x0.is_finite() { x0 } else { 0.0 };
        x1 = x0 + 1.0;
    }
    if !(y0.is_finite() && y1.is_finite()) {
        y0 = 0.0;
        y1 = 1.0;
    }
    let pad = 0.08 * (y1 - y0).max(1e-9);
    ([x0, x1], [y0 - pad, y1 + pad])
}

fn labels(b: [f64; 2]) -> Vec<Line<'static>> {
    let mid = 0.5 * (b[0] + b[1]);
    [b[0], mid, b[1]]
        .iter()
        .map(|v| Line::raw(units::significant(*v, 3)))
        .collect()
}

/// A curve through `data`.
fn line(data: &[(f64, f64)], color: Color) -> Dataset<'_> {
    Dataset::default()
        .marker(Marker::Braille)
        .graph_type(GraphType::Line)
        .style(Style::default().fg(color))
        .data(data)
}

/// Marked points (the design, the operating point).
fn points(data: &[(f64, f64)], color: Color) -> Dataset<'_> {
    Dataset::default()
        .marker(Marker::Block)
        .graph_type(GraphType::Scatter)
        .style(Style::default().fg(color))
        .data(data)
}

/// A bordered chart of `datasets` with three labelled ticks on each axis.
fn framed<'a>(
    datasets: Vec<Dataset<'a>>,
    title: impl Into<Line<'a>>,
    xb: [f64; 2],
    yb: [f64; 2],
) -> Chart<'a> {
    Chart::new(datasets)
        .block(Block::bordered().title(title))
        .x_axis(Axis::default().bounds(xb).labels(labels(xb)))
        .y_axis(Axis::default().bounds(yb).labels(labels(yb)))
}

fn draw_chart(frame: &mut Frame, app: &App, kind: ChartKind, area: Rect) {
    let Ok(ev) = &app.evaluation else {
        empty_chart(frame, " chart ".into(), "no valid design".into(), area);
        return;
    };
    match kind {
        ChartKind::Profile => {
            let title = match &ev.operating {
                Some(o) => format!(
                    " deflection -w/b vs r/R_o at Q = {} ",
                    fmt(Kind::Flux, o.flux)
                ),
                None => " deflection profile ".to_string(),
            };
            let p = match &app.profile {
                ProfileState::Ready(p) => p,
                ProfileState::Computing => {
                    return empty_chart(frame, title, "solving the steady state ...".into(), area);
                }
                ProfileState::Unavailable(e) => return empty_chart(frame, title, e.clone(), area),
                ProfileState::None => {
                    return empty_chart(
                        frame,
                        title,
                        "type an operating flux Q to see the profile".into(),
                        area,
                    );
                }
            };
            let pts: Vec<(f64, f64)> = p
                .radius
                .iter()
                .zip(&p.deflection)
                .map(|(r, w)| (*r, -w))
                .collect();
            let zero = [(0.0, 0.0), (1.0, 0.0)];
            let (xb, yb) = bounds(&pts);
            let chart = framed(
                vec![
                    line(&zero, Color::DarkGray),
                    line(&pts, Color::Cyan).name(format!("min gap {:.3} b", p.min_gap)),
                ],
                title,
                xb,
                yb,
            );
            // The bulge sits within ~0.2 slab depths of the wall, a sliver of r/R_o: a
            // second panel shows the last two depths against the roof (-w/b = 1).
            let [whole, rim] =
                Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)])
                    .areas(area);
            frame.render_widget(chart, whole);
            let a = p.aspect_ratio;
            let window = 2.0f64.min(a);
            let near: Vec<(f64, f64)> = p
                .radius
                .iter()
                .zip(&p.deflection)
                .map(|(r, w)| (r * a - a, -w))
                .filter(|(x, _)| *x >= -window)
                .collect();
            let roof = [(-window, 1.0), (0.0, 1.0)];
            let (xr, mut yr) = bounds(&near);
            yr[1] = yr[1].max(1.05);
            let rim_chart = framed(
                vec![
                    line(&roof, Color::Red).name("roof"),
                    line(&near, Color::Cyan),
                ],
                format!(" rim, (r-R_o)/d: min gap {:.3} b ", p.min_gap),
                xr,
                yr,
            );
            frame.render_widget(rim_chart, rim);
        }
        ChartKind::Bulge => {
            let c = ev.cutoff.critical_constant.value;
            let Some(series) = &app.series else { return };
            let pts = &series.bulge_branch;
            let op: Vec<(f64, f64)> = series.operating_bulge.into_iter().collect();
            let (xb, mut yb) = bounds(pts);
            yb[0] = 0.0;
            let chart = framed(
                vec![
                    line(pts, Color::Cyan).name("steady branch"),
                    points(&op, Color::Yellow).name("operating point"),
                ],
                format!(" bulge height/b vs Q/Q_c* (fold at C = {c:.4}) "),
                xb,
                yb,
            );
            frame.render_widget(chart, area);
        }
        ChartKind::Sweep => {
            let p = app
                .focused_field()
                .and_then(FieldId::param)
                .or(app.solve_for)
                .unwrap_or(Param::Gap);
            let Some(series) = &app.series else { return };
            let k = Param::ALL.iter().position(|q| *q == p).unwrap_or(0);
            let x0 = ev.design.get(p);
            // One unit per axis, fixed at the design's value (a sweep over a factor of
            // four may cross a unit boundary).
            let (xd, xunit) = units::display(p.kind(), x0, ENG);
            let xscale = xd / x0;
            let (qd, qunit) = units::display(Kind::Flux, ev.cutoff.critical_flux, ENG);
            let qscale = qd / ev.cutoff.critical_flux;
            let pts: Vec<(f64, f64)> = series.sweeps[k]
                .iter()
                .map(|(v, q)| (v * xscale, q * qscale))
                .collect();
            let here = [(x0 * xscale, ev.cutoff.critical_flux * qscale)];
            let (xb, mut yb) = bounds(&pts);
            // A flux is never negative: the axis starts at zero at the lowest.
            yb[0] = yb[0].max(0.0);
            let chart = framed(
                vec![
                    line(&pts, Color::Green).name("Q_c"),
                    points(&here, Color::Yellow).name("design"),
                ],
                format!(" Q_c [{qunit}] vs {} [{xunit}] ", p.name()),
                xb,
                yb,
            );
            frame.render_widget(chart, area);
        }
    }
}
