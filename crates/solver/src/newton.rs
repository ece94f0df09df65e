//! Damped Newton updates shared by the steady and the time-dependent solvers: the Newton
//! step is halved until the gap stays open (a full step can overshoot through the roof
//! near the fold, near choking, or when a far field is switched on).

/// `w + lambda delta` for the largest `lambda = 2^-k`, `k = 0..=halvings - 1`, at which
/// `open(candidate)` holds, with that `lambda`; `None` if no candidate is open.
pub(crate) fn damped_update(
    w: &[f64],
    delta: &[f64],
    halvings: usize,
    open: impl Fn(&[f64]) -> bool,
) -> Option<(Vec<f64>, f64)> {
    let mut lambda = 1.0;
    for _ in 0..halvings {
        let next: Vec<f64> = w.iter().zip(delta).map(|(a, d)| a + lambda * d).collect();
        if open(&next) {
            return Some((next, lambda));
        }
        lambda *= 0.5;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halves_until_open_and_gives_up_after_the_given_halvings() {
        let w = [0.0, 0.5];
        let delta = [-4.0, 0.0];
        // Open while the first gap 1 + w_0 stays positive: lambda = 1/8 gives 1 - 0.5 > 0.
        let (next, lambda) =
            damped_update(&w, &delta, 20, |x| x.iter().all(|v| 1.0 + v > 0.0)).unwrap();
        assert_eq!(lambda, 0.125);
        assert_eq!(next, vec![-0.5, 0.5]);
        assert!(damped_update(&w, &delta, 3, |x| x.iter().all(|v| 1.0 + v > 0.0)).is_none());
    }
}
