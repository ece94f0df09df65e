//! Time runs with divan, reusing factorised slabs: whole runs at A = 8.57 on the default
//! mesh to a steady state (Q/Q_c = 0.7) and to choking (1.05, 1.2) at the default
//! tolerance and at the quoted one (1e-5); one run on the closure mesh and one on the
//! fine mesh; a 10-point
//! characteristic; and one choke time with its error bar (`choke_time_with_error`: four
//! runs on the default and fine meshes).
//! `cargo bench -p softfuse-solver --bench transient`

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use divan::Bencher;
use softfuse_solver::transient::{
    ChokeStudy, Supply, TransientSettings, characteristic, choke_time_with_error, simulate,
};
use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

fn main() {
    divan::main();
}

fn cell(mesh: MeshSpec) -> (SteadyProblem, f64) {
    let problem = SteadyProblem::new(Geometry::axisymmetric(8.57).unwrap(), mesh).unwrap();
    let fc = problem.fold().unwrap().f_crit;
    (problem, fc)
}

/// `Q/Q_c`: 0.7 runs to a steady state, 1.05 and 1.2 to choking (default tolerance 3e-5).
#[divan::bench(args = [0.7, 1.05, 1.2], sample_count = 7, sample_size = 1)]
fn run_at_flux_ratio(bencher: Bencher, ratio: f64) {
    let (problem, fc) = cell(MeshSpec::default_mesh());
    bencher.bench_local(|| {
        simulate(
            &problem,
            Supply::Flux(ratio * fc),
            TransientSettings::default(),
        )
        .unwrap()
        .steps
    });
}

/// One run to choke at 1.05 Q_c at the default tolerance on the closure mesh (the coarse
/// mesh with the fine mesh's rim corner and surface: within 2e-4 of the converged choke
/// time).
#[divan::bench(sample_count = 7, sample_size = 1)]
fn run_on_the_closure_mesh(bencher: Bencher) {
    let (problem, fc) = cell(MeshSpec::closure());
    bencher.bench_local(|| {
        simulate(
            &problem,
            Supply::Flux(1.05 * fc),
            TransientSettings::default(),
        )
        .unwrap()
        .steps
    });
}

/// One run to choke at 1.05 Q_c at tolerance 1e-5 (the error-bar rule's), default and
/// fine mesh.
#[divan::bench(args = ["default", "fine"], sample_count = 5, sample_size = 1)]
fn choke_at_quoted_tolerance(bencher: Bencher, mesh: &str) {
    let (problem, fc) = cell(MeshSpec::parse(mesh).unwrap());
    let settings = TransientSettings {
        tolerance: 1e-5,
        ..Default::default()
    };
    bencher.bench_local(|| {
        simulate(&problem, Supply::Flux(1.05 * fc), settings)
            .unwrap()
            .steps
    });
}

/// `softfuse characteristic --aspect 8.57`'s ten overloads, one after another.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn ten_point_characteristic(bencher: Bencher) {
    let (problem, fc) = cell(MeshSpec::default_mesh());
    let ratios = [1.02, 1.05, 1.1, 1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0];
    bencher.bench_local(|| {
        characteristic(&problem, fc, &ratios, TransientSettings::default())
            .unwrap()
            .len()
    });
}

/// The choke time with its error bar at 1.05 Q_c (default and fine meshes).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn choke_time_with_its_error_bar(bencher: Bencher) {
    let (requested, requested_flux) = cell(MeshSpec::default_mesh());
    let (finer, finer_flux) = cell(MeshSpec::parse("fine").unwrap());
    let study = ChokeStudy {
        requested: &requested,
        requested_flux,
        finer: &finer,
        finer_flux,
    };
    bencher.bench_local(|| {
        choke_time_with_error(&study, 1.05, softfuse_solver::observe::unobserved)
            .unwrap()
            .choke_time
    });
}
