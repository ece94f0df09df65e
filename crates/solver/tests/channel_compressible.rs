//! The channel's 3D slab operator at every compressibility `kappa = G/K`: against a
//! manufactured solution (with `p = -lambda div u` where the slab is compressible) at
//! `kappa = 0`, at a nearly incompressible `kappa` whose pressure stays bounded (no
//! locking) and at a moderate one; the plane-strain fold's shift and its loss at
//! `kappa*`, bracketed independently of the continuation's step; and the confined layer's
//! law `w = P/(lambda + 2G)` under a linear pressure in the middle of a long channel, which
//! the 2D solver does not give (its layer is incompressible only).

use softfuse_solver::Slab;
use softfuse_solver::channel::elastic::ChannelSlab;
use softfuse_solver::channel::{
    ChannelGeometry, ChannelMesh, ChannelMeshSpec, ChannelOutcome, ChannelProblem, ChannelSettings,
    SideWalls,
};
use softfuse_solver::observe::unobserved;

fn uniform(n: usize, len: f64) -> Vec<f64> {
    (0..=n).map(|i| len * i as f64 / n as f64).collect()
}

/// The divergence-free part `u_0 = curl(0, c, a)` with `a = sin y cos x e^z`,
/// `c = cos y sin x e^z` (so `Laplace u_0 = -u_0`), and its gradient `d u_i/d x_j`.
fn solenoidal(x: f64, y: f64, z: f64) -> ([f64; 3], [[f64; 3]; 3]) {
    let e = z.exp();
    let (sx, cx, sy, cy) = (x.sin(), x.cos(), y.sin(), y.cos());
    let u = [cy * cx * e - cy * sx * e, sy * sx * e, cy * cx * e];
    let g = [
        [
            (-cy * sx - cy * cx) * e,
            (-sy * cx + sy * sx) * e,
            (cy * cx - cy * sx) * e,
        ],
        [sy * cx * e, cy * sx * e, sy * sx * e],
        [-cy * sx * e, -sy * cx * e, cy * cx * e],
    ];
    (u, g)
}

/// The compressive part `u_1 = (sin x cos y e^z, cos x sin y (1 + z), cos x cos y z^2)`,
/// with `div u_1 = cos x cos y (e^z + 1 + 3z)`.
fn compressive(x: f64, y: f64, z: f64) -> [f64; 3] {
    [
        x.sin() * y.cos() * z.exp(),
        x.cos() * y.sin() * (1.0 + z),
        x.cos() * y.cos() * z * z,
    ]
}

fn compressive_divergence(x: f64, y: f64, z: f64) -> f64 {
    x.cos() * y.cos() * (z.exp() + 1.0 + 3.0 * z)
}

/// The manufactured field `u = u_0 + s u_1`, `p = -m div u_1` (so `p = -lambda div u`
/// with `m = lambda s`). Both parts are even in `y` for `u_x`, `u_z` and odd for `u_y`, so
/// the symmetry plane's conditions hold.
#[derive(Clone, Copy)]
struct Manufactured {
    s: f64,
    m: f64,
}

impl Manufactured {
    fn displacement(&self, x: f64, y: f64, z: f64) -> [f64; 3] {
        let (u0, _) = solenoidal(x, y, z);
        let u1 = compressive(x, y, z);
        [0, 1, 2].map(|c| u0[c] + self.s * u1[c])
    }

    fn pressure(&self, x: f64, y: f64, z: f64) -> f64 {
        -self.m * compressive_divergence(x, y, z)
    }

    /// `f = -div sigma = grad p - Laplace u - grad(div u)` with
    /// `sigma = -p I + grad u + grad u^T` (G = 1).
    fn body(&self, x: f64, y: f64, z: f64) -> [f64; 3] {
        let (u0, _) = solenoidal(x, y, z);
        let phi = z.exp() + 1.0 + 3.0 * z;
        let grad_div = [
            -x.sin() * y.cos() * phi,
            -x.cos() * y.sin() * phi,
            x.cos() * y.cos() * (z.exp() + 3.0),
        ];
        let laplace_u1 = [
            -x.sin() * y.cos() * z.exp(),
            -2.0 * x.cos() * y.sin() * (1.0 + z),
            x.cos() * y.cos() * (2.0 - 2.0 * z * z),
        ];
        [0, 1, 2].map(|c| -(self.m + self.s) * grad_div[c] + u0[c] - self.s * laplace_u1[c])
    }

    /// On `z = 0` (outward normal `-z`): `t_i = -sigma_iz = p delta_iz - (du_i/dz +
    /// du_z/dx_i)`; there `du_1x/dz = sin x cos y`, `du_1y/dz = cos x sin y` and `u_1z`,
    /// `du_1z/dz` vanish.
    fn traction(&self, x: f64, y: f64) -> [f64; 3] {
        let (_, g) = solenoidal(x, y, 0.0);
        [
            -(g[0][2] + g[2][0]) - self.s * x.sin() * y.cos(),
            -(g[1][2] + g[2][1]) - self.s * x.cos() * y.sin(),
            self.pressure(x, y, 0.0) - 2.0 * g[2][2],
        ]
    }
}

/// Max nodal displacement error and max vertex pressure error (relative to `max |p|`) of
/// the operator for `slab` on the `n`-element uniform mesh of the unit box (half width 1/2).
fn manufactured_errors(slab: Slab, field: Manufactured, n: usize) -> (f64, f64) {
    let geometry = ChannelGeometry::new(1.0, 1.0, SideWalls::Bonded).expect("valid");
    let mesh = ChannelMesh {
        geometry,
        spec: ChannelMeshSpec::coarse(),
        x_vertices: uniform(n, 1.0),
        y_vertices: uniform(n / 2, 0.5),
        z_vertices: uniform(n, 1.0),
    };
    let (xs, ys, zs) = (mesh.x_nodes(), mesh.y_nodes(), mesh.z_nodes());
    let op = ChannelSlab::new(mesh.clone(), slab).expect("factorises");
    let solved = op.solve_with(
        |x, y, z| field.body(x, y, z),
        |x, y| field.traction(x, y),
        |x, y, z| field.displacement(x, y, z),
    );
    let mut eu = 0.0f64;
    for (k, z) in zs.iter().enumerate() {
        for (j, y) in ys.iter().enumerate() {
            for (i, x) in xs.iter().enumerate() {
                let d = solved.displacement(i, j, k);
                let u = field.displacement(*x, *y, *z);
                for c in 0..3 {
                    eu = eu.max((d[c] - u[c]).abs());
                }
            }
        }
    }
    let (mut ep, mut pmax) = (0.0f64, 0.0f64);
    let p = solved.pressure();
    let (vx, vy, vz) = (&mesh.x_vertices, &mesh.y_vertices, &mesh.z_vertices);
    for (k, z) in vz.iter().enumerate() {
        for (j, y) in vy.iter().enumerate() {
            for (i, x) in vx.iter().enumerate() {
                let exact = field.pressure(*x, *y, *z);
                let idx = (k * vy.len() + j) * vx.len() + i;
                ep = ep.max((p[idx] - exact).abs());
                pmax = pmax.max(exact.abs());
            }
        }
    }
    (eu, ep / pmax)
}

#[test]
fn the_slab_operator_converges_at_the_elements_orders_at_every_compressibility() {
    // The incompressible slab (the compressive part absent, any pressure), a nearly
    // incompressible one whose pressure stays of unit size (s = 1/lambda: the locking
    // test) and a compressible one whose field is half compressive (s = 1).
    let incompressible = Manufactured { s: 0.0, m: 1.0 };
    let nearly = Slab::compressible(1e-4).expect("kappa");
    let soft = Slab::compressible(5e-2).expect("kappa");
    let cases = [
        (Slab::INCOMPRESSIBLE, incompressible),
        (
            nearly,
            Manufactured {
                s: 1.0 / nearly.lame_ratio(),
                m: 1.0,
            },
        ),
        (
            soft,
            Manufactured {
                s: 1.0,
                m: soft.lame_ratio(),
            },
        ),
    ];
    let mut finest = Vec::new();
    for (slab, field) in cases {
        let errors: Vec<(f64, f64)> = [2usize, 4, 8]
            .into_iter()
            .map(|n| manufactured_errors(slab, field, n))
            .collect();
        let orders: Vec<(f64, f64)> = errors
            .windows(2)
            .map(|w| ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2()))
            .collect();
        let kappa = slab.compressibility;
        eprintln!("kappa = {kappa:e}: errors (u, p/max p) {errors:?}, orders {orders:?}");
        // Q2 displacement: order 3 at the nodes; Q1 pressure: order 2. The finest pair is
        // in the asymptotic range, the coarsest is not yet.
        let (ou, op) = orders[orders.len() - 1];
        assert!(ou > 2.7, "kappa {kappa}: displacement order {ou}");
        assert!(op > 1.8, "kappa {kappa}: pressure order {op}");
        assert!(
            orders.iter().all(|(u, p)| *u > 2.2 && *p > 1.5),
            "{orders:?}"
        );
        finest.push(errors[2].0);
    }
    // No locking: at lambda/G = 1e4 the displacement error is that of the incompressible
    // slab's (nearly the same field), not grown with lambda.
    assert!(finest[1] < 1.5 * finest[0], "{finest:?}");
}

/// The surface deflection `u_z(x, y = 0, z = 0)` (into the slab) of the channel `geometry`
/// under the normal pressure `L - x` on its surface (the rigid cell's profile at unit
/// flux), at `kappa`, on the coarse graded mesh.
fn deflection_under_linear_pressure(geometry: ChannelGeometry, kappa: f64) -> Vec<(f64, f64)> {
    let mesh = ChannelMesh::new(geometry, ChannelMeshSpec::coarse()).expect("mesh");
    let xs = mesh.x_nodes();
    let op = ChannelSlab::new(mesh, Slab::compressible(kappa).expect("kappa")).expect("factors");
    let length = geometry.length;
    let field = op.solve_with(
        |_, _, _| [0.0; 3],
        |x, _| [0.0, 0.0, length - x],
        |_, _, _| [0.0; 3],
    );
    xs.iter()
        .enumerate()
        .map(|(i, x)| (*x, field.displacement(i, 0, 0)[2]))
        .collect()
}

#[test]
fn the_middle_of_a_long_channel_compresses_as_a_confined_layer() {
    // An infinite layer bonded at z = 1 under the normal load P = a - b x on z = 0 has the
    // polynomial solution u_z = (c x + d0)(1 - z), u_x = (lambda + 1) c z^2/2 - c z + a0
    // with c = -b/(lambda + 2G), d0 = a/(lambda + 2G): the surface sinks by
    // P/(lambda + 2G) exactly, and not at all for the incompressible slab. The bonded end
    // walls disturb it by a deflection that decays like exp(-0.77 x/d) (measured), so in
    // the middle of L/d = 32 the incompressible slab barely moves, and what compressibility
    // adds there is the layer's law.
    let length = 32.0;
    let cases = [(SideWalls::Frictionless, 2.0), (SideWalls::Bonded, 32.0)];
    for (walls, width) in cases {
        let geometry = ChannelGeometry::new(length, width, walls).expect("valid");
        let middle = |profile: &[(f64, f64)]| -> Vec<(f64, f64)> {
            profile
                .iter()
                .filter(|(x, _)| (x - length / 2.0).abs() <= 2.0)
                .copied()
                .collect()
        };
        let rigid = middle(&deflection_under_linear_pressure(geometry, 0.0));
        assert!(rigid.len() >= 3, "nodes in the middle: {}", rigid.len());
        let still = rigid
            .iter()
            .map(|(x, w)| (w / (length - x)).abs())
            .fold(0.0, f64::max);
        eprintln!("{walls:?} W/d = {width}, incompressible: max |w|/P in the middle {still:.2e}");
        assert!(still < 1e-5, "{walls:?}: {still:.2e}");
        for kappa in [1e-4, 3e-2] {
            let lame = Slab::compressible(kappa).expect("kappa").lame_ratio();
            let soft = middle(&deflection_under_linear_pressure(geometry, kappa));
            let mut worst = 0.0f64;
            for ((x, w), (_, w0)) in soft.iter().zip(&rigid) {
                let layer = (length - x) / (lame + 2.0);
                worst = worst.max(((w - w0) / layer - 1.0).abs());
            }
            eprintln!(
                "{walls:?} W/d = {width}, kappa = {kappa:e}: compression P/(lambda + 2G) = {:.3e} P, relative misfit in the middle {worst:.2e}",
                1.0 / (lame + 2.0)
            );
            assert!(worst < 1e-3, "{walls:?}, kappa {kappa}: {worst:.2e}");
        }
    }
}

/// The branch of the plane-strain channel `L/d = 8` for `slab` on the mesh `spec`.
fn plane_strain_fold(slab: Slab, spec: ChannelMeshSpec) -> ChannelOutcome {
    let g = ChannelGeometry::new(8.0, 1.0, SideWalls::Frictionless).expect("valid");
    let problem = ChannelProblem::new(g, spec, slab).expect("set up");
    problem.fold(&mut unobserved).expect("the branch is traced")
}

#[test]
fn compressibility_raises_the_channel_cutoff_linearly_then_removes_the_fold() {
    let spec = ChannelMeshSpec::default_mesh();
    let fold_at = |kappa: f64| plane_strain_fold(Slab::compressible(kappa).expect("kappa"), spec);
    let c0 = fold_at(0.0).fold().expect("folds").point.flux;
    let shift = |kappa: f64| fold_at(kappa).fold().expect("folds").point.flux / c0 - 1.0;
    let (d1, d2) = (shift(1e-5), shift(1e-4));
    eprintln!("relative shift of Lambda_c: {d1:.4e} at kappa = 1e-5, {d2:.4e} at 1e-4");
    assert!(d1 > 0.0 && d2 > 0.0);
    // Linear at small kappa: ten times kappa, ten times the shift (to 10 %).
    assert!((d2 / d1 / 10.0 - 1.0).abs() < 0.1, "{d1:.3e}, {d2:.3e}");
    // Beyond the critical compressibility the branch rises to near contact unfolded.
    let ChannelOutcome::NoFold { max_bulge, .. } = fold_at(1e-3) else {
        panic!("the channel at kappa = 1e-3 still folds");
    };
    assert!(max_bulge > 0.95);
}

#[test]
fn the_critical_compressibility_is_bracketed_independently_of_the_step_and_converges_in_the_corner()
{
    use softfuse_solver::channel::compressibility::{critical_compressibility, cusp_settings};
    let g = ChannelGeometry::new(8.0, 1.0, SideWalls::Frictionless).expect("valid");
    let bracket = |mesh: &str, settings: ChannelSettings| {
        let m = ChannelMesh::new(g, ChannelMeshSpec::parse(mesh).expect("mesh")).expect("mesh");
        let b = critical_compressibility(&m, settings, 0.02, &mut unobserved)
            .expect("searched")
            .expect("the incompressible slab folds");
        eprintln!(
            "{mesh}, bulge step {}: kappa* in ({:.4e}, {:.4e}), tried {:?}",
            settings.bulge_step, b.folds_at, b.no_fold_at, b.tried
        );
        // Each end is what its trace found.
        assert!(b.tried.contains(&(b.folds_at, Some(b.fold_flux))));
        assert!(b.tried.contains(&(b.no_fold_at, None)));
        assert!(b.no_fold_at / b.folds_at <= 1.02);
        b
    };
    let s = cusp_settings();
    let quarter = ChannelSettings {
        bulge_step: s.bulge_step / 4.0,
        ..s
    };
    let (a, b) = (bracket("default", s), bracket("default", quarter));
    // A quarter of the step finds the same bracket (to its width).
    assert!(
        (a.middle() / b.middle() - 1.0).abs() < 0.02,
        "{a:?} vs {b:?}"
    );
    // The fold's own step (four times coarser) steps over the shallow fold near the cusp.
    let coarse_step = bracket("default", ChannelSettings::default());
    assert!(coarse_step.middle() < 0.98 * a.middle());
    // Grading the corner twice as densely, twice: the bracket converges (the second
    // refinement moves it less than the first), towards the fine mesh's.
    let (c1, c2) = (
        bracket("default-corners1", s),
        bracket("default-corners2", s),
    );
    let (d1, d2) = (
        (c1.middle() - a.middle()).abs(),
        (c2.middle() - c1.middle()).abs(),
    );
    assert!(d2 < 0.5 * d1, "{d1:.2e} then {d2:.2e}");
    // The plane-strain channel's kappa* lies near the radial cell's at large A (4.1e-4 at
    // A = 50, data/critical_compressibility.csv).
    assert!(c2.middle() > 4e-4 && c2.middle() < 5.5e-4, "{c2:?}");
}
