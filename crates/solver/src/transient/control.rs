//! Step-size control: the local error estimate of an accepted Newton solve and the factor
//! for the next step.

use super::*;

impl Transient<'_> {
    /// `(err, grow, wmax)`: the error estimate relative to the tolerance (a step is
    /// rejected above 1), the factor for the next step size, and `max |w|`.
    pub(super) fn local_error(&self, solved: &Solved, predicted: &[f64]) -> (f64, f64, f64) {
        let s = self.settings;
        // Local error estimate (Milne's device, as used here): the difference
        // between the BDF2 corrector and the predictor, relative to the smaller
        // of the deflection scale and the minimum gap.
        //
        // Derivation and its limits. For a constant step, BDF2's local error is
        // -(2/9) h^3 w''' and a *quadratic* extrapolation predictor's is
        // +h^3 w''', so the corrector's error is (2/9)/(1 + 2/9) = 2/11 ~ 0.2
        // times |corrector - predictor|: the factor 0.2 (0.5 for the first,
        // BDF1 step), and the error then scales like h^3, hence the step factor
        // 0.9 err^(-1/3) clamped to [0.2, 2]. The predictor here is *linear*
        // extrapolation (`predict`), whose own error is O(h^2) w''; so `err`
        // overestimates the BDF2 error where w'' dominates and the steps are
        // smaller than the tolerance needs. It is conservative, not exact: the
        // choke time's time-step error is measured by halving the tolerance,
        // not inferred from this estimate (issue 13 replaces the controller).
        let wmax = solved.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let gap = 1.0
            + solved
                .w
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .min(0.0);
        let scale = s.tolerance * wmax.min(gap).max(1e-300);
        let factor = if self.w_prev.is_none() { 0.5 } else { 0.2 };
        let err = solved
            .w
            .iter()
            .zip(predicted)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            * factor
            / scale;
        let grow = if err > 0.0 {
            (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 2.0)
        } else {
            2.0
        };
        // The first step has no history to estimate its error from: it is
        // taken at the (tiny) first step size and accepted.
        let err = if self.w_prev.is_none() { 0.5 } else { err };
        let grow = if self.w_prev.is_none() { 2.0 } else { grow };
        (err, grow, wmax)
    }
}
