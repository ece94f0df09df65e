//! The TUI under random key, paste and resize sequences (TestBackend), with the
//! invariants a user relies on: no panic; the screen is never blank (the title, or the
//! "terminal too small" message); no inf or NaN is ever drawn; and what is drawn agrees
//! with the model (the cutoff shown is the model's, an invalid design shows its error,
//! an open popup is drawn), in either geometry (F10 and Ctrl-K switch it).
//!
//! CI runs a bounded number of sequences; a long run is
//! `SOFTFUSE_FUZZ_CASES=100000 cargo test --release -p softfuse-tui --test key_sequences`.

use proptest::prelude::*;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::{App, Geometry};

/// 200 sequences from a fixed seed in CI (reproducible); `SOFTFUSE_FUZZ_CASES` for a
/// long run from a random seed (printed by proptest on failure).
fn config() -> ProptestConfig {
    match std::env::var("SOFTFUSE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        Some(cases) => ProptestConfig::with_cases(cases),
        None => ProptestConfig {
            rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_215),
            ..ProptestConfig::with_cases(200)
        },
    }
}

#[derive(Debug, Clone)]
enum Step {
    Key(KeyCode, bool),
    /// A burst: a paste followed by keys queued behind it (its tail).
    Burst(String, Vec<char>),
    Resize(u16, u16),
    /// Let the background jobs report.
    Poll,
}

fn key_code() -> impl Strategy<Value = (KeyCode, bool)> {
    let chars = prop::sample::select(
        "0123456789.eE-+ qQ?xumMnkPa/Ls%=,±µ@C:glycerowatsyd "
            .chars()
            .collect::<Vec<_>>(),
    );
    prop_oneof![
        6 => chars.prop_map(|c| (KeyCode::Char(c), false)),
        3 => prop::sample::select(vec![
            KeyCode::Up,
            KeyCode::Down,
            KeyCode::Left,
            KeyCode::Right,
            KeyCode::Home,
            KeyCode::End,
            KeyCode::Tab,
            KeyCode::BackTab,
            KeyCode::Enter,
            KeyCode::Backspace,
            KeyCode::Delete,
            KeyCode::Esc,
        ])
        .prop_map(|k| (k, false)),
        // F5 and F6 start full solves: rarer.
        1 => prop::sample::select(vec![1u8, 2, 3, 4, 5, 6, 7, 8, 9]).prop_map(|n| (KeyCode::F(n), false)),
        // The geometry key: as often as the other F-keys together.
        1 => Just((KeyCode::F(10), false)),
        1 => prop::sample::select(vec!['u', 'n', 'g', 'x', 'e', 'c', 'k'])
            .prop_map(|c| (KeyCode::Char(c), true)),
    ]
}

fn step() -> impl Strategy<Value = Step> {
    let paste = prop_oneof![
        "[ -~]{0,30}",
        "[0-9.e]{1,8}(um|mm|Pa|kPa|mL/min|Pa.s)",
        Just("12\u{1b}[201~".to_string()),
        "\\PC{0,12}",
    ];
    prop_oneof![
        20 => key_code().prop_map(|(k, ctrl)| Step::Key(k, ctrl)),
        2 => (paste, prop::collection::vec(prop::sample::select(vec!['q', 'Q', '?', '1', 'x']), 0..4))
            .prop_map(|(p, tail)| Step::Burst(p, tail)),
        1 => (20u16..220, 5u16..70).prop_map(|(w, h)| Step::Resize(w, h)),
        1 => Just(Step::Poll),
    ]
}

fn lines(app: &App, w: u16, h: u16) -> Vec<String> {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("a test terminal");
    t.draw(|f| softfuse_tui::ui::draw(f, app))
        .expect("drawing never fails");
    let buf = t.backend().buffer();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>())
        .collect()
}

fn check_screen(app: &App, w: u16, h: u16) -> Result<(), TestCaseError> {
    let screen = lines(app, w, h);
    let all = screen.join("\n");
    prop_assert!(!all.trim().is_empty(), "a blank {w}x{h} screen");
    // `A = inf` names the 2D limit in a warning; a number is never inf. A wrapped
    // warning may split the name, so the check reads the text joined.
    let flat = all
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace("(A = inf)", "(the 2D limit)");
    if w >= 80 && h >= 24 {
        prop_assert!(screen[0].contains("softfuse"), "no title:\n{all}");
    } else {
        prop_assert!(flat.contains("needs at least 80x24"), "{w}x{h}:\n{all}");
    }
    for bad in ["NaN", "= inf", "inf ±", "± inf", "-inf", "null"] {
        prop_assert!(!flat.contains(bad), "`{bad}` drawn:\n{all}");
    }
    Ok(())
}

/// The large screen shows everything: the model's cutoff, or its error, or the popup.
fn check_model_drawn(app: &App) -> Result<(), TestCaseError> {
    let all = lines(app, 220, 70).join("\n");
    if app.show_help {
        prop_assert!(all.contains("Help (F1 or Esc closes)"), "{all}");
        return Ok(());
    }
    if app.show_messages {
        prop_assert!(all.contains("Warnings and notes"), "{all}");
        return Ok(());
    }
    if app.geometry == Geometry::Channel {
        prop_assert!(all.contains("◀ channel fuse ▶"), "{all}");
        match &app.channel {
            Ok(ev) => {
                let c = &ev.cutoff;
                let (q, unit) = units::display(Kind::Flux, c.cutoff, UnitSystem::Engineering);
                let shown = format!(
                    "cutoff Q_c = {} ± {} {unit}",
                    units::significant(q, 6),
                    units::sci(c.cutoff_error * q / c.cutoff, 2)
                );
                prop_assert!(all.contains(&shown), "`{shown}` not drawn:\n{all}");
            }
            Err(e) => {
                let first: String = e.chars().take(40).collect();
                prop_assert!(
                    all.contains(&format!("✗ {first}")),
                    "the channel's error `{e}` not drawn:\n{all}"
                );
            }
        }
        return Ok(());
    }
    match &app.evaluation {
        Ok(ev) => {
            let (q, unit) =
                units::display(Kind::Flux, ev.cutoff.critical_flux, UnitSystem::Engineering);
            let shown = format!("cutoff Q_c = {} {unit}", units::significant(q, 5));
            prop_assert!(all.contains(&shown), "`{shown}` not drawn:\n{all}");
        }
        Err(_) => prop_assert!(
            all.contains('✗'),
            "an invalid design without its error:\n{all}"
        ),
    }
    Ok(())
}

fn new_app() -> App {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    app.transient_mesh = MeshSpec::coarse();
    // Exports go nowhere (a directory that does not exist): the failure path, no files.
    app.export_path = std::env::temp_dir()
        .join("softfuse-no-such-directory-for-the-key-fuzz")
        .join("design.json");
    app
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_key_paste_and_resize_sequences_keep_the_ui_consistent(
        steps in prop::collection::vec(step(), 1..60)
    ) {
        let mut app = new_app();
        let (mut w, mut h) = (100u16, 30u16);
        for s in steps {
            match s {
                Step::Key(code, ctrl) => {
                    let m = if ctrl { KeyModifiers::CONTROL } else { KeyModifiers::NONE };
                    app.handle_events([Event::Key(KeyEvent::new(code, m))]);
                }
                Step::Burst(text, tail) => {
                    let quit_before = app.quit;
                    let mut burst = vec![Event::Paste(text)];
                    burst.extend(tail.into_iter().map(|c| {
                        Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
                    }));
                    app.handle_events(burst);
                    // The tail of a paste is text: it never quits.
                    prop_assert_eq!(app.quit, quit_before);
                }
                Step::Resize(nw, nh) => (w, h) = (nw, nh),
                Step::Poll => app.poll_workers(),
            }
            if app.quit {
                // Ctrl-C or q on the solve-for row: the program ends here.
                break;
            }
            check_screen(&app, w, h)?;
            check_model_drawn(&app)?;
        }
    }
}

/// A paste containing the end-of-paste sequence followed by `q` (the
/// terminal delivers `q` as a key right behind the paste) does not quit.
#[test]
fn a_paste_whose_tail_is_q_does_not_quit() {
    for focus_field in [true, false] {
        let mut app = new_app();
        if !focus_field {
            app.focus = 0; // the solve-for row, where a typed q quits
        }
        app.handle_events([
            Event::Paste("12\u{1b}[201~".into()),
            Event::Key(KeyEvent::new(KeyCode::Char('q'), KeyModifiers::NONE)),
        ]);
        assert!(!app.quit, "focus on a field: {focus_field}");
    }
    // Typed on its own (its own burst) on the solve-for row, q still quits.
    let mut app = new_app();
    app.focus = 0;
    app.handle_events([Event::Key(KeyEvent::new(
        KeyCode::Char('q'),
        KeyModifiers::NONE,
    ))]);
    assert!(app.quit);
}
