//! The TUI drawn into an off-screen terminal (ratatui's TestBackend) and driven by key
//! events, as a person would: the first screen, editing, switching the solve-for
//! target, invalid and garbage input, help, tiny terminals, verify, export, quitting.

mod common;

use common::{ctrl, key, screen, text, type_str};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::KeyCode;
use softfuse_design::calc::{self, Param};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::{App, FieldId, VerifyState};
use std::time::{Duration, Instant};

fn clear_field(app: &mut App) {
    ctrl(app, 'u');
}

fn wait(app: &mut App) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while app.busy() {
        assert!(Instant::now() < deadline, "background job did not finish");
        std::thread::sleep(Duration::from_millis(5));
        app.poll_workers();
    }
}

fn test_app() -> App {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    // The time-flux curve is five to six runs: on the coarse mesh in tests.
    app.transient_mesh = MeshSpec::coarse();
    app
}

fn flux(v: f64) -> String {
    let (x, u) = units::display(Kind::Flux, v, UnitSystem::Engineering);
    format!("{} {u}", units::significant(x, 5))
}

fn preset_qc(gap_factor: f64) -> f64 {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let p = softfuse_design::materials::preset("pnas-small").unwrap();
    let d = calc::Design {
        gap: p.gap * gap_factor,
        ..p.design()
    };
    calc::cutoff(&d, s).unwrap().critical_flux
}

#[test]
fn first_screen_shows_the_default_design_and_its_cutoff() {
    let mut app = test_app();
    wait(&mut app);
    let t = text(&app);
    // The paper's small water device, and its Q_c from the design crate.
    for field in ["30mm", "2mm", "100um", "880Pa", "1mPa.s"] {
        assert!(t.contains(field), "{field} missing:\n{t}");
    }
    assert!(
        t.contains(&format!("cutoff Q_c = {}", flux(preset_qc(1.0)))),
        "{t}"
    );
    assert!(t.contains("A = 15.000"), "{t}");
    assert!(t.contains("min gap"), "{t}");
    assert!(t.contains("-w/b vs r/R_o"), "{t}");
    assert!(t.contains("F1 help") && t.contains("Ctrl-C quit"), "{t}");
    // The profile arrived: its legend names the minimum gap.
    assert!(t.contains("min gap 0.7"), "{t}");
}

#[test]
fn editing_a_field_moves_the_cutoff_at_once() {
    let mut app = test_app();
    assert_eq!(app.focused_field().map(|f| f.label()), Some("gap b"));
    for _ in 0..5 {
        key(&mut app, KeyCode::Backspace);
    }
    type_str(&mut app, "120um");
    let t = text(&app);
    assert!(t.contains("120um"));
    assert!(
        t.contains(&format!("cutoff Q_c = {}", flux(preset_qc(1.2)))),
        "{t}"
    );
    // Cursor editing: Home, Delete, insert.
    key(&mut app, KeyCode::Home);
    key(&mut app, KeyCode::Delete);
    type_str(&mut app, "2");
    assert_eq!(app.input(softfuse_tui::app::FieldId::Gap).text, "220um");
}

#[test]
fn switching_the_solve_for_target_turns_the_field_into_an_output() {
    let mut app = test_app();
    let s = softfuse_design::surrogate::Surrogates::embedded();
    // Each step solves for the next parameter at a new target; the previously solved
    // field gets the user's own text back (see
    // `cycling_solve_for_keeps_what_the_user_typed`).
    for (k, (expected, param)) in [
        ("gap", Param::Gap),
        ("depth", Param::Depth),
        ("modulus", Param::Modulus),
        ("viscosity", Param::Viscosity),
        ("radius", Param::Radius),
    ]
    .into_iter()
    .enumerate()
    {
        let target_ml = 30.0 + 5.0 * k as f64;
        key(&mut app, KeyCode::F(2));
        assert_eq!(app.solve_for, Some(param));
        let base = app.evaluation.as_ref().unwrap().design;
        app.focus = 6; // target Q_c
        clear_field(&mut app);
        type_str(&mut app, &format!("{target_ml}mL/min"));
        let t = text(&app);
        assert!(
            t.contains(&format!("the {expected} for a target Q_c")),
            "{t}"
        );
        let z = calc::size(&base, param, target_ml * 1e-6 / 60.0, s).unwrap();
        assert!(
            (z.value / base.get(param) - 1.0).abs() > 1e-3,
            "{expected}: the target moved it"
        );
        let shown = units::format_digits(param.kind(), z.value, UnitSystem::Engineering, 8);
        let row = t
            .lines()
            .find(|l| l.contains(&format!("= {shown}")))
            .unwrap_or_else(|| {
                panic!("{expected}: {shown} not shown:\n{t}");
            });
        assert!(row.contains('='), "{row}");
        assert!(
            t.contains(&format!("cutoff Q_c = {}", flux(target_ml * 1e-6 / 60.0))),
            "{t}"
        );
    }
    // Back to the forward calculation.
    key(&mut app, KeyCode::F(2));
    assert_eq!(app.solve_for, None);
    assert!(text(&app).contains("computing Q_c"));
    // Typing into a solved field is refused with a hint.
    key(&mut app, KeyCode::F(2)); // gap
    app.focus = 3;
    type_str(&mut app, "9");
    assert!(text(&app).contains("gap b is solved for"));
}

#[test]
fn an_invalid_entry_is_marked_and_explained_inline() {
    let mut app = test_app();
    clear_field(&mut app);
    type_str(&mut app, "5 Pa");
    let t = text(&app);
    let row = t.lines().find(|l| l.contains("gap b")).unwrap();
    assert!(row.contains("✗ 5 Pa"), "{row}");
    assert!(t.contains("gap needs a length"), "{t}");
    assert!(t.contains("fix the fields marked ✗"));
    // Fixing it restores the result.
    clear_field(&mut app);
    type_str(&mut app, "100um");
    assert!(text(&app).contains(&format!("cutoff Q_c = {}", flux(preset_qc(1.0)))));
    // A design that cannot be evaluated (a 0.5 mm cell, a valid deep slab, cannot hold the
    // 1.5 mm inlet): the reason, not a number.
    key(&mut app, KeyCode::Up);
    key(&mut app, KeyCode::Up); // radius
    clear_field(&mut app);
    type_str(&mut app, "0.5mm");
    let t = text(&app);
    assert!(
        t.contains("inlet-radius") && t.contains("must be smaller than the radius"),
        "{t}"
    );
    assert!(!t.contains("cutoff Q_c ="));
}

#[test]
fn garbage_pastes_and_held_keys_keep_the_ui_working() {
    let mut app = test_app();
    clear_field(&mut app);
    let novel = "lorem ipsum ".repeat(50) + "\u{1b}[31m\u{0}\t";
    app.handle_paste(&novel);
    assert_eq!(
        app.input(softfuse_tui::app::FieldId::Gap)
            .text
            .chars()
            .count(),
        64
    );
    let t = text(&app);
    assert!(t.contains("field is full") || t.contains("gap:"), "{t}");
    // A held key: a thousand presses.
    for _ in 0..1000 {
        key(&mut app, KeyCode::Backspace);
    }
    assert!(app.input(softfuse_tui::app::FieldId::Gap).text.is_empty());
    for _ in 0..1000 {
        key(&mut app, KeyCode::Down);
    }
    for c in ['µ', '😀', 'é', '%', '=', '.'] {
        key(&mut app, KeyCode::Char(c));
    }
    let _ = text(&app);
    assert!(!app.quit);
}

#[test]
fn help_lists_every_key_and_closes() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(1));
    let t = text(&app);
    for k in [
        "F2",
        "F5",
        "F8",
        "F7",
        "F4",
        "Ctrl-U",
        "q on 'solve for', Ctrl-C",
        "leave the field",
        "Help",
    ] {
        assert!(t.contains(k), "{k} not in help:\n{t}");
    }
    key(&mut app, KeyCode::Esc);
    assert!(!app.quit && !app.show_help);
    assert!(!text(&app).contains("Help (F1 or Esc closes)"));
}

#[test]
fn a_tiny_terminal_gets_a_message_not_a_broken_layout() {
    let app = test_app();
    let small = screen(&app, 60, 20).join("\n");
    assert!(
        small.contains("needs at least 80x24") && small.contains("60x20"),
        "{small}"
    );
    for (w, h) in [(1, 1), (2, 1), (80, 23), (79, 24), (0, 0)] {
        let _ = screen(&app, w.max(1), h.max(1));
    }
    // 80x24 itself is the full layout.
    let full = screen(&app, 80, 24).join("\n");
    assert!(
        full.contains("cutoff Q_c") && full.contains("Ctrl-C quit"),
        "{full}"
    );
}

#[test]
fn verify_runs_in_the_background_and_reports_solver_against_surrogate() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(5));
    assert!(matches!(app.verify, VerifyState::Running { .. }));
    // The UI keeps drawing while it runs.
    let _ = text(&app);
    wait(&mut app);
    let t = text(&app);
    assert!(t.contains("solver C = 1.36"), "{t}");
    assert!(t.contains("✓"), "{t}");
    let VerifyState::Done(v) = &app.verify else {
        panic!("verify did not finish: {t}")
    };
    assert!(v.agrees);
    assert!((v.surrogate_c - v.solver_c).abs() <= v.surrogate_c_error + v.solver_c_error);
    // Cancel: a second run stopped at once.
    key(&mut app, KeyCode::F(5));
    key(&mut app, KeyCode::F(8));
    assert!(matches!(&app.verify, VerifyState::Failed(m) if m == "cancelled"));
    assert!(text(&app).contains("verification cancelled"));
}

#[test]
fn export_writes_the_clis_json_schema() {
    let mut app = test_app();
    let path =
        std::env::temp_dir().join(format!("softfuse-tui-export-{}.json", std::process::id()));
    app.export_path = path.clone();
    key(&mut app, KeyCode::F(4));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    for k in [
        "inputs",
        "aspect_ratio",
        "critical_constant",
        "critical_flux",
        "sensitivities",
        "operating_point",
        "warnings",
        "notes",
    ] {
        assert!(v.get(k).is_some(), "{k}");
    }
    assert!((v["critical_flux"]["value"].as_f64().unwrap() / preset_qc(1.0) - 1.0).abs() < 1e-9);
    assert_eq!(v["critical_flux"]["unit"], "m^3/s");
    assert!(text(&app).contains("exported the design to"));
}

/// An export never overwrites a file; it goes to a numbered name beside
/// it and the message gives the full path.
#[test]
fn export_never_overwrites() {
    let dir = std::env::temp_dir().join(format!("softfuse-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("design.json");
    std::fs::write(&path, "keep me").unwrap();
    let mut app = test_app();
    app.export_path = path.clone();
    key(&mut app, KeyCode::F(4));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "keep me");
    let second = dir.join("design-2.json");
    assert_eq!(app.last_export.as_deref(), Some(second.as_path()));
    assert!(
        std::fs::read_to_string(&second)
            .unwrap()
            .contains("critical_flux")
    );
    let t = screen(&app, 200, 30).join("\n");
    assert!(t.contains(&second.display().to_string()), "{t}");
    key(&mut app, KeyCode::F(4));
    assert!(dir.join("design-3.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quit_keys() {
    // On the solve-for row (no field being edited) q quits; Ctrl-C quits from anywhere;
    // Esc never quits. With the design as started there is nothing to lose.
    let mut app = test_app();
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit);
    let mut app = test_app();
    ctrl(&mut app, 'c');
    assert!(app.quit);
    let mut app = test_app();
    key(&mut app, KeyCode::Esc);
    key(&mut app, KeyCode::Esc);
    assert!(!app.quit);
    assert_eq!(app.focus, 0, "Esc leaves the field");
}

/// Keys typed into a field are text, Esc leaves editing or closes the
/// help and never quits, and quitting with unexported changes asks once.
#[test]
fn q_in_a_field_is_text_and_quitting_never_loses_work_silently() {
    let mut app = test_app();
    app.focus = 8; // tolerances
    assert_eq!(app.focused_field(), Some(FieldId::Tolerances));
    type_str(&mut app, "viscosity=q?");
    assert!(!app.quit, "typing q quit the program");
    assert!(!app.show_help, "typing ? opened the help");
    assert_eq!(app.input(FieldId::Tolerances).text, "viscosity=q?");
    // Help opens with F1 and Esc closes it; a second Esc only leaves the field.
    key(&mut app, KeyCode::F(1));
    assert!(app.show_help);
    key(&mut app, KeyCode::Esc);
    assert!(!app.show_help && !app.quit);
    key(&mut app, KeyCode::Esc);
    assert!(!app.quit);
    assert_eq!(app.focus, 0);
    // The form changed since it was started: q asks once, then quits.
    key(&mut app, KeyCode::Char('q'));
    assert!(!app.quit);
    assert!(
        text(&app).contains("changed since the last export"),
        "{}",
        text(&app)
    );
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit);
    // After an export nothing is lost: q quits at once.
    let mut app = test_app();
    app.export_path =
        std::env::temp_dir().join(format!("softfuse-quit-{}.json", std::process::id()));
    app.focus = 3;
    clear_field(&mut app);
    type_str(&mut app, "120um");
    key(&mut app, KeyCode::F(4));
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit);
    let _ = std::fs::remove_file(&app.export_path);
}

/// A field the user typed keeps the user's text through solve-for
/// cycling; the solved value is shown as solved and never becomes an input.
#[test]
fn cycling_solve_for_keeps_what_the_user_typed() {
    let mut app = test_app();
    let typed: Vec<String> = FieldId::ALL
        .iter()
        .map(|f| app.input(*f).text.clone())
        .collect();
    app.focus = 0;
    // Round the whole cycle of solve-for targets both ways.
    for _ in 0..6 {
        key(&mut app, KeyCode::Right);
    }
    for _ in 0..9 {
        key(&mut app, KeyCode::Left);
    }
    assert_eq!(
        app.solve_for,
        Some(Param::Modulus),
        "three to the left of Q_c"
    );
    for (f, t) in FieldId::ALL.iter().zip(&typed) {
        if app.is_solved(*f) {
            assert_ne!(
                &app.input(*f).text,
                t,
                "the solved field shows the solved value"
            );
        } else {
            assert_eq!(&app.input(*f).text, t, "{f:?} lost what the user typed");
        }
    }
    // Back to Q_c: every field is exactly as typed, and the export says so.
    for _ in 0..3 {
        key(&mut app, KeyCode::Right);
    }
    assert_eq!(app.solve_for, None);
    for (f, t) in FieldId::ALL.iter().zip(&typed) {
        assert_eq!(&app.input(*f).text, t, "{f:?}");
    }
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert_eq!(v["inputs"]["depth"]["value"], 0.002);
    assert_eq!(v["inputs"]["depth"]["source"], "given");
}

/// A result of the full solver belongs to the design it was computed
/// for. The time run's seconds depend on every input; the verification of C on A and the
/// slab only. A stale result is marked on screen and left out of the export.
#[test]
fn full_solver_results_are_marked_stale_when_their_design_changes() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(6));
    key(&mut app, KeyCode::F(5));
    wait(&mut app);
    let t = text(&app);
    assert!(t.contains("chokes after") && !t.contains("STALE"), "{t}");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert!(v["time_flux_curve"].is_object() && v["verification"].is_object());
    assert_eq!(v["time_flux_curve"]["time_scale"], v["time_scale"]["value"]);
    // A new gap: the choke time (in seconds) is stale, the verification of C(A) is not.
    app.focus = 3;
    clear_field(&mut app);
    type_str(&mut app, "50um");
    let t = screen(&app, 250, 40).join("\n");
    assert!(t.contains("STALE: for an earlier design"), "{t}");
    assert!(!t.contains("STALE: for an earlier A"), "{t}");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert!(
        v["time_flux_curve"].is_null(),
        "the export mixed designs: {}",
        v["time_flux_curve"]
    );
    assert!(!app.charts_csv().contains("time_to_choke"));
    assert!(v["verification"].is_object());
    // A new radius changes A: the verification is stale too.
    app.focus = 1;
    clear_field(&mut app);
    type_str(&mut app, "25mm");
    let t = screen(&app, 250, 40).join("\n");
    assert!(t.contains("STALE: for an earlier A"), "{t}");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert!(v["verification"].is_null() && v["time_flux_curve"].is_null());
}

/// The screen says exactly what the verification ran, and the export
/// agrees with it.
#[test]
fn verify_says_which_meshes_it_ran() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(5));
    wait(&mut app);
    let t = screen(&app, 250, 40).join("\n");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    let (mesh, reference) = (
        v["verification"]["mesh"].as_str().unwrap().to_string(),
        v["verification"]["reference_mesh"]
            .as_str()
            .unwrap()
            .to_string(),
    );
    assert!(
        t.contains(&format!(
            "({reference} mesh, error bar from the {mesh} mesh)"
        )),
        "{t}"
    );
}

/// A tolerance on the solved parameter applies around the solved
/// value, and a bad tolerance marks its field without blanking the results.
#[test]
fn tolerances_on_the_solved_parameter_and_bad_tolerances() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(2)); // solve for the gap
    assert_eq!(app.solve_for, Some(Param::Gap));
    app.focus = 8;
    type_str(&mut app, "gap=5um, modulus=10%");
    let ev = app.evaluation.as_ref().expect("evaluates");
    let band = ev.band.as_ref().expect("a tolerance band");
    assert!(band.critical_flux_min < ev.cutoff.critical_flux);
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    let gap_tol = &v["tolerance"]["tolerances"][0];
    assert_eq!(gap_tol["parameter"], "gap", "{v}");
    clear_field(&mut app);
    type_str(&mut app, "gap=5um, modulus=lots");
    assert!(app.field_error(FieldId::Tolerances).is_some());
    assert!(
        app.evaluation.is_ok(),
        "one bad tolerance blanked the results"
    );
    let t = screen(&app, 250, 40).join("\n");
    assert!(
        t.contains("cutoff Q_c") && t.contains("evaluated without it"),
        "{t}"
    );
}

/// The time-current curve is on screen from the surrogate before any
/// full run, and an operating flux above the cutoff shows its time to choke with its band.
#[test]
fn the_time_current_curve_and_the_time_to_choke_come_from_the_surrogate() {
    use softfuse_tui::app::{ChartKind, TransientState};
    let mut app = test_app();
    app.chart = ChartKind::TimeFlux;
    let t = screen(&app, 100, 30).join("\n");
    assert!(t.contains("t_choke [ms, log] vs Q/Q_c"), "{t}");
    assert!(
        matches!(app.transient, TransientState::Idle),
        "no full run was asked for"
    );
    // 40 mL/min is 1.41 Q_c: it chokes, in the surrogate's time.
    app.focus = 7;
    clear_field(&mut app);
    type_str(&mut app, "40mL/min");
    let t = text(&app);
    assert!(
        t.contains("CHOKES in 54.9") && t.contains("(surrogate)"),
        "{t}"
    );
    let o = app.evaluation.as_ref().unwrap().operating.as_ref().unwrap();
    let c = o.choke_time.unwrap();
    assert!(c.error_seconds > 0.0 && c.error_seconds < 1e-2 * c.seconds);
}

/// The charts on screen are the figures F9 exports: the time-current chart's overload
/// axis is the figure's logarithmic one (its middle tick is the geometric middle of the
/// overloads, labelled in Q/Q_c), and the profile's roof mark is drawn with its curve.
#[test]
fn the_charts_on_screen_are_the_exported_figures() {
    use softfuse_tui::app::ChartKind;
    let mut app = test_app();
    wait(&mut app);
    app.chart = ChartKind::TimeFlux;
    let figures = app.chart_figures();
    let (_, f) = figures.iter().find(|(n, _)| *n == "time-current").unwrap();
    let softfuse_plot::Panel::Chart(c) = &f.panels[0] else {
        panic!("not a chart")
    };
    assert!(c.x.log && c.x.label_offset == 1.0, "{:?}", c.x);
    let xs: Vec<f64> = c.series[0].points.iter().map(|p| p.0).collect();
    let (lo, hi) = (xs[0], xs[xs.len() - 1]);
    let middle = 1.0 + (lo * hi).sqrt();
    let label = units::significant(middle, 3);
    let label = label.trim_end_matches('0').trim_end_matches('.');
    let t = screen(&app, 100, 30).join("\n");
    assert!(
        t.contains(label),
        "tick {label} (Q/Q_c between {} and {}):\n{t}",
        1.0 + lo,
        1.0 + hi
    );
    // A linear axis from 1 to 5 would put 3 in the middle.
    assert!(!t.contains("  3  "), "{t}");
}

/// F6 draws the design's time-flux curve in seconds, and runs
/// the operating flux too when it lies above the cutoff.
#[test]
fn the_time_run_draws_the_time_flux_curve_with_the_operating_flux() {
    use softfuse_tui::app::{ChartKind, TIME_FLUX_RATIOS, TransientState};
    let mut app = test_app();
    // The preset's 20 mL/min is below Q_c = 28.3 mL/min: the curve, and no operating point.
    key(&mut app, KeyCode::F(6));
    assert!(matches!(app.transient, TransientState::Running { .. }));
    assert_eq!(app.chart, ChartKind::TimeFlux, "F6 shows its chart");
    let _ = text(&app);
    wait(&mut app);
    let t = text(&app);
    assert!(t.contains("at 1.05 Q_c chokes after"), "{t}");
    assert!(t.contains("does not choke"), "{t}");
    assert!(t.contains("t_choke [ms, log] vs Q/Q_c"), "{t}");
    let TransientState::Done(c) = &app.transient else {
        panic!("{t}")
    };
    assert_eq!(c.points.len(), TIME_FLUX_RATIOS.len());
    for (p, r) in c.points.iter().zip(TIME_FLUX_RATIOS) {
        assert_eq!(p.flux_ratio, r);
        assert!((p.choke_time / (p.choke_time_scaled * c.time_scale) - 1.0).abs() < 1e-12);
    }
    assert!(
        c.points
            .windows(2)
            .all(|w| w[1].choke_time < w[0].choke_time),
        "the time to choke falls as the overload grows"
    );
    // The operating flux above the cutoff joins the curve.
    app.focus = 7;
    clear_field(&mut app);
    type_str(&mut app, "40mL/min");
    assert!(
        text(&app).contains("STALE"),
        "the old curve is for 20 mL/min"
    );
    key(&mut app, KeyCode::F(6));
    wait(&mut app);
    let t = text(&app);
    assert!(t.contains("at the operating flux 40.000 mL/min"), "{t}");
    let TransientState::Done(c) = &app.transient else {
        panic!("{t}")
    };
    let op: Vec<_> = c.points.iter().filter(|p| p.operating).collect();
    assert_eq!(op.len(), 1);
    assert!((op[0].flux / (40e-6 / 60.0) - 1.0).abs() < 1e-12);
    assert!(c.operating_below_cutoff.is_none());
    // Exported with the design, and its points in the chart CSV.
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert_eq!(
        v["time_flux_curve"]["points"].as_array().map(Vec::len),
        Some(TIME_FLUX_RATIOS.len() + 1)
    );
    let csv = app.charts_csv();
    assert_eq!(
        csv.matches("time_to_choke,").count(),
        TIME_FLUX_RATIOS.len() + 1
    );
}

#[test]
fn very_long_cells_are_sized_but_not_solved_in_the_ui() {
    let mut app = test_app();
    app.focus = 1; // radius
    clear_field(&mut app);
    type_str(&mut app, "2m"); // A = 1000
    let t = text(&app);
    assert!(t.contains("cutoff Q_c ="), "{t}");
    assert!(t.contains("full solves are left to"), "{t}");
    key(&mut app, KeyCode::F(5));
    assert!(matches!(app.verify, VerifyState::Idle));
    key(&mut app, KeyCode::F(6));
    assert!(matches!(
        app.transient,
        softfuse_tui::app::TransientState::Idle
    ));
    assert!(!app.busy());
}

#[test]
fn the_bulk_modulus_field_shifts_the_cutoff_or_explains_why_there_is_none() {
    let mut app = test_app();
    let before = preset_qc(1.0);
    // From the gap (the first focus) down to the last field, the bulk modulus.
    for _ in 0..6 {
        key(&mut app, KeyCode::Down);
    }
    assert_eq!(app.focused_field(), Some(FieldId::Bulk));
    assert!(text(&app).contains("incompressible slab assumed"));
    type_str(&mut app, "2MPa");
    let t = text(&app);
    assert!(t.contains("no cutoff") && t.contains("throttles"), "{t}");
    assert!(!t.contains("cutoff Q_c ="));
    clear_field(&mut app);
    type_str(&mut app, "20MPa");
    let t = text(&app);
    let ev = app.evaluation.as_ref().unwrap();
    assert!(
        ev.cutoff.critical_flux > before,
        "compressibility raises Q_c"
    );
    assert!(
        t.contains(&format!("cutoff Q_c = {}", flux(ev.cutoff.critical_flux))),
        "{t}"
    );
    assert!(app.input(FieldId::Bulk).text == "20MPa");
}

/// The screens as insta snapshots at the two sizes the README promises: a layout or text
/// change shows as a reviewed diff (`INSTA_UPDATE=always cargo test -p softfuse-tui --test
/// headless snapshot` accepts it). The default design with its profile delivered (the
/// profile solve is deterministic), the help, and an inline input error.
#[test]
fn screens_snapshot_at_80x24_and_100x30() {
    let mut app = App::new();
    wait(&mut app);
    for (w, h) in [(80, 24), (100, 30)] {
        insta::assert_snapshot!(
            format!("first_screen_{w}x{h}"),
            screen(&app, w, h).join("\n")
        );
    }
    key(&mut app, KeyCode::F(1));
    insta::assert_snapshot!("help_80x24", screen(&app, 80, 24).join("\n"));
    key(&mut app, KeyCode::Esc);
    clear_field(&mut app);
    type_str(&mut app, "-3 mm");
    key(&mut app, KeyCode::Enter);
    insta::assert_snapshot!("input_error_100x30", screen(&app, 100, 30).join("\n"));
}

/// `NO_COLOR` draws without colours (modifiers such as bold stay).
#[test]
fn no_color_draws_without_colours() {
    let mut app = test_app();
    let coloured = |app: &App| {
        let mut t = Terminal::new(TestBackend::new(100, 30)).unwrap();
        t.draw(|f| softfuse_tui::ui::draw(f, app)).unwrap();
        t.backend()
            .buffer()
            .content
            .iter()
            .filter(|c| {
                c.fg != ratatui::style::Color::Reset || c.bg != ratatui::style::Color::Reset
            })
            .count()
    };
    assert!(coloured(&app) > 0, "the default view has colours");
    app.no_color = true;
    assert_eq!(coloured(&app), 0);
}

/// A warning cut by a small results panel can be read whole (F3), and
/// any key closes the popup without acting (nor quitting).
#[test]
fn every_warning_can_be_read_whole() {
    let mut app = test_app();
    let ev = app.evaluation.as_ref().expect("the preset evaluates");
    let warning = ev.report.warnings[0].message.clone();
    let tail: String = {
        let words: Vec<&str> = warning.split_whitespace().collect();
        words[words.len() - 4..].join(" ")
    };
    let t = screen(&app, 80, 24).join("\n");
    assert!(
        !t.contains(&tail),
        "the panel is expected to cut the warning:\n{t}"
    );
    assert!(t.contains("F3 warnings (1)"), "{t}");
    key(&mut app, KeyCode::F(3));
    let t = screen(&app, 80, 24).join(" ");
    let flat: String = t.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains(&tail), "`{tail}` not in the popup:\n{t}");
    key(&mut app, KeyCode::Char('q'));
    assert!(
        !app.quit && !app.show_messages,
        "a key closes the popup, q included"
    );
}

/// F9 (and Ctrl-P) write the design's charts as SVG beside the JSON export, with
/// their axis labels, never overwriting; the profile only once it is solved.
#[test]
fn f9_exports_the_charts_as_svg_beside_the_json() {
    let dir = std::env::temp_dir().join(format!("softfuse-charts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut app = test_app();
    app.export_path = dir.join("fuse.json");
    wait(&mut app);
    key(&mut app, KeyCode::F(9));
    let names = ["profile", "branch", "sweep", "time-current", "law"];
    let labels = [
        "slab surface height -w/b",
        "bulge height beta/b",
        "cutoff flux Q_c (mL/min)",
        "time to choke (",
        "law at r_in",
    ];
    for (name, label) in names.iter().zip(labels) {
        let path = dir.join(format!("fuse-{name}.svg"));
        let svg = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(svg.starts_with("<svg") && svg.contains(label), "{name}");
    }
    assert!(text(&app).contains("exported 5 charts as SVG"));
    // Again with Ctrl-P: new numbered files, the first ones kept.
    ctrl(&mut app, 'p');
    assert!(dir.join("fuse-branch-2.svg").exists());
    assert!(dir.join("fuse-branch.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The test app with `offset` typed into the inlet-offset field, evaluated.
fn app_with_offset(offset: &str) -> App {
    let mut app = test_app();
    wait(&mut app);
    for _ in 0..7 {
        key(&mut app, KeyCode::Down);
    }
    assert_eq!(app.focused_field(), Some(FieldId::InletOffset));
    type_str(&mut app, offset);
    wait(&mut app);
    app
}

/// An inlet offset turns the profile chart into the rim bulge against the angle
/// from the inlet's side, solved by the off-centre solver at the operating flux (coarse
/// mesh) in the background; its data goes into the charts' CSV; clearing the offset
/// brings the radial profile back.
#[test]
fn an_inlet_offset_draws_the_rim_bulge_by_angle() {
    let mut app = app_with_offset("3mm");
    let t = text(&app);
    assert!(t.contains("rim bulge/b: max 0.35"), "{t}");
    // The results line gives the solved minimum gap, not the centred cell's.
    assert!(t.contains("(off-centre solve, coarse mesh)"), "{t}");
    assert!(t.contains("rim flux/mean"), "{t}");
    let softfuse_tui::app::ProfileState::RimReady(r) = &app.profile else {
        panic!("{:?}", app.profile)
    };
    // A = 15: the inlet's side bulges most.
    assert_eq!(r.bulge_angle_deg, 0.0);
    assert!(r.bulge[0] > r.bulge[r.bulge.len() - 1]);
    let csv = app.charts_csv();
    assert_eq!(
        csv.lines().filter(|l| l.starts_with("rim_bulge,")).count(),
        17
    );
    assert!(!csv.contains("\nprofile,"));
    // F9's figure of it is the rim bulge by angle.
    let figures = app.chart_figures();
    let (_, profile) = figures.iter().find(|(n, _)| *n == "profile").unwrap();
    let softfuse_plot::Panel::Chart(c) = &profile.panels[0] else {
        panic!("not a chart")
    };
    assert!(c.title.starts_with("rim bulge at Q/Q_c"), "{}", c.title);
    clear_field(&mut app);
    wait(&mut app);
    assert!(text(&app).contains("-w/b vs r/R_o"));
    assert!(matches!(
        app.profile,
        softfuse_tui::app::ProfileState::Ready(_)
    ));
}

/// F5 verifies an off-centre design with the off-centre solver, one mesh lower
/// than a centred design (the TUI's memory budget): the screen names the meshes, and the
/// solver's C agrees with the off-centre surrogate's within the two bars.
#[test]
fn f5_verifies_an_off_centre_design() {
    let mut app = app_with_offset("12mm");
    key(&mut app, KeyCode::F(5));
    wait(&mut app);
    let t = screen(&app, 250, 40).join("\n");
    assert!(t.contains("solver C = "), "{t}");
    assert!(t.contains("mesh, error bar from the coarse mesh)"), "{t}");
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    let solver = v["verification"]["solver_c"].as_f64().unwrap();
    let error = v["verification"]["solver_c_error"].as_f64().unwrap();
    let surrogate = v["verification"]["surrogate_c"].as_f64().unwrap();
    let band = v["verification"]["surrogate_c_error"].as_f64().unwrap();
    eprintln!("solver {solver} ± {error}, surrogate {surrogate} ± {band}");
    // The off-centre surrogate's C (A = 15, eps = 0.4) against the off-centre solver's.
    assert!(
        (solver - surrogate).abs() <= error + band,
        "{solver} {surrogate}"
    );
    assert!(error > 0.0 && error < 1e-2, "{error}");
}
