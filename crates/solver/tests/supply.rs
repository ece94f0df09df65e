//! The supply behind the cell: an ideal flux, a pressure drop, a pressure source behind a
//! resistance, a pump with the compliance of its syringe and tubing and a stall pressure.
//! The paper's statement that a pure pressure supply never chokes comes out of the model.

use softfuse_solver::transient::{Outcome, Supply, TransientRun, TransientSettings, simulate};
use softfuse_solver::{Geometry, MeshSpec, Slab, SteadyProblem};

fn problem(kappa: f64) -> SteadyProblem {
    SteadyProblem::compressible(
        Geometry::axisymmetric(8.57).expect("a valid A"),
        Slab::compressible(kappa).expect("a valid kappa"),
        MeshSpec::coarse(),
    )
    .expect("the problem assembles")
}

const PORT: f64 = 0.4;

fn peak_pressure(run: &TransientRun) -> f64 {
    run.samples
        .iter()
        .filter_map(|s| s.inlet_pressure)
        .fold(0.0, f64::max)
}

/// A pure pressure supply settles for every pressure drop, up to the largest the runs
/// take, incompressible or not: the flux falls as the gap narrows (the paper's
/// conclusion). A compressible slab's runs switch the pressure on over
/// `COMPRESSIBLE_PRESSURE_RAMP` (by default).
#[test]
fn a_pure_pressure_supply_settles_for_every_pressure_drop() {
    for kappa in [0.0, 2e-4] {
        let p = problem(kappa);
        for drop in [1.0, 10.0, 30.0, 100.0, 300.0, 1000.0] {
            let settings = TransientSettings::default();
            let run = simulate(
                &p,
                Supply::PressureDrop {
                    drop,
                    inlet_radius: PORT,
                },
                settings,
            )
            .unwrap_or_else(|e| panic!("kappa {kappa}, drop {drop}: {e}"));
            let last = run.samples.last().expect("samples");
            assert!(
                matches!(run.outcome, Outcome::Steady { .. }),
                "kappa {kappa}, drop {drop}: {:?} (min gap {})",
                run.outcome,
                last.min_gap
            );
            assert!(last.min_gap > 0.0 && last.flux_in > 0.0);
            // It holds the drop it was given.
            let held = last.inlet_pressure.expect("a cell reads its pressure");
            assert!((held / drop - 1.0).abs() < 1e-6, "drop {drop}: held {held}");
        }
    }
}

/// A source with no resistance is the pressure drop; behind a resistance the cell sees
/// the source less the resistance's share, and passes less.
#[test]
fn a_source_behind_a_resistance_splits_its_pressure_with_it() {
    let p = problem(0.0);
    let settings = TransientSettings::default();
    let drop = simulate(
        &p,
        Supply::PressureDrop {
            drop: 30.0,
            inlet_radius: PORT,
        },
        settings,
    )
    .expect("runs");
    let bare = simulate(
        &p,
        Supply::Source {
            pressure: 30.0,
            resistance: 0.0,
            inlet_radius: PORT,
        },
        settings,
    )
    .expect("runs");
    let (a, b) = (drop.samples.last().unwrap(), bare.samples.last().unwrap());
    assert!(
        (a.flux_in / b.flux_in - 1.0).abs() < 1e-9,
        "{} vs {}",
        a.flux_in,
        b.flux_in
    );
    let resistance = 1.0;
    let run = simulate(
        &p,
        Supply::Source {
            pressure: 30.0,
            resistance,
            inlet_radius: PORT,
        },
        settings,
    )
    .expect("runs");
    assert!(
        matches!(run.outcome, Outcome::Steady { .. }),
        "{:?}",
        run.outcome
    );
    let last = run.samples.last().unwrap();
    let cell = last.inlet_pressure.unwrap();
    assert!(
        (cell - (30.0 - resistance * last.flux_in)).abs() < 1e-6 * 30.0,
        "cell {cell}, flux {}",
        last.flux_in
    );
    assert!(last.flux_in < a.flux_in);
}

/// A pump into a compliance: the cell takes the pump's flux only once the compliance has
/// filled, so it chokes later than behind an ideal flux; the volume passed is the pump's
/// less what the compliance holds.
#[test]
fn a_compliant_pump_delays_the_choke_and_a_stalling_pump_stops_it() {
    let p = problem(0.0);
    let fc = p.fold().expect("folds").f_crit;
    let settings = TransientSettings::default();
    let ideal = simulate(&p, Supply::Flux(1.2 * fc), settings).expect("runs");
    let Outcome::Choked { time: t_ideal, .. } = ideal.outcome else {
        panic!("{:?}", ideal.outcome)
    };
    let pump = |compliance: f64, stall: Option<f64>, end: f64| {
        simulate(
            &p,
            Supply::Pump {
                flux: 1.2 * fc,
                compliance,
                stall,
                inlet_radius: PORT,
            },
            TransientSettings {
                end_time: end,
                ..settings
            },
        )
        .expect("runs")
    };
    let soft = pump(0.05, None, 1e6);
    let Outcome::Choked { time: t_soft, .. } = soft.outcome else {
        panic!("{:?}", soft.outcome)
    };
    assert!(t_soft > t_ideal, "compliant {t_soft} vs ideal {t_ideal}");
    // The flux into the cell rises from zero towards the pump's.
    assert!(soft.samples[1].flux_in < 0.5 * 1.2 * fc);
    // A stall pressure below the pressure the choke needs stops the pump first: no choke.
    let peak = peak_pressure(&soft);
    let stalled = pump(0.05, Some(0.3 * peak), 10.0 * t_soft);
    assert!(stalled.stalled_at.is_some(), "{:?}", stalled.outcome);
    assert!(
        !matches!(stalled.outcome, Outcome::Choked { .. }),
        "{:?}",
        stalled.outcome
    );
    assert!(peak_pressure(&stalled) < 0.5 * peak);
    let last = stalled.samples.last().unwrap();
    assert!(
        last.flux_in < 0.1 * 1.2 * fc,
        "after the stall the flux dies away: {}",
        last.flux_in
    );
}

/// Behind a compliant pump a compressible slab trips as behind an ideal flux: it settles
/// in the same throttled state, later.
#[test]
fn behind_a_compliant_pump_a_compressible_slab_trips_to_the_same_throttled_state() {
    let p = problem(2e-4);
    let fc = p.fold().expect("folds").f_crit;
    let settings = TransientSettings::default();
    let ideal = simulate(&p, Supply::Flux(1.2 * fc), settings).expect("runs");
    let pump = simulate(
        &p,
        Supply::Pump {
            flux: 1.2 * fc,
            compliance: 0.05,
            stall: None,
            inlet_radius: PORT,
        },
        settings,
    )
    .expect("runs");
    assert!(
        matches!(ideal.outcome, Outcome::Steady { .. }),
        "{:?}",
        ideal.outcome
    );
    assert!(
        matches!(pump.outcome, Outcome::Steady { .. }),
        "{:?}",
        pump.outcome
    );
    let (a, b) = (ideal.samples.last().unwrap(), pump.samples.last().unwrap());
    assert!(
        (b.flux_in / (1.2 * fc) - 1.0).abs() < 1e-6,
        "the pump's flux passes at the end"
    );
    assert!(
        (a.min_gap / b.min_gap - 1.0).abs() < 1e-3,
        "{} vs {}",
        a.min_gap,
        b.min_gap
    );
}
