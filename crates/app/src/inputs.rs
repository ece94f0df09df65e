//! The inputs requests share: a design's (each with units, or a preset, or a named
//! material), the scaled slab's of the solver commands, and the channel fuse's scaled
//! geometry; their checks and their conversion to a design query or a solver problem.

use softfuse_design::DesignError;
use softfuse_design::calc::Param;
use softfuse_design::query::{self, Query};
use softfuse_design::units::UnitSystem;
use softfuse_solver::aspect::AspectParseError;
use softfuse_solver::channel::{ChannelGeometry, SideWalls};
use softfuse_solver::mesh::{DEFAULT_FAR_FIELD_LENGTH, Geometry, MeshSpec};
use softfuse_solver::{AspectRatio, Slab, SolverError, SteadyProblem};

/// The inputs of a design, each with units (or a preset, or a named material).
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct DesignInputs {
    /// Start from a named design: pnas-small, pnas-glycerol-a4, pnas-glycerol-a6,
    /// pnas-glycerol-a8.57 (explicit values override it).
    #[cfg_attr(feature = "cli", arg(long))]
    pub preset: Option<String>,
    /// Slab radius R_o (e.g. 30mm).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub radius: Option<String>,
    /// Slab depth d (e.g. 2mm).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub depth: Option<String>,
    /// Gap b between slab and roof (e.g. 100um).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub gap: Option<String>,
    /// Shear modulus G of the slab (e.g. 880Pa, or sylgard527, or E=1.8MPa for a Young's
    /// modulus).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub modulus: Option<String>,
    /// Young's modulus E of the slab instead of --modulus (e.g. 1.8MPa): G = E/(2(1 + nu))
    /// with --poisson, from --bulk-modulus, or E/3 for an incompressible slab.
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_hyphen_values = true, conflicts_with = "modulus")
    )]
    #[serde(default)]
    pub youngs_modulus: Option<String>,
    /// Fluid viscosity mu (e.g. 1mPa.s, or water, glycerol, or a mixture by composition and
    /// temperature: glycerol:85%@22C, glycerol:0.85@22C+-2C, water@25C; Cheng 2008).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub viscosity: Option<String>,
    /// Operating flux Q: adds the operating point (e.g. 20mL/min).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub flux: Option<String>,
    /// Tolerance NAME=VALUE, repeatable (gap=5um, modulus=10%).
    #[cfg_attr(
        feature = "cli",
        arg(long = "tol", value_name = "NAME=VALUE", allow_hyphen_values = true)
    )]
    #[serde(default)]
    pub tol: Vec<String>,
    /// Also sample the tolerances: N designs drawn (quasi-random, seeded) within them,
    /// giving the mean, spread and percentiles of Q_c, the probability of choking at
    /// --flux and each input's share of the variance. NAME=normal:SIGMA tolerances are
    /// normal (truncated at 3 sigma), the others uniform over +/- their value.
    #[cfg_attr(feature = "cli", arg(long, value_name = "N"))]
    pub samples: Option<usize>,
    /// Seed of the sampled designs (the same seed gives the same result) [default: 1].
    #[cfg_attr(feature = "cli", arg(long, value_name = "SEED", requires = "samples"))]
    pub seed: Option<u64>,
    /// Inlet port radius for the pressure estimate [default: 1.5mm, the paper's port].
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub inlet_radius: Option<String>,
    /// Distance of the inlet from the centre (e.g. 1.2mm), up to half the radius: C(A, eps)
    /// of the off-centre table replaces the centred C(A) (incompressible slab) [default:
    /// centred].
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub inlet_offset: Option<String>,
    /// Fluid density for the Reynolds-number check [default: the fluid's, else water].
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub density: Option<String>,
    /// Bulk modulus K of the slab (e.g. 1.5GPa): C(A, kappa) with kappa = G/K replaces the
    /// incompressible C(A) [default: incompressible assumed].
    #[cfg_attr(
        feature = "cli",
        arg(long, allow_hyphen_values = true, conflicts_with = "poisson")
    )]
    pub bulk_modulus: Option<String>,
    /// Poisson ratio of the slab in [0.4516, 0.5] (e.g. 0.4999), instead of --bulk-modulus.
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub poisson: Option<String>,
    /// Units of the human output (JSON is always SI).
    #[cfg_attr(feature = "cli", arg(long, value_enum, default_value_t = Units::Eng))]
    #[serde(skip)]
    pub units: Units,
    /// Print one JSON object (SI, units stated) and nothing else on stdout.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(skip)]
    pub json: bool,
    /// The channel fuse (`qc`, `verify`, `simulate` so far): slab length L along the flow
    /// (e.g. 16mm); with --channel-width instead of --radius. Side walls bonded (cured in
    /// the mould). `simulate` also takes plain numbers, L/d and W/d: a scaled run.
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub channel_length: Option<String>,
    /// The channel fuse's width W (e.g. 4mm).
    #[cfg_attr(feature = "cli", arg(long, allow_hyphen_values = true))]
    pub channel_width: Option<String>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Units {
    #[default]
    /// Engineering units (µm, mm, mL/min, ...).
    Eng,
    /// SI units.
    Si,
}

impl Units {
    pub fn system(self) -> UnitSystem {
        match self {
            Units::Eng => UnitSystem::Engineering,
            Units::Si => UnitSystem::Si,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Parameter {
    Gap,
    Modulus,
    Viscosity,
    Depth,
    Radius,
    /// The channel fuse's width W (with --channel-length and --channel-width).
    #[cfg_attr(feature = "cli", value(name = "channel-width"))]
    ChannelWidth,
    /// The channel fuse's length L.
    #[cfg_attr(feature = "cli", value(name = "channel-length"))]
    ChannelLength,
}

impl Parameter {
    /// The radial cell's parameter (`None` for the channel's width and length).
    pub fn param(self) -> Option<Param> {
        match self {
            Parameter::Gap => Some(Param::Gap),
            Parameter::Modulus => Some(Param::Modulus),
            Parameter::Viscosity => Some(Param::Viscosity),
            Parameter::Depth => Some(Param::Depth),
            Parameter::Radius => Some(Param::Radius),
            Parameter::ChannelWidth | Parameter::ChannelLength => None,
        }
    }

    /// The radial cell's parameter, or the one-line refusal of a channel-only one.
    pub fn radial(self) -> Result<Param, DesignError> {
        self.param().ok_or(DesignError::Conflict {
            field: "channel-width",
            reason: "channel-width and channel-length are the channel fuse's (give --channel-length and --channel-width); the radial cell sizes gap, modulus, viscosity, depth or radius".into(),
        })
    }

    /// The channel fuse's parameter (`None` for the radius).
    pub fn channel(self) -> Option<softfuse_design::channel_size::ChannelParam> {
        use softfuse_design::channel_size::ChannelParam as C;
        match self {
            Parameter::Gap => Some(C::Gap),
            Parameter::Modulus => Some(C::Modulus),
            Parameter::Viscosity => Some(C::Viscosity),
            Parameter::Depth => Some(C::Depth),
            Parameter::ChannelWidth => Some(C::Width),
            Parameter::ChannelLength => Some(C::Length),
            Parameter::Radius => None,
        }
    }
}

impl DesignInputs {
    /// Whether any of the design's five inputs (or a preset) is given.
    pub fn any_given(&self) -> bool {
        self.preset.is_some()
            || self.youngs_modulus.is_some()
            || Param::ALL.iter().any(|p| self.text(*p).is_some())
    }

    /// Whether the channel fuse's geometry is given.
    pub fn channel(&self) -> bool {
        self.channel_length.is_some() || self.channel_width.is_some()
    }

    fn text(&self, p: Param) -> Option<&str> {
        match p {
            Param::Radius => self.radius.as_deref(),
            Param::Depth => self.depth.as_deref(),
            Param::Gap => self.gap.as_deref(),
            Param::Modulus => self.modulus.as_deref(),
            Param::Viscosity => self.viscosity.as_deref(),
        }
    }

    /// The query these arguments describe; `solve` is the parameter being sized. The
    /// first input error is the answer (one line, exit 2).
    pub fn query(&self, solve: Option<(Param, &str)>) -> Result<Query, DesignError> {
        if self.channel() {
            return Err(DesignError::Conflict {
                field: "channel-length",
                reason: "the channel fuse is served by `qc`, `size`, `sweep`, `verify`, `simulate` and `report` (and the solver's `fold --channel-length L/d --channel-width W/d`) so far; this command sizes the radial cell".into(),
            });
        }
        let youngs = self.youngs_modulus.as_ref().map(|e| format!("E={e}"));
        let text = query::InputText {
            fields: Param::ALL.map(|p| match (p, &youngs) {
                (Param::Modulus, Some(e)) => Some(e.as_str()),
                _ => self.text(p),
            }),
            preset: self.preset.as_deref(),
            solve_for: solve.map(|(p, _)| p),
            target: solve.map(|(_, t)| t),
            flux: self.flux.as_deref(),
            tolerances: self.tol.iter().map(String::as_str).collect(),
            slab: None,
            bulk_modulus: self.bulk_modulus.as_deref(),
            poisson: self.poisson.as_deref(),
            inlet_radius: self.inlet_radius.as_deref(),
            inlet_offset: self.inlet_offset.as_deref(),
            density: self.density.as_deref(),
        };
        let (mut q, errors) = query::parse_inputs(&text);
        q.samples = self
            .samples
            .map(|samples| softfuse_design::sampling::SampleSpec {
                samples,
                seed: self.seed.unwrap_or(softfuse_design::sampling::DEFAULT_SEED),
            });
        match errors.into_iter().next() {
            Some((_, e)) => Err(e),
            None => Ok(q),
        }
    }
}

/// What every solver command needs: the slab and the mesh.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct SlabInputs {
    /// Slab aspect ratio A = R_o/d, or `inf` for the 2D rim boundary layer (required;
    /// `fold` takes --channel-length and --channel-width instead for the channel fuse).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "A", allow_negative_numbers = true)
    )]
    pub aspect: Option<String>,
    /// Mesh: coarse, default, fine, xfine, closure (the coarse mesh with the fine mesh's
    /// rim corner and surface: one run to choke within 2e-4 of converged; also
    /// default-closure, ...), or a mapped spacing in [0.02, 0.5] [default: default].
    #[cfg_attr(feature = "cli", arg(long))]
    pub mesh: Option<String>,
    /// Far-field truncation length of the 2D boundary layer (slab depths; A = inf only).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "L", allow_negative_numbers = true)
    )]
    pub far_field: Option<f64>,
    /// Slab compressibility kappa = G/K (shear over bulk modulus) in [0, 0.1]
    /// [default: 0, incompressible]. Finite A only.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "KAPPA",
            allow_negative_numbers = true,
            conflicts_with = "poisson"
        )
    )]
    pub compressibility: Option<f64>,
    /// Poisson ratio of the slab in [0.4516, 0.5], instead of --compressibility.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "NU", allow_negative_numbers = true)
    )]
    pub poisson: Option<f64>,
}

impl SlabInputs {
    /// The `--aspect` text, or the error that names the missing flag.
    pub fn aspect_text(&self) -> Result<&str, SolverError> {
        let (lo, hi) = softfuse_solver::mesh::ASPECT_RATIO_RANGE;
        self.aspect
            .as_deref()
            .ok_or_else(|| SolverError::Unparsable {
                name: "aspect",
                given: "(missing)".into(),
                accepted: format!(
                    "--aspect A with A in [{lo}, {hi}] or inf (for the channel fuse, `fold` takes --channel-length and --channel-width)"
                ),
            })
    }

    pub fn geometry(&self) -> Result<Geometry, SolverError> {
        let (lo, hi) = softfuse_solver::mesh::ASPECT_RATIO_RANGE;
        let aspect: AspectRatio =
            self.aspect_text()?
                .parse()
                .map_err(|e: AspectParseError| SolverError::Unparsable {
                    name: "aspect",
                    given: e.given,
                    accepted: format!("a number in [{lo}, {hi}] or inf"),
                })?;
        let AspectRatio::Finite(value) = aspect else {
            return Geometry::boundary_layer(self.far_field.unwrap_or(DEFAULT_FAR_FIELD_LENGTH));
        };
        if self.far_field.is_some() {
            return Err(SolverError::InvalidParameter {
                name: "far-field",
                value: self.far_field.unwrap_or(f64::NAN),
                accepted: "no value unless --aspect inf (the cell is bounded by its wall)".into(),
            });
        }
        Geometry::axisymmetric(value)
    }

    pub fn mesh(&self, default: &str) -> Result<MeshSpec, SolverError> {
        MeshSpec::parse(self.mesh.as_deref().unwrap_or(default).trim())
    }

    pub fn slab(&self) -> Result<Slab, SolverError> {
        match (self.compressibility, self.poisson) {
            (Some(kappa), _) => Slab::compressible(kappa),
            (None, Some(nu)) => Slab::from_poisson(nu),
            (None, None) => Ok(Slab::INCOMPRESSIBLE),
        }
    }

    /// The steady problem these arguments describe, on `default` unless `--mesh` is given.
    pub fn problem(&self, default: &str) -> Result<SteadyProblem, SolverError> {
        // Check every argument before paying for the factorisation.
        let (geometry, slab, mesh) = (self.geometry()?, self.slab()?, self.mesh(default)?);
        SteadyProblem::compressible(geometry, slab, mesh)
    }
}

/// The channel fuse's geometry in slab depths (instead of --aspect).
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct ChannelInputs {
    /// Channel slab length L/d along the flow, in [1, 100]: selects the channel fuse.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "L/d", allow_negative_numbers = true)
    )]
    pub channel_length: Option<f64>,
    /// Channel width W/d, in [0.25, 100].
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "W/d", allow_negative_numbers = true)
    )]
    pub channel_width: Option<f64>,
    /// The slab at the side walls: bonded (cured in the mould) or frictionless (the
    /// plane-strain channel) [default: bonded].
    #[cfg_attr(feature = "cli", arg(long, value_name = "WALLS"))]
    pub side_walls: Option<String>,
    /// Draw the quoted mesh's result to this file (.svg or .png): the gap over the surface
    /// at the fold (or where the branch stopped), the gap across the width through the
    /// smallest gap, and the branch.
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    pub plot: Option<std::path::PathBuf>,
    /// Where the branch does not fold: bracket the limiting flux by time runs from rest
    /// (those below it settle, those above it choke) on each mesh.
    #[cfg_attr(feature = "cli", arg(long))]
    #[serde(default)]
    pub limiting_flux: bool,
}

impl ChannelInputs {
    /// Whether any channel flag is given.
    pub fn selected(&self) -> bool {
        self.channel_length.is_some()
            || self.channel_width.is_some()
            || self.side_walls.is_some()
            || self.plot.is_some()
            || self.limiting_flux
    }
}

impl ChannelInputs {
    /// The scaled channel of `--channel-length L/d --channel-width W/d [--side-walls ...]`.
    pub fn geometry(&self) -> Result<ChannelGeometry, crate::AppError> {
        let missing = |name: &str| {
            crate::AppError::Input(format!(
                "{name}: missing; the channel fuse needs both --channel-length L/d in [1, 100] and --channel-width W/d in [0.25, 100]"
            ))
        };
        let length = self
            .channel_length
            .ok_or_else(|| missing("channel-length"))?;
        let width = self.channel_width.ok_or_else(|| missing("channel-width"))?;
        let walls = match self.side_walls.as_deref() {
            None => SideWalls::Bonded,
            Some(text) => SideWalls::parse(text.trim())?,
        };
        Ok(ChannelGeometry::new(length, width, walls)?)
    }
}

impl DesignInputs {
    /// The combinations the command line refuses before a command runs, refused the same
    /// way for a request built as data.
    pub fn check(&self) -> Result<(), crate::AppError> {
        if self.bulk_modulus.is_some() && self.poisson.is_some() {
            return Err(crate::AppError::Input(
                "bulk-modulus: not with poisson; the slab's compressibility is given by one of them"
                    .into(),
            ));
        }
        if self.seed.is_some() && self.samples.is_none() {
            return Err(crate::AppError::Input(
                "seed: only with samples (the seed of the sampled designs)".into(),
            ));
        }
        Ok(())
    }
}
