//! What a step reports besides the state: the fluid front `r_f` and the sample with its
//! volume bookkeeping (injected, outflow, gap volume change, local flux).

use super::*;

impl Transient<'_> {
    /// `r_f` with `int_0^{r_f} m g ds = volume` (cell only; `None` past the rim).
    pub(super) fn front(&self, w: &[f64], volume: f64) -> Option<f64> {
        let g = self.problem.geometry();
        if !g.is_axisymmetric() {
            return None;
        }
        let nodes = self.problem.nodes();
        let rule = &self.front_rule;
        let mut acc = 0.0;
        for e in 0..(nodes.len() - 1) / 2 {
            let (s0, s1) = (nodes[2 * e], nodes[2 * e + 2]);
            let integral = |t_end: f64| -> f64 {
                rule.points
                    .iter()
                    .zip(&rule.weights)
                    .map(|(t, wt)| {
                        let tt = t * t_end;
                        let b = crate::elastic::quadratic_basis(tt);
                        let gap = gap_on_element(w, e, &b);
                        wt * t_end * (s1 - s0) * gap * g.measure(s0 + (s1 - s0) * tt)
                    })
                    .sum()
            };
            let whole = integral(1.0);
            if acc + whole >= volume {
                // Bisection inside the element (the integrand is positive).
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if acc + integral(mid) < volume {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return Some(s0 + (s1 - s0) * 0.5 * (lo + hi));
            }
            acc += whole;
        }
        None
    }

    /// The sample after a step of size `h` to `solved`, and the flux `q(S/2)` there.
    pub(super) fn sample(&self, solved: &Solved, h: f64) -> (Sample, f64) {
        let nodes = self.problem.nodes();
        let g = self.problem.geometry();
        let (w_min, s_min) = deflection_minimum(nodes, &solved.w);
        let outflux = solved.flux
            - self
                .quad
                .moment
                .iter()
                .zip(&solved.rate)
                .map(|(m, r)| m * r)
                .sum::<f64>();
        // V(S/2) and its rate, integrated up to the mid vertex.
        let mid = self.mid_index;
        let inner = |v: &[f64]| -> f64 { deflection_volume(&g, &nodes[..=mid], &v[..=mid]) };
        let inner_volume = inner(&solved.w);
        let inner_rate = inner(&solved.rate);
        let t_new = self.time + h;
        let injected = self.last.injected + 0.5 * h * (self.last.flux_in + solved.flux);
        let inner_q = solved.flux - inner_rate;
        let prev_inner_q = if self.steps == 0 {
            inner_q
        } else {
            self.last_inner_flux
        };
        let sample = Sample {
            time: t_new,
            flux_in: solved.flux,
            outflux,
            central_deflection: g.is_axisymmetric().then(|| solved.w[0]),
            min_gap: 1.0 + w_min.min(0.0),
            min_gap_distance_from_rim: g.length() - s_min,
            front: self.front(&solved.w, injected),
            injected,
            outflow: self.last.outflow
                + 0.5
                    * h
                    * (if self.steps == 0 {
                        outflux
                    } else {
                        self.last.outflux
                    } + outflux),
            gap_volume_change: deflection_volume(&g, nodes, &solved.w),
            inner_volume,
            inner_outflow: self.last.inner_outflow + 0.5 * h * (prev_inner_q + inner_q),
            rate: solved.rate.iter().fold(0.0, |m, v| m.max(v.abs())),
            step_size: h,
        };
        (sample, inner_q)
    }
}
