//! The results panel: Q_c and its band, the operating point, the tolerance band, the
//! verification and the time run (with their stale marks), the warnings and the job gauge.

use super::*;

pub(super) fn draw_results(frame: &mut Frame, app: &App, area: Rect) {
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
                Span::raw(format!(
                    " ± {}",
                    units::sci(ev.cutoff.critical_flux_error * scale, 1)
                )),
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
                // An off-centre design's gap is the background solve's once it is in (the
                // surrogate's is the centred cell's).
                let solved = match &app.profile {
                    ProfileState::RimReady(r) => Some(r),
                    _ => None,
                };
                let state = match (o.min_gap, &o.choke_time) {
                    (Some(_), _) if solved.is_some() => solved.map_or(String::new(), |r| {
                        format!(
                            "min gap {} at {:.0}° (off-centre solve, {} mesh)",
                            fmt(Kind::Length, r.min_gap * ev.design.gap),
                            r.bulge_angle_deg,
                            r.mesh
                        )
                    }),
                    (Some(g), _) if ev.design.inlet_offset > 0.0 => {
                        format!("min gap {} (the centred cell's)", fmt(Kind::Length, g))
                    }
                    (Some(g), _) => format!("min gap {}", fmt(Kind::Length, g)),
                    (None, Some(t)) => format!(
                        "CHOKES in {} ± {} (surrogate)",
                        fmt(Kind::Time, t.seconds),
                        fmt(Kind::Time, t.error_seconds)
                    ),
                    (None, None) => "CHOKES".to_string(),
                };
                lines.push(Line::raw(format!(
                    "at Q = {}: Q/Q_c = {:.3}, {state}",
                    fmt(Kind::Flux, o.flux),
                    o.flux_ratio
                )));
            }
            if let Some(b) = &ev.band {
                lines.push(Line::raw(format!(
                    "tol: Q_c {}",
                    units::format_range(Kind::Flux, b.critical_flux_min, b.critical_flux_max, ENG)
                )));
                // Every tolerance that went into the band, material ranges included.
                for t in &ev
                    .report
                    .tolerance
                    .iter()
                    .flat_map(|r| &r.tolerances)
                    .collect::<Vec<_>>()
                {
                    lines.push(Line::raw(format!(
                        "  {} {} ({})",
                        t.parameter.name(),
                        units::format_range(t.parameter.kind(), t.low, t.high, ENG),
                        t.source
                    )));
                }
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
                        lines.push(Line::raw(format!(
                            "{}{} Q_c{} chokes after {} ({} t*){stale}",
                            if p.operating {
                                format!("at the operating flux {} (", fmt(Kind::Flux, p.flux))
                            } else {
                                "at ".to_string()
                            },
                            units::significant(p.flux_ratio, 3),
                            if p.operating { ")" } else { "" },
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
            for w in &r.warnings {
                lines.push(Line::styled(
                    format!("! {}", w.message),
                    Style::default().fg(Color::Yellow),
                ));
            }
        }
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }), text_area);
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
