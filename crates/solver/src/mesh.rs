//! Geometry of the slab and the graded tensor-product mesh on it.
//!
//! Owns where the nodes go. The slab occupies `0 <= s <= S`, `0 <= z <= 1` (lengths in units
//! of the slab depth `d`), with `z = 0` the fluid-facing surface, `z = 1` bonded to the base
//! and `s = S` the rigid side wall. For the axisymmetric cell `s = r` and `S = A`; for the
//! two-dimensional rim boundary layer `s = L - x`, where `x` is the distance from the wall
//! and `L` the truncation (far-field) length, so that in both cases the wall is at `s = S`.
//!
//! Nodes are uniform in a mapped coordinate `xi = int ds / phi(s)`, where `phi` is the
//! relative element size: geometric (`phi ~ (dist + delta)/x_c`) into the rim corner and
//! towards the loaded surface, one through the boundary layer, growing to three far from
//! the wall, and mildly graded towards the axis (point source). In wide cells (A above
//! about 11) the size grows on in the interior with the distance from the wall and from
//! the axis, so the element count grows like `log A`. Refinement halves the
//! mapped spacing, which doubles the element count in each direction exactly.

use crate::error::SolverError;
use serde::{Deserialize, Serialize};

/// Which slab is being solved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Geometry {
    /// The axisymmetric cell of aspect ratio `A = R_o / d` (`s = r`, `S = A`).
    Axisymmetric { aspect_ratio: f64 },
    /// The plane-strain rim boundary layer (`A -> infinity`), truncated at distance
    /// `L = far_field_length` from the wall where the lubrication profile is imposed.
    BoundaryLayer { far_field_length: f64 },
}

/// Smallest and largest aspect ratio accepted (`A = R_o/d`).
pub const ASPECT_RATIO_RANGE: (f64, f64) = (0.25, 1000.0);
/// Accepted far-field truncation lengths for the boundary layer (slab depths).
pub const FAR_FIELD_RANGE: (f64, f64) = (4.0, 200.0);
/// Default far-field length (docs/solver.md, Equations: L = 10 is enough; L = 20 changes the fold ~1e-7).
pub const DEFAULT_FAR_FIELD_LENGTH: f64 = 10.0;

impl Geometry {
    /// The axisymmetric cell, with the aspect ratio checked.
    pub fn axisymmetric(aspect_ratio: f64) -> Result<Self, SolverError> {
        let (lo, hi) = ASPECT_RATIO_RANGE;
        if !(aspect_ratio.is_finite() && (lo..=hi).contains(&aspect_ratio)) {
            return Err(SolverError::InvalidParameter {
                name: "aspect",
                value: aspect_ratio,
                accepted: format!("a finite number in [{lo}, {hi}], or inf for the 2D limit"),
            });
        }
        Ok(Self::Axisymmetric { aspect_ratio })
    }

    /// The geometry an aspect ratio names: the axisymmetric cell for finite `A`, the 2D
    /// boundary layer at the default far-field length for `A = inf` (as the tables list
    /// it).
    pub fn of_aspect(aspect_ratio: f64) -> Result<Self, SolverError> {
        if aspect_ratio == f64::INFINITY {
            Self::boundary_layer(DEFAULT_FAR_FIELD_LENGTH)
        } else {
            Self::axisymmetric(aspect_ratio)
        }
    }

    /// The 2D boundary layer, with the far-field length checked.
    pub fn boundary_layer(far_field_length: f64) -> Result<Self, SolverError> {
        let (lo, hi) = FAR_FIELD_RANGE;
        if !(far_field_length.is_finite() && (lo..=hi).contains(&far_field_length)) {
            return Err(SolverError::InvalidParameter {
                name: "far-field",
                value: far_field_length,
                accepted: format!("a length in [{lo}, {hi}] slab depths"),
            });
        }
        Ok(Self::BoundaryLayer { far_field_length })
    }

    /// Length `S` of the slab along `s` (position of the wall).
    pub fn length(&self) -> f64 {
        match *self {
            Self::Axisymmetric { aspect_ratio } => aspect_ratio,
            Self::BoundaryLayer { far_field_length } => far_field_length,
        }
    }

    /// Whether the weak form carries the weight `r` and the hoop strain `u_r / r`.
    /// Factor applied to the mapped spacing of every mesh of this geometry: `A` for cells
    /// with `0.5 <= A < 1`, 0.5 below, 1 otherwise.
    pub fn resolution_factor(&self) -> f64 {
        match self {
            Geometry::Axisymmetric { aspect_ratio } => aspect_ratio.clamp(0.5, 1.0),
            Geometry::BoundaryLayer { .. } => 1.0,
        }
    }

    pub fn is_axisymmetric(&self) -> bool {
        matches!(self, Self::Axisymmetric { .. })
    }

    /// `A` as the one aspect-ratio type (the 2D limit for the boundary layer).
    pub fn aspect(&self) -> crate::aspect::AspectRatio {
        crate::aspect::AspectRatio::from_value(self.aspect_ratio())
    }

    /// Aspect ratio `A` (infinite for the boundary layer).
    pub fn aspect_ratio(&self) -> f64 {
        match *self {
            Self::Axisymmetric { aspect_ratio } => aspect_ratio,
            Self::BoundaryLayer { .. } => f64::INFINITY,
        }
    }

    /// Integration measure `m(s)` of the surface: `r` (axisymmetric) or 1 (plane).
    pub fn measure(&self, s: f64) -> f64 {
        if self.is_axisymmetric() { s } else { 1.0 }
    }

    /// Weight `omega(s)` in the steady lubrication law `dP/ds = -F omega(s) / g^3`:
    /// `1/r` for the radial source, 1 for the uniform 2D flux.
    pub fn flux_weight(&self, s: f64) -> f64 {
        if self.is_axisymmetric() { 1.0 / s } else { 1.0 }
    }
}

/// Relative element-size function `phi` (see module docs); the constants are those the
/// design's prototype found to give observed order ~4 in the fold value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grading {
    /// Offset `delta` of the geometric grading into the rim corner (slab depths).
    pub corner_offset: f64,
    /// Length `x_c` over which the corner grading reaches unit size.
    pub corner_length: f64,
    /// Offset of the geometric grading towards the surface `z = 0`.
    pub surface_offset: f64,
    /// Length over which the surface grading reaches unit size.
    pub surface_length: f64,
    /// Distance from the wall up to which the size stays one (the boundary layer).
    pub layer_length: f64,
    /// Distance over which the size grows from one to `far_size` beyond the layer.
    pub growth_length: f64,
    /// Relative element size far from the wall, where the axis is near: the size reached
    /// by the growth from the wall is capped here within `far_size * axis_growth` of the
    /// axis. Beyond that (interiors of cells with `A` above about 11) the size grows on
    /// with the distance from the wall and from the axis, so that a wide cell costs
    /// `O(log A)` elements instead of `O(A)`: the load there varies on the scale of the
    /// distance to the point source and to the rim, not of the depth.
    pub far_size: f64,
    /// Distance from the axis per unit relative size where the interior size exceeds
    /// `far_size` (the size there is at most `r / axis_growth`); infinite restores the cap
    /// everywhere. Axisymmetric only: the 2D boundary layer has no axis, and its size
    /// grows with the distance from the wall alone.
    #[serde(default = "default_axis_growth")]
    pub axis_growth: f64,
    /// Offset of the mild grading towards the axis `r = 0` (axisymmetric only).
    pub axis_offset: f64,
    /// Length over which the axis grading reaches unit size.
    pub axis_length: f64,
}

impl Default for Grading {
    fn default() -> Self {
        Self {
            corner_offset: 1e-4,
            corner_length: 0.5,
            surface_offset: 1e-3,
            surface_length: 0.3,
            layer_length: 3.0,
            growth_length: 4.0,
            far_size: 3.0,
            axis_growth: DEFAULT_AXIS_GROWTH,
            axis_offset: 2e-3,
            axis_length: 0.5,
        }
    }
}

/// Default [`Grading::axis_growth`]: the interior size is at most `r/4`, elements of a
/// sixteenth of their distance from the axis on the default mesh and an eighth on the
/// coarse one. Measured at A = 200 and 1000: elements of `r/6` (coarse mesh, `r/3`) and
/// coarser gave a spurious bulge-up near the axis in the linear response, on which the
/// continuation started and failed; `r/8` on every named mesh folds, within 3e-9 of the
/// capped mesh's value (the mesh-independence test in `tests/interior_mesh.rs`).
pub const DEFAULT_AXIS_GROWTH: f64 = 4.0;

fn default_axis_growth() -> f64 {
    // Metadata written before the field existed: the capped mesh it was made with.
    f64::INFINITY
}

impl Grading {
    /// Relative size along `s` at position `s` for the given geometry.
    fn size_along_s(&self, geometry: &Geometry, s: f64) -> f64 {
        let dist = (geometry.length() - s).max(0.0);
        // Geometric into the corner; beyond `corner_length` this exceeds one and the
        // layer/far-field size below takes over.
        let corner = (dist + self.corner_offset) / self.corner_length;
        let far = 1.0 + (dist - self.layer_length).max(0.0) / self.growth_length;
        let mut phi = corner.min(far);
        if geometry.is_axisymmetric() {
            // Above `far_size` only as far from the axis as `axis_growth` allows: where the
            // sizes above are below `far_size` (every cell with A below about 11) the mesh
            // is the capped one exactly.
            let interior = self.far_size.max(s / self.axis_growth);
            phi = phi
                .min(interior)
                .min((s + self.axis_offset) / self.axis_length);
        }
        phi
    }

    /// Relative size along `z` at depth `z`.
    fn size_along_z(&self, z: f64) -> f64 {
        ((z + self.surface_offset) / self.surface_length).min(1.0)
    }
}

/// Mesh resolution: mapped spacing `base_spacing / 2^level`. Nodes lie at exact multiples
/// of the spacing in the mapped coordinate measured from the wall (along `s`) and from the
/// surface (along `z`); the element at the far end absorbs the remainder (between half and
/// one and a half spacings). Halving the spacing therefore nests the meshes, and the mesh
/// near the wall does not depend on the slab length.
///
/// `corner_refinement` `k` makes the geometric gradings into the rim corner and towards
/// the surface `2^k` times denser (their lengths [`Grading::corner_length`] and
/// [`Grading::surface_length`] times `2^k`: near the wall and the surface, the mesh `k`
/// levels finer) and leaves the rest of the mesh as it is: every stage of a run to choke
/// happens there, in the rim corner at the surface. The `closure` mesh (the coarse
/// spacing with `k = 2`: the fine mesh's corner and surface, the coarse mesh's interior;
/// 109 surface nodes at A = 8.57, the default mesh has 105) gives one run's time to choke
/// within 1.1e-4 of the converged one at A = 8.57 and in 2D, 1.02 to 5 Q_c, where the
/// default mesh is up to 8.5e-4 early (README, "Refining where the closure happens").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshSpec {
    pub base_spacing: f64,
    pub level: u32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub corner_refinement: u32,
}

fn is_zero(k: &u32) -> bool {
    *k == 0
}

/// Accepted mapped spacings (finer meshes are too large for a dense compliance; coarser
/// ones do not resolve the boundary layer).
/// Mapped spacings accepted: from 0.02 (beyond xfine) to the coarse mesh's 0.5 (coarser
/// meshes under-resolve the rim corner so much that the continuation fails at some A).
pub const SPACING_RANGE: (f64, f64) = (0.02, 0.5);
/// Largest number of unknowns accepted for one slab solve.
pub const MAX_DOFS: usize = 400_000;
/// Mapped spacing of the coarsest named mesh.
const COARSE_SPACING: f64 = 0.5;
/// Most [`MeshSpec::corner_refinement`] accepted (the corner and surface 8 times denser).
pub const MAX_CORNER_REFINEMENT: u32 = 3;
/// The suffix of a named mesh with its rim corner and surface refined twice
/// (`default-closure`); `closure` alone is `coarse-closure`.
const CLOSURE_SUFFIX: &str = "-closure";
/// The [`MeshSpec::corner_refinement`] of the closure meshes.
const CLOSURE_REFINEMENT: u32 = 2;

impl MeshSpec {
    /// The named meshes: coarse (level 0), default (1), fine (2), xfine (3).
    pub const NAMES: [&'static str; 4] = ["coarse", "default", "fine", "xfine"];

    pub fn coarse() -> Self {
        Self {
            base_spacing: COARSE_SPACING,
            level: 0,
            corner_refinement: 0,
        }
    }

    /// The default mesh: chosen so that its error in C is below 0.05 % (see README).
    pub fn default_mesh() -> Self {
        Self {
            base_spacing: COARSE_SPACING,
            level: 1,
            corner_refinement: 0,
        }
    }

    /// The `closure` mesh: the coarse spacing with the rim-corner and surface gradings
    /// four times as dense (see [`MeshSpec`]).
    pub fn closure() -> Self {
        Self {
            corner_refinement: CLOSURE_REFINEMENT,
            ..Self::coarse()
        }
    }

    /// A mesh by name (`coarse`, `default`, `fine`, `xfine`; `closure`, or a name with
    /// `-closure` for its rim corner and surface refined twice) or by mapped spacing.
    pub fn parse(text: &str) -> Result<Self, SolverError> {
        let named = |name: &str| {
            Self::NAMES
                .iter()
                .position(|n| *n == name)
                .map(|level| Self {
                    base_spacing: COARSE_SPACING,
                    level: level as u32,
                    corner_refinement: 0,
                })
        };
        if text == "closure" {
            return Ok(Self::closure());
        }
        if let Some(spec) = named(text) {
            return Ok(spec);
        }
        if let Some(spec) = text.strip_suffix(CLOSURE_SUFFIX).and_then(named) {
            return Ok(Self {
                corner_refinement: CLOSURE_REFINEMENT,
                ..spec
            });
        }
        let bad = || SolverError::InvalidMesh {
            given: crate::error::sanitised(text),
            accepted: format!(
                "one of {}, closure (the coarse mesh with its rim corner and surface \
                 refined twice; also default-closure, ...) or a mapped spacing in [{}, {}]",
                Self::NAMES.join(", "),
                SPACING_RANGE.0,
                SPACING_RANGE.1
            ),
        };
        let spacing: f64 = text.trim().parse().map_err(|_| bad())?;
        if !(spacing.is_finite() && (SPACING_RANGE.0..=SPACING_RANGE.1).contains(&spacing)) {
            return Err(bad());
        }
        Ok(Self {
            base_spacing: spacing,
            level: 0,
            corner_refinement: 0,
        })
    }

    /// The same mesh refined `extra` more times (spacing halved each time; the corner
    /// refinement kept).
    pub fn refined(&self, extra: u32) -> Self {
        Self {
            level: self.level + extra,
            ..*self
        }
    }

    /// Mapped spacing `Delta xi` of this mesh.
    pub fn spacing(&self) -> f64 {
        self.base_spacing / f64::from(1u32 << self.level)
    }

    /// A human-readable label (`default`, `closure`, `default-closure`, or `spacing 0.3`),
    /// which [`MeshSpec::parse`] reads back for the named meshes.
    pub fn label(&self) -> String {
        let named =
            self.base_spacing == COARSE_SPACING && (self.level as usize) < Self::NAMES.len();
        match (named, self.corner_refinement) {
            (true, 0) => Self::NAMES[self.level as usize].to_string(),
            (true, CLOSURE_REFINEMENT) if self.level == 0 => "closure".to_string(),
            (true, CLOSURE_REFINEMENT) => {
                format!("{}{CLOSURE_SUFFIX}", Self::NAMES[self.level as usize])
            }
            (false, 0) => format!("spacing {}", self.spacing()),
            (_, k) => format!(
                "spacing {}, rim corner and surface {}x denser",
                self.spacing(),
                1u32 << k.min(MAX_CORNER_REFINEMENT)
            ),
        }
    }
}

/// A tensor-product mesh of rectangles: element vertices along `s` and along `z`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    pub geometry: Geometry,
    pub spec: MeshSpec,
    /// Element vertices along `s`, from 0 to `S`.
    pub s_vertices: Vec<f64>,
    /// Element vertices along `z`, from 0 (surface) to 1 (bonded base).
    pub z_vertices: Vec<f64>,
}

impl Mesh {
    /// Builds the graded mesh for `geometry` at resolution `spec`.
    pub fn new(geometry: Geometry, spec: MeshSpec, grading: &Grading) -> Result<Self, SolverError> {
        // Shallow-walled cells (A < 1) lie wholly inside the rim-corner and axis gradings,
        // which then overlap; the fold converged there at 5.5e-4 relative on the default
        // mesh (A = 0.5) against 4e-5 at A >= 4. Every mesh is refined by the factor A
        // (at most 2) so the default mesh meets the 0.05 % target for all A; nesting and
        // the refinement ratio between levels are unchanged.
        let spacing = spec.spacing() * geometry.resolution_factor();
        if !(spacing.is_finite()
            && spacing > 0.0
            && spec.level <= 8
            && spec.corner_refinement <= MAX_CORNER_REFINEMENT)
        {
            return Err(SolverError::InvalidMesh {
                given: spec.label(),
                accepted: format!(
                    "a positive spacing, at most 8 refinements and {MAX_CORNER_REFINEMENT} of the rim corner"
                ),
            });
        }
        let denser = f64::from(1u32 << spec.corner_refinement);
        let grading = &Grading {
            corner_length: grading.corner_length * denser,
            surface_length: grading.surface_length * denser,
            ..*grading
        };
        let s_len = geometry.length();
        let phi_s = |s: f64| grading.size_along_s(&geometry, s);
        let phi_z = |z: f64| grading.size_along_z(z);
        // Along s the mapping starts at the wall: integrate in the distance x = S - s.
        let phi_x = |x: f64| phi_s(s_len - x);
        let mut s_vertices: Vec<f64> = mapped_nodes(&phi_x, s_len, spacing)
            .iter()
            .rev()
            .map(|x| s_len - x)
            .collect();
        s_vertices[0] = 0.0;
        let mesh = Self {
            geometry,
            spec,
            s_vertices,
            z_vertices: mapped_nodes(&phi_z, 1.0, spacing),
        };
        let dofs = mesh.dof_estimate();
        if dofs > MAX_DOFS {
            return Err(SolverError::InvalidMesh {
                given: format!("{} ({} unknowns)", spec.label(), dofs),
                accepted: format!("at most {MAX_DOFS} unknowns: choose a coarser mesh"),
            });
        }
        Ok(mesh)
    }

    /// Number of elements along `s`.
    pub fn n_s(&self) -> usize {
        self.s_vertices.len() - 1
    }

    /// Number of elements along `z`.
    pub fn n_z(&self) -> usize {
        self.z_vertices.len() - 1
    }

    /// Positions of the Q2 nodes along `s` (vertices and element midpoints).
    pub fn s_nodes(&self) -> Vec<f64> {
        quadratic_nodes(&self.s_vertices)
    }

    /// Positions of the Q2 nodes along `z`.
    pub fn z_nodes(&self) -> Vec<f64> {
        quadratic_nodes(&self.z_vertices)
    }

    /// Total unknowns of the Taylor–Hood system before boundary conditions.
    pub fn dof_estimate(&self) -> usize {
        let (ns, nz) = (self.n_s(), self.n_z());
        2 * (2 * ns + 1) * (2 * nz + 1) + (ns + 1) * (nz + 1)
    }

    /// Smallest element size along `s` (at the rim corner).
    pub fn min_size_s(&self) -> f64 {
        min_gap(&self.s_vertices)
    }

    /// Smallest element size along `z` (at the surface).
    pub fn min_size_z(&self) -> f64 {
        min_gap(&self.z_vertices)
    }
}

fn min_gap(v: &[f64]) -> f64 {
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

pub(crate) fn quadratic_nodes(vertices: &[f64]) -> Vec<f64> {
    let mut nodes = Vec::with_capacity(2 * vertices.len() - 1);
    for w in vertices.windows(2) {
        nodes.push(w[0]);
        nodes.push(0.5 * (w[0] + w[1]));
    }
    nodes.push(*vertices.last().expect("a mesh has vertices"));
    nodes
}

/// Step of the mapped-coordinate integration (in `xi`).
const XI_STEP: f64 = 2e-3;

/// One classical Runge–Kutta step of `dx/dxi = phi(x)`.
pub(crate) fn rk4(phi: &impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    let k1 = phi(x);
    let k2 = phi(x + 0.5 * h * k1);
    let k3 = phi(x + 0.5 * h * k2);
    let k4 = phi(x + h * k3);
    x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// Total mapped length `xi(len) = int_0^len dx / phi(x)`, by integrating `dx/dxi = phi`;
/// `trajectory`, if given, receives `x` after each whole step (`x(k XI_STEP)`, `k >= 1`).
fn mapped_length(
    phi: &impl Fn(f64) -> f64,
    len: f64,
    mut trajectory: Option<&mut Vec<f64>>,
) -> f64 {
    let mut x = 0.0;
    let mut xi = 0.0;
    loop {
        let next = rk4(phi, x, XI_STEP);
        if next >= len {
            // Final fractional step, refined twice by the local slope.
            let mut h = (len - x) / phi(x);
            for _ in 0..2 {
                let reached = rk4(phi, x, h);
                h += (len - reached) / phi(reached);
            }
            return xi + h;
        }
        x = next;
        xi += XI_STEP;
        if let Some(t) = trajectory.as_mut() {
            t.push(x);
        }
    }
}

/// Nodes from 0 to `len` at multiples of `spacing` in the mapped coordinate
/// `xi = int dx / phi`, the last element absorbing the remainder (at least half a spacing,
/// less than one and a half).
fn mapped_nodes(phi: &impl Fn(f64) -> f64, len: f64, spacing: f64) -> Vec<f64> {
    // Sub-steps per spacing: a divisor-friendly power of two keeps nested levels on the
    // same integration points.
    let per_element = (spacing / XI_STEP).ceil().max(1.0) as usize;
    let h = spacing / per_element as f64;
    // Where the sub-step is the length integration's own (the coarse and default
    // spacings), the nodes lie on that integration's trajectory, step for step the same
    // numbers: it is kept and read instead of integrated again (half the mesh's cost).
    let (reuse, mut trajectory) = (h == XI_STEP, Vec::new());
    let total = mapped_length(phi, len, reuse.then_some(&mut trajectory));
    let n = ((total / spacing - 0.5).ceil() as usize).max(1);
    let (mut nodes, mut x, mut steps) = (vec![0.0], 0.0, 0);
    for i in 1..n {
        let target = i * per_element;
        if let Some(&on_it) = trajectory.get(target - 1) {
            x = on_it;
            steps = target;
        }
        while steps < target {
            x = rk4(phi, x, h);
            steps += 1;
        }
        nodes.push(x);
    }
    nodes.push(len);
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Read off the length integration's trajectory or integrated again, the nodes are
    /// those of integrating `dx/dxi = phi` from zero, element by element, to the bit.
    #[test]
    fn mapped_nodes_are_the_integrated_ones_to_the_bit() {
        let g = Geometry::axisymmetric(8.57).unwrap();
        let grading = Grading::default();
        let phi = |x: f64| grading.size_along_s(&g, g.length() - x);
        for spacing in [0.5, 0.25, 0.125, 0.3] {
            let nodes = mapped_nodes(&phi, g.length(), spacing);
            let per_element = (spacing / XI_STEP).ceil() as usize;
            let h = spacing / per_element as f64;
            let mut x = 0.0;
            for (i, node) in nodes.iter().enumerate().take(nodes.len() - 1).skip(1) {
                for _ in 0..per_element {
                    x = rk4(&phi, x, h);
                }
                assert_eq!(node.to_bits(), x.to_bits(), "spacing {spacing}, node {i}");
            }
            assert_eq!(*nodes.last().unwrap(), g.length());
        }
    }

    #[test]
    fn mesh_levels_nest_and_grade_into_the_corner() {
        let g = Geometry::axisymmetric(8.57).unwrap();
        let coarse = Mesh::new(g, MeshSpec::coarse(), &Grading::default()).unwrap();
        let fine = Mesh::new(g, MeshSpec::coarse().refined(1), &Grading::default()).unwrap();
        // Nested: every coarse vertex is a fine vertex (counted from the wall).
        let (nc, nf) = (coarse.n_s(), fine.n_s());
        assert!(nf + 1 >= 2 * nc && nf <= 2 * nc + 1, "{nc} -> {nf}");
        for k in 0..nc {
            let (c, f) = (coarse.s_vertices[nc - k], fine.s_vertices[nf - 2 * k]);
            assert!(
                (c - f).abs() < 1e-9,
                "s vertex {k} from the wall not nested: {c} vs {f}"
            );
        }
        // The wall region does not depend on the slab length.
        let longer = Mesh::new(
            Geometry::axisymmetric(20.0).unwrap(),
            MeshSpec::coarse().refined(1),
            &Grading::default(),
        )
        .unwrap();
        for k in 0..20 {
            let (a, b) = (
                8.57 - fine.s_vertices[nf - k],
                20.0 - longer.s_vertices[longer.n_s() - k],
            );
            assert!((a - b).abs() < 1e-9, "wall vertex {k}: {a} vs {b}");
        }
        // Strictly increasing, ending on the wall and the base.
        assert!(fine.s_vertices.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(*fine.s_vertices.last().unwrap(), 8.57);
        assert_eq!(*fine.z_vertices.last().unwrap(), 1.0);
        // Corner element far smaller than the interior ones; the axis grading mild.
        let sizes: Vec<f64> = fine.s_vertices.windows(2).map(|w| w[1] - w[0]).collect();
        let last = *sizes.last().unwrap();
        assert!(last < 1e-3, "corner element {last}");
        assert!(
            sizes[0] > 1e-4 && sizes[0] < 5e-3,
            "axis element {}",
            sizes[0]
        );
        assert!(sizes.iter().cloned().fold(0.0, f64::max) > 0.3);
    }

    /// The closure meshes read back from their labels, refine as their base mesh does,
    /// and are denser than it near the wall and the surface, not away from them.
    #[test]
    fn closure_meshes_refine_the_rim_corner_and_the_surface_only() {
        for name in [
            "closure",
            "default-closure",
            "fine-closure",
            "xfine-closure",
        ] {
            let spec = MeshSpec::parse(name).unwrap();
            assert_eq!(spec.label(), name);
            assert_eq!(spec.corner_refinement, CLOSURE_REFINEMENT);
        }
        assert_eq!(
            MeshSpec::parse("coarse-closure").unwrap(),
            MeshSpec::closure()
        );
        assert_eq!(MeshSpec::closure().refined(1).label(), "default-closure");
        let g = Geometry::axisymmetric(8.57).unwrap();
        let plain = Mesh::new(g, MeshSpec::coarse(), &Grading::default()).unwrap();
        let closure = Mesh::new(g, MeshSpec::closure(), &Grading::default()).unwrap();
        let wall = g.length();
        let near = |v: &[f64], from: f64| v.iter().filter(|x| **x > from).count();
        assert!(near(&closure.s_vertices, wall - 1.0) > near(&plain.s_vertices, wall - 1.0));
        assert!(near(&closure.z_vertices, -1.0) > near(&plain.z_vertices, -1.0));
        // Away from the wall (beyond the layer) the elements are as large as the default's.
        let largest = |v: &[f64]| v.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        assert!((largest(&closure.s_vertices) / largest(&plain.s_vertices) - 1.0).abs() < 0.5);
        // About as many surface nodes as the default mesh (what a transient step costs).
        let default = Mesh::new(g, MeshSpec::default_mesh(), &Grading::default()).unwrap();
        assert!(
            closure.n_s() * 10 <= default.n_s() * 11,
            "{} {}",
            closure.n_s(),
            default.n_s()
        );
        assert!(MeshSpec::parse("closure-fine").is_err());
    }

    #[test]
    fn bad_meshes_are_refused_with_the_range() {
        assert!(MeshSpec::parse("default").is_ok());
        assert!(MeshSpec::parse("0.3").is_ok());
        for bad in ["medium", "0", "-1", "5", "nan", ""] {
            let e = MeshSpec::parse(bad).unwrap_err().to_string();
            assert!(e.contains("mesh") && e.contains("coarse"), "{bad}: {e}");
        }
        let g = Geometry::axisymmetric(100.0).unwrap();
        let spec = MeshSpec {
            base_spacing: 0.02,
            level: 3,
            corner_refinement: 0,
        };
        let e = Mesh::new(g, spec, &Grading::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknowns"), "{e}");
    }

    #[test]
    fn bad_geometry_is_refused_with_the_range() {
        for a in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e6] {
            let e = Geometry::axisymmetric(a).unwrap_err().to_string();
            assert!(e.contains("aspect") && e.contains("0.25"), "{a}: {e}");
        }
        assert!(Geometry::boundary_layer(2.0).is_err());
        assert!(Geometry::boundary_layer(10.0).is_ok());
    }
}
