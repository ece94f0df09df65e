//! Whole-process cost of the design queries: spawn `softfuse` and wait for it, with divan
//! (median and extremes over samples). `cargo bench -p softfuse-cli --bench query`

use std::process::Command;

fn main() {
    divan::main();
}

const WATER: &[&str] = &[
    "--radius",
    "30mm",
    "--depth",
    "2mm",
    "--gap",
    "100um",
    "--modulus",
    "880Pa",
    "--viscosity",
    "1mPa.s",
];

fn run(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_softfuse"))
        .args(args)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{args:?}");
}

#[divan::bench(sample_count = 51, sample_size = 1)]
fn qc() {
    run(&[&["qc"][..], WATER].concat());
}

#[divan::bench(sample_count = 51, sample_size = 1)]
fn qc_flux_two_tolerances_json() {
    run(&[
        &["qc"][..],
        WATER,
        &[
            "--flux",
            "20mL/min",
            "--tol",
            "gap=5um",
            "--tol",
            "modulus=10%",
            "--json",
        ],
    ]
    .concat());
}

/// `size PARAM --target 40mL/min --preset pnas-small`: the gap in closed form, radius and
/// depth by root finding.
#[divan::bench(args = ["gap", "radius", "depth"], sample_count = 51, sample_size = 1)]
fn size(parameter: &str) {
    run(&[
        "size",
        parameter,
        "--target",
        "40mL/min",
        "--preset",
        "pnas-small",
    ]);
}

/// The process floor.
#[divan::bench(sample_count = 51, sample_size = 1)]
fn version() {
    run(&["--version"]);
}
