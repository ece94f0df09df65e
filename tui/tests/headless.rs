//! The TUI drawn into an off-screen terminal (ratatui's TestBackend) and driven by key
//! events, as a person would: the first screen, editing, switching the solve-for
//! target, invalid and garbage input, help, tiny terminals, verify, export, quitting.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use softfuse_design::calc::{self, Param};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::{App, FieldId, VerifyState};
use std::time::{Duration, Instant};

fn screen(app: &App, w: u16, h: u16) -> Vec<String> {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| softfuse_tui::ui::draw(f, app)).unwrap();
    let buf = t.backend().buffer();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>())
        .collect()
}

fn text(app: &App) -> String {
    screen(app, 100, 30).join("\n")
}

fn key(app: &mut App, code: KeyCode) {
    app.handle_key(KeyEvent::new(code, KeyModifiers::NONE));
}

fn ctrl(app: &mut App, c: char) {
    app.handle_key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL));
}

fn type_str(app: &mut App, s: &str) {
    for c in s.chars() {
        key(app, KeyCode::Char(c));
    }
}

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
    App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse())
}

fn flux(v: f64) -> String {
    let (x, u) = units::display(Kind::Flux, v, UnitSystem::Engineering);
    format!("{} {u}", units::significant(x, 5))
}

fn preset_qc(gap_factor: f64) -> f64 {
    let s = softfuse_design::surrogate::embedded();
    let p = softfuse_design::materials::preset("pnas-small").unwrap();
    let d = calc::Design {
        radius: p.radius,
        depth: p.depth,
        gap: p.gap * gap_factor,
        modulus: p.modulus,
        viscosity: p.viscosity,
        slab: Default::default(),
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
    assert!(t.contains("deflection -w/b vs r/R_o"), "{t}");
    assert!(t.contains("? help") && t.contains("q quit"), "{t}");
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
    let s = softfuse_design::surrogate::embedded();
    // Each step solves for the next parameter at a new target; the previously solved
    // value stays in its field as an input.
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
        assert!(t.contains(&format!("solving for the {expected}")), "{t}");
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
    // Back to the forward calculation: the last solved radius stays as an input.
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
    key(&mut app, KeyCode::Char('?'));
    let t = text(&app);
    for k in [
        "F2",
        "F5",
        "F8",
        "F7",
        "F4",
        "Ctrl-U",
        "q  Esc  Ctrl-C",
        "Help",
    ] {
        assert!(t.contains(k), "{k} not in help:\n{t}");
    }
    key(&mut app, KeyCode::Esc);
    assert!(!app.quit && !app.show_help);
    assert!(!text(&app).contains("Help (? or Esc closes)"));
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
        full.contains("cutoff Q_c") && full.contains("q quit"),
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

#[test]
fn quit_keys() {
    for k in [KeyCode::Char('q'), KeyCode::Esc] {
        let mut app = test_app();
        key(&mut app, k);
        assert!(app.quit);
    }
    let mut app = test_app();
    ctrl(&mut app, 'c');
    assert!(app.quit);
}

#[test]
fn the_time_run_reports_the_choke_time() {
    let mut app = test_app();
    key(&mut app, KeyCode::F(6));
    assert!(matches!(
        app.transient,
        softfuse_tui::app::TransientState::Running { .. }
    ));
    let _ = text(&app);
    wait(&mut app);
    let t = text(&app);
    assert!(t.contains("at 1.05 Q_c chokes after"), "{t}");
    let softfuse_tui::app::TransientState::Done(c) = &app.transient else {
        panic!("{t}")
    };
    assert!(
        c.choke_time > 0.0
            && (c.choke_time / (c.choke_time_scaled * c.time_scale) - 1.0).abs() < 1e-12
    );
    // Exported with the design.
    let v: serde_json::Value = serde_json::from_str(&app.report_json().unwrap()).unwrap();
    assert_eq!(v["transient"]["flux_ratio"], 1.05);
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
