//! The off-centre inlet in the calculator: the centred design is the axisymmetric
//! cutoff exactly, an offset multiplies C(A) by the off-centre surrogate's ratio (with
//! its band), back-solves honour it (the radius's through e/R_o), and bad offsets are
//! refused naming the field and the range.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_design::calc::{self, Param};
use softfuse_design::query::{self, InputText};
use softfuse_design::{Design, DesignError, materials};

/// The paper's small water device (A = 15) with its inlet `offset` from the centre.
fn cell(offset: f64) -> Design {
    Design {
        inlet_offset: offset,
        ..materials::preset("pnas-small").unwrap().design()
    }
}

#[test]
fn an_offset_multiplies_the_cutoff_by_the_tabulated_ratio() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let centred = calc::cutoff(&cell(0.0), s).unwrap();
    assert_eq!(centred.offset_factor, None);
    assert_eq!(
        centred.critical_constant,
        s.critical.critical_constant(15.0).unwrap()
    );
    let off = calc::cutoff(&cell(6e-3), s).unwrap();
    let ratio = softfuse_surrogate::offcentre::OffCentreSurrogate::embedded()
        .ratio(15.0, 0.2)
        .unwrap();
    assert_eq!(off.offset_factor, Some(ratio));
    assert!((off.inlet_offset_ratio - 0.2).abs() < 1e-15);
    let (c0, c) = (centred.critical_constant, off.critical_constant);
    assert!((c.value - c0.value * ratio.ratio).abs() < 1e-14 * c.value);
    assert!((c.error - (c0.error * ratio.ratio + c0.value * ratio.error)).abs() < 1e-14 * c.value);
    assert!(
        (off.critical_flux / centred.critical_flux - ratio.ratio).abs() < 1e-13,
        "Q_c scales with the ratio"
    );
}

#[test]
fn back_solves_honour_the_offset() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let design = cell(4.5e-3);
    let target = 1.3 * calc::cutoff(&design, s).unwrap().critical_flux;
    for p in [Param::Gap, Param::Radius, Param::Depth] {
        let z = calc::size(&design, p, target, s).unwrap();
        let q = calc::cutoff(&z.design, s).unwrap();
        assert!(
            (q.critical_flux / target - 1.0).abs() < 1e-9,
            "{p:?}: {} against {target}",
            q.critical_flux
        );
        assert!(q.offset_factor.is_some(), "{p:?}");
        assert_eq!(
            z.design.inlet_offset, 4.5e-3,
            "the offset is held in metres"
        );
    }
}

fn evaluate(offset: &str, extra: impl FnOnce(&mut InputText<'_>)) -> Result<f64, DesignError> {
    let mut text = InputText {
        preset: Some("pnas-small"),
        inlet_offset: Some(offset),
        ..Default::default()
    };
    extra(&mut text);
    let (q, errors) = query::parse_inputs(&text);
    if let Some((_, e)) = errors.into_iter().next() {
        return Err(e);
    }
    let s = softfuse_design::surrogate::Surrogates::embedded();
    Ok(softfuse_design::evaluate(&q, s)?.cutoff.critical_flux)
}

#[test]
fn bad_offsets_are_refused_naming_the_field() {
    for (offset, needle) in [
        ("-1mm", "inlet-offset"),
        ("20mm", "inlet-offset"),
        ("29mm", "R_o - r_in"),
        ("abc", "inlet-offset"),
    ] {
        let e = evaluate(offset, |_| {}).unwrap_err().to_string();
        assert!(e.contains(needle), "{offset}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    // 20 mm of a 30 mm cell is e/R_o = 0.67, beyond the table's 0.5.
    let e = evaluate("20mm", |_| {}).unwrap_err().to_string();
    assert!(e.contains("[0, 0.5]"), "{e}");
    let e = evaluate("3mm", |t| t.poisson = Some("0.4999"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("incompressible"), "{e}");
    let e = evaluate("3mm", |t| t.tolerances = vec!["inlet-offset=27mm"])
        .unwrap_err()
        .to_string();
    assert!(e.contains("R_o - r_in"), "{e}");
    assert!(evaluate("3mm", |_| {}).unwrap() > 0.0);
}

/// `--tol inlet-offset=T`: the worst case over the whole range of distances from the
/// centre, scanned (C need not be monotone in the offset), so the band holds every
/// offset in the range, the interior ones included.
#[test]
fn an_offset_tolerance_bounds_every_offset_in_its_range() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let text = InputText {
        preset: Some("pnas-small"),
        inlet_offset: Some("4mm"),
        tolerances: vec!["inlet-offset=3mm"],
        ..Default::default()
    };
    let (q, errors) = query::parse_inputs(&text);
    assert!(errors.is_empty(), "{errors:?}");
    let band = softfuse_design::evaluate(&q, s).unwrap().band.unwrap();
    assert_eq!(band.inlet_offset, Some((1e-3, 7e-3)));
    for k in 0..=60 {
        let e = 1e-3 + 6e-3 * f64::from(k) / 60.0;
        let qc = calc::cutoff(&cell(e), s).unwrap().critical_flux;
        // The scan's spacing (0.6 mm) resolves the curve to well within 1e-3 of Q_c.
        assert!(
            qc >= band.critical_flux_min * (1.0 - 1e-3)
                && qc <= band.critical_flux_max * (1.0 + 1e-3),
            "offset {e}: {qc} outside [{}, {}]",
            band.critical_flux_min,
            band.critical_flux_max
        );
    }
    // A tolerance around the centre spans [0, T].
    let text = InputText {
        preset: Some("pnas-small"),
        tolerances: vec!["inlet-offset=2mm"],
        ..Default::default()
    };
    let (q, _) = query::parse_inputs(&text);
    let band = softfuse_design::evaluate(&q, s).unwrap().band.unwrap();
    assert_eq!(band.inlet_offset, Some((0.0, 2e-3)));
    assert!(band.critical_flux_max > band.critical_flux_min);
}

/// `verify` of an off-centre design runs the off-centre solver (its fold with the bar of
/// `offcentre::estimate`) and agrees with the surrogate's `C(A) C(A, eps)/C(A, 0)`: here at
/// A = 4, eps = 0.2, on the coarse mesh (quoted on the default one).
#[test]
fn verify_runs_the_off_centre_solver() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let mut design = cell(1.6e-3);
    design.radius = 8e-3;
    let v = softfuse_design::verify::verify(
        &design,
        s,
        softfuse_design::verify::MeshSpec::coarse(),
        softfuse_solver::observe::unobserved,
    )
    .unwrap();
    assert!((v.aspect_ratio - 4.0).abs() < 1e-12);
    assert_eq!(v.reference_mesh, "default");
    // The off-centre cutoff, not the centred one (2.0133 at A = 4): 1.029 times it.
    assert!(v.solver_c > 2.06 && v.solver_c < 2.08, "{}", v.solver_c);
    assert!(v.agrees, "{v:?}");
}

/// The sensitivities of an off-centre design are the log-derivatives of its Q_c with the
/// offset held in metres: the radius's carries the ratio's change with A and with
/// `eps = e/R_o`, the depth's its change with A (against central differences of the
/// whole cutoff; the centred C's alone were 1 + dln C/dln A and -2 - dln C/dln A).
#[test]
fn the_sensitivities_carry_the_offsets_dependence() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    for offset in [0.0, 1.5e-3, 6e-3, 12e-3] {
        let design = cell(offset);
        let cut = calc::cutoff(&design, s).unwrap();
        let q = cut.critical_flux;
        for (p, got) in calc::sensitivities(&cut) {
            let h = 1e-5;
            let at = |f: f64| {
                calc::cutoff(&design.with(p, design.get(p) * f), s)
                    .unwrap()
                    .critical_flux
            };
            let fd = (at(1.0 + h) / at(1.0 / (1.0 + h))).ln() / (2.0 * (1.0 + h).ln());
            eprintln!("offset {offset}: {p:?} {got:.6} against {fd:.6}");
            assert!(
                (got - fd).abs() < 1e-5,
                "offset {offset}, {p:?}: {got} against {fd}"
            );
        }
        if offset > 0.0 {
            let centred = calc::cutoff(&cell(0.0), s).unwrap();
            assert!(cut.offset_log_slope != 0.0);
            assert!((cut.log_slope - centred.log_slope).abs() > 1e-4, "{offset}");
        }
        assert!(q > 0.0);
    }
}
