//! What a solve will cost, estimated from its mesh before anything is assembled, and the
//! budget it is checked against: peak memory and wall time of a fold (factorisation,
//! compliance, continuation). Every [`SteadyProblem`](crate::SteadyProblem) checks its mesh
//! here first, and studies check all their meshes before the first solve, so a run that
//! cannot fit is refused at once with the estimate and a remedy instead of failing after
//! minutes (or being killed by the operating system).
//!
//! The estimate is an envelope of measurements (`/usr/bin/time -v softfuse fold --no-error`
//! on this project's 2-core, 24 GiB reference machine, solver 0.1; README "Resources"):
//!
//! | A | mesh | unknowns | surface nodes | peak RSS | estimate | wall | estimate |
//! |---|---|---|---|---|---|---|---|
//! | 0.5 | fine | 36,154 | 203 | 735 MB | 935 MB | 1.81 s | 1.98 s |
//! | 8.57 | default | 4,993 | 105 | 34 MB | 155 MB | 0.10 s | 0.17 s |
//! | 8.57 | fine | 18,226 | 207 | 235 MB | 487 MB | 0.66 s | 0.88 s |
//! | 200 | default | 29,313 | 617 | 374 MB | 772 MB | 3.4 s | 5.4 s |
//! | 200 | fine | 108,514 | 1,233 | 1,103 MB | 2,779 MB | 17.4 s | 41 s |
//! | 1000 | default | 130,678 | 2,751 | 784 MB | 3,479 MB | 266 s | 337 s |
//!
//! (unknowns before the essential conditions are eliminated.)
//!
//! Memory: `30 MB + 25 kB` per unknown `+ 24 B` per pair of surface nodes (the factor's
//! fill per unknown measured between 7 and 21 kB; the dense compliance and the Newton
//! matrices of the continuation). Time: `0.05 s + 2.2e-7 n^1.5` (sparse LU) `+ 4e-8 n
//! n_s` (one pair of triangular solves per surface node) `+ 1.5e-8 n_s^3` (dense Newton
//! solves of the continuation) seconds, with `n` unknowns and `n_s` surface nodes. Both
//! bound every measured case (memory by 1.3 to 4.6 times, time by 1.1 to 2.4 times); a
//! faster solver must move these numbers with it.

use crate::error::SolverError;
use crate::mesh::Mesh;
use std::sync::atomic::{AtomicU64, Ordering};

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
            bytes: 30e6 + 25e3 * n + 24.0 * ns * ns,
            seconds: 0.05 + 2.2e-7 * n.powf(1.5) + 4e-8 * n * ns + 1.5e-8 * ns.powi(3),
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
        for (a, spec, mb, s) in [
            (0.5, MeshSpec::refined(&MeshSpec::coarse(), 2), 735.0, 1.81),
            (8.57, MeshSpec::default_mesh(), 34.4, 0.10),
            (8.57, MeshSpec::refined(&MeshSpec::coarse(), 2), 235.0, 0.66),
            (200.0, MeshSpec::default_mesh(), 374.0, 3.36),
            (
                200.0,
                MeshSpec::refined(&MeshSpec::coarse(), 2),
                1103.0,
                17.4,
            ),
            (1000.0, MeshSpec::default_mesh(), 784.0, 266.0),
        ] {
            let r = Resources::of_fold(&mesh(a, spec));
            assert!(r.bytes >= mb * 1e6, "A = {a}: {} < {mb} MB", r.bytes / 1e6);
            assert!(r.seconds >= s, "A = {a}: {} < {s} s", r.seconds);
        }
    }

    #[test]
    fn over_the_budget_is_refused_with_the_estimate() {
        let big = mesh(100.0, MeshSpec::refined(&MeshSpec::coarse(), 3));
        let e = check(&big).unwrap_err().to_string();
        assert!(
            e.contains("estimated") && e.contains("GB") && e.contains("memory budget"),
            "{e}"
        );
        assert!(e.contains("--mesh") && e.contains("--memory-budget"), "{e}");
        assert!(check(&mesh(8.57, MeshSpec::default_mesh())).is_ok());
    }
}
