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
