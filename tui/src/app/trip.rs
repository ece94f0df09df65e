//! What the app holds of a design's trip and of the circuit behind it: the trip check
//! F5 adds for a design whose operating flux throttles (its messages polled in `jobs`),
//! and the time run at the operating flux with the supply field's pump or source
//! (Ctrl-O): starting it, taking in its samples and whether it is current.

use super::*;
use softfuse_app::time::supply::parse_supply;
use softfuse_design::timerun::Outcome;

/// The trip check's state (after a verification of a design whose operating flux
/// throttles).
#[derive(Debug)]
pub enum TripState {
    Idle,
    /// Solving on mesh `stage` of 2.
    Running {
        stage: usize,
    },
    Done(Box<TripCheck>),
    Failed(String),
}

/// The supply's time run.
#[derive(Debug)]
pub enum SimulationState {
    Idle,
    Running {
        job: SimulationJob,
        /// The samples so far: time (s), inlet pressure (Pa), minimum gap (m).
        samples: Vec<(f64, f64, f64)>,
    },
    Done(Box<TimeRun>),
    Failed(String),
}

impl App {
    /// Whether the shown trip check belongs to the current design and operating flux.
    pub fn trip_is_current(&self) -> bool {
        matches!(&self.evaluation, Ok(ev)
            if self.trip_for.is_some()
                && self.trip_for == ev.operating.as_ref().map(|o| (ev.design, o.flux)))
    }

    /// The supply field parsed for the current design (its operating flux and port), or
    /// why it cannot be.
    pub(super) fn supply(&self) -> Option<Result<softfuse_app::time::supply::SupplySpec, String>> {
        let ev = self.evaluation.as_ref().ok()?;
        let text = self.inputs[FieldId::Supply.index()].text.as_str();
        let port = ev
            .operating
            .as_ref()
            .map_or(query::DEFAULT_INLET_RADIUS, |o| o.inlet_radius);
        Some(
            parse_supply(text, ev.operating.as_ref().map(|o| o.flux), port)
                .map_err(|e| e.to_string()),
        )
    }

    /// Whether the shown supply run belongs to the current design, flux and supply.
    pub fn simulation_is_current(&self) -> bool {
        matches!(&self.evaluation, Ok(ev)
        if self.simulation_for == Some((
            ev.design,
            ev.operating.as_ref().map(|o| o.flux),
            self.inputs[FieldId::Supply.index()].text.clone(),
        )))
    }

    pub(super) fn start_simulation(&mut self) {
        if matches!(self.simulation, SimulationState::Running { .. }) {
            self.notice = Some(Notice::Info(
                "the supply's run is already running (F8 cancels)".into(),
            ));
            return;
        }
        let Some((design, _)) = self.solvable("cannot run") else {
            return;
        };
        if design.inlet_offset > 0.0 {
            self.notice = Some(Notice::Error(
                "the supply's run is the centred cell's (`softfuse simulate` takes an off-centre inlet)".into(),
            ));
            return;
        }
        let spec = match self.supply() {
            Some(Ok(s)) => s,
            Some(Err(e)) => {
                self.notice = Some(Notice::Error(e));
                return;
            }
            None => return,
        };
        let operating = self
            .evaluation
            .as_ref()
            .ok()
            .and_then(|ev| ev.operating.as_ref().map(|o| o.flux));
        self.simulation_for = Some((
            design,
            operating,
            self.inputs[FieldId::Supply.index()].text.clone(),
        ));
        self.simulation = SimulationState::Running {
            job: SimulationJob::spawn(design, self.transient_mesh, spec.drive, spec.start_flux),
            samples: Vec::new(),
        };
        self.chart = ChartKind::Pressure;
        self.notice = Some(Notice::Info(
            "the supply's run: inlet pressure and minimum gap against time...".into(),
        ));
    }

    pub(super) fn poll_simulation(&mut self) {
        let mut finished = None;
        if let SimulationState::Running { job, samples } = &mut self.simulation {
            while let Some(m) = job.try_recv() {
                match m {
                    SimulationMessage::Sample(s) => samples.push(s),
                    SimulationMessage::Done(r) => finished = Some(r),
                }
            }
        }
        if let Some(r) = finished {
            self.simulation = match r {
                Ok(run) => {
                    self.notice = Some(Notice::Info(simulation_summary(&run)));
                    SimulationState::Done(run)
                }
                Err(e) => SimulationState::Failed(e),
            };
        }
    }
}

/// One line on how a supply's run ended: its outcome, the peak pressure, the trip or the
/// pump's stall, and the volume passed.
pub fn simulation_summary(run: &TimeRun) -> String {
    let f = |k: Kind, v: f64| units::format(k, v, UnitSystem::Engineering);
    let last = run.samples.last();
    let end = match (run.outcome, run.trip_time, run.stalled_at) {
        (_, _, Some(t)) => format!("the pump stalled at {}", f(Kind::Time, t)),
        (_, Some(t), _) => format!(
            "tripped at {} to a min gap {}",
            f(Kind::Time, t),
            last.map_or(String::new(), |s| f(Kind::Length, s.min_gap))
        ),
        (Outcome::Choked { time, .. }, ..) => format!("choked at {}", f(Kind::Time, time)),
        (Outcome::Steady { time }, ..) => format!(
            "settled at {} with a min gap {}",
            f(Kind::Time, time),
            last.map_or(String::new(), |s| f(Kind::Length, s.min_gap))
        ),
        (Outcome::EndTime { time }, ..) => {
            format!("reached its end time {} unsettled", f(Kind::Time, time))
        }
    };
    // The volume through the rim, in microlitres or millilitres (no unit kind of its own).
    let passed = last.map_or(String::new(), |s| {
        if s.outflow >= 1e-6 {
            format!(", {} mL passed", units::significant(s.outflow * 1e6, 4))
        } else {
            format!(", {} µL passed", units::significant(s.outflow * 1e9, 4))
        }
    });
    format!(
        "the supply's run {end}; peak inlet pressure {}{passed}",
        run.peak_pressure
            .map_or("-".into(), |p| f(Kind::Pressure, p)),
    )
}
