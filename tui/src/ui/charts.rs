//! The charts: the deflection profile with its rim close-up (for an off-centre inlet, the
//! rim bulge and the rim flux by angle), the bulge branch and the Q_c sweep, drawn from
//! the model's series.

use super::*;
use softfuse_design::profile::RimBulge;
use softfuse_design::timerun::ChokePoint;

pub(super) fn draw_charts(frame: &mut Frame, app: &App, area: Rect) {
    // Each chart gets at least ~40 columns (below that titles and ticks are cut): all
    // four from 160 columns, the selected and the next from 120, else the selected one.
    let shown = if area.width >= ALL_CHARTS_WIDTH {
        ChartKind::ALL.len()
    } else if area.width >= WIDE {
        2
    } else {
        1
    };
    let mut kind = if shown == ChartKind::ALL.len() {
        ChartKind::ALL[0]
    } else {
        app.chart
    };
    // The profile is two panels (the whole and the rim): it gets a double share.
    let weights: Vec<u32> = (0..shown)
        .scan(kind, |k, _| {
            let w = if *k == ChartKind::Profile { 2 } else { 1 };
            *k = k.next();
            Some(w)
        })
        .collect();
    let total: u32 = weights.iter().sum();
    let areas =
        Layout::horizontal(weights.iter().map(|&w| Constraint::Ratio(w, total))).split(area);
    for a in areas.iter() {
        draw_chart(frame, app, kind, *a);
        kind = kind.next();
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
        .map(|v| Line::raw(tick(*v)))
        .collect()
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
                Some(o) => format!(" -w/b vs r/R_o, Q = {} ", fmt(Kind::Flux, o.flux)),
                None => " deflection profile ".to_string(),
            };
            let p = match &app.profile {
                ProfileState::Ready(p) => p,
                ProfileState::RimReady(r) => return draw_rim_bulge(frame, r, area),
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
            let (_, mut yr) = bounds(&near);
            yr[1] = yr[1].max(1.05);
            // The window itself as the axis: round ticks (-2, -1, 0).
            let xr = [-window, 0.0];
            let rim_chart = framed(
                vec![line(&roof, Color::Red), line(&near, Color::Cyan)],
                format!(" rim [d]: min gap {:.3} b ", p.min_gap),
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
                    line(pts, Color::Cyan).name(format!("fold C = {c:.4}")),
                    points(&op, Color::Yellow).name("operating point"),
                ],
                " bulge/b vs Q/Q_c* ",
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
        ChartKind::TimeFlux => draw_time_flux(frame, app, area),
    }
}

/// The design's time-current curve: time to choke (s, logarithmic axis) against `Q/Q_c`
/// from the surrogate (instant), the full runs of F6 as points over it, and the operating
/// flux marked when it chokes.
fn draw_time_flux(frame: &mut Frame, app: &App, area: Rect) {
    let Ok(ev) = &app.evaluation else {
        return empty_chart(
            frame,
            TIME_FLUX_TITLE.into(),
            "no valid design".into(),
            area,
        );
    };
    let curve = softfuse_design::calc::time_current_curve(
        &ev.design,
        &ev.cutoff,
        80,
        softfuse_design::surrogate::Surrogates::embedded(),
    );
    let (runs, curve_done): (&[ChokePoint], bool) = match &app.transient {
        TransientState::Done(c) => (c.points.as_slice(), true),
        TransientState::Running { points, .. } => (points.as_slice(), false),
        TransientState::Failed(_) | TransientState::Idle => (&[], false),
    };
    let surrogate: &[(f64, f64, f64)] = match &curve {
        Ok(c) => c,
        Err(note) if runs.is_empty() => {
            let run = match &app.transient {
                TransientState::Failed(e) => format!("time run: {e}"),
                _ => "F6 runs the full solver at several overloads".into(),
            };
            return empty_chart(
                frame,
                TIME_FLUX_TITLE.into(),
                format!("{note}. {run}"),
                area,
            );
        }
        Err(_) => &[],
    };
    let operating = ev.operating.as_ref().and_then(|o| o.choke_point());
    // One time unit for the axis (the one the longest time displays in), log10 of it.
    let longest = surrogate
        .iter()
        .map(|p| p.1)
        .chain(runs.iter().map(|p| p.choke_time))
        .fold(0.0, f64::max);
    let (_, unit) = units::display(Kind::Time, longest, ENG);
    let log = |seconds: f64| units::value_in(seconds, unit).log10();
    let line_pts: Vec<(f64, f64)> = surrogate.iter().map(|p| (p.0, log(p.1))).collect();
    let run_pts: Vec<(f64, f64)> = runs
        .iter()
        .map(|p| (p.flux_ratio, log(p.choke_time)))
        .collect();
    let op: Vec<(f64, f64)> = operating.iter().map(|p| (p.0, log(p.1))).collect();
    let all: Vec<(f64, f64)> = line_pts
        .iter()
        .chain(&run_pts)
        .chain(&op)
        .copied()
        .collect();
    let (mut xb, yb) = bounds(&all);
    // Q/Q_c = 1 (the cutoff, where the time diverges) at the left edge.
    xb[0] = xb[0].min(1.0);
    let stale = curve_done && !app.transient_is_current();
    let title = format!(
        " t_choke [{unit}, log] vs Q/Q_c{} ",
        if stale { " (F6 runs STALE)" } else { "" }
    );
    let y_labels: Vec<Line<'static>> = [yb[0], 0.5 * (yb[0] + yb[1]), yb[1]]
        .iter()
        .map(|v| Line::raw(tick(10f64.powf(*v))))
        .collect();
    let chart = framed(
        vec![
            line(&line_pts, Color::Magenta).name("surrogate"),
            points(&run_pts, Color::Cyan).name("full solve (F6)"),
            points(&op, Color::Yellow).name("operating flux"),
        ],
        title,
        xb,
        yb,
    )
    .y_axis(Axis::default().bounds(yb).labels(y_labels));
    frame.render_widget(chart, area);
}

const TIME_FLUX_TITLE: &str = " time to choke vs Q/Q_c ";

/// The off-centre cell at the operating flux: the rim bulge against the angle from the
/// inlet's side (0°) with the roof (contact at 1 b), and the rim flux over its mean.
fn draw_rim_bulge(frame: &mut Frame, r: &RimBulge, area: Rect) {
    let bulge = r.bulge_by_angle();
    let roof = [(0.0, 1.0), (180.0, 1.0)];
    let (_, mut yb) = bounds(&bulge);
    yb[0] = 0.0;
    yb[1] = yb[1].max(1.05);
    let xb = [0.0, 180.0];
    let chart = framed(
        vec![line(&roof, Color::Red), line(&bulge, Color::Cyan)],
        format!(
            " rim bulge/b: max {:.3} at {:.0}° ",
            r.bulge_height, r.bulge_angle_deg
        ),
        xb,
        yb,
    )
    .x_axis(degrees(xb));
    let [left, right] =
        Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(area);
    frame.render_widget(chart, left);
    let flux = r.flux_by_angle();
    let mean = [(0.0, 1.0), (180.0, 1.0)];
    let (_, yf) = bounds(&flux);
    let yf = [yf[0].min(0.95), yf[1].max(1.05)];
    let flux_chart = framed(
        vec![line(&mean, Color::DarkGray), line(&flux, Color::Yellow)],
        " rim flux/mean ",
        xb,
        yf,
    )
    .x_axis(degrees(xb));
    frame.render_widget(flux_chart, right);
}

/// The angle axis from the inlet's side, in degrees.
fn degrees(xb: [f64; 2]) -> Axis<'static> {
    Axis::default().title("deg").bounds(xb).labels(labels(xb))
}
