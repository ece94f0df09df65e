//! Reproduction of the source paper's claims (Bouhadjera et al., flow-induced choking of a
//! compliant Hele-Shaw cell) from the solver: what the paper states, checked to the
//! precision the paper states it.

use softfuse_solver::{Geometry, MeshSpec, SteadyProblem};

#[test]
fn central_deflection_depends_only_weakly_on_the_aspect_ratio() {
    // Fig. 2A: w_hat = w0/F against F for A = 4, 6, 8.57 are "almost indistinguishable".
    for flux in [0.79, 2.0] {
        let w0_over_f: Vec<f64> = [4.0, 6.0, 8.57]
            .iter()
            .map(|&a| {
                let p = SteadyProblem::new(Geometry::axisymmetric(a).unwrap(), MeshSpec::coarse())
                    .unwrap();
                let s = p.solve_at_flux(flux, None).unwrap();
                s.deflection[0] / flux
            })
            .collect();
        let (lo, hi) = w0_over_f
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), v| (l.min(*v), h.max(*v)));
        eprintln!("F = {flux}: w0/F = {w0_over_f:?}");
        assert!(
            lo > 0.0 && (hi - lo) / hi < 0.03,
            "spread {}",
            (hi - lo) / hi
        );
    }
}

#[test]
fn experimental_aspect_ratios_fold_below_the_unobserved_bulge_heights() {
    // Fig. 3: each branch turns back at a maximal flux; states with bulge >~ 0.7 b were
    // never observed (they lie beyond the fold). The fold lies at Q/Q_c* = O(1).
    for a in [4.0, 6.0, 8.57] {
        let fold = SteadyProblem::new(Geometry::axisymmetric(a).unwrap(), MeshSpec::coarse())
            .unwrap()
            .fold()
            .unwrap();
        eprintln!(
            "A = {a}: C = {:.4}, beta = {:.4}",
            fold.c_crit, fold.beta_crit
        );
        assert!(
            fold.beta_crit > 0.5 && fold.beta_crit < 0.75,
            "A = {a}: beta {}",
            fold.beta_crit
        );
        assert!(
            fold.c_crit > 1.0 && fold.c_crit < 3.0,
            "A = {a}: C {}",
            fold.c_crit
        );
    }
}

#[test]
fn the_small_water_device_chokes_at_tens_of_millilitres_per_minute() {
    // Fig. 4: R_o = 30 mm, d = 2 mm, b = 100 um, G = 880 Pa, water (1 mPa s).
    let (r_o, d, b, g, mu): (f64, f64, f64, f64, f64) = (30e-3, 2e-3, 100e-6, 880.0, 1e-3);
    let q_star = 2.0 * std::f64::consts::PI * g * b.powi(4) * r_o / (12.0 * mu * d * d);
    let fold = SteadyProblem::new(Geometry::axisymmetric(r_o / d).unwrap(), MeshSpec::coarse())
        .unwrap()
        .fold()
        .unwrap();
    let q_c_ml_min = fold.c_crit * q_star * 6e7;
    eprintln!(
        "Q_c* = {:.2} mL/min, C(15) = {:.4}, Q_c = {q_c_ml_min:.2} mL/min",
        q_star * 6e7,
        fold.c_crit
    );
    assert!(
        (10.0..80.0).contains(&q_c_ml_min),
        "Q_c = {q_c_ml_min} mL/min"
    );
}
