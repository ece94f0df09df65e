//! The off-centre branch and its fold: the bordered inexact-Newton corrector and the
//! tangents (GMRES on the exact Jacobian's products, preconditioned by an earlier point's
//! factorised Jacobian, which is rebuilt only when that stops working), the continuation
//! in the deflection of the fastest-moving node, and the Illinois search for the fold.

use super::*;

impl OffCentreProblem {
    /// Solves the bordered system at the state `(flux, response, gap, flow)` for `rhs`:
    /// GMRES with the exact Jacobian's products, preconditioned by `chord`, to the
    /// relative tolerance `tolerance`; when that does not converge in
    /// [`MAX_KRYLOV_ITERATIONS`] (or there is no chord) the exact Jacobian is formed,
    /// factorised (in single precision) and becomes the chord, and GMRES runs again with
    /// it.
    fn solve_bordered(
        &self,
        at: &Linearised,
        node: (usize, usize),
        chord: &mut Option<Arc<JacobianFactor>>,
        rhs: &[f64],
        tolerance: f64,
    ) -> Vec<f64> {
        let n = rhs.len();
        let solve_with = |lu: &JacobianFactor, v: &[f64]| -> Vec<f64> {
            let x = lu.solve(Mat::<f32>::from_fn(n, 1, |i, _| v[i] as f32));
            (0..n).map(|i| f64::from(x[(i, 0)])).collect()
        };
        let run = |lu: &JacobianFactor| {
            let k = krylov::gmres(
                |v| self.bordered_times(at, node, v),
                |v| solve_with(lu, v),
                rhs,
                tolerance,
                MAX_KRYLOV_ITERATIONS,
            );
            if let Ok(mut tally) = self.tally.lock() {
                tally.krylov_iterations += k.iterations;
            }
            k
        };
        if let Some(lu) = chord.as_ref() {
            let k = run(lu);
            if k.converged {
                return k.x;
            }
        }
        // The old chord is dropped before the new one is formed (its memory), and the
        // new one preconditions GMRES like any other (the single-precision factor is no
        // direct solve to the tolerance).
        *chord = None;
        let lu = Arc::new(self.bordered(at, node));
        let k = run(&lu);
        *chord = Some(lu);
        k.x
    }

    /// The point of the branch with `-w(node) = tau`, by inexact Newton from `(w, flux)`:
    /// each step solved by [`solve_bordered`](Self::solve_bordered) to a fraction
    /// [`NEWTON_FORCING`] of the residual.
    pub(super) fn correct(
        &self,
        w: Vec<f64>,
        flux: f64,
        node: (usize, usize),
        tau: f64,
        chord: Option<Arc<JacobianFactor>>,
    ) -> Result<Point, SolverError> {
        self.correct_to(w, flux, node, tau, chord, Precision::Tight)
    }

    /// [`correct`](Self::correct) to `precision`.
    fn correct_to(
        &self,
        mut w: Vec<f64>,
        mut flux: f64,
        node: (usize, usize),
        tau: f64,
        mut chord: Option<Arc<JacobianFactor>>,
        precision: Precision,
    ) -> Result<Point, SolverError> {
        let (newton_tolerance, tangent_tolerance) = match precision {
            Precision::Tight => (self.settings.newton_tolerance, TANGENT_TOLERANCE),
            Precision::Trace => (TRACE_NEWTON_TOLERANCE, TRACE_TANGENT_TOLERANCE),
        };
        let size = w.len();
        let mut previous = f64::INFINITY;
        for it in 0..self.settings.max_newton_iterations {
            let (response, gap, flow) = self.response(&w)?;
            let at = Linearised {
                flux,
                response,
                gap,
                flow,
            };
            let mut rhs: Vec<f64> = (0..size).map(|i| -(w[i] - flux * at.response[i])).collect();
            rhs.push(self.deflection_at(&w, node) + tau);
            let residual = rhs.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let scale = w.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
            if residual < newton_tolerance * scale {
                let mut e = vec![0.0; size + 1];
                e[size] = 1.0;
                let tangent = self.solve_bordered(&at, node, &mut chord, &e, tangent_tolerance);
                let lu = match chord {
                    Some(lu) => lu,
                    None => Arc::new(self.bordered(&at, node)),
                };
                return Ok(Point {
                    w,
                    flux,
                    node,
                    tangent_f: tangent[size],
                    tangent_w: tangent[..size].to_vec(),
                    lu,
                });
            }
            // A preconditioner that lets Newton stall is replaced by the exact Jacobian.
            if residual > 0.5 * previous {
                chord = None;
            }
            previous = residual;
            let step = self.solve_bordered(&at, node, &mut chord, &rhs, NEWTON_FORCING);
            let mut damping = 1.0;
            loop {
                let trial: Vec<f64> = (0..size).map(|i| w[i] + damping * step[i]).collect();
                if self.gap(&trial).is_some() {
                    w = trial;
                    flux += damping * step[size];
                    break;
                }
                damping *= 0.5;
                if damping < 1e-3 {
                    return Err(SolverError::NewtonFailed {
                        context: format!(
                            "off-centre corrector at tau = {tau:.6}: the update closes the gap"
                        ),
                        residual,
                        iterations: it,
                    });
                }
            }
        }
        Err(SolverError::NewtonFailed {
            context: format!("off-centre corrector at tau = {tau:.6}"),
            residual: previous,
            iterations: self.settings.max_newton_iterations,
        })
    }

    /// The node and ray where `w` (a deflection or its tangent) is least.
    pub(super) fn lowest(&self, w: &[f64]) -> (usize, usize) {
        let nr = self.rays.n_rays();
        let rays = self.on_rays(w);
        let (mut best, mut at) = (f64::INFINITY, 0);
        for (i, v) in rays.iter().enumerate() {
            if *v < best {
                best = *v;
                at = i;
            }
        }
        (at / nr, at % nr)
    }

    /// Traces the branch to its fold and locates it.
    ///
    /// The branch starts at [`WARM_START_FRACTION`] of the centred cell's fold on the same
    /// mesh (its deflection scaled, as mode 0), where that start lies on the rising side,
    /// and at `F = 0` otherwise; the fold is this problem's own either way (the corrector
    /// and the fold search converge to their tolerances from any start on the rising
    /// branch).
    pub fn fold(&self) -> Result<OffCentreFold, SolverError> {
        self.fold_near(None)
    }

    /// [`fold`](Self::fold), started from `near`'s fold when it is of this mesh (another
    /// offset's, as in the table's sweep in `eps`, or this offset's at a lower angular
    /// resolution, its higher modes zero): see [`fold_after`](Self::fold_after).
    pub fn fold_near(&self, near: Option<&OffCentreFold>) -> Result<OffCentreFold, SolverError> {
        self.fold_after(near, None).map(|(fold, _)| fold)
    }

    /// [`fold_near`](Self::fold_near) with `chord` (the factorised Jacobian at `near`'s
    /// fold, same resolution) as the start's preconditioner; returns the fold's own chord
    /// for the next.
    ///
    /// The start is a corrected point [`NEAR_START_BACK`] below `near`'s fold in the
    /// deflection at its fold node, predicted along its tangent there (doubled, up to
    /// three times, while that point is past this fold); the trace then brackets the fold
    /// within a step or two. Without a usable `near` it is [`WARM_START_FRACTION`] of
    /// `near`'s (or the centred cell's) fold deflection, scaled.
    pub fn fold_after(
        &self,
        near: Option<&OffCentreFold>,
        chord: Option<Chord>,
    ) -> Result<(OffCentreFold, Chord), SolverError> {
        let t = Instant::now();
        let centred = self.centred_fold()?;
        let size = self.n() * self.resolution.modes;
        // A fold read back from JSON has no deflection (it is not serialised).
        let near = near.filter(|f| {
            f.mesh == centred.mesh.label
                && !f.deflection.is_empty()
                && f.deflection.len() % self.n() == 0
        });
        let chord = chord.filter(|c| c.size == size + 1).map(|c| c.lu);
        let traced = match near.and_then(|f| self.start_below(f, chord.clone())) {
            // A trace that fails from there falls back to the usual start (which reports
            // its own failure, if any).
            Some((start, back)) => self.trace_keeping(start, 2.0 * back, t).ok(),
            None => None,
        };
        let (mut fold, lu) = match traced {
            Some(done) => done,
            None => {
                let (guess, flux) = match near {
                    Some(f) if f.deflection.len() == size => (f.deflection.clone(), f.f_crit),
                    _ => {
                        let mut guess = vec![0.0; size];
                        guess[..self.n()].copy_from_slice(&centred.deflection);
                        (guess, centred.f_crit)
                    }
                };
                let node = self.lowest(&guess);
                let tau = -WARM_START_FRACTION * self.deflection_at(&guess, node);
                let guess: Vec<f64> = guess.iter().map(|v| WARM_START_FRACTION * v).collect();
                match self.correct(guess, flux, node, tau, None) {
                    Ok(start) if start.tangent_f > 0.0 => {
                        self.trace_keeping(start, self.settings.max_step, t)?
                    }
                    _ => {
                        let start = self.first_point()?;
                        self.trace_keeping(start, self.settings.initial_step, t)?
                    }
                }
            }
        };
        fold.centred_c_crit = Some(centred.c_crit);
        Ok((fold, Chord { lu, size: size + 1 }))
    }

    /// A corrected point on this problem's rising branch just below `near`'s fold and how
    /// far below it in the deflection at the fold node, or `None` when none of the tries
    /// lies below this fold (or corrects).
    fn start_below(
        &self,
        near: &OffCentreFold,
        chord: Option<Arc<JacobianFactor>>,
    ) -> Option<(Point, f64)> {
        let size = self.n() * self.resolution.modes;
        let pad = |v: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; size];
            let common = v.len().min(size);
            out[..common].copy_from_slice(&v[..common]);
            out
        };
        if near.fold_tangent.len() != near.deflection.len() {
            return None;
        }
        let (w, tw) = (pad(&near.deflection), pad(&near.fold_tangent));
        // The fold node's ray at this resolution: the one nearest its angle.
        let angle = near.fold_node.1 as f64 / (near.resolution.rays.max(2) - 1) as f64;
        let ray = (angle * (self.resolution.rays - 1) as f64).round() as usize;
        let node = (near.fold_node.0, ray.min(self.resolution.rays - 1));
        let tau0 = -self.deflection_at(&w, node);
        let mut back = NEAR_START_BACK;
        let mut chord = chord;
        for _ in 0..3 {
            let guess: Vec<f64> = w.iter().zip(&tw).map(|(a, b)| a - back * b).collect();
            let flux = near.f_crit - back * near.fold_slope;
            match self.correct(guess, flux, node, tau0 - back, chord.take()) {
                Ok(p) if p.tangent_f > 0.0 => return Some((p, back)),
                Ok(p) => chord = Some(p.lu),
                Err(_) => {}
            }
            back *= 2.0;
        }
        None
    }

    /// [`fold`](Self::fold) with the branch traced from `F = 0`.
    pub fn fold_from_rest(&self) -> Result<OffCentreFold, SolverError> {
        let t = Instant::now();
        let start = self.first_point()?;
        self.trace_keeping(start, self.settings.initial_step, t)
            .map(|(fold, _)| fold)
    }

    /// Continues the branch from `start` with first step `step` to the fold: the fold and
    /// the factorised Jacobian there.
    fn trace_keeping(
        &self,
        start: Point,
        step: f64,
        t: Instant,
    ) -> Result<(OffCentreFold, Arc<JacobianFactor>), SolverError> {
        match self.trace_to(start, step, None)? {
            Traced::Fold(fold, branch) => {
                let lu = fold.lu.clone();
                Ok((self.report(fold, branch, t), lu))
            }
            Traced::Passed { .. } => unreachable!("a trace without a target stops at the fold"),
        }
    }

    /// The branch's first point, a deflection of the initial step at the node the linear
    /// response moves most.
    pub(super) fn first_point(&self) -> Result<Point, SolverError> {
        let size = self.n() * self.resolution.modes;
        let (linear, _, _) = self.response(&vec![0.0; size])?;
        let node = self.lowest(&linear);
        let slope = -self.deflection_at(&linear, node);
        let tau0 = self.settings.initial_step;
        let guess: Vec<f64> = linear.iter().map(|v| v * tau0 / slope).collect();
        self.correct(guess, tau0 / slope, node, tau0, None)
    }

    /// Continues the branch from `start` with first step `step`: to the first point whose
    /// flux reaches `target` on the rising side (with the point before it), or to the
    /// located fold.
    pub(super) fn trace_to(
        &self,
        start: Point,
        mut step: f64,
        target: Option<f64>,
    ) -> Result<Traced, SolverError> {
        let mut branch = vec![self.branch_point(&start)];
        let mut current = start;
        loop {
            // The parameter is the deflection where the branch moves fastest (a local
            // parametrisation: the least bulged node can stall as the bulge slides), kept
            // while it moves at least half as fast as that (a new node costs a Jacobian).
            let fastest = self.lowest(&current.tangent_w);
            let node = if -self.deflection_at(&current.tangent_w, current.node)
                >= -0.5 * self.deflection_at(&current.tangent_w, fastest)
            {
                current.node
            } else {
                fastest
            };
            let tau = -self.deflection_at(&current.w, node);
            let along = -self.deflection_at(&current.tangent_w, node);
            if tau > 0.995 {
                return Err(SolverError::NoFold {
                    bulge_height: tau,
                    flux: current.flux,
                });
            }
            // The tangent scaled to this node's parameter.
            let (tw, tf): (Vec<f64>, f64) = if along > 0.0 {
                (
                    current.tangent_w.iter().map(|v| v / along).collect(),
                    current.tangent_f / along,
                )
            } else {
                (current.tangent_w.clone(), current.tangent_f)
            };
            let next_tau = tau + step;
            let guess: Vec<f64> = current
                .w
                .iter()
                .zip(&tw)
                .map(|(w, t)| w + step * t)
                .collect();
            let chord = (node == current.node).then(|| current.lu.clone());
            let corrected = self.correct_to(
                guess,
                current.flux + step * tf,
                node,
                next_tau,
                chord,
                Precision::Trace,
            );
            match corrected {
                Ok(next) => {
                    if next.tangent_f < 0.0 && current.tangent_f > 0.0 {
                        let fold = self.locate(&current, &next, node)?;
                        branch.push(self.branch_point(&fold));
                        return Ok(Traced::Fold(fold, branch));
                    }
                    if target.is_some_and(|f| next.flux >= f && next.tangent_f > 0.0) {
                        return Ok(Traced::Passed {
                            below: current,
                            above: next,
                            node,
                        });
                    }
                    branch.push(self.branch_point(&next));
                    current = next;
                    step = (step * 1.5).min(self.settings.max_step);
                }
                Err(e) => {
                    step *= 0.5;
                    if step < self.settings.min_step {
                        return Err(e);
                    }
                }
            }
        }
    }

    /// The fold between `a` (`dF/dtau > 0`) and `b` (`< 0`), at `a`'s parameter node
    /// `node`, by the Illinois iteration on `dF/dtau = 0` (the last iterate if it has not
    /// converged in [`ILLINOIS_ITERATIONS`]).
    fn locate(&self, a: &Point, b: &Point, node: (usize, usize)) -> Result<Point, SolverError> {
        let slope_at = |p: &Point| p.tangent_f / (-self.deflection_at(&p.tangent_w, node));
        let (lo, hi) = (
            self.end(a, node, slope_at(a)),
            self.end(b, node, slope_at(b)),
        );
        // Done when the bracket is narrow or the slope is at rounding relative to the
        // flux (`F` then moves by `s^2` over the curvature, far below 1e-12 of it).
        let done = |p: &Point, s: f64, tau: f64, width: f64| {
            width < self.settings.fold_tolerance * tau.abs().max(1e-3)
                || s.abs() < 1e-12 * p.flux.abs().max(1.0)
        };
        Ok(self.illinois(lo, hi, node, slope_at, done)?.0)
    }

    /// The bracket end at `p` on the deflection at `node`, with `value` there.
    pub(super) fn end(&self, p: &Point, node: (usize, usize), value: f64) -> End {
        End {
            tau: -self.deflection_at(&p.w, node),
            value,
            flux: p.flux,
            w: p.w.clone(),
            lu: Some(p.lu.clone()),
        }
    }

    /// The Illinois iteration on `value(point) = 0` in the deflection at `node`, between
    /// `lo` and `hi` (values of opposite signs): each trial corrected from the nearer end,
    /// until `done(point, value, tau, bracket width)` accepts one or
    /// [`ILLINOIS_ITERATIONS`] have run. The last point, and whether it was accepted.
    pub(super) fn illinois(
        &self,
        mut lo: End,
        mut hi: End,
        node: (usize, usize),
        value: impl Fn(&Point) -> f64,
        done: impl Fn(&Point, f64, f64, f64) -> bool,
    ) -> Result<(Point, bool), SolverError> {
        let mut side = 0i8;
        let mut last = None;
        for _ in 0..ILLINOIS_ITERATIONS {
            let tau = (lo.tau * hi.value - hi.tau * lo.value) / (hi.value - lo.value);
            let start = if (tau - lo.tau).abs() < (hi.tau - tau).abs() {
                &lo
            } else {
                &hi
            };
            let p = self.correct(start.w.clone(), start.flux, node, tau, start.lu.clone())?;
            let v = value(&p);
            if done(&p, v, tau, (hi.tau - lo.tau).abs()) {
                return Ok((p, true));
            }
            // The new point replaces the end of its sign; an end kept twice running has
            // its value halved (Illinois).
            let entry = self.end(&p, node, v);
            if (v < 0.0) == (lo.value < 0.0) {
                lo = entry;
                if side == -1 {
                    hi.value *= 0.5;
                }
                side = -1;
            } else {
                hi = entry;
                if side == 1 {
                    lo.value *= 0.5;
                }
                side = 1;
            }
            last = Some(p);
        }
        last.map(|p| (p, false))
            .ok_or_else(|| SolverError::NewtonFailed {
                context: "the off-centre Illinois iteration ran no trial".into(),
                residual: f64::NAN,
                iterations: 0,
            })
    }

    /// The bulge `-min_r w` on each ray, with the ray's angle.
    pub(super) fn rim_bulge(&self, w: &[f64]) -> Vec<(f64, f64)> {
        let (n, nr) = (self.n(), self.rays.n_rays());
        let rays = self.on_rays(w);
        (0..nr)
            .map(|j| {
                let w: Vec<f64> = (0..n).map(|k| rays[k * nr + j]).collect();
                (
                    self.rays.angles()[j],
                    -deflection_minimum(&self.nodes, &w).0,
                )
            })
            .collect()
    }

    /// The rim flux per radian over `F` on each ray for the deflection `w` (empty if the
    /// gap has closed).
    pub(super) fn rim_flux_by_ray(&self, w: &[f64]) -> Vec<f64> {
        let nr = self.rays.n_rays();
        match self.gap(w).map(|g| self.rays.flow(&g)) {
            Some(Ok(flow)) => (0..nr).map(|j| self.rays.rim_flux(&flow, j)).collect(),
            _ => Vec::new(),
        }
    }

    /// What is reported about a point of the branch.
    fn branch_point(&self, p: &Point) -> OffCentreBranchPoint {
        let (bulge_angle, bulge_height) = largest(&self.rim_bulge(&p.w));
        OffCentreBranchPoint {
            flux: p.flux,
            rim_flux: p.flux / self.aspect_ratio,
            bulge_height,
            bulge_angle,
        }
    }

    fn report(
        &self,
        fold: Point,
        branch: Vec<OffCentreBranchPoint>,
        start: Instant,
    ) -> OffCentreFold {
        let rim_bulge = self.rim_bulge(&fold.w);
        let (angle, beta) = largest(&rim_bulge);
        let rim_flux = self.rim_flux_by_ray(&fold.w);
        let tally = self.tally.lock().map_or(Tally::default(), |t| *t);
        OffCentreFold {
            aspect_ratio: self.aspect_ratio,
            inlet_offset: self.offset,
            resolution: self.resolution,
            mesh: self.mesh.clone(),
            f_crit: fold.flux,
            c_crit: fold.flux / self.aspect_ratio,
            centred_c_crit: None,
            beta_crit: beta,
            bulge_angle: angle,
            rim_bulge,
            rim_flux,
            deflection: fold.w.clone(),
            fold_tangent: fold.tangent_w.clone(),
            fold_node: fold.node,
            fold_slope: fold.tangent_f,
            branch_points: branch.len(),
            branch,
            jacobians: tally.jacobians,
            krylov_iterations: tally.krylov_iterations,
            timing: OffCentreTiming {
                modes: self.timing.modes,
                continuation: start.elapsed().as_secs_f64(),
                jacobians: tally.jacobian_seconds,
            },
        }
    }
}

/// The `(angle, bulge)` of the ray where the bulge is largest (the first of equals).
pub(super) fn largest(rim_bulge: &[(f64, f64)]) -> (f64, f64) {
    rim_bulge.iter().fold(
        (0.0, f64::NEG_INFINITY),
        |a, b| if b.1 > a.1 { *b } else { a },
    )
}
