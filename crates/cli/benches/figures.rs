//! Whole-process cost of the figures, sweeps, sampled tolerances and reports: spawn
//! `softfuse` and wait for it (divan medians). `cargo bench -p softfuse-cli --bench figures`

use std::process::Command;

fn main() {
    divan::main();
}

fn run(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_softfuse"))
        .args(args)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{args:?}");
}

fn out(name: &str) -> String {
    std::env::temp_dir()
        .join(format!("softfuse-bench-{}-{name}", std::process::id()))
        .to_string_lossy()
        .into_owned()
}

/// `sweep --vary gap=50um..200um --steps 31 --log --csv`.
#[divan::bench(sample_count = 31, sample_size = 1)]
fn sweep_31() {
    run(&[
        "sweep",
        "--preset",
        "pnas-small",
        "--flux",
        "24mL/min",
        "--vary",
        "gap=50um..200um",
        "--steps",
        "31",
        "--log",
        "--csv",
    ]);
}

/// `qc ... --samples 100000` with three tolerances.
#[divan::bench(sample_count = 31, sample_size = 1)]
fn qc_samples_100k() {
    run(&[
        "qc",
        "--preset",
        "pnas-small",
        "--flux",
        "24mL/min",
        "--tol",
        "gap=normal:2um",
        "--tol",
        "modulus=10%",
        "--tol",
        "radius=0.5mm",
        "--samples",
        "100000",
        "--json",
    ]);
}

/// `plot time-current` to SVG and to PNG.
#[divan::bench(args = ["svg", "png"], sample_count = 31, sample_size = 1)]
fn plot_time_current(ext: &str) {
    let path = out(&format!("tc.{ext}"));
    run(&[
        "plot",
        "time-current",
        "--preset",
        "pnas-small",
        "--flux",
        "40mL/min",
        "--out",
        &path,
    ]);
}

/// `report` without and with the full-solver verification (default mesh).
#[divan::bench(args = [false, true], sample_count = 11, sample_size = 1)]
fn report(verify: bool) {
    let dir = out(&format!("report-{verify}"));
    let mut a = vec![
        "report",
        "--preset",
        "pnas-small",
        "--flux",
        "24mL/min",
        "--tol",
        "gap=normal:2um",
        "--tol",
        "modulus=10%",
        "--samples",
        "100000",
        "--out",
        &dir,
    ];
    if verify {
        a.push("--verify");
    }
    run(&a);
}
