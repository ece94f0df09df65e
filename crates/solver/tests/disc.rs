//! Lubrication on the disc with an off-centre source (`disc`): the rigid-gap
//! closed form (method of images) and its rim flux (the Poisson kernel), and the finite
//! volumes converging to them at second order.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::disc::{PolarGrid, rigid_gap_pressure, rigid_gap_rim_flux, solve_disc};
use std::f64::consts::PI;

/// A smooth radial bump of radius `r_in` about `(x0, 0)` (any normalisation: the solver
/// rescales it to the total flux).
fn bump(x0: f64, r_in: f64) -> impl Fn(f64, f64) -> f64 {
    move |x, y| {
        let rho2 = ((x - x0).powi(2) + y * y) / (r_in * r_in);
        if rho2 < 1.0 {
            (1.0 - rho2).powi(2)
        } else {
            0.0
        }
    }
}

/// `n_r` equal radial intervals to `a`, `angles` angular ones.
fn uniform(a: f64, n_r: i32, angles: usize) -> PolarGrid {
    PolarGrid {
        radii: (0..=n_r)
            .map(|i| a * f64::from(i) / f64::from(n_r))
            .collect(),
        angles,
    }
}

/// The image solution vanishes on the rim, tends to the central `F ln(A/r)` as the offset
/// goes to zero, and its rim flux integrates to `2 pi F`.
#[test]
fn the_image_solution_is_the_rigid_gap_pressure() {
    let (a, f) = (4.0, 1.7);
    for e in [0.4, 1.2, 2.8] {
        for k in 0..12 {
            let t = 2.0 * PI * f64::from(k) / 12.0;
            let p = rigid_gap_pressure(a, e, f, a * t.cos(), a * t.sin());
            assert!(p.abs() < 1e-12, "e = {e}: P = {p:e} on the rim");
        }
        let n = 4000;
        let total: f64 = (0..n)
            .map(|k| rigid_gap_rim_flux(a, e, f, 2.0 * PI * (f64::from(k) + 0.5) / f64::from(n)))
            .sum::<f64>()
            * 2.0
            * PI
            / f64::from(n);
        assert!(
            (total / (2.0 * PI * f) - 1.0).abs() < 1e-9,
            "e = {e}: {total}"
        );
    }
    let near = rigid_gap_pressure(a, 1e-7, f, 1.3, 0.4);
    let central = f * (a / (1.3f64 * 1.3 + 0.4 * 0.4).sqrt()).ln();
    assert!((near - central).abs() < 1e-6, "{near} vs {central}");
}

/// A smooth radial source of radius 0.4 about `(1.2, 0)` in the disc of radius 4
/// (eps = 0.3), rigid gap: outside the source the pressure is the point source's image
/// solution (mean-value property), and the finite volumes converge to it and to the
/// Poisson kernel at the rim at second order (errors falling about 4 times per halving).
#[test]
fn finite_volumes_converge_to_the_image_solution() {
    let (a, e, f, r_in) = (4.0, 1.2, 1.0, 0.4);
    let source = bump(e, r_in);
    let mut errors = Vec::new();
    for level in 0..3 {
        let grid = uniform(a, 40 << level, 32 << level);
        let solution = solve_disc(&grid, f, |_, _| 1.0, &source).unwrap();
        let (mut pressure, mut rim) = (0.0f64, 0.0f64);
        for (k, ring) in solution.interior.iter().enumerate() {
            let r = grid.radii[k + 1];
            for (j, p) in ring.iter().enumerate() {
                let t = PI * j as f64 / grid.angles as f64;
                let (x, y) = (r * t.cos(), r * t.sin());
                if ((x - e).powi(2) + y * y).sqrt() < 2.0 * r_in {
                    continue;
                }
                pressure = pressure.max((p - rigid_gap_pressure(a, e, f, x, y)).abs());
            }
        }
        // The rim flux is taken at the last face, half a cell inside the rim (its
        // offset from the kernel at the rim is second order in the cell too).
        for (j, q) in solution.rim_flux.iter().enumerate() {
            let t = PI * j as f64 / grid.angles as f64;
            let exact = rigid_gap_rim_flux(a, e, f, t);
            rim = rim.max((q / exact - 1.0).abs());
        }
        errors.push((pressure, rim));
    }
    // Measured: pressure 2.3e-3, 5.6e-4, 1.4e-4; rim flux 1.2e-3, 3.0e-4, 7.4e-5
    // (relative): ratios 4.0.
    for pair in errors.windows(2) {
        assert!(pair[0].0 / pair[1].0 > 3.5, "pressure errors {errors:?}");
        assert!(pair[0].1 / pair[1].1 > 3.5, "rim flux errors {errors:?}");
    }
    assert!(errors[2].0 < 2e-4 && errors[2].1 < 1e-4, "{errors:?}");
}

/// A gap that varies with the radius, `g^3 = 1 + c r^2`, and a central source: outside it
/// `r g^3 dP/dr = -F`, so `P = F [ln(A/r) - ln((1 + c A^2)/(1 + c r^2))/2]`; the finite
/// volumes converge to it at second order and the pressure does not depend on the angle.
#[test]
fn a_radially_varying_gap_gives_the_axisymmetric_pressure() {
    let (a, f, r_in) = (3.0, 2.0, 0.3);
    let c = 0.5 / (a * a);
    let exact = |r: f64| f * ((a / r).ln() - 0.5 * ((1.0 + c * a * a) / (1.0 + c * r * r)).ln());
    let source = bump(0.0, r_in);
    let mut errors = Vec::new();
    for level in 0..3 {
        let grid = uniform(a, 30 << level, 8);
        let solution = solve_disc(&grid, f, |r, _| 1.0 + c * r * r, &source).unwrap();
        let mut worst = 0.0f64;
        for (k, ring) in solution.interior.iter().enumerate() {
            let r = grid.radii[k + 1];
            let spread = ring.iter().fold(0.0f64, |m, p| m.max((p - ring[0]).abs()));
            assert!(
                spread < 1e-12,
                "r = {r}: the pressure varies by {spread:e} round the ring"
            );
            if r > 2.0 * r_in {
                worst = worst.max((ring[0] - exact(r)).abs());
            }
        }
        errors.push(worst);
    }
    // Measured: 1.6e-3, 4.8e-4, 1.3e-4 (ratios 3.4, 3.7, tending to 4).
    assert!(
        errors[0] / errors[1] > 3.2 && errors[1] / errors[2] > 3.5,
        "{errors:?}"
    );
}
