//! Running the real `softfuse` binary, for the end-to-end tests of this package.

use std::process::{Command, Output};

pub fn softfuse(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softfuse"))
        .args(args)
        .output()
        .expect("the binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
