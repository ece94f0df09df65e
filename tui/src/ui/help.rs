//! The popups: the help (from the key map) and every warning and note of the design.

use super::*;

pub(super) fn draw_help(frame: &mut Frame, area: Rect) {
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

/// Every warning and note of the current design, wrapped, in a popup over the body.
pub(super) fn draw_messages(frame: &mut Frame, app: &App, area: Rect) {
    let popup = Rect {
        x: area.x + 1,
        y: area.y,
        width: area.width.saturating_sub(2),
        height: area.height,
    };
    frame.render_widget(Clear, popup);
    let lines: Vec<Line> = match (&app.evaluation, app.geometry) {
        (_, Geometry::Channel) => channel::channel_messages(app),
        (Ok(ev), _) => {
            let r = &ev.report;
            let warnings = r.warnings.iter().map(|w| {
                Line::styled(
                    format!("! {}", w.message),
                    Style::default().fg(Color::Yellow),
                )
            });
            let notes = r.notes.iter().map(|n| Line::raw(format!("- {n}")));
            if r.warnings.is_empty() {
                std::iter::once(Line::raw("no warnings"))
                    .chain(notes)
                    .collect()
            } else {
                warnings.chain(notes).collect()
            }
        }
        (Err(e), _) => vec![Line::raw(format!("no valid design: {e}"))],
    };
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(" Warnings and notes (any key closes) ")),
        popup,
    );
}
