//! softfuse-tui: the terminal front end over softfuse-design.
//!
//! Model / update / view: [`app`] owns the state and how keys change it ([`form`] the
//! geometries, their fields and their text; `app/radial.rs` and `app/channel.rs` the
//! radial cell's and the channel fuse's evaluation; `app/export.rs` what the TUI
//! writes), [`ui`] draws it, [`worker`] runs the full solver (verification, time runs,
//! deflection profile) off the UI thread, [`keys`] holds the one key map and its help
//! text. No physics here.

pub mod app;
pub mod form;
pub mod keys;
pub mod ui;
pub mod worker;
