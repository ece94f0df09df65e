//! Running the real `softfuse` binary (assert_cmd), for the end-to-end tests of this
//! package. A failed expectation prints the command line, its exit status, stdout and
//! stderr.

#![allow(dead_code)] // each test binary uses its own subset

use assert_cmd::Command;
use std::process::Output;

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(assert_cmd::cargo::cargo_bin!("softfuse"));
    c.args(args);
    c
}

/// Runs `softfuse args` whatever its exit status.
pub fn softfuse(args: &[&str]) -> Output {
    command(args).output().expect("the binary runs")
}

/// Runs `softfuse args` and asserts that it succeeds.
pub fn succeeds(args: &[&str]) -> Output {
    command(args).assert().success().get_output().clone()
}

/// Runs `softfuse args` and asserts that it exits with `code`.
pub fn exits(args: &[&str], code: i32) -> Output {
    command(args).assert().code(code).get_output().clone()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `softfuse args`, asserts that it exits with `code` and says why in one line on
/// stderr containing every one of `needles`; returns that line.
pub fn refused(args: &[&str], code: i32, needles: &[&str]) -> String {
    let e = stderr(&exits(args, code));
    assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
    }
    e
}
