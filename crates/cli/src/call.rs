//! In-process calls of a `softfuse` command, for front ends that are not a terminal (the
//! Python package): the command's JSON document instead of stdout, its failure as a typed
//! error carrying the one-line message the binary prints, and cancellation of a running
//! solve. Everything else (parsing, units, presets, the numbers) is the command itself, so
//! a call answers exactly what `softfuse ... --json` prints.

use crate::{Cli, Failure};
use clap::Parser as _;
use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Stack of a call's threads: the 16 MiB the Python module's solver thread has always
/// given the command (more than a spawned thread's 2 MiB default).
const CALL_STACK: usize = 16 << 20;

thread_local! {
    /// JSON documents printed by the command running on this thread, when captured.
    static CAPTURE: RefCell<Option<Vec<String>>> = const { RefCell::new(None) };
    /// The cancellation flag of the call running on this thread.
    static CANCEL: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Whether this thread's command output is being captured.
pub(crate) fn capturing() -> bool {
    CAPTURE.with(|c| c.borrow().is_some())
}

/// Keeps one JSON document of the captured command.
pub(crate) fn capture(document: String) {
    CAPTURE.with(|c| {
        if let Some(docs) = c.borrow_mut().as_mut() {
            docs.push(document);
        }
    });
}

/// Whether the caller of the command running on this thread asked it to stop. The
/// solvers' progress observers return `!cancelled()`, so a solve ends at its next
/// progress report (a branch point, a time step, a finished run).
pub(crate) fn cancelled() -> bool {
    CANCEL.with(|c| {
        c.borrow()
            .as_ref()
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
    })
}

/// The cancel token of the call running on this thread (a fresh one, never set, for the
/// binary).
pub(crate) fn cancel_token() -> softfuse_app::Cancel {
    CANCEL.with(|c| {
        c.borrow()
            .clone()
            .map(softfuse_app::Cancel::of)
            .unwrap_or_default()
    })
}

/// Why a call failed, as the binary's exit code says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CallErrorKind {
    /// Bad input (exit code 2): a flag, value, unit or combination the command refuses.
    Input,
    /// A computation failed (exit code 1): a solver that did not converge, a budget.
    Solver,
    /// The command produced no JSON document (it has no `--json`), or it could not be
    /// serialised.
    Output,
    /// The caller's cancellation flag stopped the solve.
    Cancelled,
}

/// A failed call: its kind and the one-line message `softfuse` prints on stderr, without
/// the leading `error: `.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct CallError {
    pub kind: CallErrorKind,
    pub message: String,
}

impl CallError {
    fn new(kind: CallErrorKind, message: &str) -> Self {
        let message = message.strip_prefix("error: ").unwrap_or(message);
        Self {
            kind,
            message: message.to_string(),
        }
    }
}

/// Runs `softfuse ARGS` in this thread and returns the JSON document it prints (the
/// arguments must ask for it with `--json`). `cancel` set from another thread stops a
/// running solve: the result is then [`CallErrorKind::Cancelled`].
pub fn json_of<I, T>(args: I, cancel: Arc<AtomicBool>) -> Result<String, CallError>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let argv = std::iter::once(std::ffi::OsString::from("softfuse"))
        .chain(args.into_iter().map(Into::into));
    let cli = Cli::try_parse_from(argv)
        .map_err(|e| CallError::new(CallErrorKind::Input, &crate::clap_error_line(&e)))?;
    let options = crate::run_options(&cli).map_err(call_error)?;
    // The call's own pool and budget: two calls at once (two Python threads) never share
    // or override them. (The error bar's pair folds run on two threads of their own with
    // the call's budget; their compliance solves use the process's pool.) The command runs
    // on one of the pool's workers, which capture its output and see its cancellation.
    let pool = options
        .pool_builder()
        .stack_size(CALL_STACK)
        .build()
        .map_err(|e| CallError::new(CallErrorKind::Output, &format!("thread pool: {e}")))?;
    let flag = cancel.clone();
    let (outcome, documents) = pool.install(move || {
        CAPTURE.with(|c| *c.borrow_mut() = Some(Vec::new()));
        CANCEL.with(|c| *c.borrow_mut() = Some(flag));
        let outcome = softfuse_solver::budget::with_budget(options.budget, || crate::dispatch(cli))
            .map_err(Failure::from)
            .and_then(|r| r);
        let documents = CAPTURE.with(|c| c.borrow_mut().take()).unwrap_or_default();
        CANCEL.with(|c| *c.borrow_mut() = None);
        (outcome, documents)
    });
    match outcome {
        Ok(()) => documents.into_iter().last().ok_or_else(|| {
            CallError::new(
                CallErrorKind::Output,
                "the command printed no JSON document (does it take --json?)",
            )
        }),
        Err(_) if cancel.load(Ordering::Relaxed) => {
            Err(CallError::new(CallErrorKind::Cancelled, "cancelled"))
        }
        Err(f) => Err(call_error(f)),
    }
}

/// The typed error of a command's failure, with the line the binary prints.
fn call_error(f: Failure) -> CallError {
    match f {
        Failure::Input(m) => CallError::new(CallErrorKind::Input, &m),
        Failure::Solver(m) => CallError::new(CallErrorKind::Solver, &m),
        Failure::Output(e) => CallError::new(CallErrorKind::Output, &format!("{e:#}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call(args: &[&str]) -> Result<serde_json::Value, CallError> {
        let text = json_of(args.iter().copied(), Arc::new(AtomicBool::new(false)))?;
        Ok(serde_json::from_str(&text).expect("valid JSON"))
    }

    #[test]
    fn a_call_returns_the_commands_json_document() {
        let v = call(&["qc", "--preset", "pnas-small", "--json"]).expect("qc runs");
        let q = v["critical_flux"]["value"].as_f64().expect("a cutoff flux");
        assert!(q > 0.0 && q.is_finite());
    }

    #[test]
    fn a_refused_input_is_an_input_error_with_the_binarys_line() {
        let e = call(&["qc", "--preset", "pnas-small", "--gap", "-3um", "--json"])
            .expect_err("a negative gap is refused");
        assert_eq!(e.kind, CallErrorKind::Input);
        assert!(e.message.contains("gap"), "{}", e.message);
        assert!(!e.message.starts_with("error:") && !e.message.contains('\n'));
        let e = call(&["qc", "--no-such-flag"]).expect_err("clap refuses it");
        assert_eq!(e.kind, CallErrorKind::Input);
        assert!(e.message.contains("--no-such-flag"), "{}", e.message);
    }

    #[test]
    fn a_command_without_json_output_is_an_output_error() {
        let e = call(&["qc", "--preset", "pnas-small"]).expect_err("text output is not captured");
        assert_eq!(e.kind, CallErrorKind::Output);
    }

    #[test]
    fn a_set_flag_cancels_a_solve_at_its_first_progress_report() {
        let e = json_of(
            ["fold", "--aspect", "8.57", "--json"],
            Arc::new(AtomicBool::new(true)),
        )
        .expect_err("cancelled");
        assert_eq!(e.kind, CallErrorKind::Cancelled);
    }
}
