//! The error bar's pair of folds (`convergence::fold_with_error`): run at once on
//! two threads, or one after the other when the budget cannot hold both, it gives the same
//! folds bit for bit, the requested mesh's that of the mesh solved alone and the
//! reference's (warm-started at the first fold) that of its mesh solved alone to 1e-10; the
//! observer sees both solves' events on the caller's thread and can stop them.
//!
//! One test function: the folds are shared by its cases.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::budget::{self, Budget, Resources};
use softfuse_solver::convergence::{PairProgress, fold_with_error};
use softfuse_solver::{Geometry, Grading, Mesh, MeshSpec, Slab, SolverError, SteadyProblem};

fn run(geometry: Geometry, spec: MeshSpec) -> (Vec<usize>, [f64; 2]) {
    let mut stages = Vec::new();
    let pair = fold_with_error(
        geometry,
        Slab::INCOMPRESSIBLE,
        spec,
        |e: &PairProgress<'_>| {
            if let PairProgress::Branch { stage, .. } = e {
                stages.push(*stage);
            }
            true
        },
    )
    .unwrap();
    (stages, [pair.fold.c_crit, pair.reference.c_crit])
}

#[test]
fn the_pair_is_the_two_folds_solved_alone_at_once_or_in_turn() {
    let geometry = Geometry::axisymmetric(8.57).unwrap();
    let (coarse, default) = (MeshSpec::coarse(), MeshSpec::default_mesh());
    let alone = [
        SteadyProblem::new(geometry, coarse)
            .unwrap()
            .fold()
            .unwrap()
            .c_crit,
        SteadyProblem::new(geometry, default)
            .unwrap()
            .fold()
            .unwrap()
            .c_crit,
    ];

    // At once (the default budget holds both).
    let (stages, together) = run(geometry, coarse);
    assert_eq!(together[0], alone[0], "concurrent pair, requested mesh");
    let warm_change = (together[1] - alone[1]).abs() / alone[1];
    assert!(
        warm_change < 1e-10,
        "warm-started reference: {warm_change:e}"
    );
    assert!(stages.contains(&1) && stages.contains(&2), "{stages:?}");

    // Stopped at the first branch point relayed: both solves end, the result says so.
    let mut seen = 0;
    let stopped = fold_with_error(
        geometry,
        Slab::INCOMPRESSIBLE,
        coarse,
        |e: &PairProgress<'_>| {
            if matches!(e, PairProgress::Branch { .. }) {
                seen += 1;
            }
            seen == 0
        },
    );
    assert!(
        matches!(stopped, Err(SolverError::Cancelled)),
        "{stopped:?}"
    );
    // How many points each solve passes before it sees the stop depends on when the
    // caller's thread relays the first event (a loaded machine can let a whole fold run
    // first), so only the outcome is checked, not a count; `seen` is at least the one.
    assert!(seen >= 1);

    // A budget that holds either solve but not both: one after the other, same values.
    let cost =
        |spec| Resources::of_fold(&Mesh::new(geometry, spec, &Grading::default()).unwrap()).bytes;
    let (a, b) = (cost(coarse), cost(default));
    let (stages, in_turn) = budget::with_budget(
        Budget {
            bytes: 0.5 * (a.max(b) + a + b),
            seconds: f64::INFINITY,
            ..Budget::DEFAULT
        },
        || run(geometry, coarse),
    )
    .unwrap();
    assert_eq!(in_turn, together, "sequential pair");
    let in_turn_first = |stages: &[usize]| {
        let first_of_two = stages.iter().position(|s| *s == 2).unwrap();
        stages[first_of_two..].iter().all(|s| *s == 2)
    };
    assert!(
        in_turn_first(&stages),
        "in turn, every stage-1 point comes first: {stages:?}"
    );

    // A run whose budget forbids the pair at once (the TUI's) solves in turn though the
    // memory would hold both; a run on another thread keeps the default.
    let (stages, forbidden) = budget::with_budget(
        Budget {
            concurrent_pairs: false,
            ..Budget::DEFAULT
        },
        || {
            let other = std::thread::spawn(|| budget::budget().concurrent_pairs);
            assert!(
                other.join().unwrap(),
                "another thread's run keeps its own budget"
            );
            run(geometry, coarse)
        },
    )
    .unwrap();
    assert_eq!(forbidden, together, "pair in turn by the budget's rule");
    assert!(
        in_turn_first(&stages),
        "in turn, every stage-1 point comes first: {stages:?}"
    );
}
