// The schemas of `data/`: one row struct per CSV file with its columns, their
// meanings, the range each value must lie in and the digits it is written with.

use super::{Column, TableRow};
use serde::{Deserialize, Serialize};

const POSITIVE: &str = "a positive finite number";
const NON_NEGATIVE: &str = "a finite number >= 0";
const FINITE: &str = "a finite number";
const OPTIONAL: &str = "a finite number or empty";
const UNIT: &str = "a number in (0, 1)";
const ASPECT: &str = "a positive number or `inf`";
pub(super) const FLAG: &str = "0 or 1";

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}
fn unit_interval(v: f64) -> bool {
    v > 0.0 && v < 1.0
}
fn aspect_ok(v: f64) -> bool {
    v > 0.0 && !v.is_nan()
}
fn optional_ok(v: Option<f64>) -> bool {
    v.is_none_or(f64::is_finite)
}

/// The first failing `(column, ok)` pair.
fn first_invalid(checks: &[(&'static str, bool)]) -> Option<&'static str> {
    checks.iter().find(|(_, ok)| !ok).map(|(c, _)| *c)
}

/// How the numbers are written: fixed or scientific with a set number of digits.
mod digits {
    use serde::{Deserialize, Deserializer, Serializer};

    /// `A`: as typed (`0.5`, `8.57`, `200`), `inf` for the 2D limit.
    pub(super) fn aspect<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_infinite() {
            s.serialize_str("inf")
        } else {
            s.collect_str(v)
        }
    }
    /// `N` digits after the point.
    pub(super) fn fixed<const N: usize, S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:.N$}"))
    }
    /// Scientific, `N` digits after the point.
    pub(super) fn sci<const N: usize, S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:.N$e}"))
    }
    /// Scientific, the shortest exact form (`1e-6`, `0e0`).
    pub(super) fn shortest_sci<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{v:e}"))
    }
    pub(super) fn optional_fixed<const N: usize, S: Serializer>(
        v: &Option<f64>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => fixed::<N, S>(v, s),
            None => s.serialize_none(),
        }
    }
    pub(super) fn optional_sci<const N: usize, S: Serializer>(
        v: &Option<f64>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => sci::<N, S>(v, s),
            None => s.serialize_none(),
        }
    }
    /// A flag as `0` or `1`.
    pub(super) fn flag<S: Serializer>(v: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*v))
    }
    pub(super) fn read_flag<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        match u8::deserialize(d)? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(serde::de::Error::custom("not 0 or 1")),
        }
    }
}

/// One row of `critical_constant.csv`: the fold at one aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalRow {
    /// Slab aspect ratio `A = R_o/d` (infinite for the 2D boundary layer).
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// Critical constant `C(A) = F_c/A` on the table (reference) mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Error estimate of `c_crit`: `|C_h - C_h/2|` (the solver's one error-bar rule).
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub c_err: f64,
    /// Critical FSI parameter `F_c`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub f_crit: f64,
    /// Bulge height at the fold `beta_c` (units of b).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub beta_crit: f64,
    /// Boundary-layer width at the fold `L_BL` (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
    /// `w(0)/F_c` at the fold (cell only).
    #[serde(serialize_with = "digits::optional_sci::<10, _>")]
    pub w0_over_f: Option<f64>,
    /// `C(A)` on the error (requested) mesh: what `softfuse fold --aspect A` prints.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_default: f64,
}

impl TableRow for CriticalRow {
    const COLUMNS: &'static [Column] = &[
        (
            "aspect",
            "slab aspect ratio A = R_o/d (inf: 2D rim boundary layer)",
        ),
        (
            "c_crit",
            "critical constant C(A) = F_c/A (Lambda_c for inf) on the table mesh",
        ),
        (
            "c_err",
            "error estimate of c_crit: |C_h - C_h/2|, the table mesh against the error mesh",
        ),
        (
            "f_crit",
            "critical FSI parameter F_c = 12 mu Q_c d/(2 pi G b^4)",
        ),
        ("beta_crit", "bulge height at the fold (units of b)"),
        (
            "l_bl",
            "boundary-layer width A - r_bulge at the fold (slab depths)",
        ),
        (
            "w0_over_f",
            "central deflection per unit F at the fold, w(0)/F_c (empty for inf)",
        ),
        (
            "c_default",
            "critical constant on the error mesh (what `softfuse fold --aspect A` prints)",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "c_err" => NON_NEGATIVE,
            "beta_crit" => UNIT,
            "w0_over_f" => OPTIONAL,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", aspect_ok(self.aspect)),
            ("c_crit", positive(self.c_crit)),
            ("c_err", non_negative(self.c_err)),
            ("f_crit", positive(self.f_crit)),
            ("beta_crit", unit_interval(self.beta_crit)),
            ("l_bl", positive(self.l_bl)),
            ("w0_over_f", optional_ok(self.w0_over_f)),
            ("c_default", positive(self.c_default)),
        ])
    }
}

/// One point of a steady branch in `branches.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchRow {
    /// `A` (infinite for the boundary layer).
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `C(A)` of the branch's own fold, on the branch's mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// FSI parameter `F` (`Lambda` for the boundary layer).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub flux: f64,
    /// Rim flux `Lambda = F/A = Q/Q_c*`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub rim_flux: f64,
    /// `Q/Q_c = Lambda/C(A)`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub flux_ratio: f64,
    /// Bulge height `beta = -min w` (units of b).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub bulge_height: f64,
    /// Narrowest gap `1 - beta` (units of b).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub min_gap: f64,
    /// Central deflection `w(0)` (units of b; cell only).
    #[serde(serialize_with = "digits::optional_fixed::<10, _>")]
    pub w0: Option<f64>,
    /// Boundary-layer width `A - r_bulge` (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
    /// On the stable (lower) branch, up to and including the fold.
    #[serde(
        serialize_with = "digits::flag",
        deserialize_with = "digits::read_flag"
    )]
    pub stable: bool,
}

impl TableRow for BranchRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A (inf: boundary layer)"),
        ("c_crit", "C(A) of this branch's fold on the same mesh"),
        ("flux", "FSI parameter F (Lambda for inf)"),
        ("rim_flux", "Lambda = F/A = Q/Q_c*"),
        ("flux_ratio", "Lambda/C(A) = Q/Q_c"),
        ("bulge_height", "beta = -min w (units of b)"),
        ("min_gap", "1 - beta (units of b)"),
        ("w0", "central deflection w(0) (units of b; empty for inf)"),
        ("l_bl", "A - r_bulge (slab depths)"),
        (
            "stable",
            "1 up to and including the fold (the lower, stable branch; the fold row has flux_ratio 1), 0 beyond it",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "bulge_height" | "min_gap" => UNIT,
            "w0" => OPTIONAL,
            "stable" => FLAG,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", aspect_ok(self.aspect)),
            ("c_crit", positive(self.c_crit)),
            ("flux", positive(self.flux)),
            ("rim_flux", positive(self.rim_flux)),
            ("flux_ratio", positive(self.flux_ratio)),
            ("bulge_height", unit_interval(self.bulge_height)),
            ("min_gap", unit_interval(self.min_gap)),
            ("w0", optional_ok(self.w0)),
            ("l_bl", positive(self.l_bl)),
        ])
    }
}

/// One row of `compressibility.csv`: the shift of the fold at one `(A, kappa)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShiftRow {
    /// `A = R_o/d`.
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// Slab compressibility `kappa = G/K`.
    #[serde(serialize_with = "digits::shortest_sci")]
    pub kappa: f64,
    /// `delta = C(A, kappa)/C(A, 0) - 1`, both on the table mesh.
    #[serde(serialize_with = "digits::sci::<9, _>")]
    pub delta: f64,
    /// `|delta(table mesh) - delta(error mesh)|`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub delta_err: f64,
    /// `C(A, kappa)` on the table mesh.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Bulge height at the fold (units of b).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub beta_crit: f64,
    /// `A - r_bulge` at the fold (slab depths).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub l_bl: f64,
}

impl TableRow for ShiftRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d"),
        ("kappa", "G/K"),
        ("delta", "C(A, kappa)/C(A, 0) - 1, both on the table mesh"),
        ("delta_err", "|delta(table mesh) - delta(error mesh)|"),
        ("c_crit", "C(A, kappa) on the table mesh"),
        ("beta_crit", "bulge height at the fold (units of b)"),
        ("l_bl", "A - r_bulge at the fold (slab depths)"),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => POSITIVE,
            "kappa" | "delta_err" => NON_NEGATIVE,
            "delta" => FINITE,
            "beta_crit" => UNIT,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa", non_negative(self.kappa)),
            ("delta", self.delta.is_finite()),
            ("delta_err", non_negative(self.delta_err)),
            ("c_crit", positive(self.c_crit)),
            ("beta_crit", unit_interval(self.beta_crit)),
            ("l_bl", positive(self.l_bl)),
        ])
    }
}

/// One row of `critical_compressibility.csv`: where the fold disappears at one A.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CuspRow {
    /// `A = R_o/d`.
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `kappa*(A)`: the compressibility at which the fold disappears in a cusp.
    #[serde(serialize_with = "digits::sci::<7, _>")]
    pub kappa_star: f64,
    /// `|kappa*(table mesh) - kappa*(error mesh)|`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub kappa_star_err: f64,
    /// Bulge height at the cusp (units of b).
    #[serde(serialize_with = "digits::fixed::<6, _>")]
    pub beta_cusp: f64,
    /// Rim flux `F/A` at the cusp.
    #[serde(serialize_with = "digits::fixed::<7, _>")]
    pub lambda_cusp: f64,
}

impl TableRow for CuspRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d"),
        (
            "kappa_star",
            "compressibility at which the fold (cutoff) disappears in a cusp",
        ),
        (
            "kappa_star_err",
            "|kappa*(table mesh) - kappa*(error mesh)|",
        ),
        ("beta_cusp", "bulge height at the cusp (units of b)"),
        ("lambda_cusp", "rim flux F/A at the cusp"),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "kappa_star_err" => NON_NEGATIVE,
            "beta_cusp" => UNIT,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            ("kappa_star", positive(self.kappa_star)),
            ("kappa_star_err", non_negative(self.kappa_star_err)),
            ("beta_cusp", unit_interval(self.beta_cusp)),
            ("lambda_cusp", positive(self.lambda_cusp)),
        ])
    }
}

/// One row of `choke_time.csv`: the time to choke at one `(A, Q/Q_c)`, with its error
/// bar by the rule of `softfuse_solver::transient::ChokeTimeWithError`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChokeRow {
    /// `A = R_o/d` (`inf`: the 2D rim boundary layer).
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `Q/Q_c`.
    #[serde(serialize_with = "digits::shortest_sci")]
    pub flux_ratio: f64,
    /// `C(A) = F_c/A` on the table mesh: the cutoff the overload is relative to.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Time to choke (units of t*) to a minimum gap of 1e-3 b.
    #[serde(serialize_with = "digits::sci::<8, _>")]
    pub t_choke: f64,
    /// Its error bar: `t_err_time + t_err_mesh + t_err_threshold`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub t_err: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub t_err_time: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub t_err_mesh: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub t_err_threshold: f64,
    /// The table mesh's time to a minimum gap of 1e-2 b, and extrapolated to zero gap
    /// (with the same time-step correction as `t_choke`).
    #[serde(serialize_with = "digits::sci::<8, _>")]
    pub t_gap_1e2: f64,
    #[serde(serialize_with = "digits::sci::<8, _>")]
    pub t_gap_0: f64,
}

impl TableRow for ChokeRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d (inf: the 2D rim boundary layer)"),
        ("flux_ratio", "Q/Q_c (each mesh at its own fold)"),
        (
            "c_crit",
            "C(A) = F_c/A on the table mesh (the cutoff the overload is relative to)",
        ),
        (
            "t_choke",
            "time to choke (units of t*) to a minimum gap of 1e-3 b: the table mesh's run at tolerance 1e-5, corrected by the Richardson extrapolation in the tolerance on the error mesh",
        ),
        (
            "t_err",
            "error bar: t_err_time + t_err_mesh + t_err_threshold",
        ),
        (
            "t_err_time",
            "time-step error: the Richardson error over tolerances 1e-4, 1e-5, 1e-6 plus a tenth of the correction",
        ),
        (
            "t_err_mesh",
            "|t(table mesh) - t(error mesh)| at tolerance 1e-5",
        ),
        (
            "t_err_threshold",
            "|t(zero gap) - t(1e-3 b)| on the table mesh",
        ),
        (
            "t_gap_1e2",
            "time to a minimum gap of 1e-2 b (table mesh, same time-step correction as t_choke)",
        ),
        (
            "t_gap_0",
            "time extrapolated to zero gap (table mesh, same time-step correction as t_choke)",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "t_err" | "t_err_time" | "t_err_mesh" | "t_err_threshold" => NON_NEGATIVE,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", aspect_ok(self.aspect)),
            (
                "flux_ratio",
                positive(self.flux_ratio) && self.flux_ratio > 1.0,
            ),
            ("c_crit", positive(self.c_crit)),
            ("t_choke", positive(self.t_choke)),
            ("t_err", non_negative(self.t_err)),
            ("t_err_time", non_negative(self.t_err_time)),
            ("t_err_mesh", non_negative(self.t_err_mesh)),
            ("t_err_threshold", non_negative(self.t_err_threshold)),
            ("t_gap_1e2", positive(self.t_gap_1e2)),
            ("t_gap_0", positive(self.t_gap_0)),
        ])
    }
}

/// One row of `offcentre.csv`: the cutoff of the cell with its inlet at `e = eps R_o` from
/// the centre, by the rule of `softfuse_table::offcentre`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OffCentreRow {
    /// `A = R_o/d`.
    #[serde(serialize_with = "digits::aspect")]
    pub aspect: f64,
    /// `eps = e/R_o`.
    #[serde(serialize_with = "digits::fixed::<4, _>")]
    pub inlet_offset: f64,
    /// `C(A, eps) = C(A, 0) ratio`.
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_crit: f64,
    /// Its error bar: `ratio c_centred_err + c_centred ratio_err`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub c_err: f64,
    /// `C(A, eps)/C(A, 0)` on the ratio mesh (both folds on the same mesh: the error mesh,
    /// or the next finer one at small A, `meshes_by_aspect` in the metadata).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub ratio: f64,
    /// Its error bar: `ratio_err_mesh + ratio_err_angle`.
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub ratio_err: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub ratio_err_mesh: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub ratio_err_angle: f64,
    /// `C(A, 0)` on the table mesh, and its error bar (`|C_h/2 - C_h|`).
    #[serde(serialize_with = "digits::fixed::<10, _>")]
    pub c_centred: f64,
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub c_centred_err: f64,
    /// The largest bulge at the fold (units of b) and the angle of its ray (rad; 0: the
    /// inlet's side).
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub beta_crit: f64,
    #[serde(serialize_with = "digits::fixed::<4, _>")]
    pub bulge_angle: f64,
    /// The rim flux per radian over `F` at the fold on the inlet's side (`theta = 0`) and
    /// opposite (`theta = pi`); the rigid gap's are `(1 + eps)/(1 - eps)` and its inverse.
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub rim_flux_inlet: f64,
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub rim_flux_opposite: f64,
}

impl TableRow for OffCentreRow {
    const COLUMNS: &'static [Column] = &[
        ("aspect", "A = R_o/d"),
        (
            "inlet_offset",
            "eps = e/R_o, the inlet's distance from the centre over the radius",
        ),
        ("c_crit", "C(A, eps) = c_centred ratio"),
        (
            "c_err",
            "error bar: ratio c_centred_err + c_centred ratio_err",
        ),
        (
            "ratio",
            "C(A, eps)/C(A, 0), both folds on the ratio mesh (meshes_by_aspect) with 8 cosine modes on 17 rays",
        ),
        ("ratio_err", "error bar: ratio_err_mesh + ratio_err_angle"),
        (
            "ratio_err_mesh",
            "|ratio(next coarser mesh) - ratio(ratio mesh)| (a bound for any order >= 1)",
        ),
        (
            "ratio_err_angle",
            "|ratio(16 modes, 33 rays) - ratio(8, 17)| on the ratio mesh at the largest offset of the band (eps <= 0.2 or <= 0.5) the row lies in",
        ),
        ("c_centred", "C(A, 0) on the mesh above the ratio's"),
        (
            "c_centred_err",
            "|C(A, 0) on that mesh - on the ratio mesh|",
        ),
        (
            "beta_crit",
            "largest bulge at the fold (units of b), error mesh",
        ),
        (
            "bulge_angle",
            "angle (rad) of the ray where the bulge is largest (0: the inlet's side)",
        ),
        (
            "rim_flux_inlet",
            "rim flux per radian over F at the fold at theta = 0 (rigid gap: (1 + eps)/(1 - eps))",
        ),
        (
            "rim_flux_opposite",
            "rim flux per radian over F at the fold at theta = pi (rigid gap: (1 - eps)/(1 + eps))",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "aspect" => ASPECT,
            "inlet_offset" => "a number in [0, 0.9)",
            "c_err" | "ratio_err" | "ratio_err_mesh" | "ratio_err_angle" | "c_centred_err"
            | "bulge_angle" => NON_NEGATIVE,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("aspect", positive(self.aspect)),
            (
                "inlet_offset",
                non_negative(self.inlet_offset) && self.inlet_offset < 0.9,
            ),
            ("c_crit", positive(self.c_crit)),
            ("c_err", non_negative(self.c_err)),
            ("ratio", positive(self.ratio)),
            ("ratio_err", non_negative(self.ratio_err)),
            ("ratio_err_mesh", non_negative(self.ratio_err_mesh)),
            ("ratio_err_angle", non_negative(self.ratio_err_angle)),
            ("c_centred", positive(self.c_centred)),
            ("c_centred_err", non_negative(self.c_centred_err)),
            ("beta_crit", positive(self.beta_crit)),
            ("bulge_angle", non_negative(self.bulge_angle)),
            ("rim_flux_inlet", positive(self.rim_flux_inlet)),
            ("rim_flux_opposite", positive(self.rim_flux_opposite)),
        ])
    }
}

/// One row of `channel_constant.csv`: the channel fuse at one `(L/d, W/d)` and side-wall
/// kind, by the rule of `softfuse_table::channel` (the table mesh and the next coarser
/// one).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelRow {
    /// `L/d`.
    #[serde(serialize_with = "digits::fixed::<3, _>")]
    pub channel_length: f64,
    /// `W/d`.
    #[serde(serialize_with = "digits::fixed::<3, _>")]
    pub channel_width: f64,
    /// 1 for bonded side walls, 0 for frictionless ones.
    #[serde(
        serialize_with = "digits::flag",
        deserialize_with = "digits::read_flag"
    )]
    pub bonded: bool,
    /// 1 when the branch folds on both meshes.
    #[serde(
        serialize_with = "digits::flag",
        deserialize_with = "digits::read_flag"
    )]
    pub folds: bool,
    /// `C_ch = Lambda_c` on the table mesh where it folds; where it does not, the
    /// largest flux the branch reached (a lower bound of any cutoff).
    #[serde(serialize_with = "digits::fixed::<8, _>")]
    pub c_crit: f64,
    /// Its error bar `|C_h - C_2h|` (the same for the flux reached).
    #[serde(serialize_with = "digits::sci::<3, _>")]
    pub c_err: f64,
    /// The bulge height (units of b) at the fold, or where the branch stopped.
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub beta: f64,
    /// Where the gap is smallest then: from the outlet wall and from the side wall
    /// (slab depths).
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub bulge_from_outlet: f64,
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub bulge_from_wall: f64,
    /// The width-averaged inlet pressure then (units of `G b/d`).
    #[serde(serialize_with = "digits::fixed::<5, _>")]
    pub inlet_pressure: f64,
}

impl TableRow for ChannelRow {
    const COLUMNS: &'static [Column] = &[
        ("channel_length", "L/d, the slab's length along the flow"),
        ("channel_width", "W/d, the channel's width"),
        (
            "bonded",
            "1: side walls bonded to the slab; 0: frictionless",
        ),
        ("folds", "1: the steady branch folds on both meshes"),
        (
            "c_crit",
            "C_ch = Lambda_c of Q_c = C_ch G b^4 W/(12 mu d^2) on the table mesh where the branch folds; else the largest flux reached (a lower bound of any cutoff)",
        ),
        (
            "c_err",
            "|C_h - C_2h|: the table mesh against the next coarser one",
        ),
        (
            "beta",
            "bulge height (units of b) at the fold, or where the branch stopped",
        ),
        (
            "bulge_from_outlet",
            "L - x of the smallest gap (slab depths)",
        ),
        (
            "bulge_from_wall",
            "W/2 - |y| of the smallest gap (slab depths)",
        ),
        (
            "inlet_pressure",
            "width-averaged inlet pressure (units of G b/d) there",
        ),
    ];
    fn accepted(column: &str) -> &'static str {
        match column {
            "bonded" | "folds" => FLAG,
            "c_err" | "bulge_from_outlet" | "bulge_from_wall" => NON_NEGATIVE,
            _ => POSITIVE,
        }
    }
    fn invalid_column(&self) -> Option<&'static str> {
        first_invalid(&[
            ("channel_length", positive(self.channel_length)),
            ("channel_width", positive(self.channel_width)),
            ("c_crit", positive(self.c_crit)),
            ("c_err", non_negative(self.c_err)),
            ("beta", positive(self.beta)),
            ("bulge_from_outlet", non_negative(self.bulge_from_outlet)),
            ("bulge_from_wall", non_negative(self.bulge_from_wall)),
            ("inlet_pressure", positive(self.inlet_pressure)),
        ])
    }
}

#[path = "trip_rows.rs"]
mod trip;
pub use trip::{LawRow, ResetRow, TRIP_PORTS, TripRow};
