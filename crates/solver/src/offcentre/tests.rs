//! The ray lubrication against the rigid-gap solution (image pressure, Poisson kernel)
//! and its derivative against finite differences.

use super::rays::Rays;
use crate::disc::{rigid_gap_pressure, rigid_gap_rim_flux};
use crate::lubrication::SurfaceCoupling;
use crate::mesh::Geometry;

/// Uniform quadratic nodes on `[0, a]` with `elements` elements.
fn nodes(a: f64, elements: usize) -> Vec<f64> {
    (0..=2 * elements)
        .map(|i| a * i as f64 / (2 * elements) as f64)
        .collect()
}

fn rays(a: f64, elements: usize, n_rays: usize, offset: f64) -> Rays {
    let nodes = nodes(a, elements);
    let coupling = SurfaceCoupling::new(Geometry::axisymmetric(a).unwrap(), &nodes);
    Rays::new(&nodes, n_rays, offset, coupling.point_quadrature()).unwrap()
}

/// Largest relative error of the rim flux against the Poisson kernel `(1 - eps^2)/(1 - 2
/// eps cos theta + eps^2)` (unit `F`) for the rigid gap, and of the pressure against the
/// image solution at the nodes more than a radius 1 from the inlet.
fn rigid_errors(elements: usize, n_rays: usize) -> (f64, f64) {
    let (a, eps) = (4.0, 0.3);
    let r = rays(a, elements, n_rays, eps * a);
    let n = r.n_nodes();
    let gap = vec![1.0; n * n_rays];
    let flow = r.flow(&gap).unwrap();
    let mut flux_error = 0.0_f64;
    for (j, theta) in r.angles().iter().enumerate() {
        let exact = rigid_gap_rim_flux(a, eps * a, 1.0, *theta);
        flux_error = flux_error.max((r.rim_flux(&flow, j) / exact - 1.0).abs());
    }
    let nodes = nodes(a, elements);
    let mut pressure_error = 0.0_f64;
    let scale = rigid_gap_pressure(a, eps * a, 1.0, 0.0, 0.0).abs();
    for (k, s) in nodes.iter().enumerate() {
        for (j, theta) in r.angles().iter().enumerate() {
            let (x, y) = (s * theta.cos(), s * theta.sin());
            if ((x - eps * a).powi(2) + y * y).sqrt() < 1.0 {
                continue;
            }
            let exact = rigid_gap_pressure(a, eps * a, 1.0, x, y);
            pressure_error = pressure_error.max((r.pressure_at(&flow, k, j) - exact).abs() / scale);
        }
    }
    (flux_error, pressure_error)
}

/// The rigid gap: the rim flux and the pressure away from the inlet converge to the
/// closed forms at second order as the rays and the radial elements are doubled.
#[test]
fn the_rigid_gap_converges_to_the_image_solution() {
    let mut previous: Option<(f64, f64)> = None;
    for (elements, n_rays) in [(16, 17), (32, 33), (64, 65)] {
        let (flux, pressure) = rigid_errors(elements, n_rays);
        eprintln!(
            "{elements} elements, {n_rays} rays: rim flux {flux:.3e}, pressure {pressure:.3e}"
        );
        if let Some((f0, p0)) = previous {
            assert!(
                f0 / flux > 3.0,
                "rim flux error fell {:.2} times",
                f0 / flux
            );
            assert!(
                p0 / pressure > 3.0,
                "pressure error fell {:.2} times",
                p0 / pressure
            );
        }
        previous = Some((flux, pressure));
    }
    let (flux, pressure) = previous.unwrap();
    assert!(flux < 2e-3 && pressure < 2e-3, "{flux:e} {pressure:e}");
}

/// The load's derivative in the gap (through the flow) is the finite difference of the
/// load, for an uneven gap and the inlet off the centre.
#[test]
fn the_load_derivative_is_the_finite_difference() {
    let (a, n_rays) = (3.0, 5);
    let r = rays(a, 6, n_rays, 0.9);
    let n = r.n_nodes();
    let gap: Vec<f64> = (0..n * n_rays)
        .map(|i| {
            let (k, j) = (i / n_rays, i % n_rays);
            1.0 - 0.3 * (k as f64 / n as f64).powi(2) * (1.0 + 0.2 * (j as f64).cos())
        })
        .collect();
    let flow = r.flow(&gap).unwrap();
    let direction: Vec<f64> = (0..n_rays).map(|j| (2.0 * j as f64).cos() + 0.5).collect();
    for k in [0, 3, 6, n - 1] {
        let analytic = r.load_derivative(
            &gap,
            &flow,
            &|kk, j| if kk == k { direction[j] } else { 0.0 },
            r.elements_of(k),
        );
        let h = 1e-6;
        let shifted = |sign: f64| {
            let mut g = gap.clone();
            for j in 0..n_rays {
                g[k * n_rays + j] += sign * h * direction[j];
            }
            let f = r.flow(&g).unwrap();
            r.load(&g, &f)
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        let scale = analytic.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..analytic.len() {
            let fd = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (fd - analytic[i]).abs() < 1e-6 * scale,
                "node {k}, entry {i}: {fd} against {}",
                analytic[i]
            );
        }
    }
}

/// Every unit of flux that enters leaves through the rim: the rays' rim fluxes, weighted
/// by their wedges, add up to `pi` (the half disc's share of `2 pi F`, `F = 1`) to
/// rounding, for the rigid gap and an uneven one, the inlet central or not.
#[test]
fn the_rim_carries_out_what_the_inlet_brings_in() {
    let (a, n_rays) = (4.0, 9);
    for offset in [0.0, 1.2, -2.0] {
        let r = rays(a, 12, n_rays, offset);
        let n = r.n_nodes();
        for uneven in [0.0, 0.4] {
            let gap: Vec<f64> = (0..n * n_rays)
                .map(|i| {
                    let (k, j) = (i / n_rays, i % n_rays);
                    let s = k as f64 / (n - 1) as f64;
                    1.0 - uneven * s.powi(4) * (1.0 + 0.5 * (j as f64 * 0.4).cos())
                })
                .collect();
            let flow = r.flow(&gap).unwrap();
            let total: f64 = (0..n_rays)
                .map(|j| r.widths()[j] * r.rim_flux(&flow, j))
                .sum();
            assert!(
                (total - std::f64::consts::PI).abs() < 1e-10,
                "offset {offset}, uneven {uneven}: {total}"
            );
        }
    }
}
