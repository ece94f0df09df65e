//! The off-centre inlet on the rays: how its flux enters (a point, or spread as a disc or
//! a ring), the jump it puts in its ray's radial flux, the quadrature across it, and the
//! pressure of that jump alone (the kink the angular fluxes correct for).

use super::RayGrid;
use crate::elastic::quadratic_basis;
use crate::offcentre::dual::Num;
use std::f64::consts::PI;

/// Where the fluid enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Inlet {
    /// At the axis (the axisymmetric cell).
    Axis,
    /// On ray `ray` (0 or `N - 1`), centred at radius `radius > 0`, spread as `shape`.
    Ray {
        ray: usize,
        radius: f64,
        shape: InletShape,
    },
}

/// How the off-centre inlet's flux enters the fluid: the representation of the source
/// (its angular extent is not resolved: all of it enters the inlet's end wedge; what
/// changes is how it is spread in `r`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum InletShape {
    /// A point source at the inlet's centre (the default): `Q_0` jumps at `r = e`.
    Point,
    /// A uniform source over a disc of radius `r_in` (slab depths) about the inlet's
    /// centre: the fraction within radius `r` of the axis is the lens's area over `pi
    /// r_in^2`.
    Disc(f64),
    /// A uniform source on the circle of radius `r_in` (the inlet's wall): the fraction
    /// is the arc's.
    Ring(f64),
}

impl InletShape {
    /// The inlet's radius (0 for the point).
    pub fn radius(self) -> f64 {
        match self {
            InletShape::Point => 0.0,
            InletShape::Disc(a) | InletShape::Ring(a) => a,
        }
    }

    /// The fraction of the source within radius `s` of the axis, for the inlet centred at
    /// `e > radius`, at `s = e - a cos(psi)` (the substitution that makes it smooth).
    pub(crate) fn fraction_at(self, e: f64, psi: f64) -> f64 {
        let a = self.radius();
        let s = e - a * psi.cos();
        match self {
            InletShape::Point => 1.0,
            InletShape::Ring(_) => {
                let c = ((s * s - e * e - a * a) / (2.0 * e * a)).clamp(-1.0, 1.0);
                1.0 - c.acos() / PI
            }
            InletShape::Disc(_) => {
                // The lens of the discs |x| < s and |x - e| < a.
                let c1 = ((e * e + s * s - a * a) / (2.0 * e * s)).clamp(-1.0, 1.0);
                let c2 = ((e * e + a * a - s * s) / (2.0 * e * a)).clamp(-1.0, 1.0);
                let k = ((-e + s + a) * (e + s - a) * (e - s + a) * (e + s + a)).max(0.0);
                (s * s * c1.acos() + a * a * c2.acos() - 0.5 * k.sqrt()) / (PI * a * a)
            }
        }
    }
}

/// The inlet's flux on its ray: `Q` gains `jump` times the fraction of the source within
/// the radius, which rises from 0 at `from` to 1 at `to` (`from = to`: the point).
pub(super) struct Source {
    pub(super) jump: f64,
    pub(super) centre: f64,
    pub(super) shape: InletShape,
    pub(super) from: f64,
    pub(super) to: f64,
}

impl RayGrid {
    /// The inlet's flux on ray `j` per unit `F` (the jump of `Q_j` across the source),
    /// the source's centre, its shape, and the radii it spans.
    pub(super) fn jump(&self, j: usize) -> Option<Source> {
        match self.inlet {
            Inlet::Ray { ray, radius, shape } if ray == j => Some(Source {
                jump: PI / self.widths[j],
                centre: radius,
                shape,
                from: radius - shape.radius(),
                to: radius + shape.radius(),
            }),
            _ => None,
        }
    }

    /// Quadrature of `int_p^q phi(s) f(s) ds` for the source's fraction `phi`: points `s`
    /// and weights with `phi(s)` in them (Gauss in `s` where `phi = 1`, in the angle
    /// `psi` of `s = e - a cos psi` across the source).
    pub(super) fn source_points(&self, source: &Source, p: f64, q: f64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let rule = &self.interval;
        let (lo, hi) = (p.max(source.from), q.min(source.to));
        if hi > lo && source.to > source.from {
            let a = source.shape.radius();
            let angle = |s: f64| ((source.centre - s) / a).clamp(-1.0, 1.0).acos();
            let (t0, t1) = (angle(lo), angle(hi));
            for (u, wu) in rule.points.iter().zip(&rule.weights) {
                let psi = t0 + (t1 - t0) * u;
                let s = source.centre - a * psi.cos();
                let ds = a * psi.sin() * (t1 - t0) * wu;
                out.push((s, ds * source.shape.fraction_at(source.centre, psi)));
            }
        }
        let lo = p.max(source.to);
        if q > lo {
            for (u, wu) in rule.points.iter().zip(&rule.weights) {
                out.push((lo + (q - lo) * u, wu * (q - lo)));
            }
        }
        out
    }

    /// The quadrature of interval `half` (0, 1) of the element from `s0` of length `h`,
    /// as `(t, dt)` in the element's coordinate `t = (s - s0)/h`: Gauss on the interval,
    /// split where the inlet's flux starts, is centred and ends when those fall inside
    /// it (the integrands have kinks there).
    pub(super) fn interval_points(
        &self,
        half: usize,
        s0: f64,
        h: f64,
    ) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (ta, tb) = (0.5 * half as f64, 0.5 * (half as f64 + 1.0));
        // At most the interval's two ends and three breaks, without allocating (this runs
        // for every interval of every flow and Jacobian column).
        let mut breaks = [ta; 5];
        let mut count = 1;
        if let Inlet::Ray { radius, shape, .. } = self.inlet {
            for r in [radius - shape.radius(), radius, radius + shape.radius()] {
                let t = (r - s0) / h;
                if t > ta && t < tb && t > breaks[count - 1] {
                    breaks[count] = t;
                    count += 1;
                }
            }
        }
        breaks[count] = tb;
        let rule = &self.interval;
        (0..count).flat_map(move |i| {
            let (a, b) = (breaks[i], breaks[i + 1]);
            rule.points
                .iter()
                .zip(&rule.weights)
                .map(move |(u, wu)| (a + (b - a) * u, (b - a) * wu))
        })
    }

    /// The pressure of the inlet's flux alone from `s0` to `r` on its ray (unit `F`):
    /// `-jump int_{s0}^r phi(s) g^-3 ds/s`, `g` the element's gap interpolant (`gap_of`
    /// at the quadratic basis of `(s - s0)/h`).
    pub(super) fn jump_pressure<T: Num>(
        &self,
        source: &Source,
        s0: f64,
        r: f64,
        h: f64,
        gap_of: &impl Fn(&[f64; 3]) -> T,
    ) -> T {
        let mut integral = T::c(0.0);
        if r > s0 {
            for (s, w) in self.source_points(source, s0, r) {
                let g = gap_of(&quadratic_basis((s - s0) / h));
                integral = integral + T::c(w / s) / (g * g * g);
            }
        }
        T::c(0.0) - integral * T::c(source.jump)
    }
}
