//! Property tests over random valid designs (a seeded generator, so failures reproduce):
//! every back-solve fed into the forward calculation returns its target, and Q_c moves
//! the right way with each input.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_design::calc::{self, Design, Param};
use softfuse_design::surrogate::embedded;

/// xorshift64*: small, deterministic, good enough to spread designs over the box.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Log-uniform in [lo, hi].
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi / lo).ln() * self.next()).exp()
    }
}

/// A random design with A in [0.6, 500] and physical values spread over decades.
fn random_design(rng: &mut Rng) -> Design {
    let depth = rng.log_uniform(0.2e-3, 20e-3);
    let aspect = rng.log_uniform(0.6, 500.0);
    Design {
        radius: aspect * depth,
        depth,
        gap: rng.log_uniform(10e-6, 2e-3),
        modulus: rng.log_uniform(100.0, 1e6),
        viscosity: rng.log_uniform(1e-4, 10.0),
        slab: Default::default(),
    }
}

const DESIGNS: usize = 400;

#[test]
fn every_back_solve_round_trips_to_the_target() {
    let s = embedded();
    let mut rng = Rng(0x5eed_f00d);
    let mut solved = [0usize; 5];
    let mut worst: f64 = 0.0;
    for _ in 0..DESIGNS {
        let d = random_design(&mut rng);
        let q_design = calc::cutoff(&d, s).unwrap().critical_flux;
        for (k, p) in Param::ALL.into_iter().enumerate() {
            // A target the original design meets, perturbed so the answer differs.
            let target = q_design * rng.log_uniform(0.5, 2.0);
            match calc::size(&d, p, target, s) {
                Ok(z) => {
                    let back = calc::cutoff(&z.design, s).unwrap().critical_flux;
                    let rel = (back / target - 1.0).abs();
                    worst = worst.max(rel);
                    assert!(
                        rel <= 1e-9,
                        "{p:?}: target {target}, forward {back} ({rel:.2e}) for {d:?}"
                    );
                    for alt in &z.alternatives {
                        let other = calc::cutoff(&z.design.with(p, *alt), s)
                            .unwrap()
                            .critical_flux;
                        assert!((other / target - 1.0).abs() <= 1e-9);
                    }
                    solved[k] += 1;
                }
                Err(e) => {
                    // Only radius and depth can be out of reach (A bounded); the message
                    // names the field and the reachable range.
                    assert!(matches!(p, Param::Radius | Param::Depth), "{p:?}: {e}");
                    let m = e.to_string();
                    assert!(
                        m.starts_with(p.name()) && m.contains("nearest reachable"),
                        "{m}"
                    );
                }
            }
        }
    }
    // Closed forms always solve; the root finds solve most of the time.
    assert_eq!(solved[2], DESIGNS);
    assert_eq!(solved[3], DESIGNS);
    assert_eq!(solved[4], DESIGNS);
    assert!(
        solved[0] > DESIGNS / 2 && solved[1] > DESIGNS / 2,
        "{solved:?}"
    );
    eprintln!("round trip: {solved:?} solved, worst relative error {worst:.1e}");
}

#[test]
fn critical_flux_grows_with_gap_and_modulus_and_falls_with_viscosity() {
    let s = embedded();
    let mut rng = Rng(0xdec0_de42);
    for _ in 0..DESIGNS {
        let d = random_design(&mut rng);
        let q = calc::cutoff(&d, s).unwrap().critical_flux;
        let f = 1.0 + 0.5 * rng.next() + 1e-6;
        for (p, grows) in [
            (Param::Gap, true),
            (Param::Modulus, true),
            (Param::Viscosity, false),
        ] {
            let q2 = calc::cutoff(&d.with(p, d.get(p) * f), s)
                .unwrap()
                .critical_flux;
            assert_eq!(q2 > q, grows, "{p:?} x{f} on {d:?}: {q} -> {q2}");
        }
        // The sensitivities are the exponents of Eq. 5.
        let cut = calc::cutoff(&d, s).unwrap();
        let sens = calc::sensitivities(&cut);
        for (p, expected) in [
            (Param::Gap, 4.0),
            (Param::Modulus, 1.0),
            (Param::Viscosity, -1.0),
        ] {
            let got = sens.iter().find(|(q, _)| *q == p).unwrap().1;
            assert_eq!(got, expected);
            let h = 1e-6;
            let fd = (calc::cutoff(&d.with(p, d.get(p) * (1.0 + h)), s)
                .unwrap()
                .critical_flux
                / q)
                .ln()
                / (1.0 + h).ln();
            assert!((fd - expected).abs() < 1e-6, "{p:?}: {fd}");
        }
        // Radius and depth sensitivities against finite differences (through C(A)).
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
            assert!(
                (fd - got).abs() < 1e-4,
                "{p:?}: sensitivity {got} vs {fd} at A = {}",
                cut.aspect_ratio
            );
        }
    }
}

#[test]
fn the_tolerance_band_contains_every_sampled_design() {
    let s = embedded();
    let mut rng = Rng(0xba5e_ba11);
    for _ in 0..50 {
        let d = random_design(&mut rng);
        let tols: Vec<calc::Tolerance> = Param::ALL
            .into_iter()
            .map(|p| {
                calc::Tolerance::from_spec(p, calc::ToleranceSpec::Relative(0.05), d.get(p))
                    .unwrap()
            })
            .collect();
        let Ok(band) = calc::tolerance_band(&d, &tols, s) else {
            continue; // a corner left the surrogate's range (A < 0.5)
        };
        assert!(
            band.rated_flux < band.critical_flux_min
                && band.critical_flux_max < band.guaranteed_choke_flux
        );
        for _ in 0..40 {
            let mut x = d;
            for t in &tols {
                x.set(t.parameter, t.low + (t.high - t.low) * rng.next());
            }
            let q = calc::cutoff(&x, s).unwrap().critical_flux;
            assert!(
                q >= band.critical_flux_min * (1.0 - 1e-12)
                    && q <= band.critical_flux_max * (1.0 + 1e-12)
            );
        }
    }
}
