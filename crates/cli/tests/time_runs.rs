//! The time runs (`simulate`, `characteristic`) take a design in units
//! and answer in seconds and the user's fluxes; the scaled mode (`--aspect`) has flag
//! names that cannot be confused with the design's. Each design-mode figure is checked
//! against the scaled run it must equal and against the scales computed here by hand.

mod common;

use common::{refused, stdout, succeeds};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&stdout(&succeeds(args))).expect("stdout is one JSON object")
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// pnas-small: R_o = 30 mm, d = 2 mm, b = 100 µm, G = 880 Pa, mu = 1 mPa.s, so A = 15 and
/// t* = 12 mu d^3/(G b^3) = 12e-3 * 8e-9 / (880 * 1e-12) s.
const T_STAR: f64 = 12e-3 * 8e-9 / (880.0 * 1e-12);

#[test]
fn a_design_run_is_the_scaled_run_in_seconds() {
    let d = json(&[
        "simulate",
        "--preset",
        "pnas-small",
        "--flux-ratio",
        "1.2",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let run = &d["run"];
    assert!(close(run["time_scale"].as_f64().unwrap(), T_STAR, 1e-12));
    assert_eq!(run["outcome"]["kind"], "choked");
    let scaled = json(&[
        "simulate",
        "--aspect",
        "15",
        "--flux-ratio",
        "1.2",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let t_scaled = scaled["outcome"]["choke_time"].as_f64().unwrap();
    let t = run["outcome"]["choke_time"].as_f64().unwrap();
    assert!(close(t, t_scaled * T_STAR, 1e-12), "{t} vs {t_scaled} t*");
    // One sample type: the design's steps are the scaled run's, field by field in SI
    // (times in t*, gaps and the deflection in b = 100 um, distances in d = 2 mm).
    let (ours, theirs) = (
        run["samples"].as_array().unwrap(),
        scaled["samples"].as_array().unwrap(),
    );
    assert_eq!(ours.len(), theirs.len());
    for (s, p) in ours.iter().zip(theirs).step_by(37) {
        let keys = |v: &Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        assert_eq!(keys(s), keys(p), "the same fields");
        for (key, scale) in [
            ("time", T_STAR),
            ("step_size", T_STAR),
            ("min_gap", 1e-4),
            ("min_gap_distance_from_rim", 2e-3),
            ("rate", 1e-4 / T_STAR),
        ] {
            let (si, dimensionless) = (s[key].as_f64().unwrap(), p[key].as_f64().unwrap());
            assert!(
                close(si, dimensionless * scale, 1e-12),
                "{key}: {si} vs {dimensionless}"
            );
        }
    }
    // The threshold is 1e-3 b = 100 nm.
    assert!(close(
        run["outcome"]["min_gap_threshold"].as_f64().unwrap(),
        1e-7,
        1e-12
    ));
    // At constant flux the injected volume is Q t at every step (the ratio is 1.2 times
    // the solver's Q_c, which the run reports).
    let q = run["flux"].as_f64().unwrap();
    let qc = run["critical_flux"].as_f64().unwrap();
    assert!(close(q, 1.2 * qc, 1e-12));
    for s in run["samples"]
        .as_array()
        .unwrap()
        .iter()
        .skip(1)
        .step_by(50)
    {
        let (t, v) = (s["time"].as_f64().unwrap(), s["injected"].as_f64().unwrap());
        assert!(
            close(v, q * t, 1e-9),
            "injected {v} m^3 at t = {t} s, Q = {q}"
        );
        let m = s["min_gap"].as_f64().unwrap();
        assert!(m > 0.0 && m <= 1e-4 * (1.0 + 1e-12), "min gap {m} m");
    }
}

#[test]
fn a_flux_in_units_runs_at_that_flux_and_reports_its_ratio() {
    let d = json(&[
        "simulate",
        "--preset",
        "pnas-small",
        "--flux",
        "20mL/min",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let run = &d["run"];
    let q = 20e-6 / 60.0;
    assert!(close(run["flux"].as_f64().unwrap(), q, 1e-12));
    // Q_c ~ 28.3 mL/min: below it the cell settles.
    assert_eq!(run["outcome"]["kind"], "steady");
    let ratio = run["flux_ratio"].as_f64().unwrap();
    assert!(close(
        ratio * run["critical_flux"].as_f64().unwrap(),
        q,
        1e-12
    ));
    assert!((0.6..0.8).contains(&ratio), "{ratio}");
    // The human output is in the designer's units.
    let text = stdout(&succeeds(&[
        "simulate",
        "--preset",
        "pnas-small",
        "--flux",
        "40mL/min",
        "--mesh",
        "coarse",
    ]));
    assert!(text.contains("Q = 40.000 mL/min"), "{text}");
    assert!(text.contains("CHOKED") && text.contains(" ms"), "{text}");
    assert!(!text.contains("t*]"), "{text}");
}

#[test]
fn a_pressure_drop_in_pascals_is_the_scaled_drop() {
    // G b/d = 880 * 1e-4 / 2e-3 = 44 Pa; the inlet 1.5 mm is 0.75 d.
    let d = json(&[
        "simulate",
        "--preset",
        "pnas-small",
        "--pressure-drop",
        "2.2kPa",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let scaled = json(&[
        "simulate",
        "--aspect",
        "15",
        "--scaled-pressure-drop",
        "50",
        "--scaled-inlet-radius",
        "0.75",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let run = &d["run"];
    assert_eq!(run["outcome"]["kind"], scaled["outcome"]["kind"]);
    let t = run["outcome"]["time"].as_f64().unwrap();
    let ts = scaled["outcome"]["time"].as_f64().unwrap();
    assert!(close(t, ts * T_STAR, 1e-12), "{t} vs {ts}");
    let r_used = run["inlet_radius_used"].as_f64().unwrap();
    let rs = scaled["supply"]["inlet_radius"].as_f64().unwrap();
    assert!(close(r_used, rs * 2e-3, 1e-12), "{r_used} vs {rs}");
}

#[test]
fn the_time_flux_curve_is_in_seconds_with_the_operating_point() {
    let d = json(&[
        "characteristic",
        "--preset",
        "pnas-small",
        "--flux",
        "40mL/min",
        "--ratios",
        "1.2,3",
        "--mesh",
        "coarse",
        "--json",
    ]);
    let c = &d["curve"];
    let points = c["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let qc = c["critical_flux"].as_f64().unwrap();
    let mut last = f64::INFINITY;
    for p in points {
        let t = p["choke_time"].as_f64().unwrap();
        let ts = p["choke_time_scaled"].as_f64().unwrap();
        assert!(close(t, ts * T_STAR, 1e-12));
        assert!(t < last, "time to choke falls with the flux");
        last = t;
        assert!(close(
            p["flux"].as_f64().unwrap(),
            p["flux_ratio"].as_f64().unwrap() * qc,
            1e-12
        ));
    }
    let op: Vec<&Value> = points.iter().filter(|p| p["operating"] == true).collect();
    assert_eq!(op.len(), 1);
    assert!(close(op[0]["flux"].as_f64().unwrap(), 40e-6 / 60.0, 1e-12));
    // The same overload in scaled mode gives the same t*.
    let s = json(&[
        "characteristic",
        "--aspect",
        "15",
        "--ratios",
        "3",
        "--mesh",
        "coarse",
        "--json",
    ]);
    assert!(close(
        s["points"][0]["choke_time"].as_f64().unwrap(),
        points[2]["choke_time_scaled"].as_f64().unwrap(),
        1e-12
    ));
    // An operating flux below the cutoff has no point, and says so.
    let text = stdout(&succeeds(&[
        "characteristic",
        "--preset",
        "pnas-small",
        "--flux",
        "20mL/min",
        "--ratios",
        "3",
        "--mesh",
        "coarse",
    ]));
    assert!(text.contains("does not choke"), "{text}");
    assert!(text.contains("t_choke [ms]"), "{text}");
}

#[test]
fn time_run_flags_cannot_be_confused() {
    for (args, needles) in [
        (
            &["simulate", "--preset", "pnas-small", "--flux", "30"][..],
            &["flux", "no unit"][..],
        ),
        (
            &[
                "simulate",
                "--preset",
                "pnas-small",
                "--flux-ratio",
                "2",
                "--end-time",
                "5",
            ],
            &["end-time", "no unit"],
        ),
        (
            &["simulate", "--aspect", "6", "--flux", "30mL/min"],
            &["--flux", "--aspect"],
        ),
        (
            &["simulate", "--aspect", "6", "--pressure-drop", "3kPa"],
            &["--pressure-drop", "--aspect"],
        ),
        (
            &["simulate", "--preset", "pnas-small", "--fsi-parameter", "3"],
            &["--aspect"],
        ),
        (
            &[
                "characteristic",
                "--preset",
                "pnas-small",
                "--tol",
                "gap=5um",
            ],
            &["--tol", "not used"],
        ),
        (
            &["simulate", "--preset", "pnas-small"],
            &["--flux", "--pressure-drop"],
        ),
        (
            &["simulate", "--radius", "3cm", "--flux-ratio", "2"],
            &["depth", "missing"],
        ),
        (
            &[
                "simulate",
                "--preset",
                "pnas-small",
                "--flux",
                "30mL/min",
                "--inlet-radius",
                "20mm",
            ],
            &["inlet-radius", "half the cell's radius"],
        ),
        (
            &[
                "characteristic",
                "--preset",
                "pnas-small",
                "--inlet-radius",
                "1mm",
            ],
            &["--inlet-radius", "not used"],
        ),
    ] {
        refused(args, 2, needles);
    }
}

/// The README's silicone design without its slab (its G/K = 2e-4 comes with
/// `--poisson 0.4999`).
const SILICONE: [&str; 6] = [
    "--preset",
    "pnas-small",
    "--gap",
    "95um",
    "--viscosity",
    "glycerol:85%@22C",
];

/// `cmd` followed by each group of arguments, as owned strings.
fn command(cmd: &str, groups: &[&[&str]]) -> Vec<String> {
    std::iter::once(cmd)
        .chain(groups.iter().flat_map(|g| g.iter().copied()))
        .map(str::to_string)
        .collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// A real silicone above its cutoff (G/K = 2e-4, 56 % of kappa*): `qc` says the cell trips
/// to a throttled state, `characteristic` gives the time to trip and that state (exit 0,
/// no error), and `simulate` settles in the same state with the same inlet pressure.
#[test]
fn a_compressible_slab_above_its_cutoff_trips_in_every_command() {
    let design = ["--poisson", "0.4999", "--flux", "0.3mL/min"];
    let with = |cmd: &str, extra: &[&str]| command(cmd, &[&SILICONE, &design, extra]);
    let args = strs;
    let qc = stdout(&succeeds(&args(&with("qc", &[]))));
    assert!(qc.contains("TRIPS") && !qc.contains("CHOKES"), "{qc}");
    let qc_json = json(&args(&with("qc", &["--json"])));
    assert_eq!(qc_json["operating_point"]["throttles"], true);

    let curve = json(&args(&with(
        "characteristic",
        &["--ratios", "1.5", "--json"],
    )));
    let points = curve["curve"]["points"].as_array().expect("points");
    let operating = points
        .iter()
        .find(|p| p["operating"] == true)
        .expect("the operating flux is a point");
    let throttled = &operating["throttled"];
    assert!(throttled.is_object(), "{operating}");
    let trip_time = operating["choke_time"].as_f64().unwrap();
    let settled = throttled["settle_time"].as_f64().unwrap();
    assert!(
        trip_time > 0.0 && trip_time < settled,
        "trip {trip_time} s, steady {settled} s"
    );

    let run = json(&args(&with("simulate", &["--json"])));
    let run = &run["run"];
    assert_eq!(run["outcome"]["kind"], "steady");
    let last = run["samples"].as_array().unwrap().last().unwrap().clone();
    let gap = throttled["min_gap"].as_f64().unwrap();
    let pressure = throttled["inlet_pressure"].as_f64().unwrap();
    assert!(
        close(last["min_gap"].as_f64().unwrap(), gap, 1e-6),
        "{last} vs {throttled}"
    );
    assert!(close(
        last["inlet_pressure"].as_f64().unwrap(),
        pressure,
        1e-6
    ));
    // The pressure is the throttled one: far above the rigid-gap estimate qc quotes.
    let rigid = qc_json["operating_point"]["inlet_pressure_rigid"]["value"]
        .as_f64()
        .unwrap();
    assert!(pressure > 3.0 * rigid, "{pressure} Pa vs rigid {rigid} Pa");
    let text = stdout(&succeeds(&args(&with("simulate", &[]))));
    assert!(text.contains("TRIPPED") && text.contains("p_in"), "{text}");
    // qc's throttled state is the trip surrogate's; verify solves it on the closure
    // meshes and finds the same within the bars.
    let trip = &qc_json["operating_point"]["trip"];
    let (sur_gap, sur_p) = (
        trip["min_gap"]["value"].as_f64().unwrap(),
        trip["inlet_pressure"]["value"].as_f64().unwrap(),
    );
    assert!(sur_gap > 0.0 && sur_p > rigid, "{trip}");
    let verified = json(&args(&with("verify", &["--json"])));
    let check = &verified["trip_check"];
    assert_eq!(check["agrees"], true, "{check}");
    assert!(
        check["reference_mesh"]
            .as_str()
            .unwrap()
            .contains("closure"),
        "{check}"
    );
    // The time run on the default mesh reads the same pressure within 3 %: the pressure
    // is the robust number (its minimum gap is not, on a mesh that does not resolve the
    // neck).
    assert!(
        close(pressure, sur_p, 0.03),
        "run {pressure} Pa vs surrogate {sur_p} Pa"
    );
}

/// The fuse's law of a full solve (`--full`): the branch through the trip as a table of
/// pressure against flux, in order open, unstable, throttled, and for an incompressible
/// slab open only up to where its branch turns back; it agrees with qc's reset.
#[test]
fn the_fuse_law_runs_open_unstable_throttled_and_agrees_with_the_other_commands() {
    let with = |extra: &[&str]| command("law", &[&SILICONE, &["--full"], extra]);
    let args = strs;
    let law = json(&args(&with(&["--poisson", "0.4999", "--json"])));
    let points = law["points"].as_array().expect("points");
    let parts: Vec<&str> = points.iter().map(|p| p["part"].as_str().unwrap()).collect();
    let first = |name: &str| parts.iter().position(|p| *p == name).expect(name);
    let (u, t) = (first("unstable"), first("throttled"));
    assert!(parts[..u].iter().all(|p| *p == "open"));
    assert!(parts[u..t].iter().all(|p| *p == "unstable"));
    assert!(parts[t..].iter().all(|p| *p == "throttled"));
    let f = |p: &Value, k: &str| p[k].as_f64().unwrap();
    // The pressure rises all along the branch; the flux rises on the stable parts.
    assert!(
        points
            .windows(2)
            .all(|w| f(&w[1], "pressure") > f(&w[0], "pressure"))
    );
    assert!(
        points[..u]
            .windows(2)
            .all(|w| f(&w[1], "flux") > f(&w[0], "flux"))
    );
    assert!(
        points[t..]
            .windows(2)
            .all(|w| f(&w[1], "flux") > f(&w[0], "flux"))
    );
    // The reset: qc's (the trip surrogate's) within its band.
    let qc = json(&strs(&command(
        "qc",
        &[
            &SILICONE,
            &["--poisson", "0.4999", "--flux", "0.3mL/min", "--json"],
        ],
    )));
    let trip = &qc["operating_point"]["trip"];
    let (reset, band) = (
        trip["reset_flux"]["value"].as_f64().unwrap(),
        trip["reset_flux_error"]["value"].as_f64().unwrap(),
    );
    let law_reset = law["reset_flux"].as_f64().unwrap();
    assert!(
        (law_reset - reset).abs() <= band + 2e-3 * reset,
        "{law_reset} vs {reset} ± {band}"
    );
    // The CSV has every point.
    let csv = stdout(&succeeds(&args(&with(&["--poisson", "0.4999", "--csv"]))));
    assert_eq!(csv.lines().count(), points.len() + 1);
    assert!(csv.starts_with(
        "part,flux_m3_s,flux_ratio,pressure_Pa,min_gap_m,flux_err_m3_s,pressure_err_Pa,min_gap_err_m\n"
    ));
    // An incompressible slab: no reset, and the trace says why it ends.
    let hard = json(&args(&with(&["--json"])));
    assert!(hard["reset_flux"].is_null(), "{}", hard["reset_flux"]);
    // (Its branch turns back again below the cutoff: by the bulge parameter, or where the
    // flux parameter finds no state beyond the second turn.)
    let why = hard["stopped"].as_str().unwrap();
    assert!(
        why.contains("turns back") || why.contains("no steady state"),
        "{why}"
    );
    let top = hard["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["flux_ratio"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(
        top < 1.0 + 1e-9,
        "nothing above the incompressible cutoff: {top}"
    );
    refused(&args(&with(&["--flux", "1mL/min"])), 2, &["--flux", "law"]);
    // The figure: written where asked, with the loop's close-up.
    let dir = std::env::temp_dir().join(format!("softfuse-law-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let svg = dir.join("law.svg");
    let path = svg.to_string_lossy().to_string();
    succeeds(&args(&with(&["--poisson", "0.4999", "--plot", &path])));
    let text = std::fs::read_to_string(&svg).expect("the figure was written");
    assert!(
        text.contains("hysteresis loop") && text.contains("reset Q_r"),
        "svg"
    );
    refused(&args(&with(&["--plot", "law.txt"])), 2, &["plot"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The fuse's law served by the surrogates (the default): the open branch from 0 to the
/// fold, the reset and the throttled branch, each point with its band; the full solve's
/// trace (on the closure mesh) passes within the bands at every tabulated flux ratio.
/// An incompressible slab's law ends at its cutoff and says why; an off-centre inlet is
/// refused.
#[test]
fn the_surrogate_law_is_the_full_solves_within_its_bands() {
    let law = |extra: &[&str]| json(&strs(&command("law", &[&SILICONE, extra, &["--json"]])));
    let served = law(&["--poisson", "0.4999", "--inlet-radius", "1.5mm"]);
    let full = law(&[
        "--poisson",
        "0.4999",
        "--inlet-radius",
        "1.5mm",
        "--full",
        "--mesh",
        "default-closure",
    ]);
    assert_eq!(served["source"], "surrogate");
    let f = |p: &Value, k: &str| p[k].as_f64().unwrap();
    let pts = served["points"].as_array().expect("points");
    let trace = full["points"].as_array().expect("points");
    let mut checked = 0;
    for p in pts {
        let (part, q) = (p["part"].as_str().unwrap(), f(p, "flux_ratio"));
        // The full trace at the same Q/Q_c on the same part, linearly between its points.
        let along: Vec<&Value> = trace.iter().filter(|t| t["part"] == part).collect();
        let Some(w) = along.windows(2).find(|w| {
            let (a, b) = (f(w[0], "flux_ratio"), f(w[1], "flux_ratio"));
            a.min(b) <= q && q <= a.max(b) && a != b
        }) else {
            continue;
        };
        let (a, b) = (f(w[0], "flux_ratio"), f(w[1], "flux_ratio"));
        let x = (q - a) / (b - a);
        let p_full = f(w[0], "pressure") + x * (f(w[1], "pressure") - f(w[0], "pressure"));
        let band = f(p, "pressure_error");
        assert!(
            (f(p, "pressure") - p_full).abs() <= band,
            "{part} at {q}: {} ± {band} vs full {p_full}",
            f(p, "pressure")
        );
        checked += 1;
    }
    assert!(checked >= 15, "{checked} points compared");
    let parts: Vec<&str> = pts.iter().map(|p| p["part"].as_str().unwrap()).collect();
    let t = parts
        .iter()
        .position(|p| *p == "throttled")
        .expect("throttled");
    assert!(
        parts[..t].iter().all(|p| *p == "open") && parts[t..].iter().all(|p| *p == "throttled")
    );
    assert!(served["note"].as_str().unwrap().contains("unstable"));
    // The incompressible slab: open only, up to its cutoff, and why.
    let hard = law(&[]);
    assert!(hard["reset_flux"].is_null());
    let hp = hard["points"].as_array().unwrap();
    assert!(hp.iter().all(|p| p["part"] == "open"));
    assert!((f(hp.last().unwrap(), "flux_ratio") - 1.0).abs() < 1e-12);
    assert!(hard["note"].as_str().unwrap().contains("chokes"));
    refused(
        &strs(&command("law", &[&SILICONE, &["--inlet-offset", "3mm"]])),
        2,
        &["--inlet-offset", "centred"],
    );
    refused(
        &strs(&command("law", &[&SILICONE, &["--max-ratio", "0.5"]])),
        2,
        &["--max-ratio"],
    );
}
