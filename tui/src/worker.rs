//! Blocking work off the UI thread: the verification (full solver, cancellable, with
//! progress) and the deflection profile (a persistent worker that always answers the
//! latest request and keeps the last factorised slab). Both report through channels.

use softfuse_design::DesignError;
use softfuse_design::calc::{Design, Slab};
use softfuse_design::profile::{Profile, ProfileProblem, RimBulge, RimBulgeProblem};
use softfuse_design::timerun::{
    ChokePoint, CurveProgress, Drive, Sample, TimeFluxCurve, TimeLimits, TimeRun, time_flux_curve,
    time_run,
};
use softfuse_design::trip::{TripCheck, TripProgress, trip_check};
use softfuse_design::verify::{MeshSpec, Verification, VerifyProgress, verify};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// What a verification job sends: the fold's progress, the verification, then (a
/// compressible slab above its cutoff) the trip check's stages and its result.
#[derive(Debug)]
pub enum VerifyMessage {
    Progress(VerifyProgress),
    Done(Result<Verification, String>),
    TripStage(usize),
    Trip(Result<TripCheck, String>),
}

/// What a time-flux job sends: progress of run `index` of `runs` (time in s, minimum
/// gap as a fraction of b), each point as it is done, then the curve.
#[derive(Debug)]
pub enum TransientMessage {
    Progress {
        index: usize,
        runs: usize,
        flux_ratio: f64,
        time: f64,
        min_gap: f64,
    },
    Point(ChokePoint),
    Done(Result<TimeFluxCurve, String>),
}

/// What the supply's run sends: samples as it goes (time in s, inlet pressure in Pa,
/// minimum gap in m; at most every 20 ms), then the run.
#[derive(Debug)]
pub enum SimulationMessage {
    Sample((f64, f64, f64)),
    Done(Result<Box<TimeRun>, String>),
}

/// The options of every background job: the default budget, with an error bar's two
/// folds solved in turn so that the UI stays under 100 MB while it verifies (the CLI runs
/// them at once).
const JOB_RUN: softfuse_app::RunOptions = softfuse_app::RunOptions {
    budget: softfuse_app::Budget {
        concurrent_pairs: false,
        ..softfuse_app::Budget::DEFAULT
    },
    threads: 0,
};

/// A cancellable background job reporting messages `M` through a channel; dropping it
/// cancels it.
#[derive(Debug)]
pub struct Job<M> {
    rx: Receiver<M>,
    cancel: Arc<AtomicBool>,
}

/// A running verification.
pub type VerifyJob = Job<VerifyMessage>;
/// A running time-flux curve (time to choke at several overloads).
pub type TransientJob = Job<TransientMessage>;
/// A running supply's run at the operating flux.
pub type SimulationJob = Job<SimulationMessage>;

impl<M: Send + 'static> Job<M> {
    /// Runs `work` on its own thread with the sending end and the cancel flag.
    fn start(work: impl FnOnce(Sender<M>, Arc<AtomicBool>) + Send + 'static) -> Self {
        let (tx, rx) = channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&cancel);
        std::thread::spawn(move || {
            // An invalid budget is the only failure, and this one is valid (tested below).
            let _ = JOB_RUN.run_here(|| work(tx, flag));
        });
        Self { rx, cancel }
    }

    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    pub fn try_recv(&self) -> Option<M> {
        self.rx.try_recv().ok()
    }
}

impl<M> Drop for Job<M> {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
    }
}

impl Job<VerifyMessage> {
    /// The verification of `design` on `mesh` and, with `trip = Some((flux, inlet
    /// radius, mesh))` (SI), the trip check at that operating flux on the closure version
    /// of that mesh and one finer (`softfuse verify`'s rule).
    pub fn spawn(design: Design, mesh: MeshSpec, trip: Option<(f64, f64, MeshSpec)>) -> Self {
        Self::start(move |tx, flag| {
            let s = softfuse_design::surrogate::Surrogates::embedded();
            let result = verify(&design, s, mesh, |p: &VerifyProgress| {
                // A closed receiver (the UI went away) also stops the job.
                tx.send(VerifyMessage::Progress(*p)).is_ok() && !flag.load(Ordering::Relaxed)
            });
            let verified = result.is_ok();
            let _ = tx.send(VerifyMessage::Done(result.map_err(|e| e.to_string())));
            if let (true, Some((q, port, trip_mesh))) = (verified, trip) {
                let check = trip_check(&design, s, q, port, trip_mesh, |p: &TripProgress| {
                    tx.send(VerifyMessage::TripStage(p.stage)).is_ok()
                        && !flag.load(Ordering::Relaxed)
                });
                let _ = tx.send(VerifyMessage::Trip(check.map_err(|e| e.to_string())));
            }
        })
    }
}

impl Job<TransientMessage> {
    /// The time-flux curve of `design` at `ratios` and, above the cutoff, at `operating`
    /// (m^3/s).
    pub fn spawn(design: Design, mesh: MeshSpec, ratios: &[f64], operating: Option<f64>) -> Self {
        let ratios = ratios.to_vec();
        Self::start(move |tx, flag| {
            let s = softfuse_design::surrogate::Surrogates::embedded();
            let gap = design.gap;
            let mut last_sent = std::time::Instant::now();
            let limits = softfuse_design::timerun::TimeLimits::default();
            let result = time_flux_curve(
                &design,
                s,
                mesh,
                &ratios,
                operating,
                limits,
                |p: &CurveProgress| {
                    let sent = match *p {
                        CurveProgress::Fold => true,
                        // A thousand steps a run: report at most every 20 ms.
                        CurveProgress::Step {
                            index,
                            runs,
                            flux_ratio,
                            sample,
                        } if last_sent.elapsed().as_millis() >= 20 => {
                            last_sent = std::time::Instant::now();
                            tx.send(TransientMessage::Progress {
                                index,
                                runs,
                                flux_ratio,
                                time: sample.time,
                                min_gap: sample.min_gap / gap,
                            })
                            .is_ok()
                        }
                        CurveProgress::Step { .. } => true,
                        CurveProgress::Point(point) => {
                            tx.send(TransientMessage::Point(point)).is_ok()
                        }
                    };
                    sent && !flag.load(Ordering::Relaxed)
                },
            );
            let _ = tx.send(TransientMessage::Done(result.map_err(|e| e.to_string())));
        })
    }
}

impl Job<SimulationMessage> {
    /// The time run of `design` under `drive` on `mesh`, from the steady state at
    /// `start_flux` (m^3/s) or the undeformed cell.
    pub fn spawn(design: Design, mesh: MeshSpec, drive: Drive, start_flux: Option<f64>) -> Self {
        Self::start(move |tx, flag| {
            let s = softfuse_design::surrogate::Surrogates::embedded();
            let limits = TimeLimits {
                start_flux,
                ..TimeLimits::default()
            };
            let mut last_sent = std::time::Instant::now();
            let result = time_run(&design, s, mesh, drive, limits, |p: &Sample| {
                let sent = match p.inlet_pressure {
                    Some(pressure) if last_sent.elapsed().as_millis() >= 20 => {
                        last_sent = std::time::Instant::now();
                        tx.send(SimulationMessage::Sample((p.time, pressure, p.min_gap)))
                            .is_ok()
                    }
                    _ => true,
                };
                sent && !flag.load(Ordering::Relaxed)
            });
            let _ = tx.send(SimulationMessage::Done(
                result.map(Box::new).map_err(|e| e.to_string()),
            ));
        })
    }
}

/// A profile to compute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileRequest {
    pub generation: u64,
    pub aspect: f64,
    /// The slab's material (its compressibility `G/K`).
    pub slab: Slab,
    /// `Q/Q_c*`.
    pub rim_flux: f64,
    /// `e/R_o` (0: the centred inlet, whose picture is the radial profile; otherwise the
    /// rim bulge by angle).
    pub inlet_offset: f64,
}

/// The steady state's picture: the radial deflection of the centred cell, or the rim
/// bulge by angle of the off-centre one.
#[derive(Debug, Clone, PartialEq)]
pub enum Picture {
    Radial(Profile),
    Rim(RimBulge),
}

/// A computed profile (or why not).
#[derive(Debug)]
pub struct ProfileResponse {
    pub generation: u64,
    pub result: Result<Picture, String>,
}

/// The factorised slab the worker keeps between requests.
enum Cached {
    Radial(Box<ProfileProblem>),
    Rim(Box<RimBulgeProblem>),
}

impl Cached {
    /// The cached slab if it fits `req`, else a new one (an off-centre slab of the same
    /// A is moved to the new offset without rebuilding its modes).
    fn for_request(
        cached: Option<Self>,
        req: &ProfileRequest,
        mesh: MeshSpec,
    ) -> Result<Self, DesignError> {
        Ok(match (cached, req.inlet_offset > 0.0) {
            (Some(Cached::Radial(p)), false)
                if p.aspect_ratio() == req.aspect && p.slab() == req.slab =>
            {
                Cached::Radial(p)
            }
            (_, false) => {
                Cached::Radial(Box::new(ProfileProblem::new(req.aspect, req.slab, mesh)?))
            }
            (Some(Cached::Rim(p)), true) if p.aspect_ratio() == req.aspect => {
                if p.inlet_offset() == req.inlet_offset {
                    Cached::Rim(p)
                } else {
                    Cached::Rim(Box::new(p.with_offset(req.inlet_offset)?))
                }
            }
            (_, true) => Cached::Rim(Box::new(RimBulgeProblem::new(
                req.aspect,
                req.inlet_offset,
                mesh,
            )?)),
        })
    }

    fn picture(&self, rim_flux: f64) -> Result<Picture, DesignError> {
        match self {
            Cached::Radial(p) => p.profile(rim_flux).map(Picture::Radial),
            Cached::Rim(p) => p.rim_bulge(rim_flux).map(Picture::Rim),
        }
    }
}

/// The profile worker thread's handle.
pub struct ProfileWorker {
    tx: Sender<ProfileRequest>,
    rx: Receiver<ProfileResponse>,
}

impl ProfileWorker {
    pub fn spawn(mesh: MeshSpec) -> Self {
        let (tx, requests) = channel::<ProfileRequest>();
        let (answers, rx) = channel();
        std::thread::spawn(move || {
            let mut cached: Option<Cached> = None;
            while let Ok(mut req) = requests.recv() {
                // Only the latest request matters (the user kept typing).
                while let Ok(newer) = requests.try_recv() {
                    req = newer;
                }
                let result = (|| -> Result<Picture, DesignError> {
                    let problem = Cached::for_request(cached.take(), &req, mesh)?;
                    let picture = problem.picture(req.rim_flux);
                    cached = Some(problem);
                    picture
                })();
                let answer = ProfileResponse {
                    generation: req.generation,
                    result: result.map_err(|e| e.to_string()),
                };
                if answers.send(answer).is_err() {
                    break;
                }
            }
        });
        Self { tx, rx }
    }

    pub fn request(&self, r: ProfileRequest) {
        let _ = self.tx.send(r);
    }

    pub fn try_recv(&self) -> Option<ProfileResponse> {
        self.rx.try_recv().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_within_a_valid_budget_that_solves_an_error_bar_in_turn() {
        let ran = JOB_RUN.run_here(|| 7);
        assert!(matches!(ran, Ok(7)), "{ran:?}");
        const { assert!(!JOB_RUN.budget.concurrent_pairs) };
    }
}
