//! Helpers shared by the solver's integration tests.

use softfuse_solver::elastic::{SlabField, quadratic_basis};
use softfuse_solver::mesh::Mesh;

/// Displacement `(u_s, u_z)` (biquadratic) and pressure (bilinear) of `field` at the
/// reference point `(ts, tz)` of element `(es, ez)`.
pub(crate) fn field_at(
    mesh: &Mesh,
    field: &SlabField,
    (es, ez): (usize, usize),
    (ts, tz): (f64, f64),
) -> ([f64; 2], f64) {
    let (bs, bz) = (quadratic_basis(ts), quadratic_basis(tz));
    let mut u = [0.0; 2];
    for jz in 0..3 {
        for js in 0..3 {
            let nd = field.node_displacement(2 * es + js, 2 * ez + jz);
            u[0] += bs[js] * bz[jz] * nd[0];
            u[1] += bs[js] * bz[jz] * nd[1];
        }
    }
    let n_ps = mesh.n_s() + 1;
    let weights = [
        (1.0 - ts) * (1.0 - tz),
        ts * (1.0 - tz),
        (1.0 - ts) * tz,
        ts * tz,
    ];
    let vertices = [
        ez * n_ps + es,
        ez * n_ps + es + 1,
        (ez + 1) * n_ps + es,
        (ez + 1) * n_ps + es + 1,
    ];
    let p = weights
        .iter()
        .zip(vertices)
        .map(|(c, k)| c * field.pressure[k])
        .sum();
    (u, p)
}

/// A tabulated quadrature rule on [0, 1] for the tests' error norms.
pub(crate) struct Rule {
    pub(crate) points: [f64; 5],
    pub(crate) weights: [f64; 5],
}

/// The 5-point Gauss–Legendre rule mapped to [0, 1] (exact to degree 9), from the
/// tabulated nodes `0, +/- sqrt(5 -+ 2 sqrt(10/7))/3` and weights `128/225, (322 +/- 13
/// sqrt 70)/900` on [-1, 1]: independent of the solver's own quadrature.
pub(crate) fn gauss_legendre_5() -> Rule {
    let a = (5.0 - 2.0 * (10.0_f64 / 7.0).sqrt()).sqrt() / 3.0;
    let b = (5.0 + 2.0 * (10.0_f64 / 7.0).sqrt()).sqrt() / 3.0;
    let wa = (322.0 + 13.0 * 70.0_f64.sqrt()) / 900.0;
    let wb = (322.0 - 13.0 * 70.0_f64.sqrt()) / 900.0;
    let x = [-b, -a, 0.0, a, b];
    let w = [wb, wa, 128.0 / 225.0, wa, wb];
    Rule {
        points: x.map(|x| 0.5 * (x + 1.0)),
        weights: w.map(|w| 0.5 * w),
    }
}
