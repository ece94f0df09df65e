//! The axes of a chart: which values can be drawn on an axis, its plotted range, its
//! ticks as a plotters coordinate (`Keyed`, linear in `log10` for a log axis) with labels
//! in data values, and the framed chart both panel kinds draw on.

use crate::draw::{FONT, Sizes, err};
use crate::ticks::{format_tick, nice_ticks};
use crate::{Axis, PlotError};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;

/// A chart on two `Keyed` axes.
pub(crate) type Chart2d<'a, DB> = ChartContext<'a, DB, Cartesian2d<Keyed, Keyed>>;

pub(crate) fn usable(axis: &Axis, v: f64) -> bool {
    v.is_finite() && (!axis.log || v > 0.0)
}

/// Data value to plotting coordinate.
pub(crate) fn to_plot(axis: &Axis, v: f64) -> f64 {
    if axis.log { v.log10() } else { v }
}

/// Plotted range of an axis over `values`: its fixed range, or the data's padded by 4 %
/// (in the plotting coordinate), a degenerate range widened.
pub(crate) fn plot_range(axis: &Axis, values: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some((a, b)) = axis.range {
        return (to_plot(axis, a), to_plot(axis, b));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| usable(axis, *v)) {
        let p = to_plot(axis, v);
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let w = if axis.log {
            0.1
        } else {
            0.05 * hi.abs().max(1e-12)
        };
        return (lo - w, hi + w);
    }
    let pad = 0.04 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Key points (ticks) of an axis over a plotted range, in plotting coordinates.
pub(crate) fn keys(axis: &Axis, (lo, hi): (f64, f64)) -> (Vec<f64>, Vec<f64>) {
    let data: Vec<f64> = if axis.log {
        nice_ticks(10f64.powf(lo), 10f64.powf(hi), true)
    } else {
        nice_ticks(lo, hi, false)
    };
    let plot = data.iter().map(|v| to_plot(axis, *v)).collect();
    (plot, data)
}

/// A linear coordinate in plotting units whose ticks are the ones computed here.
#[derive(Debug, Clone)]
pub(crate) struct Keyed {
    low: f64,
    high: f64,
    ticks: Vec<f64>,
}

impl Ranged for Keyed {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.low) / (self.high - self.low);
        let px = limit.0 as f64 + t * (limit.1 - limit.0) as f64;
        px.round().clamp(-1e6, 1e6) as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.low..self.high
    }
}

pub(crate) fn keyed(axis: &Axis, range: (f64, f64)) -> (Keyed, Vec<f64>) {
    let (plot, data) = keys(axis, range);
    let k = Keyed {
        low: range.0,
        high: range.1,
        ticks: plot,
    };
    (k, data)
}

pub(crate) fn label_for(axis: &Axis, data: &[f64], v: f64) -> String {
    let value = if axis.log { 10f64.powf(v) } else { v };
    // Snap to the tick it stands for so rounding in log10 does not show.
    let snapped = data
        .iter()
        .copied()
        .min_by(|a, b| {
            (a - value)
                .abs()
                .partial_cmp(&(b - value).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(value);
    if axis.label_offset == 0.0 {
        format_tick(snapped, data)
    } else {
        let shifted: Vec<f64> = data.iter().map(|v| v + axis.label_offset).collect();
        format_tick(snapped + axis.label_offset, &shifted)
    }
}

/// A chart with `title` over the plotted ranges of its two axes, its axes drawn with
/// their labels and ticks (and the grid when `grid`).
pub(crate) fn framed<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    (x, x_range): (&Axis, (f64, f64)),
    (y, y_range): (&Axis, (f64, f64)),
    sz: Sizes,
    grid: bool,
) -> Result<Chart2d<'a, DB>, PlotError> {
    let (xk, x_data) = keyed(x, x_range);
    let (yk, y_data) = keyed(y, y_range);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, sz.title))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(xk, yk)
        .map_err(err)?;
    let x_fmt = |v: &f64| label_for(x, &x_data, *v);
    let y_fmt = |v: &f64| label_for(y, &y_data, *v);
    let mut mesh = chart.configure_mesh();
    if grid {
        mesh.bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(TRANSPARENT);
    } else {
        mesh.disable_mesh();
    }
    mesh.x_desc(&x.label)
        .y_desc(&y.label)
        .axis_desc_style((FONT, sz.label))
        .label_style((FONT, sz.tick))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(err)?;
    Ok(chart)
}
