//! Formatting of solver results for the terminal: text tables, CSV and JSON.
//!
//! Owns presentation only. Every JSON document is a typed `Serialize` struct; the keys of
//! `fold` are the column names of the critical-constant table (`aspect, f_crit, c_crit,
//! c_err, beta_crit, l_bl, w0`), and `A` is written the one way `AspectRatio` serialises
//! (a number, or the string "inf" for the boundary layer).

use serde::Serialize;
use softfuse_app::fold::FoldReport;
use softfuse_solver::Geometry;
use softfuse_solver::convergence::{FoldStudy, Richardson};
use softfuse_solver::steady::{BranchPoint, FoldResult, MeshSummary};
use std::fmt::Write as _;
use std::io::Write as _;

/// Writes one JSON document and a newline to stdout.
pub fn print_json<T: Serialize + ?Sized>(value: &T) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value)?;
    writeln!(out)
}

fn geometry_label(g: Geometry) -> String {
    match g {
        Geometry::Axisymmetric { aspect_ratio } => {
            format!("A = {aspect_ratio} (axisymmetric cell)")
        }
        Geometry::BoundaryLayer { far_field_length } => {
            format!("A = inf (2D rim boundary layer, far field at L = {far_field_length})")
        }
    }
}

fn mesh_label(m: &MeshSummary) -> String {
    format!(
        "{} ({} x {} elements, {} unknowns, {} surface nodes)",
        m.label, m.elements_s, m.elements_z, m.unknowns, m.surface_nodes
    )
}

/// The radial fold as text.
pub fn fold_text(report: &FoldReport, timing: bool) -> String {
    let f = &report.fold;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "fold of the steady branch, {}",
        geometry_label(f.geometry)
    );
    let _ = writeln!(s, "mesh {}", mesh_label(&f.mesh));
    if let Some((_, other, _)) = report.pair() {
        let _ = writeln!(s, "error mesh {}", mesh_label(&other.mesh));
    }
    if f.compressibility > 0.0 {
        let _ = writeln!(
            s,
            "slab compressibility kappa = G/K = {:.3e} (Poisson ratio {:.6})",
            f.compressibility,
            softfuse_solver::Slab {
                compressibility: f.compressibility
            }
            .poisson()
        );
    }
    let symbol = if f.geometry.is_axisymmetric() {
        "C = F_c/A"
    } else {
        "Lambda_c "
    };
    match report.pair() {
        Some((bar, _, _)) => {
            let _ = writeln!(
                s,
                "  critical constant   {symbol} = {:.7} ± {:.1e}",
                f.c_crit, bar
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  critical constant   {symbol} = {:.7} (no error estimate)",
                f.c_crit
            );
        }
    }
    if f.geometry.is_axisymmetric() {
        let _ = writeln!(s, "  critical FSI param  F_c       = {:.7}", f.f_crit);
    }
    let _ = writeln!(
        s,
        "  bulge height        beta      = {:.5} b (minimum gap {:.5} b)",
        f.beta_crit,
        1.0 - f.beta_crit
    );
    let _ = writeln!(s, "  boundary layer      L_BL      = {:.5} d", f.l_bl);
    if let Some(w0) = f.w0 {
        let _ = writeln!(
            s,
            "  central deflection  w(0)      = {:.5} b (w(0)/F = {:.6})",
            w0,
            w0 / f.f_crit
        );
    }
    if let Some((_, other, e)) = report.pair() {
        let _ = writeln!(
            s,
            "  error estimate: {}; the {} mesh gives C = {:.9}",
            e.method, other.mesh.label, other.c_crit
        );
    }
    if timing {
        let t = &f.timing;
        let _ = writeln!(
            s,
            "timing: mesh {:.1} ms, factorisation {:.1} ms, compliance {:.1} ms, continuation {:.1} ms ({} branch points), total {:.1} ms",
            1e3 * t.mesh,
            1e3 * t.factorisation,
            1e3 * t.compliance,
            1e3 * t.continuation,
            f.branch_points,
            1e3 * t.total()
        );
        if let Some((_, other, _)) = report.pair() {
            let _ = writeln!(
                s,
                "        error estimate (fold on the {} mesh) {:.1} ms",
                other.mesh.label,
                1e3 * other.timing.total()
            );
        }
    }
    s
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "".into(), |x| format!("{x:.10}"))
}

pub fn branch_csv(points: &[BranchPoint]) -> String {
    let mut s = String::from("F,Lambda,beta,w0,L_BL,min_gap\n");
    for p in points {
        let _ = writeln!(
            s,
            "{:.10},{:.10},{:.10},{},{:.10},{:.10}",
            p.flux,
            p.rim_flux,
            p.bulge_height,
            opt(p.central_deflection),
            p.boundary_layer_width,
            p.min_gap
        );
    }
    s
}

pub fn branch_text(
    g: Geometry,
    mesh: &MeshSummary,
    points: &[BranchPoint],
    fold: Option<&FoldResult>,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "steady branch, {}", geometry_label(g));
    let _ = writeln!(s, "mesh {}", mesh_label(mesh));
    let _ = writeln!(
        s,
        "{:>12} {:>12} {:>9} {:>10} {:>9} {:>9}",
        "F", "Lambda", "beta", "w(0)", "L_BL", "min gap"
    );
    let mut fold_printed = false;
    for p in points {
        if let Some(f) = fold
            && !fold_printed
            && p.bulge_height > f.beta_crit
        {
            let _ = writeln!(
                s,
                "{:>12.6} {:>12.7} {:>9.5} {:>10} {:>9.5} {:>9.5}  <- fold",
                f.f_crit,
                f.c_crit,
                f.beta_crit,
                f.w0.map_or("-".into(), |w| format!("{w:.5}")),
                f.l_bl,
                1.0 - f.beta_crit
            );
            fold_printed = true;
        }
        let _ = writeln!(
            s,
            "{:>12.6} {:>12.7} {:>9.5} {:>10} {:>9.5} {:>9.5}",
            p.flux,
            p.rim_flux,
            p.bulge_height,
            p.central_deflection
                .map_or("-".into(), |w| format!("{w:.5}")),
            p.boundary_layer_width,
            p.min_gap
        );
    }
    if fold.is_none() {
        let _ = writeln!(
            s,
            "(the branch did not reach its fold before the requested bulge height)"
        );
    }
    s
}

fn richardson_line(name: &str, r: &Richardson, default_level: Option<usize>) -> String {
    let order = r
        .observed_order
        .map_or("not asymptotic".into(), |p| format!("{p:.2}"));
    let default = default_level
        .and_then(|k| r.values.get(k).map(|v| (v, r.level_errors[k])))
        .map_or(String::new(), |(v, e)| {
            format!(
                "; default mesh {v:.9} ± {e:.1e} ({:.1e} relative)",
                e / v.abs()
            )
        });
    format!(
        "  {name:<10} observed order {order:<14} extrapolated {:.10} ± {:.1e}{default}\n",
        r.extrapolated, r.extrapolation_error
    )
}

pub fn convergence_text(study: &FoldStudy) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "convergence of the fold, {}",
        geometry_label(study.geometry)
    );
    let _ = writeln!(
        s,
        "{:>8} {:>9} {:>9} {:>15} {:>11} {:>10} {:>10} {:>9}",
        "mesh", "spacing", "unknowns", "C", "change", "beta", "L_BL", "time (s)"
    );
    let mut prev: Option<f64> = None;
    for l in &study.levels {
        let c = l.fold.c_crit;
        let change = prev.map_or("".into(), |p| softfuse_design::units::sci(c - p, 3));
        let _ = writeln!(
            s,
            "{:>8} {:>9.5} {:>9} {:>15.10} {:>11} {:>10.6} {:>10.6} {:>9.2}",
            l.mesh.label,
            l.mesh.spacing,
            l.mesh.unknowns,
            c,
            change,
            l.fold.beta_crit,
            l.fold.l_bl,
            l.fold.timing.total()
        );
        prev = Some(c);
    }
    let default_level = study.levels.iter().position(|l| l.mesh.label == "default");
    s.push_str(&richardson_line("C", &study.c_crit, default_level));
    s.push_str(&richardson_line("beta", &study.beta_crit, default_level));
    s.push_str(&richardson_line("L_BL", &study.l_bl, default_level));
    if let Some(w) = &study.w0_over_f {
        s.push_str(&richardson_line("w(0)/F", w, default_level));
    }
    s
}
