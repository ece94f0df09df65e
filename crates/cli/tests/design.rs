//! End-to-end runs of the design queries (`qc`, `size`, `verify`): the human output and
//! the JSON (one object, SI with units stated), the paper's water device, and the
//! one-line error contract with exit code 2. Also a fuzz of the argument handling.

mod common;

use common::{exits, refused, softfuse, stderr as err, stdout as out, succeeds};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.push("--json");
    let o = succeeds(&a);
    serde_json::from_str(&out(&o)).expect("stdout is exactly one JSON object")
}

const WATER: &[&str] = &[
    "--radius",
    "30mm",
    "--depth",
    "2mm",
    "--gap",
    "100um",
    "--modulus",
    "880Pa",
    "--viscosity",
    "1mPa.s",
];

#[test]
fn qc_of_the_papers_water_device_is_tens_of_ml_per_min() {
    let mut args = vec!["qc"];
    args.extend_from_slice(WATER);
    let v = json(&args);
    let qc = v["critical_flux"]["value"].as_f64().unwrap();
    assert_eq!(v["critical_flux"]["unit"], "m^3/s");
    let ml_min = qc * 60e6;
    // Fig. 4: choking between 10 and 80 mL/min; the paper's own numerics put the dot
    // near 28 mL/min.
    assert!((20.0..40.0).contains(&ml_min), "{ml_min} mL/min");
    assert!((v["aspect_ratio"].as_f64().unwrap() - 15.0).abs() < 1e-12);
    let c = v["critical_constant"]["value"].as_f64().unwrap();
    let q_star = v["flux_scale"]["value"].as_f64().unwrap();
    assert!((c * q_star / qc - 1.0).abs() < 1e-12, "Q_c = C Q_c*");
    assert!(v["critical_flux_error"]["value"].as_f64().unwrap() > 0.0);
    assert_eq!(v["sensitivities"]["gap"], 4.0);
    assert_eq!(v["inputs"]["gap"]["unit"], "m");
    // The preset is the same device.
    let p = json(&["qc", "--preset", "pnas-small"]);
    let qp = p["critical_flux"]["value"].as_f64().unwrap();
    assert!((qp / qc - 1.0).abs() < 1e-12, "{qp} vs {qc}");

    let o = succeeds(&args);
    let text = out(&o);
    let labelled = |label: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no `{label}` line in {text}"))
            .to_string()
    };
    assert!(
        labelled("aspect ratio A = R_o/d").ends_with(" 15.000"),
        "{text}"
    );
    let line = labelled("cutoff flux Q_c");
    assert!(line.contains("mL/min") && line.contains("±"), "{line}");
    // SI on request.
    let o = softfuse(&[&args[..], &["--units", "si"]].concat());
    assert!(
        out(&o)
            .lines()
            .any(|l| l.trim_start().starts_with("cutoff flux") && l.contains("m^3/s"))
    );
}

#[test]
fn qc_with_flux_and_tolerances_reports_operating_point_and_band() {
    let v = json(&[
        "qc",
        "--preset",
        "pnas-small",
        "--flux",
        "20mL/min",
        "--tol",
        "gap=5um",
        "--tol",
        "modulus=10%",
    ]);
    let o = &v["operating_point"];
    let ratio = o["flux_ratio"].as_f64().unwrap();
    assert!(ratio > 0.6 && ratio < 0.8);
    assert_eq!(o["chokes"], false);
    let gap = o["min_gap"]["value"].as_f64().unwrap();
    assert!(gap > 0.0 && gap < 100e-6);
    assert!(o["inlet_pressure_rigid"]["value"].as_f64().unwrap() > 0.0);
    let t = &v["tolerance"];
    let (lo, hi) = (
        t["critical_flux_min"]["value"].as_f64().unwrap(),
        t["critical_flux_max"]["value"].as_f64().unwrap(),
    );
    let qc = v["critical_flux"]["value"].as_f64().unwrap();
    // b within 5 % and G within 10 %: Q_c within (0.95^4 0.9, 1.05^4 1.1).
    assert!(
        (lo / qc - 0.95f64.powi(4) * 0.9).abs() < 1e-9
            && (hi / qc - 1.05f64.powi(4) * 1.1).abs() < 1e-9
    );
    assert!(t["rated_flux"]["value"].as_f64().unwrap() < lo);
    assert!(t["guaranteed_choke_flux"]["value"].as_f64().unwrap() > hi);
    // Above the cutoff: chokes, with a warning.
    let v = json(&["qc", "--preset", "pnas-small", "--flux", "40mL/min"]);
    assert_eq!(v["operating_point"]["chokes"], true);
    assert!(v["operating_point"]["min_gap"].is_null());
    assert!(
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["code"] == "chokes")
    );
    let text = out(&softfuse(&[
        "qc",
        "--preset",
        "pnas-small",
        "--flux",
        "40mL/min",
    ]));
    assert!(text.contains("CHOKES"), "{text}");
}

#[test]
fn every_size_target_round_trips() {
    for p in ["gap", "modulus", "viscosity", "depth", "radius"] {
        let v = json(&["size", p, "--target", "25mL/min", "--preset", "pnas-small"]);
        let qc = v["critical_flux"]["value"].as_f64().unwrap();
        assert!((qc * 60e6 / 25.0 - 1.0).abs() < 1e-9, "{p}: {qc}");
        assert_eq!(v["solved_for"]["parameter"], p);
        assert_eq!(v["inputs"][p]["source"], "solved");
        let text = out(&softfuse(&[
            "size",
            p,
            "--target",
            "25mL/min",
            "--preset",
            "pnas-small",
        ]));
        assert!(
            text.contains(&format!("solved {p} for Q_c = 25.000 mL/min"))
                && text.contains("25.0000"),
            "{text}"
        );
    }
    // The closed form for the gap: b = (Q_t/(C 2 pi G R_o/(12 mu d^2)))^(1/4) gives
    // b/100um = (25/Q_c(100um))^(1/4).
    let base = json(&["qc", "--preset", "pnas-small"])["critical_flux"]["value"]
        .as_f64()
        .unwrap();
    let b = json(&[
        "size",
        "gap",
        "--target",
        "25mL/min",
        "--preset",
        "pnas-small",
    ])["solved_for"]["value"]
        .as_f64()
        .unwrap();
    assert!((b / 100e-6 - (25e-6 / 60.0 / base).powf(0.25)).abs() < 1e-12);
}

#[test]
fn verify_runs_the_solver_and_agrees_with_the_surrogate() {
    let v = json(&[
        "verify",
        "--preset",
        "pnas-glycerol-a8.57",
        "--mesh",
        "coarse",
    ]);
    let ver = &v["verification"];
    let solver = ver["solver_c"].as_f64().unwrap();
    let sur = ver["surrogate_c"].as_f64().unwrap();
    assert!(
        (solver - sur).abs()
            <= ver["solver_c_error"].as_f64().unwrap() + ver["surrogate_c_error"].as_f64().unwrap()
    );
    assert_eq!(ver["agrees"], true);
    assert_eq!(ver["mesh"], "coarse");
    let o = softfuse(&[
        "verify",
        "--preset",
        "pnas-glycerol-a8.57",
        "--mesh",
        "coarse",
    ]);
    let text = out(&o);
    assert!(
        text.contains("solver C(A)") && text.contains("agree within the error bars"),
        "{text}"
    );
}

#[test]
fn verify_transient_reports_the_choke_time_in_seconds() {
    let v = json(&[
        "verify",
        "--preset",
        "pnas-glycerol-a8.57",
        "--mesh",
        "coarse",
        "--transient",
    ]);
    let t = &v["transient"];
    assert_eq!(t["flux_ratio"], 1.05);
    let scaled = t["choke_time_scaled"].as_f64().unwrap();
    let seconds = t["choke_time"].as_f64().unwrap();
    let unit = t["time_scale"].as_f64().unwrap();
    assert!(scaled > 0.0 && (seconds / (scaled * unit) - 1.0).abs() < 1e-12);
    // t* = 12 mu d^3/(G b^3) for the preset: 12 * 1.0 * 0.007^3 / (1150 * 0.001^3).
    assert!((unit / (12.0 * 0.007f64.powi(3) / (1150.0 * 1e-9)) - 1.0).abs() < 1e-9);
}

#[test]
fn bad_design_input_is_one_line_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["qc", "--preset", "pnas-small", "--gap", "5 Pa"], "gap"),
        (&["qc", "--preset", "pnas-small", "--gap", "-5um"], "gap"),
        (&["qc", "--preset", "pnas-small", "--gap", "NaN um"], "gap"),
        (
            &["qc", "--preset", "pnas-small", "--modulus", "squishy"],
            "modulus",
        ),
        (&["qc", "--radius", "30mm"], "depth"),
        // A = 0.05 is a valid deep slab (the deep-slab limit), but the default 1.5 mm
        // inlet does not fit inside a 0.1 mm cell.
        (
            &["qc", "--preset", "pnas-small", "--radius", "0.1mm"],
            "inlet-radius",
        ),
        (
            &["qc", "--preset", "pnas-small", "--bulk-modulus", "2MPa"],
            "bulk-modulus",
        ),
        (
            &["qc", "--preset", "pnas-small", "--poisson", "0.3"],
            "poisson",
        ),
        (
            &[
                "qc",
                "--preset",
                "pnas-small",
                "--viscosity",
                "glycerol:85%@150C",
            ],
            "viscosity",
        ),
        (&["qc", "--preset", "pnas-small", "--tol", "gap"], "tol"),
        (
            &["qc", "--preset", "pnas-small", "--tol", "weight=5%"],
            "tol",
        ),
        (&["qc", "--preset", "pnas-small", "--tol", "gap=5Pa"], "tol"),
        (
            &["qc", "--preset", "pnas-small", "--tol", "gap=150%"],
            "tol",
        ),
        (
            &[
                "qc",
                "--preset",
                "pnas-small",
                "--tol",
                "gap=1um",
                "--tol",
                "gap=2um",
            ],
            "tol",
        ),
        (
            &["qc", "--preset", "pnas-small", "--flux", "0mL/min"],
            "flux",
        ),
        (
            &["qc", "--preset", "pnas-small", "--inlet-radius", "1m"],
            "inlet-radius",
        ),
        (&["qc", "--preset", "nope"], "preset"),
        (
            &[
                "size",
                "gap",
                "--target",
                "25mL/min",
                "--preset",
                "pnas-small",
                "--gap",
                "1mm",
            ],
            "gap",
        ),
        (
            &[
                "size",
                "depth",
                "--target",
                "1uL/min",
                "--preset",
                "pnas-small",
            ],
            "depth",
        ),
        (
            &["size", "gap", "--target", "25 mm", "--preset", "pnas-small"],
            "target",
        ),
        (&["size", "width", "--target", "25mL/min"], "width"),
        (
            &["verify", "--preset", "pnas-small", "--mesh", "superfine"],
            "mesh",
        ),
    ];
    for (args, field) in cases {
        let o = exits(args, 2);
        let e = err(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
        assert!(e.contains(field), "{args:?} should name {field}: {e}");
        assert!(out(&o).is_empty(), "{args:?}: nothing on stdout");
    }
}

/// Random argument lists built from the real flags and a mix of good, bad and garbage
/// values: the binary must answer with exit 0 (and output) or 2 (and one line), never
/// crash. 300 runs (a few seconds).
#[test]
fn fuzzed_argument_lists_never_crash() {
    let flags = [
        "--radius",
        "--depth",
        "--gap",
        "--modulus",
        "--viscosity",
        "--flux",
        "--tol",
        "--preset",
        "--target",
        "--units",
        "--inlet-radius",
        "--density",
        "--json",
    ];
    let values = [
        "30mm",
        "2mm",
        "100um",
        "880Pa",
        "1mPa.s",
        "20mL/min",
        "gap=5um",
        "pnas-small",
        "-1",
        "0",
        "NaN",
        "inf mm",
        "1e308m",
        "",
        " ",
        "5 Pa",
        "µm",
        "10%",
        "modulus=200%",
        "water",
        "sylgard527",
        "si",
        "eng",
        "\u{1F600}",
        "9999999999999999999999999mm",
        "--",
        "=",
        "gap=",
        "1e-300 m",
        "3.3e-7 m^3/s",
    ];
    let subs = [
        "qc",
        "size gap",
        "size depth",
        "size radius",
        "size viscosity",
        "verify",
    ];
    let mut state: u64 = 0x0123_4567_89ab_cdef;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    let mut seen = [0usize; 3];
    for _ in 0..300 {
        let mut args: Vec<String> = subs[next(subs.len())]
            .split(' ')
            .map(String::from)
            .collect();
        if args[0] == "verify" {
            // Keep runs fast: verify only with a design that is out of range or bad.
            args.extend(["--radius".into(), "0.1mm".into()]);
        } else if next(3) > 0 {
            // Mostly a valid design to start from, so the accepting paths are reached.
            args.extend(["--preset".into(), "pnas-small".into()]);
            if args[0] == "size" {
                args.extend(["--target".into(), "25mL/min".into()]);
            }
        }
        for _ in 0..next(4) {
            args.push(flags[next(flags.len())].into());
            if next(6) > 0 {
                args.push(values[next(values.len())].into());
            }
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = softfuse(&refs);
        match o.status.code() {
            Some(0) => {
                assert!(!out(&o).is_empty(), "{args:?}");
                seen[0] += 1;
            }
            Some(2) => {
                let e = err(&o);
                assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
                assert!(e.starts_with("error"), "{args:?}: {e}");
                seen[1] += 1;
            }
            other => panic!("{args:?}: exit {other:?}: {}", err(&o)),
        }
        if o.status.code() == Some(0) && args.iter().any(|a| a == "--json") {
            let v: Value =
                serde_json::from_str(&out(&o)).unwrap_or_else(|e| panic!("{args:?}: {e}"));
            let q = v["critical_flux"]["value"].as_f64().unwrap();
            assert!(q.is_finite() && q > 0.0);
            seen[2] += 1;
        }
    }
    eprintln!(
        "fuzzed 300 argument lists: {} ok, {} refused, {} JSON checked",
        seen[0], seen[1], seen[2]
    );
}

#[test]
fn an_ill_determined_back_solve_is_flagged() {
    // Deep slabs (A < 1): C ~ A^-2 makes Q_c nearly independent of the depth.
    let v = json(&[
        "size",
        "depth",
        "--target",
        "1.3mL/min",
        "--preset",
        "pnas-small",
    ]);
    assert!(v["aspect_ratio"].as_f64().unwrap() < 1.5);
    assert!(
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["code"] == "insensitive"),
        "{v}"
    );
    // The paper's regime is well determined.
    let v = json(&[
        "size",
        "depth",
        "--target",
        "25mL/min",
        "--preset",
        "pnas-small",
    ]);
    assert!(
        !v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["code"] == "insensitive")
    );
}

/// The slab's and the fluid's new inputs at their edges: every run is either a finite,
/// positive Q_c (exit 0) or one line naming the argument (exit 2).
#[test]
fn compressibility_and_fluid_inputs_at_their_edges_keep_the_contract() {
    let cases: &[(&[&str], Option<&str>)] = &[
        (&["--bulk-modulus", "1e-300Pa"], Some("bulk-modulus")),
        (&["--bulk-modulus", "inf"], Some("bulk-modulus")),
        (&["--bulk-modulus", "NaN"], Some("bulk-modulus")),
        // Beyond any solid (diamond: 443 GPa) and beyond what is computed with (1e12 Pa):
        // refused with the range; an incompressible slab is the default.
        (
            &["--bulk-modulus", "1.7976931348623157e308Pa"],
            Some("bulk-modulus"),
        ),
        (&["--bulk-modulus", "900GPa"], None),
        (&["--bulk-modulus", "5kPa"], Some("bulk-modulus")),
        (&["--poisson", "nan"], Some("poisson")),
        // Each flag takes its own kind of value.
        (&["--bulk-modulus", "nu=0.4999"], Some("bulk-modulus")),
        (&["--poisson", "0.5000001"], Some("poisson")),
        (&["--poisson", "0.4999999999999"], None),
        (&["--viscosity", "glycerol:nan%@20C"], Some("viscosity")),
        (&["--viscosity", "glycerol:85%@nanC"], Some("viscosity")),
        (&["--viscosity", "water@-5C"], Some("viscosity")),
        (&["--viscosity", "glycerol:85%@22C+-51C"], Some("viscosity")),
        (&["--viscosity", "glycerol:100%@0C"], None),
        (
            &["--bulk-modulus", "1GPa", "--tol", "bulk-modulus=100%"],
            Some("tol"),
        ),
        // A tolerance on the quantity the slab was not given by is refused (it used to be
        // read as +/- 0.0001 Pa on K).
        (
            &["--bulk-modulus", "1GPa", "--tol", "poisson=0.0001"],
            Some("tol"),
        ),
        (
            &["--poisson", "0.4999", "--tol", "bulk-modulus=10%"],
            Some("tol"),
        ),
        (&["--poisson", "0.4999", "--tol", "poisson=0.00001"], None),
        (&["--tol", "bulk-modulus=10%"], Some("tol")),
    ];
    for (extra, field) in cases {
        let mut args = vec!["qc", "--preset", "pnas-small", "--json"];
        args.extend_from_slice(extra);
        let o = softfuse(&args);
        match field {
            Some(f) => {
                assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", err(&o));
                let e = err(&o);
                assert_eq!(e.trim_end().lines().count(), 1, "{extra:?}: {e}");
                assert!(e.contains(f), "{extra:?} should name {f}: {e}");
            }
            None => {
                assert!(o.status.success(), "{extra:?}: {}", err(&o));
                let v: serde_json::Value = serde_json::from_str(&out(&o)).unwrap();
                let q = v["critical_flux"]["value"].as_f64().unwrap();
                assert!(q.is_finite() && q > 0.0, "{extra:?}: {q}");
            }
        }
    }
}

/// An operating flux above the rated flux (but below Q_c) is the
/// warning a fuse designer needs most; above Q_c the cell chokes.
#[test]
fn operating_above_the_rated_flux_is_warned() {
    let base = [
        "qc",
        "--radius",
        "20mm",
        "--depth",
        "5mm",
        "--gap",
        "149.09um",
        "--modulus",
        "40kPa",
        "--viscosity",
        "1Pa.s",
        "--tol",
        "gap=5um",
        "--tol",
        "modulus=10%",
        "--json",
    ];
    let warnings = |flux: &str| -> Vec<String> {
        let o = succeeds(&[&base[..], &["--flux", flux]].concat());
        let v: serde_json::Value = serde_json::from_str(&out(&o)).unwrap();
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w["code"].as_str().unwrap().to_string())
            .collect()
    };
    let w = warnings("0.8mL/min");
    assert!(w.contains(&"above_rated".to_string()), "{w:?}");
    assert!(!w.contains(&"chokes".to_string()), "{w:?}");
    let w = warnings("0.5mL/min");
    assert!(!w.contains(&"above_rated".to_string()), "{w:?}");
    let w = warnings("5mL/min");
    assert!(w.contains(&"chokes".to_string()), "{w:?}");
    // The text output says it too.
    let o = succeeds(&[&base[..base.len() - 1], &["--flux", "0.8mL/min"]].concat());
    assert!(out(&o).contains("above the rated flux"), "{}", out(&o));
}

/// A tolerance on the solved parameter applies around the solved
/// value; `--tol` takes a comma list and `±`.
#[test]
fn a_tolerance_on_the_solved_parameter_applies_around_the_solved_value() {
    let size = |tols: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "size",
            "gap",
            "--target",
            "25mL/min",
            "--preset",
            "pnas-small",
            "--json",
        ];
        args.extend_from_slice(tols);
        serde_json::from_str(&out(&succeeds(&args))).unwrap()
    };
    let v = size(&["--tol", "gap=5um", "--tol", "modulus=10%"]);
    let gap = v["solved_for"]["value"].as_f64().unwrap();
    let t = &v["tolerance"]["tolerances"];
    let row = t
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["parameter"] == "gap")
        .expect("the gap's tolerance is applied");
    assert!(
        (row["low"].as_f64().unwrap() - (gap - 5e-6)).abs() < 1e-12,
        "{row}"
    );
    assert!(
        (row["high"].as_f64().unwrap() - (gap + 5e-6)).abs() < 1e-12,
        "{row}"
    );
    // One flag with a comma list, and `±`, give the same band.
    let w = size(&["--tol", "gap=±5um,modulus=10%"]);
    assert_eq!(w["tolerance"], v["tolerance"]);
}

/// Finite but extreme inputs never give inf, NaN, null or a silent 2D
/// limit with exit 0: each is refused in one line with the range that is computed.
#[test]
fn extreme_inputs_are_refused_with_the_computable_range() {
    for (flag, value) in [
        ("--gap", "1e300m"),
        ("--modulus", "1e308Pa"),
        ("--viscosity", "1e-320Pa.s"),
        ("--depth", "1e-300m"),
        ("--depth", "1e-320m"),
        ("--flux", "1.7976931348623157e308L/min"),
        ("--modulus", "1e-320Pa"),
        ("--gap", "1e-400mm"),
    ] {
        let o = exits(&["qc", "--preset", "pnas-small", flag, value], 2);
        let e = err(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{flag} {value}: {e}");
        assert!(
            e.contains(&flag[2..]) && e.contains("outside the range softfuse computes with"),
            "{flag} {value}: {e}"
        );
    }
    // At the edges of the range every number is finite (no overflow inside Eq. 5).
    for extreme in [
        [
            "--gap",
            "1000m",
            "--modulus",
            "1e12Pa",
            "--viscosity",
            "1e-7Pa.s",
        ],
        [
            "--gap",
            "1nm",
            "--modulus",
            "1e-3Pa",
            "--viscosity",
            "1e9Pa.s",
        ],
    ] {
        let mut args = vec!["qc", "--preset", "pnas-small", "--json"];
        args.extend_from_slice(&extreme);
        let o = succeeds(&args);
        let v: serde_json::Value = serde_json::from_str(&out(&o)).unwrap();
        for key in ["critical_flux", "flux_scale", "time_scale"] {
            let x = v[key]["value"].as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite() && x > 0.0, "{extreme:?}: {key} = {x}");
        }
    }
}

/// A back-solve whose answer falls outside the computable range blames
/// the parameter being solved for and says what it would need, never a value the user did
/// not type.
#[test]
fn a_solved_value_beyond_the_computable_range_is_said_as_such() {
    for (param, flag, value, target) in [
        ("modulus", "--gap", "1e-9m", "25mL/min"),
        ("gap", "--modulus", "1e12Pa", "1e-24m^3/s"),
        ("viscosity", "--gap", "1m", "1e-24m^3/s"),
    ] {
        let o = exits(
            &[
                "size",
                param,
                "--preset",
                "pnas-small",
                flag,
                value,
                "--target",
                target,
            ],
            2,
        );
        let e = err(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{param}: {e}");
        assert!(
            e.starts_with(&format!("error: {param}: no value gives Q_c"))
                && e.contains(&format!("it would need {param} ="))
                && e.contains("outside the range softfuse computes with"),
            "{param}: {e}"
        );
        assert!(!e.contains("`0`"), "{param}: {e}");
    }
}

/// The deflection profile the TUI draws, from the CLI.
#[test]
fn profile_prints_the_steady_deflection_at_the_operating_flux() {
    let o = succeeds(&[
        "profile",
        "--preset",
        "pnas-small",
        "--flux",
        "20mL/min",
        "--mesh",
        "coarse",
        "--csv",
    ]);
    let text = out(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("r_over_R,w_over_b,gap_over_b,r_m,gap_m"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 20);
    // r/R_o runs from the axis to the rim; the gap is 1 + w, and the narrowest gap is
    // near the rim, below the undeformed one.
    assert_eq!(rows[0][0], 0.0);
    assert!((rows.last().unwrap()[0] - 1.0).abs() < 1e-9);
    for r in &rows {
        assert!((r[2] - (1.0 + r[1])).abs() < 1e-7 && (r[4] - r[2] * 100e-6).abs() < 1e-9);
    }
    let narrowest = rows.iter().min_by(|a, b| a[2].total_cmp(&b[2])).unwrap();
    assert!(narrowest[0] > 0.9 && narrowest[2] < 1.0, "{narrowest:?}");
    // Above Q_c there is no steady state: one line, exit 2.
    let o = exits(
        &["profile", "--preset", "pnas-small", "--flux", "40mL/min"],
        2,
    );
    assert!(err(&o).contains("chokes"), "{}", err(&o));
    exits(&["profile", "--preset", "pnas-small"], 2);
}

/// An inlet offset of zero is the centred cell (the README's range starts at 0); a
/// negative one is refused with the range.
#[test]
fn a_zero_inlet_offset_is_the_centred_cell() {
    let centred = json(&["qc", "--preset", "pnas-small"]);
    let zero = json(&["qc", "--preset", "pnas-small", "--inlet-offset", "0mm"]);
    assert_eq!(zero["critical_flux"], centred["critical_flux"]);
    assert_eq!(zero["inlet_offset"]["offset_ratio"], 0.0);
    refused(
        &["qc", "--preset", "pnas-small", "--inlet-offset", "-1mm"],
        2,
        &["inlet-offset", "must be zero or greater"],
    );
}

/// `--samples` without a tolerance says what is wrong in plain words, naming the flag.
#[test]
fn samples_without_a_tolerance_say_so_in_one_line() {
    let e = refused(
        &[
            "simulate",
            "--preset",
            "pnas-small",
            "--flux",
            "30mL/min",
            "--samples",
            "1000",
        ],
        2,
        &["samples: draws designs within the tolerances: give at least one --tol"],
    );
    assert!(!e.contains("missing; give"), "{e}");
}

/// Near the cusp the refusal says how close the slab is to kappa* and how far the shift
/// table reaches there (G/K = 3.220e-4 is 93.4 % of kappa* = 3.449e-4 at A = 10, not
/// "within 3 %").
#[test]
fn a_slab_near_the_cusp_is_refused_with_its_true_distance_from_it() {
    let e = refused(
        &[
            "qc",
            "--preset",
            "pnas-small",
            "--depth",
            "3mm",
            "--modulus",
            "660kPa",
            "--bulk-modulus",
            "2.05GPa",
        ],
        2,
        &[
            "G/K = 3.220e-4 is 93.4 % of kappa*",
            "= 3.449e-4",
            "the shift table reaches",
        ],
    );
    assert!(!e.contains("within 3 %"), "{e}");
}

/// A second root of the radius inside the inlet port (R_o = 1.25 mm against the default
/// 1.5 mm port) is not offered: `qc` itself refuses such a cell.
#[test]
fn size_offers_no_radius_inside_the_inlet_port() {
    let a = [
        "size",
        "radius",
        "--target",
        "25mL/min",
        "--preset",
        "pnas-small",
        "--gap",
        "95um",
    ];
    let v = json(&a);
    assert_eq!(
        v["solved_for"]["alternatives"],
        serde_json::json!([]),
        "{v}"
    );
    assert!(!out(&succeeds(&a)).contains("another solution"));
    refused(
        &[
            "qc",
            "--preset",
            "pnas-small",
            "--gap",
            "95um",
            "--radius",
            "1.2485mm",
        ],
        2,
        &["inlet-radius"],
    );
}

/// A message quotes its numbers rounded: the flux ratio above the time-current table is
/// 25.0 not the raw float; and up to 20 Q_c (the table's last overload) the time to choke
/// is given, the warning's "under the operating point" then true.
#[test]
fn the_time_to_choke_note_quotes_the_ratio_rounded() {
    let q = |flux: &str| out(&succeeds(&["qc", "--preset", "pnas-small", "--flux", flux]));
    let text = q("200mL/min");
    assert!(text.contains("time to choke  3.7263 ms ± "), "{text}");
    assert!(!text.contains("no time to choke"), "{text}");
    assert!(
        text.contains("its time to choke is under the operating point"),
        "{text}"
    );
    let text = q("750mL/min");
    assert!(
        text.contains("flux ratio Q/Q_c = 26.4971 is not in [1.001, 20]"),
        "{text}"
    );
    assert!(!text.contains("26.49706"), "{text}");
    assert!(
        !text.contains("its time to choke is under the operating point"),
        "{text}"
    );
}

/// `--youngs-modulus E` is `--modulus E=...`: the same design, the conversion in the
/// notes; with `--modulus` too it is refused.
#[test]
fn a_youngs_modulus_is_taken_with_the_slabs_poisson_ratio() {
    let base = [
        "qc",
        "--preset",
        "pnas-small",
        "--poisson",
        "0.4999",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        let v: serde_json::Value = serde_json::from_str(&out(&succeeds(&a))).unwrap();
        v
    };
    let flag = with(&["--youngs-modulus", "2.64kPa"]);
    let field = with(&["--modulus", "E=2.64kPa"]);
    assert_eq!(flag["critical_flux"], field["critical_flux"]);
    let g = 2640.0 / (2.0 * 1.4999);
    let q = with(&["--modulus", &format!("{g}Pa")]);
    let (a, b) = (
        flag["critical_flux"]["value"].as_f64().unwrap(),
        q["critical_flux"]["value"].as_f64().unwrap(),
    );
    assert!((a / b - 1.0).abs() < 1e-12, "{a} vs {b}");
    let notes = flag["notes"].to_string();
    assert!(
        notes.contains("Young's modulus E = 2640.0 Pa with nu = 0.4999"),
        "{notes}"
    );
    refused(
        &[
            "qc",
            "--preset",
            "pnas-small",
            "--modulus",
            "880Pa",
            "--youngs-modulus",
            "2kPa",
        ],
        2,
        &["youngs-modulus"],
    );
}

/// The fluxes of one block share a unit: the rated and guaranteed-choke fluxes in the
/// unit of the band's top, every sampled figure in the unit of the sampled maximum (not
/// `19.212 µL/min` beside `0.33117 mL/min`).
#[test]
fn the_tolerance_blocks_fluxes_share_one_unit() {
    let text = out(&succeeds(&[
        "qc",
        "--radius",
        "10mm",
        "--depth",
        "1mm",
        "--gap",
        "20um",
        "--modulus",
        "sylgard527",
        "--viscosity",
        "water@25C",
        "--tol",
        "gap=5um",
        "--samples",
        "200",
    ]));
    for label in [
        "rated flux (no device chokes below it)",
        "guaranteed choke above",
        "percentiles",
    ] {
        let line = text.lines().find(|l| l.contains(label)).unwrap_or_default();
        assert!(
            line.contains("mL/min") && !line.contains("µL/min"),
            "{line}"
        );
    }
}

/// A tolerance's range is given in its nominal value's unit: a viscosity of 97 mPa.s
/// with 5 mPa.s either side reads `92.077 .. 102.08 mPa.s`, not in Pa.s.
#[test]
fn a_tolerance_range_reads_in_its_nominal_values_unit() {
    let text = out(&succeeds(&[
        "qc",
        "--preset",
        "pnas-small",
        "--viscosity",
        "glycerol:85%@22C",
        "--tol",
        "viscosity=5mPa.s",
    ]));
    assert!(text.contains("viscosity  92.077 .. 102.08 mPa.s"), "{text}");
}
