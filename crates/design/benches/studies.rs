//! In-process cost of the parameter studies: 10^5 sampled designs through the surrogate
//! and a 31-point sweep (each point a full query). `cargo bench -p softfuse-design --bench
//! studies`

use softfuse_design::sampling::{SampleSpec, sample};
use softfuse_design::sweep::{parse_axis, sweep};
use softfuse_design::{Query, evaluate, surrogate};

fn main() {
    divan::main();
}

fn query() -> Query {
    let mut q = Query::default();
    q.apply_preset(softfuse_design::materials::preset("pnas-small").expect("preset"));
    q.flux = Some(24e-6 / 60.0);
    softfuse_design::query::add_tolerances(&mut q, "gap=normal:2um, modulus=10%, radius=0.5mm")
        .expect("tolerances");
    q
}

/// 10^5 designs drawn within three tolerances, Q_c of each, the statistics and indices.
#[divan::bench(sample_count = 21, sample_size = 1)]
fn samples_100k() {
    let s = surrogate::Surrogates::embedded();
    let ev = evaluate(&query(), s).expect("design");
    let band = ev.band.as_ref().expect("band");
    let z = sample(
        &ev.design,
        &band.tolerances,
        None,
        Some(band),
        Some(24e-6 / 60.0),
        SampleSpec {
            samples: 100_000,
            seed: 1,
        },
        s,
    )
    .expect("sampled");
    divan::black_box(z);
}

/// 31 gaps, log-spaced, each a whole query with the operating point and the worst case.
#[divan::bench(sample_count = 51, sample_size = 1)]
fn sweep_31_points() {
    let s = surrogate::Surrogates::embedded();
    let axes = [parse_axis("gap=50um..200um", 31, true).expect("axis")];
    divan::black_box(sweep(&query(), &axes, s).expect("sweep"));
}
