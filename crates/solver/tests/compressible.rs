//! Verification of the compressible slab (`kappa = G/K > 0`): exact uniform compression,
//! the volume the solid gives up, a manufactured solution with observed order at finite
//! `kappa`, continuity of the fold as `kappa -> 0`, its linear response at small `kappa`,
//! and the cusp where the fold disappears.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]
#![allow(clippy::needless_range_loop)]

mod common;

use softfuse_solver::compressibility::{critical_compressibility, flattest_at, trace_branch};
use softfuse_solver::elastic::{SlabOperator, quadratic_basis};
use softfuse_solver::mesh::{Geometry, Grading, Mesh, MeshSpec};
use softfuse_solver::{Slab, SolverError, SteadyProblem};

fn operator(aspect: f64, kappa: f64) -> SlabOperator {
    let geometry = Geometry::axisymmetric(aspect).unwrap();
    let mesh = Mesh::new(geometry, MeshSpec::coarse(), &Grading::default()).unwrap();
    SlabOperator::with_slab(mesh, Slab::compressible(kappa).unwrap()).unwrap()
}

fn surface_loaded(op: &SlabOperator, pressure: impl Fn(f64) -> f64) -> Vec<f64> {
    let f = op.surface_load(pressure);
    let mut load = vec![0.0; op.n_total()];
    for (i, fi) in f.iter().enumerate() {
        load[2 * i + 1] = *fi;
    }
    load
}

#[test]
fn a_confined_layer_under_uniform_pressure_compresses_by_p_over_lambda_plus_2g() {
    // Away from the side wall (whose no-slip condition u_z = 0 perturbs the layer within a
    // few depths) the slab is in uniaxial strain: u_r = 0, u_z = P (1 - z)/(lambda + 2G),
    // p = lambda/(lambda + 2G) P. Checked on the columns more than 15 depths from the wall.
    let aspect = 30.0;
    for kappa in [1e-4, 1e-2, 0.1] {
        let op = operator(aspect, kappa);
        let slab = Slab::compressible(kappa).unwrap();
        let field = op.solve(&surface_loaded(&op, |_| 1.0), None);
        let expected = 1.0 / (slab.lame_ratio() + 2.0);
        let s_nodes = op.surface_nodes().to_vec();
        let far: Vec<usize> = (0..s_nodes.len())
            .filter(|&i| s_nodes[i] < aspect - 15.0)
            .collect();
        let w = field.surface_deflection();
        let dev = far
            .iter()
            .fold(0.0_f64, |m, &i| m.max((w[i] - expected).abs()));
        let max_ur = far
            .iter()
            .flat_map(|&i| (0..field.n_qz).map(move |j| (i, j)))
            .fold(0.0_f64, |m, (i, j)| {
                m.max(field.node_displacement(i, j)[0].abs())
            });
        let p_expected = slab.lame_ratio() / (slab.lame_ratio() + 2.0);
        let n_ps = op.mesh().n_s() + 1;
        let dp = (0..field.pressure.len())
            .filter(|k| op.mesh().s_vertices[k % n_ps] < aspect - 15.0)
            .fold(0.0_f64, |m, k| {
                m.max((field.pressure[k] - p_expected).abs())
            });
        // Near the wall it is not uniaxial (the test can fail).
        let wall = w[s_nodes.len() - 3];
        assert!(
            (wall - expected).abs() > 1e-2 * expected,
            "wall column {wall} vs {expected}"
        );
        eprintln!(
            "kappa {kappa:e}: w = {expected:.6e} expected, max dev {dev:.1e}, max |u_r| {max_ur:.1e}, max |p - p*| {dp:.1e}"
        );
        // The wall's perturbation decays like exp(-0.74 x): e^-11 ~ 2e-5 of the strain at
        // 15 depths for the slowest mode.
        assert!(dev < 1e-4 * expected, "kappa {kappa}: {dev}");
        assert!(max_ur < 1e-4 * expected, "kappa {kappa}: u_r = {max_ur}");
        assert!(dp < 1e-4, "kappa {kappa}: p off by {dp}");
    }
    // The incompressible slab does not move at all under the same load.
    let op = operator(6.0, 0.0);
    let w = op
        .solve(&surface_loaded(&op, |_| 1.0), None)
        .surface_deflection();
    assert!(w.iter().all(|v| v.abs() < 1e-10));
}

/// `int w r dr` over the surface equals the volume the solid loses,
/// `(G/lambda) int p r dr dz`: the discrete constraint tested with `q = 1`.
#[test]
fn the_gap_gains_exactly_the_volume_the_solid_loses() {
    for kappa in [0.0, 1e-4, 1e-2] {
        let op = operator(4.0, kappa);
        let slab = Slab::compressible(kappa).unwrap();
        let field = op.solve(&surface_loaded(&op, |s| (4.0 - s).powi(2)), None);
        let mesh = op.mesh();
        let nodes = op.surface_nodes();
        let w = field.surface_deflection();
        let gauss = common::gauss_legendre_5();
        let mut surface = 0.0;
        for e in 0..mesh.n_s() {
            let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
            for (t, wt) in gauss.points.iter().zip(&gauss.weights) {
                let b = quadratic_basis(*t);
                let v = b[0] * w[2 * e] + b[1] * w[2 * e + 1] + b[2] * w[2 * e + 2];
                let s = s0 + (s1 - s0) * t;
                surface += wt * (s1 - s0) * v * s;
            }
        }
        let mut solid = 0.0;
        for ez in 0..mesh.n_z() {
            let (z0, hz) = (
                mesh.z_vertices[ez],
                mesh.z_vertices[ez + 1] - mesh.z_vertices[ez],
            );
            let _ = z0;
            for es in 0..mesh.n_s() {
                let (s0, hs) = (
                    mesh.s_vertices[es],
                    mesh.s_vertices[es + 1] - mesh.s_vertices[es],
                );
                for (ts, ws) in gauss.points.iter().zip(&gauss.weights) {
                    for (tz, wz) in gauss.points.iter().zip(&gauss.weights) {
                        let (_, p) = common::field_at(mesh, &field, (es, ez), (*ts, *tz));
                        solid += ws * wz * hs * hz * (s0 + hs * ts) * p;
                    }
                }
            }
        }
        let lost = slab.inverse_lame_ratio() * solid;
        let scale = w.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        eprintln!(
            "kappa {kappa:e}: int w r dr = {surface:.6e}, solid loses {lost:.6e} (max |w| {scale:.2e})"
        );
        assert!(scale > 1e-2, "the load moves the surface");
        assert!(
            (surface - lost).abs() < 1e-9 * scale,
            "kappa {kappa}: {surface} vs {lost}"
        );
        if kappa > 0.0 {
            assert!(
                lost > 1e-3 * scale,
                "a compressible slab does lose volume: {lost}"
            );
        }
    }
}

/// Manufactured field (not divergence-free) with `p = -(lambda/G) div u`, exact for the
/// compressible slab, in the axisymmetric geometry.
struct Manufactured {
    lame: f64,
}

impl Manufactured {
    fn u(&self, s: f64, z: f64) -> [f64; 2] {
        [
            s.sin() * (1.0 - z * z) * (2.0 - s),
            (s * 0.7).cos() * (1.0 - z).powi(2) * (2.0 - s),
        ]
    }
    fn grad(&self, s: f64, z: f64) -> [[f64; 2]; 2] {
        let h = 1e-4;
        let d = |f: &dyn Fn(f64) -> f64, x: f64| {
            (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
        };
        [
            [d(&|x| self.u(x, z)[0], s), d(&|y| self.u(s, y)[0], z)],
            [d(&|x| self.u(x, z)[1], s), d(&|y| self.u(s, y)[1], z)],
        ]
    }
    fn pressure(&self, s: f64, z: f64) -> f64 {
        let g = self.grad(s, z);
        -self.lame * (g[0][0] + self.u(s, z)[0] / s + g[1][1])
    }
    fn stress(&self, s: f64, z: f64) -> [f64; 4] {
        let (g, u, p) = (self.grad(s, z), self.u(s, z), self.pressure(s, z));
        [
            -p + 2.0 * g[0][0],
            g[0][1] + g[1][0],
            -p + 2.0 * g[1][1],
            -p + 2.0 * u[0] / s,
        ]
    }
    fn body(&self, s: f64, z: f64) -> [f64; 2] {
        let h = 1e-3;
        let d = |f: &dyn Fn(f64) -> f64, x: f64| {
            (-f(x + 2.0 * h) + 8.0 * f(x + h) - 8.0 * f(x - h) + f(x - 2.0 * h)) / (12.0 * h)
        };
        let st = self.stress(s, z);
        [
            -(d(&|x| self.stress(x, z)[0], s)
                + d(&|y| self.stress(s, y)[1], z)
                + (st[0] - st[3]) / s),
            -(d(&|x| self.stress(x, z)[1], s) + d(&|y| self.stress(s, y)[2], z) + st[1] / s),
        ]
    }
}

fn mms_errors(kappa: f64, n_s: usize, n_z: usize) -> (f64, f64) {
    let uniform =
        |n: usize, len: f64| -> Vec<f64> { (0..=n).map(|k| len * k as f64 / n as f64).collect() };
    let mesh = Mesh {
        geometry: Geometry::Axisymmetric { aspect_ratio: 2.0 },
        spec: MeshSpec::coarse(),
        s_vertices: uniform(n_s, 2.0),
        z_vertices: uniform(n_z, 1.0),
    };
    let slab = Slab::compressible(kappa).unwrap();
    let exact = Manufactured {
        lame: slab.lame_ratio(),
    };
    let op = SlabOperator::with_slab(mesh.clone(), slab).unwrap();
    // Keep the body-force evaluation away from the axis (the exact field is regular there
    // but the finite differences of u_r/r are not).
    let load = op.load_vector(
        |s, z| exact.body(s.max(1e-3), z),
        |s| {
            let st = exact.stress(s.max(1e-3), 0.0);
            [-st[1], -st[2]]
        },
    );
    let essential = op.essential_values(|s, z| exact.u(s, z));
    let field = op.solve(&load, Some(&essential));
    let rule = common::gauss_legendre_5();
    let (mut eu, mut ep, mut nu, mut np) = (0.0, 0.0, 0.0, 0.0);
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
                    let (u, p) = common::field_at(&mesh, &field, (es, ez), (*ts, *tz));
                    let ue = exact.u(s, z);
                    let pe = exact.pressure(s, z);
                    let dv = ws * wz * hs * hz * s;
                    eu += dv * ((u[0] - ue[0]).powi(2) + (u[1] - ue[1]).powi(2));
                    nu += dv * (ue[0].powi(2) + ue[1].powi(2));
                    ep += dv * (p - pe).powi(2);
                    np += dv * pe * pe;
                }
            }
        }
    }
    ((eu / nu).sqrt(), (ep / np).sqrt())
}

#[test]
fn manufactured_solution_at_finite_compressibility_converges_at_element_order() {
    for kappa in [1e-4, 0.05] {
        // (At kappa = 1e-4 the 4 x 2 mesh is far from asymptotic: start at 8 x 4.)
        let errors: Vec<(f64, f64)> = [(8, 4), (16, 8), (32, 16)]
            .iter()
            .map(|&(a, b)| mms_errors(kappa, a, b))
            .collect();
        let pu = (errors[1].0 / errors[2].0).log2();
        let pp = (errors[1].1 / errors[2].1).log2();
        eprintln!("kappa {kappa:e}: relative errors {errors:?}, order u {pu:.3}, p {pp:.3}");
        // Taylor–Hood Q2–Q1: displacement O(h^3), pressure O(h^2), uniformly in kappa
        // (no locking as kappa -> 0: the constants do not grow).
        // (At kappa = 1e-4 this field's divergence is O(1), so its pressure is O(1e4) and
        // the displacement error is still pre-asymptotic, converging faster than h^3.)
        assert!(
            (2.6..4.0).contains(&pu),
            "kappa {kappa}: displacement order {pu}"
        );
        assert!(
            (1.7..3.2).contains(&pp),
            "kappa {kappa}: pressure order {pp}"
        );
        assert!(
            errors[2].0 < 5e-3,
            "kappa {kappa}: finest displacement error {}",
            errors[2].0
        );
    }
}

fn fold_c(aspect: f64, kappa: f64) -> f64 {
    let g = Geometry::axisymmetric(aspect).unwrap();
    SteadyProblem::compressible(g, Slab::compressible(kappa).unwrap(), MeshSpec::coarse())
        .unwrap()
        .fold()
        .unwrap()
        .c_crit
}

#[test]
fn zero_compressibility_is_the_incompressible_solver_bit_for_bit() {
    let g = Geometry::axisymmetric(8.57).unwrap();
    let a = SteadyProblem::new(g, MeshSpec::coarse()).unwrap();
    let b = SteadyProblem::compressible(g, Slab::INCOMPRESSIBLE, MeshSpec::coarse()).unwrap();
    let (ka, kb) = (a.compliance(), b.compliance());
    for i in 0..ka.nrows() {
        for j in 0..ka.ncols() {
            assert_eq!(ka[(i, j)].to_bits(), kb[(i, j)].to_bits());
        }
    }
    assert_eq!(
        a.fold().unwrap().c_crit.to_bits(),
        b.fold().unwrap().c_crit.to_bits()
    );
}

#[test]
fn the_fold_moves_continuously_and_linearly_at_small_compressibility() {
    let c0 = fold_c(8.57, 0.0);
    let tiny = fold_c(8.57, 1e-10);
    let (c1, c2) = (fold_c(8.57, 1e-5), fold_c(8.57, 2e-5));
    let (s1, s2) = ((c1 - c0) / 1e-5, (c2 - c0) / 2e-5);
    eprintln!(
        "C(0) = {c0:.9}, C(1e-10) - C(0) = {:.2e}, dC/dkappa {s1:.3} (1e-5), {s2:.3} (2e-5)",
        tiny - c0
    );
    // No jump at kappa -> 0 (the mixed form does not lock) ...
    assert!((tiny - c0).abs() < 1e-7 * c0, "{tiny} vs {c0}");
    // ... and a linear start: the slopes over 1e-5 and 2e-5 agree to a few percent.
    assert!(s1 > 0.0, "compressibility raises the cutoff: {s1}");
    assert!((s1 - s2).abs() < 0.05 * s1, "{s1} vs {s2}");
}

#[test]
fn the_fold_disappears_in_a_cusp_and_the_branch_then_rises_monotonically() {
    let g = Geometry::axisymmetric(8.57).unwrap();
    let star = critical_compressibility(g, MeshSpec::coarse(), 1e-3).unwrap();
    eprintln!(
        "A = 8.57, coarse: kappa* = {:.4e} (bulge {:.3}, Lambda {:.4}); samples {:?}",
        star.kappa_star, star.bulge_height, star.rim_flux, star.samples
    );
    assert!(star.kappa_star > 1e-5 && star.kappa_star < 1e-2);
    // The smallest slope of the branch changes sign there: below, a fold; above, none.
    let below = flattest_at(g, 0.8 * star.kappa_star, MeshSpec::coarse()).unwrap();
    let above = flattest_at(g, 1.25 * star.kappa_star, MeshSpec::coarse()).unwrap();
    assert!(
        below.slope < 0.0 && above.slope > 0.0,
        "{below:?} {above:?}"
    );
    let fold_below = SteadyProblem::compressible(
        g,
        Slab::compressible(0.8 * star.kappa_star).unwrap(),
        MeshSpec::coarse(),
    )
    .unwrap()
    .fold();
    assert!(fold_below.is_ok(), "{fold_below:?}");
    // Above kappa*, the flux rises monotonically with the bulge, up to 0.95 b.
    let problem = SteadyProblem::compressible(
        g,
        Slab::compressible(2.0 * star.kappa_star).unwrap(),
        MeshSpec::coarse(),
    )
    .unwrap();
    let trace = trace_branch(&problem, 0.95, 1e3).unwrap();
    let rising = trace.points.windows(2).all(|p| p[1].flux >= p[0].flux);
    eprintln!(
        "2 kappa*: {} points, last {:?}, {}",
        trace.points.len(),
        trace.points.last(),
        trace.stopped
    );
    assert!(rising, "the branch rises monotonically above kappa*");
    assert!(
        trace.points.last().unwrap().bulge_height >= 0.95
            || trace.points.last().unwrap().rim_flux >= 1e3
    );
    // The fold is refused by the solver there, with the reason.
    match problem.fold() {
        Err(SolverError::NoFold { .. }) | Err(SolverError::ContinuationStalled { .. }) => {}
        other => panic!("expected no fold above kappa*, got {other:?}"),
    }
}

#[test]
fn the_2d_layer_refuses_compressibility_with_the_reason() {
    let g = Geometry::boundary_layer(10.0).unwrap();
    let e = SteadyProblem::compressible(g, Slab::compressible(1e-4).unwrap(), MeshSpec::coarse())
        .unwrap_err();
    assert!(e.is_input());
    assert!(e.to_string().contains("finite aspect ratio"), "{e}");
}

/// Where compressibility acts: at the same flux (0.95 F_c of the incompressible cell), the
/// compressible slab's surface differs from the incompressible one mostly under the bulge,
/// within half a depth of the wall, by a profile that does not depend on A (the rim
/// boundary layer), and by far more than the local column compression there: the bulge
/// loses the material that the high solid pressure of the rim layer compresses.
#[test]
fn compressibility_acts_in_the_rim_layer_independently_of_a() {
    let kappa = 2e-4;
    let profile = |a: f64| -> (Vec<(f64, f64)>, f64) {
        let g = Geometry::axisymmetric(a).unwrap();
        let p0 = SteadyProblem::new(g, MeshSpec::coarse()).unwrap();
        let f = 0.95 * p0.fold().unwrap().f_crit;
        let s0 = p0.solve_at_flux(f, None).unwrap();
        let slab = Slab::compressible(kappa).unwrap();
        let p1 = SteadyProblem::compressible(g, slab, MeshSpec::coarse()).unwrap();
        let s1 = p1.solve_at_flux(f, Some(&s0.deflection)).unwrap();
        let dw: Vec<(f64, f64)> = p0
            .nodes()
            .iter()
            .zip(s1.deflection.iter().zip(&s0.deflection))
            .map(|(r, (a1, a0))| (a - r, a1 - a0))
            .collect();
        // The local column compression at the bulge: (G/lambda) int p dz under it.
        let mesh = Mesh::new(g, MeshSpec::coarse(), &Grading::default()).unwrap();
        let op = SlabOperator::with_slab(mesh.clone(), slab).unwrap();
        let h = p1.surface_load_per_flux(&s1.deflection).unwrap();
        let mut load = vec![0.0; op.n_total()];
        for (i, hi) in h.iter().enumerate() {
            load[2 * i + 1] = f * hi;
        }
        let field = op.solve(&load, None);
        let n_ps = mesh.n_s() + 1;
        let (x_peak, _) =
            dw.iter().fold(
                (0.0, 0.0_f64),
                |b, &(x, d)| if d.abs() > b.1 { (x, d.abs()) } else { b },
            );
        let i = (0..n_ps)
            .min_by(|p, q| {
                (a - mesh.s_vertices[*p] - x_peak)
                    .abs()
                    .total_cmp(&(a - mesh.s_vertices[*q] - x_peak).abs())
            })
            .unwrap();
        let column: f64 = (0..mesh.n_z())
            .map(|j| {
                let dz = mesh.z_vertices[j + 1] - mesh.z_vertices[j];
                0.5 * dz * (field.pressure[j * n_ps + i] + field.pressure[(j + 1) * n_ps + i])
            })
            .sum();
        (dw, slab.inverse_lame_ratio() * column)
    };
    let (near, col_near) = profile(8.57);
    let (wide, col_wide) = profile(30.0);
    let peak = |d: &[(f64, f64)]| {
        d.iter().fold(
            (0.0, 0.0_f64),
            |b, &(x, v)| if v.abs() > b.1 { (x, v.abs()) } else { b },
        )
    };
    let (x8, d8) = peak(&near);
    let (x30, d30) = peak(&wide);
    eprintln!(
        "dw peak {d8:.3e} at A - r = {x8:.3} (A = 8.57), {d30:.3e} at {x30:.3} (A = 30); column compression {col_near:.2e}, {col_wide:.2e}"
    );
    assert!(
        x8 < 0.5 && x30 < 0.5,
        "the change sits under the bulge: {x8}, {x30}"
    );
    assert!(
        (d8 - d30).abs() < 0.1 * d8,
        "the same in both cells: {d8} vs {d30}"
    );
    assert!(
        d8 > 3.0 * col_near.abs(),
        "more than local compression: {d8} vs {col_near}"
    );
    // Compressibility lowers the bulge (positive dw = surface pushed into the slab).
    let at = |d: &[(f64, f64)], x: f64| {
        d.iter()
            .min_by(|p, q| (p.0 - x).abs().total_cmp(&(q.0 - x).abs()))
            .unwrap()
            .1
    };
    assert!(at(&near, x8) > 0.0);
    for x in [0.1, 0.2, 0.4] {
        let (u, v) = (at(&near, x), at(&wide, x));
        assert!(
            (u - v).abs() < 0.15 * u.abs().max(v.abs()),
            "A - r = {x}: {u} vs {v}"
        );
    }
}

/// Above its cutoff a compressible slab (kappa < kappa*) does not choke: the time run
/// leaves the ghost of the fold and settles on the upper branch, a nearly closed,
/// throttling steady state that the steady solver confirms; the incompressible slab at the
/// same overload chokes.
#[test]
fn above_the_cutoff_a_compressible_slab_settles_in_a_throttled_state() {
    use softfuse_solver::transient::{Outcome, Supply, TransientSettings, simulate};
    let g = Geometry::axisymmetric(8.57).unwrap();
    let slab = Slab::compressible(2e-4).unwrap();
    let problem = SteadyProblem::compressible(g, slab, MeshSpec::coarse()).unwrap();
    let fc = problem.fold().unwrap().f_crit;
    let run = simulate(
        &problem,
        Supply::Flux(1.05 * fc),
        TransientSettings::default(),
    )
    .unwrap();
    let last = run.samples.last().unwrap();
    eprintln!(
        "kappa 2e-4, 1.05 F_c: {:?}, final min gap {:.4}, outflux {:.6} vs {:.6}",
        run.outcome,
        last.min_gap,
        last.outflux,
        1.05 * fc
    );
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    assert!(last.min_gap < 0.2, "nearly closed: {}", last.min_gap);
    assert!(
        (last.outflux - 1.05 * fc).abs() < 1e-6 * fc,
        "the flux still passes"
    );
    // The steady solver, started from the final state, converges to it (a true steady state).
    let steady = problem
        .solve_at_flux(1.05 * fc, Some(&run.deflection))
        .unwrap();
    let diff = steady
        .deflection
        .iter()
        .zip(&run.deflection)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-4, "late-time state vs steady solver: {diff}");
    // The incompressible cell at the same overload of its own cutoff chokes.
    let p0 = SteadyProblem::new(g, MeshSpec::coarse()).unwrap();
    let f0 = p0.fold().unwrap().f_crit;
    let choke = simulate(&p0, Supply::Flux(1.05 * f0), TransientSettings::default()).unwrap();
    assert!(
        matches!(choke.outcome, Outcome::Choked { .. }),
        "{:?}",
        choke.outcome
    );
}
