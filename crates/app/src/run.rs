//! What a run carries besides its request: its options (budget, worker threads), its
//! cancel token and where its progress goes. Passed with the run, never process-wide, so
//! two runs at once (two Python threads) keep their own.

use crate::AppError;
use softfuse_solver::budget::{self, Budget};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The run's budget from `--memory-budget`/`--time-budget`, else the environment
/// (`SOFTFUSE_MEMORY_BUDGET`, `SOFTFUSE_TIME_BUDGET`), else the solver's default.
pub fn run_budget(memory: Option<&str>, time: Option<&str>) -> Result<Budget, AppError> {
    let from_env = |name: &str| std::env::var(name).ok();
    let memory = memory
        .map(String::from)
        .or_else(|| from_env("SOFTFUSE_MEMORY_BUDGET"));
    let time = time
        .map(String::from)
        .or_else(|| from_env("SOFTFUSE_TIME_BUDGET"));
    let mut b = Budget::DEFAULT;
    if let Some(text) = memory {
        b.bytes = parse_bytes(&text).ok_or_else(|| {
            AppError::Input(format!(
                "invalid memory-budget `{}`: expected a size such as 8GB, 500MB, 2GiB, or inf",
                softfuse_solver::error::sanitised(&text)
            ))
        })?;
    }
    if let Some(text) = time {
        b.seconds = if text.trim() == "inf" {
            f64::INFINITY
        } else {
            softfuse_design::units::parse("time-budget", softfuse_design::units::Kind::Time, &text)?
        };
    }
    Ok(b)
}

/// `8GB`, `500 MB`, `2GiB`, `inf` in bytes.
fn parse_bytes(text: &str) -> Option<f64> {
    let t = text.trim();
    if t == "inf" {
        return Some(f64::INFINITY);
    }
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E'))?;
    let (number, unit) = t.split_at(split);
    let factor = match unit.trim() {
        "B" => 1.0,
        "kB" | "KB" => 1e3,
        "MB" => 1e6,
        "GB" => 1e9,
        "TB" => 1e12,
        "KiB" => 1024.0,
        "MiB" => 1024.0 * 1024.0,
        "GiB" => 1024.0 * 1024.0 * 1024.0,
        _ => return None,
    };
    let v: f64 = number.parse().ok()?;
    (v.is_finite() && v > 0.0).then_some(v * factor)
}

/// A run's resource options.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// The estimated peak memory and wall time above which a solve is refused.
    pub budget: Budget,
    /// Worker threads of the run's pool (0: rayon's default, the cores or
    /// RAYON_NUM_THREADS).
    pub threads: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            budget: Budget::DEFAULT,
            threads: 0,
        }
    }
}

/// Stack of a run's worker threads: a command runs on one of them and the solver's
/// recursion (nested dissection, the continuation) wants more than a spawned thread's
/// 2 MiB default.
const RUN_STACK: usize = 16 << 20;

impl RunOptions {
    /// A pool of the run's threads, each carrying the run's budget.
    pub fn pool_builder(self) -> rayon::ThreadPoolBuilder {
        let budget = self.budget;
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .start_handler(move |_| budget::adopt(budget))
    }

    /// Runs `work` on a pool of its own (the run's threads and budget), on one of the
    /// pool's workers: what an in-process caller that may run several commands at once
    /// uses. (The error bar's pair folds run on two threads of their own with the run's
    /// budget; their compliance solves use the process's pool.)
    pub fn in_own_pool<T: Send>(
        self,
        work: impl FnOnce() -> T + Send,
    ) -> Result<T, crate::AppError> {
        let pool = self
            .pool_builder()
            .stack_size(RUN_STACK)
            .build()
            .map_err(|e| crate::AppError::Output(format!("thread pool: {e}")))?;
        let budget = self.budget;
        Ok(pool.install(move || budget::with_budget(budget, work))?)
    }
}

impl RunOptions {
    /// Runs `work` on this thread with the run's budget (threads unused: the work brings
    /// its own or none): what a front end's worker thread uses.
    pub fn run_here<T>(self, work: impl FnOnce() -> T) -> Result<T, AppError> {
        Ok(budget::with_budget(self.budget, work)?)
    }
}

/// A run's cancel token: set from any thread, the run stops at its next progress report
/// (a branch point, a time step, a finished run).
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A token of an existing flag.
    pub fn of(flag: Arc<AtomicBool>) -> Self {
        Self(flag)
    }

    /// Asks the run to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the run was asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Where a run's progress messages go (a spinner, a log, nowhere).
pub trait Progress: Send + Sync {
    /// What the run is doing now.
    fn say(&self, message: &str);
    /// A finished row worth keeping on screen (a mesh's result); by default a message.
    fn row(&self, line: &str) {
        self.say(line);
    }
}

/// Progress that goes nowhere.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn say(&self, _: &str) {}
}

/// A running command's context: its progress and its cancel token.
#[derive(Clone, Copy)]
pub struct Run<'a> {
    progress: &'a dyn Progress,
    cancel: &'a Cancel,
}

impl<'a> Run<'a> {
    pub fn new(progress: &'a dyn Progress, cancel: &'a Cancel) -> Self {
        Self { progress, cancel }
    }

    /// Reports what the run is doing.
    pub fn say(&self, message: impl AsRef<str>) {
        self.progress.say(message.as_ref());
    }

    /// Reports a finished row.
    pub fn row(&self, line: &str) {
        self.progress.row(line);
    }

    /// Whether the run should go on: what the solvers' progress observers return, so a
    /// cancelled run ends at its next report.
    pub fn go_on(&self) -> bool {
        !self.cancel.is_cancelled()
    }

    /// [`Run::go_on`] for worker threads.
    pub fn canceller(&self) -> impl Fn() -> bool + Send + Sync + Clone + use<> {
        let cancel = self.cancel.clone();
        move || !cancel.is_cancelled()
    }

    /// The error of a run that stopped: [`AppError::Cancelled`] when the token was set
    /// (the solver then reports a stop its observer asked for), else `e`.
    pub fn failed(&self, e: impl Into<crate::AppError>) -> crate::AppError {
        if self.cancel.is_cancelled() {
            crate::AppError::Cancelled
        } else {
            e.into()
        }
    }
}

/// The message for a fold's progress: the mesh stage and the branch point reached.
pub fn fold_message(
    stage: usize,
    stages: usize,
    point: Option<&softfuse_solver::BranchPoint>,
) -> String {
    match point {
        None => format!("mesh {stage}/{stages}: assembling and factorising the slab"),
        Some(p) => format!(
            "mesh {stage}/{stages}: branch at bulge {:.3} b, F = {:.4}",
            p.bulge_height, p.flux
        ),
    }
}
