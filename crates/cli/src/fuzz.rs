//! The argument parser and the query layer fuzzed in process (no process per
//! case): random argument lists of every command, with valid, extreme and garbage values.
//! Invariants: nothing panics; a refused command line is one line; a design query
//! (`qc`, `size`) either fails with one line that names an argument, or succeeds with a
//! finite, consistent report (Q_c > 0, the band contains Q_c, no null where a number is
//! promised in the JSON).
//!
//! CI runs a bounded number of cases; a long run is
//! `SOFTFUSE_FUZZ_CASES=1000000 cargo test --release -p softfuse-cli --bin softfuse fuzz`.

use super::*;
use proptest::prelude::*;
use softfuse_app::inputs::DesignInputs;

/// 2,000 cases from a fixed seed in CI (reproducible); `SOFTFUSE_FUZZ_CASES` for a long
/// run from a random seed (printed by proptest on failure).
fn config() -> ProptestConfig {
    match std::env::var("SOFTFUSE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        Some(cases) => ProptestConfig::with_cases(cases),
        None => ProptestConfig {
            rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_215),
            ..ProptestConfig::with_cases(2000)
        },
    }
}

/// Values a user might give a design flag: good ones, extremes, unit mistakes, garbage.
fn value() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        Just("1".to_string()),
        Just("0".to_string()),
        Just("-3".to_string()),
        Just("1e308".to_string()),
        Just("1e-320".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        (-12i32..13, 1u32..999).prop_map(|(e, m)| format!("{m}e{e}")),
        (0.0f64..1000.0).prop_map(|x| format!("{x}")),
    ];
    let unit = prop::sample::select(vec![
        "", "m", "mm", "um", "µm", "nm", "Pa", "kPa", "MPa", "GPa", "Pa.s", "mPa.s", "cP",
        "mL/min", "uL/s", "m^3/s", "L/h", "kg/m^3", "g/mL", "s", "ms", "min", "%", "furlong",
    ]);
    prop_oneof![
        6 => (number, unit).prop_map(|(n, u)| format!("{n}{u}")),
        1 => prop::sample::select(vec![
            "water", "glycerol", "glycerol:85%@22C", "glycerol:0.85@22C+-2C", "water@25C",
            "sylgard527", "sylgard184-65c", "nu=0.4999", "incompressible", "0.4999",
        ]).prop_map(String::from),
        1 => "\\PC{0,12}",
        1 => "[ -~]{0,16}",
    ]
}

fn tolerance() -> impl Strategy<Value = String> {
    (
        prop::sample::select(vec![
            "gap",
            "depth",
            "radius",
            "modulus",
            "viscosity",
            "bulk-modulus",
            "poisson",
            "q",
        ]),
        prop::sample::select(vec!["=", "=±", "=+-", ":", ""]),
        value(),
    )
        .prop_map(|(n, sep, v)| format!("{n}{sep}{v}"))
}

/// One flag with its value (or alone).
fn flag() -> impl Strategy<Value = Vec<String>> {
    let design = prop::sample::select(vec![
        "--radius",
        "--depth",
        "--gap",
        "--modulus",
        "--viscosity",
        "--flux",
        "--inlet-radius",
        "--density",
        "--bulk-modulus",
        "--poisson",
        "--target",
        "--mesh",
        "--aspect",
        "--flux-ratio",
        "--ratios",
        "--choke-gap",
        "--end-time",
        "--pressure-drop",
        "--units",
        "--levels",
        "--max-bulge",
        "--compressibility",
        "--far-field",
        "--threads",
    ]);
    prop_oneof![
        8 => (design, value()).prop_map(|(f, v)| vec![f.to_string(), v]),
        2 => tolerance().prop_map(|t| vec!["--tol".to_string(), t]),
        1 => prop::sample::select(vec![
            "pnas-small", "pnas-glycerol-a4", "pnas-glycerol-a8.57", "pnas-huge", "",
        ]).prop_map(|p| vec!["--preset".to_string(), p.to_string()]),
        1 => prop::sample::select(vec!["--json", "--csv", "--no-error", "--timing", "--help", "-x", "--"])
            .prop_map(|f| vec![f.to_string()]),
    ]
}

fn command() -> impl Strategy<Value = Vec<String>> {
    prop::sample::select(vec![
        "qc",
        "size gap",
        "size modulus",
        "size viscosity",
        "size depth",
        "size radius",
        "size thickness",
        "verify",
        "profile",
        "fold",
        "branch",
        "convergence",
        "simulate",
        "characteristic",
        "critical-compressibility",
        "surrogate",
        "table",
        "sweep",
        "plot constant",
        "plot tolerance",
        "report",
        "nonsense",
    ])
    .prop_map(|c| c.split(' ').map(String::from).collect())
}

/// A design flag with a plausible value (scaled by a random factor) or any value.
fn design_flag() -> impl Strategy<Value = Vec<String>> {
    let plausible = prop::sample::select(vec![
        ("--radius", "mm", 30.0),
        ("--depth", "mm", 2.0),
        ("--gap", "um", 100.0),
        ("--modulus", "Pa", 880.0),
        ("--viscosity", "mPa.s", 1.0),
        ("--flux", "mL/min", 20.0),
        ("--inlet-radius", "mm", 1.5),
        ("--density", "kg/m^3", 1000.0),
        ("--bulk-modulus", "GPa", 1.0),
    ]);
    prop_oneof![
        4 => (plausible, -3.0f64..3.0).prop_map(|((f, u, v), e)| {
            vec![f.to_string(), format!("{:.4}{u}", v * 10f64.powf(e))]
        }),
        1 => (prop::sample::select(vec![
            "--radius", "--depth", "--gap", "--modulus", "--viscosity", "--flux",
            "--inlet-radius", "--density", "--bulk-modulus", "--poisson",
        ]), value()).prop_map(|(f, v)| vec![f.to_string(), v]),
        1 => tolerance().prop_map(|t| vec!["--tol".to_string(), t]),
        1 => prop::sample::select(vec![
            "gap=5um", "modulus=10%", "gap=±5um,modulus=10%", "viscosity=water", "depth=1%",
            "gap=normal:2um", "modulus=normal:5%", "radius=uniform:1mm", "gap=normal:60um",
        ]).prop_map(|t| vec!["--tol".to_string(), t.to_string()]),
        1 => prop::sample::select(vec!["0", "1", "99", "100", "400", "-3", "many"])
            .prop_map(|n| vec!["--samples".to_string(), n.to_string()]),
    ]
}

/// `qc` or `size <parameter> --target Q` with design flags only: the query layer.
fn design_list() -> impl Strategy<Value = Vec<String>> {
    let cmd = prop::sample::select(vec![
        "qc",
        "size gap",
        "size modulus",
        "size viscosity",
        "size depth",
        "size radius",
    ]);
    let target = prop_oneof![
        3 => (-2.0f64..2.0).prop_map(|e| format!("{:.4}mL/min", 25.0 * 10f64.powf(e))),
        1 => value(),
    ];
    (
        cmd,
        prop::sample::select(vec![
            "pnas-small",
            "pnas-glycerol-a4",
            "pnas-glycerol-a8.57",
            "pnas-huge",
        ]),
        target,
        prop::collection::vec(design_flag(), 0..5),
    )
        .prop_map(|(cmd, preset, target, flags)| {
            let mut args = vec!["softfuse".to_string()];
            args.extend(cmd.split(' ').map(String::from));
            if cmd.starts_with("size") {
                args.extend(["--target".to_string(), target]);
            }
            args.extend(["--preset".to_string(), preset.to_string()]);
            args.extend(flags.into_iter().flatten());
            args
        })
}

/// Any command with any flags: the argument parser.
fn any_list() -> impl Strategy<Value = Vec<String>> {
    (
        command(),
        any::<bool>(),
        prop::collection::vec(flag(), 0..8),
    )
        .prop_map(|(cmd, preset, flags)| {
            let mut args = vec!["softfuse".to_string()];
            args.extend(cmd);
            if preset {
                args.extend(["--preset".to_string(), "pnas-small".to_string()]);
            }
            args.extend(flags.into_iter().flatten());
            args
        })
}

fn argument_list() -> impl Strategy<Value = Vec<String>> {
    prop_oneof![2 => design_list(), 1 => any_list()]
}

/// Every name an error may name: the flags and the design's fields.
const NAMES: &[&str] = &[
    "radius",
    "depth",
    "gap",
    "modulus",
    "viscosity",
    "flux",
    "tol",
    "target",
    "bulk-modulus",
    "poisson",
    "inlet-radius",
    "density",
    "preset",
    "slab",
    "aspect",
    "samples",
];

/// Keys whose JSON value may be null (the report's optional parts).
const OPTIONAL: &[&str] = &[
    "solved_for",
    "operating_point",
    "tolerance",
    "verification",
    "transient",
    "time_flux_curve",
    "preset",
    "fluid",
    "material",
    "mixture",
    "range",
    "min_gap",
    "choke_time",
    "choke_time_error",
    "choke_time_scaled",
    "choke_time_note",
    "trip",
    "trip_note",
    "min_gap_error",
    "bulge_height",
    "slab_tolerance",
    "kappa_star",
    "shift",
    "shift_error",
    "bulk_modulus",
    "poisson",
    "density",
    "choke_probability",
    "choke_probability_range",
];

fn nulls(v: &serde_json::Value, key: &str, found: &mut Vec<String>) {
    match v {
        serde_json::Value::Null if !OPTIONAL.contains(&key) => found.push(key.to_string()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| nulls(x, key, found)),
        serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| nulls(x, k, found)),
        _ => {}
    }
}

fn check_query(
    args: &DesignInputs,
    solve: Option<(softfuse_design::Param, &str)>,
) -> Result<(), TestCaseError> {
    let outcome = args.query(solve).and_then(|q| {
        softfuse_design::evaluate(&q, softfuse_design::surrogate::Surrogates::embedded())
    });
    match outcome {
        Err(e) => {
            let m = e.to_string();
            prop_assert!(
                !m.contains('\n') && !m.chars().any(char::is_control),
                "{m:?}"
            );
            prop_assert!(
                NAMES.iter().any(|n| m.contains(n)),
                "names no argument: {m}"
            );
        }
        Ok(ev) => {
            let q = ev.cutoff.critical_flux;
            prop_assert!(q.is_finite() && q > 0.0, "Q_c = {q}");
            if let Some(b) = &ev.band {
                let (lo, hi) = (b.critical_flux_min, b.critical_flux_max);
                prop_assert!(lo.is_finite() && hi.is_finite() && lo > 0.0);
                prop_assert!(
                    lo <= q * (1.0 + 1e-12) && q <= hi * (1.0 + 1e-12),
                    "{lo} {q} {hi}"
                );
            }
            if let Some(z) = &ev.sampled {
                prop_assert_eq!(z.outside_band, 0, "a sample outside the worst case");
                prop_assert!(z.mean.is_finite() && z.std_dev.is_finite() && z.std_dev >= 0.0);
                let p: Vec<f64> = z.percentiles.iter().map(|p| p.1).collect();
                prop_assert!(p.windows(2).all(|w| w[0] <= w[1]), "percentiles {p:?}");
                prop_assert!(z.min <= p[0] && p[p.len() - 1] <= z.max);
                for i in &z.sensitivity {
                    prop_assert!((0.0..=1.0).contains(&i.first_order), "{i:?}");
                }
            }
            let json =
                serde_json::to_value(&ev.report).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut found = Vec::new();
            nulls(&json, "", &mut found);
            prop_assert!(
                found.is_empty(),
                "null where a number is promised: {found:?}"
            );
            // The human text never shows a non-number either.
            let text = design_cli::text(&ev.report, args.units.system(), "fuzz")
                .replace("(A = inf)", "(the 2D limit)");
            // (`A = inf` is the 2D limit's name, quoted in a warning: a number is never inf.)
            for bad in ["NaN", "= inf", "inf ±", "± inf", "-inf", "null"] {
                prop_assert!(!text.contains(bad), "`{bad}` in\n{text}");
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn argument_lists_parse_or_fail_in_one_line_and_queries_are_consistent(args in argument_list()) {
        match Cli::try_parse_from(&args) {
            Err(e) => {
                use clap::error::ErrorKind;
                if !matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand) {
                    let line = clap_error_line(&e);
                    prop_assert!(!line.contains('\n') && !line.is_empty(), "{line:?}");
                    prop_assert!(!line.chars().any(char::is_control), "{line:?}");
                }
            }
            Ok(cli) => match &cli.command {
                Command::Qc(a) => check_query(&a.design, None)?,
                Command::Size(a) => {
                    if let Some(p) = a.parameter.param() {
                        check_query(&a.design, Some((p, a.target.as_str())))?;
                    }
                }
                _ => {}
            },
        }
    }
}

/// The generator is not vacuous: of 2,000 deterministic argument lists, some fail to
/// parse, some parse into queries that fail, and some evaluate to a report.
#[test]
fn the_fuzz_reaches_every_path() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = argument_list();
    let (mut refused, mut failed, mut evaluated) = (0, 0, 0);
    for _ in 0..2000 {
        let args = strategy.new_tree(&mut runner).expect("a value").current();
        match Cli::try_parse_from(&args) {
            Err(_) => refused += 1,
            Ok(cli) => {
                let outcome = match &cli.command {
                    Command::Qc(a) => Some(a.design.query(None)),
                    Command::Size(a) => a
                        .parameter
                        .param()
                        .map(|p| a.design.query(Some((p, a.target.as_str())))),
                    _ => None,
                };
                match outcome.map(|q| {
                    q.and_then(|q| {
                        softfuse_design::evaluate(
                            &q,
                            softfuse_design::surrogate::Surrogates::embedded(),
                        )
                    })
                }) {
                    Some(Ok(_)) => evaluated += 1,
                    Some(Err(_)) => failed += 1,
                    None => {}
                }
            }
        }
    }
    eprintln!("refused {refused}, failed {failed}, evaluated {evaluated}");
    assert!(
        refused > 200 && failed > 200 && evaluated > 200,
        "refused {refused}, failed {failed}, evaluated {evaluated}"
    );
}
