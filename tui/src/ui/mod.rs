//! The TUI's view: draws the model. Holds no state and computes no physics; the charts
//! are the model's figures (`App::chart_figures`, built by softfuse-plot from
//! softfuse-design's `series` and the profile worker's solves), the ones F9 exports.

use crate::app::{
    App, CHANNEL_SOLVE_CHOICES, ChartKind, FieldId, Geometry, Notice, ProfileState, SOLVE_CHOICES,
    SimulationState, TransientState, TripState, VerifyState,
};
use crate::keys::{HELP, STATUS};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Chart, Clear, Dataset, Gauge, GraphType, Paragraph, Wrap};
use softfuse_design::calc::Param;
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::units::{self, Kind, UnitSystem};

/// Smallest terminal the layout is designed for.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;
/// From this width two charts sit side by side, from the next four, and from the last
/// five.
const WIDE: u16 = 120;
const ALL_CHARTS_WIDTH: u16 = 160;
const EVERY_CHART_WIDTH: u16 = 200;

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
            "softfuse-tui needs at least {MIN_WIDTH}x{MIN_HEIGHT}; this terminal is {}x{}. Enlarge it, or press Ctrl-C to quit.",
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
        Constraint::Length(message_rows(app, area.width)),
        Constraint::Length(1),
    ])
    .areas(area);
    draw_title(frame, app, title);
    // The tallest form: the geometry row, the focusable rows and the frame.
    let [top, charts] = Layout::vertical([
        Constraint::Length(crate::app::FORM_ROWS as u16 + 3),
        Constraint::Min(8),
    ])
    .areas(body);
    let [form, results] = Layout::horizontal([
        Constraint::Length(form_width(area.width)),
        Constraint::Min(0),
    ])
    .areas(top);
    draw_form(frame, app, form);
    match app.geometry {
        Geometry::Radial => {
            draw_results(frame, app, results);
            draw_charts(frame, app, charts);
        }
        Geometry::Channel => {
            channel::draw_channel_results(frame, app, results);
            channel::draw_channel_solves(frame, app, charts);
        }
    }
    draw_message(frame, app, message);
    frame.render_widget(
        Paragraph::new(STATUS).style(Style::default().fg(Color::Black).bg(Color::Gray)),
        status,
    );
    if app.show_help {
        draw_help(frame, body);
    } else if app.show_messages {
        draw_messages(frame, app, body);
    }
}

/// The form panel's width: 40 columns, and from [`ALL_CHARTS_WIDTH`] up 56, so that
/// tolerances and placeholders are read whole on a wide terminal.
fn form_width(width: u16) -> u16 {
    if width >= ALL_CHARTS_WIDTH { 56 } else { 40 }
}

fn draw_title(frame: &mut Frame, app: &App, area: Rect) {
    let (what, solve) = match app.geometry {
        Geometry::Radial => (
            "soft fluidic fuse sizing",
            match app.solve_for {
                None => "cutoff Q_c from the five inputs".to_string(),
                Some(p) => format!("the {} for a target Q_c", p.name()),
            },
        ),
        Geometry::Channel => (
            "channel fuse sizing",
            match app.channel_solve_for {
                None => "cutoff Q_c from the six inputs".to_string(),
                Some(p) => format!("the {} for a target Q_c", p.name()),
            },
        ),
    };
    let line = Line::from(vec![
        Span::styled(
            " softfuse ",
            Style::default()
                .fg(Color::Black)
                .bg(Color::Cyan)
                .add_modifier(Modifier::BOLD),
        ),
        Span::raw(format!(" {what} — {solve}")),
    ]);
    frame.render_widget(Paragraph::new(line), area);
}

/// The message line's text and style: the focused field's error first (it is what the
/// user is typing), else the notice.
fn message(app: &App) -> (String, Style) {
    let focused_error = app.focused_field().and_then(|f| app.field_error(f));
    match (focused_error, &app.notice) {
        (Some(e), _) => (format!("✗ {e}"), Style::default().fg(Color::Red)),
        (None, Some(Notice::Error(e))) => (format!("✗ {e}"), Style::default().fg(Color::Red)),
        (None, Some(Notice::Info(m))) => (m.clone(), Style::default().fg(Color::Cyan)),
        (None, None) => (String::new(), Style::default()),
    }
}

/// Rows the message takes: two when it is longer than the terminal is wide (so that
/// file lists and questions are read whole), else one.
fn message_rows(app: &App, width: u16) -> u16 {
    if message(app).0.chars().count() > usize::from(width) {
        2
    } else {
        1
    }
}

fn draw_message(frame: &mut Frame, app: &App, area: Rect) {
    let (text, style) = message(app);
    frame.render_widget(
        Paragraph::new(text).style(style).wrap(Wrap { trim: true }),
        area,
    );
}

mod channel;
mod charts;
mod figure;
mod form;
mod help;
mod results;
use charts::draw_charts;
use form::draw_form;
use help::{draw_help, draw_messages};
use results::draw_results;
