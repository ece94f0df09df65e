//! Fuzz of the unit parser and the tolerance parser: random byte strings, random mixes
//! of digits, signs, exponents and unit fragments, and mutations of valid inputs. Every
//! input must give a positive finite SI value or a one-line error naming the field;
//! never a panic, never NaN. proptest draws the inputs (failures shrink to a minimal
//! string and their seeds persist in `proptest-regressions/`, so they replay).

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use proptest::prelude::*;
use proptest::sample::{Index, select};
use softfuse_design::Param;
use softfuse_design::calc::parse_tolerance;
use softfuse_design::query::parse_field;
use softfuse_design::units::{Kind, parse};

const FRAGMENTS: &[&str] = &[
    "0", "1", "2", "5", "9", ".", "-", "+", "e", "E", "e-", "e+", " ", "  ", "m", "mm", "um", "µm",
    "μm", "nm", "cm", "Pa", "kPa", "MPa", "bar", "psi", "Pa.s", "Pa*s", "mPa.s", "cP", "P",
    "m^3/s", "mL/min", "ml/min", "uL/s", "L/min", "mL/h", "/", "^", "*", "%", "=", "gap",
    "modulus", "inf", "NaN", "\u{0}", "\t", "\n", "é", "😀", "1e308", "1e-320",
];

const KINDS: [Kind; 5] = [
    Kind::Length,
    Kind::Pressure,
    Kind::Viscosity,
    Kind::Flux,
    Kind::Density,
];

fn check(kind: Kind, text: &str) -> Result<(), TestCaseError> {
    match parse("field", kind, text) {
        Ok(v) => prop_assert!(v.is_finite() && v > 0.0, "{text:?} -> {v}"),
        Err(e) => {
            let m = e.to_string();
            prop_assert!(m.starts_with("field: "), "{text:?}: {m}");
            prop_assert!(!m.contains('\n') && m.len() < 400, "{text:?}: {m}");
        }
    }
    Ok(())
}

fn kind() -> impl Strategy<Value = Kind> {
    select(KINDS.to_vec())
}

/// Concatenations of one to six fragments.
fn soup() -> impl Strategy<Value = String> {
    proptest::collection::vec(select(FRAGMENTS), 1..7).prop_map(|v| v.concat())
}

const VALID: &[&str] = &[
    "100um",
    "0.1 mm",
    "880Pa",
    "1.2 kPa",
    "1 mPa.s",
    "0.5 Pa*s",
    "20 mL/min",
    "3.3e-7 m^3/s",
];

/// A valid input with one character deleted, duplicated or replaced by a fragment's
/// first character.
fn mutation() -> impl Strategy<Value = String> {
    (select(VALID), any::<Index>(), 0..3u8, select(FRAGMENTS)).prop_map(|(v, i, op, frag)| {
        let mut m: Vec<char> = v.chars().collect();
        let i = i.index(m.len());
        match op {
            0 => {
                m.remove(i);
            }
            1 => m.insert(i, m[i]),
            _ => m[i] = frag.chars().next().unwrap_or('x'),
        }
        m.into_iter().collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn fragment_soups_never_panic_or_give_nan(kind in kind(), s in soup()) {
        check(kind, &s)?;
    }

    #[test]
    fn raw_bytes_never_panic_or_give_nan(
        kind in kind(),
        bytes in proptest::collection::vec(any::<u8>(), 0..24),
    ) {
        check(kind, &String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutations_of_valid_inputs_never_panic_or_give_nan(kind in kind(), s in mutation()) {
        check(kind, &s)?;
    }

    /// Tolerances and material-aware fields on the same soups.
    #[test]
    fn tolerances_and_fields_never_panic_or_give_nan(s in soup(), p in select(Param::ALL.to_vec())) {
        let _ = parse_tolerance(&s);
        if let Ok(f) = parse_field(p, &s) {
            prop_assert!(f.value.is_finite() && f.value > 0.0, "{s:?}");
        }
    }
}

/// The soups do contain valid quantities: over a fixed sample (proptest's deterministic
/// runner) the fuzz reaches the accepting paths, not only the refusals.
#[test]
fn the_soups_reach_the_accepting_paths() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let mut accepted = 0;
    for _ in 0..20_000 {
        let k = kind().new_tree(&mut runner).unwrap().current();
        let s = soup().new_tree(&mut runner).unwrap().current();
        accepted += usize::from(parse("field", k, &s).is_ok());
    }
    eprintln!("unit parser fuzz: {accepted} of 20000 soups accepted");
    assert!(accepted > 20, "{accepted}");
}

/// A channel-fuse input: a plausible value times 10^U(-0.6, 0.6) or 10^U(-3, 3) with its
/// unit, or a fragment mix.
fn channel_value(unit: &'static str, nominal: f64) -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (-0.6f64..0.6).prop_map(move |e| format!("{:.4}{unit}", nominal * 10f64.powf(e))),
        2 => (-3.0f64..3.0).prop_map(move |e| format!("{:.4}{unit}", nominal * 10f64.powf(e))),
        1 => proptest::collection::vec(select(FRAGMENTS), 0..6).prop_map(|v| v.concat()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("SOFTFUSE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(2000)
    ))]

    /// Every channel design parses and gives a finite positive cutoff with a band, or a
    /// one-line error naming the field or the channel; never a panic, never NaN.
    #[test]
    fn channel_designs_give_a_cutoff_or_one_line(
        length in channel_value("mm", 16.0),
        width in channel_value("mm", 40.0),
        depth in channel_value("mm", 2.0),
        gap in channel_value("um", 60.0),
        modulus in prop_oneof![3 => channel_value("Pa", 880.0), 1 => select(vec!["sylgard527", "sylgard184"]).prop_map(String::from)],
        viscosity in prop_oneof![3 => channel_value("mPa.s", 1.0), 1 => select(vec!["water", "glycerol:85%@22C"]).prop_map(String::from)],
        target_exponent in -2.0f64..2.0,
        sized in select(vec!["gap", "modulus", "viscosity", "depth", "channel-width", "channel-length"]),
        tol in select(vec!["gap=2um", "channel-width=5%", "depth=normal:0.05mm", "modulus=200%", "length=1km", "gap"]),
    ) {
        use softfuse_design::channel::{ChannelDesign, ChannelText};
        let text = ChannelText {
            length: Some(&length),
            width: Some(&width),
            depth: Some(&depth),
            gap: Some(&gap),
            modulus: Some(&modulus),
            viscosity: Some(&viscosity),
        };
        let one_line = |m: String| -> Result<(), TestCaseError> {
            prop_assert!(!m.contains('\n') && !m.is_empty() && m.len() < 600, "{m}");
            Ok(())
        };
        match ChannelDesign::parse(&text) {
            Err(e) => one_line(e.to_string())?,
            Ok(d) => {
                let s = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
                    .as_ref()
                    .unwrap();
                match d.cutoff(s) {
                    Ok(c) => {
                        prop_assert!(c.cutoff.is_finite() && c.cutoff > 0.0, "{c:?}");
                        prop_assert!(c.cutoff_error.is_finite() && c.cutoff_error > 0.0, "{c:?}");
                        prop_assert!(c.constant.c_crit > 1.0 && c.constant.c_crit < 5.0, "{c:?}");
                    }
                    Err(e) => {
                        let m = e.to_string();
                        prop_assert!(m.starts_with("channel: "), "{m}");
                        one_line(m)?;
                    }
                }
                // Sizing any input for a target: every solution reproduces it, or one line.
                use softfuse_design::channel_size::ChannelParam;
                let target = 1.4e-6 / 60.0 * 10f64.powf(target_exponent);
                let param = ChannelParam::parse(sized).expect("a channel input");
                match d.size(param, target, s) {
                    Ok(sizing) => {
                        prop_assert!(!sizing.solutions.is_empty());
                        for sol in &sizing.solutions {
                            prop_assert!(sol.value.is_finite() && sol.value > 0.0, "{sol:?}");
                            prop_assert!(!sol.band.is_nan(), "{sol:?}");
                            prop_assert!(((sol.cutoff.cutoff - target) / target).abs() < 1e-6, "{sol:?}");
                        }
                    }
                    Err(e) => one_line(e.to_string())?,
                }
                // The worst case over a tolerance: a band around the nominal cutoff, or one line.
                use softfuse_design::channel_tolerance::{channel_tolerance_band, parse_channel_tolerance};
                match parse_channel_tolerance(tol, &d).and_then(|t| channel_tolerance_band(&d, &[t], s)) {
                    Ok(b) => {
                        prop_assert!(b.rated_flux <= b.cutoff_min.cutoff && b.cutoff_min.cutoff <= b.cutoff_max.cutoff);
                        prop_assert!(b.cutoff_max.cutoff <= b.guaranteed_choke_flux && b.rated_flux.is_finite());
                        if let Ok(c) = d.cutoff(s) {
                            prop_assert!(b.cutoff_min.cutoff <= c.cutoff && c.cutoff <= b.cutoff_max.cutoff);
                        }
                    }
                    Err(e) => one_line(e.to_string())?,
                }
            }
        }
    }
}

/// The channel fuzz is not vacuous: of 2,000 deterministic designs, some fail to parse,
/// some are refused by the channel table, and some get a cutoff.
#[test]
fn the_channel_fuzz_reaches_every_path() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    use softfuse_design::channel::{ChannelDesign, ChannelText};
    let s = softfuse_design::surrogate::channel::ChannelSurrogate::embedded()
        .as_ref()
        .unwrap();
    let strategy = (
        channel_value("mm", 16.0),
        channel_value("mm", 40.0),
        channel_value("mm", 2.0),
        channel_value("um", 60.0),
    );
    let mut runner = TestRunner::deterministic();
    let (mut unparsed, mut refused, mut cut) = (0, 0, 0);
    for _ in 0..2000 {
        let (l, w, d, g) = strategy.new_tree(&mut runner).unwrap().current();
        let text = ChannelText {
            length: Some(&l),
            width: Some(&w),
            depth: Some(&d),
            gap: Some(&g),
            modulus: Some("880Pa"),
            viscosity: Some("water"),
        };
        match ChannelDesign::parse(&text).map(|d| d.cutoff(s)) {
            Err(_) => unparsed += 1,
            Ok(Err(_)) => refused += 1,
            Ok(Ok(_)) => cut += 1,
        }
    }
    eprintln!("unparsed {unparsed}, refused {refused}, cut off {cut}");
    assert!(
        unparsed > 50 && refused > 50 && cut > 100,
        "{unparsed} {refused} {cut}"
    );
}
