//! Every panel kind renders to valid SVG and PNG with its labels, and the bytes are the
//! same for the same figure.

use softfuse_plot::{Axis, Chart, Figure, Format, HeatMap, Mark, Panel, Series, Style, render};

fn chart() -> Chart {
    let mut c = Chart::new(
        "time to choke",
        Axis::log("flux ratio Q/Q_c"),
        Axis::log("time to choke (s)"),
    );
    let pts: Vec<(f64, f64)> = (0..40)
        .map(|k| {
            let r = 1.001 * (5.0f64 / 1.001).powf(k as f64 / 39.0);
            (r, 0.05 / (r - 1.0).sqrt())
        })
        .collect();
    let low = pts.iter().map(|p| p.1 * 0.95).collect();
    let high = pts.iter().map(|p| p.1 * 1.05).collect();
    c.series.push(Series::new(
        "surrogate",
        pts.clone(),
        Style::Band { low, high },
    ));
    c.series.push(
        Series::new(
            "table",
            pts.iter().step_by(5).copied().collect(),
            Style::ErrorBars(vec![0.01; 8]),
        )
        .colour(3),
    );
    c.marks.push(Mark::Point {
        x: 1.6,
        y: 0.06,
        label: "operating point".into(),
        colour: 1,
    });
    c.marks.push(Mark::Vertical {
        x: 1.2,
        label: "rated".into(),
        colour: 2,
    });
    c
}

fn heat() -> HeatMap {
    let xs: Vec<f64> = (0..7).map(|k| 50.0 + 25.0 * k as f64).collect();
    let ys: Vec<f64> = (0..5).map(|k| 1.0 + 0.5 * k as f64).collect();
    let values = ys
        .iter()
        .map(|y| xs.iter().map(|x| x * x / y).collect())
        .collect();
    HeatMap {
        title: "cutoff".into(),
        x: Axis::linear("gap b (µm)"),
        y: Axis::linear("depth d (mm)"),
        xs,
        ys,
        values,
        value_label: "Q_c (mL/min)".into(),
        log_values: true,
        marks: vec![],
    }
}

fn figures() -> Vec<Figure> {
    let mut hist = Chart::new("Q_c", Axis::linear("Q_c (mL/min)"), Axis::linear("samples"));
    hist.series.push(Series::new(
        "histogram",
        (0..20)
            .map(|k| (10.0 + k as f64, (k * (20 - k)) as f64))
            .collect(),
        Style::Bars { width: 1.0 },
    ));
    vec![
        Figure::single(Panel::Chart(chart())),
        Figure {
            panels: vec![Panel::Chart(chart()), Panel::Chart(hist)],
            weights: vec![2, 1],
            width: 900,
            height: 400,
        },
        Figure::single(Panel::HeatMap(heat())),
    ]
}

#[test]
fn svg_is_valid_labelled_and_deterministic() {
    for f in figures() {
        let a = render(&f, Format::Svg).expect("svg");
        let b = render(&f, Format::Svg).expect("svg");
        assert_eq!(a, b, "same figure, same bytes");
        let text = String::from_utf8(a).expect("utf-8");
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
        for p in &f.panels {
            let (x, y) = match p {
                Panel::Chart(c) => (&c.x.label, &c.y.label),
                Panel::HeatMap(h) => (&h.x.label, &h.y.label),
            };
            assert!(
                text.contains(x.as_str()) && text.contains(y.as_str()),
                "{x} / {y}"
            );
        }
    }
}

#[test]
fn png_is_valid_and_deterministic() {
    for f in figures() {
        let a = render(&f, Format::Png).expect("png");
        assert_eq!(a, render(&f, Format::Png).expect("png"));
        assert_eq!(&a[..8], b"\x89PNG\r\n\x1a\n");
        let dir = std::env::temp_dir().join("softfuse-plot-test");
        std::fs::create_dir_all(&dir).ok();
        std::fs::write(
            dir.join(format!("{}.png", f.panels.len() * 10 + f.width as usize)),
            &a,
        )
        .ok();
    }
}

#[test]
fn empty_or_log_of_negative_is_an_error_not_a_panic() {
    let mut c = Chart::new("x", Axis::log("x"), Axis::linear("y"));
    c.series.push(Series::new(
        "s",
        vec![(-1.0, 1.0), (f64::NAN, 2.0)],
        Style::Line,
    ));
    let e = render(&Figure::single(Panel::Chart(c)), Format::Svg).unwrap_err();
    assert!(e.to_string().contains("no finite points"), "{e}");
    assert!(Format::from_path("a.pdf").is_err());
    assert_eq!(Format::from_path("A.SVG").ok(), Some(Format::Svg));
}
