//! `softfuse simulate` and `softfuse characteristic` rendered: the runs of a design in its
//! units (`design`), of the scaled slab (`scaled`) and of the channel fuse
//! (`channel_time_cli`) as text or CSV, and what they print alike. softfuse-app runs
//! them; no physics.

mod design;
mod scaled;

use crate::Failure;
use crate::args::{CharacteristicRequest, SimulateRequest};
use softfuse_solver::transient::{CLOSURE_STAGE_GAP, ClosureResolution, Sample};
use std::fmt::Write as _;

/// `softfuse simulate`.
pub fn simulate(args: SimulateRequest) -> Result<(), Failure> {
    use softfuse_app::time::SimulateOutput;
    let (json, csv) = (args.cell.design.json, args.cell.run.csv);
    let out = crate::with_run("simulate", json || csv, |run| {
        softfuse_app::time::simulate(&args, run)
    })?;
    if json && !csv {
        crate::report::print_json(&out)?;
        return Ok(());
    }
    let sys = args.cell.design.units.system();
    print!(
        "{}",
        match &out {
            SimulateOutput::Scaled(r) if csv => scaled::csv(&r.run),
            SimulateOutput::Scaled(r) => scaled::text(&r.run, r.critical, &r.mesh, r.inconclusive),
            SimulateOutput::Design(r) if csv => design::design_csv(&r.run),
            SimulateOutput::Design(r) => design::design_text(&r.run, sys),
            SimulateOutput::Channel(c) if csv => crate::channel_time_cli::simulate_csv(c),
            SimulateOutput::Channel(c) => crate::channel_time_cli::simulate_text(c, sys),
        }
    );
    Ok(())
}

/// `softfuse characteristic`.
pub fn characteristic(args: CharacteristicRequest) -> Result<(), Failure> {
    use softfuse_app::time::CharacteristicOutput;
    let (json, csv) = (args.cell.design.json, args.cell.run.csv);
    let out = crate::with_run("characteristic", json || csv, |run| {
        softfuse_app::time::characteristic(&args, run)
    })?;
    if json && !csv {
        crate::report::print_json(&out)?;
        return Ok(());
    }
    let sys = args.cell.design.units.system();
    print!(
        "{}",
        match &out {
            CharacteristicOutput::Scaled(c) if csv => scaled::characteristic_csv(&c.points),
            CharacteristicOutput::Scaled(c) => {
                scaled::characteristic_text(&c.points, &c.aspect_text, &c.mesh, c.min_gap_threshold)
            }
            CharacteristicOutput::ScaledWithErrors(c) => scaled::error_bars_text(c, csv),
            CharacteristicOutput::Design(c) if csv => design::curve_csv(&c.curve.points),
            CharacteristicOutput::Design(c) => design::curve_text(&c.curve, sys),
        }
    );
    Ok(())
}

/// The ten sample columns of both time-run CSVs (scaled or SI) under `header`: ten
/// significant figures, the rim distance and the gap volume change (differences of
/// nearly equal numbers) seven; an absent value is an empty field.
fn samples_csv(
    header: &str,
    rows: impl Iterator<Item = [Option<f64>; Sample::COLUMNS.len()]>,
) -> String {
    let mut s = format!("{header}\n");
    for row in rows {
        let fields: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(k, v)| match (k, v) {
                (_, None) => String::new(),
                (3 | 9, Some(x)) => format!("{x:.6e}"),
                (_, Some(x)) => format!("{x:.10e}"),
            })
            .collect();
        let _ = writeln!(s, "{}", fields.join(","));
    }
    s
}

/// What a "steady" end above the fold of an incompressible slab means.
const INCONCLUSIVE: &str = "INCONCLUSIVE: above the fold no steady state exists; the deflection all but stopped in the slow passage past it (take Q/Q_c further from 1, or a longer end time)";

/// The line saying a choke's closure was under-resolved by the mesh (none if it was not).
fn closure_note(closure: Option<&ClosureResolution>) -> Option<String> {
    let c = closure.filter(|c| c.under_resolved())?;
    Some(format!(
        "note: the closure is under-resolved by the mesh: below {CLOSURE_STAGE_GAP} b the minimum gap rose at {} steps (by up to {:.0} %) as the neck crossed the nodes; t_choke converges on nested meshes (`characteristic --error-bar` or `verify --transient` give its error bar; `--mesh closure`, denser in the rim corner where the neck forms, gives one run within 2e-4 of converged at A = 8.57 and in 2D)",
        c.rises,
        100.0 * c.largest_rise
    ))
}

/// The cost of a run in one line.
fn steps_line(
    steps: usize,
    rejected: usize,
    newton: usize,
    seconds: f64,
    stagnant: usize,
) -> String {
    let mut s = format!(
        "{steps} steps ({rejected} rejected), {newton} Newton iterations, {seconds:.3} s wall"
    );
    if stagnant > 0 {
        let _ = write!(
            s,
            "; {stagnant} steps accepted with Newton stagnating at roundoff within 1000x its tolerance"
        );
    }
    s
}
