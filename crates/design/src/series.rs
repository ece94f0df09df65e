//! The curves a front end draws for a design, computed once when the design changes (the
//! view only draws them): the steady branch's bulge height against the rim flux up to
//! the fold (from the operating-point surrogate) and Q_c swept over each parameter
//! (Eq. 5 with C(A) from the surrogate). SI units.

use crate::calc::{self, Design, Param};
use crate::query::Evaluation;
use softfuse_surrogate::Surrogates;

/// Points of the branch (`Q/Q_c` from 0 to 1) and of each sweep.
pub const BRANCH_POINTS: usize = 80;
pub const SWEEP_POINTS: usize = 60;
/// Each sweep spans the design's value times `2^-1 .. 2^1`.
pub const SWEEP_OCTAVES: f64 = 1.0;

/// Every curve of one evaluated design.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DesignSeries {
    /// `(Lambda = Q/Q_c*, beta/b)` along the steady branch up to the fold.
    pub bulge_branch: Vec<(f64, f64)>,
    /// The operating point on it, when the operating flux is below Q_c.
    pub operating_bulge: Option<(f64, f64)>,
    /// `(value, Q_c)` for each parameter, indexed like [`Param::ALL`].
    pub sweeps: [Vec<(f64, f64)>; 5],
}

/// The curves of `ev`.
pub fn design_series(ev: &Evaluation, s: &Surrogates) -> DesignSeries {
    let (a, c) = (ev.cutoff.aspect_ratio, ev.cutoff.critical_constant.value);
    DesignSeries {
        bulge_branch: bulge_branch(a, c, BRANCH_POINTS, s),
        operating_bulge: operating_bulge(ev, s),
        sweeps: Param::ALL.map(|p| cutoff_sweep(&ev.design, p, s)),
    }
}

/// `(Lambda = Q/Q_c*, beta/b)` along the steady branch at aspect ratio `aspect` (critical
/// constant `c`), at `Q/Q_c = k/points` for `k = 0 ..= points` (up to the fold), from the
/// operating-point surrogate.
pub fn bulge_branch(aspect: f64, c: f64, points: usize, s: &Surrogates) -> Vec<(f64, f64)> {
    (0..=points)
        .filter_map(|k| {
            let ratio = k as f64 / points as f64;
            s.critical
                .operating_point(aspect, ratio)
                .ok()
                .map(|p| (ratio * c, p.bulge_height))
        })
        .collect()
}

/// The operating point `(Lambda, beta/b)` of `ev` on its branch, when its flux is below
/// the cutoff.
pub fn operating_bulge(ev: &Evaluation, s: &Surrogates) -> Option<(f64, f64)> {
    ev.operating.as_ref().filter(|o| !o.chokes).and_then(|o| {
        s.critical
            .operating_point(ev.cutoff.aspect_ratio, o.flux_ratio)
            .ok()
            .map(|p| (o.rim_flux, p.bulge_height))
    })
}

/// Q_c as `p` moves over the design's value times `2^-1 .. 2^1` (points where the cutoff
/// is not defined are left out).
pub fn cutoff_sweep(d: &Design, p: Param, s: &Surrogates) -> Vec<(f64, f64)> {
    let x0 = d.get(p);
    (0..=SWEEP_POINTS)
        .filter_map(|k| {
            let v = x0 * 2f64.powf(SWEEP_OCTAVES * (-1.0 + 2.0 * k as f64 / SWEEP_POINTS as f64));
            calc::cutoff(&d.with(p, v), s)
                .ok()
                .map(|c| (v, c.critical_flux))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curves_pass_through_the_design() {
        let s = crate::surrogate::Surrogates::embedded();
        let p = crate::materials::preset("pnas-small").unwrap();
        let mut q = crate::Query::default();
        q.apply_preset(p);
        q.flux = Some(20e-6 / 60.0);
        let ev = crate::evaluate(&q, s).unwrap();
        let series = design_series(&ev, s);
        // The sweep's middle point is the design itself.
        for (p, sweep) in Param::ALL.into_iter().zip(&series.sweeps) {
            let (v, qc) = sweep[SWEEP_POINTS / 2];
            assert!((v / ev.design.get(p) - 1.0).abs() < 1e-12, "{p:?}");
            assert!((qc / ev.cutoff.critical_flux - 1.0).abs() < 1e-12, "{p:?}");
        }
        // The branch ends at the fold (Lambda = C) and the operating point lies on it.
        let (lambda, _) = *series.bulge_branch.last().unwrap();
        assert!((lambda / ev.cutoff.critical_constant.value - 1.0).abs() < 1e-12);
        let (lo, _) = series.operating_bulge.unwrap();
        assert!(lo > 0.0 && lo < lambda);
    }
}
