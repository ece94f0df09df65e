//! `softfuse-tui`: starts on the paper's small water device; see `?` for the keys.
//!
//! Owns the terminal: raw mode and the alternate screen on entry, restored on exit and
//! on panic (ratatui's init installs the panic hook), and the event loop.

use ratatui::crossterm::event::{self, DisableBracketedPaste, EnableBracketedPaste, Event};
use ratatui::crossterm::execute;
use softfuse_tui::app::App;
use std::time::Duration;

fn main() -> std::process::ExitCode {
    softfuse_app::return_large_blocks_to_the_system();
    match start() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(1)
        }
    }
}

fn start() -> anyhow::Result<()> {
    if std::env::args().any(|a| a == "--help" || a == "-h") {
        println!(
            "softfuse-tui: interactive sizing of soft fluidic fuses. Run it and press ? for the keys."
        );
        return Ok(());
    }
    if std::env::args().any(|a| a == "--version" || a == "-V") {
        println!("softfuse-tui {}", env!("CARGO_PKG_VERSION"));
        return Ok(());
    }
    use std::io::IsTerminal;
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        anyhow::bail!(
            "softfuse-tui needs an interactive terminal (stdin and stdout must be a TTY); for scripted use run `softfuse` (the CLI)"
        );
    }
    let mut terminal = ratatui::try_init()?;
    let _ = execute!(std::io::stdout(), EnableBracketedPaste);
    let result = run(&mut terminal);
    let _ = execute!(std::io::stdout(), DisableBracketedPaste);
    ratatui::restore();
    result
}

fn run(terminal: &mut ratatui::DefaultTerminal) -> anyhow::Result<()> {
    let mut app = App::new();
    // For the terminal-restore test only: panic after the first frame.
    let panic_for_test = std::env::var_os("SOFTFUSE_TUI_TEST_PANIC").is_some();
    loop {
        app.poll_workers();
        terminal.draw(|f| softfuse_tui::ui::draw(f, &app))?;
        if panic_for_test {
            panic!("SOFTFUSE_TUI_TEST_PANIC is set: panicking to test the terminal restore");
        }
        // Short poll: background results show up within 50 ms.
        if event::poll(Duration::from_millis(50))? {
            // Drain everything queued (a held key, a paste and its tail) before the next
            // frame, and hand it over as one burst.
            let mut burst: Vec<Event> = vec![event::read()?];
            while burst.len() < 4096 && event::poll(Duration::ZERO)? {
                burst.push(event::read()?);
            }
            app.handle_events(burst);
        }
        if app.quit {
            return Ok(());
        }
    }
}
