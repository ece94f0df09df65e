//! A scripted terminal session: the real `softfuse-tui` binary in a tmux pane, driven
//! with send-keys and read with capture-pane: start, type a value, switch the solve-for
//! target, verify, quit; the channel fuse through the geometry key; then the terminal
//! must be restored (alternate screen off, the shell's exit line visible). Needs tmux
//! (`.ci/run` installs it when missing).

use std::process::Command;
use std::time::{Duration, Instant};

struct Session(String);

impl Session {
    fn tmux(&self, args: &[&str]) -> String {
        let o = Command::new("tmux").args(args).output().expect("tmux runs");
        String::from_utf8_lossy(&o.stdout).into_owned()
    }
    fn keys(&self, keys: &[&str]) {
        let mut a = vec!["send-keys", "-t", &self.0];
        a.extend_from_slice(keys);
        self.tmux(&a);
    }
    fn literal(&self, text: &str) {
        self.tmux(&["send-keys", "-t", &self.0, "-l", text]);
    }
    fn pane(&self) -> String {
        self.tmux(&["capture-pane", "-t", &self.0, "-p"])
    }
    /// Waits until the pane shows `needle`.
    fn expect(&self, needle: &str, timeout_s: u64) -> String {
        let deadline = Instant::now() + Duration::from_secs(timeout_s);
        loop {
            let p = self.pane();
            if p.contains(needle) {
                return p;
            }
            assert!(Instant::now() < deadline, "`{needle}` never appeared:\n{p}");
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Session {
    /// Starts `cmd` in a detached 100x30 tmux session, or `None` without tmux.
    fn start(prefix: &str, cmd: &str) -> Option<Self> {
        if Command::new("tmux").arg("-V").output().is_err() {
            // In CI a missing tmux is a broken set-up, not a reason to pass silently.
            assert!(
                std::env::var_os("CI").is_none(),
                "tmux is not installed but CI is set: .ci/run must install it"
            );
            eprintln!(
                "\n*** SKIPPED: tmux is not installed, so the scripted terminal session did not run (.ci/run installs it) ***\n"
            );
            return None;
        }
        let name = format!("{prefix}-{}", std::process::id());
        // Two tests that start the first tmux server at once can race for its socket
        // ("server exited unexpectedly"): the loser tries again.
        let started = (0..5).any(|attempt| {
            if attempt > 0 {
                std::thread::sleep(Duration::from_millis(200));
            }
            Command::new("tmux")
                .args([
                    "new-session",
                    "-d",
                    "-s",
                    &name,
                    "-x",
                    "100",
                    "-y",
                    "30",
                    cmd,
                ])
                .status()
                .expect("tmux runs")
                .success()
        });
        assert!(started, "tmux did not start a session in five attempts");
        Some(Session(name))
    }

    fn alternate_screen_off(&self) -> bool {
        self.tmux(&["display-message", "-p", "-t", &self.0, "#{alternate_on}"])
            .trim()
            == "0"
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &self.0])
            .output();
    }
}

#[test]
fn scripted_session_start_edit_switch_verify_quit() {
    let bin = env!("CARGO_BIN_EXE_softfuse-tui");
    let cmd = format!("'{bin}'; echo \"EXITED $?\"; sleep 60");
    let Some(s) = Session::start("softfuse-tui-test", &cmd) else {
        return;
    };

    // Start: the default design already shows its cutoff.
    s.expect("cutoff Q_c = 28.3", 20);
    s.expect("-w/b vs r/R_o", 10);
    // Type a new gap (focus starts on it).
    s.keys(&["C-u"]);
    s.literal("120um");
    s.expect("120um", 5);
    let p = s.expect("cutoff Q_c = 58.6", 5);
    assert!(!p.contains("✗"), "{p}");
    // An invalid value, then fixed.
    s.keys(&["C-u"]);
    s.literal("5 Pa");
    s.expect("gap needs a length", 5);
    s.keys(&["C-u"]);
    s.literal("100um");
    s.expect("cutoff Q_c = 28.3", 5);
    // Solve for the gap at the 25 mL/min target.
    s.keys(&["F2"]);
    s.expect("solving for the gap", 5);
    s.expect("= 96.94", 5);
    // Help and back.
    s.keys(&["F1"]);
    s.expect("Help (F1 or Esc closes)", 5);
    s.keys(&["Escape"]);
    // A value containing q typed into a field is text: the program keeps running.
    for _ in 0..5 {
        s.keys(&["Down"]);
    }
    s.literal("viscosity=q");
    let p = s.expect("viscosity=q", 5);
    assert!(!p.contains("EXITED"), "typing q quit the program:\n{p}");
    s.keys(&["C-u"]);
    // Verify with the full solver.
    s.keys(&["F5"]);
    s.expect("solver C = 1.365", 60);
    s.expect("✓", 5);
    // Quit: Esc leaves the field, q asks once (the design changed and was not
    // exported), q again exits 0 and the terminal is restored.
    s.keys(&["Escape"]);
    s.keys(&["q"]);
    s.expect("changed since the last export", 5);
    s.keys(&["q"]);
    let p = s.expect("EXITED 0", 10);
    assert!(
        !p.contains("cutoff Q_c"),
        "the TUI's screen is still up:\n{p}"
    );
    assert!(s.alternate_screen_off(), "alternate screen left on");
}

/// The channel fuse as a person would reach it: F10, the README's wide channel typed
/// in (the CLI's `qc` and `size gap` numbers), a narrow channel refused in one line, the
/// full solve left to the CLI, back to the radial cell and quit.
#[test]
fn scripted_session_channel_fuse() {
    let bin = env!("CARGO_BIN_EXE_softfuse-tui");
    let cmd = format!("'{bin}'; echo \"EXITED $?\"; sleep 60");
    let Some(s) = Session::start("softfuse-tui-channel", &cmd) else {
        return;
    };
    s.expect("cutoff Q_c = 28.3", 20);
    s.keys(&["F10"]);
    s.expect("◀ channel fuse ▶", 5);
    s.expect("C_ch = 1.50600 ± 2.99e-2", 5);
    // The focus stays on the gap (shared): the README's 60 µm, then water.
    s.keys(&["C-u"]);
    s.literal("60um");
    s.keys(&["Down", "Down", "C-u"]);
    s.literal("water");
    s.expect("cutoff Q_c = 1.37405 ± 2.73e-2 mL/min", 5);
    // Solve for the gap at 2 mL/min.
    s.keys(&["Down", "C-u"]);
    s.literal("2mL/min");
    s.keys(&["F2"]);
    s.expect("gap b = 65.9034 ± 3.28e-1 µm", 5);
    // A narrow channel: the surrogate's reason, inline.
    s.keys(&["F2", "F2", "F2", "F2", "F2", "F2"]);
    s.expect("◀ Q_c ▶  1/7", 5);
    s.keys(&["Up", "Up", "Up", "Up", "Up", "C-u"]);
    s.literal("4mm");
    let p = s.expect("✗ channel: a bonded channel of L/d = 8, W/d = 2", 5);
    assert!(!p.contains("cutoff Q_c ="), "{p}");
    s.keys(&["F5"]);
    s.expect("`softfuse verify --channel-length ...`", 5);
    // Back to the radial cell (the gap and viscosity are shared), and quit: asked once.
    s.keys(&["F10"]);
    s.expect("soft fluidic fuse sizing", 5);
    s.expect("60um", 5);
    s.keys(&["Escape"]);
    s.keys(&["q"]);
    s.expect("changed since the last export", 5);
    s.keys(&["q"]);
    s.expect("EXITED 0", 10);
    assert!(s.alternate_screen_off(), "alternate screen left on");
}

#[test]
fn a_panic_restores_the_terminal() {
    let bin = env!("CARGO_BIN_EXE_softfuse-tui");
    let cmd =
        format!("SOFTFUSE_TUI_TEST_PANIC=1 '{bin}' 2>/dev/null; echo \"EXITED $?\"; sleep 60");
    let Some(s) = Session::start("softfuse-tui-panic", &cmd) else {
        return;
    };
    let p = s.expect("EXITED 101", 20);
    assert!(!p.contains("cutoff Q_c"), "{p}");
    assert!(
        s.alternate_screen_off(),
        "alternate screen left on after a panic"
    );
}

#[test]
fn without_a_terminal_it_says_so_in_one_line() {
    let assert = assert_cmd::Command::new(assert_cmd::cargo::cargo_bin!("softfuse-tui"))
        .write_stdin("") // not a terminal
        .assert()
        .code(1);
    let e = String::from_utf8_lossy(&assert.get_output().stderr);
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(e.contains("needs an interactive terminal"), "{e}");
}
