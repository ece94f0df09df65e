//! Frame render time: the full view drawn into an off-screen buffer (TestBackend) at
//! 80x24, 120x40 and 200x50, default design with the profile ready, with divan.
//! `cargo bench -p softfuse-tui --bench frame`

use divan::Bencher;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use softfuse_tui::app::App;
use std::time::{Duration, Instant};

fn main() {
    divan::main();
}

#[divan::bench(args = [(80, 24), (120, 40), (200, 50)], sample_count = 400)]
fn draw(bencher: Bencher, (w, h): (u16, u16)) {
    let mut app = App::new();
    // Let the profile worker deliver, so the profile chart is drawn too.
    let deadline = Instant::now() + Duration::from_secs(10);
    while app.busy() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
        app.poll_workers();
    }
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("test backend");
    bencher.bench_local(|| {
        terminal
            .draw(|f| softfuse_tui::ui::draw(f, &app))
            .expect("draws");
    });
}
