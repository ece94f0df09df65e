//! Verification of the elastic slab operator: manufactured solutions with observed order,
//! a uniform load, the far-field lubrication profile and reciprocity of the compliance.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]
#![allow(clippy::needless_range_loop)] // element loops index nodes as the formulas do

mod common;

use softfuse_solver::elastic::{SlabField, SlabOperator};
use softfuse_solver::mesh::{Geometry, Grading, Mesh, MeshSpec};

/// A manufactured displacement from a stream function `psi = a(s) b(z)` (divergence-free
/// in either geometry) with `a = s^2 cos s`, `b = e^z`, and pressure `p = sin(s) cos(z)`.
struct Manufactured {
    axisymmetric: bool,
}

impl Manufactured {
    fn a(s: f64) -> [f64; 3] {
        let (c, sn) = (s.cos(), s.sin());
        [
            s * s * c,
            2.0 * s * c - s * s * sn,
            2.0 * c - 4.0 * s * sn - s * s * c,
        ]
    }

    fn pressure(&self, s: f64, z: f64) -> f64 {
        s.sin() * z.cos()
    }

    /// `(u_s, u_z)` and the gradient `[[ds u_s, dz u_s], [ds u_z, dz u_z]]`.
    fn displacement(&self, s: f64, z: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let [a, a1, a2] = Self::a(s);
        let b = z.exp(); // b = b' = b''
        if self.axisymmetric {
            // u_r = -a b'/r, u_z = a' b / r.
            let ur = -a * b / s;
            let uz = a1 * b / s;
            let dur_dr = -(a1 / s - a / (s * s)) * b;
            let dur_dz = -a * b / s;
            let duz_dr = (a2 / s - a1 / (s * s)) * b;
            let duz_dz = a1 * b / s;
            ([ur, uz], [[dur_dr, dur_dz], [duz_dr, duz_dz]])
        } else {
            // u_s = a b', u_z = -a' b.
            ([a * b, -a1 * b], [[a1 * b, a * b], [-a2 * b, -a1 * b]])
        }
    }

    /// Stress components `(sigma_ss, sigma_sz, sigma_zz, sigma_thth)`.
    fn stress(&self, s: f64, z: f64) -> [f64; 4] {
        let (u, g) = self.displacement(s, z);
        let p = self.pressure(s, z);
        let hoop = if self.axisymmetric {
            -p + 2.0 * u[0] / s
        } else {
            0.0
        };
        [
            -p + 2.0 * g[0][0],
            g[0][1] + g[1][0],
            -p + 2.0 * g[1][1],
            hoop,
        ]
    }

    /// Body force `-div sigma`, by fourth-order central differences of the exact stress.
    fn body_force(&self, s: f64, z: f64) -> [f64; 2] {
        let h = 1e-3;
        let d = |f: &dyn Fn(f64) -> f64, x: f64| {
            (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
        };
        let dss = d(&|x| self.stress(x, z)[0], s);
        let dsz_ds = d(&|x| self.stress(x, z)[1], s);
        let dsz_dz = d(&|y| self.stress(s, y)[1], z);
        let dzz = d(&|y| self.stress(s, y)[2], z);
        let st = self.stress(s, z);
        if self.axisymmetric {
            [
                -(dss + dsz_dz + (st[0] - st[3]) / s),
                -(dsz_ds + dzz + st[1] / s),
            ]
        } else {
            [-(dss + dsz_dz), -(dsz_ds + dzz)]
        }
    }
}

fn uniform(n: usize, len: f64) -> Vec<f64> {
    (0..=n).map(|k| len * k as f64 / n as f64).collect()
}

/// L2 errors (weighted by the measure) of displacement and pressure on an `n_s x n_z`
/// uniform mesh of `[0, 2] x [0, 1]`.
fn mms_errors(axisymmetric: bool, n_s: usize, n_z: usize) -> (f64, f64) {
    let geometry = if axisymmetric {
        Geometry::Axisymmetric { aspect_ratio: 2.0 }
    } else {
        Geometry::BoundaryLayer {
            far_field_length: 2.0,
        }
    };
    let mesh = Mesh {
        geometry,
        spec: MeshSpec::coarse(),
        s_vertices: uniform(n_s, 2.0),
        z_vertices: uniform(n_z, 1.0),
    };
    let exact = Manufactured { axisymmetric };
    let op = SlabOperator::new(mesh.clone()).expect("factorises");
    let load = op.load_vector(
        |s, z| exact.body_force(s, z),
        |s| {
            let st = exact.stress(s, 0.0);
            [-st[1], -st[2]] // t = sigma . n with n = -e_z
        },
    );
    // On the axis the exact field is the limit r -> 0 (u_r = 0, u_z = 2 e^z).
    let essential = op.essential_values(|s, z| exact.displacement(s.max(1e-12), z).0);
    let field = op.solve(&load, Some(&essential));
    l2_errors(&mesh, &field, &exact)
}

fn l2_errors(mesh: &Mesh, field: &SlabField, exact: &Manufactured) -> (f64, f64) {
    let rule = common::gauss_legendre_5();
    let (mut eu, mut ep) = (0.0, 0.0);
    for ez in 0..mesh.n_z() {
        let (z0, hz) = (
            mesh.z_vertices[ez],
            mesh.z_vertices[ez + 1] - mesh.z_vertices[ez],
        );
        for es in 0..mesh.n_s() {
            let (s0, hs) = (
                mesh.s_vertices[es],
                mesh.s_vertices[es + 1] - mesh.s_vertices[es],
            );
            for (ts, ws) in rule.points.iter().zip(&rule.weights) {
                for (tz, wz) in rule.points.iter().zip(&rule.weights) {
                    let (s, z) = (s0 + hs * ts, z0 + hz * tz);
                    let (u, p) = common::field_at(mesh, field, (es, ez), (*ts, *tz));
                    let (ue, _) = exact.displacement(s, z);
                    let dv = ws * wz * hs * hz * mesh.geometry.measure(s);
                    eu += dv * ((u[0] - ue[0]).powi(2) + (u[1] - ue[1]).powi(2));
                    ep += dv * (p - exact.pressure(s, z)).powi(2);
                }
            }
        }
    }
    (eu.sqrt(), ep.sqrt())
}

fn assert_orders(axisymmetric: bool) {
    let errors: Vec<(f64, f64)> = [(4, 2), (8, 4), (16, 8)]
        .iter()
        .map(|&(a, b)| mms_errors(axisymmetric, a, b))
        .collect();
    let order = |k: usize, f: fn(&(f64, f64)) -> f64| (f(&errors[k - 1]) / f(&errors[k])).log2();
    let (pu, pp) = (order(2, |e| e.0), order(2, |e| e.1));
    eprintln!("axisymmetric={axisymmetric}: errors {errors:?}, order u {pu:.3}, p {pp:.3}");
    // Taylor–Hood Q2–Q1: displacement L2 error O(h^3), pressure O(h^2).
    assert!((2.7..3.6).contains(&pu), "displacement L2 order {pu}");
    assert!((1.7..3.0).contains(&pp), "pressure L2 order {pp}");
    assert!(
        errors[2].0 < 1e-3,
        "finest displacement error {}",
        errors[2].0
    );
}

#[test]
fn manufactured_solution_axisymmetric_converges_at_element_order() {
    assert_orders(true);
}

#[test]
fn manufactured_solution_plane_strain_converges_at_element_order() {
    assert_orders(false);
}

fn default_operator(geometry: Geometry) -> SlabOperator {
    let mesh = Mesh::new(geometry, MeshSpec::coarse(), &Grading::default()).expect("mesh");
    SlabOperator::new(mesh).expect("factorises")
}

#[test]
fn uniform_surface_pressure_gives_no_displacement() {
    for geometry in [
        Geometry::axisymmetric(6.0).unwrap(),
        Geometry::boundary_layer(10.0).unwrap(),
    ] {
        let op = default_operator(geometry);
        let nodes = op.surface_nodes().to_vec();
        let f = op.surface_load(|_| 1.0);
        let mut load = vec![0.0; op.n_total()];
        for (i, fi) in f.iter().enumerate() {
            load[2 * i + 1] = *fi;
        }
        let field = op.solve(&load, None);
        let max_u = field
            .displacement
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(max_u < 1e-10, "{geometry:?}: max |u| = {max_u}");
        // ... and the solid pressure equals the load (sigma = -P I).
        let dp = field
            .pressure
            .iter()
            .fold(0.0_f64, |m, p| m.max((p - 1.0).abs()));
        eprintln!("{geometry:?}: max |u| = {max_u:.2e}, max |p - 1| = {dp:.2e}");
        // Round-off through the small axis elements (K ~ 1e3 there) limits this to ~1e-8.
        assert!(dp < 1e-6, "{geometry:?}: pressure not uniform ({dp})");
        // A non-uniform load does move the surface (the test can fail).
        let g = op.surface_load(|s| s);
        let mut load = vec![0.0; op.n_total()];
        for (i, gi) in g.iter().enumerate() {
            load[2 * i + 1] = *gi;
        }
        let moved = op.solve(&load, None).surface_deflection();
        assert!(
            moved.iter().any(|w| w.abs() > 1e-3),
            "{geometry:?}: {nodes:?}"
        );
    }
}

/// Solves the 2D layer of length `length` under the uniform gradient `P = Lambda x` with
/// the far-field profile at `x = L`, and returns `(x, max over z of the deviation from the
/// lubrication profile / Lambda)` at every surface-node column.
fn lubrication_deviation(length: f64, rim_flux: f64) -> Vec<(f64, f64)> {
    let op = default_operator(Geometry::boundary_layer(length).unwrap());
    let f = op.surface_load(|s| rim_flux * (length - s));
    let mut load = vec![0.0; op.n_total()];
    for (i, fi) in f.iter().enumerate() {
        load[2 * i + 1] = *fi;
    }
    let essential: Vec<f64> = op.far_field_values().iter().map(|v| rim_flux * v).collect();
    let field = op.solve(&load, Some(&essential));
    let z_nodes = op.mesh().z_nodes();
    op.mesh()
        .s_nodes()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let err = z_nodes.iter().enumerate().fold(0.0_f64, |m, (j, z)| {
                let u = field.node_displacement(i, j);
                // u_x = Lambda (z^2 - 1)/2 and u_s = -u_x.
                m.max((u[0] - rim_flux * (1.0 - z * z) / 2.0).abs())
                    .max(u[1].abs())
            });
            (length - s, err / rim_flux)
        })
        .collect()
}

#[test]
fn uniform_gradient_gives_the_lubrication_profile() {
    // The wall perturbs the profile within a layer that decays like exp(-kappa x), with
    // kappa the real root of cos(kappa) = kappa (the slowest mode of a bonded incompressible
    // layer with a traction-free surface): kappa = 0.739085.
    let kappa = {
        let mut k: f64 = 0.7;
        for _ in 0..50 {
            k -= (k.cos() - k) / (-k.sin() - 1.0);
        }
        k
    };
    let dev = lubrication_deviation(30.0, 1.7);
    let near = dev
        .iter()
        .filter(|(x, _)| *x < 0.5)
        .fold(0.0_f64, |m, d| m.max(d.1));
    let far = dev
        .iter()
        .filter(|(x, _)| (14.0..=20.0).contains(x))
        .fold(0.0_f64, |m, d| m.max(d.1));
    // Decay rate by a least-squares fit of ln(deviation) over 3 <= x <= 12.
    let pts: Vec<(f64, f64)> = dev
        .iter()
        .filter(|(x, _)| (3.0..=12.0).contains(x))
        .map(|(x, e)| (*x, e.ln()))
        .collect();
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x * x, b + x * y));
    let rate = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
    eprintln!(
        "deviation: x < 0.5: {near:.2e}, 14 <= x <= 20: {far:.2e}; decay rate {rate:.5} vs kappa {kappa:.6}"
    );
    assert!(pts.len() >= 5);
    assert!(
        far < 1e-4,
        "away from the wall the profile is lubrication: {far}"
    );
    assert!(near > 0.1, "the wall perturbs the profile: {near}");
    assert!(
        (rate - kappa).abs() < 0.01 * kappa,
        "decay rate {rate} vs {kappa}"
    );
}

#[test]
fn surface_compliance_is_symmetric() {
    for geometry in [
        Geometry::axisymmetric(6.0).unwrap(),
        Geometry::boundary_layer(10.0).unwrap(),
    ] {
        let op = default_operator(geometry);
        let k = op.surface_compliance();
        let n = k.nrows();
        let (mut asym, mut scale) = (0.0_f64, 0.0_f64);
        for i in 0..n {
            for j in 0..n {
                asym = asym.max((k[(i, j)] - k[(j, i)]).abs());
                scale = scale.max(k[(i, j)].abs());
            }
        }
        eprintln!("{geometry:?}: max |K - K^T| = {asym:.2e}, max |K| = {scale:.2e}");
        assert!(scale > 0.0);
        assert!(
            asym < 1e-10 * scale,
            "{geometry:?}: asymmetry {asym} vs {scale}"
        );
    }
}
