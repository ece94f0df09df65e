//! What the form's named inputs stand for: a modulus given by a material's name, a
//! viscosity by composition and temperature, or a Young's modulus is shown with the value
//! it is taken as.

mod common;

use common::{ctrl, text, type_str};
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
    let t = text(&app);
    assert!(
        t.contains("taken as G = 1000.0 Pa (from Young's modulus)"),
        "{t}"
    );
}
