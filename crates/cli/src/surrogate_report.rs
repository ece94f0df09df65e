//! `softfuse surrogate`: the fitted models, their coefficients, cross-validated errors
//! and the table rows with residuals. Presentation only.

use serde::{Deserialize, Serialize};
use softfuse_solver::AspectRatio;
use softfuse_surrogate::{BranchQuality, SeriesQuality, Surrogates};
use std::fmt::Write as _;

fn aspect_text(a: f64) -> String {
    AspectRatio::from_value(a).to_string()
}

/// What the report quotes of `critical_constant.meta.json` (the provenance the table
/// pipeline writes, `softfuse_data::table::Provenance`).
#[derive(Debug, Default, Deserialize, Serialize)]
struct TableProvenance {
    solver_version: Option<String>,
    git_commit: Option<String>,
    mesh: Option<String>,
    date_utc: Option<String>,
}

fn meta() -> TableProvenance {
    // The file is embedded at build time and checked by the surrogate's tests; a bad one
    // shows as unknown fields here rather than failing the report.
    serde_json::from_str(softfuse_surrogate::data::files::CRITICAL_CONSTANT_META)
        .unwrap_or_default()
}

/// One table row against the fit.
#[derive(Debug, Serialize)]
struct RowJson {
    aspect: AspectRatio,
    c_crit: f64,
    c_err: f64,
    c_surrogate: f64,
    residual_relative: f64,
    loo_relative: f64,
}

#[derive(Debug, Serialize)]
struct DeepSlabJson {
    c_times_a_squared: f64,
    error: f64,
    used_below: f64,
}

#[derive(Debug, Serialize)]
struct TableJson {
    file: &'static str,
    rows: usize,
    #[serde(flatten)]
    provenance: TableProvenance,
}

/// `softfuse surrogate --json`.
#[derive(Debug, Serialize)]
pub struct SurrogateJson<'a> {
    model: &'static str,
    fitted_with: &'static str,
    valid_aspect_min: f64,
    tabulated_aspect_min: f64,
    deep_slab_limit: DeepSlabJson,
    valid_aspect_max: AspectRatio,
    table: TableJson,
    c_crit: &'a SeriesQuality,
    beta_crit: &'a SeriesQuality,
    l_bl: &'a SeriesQuality,
    operating_point: &'a BranchQuality,
    /// The time-current surrogate (`data/choke_time.csv`).
    time_to_choke: &'static softfuse_surrogate::choke::ChokeQuality,
    /// The off-centre ratio C(A, eps)/C(A, 0) (`data/offcentre.csv`).
    offcentre: &'static softfuse_surrogate::offcentre::OffCentreQuality,
    rows: Vec<RowJson>,
}

pub fn json(all: &Surrogates) -> anyhow::Result<SurrogateJson<'static>> {
    let s = all.critical;
    let loo = s.critical_leave_one_out()?;
    let rows = s
        .rows()
        .iter()
        .zip(s.residuals())
        .zip(&loo)
        .map(|((r, (_, _, fitted, res)), l)| RowJson {
            aspect: AspectRatio::from_value(r.aspect),
            c_crit: r.c_crit,
            c_err: r.c_err,
            c_surrogate: fitted,
            residual_relative: res,
            loo_relative: *l,
        })
        .collect();
    Ok(SurrogateJson {
        model: "ln y = sum_k c_k T_k(x), x = 2 (t - t_min)/(t_max - t_min) - 1, t = 1/(A + shift)",
        fitted_with: "linfa-linear ordinary least squares; shift and degree chosen by leave-one-out",
        valid_aspect_min: 0.0,
        tabulated_aspect_min: s.min_aspect(),
        deep_slab_limit: DeepSlabJson {
            c_times_a_squared: s.deep_slab_constant().value,
            error: s.deep_slab_constant().error,
            used_below: s.min_aspect(),
        },
        valid_aspect_max: AspectRatio::TwoDimensional,
        table: TableJson {
            file: "data/critical_constant.csv",
            rows: s.rows().len(),
            provenance: meta(),
        },
        c_crit: s.critical_quality(),
        beta_crit: s.bulge_quality(),
        l_bl: s.layer_quality(),
        operating_point: s.branch_quality(),
        time_to_choke: all.choke.quality(),
        offcentre: all.offcentre.quality(),
        rows,
    })
}

fn quality_line(q: &SeriesQuality) -> String {
    format!(
        "  {:<9} shift k = {}, degree {:>2}: leave-one-out max {:.2e} (rms {:.2e}), residual max {:.2e}\n",
        q.quantity,
        q.shift,
        q.degree,
        q.loo_max_relative,
        q.loo_rms_relative,
        q.residual_max_relative
    )
}

pub fn text(all: &Surrogates) -> anyhow::Result<String> {
    let s = all.critical;
    let loo = s.critical_leave_one_out()?;
    let m = meta();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "surrogates fitted to data/critical_constant.csv ({} rows; solver {}, {} mesh, generated {})",
        s.rows().len(),
        m.solver_version.as_deref().unwrap_or("?"),
        m.mesh.as_deref().unwrap_or("?"),
        m.date_utc.as_deref().unwrap_or("?"),
    );
    let _ = writeln!(
        out,
        "model: ln y = sum_k c_k T_k(x), x = 2 (t - t_min)/(t_max - t_min) - 1, t = 1/(A + k)"
    );
    let _ = writeln!(
        out,
        "       (linfa least squares; k and the degree chosen by leave-one-out; errors relative)"
    );
    let k = s.deep_slab_constant();
    let _ = writeln!(
        out,
        "valid for every A > 0: tabulated for A in [{}, inf]; below, the deep-slab limit C = {:.6}/A^2 (± {:.1e})",
        s.min_aspect(),
        k.value,
        k.error
    );
    out.push_str(&quality_line(s.critical_quality()));
    out.push_str(&quality_line(s.bulge_quality()));
    out.push_str(&quality_line(s.layer_quality()));
    let b = s.branch_quality();
    let _ = writeln!(
        out,
        "  operating point beta/beta_c(u = sqrt(1 - Q/Q_c), t): degrees {} x {}, {} points on {} branches;\n    leave-one-branch-out max {:.2e} (interior branches; {:.2e} with the end ones), residual max {:.2e}",
        b.degree_u,
        b.degree_t,
        b.points,
        b.branches,
        b.leave_one_branch_out_max_interior,
        b.leave_one_branch_out_max_all,
        b.residual_max
    );
    let c = all.choke;
    let (q, (a0, a1), (r0, r1)) = (c.quality(), c.aspect_range(), c.ratio_range());
    let _ = writeln!(
        out,
        "  t_choke   ln(t sqrt(Q/Q_c - 1) C^1.5): degree {} in (Q/Q_c - 1)^(1/4) at each of the A in [{a0}, {a1}], cubic in ln A, Q/Q_c in [{r0}, {r1}] ({} points);\n    leave-one-A-out max {:.2e}, leave-one-overload-out max {:.2e} (interior), residual max {:.2e}, table error max {:.2e}",
        q.degree,
        q.points,
        q.loo_aspect_max_interior,
        q.loo_ratio_max_interior,
        q.residual_max,
        q.table_error_max_relative
    );
    {
        let o = all.offcentre;
        let (q, (a0, a1, e1)) = (o.quality(), o.range());
        let _ = writeln!(
            out,
            "  C(A, eps)/C(A, 0)   monotone cubic in eps^2 at each of {} A in [{a0}, {a1}], the same in ln A, eps in [0, {e1}] ({} rows);\n    leave-one-A-out max {:.2e}, leave-one-offset-out max {:.2e} (interior), table error max {:.2e}",
            q.aspects, q.rows, q.loo_aspect_max, q.loo_offset_max, q.table_error_max
        );
    }
    let q = s.critical_quality();
    let _ = writeln!(out, "C(A) coefficients (k = {}):", q.shift);
    for (k, c) in q.coefficients.iter().enumerate() {
        let _ = writeln!(out, "  c_{k:<2} = {c:+.15e}");
    }
    let _ = writeln!(
        out,
        "{:>7} {:>14} {:>9} {:>14} {:>10} {:>10}",
        "A", "C table", "c_err", "C surrogate", "residual", "LOO"
    );
    for ((r, (_, _, fitted, res)), l) in s.rows().iter().zip(s.residuals()).zip(&loo) {
        let _ = writeln!(
            out,
            "{:>7} {:>14.9} {:>9.1e} {:>14.9} {:>10.2e} {:>10.2e}",
            aspect_text(r.aspect),
            r.c_crit,
            r.c_err,
            fitted,
            res,
            l
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_table_metadata_names_its_provenance() {
        let m: super::TableProvenance =
            serde_json::from_str(softfuse_surrogate::data::files::CRITICAL_CONSTANT_META).unwrap();
        assert!(m.solver_version.is_some() && m.mesh.is_some() && m.date_utc.is_some());
        assert!(m.git_commit.is_some_and(|c| c.len() >= 40), "no commit");
    }
}
