//! Figures for softfuse: line, error-bar, histogram and heat-map charts drawn with
//! `plotters` to SVG or PNG bytes. This crate owns only the drawing (axes, ticks, marks,
//! legends, colours); the series come from the front ends, which take them from the design
//! calculator or the solver. No physics and no units live here: labels arrive as text.
//!
//! Output is deterministic: the same figure gives the same bytes (ticks are computed here,
//! not by the backend; the PNG text is drawn with the embedded DejaVu Sans, so no system
//! font is consulted).

mod axes;
pub mod channel;
mod draw;
pub mod figures;
mod heat_map;
mod ticks;
pub mod trip;

pub use ticks::{format_tick, nice_ticks};

use thiserror::Error;

/// What can go wrong when drawing.
#[derive(Debug, Error)]
pub enum PlotError {
    #[error("plot: {0}")]
    Draw(String),
    #[error("plot: nothing to draw ({0})")]
    Empty(String),
    #[error("out: `{0}` must end in .svg or .png")]
    Format(String),
}

/// The file format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format a file name asks for (`.svg` or `.png`, any case).
    pub fn from_path(path: &str) -> Result<Self, PlotError> {
        let lower = path.to_ascii_lowercase();
        if lower.ends_with(".svg") {
            Ok(Format::Svg)
        } else if lower.ends_with(".png") {
            Ok(Format::Png)
        } else {
            Err(PlotError::Format(path.to_string()))
        }
    }
}

/// One axis: its label (quantity and unit), log or linear, and optionally a fixed range
/// (otherwise the data's, padded).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub log: bool,
    pub range: Option<(f64, f64)>,
    /// The tick labels show the data value plus this (0 unless set): a log axis of
    /// `Q/Q_c - 1` labelled in `Q/Q_c`.
    pub label_offset: f64,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: false,
            range: None,
            label_offset: 0.0,
        }
    }

    pub fn log(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: true,
            range: None,
            label_offset: 0.0,
        }
    }

    pub fn with_label_offset(mut self, offset: f64) -> Self {
        self.label_offset = offset;
        self
    }

    pub fn with_range(mut self, low: f64, high: f64) -> Self {
        self.range = Some((low, high));
        self
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    Points,
    /// Points with vertical error bars (one half-width per point).
    ErrorBars(Vec<f64>),
    /// A histogram: each point is (bin centre, height) and bars are `width` wide.
    Bars {
        width: f64,
    },
    /// A band between `low` and `high` at each point's x (the point's y is ignored for the
    /// fill; it is drawn as the centre line).
    Band {
        low: Vec<f64>,
        high: Vec<f64>,
    },
}

/// A data series. `colour` indexes the palette (0 blue, 1 orange, 2 green, 3 red, 4
/// purple, 5 grey).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: Option<String>,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    pub colour: usize,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            label: Some(label.into()),
            points,
            style,
            colour: 0,
        }
    }

    pub fn colour(mut self, colour: usize) -> Self {
        self.colour = colour;
        self
    }
}

/// An annotation: a labelled vertical or horizontal line, or a labelled point.
#[derive(Debug, Clone, PartialEq)]
pub enum Mark {
    Vertical {
        x: f64,
        label: String,
        colour: usize,
    },
    Horizontal {
        y: f64,
        label: String,
        colour: usize,
    },
    Point {
        x: f64,
        y: f64,
        label: String,
        colour: usize,
    },
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    None,
}

/// An x–y chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub marks: Vec<Mark>,
    pub legend: Legend,
}

impl Chart {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            marks: Vec::new(),
            legend: Legend::default(),
        }
    }
}

/// A heat map of `values[j][i]` at `(xs[i], ys[j])` (cells centred on the grid points),
/// with a colour bar labelled `value_label`. Non-finite values (and non-positive ones when
/// coloured by their logarithm) are drawn grey.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<Vec<f64>>,
    pub value_label: String,
    /// Colour by the logarithm of the values (for values spanning decades).
    pub log_values: bool,
    pub marks: Vec<Mark>,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq)]
pub enum Panel {
    Chart(Chart),
    HeatMap(HeatMap),
}

/// A figure: panels side by side (their widths in the ratio `weights`, equal if empty),
/// `width` x `height` pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub panels: Vec<Panel>,
    pub weights: Vec<u32>,
    pub width: u32,
    pub height: u32,
}

/// The default size of a figure, readable at report size (a page's width at 100 dpi).
pub const DEFAULT_SIZE: (u32, u32) = (900, 560);

impl Figure {
    /// One panel at the default size.
    pub fn single(panel: Panel) -> Self {
        Self {
            panels: vec![panel],
            weights: Vec::new(),
            width: DEFAULT_SIZE.0,
            height: DEFAULT_SIZE.1,
        }
    }

    pub fn sized(mut self, width: u32, height: u32) -> Self {
        self.width = width;
        self.height = height;
        self
    }
}

/// The figure drawn in `format`: SVG text or PNG bytes.
pub fn render(figure: &Figure, format: Format) -> Result<Vec<u8>, PlotError> {
    draw::check(figure)?;
    match format {
        Format::Svg => draw::svg(figure).map(String::into_bytes),
        Format::Png => draw::png(figure),
    }
}
