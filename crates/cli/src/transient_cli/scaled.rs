//! Time runs of the scaled slab as text and CSV: every number dimensionless, times in
//! `t* = 12 mu d^3/(G b^3)`.

use super::{INCONCLUSIVE, closure_note, samples_csv, steps_line};
use softfuse_app::time::scaled::ScaledCurveWithErrors;
use softfuse_design::units;
use softfuse_solver::transient::{
    CHOKE_THRESHOLD, CharacteristicPoint, ClosureResolution, Outcome, Sample, Supply, TransientRun,
};
use std::fmt::Write as _;

fn outcome_text(o: &Outcome) -> String {
    match o {
        Outcome::Steady { time } => format!(
            "reached a steady state at t = {} t*",
            units::significant(*time, 7)
        ),
        Outcome::Choked { time, threshold } => {
            format!(
                "CHOKED: minimum gap {threshold} b at t_choke = {} t*",
                units::significant(*time, 7)
            )
        }
        Outcome::EndTime { time } => format!(
            "still evolving at the end time t = {} t*",
            units::significant(*time, 7)
        ),
    }
}

pub fn csv(run: &TransientRun) -> String {
    samples_csv(
        &Sample::COLUMNS.join(","),
        run.samples.iter().map(Sample::columns),
    )
}

pub fn text(
    run: &TransientRun,
    critical_flux: Option<f64>,
    mesh: &str,
    inconclusive: bool,
) -> String {
    let mut s = String::new();
    let what = match run.supply {
        Supply::Flux(f) => match critical_flux {
            Some(c) => format!(
                "constant flux F = {f:.6} (Q/Q_c = {:.4}, F_c = {c:.6})",
                f / c
            ),
            None => format!("constant flux F = {f:.6}"),
        },
        Supply::PressureDrop { drop, .. } => format!(
            "constant pressure drop {drop:.6} G b/d from r_in = {:.4} d to the rim",
            run.inlet_radius.unwrap_or(f64::NAN)
        ),
        Supply::Source {
            pressure,
            resistance,
            ..
        } => format!(
            "a source of {pressure:.6} G b/d behind a resistance {resistance:.6} (G b/d per F) at r_in = {:.4} d",
            run.inlet_radius.unwrap_or(f64::NAN)
        ),
        Supply::Pump {
            flux, compliance, ..
        } => format!(
            "a pump of F = {flux:.6} into a compliance {compliance:.6} (F t* per G b/d) at r_in = {:.4} d",
            run.inlet_radius.unwrap_or(f64::NAN)
        ),
    };
    let _ = writeln!(
        s,
        "time evolution from the undeformed cell, {what}, mesh {mesh}"
    );
    let _ = writeln!(s, "{}", outcome_text(&run.outcome));
    if inconclusive {
        let _ = writeln!(s, "{INCONCLUSIVE}");
    }
    if let Some(note) = closure_note(ClosureResolution::of_run(run).as_ref()) {
        let _ = writeln!(s, "{note}");
    }
    let _ = writeln!(
        s,
        "{}",
        steps_line(
            run.steps,
            run.rejected_steps,
            run.newton_iterations,
            run.seconds,
            run.stagnant_steps
        )
    );
    let _ = writeln!(
        s,
        "{:>13} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "t [t*]", "w(0) [b]", "min gap", "r_f [d]", "flux in", "outflux"
    );
    let n = run.samples.len();
    let every = n.div_ceil(30).max(1);
    for (k, p) in run.samples.iter().enumerate() {
        if k % every != 0 && k + 1 != n {
            continue;
        }
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.5}"));
        let _ = writeln!(
            s,
            "{:>13} {:>11} {:>11.6} {:>11} {:>11.6} {:>11.6}",
            units::significant(p.time, 6),
            opt(p.central_deflection),
            p.min_gap,
            opt(p.front),
            p.flux_in,
            p.outflux
        );
    }
    s
}

pub fn characteristic_text(
    points: &[CharacteristicPoint],
    aspect: &str,
    mesh: &str,
    gap: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "time-flux characteristic, A = {aspect}, mesh {mesh}: time to choke (minimum gap {gap} b) in units of t* = 12 mu d^3/(G b^3)"
    );
    let _ = writeln!(
        s,
        "{:>8} {:>14} {:>7} {:>9}",
        "Q/Q_c", "t_choke [t*]", "steps", "time (s)"
    );
    for p in points {
        let _ = writeln!(
            s,
            "{:>8.4} {:>14} {:>7} {:>9.3}",
            p.flux_ratio,
            units::significant(p.choke_time, 7),
            p.steps,
            p.seconds
        );
    }
    s
}

pub fn characteristic_csv(points: &[CharacteristicPoint]) -> String {
    let mut s = String::from("flux_ratio,choke_time,steps,seconds\n");
    for p in points {
        let _ = writeln!(
            s,
            "{},{:.10e},{},{:.4}",
            p.flux_ratio, p.choke_time, p.steps, p.seconds
        );
    }
    s
}

/// The time-flux curve with error bars as CSV or text.
pub fn error_bars_text(c: &ScaledCurveWithErrors, csv: bool) -> String {
    let (points, mesh, reference) = (&c.points, &c.mesh, &c.reference_mesh);
    if csv {
        let mut s = String::from(
            "flux_ratio,choke_time,error,time_error,mesh_error,threshold_error,time_at_gap_1e2,time_at_zero_gap,steps,seconds\n",
        );
        for e in points {
            let _ = writeln!(
                s,
                "{},{:.10e},{:.3e},{:.3e},{:.3e},{:.3e},{:.10e},{:.10e},{},{:.4}",
                e.flux_ratio,
                e.choke_time,
                e.error,
                e.time_error,
                e.mesh_error,
                e.threshold_error,
                e.time_at_gap_1e2,
                e.time_at_zero_gap,
                e.steps,
                e.seconds
            );
        }
        return s;
    }
    {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "time-flux characteristic with error bars, A = {}, meshes {mesh} and {reference}: time to choke (minimum gap {CHOKE_THRESHOLD} b) in units of t* = 12 mu d^3/(G b^3); bar = time step + mesh + threshold",
            c.aspect_text
        );
        let _ = writeln!(
            s,
            "{:>8} {:>14} {:>9} {:>9} {:>9} {:>9} {:>7} {:>9}",
            "Q/Q_c", "t_choke [t*]", "± bar", "time", "mesh", "thresh.", "steps", "time (s)"
        );
        for e in points {
            let _ = writeln!(
                s,
                "{:>8.4} {:>14} {:>9.2e} {:>9.1e} {:>9.1e} {:>9.1e} {:>7} {:>9.3}",
                e.flux_ratio,
                units::significant(e.choke_time, 7),
                e.error,
                e.time_error,
                e.mesh_error,
                e.threshold_error,
                e.steps,
                e.seconds
            );
        }
        s
    }
}
