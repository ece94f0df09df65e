//! The channel fuse in the TUI (TestBackend, driven by key events as in headless.rs): the
//! geometry key, the channel's cutoff and sizing against softfuse-design's numbers (and
//! the CLI's for the README's wide channel), the refusal of a narrow channel in one line,
//! the text kept across geometry switches, the full solves left to the CLI, the export
//! and quitting.

mod common;

use common::{ctrl, key, screen, text, type_str};
use ratatui::crossterm::event::KeyCode;
use softfuse_design::channel::{ChannelCutoff, ChannelDesign, ChannelText};
use softfuse_design::channel_size::ChannelParam;
use softfuse_design::surrogate::channel::ChannelSurrogate;
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::{App, FieldId, Geometry, TransientState, VerifyState};

/// A screen wide enough that every result and message is one line.
fn wide(app: &App) -> String {
    screen(app, 320, 45).join("\n")
}

/// Focuses `f` in the shown form, clears it and types `s`.
fn set(app: &mut App, f: FieldId, s: &str) {
    let row = app
        .fields()
        .iter()
        .position(|g| *g == f)
        .unwrap_or_else(|| panic!("{f:?} is not in the {:?} form", app.geometry));
    app.focus = row + 1;
    ctrl(app, 'u');
    type_str(app, s);
}

fn test_app() -> App {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    app.transient_mesh = MeshSpec::coarse();
    app
}

/// The app switched to the channel fuse with F10.
fn channel_app() -> App {
    let mut app = test_app();
    key(&mut app, KeyCode::F(10));
    assert_eq!(app.geometry, Geometry::Channel);
    app
}

/// The README's wide channel: L 16 mm, W 64 mm, d 2 mm, b 60 µm, G 880 Pa, water.
fn readme_channel() -> App {
    let mut app = channel_app();
    set(&mut app, FieldId::Gap, "60um");
    set(&mut app, FieldId::Viscosity, "water");
    app
}

fn surrogate() -> &'static ChannelSurrogate {
    ChannelSurrogate::embedded().as_ref().unwrap()
}

/// The design crate's channel design of the form's text.
fn design_of(app: &App) -> ChannelDesign {
    let t = |f: FieldId| Some(app.typed_text(f));
    ChannelDesign::parse(&ChannelText {
        length: t(FieldId::ChannelLength),
        width: t(FieldId::ChannelWidth),
        depth: t(FieldId::Depth),
        gap: t(FieldId::Gap),
        modulus: t(FieldId::Modulus),
        viscosity: t(FieldId::Viscosity),
    })
    .unwrap()
}

/// `value ± band unit` as the CLI prints it.
fn with_error(kind: Kind, v: f64, e: f64) -> String {
    let (x, unit) = units::display(kind, v, UnitSystem::Engineering);
    format!(
        "{} ± {} {unit}",
        units::significant(x, 6),
        units::sci(e * x / v, 2)
    )
}

fn shows_cutoff(t: &str, c: &ChannelCutoff) {
    let q = format!(
        "cutoff Q_c = {}",
        with_error(Kind::Flux, c.cutoff, c.cutoff_error)
    );
    assert!(t.contains(&q), "`{q}` not shown:\n{t}");
    let cc = format!(
        "C_ch = {} ± {}",
        units::significant(c.constant.c_crit, 6),
        units::sci(c.constant.error, 2)
    );
    assert!(t.contains(&cc), "`{cc}` not shown:\n{t}");
    let ratios = format!("L/d = {:.4}   W/d = {:.4}", c.length_ratio, c.width_ratio);
    assert!(t.contains(&ratios), "`{ratios}` not shown:\n{t}");
}

#[test]
fn switching_to_the_channel_shows_its_cutoff_from_the_design_crate() {
    let mut app = test_app();
    let radial = text(&app);
    assert!(radial.contains("◀ radial cell ▶  F10"), "{radial}");
    key(&mut app, KeyCode::F(10));
    let t = text(&app);
    assert!(t.contains("◀ channel fuse ▶  F10"), "{t}");
    assert!(t.contains("channel fuse sizing — cutoff Q_c from the six inputs"));
    for label in ["length L", "width W", "depth d", "gap b", "operating Q"] {
        assert!(t.contains(label), "{label}:\n{t}");
    }
    // The radial cell's own fields are not on the channel's form.
    for label in ["radius R_o", "tolerances", "bulk modulus", "inlet offset"] {
        assert!(!t.contains(label), "{label}:\n{t}");
    }
    // At once a result: the default channel with the shared fields (the radial cell's
    // gap and viscosity) is the README's L/d = 8, W/d = 32.
    let c = design_of(&app).cutoff(surrogate()).unwrap();
    shows_cutoff(&t, &c);
    assert!(t.contains("L/d = 8.0000   W/d = 32.0000"), "{t}");
    // The operating flux (shared, 20 mL/min) against the cutoff.
    let ratio = 20e-6 / 60.0 / c.cutoff;
    assert!(
        t.contains(&format!("Q/Q_c = {}", units::significant(ratio, 4))),
        "{t}"
    );
    // The README's wide channel gives the CLI's numbers (`softfuse qc --channel-length
    // 16mm --channel-width 64mm --depth 2mm --gap 60um --modulus 880Pa --viscosity water`).
    let app = readme_channel();
    let t = text(&app);
    assert!(t.contains("C_ch = 1.50600 ± 2.99e-2"), "{t}");
    assert!(t.contains("cutoff Q_c = 1.37405 ± 2.73e-2 mL/min"), "{t}");
    shows_cutoff(&t, &design_of(&app).cutoff(surrogate()).unwrap());
    let flux_scale = units::format(
        Kind::Flux,
        design_of(&app).flux_scale(),
        UnitSystem::Engineering,
    );
    assert!(
        t.contains(&format!("flux scale G b^4 W/(12 mu d^2) = {flux_scale}")),
        "{t}"
    );
}

#[test]
fn editing_a_channel_field_moves_the_cutoff_and_switching_keeps_the_text() {
    let mut app = test_app();
    // Radial work first: its own fields and a shared one.
    set(&mut app, FieldId::Radius, "25mm");
    set(&mut app, FieldId::Tolerances, "gap=5um");
    key(&mut app, KeyCode::F(10));
    // The channel's own field, then a shared one.
    set(&mut app, FieldId::ChannelLength, "24mm");
    let c = design_of(&app).cutoff(surrogate()).unwrap();
    assert!((c.length_ratio - 12.0).abs() < 1e-12);
    shows_cutoff(&text(&app), &c);
    set(&mut app, FieldId::Depth, "3mm");
    let c = design_of(&app).cutoff(surrogate()).unwrap();
    shows_cutoff(&text(&app), &c);
    // Ctrl-K switches as F10 does, from inside a field: no text typed.
    assert_eq!(app.focused_field(), Some(FieldId::Depth));
    ctrl(&mut app, 'k');
    assert_eq!(app.geometry, Geometry::Radial);
    assert_eq!(
        app.focused_field(),
        Some(FieldId::Depth),
        "the focus stays on the shared field"
    );
    assert_eq!(app.input(FieldId::Depth).text, "3mm", "shared");
    assert_eq!(app.input(FieldId::Radius).text, "25mm");
    assert_eq!(app.input(FieldId::Tolerances).text, "gap=5um");
    let t = text(&app);
    assert!(t.contains("25mm") && t.contains("3mm"), "{t}");
    assert!(
        t.contains("cutoff Q_c = "),
        "the radial result is back:\n{t}"
    );
    assert!(
        !t.contains("24mm"),
        "the channel's length on the radial form:\n{t}"
    );
    // And back: the channel's own text is still there, and so is its result.
    ctrl(&mut app, 'k');
    assert_eq!(app.input(FieldId::ChannelLength).text, "24mm");
    assert_eq!(app.input(FieldId::ChannelWidth).text, "64mm");
    shows_cutoff(&text(&app), &design_of(&app).cutoff(surrogate()).unwrap());
    // A field the channel does not have hands the focus to its first field.
    key(&mut app, KeyCode::F(10));
    set(&mut app, FieldId::InletOffset, "");
    key(&mut app, KeyCode::F(10));
    assert_eq!(app.focused_field(), Some(FieldId::ChannelLength));
    // Moving through the channel's form wraps at its last field (operating Q).
    for _ in 0..8 {
        key(&mut app, KeyCode::Down);
    }
    assert_eq!(app.focus, 0, "the solve-for row after the last field");
    key(&mut app, KeyCode::Up);
    assert_eq!(app.focused_field(), Some(FieldId::Flux));
}

#[test]
fn a_narrow_channel_is_refused_inline_in_one_line() {
    let mut app = channel_app();
    set(&mut app, FieldId::ChannelWidth, "4mm");
    let refusal = design_of(&app).cutoff(surrogate()).unwrap_err().to_string();
    assert!(!refusal.contains('\n'));
    let t = wide(&app);
    // The refusal may wrap over the results panel's lines (right of the design panel's
    // `││`): compare that panel's text with its lines joined.
    let words = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let results: String = t
        .lines()
        .filter_map(|l| {
            l.split_once("││")
                .map(|(_, r)| r.trim_end_matches('│').to_string())
        })
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        words(&results).contains(&words(&format!("✗ {refusal}"))),
        "`{refusal}`:\n{t}"
    );
    assert!(
        refusal.starts_with("channel: "),
        "it names the channel: {refusal}"
    );
    assert!(!t.contains("cutoff Q_c ="), "{t}");
    // Nothing crashed: the other keys still work, and a wide channel comes back.
    key(&mut app, KeyCode::F(5));
    key(&mut app, KeyCode::F(4));
    assert!(wide(&app).contains("export failed: channel: "));
    set(&mut app, FieldId::ChannelWidth, "64mm");
    assert!(text(&app).contains("cutoff Q_c ="));
    // A bad value marks its field and names it.
    set(&mut app, FieldId::ChannelLength, "16 Pa");
    let t = text(&app);
    let row = t.lines().find(|l| l.contains("length L")).unwrap();
    assert!(row.contains("✗ 16 Pa"), "{row}");
    assert!(t.contains("channel-length: `16 Pa`"), "{t}");
    assert!(t.contains("fix the fields marked ✗"), "{t}");
    set(&mut app, FieldId::ChannelLength, "");
    assert!(text(&app).contains("channel-length: missing"));
}

#[test]
fn solving_for_the_gap_gives_the_design_crates_value() {
    let mut app = readme_channel();
    set(&mut app, FieldId::Target, "2mL/min");
    app.focus = 0;
    key(&mut app, KeyCode::Right);
    assert_eq!(app.channel_solve_for, Some(ChannelParam::Gap));
    let t = text(&app);
    assert!(
        t.contains("channel fuse sizing — the gap for a target Q_c"),
        "{t}"
    );
    let z = design_of(&app)
        .size(ChannelParam::Gap, 2e-6 / 60.0, surrogate())
        .unwrap();
    let sol = &z.solutions[0];
    // The CLI's `size gap --target 2mL/min ...`: 65.9034 ± 0.328 µm.
    assert!(t.contains("gap b = 65.9034 ± 3.28e-1 µm"), "{t}");
    assert!(
        t.contains(&format!(
            "gap b = {}",
            with_error(Kind::Length, sol.value, sol.band)
        )),
        "{t}"
    );
    // The field shows the solved value, the cutoff is the target's.
    let shown = units::format_digits(Kind::Length, sol.value, UnitSystem::Engineering, 8);
    assert_eq!(app.input(FieldId::Gap).text, shown);
    assert!(t.contains("cutoff Q_c = 2.00000"), "{t}");
    // The user's 60um is kept aside: back to Q_c it returns.
    assert_eq!(app.typed_text(FieldId::Gap), "60um");
    // Every other choice against the design crate: its first solution, or its error.
    let kinds = [
        (ChannelParam::Depth, Kind::Length),
        (ChannelParam::Modulus, Kind::Pressure),
        (ChannelParam::Viscosity, Kind::Viscosity),
        (ChannelParam::Width, Kind::Length),
        (ChannelParam::Length, Kind::Length),
    ];
    for (p, kind) in kinds {
        key(&mut app, KeyCode::Right);
        assert_eq!(app.channel_solve_for, Some(p));
        let t = wide(&app);
        match design_of(&app).size(p, 2e-6 / 60.0, surrogate()) {
            Ok(z) => {
                for s in &z.solutions {
                    let v = with_error(kind, s.value, s.band);
                    assert!(t.contains(&v), "{p:?}: `{v}`:\n{t}");
                }
            }
            Err(e) => assert!(t.contains(&format!("✗ {e}")), "{p:?}: {e}\n{t}"),
        }
    }
    key(&mut app, KeyCode::Right);
    assert_eq!(app.channel_solve_for, None);
    assert_eq!(app.input(FieldId::Gap).text, "60um");
    assert!(text(&app).contains("cutoff Q_c = 1.37405 ± 2.73e-2 mL/min"));
    // Typing into the solved field is refused with a hint.
    key(&mut app, KeyCode::F(2));
    set(&mut app, FieldId::Gap, "9");
    assert!(text(&app).contains("gap b is solved for"));
    // Each geometry keeps what it solves for.
    key(&mut app, KeyCode::F(10));
    assert_eq!(app.solve_for, None);
    assert_eq!(app.input(FieldId::Gap).text, "60um");
    key(&mut app, KeyCode::F(10));
    assert_eq!(app.channel_solve_for, Some(ChannelParam::Gap));
    assert_eq!(app.typed_text(FieldId::Gap), "60um");
}

#[test]
fn full_solves_and_charts_are_left_to_the_cli() {
    let mut app = readme_channel();
    key(&mut app, KeyCode::F(5));
    assert!(
        matches!(app.verify, VerifyState::Idle),
        "no channel solve runs"
    );
    let t = wide(&app);
    assert!(
        t.contains("the channel's full solve is `softfuse verify --channel-length ...`"),
        "{t}"
    );
    assert!(
        t.contains(
            "softfuse verify --channel-length 16mm --channel-width 64mm --depth 2mm --gap 60um --modulus 880Pa --viscosity water"
        ),
        "{t}"
    );
    key(&mut app, KeyCode::F(6));
    assert!(matches!(app.transient, TransientState::Idle));
    assert!(wide(&app).contains("`softfuse simulate --channel-length ...`"));
    assert!(
        app.channel_command(true)
            .ends_with("--viscosity water --flux 20mL/min")
    );
    set(&mut app, FieldId::Flux, "");
    assert!(app.channel_command(true).ends_with("--flux-ratio 1.2"));
    key(&mut app, KeyCode::F(9));
    assert!(wide(&app).contains("no chart to export"));
    key(&mut app, KeyCode::F(7));
    assert!(wide(&app).contains("the TUI draws no chart of the channel fuse"));
    assert!(matches!(app.verify, VerifyState::Idle));
    assert!(matches!(app.transient, TransientState::Idle));
    // A solved value with a space is quoted for the shell.
    set(&mut app, FieldId::Target, "2mL/min");
    key(&mut app, KeyCode::F(2));
    assert!(
        app.channel_command(false).contains("--gap '65.903"),
        "{}",
        app.channel_command(false)
    );
    // F3: the channel's warnings and notes.
    key(&mut app, KeyCode::F(3));
    assert!(wide(&app).contains("bonded side walls"));
}

#[test]
fn the_channel_export_and_quitting_never_lose_work_silently() {
    let dir = std::env::temp_dir().join(format!("softfuse-channel-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut app = readme_channel();
    app.export_path = dir.join("design.json");
    std::fs::write(&app.export_path, "keep me").unwrap();
    // Unexported: quitting asks once.
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(!app.quit);
    assert!(text(&app).contains("changed since the last export"));
    key(&mut app, KeyCode::F(4));
    assert_eq!(
        std::fs::read_to_string(&app.export_path).unwrap(),
        "keep me"
    );
    let written = dir.join("design-2.json");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&written).unwrap()).unwrap();
    assert_eq!(v["geometry"], "channel");
    assert_eq!(v["form"]["gap"], "60um");
    assert_eq!(v["form"]["viscosity"], "water");
    let c = design_of(&app).cutoff(surrogate()).unwrap();
    assert!((v["cutoff"]["cutoff"].as_f64().unwrap() / c.cutoff - 1.0).abs() < 1e-12);
    assert!(v["cutoff"]["constant"]["c_crit"].is_number());
    assert!(
        (v["operating_point"]["flux_ratio"].as_f64().unwrap() - 20e-6 / 60.0 / c.cutoff).abs()
            < 1e-9
    );
    assert!(wide(&app).contains("exported the channel fuse to"));
    // The gap and viscosity are shared: they are in the channel's export, and the
    // radial cell's own fields are as started, so q quits at once.
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit, "{}", wide(&app));
    // Without changes to the radial cell, an exported channel quits at once; switching
    // the geometry alone loses nothing.
    let mut app = channel_app();
    app.export_path = dir.join("design.json");
    set(&mut app, FieldId::ChannelLength, "24mm");
    key(&mut app, KeyCode::F(4));
    key(&mut app, KeyCode::F(10));
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit);
    // A radial export does not cover the channel's own edits: quitting asks once, and
    // says which geometry has them.
    let mut app = channel_app();
    app.export_path = dir.join("design.json");
    set(&mut app, FieldId::ChannelLength, "24mm");
    key(&mut app, KeyCode::F(10));
    key(&mut app, KeyCode::F(4));
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(!app.quit);
    assert!(
        wide(&app).contains("the channel fuse has changed since the last export: F10 shows it"),
        "{}",
        wide(&app)
    );
    key(&mut app, KeyCode::Char('q'));
    assert!(app.quit, "asked once");
    // Nor does a channel export cover the radial cell's own edits.
    let mut app = test_app();
    app.export_path = dir.join("design.json");
    set(&mut app, FieldId::Radius, "25mm");
    key(&mut app, KeyCode::F(10));
    key(&mut app, KeyCode::F(4));
    app.focus = 0;
    key(&mut app, KeyCode::Char('q'));
    assert!(!app.quit);
    assert!(wide(&app).contains("the radial cell has changed since the last export"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The channel screen as insta snapshots at 100x30 and 160x45 (the README's wide
/// channel, solving for the gap at 2 mL/min), and the narrow channel's refusal.
#[test]
fn channel_screens_snapshot() {
    let mut app = readme_channel();
    set(&mut app, FieldId::Target, "2mL/min");
    key(&mut app, KeyCode::F(2));
    for (w, h) in [(100, 30), (160, 45)] {
        insta::assert_snapshot!(
            format!("channel_gap_{w}x{h}"),
            screen(&app, w, h).join("\n")
        );
    }
    // At 80x24 every channel field and the geometry row are on the form.
    let small = screen(&app, 80, 24).join("\n");
    for label in [
        "geometry",
        "length L",
        "operating Q",
        "cutoff Q_c = 2.00000",
    ] {
        assert!(small.contains(label), "{label}:\n{small}");
    }
    key(&mut app, KeyCode::F(2)); // depth
    for _ in 0..5 {
        key(&mut app, KeyCode::F(2));
    }
    assert_eq!(app.channel_solve_for, None);
    set(&mut app, FieldId::ChannelWidth, "4mm");
    insta::assert_snapshot!("channel_narrow_100x30", screen(&app, 100, 30).join("\n"));
}
