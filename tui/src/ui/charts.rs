//! The charts: the deflection profile with its rim close-up (for an off-centre inlet, the
//! rim bulge and the rim flux by angle), the bulge branch, the Q_c sweep and the
//! time-current curve, the fuse's law: the model's figures (`App::chart_figures`, what F9 exports) drawn
//! by `figure.rs`, under short titles that fit a terminal panel; the states without a
//! figure (solving, unavailable) as a line of text.

use super::figure::{draw_figure, empty_chart};
use super::*;

pub(super) fn draw_charts(frame: &mut Frame, app: &App, area: Rect) {
    // Each chart gets at least ~40 columns (below that titles and ticks are cut): all
    // four from 160 columns, the selected and the next from 120, else the selected one.
    let shown = if area.width >= EVERY_CHART_WIDTH {
        5
    } else if area.width >= ALL_CHARTS_WIDTH {
        4
    } else if area.width >= WIDE {
        2
    } else {
        1
    };
    // The selected chart first, except on the widest screens, which start at the profile
    // unless the selected chart would be left out.
    let mut kind = app.chart;
    if shown >= 5 {
        let k = ChartKind::ALL
            .iter()
            .position(|c| *c == app.chart)
            .unwrap_or(0);
        if k < shown {
            kind = ChartKind::ALL[0];
        }
    }
    // The profile and the law are two panels each (the whole and a close-up): they get
    // a double share.
    let weights: Vec<u32> = (0..shown)
        .scan(kind, |k, _| {
            let w = if matches!(
                *k,
                ChartKind::Profile | ChartKind::Law | ChartKind::Pressure
            ) {
                2
            } else {
                1
            };
            *k = k.next();
            Some(w)
        })
        .collect();
    let total: u32 = weights.iter().sum();
    let areas =
        Layout::horizontal(weights.iter().map(|&w| Constraint::Ratio(w, total))).split(area);
    let figures = app.chart_figures();
    for a in areas.iter() {
        draw_chart(frame, app, &figures, kind, *a);
        kind = kind.next();
    }
}

fn draw_chart(
    frame: &mut Frame,
    app: &App,
    figures: &[(&'static str, softfuse_plot::Figure)],
    kind: ChartKind,
    area: Rect,
) {
    let Ok(ev) = &app.evaluation else {
        empty_chart(frame, " chart ".into(), "no valid design".into(), area);
        return;
    };
    let figure = |name: &str| figures.iter().find(|(n, _)| *n == name).map(|(_, f)| f);
    match kind {
        ChartKind::Profile => {
            let title = match &ev.operating {
                Some(o) => format!(" -w/b vs r/R_o, Q = {} ", fmt(Kind::Flux, o.flux)),
                None => " deflection profile ".to_string(),
            };
            let titles = match &app.profile {
                ProfileState::Ready(p) => vec![
                    Some(title.clone()),
                    Some(format!(" rim close-up: min gap {:.3} b ", p.min_gap)),
                ],
                ProfileState::RimReady(r) => vec![
                    Some(format!(
                        " rim bulge/b: max {:.3} at {:.0}° ",
                        r.bulge_height, r.bulge_angle_deg
                    )),
                    Some(" rim flux/mean ".into()),
                ],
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
            match figure("profile") {
                Some(f) => draw_figure(frame, f, titles, area),
                None => empty_chart(frame, title, "no profile for this design".into(), area),
            }
        }
        ChartKind::Bulge => {
            let title = format!(
                " bulge/b vs Q/Q_c*, fold C = {:.4} ",
                ev.cutoff.critical_constant.value
            );
            match figure("branch") {
                Some(f) => draw_figure(frame, f, vec![Some(title)], area),
                None => empty_chart(frame, title, "no branch for this design".into(), area),
            }
        }
        ChartKind::Sweep => {
            let p = app
                .focused_field()
                .and_then(FieldId::param)
                .or(app.solve_for)
                .unwrap_or(Param::Gap);
            // The figure's units: the design's value's and its cutoff's.
            let xunit = units::display(p.kind(), ev.design.get(p), ENG).1;
            let qunit = units::display(Kind::Flux, ev.cutoff.critical_flux, ENG).1;
            let title = format!(" Q_c [{qunit}] vs {} [{xunit}] ", p.name());
            match figure("sweep") {
                Some(f) => draw_figure(frame, f, vec![Some(title)], area),
                None => empty_chart(frame, title, "no sweep for this design".into(), area),
            }
        }
        ChartKind::TimeFlux => {
            let Some(f) = figure("time-current") else {
                let note = softfuse_design::calc::time_current_curve(
                    &ev.design,
                    &ev.cutoff,
                    2,
                    softfuse_design::surrogate::Surrogates::embedded(),
                )
                .err()
                .unwrap_or_default();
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
            };
            let stale =
                matches!(app.transient, TransientState::Done(_)) && !app.transient_is_current();
            let trips = ev.cutoff.compressibility > 0.0
                && matches!(&app.transient, TransientState::Done(c)
                    if c.points.iter().any(|p| p.throttled.is_some()));
            let title = format!(
                " {} [{}, log] vs Q/Q_c{} ",
                if trips { "t_trip" } else { "t_choke" },
                time_unit(f),
                if stale {
                    " (F6 runs STALE: hidden)"
                } else {
                    ""
                }
            );
            draw_figure(frame, f, vec![Some(title)], area);
        }
        ChartKind::Law => {
            let Some(f) = figure("law") else {
                let title = " the fuse's law ".to_string();
                let why = app.law.as_ref().err().cloned().unwrap_or_default();
                return empty_chart(frame, title, why, area);
            };
            let title = format!(
                " law: p_in [{}] vs Q [{}] ",
                axis_unit(f, true),
                axis_unit(f, false)
            );
            // The law and the close-up of its loop (F9 writes the minimum gap too).
            let mut shown = f.clone();
            shown.panels.truncate(2);
            shown.weights.truncate(2);
            let close_up = match &app.law {
                Ok(l) if l.reset_flux.is_some() => " the loop ",
                _ => " near Q_c ",
            };
            draw_figure(
                frame,
                &shown,
                vec![Some(title), Some(close_up.to_string())],
                area,
            );
        }
        ChartKind::Pressure => {
            let Some(f) = figure("pressure") else {
                let why = match &app.simulation {
                    SimulationState::Failed(e) => format!("the supply's run: {e}"),
                    SimulationState::Done(_) => {
                        "the run is for an earlier design, flux or supply: F11 or Ctrl-O reruns".into()
                    }
                    _ => "F11 or Ctrl-O runs the operating flux with the supply field's pump or source".into(),
                };
                return empty_chart(frame, " p_in vs t ".into(), why, area);
            };
            let titles = vec![
                Some(format!(
                    " p_in [{}] vs t [{}, log] ",
                    axis_unit(f, true),
                    axis_unit(f, false)
                )),
                Some(" min gap vs t ".to_string()),
            ];
            draw_figure(frame, f, titles, area);
        }
    }
}

/// The unit of the first panel's y (or x) axis, whose label ends in `[unit]`.
fn axis_unit(f: &softfuse_plot::Figure, y: bool) -> String {
    match f.panels.first() {
        Some(softfuse_plot::Panel::Chart(c)) => {
            let label = if y { &c.y.label } else { &c.x.label };
            label
                .rsplit_once('[')
                .and_then(|(_, u)| u.split_once(']'))
                .map(|(u, _)| u.to_string())
                .unwrap_or_default()
        }
        _ => String::new(),
    }
}

/// The time unit of the time-current figure's axis (its label ends in `(unit)`).
fn time_unit(f: &softfuse_plot::Figure) -> String {
    match f.panels.first() {
        Some(softfuse_plot::Panel::Chart(c)) => {
            c.y.label
                .rsplit_once('(')
                .map(|(_, u)| u.trim_end_matches(')').to_string())
                .unwrap_or_else(|| "s".into())
        }
        _ => "s".into(),
    }
}

const TIME_FLUX_TITLE: &str = " time to choke vs Q/Q_c ";
