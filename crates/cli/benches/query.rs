//! Whole-process cost of the design queries: spawn `softfuse` and wait for it, median
//! over runs. `cargo bench -p softfuse-cli --bench query`

use std::process::Command;
use std::time::Instant;

fn median_ms(args: &[&str], runs: usize) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            let o = Command::new(env!("CARGO_BIN_EXE_softfuse"))
                .args(args)
                .output()
                .expect("runs");
            assert!(o.status.success(), "{args:?}");
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let runs: usize = std::env::var("SOFTFUSE_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(51);
    let water = [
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
    let cases: Vec<(&str, Vec<&str>)> = vec![
        ("qc", [&["qc"][..], &water].concat()),
        (
            "qc --flux --tol x2 --json",
            [
                &["qc"][..],
                &water,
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
            .concat(),
        ),
        (
            "size gap",
            vec![
                "size",
                "gap",
                "--target",
                "25mL/min",
                "--preset",
                "pnas-small",
            ],
        ),
        (
            "size radius (root find)",
            vec![
                "size",
                "radius",
                "--target",
                "40mL/min",
                "--preset",
                "pnas-small",
            ],
        ),
        (
            "size depth (root find)",
            vec![
                "size",
                "depth",
                "--target",
                "40mL/min",
                "--preset",
                "pnas-small",
            ],
        ),
        ("--version (process floor)", vec!["--version"]),
    ];
    println!("whole-process query time, median of {runs} runs:");
    for (name, args) in &cases {
        println!("  {name:<28} {:7.2} ms", median_ms(args, runs));
    }
}
