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

    /// `P(r_in) = int_{r_in}^S omega q g^-3 ds` from the local flux `q = F - dV/dt` of
    /// the state `w` changing at `rate` (`None` for the 2D layer or a closed gap).
    pub(super) fn inlet_pressure(&self, w: &[f64], rate: &[f64], flux: f64) -> Option<f64> {
        if self.pressure_mask.is_empty() {
            return None;
        }
        let np = self.quad.position.len();
        let (mut c, mut dc, mut q) = (vec![0.0; np], vec![0.0; np], vec![0.0; np]);
        self.point_values(w, rate, flux, &mut c, &mut dc, &mut q)
            .ok()?;
        let mut pressure = 0.0;
        for (p, (mask, q)) in self.pressure_mask.iter().zip(&q).enumerate() {
            if *mask > 0.0 {
                let g = gap_on_element(w, self.quad.element[p], &self.quad.basis[p]);
                pressure += self.quad.weight[p] * q / (g * g * g);
            }
        }
        // From the port to the vertex the integral starts at: `int q/(r g^3) dr` with the
        // flux of the port (near the axis it varies slowly): `F` less the rate of change
        // of the volume inside the port's element, pro rata.
        let r_in = self.pressure_radius?;
        let nodes = self.problem.nodes();
        let geometry = self.problem.geometry();
        let e = (0..(nodes.len() - 1) / 2)
            .find(|e| nodes[2 * e + 2] >= r_in)
            .unwrap_or(0);
        let share = ((r_in - nodes[2 * e]) / (nodes[2 * e + 2] - nodes[2 * e])).clamp(0.0, 1.0);
        let vdot = crate::lubrication::deflection_volume(
            &geometry,
            &nodes[..=2 * e + 2],
            &rate[..=2 * e + 2],
        );
        let q_port = flux - share * vdot;
        let stretch =
            crate::lubrication::gap_integral(&geometry, nodes, w, r_in, self.pressure_vertex)?;
        Some(pressure + q_port * stretch)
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
        let inner_volume = inner(&solved.w) - self.volume_origin.1;
        let inner_rate = inner(&solved.rate);
        let t_new = self.time + h;
        let injected = self.last.injected + 0.5 * h * (self.last.flux_in + solved.flux);
        let inner_q = solved.flux - inner_rate;
        let prev_inner_q = if self.steps == 0 && !self.started_full {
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
            front: if self.started_full {
                None
            } else {
                self.front(&solved.w, injected)
            },
            injected,
            outflow: self.last.outflow
                + 0.5
                    * h
                    * (if self.steps == 0 && !self.started_full {
                        outflux
                    } else {
                        self.last.outflux
                    } + outflux),
            gap_volume_change: deflection_volume(&g, nodes, &solved.w) - self.volume_origin.0,
            inner_volume,
            inner_outflow: self.last.inner_outflow + 0.5 * h * (prev_inner_q + inner_q),
            rate: solved.rate.iter().fold(0.0, |m, v| m.max(v.abs())),
            step_size: h,
            inlet_pressure: self.inlet_pressure(&solved.w, &solved.rate, solved.flux),
        };
        (sample, inner_q)
    }
}

/// The surface vertex (`s > 0`) nearest to `radius`.
pub(super) fn snap_to_vertex(nodes: &[f64], radius: f64) -> f64 {
    nodes
        .iter()
        .step_by(2)
        .copied()
        .filter(|s| *s > 0.0)
        .min_by(|a, b| (a - radius).abs().total_cmp(&(b - radius).abs()))
        .unwrap_or(radius)
}

/// The mask of the points beyond `radius` (1 there, 0 inside).
pub(super) fn beyond(points: &[f64], radius: f64) -> Vec<f64> {
    points
        .iter()
        .map(|s| if *s > radius { 1.0 } else { 0.0 })
        .collect()
}
