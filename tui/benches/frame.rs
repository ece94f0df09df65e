//! Frame render time: the full view drawn into an off-screen buffer (TestBackend) at
//! 80x24 and 200x50, median over frames. `cargo bench -p softfuse-tui --bench frame`

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use softfuse_tui::app::App;
use std::time::{Duration, Instant};

fn median_us(app: &App, w: u16, h: u16) -> f64 {
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("test backend");
    let mut t: Vec<f64> = (0..400)
        .map(|_| {
            let start = Instant::now();
            terminal
                .draw(|f| softfuse_tui::ui::draw(f, app))
                .expect("draws");
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let mut app = App::new();
    // Let the profile worker deliver, so the profile chart is drawn too.
    let deadline = Instant::now() + Duration::from_secs(10);
    while app.busy() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
        app.poll_workers();
    }
    println!("frame render time, median of 400 frames (default design, profile ready):");
    for (w, h) in [(80, 24), (120, 40), (200, 50)] {
        println!("  {w:>3}x{h:<3} {:8.1} µs", median_us(&app, w, h));
    }
}
