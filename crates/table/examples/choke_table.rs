//! Bootstraps `data/choke_time.csv` without the CLI (whose surrogate embeds that very
//! file, so it cannot build before the file exists): the same `ChokeRun` as
//! `softfuse table --choke`, on the default mesh, written to the directory given
//! (default `data`).
//! `cargo run --release -p softfuse-table --example choke_table -- data`

// An example unwraps: a failure should stop it on the spot.
#![allow(clippy::unwrap_used)]

fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| "data".into());
    let run = softfuse_table::choke::ChokeRun::new(softfuse_solver::MeshSpec::default_mesh());
    let tables = run
        .run(|p: &softfuse_table::Progress| {
            eprintln!(
                "[{:>3}/{}] {} ({:.2} s, {:.1} s elapsed)",
                p.done, p.total, p.summary, p.seconds, p.elapsed
            );
            true
        })
        .unwrap();
    for path in tables.write(std::path::Path::new(&out)).unwrap() {
        println!("{}", path.display());
    }
}
