//! The TUI's model and update (The Elm Architecture): the form's text, the geometry and
//! what is solved for, the latest evaluation from softfuse-design, the background jobs'
//! state, and how each key changes them. The radial cell's evaluation is in
//! `app/radial.rs`, the channel fuse's in `app/channel.rs`; drawing is in `ui`; blocking
//! work is in `worker`.

use crate::worker::{
    Picture, ProfileRequest, ProfileWorker, SimulationJob, SimulationMessage, TransientJob,
    TransientMessage, VerifyJob, VerifyMessage,
};
use ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use softfuse_design::Evaluation;
use softfuse_design::calc::{Design, Param};
use softfuse_design::law::FuseLaw;
use softfuse_design::profile::{Profile, RimBulge};
use softfuse_design::query::{self, Query};
use softfuse_design::timerun::{ChokePoint, TimeFluxCurve, TimeRun};
use softfuse_design::trip::TripCheck;
use softfuse_design::units::{self, Kind, UnitSystem};
use softfuse_design::verify::{MeshSpec, Verification, VerifyProgress};
use std::path::PathBuf;

pub use self::channel::{
    CHANNEL_SOLVE_CHOICES, ChannelEvaluation, ChannelOperating, channel_kind, channel_symbol,
};
pub use crate::form::{FORM_ROWS, FieldId, Geometry, Input, MAX_FIELD_CHARS};
use softfuse_design::channel_size::ChannelParam;

/// Largest A for which the TUI runs the full solver (profile, verify, time run): 200, or
/// the surrogate table's last finite row if that is smaller. Beyond it the fine mesh of a
/// verification alone holds more than the UI's 100 MB (A = 1000: 115 MB peak, measured
/// with `softfuse fold --aspect 1000 --mesh fine --no-error`; A = 200: 85 MB);
/// `softfuse verify` does them from the command line.
pub fn max_solve_aspect() -> f64 {
    softfuse_design::surrogate::Surrogate::embedded()
        .max_finite_aspect()
        .min(UI_MAX_SOLVE_ASPECT)
}

/// See [`max_solve_aspect`].
const UI_MAX_SOLVE_ASPECT: f64 = 200.0;

fn too_long_for_the_ui(aspect: f64) -> Option<String> {
    let max = max_solve_aspect();
    (aspect > max).then(|| {
        format!(
            "A = {aspect:.0} > {max:.0}: full solves are left to `softfuse verify` (seconds, hundreds of MB)"
        )
    })
}

/// The solve-for choices, in the order the selector cycles through them.
pub const SOLVE_CHOICES: [Option<Param>; 6] = [
    None,
    Some(Param::Gap),
    Some(Param::Depth),
    Some(Param::Modulus),
    Some(Param::Viscosity),
    Some(Param::Radius),
];

/// Which chart the narrow layout shows (the wide one shows all three).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartKind {
    Profile,
    Bulge,
    Sweep,
    /// Time to choke against `Q/Q_c` (the time run, F6).
    TimeFlux,
    /// The fuse's law: the inlet pressure against the flux through the trip (served by
    /// the surrogate).
    Law,
    /// The inlet pressure and minimum gap against time of the supply's run (Ctrl-O).
    Pressure,
}

impl ChartKind {
    /// Every chart, in the order the chart key cycles through them.
    pub const ALL: [ChartKind; 6] = [
        ChartKind::Profile,
        ChartKind::Bulge,
        ChartKind::Sweep,
        ChartKind::TimeFlux,
        ChartKind::Law,
        ChartKind::Pressure,
    ];

    pub fn next(self) -> Self {
        let k = Self::ALL.iter().position(|&c| c == self).unwrap_or(0);
        Self::ALL[(k + 1) % Self::ALL.len()]
    }
}

/// The verification's state.
#[derive(Debug)]
pub enum VerifyState {
    Idle,
    Running {
        job: VerifyJob,
        progress: f64,
        label: String,
    },
    Done(Box<Verification>),
    Failed(String),
}

/// The overloads `Q/Q_c` of the TUI's time-flux curve (the operating flux joins them
/// when it lies above the cutoff); 1.05 is `softfuse verify --transient`'s.
pub const TIME_FLUX_RATIOS: [f64; 5] = [1.05, 1.2, 1.5, 2.0, 3.0];

/// The time run's state.
#[derive(Debug)]
pub enum TransientState {
    Idle,
    Running {
        job: TransientJob,
        /// Run `index` of `runs` at `flux_ratio` has reached `time` (s) and `min_gap`
        /// (fraction of b).
        index: usize,
        runs: usize,
        flux_ratio: f64,
        time: f64,
        min_gap: f64,
        /// The points done so far (drawn while the rest run).
        points: Vec<ChokePoint>,
    },
    Done(Box<TimeFluxCurve>),
    Failed(String),
}

/// The deflection profile's state.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileState {
    /// Nothing asked for (no operating flux, or the design is invalid).
    None,
    Computing,
    Ready(Box<Profile>),
    /// The off-centre cell's rim bulge by angle.
    RimReady(Box<RimBulge>),
    /// The solver said no (e.g. the operating flux chokes).
    Unavailable(String),
}

/// A message on the message line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Notice {
    Info(String),
    Error(String),
}

/// What an export of one geometry covers of its own: the text of its own fields (as
/// typed; the shared ones are kept once for both) and what it solves for.
#[derive(Debug, Clone, PartialEq)]
struct FormState {
    text: Vec<String>,
    solve_for: Option<&'static str>,
}

/// The whole model.
pub struct App {
    pub inputs: [Input; FieldId::ALL.len()],
    /// 0: the solve-for selector; 1..=n: `self.fields()[focus - 1]`.
    pub focus: usize,
    /// The fuse the form designs (F10 switches).
    pub geometry: Geometry,
    /// What the radial cell solves for.
    pub solve_for: Option<Param>,
    /// What the channel fuse solves for.
    pub channel_solve_for: Option<ChannelParam>,
    /// The channel fuse's latest evaluation (while the channel is shown).
    pub channel: Result<ChannelEvaluation, String>,
    pub field_errors: [Option<String>; FieldId::ALL.len()],
    pub evaluation: Result<Evaluation, String>,
    pub notice: Option<Notice>,
    pub show_help: bool,
    /// The popup with every warning and note (F3).
    pub show_messages: bool,
    pub chart: ChartKind,
    pub verify: VerifyState,
    pub transient: TransientState,
    /// The design and operating flux the shown time-flux curve belongs to (its seconds
    /// depend on every input, its operating point on the flux).
    pub transient_design: Option<(Design, Option<f64>)>,
    /// `(A, G/K, e/R_o)` of the shown verification (the solver's C depends on nothing
    /// else).
    pub verified_for: Option<(f64, f64, f64)>,
    /// The trip check of the last verification, the design and operating flux it is for,
    /// and the job it comes from while it runs.
    pub trip: TripState,
    pub trip_for: Option<(Design, f64)>,
    trip_job: Option<VerifyJob>,
    /// The supply's time run at the operating flux, and the design, operating flux and
    /// supply text it is for.
    pub simulation: SimulationState,
    pub simulation_for: Option<(Design, Option<f64>, String)>,
    /// What the user typed into each field (`inputs` shows the solved value in the solved
    /// field; the typed text comes back when something else is solved for).
    typed: [Option<String>; FieldId::ALL.len()],
    /// Each geometry's own fields as last exported (or as started), by `Geometry::ALL`,
    /// and the shared fields as in the last export of either: quitting with other text
    /// in any asks once.
    saved: [FormState; 2],
    saved_shared: Vec<String>,
    /// A quit was asked for with unexported changes; the next quit key quits.
    quit_pending: bool,
    /// Where the last export went (`export_path` or a numbered name beside it).
    pub last_export: Option<PathBuf>,
    /// Draw without colours (`NO_COLOR` set and not empty).
    pub no_color: bool,
    /// The charts' curves of the current design, computed when it changes.
    pub series: Option<softfuse_design::series::DesignSeries>,
    /// The fuse's law of the current design from the surrogate (or why there is none).
    pub law: Result<FuseLaw, String>,
    pub profile: ProfileState,
    pub verify_mesh: MeshSpec,
    /// Mesh of the time run.
    pub transient_mesh: MeshSpec,
    pub export_path: PathBuf,
    pub quit: bool,
    profile_worker: ProfileWorker,
    profile_generation: u64,
}

impl App {
    /// The app on the paper's small water device (`pnas-small`), forward Q_c.
    ///
    /// Verification and time runs solve on the meshes `softfuse verify` uses: the
    /// default mesh, with the error bar from the fine one (`fold_with_error`'s rule), so
    /// the TUI and the CLI report the same numbers. (Until the factorisation and its
    /// assembly became lean, the fine mesh peaked near 300 MB at A = 15 and the TUI went
    /// one mesh coarser.) The live profile stays on the coarse mesh: it is redrawn at every
    /// edit.
    pub fn new() -> Self {
        Self::with_meshes(MeshSpec::default_mesh(), MeshSpec::coarse())
    }

    /// As [`new`](Self::new), with the verification and profile meshes chosen (tests use
    /// coarse meshes to stay fast).
    pub fn with_meshes(verify_mesh: MeshSpec, profile_mesh: MeshSpec) -> Self {
        // The paper's small water device as a designer would type it; a test checks it
        // is the `pnas-small` preset.
        let inputs = [
            Input::new("30mm"),
            Input::new("2mm"),
            Input::new("100um"),
            Input::new("880Pa"),
            Input::new("1mPa.s"),
            Input::new("25mL/min"),
            Input::new("20mL/min"),
            Input::new(""),
            Input::new(""),
            Input::new(""),
            // The README's wide channel (L/d = 8, W/d = 32 at the shared 2 mm depth).
            Input::new(channel::DEFAULT_LENGTH),
            Input::new(channel::DEFAULT_WIDTH),
            Input::new(""),
        ];
        let empty = FormState {
            text: Vec::new(),
            solve_for: None,
        };
        let mut app = Self {
            inputs,
            focus: 3,
            geometry: Geometry::Radial,
            solve_for: None,
            channel_solve_for: None,
            channel: Err("not evaluated".into()),
            field_errors: Default::default(),
            evaluation: Err("not evaluated".into()),
            notice: None,
            show_help: false,
            show_messages: false,
            chart: ChartKind::Profile,
            verify: VerifyState::Idle,
            transient: TransientState::Idle,
            transient_design: None,
            verified_for: None,
            trip: TripState::Idle,
            trip_for: None,
            trip_job: None,
            simulation: SimulationState::Idle,
            simulation_for: None,
            typed: Default::default(),
            saved: [empty.clone(), empty],
            saved_shared: Vec::new(),
            quit_pending: false,
            last_export: None,
            no_color: std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty()),
            series: None,
            law: Err("not evaluated".into()),
            profile: ProfileState::None,
            verify_mesh,
            transient_mesh: if verify_mesh == MeshSpec::coarse() {
                MeshSpec::default_mesh()
            } else {
                verify_mesh
            },
            export_path: PathBuf::from("softfuse-design.json"),
            quit: false,
            profile_worker: ProfileWorker::spawn(profile_mesh),
            profile_generation: 0,
        };
        app.recompute();
        app.saved = Geometry::ALL.map(|g| app.form_state(g));
        app.saved_shared = app.shared_state();
        app
    }

    /// The text of a field as the user typed it (the solved field shows the solved value).
    pub fn typed_text(&self, f: FieldId) -> &str {
        self.typed[f.index()]
            .as_deref()
            .unwrap_or(self.inputs[f.index()].text.as_str())
    }

    /// A geometry's own fields as typed and what it solves for, as a quit check compares
    /// them.
    fn form_state(&self, g: Geometry) -> FormState {
        FormState {
            text: g
                .fields()
                .iter()
                .filter(|f| !f.is_shared())
                .map(|f| self.typed_text(*f).to_string())
                .collect(),
            solve_for: match g {
                Geometry::Radial => self.solve_for.map(Param::name),
                Geometry::Channel => self.channel_solve_for.map(ChannelParam::name),
            },
        }
    }

    fn geometry_index(g: Geometry) -> usize {
        Geometry::ALL.iter().position(|x| *x == g).unwrap_or(0)
    }

    /// The shared fields as typed.
    fn shared_state(&self) -> Vec<String> {
        FieldId::ALL
            .iter()
            .filter(|f| f.is_shared())
            .map(|f| self.typed_text(*f).to_string())
            .collect()
    }

    /// Marks the geometry's form as exported (its own fields and the shared ones).
    fn mark_saved(&mut self, g: Geometry) {
        self.saved[Self::geometry_index(g)] = self.form_state(g);
        self.saved_shared = self.shared_state();
    }

    /// Whether the geometry's form differs from what was last exported of it (or started
    /// with): its own fields, or the shared ones since the last export of either.
    fn unexported(&self, g: Geometry) -> bool {
        self.form_state(g) != self.saved[Self::geometry_index(g)]
            || self.shared_state() != self.saved_shared
    }

    /// Whether the form differs from what was last exported (or started with): each
    /// geometry's own fields against its last export, the shared ones against the last
    /// export of either, so every text typed is in an export.
    pub fn has_unexported_changes(&self) -> bool {
        Geometry::ALL.into_iter().any(|g| self.unexported(g))
    }

    /// The fields the form shows (the geometry's).
    pub fn fields(&self) -> &'static [FieldId] {
        self.geometry.fields()
    }

    /// Rows of the form that take the focus: the solve-for selector and the fields.
    pub fn form_rows(&self) -> usize {
        self.fields().len() + 1
    }

    /// The field that shows the solved value, if something is solved for.
    pub fn solved_field(&self) -> Option<FieldId> {
        match self.geometry {
            Geometry::Radial => self.solve_for.map(FieldId::of),
            Geometry::Channel => self.channel_solve_for.map(FieldId::of_channel),
        }
    }

    /// Gives the solved field the user's own text back (nothing is solved for meanwhile).
    fn release_solved(&mut self) {
        if let Some(f) = self.solved_field()
            && let Some(text) = self.typed[f.index()].take()
        {
            self.inputs[f.index()] = Input::new(&text);
        }
    }

    /// Keeps the user's text of the field now solved for aside while it shows the solved
    /// value.
    fn hold_solved(&mut self) {
        if let Some(f) = self.solved_field() {
            let text = self.inputs[f.index()].text.clone();
            self.typed[f.index()].get_or_insert(text);
        }
    }

    /// Whether the shown verification belongs to the current design.
    pub fn verification_is_current(&self) -> bool {
        matches!(&self.evaluation, Ok(ev)
        if self.verified_for == Some((
            ev.cutoff.aspect_ratio,
            ev.cutoff.compressibility,
            ev.cutoff.inlet_offset_ratio,
        )))
    }

    /// Whether the shown time run belongs to the current design.
    pub fn transient_is_current(&self) -> bool {
        matches!(&self.evaluation, Ok(ev)
            if self.transient_design == Some((ev.design, ev.operating.as_ref().map(|o| o.flux))))
    }

    /// Quits, or with unexported changes says so once and quits on the next request.
    fn request_quit(&mut self) {
        if self.quit_pending || !self.has_unexported_changes() {
            self.quit = true;
        } else {
            self.quit_pending = true;
            let other = self.geometry.next();
            self.notice = Some(Notice::Error(if self.unexported(self.geometry) {
                "the design has changed since the last export: F4 exports it; q or Ctrl-C again quits without saving".into()
            } else {
                format!(
                    "the {} has changed since the last export: F10 shows it, F4 exports it; q or Ctrl-C again quits without saving",
                    other.label()
                )
            }));
        }
    }

    pub fn input(&self, f: FieldId) -> &Input {
        &self.inputs[f.index()]
    }

    pub fn field_error(&self, f: FieldId) -> Option<&str> {
        self.field_errors[f.index()].as_deref()
    }

    pub fn focused_field(&self) -> Option<FieldId> {
        self.focus
            .checked_sub(1)
            .and_then(|i| self.fields().get(i).copied())
    }

    /// Whether a field is the computed output (the solved-for parameter).
    pub fn is_solved(&self, f: FieldId) -> bool {
        self.solved_field() == Some(f)
    }

    /// Re-evaluates the shown geometry's design from the form (microseconds: the
    /// surrogates); the radial cell also asks the profile worker for its deflection
    /// profile.
    pub fn recompute(&mut self) {
        match self.geometry {
            Geometry::Radial => self.recompute_radial(),
            Geometry::Channel => self.recompute_channel(),
        }
    }

    fn cycle_solve_for(&mut self, step: isize) {
        // The field that was solved gets the user's own text back; the one now solved
        // keeps it aside while it shows the solved value.
        self.release_solved();
        let next = |k: usize, n: usize| (k as isize + step).rem_euclid(n as isize) as usize;
        let name = match self.geometry {
            Geometry::Radial => {
                let i = SOLVE_CHOICES
                    .iter()
                    .position(|c| *c == self.solve_for)
                    .unwrap_or(0);
                self.solve_for = SOLVE_CHOICES[next(i, SOLVE_CHOICES.len())];
                self.solve_for.map(Param::name)
            }
            Geometry::Channel => {
                let i = CHANNEL_SOLVE_CHOICES
                    .iter()
                    .position(|c| *c == self.channel_solve_for)
                    .unwrap_or(0);
                self.channel_solve_for =
                    CHANNEL_SOLVE_CHOICES[next(i, CHANNEL_SOLVE_CHOICES.len())];
                self.channel_solve_for.map(ChannelParam::name)
            }
        };
        self.hold_solved();
        self.notice = Some(Notice::Info(match (name, self.geometry) {
            (None, Geometry::Radial) => "computing Q_c from all five inputs".into(),
            (None, Geometry::Channel) => "computing Q_c from all six inputs".into(),
            (Some(p), _) => format!("solving for the {p} that gives the target Q_c"),
        }));
        self.recompute();
    }

    /// Shows the other geometry: its own fields keep their text, the shared ones hold one
    /// text for both, and each geometry keeps what it solves for.
    fn switch_geometry(&mut self) {
        let focused = self.focused_field();
        self.release_solved();
        self.geometry = self.geometry.next();
        self.hold_solved();
        // The same field keeps the focus where the new form has it, else the first field.
        if self.focus > 0 {
            self.focus = focused
                .and_then(|f| self.fields().iter().position(|g| *g == f))
                .map_or(1, |i| i + 1);
        }
        self.notice = Some(Notice::Info(match self.geometry {
            Geometry::Radial => "the radial cell (F10: the channel fuse)".into(),
            Geometry::Channel => {
                "the channel fuse, bonded side walls (F10: the radial cell); depth, gap, modulus, viscosity and the fluxes are shared".into()
            }
        }));
        self.recompute();
    }

    fn edit(&mut self, f: impl FnOnce(&mut Input) -> usize) {
        let Some(field) = self.focused_field() else {
            self.notice = Some(Notice::Info(
                "use ←/→ (or F2) to choose what to solve for".into(),
            ));
            return;
        };
        if self.is_solved(field) {
            self.notice = Some(Notice::Info(format!(
                "{} is solved for; press F2 to change what is solved for",
                field.label()
            )));
            return;
        }
        let dropped = f(&mut self.inputs[field.index()]);
        if dropped > 0 {
            self.notice = Some(Notice::Error(format!(
                "field is full ({MAX_FIELD_CHARS} characters): {dropped} dropped"
            )));
        } else {
            self.notice = None;
        }
        self.recompute();
    }

    /// Pasted text goes into the focused field.
    pub fn handle_paste(&mut self, text: &str) {
        self.edit(|i| i.insert(text));
    }

    /// One burst of terminal events (everything queued before the next frame). A paste
    /// that itself contains the end-of-paste sequence ends early and its tail arrives as
    /// key presses in the same burst: printable keys right after a paste are therefore
    /// more pasted text, never commands (a pasted `q` does not quit).
    pub fn handle_events(&mut self, burst: impl IntoIterator<Item = Event>) {
        let mut after_paste = false;
        for event in burst {
            if self.quit {
                return;
            }
            match event {
                Event::Paste(text) => {
                    self.handle_paste(&text);
                    after_paste = true;
                }
                Event::Key(k)
                    if after_paste
                        && k.kind != KeyEventKind::Release
                        && !k.modifiers.contains(KeyModifiers::CONTROL)
                        && matches!(k.code, KeyCode::Char(_)) =>
                {
                    if let KeyCode::Char(c) = k.code {
                        self.handle_paste(c.encode_utf8(&mut [0u8; 4]));
                    }
                }
                Event::Key(k) => {
                    after_paste = false;
                    self.handle_key(k);
                }
                _ => {}
            }
        }
    }

    /// Updates the model for one key press: the help closes on any key; otherwise the
    /// action comes from the one key map (`keys::BINDINGS`), and a printable key with no
    /// action in a field is text.
    pub fn handle_key(&mut self, key: KeyEvent) {
        use crate::keys::{Action, Scope, action_for};
        if key.kind == KeyEventKind::Release {
            return;
        }
        let scope = if self.focused_field().is_some() {
            Scope::InField
        } else {
            Scope::SolveForRow
        };
        let action = action_for(key, scope);
        if action != Some(Action::Quit) {
            self.quit_pending = false;
        }
        // An open popup takes the key to close itself (quitting still quits).
        if (self.show_help || self.show_messages) && !matches!(action, Some(Action::Quit)) {
            self.show_help = false;
            self.show_messages = false;
            return;
        }
        let Some(action) = action else {
            if let KeyCode::Char(c) = key.code
                && !key.modifiers.contains(KeyModifiers::CONTROL)
            {
                let mut buf = [0u8; 4];
                let s = c.encode_utf8(&mut buf).to_string();
                self.edit(move |i| i.insert(&s));
            }
            return;
        };
        match action {
            Action::Quit => self.request_quit(),
            Action::ToggleHelp => self.show_help = !self.show_help,
            Action::ShowMessages => self.show_messages = true,
            Action::LeaveField => {
                self.focus = 0;
                self.notice = Some(Notice::Info(
                    "left the field: ←/→ choose what to solve for, q quits, ↓ edits again".into(),
                ));
            }
            Action::NextSolveFor => self.cycle_solve_for(1),
            Action::PreviousSolveFor => self.cycle_solve_for(-1),
            Action::NextGeometry => self.switch_geometry(),
            Action::Export if self.geometry == Geometry::Channel => self.export_channel(),
            Action::Export => self.export(),
            Action::ExportCharts if self.geometry == Geometry::Channel => {
                self.refuse_channel_charts(true)
            }
            Action::ExportCharts => self.export_charts(),
            Action::Verify if self.geometry == Geometry::Channel => {
                self.refuse_channel_solve(false)
            }
            Action::Verify => self.start_verify(),
            Action::TimeRun if self.geometry == Geometry::Channel => {
                self.refuse_channel_solve(true)
            }
            Action::TimeRun => self.start_transient(),
            Action::Simulate if self.geometry == Geometry::Channel => {
                self.refuse_channel_solve(true)
            }
            Action::Simulate => self.start_simulation(),
            Action::Cancel => self.cancel_verify(),
            Action::NextChart if self.geometry == Geometry::Channel => {
                self.refuse_channel_charts(false)
            }
            Action::NextChart => self.chart = self.chart.next(),
            Action::ClearField => self.edit(|i| {
                *i = Input::default();
                0
            }),
            Action::PreviousField => {
                self.focus = (self.focus + self.form_rows() - 1) % self.form_rows()
            }
            Action::NextField => self.focus = (self.focus + 1) % self.form_rows(),
            Action::CursorLeft => self.move_cursor(|i| i.cursor.saturating_sub(1)),
            Action::CursorRight => self.move_cursor(|i| (i.cursor + 1).min(i.len())),
            Action::CursorHome => self.move_cursor(|_| 0),
            Action::CursorEnd => self.move_cursor(Input::len),
            Action::Backspace => self.edit(|i| {
                i.backspace();
                0
            }),
            Action::Delete => self.edit(|i| {
                i.delete();
                0
            }),
        }
    }

    fn move_cursor(&mut self, f: impl FnOnce(&Input) -> usize) {
        if let Some(field) = self.focused_field() {
            let i = &mut self.inputs[field.index()];
            i.cursor = f(i);
        }
    }
}

impl Default for App {
    fn default() -> Self {
        Self::new()
    }
}

mod channel;
mod export;
mod jobs;
mod radial;
mod trip;
pub use trip::{SimulationState, TripState, simulation_summary};
