//! What a solve will cost, estimated from its mesh before anything is assembled, and the
//! budget it is checked against: peak memory and wall time of a fold (factorisation,
//! compliance, continuation). Every [`SteadyProblem`](crate::SteadyProblem) checks its mesh
//! here first, and studies check all their meshes before the first solve, so a run that
//! cannot fit is refused at once with the estimate and a remedy instead of failing after
//! minutes (or being killed by the operating system).
//!
//! The estimate is an envelope of measured folds (peak resident memory and wall time on
//! the 2-core reference machine; the cases and how they were taken are in
//! `docs/measurements.md`, and `tests::the_estimate_bounds_the_measured_cases` asserts that
//! the estimate bounds each). Memory: `10 MB + 2.2 kB` per unknown (the factor and the
//! assembly) `+ 48 B` per pair of surface nodes (the dense compliance and the Newton
//! matrices of the continuation). Time: `0.02 s + 1.8e-8 n^1.5` (assembly and
//! factorisation) `+ 6e-9 n_s^3` (the trailing-block inverse and the dense Newton
//! factorisations) `+ 7e-4 n_s` (the chord iterations and tangents per point) seconds,
//! with `n` unknowns and `n_s` surface nodes: the smallest such envelope that bounds every
//! measured case by about 1.2 times or more.

use crate::error::SolverError;
use crate::mesh::Mesh;

/// Large blocks straight from the operating system and back: glibc's `M_MMAP_THRESHOLD`
/// fixed at 1 MiB instead of its dynamic default. A solve frees and reallocates buffers
/// of one to a few MiB (right-hand-side batches, dense Newton matrices, faer's scratch),
/// which the dynamic threshold keeps in the heap after the first free, so the resident
/// memory stayed at about twice what a solve holds; the price is some time at large A
/// (fresh pages for every large block; `docs/measurements.md`). For binaries to call
/// first thing (the CLI and the TUI); a library embedded in another process (the Python
/// module) leaves its host's allocator alone. Elsewhere than glibc it does nothing.
pub fn return_large_blocks_to_the_system() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets an allocator parameter; binaries call it before any
    // thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
}

/// The estimated cost of a fold on one mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resources {
    pub unknowns: usize,
    pub surface_nodes: usize,
    /// Peak resident memory (bytes), an upper estimate.
    pub bytes: f64,
    /// Wall time on two cores (s), an upper estimate.
    pub seconds: f64,
}

impl Resources {
    /// The cost of a fold on `mesh` (a time run pays the same factorisation and
    /// compliance, then its own steps).
    pub fn of_fold(mesh: &Mesh) -> Self {
        let n = mesh.dof_estimate() as f64;
        let ns = (2 * mesh.n_s() + 1) as f64;
        Self {
            unknowns: mesh.dof_estimate(),
            surface_nodes: 2 * mesh.n_s() + 1,
            bytes: 10e6 + 2.2e3 * n + 48.0 * ns * ns,
            seconds: 0.02 + 1.8e-8 * n.powf(1.5) + 6e-9 * ns.powi(3) + 7e-4 * ns,
        }
    }
}

/// Limits on one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Peak memory (bytes).
    pub bytes: f64,
    /// Wall time (s).
    pub seconds: f64,
    /// Whether an error bar's two folds may run at once on two threads (see
    /// [`fold_with_error`](crate::convergence::fold_with_error)). At once, a fold with its
    /// error bar takes the time of the finer solve alone and holds both in memory; a run
    /// that must stay small (the TUI's, under 100 MB) solves them in turn.
    pub concurrent_pairs: bool,
}

impl Budget {
    /// The default: 4 GB and 10 minutes, well under the 24 GiB of the reference machine
    /// and far above any fold the mesh limit allows (A = 1000 on the finest accepted
    /// mesh is estimated at under a minute); it stops a runaway study, and a user's own
    /// budget, `--time-budget 30s`, says what waiting they accept.
    pub const DEFAULT: Budget = Budget {
        bytes: 4e9,
        seconds: 600.0,
        concurrent_pairs: true,
    };
}

thread_local! {
    /// The budget of the run on this thread (`None`: [`Budget::DEFAULT`]).
    static RUN_BUDGET: std::cell::Cell<Option<Budget>> = const { std::cell::Cell::new(None) };
}

/// The budget of the run this thread is part of ([`with_budget`]), else
/// [`Budget::DEFAULT`]. A run's budget is its own: two runs on two threads (two Python
/// calls at once) never see each other's.
pub fn budget() -> Budget {
    RUN_BUDGET.with(|b| b.get()).unwrap_or(Budget::DEFAULT)
}

/// Runs `run` with `b` as the budget of every solve it starts on this thread (and on the
/// threads it hands the budget to: [`scoped`] or [`adopt`] there), once `b` is checked.
/// The thread's previous budget is restored afterwards, also when `run` panics.
pub fn with_budget<R>(b: Budget, run: impl FnOnce() -> R) -> Result<R, SolverError> {
    for (name, v) in [("memory-budget", b.bytes), ("time-budget", b.seconds)] {
        if v.is_nan() || v <= 0.0 {
            return Err(SolverError::InvalidParameter {
                name,
                value: v,
                accepted: "a positive budget (inf: no limit)".into(),
            });
        }
    }
    Ok(scoped(b, run))
}

/// [`with_budget`] for a budget already checked (one read by [`budget`] on the thread
/// that spawns this one).
pub fn scoped<R>(b: Budget, run: impl FnOnce() -> R) -> R {
    struct Restore(Option<Budget>);
    impl Drop for Restore {
        fn drop(&mut self) {
            RUN_BUDGET.with(|cell| cell.set(self.0));
        }
    }
    let _restore = Restore(RUN_BUDGET.with(|cell| cell.replace(Some(b))));
    run()
}

/// Makes `b` this thread's budget from now on: for the worker threads of a run's own pool
/// (their start handler), which live only as long as the run.
pub fn adopt(b: Budget) {
    RUN_BUDGET.with(|cell| cell.set(Some(b)));
}

/// The estimate for `mesh`, or [`SolverError::OverBudget`] when it exceeds the budget.
pub fn check(mesh: &Mesh) -> Result<Resources, SolverError> {
    check_within(mesh, budget())
}

/// The estimate for `mesh`, or [`SolverError::OverBudget`] when it exceeds `b`.
pub fn check_within(mesh: &Mesh, b: Budget) -> Result<Resources, SolverError> {
    let r = Resources::of_fold(mesh);
    let over = |what: &'static str, estimate: String, limit: String| SolverError::OverBudget {
        what,
        message: format!(
            "mesh {} at A = {} ({} unknowns): estimated {estimate}, over the {what} budget of {limit}: take a coarser --mesh (or a smaller A), or raise the budget with --{what}-budget",
            mesh.spec.label(),
            mesh.geometry.aspect(),
            r.unknowns
        ),
    };
    if r.bytes > b.bytes {
        return Err(over("memory", megabytes(r.bytes), megabytes(b.bytes)));
    }
    if r.seconds > b.seconds {
        return Err(over(
            "time",
            format!("{:.0} s", r.seconds),
            format!("{:.0} s", b.seconds),
        ));
    }
    Ok(r)
}

pub(crate) fn megabytes(bytes: f64) -> String {
    if bytes >= 1e9 {
        format!("{:.1} GB", bytes / 1e9)
    } else {
        format!("{:.0} MB", bytes / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Geometry, Grading, MeshSpec};

    fn mesh(a: f64, spec: MeshSpec) -> Mesh {
        Mesh::new(
            Geometry::axisymmetric(a).expect("valid A"),
            spec,
            &Grading::default(),
        )
        .expect("a valid mesh")
    }

    #[test]
    fn two_runs_at_once_each_keep_their_own_budget() {
        let tight = Budget {
            bytes: 1e6,
            seconds: 1.0,
            ..Budget::DEFAULT
        };
        let loose = Budget {
            bytes: 1e12,
            seconds: f64::INFINITY,
            ..Budget::DEFAULT
        };
        let small = mesh(8.57, MeshSpec::coarse());
        // Both runs set their budget, then wait for each other, then check the same mesh:
        // with one process-wide budget the later setting would win for both.
        let barrier = std::sync::Barrier::new(2);
        let outcomes: Vec<bool> = std::thread::scope(|scope| {
            let runs: Vec<_> = [tight, loose]
                .into_iter()
                .map(|b| {
                    let (barrier, small) = (&barrier, &small);
                    scope.spawn(move || {
                        with_budget(b, || {
                            barrier.wait();
                            assert_eq!(budget(), b);
                            // A thread the run spawns starts with the default; handed
                            // on, it has the run's.
                            let inner = budget();
                            std::thread::scope(|s| {
                                s.spawn(|| assert_eq!(budget(), Budget::DEFAULT));
                                s.spawn(|| scoped(inner, || assert_eq!(budget(), b)));
                            });
                            check(small).is_ok()
                        })
                        .expect("a valid budget")
                    })
                })
                .collect();
            runs.into_iter()
                .map(|r| r.join().expect("no panic"))
                .collect()
        });
        assert_eq!(outcomes, [false, true]);
        // Outside a run: the default.
        assert_eq!(budget(), Budget::DEFAULT);
        assert!(
            with_budget(
                Budget {
                    bytes: -1.0,
                    ..loose
                },
                || ()
            )
            .is_err()
        );
    }

    #[test]
    fn the_estimate_bounds_the_measured_cases() {
        // (A, mesh, peak RSS in MB, wall in s) measured as docs/measurements.md says.
        let (coarse, default) = (MeshSpec::coarse(), MeshSpec::default_mesh());
        let (fine, xfine) = (coarse.refined(2), coarse.refined(3));
        for (geometry, spec, mb, s) in [
            (Geometry::axisymmetric(0.5), fine, 67.0, 0.22),
            (Geometry::axisymmetric(0.5), xfine, 266.0, 1.07),
            (Geometry::axisymmetric(8.57), default, 13.0, 0.03),
            (Geometry::axisymmetric(8.57), fine, 34.0, 0.11),
            (Geometry::axisymmetric(8.57), xfine, 131.0, 0.55),
            (Geometry::axisymmetric(30.0), fine, 50.0, 0.27),
            (Geometry::axisymmetric(200.0), default, 25.0, 0.20),
            (Geometry::axisymmetric(200.0), fine, 85.0, 0.71),
            (Geometry::axisymmetric(200.0), xfine, 360.0, 4.05),
            (Geometry::axisymmetric(1000.0), coarse, 12.0, 0.17),
            (Geometry::axisymmetric(1000.0), default, 32.0, 0.25),
            (Geometry::axisymmetric(1000.0), fine, 115.0, 1.19),
            (Geometry::axisymmetric(1000.0), xfine, 496.0, 6.93),
            (
                Geometry::boundary_layer(crate::mesh::DEFAULT_FAR_FIELD_LENGTH),
                fine,
                29.0,
                0.09,
            ),
            (
                Geometry::boundary_layer(crate::mesh::DEFAULT_FAR_FIELD_LENGTH),
                xfine,
                111.0,
                0.45,
            ),
        ] {
            let g = geometry.expect("a valid geometry");
            let r = Resources::of_fold(&Mesh::new(g, spec, &Grading::default()).expect("a mesh"));
            let a = g.aspect();
            assert!(r.bytes >= mb * 1e6, "A = {a}: {} < {mb} MB", r.bytes / 1e6);
            assert!(r.seconds >= s, "A = {a}: {} < {s} s", r.seconds);
        }
    }

    #[test]
    fn over_the_budget_is_refused_with_the_estimate() {
        // A = 1000 at mapped spacing 0.1: 957 surface nodes, estimated 6.6 s and 287 MB.
        let big = mesh(1000.0, MeshSpec::parse("0.1").expect("a spacing"));
        let tight = Budget {
            bytes: 4e9,
            seconds: 5.0,
            ..Budget::DEFAULT
        };
        let e = check_within(&big, tight).unwrap_err().to_string();
        assert!(
            e.contains("estimated 7 s") && e.contains("time budget of 5 s"),
            "{e}"
        );
        assert!(e.contains("--mesh") && e.contains("--time-budget"), "{e}");
        let small = Budget {
            bytes: 200e6,
            seconds: 600.0,
            ..Budget::DEFAULT
        };
        let e = check_within(&big, small).unwrap_err().to_string();
        assert!(
            e.contains("estimated 287 MB") && e.contains("--memory-budget"),
            "{e}"
        );
        // The default budget lets through every mesh the unknown limit accepts.
        assert!(check_within(&big, Budget::DEFAULT).is_ok());
        assert!(check(&mesh(8.57, MeshSpec::default_mesh())).is_ok());
    }
}
