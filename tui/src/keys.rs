//! Every key binding in one table: the keys, where they apply, the action and the help
//! text. `App::handle_key` dispatches through [`action_for`] and the help screen is built
//! from the same table ([`help_lines`]), so the two cannot drift apart.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// The status line (fits 80 columns; F5 and F6 are on the results panel's last line).
pub const STATUS: &str =
    " ↑↓ field  F2 solve-for  F10 geometry  F4 export  F7 chart  F1 help  Ctrl-C quit";

/// What a key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    Quit,
    ToggleHelp,
    ShowMessages,
    LeaveField,
    NextSolveFor,
    PreviousSolveFor,
    /// The other geometry (radial cell, channel fuse).
    NextGeometry,
    Export,
    ExportCharts,
    Verify,
    TimeRun,
    /// The time run at the operating flux with the supply field's pump or source.
    Simulate,
    Cancel,
    NextChart,
    ClearField,
    PreviousField,
    NextField,
    CursorLeft,
    CursorRight,
    CursorHome,
    CursorEnd,
    Backspace,
    Delete,
}

/// Where a binding applies: a field being edited takes printable keys as text, so the
/// one-letter bindings act only off the fields (on the solve-for row).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    Anywhere,
    /// On the solve-for row (no field being edited).
    SolveForRow,
    /// In a text field.
    InField,
}

/// One key: its code and whether Ctrl is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    pub code: KeyCode,
    pub ctrl: bool,
}

const fn key(code: KeyCode) -> Key {
    Key { code, ctrl: false }
}

const fn ctrl(c: char) -> Key {
    Key {
        code: KeyCode::Char(c),
        ctrl: true,
    }
}

/// A binding: keys, scope, action, and its help line (keys column, text), if shown.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    pub keys: &'static [Key],
    pub scope: Scope,
    pub action: Action,
    pub help: Option<(&'static str, &'static str)>,
}

/// The key map, first match wins (help closing and Esc come before the rest).
pub const BINDINGS: &[Binding] = &[
    Binding {
        keys: &[ctrl('c')],
        scope: Scope::Anywhere,
        action: Action::Quit,
        help: Some((
            "q on 'solve for', Ctrl-C",
            "quit (asks once if not exported)",
        )),
    },
    Binding {
        keys: &[key(KeyCode::Char('q'))],
        scope: Scope::SolveForRow,
        action: Action::Quit,
        help: None,
    },
    Binding {
        keys: &[key(KeyCode::F(1))],
        scope: Scope::Anywhere,
        action: Action::ToggleHelp,
        help: Some(("F1  (? on 'solve for')", "this help (Esc closes it)")),
    },
    Binding {
        keys: &[key(KeyCode::F(3))],
        scope: Scope::Anywhere,
        action: Action::ShowMessages,
        help: Some(("F3", "every warning and note, whole")),
    },
    Binding {
        keys: &[key(KeyCode::Char('?'))],
        scope: Scope::SolveForRow,
        action: Action::ToggleHelp,
        help: None,
    },
    Binding {
        keys: &[key(KeyCode::Esc)],
        scope: Scope::InField,
        action: Action::LeaveField,
        help: Some(("Esc", "leave the field (typed keys are text)")),
    },
    Binding {
        keys: &[
            key(KeyCode::Up),
            key(KeyCode::BackTab),
            key(KeyCode::Down),
            key(KeyCode::Tab),
            key(KeyCode::Enter),
        ],
        scope: Scope::Anywhere,
        action: Action::NextField,
        help: Some(("↑ ↓  Tab  Shift-Tab  Enter", "move between fields")),
    },
    Binding {
        keys: &[key(KeyCode::Left)],
        scope: Scope::SolveForRow,
        action: Action::PreviousSolveFor,
        help: None,
    },
    Binding {
        keys: &[key(KeyCode::Right)],
        scope: Scope::SolveForRow,
        action: Action::NextSolveFor,
        help: None,
    },
    Binding {
        keys: &[
            key(KeyCode::Left),
            key(KeyCode::Right),
            key(KeyCode::Home),
            key(KeyCode::End),
        ],
        scope: Scope::InField,
        action: Action::CursorLeft,
        help: Some(("← →  Home  End", "move the cursor (on 'solve for': choose)")),
    },
    Binding {
        keys: &[key(KeyCode::Backspace), key(KeyCode::Delete), ctrl('u')],
        scope: Scope::Anywhere,
        action: Action::Backspace,
        help: Some(("Backspace  Delete  Ctrl-U", "edit / clear the field")),
    },
    Binding {
        keys: &[key(KeyCode::F(2)), ctrl('n')],
        scope: Scope::Anywhere,
        action: Action::NextSolveFor,
        help: Some(("F2  or Ctrl-N", "next 'solve for' (Q_c, b, d, G, mu, ...)")),
    },
    Binding {
        keys: &[key(KeyCode::F(10)), ctrl('k')],
        scope: Scope::Anywhere,
        action: Action::NextGeometry,
        help: Some(("F10  or Ctrl-K", "geometry: radial cell or channel fuse")),
    },
    Binding {
        keys: &[key(KeyCode::F(5)), ctrl('r')],
        scope: Scope::Anywhere,
        action: Action::Verify,
        help: Some(("F5  or Ctrl-R", "verify with the full solver (background)")),
    },
    Binding {
        keys: &[key(KeyCode::F(6)), ctrl('t')],
        scope: Scope::Anywhere,
        action: Action::TimeRun,
        help: Some((
            "F6 Ctrl-T | F11 Ctrl-O",
            "t_choke vs Q/Q_c | Q with the supply",
        )),
    },
    Binding {
        keys: &[key(KeyCode::F(11)), ctrl('o')],
        scope: Scope::Anywhere,
        action: Action::Simulate,
        // Its help line is F6's.
        help: None,
    },
    Binding {
        keys: &[key(KeyCode::F(8)), ctrl('x')],
        scope: Scope::Anywhere,
        action: Action::Cancel,
        help: Some(("F8  or Ctrl-X", "cancel the verification or time runs")),
    },
    Binding {
        keys: &[key(KeyCode::F(7)), ctrl('g')],
        scope: Scope::Anywhere,
        action: Action::NextChart,
        help: Some(("F7  or Ctrl-G", "next chart (below 200 columns)")),
    },
    Binding {
        keys: &[key(KeyCode::F(4)), ctrl('e')],
        scope: Scope::Anywhere,
        action: Action::Export,
        help: Some((
            "F4  or Ctrl-E",
            "export design + results as JSON (new file)",
        )),
    },
    Binding {
        keys: &[key(KeyCode::F(9)), ctrl('p')],
        scope: Scope::Anywhere,
        action: Action::ExportCharts,
        help: Some(("F9  or Ctrl-P", "export the charts as SVG beside it")),
    },
];

/// The action `key` has in `scope`, from [`BINDINGS`] (the first matching binding).
/// Bindings that share one help line but differ in action (up and down, the cursor
/// keys, the edit keys) are told apart here.
pub fn action_for(event: KeyEvent, scope: Scope) -> Option<Action> {
    let pressed = Key {
        code: event.code,
        ctrl: event.modifiers.contains(KeyModifiers::CONTROL),
    };
    let b = BINDINGS
        .iter()
        .find(|b| (b.scope == Scope::Anywhere || b.scope == scope) && b.keys.contains(&pressed))?;
    Some(match (b.action, pressed.code) {
        (Action::NextField, KeyCode::Up | KeyCode::BackTab) => Action::PreviousField,
        (Action::CursorLeft, KeyCode::Right) => Action::CursorRight,
        (Action::CursorLeft, KeyCode::Home) => Action::CursorHome,
        (Action::CursorLeft, KeyCode::End) => Action::CursorEnd,
        (Action::Backspace, KeyCode::Delete) => Action::Delete,
        (Action::Backspace, KeyCode::Char('u')) => Action::ClearField,
        (action, _) => action,
    })
}

/// The help screen, built once from the key map.
pub static HELP: std::sync::LazyLock<Vec<String>> = std::sync::LazyLock::new(help_lines);

/// Width of the keys column of the help.
const KEYS_COLUMN: usize = 29;
/// Width of the text column (the help box is 74 columns wide inside its frame).
const TEXT_COLUMN: usize = 43;

/// The help screen: Eq. 5, one line per binding (wrapped), the value syntax; 19 lines,
/// so that it fits an 80x24 terminal with its frame (a test holds it there).
pub fn help_lines() -> Vec<String> {
    let mut lines = vec![
        "Eq. 5: Q_c = C(A) 2 pi G b^4 R_o/(12 mu d^2), C(A) from the solver table".to_string(),
    ];
    for (keys, text) in BINDINGS.iter().filter_map(|b| b.help) {
        let mut first = true;
        let mut line = String::new();
        for word in text.split(' ') {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > TEXT_COLUMN {
                lines.push(format!(
                    "  {:<KEYS_COLUMN$} {line}",
                    if first { keys } else { "" }
                ));
                first = false;
                line.clear();
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push(format!(
            "  {:<KEYS_COLUMN$} {line}",
            if first { keys } else { "" }
        ));
    }
    lines.extend(
        [
            "Values take units: 30mm, 100um, 880Pa, 1.2kPa, 1mPa.s, 20mL/min;",
            "modulus may be sylgard527, viscosity water or glycerol (their ranges",
            "become tolerances). Tolerances: gap=5um, modulus=10%, gap=±5um.",
        ]
        .map(String::from),
    );
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_action_has_a_key_and_every_help_line_fits() {
        use Action::*;
        for a in [
            Quit,
            ToggleHelp,
            ShowMessages,
            LeaveField,
            NextSolveFor,
            PreviousSolveFor,
            NextGeometry,
            Export,
            Verify,
            TimeRun,
            Cancel,
            NextChart,
            ClearField,
            PreviousField,
            NextField,
            CursorLeft,
            CursorRight,
            CursorHome,
            CursorEnd,
            Backspace,
            Delete,
        ] {
            let reachable = BINDINGS.iter().any(|b| {
                b.keys.iter().any(|k| {
                    let e = KeyEvent::new(
                        k.code,
                        if k.ctrl {
                            KeyModifiers::CONTROL
                        } else {
                            KeyModifiers::NONE
                        },
                    );
                    [Scope::SolveForRow, Scope::InField]
                        .into_iter()
                        .any(|s| action_for(e, s) == Some(a))
                })
            });
            assert!(reachable, "{a:?} has no key");
        }
        for l in help_lines() {
            // The help box is 76 columns wide, 74 inside its frame.
            assert!(l.chars().count() <= 74, "help line too wide: {l}");
        }
    }

    #[test]
    fn printable_keys_in_a_field_are_text() {
        for c in ['q', '?', 'x', 'u'] {
            let e = KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE);
            assert_eq!(action_for(e, Scope::InField), None, "{c}");
        }
        let e = KeyEvent::new(KeyCode::Char('q'), KeyModifiers::NONE);
        assert_eq!(action_for(e, Scope::SolveForRow), Some(Action::Quit));
        // The geometry key is no text: it switches in a field and off it.
        for scope in [Scope::InField, Scope::SolveForRow] {
            for e in [
                KeyEvent::new(KeyCode::F(10), KeyModifiers::NONE),
                KeyEvent::new(KeyCode::Char('k'), KeyModifiers::CONTROL),
            ] {
                assert_eq!(action_for(e, scope), Some(Action::NextGeometry));
            }
        }
        let e = KeyEvent::new(KeyCode::Char('k'), KeyModifiers::NONE);
        assert_eq!(action_for(e, Scope::InField), None);
    }

    #[test]
    fn the_status_line_and_the_help_fit_80x24() {
        assert!(STATUS.chars().count() <= 80, "{STATUS}");
        // The body of an 80x24 screen is 21 rows: the help and its frame fit in it.
        assert!(help_lines().len() + 2 <= 21, "{}", help_lines().len());
    }
}
