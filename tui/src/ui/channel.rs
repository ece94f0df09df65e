//! The channel fuse's panels: its results (the sizing with every solution, Q_c with its
//! band, L/d, W/d, C_ch, the scales, the operating flux, the warnings, or the refusal in
//! one line), the command lines of its full solves where the radial cell has charts, and
//! its warnings popup.

use super::*;
use crate::app::{channel_kind, channel_symbol};

/// `value ± band unit` as the CLI prints it (six figures, the band in the value's unit).
pub fn with_error(kind: Kind, v: f64, e: f64) -> String {
    let (x, unit) = units::display(kind, v, ENG);
    let scale = if v != 0.0 { x / v } else { 1.0 };
    if e.is_finite() {
        format!(
            "{} ± {} {unit}",
            units::significant(x, 6),
            units::sci(e * scale, 2)
        )
    } else {
        format!(
            "{} {unit} (no band: the cutoff barely moves with it here)",
            units::significant(x, 6)
        )
    }
}

/// A ratio as a plain number for a command line: six figures without trailing zeros.
fn ratio(v: f64) -> String {
    let s = units::significant(v, 6);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub(super) fn draw_channel_results(frame: &mut Frame, app: &App, area: Rect) {
    let block = Block::bordered().title(" Results: channel fuse, bonded side walls ");
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [text_area, hint_area] =
        Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let red = Style::default().fg(Color::Red);
    let mut lines: Vec<Line> = Vec::new();
    match &app.channel {
        Err(e) => {
            lines.push(Line::styled(format!("✗ {e}"), red));
            for f in app.fields() {
                if let Some(err) = app.field_error(*f)
                    && err != e
                {
                    lines.push(Line::styled(format!("  {err}"), red));
                }
            }
        }
        Ok(ev) => {
            if let Some(z) = &ev.sizing {
                let p = z.parameter;
                for (k, sol) in z.solutions.iter().enumerate() {
                    let value = with_error(channel_kind(p), sol.value, sol.band);
                    lines.push(if k == 0 {
                        Line::from(vec![
                            Span::raw(format!("{} {} = ", p.name(), channel_symbol(p))),
                            Span::styled(value, bold.fg(Color::Cyan)),
                            Span::raw(format!("  for Q_c = {}", fmt(Kind::Flux, z.target))),
                        ])
                    } else {
                        Line::raw(format!(
                            "  also {} = {value} (L/d = {:.4}, W/d = {:.4})",
                            p.name(),
                            sol.cutoff.length_ratio,
                            sol.cutoff.width_ratio
                        ))
                    });
                }
            }
            let c = &ev.cutoff;
            lines.push(Line::from(vec![
                Span::raw("cutoff Q_c = "),
                Span::styled(
                    with_error(Kind::Flux, c.cutoff, c.cutoff_error),
                    bold.fg(Color::Green),
                ),
            ]));
            lines.push(Line::raw(format!(
                "L/d = {:.4}   W/d = {:.4}   C_ch = {} ± {}",
                c.length_ratio,
                c.width_ratio,
                units::significant(c.constant.c_crit, 6),
                units::sci(c.constant.error, 2)
            )));
            lines.push(Line::raw(format!(
                "flux scale G b^4 W/(12 mu d^2) = {}",
                fmt(Kind::Flux, c.flux_scale)
            )));
            if let Some(o) = &ev.operating {
                lines.push(Line::raw(format!(
                    "at Q = {}: Q/Q_c = {}, Lambda = {}: {} the cutoff",
                    fmt(Kind::Flux, o.flux),
                    units::significant(o.flux_ratio, 4),
                    units::significant(o.flux_parameter, 4),
                    if o.flux_ratio > 1.0 { "above" } else { "below" }
                )));
            }
            lines.push(Line::raw(format!(
                "time scale t* = 12 mu d^3/(G b^3) = {}",
                fmt(Kind::Time, c.design.time_scale())
            )));
            for w in &ev.warnings {
                lines.push(Line::styled(
                    format!("! {w}"),
                    Style::default().fg(Color::Yellow),
                ));
            }
        }
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }), text_area);
    let warnings = app.channel.as_ref().map_or(0, |ev| ev.warnings.len());
    let hint = if warnings > 0 {
        format!("F5 verify  F6 t_choke: commands below  F3 warnings ({warnings})")
    } else {
        "F5 verify  F6 t_choke: commands below  F3 notes".to_string()
    };
    frame.render_widget(
        Paragraph::new(hint).style(Style::default().fg(Color::DarkGray)),
        hint_area,
    );
}

/// Where the radial cell draws its charts: the channel's full solves as command lines
/// with the form's values (the TUI runs none of them).
pub(super) fn draw_channel_solves(frame: &mut Frame, app: &App, area: Rect) {
    let dim = Style::default().fg(Color::DarkGray);
    let mut lines = vec![
        Line::styled(
            "The TUI sizes the channel fuse from its surrogate; its full solves run from the command line:",
            dim,
        ),
        Line::raw(""),
        Line::from(vec![
            Span::styled("verify (F5):   ", dim),
            Span::raw(app.channel_command(false)),
        ]),
        Line::from(vec![
            Span::styled("time run (F6): ", dim),
            Span::raw(app.channel_command(true)),
        ]),
    ];
    if let Ok(ev) = &app.channel {
        lines.push(Line::from(vec![
            Span::styled("the fold:      ", dim),
            Span::raw(format!(
                "softfuse fold --channel-length {} --channel-width {} --plot channel-fold.svg",
                ratio(ev.cutoff.length_ratio),
                ratio(ev.cutoff.width_ratio)
            )),
        ]));
    }
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(Block::bordered().title(" channel fuse: full solves ")),
        area,
    );
}

/// The channel's warnings and notes, for the popup.
pub(super) fn channel_messages(app: &App) -> Vec<Line<'static>> {
    match &app.channel {
        Ok(ev) => {
            let mut lines: Vec<Line> = if ev.warnings.is_empty() {
                vec![Line::raw("no warnings")]
            } else {
                ev.warnings
                    .iter()
                    .map(|w| Line::styled(format!("! {w}"), Style::default().fg(Color::Yellow)))
                    .collect()
            };
            lines.push(Line::raw(
                "- the channel surrogate serves bonded side walls and an incompressible slab; it refuses where the channel throttles instead of folding",
            ));
            lines
        }
        Err(e) => vec![Line::raw(format!("no valid design: {e}"))],
    }
}
