//! The heat-map panel: cells coloured by viridis (linear or in the logarithm of the
//! values), marks, and the colour bar.

use crate::axes::{framed, keyed, label_for, to_plot, usable};
use crate::draw::{FONT, Sizes, err};
use crate::{Axis, HeatMap, Mark, PlotError};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Viridis at `t` in [0, 1] (five stops, linear in between).
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |u: f64, v: f64| (u + (v - u) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Edges of cells centred on `centres` (plotting coordinates).
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for k in 0..n - 1 {
        e.push(0.5 * (centres[k] + centres[k + 1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

pub(crate) fn draw_heat_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    h: &HeatMap,
    sz: Sizes,
) -> Result<(), PlotError> {
    let bar_width = 130;
    let (main, bar) = area.split_horizontally(area.dim_in_pixel().0 as i32 - bar_width);
    let xs: Vec<f64> = h.xs.iter().map(|v| to_plot(&h.x, *v)).collect();
    let ys: Vec<f64> = h.ys.iter().map(|v| to_plot(&h.y, *v)).collect();
    let (xe, ye) = (edges(&xs), edges(&ys));
    let x_range = (xe[0], xe[xe.len() - 1]);
    let y_range = (ye[0], ye[ye.len() - 1]);
    let bar_axis = if h.log_values {
        Axis::log(h.value_label.clone())
    } else {
        Axis::linear(h.value_label.clone())
    };
    let colour_value = |v: f64| {
        if usable(&bar_axis, v) {
            to_plot(&bar_axis, v)
        } else {
            f64::NAN
        }
    };
    let finite: Vec<f64> = h
        .values
        .iter()
        .flatten()
        .map(|v| colour_value(*v))
        .filter(|v| v.is_finite())
        .collect();
    let (vmin, vmax) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (vmin, vmax) = if vmin.is_finite() && vmax > vmin {
        (vmin, vmax)
    } else if vmin.is_finite() {
        (
            vmin - 0.5 * vmin.abs().max(1e-12),
            vmax + 0.5 * vmax.abs().max(1e-12),
        )
    } else {
        (0.0, 1.0)
    };
    let mut chart = framed(&main, &h.title, (&h.x, x_range), (&h.y, y_range), sz, false)?;
    let mut cells = Vec::new();
    for (j, row) in h.values.iter().enumerate().take(ys.len()) {
        for (i, v) in row.iter().enumerate().take(xs.len()) {
            let v = colour_value(*v);
            let fill = if v.is_finite() {
                viridis((v - vmin) / (vmax - vmin))
            } else {
                RGBColor(190, 190, 190)
            };
            cells.push(Rectangle::new(
                [(xe[i], ye[j]), (xe[i + 1], ye[j + 1])],
                fill.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    for m in &h.marks {
        if let Mark::Point { x, y, label, .. } = m {
            let p = (to_plot(&h.x, *x), to_plot(&h.y, *y));
            chart
                .draw_series(std::iter::once(Circle::new(p, 7, WHITE.stroke_width(3))))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    p,
                    (FONT, sz.note).into_font().color(&WHITE),
                )))
                .map_err(err)?;
        }
    }
    // The colour bar.
    let (bk, b_data) = keyed(&bar_axis, (vmin, vmax));
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(46)
        .margin_bottom(64)
        .margin_right(8)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, bk)
        .map_err(err)?;
    let b_fmt = |v: &f64| label_for(&bar_axis, &b_data, *v);
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&h.value_label)
        .axis_desc_style((FONT, sz.note))
        .label_style((FONT, sz.tick))
        .y_label_formatter(&b_fmt)
        .draw()
        .map_err(err)?;
    let steps = 64;
    cb.draw_series((0..steps).map(|k| {
        let a = vmin + (vmax - vmin) * k as f64 / steps as f64;
        let b = vmin + (vmax - vmin) * (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((k as f64 + 0.5) / steps as f64).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}
