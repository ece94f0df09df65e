//! The results panel: the design report's summary (softfuse-design's report view: Q_c
//! and its band, the operating point, the tolerance band, the warnings), the verification
//! and the time run (with their stale marks) and the job gauge.

use super::*;
use softfuse_design::report_view::{self, Part, SummaryLine, Tone};

/// A summary line as styled spans: its headline value bold (the cutoff green, the solved
/// input cyan), a warning yellow.
fn summary_spans(line: &SummaryLine) -> Line<'static> {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    Line::from(
        line.pieces
            .iter()
            .map(|(text, tone)| match tone {
                Tone::Key => Span::styled(
                    text.clone(),
                    bold.fg(if line.part == Part::Sizing {
                        Color::Cyan
                    } else {
                        Color::Green
                    }),
                ),
                Tone::Warning => Span::styled(text.clone(), Style::default().fg(Color::Yellow)),
                Tone::Bad => Span::styled(text.clone(), Style::default().fg(Color::Red)),
                Tone::Good => Span::styled(text.clone(), Style::default().fg(Color::Green)),
                Tone::Plain => Span::raw(text.clone()),
            })
            .collect::<Vec<_>>(),
    )
}

/// The trip check as one line: the full solves' throttled state and reset, and whether
/// the surrogate agrees.
fn trip_line(t: &softfuse_design::trip::TripCheck, current: bool) -> Line<'static> {
    let verdict = match t.agrees {
        Some(true) => " ✓ the surrogate agrees",
        Some(false) => " ✗ the surrogate DISAGREES",
        None => "",
    };
    let colour = match t.agrees {
        Some(false) => Color::Red,
        _ => Color::Green,
    };
    Line::styled(
        format!(
            "trip solved at {} Q_c ({}, ± its difference to {}; `softfuse verify` solves a mesh finer): min gap {} ± {}, inlet pressure {} ± {}, Q_r/Q_c = {}{verdict}{}",
            units::significant(t.flux_ratio, 4),
            t.reference_mesh,
            t.mesh,
            fmt(Kind::Length, t.min_gap),
            fmt(Kind::Length, t.min_gap_error),
            fmt(Kind::Pressure, t.inlet_pressure),
            fmt(Kind::Pressure, t.inlet_pressure_error),
            units::significant(t.reset_ratio, 6),
            if current {
                ""
            } else {
                " — STALE: for an earlier design or flux (F5 reruns)"
            }
        ),
        Style::default().fg(if current { colour } else { Color::Yellow }),
    )
}

pub(super) fn draw_results(frame: &mut Frame, app: &App, area: Rect) {
    let block = Block::bordered().title(" Results ");
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [text_area, gauge_area] =
        Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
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
            // The report's summary (softfuse-design's report view), an off-centre
            // design's operating point from its solve once it is in (the surrogate's is
            // the centred cell's); the warnings come after the full solvers' lines.
            // A modulus or viscosity given by name, composition or Young's modulus: the
            // value it stands for.
            let resolved: Vec<String> = [
                ("G", Kind::Pressure, &r.inputs.modulus),
                ("mu", Kind::Viscosity, &r.inputs.viscosity),
            ]
            .into_iter()
            .filter(|(.., i)| {
                matches!(
                    i.source,
                    softfuse_design::query::Source::Material
                        | softfuse_design::query::Source::YoungsModulus
                )
            })
            .map(|(symbol, kind, i)| {
                let what = match (i.material, i.source) {
                    (Some(m), _) => m.to_string(),
                    (None, softfuse_design::query::Source::YoungsModulus) => {
                        "from Young's modulus".to_string()
                    }
                    _ => "by composition and temperature".to_string(),
                };
                format!("{symbol} = {} ({what})", fmt(kind, i.value))
            })
            .collect();
            let summary = report_view::summary(r, ENG);
            let solved = match &app.profile {
                ProfileState::RimReady(rim) => Some(rim),
                _ => None,
            };
            for line in summary.iter().filter(|l| l.part != Part::Warning) {
                match (line.part, solved, &ev.operating) {
                    (Part::Operating, Some(rim), Some(o)) if o.min_gap.is_some() => {
                        lines.push(Line::raw(format!(
                            "at Q = {}: Q/Q_c = {:.3}, min gap {} at {:.0}° (off-centre solve, {} mesh)",
                            fmt(Kind::Flux, o.flux),
                            o.flux_ratio,
                            fmt(Kind::Length, rim.min_gap * ev.design.gap),
                            rim.bulge_angle_deg,
                            rim.mesh
                        )));
                    }
                    _ => lines.push(summary_spans(line)),
                }
            }
            if !resolved.is_empty() {
                lines.push(Line::raw(format!("taken as {}", resolved.join(", "))));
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
            match &app.trip {
                TripState::Done(t) => lines.push(trip_line(t, app.trip_is_current())),
                TripState::Failed(e) => lines.push(Line::styled(
                    format!("the trip check: {e}"),
                    Style::default().fg(Color::Yellow),
                )),
                _ => {}
            }
            match &app.transient {
                TransientState::Done(c) => {
                    let stale = if app.transient_is_current() {
                        ""
                    } else {
                        " — STALE: for an earlier design (F6 reruns)"
                    };
                    let shown = c
                        .points
                        .iter()
                        .find(|p| p.operating)
                        .or_else(|| c.points.first());
                    if let Some(p) = shown {
                        let throttled = p.throttled.map_or(String::new(), |t| {
                            format!(
                                " to a throttled state: min gap {}, inlet pressure {}",
                                fmt(Kind::Length, t.min_gap),
                                fmt(Kind::Pressure, t.inlet_pressure)
                            )
                        });
                        lines.push(Line::raw(format!(
                            "{}{} Q_c{} {} after {} ({} t*){throttled}{stale}",
                            if p.operating {
                                format!("at the operating flux {} (", fmt(Kind::Flux, p.flux))
                            } else {
                                "at ".to_string()
                            },
                            units::significant(p.flux_ratio, 3),
                            if p.operating { ")" } else { "" },
                            p.verb(),
                            units::format_digits(Kind::Time, p.choke_time, ENG, 4),
                            units::significant(p.choke_time_scaled, 4),
                        )));
                    }
                    if let Some(q) = c.operating_below_cutoff {
                        lines.push(Line::raw(format!(
                            "the operating flux {} is below the solver's Q_c {}: it does not choke{stale}",
                            fmt(Kind::Flux, q),
                            fmt(Kind::Flux, c.critical_flux)
                        )));
                    }
                }
                TransientState::Failed(e) => {
                    lines.push(Line::styled(
                        format!("time run: {e}"),
                        Style::default().fg(Color::Yellow),
                    ));
                }
                _ => {}
            }
            match &app.simulation {
                SimulationState::Done(run) => lines.push(Line::raw(format!(
                    "{}{}",
                    crate::app::simulation_summary(run),
                    if app.simulation_is_current() {
                        ""
                    } else {
                        " — STALE: for an earlier design, flux or supply (F11 reruns)"
                    }
                ))),
                SimulationState::Failed(e) => lines.push(Line::styled(
                    format!("the supply's run: {e}"),
                    Style::default().fg(Color::Yellow),
                )),
                _ => {}
            }
            for line in summary.iter().filter(|l| l.part == Part::Warning) {
                lines.push(summary_spans(line));
            }
        }
    }
    // Lines cut at the panel's foot are said to be there (F3 shows every warning whole).
    let width = usize::from(text_area.width.max(1));
    let rows: usize = lines.iter().map(|l| l.width().max(1).div_ceil(width)).sum();
    let cut = rows > usize::from(text_area.height);
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }), text_area);
    if cut && text_area.height > 0 {
        let mark = " ▼ more: F3 ";
        let w = u16::try_from(mark.chars().count())
            .unwrap_or(0)
            .min(text_area.width);
        let at = Rect {
            x: text_area.x + text_area.width - w,
            y: text_area.y + text_area.height - 1,
            width: w,
            height: 1,
        };
        frame.render_widget(Clear, at);
        frame.render_widget(
            Paragraph::new(mark).style(Style::default().fg(Color::Black).bg(Color::Yellow)),
            at,
        );
    }
    if let TransientState::Running {
        index,
        runs,
        flux_ratio,
        time,
        min_gap,
        ..
    } = &app.transient
    {
        // Each run goes from the undeformed gap (1) to the choke threshold (1e-3 b).
        let within = ((1.0 - min_gap) / (1.0 - 1e-3)).clamp(0.0, 1.0);
        let progress = ((*index as f64 + within) / (*runs).max(1) as f64).clamp(0.0, 1.0);
        frame.render_widget(
            Gauge::default()
                .gauge_style(Style::default().fg(Color::Magenta).bg(Color::DarkGray))
                .ratio(progress)
                .label(format!(
                    "time run {}/{runs} at {} Q_c: t = {}, min gap {min_gap:.3} b (F8 cancels)",
                    index + 1,
                    units::significant(*flux_ratio, 3),
                    units::format_digits(Kind::Time, *time, ENG, 3)
                )),
            gauge_area,
        );
        return;
    }
    if let SimulationState::Running { samples, .. } = &app.simulation {
        let (t, p, g) = samples.last().copied().unwrap_or((0.0, 0.0, f64::NAN));
        frame.render_widget(
            Paragraph::new(format!(
                "the supply's run: t = {}, p_in {}, min gap {} (F8 cancels)",
                units::format_digits(Kind::Time, t, ENG, 3),
                fmt(Kind::Pressure, p),
                if g.is_nan() {
                    "-".into()
                } else {
                    fmt(Kind::Length, g)
                }
            ))
            .style(Style::default().fg(Color::Magenta)),
            gauge_area,
        );
        return;
    }
    if let TripState::Running { stage } = &app.trip {
        frame.render_widget(
            Gauge::default()
                .gauge_style(Style::default().fg(Color::Cyan).bg(Color::DarkGray))
                .ratio((*stage as f64 - 1.0).clamp(0.0, 1.0) / 2.0)
                .label(format!(
                    "the trip at the operating flux: mesh {stage}/2 (F8 cancels)"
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
        _ => {
            let warnings = app
                .evaluation
                .as_ref()
                .map_or(0, |ev| ev.report.warnings.len());
            let hint = if warnings > 0 {
                format!("F5 verify  F6 t_choke  F3 warnings ({warnings})")
            } else {
                "F5 verify  F6 t_choke  F3 notes".to_string()
            };
            frame.render_widget(
                Paragraph::new(hint).style(Style::default().fg(Color::DarkGray)),
                gauge_area,
            )
        }
    }
}
