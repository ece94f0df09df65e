//! The design queries of `softfuse` (`qc`, `size`, `verify`): clap arguments turned into
//! a [`Query`] for softfuse-design, and its report printed as text or JSON. No physics.

use clap::{Args, ValueEnum};
use softfuse_design::calc::{Param, SlabMaterial};
use softfuse_design::query::{self, Query};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::{DesignError, DesignReport};
use std::fmt::Write as _;

/// The inputs of a design, each with units (or a preset, or a named material).
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Start from a named design: pnas-small, pnas-glycerol-a4, pnas-glycerol-a6,
    /// pnas-glycerol-a8.57 (explicit values override it).
    #[arg(long)]
    pub preset: Option<String>,
    /// Slab radius R_o (e.g. 30mm).
    #[arg(long, allow_hyphen_values = true)]
    pub radius: Option<String>,
    /// Slab depth d (e.g. 2mm).
    #[arg(long, allow_hyphen_values = true)]
    pub depth: Option<String>,
    /// Gap b between slab and roof (e.g. 100um).
    #[arg(long, allow_hyphen_values = true)]
    pub gap: Option<String>,
    /// Shear modulus G of the slab (e.g. 880Pa, or sylgard527).
    #[arg(long, allow_hyphen_values = true)]
    pub modulus: Option<String>,
    /// Fluid viscosity mu (e.g. 1mPa.s, or water, glycerol, or a mixture by composition and
    /// temperature: glycerol:85%@22C, glycerol:0.85@22C+-2C, water@25C; Cheng 2008).
    #[arg(long, allow_hyphen_values = true)]
    pub viscosity: Option<String>,
    /// Operating flux Q: adds the operating point (e.g. 20mL/min).
    #[arg(long, allow_hyphen_values = true)]
    pub flux: Option<String>,
    /// Tolerance NAME=VALUE, repeatable (gap=5um, modulus=10%).
    #[arg(long = "tol", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub tol: Vec<String>,
    /// Also sample the tolerances: N designs drawn (quasi-random, seeded) within them,
    /// giving the mean, spread and percentiles of Q_c, the probability of choking at
    /// --flux and each input's share of the variance. NAME=normal:SIGMA tolerances are
    /// normal (truncated at 3 sigma), the others uniform over +/- their value.
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Seed of the sampled designs (the same seed gives the same result) [default: 1].
    #[arg(long, value_name = "SEED", requires = "samples")]
    pub seed: Option<u64>,
    /// Inlet port radius for the pressure estimate [default: 1.5mm, the paper's port].
    #[arg(long, allow_hyphen_values = true)]
    pub inlet_radius: Option<String>,
    /// Distance of the inlet from the centre (e.g. 1.2mm), up to half the radius: C(A, eps)
    /// of the off-centre table replaces the centred C(A) (incompressible slab) [default:
    /// centred].
    #[arg(long, allow_hyphen_values = true)]
    pub inlet_offset: Option<String>,
    /// Fluid density for the Reynolds-number check [default: the fluid's, else water].
    #[arg(long, allow_hyphen_values = true)]
    pub density: Option<String>,
    /// Bulk modulus K of the slab (e.g. 1.5GPa): C(A, kappa) with kappa = G/K replaces the
    /// incompressible C(A) [default: incompressible assumed].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "poisson")]
    pub bulk_modulus: Option<String>,
    /// Poisson ratio of the slab in [0.4516, 0.5] (e.g. 0.4999), instead of --bulk-modulus.
    #[arg(long, allow_hyphen_values = true)]
    pub poisson: Option<String>,
    /// Units of the human output (JSON is always SI).
    #[arg(long, value_enum, default_value_t = UnitsArg::Eng)]
    pub units: UnitsArg,
    /// Print one JSON object (SI, units stated) and nothing else on stdout.
    #[arg(long)]
    pub json: bool,
    /// The channel fuse (`qc`, `verify`, `simulate` so far): slab length L along the flow
    /// (e.g. 16mm); with --channel-width instead of --radius. Side walls bonded (cured in
    /// the mould). `simulate` also takes plain numbers, L/d and W/d: a scaled run.
    #[arg(long, allow_hyphen_values = true)]
    pub channel_length: Option<String>,
    /// The channel fuse's width W (e.g. 4mm).
    #[arg(long, allow_hyphen_values = true)]
    pub channel_width: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UnitsArg {
    /// Engineering units (µm, mm, mL/min, ...).
    Eng,
    /// SI units.
    Si,
}

impl UnitsArg {
    pub fn system(self) -> UnitSystem {
        match self {
            UnitsArg::Eng => UnitSystem::Engineering,
            UnitsArg::Si => UnitSystem::Si,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ParamArg {
    Gap,
    Modulus,
    Viscosity,
    Depth,
    Radius,
    /// The channel fuse's width W (with --channel-length and --channel-width).
    #[value(name = "channel-width")]
    ChannelWidth,
    /// The channel fuse's length L.
    #[value(name = "channel-length")]
    ChannelLength,
}

impl ParamArg {
    /// The radial cell's parameter (`None` for the channel's width and length).
    pub fn param(self) -> Option<Param> {
        match self {
            ParamArg::Gap => Some(Param::Gap),
            ParamArg::Modulus => Some(Param::Modulus),
            ParamArg::Viscosity => Some(Param::Viscosity),
            ParamArg::Depth => Some(Param::Depth),
            ParamArg::Radius => Some(Param::Radius),
            ParamArg::ChannelWidth | ParamArg::ChannelLength => None,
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
            ParamArg::Gap => Some(C::Gap),
            ParamArg::Modulus => Some(C::Modulus),
            ParamArg::Viscosity => Some(C::Viscosity),
            ParamArg::Depth => Some(C::Depth),
            ParamArg::ChannelWidth => Some(C::Width),
            ParamArg::ChannelLength => Some(C::Length),
            ParamArg::Radius => None,
        }
    }
}

impl DesignArgs {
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
        let text = query::InputText {
            fields: Param::ALL.map(|p| self.text(p)),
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

pub(crate) fn f(kind: Kind, v: f64, sys: UnitSystem) -> String {
    units::format(kind, v, sys)
}

/// `value ± error` with the error's unit matching the value's.
pub(crate) fn with_error(kind: Kind, v: f64, e: f64, sys: UnitSystem) -> String {
    let (x, unit) = units::display(kind, v, sys);
    let scale = if v != 0.0 { x / v } else { 1.0 };
    format!(
        "{} ± {} {unit}",
        units::significant(x, 6),
        units::sci(e * scale, 2)
    )
}

/// The sampled tolerance analysis as text.
fn sampled_text(s: &mut String, z: &softfuse_design::report::SampledReport, sys: UnitSystem) {
    let q = |v: f64| f(Kind::Flux, v, sys);
    let _ = writeln!(
        s,
        "tolerances sampled ({} designs, seed {}, quasi-random):",
        z.samples, z.seed
    );
    let _ = writeln!(
        s,
        "  Q_c mean {}, standard deviation {} ({:.2} %)",
        q(z.critical_flux_mean.value),
        q(z.critical_flux_std_dev.value),
        100.0 * z.critical_flux_std_dev.value / z.critical_flux_mean.value
    );
    let pct: Vec<String> = z
        .percentiles
        .iter()
        .map(|p| format!("P{} {}", p.percent, q(p.critical_flux.value)))
        .collect();
    let _ = writeln!(s, "  {}", pct.join(", "));
    let _ = writeln!(
        s,
        "  sampled range {} (inside the worst case: {})",
        units::format_range(
            Kind::Flux,
            z.critical_flux_min.value,
            z.critical_flux_max.value,
            sys
        ),
        if z.outside_band == 0 {
            "yes".to_string()
        } else {
            format!("no, {} outside", z.outside_band)
        }
    );
    if let (Some(p), Some((lo, hi))) = (z.choke_probability, z.choke_probability_range) {
        let _ = writeln!(
            s,
            "  chokes at the operating flux: {:.3} % of devices ({:.3} to {:.3} % over the C(A) band)",
            100.0 * p,
            100.0 * lo,
            100.0 * hi
        );
    }
    let shares: Vec<String> = z
        .sensitivity_indices
        .iter()
        .map(|i| format!("{} {:.3}", i.input, i.first_order))
        .collect();
    let _ = writeln!(
        s,
        "  share of the variance (first-order indices): {}",
        shares.join(", ")
    );
}

/// The human-readable report.
pub fn text(r: &DesignReport, sys: UnitSystem, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{title}");
    for (p, i) in r.inputs.by_param() {
        let origin = match i.source {
            query::Source::Given => String::new(),
            query::Source::Preset => format!("  (preset {})", r.inputs.preset.unwrap_or("?")),
            query::Source::Material => format!(
                "  ({})",
                i.fluid.as_deref().or(i.material).unwrap_or("material")
            ),
            query::Source::Solved => "  <- solved for".to_string(),
        };
        let _ = writeln!(
            s,
            "  {:<10} {:<3} = {}{origin}",
            p.name(),
            p.symbol(),
            f(p.kind(), i.value, sys)
        );
    }
    if let Some(z) = &r.solved_for {
        let _ = writeln!(
            s,
            "solved {} for Q_c = {} ({})",
            z.parameter.name(),
            f(Kind::Flux, z.target_flux.value, sys),
            z.method
        );
        for alt in &z.alternatives {
            let _ = writeln!(
                s,
                "  another solution: {} = {} (Q_c is not monotone in it)",
                z.parameter.name(),
                f(z.parameter.kind(), *alt, sys)
            );
        }
    }
    let c = &r.critical_constant;
    let _ = writeln!(
        s,
        "aspect ratio       A = R_o/d = {}",
        units::significant(r.aspect_ratio, 5)
    );
    let _ = writeln!(
        s,
        "critical constant  C(A)      = {} ± {:.1e} (surrogate fit {:.1e} + solver table {:.1e})",
        units::significant(c.value, 6),
        c.error,
        c.fit_error,
        c.table_error
    );
    let o = &r.inlet_offset;
    if o.offset_ratio > 0.0 {
        let _ = writeln!(
            s,
            "inlet offset       e         = {} (e/R_o = {:.4}): C(A, eps)/C(A, 0) = {:.5} ± {:.1e} from the off-centre table, included in C(A) above and in the sensitivities (e held in length: e/R_o falls as R_o grows)",
            f(Kind::Length, o.offset.value, sys),
            o.offset_ratio,
            o.factor,
            o.factor_error
        );
    }
    let _ = writeln!(
        s,
        "flux scale         Q_c*      = {}",
        f(Kind::Flux, r.flux_scale.value, sys)
    );
    let _ = writeln!(
        s,
        "cutoff flux        Q_c       = {}",
        with_error(
            Kind::Flux,
            r.critical_flux.value,
            r.critical_flux_error.value,
            sys
        )
    );
    let z = &r.sensitivities;
    let _ = writeln!(
        s,
        "sensitivity dln Q_c/dln x: gap {:+.2}, modulus {:+.2}, viscosity {:+.2}, depth {:+.3}, radius {:+.3} (dlnC/dlnA = {:+.3})",
        z.gap, z.modulus, z.viscosity, z.depth, z.radius, r.dlnc_dlna
    );
    let _ = writeln!(
        s,
        "time unit          t* = 12 mu d^3/(G b^3) = {} s",
        units::significant(r.time_scale.value, 4)
    );
    if let Some(o) = &r.operating_point {
        let _ = writeln!(
            s,
            "operating point at Q = {}: F = {}, Q/Q_c* = {}, Q/Q_c = {}",
            f(Kind::Flux, o.flux.value, sys),
            units::significant(o.fsi_parameter, 5),
            units::significant(o.rim_flux, 5),
            units::significant(o.flux_ratio, 4)
        );
        match (&o.min_gap, &o.bulge_height) {
            (Some(g), Some(b)) => {
                let _ = writeln!(
                    s,
                    "  steady: minimum gap {} (bulge {}, ± {})",
                    f(Kind::Length, g.value, sys),
                    f(Kind::Length, b.value, sys),
                    o.min_gap_error
                        .map_or("-".into(), |e| f(Kind::Length, e.value, sys))
                );
            }
            _ => {
                let _ = writeln!(s, "  CHOKES: above the cutoff there is no steady state");
                match (&o.choke_time, &o.choke_time_error) {
                    (Some(t), Some(e)) => {
                        let _ = writeln!(
                            s,
                            "  chokes in {} (± {}; t/t* = {}, time-current surrogate)",
                            f(Kind::Time, t.value, sys),
                            f(Kind::Time, e.value, sys),
                            units::significant(o.choke_time_scaled.unwrap_or(f64::NAN), 5),
                        );
                    }
                    _ => {
                        if let Some(note) = &o.choke_time_note {
                            let _ = writeln!(s, "  {note}");
                        }
                    }
                }
            }
        }
        let _ = writeln!(
            s,
            "  inlet pressure (rigid-gap estimate, r_in = {}): {}",
            f(Kind::Length, r.inputs.inlet_radius.value, sys),
            f(Kind::Pressure, o.inlet_pressure_rigid.value, sys)
        );
    }
    if let Some(t) = &r.tolerance {
        let _ = writeln!(s, "tolerances (worst case over {} designs):", t.evaluations);
        for e in &t.tolerances {
            let k = e.parameter.kind();
            let law = match e.distribution {
                softfuse_design::tolerance::Distribution::Normal { sigma } => format!(
                    ", normal with sigma {}, truncated at 3 sigma",
                    f(k, sigma, sys)
                ),
                softfuse_design::tolerance::Distribution::Uniform => String::new(),
            };
            let _ = writeln!(
                s,
                "  {:<10} {} ({}{law})",
                e.parameter.name(),
                units::format_range(k, e.low, e.high, sys),
                e.source
            );
        }
        if let Some((stiff, soft)) = t.slab {
            let show = |m: SlabMaterial| match m {
                SlabMaterial::BulkModulus(k) => f(Kind::Pressure, k, sys),
                SlabMaterial::Poisson(nu) => format!("nu = {nu}"),
                SlabMaterial::Incompressible => "incompressible".into(),
            };
            let name = match stiff {
                SlabMaterial::Poisson(_) => "poisson",
                _ => "bulk K",
            };
            let _ = writeln!(s, "  {name:<10} {} .. {} (--tol)", show(soft), show(stiff));
        }
        let _ = writeln!(
            s,
            "  Q_c {}",
            units::format_range(
                Kind::Flux,
                t.critical_flux_min.value,
                t.critical_flux_max.value,
                sys
            )
        );
        let _ = writeln!(
            s,
            "  rated (never chokes below) {}; guaranteed choke above {}",
            f(Kind::Flux, t.rated_flux.value, sys),
            f(Kind::Flux, t.guaranteed_choke_flux.value, sys)
        );
    }
    if let Some(z) = &r.sampled {
        sampled_text(&mut s, z, sys);
    }
    if let Some(v) = &r.verification {
        let _ = writeln!(
            s,
            "verification with the full solver ({} and {} meshes, {:.2} s):",
            v.mesh, v.reference_mesh, v.seconds
        );
        let _ = writeln!(
            s,
            "  solver    C(A) = {:.7} ± {:.1e}\n  surrogate C(A) = {:.7} ± {:.1e}\n  difference     = {:+.2e} ({:+.2e} relative): {}",
            v.solver_c,
            v.solver_c_error,
            v.surrogate_c,
            v.surrogate_c_error,
            v.difference,
            v.relative_difference,
            if v.agrees {
                "agree within the error bars"
            } else {
                "DISAGREE beyond the error bars"
            }
        );
        let _ = writeln!(
            s,
            "  Q_c (solver) = {}",
            with_error(
                Kind::Flux,
                v.solver_critical_flux,
                v.solver_critical_flux_error,
                sys
            )
        );
    }
    if let Some(t) = &r.transient {
        let bar = t
            .choke_time_error
            .map_or(String::new(), |e| format!(" ± {}", f(Kind::Time, e, sys)));
        let meshes = match &t.reference_mesh {
            Some(fine) => format!("{} and {} meshes", t.mesh, fine),
            None => format!("{} mesh", t.mesh),
        };
        let _ = writeln!(
            s,
            "time run at {} Q_c = {} ({meshes}, {} steps, {:.2} s): chokes (minimum gap {:.0e} b) after {}{bar} = {} t*, t* = 12 mu d^3/(G b^3) = {} s",
            units::significant(t.flux_ratio, 4),
            f(Kind::Flux, t.flux, sys),
            t.steps,
            t.seconds,
            t.min_gap_threshold,
            f(Kind::Time, t.choke_time, sys),
            units::significant(t.choke_time_scaled, 5),
            units::significant(t.time_scale, 4)
        );
        if let (Some(sur), Some(e), Some(agrees)) = (
            t.surrogate_choke_time,
            t.surrogate_choke_time_error,
            t.agrees,
        ) {
            let _ = writeln!(
                s,
                "  surrogate: {} ± {}, difference {:+.3} % ({})",
                f(Kind::Time, sur, sys),
                f(Kind::Time, e, sys),
                100.0 * (sur / t.choke_time - 1.0),
                if agrees {
                    "agrees within the bars"
                } else {
                    "DISAGREES beyond the bars"
                }
            );
        }
    }
    if !r.warnings.is_empty() {
        let _ = writeln!(s, "warnings:");
        for w in &r.warnings {
            let _ = writeln!(s, "  ! {}", w.message);
        }
    }
    let _ = writeln!(s, "notes:");
    for n in &r.notes {
        let _ = writeln!(s, "  - {n}");
    }
    s
}

/// `softfuse profile`: the design's steady deflection at its operating flux.
pub fn profile(args: crate::args::ProfileArgs) -> Result<(), crate::Failure> {
    let surrogate = softfuse_design::surrogate::Surrogates::embedded();
    let eval = softfuse_design::evaluate(&args.design.query(None)?, surrogate)?;
    let mesh = softfuse_solver::MeshSpec::parse(args.mesh.trim())?;
    let progress = crate::progress::Progress::start("profile", args.design.json || args.csv);
    progress.say(format!(
        "steady state at the operating flux on the {} mesh",
        mesh.label()
    ));
    if eval.design.inlet_offset > 0.0 {
        let r = softfuse_design::profile::design_rim_bulge(&eval, mesh)?;
        drop(progress);
        return print_rim_bulge(&r, &eval, &args);
    }
    let p = softfuse_design::profile::design_profile(&eval, mesh)?;
    drop(progress);
    let (radius, gap) = (eval.design.radius, eval.design.gap);
    if args.csv {
        let mut s = String::from("r_over_R,w_over_b,gap_over_b,r_m,gap_m\n");
        for (r, w) in p.radius.iter().zip(&p.deflection) {
            let _ = writeln!(
                s,
                "{r:.8},{w:.8},{:.8},{:.6e},{:.6e}",
                1.0 + w,
                r * radius,
                (1.0 + w) * gap
            );
        }
        print!("{s}");
    } else if args.design.json {
        #[derive(serde::Serialize)]
        struct ProfileJson<'a> {
            profile: &'a softfuse_design::profile::Profile,
            radius_m: f64,
            gap_m: f64,
            flux_ratio: f64,
        }
        crate::report::print_json(&ProfileJson {
            profile: &p,
            radius_m: radius,
            gap_m: gap,
            flux_ratio: eval.operating.map_or(f64::NAN, |o| o.flux_ratio),
        })?;
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "steady deflection at Q/Q_c = {:.4} (A = {:.4}, {} mesh): minimum gap {:.4} b = {}",
            eval.operating.map_or(f64::NAN, |o| o.flux_ratio),
            p.aspect_ratio,
            p.mesh,
            p.min_gap,
            f(Kind::Length, p.min_gap * gap, args.design.units.system())
        );
        let _ = writeln!(s, "{:>10} {:>12} {:>10}", "r/R_o", "w/b", "gap/b");
        let every = p.radius.len().div_ceil(40).max(1);
        for (k, (r, w)) in p.radius.iter().zip(&p.deflection).enumerate() {
            if k % every == 0 || k + 1 == p.radius.len() {
                let _ = writeln!(s, "{r:>10.5} {w:>12.6} {:>10.6}", 1.0 + w);
            }
        }
        print!("{s}");
    }
    Ok(())
}

/// `softfuse profile` of a design with an inlet offset: the rim bulge by angle from the
/// inlet's side (the off-centre cell has no single radial profile).
fn print_rim_bulge(
    r: &softfuse_design::profile::RimBulge,
    eval: &softfuse_design::Evaluation,
    args: &crate::args::ProfileArgs,
) -> Result<(), crate::Failure> {
    let gap = eval.design.gap;
    let flux_ratio = eval.operating.as_ref().map_or(f64::NAN, |o| o.flux_ratio);
    let rows = r.angle_deg.iter().zip(&r.bulge).zip(&r.rim_flux_by_angle);
    if args.csv {
        let mut s =
            String::from("angle_deg,bulge_over_b,min_gap_over_b,min_gap_m,rim_flux_over_mean\n");
        for ((t, b), q) in rows {
            let _ = writeln!(
                s,
                "{t:.6},{b:.8},{:.8},{:.6e},{q:.8}",
                1.0 - b,
                (1.0 - b) * gap
            );
        }
        print!("{s}");
    } else if args.design.json {
        #[derive(serde::Serialize)]
        struct RimBulgeJson<'a> {
            rim_bulge: &'a softfuse_design::profile::RimBulge,
            gap_m: f64,
            flux_ratio: f64,
        }
        crate::report::print_json(&RimBulgeJson {
            rim_bulge: r,
            gap_m: gap,
            flux_ratio,
        })?;
    } else {
        let sys = args.design.units.system();
        let mut s = String::new();
        let _ = writeln!(
            s,
            "rim bulge at Q/Q_c = {flux_ratio:.4} (A = {:.4}, e/R_o = {:.4}, {} mesh, {} modes on {} rays): largest {:.4} b at {:.1} deg from the inlet's side, minimum gap {}",
            r.aspect_ratio,
            r.inlet_offset,
            r.mesh,
            r.modes,
            r.rays,
            r.bulge_height,
            r.bulge_angle_deg,
            f(Kind::Length, r.min_gap * gap, sys)
        );
        let _ = writeln!(
            s,
            "{:>10} {:>10} {:>10} {:>12}",
            "angle/deg", "bulge/b", "gap/b", "rim flux/mean"
        );
        for ((t, b), q) in rows {
            let _ = writeln!(s, "{t:>10.2} {b:>10.6} {:>10.6} {q:>12.6}", 1.0 - b);
        }
        print!("{s}");
    }
    Ok(())
}
