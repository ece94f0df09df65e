//! What the form shows of its inputs: a modulus given by a material's name, a viscosity
//! by composition and temperature, or a Young's modulus with the value it is taken as;
//! results cut at the panel's foot marked, and a wide form's placeholders whole.

mod common;

use common::{ctrl, key, screen, text, type_str};
use ratatui::crossterm::event::KeyCode;
use softfuse_design::verify::MeshSpec;
use softfuse_tui::app::App;

fn set(app: &mut App, focus: usize, value: &str) {
    app.focus = focus;
    ctrl(app, 'u');
    type_str(app, value);
}

#[test]
fn named_inputs_show_the_values_they_are_taken_as() {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    assert!(
        !text(&app).contains("taken as"),
        "plain values need no line"
    );
    set(&mut app, 4, "sylgard527");
    set(&mut app, 5, "glycerol:80%@25C");
    let t = text(&app);
    assert!(
        t.contains("taken as G = 1150.0 Pa (sylgard527), mu = 45.350 mPa.s"),
        "{t}"
    );
    // A Young's modulus with the incompressible slab: G = E/3.
    set(&mut app, 4, "E=3kPa");
    key(&mut app, KeyCode::End);
    let t = text(&app);
    assert!(
        t.contains("taken as G = 1000.0 Pa (from Young's modulus)"),
        "{t}"
    );
}

#[test]
fn cut_results_are_marked_and_a_wide_form_shows_its_placeholders() {
    let app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    let small = screen(&app, 80, 24).join("\n");
    assert!(small.contains("▼ more: F3"), "{small}");
    let wide = screen(&app, 200, 50).join("\n");
    assert!(!wide.contains("▼ more"), "{wide}");
    assert!(
        wide.contains("incompressible (or 2GPa, nu=0.4999)"),
        "{wide}"
    );
    assert!(wide.contains("e.g. gap=5um, modulus=10%"), "{wide}");
}

/// A message longer than the terminal is wide takes two rows, so that the quit question
/// is read whole at 100 columns.
#[test]
fn a_long_message_is_read_whole() {
    let mut app = App::with_meshes(MeshSpec::coarse(), MeshSpec::coarse());
    set(&mut app, 3, "95um");
    ctrl(&mut app, 'c');
    assert!(!app.quit, "asks once");
    let rows = screen(&app, 100, 30);
    let message: Vec<&str> = rows[rows.len() - 3..rows.len() - 1]
        .iter()
        .map(|r| r.trim())
        .collect();
    assert!(
        message.join(" ").ends_with("quits without saving"),
        "{message:?}"
    );
}
