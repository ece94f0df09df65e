//! The `DesignReport` JSON (what `softfuse qc --json` prints and the TUI exports) as
//! insta snapshots: a change to any key, value or warning shows as a reviewed diff
//! (`cargo insta review`, or `INSTA_UPDATE=always cargo test -p softfuse-design --test
//! report` to accept). The numbers come from the embedded surrogate, so the snapshots
//! also change when `data/` is regenerated with different values.

// A test or benchmark that unwraps fails on the spot, which is what it should do.
#![allow(clippy::unwrap_used)]

use softfuse_design::calc::{Param, parse_tolerance};
use softfuse_design::query::{self, Query, parse_field, parse_slab};
use softfuse_design::{materials, units};

fn pnas_small() -> Query {
    let mut q = Query::default();
    q.apply_preset(materials::preset("pnas-small").unwrap());
    q.preset = materials::preset("pnas-small");
    q
}

fn report(q: &Query) -> serde_json::Value {
    let e = query::evaluate(q, softfuse_design::surrogate::Surrogates::embedded()).unwrap();
    serde_json::to_value(&e.report).unwrap()
}

/// The paper's small cell at an operating flux, with tolerances and a slab bulk modulus.
#[test]
fn report_of_a_rated_design_with_tolerances() {
    let mut q = pnas_small();
    q.flux = Some(units::parse("flux", units::Kind::Flux, "20mL/min").unwrap());
    q.tolerances = vec![
        parse_tolerance("gap=5um").unwrap(),
        parse_tolerance("modulus=10%").unwrap(),
    ];
    q.slab = parse_slab("2GPa").unwrap();
    insta::assert_json_snapshot!(report(&q));
}

/// A back-solve: the gap that cuts off at 25 mL/min, with a non-default viscosity.
#[test]
fn report_of_a_gap_back_solve() {
    let mut q = pnas_small();
    q.set(
        Param::Viscosity,
        Some(parse_field(Param::Viscosity, "5 mPa.s").unwrap()),
    );
    q.solve_for = Some(Param::Gap);
    q.target = Some(units::parse("target", units::Kind::Flux, "25mL/min").unwrap());
    insta::assert_json_snapshot!(report(&q));
}
