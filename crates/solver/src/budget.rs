//! What a solve will cost, estimated from its mesh before anything is assembled, and the
//! budget it is checked against: peak memory and wall time of a fold (factorisation,
//! compliance, continuation). Every [`SteadyProblem`](crate::SteadyProblem) checks its mesh
//! here first, and studies check all their meshes before the first solve, so a run that
//! cannot fit is refused at once with the estimate and a remedy instead of failing after
//! minutes (or being killed by the operating system).
//!
//! The estimate is an envelope of measurements (`/usr/bin/time -v softfuse fold --mesh M
//! --no-error` on this project's 2-core, 24 GiB reference machine, medians of 3 to 5 runs
//! where under 2 s; with the `L B L^T` factorisation of `elastic`, its lower-triangle
//! assembly, the structured Newton Jacobian and chord correctors of `steady`, and the
//! binary's [`return_large_blocks_to_the_system`]):
//!
//! | A | mesh | unknowns | surface nodes | peak RSS | estimate | wall | estimate |
//! |---|---|---|---|---|---|---|---|
//! | 0.5 | fine | 36,154 | 203 | 66 MB | 325 MB | 0.33 s | 1.69 s |
//! | 0.5 | xfine | 142,082 | 407 | 266 MB | 1,192 MB | 1.45 s | 12.65 s |
//! | 8.57 | default | 4,993 | 105 | 13 MB | 72 MB | 0.04 s | 0.17 s |
//! | 8.57 | fine | 18,226 | 207 | 33 MB | 182 MB | 0.16 s | 0.82 s |
//! | 8.57 | xfine | 73,890 | 415 | 131 MB | 647 MB | 0.85 s | 6.06 s |
//! | 200 | default | 29,313 | 617 | 49 MB | 322 MB | 0.58 s | 5.53 s |
//! | 200 | fine | 108,514 | 1,233 | 189 MB | 1,126 MB | 3.95 s | 41.8 s |
//! | 1000 | coarse | 34,378 | 1,375 | 159 MB | 589 MB | 5.41 s | 43.1 s |
//! | inf | fine | 15,234 | 173 | 28 MB | 156 MB | 0.09 s | 0.60 s |
//!
//! (re-measured after the nested-dissection order and the trailing-block compliance of
//! `elastic`; medians of 3.)
//! (unknowns before the essential conditions are eliminated.) Memory: `30 MB + 8 kB` per
//! unknown (the factor) `+ 150 B` per pair of surface nodes (the dense compliance, its
//! columns in flight and the Newton matrices of the continuation). Time: `0.05 s +
//! 1.5e-7 n^1.5` (factorisation) `+ 6e-8 n n_s` (one pair of triangular solves per
//! surface node) `+ 1.5e-8 n_s^3 + 2e-4 n_s` (the dense Newton solves of the
//! continuation) seconds, with `n` unknowns and `n_s` surface nodes. Both bound every
//! measured case (memory by 3.7 to 6.6 times, time by 4 to 11 times: the formulas were
//! fitted to the slower solver before these changes and are kept as safe upper bounds;
//! refitting them is left to the stop that makes the large-A solve linear in A).
//! `budget::tests` holds the measurements.

use crate::error::SolverError;
use crate::mesh::Mesh;
use std::sync::atomic::{AtomicU64, Ordering};

/// Large blocks straight from the operating system and back: glibc's `M_MMAP_THRESHOLD`
/// fixed at 1 MiB instead of its dynamic default. A solve frees and reallocates buffers
/// of one to a few MiB (right-hand-side batches, dense Newton matrices, faer's scratch),
/// which the dynamic threshold keeps in the heap after the first free, so the resident
/// memory stayed at about twice what a solve holds. Measured (`/usr/bin/time -v`, medians
/// of 7): `fold --aspect 8.57` with its error bar, peak RSS 71 MB -> 37 MB; `fold
/// --aspect 200 --no-error`, 132 MB -> 45 MB; for up to ~15 % more time at large A (fresh
/// pages for every large block). For binaries to call first thing (the CLI and the TUI);
/// a library embedded in another process (the Python module) leaves its host's allocator
/// alone. Elsewhere than glibc it does nothing.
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
            bytes: 30e6 + 8e3 * n + 150.0 * ns * ns,
            seconds: 0.05 + 1.5e-7 * n.powf(1.5) + 6e-8 * n * ns + 1.5e-8 * ns.powi(3) + 2e-4 * ns,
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
}

impl Budget {
    /// The default: 4 GB and 10 minutes, well under the 24 GiB of the reference machine
    /// and long enough for a fold at A = 1000 on the default mesh (about 4.5 minutes).
    pub const DEFAULT: Budget = Budget {
        bytes: 4e9,
        seconds: 600.0,
    };
}

static BUDGET_BYTES: AtomicU64 = AtomicU64::new(0);
static BUDGET_SECONDS: AtomicU64 = AtomicU64::new(0);

/// The budget every solve of this process is checked against ([`Budget::DEFAULT`] unless
/// [`set_budget`] said otherwise).
pub fn budget() -> Budget {
    let read = |a: &AtomicU64, default: f64| match a.load(Ordering::Relaxed) {
        0 => default,
        bits => f64::from_bits(bits),
    };
    Budget {
        bytes: read(&BUDGET_BYTES, Budget::DEFAULT.bytes),
        seconds: read(&BUDGET_SECONDS, Budget::DEFAULT.seconds),
    }
}

/// Sets the budget of every later solve in this process (infinite values: no limit).
pub fn set_budget(b: Budget) -> Result<(), SolverError> {
    for (name, v) in [("memory-budget", b.bytes), ("time-budget", b.seconds)] {
        if v.is_nan() || v <= 0.0 {
            return Err(SolverError::InvalidParameter {
                name,
                value: v,
                accepted: "a positive budget (inf: no limit)".into(),
            });
        }
    }
    BUDGET_BYTES.store(b.bytes.to_bits(), Ordering::Relaxed);
    BUDGET_SECONDS.store(b.seconds.to_bits(), Ordering::Relaxed);
    Ok(())
}

/// The estimate for `mesh`, or [`SolverError::OverBudget`] when it exceeds the budget.
pub fn check(mesh: &Mesh) -> Result<Resources, SolverError> {
    let r = Resources::of_fold(mesh);
    let b = budget();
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

fn megabytes(bytes: f64) -> String {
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
    fn the_estimate_bounds_the_measured_cases() {
        // (A, mesh, peak RSS in MB, wall in s) measured as in the module comment.
        let (coarse, default) = (MeshSpec::coarse(), MeshSpec::default_mesh());
        let (fine, xfine) = (coarse.refined(2), coarse.refined(3));
        for (geometry, spec, mb, s) in [
            (Geometry::axisymmetric(0.5), fine, 66.0, 0.33),
            (Geometry::axisymmetric(0.5), xfine, 266.0, 1.45),
            (Geometry::axisymmetric(8.57), default, 13.0, 0.04),
            (Geometry::axisymmetric(8.57), fine, 33.0, 0.16),
            (Geometry::axisymmetric(8.57), xfine, 131.0, 0.85),
            (Geometry::axisymmetric(200.0), default, 49.0, 0.58),
            (Geometry::axisymmetric(200.0), fine, 189.0, 3.95),
            (Geometry::axisymmetric(1000.0), coarse, 159.0, 5.41),
            (
                Geometry::boundary_layer(crate::mesh::DEFAULT_FAR_FIELD_LENGTH),
                fine,
                28.0,
                0.09,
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
        // A = 1000 at mapped spacing 0.2: about 3,400 surface nodes, beyond ten minutes.
        let big = mesh(1000.0, MeshSpec::parse("0.2").expect("a spacing"));
        let e = check(&big).unwrap_err().to_string();
        assert!(
            e.contains("estimated") && e.contains("time budget of 600 s"),
            "{e}"
        );
        assert!(e.contains("--mesh") && e.contains("--time-budget"), "{e}");
        assert!(check(&mesh(8.57, MeshSpec::default_mesh())).is_ok());
    }
}
