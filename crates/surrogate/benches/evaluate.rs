//! One surrogate evaluation (`C(A)`, with its checks and band, `dlnC/dlnA`, the operating
//! point, the compressible shift, the time to choke, the channel fuse), with divan over aspect ratios sweeping the table.
//! `cargo bench -p softfuse-surrogate --bench evaluate` (divan reports per call).

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use divan::black_box;

fn main() {
    divan::main();
}

/// Aspect ratios sweeping the table's range, one per call.
fn aspects() -> impl Fn() -> f64 {
    let i = std::sync::atomic::AtomicUsize::new(0);
    move || {
        let k = i.fetch_add(1, std::sync::atomic::Ordering::Relaxed) % 1000;
        0.5 + k as f64 * 0.2
    }
}

#[divan::bench]
fn critical_constant_value(bencher: divan::Bencher) {
    let s = softfuse_surrogate::Surrogate::embedded();
    bencher
        .with_inputs(aspects())
        .bench_values(|a| s.critical_constant_value(black_box(a)));
}

#[divan::bench]
fn critical_constant_with_band(bencher: divan::Bencher) {
    let s = softfuse_surrogate::Surrogate::embedded();
    bencher.with_inputs(aspects()).bench_values(|a| {
        s.critical_constant(black_box(a))
            .map_or(0.0, |e| e.value + e.error)
    });
}

#[divan::bench]
fn log_slope(bencher: divan::Bencher) {
    let s = softfuse_surrogate::Surrogate::embedded();
    bencher
        .with_inputs(aspects())
        .bench_values(|a| s.log_slope(black_box(a)).unwrap_or(0.0));
}

#[divan::bench]
fn operating_point(bencher: divan::Bencher) {
    let s = softfuse_surrogate::Surrogate::embedded();
    bencher.with_inputs(aspects()).bench_values(|a| {
        s.operating_point(black_box(a), 0.7)
            .map_or(0.0, |p| p.min_gap)
    });
}

/// The compressible shift over A in [1, 50] at kappa = 1e-4 (between rows in both).
#[divan::bench]
fn compressible_shift(bencher: divan::Bencher) {
    let comp = softfuse_surrogate::compressibility::Compressibility::embedded();
    bencher.with_inputs(aspects()).bench_values(|a| {
        comp.shift(black_box(1.0 + (a - 0.5) * 0.245), 1e-4)
            .map_or(0.0, |x| x.delta)
    });
}

/// The time to choke with its band at `(A, Q/Q_c)` sweeping the table (A from 2 to 100,
/// Q/Q_c from 1.001 to 5).
#[divan::bench]
fn choke_time_with_band(bencher: divan::Bencher) {
    let s = softfuse_surrogate::choke::ChokeSurrogate::embedded();
    let i = std::sync::atomic::AtomicUsize::new(0);
    bencher
        .with_inputs(move || {
            let k = i.fetch_add(1, std::sync::atomic::Ordering::Relaxed) % 1000;
            (
                2.0 + (k % 100) as f64 * 0.98,
                1.001 + (k / 100) as f64 * 0.44,
            )
        })
        .bench_values(|(a, r)| {
            s.choke_time(black_box(a), black_box(r))
                .map_or(0.0, |t| t.choke_time + t.error)
        });
}

/// The channel fuse's `C_ch(L/d, W/d)` with its band, over the wide channels of the table
/// (and the refusals of the narrow ones, which cost the same lookup).
#[divan::bench]
fn channel_constant(bencher: divan::Bencher) {
    let s = softfuse_surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .unwrap();
    let i = std::sync::atomic::AtomicUsize::new(0);
    bencher
        .with_inputs(|| {
            let k = i.fetch_add(1, std::sync::atomic::Ordering::Relaxed) % 400;
            (2.0 + (k % 20) as f64 * 2.4, 1.0 + (k / 20) as f64 * 2.4)
        })
        .bench_values(|(l, w)| {
            s.bonded(black_box(l), black_box(w))
                .map_or(0.0, |c| c.c_crit + c.error)
        });
}
