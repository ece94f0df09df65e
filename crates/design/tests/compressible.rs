//! The compressible slab in the calculator: incompressibility reproduces today's numbers
//! exactly, a bulk modulus shifts C by the tabulated amount, beyond kappa* the design is
//! refused with what the cell does instead, back-solves honour the shift, and fluids by
//! composition carry their viscosity band.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_design::calc::{self, Param, SlabMaterial};
use softfuse_design::query::{self, Query};
use softfuse_design::{Design, DesignError, materials};
use softfuse_surrogate::compressibility;

fn water_cell(slab: SlabMaterial) -> Design {
    Design {
        slab,
        ..materials::preset("pnas-small").unwrap().design()
    }
}

#[test]
fn incompressible_or_zero_kappa_is_todays_cutoff_exactly() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let plain = calc::cutoff(&water_cell(SlabMaterial::Incompressible), s).unwrap();
    let c0 = s.critical.critical_constant(plain.aspect_ratio).unwrap();
    assert_eq!(plain.critical_constant, c0);
    let nu_half = calc::cutoff(&water_cell(SlabMaterial::Poisson(0.5)), s).unwrap();
    assert_eq!(
        nu_half.critical_constant.value.to_bits(),
        c0.value.to_bits()
    );
}

#[test]
fn a_bulk_modulus_shifts_c_by_the_tabulated_amount() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let table = compressibility::Compressibility::embedded();
    // A = 15 is tabulated: the shift at a tabulated kappa equals the table's delta.
    let rows = table.shift_rows(15.0).unwrap();
    let (kappa, delta, _) = rows[rows.len() / 2];
    let design = water_cell(SlabMaterial::BulkModulus(880.0 / kappa));
    let cut = calc::cutoff(&design, s).unwrap();
    let c0 = s.critical.critical_constant(15.0).unwrap().value;
    let got = cut.critical_constant.value / c0 - 1.0;
    eprintln!("kappa {kappa:e}: delta {got:.6e} vs table {delta:.6e}");
    assert!((got - delta).abs() < 1e-9 * delta.abs().max(1e-12) + 1e-14);
    assert!(
        cut.critical_constant.value > c0,
        "compressibility raises the cutoff"
    );
    // Q_c grows with kappa (a softer bulk response), up to kappa*.
    let (star, _) = table.critical(15.0);
    let mut last = c0;
    for f in [0.1, 0.3, 0.6, 0.9] {
        let d = water_cell(SlabMaterial::BulkModulus(880.0 / (f * star)));
        let c = calc::cutoff(&d, s).unwrap().critical_constant.value;
        assert!(c > last, "{f}: {c} <= {last}");
        last = c;
    }
}

#[test]
fn beyond_kappa_star_the_design_is_refused_with_what_happens_instead() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let (star, _) = compressibility::Compressibility::embedded().critical(15.0);
    let design = water_cell(SlabMaterial::BulkModulus(880.0 / (1.5 * star)));
    let e = calc::cutoff(&design, s).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, DesignError::Compressibility(_)), "{e:?}");
    assert!(e.is_input());
    assert!(
        msg.contains("no cutoff") && msg.contains("throttles") && !msg.contains('\n'),
        "{msg}"
    );
    // A bulk modulus below 10 G is refused as an input with the range.
    let e = calc::cutoff(&water_cell(SlabMaterial::BulkModulus(5000.0)), s).unwrap_err();
    assert!(e.to_string().contains("bulk-modulus"), "{e}");
    let e = calc::cutoff(&water_cell(SlabMaterial::Poisson(0.6)), s).unwrap_err();
    assert!(e.to_string().contains("poisson"), "{e}");
}

#[test]
fn back_solves_honour_the_shift() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let (star, _) = compressibility::Compressibility::embedded().critical(15.0);
    let k = 880.0 / (0.5 * star);
    let base = water_cell(SlabMaterial::BulkModulus(k));
    let target = 30e-6 / 60.0; // 30 mL/min
    for p in Param::ALL {
        let z = match calc::size(&base, p, target, s) {
            Ok(z) => z,
            Err(e) => panic!("{}: {e}", p.name()),
        };
        let q = calc::cutoff(&z.design, s).unwrap().critical_flux;
        eprintln!(
            "{}: {} -> Q_c {q:.6e} (target {target:.6e})",
            p.name(),
            z.value
        );
        assert!(
            (q - target).abs() < 1e-9 * target,
            "{}: {q} vs {target}",
            p.name()
        );
    }
}

#[test]
fn a_fluid_by_composition_carries_its_viscosity_and_band() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let mut q = Query::default();
    q.apply_preset(materials::preset("pnas-small").unwrap());
    q.set(
        Param::Viscosity,
        Some(query::parse_field(Param::Viscosity, "glycerol:85%@22C+-2C").unwrap()),
    );
    let ev = query::evaluate(&q, s).unwrap();
    let mu = softfuse_design::fluids::viscosity(0.85, 22.0);
    assert_eq!(ev.design.viscosity, mu);
    let band = ev
        .band
        .expect("the temperature tolerance becomes a viscosity tolerance");
    assert!(
        band.critical_flux_min < ev.cutoff.critical_flux
            && ev.cutoff.critical_flux < band.critical_flux_max
    );
    let e = query::parse_field(Param::Viscosity, "glycerol:85%@150C").unwrap_err();
    assert!(e.to_string().starts_with("viscosity"), "{e}");
}

#[test]
fn a_bulk_modulus_tolerance_widens_the_band_and_refuses_a_box_that_reaches_kappa_star() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let (star, _) = compressibility::Compressibility::embedded().critical(15.0);
    let k = 880.0 / (0.3 * star);
    let design = water_cell(SlabMaterial::BulkModulus(k));
    let spec = calc::parse_slab_tolerance("bulk-modulus=20%")
        .unwrap()
        .unwrap();
    let range = calc::slab_range(&design, spec).unwrap();
    let band = calc::tolerance_band_with_slab(&design, &[], Some(range), s).unwrap();
    let nominal = calc::cutoff(&design, s).unwrap().critical_flux;
    // C rises with G/K: the stiff end (K + 20 %) gives the smallest Q_c.
    let stiff = calc::cutoff(&water_cell(SlabMaterial::BulkModulus(1.2 * k)), s)
        .unwrap()
        .critical_flux;
    let soft = calc::cutoff(&water_cell(SlabMaterial::BulkModulus(0.8 * k)), s)
        .unwrap()
        .critical_flux;
    assert!(band.critical_flux_min < nominal && nominal < band.critical_flux_max);
    assert_eq!(band.critical_flux_min, stiff);
    assert_eq!(band.critical_flux_max, soft);
    // A box whose soft end passes kappa* is refused, naming the tolerance.
    let near = water_cell(SlabMaterial::BulkModulus(880.0 / (0.9 * star)));
    let range = calc::slab_range(&near, spec).unwrap();
    let e = calc::tolerance_band_with_slab(&near, &[], Some(range), s).unwrap_err();
    assert!(
        e.to_string().starts_with("tol:") && e.to_string().contains("no cutoff"),
        "{e}"
    );
    // A tolerance with no nominal value is refused.
    let e = calc::slab_range(&water_cell(SlabMaterial::Incompressible), spec).unwrap_err();
    assert!(e.to_string().contains("--bulk-modulus"), "{e}");
    assert!(calc::parse_slab_tolerance("gap=5um").is_none());
    // The tolerance must be on the quantity the slab was given by.
    let nu_tol = calc::parse_slab_tolerance("poisson=0.0001")
        .unwrap()
        .unwrap();
    let e = calc::slab_range(&design, nu_tol).unwrap_err();
    assert!(e.to_string().contains("--poisson"), "{e}");
    let by_nu = water_cell(SlabMaterial::Poisson(0.4999));
    assert!(
        calc::slab_range(&by_nu, spec)
            .unwrap_err()
            .to_string()
            .contains("--bulk-modulus")
    );
    let (stiff, soft) = calc::slab_range(&by_nu, nu_tol).unwrap();
    assert_eq!(
        (stiff, soft),
        (
            SlabMaterial::Poisson(0.5),
            SlabMaterial::Poisson(0.4999 - 0.0001)
        )
    );
    assert!(calc::parse_slab_tolerance("poisson=0.2").unwrap().is_err());
}

#[test]
fn verify_solves_the_compressible_slab_and_agrees_with_the_surrogate() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    // An untabulated G/K (between table rows) at a tabulated A.
    let design = water_cell(SlabMaterial::BulkModulus(5e6));
    let v = softfuse_design::verify::verify(
        &design,
        s,
        softfuse_design::verify::MeshSpec::coarse(),
        softfuse_solver::observe::unobserved,
    )
    .unwrap();
    eprintln!(
        "kappa {:.3e}: solver {:.7} +/- {:.1e}, surrogate {:.7} +/- {:.1e}",
        v.compressibility, v.solver_c, v.solver_c_error, v.surrogate_c, v.surrogate_c_error
    );
    assert_eq!(v.compressibility, 880.0 / 5e6);
    assert!(v.agrees, "{v:?}");
    // It is not the incompressible solve: the shift (~1 %) exceeds twice the coarse pair's
    // error bar (4.7e-3) and far exceeds the surrogate-solver difference.
    let c0 = s.critical.critical_constant(15.0).unwrap().value;
    assert!(
        v.solver_c - c0 > 2.0 * v.solver_c_error,
        "{} vs {c0}",
        v.solver_c
    );
    assert!(v.solver_c - c0 > 10.0 * v.difference.abs());
}

/// The sensitivities of a compressible design are the log-derivatives of its Q_c: with
/// the slab given by its bulk modulus, `G/K` moves with `G` (the modulus's is then above
/// 1: 1.0173 at G/K = 2.9e-4), and the shift's own change with A enters the radius's and
/// the depth's; with a Poisson ratio `G/K` stays put and the modulus's is 1 (against
/// central differences of the whole cutoff).
#[test]
fn the_sensitivities_carry_the_slabs_compressibility() {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    for slab in [
        SlabMaterial::BulkModulus(3e6),
        SlabMaterial::BulkModulus(5e6),
        SlabMaterial::Poisson(0.4999),
    ] {
        let design = water_cell(slab);
        let cut = calc::cutoff(&design, s).unwrap();
        for (p, got) in calc::sensitivities(&cut) {
            let h = 1e-4;
            let at = |f: f64| {
                calc::cutoff(&design.with(p, design.get(p) * f), s)
                    .unwrap()
                    .critical_flux
            };
            let fd = (at(1.0 + h) / at(1.0 / (1.0 + h))).ln() / (2.0 * (1.0 + h).ln());
            assert!(
                (got - fd).abs() < 1e-4,
                "{slab:?}, {p:?}: {got} against {fd}"
            );
            if p == Param::Modulus {
                match slab {
                    SlabMaterial::BulkModulus(_) => assert!(got > 1.005, "{got}"),
                    _ => assert_eq!(got, 1.0),
                }
            }
        }
    }
}

/// The form's inputs for the `pnas-small` preset with `text` typed into `p`'s field and
/// the slab's bulk response as a form (`slab`) or the `--poisson` flag gives it.
fn pnas_small_with(
    p: Param,
    text: &str,
    slab: Option<&str>,
    poisson: Option<&str>,
) -> (Query, Vec<(query::Input, DesignError)>) {
    let mut fields = [None; 5];
    fields[Param::ALL.iter().position(|q| *q == p).unwrap()] = Some(text);
    query::parse_inputs(&query::InputText {
        fields,
        preset: Some("pnas-small"),
        solve_for: None,
        target: None,
        flux: None,
        tolerances: vec![],
        slab,
        bulk_modulus: None,
        poisson,
        inlet_radius: None,
        inlet_offset: None,
        density: None,
    })
}

/// A Young's modulus (`E=...` in the modulus field, the CLI's `--youngs-modulus`) gives
/// `G = E/(2(1 + nu))` with the slab's Poisson ratio: 0.5 for an incompressible slab, the
/// given one, or the one of the bulk modulus (`G = 3KE/(9K - E)`); the note says which;
/// a Young's modulus above 3K (a negative Poisson ratio) is refused naming the field.
#[test]
fn a_youngs_modulus_gives_the_shear_modulus_with_the_slabs_poisson_ratio() {
    let parse = |slab: Option<&str>, poisson: Option<&str>| {
        pnas_small_with(Param::Modulus, "E=1.8MPa", slab, poisson)
    };
    let g = |q: &Query| q.field(Param::Modulus).map(|f| f.value);
    let (q, e) = parse(None, None);
    assert!(e.is_empty(), "{e:?}");
    assert!((g(&q).unwrap() - 0.6e6).abs() < 1e-9, "{:?}", g(&q));
    assert_eq!(q.youngs_modulus, Some((1.8e6, 0.5)));
    let (q, _) = parse(None, Some("0.45"));
    assert!((g(&q).unwrap() - 1.8e6 / 2.9).abs() < 1e-6);
    // A bulk modulus of 2 GPa: nu = (3K - E)/(6K), G = E/(2(1 + nu)) both ways.
    let (q, _) = parse(Some("2GPa"), None);
    let (k, e) = (2e9, 1.8e6);
    let nu = (3.0 * k - e) / (6.0 * k);
    assert!((g(&q).unwrap() / (e / (2.0 * (1.0 + nu))) - 1.0).abs() < 1e-12);
    let ev =
        softfuse_design::evaluate(&q, softfuse_design::surrogate::Surrogates::embedded()).unwrap();
    assert!(
        ev.report
            .notes
            .iter()
            .any(|n| n.contains("Young's modulus E = 1800.0 kPa"))
    );
    let (_, errors) = parse(Some("0.5MPa"), None);
    let msg = errors
        .first()
        .map(|(_, e)| e.to_string())
        .unwrap_or_default();
    assert!(
        msg.starts_with("modulus:") && msg.contains("negative Poisson ratio"),
        "{msg}"
    );
}

/// Pure water by temperature is called water (not "glycerol-water, 0.0 % glycerol"), and
/// the viscosity band from a temperature tolerance is labelled as that, not as a
/// material's range.
#[test]
fn water_by_temperature_is_labelled_as_water_and_its_band_as_the_temperatures() {
    let (q, errors) = pnas_small_with(Param::Viscosity, "water@25C+-2C", None, None);
    assert!(errors.is_empty(), "{errors:?}");
    let mix = q.field(Param::Viscosity).and_then(|f| f.mixture).unwrap();
    assert!(
        mix.describe().starts_with("water at 25 C ± 2 K"),
        "{}",
        mix.describe()
    );
    let ev =
        softfuse_design::evaluate(&q, softfuse_design::surrogate::Surrogates::embedded()).unwrap();
    let text = serde_json::to_string(&ev.report).unwrap();
    assert!(text.contains("temperature tolerance"), "{text}");
}
