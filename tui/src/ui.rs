//! The TUI's view: draws the model. Holds no state and computes no physics; the chart
//! series come from the model (softfuse-design's `series`, computed when the design
//! changes) and the profile worker; the view computes nothing.

use crate::app::{
    App, ChartKind, FieldId, Notice, ProfileState, SOLVE_CHOICES, TransientState, VerifyState,
};
use crate::keys::{HELP, STATUS};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Clear, Dataset, Gauge, GraphType, Paragraph, Wrap};
use softfuse_design::calc::Param;
use softfuse_design::units::{self, Kind, UnitSystem};

/// Smallest terminal the layout is designed for.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;
/// From this width the three charts sit side by side.
const WIDE: u16 = 120;

const ENG: UnitSystem = UnitSystem::Engineering;

fn fmt(kind: Kind, v: f64) -> String {
    units::format(kind, v, ENG)
}

/// Draws one frame; without colours when `NO_COLOR` is set (https://no-color.org), the
/// bold and reversed marks kept.
pub fn draw(frame: &mut Frame, app: &App) {
    draw_view(frame, app);
    if app.no_color {
        for cell in frame.buffer_mut().content.iter_mut() {
            cell.set_fg(Color::Reset).set_bg(Color::Reset);
        }
    }
}

fn draw_view(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let msg = format!(
            "softfuse-tui needs at least {MIN_WIDTH}x{MIN_HEIGHT}; this terminal is {}x{}. Enlarge it, or press q to quit.",
            area.width, area.height
        );
        frame.render_widget(
            Paragraph::new(msg)
                .wrap(Wrap { trim: true })
                .style(Style::default().fg(Color::Yellow)),
            area,
        );
        return;
    }
    let [title, body, message, status] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    draw_title(frame, app, title);
    let [top, charts] = Layout::vertical([
        Constraint::Length(crate::app::FORM_ROWS as u16 + 3),
        Constraint::Min(8),
    ])
    .areas(body);
    let [form, results] =
        Layout::horizontal([Constraint::Length(40), Constraint::Min(0)]).areas(top);
    draw_form(frame, app, form);
    draw_results(frame, app, results);
    draw_charts(frame, app, charts);
    draw_message(frame, app, message);
    frame.render_widget(
        Paragraph::new(STATUS).style(Style::default().fg(Color::Black).bg(Color::Gray)),
        status,
    );
    if app.show_help {
        draw_help(frame, body);
    }
}

fn draw_title(frame: &mut Frame, app: &App, area: Rect) {
    let solve = match app.solve_for {
        None => "computing Q_c".to_string(),
        Some(p) => format!("solving for the {}", p.name()),
    };
    let line = Line::from(vec![
        Span::styled(
            " softfuse ",
            Style::default()
                .fg(Color::Black)
                .bg(Color::Cyan)
                .add_modifier(Modifier::BOLD),
        ),
        Span::raw(format!(" soft fluidic fuse sizing — {solve}")),
    ]);
    frame.render_widget(Paragraph::new(line), area);
}

fn draw_form(frame: &mut Frame, app: &App, area: Rect) {
    let block = Block::bordered().title(" Design ");
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let focus_style = Style::default().add_modifier(Modifier::REVERSED);
    let mut lines = Vec::new();
    // The selector shows the current choice and its neighbours' direction.
    let current = app.solve_for.map_or("Q_c", Param::name);
    let position = SOLVE_CHOICES
        .iter()
        .position(|c| *c == app.solve_for)
        .unwrap_or(0);
    lines.push(Line::from(vec![
        Span::styled(
            format!("{:<13}", "solve for"),
            if app.focus == 0 {
                focus_style
            } else {
                Style::default()
            },
        ),
        Span::raw("◀ "),
        Span::styled(
            current,
            Style::default()
                .fg(Color::Cyan)
                .add_modifier(Modifier::BOLD),
        ),
        Span::raw(format!(" ▶  {}/{}", position + 1, SOLVE_CHOICES.len())),
    ]));
    let width = inner.width.saturating_sub(16) as usize;
    let mut cursor = None;
    for (row, f) in FieldId::ALL.into_iter().enumerate() {
        let focused = app.focus == row + 1;
        let input = app.input(f);
        let label_style = if focused {
            focus_style
        } else {
            Style::default()
        };
        let (mark, value_style) = if app.is_solved(f) {
            (
                "=",
                Style::default()
                    .fg(Color::Cyan)
                    .add_modifier(Modifier::BOLD),
            )
        } else if app.field_error(f).is_some() {
            ("✗", Style::default().fg(Color::Red))
        } else {
            (" ", Style::default())
        };
        // Show the end of long text around the cursor.
        let chars: Vec<char> = input.text.chars().collect();
        let start = input.cursor.saturating_sub(width.saturating_sub(1));
        let shown: String = chars.iter().skip(start).take(width).collect();
        let shown = match f {
            _ if !shown.is_empty() || focused => shown,
            FieldId::Tolerances => "e.g. gap=5um, modulus=10%".to_string(),
            FieldId::Bulk => "incompressible (or 2GPa, nu=0.4999)".to_string(),
            _ => shown,
        };
        let shown_style = if input.text.is_empty() && !focused {
            Style::default().fg(Color::DarkGray)
        } else {
            value_style
        };
        lines.push(Line::from(vec![
            Span::styled(format!("{:<13}", f.label()), label_style),
            Span::styled(format!("{mark} "), value_style),
            Span::styled(shown, shown_style),
        ]));
        if focused && !app.is_solved(f) {
            cursor = Some(Position {
                x: inner.x + 15 + (input.cursor - start) as u16,
                y: inner.y + 1 + row as u16,
            });
        }
    }
    frame.render_widget(Paragraph::new(lines), inner);
    if let Some(p) = cursor
        && p.x < inner.x + inner.width
        && !app.show_help
    {
        frame.set_cursor_position(p);
    }
}

fn draw_results(frame: &mut Frame, app: &App, area: Rect) {
    let block = Block::bordered().title(" Results ");
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [text_area, gauge_area] =
        Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let mut lines: Vec<Line> = Vec::new();
    match &app.evaluation {
        Err(e) => {
            lines.push(Line::styled(
                format!("✗ {e}"),
                Style::default().fg(Color::Red),
            ));
            for f in FieldId::ALL {
                if let Some(err) = app.field_error(f) {
                    lines.push(Line::styled(
                        format!("  {err}"),
                        Style::default().fg(Color::Red),
                    ));
                }
            }
        }
        Ok(ev) => {
            let r = &ev.report;
            // A field the design does without (a bad tolerance) is shown first.
            for f in FieldId::ALL {
                if let Some(err) = app.field_error(f) {
                    lines.push(Line::styled(
                        format!("✗ {err} (evaluated without it)"),
                        Style::default().fg(Color::Red),
                    ));
                }
            }
            if let Some(z) = &ev.sizing {
                lines.push(Line::from(vec![
                    Span::raw(format!(
                        "{} {} = ",
                        z.parameter.name(),
                        z.parameter.symbol()
                    )),
                    Span::styled(fmt(z.parameter.kind(), z.value), bold.fg(Color::Cyan)),
                    Span::raw(format!("  for Q_c = {}", fmt(Kind::Flux, z.target))),
                ]));
                for alt in &z.alternatives {
                    lines.push(Line::raw(format!(
                        "  also {} = {}",
                        z.parameter.name(),
                        fmt(z.parameter.kind(), *alt)
                    )));
                }
            }
            let (q, unit) = units::display(Kind::Flux, ev.cutoff.critical_flux, ENG);
            let scale = q / ev.cutoff.critical_flux;
            lines.push(Line::from(vec![
                Span::raw("cutoff Q_c = "),
                Span::styled(
                    format!("{} {unit}", units::significant(q, 5)),
                    bold.fg(Color::Green),
                ),
                Span::raw(format!(" ± {:.1e}", ev.cutoff.critical_flux_error * scale)),
            ]));
            let c = &ev.cutoff.critical_constant;
            lines.push(Line::raw(format!(
                "A = {}   C(A) = {} ± {:.1e}   Q_c* = {}",
                units::significant(ev.cutoff.aspect_ratio, 5),
                units::significant(c.value, 6),
                c.error,
                fmt(Kind::Flux, ev.cutoff.flux_scale)
            )));
            if let Some(o) = &ev.operating {
                let state = match o.min_gap {
                    Some(g) => format!("min gap {}", fmt(Kind::Length, g)),
                    None => "CHOKES".to_string(),
                };
                lines.push(Line::raw(format!(
                    "at Q = {}: Q/Q_c = {:.3}, {state}",
                    fmt(Kind::Flux, o.flux),
                    o.flux_ratio
                )));
            }
            if let Some(b) = &ev.band {
                lines.push(Line::raw(format!(
                    "tol: Q_c {} .. {}",
                    fmt(Kind::Flux, b.critical_flux_min),
                    fmt(Kind::Flux, b.critical_flux_max)
                )));
                lines.push(Line::raw(format!(
                    "  rated {}  guaranteed choke {}",
                    fmt(Kind::Flux, b.rated_flux),
                    fmt(Kind::Flux, b.guaranteed_choke_flux)
                )));
            }
            match &app.verify {
                VerifyState::Done(v) => {
                    let current = app.verification_is_current();
                    lines.push(Line::styled(
                        format!(
                            "solver C = {:.6} ± {:.1e} ({} mesh, error bar from the {} mesh), surrogate − solver = {:+.1e} {}{}",
                            v.solver_c,
                            v.solver_c_error,
                            v.reference_mesh,
                            v.mesh,
                            v.difference,
                            if v.agrees { "✓" } else { "✗ DISAGREE" },
                            if current {
                                ""
                            } else {
                                " — STALE: for an earlier A or slab (F5 reruns)"
                            }
                        ),
                        Style::default().fg(if v.agrees { Color::Green } else { Color::Red }),
                    ));
                }
                VerifyState::Failed(e) => {
                    lines.push(Line::styled(
                        format!("verify: {e}"),
                        Style::default().fg(Color::Yellow),
                    ));
                }
                _ => {}
            }
            match &app.transient {
                TransientState::Done(t) => {
                    let current = app.transient_is_current();
                    lines.push(Line::raw(format!(
                        "at {:.2} Q_c chokes after {} s ({} t*){}",
                        t.flux_ratio,
                        units::significant(t.choke_time, 4),
                        units::significant(t.choke_time_scaled, 4),
                        if current {
                            ""
                        } else {
                            " — STALE: for an earlier design (F6 reruns)"
                        }
                    )));
                }
                TransientState::Failed(e) => {
                    lines.push(Line::styled(
                        format!("time run: {e}"),
                        Style::default().fg(Color::Yellow),
                    ));
                }
                _ => {}
            }
            for w in &r.warnings {
                lines.push(Line::styled(
                    format!("! {}", w.message),
                    Style::default().fg(Color::Yellow),
                ));
            }
        }
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }), text_area);
    if let TransientState::Running { time, min_gap, .. } = &app.transient {
        let progress = ((1.0 - min_gap) / (1.0 - 1e-3)).clamp(0.0, 1.0);
        frame.render_widget(
            Gauge::default()
                .gauge_style(Style::default().fg(Color::Magenta).bg(Color::DarkGray))
                .ratio(progress)
                .label(format!(
                    "time run t = {time:.3} t*, min gap {min_gap:.4} b (F8 cancels)"
                )),
            gauge_area,
        );
        return;
    }
    match &app.verify {
        VerifyState::Running {
            progress, label, ..
        } => {
            frame.render_widget(
                Gauge::default()
                    .gauge_style(Style::default().fg(Color::Cyan).bg(Color::DarkGray))
                    .ratio(progress.clamp(0.0, 1.0))
                    .label(format!("{label} {:.0}% (F8 cancels)", 100.0 * progress)),
                gauge_area,
            );
        }
        _ => frame.render_widget(
            Paragraph::new("F5 verify with the full solver, F6 time run at 1.05 Q_c")
                .style(Style::default().fg(Color::DarkGray)),
            gauge_area,
        ),
    }
}

fn draw_charts(frame: &mut Frame, app: &App, area: Rect) {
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

fn draw_message(frame: &mut Frame, app: &App, area: Rect) {
    // The focused field's error first: it is what the user is typing.
    let focused_error = app.focused_field().and_then(|f| app.field_error(f));
    let (text, style) = match (focused_error, &app.notice) {
        (Some(e), _) => (format!("✗ {e}"), Style::default().fg(Color::Red)),
        (None, Some(Notice::Error(e))) => (format!("✗ {e}"), Style::default().fg(Color::Red)),
        (None, Some(Notice::Info(m))) => (m.clone(), Style::default().fg(Color::Cyan)),
        (None, None) => (String::new(), Style::default()),
    };
    frame.render_widget(Paragraph::new(text).style(style), area);
}

fn draw_help(frame: &mut Frame, area: Rect) {
    let w = area.width.min(76);
    let h = area.height.min(HELP.len() as u16 + 2);
    let popup = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    };
    frame.render_widget(Clear, popup);
    let lines: Vec<Line> = HELP.iter().map(|l| Line::raw(l.as_str())).collect();
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" Help (F1 or Esc closes) ")),
        popup,
    );
}
