//! Every key binding and the texts that describe them, in one place.

/// The status line (fits 80 columns).
pub const STATUS: &str =
    " ↑↓ field  F2 solve-for  F5 verify  F4 export  F7 chart  F1 help  Esc,q quit";

/// The help screen.
pub const HELP: &[&str] = &[
    "softfuse-tui sizes a soft fluidic fuse with Eq. 5 of the paper,",
    "Q_c = C(A) 2 pi G b^4 R_o/(12 mu d^2), C(A) from the solver's table.",
    "",
    "  ↑ ↓  Tab  Shift-Tab  Enter   move between fields",
    "  ← →  Home  End               move the cursor (on 'solve for': choose)",
    "  Backspace  Delete  Ctrl-U    edit / clear the field",
    "  F2  or Ctrl-N                next 'solve for' target (Q_c, gap, depth,",
    "                               modulus, viscosity, radius)",
    "  F5  or Ctrl-R                verify with the full solver (background)",
    "  F6  or Ctrl-T                time run at 1.05 Q_c: the choke time",
    "  F8  or Ctrl-X                cancel the verification or time run",
    "  F7  or Ctrl-G                next chart (narrow terminals)",
    "  F4  or Ctrl-E                export design + results as JSON",
    "                               (softfuse-design.json; never overwrites)",
    "  F1  (? on 'solve for')       this help (Esc closes it)",
    "  Esc                          leave the field (typed keys are text)",
    "  q on 'solve for', Ctrl-C     quit (asks once if not exported)",
    "",
    "Values take units: 30mm, 100um, 880Pa, 1.2kPa, 1mPa.s, 20mL/min;",
    "modulus may be sylgard527, viscosity water or glycerol (their ranges",
    "become tolerances). Tolerances: gap=5um, modulus=10%, gap=±5um.",
];
