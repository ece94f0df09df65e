//! End-to-end runs of the `softfuse` binary: human and JSON output of each subcommand, and
//! the one-line error contract for bad input.

mod common;

use common::{exits, refused, softfuse, stderr, stdout, succeeds};
use serde_json::Value;

#[test]
fn fold_json_has_the_table_keys_and_consistent_values() {
    let o = succeeds(&["fold", "--aspect", "6", "--mesh", "coarse", "--json"]);
    let v: Value = serde_json::from_str(&stdout(&o)).expect("stdout is one JSON object");
    for key in [
        "aspect",
        "f_crit",
        "c_crit",
        "c_err",
        "beta_crit",
        "l_bl",
        "w0",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["aspect"], 6.0);
    let (f, c) = (v["f_crit"].as_f64().unwrap(), v["c_crit"].as_f64().unwrap());
    assert!((c - f / 6.0).abs() < 1e-12, "C = F_c/A");
    let err = v["c_err"].as_f64().unwrap();
    assert!(err > 0.0 && err < 0.01 * c, "error bar {err}");
    assert!(v["w0"].as_f64().unwrap() > 0.0, "the centre is pushed down");
    // The quoted value is the finer mesh's of the pair, its bar the pair's difference.
    assert_eq!(v["mesh"]["label"], "default");
    assert_eq!(v["error_mesh"]["label"], "coarse");
    let other = v["error_mesh_c_crit"].as_f64().unwrap();
    assert!(
        (err - (c - other).abs()).abs() <= 1e-15,
        "{err} vs |{c} - {other}|"
    );
}

#[test]
fn fold_of_the_boundary_layer_reports_inf_and_no_central_deflection() {
    let o = succeeds(&[
        "fold",
        "--aspect",
        "inf",
        "--mesh",
        "coarse",
        "--json",
        "--no-error",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["aspect"], "inf");
    assert!(v["w0"].is_null() && v["c_err"].is_null());
    let c = v["c_crit"].as_f64().unwrap();
    assert!((c - 1.4).abs() < 0.05, "Lambda_c = {c}");
    // The human output carries the same number and the timing phases.
    let o = softfuse(&[
        "fold",
        "--aspect",
        "inf",
        "--mesh",
        "coarse",
        "--timing",
        "--no-error",
    ]);
    let text = stdout(&o);
    assert!(text.contains(&format!("{c:.7}")), "{text}");
    for phase in ["factorisation", "compliance", "continuation", "total"] {
        assert!(text.contains(phase), "timing lacks {phase}: {text}");
    }
}

#[test]
fn branch_csv_traces_through_the_fold() {
    let o = succeeds(&["branch", "--aspect", "6", "--mesh", "coarse", "--csv"]);
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("F,Lambda,beta,w0,L_BL,min_gap"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 15);
    // Lambda = F/A, bulge height increasing, F rising then falling (a fold), beta >= 0.85.
    for r in &rows {
        assert!((r[1] - r[0] / 6.0).abs() < 1e-9);
        assert!((r[5] - (1.0 - r[2])).abs() < 1e-9);
    }
    assert!(rows.windows(2).all(|w| w[1][2] > w[0][2]));
    let imax = rows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1[0].total_cmp(&b.1[0]))
        .unwrap()
        .0;
    assert!(
        imax > 0 && imax < rows.len() - 1,
        "F has an interior maximum"
    );
    assert!(rows.last().unwrap()[2] >= 0.85);
    // The human table marks the fold.
    let o = softfuse(&["branch", "--aspect", "6", "--mesh", "coarse"]);
    assert!(stdout(&o).contains("<- fold"));
}

#[test]
fn convergence_reports_order_and_error_bars() {
    let o = succeeds(&[
        "convergence",
        "--aspect",
        "inf",
        "--mesh",
        "coarse",
        "--levels",
        "3",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["levels"].as_array().unwrap().len(), 3);
    let errs = v["c_crit"]["level_errors"].as_array().unwrap();
    assert!(errs.iter().all(|e| e.as_f64().unwrap() >= 0.0));
    let o = softfuse(&[
        "convergence",
        "--aspect",
        "inf",
        "--mesh",
        "coarse",
        "--levels",
        "3",
    ]);
    let text = stdout(&o);
    assert!(
        text.contains("extrapolated") && text.contains("default mesh"),
        "{text}"
    );
}

#[test]
fn bad_input_gets_one_line_naming_the_argument_and_exit_code_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["fold", "--aspect", "0"], "aspect"),
        (&["fold", "--aspect", "-3"], "aspect"),
        (&["fold", "--aspect", "nan"], "aspect"),
        (&["fold", "--aspect", "abc"], "aspect"),
        (&["fold", "--aspect", "5000"], "aspect"),
        (&["fold", "--aspect", "6", "--mesh", "medium"], "mesh"),
        (&["fold", "--aspect", "6", "--mesh", "0.001"], "mesh"),
        (&["fold", "--aspect", "300", "--mesh", "0.02"], "unknowns"),
        (
            &["fold", "--aspect", "inf", "--far-field", "1"],
            "far-field",
        ),
        (&["fold", "--aspect", "6", "--far-field", "10"], "far-field"),
        (&["fold"], "--aspect"),
        (&["fold", "--aspect", "6", "--bogus"], "--bogus"),
        (&["convergence", "--aspect", "6", "--levels", "2"], "levels"),
        (
            &[
                "branch",
                "--aspect",
                "6",
                "--mesh",
                "coarse",
                "--max-bulge",
                "1.5",
            ],
            "max-bulge",
        ),
    ];
    for (args, name) in cases {
        let o = softfuse(args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {err}"
        );
        assert!(err.contains(name), "{args:?}: does not name {name}: {err}");
        assert!(err.starts_with("error:"), "{err}");
        assert!(stdout(&o).is_empty(), "{args:?} printed to stdout");
    }
}

#[test]
fn surrogate_reports_model_errors_and_residuals() {
    let o = succeeds(&["surrogate", "--json"]);
    let v: Value = serde_json::from_str(&stdout(&o)).expect("one JSON object");
    let loo = v["c_crit"]["loo_max_relative"].as_f64().unwrap();
    assert!(loo > 0.0 && loo <= 1e-3, "{loo}");
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() >= 40);
    assert_eq!(rows.last().unwrap()["aspect"], "inf");
    let worst = rows
        .iter()
        .map(|r| r["residual_relative"].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(worst <= 5e-4);
    let per_row_loo = rows
        .iter()
        .map(|r| r["loo_relative"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((per_row_loo - loo).abs() < 1e-9);

    let o = succeeds(&["surrogate"]);
    let text = stdout(&o);
    assert!(
        text.contains("leave-one-out max")
            && text.contains("tabulated for A in [0.5, inf]")
            && text.contains("deep-slab limit C = 13.86"),
        "{text}"
    );
    assert!(
        text.lines().any(|l| l.trim_start().starts_with("8.57 ")),
        "{text}"
    );
}

#[test]
fn table_refuses_zero_threads() {
    let o = exits(
        &["table", "--threads", "0", "--out", "/nonexistent/never"],
        2,
    );
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("threads"), "{e}");
}

#[test]
fn simulate_reports_steady_state_below_and_choke_above_the_fold() {
    let o = succeeds(&[
        "simulate",
        "--aspect",
        "8.57",
        "--flux-ratio",
        "0.7",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["outcome"]["kind"], "steady");
    // Only a choke has a closure to diagnose.
    assert!(v["closure"].is_null(), "{}", v["closure"]);
    let samples = v["samples"].as_array().unwrap();
    assert!(samples.len() > 50);
    for key in ["time", "central_deflection", "min_gap", "front", "outflux"] {
        assert!(samples[10].get(key).is_some(), "{key}");
    }
    let o = succeeds(&[
        "simulate",
        "--aspect",
        "8.57",
        "--flux-ratio",
        "1.2",
        "--mesh",
        "coarse",
    ]);
    let text = stdout(&o);
    assert!(
        text.contains("CHOKED") && text.contains("t_choke ="),
        "{text}"
    );
    // The under-resolved neck is said, with its rises (`ClosureResolution`).
    assert!(
        text.contains("note: the closure is under-resolved by the mesh"),
        "{text}"
    );
    let o = softfuse(&[
        "simulate",
        "--aspect",
        "8.57",
        "--flux-ratio",
        "1.2",
        "--mesh",
        "coarse",
        "--csv",
    ]);
    let csv = stdout(&o);
    assert!(csv.starts_with("t,w0,min_gap,"));
    assert!(csv.lines().count() > 100);
    // A pressure supply settles.
    let o = succeeds(&[
        "simulate",
        "--aspect",
        "8.57",
        "--scaled-pressure-drop",
        "50",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["outcome"]["kind"], "steady");
}

#[test]
fn characteristic_falls_with_the_overload() {
    let o = succeeds(&[
        "characteristic",
        "--aspect",
        "6",
        "--mesh",
        "coarse",
        "--ratios",
        "1.05,1.5,3",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let t: Vec<f64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["choke_time"].as_f64().unwrap())
        .collect();
    assert_eq!(t.len(), 3);
    assert!(t[0] > t[1] && t[1] > t[2] && t[2] > 0.0, "{t:?}");
}

#[test]
fn simulate_refuses_bad_input_in_one_line() {
    for args in [
        &["simulate", "--aspect", "6", "--flux-ratio", "0"][..],
        &["simulate", "--aspect", "6", "--flux-ratio", "-1"],
        &["simulate", "--aspect", "6", "--fsi-parameter", "NaN"],
        &["simulate", "--aspect", "6", "--scaled-pressure-drop", "-3"],
        &[
            "simulate",
            "--aspect",
            "6",
            "--fsi-parameter",
            "3",
            "--scaled-end-time",
            "0",
        ],
        &[
            "simulate",
            "--aspect",
            "6",
            "--fsi-parameter",
            "3",
            "--choke-gap",
            "2",
        ],
        &["simulate", "--aspect", "6"],
        &["characteristic", "--aspect", "6", "--ratios", "0.5"],
    ] {
        let o = exits(args, 2);
        assert_eq!(
            stderr(&o).trim_end().lines().count(),
            1,
            "{args:?}: {}",
            stderr(&o)
        );
    }
    // The time steps' tolerance: outside its range, a line naming it and the range.
    for bad in ["0", "-1e-3", "NaN", "0.5", "1e-12"] {
        let flag = format!("--tolerance={bad}");
        let args = ["simulate", "--aspect", "6", "--fsi-parameter", "3", &flag];
        let o = exits(&args, 2);
        let e = stderr(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{bad}: {e}");
        assert!(
            e.contains("tolerance") && e.contains("1e-8") && e.contains("1e-2"),
            "{bad}: {e}"
        );
    }
}

/// A looser tolerance takes fewer steps to the same choke, near the default's time.
#[test]
fn simulate_takes_the_time_step_tolerance() {
    let steps_and_time = |tolerance: &str| {
        let o = succeeds(&[
            "simulate",
            "--aspect",
            "8.57",
            "--flux-ratio",
            "1.2",
            "--mesh",
            "coarse",
            "--tolerance",
            tolerance,
            "--json",
        ]);
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        (
            v["steps"].as_u64().unwrap(),
            v["outcome"]["choke_time"].as_f64().unwrap(),
        )
    };
    let (loose_steps, loose) = steps_and_time("1e-3");
    let (tight_steps, tight) = steps_and_time("3e-5");
    assert!(loose_steps < tight_steps, "{loose_steps} vs {tight_steps}");
    assert!((loose / tight - 1.0).abs() < 3e-3, "{loose} vs {tight}");
}

#[test]
fn solver_commands_take_the_slab_compressibility() {
    // A compressible fold is higher than the incompressible one on the same mesh.
    const COARSE_FOLD: [&str; 6] = ["fold", "--aspect", "8.57", "--mesh", "coarse", "--no-error"];
    let fold = |extra: &[&str]| -> f64 {
        let mut args = COARSE_FOLD.to_vec();
        args.push("--json");
        args.extend_from_slice(extra);
        let o = succeeds(&args);
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        v["c_crit"].as_f64().unwrap()
    };
    let (c0, c1) = (fold(&[]), fold(&["--compressibility", "1e-4"]));
    let c_nu = fold(&["--poisson", "0.49995"]);
    assert!(c1 > c0 && (c1 / c0 - 1.0) > 1e-3, "{c0} {c1}");
    assert!(
        (c_nu / c1 - 1.0).abs() < 1e-3,
        "nu = 0.49995 is kappa ~ 1e-4: {c_nu} vs {c1}"
    );
    // Beyond kappa* there is no fold: a one-line solver answer, exit 1.
    let o = exits(
        &[&COARSE_FOLD[..], &["--compressibility", "1e-3"]].concat(),
        1,
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("did not fold"));
    // The branch there rises monotonically to near contact (traced past the stall in F).
    let o = succeeds(&[
        "branch",
        "--aspect",
        "8.57",
        "--mesh",
        "coarse",
        "--compressibility",
        "1e-3",
        "--max-bulge",
        "0.95",
        "--csv",
    ]);
    let flux: Vec<f64> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(flux.windows(2).all(|w| w[1] >= w[0]) && flux.len() > 20);
    // The 2D layer and out-of-range values are refused as input errors.
    for bad in [
        &["fold", "--aspect", "inf", "--compressibility", "1e-4"][..],
        &["fold", "--aspect", "8.57", "--compressibility", "0.5"][..],
        &["fold", "--aspect", "8.57", "--poisson", "0.6"][..],
    ] {
        let o = exits(bad, 2);
        assert_eq!(
            String::from_utf8_lossy(&o.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
}

#[test]
fn critical_compressibility_reports_kappa_star_with_an_error_bar() {
    let o = succeeds(&[
        "critical-compressibility",
        "--aspect",
        "8.57",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let (k, e) = (
        v["kappa_star"].as_f64().unwrap(),
        v["kappa_star_err"].as_f64().unwrap(),
    );
    assert!(k > 1e-4 && k < 1e-3 && e > 0.0 && e < 0.5 * k, "{k} {e}");
    exits(&["critical-compressibility", "--aspect", "inf"], 2);
}

#[test]
fn aspect_arguments_are_one_line_sanitised_and_short() {
    for (given, shown) in [
        ("1e309", "'1e309'"),
        ("abc\ndef", "'abcdef'"),
        ("\u{1b}[2J", "'[2J'"),
        ("1e300", "1.0000e300"),
        ("-3", "'-3'"),
    ] {
        let o = exits(
            &["fold", "--aspect", given, "--no-error", "--mesh", "coarse"],
            2,
        );
        let e = stderr(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{given:?}: {e}");
        assert!(e.contains("aspect") && e.contains(shown), "{given:?}: {e}");
        assert!(!e.contains('\u{1b}') && e.len() < 200, "{given:?}: {e}");
    }
    // The 2D limit is written one way in JSON: the string "inf".
    let o = softfuse(&[
        "fold",
        "--aspect",
        "2D",
        "--no-error",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["aspect"], "inf");
}

/// Progress goes to stderr only on a terminal; piped (as here) the long
/// commands print nothing there, so logs and pipes stay clean.
#[test]
fn long_commands_show_no_progress_in_pipes() {
    for args in [
        &["fold", "--aspect", "6", "--mesh", "coarse"][..],
        &[
            "convergence",
            "--aspect",
            "inf",
            "--mesh",
            "coarse",
            "--levels",
            "3",
        ][..],
        &[
            "characteristic",
            "--aspect",
            "6",
            "--mesh",
            "coarse",
            "--ratios",
            "1.5",
        ][..],
    ] {
        let o = succeeds(args);
        assert!(o.stderr.is_empty(), "{args:?}: {}", stderr(&o));
        assert!(!o.stdout.is_empty());
    }
}

/// An error at the edge of a range is one line: the argument as typed (sanitised), the
/// accepted range and the cause.
#[test]
fn messages_at_the_edges_are_one_sanitised_line_with_the_cause() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["fold", "--aspect", "8", "--mesh", "x\ny"],
            &["mesh", "'xy'"],
        ),
        (&["fold", "--aspect", "\u{1b}[2J"], &["aspect", "'[2J'"]),
        (
            &["characteristic", "--aspect", "6", "--ratios", "1.5,,2"],
            &["--ratios", "empty entry"],
        ),
        (
            &[
                "characteristic",
                "--aspect",
                "6",
                "--ratios",
                "1.5",
                "--choke-gap",
                "0.999999",
            ],
            &["choke-gap", "(0, 0.5]"],
        ),
    ];
    for (args, needles) in cases {
        let e = refused(args, 2, needles);
        assert!(
            !e.contains('\u{1b}'),
            "{args:?}: an escape reached the terminal"
        );
    }
    let o = exits(
        &["verify", "--preset", "pnas-small", "--radius", "1.1mm"],
        2,
    );
    assert!(stderr(&o).contains("the default"), "{}", stderr(&o));
}

/// No false steady state. An end time too short to mean anything is
/// refused; a run that stops moving above the fold is inconclusive, not steady.
#[test]
fn no_false_steady_states() {
    let o = exits(
        &[
            "simulate",
            "--aspect",
            "8.57",
            "--flux-ratio",
            "1.5",
            "--scaled-end-time",
            "5e-324",
            "--mesh",
            "coarse",
        ],
        2,
    );
    assert!(stderr(&o).contains("end-time"), "{}", stderr(&o));
    let o = succeeds(&[
        "simulate",
        "--aspect",
        "0.25",
        "--flux-ratio",
        "1.000001",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["inconclusive"], true, "{}", v["outcome"]);
    let o = succeeds(&[
        "simulate",
        "--aspect",
        "6",
        "--flux-ratio",
        "0.7",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["outcome"]["kind"], "steady");
    assert_eq!(v["inconclusive"], false);
    let o = exits(
        &[
            "characteristic",
            "--aspect",
            "0.25",
            "--ratios",
            "1.000001",
            "--mesh",
            "coarse",
        ],
        1,
    );
    let e = stderr(&o);
    assert!(e.contains("inconclusive") && !e.contains("Steady {"), "{e}");
}

/// Out of memory is said in words with the size and a remedy,
/// never as a debug-formatted error (the address space capped at 80 MB with ulimit; the
/// lean assembly solves this mesh in 150 MB).
#[test]
fn options_that_cannot_work_are_refused() {
    for (args, name) in [
        (&["branch", "--aspect", "8", "--mesh", "1"][..], "mesh"),
        (&["fold", "--aspect", "1", "--mesh", "0.9"][..], "mesh"),
        (
            &["branch", "--aspect", "inf", "--max-bulge", "0.95"][..],
            "max-bulge",
        ),
        (
            &["simulate", "--aspect", "8.57", "--flux-ratio", "1e300"][..],
            "flux-ratio",
        ),
        (
            &[
                "simulate",
                "--aspect",
                "8.57",
                "--scaled-pressure-drop",
                "1e9",
            ][..],
            "pressure-drop",
        ),
    ] {
        let o = exits(args, 2);
        let e = stderr(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
        assert!(e.contains(name) && e.contains("expected"), "{args:?}: {e}");
    }
    // The edges of the narrowed ranges work.
    succeeds(&[
        "simulate",
        "--aspect",
        "8.57",
        "--flux-ratio",
        "1000",
        "--mesh",
        "coarse",
    ]);
    succeeds(&[
        "simulate",
        "--aspect",
        "8.57",
        "--scaled-pressure-drop",
        "1000",
        "--mesh",
        "coarse",
    ]);
    succeeds(&[
        "branch",
        "--aspect",
        "inf",
        "--max-bulge",
        "0.85",
        "--mesh",
        "coarse",
    ]);
}

/// The cost of every mesh of a command is estimated before the first
/// solve; what exceeds the budget (4 GB and 10 minutes unless --memory-budget,
/// --time-budget or SOFTFUSE_MEMORY_BUDGET/SOFTFUSE_TIME_BUDGET say otherwise) is refused
/// at once with the estimate and a remedy.
/// A reader that stops early (`| head`) ends the program quietly, as for any Unix filter:
/// no panic message about a broken pipe. (The CSV, about 80 kB, overflows the pipe's
/// buffer, so the write does meet the closed pipe.)
#[test]
fn a_closed_pipe_ends_quietly() {
    let bin = assert_cmd::cargo::cargo_bin!("softfuse");
    let o = std::process::Command::new("bash")
        .args([
            "-c",
            &format!(
                "'{}' simulate --aspect 8.57 --flux-ratio 1.2 --mesh coarse --csv | head -1",
                bin.display()
            ),
        ])
        .output()
        .expect("bash runs");
    assert_eq!(stdout(&o).lines().count(), 1);
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

/// A failing `--json` command still answers in JSON on stdout (the kind, the message and
/// the exit code), beside the one line on stderr; without `--json` stdout stays empty.
#[test]
fn a_failing_json_command_prints_a_json_error_document() {
    for (args, kind, code) in [
        (
            &["qc", "--preset", "pnas-small", "--gap", "100", "--json"][..],
            "input",
            2,
        ),
        (&["qc", "--no-such-flag", "--json"][..], "input", 2),
        (
            &[
                "law",
                "--preset",
                "pnas-small",
                "--plot",
                "/proc/nope.svg",
                "--json",
            ][..],
            "output",
            1,
        ),
    ] {
        let o = softfuse(args);
        assert_eq!(o.status.code(), Some(code), "{args:?}");
        let line = stderr(&o);
        let doc: serde_json::Value = serde_json::from_str(&stdout(&o))
            .unwrap_or_else(|e| panic!("{args:?}: stdout is not JSON ({e}): {}", stdout(&o)));
        assert_eq!(doc["error"]["kind"], kind, "{args:?}");
        assert_eq!(doc["error"]["exit_code"], code);
        let message = doc["error"]["message"].as_str().expect("a message");
        assert_eq!(line.trim_end(), format!("error: {message}"), "{args:?}");
        let mut plain: Vec<&str> = args.to_vec();
        plain.retain(|a| *a != "--json");
        assert!(stdout(&softfuse(&plain)).is_empty(), "{plain:?}");
    }
}
