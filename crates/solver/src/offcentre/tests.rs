//! The ray lubrication against the rigid-gap solution (image pressure, Poisson kernel)
//! and its derivative against finite differences.

use super::rays::{InletShape, Rays};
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
    shaped(a, elements, n_rays, offset, InletShape::Point)
}

fn shaped(a: f64, elements: usize, n_rays: usize, offset: f64, shape: InletShape) -> Rays {
    let nodes = nodes(a, elements);
    let coupling = SurfaceCoupling::new(Geometry::axisymmetric(a).unwrap(), &nodes);
    Rays::with_inlet(&nodes, n_rays, offset, shape, coupling.point_quadrature()).unwrap()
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
/// For the point inlet and for a disc and a ring inlet spread across an element
/// boundary (0.6 to 1.2 with boundaries at 0.5 and 1).
#[test]
fn the_load_derivative_is_the_finite_difference() {
    for shape in [
        InletShape::Point,
        InletShape::Disc(0.3),
        InletShape::Ring(0.3),
    ] {
        load_derivative_against_differences(shape);
    }
}

fn load_derivative_against_differences(shape: InletShape) {
    let (a, n_rays) = (3.0, 5);
    let r = shaped(a, 6, n_rays, 0.9, shape);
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
                "{shape:?}, node {k}, entry {i}: {fd} against {}",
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
    for (offset, shape) in [
        (0.0, InletShape::Point),
        (1.2, InletShape::Point),
        (-2.0, InletShape::Point),
        (1.2, InletShape::Disc(0.4)),
        (-2.0, InletShape::Ring(0.3)),
    ] {
        let r = shaped(a, 12, n_rays, offset, shape);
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
                "offset {offset}, {shape:?}, uneven {uneven}: {total}"
            );
        }
    }
}

/// The fraction of a disc or ring source within radius `s` of the axis against the area
/// or arc counted on a fine grid over the source, and its ends (0 and 1).
#[test]
fn the_source_fractions_are_the_lens_and_the_arc() {
    let (e, a) = (1.5, 0.4);
    let n = 2000;
    for psi in [0.3, 1.0, 1.6, 2.5] {
        let s = e - a * f64::cos(psi);
        // The disc: midpoint rule on a polar grid about the inlet's centre.
        let (mut inside, mut total) = (0.0, 0.0);
        for i in 0..n {
            let rho = a * (i as f64 + 0.5) / n as f64;
            for k in 0..n {
                let phi = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
                let (x, y) = (e + rho * phi.cos(), rho * phi.sin());
                total += rho;
                if x * x + y * y < s * s {
                    inside += rho;
                }
            }
        }
        let disc = InletShape::Disc(a).fraction_at(e, psi);
        assert!(
            (disc - inside / total).abs() < 2e-3,
            "psi {psi}: {disc} against {}",
            inside / total
        );
        let m = 200_000;
        let arc = (0..m)
            .filter(|k| {
                let phi = std::f64::consts::TAU * (*k as f64 + 0.5) / m as f64;
                let (x, y) = (e + a * phi.cos(), a * phi.sin());
                x * x + y * y < s * s
            })
            .count() as f64
            / m as f64;
        let ring = InletShape::Ring(a).fraction_at(e, psi);
        assert!((ring - arc).abs() < 1e-4, "psi {psi}: {ring} against {arc}");
    }
    for shape in [InletShape::Disc(a), InletShape::Ring(a)] {
        assert!(shape.fraction_at(e, 0.0).abs() < 1e-7, "{shape:?}");
        assert!(
            (shape.fraction_at(e, std::f64::consts::PI) - 1.0).abs() < 1e-7,
            "{shape:?}"
        );
    }
}

/// The rigid gap's rim flux with the source spread over a disc of radius `a` approaches
/// the point source's as `a^2` (halving `a` quarters the change, within 5 %): with 128
/// elements on `[0, 4]` the ratios are 4.03, 4.01 and 4.00 for `a` = 0.4, 0.2, 0.1, 0.05,
/// with 32 4.02, 3.98, 3.92 and with 16 3.98, 3.98, 4.02 (the intervals' quadratures split
/// at the source; before that split a source inside one interval between nodes changed
/// nothing on 16 elements, 3.5e-10).
#[test]
fn a_small_inlet_gives_the_point_sources_rim_flux() {
    let (a, n_rays, offset, elements) = (4.0, 9, 1.2, 128);
    let n = nodes(a, elements).len();
    let gap = vec![1.0; n * n_rays];
    let rim = |shape| {
        let r = shaped(a, elements, n_rays, offset, shape);
        let flow = r.flow(&gap).unwrap();
        (0..n_rays)
            .map(|j| r.rim_flux(&flow, j))
            .collect::<Vec<f64>>()
    };
    let point = rim(InletShape::Point);
    let change = |radius| {
        rim(InletShape::Disc(radius))
            .iter()
            .zip(&point)
            .fold(0.0_f64, |m, (q, p)| m.max((q / p - 1.0).abs()))
    };
    let (big, small) = (change(0.2), change(0.1));
    eprintln!(
        "rim flux change: {big:.3e} at a = 0.2, {small:.3e} at 0.1, ratio {:.3}",
        big / small
    );
    assert!(
        big > 0.0 && (big / small / 4.0 - 1.0).abs() < 0.05,
        "{big} {small}"
    );
}
