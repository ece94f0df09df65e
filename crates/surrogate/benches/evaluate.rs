//! Benchmark of one surrogate evaluation (`C(A)`, `dlnC/dlnA`, the operating point, the
//! compressible shift):
//! median over runs of the mean time per call in a tight loop.
//! `cargo bench -p softfuse-surrogate --bench evaluate`

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Instant;

fn median_ns(mut f: impl FnMut(f64) -> f64) -> f64 {
    const CALLS: usize = 200_000;
    let runs: usize = std::env::var("SOFTFUSE_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let mut acc = 0.0;
            for i in 0..CALLS {
                // Aspect ratios sweeping the table's range.
                let a = 0.5 + (i % 1000) as f64 * 0.2;
                acc += f(black_box(a));
            }
            black_box(acc);
            t.elapsed().as_secs_f64() * 1e9 / CALLS as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    let s = softfuse_surrogate::embedded();
    let c = median_ns(|a| s.critical_constant_value(a));
    let checked = median_ns(|a| s.critical_constant(a).map_or(0.0, |e| e.value + e.error));
    let slope = median_ns(|a| s.log_slope(a).unwrap_or(0.0));
    let op = median_ns(|a| s.operating_point(a, 0.7).map_or(0.0, |p| p.min_gap));
    // The compressible shift over A in [1, 50] at kappa = 1e-4 (between rows in both).
    let comp = softfuse_surrogate::compressibility::embedded();
    let shift = median_ns(|a| {
        comp.shift(1.0 + (a - 0.5) * 0.245, 1e-4)
            .map_or(0.0, |x| x.delta)
    });
    println!("surrogate evaluation, median of runs (ns per call):");
    println!("  C(A) value                   {c:8.1} ns");
    println!("  C(A) with checks and band    {checked:8.1} ns");
    println!("  dlnC/dlnA                    {slope:8.1} ns");
    println!("  operating point (beta, gap)  {op:8.1} ns");
    println!("  compressible shift delta     {shift:8.1} ns");
}
