//! The form panel: each field with its label, its text or solved value, its mark and the
//! cursor.

use super::*;

pub(super) fn draw_form(frame: &mut Frame, app: &App, area: Rect) {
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
            FieldId::InletOffset => "centred (or 1.2mm)".to_string(),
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
