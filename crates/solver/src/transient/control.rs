//! Step-size control: the local error estimate of an accepted Newton solve and the factor
//! for the next step.

use super::*;

impl Transient<'_> {
    /// The local error allowed in a step to `w`: the tolerance times the smaller of the
    /// deflection scale `max |w|` and the minimum gap (not less than
    /// [`CLOSURE_GAP_FLOOR`]).
    pub(super) fn error_scale(&self, w: &[f64]) -> f64 {
        let wmax = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let gap = 1.0 + w.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
        self.settings.tolerance * wmax.min(gap.max(CLOSURE_GAP_FLOOR)).max(1e-300)
    }

    /// `(err, grow, wmax)`: the error estimate relative to the tolerance (a step is
    /// rejected above 1), the factor for the next step size, and `max |w|`, after a step
    /// of size `h`.
    pub(super) fn local_error(
        &self,
        solved: &Solved,
        predicted: &[f64],
        h: f64,
    ) -> (f64, f64, f64) {
        // Local error estimate (Milne's device): the difference between the BDF-k
        // corrector and the degree-k extrapolation, times the ratio of their error
        // constants (`milne_factor`), relative to the smaller of the deflection scale and
        // the minimum gap. The error scales like h^(k+1): the next step is
        // 0.9 err^(-1/(k+1)) times this one, clamped to [0.2, MAX_GROWTH[k]] (variable-step
        // BDF3 and BDF4 stay zero-stable only for moderate step ratios). The first step
        // (BDF1 with no history to extrapolate from) is taken at the tiny first step and
        // accepted.
        let wmax = solved.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scale = self.error_scale(&solved.w);
        let k = self.step_order();
        let err = solved
            .w
            .iter()
            .zip(predicted)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            * self.milne_factor(h)
            / scale;
        let most = MAX_GROWTH[k.min(MAX_GROWTH.len() - 1)];
        let grow = if err > 0.0 {
            (0.9 * err.powf(-1.0 / (k as f64 + 1.0))).clamp(0.2, most)
        } else {
            most
        };
        if self.past.is_empty() {
            (0.5, 2.0, wmax)
        } else {
            (err, grow, wmax)
        }
    }
}

/// Below this minimum gap (units of b) the allowed local error stops shrinking with the
/// gap. Resolving the last stage of closure relative to the gap itself took half the steps
/// of a run to choke and moved t_choke by 1e-7 relative at A = 8.57, Q/Q_c = 1.05
/// (1.21502859 with the floor at 0, 1.21502847 at 0.05; tolerance 1e-3, BDF4 in t): the gap
/// then falls fast, and an error of a few per cent of it shifts the crossing of the
/// threshold by a few per cent of a very short time. From 0.05 to 0.2 (log-time BDF4,
/// tolerance 3e-5) the steps of a run fell by 16 to 28 % and the choke times at 1.02, 1.05,
/// 2 and 5 Q_c moved by at most 1e-7 relative; at 1.0 (no gap scaling) by up to 1e-4.
pub(super) const CLOSURE_GAP_FLOOR: f64 = 0.2;

/// Largest step-size ratio after a step of order k (index k): BDF1 and BDF2 are
/// zero-stable for ratios up to 2 and 1 + sqrt 2, BDF3 up to about 1.5, BDF4 about 1.2
/// (Calvo, Grande and Grigorieff 1990; Guglielmi and Zennaro 2001).
const MAX_GROWTH: [f64; 5] = [2.0, 2.0, 2.0, 1.5, 1.2];
