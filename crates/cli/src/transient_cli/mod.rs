//! `softfuse simulate` and `softfuse characteristic`: the time-dependent runs, of a
//! design in its units (`design`, through softfuse-design's `timerun`) or of the scaled
//! slab (`scaled`, `--aspect`), and their presentation (text, CSV, JSON). This module
//! owns the arguments' split into the two modes and what both print alike. No physics.

mod design;
mod scaled;

use crate::Failure;
use crate::args::{CharacteristicArgs, RunArgs, SimulateArgs, SlabInputs, TimeCellArgs};
use design::{characteristic_design, simulate_design};
use scaled::{characteristic_scaled, simulate_scaled};
use softfuse_design::calc::Design;
use softfuse_solver::transient::{CLOSURE_STAGE_GAP, ClosureResolution};
use std::fmt::Write as _;

impl RunArgs {
    /// The solver's settings of `--choke-gap` and `--tolerance` (the rest default).
    fn settings(&self) -> softfuse_solver::transient::TransientSettings {
        softfuse_solver::transient::TransientSettings {
            choke_gap: self.choke_gap,
            tolerance: self.tolerance,
            ..Default::default()
        }
    }

    /// A design run's limits: `--choke-gap`, `--tolerance` and `end_time` (s).
    fn limits(&self, end_time: Option<f64>) -> softfuse_design::timerun::TimeLimits {
        softfuse_design::timerun::TimeLimits {
            end_time,
            choke_gap: self.choke_gap,
            tolerance: self.tolerance,
        }
    }
}

impl TimeCellArgs {
    /// The scaled slab of `--aspect`, or `None` for a design.
    fn scaled(&self) -> Result<Option<SlabInputs>, Failure> {
        let Some(aspect) = &self.aspect else {
            return Ok(None);
        };
        let poisson = match self.design.poisson.as_deref() {
            None => None,
            Some(text) => Some(text.trim().parse::<f64>().map_err(|_| {
                Failure::Input(format!(
                    "invalid poisson = `{}`: expected a number in [0.4516, 0.5]",
                    softfuse_solver::error::sanitised(text)
                ))
            })?),
        };
        Ok(Some(SlabInputs {
            aspect: Some(aspect.clone()),
            mesh: self.mesh.clone(),
            far_field: self.far_field,
            compressibility: self.compressibility,
            poisson,
        }))
    }

    /// The design of the design flags; the flags a time run has no use for are refused.
    fn design(&self) -> Result<Design, Failure> {
        for (given, name) in [
            (!self.design.tol.is_empty(), "tol"),
            (self.design.density.is_some(), "density"),
        ] {
            if given {
                return Err(Failure::Input(format!(
                    "--{name}: not used by the time runs (simulate, characteristic); qc and size take it"
                )));
            }
        }
        if self.design.inlet_offset.is_some() {
            return Err(Failure::Input(
                "--inlet-offset: the time runs (simulate, characteristic) are of the centred cell; qc, size and verify take it".into(),
            ));
        }
        let surrogate = softfuse_design::surrogate::Surrogates::embedded();
        Ok(softfuse_design::evaluate(&self.design.query(None)?, surrogate)?.design)
    }

    fn mesh_spec(&self) -> Result<softfuse_solver::MeshSpec, Failure> {
        Ok(softfuse_solver::MeshSpec::parse(
            self.mesh.as_deref().unwrap_or("default").trim(),
        )?)
    }

    fn quiet(&self) -> bool {
        self.design.json || self.run.csv
    }
}

/// `softfuse simulate`.
pub fn simulate(args: SimulateArgs) -> Result<(), Failure> {
    if crate::channel_time_cli::selected(&args) {
        return crate::channel_time_cli::simulate(&args);
    }
    if args.error_bar {
        return Err(Failure::Input(
            "--error-bar: the channel fuse's runs take it; the radial cell's time to choke with its error bar is `characteristic --error-bar`".into(),
        ));
    }
    if args.plot.is_some() {
        return Err(Failure::Input(
            "--plot: the channel fuse's runs take it; the radial cell's figures are `softfuse plot profile|branch|time-current`".into(),
        ));
    }
    match args.cell.scaled()? {
        Some(slab) => simulate_scaled(&args, &slab),
        None => simulate_design(&args),
    }
}

/// `softfuse characteristic`.
pub fn characteristic(args: CharacteristicArgs) -> Result<(), Failure> {
    match args.cell.scaled()? {
        Some(slab) => characteristic_scaled(&args, &slab),
        None => characteristic_design(&args),
    }
}

/// The ten sample columns of both time-run CSVs (scaled or SI) under `header`: ten
/// significant figures, the rim distance and the gap volume change (differences of
/// nearly equal numbers) seven; an absent value is an empty field.
fn samples_csv(header: &str, rows: impl Iterator<Item = [Option<f64>; 10]>) -> String {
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
