//! The background jobs of the TUI as the app sees them: starting, polling and cancelling
//! the verification, the time run and the profile solve (the threads themselves are in
//! `worker`), and what each job's messages do to the state.

use super::*;

impl App {
    /// Takes in what the background jobs have sent since the last call.
    pub fn poll_workers(&mut self) {
        self.poll_transient();
        self.poll_simulation();
        while let Some(r) = self.profile_worker.try_recv() {
            if r.generation == self.profile_generation {
                self.profile = match r.result {
                    Ok(Picture::Radial(p)) => ProfileState::Ready(Box::new(p)),
                    Ok(Picture::Rim(p)) => ProfileState::RimReady(Box::new(p)),
                    Err(e) => ProfileState::Unavailable(e),
                };
            }
        }
        let mut finished = None;
        if let VerifyState::Running {
            job,
            progress,
            label,
        } = &mut self.verify
        {
            while let Some(m) = job.try_recv() {
                match m {
                    VerifyMessage::Progress(p) => {
                        let (frac, text) = progress_of(p);
                        *progress = frac.max(*progress);
                        *label = text;
                    }
                    VerifyMessage::Done(r) => {
                        // The trip check's messages follow on the same job: left for it.
                        finished = Some(r);
                        break;
                    }
                    VerifyMessage::TripStage(_) | VerifyMessage::Trip(_) => {}
                }
            }
        }
        if let Some(r) = finished {
            let done = std::mem::replace(&mut self.verify, VerifyState::Idle);
            self.verify = match r {
                Ok(v) => {
                    self.notice = Some(Notice::Info(format!(
                        "verified in {:.2} s: solver C(A) = {:.6} vs surrogate {:.6}{}",
                        v.seconds,
                        v.solver_c,
                        v.surrogate_c,
                        if self.trip_for.is_some() {
                            "; solving the trip..."
                        } else {
                            ""
                        }
                    )));
                    if let (VerifyState::Running { job, .. }, Some(_)) = (done, &self.trip_for) {
                        self.trip_job = Some(job);
                        self.trip = TripState::Running { stage: 1 };
                    }
                    VerifyState::Done(Box::new(v))
                }
                Err(e) => VerifyState::Failed(e),
            };
        }
        self.poll_trip();
        self.mark_stale_notice();
    }

    /// A job that finished for an earlier design says so on the message line (its result
    /// is marked STALE in the panel).
    fn mark_stale_notice(&mut self) {
        let Some(Notice::Info(m)) = &self.notice else {
            return;
        };
        let stale = (m.starts_with("verified") && !self.verification_is_current())
            || (m.starts_with("time-flux curve:") && !self.transient_is_current())
            || (m.starts_with("the trip checked") && !self.trip_is_current())
            || (m.starts_with("the supply's run ") && !self.simulation_is_current());
        if stale && !m.ends_with("STALE") {
            let m = format!("{m} — for an earlier design: STALE");
            self.notice = Some(Notice::Info(m));
        }
    }

    /// The trip check's messages, from the job that verified (it goes on after the
    /// verification is done).
    fn poll_trip(&mut self) {
        let Some(job) = &self.trip_job else { return };
        while let Some(m) = job.try_recv() {
            match m {
                VerifyMessage::TripStage(stage) => {
                    self.trip = TripState::Running { stage };
                }
                VerifyMessage::Trip(r) => {
                    self.notice = Some(match &r {
                        Ok(t) => Notice::Info(format!(
                            "the trip checked in {:.1} s: {}",
                            t.seconds,
                            match t.agrees {
                                Some(true) => "the surrogate agrees within the error bars",
                                Some(false) => "the surrogate DISAGREES beyond the error bars",
                                None => "no surrogate value to compare",
                            }
                        )),
                        Err(e) => Notice::Error(format!("the trip check: {e}")),
                    });
                    self.trip = match r {
                        Ok(t) => TripState::Done(Box::new(t)),
                        Err(e) => TripState::Failed(e),
                    };
                }
                _ => {}
            }
        }
        if !matches!(self.trip, TripState::Running { .. }) {
            self.trip_job = None;
        }
    }

    /// Whether a background job is still working (tests wait on this).
    pub fn busy(&self) -> bool {
        matches!(self.trip, TripState::Running { .. })
            || matches!(self.simulation, SimulationState::Running { .. })
            || matches!(self.verify, VerifyState::Running { .. })
            || matches!(self.transient, TransientState::Running { .. })
            || self.profile == ProfileState::Computing
    }

    fn poll_transient(&mut self) {
        let mut finished = None;
        if let TransientState::Running {
            job,
            index,
            runs,
            flux_ratio,
            time,
            min_gap,
            points,
        } = &mut self.transient
        {
            while let Some(m) = job.try_recv() {
                match m {
                    TransientMessage::Progress {
                        index: i,
                        runs: n,
                        flux_ratio: r,
                        time: t,
                        min_gap: g,
                    } => {
                        (*index, *runs, *flux_ratio, *time, *min_gap) = (i, n, r, t, g);
                    }
                    TransientMessage::Point(p) => points.push(p),
                    TransientMessage::Done(r) => finished = Some(r),
                }
            }
        }
        if let Some(r) = finished {
            self.transient = match r {
                Ok(c) => {
                    self.notice = Some(Notice::Info(format!(
                        "time-flux curve: {} runs in {:.1} s{}",
                        c.points.len(),
                        c.seconds,
                        c.points
                            .iter()
                            .find(|p| p.operating)
                            .map_or(String::new(), |p| format!(
                                "; at the operating flux it {} after {}",
                                p.verb(),
                                units::format_digits(
                                    Kind::Time,
                                    p.choke_time,
                                    UnitSystem::Engineering,
                                    4
                                )
                            ))
                    )));
                    TransientState::Done(Box::new(c))
                }
                Err(e) => TransientState::Failed(e),
            };
        }
    }

    pub(super) fn start_transient(&mut self) {
        if matches!(self.transient, TransientState::Running { .. }) {
            self.notice = Some(Notice::Info("time run already running (F8 cancels)".into()));
            return;
        }
        if let Some((design, _)) = self.solvable("cannot run") {
            // The run's seconds depend on every input (through t* and Q_c): it belongs
            // to exactly this design.
            let operating = self
                .evaluation
                .as_ref()
                .ok()
                .and_then(|ev| ev.operating.clone())
                .map(|o| o.flux);
            self.transient_design = Some((design, operating));
            self.transient = TransientState::Running {
                job: TransientJob::spawn(design, self.transient_mesh, &TIME_FLUX_RATIOS, operating),
                index: 0,
                runs: TIME_FLUX_RATIOS.len(),
                flux_ratio: TIME_FLUX_RATIOS[0],
                time: 0.0,
                min_gap: 1.0,
                points: Vec::new(),
            };
            self.chart = ChartKind::TimeFlux;
            self.notice = Some(Notice::Info(
                "time-flux curve: time to choke from the undeformed cell at each overload (and at the operating flux above Q_c)...".into(),
            ));
        }
    }

    /// The current design and its A if the full solver may run on it; otherwise the
    /// message line says why (`refusal` prefixes an evaluation error).
    pub(super) fn solvable(&mut self, refusal: &str) -> Option<(Design, f64)> {
        let problem = match &self.evaluation {
            Ok(ev) => match too_long_for_the_ui(ev.cutoff.aspect_ratio) {
                None => return Some((ev.design, ev.cutoff.aspect_ratio)),
                Some(why) => why,
            },
            Err(e) => format!("{refusal}: {e}"),
        };
        self.notice = Some(Notice::Error(problem));
        None
    }

    pub(super) fn start_verify(&mut self) {
        if matches!(self.verify, VerifyState::Running { .. }) {
            self.notice = Some(Notice::Info(
                "verification already running (F8 cancels)".into(),
            ));
            return;
        }
        if let Some((design, aspect)) = self.solvable("cannot verify") {
            // An off-centre design is verified one mesh lower than a centred one: its
            // dense bordered Jacobians (16 modes on the requested mesh, 8 on the finer)
            // took the TUI to 238 MB at A = 15 with the default mesh requested, beyond its
            // 100 MB budget; from the coarse mesh the quoted value is the default mesh's,
            // with the same rule (`softfuse verify` runs it a mesh higher).
            let mesh = if design.inlet_offset > 0.0 {
                MeshSpec {
                    level: self.verify_mesh.level.saturating_sub(1),
                    ..self.verify_mesh
                }
            } else {
                self.verify_mesh
            };
            // The solver's C depends on A, the slab's compressibility and e/R_o only.
            self.verified_for = Some((
                aspect,
                design.slab.compressibility(design.modulus),
                design.offset_ratio(),
            ));
            // A compressible slab above its cutoff: the trip at the operating flux too, as
            // `softfuse verify` solves it (it belongs to the design and that flux), one
            // mesh lower: on fine-closure, the CLI's finer mesh, the dense compliance of
            // the graded rim took the TUI to 286 MB at A = 15 (`/usr/bin/time -v`),
            // beyond its 100 MB; closure and default-closure peak at 72 MB.
            let trip_mesh = MeshSpec {
                level: self.verify_mesh.level.saturating_sub(1),
                ..self.verify_mesh
            };
            let trip = self
                .evaluation
                .as_ref()
                .ok()
                .and_then(|ev| ev.operating.as_ref())
                .filter(|o| o.throttles && design.inlet_offset == 0.0)
                .map(|o| (o.flux, o.inlet_radius, trip_mesh));
            self.trip_for = trip.map(|(q, ..)| (design, q));
            self.trip = TripState::Idle;
            self.trip_job = None;
            self.verify = VerifyState::Running {
                job: VerifyJob::spawn(design, mesh, trip),
                progress: 0.0,
                label: "starting".into(),
            };
            self.notice = Some(Notice::Info("verifying with the full solver...".into()));
        }
    }

    pub(super) fn cancel_verify(&mut self) {
        let mut cancelled = Vec::new();
        if let VerifyState::Running { job, .. } = &self.verify {
            job.cancel();
            self.verify = VerifyState::Failed("cancelled".into());
            cancelled.push("verification");
        }
        if let TransientState::Running { job, .. } = &self.transient {
            job.cancel();
            self.transient = TransientState::Failed("cancelled".into());
            cancelled.push("time run");
        }
        if let SimulationState::Running { job, .. } = &self.simulation {
            job.cancel();
            self.simulation = SimulationState::Failed("cancelled".into());
            cancelled.push("supply's run");
        }
        if let (Some(job), TripState::Running { .. }) = (&self.trip_job, &self.trip) {
            job.cancel();
            self.trip = TripState::Failed("cancelled".into());
            self.trip_job = None;
            cancelled.push("trip check");
        }
        self.notice = Some(Notice::Info(if cancelled.is_empty() {
            "no verification or time run is running".into()
        } else {
            format!("{} cancelled", cancelled.join(" and "))
        }));
    }
}

/// Fraction done and a label for a verification progress message: stage 1 (default
/// mesh) is about a fifth of the work, stage 2 (the finer mesh) the rest; the off-centre
/// run's three stages (requested mesh, twice the modes and rays, finer mesh) a fifth and
/// two fifths each.
fn progress_of(p: VerifyProgress) -> (f64, String) {
    use softfuse_design::verify::EstimateStage;
    let (stage, within, what) = match p {
        VerifyProgress::OffCentre { stage } => {
            let start = match stage {
                EstimateStage::Requested => 0.0,
                EstimateStage::Doubled => 0.2,
                EstimateStage::Finer => 0.6,
            };
            return (start, format!("verify off-centre {}", stage.progress()));
        }
        VerifyProgress::Factorising { stage } => (stage, 0.0, "factorising".to_string()),
        VerifyProgress::Branch {
            stage,
            bulge_height,
        } => (
            stage,
            // The fold lies near beta ~ 0.67 for every A.
            0.3 + 0.7 * (bulge_height / 0.67).min(1.0),
            format!("branch, bulge {bulge_height:.2} b"),
        ),
    };
    let (start, width) = if stage == 1 { (0.0, 0.2) } else { (0.2, 0.8) };
    (
        start + width * within,
        format!("verify mesh {stage}/2: {what}"),
    )
}
