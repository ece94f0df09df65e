//! The trip of a compressible slab in the TUI, as a person would meet it: the designer's
//! trial (a real silicone above its cutoff) verified with F5, which also solves the trip
//! at the operating flux and compares it with the surrogate; and the fuse's law chart
//! (the inlet pressure against the flux through the trip, from the surrogate).

mod common;

use common::{ctrl, key, screen, text, type_str};
use ratatui::crossterm::event::KeyCode;
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::{App, ChartKind, TripState, VerifyState};
use std::time::{Duration, Instant};

fn wait(app: &mut App) {
    let deadline = Instant::now() + Duration::from_secs(300);
    while app.busy() {
        assert!(Instant::now() < deadline, "background job did not finish");
        std::thread::sleep(Duration::from_millis(5));
        app.poll_workers();
    }
}

fn set(app: &mut App, focus: usize, value: &str) {
    app.focus = focus;
    ctrl(app, 'u');
    type_str(app, value);
}

/// The README's silicone at 0.3 mL/min (1.25 Q_c): gap, viscosity, operating flux and
/// the slab's Poisson ratio typed into the form.
fn silicone() -> App {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    set(&mut app, 3, "95um");
    set(&mut app, 5, "glycerol:85%@22C");
    set(&mut app, 7, "0.3mL/min");
    set(&mut app, 9, "nu=0.4999");
    app
}

#[test]
fn f5_also_solves_the_trip_of_a_design_that_throttles() {
    let mut app = silicone();
    assert!(text(&app).contains("TRIPS"), "{}", text(&app));
    key(&mut app, KeyCode::F(5));
    wait(&mut app);
    let t = screen(&app, 200, 60).join("\n");
    assert!(matches!(app.verify, VerifyState::Done(_)), "{t}");
    let TripState::Done(check) = &app.trip else {
        panic!("the trip was not checked: {t}")
    };
    assert!(t.contains("trip solved at 1.25"), "{t}");
    assert!(
        (check.flux_ratio - 1.25).abs() < 1e-3,
        "{}",
        check.flux_ratio
    );
    // The surrogate's throttled state beside the solves', and the verdict on screen.
    let surrogate = check
        .surrogate
        .as_ref()
        .expect("the surrogate answers here");
    assert!(check.agrees.is_some());
    let verdict = if check.agrees == Some(true) {
        "✓ the surrogate agrees"
    } else {
        "✗ the surrogate DISAGREES"
    };
    assert!(t.contains(verdict), "{t}");
    assert!(surrogate.min_gap > 0.0 && check.min_gap > 0.0 && check.min_gap < 95e-6);
    // Exported with the design while it is current.
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert!((v["trip_check"]["min_gap"].as_f64().unwrap() / check.min_gap - 1.0).abs() < 1e-12);
    // Another operating flux: the check is for the old one.
    set(&mut app, 7, "0.35mL/min");
    let t = screen(&app, 200, 60).join("\n");
    assert!(t.contains("STALE: for an earlier design or flux"), "{t}");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert!(v["trip_check"].is_null());
    // Below the cutoff there is no trip to check.
    set(&mut app, 7, "0.1mL/min");
    key(&mut app, KeyCode::F(5));
    wait(&mut app);
    assert!(matches!(app.trip, TripState::Idle));
    // F8 cancels a trip check in progress.
    set(&mut app, 7, "0.3mL/min");
    key(&mut app, KeyCode::F(5));
    let deadline = Instant::now() + Duration::from_secs(300);
    while !matches!(app.trip, TripState::Running { .. }) {
        assert!(Instant::now() < deadline, "the trip check did not start");
        std::thread::sleep(Duration::from_millis(2));
        app.poll_workers();
    }
    key(&mut app, KeyCode::F(8));
    assert!(matches!(&app.trip, TripState::Failed(m) if m == "cancelled"));
    assert!(
        text(&app).contains("trip check cancelled"),
        "{}",
        text(&app)
    );
}

#[test]
fn the_law_chart_draws_the_surrogates_law_through_the_trip() {
    let mut app = silicone();
    while app.chart != ChartKind::Law {
        key(&mut app, KeyCode::F(7));
    }
    let t = text(&app);
    assert!(t.contains("law: p_in [kPa] vs Q [mL/min]"), "{t}");
    assert!(t.contains("the loop"), "{t}");
    let law = app.law.as_ref().expect("the surrogate serves the law");
    assert_eq!(law.source, "surrogate");
    let reset = law.reset_flux.expect("a compressible slab resets");
    assert!(reset < law.critical_flux);
    // Every point of it in the charts' CSV, the pressure rising along each branch.
    let csv = app.charts_csv();
    assert_eq!(csv.matches("\nlaw_").count(), law.points.len());
    // Five charts side by side from 200 columns.
    let wide = screen(&app, 200, 45).join("\n");
    for title in ["-w/b vs r/R_o", "bulge/b", "Q_c [", "t_choke", "law: p_in"] {
        assert!(wide.contains(title), "{title}: {wide}");
    }
    // An incompressible slab's law ends at its cutoff.
    set(&mut app, 9, "");
    let law = app.law.as_ref().expect("the incompressible law");
    assert!(law.reset_flux.is_none());
    assert!(law.note.as_deref().unwrap_or("").contains("chokes"));
    // An off-centre inlet has none: the chart says why.
    set(&mut app, 10, "3mm");
    assert!(app.law.is_err());
    assert!(text(&app).contains("centred cell"), "{}", text(&app));
}

#[test]
fn ctrl_o_runs_the_operating_flux_with_the_supply_and_draws_the_pressure() {
    use softfuse_tui::app::{FieldId, SimulationState};
    let mut app = silicone();
    app.transient_mesh = MeshSpec::coarse();
    // A bad supply is marked in its field as it is typed, and the run refused.
    set(&mut app, 11, "syringe");
    let t = text(&app);
    assert!(
        app.field_error(FieldId::Supply)
            .is_some_and(|e| e.contains("C=")),
        "{t}"
    );
    ctrl(&mut app, 'o');
    assert!(matches!(app.simulation, SimulationState::Idle));
    // A syringe pump into the tubing's compliance, with a stall pressure it never reaches.
    set(&mut app, 11, "syringe C=2uL/kPa stall=200kPa");
    assert!(app.field_error(FieldId::Supply).is_none());
    ctrl(&mut app, 'o');
    assert!(matches!(app.simulation, SimulationState::Running { .. }));
    assert_eq!(app.chart, ChartKind::Pressure);
    let _ = text(&app);
    wait(&mut app);
    let t = text(&app);
    let SimulationState::Done(run) = &app.simulation else {
        panic!("{t}")
    };
    assert!(run.trip_time.is_some() && run.stalled_at.is_none(), "{t}");
    let peak = run.peak_pressure.expect("a peak pressure");
    assert!(peak < 200e3);
    assert!(t.contains("the supply's run tripped at"), "{t}");
    assert!(t.contains("p_in [kPa] vs t ["), "{t}");
    // The stall below the throttled pressure stops the pump.
    set(&mut app, 11, "syringe C=2uL/kPa stall=5kPa");
    assert!(text(&app).contains("STALE: for an earlier design, flux or supply"));
    ctrl(&mut app, 'o');
    wait(&mut app);
    let SimulationState::Done(run) = &app.simulation else {
        panic!("{}", text(&app))
    };
    assert!(run.stalled_at.is_some(), "{}", text(&app));
    assert!(text(&app).contains("the pump stalled at"), "{}", text(&app));
    // F8 cancels it.
    set(&mut app, 11, "");
    ctrl(&mut app, 'o');
    key(&mut app, KeyCode::F(8));
    assert!(matches!(&app.simulation, SimulationState::Failed(m) if m == "cancelled"));
}

#[test]
fn f6_draws_the_times_to_trip_of_a_slab_that_throttles() {
    use softfuse_tui::app::TransientState;
    let mut app = silicone();
    app.transient_mesh = MeshSpec::coarse();
    key(&mut app, KeyCode::F(6));
    wait(&mut app);
    let t = text(&app);
    let TransientState::Done(c) = &app.transient else {
        panic!("{t}")
    };
    assert!(c.points.iter().all(|p| p.throttled.is_some()), "{t}");
    assert!(t.contains("t_trip ["), "{t}");
    assert!(t.contains("it trips after"), "{t}");
    assert!(
        app.chart_figures()
            .iter()
            .any(|(n, _)| *n == "time-current")
    );
}

/// A job that finishes after the design changed says on the message line that its
/// result is for an earlier design.
#[test]
fn a_result_for_an_earlier_design_says_so_when_it_arrives() {
    let mut app = silicone();
    key(&mut app, KeyCode::F(5));
    set(&mut app, 3, "96um");
    wait(&mut app);
    let t = text(&app);
    let line = t.lines().rev().nth(1).unwrap_or_default();
    assert!(line.contains("STALE"), "{t}");
    // The cutoff's band carries its unit.
    assert!(t.contains("mL/min ± ") && t.contains("e-4 mL/min"), "{t}");
}
