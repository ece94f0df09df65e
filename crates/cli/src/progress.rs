//! Progress of long commands on stderr: a spinner with what the solver is doing, shown
//! only when stderr is a terminal and the command does not print JSON, so pipes, files
//! and `--json` output stay clean. Presentation only.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal as _;
use std::time::Duration;

/// A spinner on stderr, or nothing (not a terminal, or JSON output).
pub struct Progress(Option<ProgressBar>);

impl Progress {
    /// Starts a spinner labelled `what` unless `quiet` or stderr is not a terminal.
    pub fn start(what: &str, quiet: bool) -> Self {
        if quiet || !std::io::stderr().is_terminal() {
            return Self(None);
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {prefix} [{elapsed}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        bar.set_prefix(what.to_string());
        bar.enable_steady_tick(Duration::from_millis(120));
        Self(Some(bar))
    }

    /// Shows what is being done now.
    pub fn say(&self, message: impl Into<String>) {
        if let Some(bar) = &self.0 {
            bar.set_message(message.into());
        }
    }

    /// Prints a finished row above the spinner (or nothing without a terminal).
    pub fn row(&self, line: &str) {
        if let Some(bar) = &self.0 {
            bar.println(line);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

impl softfuse_app::Progress for Progress {
    fn say(&self, message: &str) {
        Progress::say(self, message);
    }

    fn row(&self, line: &str) {
        Progress::row(self, line);
    }
}
