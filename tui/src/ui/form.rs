//! The form panel: the geometry row, the solve-for selector, and each of the geometry's
//! fields with its label, its text or solved value, its mark and the cursor.

use super::*;

pub(super) fn draw_form(frame: &mut Frame, app: &App, area: Rect) {
    // The geometry row, switched by its key from anywhere (it takes no focus), where the
    // panel has room for it and every field; else (the radial cell at 80x24) the geometry
    // is named in the panel's title, so that no field is cut.
    let geometry_row = area.height as usize >= app.form_rows() + 3;
    let block = if geometry_row {
        Block::bordered().title(" Design ")
    } else {
        Block::bordered().title(format!(" Design: {} (F10) ", app.geometry.label()))
    };
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let focus_style = Style::default().add_modifier(Modifier::REVERSED);
    let mut lines = Vec::new();
    let chosen = Style::default()
        .fg(Color::Cyan)
        .add_modifier(Modifier::BOLD);
    if geometry_row {
        lines.push(Line::from(vec![
            Span::raw(format!("{:<13}", "geometry")),
            Span::raw("◀ "),
            Span::styled(app.geometry.label(), chosen),
            Span::raw(" ▶  F10"),
        ]));
    }
    // The selector shows the current choice and its neighbours' direction.
    let (current, position, choices) = match app.geometry {
        Geometry::Radial => (
            app.solve_for.map_or("Q_c", Param::name),
            SOLVE_CHOICES.iter().position(|c| *c == app.solve_for),
            SOLVE_CHOICES.len(),
        ),
        Geometry::Channel => (
            app.channel_solve_for.map_or("Q_c", ChannelParam::name),
            CHANNEL_SOLVE_CHOICES
                .iter()
                .position(|c| *c == app.channel_solve_for),
            CHANNEL_SOLVE_CHOICES.len(),
        ),
    };
    let position = position.unwrap_or(0);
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
        Span::styled(current, chosen),
        Span::raw(format!(" ▶  {}/{choices}", position + 1)),
    ]));
    let width = inner.width.saturating_sub(16) as usize;
    let mut cursor = None;
    for (row, &f) in app.fields().iter().enumerate() {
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
            FieldId::Supply => "ideal pump (syringe C=2uL/kPa)".to_string(),
            FieldId::Flux if app.geometry == Geometry::Channel => {
                "optional: Q/Q_c (e.g. 1mL/min)".to_string()
            }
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
                // Below the geometry and solve-for rows.
                y: inner.y + 1 + u16::from(geometry_row) + row as u16,
            });
        }
    }
    // Where the panel is shorter than the form (the radial cell at 80x24), the rows
    // scroll so that the focused one is shown.
    let focused_line = app.focus + usize::from(geometry_row);
    let height = usize::from(inner.height).max(1);
    let scroll = (focused_line + 1).saturating_sub(height);
    frame.render_widget(
        Paragraph::new(lines).scroll((u16::try_from(scroll).unwrap_or(0), 0)),
        inner,
    );
    if let Some(mut p) = cursor
        && p.x < inner.x + inner.width
        && !app.show_help
    {
        p.y = p.y.saturating_sub(u16::try_from(scroll).unwrap_or(0));
        frame.set_cursor_position(p);
    }
}
