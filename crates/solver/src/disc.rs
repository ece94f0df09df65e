//! Steady lubrication flow on the disc with an off-centre source (the rigid-gap
//! reference of `offcentre`): the Reynolds equation `div(g^3 grad P) = -2 pi F s(x)` on
//! `r < A` with `P = 0` on the rim, `s` a source of unit integral centred at
//! `x_s = (e, 0)`, and its rigid-gap closed form.
//!
//! The inlet on the line `theta = 0` makes the problem even in `theta`, so it is solved on
//! the half disc `0 <= theta <= pi` (no flux across the symmetry line). Finite volumes on
//! the polar grid `r_0 = 0 < r_1 < ... < r_N = A` times `n + 1` equispaced angles: each
//! node's cell runs to the midpoints of its neighbours in `r` and `theta` (half cells on
//! the symmetry line), the axis node's cell is the half disc of radius `r_1/2`, and the
//! flux across a face is its conductance `g^3 length/distance` times the pressure
//! difference. The source is integrated over each cell (sub-sampled) and rescaled to its
//! exact total, so the discrete flux balance is exact. (Units as `docs/solver.md`: a
//! central source in a rigid gap gives `r dP/dr = -F`, `P = F ln(A/r)`.)

use crate::error::SolverError;
use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};

/// The pressure of a point source of flux `F` at `(offset, 0)` in a rigid gap (`g = 1`)
/// in the disc of radius `radius` with `P = 0` on the rim, at `(x, y)` (method of images:
/// `P = F ln(|x_s| |x - x_s*| / (A |x - x_s|))`, `x_s* = A^2 x_s/|x_s|^2`; the central
/// source's `F ln(A/r)` at `offset = 0`).
pub fn rigid_gap_pressure(radius: f64, offset: f64, flux: f64, x: f64, y: f64) -> f64 {
    let to_source = ((x - offset).powi(2) + y * y).sqrt();
    if offset == 0.0 {
        return flux * (radius / to_source).ln();
    }
    let image = radius * radius / offset;
    let to_image = ((x - image).powi(2) + y * y).sqrt();
    flux * (offset * to_image / (radius * to_source)).ln()
}

/// The flux out of the rim per unit angle at `theta` for that source, the Poisson kernel
/// `F (1 - eps^2)/(1 - 2 eps cos theta + eps^2)`, `eps = offset/radius` (its integral over
/// the circle is `2 pi F`).
pub fn rigid_gap_rim_flux(radius: f64, offset: f64, flux: f64, theta: f64) -> f64 {
    let eps = offset / radius;
    flux * (1.0 - eps * eps) / (1.0 - 2.0 * eps * theta.cos() + eps * eps)
}

/// The polar grid of the half disc: radii from 0 to the rim, `angles + 1` equispaced
/// angles from 0 to `pi`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarGrid {
    pub radii: Vec<f64>,
    pub angles: usize,
}

/// The pressure on a [`PolarGrid`] and the rim flux per unit angle.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscPressure {
    /// `P` at the axis.
    pub axis: f64,
    /// `P[i][j]` at `(radii[i], theta_j)` for `i = 1 .. N - 1` (index `i - 1`).
    pub interior: Vec<Vec<f64>>,
    /// The flux out of the rim per unit angle at each `theta_j` (through the face between
    /// the last interior ring and the rim).
    pub rim_flux: Vec<f64>,
}

impl PolarGrid {
    /// The angle between neighbouring nodes.
    fn spacing(&self) -> f64 {
        std::f64::consts::PI / self.angles as f64
    }

    fn theta(&self, j: usize) -> f64 {
        self.spacing() * j as f64
    }

    /// The angular width of node `j`'s cell (half at the symmetry line).
    fn width(&self, j: usize) -> f64 {
        if j == 0 || j == self.angles {
            0.5 * self.spacing()
        } else {
            self.spacing()
        }
    }

    /// The angle where node `j`'s cell starts.
    fn cell_start(&self, j: usize) -> f64 {
        if j == 0 {
            0.0
        } else {
            self.theta(j) - 0.5 * self.spacing()
        }
    }

    /// The cell faces of ring `i` in `r` (the axis cell's outer face for `i = 0`).
    fn faces(&self, i: usize) -> (f64, f64) {
        let r = &self.radii;
        let inner = if i == 0 { 0.0 } else { 0.5 * (r[i - 1] + r[i]) };
        let outer = 0.5 * (r[i] + r[i + 1]);
        (inner, outer)
    }
}

/// Solves `div(g^3 grad P) = -2 pi F s` on the half disc of `grid` with `P = 0` at the rim:
/// `gap_cubed(r, theta)` is `g^3` (evaluated at face midpoints), `source(x, y)` a
/// non-negative source density (any normalisation: it is rescaled to total flux `F`).
pub fn solve_disc(
    grid: &PolarGrid,
    flux: f64,
    gap_cubed: impl Fn(f64, f64) -> f64,
    source: impl Fn(f64, f64) -> f64,
) -> Result<DiscPressure, SolverError> {
    let n_r = grid.radii.len();
    let n_t = grid.angles + 1;
    if n_r < 3 || grid.angles < 2 {
        return Err(SolverError::InvalidParameter {
            name: "grid",
            value: n_r as f64,
            accepted: "at least 3 radii and 2 angular intervals".into(),
        });
    }
    let r = &grid.radii;
    // Unknowns: the axis (0), then ring i = 1 .. n_r - 2 at angle j.
    let index = |i: usize, j: usize| if i == 0 { 0 } else { 1 + (i - 1) * n_t + j };
    let n = 1 + (n_r - 2) * n_t;
    let mut triplets = Vec::new();
    let mut add = |a: usize, b: Option<usize>, c: f64| {
        // The flux c (P_b - P_a) into cell a (b = None: the rim, P = 0).
        triplets.push(Triplet::new(a, a, c));
        if let Some(b) = b {
            triplets.push(Triplet::new(a, b, -c));
        }
    };
    let mut cell_source = vec![0.0; n];
    // The conductance per unit angle of the face between ring i and i + 1 at angle j.
    let radial = |i: usize, j: usize| {
        let face = grid.faces(i).1;
        gap_cubed(face, grid.theta(j)) * face / (r[i + 1] - r[i])
    };
    // Radial faces: between ring i and i + 1 at every angle.
    for i in 0..n_r - 1 {
        for j in 0..n_t {
            let c = radial(i, j) * grid.width(j);
            let (a, b) = (index(i, j), (i + 1 < n_r - 1).then(|| index(i + 1, j)));
            add(a, b, c);
            if let Some(b) = b {
                add(b, Some(a), c);
            }
        }
    }
    // Angular faces: between angles j and j + 1 on ring i >= 1.
    for i in 1..n_r - 1 {
        let (inner, outer) = grid.faces(i);
        let dtheta = grid.spacing();
        for j in 0..n_t - 1 {
            let mid = grid.theta(j) + 0.5 * dtheta;
            let c = gap_cubed(r[i], mid) * (outer - inner) / (r[i] * dtheta);
            add(index(i, j), Some(index(i, j + 1)), c);
            add(index(i, j + 1), Some(index(i, j)), c);
        }
    }
    // The source over each cell, sub-sampled in r and theta.
    const SUB: usize = 8;
    for i in 0..n_r - 1 {
        let (inner, outer) = grid.faces(i);
        for j in 0..n_t {
            let (w, t0) = (grid.width(j), grid.cell_start(j));
            let mut total = 0.0;
            for a in 0..SUB {
                let rr = inner + (outer - inner) * (a as f64 + 0.5) / SUB as f64;
                for b in 0..SUB {
                    let t = t0 + w * (b as f64 + 0.5) / SUB as f64;
                    total += source(rr * t.cos(), rr * t.sin()) * rr;
                }
            }
            cell_source[index(i, j)] += total * (outer - inner) * w / (SUB * SUB) as f64;
        }
    }
    let sum: f64 = cell_source.iter().sum();
    if !(sum.is_finite() && sum > 0.0) {
        return Err(SolverError::InvalidParameter {
            name: "source",
            value: sum,
            accepted: "a source with positive integral over the grid's cells".into(),
        });
    }
    // The half disc carries half the total flux 2 pi F.
    let scale = std::f64::consts::PI * flux / sum;
    let rhs = Mat::from_fn(n, 1, |k, _| cell_source[k] * scale);
    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|e| SolverError::Factorisation(format!("disc pressure: {e:?}")))?;
    let lu = matrix
        .sp_lu()
        .map_err(|e| SolverError::Factorisation(format!("disc pressure: {e:?}")))?;
    let p = lu.solve(&rhs);
    let interior = (1..n_r - 1)
        .map(|i| (0..n_t).map(|j| p[(index(i, j), 0)]).collect())
        .collect();
    let last = n_r - 2;
    let rim_flux = (0..n_t)
        .map(|j| radial(last, j) * p[(index(last, j), 0)])
        .collect();
    Ok(DiscPressure {
        axis: p[(0, 0)],
        interior,
        rim_flux,
    })
}
