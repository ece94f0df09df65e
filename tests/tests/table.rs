//! The committed table against the solver: spot values re-solved on a coarse mesh (CI
//! never regenerates the whole table), and the table's own default-mesh column
//! reproduced exactly, so the table is what `softfuse table` writes today.

use softfuse_solver::{FoldResult, Geometry, MeshSpec, SteadyProblem};
use softfuse_surrogate::Surrogate;

/// The coarse mesh's error is estimated from its difference to the default mesh: with the
/// observed orders of the convergence studies (3 to 5), `|C_coarse - C_exact|` is at most
/// `1/(1 - 2^-p) <= 1.15` times `|C_coarse - C_default|`; 1.25 leaves room. Measured
/// coarse errors against the table: 4.4e-3 (A = 3), 2.0e-3 (A = 30).
const COARSE_ERROR_FACTOR: f64 = 1.25;

fn row(aspect: f64) -> softfuse_surrogate::data::table::CriticalRow {
    *Surrogate::embedded()
        .rows()
        .iter()
        .find(|r| r.aspect == aspect)
        .expect("a tabulated aspect ratio")
}

/// The fold at `aspect` on the coarse and the default mesh.
fn coarse_and_default(aspect: f64) -> (FoldResult, FoldResult) {
    let g = Geometry::axisymmetric(aspect).unwrap();
    let fold = |spec| SteadyProblem::new(g, spec).unwrap().fold().unwrap();
    (fold(MeshSpec::coarse()), fold(MeshSpec::default_mesh()))
}

#[test]
fn coarse_spot_solves_agree_with_the_table_within_the_coarse_error() {
    for aspect in [3.0, 30.0] {
        let r = row(aspect);
        let (coarse, default) = coarse_and_default(aspect);
        let known = COARSE_ERROR_FACTOR * (coarse.c_crit - default.c_crit).abs() + r.c_err;
        let off = (coarse.c_crit - r.c_crit).abs();
        assert!(
            off <= known,
            "A = {aspect}: coarse {} vs table {} (off {off:.2e}, known error {known:.2e})",
            coarse.c_crit,
            r.c_crit
        );
        // The check has teeth: the coarse mesh is visibly off, by more than the table's
        // own error bar, and the error estimate is not inflated beyond it.
        assert!(off > 4.0 * r.c_err, "A = {aspect}: coarse within {off:.2e}");
        assert!(
            known < 2.0 * off,
            "A = {aspect}: estimate {known:.2e} vs {off:.2e}"
        );
    }
}

/// Below the table the surrogate serves the deep-slab limit `C = K/A^2`: a coarse solve at
/// A = 0.3 (inside the solver's range, below the table) agrees with it within the coarse
/// error, like the spot values above.
#[test]
fn the_deep_slab_limit_matches_a_solve_below_the_table() {
    let s = Surrogate::embedded();
    let aspect = 0.3;
    let (coarse, default) = coarse_and_default(aspect);
    let limit = s.critical_constant(aspect).unwrap();
    let known = COARSE_ERROR_FACTOR * (coarse.c_crit - default.c_crit).abs() + limit.error;
    let off = (coarse.c_crit - limit.value).abs();
    eprintln!(
        "A = 0.3: coarse {:.6}, default {:.6}, limit {:.6} +/- {:.1e} (C A^2 = {:.6})",
        coarse.c_crit,
        default.c_crit,
        limit.value,
        limit.error,
        limit.value * aspect * aspect
    );
    assert!(off <= known, "off {off:.2e}, known {known:.2e}");
    // And the default mesh, far closer, lies inside the limit's own band plus its error.
    assert!(
        (default.c_crit - limit.value).abs()
            <= limit.error + (coarse.c_crit - default.c_crit).abs() / 8.0
    );
}

#[test]
fn default_mesh_reproduces_the_tables_error_column() {
    // c_err = |C_default - C_fine|; the default-mesh value is in the file as c_default.
    let text = softfuse_surrogate::data::files::CRITICAL_CONSTANT_CSV;
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "c_default").unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("4,"))
        .expect("A = 4 is tabulated");
    let c_default: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
    let fold = SteadyProblem::new(
        Geometry::axisymmetric(4.0).unwrap(),
        MeshSpec::default_mesh(),
    )
    .unwrap()
    .fold()
    .unwrap();
    assert!(
        (fold.c_crit - c_default).abs() < 1e-8 * c_default,
        "solver {} vs table {c_default}",
        fold.c_crit
    );
    let r = row(4.0);
    assert!((r.c_err - (c_default - r.c_crit).abs()).abs() < 1e-3 * r.c_err);
}

#[test]
fn the_surrogate_predicts_an_untabulated_aspect_ratio() {
    // A = 11 lies between rows (10, 12): the surrogate against a default-mesh solve,
    // within the surrogate's band plus the default mesh's own error.
    let s = Surrogate::embedded();
    let e = s.critical_constant(11.0).unwrap();
    let fold = SteadyProblem::new(
        Geometry::axisymmetric(11.0).unwrap(),
        MeshSpec::default_mesh(),
    )
    .unwrap()
    .fold()
    .unwrap();
    let default_err = 1e-4 * fold.c_crit; // measured: 4e-5 .. 8e-5 relative for A >= 4
    assert!(
        (e.value - fold.c_crit).abs() <= e.error + default_err,
        "surrogate {} +/- {} vs solver {}",
        e.value,
        e.error,
        fold.c_crit
    );
}

/// The `L B L^T` path folds exactly where the sparse LU that generated the
/// table folded: the default-mesh constant `c_default` of the file (written with 10
/// decimals by the LU path) is reproduced to 1e-10 relative across A and in 2D.
#[test]
fn the_factorisation_leaves_the_default_mesh_fold_unchanged() {
    let text = softfuse_surrogate::data::files::CRITICAL_CONSTANT_CSV;
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "c_default").unwrap();
    for (prefix, geometry) in [
        ("0.5,", Geometry::axisymmetric(0.5)),
        ("8.57,", Geometry::axisymmetric(8.57)),
        ("200,", Geometry::axisymmetric(200.0)),
        (
            "inf,",
            Geometry::boundary_layer(softfuse_solver::mesh::DEFAULT_FAR_FIELD_LENGTH),
        ),
    ] {
        let line = text
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("{prefix} is tabulated"));
        let c_default: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        let fold = SteadyProblem::new(geometry.unwrap(), MeshSpec::default_mesh())
            .unwrap()
            .fold()
            .unwrap();
        let rel = (fold.c_crit - c_default).abs() / c_default;
        assert!(
            rel < 1e-10,
            "{prefix} solver {} vs table {c_default}: {rel:.2e}",
            fold.c_crit
        );
    }
}

/// The time-to-choke surrogate against fresh runs at untabulated aspect ratios and
/// overloads (between the table's rows in both A and Q/Q_c): the solver's choke time with
/// its error bar (`choke_time_with_error` on the default and fine meshes, the table's
/// rule) and the surrogate's value agree within the two bands combined.
#[test]
fn the_time_to_choke_surrogate_matches_fresh_runs_between_its_rows() {
    use softfuse_solver::transient::{ChokeStudy, choke_time_with_error};
    let s = softfuse_surrogate::choke::ChokeSurrogate::embedded();
    for (aspect, ratio) in [(6.2, 1.3), (23.5, 1.04)] {
        assert!(
            s.rows()
                .iter()
                .all(|r| r.aspect != aspect && r.flux_ratio != ratio)
        );
        let g = Geometry::axisymmetric(aspect).unwrap();
        let requested = SteadyProblem::new(g, MeshSpec::default_mesh()).unwrap();
        let finer = SteadyProblem::new(g, MeshSpec::default_mesh().refined(1)).unwrap();
        let study = ChokeStudy {
            requested_flux: requested.fold().unwrap().f_crit,
            requested: &requested,
            finer_flux: finer.fold().unwrap().f_crit,
            finer: &finer,
        };
        let solver =
            choke_time_with_error(&study, ratio, softfuse_solver::observe::unobserved).unwrap();
        let sur = s.choke_time(aspect, ratio).unwrap();
        let off = (sur.choke_time - solver.choke_time).abs();
        eprintln!(
            "A = {aspect}, {ratio} Q_c: surrogate {:.6} ± {:.1e}, solver {:.6} ± {:.1e}: off {off:.1e} ({:.1e} relative)",
            sur.choke_time,
            sur.error,
            solver.choke_time,
            solver.error,
            off / solver.choke_time
        );
        assert!(
            off <= sur.error + solver.error,
            "A = {aspect}, {ratio}: off {off}"
        );
    }
}
