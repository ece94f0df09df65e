//! `softfuse simulate` of the channel fuse rendered: the runs as text in the design's
//! units (or scaled) and the quoted run's steps as CSV. softfuse-app runs it; no physics.

use crate::design_cli::f;
use softfuse_app::channel::time::{ChannelSimulateOutput, Scales, pressure, time};
use softfuse_design::units::{Kind, UnitSystem};
use softfuse_solver::channel::{
    ChannelGeometry, ChannelRunOutcome, ChannelSample, ChannelTimeStudy,
};
use std::fmt::Write as _;

/// The channel's runs as text.
pub(crate) fn simulate_text(out: &ChannelSimulateOutput, sys: UnitSystem) -> String {
    text(
        &out.study,
        out.channel,
        out.scales,
        sys,
        out.choke_gap,
        &out.verdict_text,
    )
}

/// The quoted run's steps as CSV.
pub(crate) fn simulate_csv(out: &ChannelSimulateOutput) -> String {
    csv(&out.study, out.scales)
}

fn text(
    study: &ChannelTimeStudy,
    g: ChannelGeometry,
    scales: Option<Scales>,
    sys: UnitSystem,
    choke_gap: f64,
    verdict: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "channel fuse L/d = {:.4}, W/d = {:.4}, {} side walls: a constant flux from rest (choked at a minimum gap of {choke_gap} b)",
        g.length,
        g.width,
        g.side_walls.label()
    );
    for r in &study.runs {
        let flux = match (r.fold, scales) {
            (Some(c), _) => format!(
                "Lambda = {:.6} ({:.4} x the mesh's fold {c:.7})",
                r.flux,
                r.flux / c
            ),
            (None, Some(sc)) => format!(
                "Lambda = {:.6} ({})",
                r.flux,
                f(Kind::Flux, r.flux * sc.flux, sys)
            ),
            (None, None) => format!("Lambda = {:.6}", r.flux),
        };
        let what = match r.run.outcome {
            ChannelRunOutcome::Choked { time: t, .. } => {
                format!("chokes at t = {}", time(t, scales, sys))
            }
            ChannelRunOutcome::Steady { time: t } => {
                format!("steady from t = {}", time(t, scales, sys))
            }
            ChannelRunOutcome::Stalled {
                time: t,
                flux_mismatch,
            } => format!(
                "stalled at t = {} without a steady state (the steady flux at its inlet pressure differs by {flux_mismatch:.1e})",
                time(t, scales, sys)
            ),
            ChannelRunOutcome::EndTime { time: t } => {
                format!(
                    "neither choked nor settled by the end time {}",
                    time(t, scales, sys)
                )
            }
        };
        let _ = writeln!(
            s,
            "  mesh {:<8} tolerance {:.0e}: {flux}: {what}",
            r.mesh, r.tolerance
        );
        if let Some(last) = r.run.samples.last() {
            let _ = writeln!(
                s,
                "    last state: minimum gap {:.4} b at x = {:.4}, y = {:.4} (from the centre plane; {:.4} d from the side wall), inlet pressure {}; {} steps, {:.1} s",
                last.min_gap,
                last.min_gap_x,
                last.min_gap_y,
                g.half_width() - last.min_gap_y,
                pressure(last.inlet_pressure, scales, sys),
                r.run.steps,
                r.run.seconds
            );
        }
    }
    let _ = writeln!(s, "{verdict}");
    s
}

/// The quoted run's steps: time, minimum gap, where, the side wall's gap, the inlet
/// pressure, the rate and the step (scaled, or SI with a design).
fn csv(study: &ChannelTimeStudy, scales: Option<Scales>) -> String {
    let (ts, ps) = scales.map_or((1.0, 1.0), |s| (s.time, s.pressure));
    let header = if scales.is_some() {
        "time_s,min_gap_over_b,min_gap_x_over_d,min_gap_y_over_d,wall_gap_over_b,inlet_pressure_pa,rate_per_s,step_s"
    } else {
        "time,min_gap,min_gap_x,min_gap_y,wall_gap,inlet_pressure,rate,step"
    };
    let mut s = format!("{header}\n");
    let quoted = study.runs.last().map_or(&[][..], |r| &r.run.samples[..]);
    for c in quoted {
        let ChannelSample {
            time,
            min_gap,
            min_gap_x,
            min_gap_y,
            wall_gap,
            inlet_pressure,
            rate,
            step_size,
            ..
        } = *c;
        let _ = writeln!(
            s,
            "{:.10e},{min_gap:.10e},{min_gap_x:.6e},{min_gap_y:.6e},{wall_gap:.10e},{:.10e},{:.6e},{:.6e}",
            time * ts,
            inlet_pressure * ps,
            rate / ts,
            step_size * ts
        );
    }
    s
}
