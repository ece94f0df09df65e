//! The channel slab's graded tensor mesh: vertices along the flow (`x`), across it (`y`,
//! the half-width by symmetry) and through the depth (`z`), each uniform in a mapped
//! coordinate `xi = int dx / phi(x)` so that halving the spacing nests the meshes.

use serde::{Deserialize, Serialize};

use crate::SolverError;
use crate::mesh::{quadratic_nodes, rk4};

/// Which side walls bound the channel slab at `y = +-W/2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SideWalls {
    /// Bonded to the mould (cured in it, as the paper's slabs are): `u = 0` there.
    Bonded,
    /// Frictionless: no normal displacement and no shear there. The solution is then the
    /// `y`-independent plane-strain channel.
    Frictionless,
}

impl SideWalls {
    pub fn parse(text: &str) -> Result<Self, SolverError> {
        match text {
            "bonded" => Ok(Self::Bonded),
            "frictionless" => Ok(Self::Frictionless),
            _ => Err(SolverError::Unparsable {
                name: "side-walls",
                given: text.into(),
                accepted: "bonded or frictionless".into(),
            }),
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Self::Bonded => "bonded",
            Self::Frictionless => "frictionless",
        }
    }
}

/// The channel cell in slab depths: slab length `L/d` along the flow, width `W/d`, and
/// its side walls.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelGeometry {
    /// `L/d`: the slab's length along the flow (inlet end wall at `x = 0`, outlet at
    /// `x = L`).
    pub length: f64,
    /// `W/d`: the channel's width; the mesh covers the half `0 <= y <= W/2`.
    pub width: f64,
    pub side_walls: SideWalls,
}

/// Accepted `L/d`.
pub const LENGTH_RANGE: (f64, f64) = (1.0, 100.0);
/// Accepted `W/d`.
pub const WIDTH_RANGE: (f64, f64) = (0.25, 100.0);

impl ChannelGeometry {
    pub fn new(length: f64, width: f64, side_walls: SideWalls) -> Result<Self, SolverError> {
        for (name, v, (lo, hi)) in [
            ("channel-length", length, LENGTH_RANGE),
            ("channel-width", width, WIDTH_RANGE),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(SolverError::InvalidParameter {
                    name,
                    value: v,
                    accepted: format!("a ratio to the slab depth in [{lo}, {hi}]"),
                });
            }
        }
        Ok(Self {
            length,
            width,
            side_walls,
        })
    }

    /// The half-width `W/(2d)` the mesh covers.
    pub fn half_width(&self) -> f64 {
        0.5 * self.width
    }
}

/// The relative element size along each direction (see the module docs): geometric
/// gradings `(dist + offset)/length` into the outlet corner, the inlet corner, the side
/// wall and the surface, unit size through the boundary layers and growth beyond them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelGrading {
    /// Offset of the grading into the outlet wall's corner with the surface (depths).
    pub outlet_offset: f64,
    /// Length over which the outlet grading reaches unit size.
    pub outlet_length: f64,
    /// Offset of the grading into the inlet wall's corner.
    pub inlet_offset: f64,
    /// Length over which the inlet grading reaches unit size.
    pub inlet_length: f64,
    /// Offset of the grading into the side wall.
    pub wall_offset: f64,
    /// Length over which the side-wall grading reaches unit size.
    pub wall_length: f64,
    /// Offset of the grading towards the loaded surface `z = 0`.
    pub surface_offset: f64,
    /// Length over which the surface grading reaches unit size.
    pub surface_length: f64,
    /// Distance from the outlet and from the side wall within which the size stays one.
    pub layer_length: f64,
    /// Distance over which the size grows by one beyond the layer.
    pub growth_length: f64,
    /// Largest relative size.
    pub far_size: f64,
}

impl Default for ChannelGrading {
    fn default() -> Self {
        Self {
            outlet_offset: 2e-3,
            outlet_length: 0.5,
            inlet_offset: 2e-2,
            inlet_length: 0.5,
            wall_offset: 2e-3,
            wall_length: 0.5,
            surface_offset: 4e-3,
            surface_length: 0.3,
            layer_length: 2.0,
            growth_length: 2.0,
            far_size: 3.0,
        }
    }
}

impl ChannelGrading {
    /// Makes the corner and surface gradings `2^k` times denser (their lengths times
    /// `2^k`), the rest as it is: the corner-convergence study.
    pub fn corner_refined(&self, k: u32) -> Self {
        let f = f64::from(1u32 << k);
        Self {
            outlet_length: self.outlet_length * f,
            inlet_length: self.inlet_length * f,
            wall_length: self.wall_length * f,
            surface_length: self.surface_length * f,
            ..*self
        }
    }

    fn size_along_x(&self, length: f64, x: f64) -> f64 {
        let to_outlet = (length - x).max(0.0);
        let outlet = (to_outlet + self.outlet_offset) / self.outlet_length;
        let inlet = (x.max(0.0) + self.inlet_offset) / self.inlet_length;
        let far = 1.0 + (to_outlet - self.layer_length).max(0.0) / self.growth_length;
        outlet.min(inlet).min(far).min(self.far_size)
    }

    fn size_along_y(&self, half_width: f64, y: f64, walls: SideWalls) -> f64 {
        let to_wall = (half_width - y).max(0.0);
        let far =
            (1.0 + (to_wall - self.layer_length).max(0.0) / self.growth_length).min(self.far_size);
        match walls {
            SideWalls::Bonded => far.min((to_wall + self.wall_offset) / self.wall_length),
            // No corner at a frictionless wall: the solution does not depend on y.
            SideWalls::Frictionless => far,
        }
    }

    fn size_along_z(&self, z: f64) -> f64 {
        ((z + self.surface_offset) / self.surface_length).min(1.0)
    }
}

/// Resolution: the mapped spacing `base_spacing / 2^level` (nested by halving).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelMeshSpec {
    pub base_spacing: f64,
    pub level: u32,
    /// The corner and surface gradings `2^k` times denser ([`ChannelGrading::corner_refined`]).
    #[serde(default)]
    pub corner_refinement: u32,
}

/// Mapped spacing of the coarse channel mesh.
const COARSE_SPACING: f64 = 1.0;

impl ChannelMeshSpec {
    pub const NAMES: [&'static str; 3] = ["coarse", "default", "fine"];

    pub fn coarse() -> Self {
        Self {
            base_spacing: COARSE_SPACING,
            level: 0,
            corner_refinement: 0,
        }
    }

    pub fn default_mesh() -> Self {
        Self {
            level: 1,
            ..Self::coarse()
        }
    }

    /// The mesh by name (`coarse`, `default`, `fine`), optionally with its corner and
    /// surface gradings `2^K` times denser: `default-corners1` to `-corners3` (the
    /// corner-convergence study).
    pub fn parse(text: &str) -> Result<Self, SolverError> {
        let refused = || {
            SolverError::InvalidMesh {
            given: text.into(),
            accepted: "coarse, default or fine for a channel, optionally with -corners1, -corners2 or -corners3".into(),
        }
        };
        let (name, corners) = match text.split_once("-corners") {
            Some((name, k)) => (name, k.parse::<u32>().map_err(|_| refused())?),
            None => (text, 0),
        };
        if corners > 3 {
            return Err(refused());
        }
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|level| Self {
                level: level as u32,
                corner_refinement: corners,
                ..Self::coarse()
            })
            .ok_or_else(refused)
    }

    /// The next finer mesh of the nested sequence.
    pub fn refined(&self, extra: u32) -> Self {
        Self {
            level: self.level + extra,
            ..*self
        }
    }

    pub fn spacing(&self) -> f64 {
        self.base_spacing / f64::from(1u32 << self.level)
    }

    pub fn label(&self) -> String {
        let name = Self::NAMES
            .get(self.level as usize)
            .map_or_else(|| format!("level {}", self.level), |n| (*n).to_string());
        if self.corner_refinement == 0 {
            name
        } else {
            format!("{name}-corners{}", self.corner_refinement)
        }
    }
}

/// The tensor mesh of the half channel: element vertices along `x` (0 to `L`), `y` (0, the
/// symmetry plane, to `W/2`, the side wall) and `z` (0, the loaded surface, to 1, the
/// bonded base).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelMesh {
    pub geometry: ChannelGeometry,
    pub spec: ChannelMeshSpec,
    pub x_vertices: Vec<f64>,
    pub y_vertices: Vec<f64>,
    pub z_vertices: Vec<f64>,
}

/// Most elements along one direction.
const MAX_ELEMENTS_PER_AXIS: usize = 400;

impl ChannelMesh {
    pub fn new(geometry: ChannelGeometry, spec: ChannelMeshSpec) -> Result<Self, SolverError> {
        Self::with_grading(geometry, spec, &ChannelGrading::default())
    }

    pub fn with_grading(
        geometry: ChannelGeometry,
        spec: ChannelMeshSpec,
        grading: &ChannelGrading,
    ) -> Result<Self, SolverError> {
        let h = spec.spacing();
        if !(h.is_finite() && h > 0.0) || spec.level > 6 || spec.corner_refinement > 3 {
            return Err(SolverError::InvalidMesh {
                given: spec.label(),
                accepted: "a positive spacing, level at most 6, corner refinement at most 3".into(),
            });
        }
        let g = grading.corner_refined(spec.corner_refinement);
        let (l, wh) = (geometry.length, geometry.half_width());
        let walls = geometry.side_walls;
        let base = spec.base_spacing;
        let level = spec.level;
        let x_vertices = graded_vertices(|x| g.size_along_x(l, x), l, base, level);
        let y_vertices = graded_vertices(|y| g.size_along_y(wh, y, walls), wh, base, level);
        let z_vertices = graded_vertices(|z| g.size_along_z(z), 1.0, base, level);
        for v in [&x_vertices, &y_vertices, &z_vertices] {
            if v.len() > MAX_ELEMENTS_PER_AXIS + 1 {
                return Err(SolverError::InvalidMesh {
                    given: spec.label(),
                    accepted: format!("at most {MAX_ELEMENTS_PER_AXIS} elements per direction"),
                });
            }
        }
        Ok(Self {
            geometry,
            spec,
            x_vertices,
            y_vertices,
            z_vertices,
        })
    }

    /// Elements along x, y, z.
    pub fn elements(&self) -> [usize; 3] {
        [
            self.x_vertices.len() - 1,
            self.y_vertices.len() - 1,
            self.z_vertices.len() - 1,
        ]
    }

    /// The sizes along x, y, z of element `(ex, ey, ez)`.
    pub fn element_size(&self, ex: usize, ey: usize, ez: usize) -> [f64; 3] {
        [
            self.x_vertices[ex + 1] - self.x_vertices[ex],
            self.y_vertices[ey + 1] - self.y_vertices[ey],
            self.z_vertices[ez + 1] - self.z_vertices[ez],
        ]
    }

    /// The quadratic (Q2) nodes along each direction: vertices and element midpoints.
    pub fn x_nodes(&self) -> Vec<f64> {
        quadratic_nodes(&self.x_vertices)
    }
    pub fn y_nodes(&self) -> Vec<f64> {
        quadratic_nodes(&self.y_vertices)
    }
    pub fn z_nodes(&self) -> Vec<f64> {
        quadratic_nodes(&self.z_vertices)
    }

    /// Unknowns of the slab operator (three displacements per Q2 node, a pressure per
    /// vertex), before the essential conditions.
    pub fn dof_estimate(&self) -> usize {
        let [ex, ey, ez] = self.elements();
        3 * (2 * ex + 1) * (2 * ey + 1) * (2 * ez + 1) + (ex + 1) * (ey + 1) * (ez + 1)
    }

    /// Surface nodes (the Reynolds problem's grid).
    pub fn surface_nodes(&self) -> usize {
        let [ex, ey, _] = self.elements();
        (2 * ex + 1) * (2 * ey + 1)
    }

    /// The estimated cost of a fold on this mesh, an upper estimate: the sparse factor of
    /// the 3D slab (nested dissection: its work grows like `n^2` in the unknowns `n`, its
    /// memory like `n^(4/3)`) and the dense surface matrices (compliance,
    /// `K M`, the bordered Jacobian and its LU, and the LUs along a branch). The constants
    /// are calibrated on whole-process measurements (docs/channel.md, "Cost").
    pub fn resources(&self) -> crate::budget::Resources {
        let n = self.dof_estimate() as f64;
        let ns = self.surface_nodes() as f64;
        crate::budget::Resources {
            unknowns: self.dof_estimate(),
            surface_nodes: self.surface_nodes(),
            bytes: 50e6 + 230.0 * n.powf(4.0 / 3.0) + 52.0 * ns * ns,
            seconds: 2.0 + 1.5e-10 * n * n + 6e-9 * ns.powi(3),
        }
    }

    /// [`resources`](Self::resources), or [`SolverError::OverBudget`] beyond `budget`.
    pub fn check_within(
        &self,
        budget: crate::budget::Budget,
    ) -> Result<crate::budget::Resources, SolverError> {
        let r = self.resources();
        let over = |what: &'static str, estimate: String, limit: String| SolverError::OverBudget {
            what,
            message: format!(
                "channel mesh {} at L/d = {}, W/d = {} ({} unknowns, {} surface nodes): estimated {estimate}, over the {what} budget of {limit}: take a coarser --mesh, or raise the budget with --{what}-budget",
                self.spec.label(),
                self.geometry.length,
                self.geometry.width,
                r.unknowns,
                r.surface_nodes
            ),
        };
        if r.bytes > budget.bytes {
            return Err(over(
                "memory",
                crate::budget::megabytes(r.bytes),
                crate::budget::megabytes(budget.bytes),
            ));
        }
        if r.seconds > budget.seconds {
            return Err(over(
                "time",
                format!("{:.0} s", r.seconds),
                format!("{:.0} s", budget.seconds),
            ));
        }
        Ok(r)
    }

    /// Smallest element size along x (at the outlet corner), y and z.
    pub fn min_sizes(&self) -> [f64; 3] {
        let m = |v: &[f64]| {
            v.windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min)
        };
        [
            m(&self.x_vertices),
            m(&self.y_vertices),
            m(&self.z_vertices),
        ]
    }
}

/// Sub-steps of the mapped-coordinate integration per finest element.
const SUBSTEPS: usize = 64;

/// Vertices from 0 to `len`, uniform in the mapped coordinate `xi = int dx/phi`: the
/// coarse count `n0 = round(xi(len)/base)` (at least one) times `2^level`, so that every
/// level's vertices are among the next one's (the integration runs on the finest
/// sub-steps of level 6 at every level, so nesting holds to rounding).
fn graded_vertices(phi: impl Fn(f64) -> f64, len: f64, base: f64, level: u32) -> Vec<f64> {
    // The total mapped length, then the vertices at equal mapped steps, each reached by
    // the same RK4 sub-steps of `dx/dxi = phi` at every level (level 6's finest ones).
    let total = mapped_length(&phi, len);
    let n0 = ((total / base).round() as usize).max(1);
    let n = n0 << level;
    let finest = n0 << 6;
    let per = finest / n;
    let h = total / (finest * SUBSTEPS) as f64;
    let mut nodes = Vec::with_capacity(n + 1);
    nodes.push(0.0);
    let mut x = 0.0;
    for _ in 1..n {
        for _ in 0..per * SUBSTEPS {
            x = rk4(&phi, x, h);
        }
        // The integration's drift is tiny; the vertex stays inside and increasing.
        nodes.push(x.min(len * (1.0 - 1e-12)));
    }
    nodes.push(len);
    nodes
}

/// `int_0^len dx / phi(x)` by integrating `dx/dxi = phi` with small steps until `len`.
fn mapped_length(phi: &impl Fn(f64) -> f64, len: f64) -> f64 {
    const STEP: f64 = 1e-3;
    let (mut x, mut xi) = (0.0, 0.0);
    loop {
        let next = rk4(phi, x, STEP);
        if next >= len {
            let mut h = (len - x) / phi(x);
            for _ in 0..3 {
                let reached = rk4(phi, x, h);
                h += (len - reached) / phi(reached);
            }
            return xi + h;
        }
        x = next;
        xi += STEP;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cost_estimate_bounds_the_measured_folds() {
        // Whole-process peaks and wall times of `softfuse fold --channel-length 8
        // --channel-width W --no-error --mesh M` on the 2-core reference machine
        // (`/usr/bin/time -v`; docs/channel.md, "Cost").
        for (width, spec, bytes, seconds) in [
            (2.0, ChannelMeshSpec::default_mesh(), 81e6, 1.2),
            (
                2.0,
                ChannelMeshSpec::default_mesh().refined(1),
                1.035e9,
                28.1,
            ),
            (16.0, ChannelMeshSpec::default_mesh(), 227e6, 8.5),
            (
                16.0,
                ChannelMeshSpec::default_mesh().refined(1),
                3.41e9,
                168.8,
            ),
        ] {
            let g = ChannelGeometry::new(8.0, width, SideWalls::Bonded).unwrap();
            let r = ChannelMesh::new(g, spec).unwrap().resources();
            assert!(
                r.bytes >= bytes,
                "W/d = {width}, {}: {} < {bytes}",
                spec.label(),
                r.bytes
            );
            assert!(
                r.seconds >= seconds,
                "W/d = {width}, {}: {} < {seconds}",
                spec.label(),
                r.seconds
            );
            // An upper estimate, not a wild one.
            assert!(r.bytes < 2.5 * bytes && r.seconds < 5.0 * seconds, "{r:?}");
        }
    }

    #[test]
    fn levels_nest_and_grade_into_the_outlet_corner() {
        let g = ChannelGeometry::new(8.0, 2.0, SideWalls::Bonded).unwrap();
        let coarse = ChannelMesh::new(g, ChannelMeshSpec::coarse()).unwrap();
        let fine = ChannelMesh::new(g, ChannelMeshSpec::default_mesh()).unwrap();
        for (c, f) in [
            (&coarse.x_vertices, &fine.x_vertices),
            (&coarse.y_vertices, &fine.y_vertices),
            (&coarse.z_vertices, &fine.z_vertices),
        ] {
            assert_eq!(2 * (c.len() - 1), f.len() - 1);
            for (i, v) in c.iter().enumerate() {
                assert!((v - f[2 * i]).abs() < 1e-9, "{v} vs {}", f[2 * i]);
            }
            assert!(f.windows(2).all(|w| w[1] > w[0]));
        }
        // The smallest x element is the one at the outlet wall.
        let x = &fine.x_vertices;
        let last = x[x.len() - 1] - x[x.len() - 2];
        assert!((last - fine.min_sizes()[0]).abs() < 1e-15);
    }
}
