//! End-to-end runs of `plot`, `sweep`, `report` and `--samples`: every plot kind writes a
//! valid SVG and PNG with its axis labels and the same bytes twice; a sweep's values are
//! the single `qc`/`size` answers at its grid points; sampling is reproducible, inside the
//! worst-case band, and its percentiles converge; the report folder holds the Markdown,
//! the JSON and the figures it names; bad input is one line with exit 2.

mod common;

use common::{refused, stdout as out, succeeds};
use serde_json::Value;
use std::path::{Path, PathBuf};

const DESIGN: &[&str] = &["--preset", "pnas-small"];

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("softfuse-figures-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.push("--json");
    serde_json::from_str(&out(&succeeds(&a))).expect("one JSON object")
}

fn args<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    head.iter().chain(DESIGN).chain(tail).copied().collect()
}

/// Draws `kind` to SVG and PNG twice and checks the files; returns the SVG text.
fn plot(kind: &str, extra: &[&str], labels: &[&str]) -> String {
    let dir = temp_dir(kind);
    let mut svgs = Vec::new();
    for ext in ["svg", "png"] {
        let mut bytes = Vec::new();
        for k in 0..2 {
            let path = dir.join(format!("{kind}-{k}.{ext}"));
            let p = path.to_str().expect("utf-8 path");
            // At a small size (fast, and the labels must still be there).
            let a = args(&["plot", kind, "--out", p, "--size", "480x320"], extra);
            succeeds(&a);
            bytes.push(std::fs::read(&path).expect("the figure was written"));
        }
        assert_eq!(bytes[0], bytes[1], "{kind}.{ext}: same input, same bytes");
        let b = &bytes[0];
        match ext {
            "svg" => {
                let text = String::from_utf8(b.clone()).expect("SVG is text");
                assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
                for l in labels {
                    assert!(text.contains(l), "{kind}: label `{l}` missing");
                }
                svgs.push(text);
            }
            _ => {
                assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{kind}: PNG signature");
                assert!(
                    b.len() > 5_000,
                    "{kind}: a PNG of {} bytes is empty",
                    b.len()
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    svgs.remove(0)
}

#[test]
fn every_plot_kind_is_valid_labelled_and_deterministic() {
    plot(
        "profile",
        &["--flux", "24mL/min", "--mesh", "coarse"],
        &[
            "radius r/R_o",
            "slab surface height -w/b",
            "roof",
            "minimum gap",
        ],
    );
    // With an inlet offset the profile is the off-centre cell's rim bulge by angle.
    plot(
        "profile",
        &[
            "--flux",
            "24mL/min",
            "--mesh",
            "coarse",
            "--inlet-offset",
            "6mm",
        ],
        &[
            "rim bulge at Q/Q_c",
            "e/R_o = 0.200",
            "angle from the inlet",
            "roof",
            "rigid gap (Poisson kernel)",
            "rim flux per radian",
        ],
    );
    plot(
        "branch",
        &["--flux", "24mL/min", "--aspects", "4,15"],
        &[
            "rim flux Q/Q_c*",
            "bulge height beta/b",
            "A = 4",
            "fold",
            "operating point",
        ],
    );
    plot(
        "constant",
        &[],
        &["aspect ratio A = R_o/d", "C(A)", "2D limit", "solver table"],
    );
    plot(
        "time-current",
        &["--flux", "40mL/min"],
        &[
            "flux ratio Q/Q_c",
            "time to choke (",
            "operating point",
            "\n1.001\n",
            "\n2\n",
        ],
    );
    plot(
        "sweep",
        &["--vary", "gap=50um..200um", "--steps", "9", "--log"],
        &["gap b (µm)", "cutoff flux Q_c (mL/min)"],
    );
    plot(
        "sweep",
        &[
            "--vary",
            "gap=50um..200um",
            "--vary",
            "depth=1mm..4mm",
            "--steps",
            "5",
        ],
        &["gap b (µm)", "depth d (mm)", "cutoff flux Q_c (mL/min)"],
    );
    plot(
        "tolerance",
        &[
            "--flux",
            "24mL/min",
            "--tol",
            "gap=normal:2um",
            "--samples",
            "5000",
        ],
        &[
            "cutoff flux Q_c (mL/min)",
            "rated",
            "guaranteed choke",
            "operating flux",
        ],
    );
}

#[test]
fn a_sweep_equals_single_queries_at_its_grid_points() {
    let sweep = json(&args(
        &["sweep"],
        &[
            "--vary",
            "gap=60um..140um",
            "--steps",
            "5",
            "--flux",
            "20mL/min",
        ],
    ));
    let points = sweep["points"].as_array().expect("points");
    assert_eq!(points.len(), 5);
    for p in points {
        let gap = p["inputs"][0].as_f64().expect("input");
        let gap_text = format!("{gap}m");
        let single = json(&args(&["qc"], &["--gap", &gap_text, "--flux", "20mL/min"]));
        let o = &p["outputs"];
        for (sweep_key, qc) in [
            ("critical_flux", &single["critical_flux"]["value"]),
            ("critical_constant", &single["critical_constant"]["value"]),
            ("flux_ratio", &single["operating_point"]["flux_ratio"]),
        ] {
            // Equal to the round trip of the input through its decimal text (the library
            // test in softfuse-design checks exact equality on the same f64).
            let (a, b) = (
                o[sweep_key].as_f64().expect("sweep value"),
                qc.as_f64().expect("qc value"),
            );
            assert!(
                (a / b - 1.0).abs() < 1e-12,
                "gap {gap}: {sweep_key} {a} vs {b}"
            );
        }
    }
    // A back-solve over targets: each is `size gap --target` at that target.
    let sweep = json(&args(
        &["sweep"],
        &[
            "--solve",
            "gap",
            "--vary",
            "target=10mL/min..40mL/min",
            "--steps",
            "4",
        ],
    ));
    for p in sweep["points"].as_array().expect("points") {
        let t = p["inputs"][0].as_f64().expect("target");
        let t_text = format!("{t}m^3/s");
        let single = json(&args(&["size", "gap"], &["--target", &t_text]));
        let (a, b) = (
            p["outputs"]["solved"].as_f64().expect("solved"),
            single["solved_for"]["value"].as_f64().expect("size"),
        );
        assert!((a / b - 1.0).abs() < 1e-12, "target {t}: {a} vs {b}");
    }
}

#[test]
fn a_sweep_prints_csv_and_keeps_failed_points() {
    let o = succeeds(&args(
        &["sweep"],
        &["--vary", "radius=0.1mm..30mm", "--steps", "4", "--csv"],
    ));
    let text = out(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5, "{text}");
    assert!(lines[0].starts_with("radius_m,aspect_ratio,critical_constant"));
    // Every row has the header's number of columns.
    let cols = lines[0].split(',').count();
    for l in &lines[1..] {
        assert_eq!(l.split(',').count(), cols, "{l}");
    }
}

#[test]
fn bad_sweep_and_plot_input_is_one_line_with_exit_2() {
    refused(
        &args(&["sweep"], &["--vary", "gap=200um..50um"]),
        2,
        &["vary", "LOW < HIGH"],
    );
    refused(
        &args(&["sweep"], &["--vary", "colour=1..2"]),
        2,
        &["vary", "unknown input"],
    );
    refused(
        &args(&["sweep"], &["--vary", "gap=50um..200um", "--steps", "1"]),
        2,
        &["steps"],
    );
    refused(
        &args(&["sweep"], &["--vary", "target=10mL/min..20mL/min"]),
        2,
        &["vary", "--solve"],
    );
    refused(
        &args(&["plot", "constant", "--out", "x.pdf"], &[]),
        2,
        &["x.pdf", ".svg or .png"],
    );
    refused(
        &args(&["plot", "tolerance", "--out", "x.svg"], &[]),
        2,
        &["tol"],
    );
    refused(
        &args(
            &["plot", "profile", "--out", "x.svg"],
            &["--flux", "40mL/min"],
        ),
        2,
        &["flux", "above the cutoff"],
    );
    refused(
        &args(&["qc"], &["--tol", "gap=normal:40um", "--samples", "100"]),
        2,
        &["tol", "3 standard deviations"],
    );
    refused(
        &args(&["qc"], &["--tol", "gap=gauss:2um"]),
        2,
        &["tol", "normal:SIGMA"],
    );
    refused(&args(&["qc"], &["--samples", "100"]), 2, &["tol"]);
    refused(
        &args(&["qc"], &["--tol", "gap=5um", "--samples", "1"]),
        2,
        &["samples"],
    );
}

fn sampled(n: &str, seed: &str) -> Value {
    let v = json(&args(
        &["qc"],
        &[
            "--flux",
            "24mL/min",
            "--tol",
            "gap=normal:2um",
            "--tol",
            "modulus=10%",
            "--tol",
            "radius=0.5mm",
            "--samples",
            n,
            "--seed",
            seed,
        ],
    ));
    assert!(!v["sampled"].is_null(), "{v}");
    v
}

fn percentile(v: &Value, p: f64) -> f64 {
    v["sampled"]["percentiles"]
        .as_array()
        .and_then(|a| a.iter().find(|x| x["percent"].as_f64() == Some(p)))
        .and_then(|x| x["critical_flux"]["value"].as_f64())
        .expect("percentile")
}

#[test]
fn sampling_is_reproducible_inside_the_band_and_converges() {
    // The same seed gives the same result exactly; another seed a different one.
    let a = sampled("2000", "7");
    assert_eq!(a["sampled"], sampled("2000", "7")["sampled"]);
    assert_ne!(a["sampled"], sampled("2000", "8")["sampled"]);
    // Every sample inside the worst-case band.
    let reference = sampled("400000", "1");
    let band = &reference["tolerance"];
    let (lo, hi) = (
        band["critical_flux_min"]["value"].as_f64().expect("min"),
        band["critical_flux_max"]["value"].as_f64().expect("max"),
    );
    let s = &reference["sampled"];
    assert_eq!(s["outside_band"].as_u64(), Some(0));
    assert!(s["critical_flux_min"]["value"].as_f64().expect("min") >= lo);
    assert!(s["critical_flux_max"]["value"].as_f64().expect("max") <= hi);
    // The percentiles converge as N grows: against N = 400,000, the error in P1, P50 and
    // P99 falls from N = 1,000 to N = 100,000 (each seed independent of the reference's).
    let mut last = f64::INFINITY;
    for n in ["1000", "10000", "100000"] {
        let v = sampled(n, "3");
        let err = [1.0, 50.0, 99.0]
            .iter()
            .map(|p| (percentile(&v, *p) / percentile(&reference, *p) - 1.0).abs())
            .fold(0.0, f64::max);
        eprintln!("N = {n}: largest relative error of P1, P50, P99 {err:.2e}");
        assert!(err < last, "N = {n}: {err} did not fall below {last}");
        last = err;
    }
    assert!(last < 2e-3, "N = 100,000: percentiles off by {last}");
    // The first-order indices: the gap's share (4 x 2 % normal) over the modulus's (10 %
    // uniform, sd 5.77 %): 0.0064 against 0.0033 of a linearised variance; the radius's
    // (0.5 mm of 30 mm, elasticity 0.98) 0.0001.
    let idx: Vec<(String, f64)> = s["sensitivity_indices"]
        .as_array()
        .expect("indices")
        .iter()
        .map(|i| {
            (
                i["input"].as_str().unwrap_or("").to_string(),
                i["first_order"].as_f64().unwrap_or(f64::NAN),
            )
        })
        .collect();
    let share = |name: &str| idx.iter().find(|i| i.0 == name).map_or(f64::NAN, |i| i.1);
    let total = 0.0064 + 0.01 / 3.0 + (0.98 * 0.5 / 30.0f64).powi(2) / 3.0;
    assert!((share("gap") - 0.0064 / total).abs() < 0.02, "{idx:?}");
    assert!(
        (share("modulus") - 0.01 / 3.0 / total).abs() < 0.02,
        "{idx:?}"
    );
    assert!(share("radius") < 0.02, "{idx:?}");
    // The choke probability at the operating flux is the sampled share below it.
    let p = s["choke_probability"].as_f64().expect("probability");
    assert!(p > 0.0 && p < 0.2, "{p}");
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn a_report_folder_holds_the_markdown_the_json_and_its_figures() {
    let dir = temp_dir("report");
    let d = dir.to_str().expect("utf-8");
    succeeds(&args(
        &["report", "--out", d],
        &[
            "--flux",
            "24mL/min",
            "--tol",
            "gap=normal:2um",
            "--samples",
            "20000",
            "--verify",
            "--mesh",
            "coarse",
        ],
    ));
    let md = read(&dir, "report.md");
    for section in [
        "## Design",
        "## Cutoff",
        "## Operating point",
        "## Tolerances",
        "## Tolerances sampled (20000 designs",
        "## Validity checks and warnings",
        "## Verification with the full solver",
        "they agree within the error bars",
        "## Do not use for",
        "Pressure-driven supply",
        "Inlets further off-centre than e/R_o",
        "table from commit",
    ] {
        assert!(md.contains(section), "`{section}` missing from the report");
    }
    // Every figure the report names exists and is SVG.
    let mut named = 0;
    for line in md.lines().filter(|l| l.starts_with("![")) {
        let file = line
            .rsplit_once('(')
            .and_then(|(_, f)| f.strip_suffix(')'))
            .expect("![caption](file)");
        let svg = read(&dir, file);
        assert!(svg.starts_with("<svg"), "{file}");
        named += 1;
    }
    assert_eq!(
        named, 6,
        "profile, branch, time-current, tolerance, sweep, constant"
    );
    let report: Value = serde_json::from_str(&read(&dir, "report.json")).expect("JSON");
    assert!(
        report["verification"]["agrees"]
            .as_bool()
            .expect("verified")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The report says what the model leaves out from what the tool computes: an
/// off-centre design's report (the case) does not call off-centre inlets
/// uncomputed beside its own off-centre figure, and names the table's reach and this
/// design's offset; a report of a given slab says the slab was given.
#[test]
fn the_reports_limits_agree_with_what_it_computed() {
    let dir = temp_dir("report-offset");
    let d = dir.to_str().expect("utf-8");
    succeeds(&[
        "report",
        "--preset",
        "pnas-small",
        "--inlet-offset",
        "3mm",
        "--flux",
        "20mL/min",
        "--mesh",
        "coarse",
        "--out",
        d,
    ]);
    let md = read(&dir, "report.md");
    let limits = md
        .split("## Do not use for")
        .nth(1)
        .expect("the limits section");
    assert!(!limits.contains("does not compute"), "{limits}");
    assert!(limits.contains("this design: e/R_o = 0.100"), "{limits}");
    assert!(
        md.contains("C(A, eps)/C(A, 0)"),
        "the off-centre factor is in the report"
    );
    assert!(
        limits.contains("No bulk modulus or Poisson ratio was given"),
        "{limits}"
    );
    let _ = std::fs::remove_dir_all(&dir);

    let dir = temp_dir("report-slab");
    let d = dir.to_str().expect("utf-8");
    succeeds(&args(&["report", "--out", d], &["--bulk-modulus", "3MPa"]));
    let md = read(&dir, "report.md");
    assert!(
        md.contains("Slabs softer in bulk than the given one"),
        "{md}"
    );
    assert!(
        !md.contains("No bulk modulus or Poisson ratio was given"),
        "{md}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_compressible_designs_branch_folds_at_its_own_cutoff() {
    // The branch is drawn with the design's C(A, kappa), so its fold is the design's Q_c
    // (the operating point lies on it), not the incompressible C(A).
    let extra = ["--bulk-modulus", "3MPa", "--flux", "20mL/min"];
    let qc = json(&args(&["qc"], &extra));
    let c = qc["critical_constant"]["value"].as_f64().expect("C");
    let dir = temp_dir("compressible-branch");
    let path = dir.join("branch.svg");
    let p = path.to_str().expect("utf-8");
    succeeds(&args(&["plot", "branch", "--out", p], &extra));
    let svg = std::fs::read_to_string(&path).expect("written");
    let label = format!("C = {c:.5}");
    assert!(svg.contains(&label), "`{label}` not in the branch figure");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The text sweep lists every validity warning its `--csv` gives, with where it applies,
/// and writes each cutoff's band in the cutoff's own unit.
#[test]
fn the_text_sweep_shows_the_warnings_of_its_csv() {
    let args = [
        "sweep",
        "--preset",
        "pnas-small",
        "--vary",
        "gap=20um..400um",
        "--steps",
        "5",
    ];
    let text = out(&succeeds(&args));
    let mut with_csv = args.to_vec();
    with_csv.push("--csv");
    let csv = out(&succeeds(&with_csv));
    let mut names: Vec<&str> = csv
        .lines()
        .skip(1)
        .flat_map(|l| l.split(',').nth(13).unwrap_or("").split(';'))
        .filter(|w| !w.is_empty())
        .collect();
    names.sort_unstable();
    names.dedup();
    assert!(names.contains(&"lubrication"), "{csv}");
    for n in names {
        assert!(
            text.contains(&format!("! {n} at")),
            "{n} missing from\n{text}"
        );
    }
    // `49.5057 ± 2.54e-3 mL/min`, not a band in µL/min beside a cutoff in mL/min.
    assert!(text.contains("49.5057 ± 2.54e-3 mL/min"), "{text}");
}

/// `plot constant` with a design marks the design's A and C(A) (its own C, the slab's
/// shift in it); without one it draws the table alone; a design given but invalid is
/// refused rather than left out.
#[test]
fn plot_constant_marks_the_design() {
    let dir = std::env::temp_dir().join(format!("softfuse-constant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = |name: &str| dir.join(name).to_string_lossy().to_string();
    let (with, without) = (path("with.svg"), path("without.svg"));
    succeeds(&[
        "plot",
        "constant",
        "--preset",
        "pnas-small",
        "--poisson",
        "0.4999",
        "--out",
        &with,
    ]);
    succeeds(&["plot", "constant", "--out", &without]);
    let svg = std::fs::read_to_string(&with).unwrap();
    assert!(
        svg.contains("the design: A = 15.000, C = 1.37"),
        "the design's mark"
    );
    assert!(
        !std::fs::read_to_string(&without)
            .unwrap()
            .contains("the design:")
    );
    refused(
        &["plot", "constant", "--gap", "100", "--out", &with],
        2,
        &["gap"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep's figure marks the operating flux across the cutoff and where the design
/// starts to choke (Q/Q_c = 1, interpolated between points), also on a min-gap sweep
/// whose curve stops there.
#[test]
fn a_sweep_figure_marks_the_operating_flux_and_the_cutoff() {
    let dir = std::env::temp_dir().join(format!("softfuse-sweepfig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for output in ["critical-flux", "min-gap"] {
        let path = dir
            .join(format!("{output}.svg"))
            .to_string_lossy()
            .to_string();
        succeeds(&[
            "sweep",
            "--preset",
            "pnas-small",
            "--vary",
            "gap=80um..120um",
            "--steps",
            "41",
            "--flux",
            "24mL/min",
            "--output",
            output,
            "--plot",
            &path,
        ]);
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.contains("Q = Q_c at 95.9"),
            "{output}: the cutoff's mark"
        );
        assert_eq!(
            svg.contains("operating flux Q = 24.000 mL/min"),
            output == "critical-flux",
            "{output}: the operating flux's level"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
