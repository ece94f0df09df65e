//! `softfuse fold --channel-length ... --channel-width ...`: the channel fuse's fold in
//! text and JSON, its error bar from the next finer mesh, and the one-line refusals.

mod common;

use common::{refused, stdout, succeeds};
use serde_json::Value;

#[test]
fn the_plane_strain_channel_folds_with_an_error_bar_from_the_finer_mesh() {
    let o = succeeds(&[
        "fold",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--side-walls",
        "frictionless",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).expect("one JSON object");
    assert_eq!(v["geometry"], "channel");
    assert_eq!(v["side_walls"], "frictionless");
    assert_eq!(v["folds"], true);
    let meshes = v["meshes"].as_array().expect("meshes");
    assert_eq!(meshes.len(), 2);
    assert_eq!(meshes[0]["mesh"], "coarse");
    assert_eq!(meshes[1]["mesh"], "default");
    let (c, err) = (v["c_crit"].as_f64().unwrap(), v["c_err"].as_f64().unwrap());
    let (c0, c1) = (
        meshes[0]["c_crit"].as_f64().unwrap(),
        meshes[1]["c_crit"].as_f64().unwrap(),
    );
    // The quoted value is the finer mesh's, its bar the pair's difference.
    assert_eq!(c, c1);
    assert!((err - (c0 - c1).abs()).abs() < 1e-15);
    // The plane-strain channel at L/d = 8 folds above the long channel's 1.4034.
    assert!(c > 1.41 && c < 1.5, "{c}");
}

#[test]
fn a_compressible_slab_raises_the_channel_cutoff_and_says_so() {
    let fold = |kappa: &str| {
        let o = succeeds(&[
            "fold",
            "--channel-length",
            "8",
            "--channel-width",
            "2",
            "--side-walls",
            "frictionless",
            "--compressibility",
            kappa,
            "--mesh",
            "coarse",
            "--no-error",
            "--json",
        ]);
        let v: Value = serde_json::from_str(&stdout(&o)).expect("one JSON object");
        (
            v["compressibility"].as_f64().unwrap(),
            v["c_crit"].as_f64().unwrap(),
        )
    };
    let ((k0, c0), (k1, c1)) = (fold("0"), fold("2e-4"));
    assert_eq!((k0, k1), (0.0, 2e-4));
    assert!(c1 > c0, "{c0} then {c1}");
    let text = stdout(&succeeds(&[
        "fold",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--side-walls",
        "frictionless",
        "--poisson",
        "0.4999",
        "--mesh",
        "coarse",
        "--no-error",
    ]));
    assert!(text.contains("slab G/K = 2.0001e-4"), "{text}");
}

#[test]
fn a_narrow_bonded_channel_reports_no_fold_in_words_and_json() {
    let args = [
        "fold",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--mesh",
        "coarse",
        "--no-error",
        "--limiting-flux",
    ];
    let text = stdout(&succeeds(&args));
    assert!(text.contains("bonded side walls"), "{text}");
    assert!(text.contains("no steady fold"), "{text}");
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let v: Value = serde_json::from_str(&stdout(&succeeds(&json_args))).expect("JSON");
    assert_eq!(v["folds"], false);
    assert!(v["c_crit"].is_null() && v["c_err"].is_null());
    let m = &v["meshes"][0];
    assert!(m["point"]["bulge_height"].as_f64().unwrap() > 0.9);
    assert!(m["stopped"].is_string());
    // Runs from rest above the branch's last point bracket the limiting flux.
    let last = m["point"]["flux"].as_f64().unwrap();
    let (settles, chokes) = (
        m["choke_bracket"]["settles"].as_f64().unwrap(),
        m["choke_bracket"]["chokes"].as_f64().unwrap(),
    );
    assert!(0.5 * last < settles && settles < chokes && chokes < 2.0 * last);
    assert!((chokes - settles) / chokes <= 2e-3, "{settles} {chokes}");
    let lim = v["limiting_flux"].as_f64().unwrap();
    assert!(settles < lim && lim < chokes);
    assert!(text.contains("limiting flux"), "{text}");
    // `simulate` agrees on either side of the bracket.
    let run = |lambda: f64| {
        let l = format!("{lambda}");
        let o = succeeds(&[
            "simulate",
            "--channel-length",
            "8",
            "--channel-width",
            "2",
            "--mesh",
            "coarse",
            "--fsi-parameter",
            &l,
            "--json",
        ]);
        let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
        v["verdict"]["verdict"].as_str().unwrap().to_string()
    };
    assert_eq!(run(0.99 * settles), "settles");
    assert_eq!(run(1.01 * chokes), "chokes");
}

#[test]
fn simulate_runs_a_channel_scaled_and_as_a_design_with_the_same_physics() {
    // Scaled: the plane-strain channel 10 % above its fold chokes; with the error bar.
    let o = succeeds(&[
        "simulate",
        "--channel-length",
        "8",
        "--channel-width",
        "0.5",
        "--side-walls",
        "frictionless",
        "--mesh",
        "coarse",
        "--flux-ratio",
        "1.1",
        "--error-bar",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["verdict"]["verdict"], "chokes");
    let runs = v["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 3);
    let t = v["verdict"]["time"].as_f64().unwrap();
    let e = v["verdict"]["error"].as_f64().unwrap();
    // The quoted time is the finer mesh's at a tenth of the tolerance, and its bar covers
    // the difference to the coarse mesh's run.
    let t0 = runs[0]["run"]["outcome"]["time"].as_f64().unwrap();
    assert_eq!(runs[2]["mesh"], "default");
    assert!((runs[2]["run"]["outcome"]["time"].as_f64().unwrap() - t).abs() < 1e-15);
    assert!(
        e >= (t - t0).abs() * 0.99 && e < 0.1 * t,
        "{t} ± {e}, coarse {t0}"
    );
    // A design at the same L/d, W/d and Lambda: the same run, its time in seconds.
    // d = 1 mm, b = 20 um, G = 1 kPa, water: t* = 12 mu d^3/(G b^3).
    let design = [
        "simulate",
        "--channel-length",
        "8mm",
        "--channel-width",
        "3mm",
        "--depth",
        "1mm",
        "--gap",
        "20um",
        "--modulus",
        "1kPa",
        "--viscosity",
        "1mPa.s",
        "--mesh",
        "coarse",
        "--json",
    ];
    // Q = Lambda G b^4 W/(12 mu d^2) for the bonded channel W/d = 3.
    let scale = 1e3 * (20e-6f64).powi(4) * 3e-3 / (12.0 * 1e-3 * 1e-6);
    let q = format!("{}m^3/s", 4.0 * scale);
    let mut args = design.to_vec();
    args.extend(["--flux", q.as_str()]);
    let v: Value = serde_json::from_str(&stdout(&succeeds(&args))).expect("JSON");
    let t_star = 12.0 * 1e-3 * 1e-9 / (1e3 * (20e-6f64).powi(3));
    assert!((v["scales"]["time"].as_f64().unwrap() / t_star - 1.0).abs() < 1e-12);
    assert!((v["runs"][0]["flux"].as_f64().unwrap() / 4.0 - 1.0).abs() < 1e-9);
    let scaled = succeeds(&[
        "simulate",
        "--channel-length",
        "8",
        "--channel-width",
        "3",
        "--mesh",
        "coarse",
        "--fsi-parameter",
        "4",
        "--json",
    ]);
    let s: Value = serde_json::from_str(&stdout(&scaled)).expect("JSON");
    assert_eq!(v["verdict"]["verdict"], s["verdict"]["verdict"]);
    let (td, ts) = (
        v["verdict"]["time"].as_f64().unwrap(),
        s["verdict"]["time"].as_f64().unwrap(),
    );
    assert!((td - ts).abs() < 1e-9 * ts, "{td} vs {ts}");
}

#[test]
fn simulate_refuses_mixed_or_missing_channel_inputs_in_one_line() {
    for (args, needle) in [
        (
            vec![
                "simulate",
                "--channel-length",
                "8",
                "--channel-width",
                "2mm",
                "--flux-ratio",
                "1.1",
            ],
            "both as plain numbers",
        ),
        (
            vec!["simulate", "--channel-length", "8", "--flux-ratio", "1.1"],
            "needs both",
        ),
        (
            vec![
                "simulate",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--fsi-parameter",
                "2",
                "--aspect",
                "8",
            ],
            "one geometry",
        ),
        (
            vec![
                "simulate",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--mesh",
                "coarse",
            ],
            "--flux-ratio",
        ),
        (
            vec![
                "simulate",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--fsi-parameter",
                "-1",
            ],
            "flux Lambda",
        ),
        (
            vec![
                "simulate",
                "--aspect",
                "8",
                "--fsi-parameter",
                "1",
                "--error-bar",
            ],
            "characteristic --error-bar",
        ),
    ] {
        refused(&args, 2, &[needle]);
    }
}

#[test]
fn channel_flags_are_refused_with_the_field_and_the_range() {
    for (args, needles) in [
        (
            vec![
                "fold",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--aspect",
                "4",
            ],
            vec!["--aspect", "channel"],
        ),
        (
            vec!["fold", "--channel-length", "0.5", "--channel-width", "2"],
            vec!["channel-length", "[1, 100]"],
        ),
        (
            vec!["fold", "--channel-length", "8"],
            vec!["channel-width", "missing"],
        ),
        (
            vec!["fold", "--channel-length", "8", "--channel-width", "nan"],
            vec!["channel-width"],
        ),
        (
            vec![
                "fold",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--side-walls",
                "glued",
            ],
            vec!["side-walls", "bonded or frictionless"],
        ),
        (
            vec![
                "fold",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--mesh",
                "xfine",
            ],
            vec!["mesh", "coarse, default or fine"],
        ),
        (
            vec![
                "fold",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--compressibility",
                "0.5",
            ],
            vec!["compressibility", "[0, 0.1]"],
        ),
        (
            vec![
                "fold",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
                "--compressibility",
                "1e-4",
                "--limiting-flux",
            ],
            vec!["--limiting-flux", "incompressible"],
        ),
        (vec!["fold"], vec!["--aspect", "--channel-length"]),
        (
            vec!["critical-compressibility", "--aspect", "8", "--no-error"],
            vec!["--no-error", "channel"],
        ),
        (vec!["critical-compressibility"], vec!["aspect", "missing"]),
        (
            vec![
                "critical-compressibility",
                "--aspect",
                "8",
                "--channel-length",
                "8",
                "--channel-width",
                "2",
            ],
            vec!["--aspect", "one geometry"],
        ),
        // Refused before any work: the estimate is over the default budget.
        (
            vec![
                "fold",
                "--channel-length",
                "100",
                "--channel-width",
                "100",
                "--mesh",
                "fine",
            ],
            vec!["budget", "unknowns"],
        ),
    ] {
        refused(&args, 2, &needles);
    }
}

/// `softfuse COMMAND... --channel-length 16mm --channel-width WIDTH` with the paper's
/// small slab and water (depth 2 mm, gap 60 µm, 880 Pa), then `extra`.
fn channel_design<'a>(command: &[&'a str], width: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = command.to_vec();
    args.extend_from_slice(&[
        "--channel-length",
        "16mm",
        "--channel-width",
        width,
        "--depth",
        "2mm",
        "--modulus",
        "880Pa",
        "--viscosity",
        "water",
    ]);
    args.extend_from_slice(extra);
    args
}

#[test]
fn qc_refuses_a_narrow_bonded_channel_and_sizes_a_wide_one() {
    // The narrow channel of L/d = 8, W/d = 2 throttles: no cutoff to quote.
    let e = refused(
        &channel_design(&["qc"], "4mm", &["--gap", "60um"]),
        2,
        &["has no steady fold", "throttles", "limiting flux"],
    );
    assert!(e.contains("W/d = 2"), "{e}");
    // A wide one: W/d = 32 at L/d = 8 folds at its centre.
    let o = succeeds(&channel_design(
        &["qc"],
        "64mm",
        &["--gap", "60um", "--json"],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let cut = &v["cutoff"];
    let c = cut["constant"]["c_crit"].as_f64().unwrap();
    assert!(c > 1.4 && c < 1.6, "{c}");
    // Q_c = C_ch G b^4 W / (12 mu d^2), SI (water at 20 C: 1.0016 mPa.s).
    let mu = cut["design"]["viscosity"].as_f64().unwrap();
    assert!((mu / 1e-3 - 1.0).abs() < 0.01, "{mu}");
    let scale = 880.0 * 60e-6f64.powi(4) * 64e-3 / (12.0 * mu * 2e-3 * 2e-3);
    assert!((cut["flux_scale"].as_f64().unwrap() / scale - 1.0).abs() < 1e-12);
    assert!((cut["cutoff"].as_f64().unwrap() / (c * scale) - 1.0).abs() < 1e-12);
    assert!(cut["cutoff_error"].as_f64().unwrap() > 0.0);
    // The radial geometry's flags and the other commands are refused with the reason.
    refused(
        &channel_design(&["qc"], "64mm", &["--gap", "60um", "--radius", "30mm"]),
        2,
        &["--radius", "channel"],
    );
    // Commands that size only the radial cell name the ones that take the channel.
    refused(
        &channel_design(
            &["profile"],
            "64mm",
            &["--gap", "60um", "--flux", "1mL/min"],
        ),
        2,
        &["channel", "qc"],
    );
    refused(
        &[
            "qc",
            "--channel-length",
            "16mm",
            "--depth",
            "2mm",
            "--gap",
            "60um",
            "--modulus",
            "880Pa",
            "--viscosity",
            "water",
        ],
        2,
        &["channel-width", "missing"],
    );
}

#[test]
fn the_channel_figure_is_written_and_a_bad_plot_name_is_refused_before_work() {
    let dir = std::env::temp_dir().join(format!("softfuse-channel-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("channel.png");
    let png_text = png.display().to_string();
    succeeds(&[
        "fold",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--mesh",
        "coarse",
        "--no-error",
        "--plot",
        &png_text,
    ]);
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 10_000,
        "{} bytes",
        bytes.len()
    );
    let svg = dir.join("channel.svg");
    let svg_text = svg.display().to_string();
    succeeds(&[
        "fold",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--side-walls",
        "frictionless",
        "--mesh",
        "coarse",
        "--no-error",
        "--plot",
        &svg_text,
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("the branch") && text.contains("fold"));
    refused(
        &[
            "fold",
            "--channel-length",
            "8",
            "--channel-width",
            "2",
            "--plot",
            "out.txt",
        ],
        2,
        &["plot", ".svg or .png"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn verify_resolves_the_channel_design_against_the_surrogate() {
    // At a table row (L/d = 8, W/d = 16) the solve reproduces the row.
    let o = succeeds(&channel_design(
        &["verify"],
        "32mm",
        &["--gap", "60um", "--json"],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let solver = v["solver_c_crit"].as_f64().unwrap();
    let served = v["surrogate"]["constant"]["c_crit"].as_f64().unwrap();
    assert!((solver - served).abs() < 1e-7, "{solver} vs {served}");
    assert!(
        v["verdict"].as_str().unwrap().contains("within the bars"),
        "{v}"
    );
    // A throttling channel: both say no fold.
    let o = succeeds(&channel_design(
        &["verify"],
        "4mm",
        &["--gap", "60um", "--json"],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert!(v["solver_c_crit"].is_null() && v["surrogate"].is_null());
    assert!(
        v["surrogate_refusal"]
            .as_str()
            .unwrap()
            .contains("has no steady fold")
    );
    assert!(
        v["verdict"].as_str().unwrap().contains("the solver agrees"),
        "{v}"
    );
}

#[test]
fn verify_solves_a_compressible_channel_design_and_refuses_a_bad_slab_in_one_line() {
    // W/d = 32 at G/K = 1e-4 (K = 8.8 MPa for G = 880 Pa): the solver's cutoff, above the
    // table's incompressible value.
    let o = succeeds(&channel_design(
        &["verify"],
        "64mm",
        &["--gap", "60um", "--bulk-modulus", "8.8MPa", "--json"],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert!((v["compressibility"].as_f64().unwrap() - 1e-4).abs() < 1e-12);
    let (solver, served) = (
        v["solver_c_crit"].as_f64().unwrap(),
        v["surrogate"]["constant"]["c_crit"].as_f64().unwrap(),
    );
    assert!(solver > served, "{solver} vs {served}");
    let verdict = v["verdict"].as_str().unwrap();
    assert!(verdict.contains("use the solver's cutoff"), "{verdict}");
    for (extra, needles) in [
        (
            vec![
                "--gap",
                "60um",
                "--poisson",
                "0.4999",
                "--bulk-modulus",
                "1GPa",
            ],
            vec!["--poisson", "--bulk-modulus"],
        ),
        (
            vec!["--gap", "60um", "--poisson", "0.3"],
            vec!["poisson", "[0.4516, 0.5]"],
        ),
        (
            vec!["--gap", "60um", "--bulk-modulus", "1kPa"],
            vec![
                "bulk-modulus",
                "at least 10 times the shear modulus (8800.0 Pa)",
            ],
        ),
    ] {
        let channel = refused(&channel_design(&["verify"], "64mm", &extra), 2, &needles);
        // One rule for a slab's bulk response: the radial design of the same material is
        // refused with the same line.
        if !extra.contains(&"--bulk-modulus") || !extra.contains(&"--poisson") {
            let mut radial = vec!["qc", "--preset", "pnas-small"];
            radial.extend_from_slice(&extra[2..]);
            assert_eq!(refused(&radial, 2, &needles), channel);
        }
    }
    // qc serves the incompressible table only and says where the compressible slab is
    // solved.
    refused(
        &channel_design(&["qc"], "64mm", &["--gap", "60um", "--poisson", "0.4999"]),
        2,
        &["--poisson", "verify"],
    );
}

#[test]
fn simulate_draws_the_channel_runs_and_refuses_a_bad_plot_name_before_work() {
    let dir = std::env::temp_dir().join(format!("softfuse-channel-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let svg = dir.join("run.svg");
    let path = svg.display().to_string();
    succeeds(&[
        "simulate",
        "--channel-length",
        "8",
        "--channel-width",
        "2",
        "--mesh",
        "coarse",
        "--fsi-parameter",
        "2.5",
        "--plot",
        &path,
    ]);
    let text = std::fs::read_to_string(&svg).expect("the figure");
    assert!(text.starts_with("<svg"), "not an SVG");
    for label in [
        "minimum gap (units of b)",
        "inlet pressure",
        "Lambda = 2.5000",
    ] {
        assert!(text.contains(label), "{label} not in the figure");
    }
    refused(
        &[
            "simulate",
            "--channel-length",
            "8",
            "--channel-width",
            "2",
            "--fsi-parameter",
            "2.5",
            "--plot",
            "run.gif",
        ],
        2,
        &["plot"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn size_finds_the_channel_input_that_qc_then_confirms() {
    let base = [
        "--channel-length",
        "16mm",
        "--channel-width",
        "64mm",
        "--depth",
        "2mm",
        "--modulus",
        "880Pa",
        "--viscosity",
        "water",
    ];
    let mut args = vec!["size", "gap", "--target", "2mL/min", "--json"];
    args.extend(base);
    let v: Value = serde_json::from_str(&stdout(&succeeds(&args))).expect("JSON");
    let gap = v["sizing"]["solutions"][0]["value"].as_f64().unwrap();
    let gap_text = format!("{gap}m");
    let mut qc = vec!["qc", "--gap", gap_text.as_str(), "--json"];
    qc.extend(base);
    let q: Value = serde_json::from_str(&stdout(&succeeds(&qc))).expect("JSON");
    let cutoff = q["cutoff"]["cutoff"].as_f64().unwrap();
    let target = 2e-6 / 60.0;
    assert!((cutoff / target - 1.0).abs() < 1e-9, "{cutoff} vs {target}");
    // The text names every solution with its band.
    let mut text_args = vec![
        "size",
        "channel-width",
        "--target",
        "2mL/min",
        "--gap",
        "60um",
    ];
    text_args.extend(
        base.iter()
            .filter(|a| **a != "64mm" && **a != "--channel-width"),
    );
    text_args.extend(["--channel-width", "64mm"]);
    let text = stdout(&succeeds(&text_args));
    assert!(
        text.contains("solution channel-width") && text.contains("±"),
        "{text}"
    );
    // The radius is the radial cell's, the channel's width not the radial cell's.
    let mut radius = vec!["size", "radius", "--target", "2mL/min", "--gap", "60um"];
    radius.extend(base);
    refused(&radius, 2, &["no radius"]);
    refused(
        &[
            "size",
            "channel-width",
            "--target",
            "2mL/min",
            "--preset",
            "pnas-small",
        ],
        2,
        &["channel fuse's"],
    );
}

#[test]
fn qc_gives_the_channel_fuses_worst_case_over_its_tolerances() {
    let o = succeeds(&channel_design(
        &["qc"],
        "64mm",
        &[
            "--gap",
            "60um",
            "--tol",
            "gap=2um,channel-width=5%",
            "--json",
        ],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let t = &v["tolerance"];
    let (lo, hi) = (
        t["cutoff_min"]["cutoff"].as_f64().unwrap(),
        t["cutoff_max"]["cutoff"].as_f64().unwrap(),
    );
    let q = v["cutoff"]["cutoff"].as_f64().unwrap();
    assert!(lo < q && q < hi);
    assert!(t["rated_flux"].as_f64().unwrap() < lo);
    assert_eq!(t["evaluations"], 6);
    let text = stdout(&succeeds(&channel_design(
        &["qc"],
        "64mm",
        &["--gap", "60um", "--tol", "gap=2um"],
    )));
    assert!(
        text.contains("rated flux") && text.contains("guaranteed cutoff"),
        "{text}"
    );
    refused(
        &channel_design(&["qc"], "64mm", &["--gap", "60um", "--tol", "radius=1mm"]),
        2,
        &["tol", "channel-length"],
    );
    refused(
        &channel_design(&["verify"], "64mm", &["--gap", "60um", "--tol", "gap=1um"]),
        2,
        &["--tol"],
    );
    // Sampled within the same box: every sample inside the worst case.
    let o = succeeds(&channel_design(
        &["qc"],
        "64mm",
        &[
            "--gap",
            "60um",
            "--tol",
            "gap=2um,channel-width=5%",
            "--samples",
            "2000",
            "--json",
        ],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let m = &v["sampled"];
    assert_eq!(m["samples"], 2000);
    assert_eq!(m["outside_band"], 0);
    assert!(lo <= m["min"].as_f64().unwrap() && m["max"].as_f64().unwrap() <= hi);
    refused(
        &channel_design(&["qc"], "64mm", &["--gap", "60um", "--samples", "2000"]),
        2,
        &["tol"],
    );
}

#[test]
fn sweep_gives_the_channel_cutoff_over_one_input_as_qc_does_at_each_point() {
    let o = succeeds(&channel_design(
        &["sweep"],
        "64mm",
        &[
            "--gap",
            "60um",
            "--vary",
            "channel-width=20mm..64mm",
            "--steps",
            "3",
            "--json",
        ],
    ));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 3);
    // W/d = 10 throttles: the point carries the surrogate's reason.
    assert!(points[0]["cutoff"].is_null());
    assert!(
        points[0]["error"]
            .as_str()
            .unwrap()
            .contains("no steady fold")
    );
    // The last point is the README's design: qc's cutoff.
    let q: Value = serde_json::from_str(&stdout(&succeeds(&channel_design(
        &["qc"],
        "64mm",
        &["--gap", "60um", "--json"],
    ))))
    .expect("JSON");
    assert_eq!(points[2]["cutoff"]["cutoff"], q["cutoff"]["cutoff"]);
    let csv = stdout(&succeeds(&channel_design(
        &["sweep"],
        "64mm",
        &[
            "--gap",
            "60um",
            "--vary",
            "gap=50um..70um",
            "--steps",
            "5",
            "--csv",
        ],
    )));
    assert_eq!(csv.lines().count(), 6, "{csv}");
    assert!(csv.starts_with("gap_m,"), "{csv}");
    refused(
        &channel_design(
            &["sweep"],
            "64mm",
            &["--gap", "60um", "--vary", "radius=1mm..2mm"],
        ),
        2,
        &["vary", "channel-width"],
    );
    refused(
        &channel_design(
            &["sweep"],
            "64mm",
            &[
                "--gap",
                "60um",
                "--vary",
                "gap=50um..70um",
                "--vary",
                "depth=1mm..2mm",
            ],
        ),
        2,
        &["one --vary"],
    );
}

#[test]
fn report_writes_the_channel_fuses_report_and_its_verification() {
    let dir = std::env::temp_dir().join(format!("softfuse-channel-report-{}", std::process::id()));
    let out = dir.display().to_string();
    succeeds(&channel_design(
        &["report"],
        "64mm",
        &["--gap", "60um", "--tol", "gap=2um", "--out", &out],
    ));
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    for needle in [
        "cutoff flux Q_c = 1.37405",
        "Tolerances (worst case",
        "Not covered",
    ] {
        assert!(md.contains(needle), "{needle} not in\n{md}");
    }
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("json"))
            .expect("JSON");
    let q: Value = serde_json::from_str(&stdout(&succeeds(&channel_design(
        &["qc"],
        "64mm",
        &["--gap", "60um", "--json"],
    ))))
    .expect("JSON");
    assert_eq!(json["cutoff"], q["cutoff"]);
    for f in ["sweep-width.svg", "sweep-gap.svg"] {
        assert!(
            std::fs::read_to_string(dir.join(f))
                .expect(f)
                .starts_with("<svg")
        );
    }
    // A narrow channel: the refusal, and the solver's limiting flux with --verify.
    succeeds(&channel_design(
        &["report"],
        "4mm",
        &[
            "--gap", "60um", "--out", &out, "--verify", "--mesh", "default",
        ],
    ));
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(md.contains("not served by the surrogate"), "{md}");
    assert!(md.contains("limiting flux Lambda_lim"), "{md}");
    assert!(dir.join("solver.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn critical_compressibility_brackets_the_channels_kappa_star_or_says_there_is_none() {
    let scaled = |width: &str, walls: &str, mesh: &str| {
        let o = succeeds(&[
            "critical-compressibility",
            "--channel-length",
            "8",
            "--channel-width",
            width,
            "--side-walls",
            walls,
            "--mesh",
            mesh,
            "--no-error",
            "--json",
        ]);
        serde_json::from_str::<Value>(&stdout(&o)).expect("one JSON object")
    };
    let v = scaled("1", "frictionless", "default");
    let k = v["kappa_star"].as_f64().unwrap();
    let m = &v["meshes"][0];
    let (lo, hi) = (
        m["folds_at"].as_f64().unwrap(),
        m["no_fold_at"].as_f64().unwrap(),
    );
    assert!(lo < k && k < hi && hi / lo <= 1.05, "{v}");
    // The default mesh's bracket (5.9e-4, 6.0e-4) lies above the corner-converged 4.7e-4
    // (the solver's test).
    assert!(k > 4e-4 && k < 7e-4, "{k}");
    assert!(v["kappa_star_err"].is_null());
    assert!(v["verdict"].as_str().unwrap().contains("no error bar"));
    // A narrow bonded channel has no fold to lose.
    let v = scaled("2", "bonded", "coarse");
    assert_eq!(v["folds_incompressible"], false);
    assert!(v["kappa_star"].is_null());
    assert!(v["verdict"].as_str().unwrap().contains("no kappa*"), "{v}");
}
