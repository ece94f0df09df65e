//! Property tests over random valid designs (proptest: failures shrink to a minimal design
//! and their seeds persist in `proptest-regressions/`, so they replay):
//! every back-solve fed into the forward calculation returns its target, and Q_c moves
//! the right way with each input.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use proptest::prelude::*;
use softfuse_design::calc::{self, Design, Param};
use softfuse_design::surrogate::Surrogates;

/// A random design with A in [0.6, 500] and physical values spread over decades
/// (log-uniform), as the strategy proptest samples and shrinks.
fn design() -> impl Strategy<Value = Design> {
    let log = |lo: f64, hi: f64| (lo.ln()..=hi.ln()).prop_map(f64::exp);
    (
        log(0.2e-3, 20e-3),
        log(0.6, 500.0),
        log(10e-6, 2e-3),
        log(100.0, 1e6),
        log(1e-4, 10.0),
    )
        .prop_map(|(depth, aspect, gap, modulus, viscosity)| Design {
            radius: aspect * depth,
            depth,
            gap,
            modulus,
            viscosity,
            slab: Default::default(),
            inlet_offset: 0.0,
        })
}

/// Log-uniform factor in [lo, hi].
fn factor(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

const DESIGNS: u32 = 400;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(DESIGNS))]

    /// Every back-solve fed into the forward calculation returns its target (and so does
    /// every alternative root); only radius and depth can be out of reach (A bounded), and
    /// then the message names the field and the reachable range.
    #[test]
    fn every_back_solve_round_trips_to_the_target(
        d in design(),
        moves in proptest::array::uniform5(factor(0.5, 2.0)),
    ) {
        let s = Surrogates::embedded();
        let q_design = calc::cutoff(&d, s).unwrap().critical_flux;
        for (p, m) in Param::ALL.into_iter().zip(moves) {
            // A target the original design meets, moved so the answer differs.
            let target = q_design * m;
            match calc::size(&d, p, target, s) {
                Ok(z) => {
                    let back = calc::cutoff(&z.design, s).unwrap().critical_flux;
                    let rel = (back / target - 1.0).abs();
                    prop_assert!(
                        rel <= 1e-9,
                        "{p:?}: target {target}, forward {back} ({rel:.2e}) for {d:?}"
                    );
                    for alt in &z.alternatives {
                        let other = calc::cutoff(&z.design.with(p, *alt), s)
                            .unwrap()
                            .critical_flux;
                        prop_assert!((other / target - 1.0).abs() <= 1e-9);
                    }
                }
                Err(e) => {
                    // Gap, modulus and viscosity have closed forms: they always solve.
                    prop_assert!(matches!(p, Param::Radius | Param::Depth), "{p:?}: {e}");
                    let m = e.to_string();
                    prop_assert!(
                        m.starts_with(p.name()) && m.contains("nearest reachable"),
                        "{m}"
                    );
                }
            }
        }
    }

    /// Q_c moves the right way with each input, and its sensitivities are the exponents
    /// of Eq. 5 (gap 4, modulus 1, viscosity -1) and, through C(A), the finite
    /// differences for radius and depth.
    #[test]
    fn critical_flux_grows_with_gap_and_modulus_and_falls_with_viscosity(
        d in design(),
        f in 1.0 + 1e-6..1.5 + 1e-6,
    ) {
        let s = Surrogates::embedded();
        let q = calc::cutoff(&d, s).unwrap().critical_flux;
        for (p, grows) in [
            (Param::Gap, true),
            (Param::Modulus, true),
            (Param::Viscosity, false),
        ] {
            let q2 = calc::cutoff(&d.with(p, d.get(p) * f), s)
                .unwrap()
                .critical_flux;
            prop_assert_eq!(q2 > q, grows, "{:?} x{} on {:?}: {} -> {}", p, f, d, q, q2);
        }
        let cut = calc::cutoff(&d, s).unwrap();
        let sens = calc::sensitivities(&cut);
        for (p, expected) in [
            (Param::Gap, 4.0),
            (Param::Modulus, 1.0),
            (Param::Viscosity, -1.0),
        ] {
            let got = sens.iter().find(|(q, _)| *q == p).unwrap().1;
            prop_assert_eq!(got, expected);
            let h = 1e-6;
            let fd = (calc::cutoff(&d.with(p, d.get(p) * (1.0 + h)), s)
                .unwrap()
                .critical_flux
                / q)
                .ln()
                / (1.0 + h).ln();
            prop_assert!((fd - expected).abs() < 1e-6, "{p:?}: {fd}");
        }
        for p in [Param::Radius, Param::Depth] {
            let h = 1e-5;
            let up = calc::cutoff(&d.with(p, d.get(p) * (1.0 + h)), s)
                .unwrap()
                .critical_flux;
            let dn = calc::cutoff(&d.with(p, d.get(p) / (1.0 + h)), s)
                .unwrap()
                .critical_flux;
            let fd = (up / dn).ln() / (2.0 * (1.0 + h).ln());
            let got = sens.iter().find(|(q, _)| *q == p).unwrap().1;
            prop_assert!(
                (fd - got).abs() < 1e-4,
                "{p:?}: sensitivity {got} vs {fd} at A = {}",
                cut.aspect_ratio
            );
        }
    }

    /// The +/- 5 % tolerance band contains the cutoff of every design sampled inside the
    /// tolerances, and the rated and guaranteed-choke fluxes lie outside it.
    #[test]
    fn the_tolerance_band_contains_every_sampled_design(
        d in design(),
        samples in proptest::collection::vec(proptest::array::uniform5(0.0..=1.0f64), 40),
    ) {
        let s = Surrogates::embedded();
        let tols: Vec<calc::Tolerance> = Param::ALL
            .into_iter()
            .map(|p| {
                calc::Tolerance::from_spec(p, calc::ToleranceSpec::Relative(0.05), d.get(p))
                    .unwrap()
            })
            .collect();
        let band = calc::tolerance_band(&d, &tols, s).unwrap();
        prop_assert!(
            band.rated_flux < band.critical_flux_min
                && band.critical_flux_max < band.guaranteed_choke_flux
        );
        for u in samples {
            let mut x = d;
            for (t, u) in tols.iter().zip(u) {
                x.set(t.parameter, t.low + (t.high - t.low) * u);
            }
            let q = calc::cutoff(&x, s).unwrap().critical_flux;
            prop_assert!(
                q >= band.critical_flux_min * (1.0 - 1e-12)
                    && q <= band.critical_flux_max * (1.0 + 1e-12)
            );
        }
    }
}

/// Radius and depth back-solves are reachable for most designs: over a fixed sample of
/// the design box (proptest's deterministic runner), more than half solve.
#[test]
fn radius_and_depth_back_solves_mostly_reach_their_target() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, TestRunner};
    let s = Surrogates::embedded();
    let mut runner = TestRunner::new_with_rng(
        Config::with_cases(DESIGNS),
        proptest::test_runner::TestRng::deterministic_rng(
            proptest::test_runner::RngAlgorithm::ChaCha,
        ),
    );
    let mut solved = [0u32; 2];
    for _ in 0..DESIGNS {
        let d = design().new_tree(&mut runner).unwrap().current();
        let m = factor(0.5, 2.0).new_tree(&mut runner).unwrap().current();
        let target = calc::cutoff(&d, s).unwrap().critical_flux * m;
        for (k, p) in [Param::Radius, Param::Depth].into_iter().enumerate() {
            solved[k] += u32::from(calc::size(&d, p, target, s).is_ok());
        }
    }
    eprintln!("radius, depth solved: {solved:?} of {DESIGNS}");
    assert!(solved.iter().all(|&n| n > DESIGNS / 2), "{solved:?}");
}
