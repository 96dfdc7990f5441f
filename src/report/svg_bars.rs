//! Drawing a [`BarChart`]: categories along x, one colour per series, bars
//! side by side (with value labels when they fit) or stacked (with the
//! stack total on top), a zero line and a legend in the emptiest corner.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{linear_axis, Axis};
use super::format::fmt_num;
use super::plot::BarChart;
use super::svg_style::{
    canvas, count_of, draw_header, draw_mesh, draw_note, drawing_failed, font, px, text_width_px,
    tick_labels_px, truncate, AxisCoord, Unplottable, GRID, HEIGHT, INK, NOTE_PT, PALETTE, SCALE,
    TICK_PT, WIDTH,
};

/// Fraction of a category's width filled by its bars.
const FILL: f64 = 0.8;
/// Head room above (and below) the bars for value labels, as a fraction
/// of the data span.
const HEADROOM: f64 = 0.07;
/// Height of the x label area (category names), px.
const X_AREA_PX: u32 = 36;

/// One bar to draw: series index, x extent and y extent (data units).
struct Bar {
    series: usize,
    category: usize,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

/// Lays the finite values out as bars; returns them and how many values
/// were skipped as non-finite.
fn layout(chart: &BarChart) -> (Vec<Bar>, usize) {
    let n_series = chart.groups.len().max(1) as f64;
    let mut bars = Vec::new();
    let mut skipped = 0;
    for c in 0..chart.categories.len() {
        let (mut up, mut down) = (0.0, 0.0);
        for (s, (_, values)) in chart.groups.iter().enumerate() {
            let Some(&v) = values.get(c) else { continue };
            if !v.is_finite() {
                skipped += 1;
                continue;
            }
            let left = c as f64 + (1.0 - FILL) / 2.0;
            let (x0, x1, y0, y1) = if chart.stacked {
                let base = if v >= 0.0 { &mut up } else { &mut down };
                let y0 = *base;
                *base += v;
                (left, left + FILL, y0, *base)
            } else {
                let w = FILL / n_series;
                (left + s as f64 * w, left + (s + 1) as f64 * w, 0.0, v)
            };
            bars.push(Bar {
                series: s,
                category: c,
                x0,
                x1,
                y0,
                y1,
            });
        }
    }
    (bars, skipped)
}

/// A value label: anchor point (data units), value, and whether it is
/// drawn inside a stacked segment (white) or beyond the bar end (ink).
struct ValueLabel {
    x: f64,
    y: f64,
    value: f64,
    inside: bool,
}

/// Value labels: each bar's value beyond its end (side by side), or each
/// segment's value inside it plus the stack's net total on top (stacked).
fn value_labels(chart: &BarChart, bars: &[Bar], n_cat: usize) -> Vec<ValueLabel> {
    if !chart.stacked {
        return bars
            .iter()
            .map(|b| ValueLabel {
                x: (b.x0 + b.x1) / 2.0,
                y: b.y1,
                value: b.y1,
                inside: false,
            })
            .collect();
    }
    let mut labels: Vec<ValueLabel> = bars
        .iter()
        .map(|b| ValueLabel {
            x: (b.x0 + b.x1) / 2.0,
            y: (b.y0 + b.y1) / 2.0,
            value: b.y1 - b.y0,
            inside: true,
        })
        .collect();
    for c in 0..n_cat {
        let mine: Vec<&Bar> = bars.iter().filter(|b| b.category == c).collect();
        if mine.len() < 2 {
            continue;
        }
        let net: f64 = mine.iter().map(|b| b.y1 - b.y0).sum();
        let ends = mine.iter().map(|b| b.y1);
        let y = if net >= 0.0 {
            ends.fold(0.0, f64::max)
        } else {
            ends.fold(0.0, f64::min)
        };
        labels.push(ValueLabel {
            x: c as f64 + 0.5,
            y,
            value: net,
            inside: false,
        });
    }
    labels
}

/// Draws `chart`, or says why it cannot be drawn.
pub(crate) fn draw(chart: &BarChart) -> Result<String, Unplottable> {
    let n_cat = chart.categories.len();
    let (bars, skipped) = layout(chart);
    if n_cat == 0 || bars.is_empty() {
        return Err("no data".into());
    }
    let lo = bars.iter().map(|b| b.y0.min(b.y1)).fold(0.0, f64::min);
    let hi = bars.iter().map(|b| b.y0.max(b.y1)).fold(0.0, f64::max);
    let room = (hi / 2.0 - lo / 2.0) * 2.0 * HEADROOM;
    let (lo, hi) = (
        if lo < 0.0 { lo - room } else { lo },
        if hi > 0.0 { hi + room } else { hi },
    );
    let ya = linear_axis(lo, hi)
        .ok_or_else(|| "no data: the range of the values is too large to plot".to_string())?;

    let y_ticks_px = tick_labels_px(&ya);
    let y_area = (y_ticks_px + 44.0).round();
    let plot_w = WIDTH as f64 - y_area - 40.0;
    let cat_px = plot_w / n_cat as f64;
    let max_chars = (cat_px / text_width_px("m", TICK_PT)).floor().max(1.0) as usize;
    let legend: Vec<(String, RGBColor)> = chart
        .groups
        .iter()
        .enumerate()
        .filter(|(_, (l, _))| !l.is_empty())
        .map(|(s, (l, _))| (l.clone(), PALETTE[s % PALETTE.len()]))
        .collect();

    let mut svg = String::new();
    {
        let root = canvas(&mut svg)?;
        let header = draw_header(&root, &chart.title, &legend)?;
        let bottom = if skipped > 0 { 22 } else { 10 };
        let plot_h = HEIGHT as f64 - header as f64 - bottom as f64 - X_AREA_PX as f64;
        let (_, body) = root.split_vertically(px(header as i32));
        let xa = Axis::major_only(
            0.0,
            n_cat as f64,
            (0..n_cat).map(|c| c as f64 + 0.5).collect(),
            chart
                .categories
                .iter()
                .map(|c| truncate(c, max_chars))
                .collect(),
        );
        let mut ctx = ChartBuilder::on(&body)
            .margin_left(px(12))
            .margin_right(px(28))
            .margin_bottom(px(bottom))
            .x_label_area_size(px(X_AREA_PX as i32))
            .y_label_area_size(px(y_area as i32))
            .build_cartesian_2d(AxisCoord(xa), AxisCoord(ya.clone()))
            .map_err(drawing_failed)?;
        draw_mesh(
            ctx.configure_mesh()
                .disable_x_mesh()
                .y_desc(chart.y_label.as_str())
                .bold_line_style(GRID.stroke_width(SCALE)),
        )?;

        for s in 0..chart.groups.len() {
            let fill = PALETTE[s % PALETTE.len()].filled();
            let rects = bars.iter().filter(|b| b.series == s);
            ctx.draw_series(rects.map(|b| Rectangle::new([(b.x0, b.y0), (b.x1, b.y1)], fill)))
                .map_err(drawing_failed)?;
        }
        // Stacked segments get white seams so that they stay apart.
        if chart.stacked {
            let seams = bars.iter().map(|b| {
                PathElement::new(vec![(b.x0, b.y1), (b.x1, b.y1)], WHITE.stroke_width(SCALE))
            });
            ctx.draw_series(seams).map_err(drawing_failed)?;
        }
        let zero = PathElement::new(
            vec![(0.0, 0.0), (n_cat as f64, 0.0)],
            INK.stroke_width(SCALE),
        );
        ctx.draw_series(std::iter::once(zero))
            .map_err(drawing_failed)?;

        // A label is drawn when it fits its bar's width (and, inside a
        // segment, the segment's height); side-by-side labels all or none.
        let bar_px = cat_px
            * if chart.stacked {
                FILL
            } else {
                FILL / chart.groups.len().max(1) as f64
            };
        let px_per_unit = plot_h / (ya.hi - ya.lo);
        let labels = value_labels(chart, &bars, n_cat);
        let text = |l: &ValueLabel| fmt_num(l.value, 3).replacen('-', "−", 1);
        let fits = |l: &ValueLabel| {
            text_width_px(&text(l), NOTE_PT) <= bar_px + 4.0
                && (!l.inside || (l.value.abs() * px_per_unit) >= 16.0)
        };
        let all_fit = chart.stacked || labels.iter().all(fits);
        let marks = labels.iter().filter(|l| all_fit && fits(l)).map(|l| {
            let (v_pos, dy, colour) = match (l.inside, l.value >= 0.0) {
                (true, _) => (VPos::Center, 0, &WHITE),
                (false, true) => (VPos::Bottom, -3, &INK),
                (false, false) => (VPos::Top, 3, &INK),
            };
            let style = TextStyle::from(font(NOTE_PT))
                .color(colour)
                .pos(Pos::new(HPos::Center, v_pos));
            EmptyElement::at((l.x, l.y)) + Text::new(text(l), (0, px(dy)), style)
        });
        ctx.draw_series(marks).map_err(drawing_failed)?;

        if skipped > 0 {
            draw_note(
                &root,
                &format!("{} not drawn (not finite)", count_of(skipped, "value")),
            )?;
        }
        root.present().map_err(drawing_failed)?;
    }
    Ok(svg)
}
