//! Sizing the channel fuse: every solution reproduces the target through the forward
//! cutoff, the closed forms agree with the scan's shape, bands follow the cutoff's band,
//! and a target out of reach is refused with the range that is reachable.

use softfuse_design::DesignError;
use softfuse_design::channel::ChannelDesign;
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::surrogate::channel::ChannelSurrogate;

fn surrogate() -> &'static ChannelSurrogate {
    ChannelSurrogate::embedded()
        .as_ref()
        .expect("embedded table")
}

/// The README's wide channel: L = 16 mm, W = 64 mm, d = 2 mm, b = 60 um, G = 880 Pa,
/// water (1 mPa s).
fn wide() -> ChannelDesign {
    ChannelDesign {
        length: 16e-3,
        width: 64e-3,
        depth: 2e-3,
        gap: 60e-6,
        modulus: 880.0,
        viscosity: 1e-3,
    }
}

#[test]
fn every_sized_input_reproduces_the_target_cutoff() {
    let s = surrogate();
    let base = wide().cutoff(s).expect("served").cutoff;
    for (param, factor) in [
        (ChannelParam::Gap, 1.5),
        (ChannelParam::Modulus, 0.7),
        (ChannelParam::Viscosity, 1.3),
        (ChannelParam::Depth, 1.4),
        (ChannelParam::Width, 1.4),
        (ChannelParam::Length, 1.02),
    ] {
        let target = factor * base;
        let sizing = wide().size(param, target, s).expect("a solution");
        assert!(!sizing.solutions.is_empty());
        for sol in &sizing.solutions {
            let q = sol.cutoff.cutoff;
            assert!(
                ((q - target) / target).abs() < 1e-9,
                "{param:?}: {q} vs {target}"
            );
            assert!(sol.band > 0.0 && sol.band.is_finite(), "{param:?}: {sol:?}");
        }
    }
}

#[test]
fn the_gap_follows_the_fourth_root_and_its_band_a_quarter_of_the_cutoffs() {
    let s = surrogate();
    let now = wide().cutoff(s).expect("served");
    let sizing = wide()
        .size(ChannelParam::Gap, 16.0 * now.cutoff, s)
        .expect("a gap");
    let sol = sizing.solutions[0];
    // Q_c ~ b^4 with the ratios fixed: sixteen times the flux, twice the gap.
    assert!((sol.value / (2.0 * wide().gap) - 1.0).abs() < 1e-12);
    let relative = now.cutoff_error / now.cutoff;
    assert!((sol.band / sol.value - relative / 4.0).abs() < 1e-12);
}

#[test]
fn a_target_out_of_reach_is_refused_with_the_reachable_range() {
    let s = surrogate();
    // The length barely moves a wide channel's cutoff: a hundredfold target is out of reach.
    let base = wide().cutoff(s).expect("served").cutoff;
    let e = wide()
        .size(ChannelParam::Length, 100.0 * base, s)
        .expect_err("out of reach");
    assert!(
        matches!(
            e,
            DesignError::NoSolution {
                field: "channel-length",
                ..
            }
        ),
        "{e}"
    );
    let text = e.to_string();
    assert!(text.contains("Q_c runs from"), "{text}");
    let e = wide()
        .size(ChannelParam::Gap, -1.0, s)
        .expect_err("negative");
    assert!(e.to_string().contains("target"), "{e}");
}

#[test]
fn the_tolerance_band_holds_every_sampled_design_and_refuses_a_box_that_leaves_the_table() {
    use softfuse_design::channel_tolerance::{channel_tolerance_band, parse_channel_tolerance};
    let s = surrogate();
    let d = wide();
    let tols: Vec<_> = [
        "gap=2um",
        "modulus=10%",
        "channel-width=5%",
        "depth=normal:0.02mm",
    ]
    .iter()
    .map(|t| parse_channel_tolerance(t, &d).expect("a tolerance"))
    .collect();
    let band = channel_tolerance_band(&d, &tols, s).expect("served box");
    assert_eq!(band.evaluations, 2 * 2 * 3 * 3);
    let nominal = d.cutoff(s).expect("served").cutoff;
    assert!(band.cutoff_min.cutoff < nominal && nominal < band.cutoff_max.cutoff);
    assert!(band.rated_flux < band.cutoff_min.cutoff);
    assert!(band.guaranteed_choke_flux > band.cutoff_max.cutoff);
    // Designs inside the box (a deterministic grid through its interior) lie in the band.
    for k in 0..50 {
        let u = |j: usize| ((k * (2 * j + 3) + j) % 11) as f64 / 10.0;
        let mut x = d;
        for (j, t) in tols.iter().enumerate() {
            x = t.parameter.with_value(&x, t.low + u(j) * (t.high - t.low));
        }
        let q = x.cutoff(s).expect("inside the box").cutoff;
        assert!(
            band.cutoff_min.cutoff <= q * (1.0 + 1e-12)
                && q <= band.cutoff_max.cutoff * (1.0 + 1e-12),
            "{q} outside [{}, {}]",
            band.cutoff_min.cutoff,
            band.cutoff_max.cutoff
        );
    }
    // The gap's corners alone: Q_c ~ b^4.
    let gap = [parse_channel_tolerance("gap=±6um", &d).expect("gap")];
    let b = channel_tolerance_band(&d, &gap, s).expect("band");
    assert!((b.cutoff_max.cutoff / nominal - (66.0f64 / 60.0).powi(4)).abs() < 1e-12);
    // A width tolerance that reaches the narrow, unserved channels is refused.
    let far = [parse_channel_tolerance("channel-width=60mm", &d).expect("width")];
    let e = channel_tolerance_band(&d, &far, s).expect_err("leaves the served table");
    assert!(e.to_string().contains("no served cutoff"), "{e}");
    for bad in ["radius=1mm", "gap=80um", "gap", "channel-width=120%"] {
        assert!(parse_channel_tolerance(bad, &d).is_err(), "{bad}");
    }
}

#[test]
fn sampled_channel_fuses_match_the_linear_spread_and_stay_in_the_worst_case_band() {
    use softfuse_design::channel_tolerance::{
        channel_samples, channel_tolerance_band, parse_channel_tolerance,
    };
    use softfuse_design::sampling::SampleSpec;
    let s = surrogate();
    let d = wide();
    let tols: Vec<_> = ["gap=normal:1um", "modulus=10%"]
        .iter()
        .map(|t| parse_channel_tolerance(t, &d).expect("a tolerance"))
        .collect();
    let band = channel_tolerance_band(&d, &tols, s).expect("band");
    let spec = SampleSpec {
        samples: 20_000,
        seed: 7,
    };
    let m = channel_samples(&d, &tols, &band, spec, s).expect("sampled");
    assert_eq!(m.outside_band, 0);
    // Q_c ~ b^4 G: relative spread sqrt((4 sigma_b/b)^2 + (0.1/sqrt 3)^2) to first order
    // (the normal gap truncated at 3 sigma has 98.6 % of the untruncated variance).
    let nominal = d.cutoff(s).expect("served").cutoff;
    let linear = nominal * ((4.0 * 1.0 / 60.0f64).powi(2) + 0.01 / 3.0).sqrt();
    assert!(
        (m.std_dev / linear - 1.0).abs() < 0.03,
        "{} vs {linear}",
        m.std_dev
    );
    assert!((m.mean / nominal - 1.0).abs() < 0.01);
    let shares: f64 = m.sensitivity.iter().map(|i| i.first_order).sum();
    assert!((shares - 1.0).abs() < 0.05, "{shares}");
    // The same seed, the same samples.
    assert_eq!(
        m,
        channel_samples(&d, &tols, &band, spec, s).expect("again")
    );
}
