//! `softfuse fold --inlet-offset` end to end: the JSON carries the offset and the rim
//! profile, the quoted value is the finer mesh's with the rule's bar, and bad offsets get
//! one line naming the field and the range.

mod common;

use common::{refused, stdout, succeeds};
use serde_json::Value;

#[test]
fn the_off_centre_fold_json_carries_the_offset_and_its_error_bar() {
    let o = succeeds(&[
        "fold",
        "--aspect",
        "4",
        "--mesh",
        "coarse",
        "--inlet-offset",
        "0.3",
        "--modes",
        "3",
        "--rays",
        "5",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).expect("stdout is one JSON object");
    assert_eq!(v["inlet_offset"], 0.3);
    assert_eq!(v["aspect"], 4.0);
    assert_eq!(v["modes"], 3);
    assert_eq!(v["rays"], 5);
    assert_eq!(v["mesh"], "default", "the quoted fold is the finer mesh's");
    let (c, f) = (v["c_crit"].as_f64().unwrap(), v["f_crit"].as_f64().unwrap());
    assert!((c - f / 4.0).abs() < 1e-12);
    let (err, mesh, angular) = (
        v["c_err"].as_f64().unwrap(),
        v["mesh_change"].as_f64().unwrap(),
        v["angular_change"].as_f64().unwrap(),
    );
    assert!((err - mesh - angular).abs() < 1e-15 && err > 0.0 && err < 0.01 * c);
    // The offset raises the cutoff at A = 4 (docs/offcentre.md), beyond the bar.
    let centred = v["centred_c_crit"].as_f64().unwrap();
    assert!(
        c - centred > 3.0 * err,
        "{c} against the centred {centred} ± {err}"
    );
    let bulge = v["rim_bulge"].as_array().unwrap();
    assert_eq!(bulge.len(), 5);
    assert_eq!(v["rim_flux"].as_array().unwrap().len(), 5);
}

#[test]
fn a_bad_inlet_offset_gets_one_line_naming_it_and_the_range() {
    for bad in ["-0.1", "0.9", "1.5", "nan", "inf"] {
        refused(
            &["fold", "--aspect", "4", "--inlet-offset", bad],
            2,
            &["inlet-offset", "[0, 0.9)"],
        );
    }
    refused(
        &["fold", "--aspect", "inf", "--inlet-offset", "0.2"],
        2,
        &["aspect", "finite"],
    );
    refused(
        &[
            "fold",
            "--aspect",
            "4",
            "--inlet-offset",
            "0.2",
            "--compressibility",
            "0.01",
        ],
        2,
        &["compressibility", "incompressible"],
    );
    refused(
        &[
            "fold",
            "--aspect",
            "4",
            "--inlet-offset",
            "0.2",
            "--modes",
            "8",
            "--rays",
            "8",
        ],
        2,
        &["rays", "more rays than modes"],
    );
}

fn design_json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.push("--json");
    let o = succeeds(&a);
    serde_json::from_str(&stdout(&o)).expect("stdout is one JSON object")
}

/// `qc --inlet-offset`: the cutoff is the centred one times the reported factor, the
/// human output says so, and the time runs refuse the offset (they are of the centred
/// cell).
#[test]
fn qc_with_an_inlet_offset_scales_the_cutoff_and_says_so() {
    let centred = design_json(&["qc", "--preset", "pnas-small"]);
    let off = design_json(&["qc", "--preset", "pnas-small", "--inlet-offset", "6mm"]);
    let q = |v: &Value| v["critical_flux"]["value"].as_f64().unwrap();
    let o = &off["inlet_offset"];
    assert_eq!(o["offset"]["value"], 6e-3);
    assert!((o["offset_ratio"].as_f64().unwrap() - 0.2).abs() < 1e-12);
    let factor = o["factor"].as_f64().unwrap();
    assert!((q(&off) / q(&centred) - factor).abs() < 1e-12, "{factor}");
    assert_eq!(centred["inlet_offset"]["factor"], 1.0);
    let text = stdout(&succeeds(&[
        "qc",
        "--preset",
        "pnas-small",
        "--inlet-offset",
        "6mm",
    ]));
    assert!(
        text.contains("inlet offset") && text.contains("e/R_o = 0.2000"),
        "{text}"
    );
    refused(
        &["qc", "--preset", "pnas-small", "--inlet-offset", "-2mm"],
        2,
        &["inlet-offset"],
    );
    refused(
        &["qc", "--preset", "pnas-small", "--inlet-offset", "29mm"],
        2,
        &["inlet-offset", "R_o - r_in"],
    );
    refused(
        &[
            "simulate",
            "--preset",
            "pnas-small",
            "--inlet-offset",
            "2mm",
            "--flux-ratio",
            "1.1",
        ],
        2,
        &["inlet-offset", "centred"],
    );
}

/// `branch --inlet-offset`: the branch from rest, its flux rising to the fold (the last
/// point), which is the fold of `fold --inlet-offset --no-error`.
#[test]
fn the_off_centre_branch_rises_to_its_fold() {
    let args = [
        "--aspect",
        "4",
        "--mesh",
        "coarse",
        "--inlet-offset",
        "0.3",
        "--json",
    ];
    let o = succeeds(&[&["branch"][..], &args].concat());
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let points = v["points"].as_array().unwrap();
    assert!(points.len() > 10);
    let flux: Vec<f64> = points.iter().map(|p| p["flux"].as_f64().unwrap()).collect();
    assert!(flux.windows(2).all(|w| w[1] > w[0]), "{flux:?}");
    assert!(flux[0] < 0.05 * flux[flux.len() - 1], "traced from rest");
    let f_crit = v["fold"]["f_crit"].as_f64().unwrap();
    assert!((flux[flux.len() - 1] - f_crit).abs() < 1e-12);
    let o = succeeds(&[&["fold"][..], &args, &["--no-error"]].concat());
    let fold: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let c = fold["c_crit"].as_f64().unwrap();
    assert!(
        (c - f_crit / 4.0).abs() < 1e-9 * c,
        "{c} against {}",
        f_crit / 4.0
    );
    refused(
        &["branch", "--aspect", "4", "--inlet-offset", "-0.2"],
        2,
        &["inlet-offset", "[0, 0.9)"],
    );
}

/// `softfuse profile` of a design with an inlet offset prints the off-centre cell's rim
/// bulge by angle at the operating flux (the JSON names the offset and the resolution;
/// the CSV has one row per ray, gap = 1 - bulge), and above the cutoff it refuses.
#[test]
fn profile_with_an_inlet_offset_prints_the_rim_bulge_by_angle() {
    let base = [
        "profile",
        "--preset",
        "pnas-small",
        "--flux",
        "20mL/min",
        "--inlet-offset",
        "3mm",
        "--mesh",
        "coarse",
    ];
    let csv = stdout(&succeeds(&[&base[..], &["--csv"]].concat()));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("angle_deg,bulge_over_b,min_gap_over_b,min_gap_m,rim_flux_over_mean")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 17);
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[16][0] - 180.0).abs() < 1e-9);
    for r in &rows {
        assert!((r[1] + r[2] - 1.0).abs() < 1e-7, "{r:?}");
        assert!((r[3] - r[2] * 100e-6).abs() < 1e-10, "{r:?}");
    }
    // A = 15, e/R_o = 0.1: the inlet's side bulges most and carries the most flux.
    assert!(rows[0][1] > rows[16][1] && rows[0][4] > 1.0 && rows[16][4] < 1.0);
    let v: Value =
        serde_json::from_str(&stdout(&succeeds(&[&base[..], &["--json"]].concat()))).unwrap();
    assert_eq!(v["rim_bulge"]["inlet_offset"], 0.1);
    assert_eq!(v["rim_bulge"]["rays"], 17);
    let height = v["rim_bulge"]["bulge_height"].as_f64().unwrap();
    assert!(
        (height - rows[0][1]).abs() < 1e-8,
        "{height} against {}",
        rows[0][1]
    );
    let mut above = base.to_vec();
    above[4] = "40mL/min";
    refused(&above, 2, &["chokes"]);
}
