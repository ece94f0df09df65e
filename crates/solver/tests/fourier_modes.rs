//! One azimuthal mode of the slab (`elastic::fourier`): mode 0 is the
//! axisymmetric operator, mode 1 reproduces a field of its space with the axis tie, a
//! manufactured solution converges at the element's order for m = 1 and 2, and short
//! loads see the half-space.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_solver::elastic::SlabOperator;
use softfuse_solver::elastic::fourier::ModeOperator;
use softfuse_solver::{Geometry, Grading, Mesh, MeshSpec, Slab};

fn mesh(a: f64, spec: MeshSpec) -> Mesh {
    Mesh::new(
        Geometry::axisymmetric(a).unwrap(),
        spec,
        &Grading::default(),
    )
    .unwrap()
}

/// Mode 0 is the axisymmetric operator: the same compliance to rounding.
#[test]
fn mode_zero_is_the_axisymmetric_operator() {
    let m = mesh(4.0, MeshSpec::coarse());
    let axisymmetric = SlabOperator::new(m.clone()).unwrap().surface_compliance();
    let mode = ModeOperator::new(m, 0, Slab::INCOMPRESSIBLE)
        .unwrap()
        .surface_compliance();
    let scale = axisymmetric.norm_max();
    let diff = (&axisymmetric - &mode).norm_max();
    assert!(diff <= 1e-9 * scale, "{diff:e} of {scale:e}");
}

/// A load much shorter than the depth sees a half-space: under `P(r) cos(m theta)`
/// with `P = cos(k (r - r0))` in a wide envelope, `k = 15` (the depth is 2.4
/// wavelengths), the deflection is `P/(2k)` (incompressible half-space, `G = 1`;
/// the bonded layer's correction is `e^(-2k)`, the azimuthal wavenumber `m/r0`
/// adds `(m/(k r0))^2/2`, the ring's curvature `O(1/(k r0))`), for m = 0, 1, 3, at
/// the crests within 1 %.
#[test]
fn short_loads_see_a_half_space() {
    // Far from the axis (the curvature of a ring load adds O(1/(k r0)), 1.5 % at
    // r0 = 4) and from the wall: elements of a tenth of a wavelength there.
    let (k, r0, width) = (15.0, 16.0, 4.0);
    let mut s_vertices: Vec<f64> = (0..24).map(|i| 0.5 * f64::from(i)).collect();
    s_vertices.extend((0..=160).map(|i| 12.0 + 0.05 * f64::from(i)));
    let z_vertices = vec![
        0.0, 0.01, 0.02, 0.035, 0.055, 0.08, 0.11, 0.15, 0.2, 0.27, 0.36, 0.5, 0.7, 1.0,
    ];
    let m = Mesh {
        geometry: Geometry::axisymmetric(20.0).unwrap(),
        spec: MeshSpec::coarse(),
        s_vertices,
        z_vertices,
    };
    let pressure = |r: f64| (k * (r - r0)).cos() * (-((r - r0) / width).powi(2)).exp();
    for mode in [0, 1, 3] {
        let op = ModeOperator::new(m.clone(), mode, Slab::INCOMPRESSIBLE).unwrap();
        let load = op.load_vector(|_, _| [0.0; 3], |r| [0.0, 0.0, pressure(r)]);
        let u = op.solve(&load, None);
        let rs = op.nodes().0.to_vec();
        let mut checked = 0;
        for (i, &r) in rs.iter().enumerate() {
            // Crests near the envelope's top: its slope shifts the response by
            // `2 (r - r0)/(width^2 k)` of the crest (0.8 % at 0.5 from it).
            let p = pressure(r);
            if p.abs() < 0.8 || (r - r0).abs() > 0.5 {
                continue;
            }
            let w = u[op.displacement_index(i, 0, 2)];
            let ratio = w * 2.0 * k / p;
            assert!(
                (ratio - 1.0).abs() < 1e-2,
                "m = {mode}, r = {r}: w 2k/P = {ratio}"
            );
            checked += 1;
        }
        assert!(checked >= 3, "{checked}");
    }
}

/// The manufactured fields of mode `m` (`[U_r, U_theta, U_z]`), their body force
/// `-div sigma` and their traction `sigma (-e_z)` on `z = 0`, derived with sympy from
/// `U_r = r^(m-1) cos(0.3 r^2) e^-z`, `U_z = r^m (sin(0.2 r^2) cos(1.5 z) + 0.3)`,
/// `Pi = r^m cos(z + 0.2 r^2)/2` and `U_theta = -(d_r(r U_r) + r U_z,z)/m` (so
/// `div u = 0`), with the strains of the module docs and `sigma = -Pi I + 2 e`.
#[allow(clippy::type_complexity)]
fn manufactured(mode: u32) -> [fn(f64, f64) -> [f64; 3]; 3] {
    match mode {
        1 => [
            |r, z| {
                [
                    (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos(),
                    -(-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + (3_f64 / 5.0)
                            * r.powi(2)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + (3_f64 / 2.0)
                            * r.powi(2)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin(),
                    (3_f64 / 10.0) * r
                        + r * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).cos(),
                ]
            },
            |r, z| {
                [
                    -1_f64 / 5.0 * r.powi(2) * ((1_f64 / 5.0) * r.powi(2) + z).sin()
                        + (12_f64 / 5.0) * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).sin()
                        - (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + 3.0 * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).sin()
                        + (9_f64 / 25.0)
                            * r.powi(2)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + (1_f64 / 2.0) * ((1_f64 / 5.0) * r.powi(2) + z).cos(),
                    -12_f64 / 5.0 * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        - 3.0 * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).sin()
                        - 3_f64 / 5.0 * r.powi(2) * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).sin()
                        - 63_f64 / 25.0
                            * r.powi(2)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + (27_f64 / 8.0)
                            * r.powi(2)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin()
                        - 18_f64 / 5.0
                            * r.powi(2)
                            * ((3_f64 / 2.0) * z).sin()
                            * ((1_f64 / 5.0) * r.powi(2)).cos()
                        + (27_f64 / 125.0)
                            * r.powi(4)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + (6_f64 / 25.0)
                            * r.powi(4)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin()
                        - 1_f64 / 2.0 * ((1_f64 / 5.0) * r.powi(2) + z).cos(),
                    -1_f64 / 2.0 * r * ((1_f64 / 5.0) * r.powi(2) + z).sin()
                        + (9_f64 / 4.0)
                            * r
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).cos()
                        - 8_f64 / 5.0
                            * r
                            * ((1_f64 / 5.0) * r.powi(2)).cos()
                            * ((3_f64 / 2.0) * z).cos()
                        + (4_f64 / 25.0)
                            * r.powi(3)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).cos(),
                ]
            },
            |r, _z| {
                [
                    -2_f64 / 5.0 * r.powi(2) * ((1_f64 / 5.0) * r.powi(2)).cos()
                        - ((1_f64 / 5.0) * r.powi(2)).sin()
                        + ((3_f64 / 10.0) * r.powi(2)).cos()
                        - 3_f64 / 10.0,
                    -9_f64 / 4.0 * r.powi(2) * ((1_f64 / 5.0) * r.powi(2)).sin()
                        + (3_f64 / 5.0) * r.powi(2) * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + ((1_f64 / 5.0) * r.powi(2)).sin()
                        - ((3_f64 / 10.0) * r.powi(2)).cos()
                        + 3_f64 / 10.0,
                    (1_f64 / 2.0) * r * ((1_f64 / 5.0) * r.powi(2)).cos(),
                ]
            },
        ],
        2 => [
            |r, z| {
                [
                    r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos(),
                    -r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + (3_f64 / 10.0)
                            * r.powi(3)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + (3_f64 / 4.0)
                            * r.powi(3)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin(),
                    (3_f64 / 10.0) * r.powi(2)
                        + r.powi(2) * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).cos(),
                ]
            },
            |r, z| {
                [
                    r * ((1_f64 / 5.0) * r.powi(2) + z).cos()
                        - 1_f64 / 5.0 * r.powi(3) * ((1_f64 / 5.0) * r.powi(2) + z).sin()
                        + (18_f64 / 5.0) * r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).sin()
                        - r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + 3.0 * r * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).sin()
                        + (9_f64 / 25.0)
                            * r.powi(3)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).cos(),
                    -r * ((1_f64 / 5.0) * r.powi(2) + z).cos()
                        - 18_f64 / 5.0 * r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + r * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        - 3.0 * r * ((1_f64 / 5.0) * r.powi(2)).sin() * ((3_f64 / 2.0) * z).sin()
                        - 3_f64 / 10.0
                            * r.powi(3)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).sin()
                        - 9_f64 / 5.0 * r.powi(3) * (-z).exp() * ((3_f64 / 10.0) * r.powi(2)).cos()
                        + (27_f64 / 16.0)
                            * r.powi(3)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin()
                        - 12_f64 / 5.0
                            * r.powi(3)
                            * ((3_f64 / 2.0) * z).sin()
                            * ((1_f64 / 5.0) * r.powi(2)).cos()
                        + (27_f64 / 250.0)
                            * r.powi(5)
                            * (-z).exp()
                            * ((3_f64 / 10.0) * r.powi(2)).sin()
                        + (3_f64 / 25.0)
                            * r.powi(5)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).sin(),
                    -1_f64 / 2.0 * r.powi(2) * ((1_f64 / 5.0) * r.powi(2) + z).sin()
                        + (9_f64 / 4.0)
                            * r.powi(2)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).cos()
                        - 12_f64 / 5.0
                            * r.powi(2)
                            * ((1_f64 / 5.0) * r.powi(2)).cos()
                            * ((3_f64 / 2.0) * z).cos()
                        + (4_f64 / 25.0)
                            * r.powi(4)
                            * ((1_f64 / 5.0) * r.powi(2)).sin()
                            * ((3_f64 / 2.0) * z).cos(),
                ]
            },
            |r, _z| {
                [
                    -3_f64 / 5.0 * r - 2.0 * r * ((1_f64 / 5.0) * r.powi(2)).sin()
                        + r * ((3_f64 / 10.0) * r.powi(2)).cos()
                        - 2_f64 / 5.0 * r.powi(3) * ((1_f64 / 5.0) * r.powi(2)).cos(),
                    (3_f64 / 5.0) * r + 2.0 * r * ((1_f64 / 5.0) * r.powi(2)).sin()
                        - r * ((3_f64 / 10.0) * r.powi(2)).cos()
                        - 9_f64 / 8.0 * r.powi(3) * ((1_f64 / 5.0) * r.powi(2)).sin()
                        + (3_f64 / 10.0) * r.powi(3) * ((3_f64 / 10.0) * r.powi(2)).sin(),
                    (1_f64 / 2.0) * r.powi(2) * ((1_f64 / 5.0) * r.powi(2)).cos(),
                ]
            },
        ],
        _ => unreachable!("modes 1 and 2 only"),
    }
}

/// A smooth divergence-free field of mode `m` (regular at the axis: `U_r` and
/// `U_theta` like `r^(m-1)`, `U_z` and `Pi` like `r^m`; [`manufactured`]), its body
/// force and its traction on `z = 0` as loads, Dirichlet values on the base and the
/// wall (the axis conditions of the mode): the largest nodal displacement error falls
/// at the element's order (Q2: 3) as the mesh spacing halves, for m = 1 and 2.
#[test]
fn a_manufactured_solution_converges_at_the_elements_order() {
    for mode in [1u32, 2] {
        let [exact, body, traction] = manufactured(mode);
        let mut errors = Vec::new();
        for spec in [
            MeshSpec::coarse(),
            MeshSpec::default_mesh(),
            MeshSpec::parse("fine").unwrap(),
        ] {
            let op = ModeOperator::new(mesh(3.0, spec), mode, Slab::INCOMPRESSIBLE).unwrap();
            let load = op.load_vector(body, |r| traction(r, 0.0));
            let u = op.solve(&load, Some(&op.essential_values(exact)));
            let (rs, zs) = op.nodes();
            let mut worst = 0.0f64;
            for (j, &z) in zs.iter().enumerate() {
                for (i, &r) in rs.iter().enumerate() {
                    let e = exact(r, z);
                    for (c, ec) in e.iter().enumerate() {
                        worst = worst.max((u[op.displacement_index(i, j, c)] - ec).abs());
                    }
                }
            }
            errors.push(worst);
        }
        // Measured (with xfine too): ratios 5.7, 7.2, 7.5 (m = 1) and 6.4, 6.6, 7.2
        // (m = 2), orders 2.5 to 2.9 tending to 3.
        assert!(
            errors[0] / errors[1] > 2f64.powf(2.4) && errors[1] / errors[2] > 2f64.powf(2.6),
            "m = {mode}: nodal errors {errors:?}"
        );
    }
}

/// A field of the element's space is reproduced exactly: the Cartesian shear
/// `u = (z^2, 0, 0)` (divergence-free, pressure 0, body force `f = -lap u = (-2, 0,
/// 0)`, free of traction on `z = 0`) is mode 1 with `U_r = z^2`, `U_theta = -z^2`,
/// `F_r = -2`, `F_theta = 2`; clamped at its own values on the base and the wall only
/// (none given at the axis, where `U_r` is solved for and `U_theta = -U_r` follows
/// from the tie), the solve returns it to rounding. Prescribing `U_theta = 0` at the
/// axis instead, or `U_r = 0`, fails.
#[test]
fn mode_one_reproduces_a_quadratic_field() {
    let op = ModeOperator::new(mesh(3.0, MeshSpec::coarse()), 1, Slab::INCOMPRESSIBLE).unwrap();
    let exact = |_r: f64, z: f64| [z * z, -z * z, 0.0];
    let load = op.load_vector(|_, _| [-2.0, 2.0, 0.0], |_| [0.0; 3]);
    let mut essential = op.essential_values(exact);
    let (n_r, n_z) = (op.nodes().0.len(), op.nodes().1.len());
    for j in 0..n_z - 1 {
        for c in 0..3 {
            essential[op.displacement_index(0, j, c)] = 0.0;
        }
    }
    assert!(n_r > 2);
    let u = op.solve(&load, Some(&essential));
    let (rs, zs) = op.nodes();
    let mut worst = 0.0f64;
    for (j, &z) in zs.iter().enumerate() {
        for (i, &r) in rs.iter().enumerate() {
            let e = exact(r, z);
            for c in 0..3 {
                worst = worst.max((u[op.displacement_index(i, j, c)] - e[c]).abs());
            }
        }
    }
    assert!(worst <= 1e-9, "largest nodal error {worst:e}");
}

/// Each mode's compliance is symmetric (reciprocity: the reduced form is symmetric) and
/// positive (the elastic energy): definite for m >= 1, with the one zero of the fixed
/// volume for m = 0 (a uniform pressure does not deflect the confined incompressible
/// slab).
#[test]
fn mode_compliances_are_symmetric_and_positive() {
    let m = mesh(4.0, MeshSpec::default_mesh());
    for mode in [0, 1, 2, 4, 8] {
        let k = ModeOperator::new(m.clone(), mode, Slab::INCOMPRESSIBLE)
            .unwrap()
            .surface_compliance();
        let n = k.nrows();
        // The free surface nodes: off the axis (fixed there for m >= 1) and off the wall.
        let free: Vec<usize> = (1..n - 1).collect();
        let scale = k.norm_max();
        for &i in &free {
            for &j in &free {
                let asym = (k[(i, j)] - k[(j, i)]).abs();
                assert!(
                    asym <= 1e-10 * scale,
                    "m = {mode}: K[{i},{j}] asymmetric by {asym:e}"
                );
            }
        }
        let sub = faer::Mat::<f64>::from_fn(free.len(), free.len(), |a, b| {
            0.5 * (k[(free[a], free[b])] + k[(free[b], free[a])])
        });
        let eigen = sub.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let smallest = eigen.iter().copied().fold(f64::INFINITY, f64::min);
        let largest = eigen.iter().copied().fold(0.0f64, f64::max);
        if mode == 0 {
            assert!(smallest.abs() <= 1e-12 * largest, "m = 0: {smallest:e}");
            let second = eigen
                .iter()
                .copied()
                .filter(|e| *e > smallest)
                .fold(f64::INFINITY, f64::min);
            assert!(
                second > 1e-9 * largest,
                "m = 0: second eigenvalue {second:e}"
            );
        } else {
            assert!(
                smallest > 1e-9 * largest,
                "m = {mode}: smallest eigenvalue {smallest:e}"
            );
        }
    }
}

/// The compliance from the inverse of the factor's trailing block (the surface deflections
/// eliminated last) equals the one from a solve per surface node, for each kind of axis
/// condition.
#[test]
fn the_trailing_block_compliance_is_the_solves_one() {
    let m = mesh(8.57, MeshSpec::default_mesh());
    for mode in [0, 1, 3] {
        let op = ModeOperator::new(m.clone(), mode, Slab::INCOMPRESSIBLE).unwrap();
        let fast = op.surface_compliance();
        let slow = op.surface_compliance_by_solves();
        let scale = slow.norm_max();
        let diff = (&fast - &slow).norm_max();
        assert!(diff <= 1e-12 * scale, "m = {mode}: {diff:e} of {scale:e}");
    }
}
