//! What the SVG plots and bar charts share: canvas size and resolution,
//! fonts, palette, the axis coordinate, legend placement, headers and notes.
//!
//! Drawing uses `plotters`' SVG backend without font files: text goes out
//! as `<text>` elements with a generic `sans-serif` family and the viewer
//! picks the font, so widths here are estimates (≈ 0.6 em per character).

use std::ops::Range;

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Axis;

/// Canvas width of every figure, px.
pub const WIDTH: u32 = 800;
/// Canvas height of every figure, px.
pub const HEIGHT: u32 = 500;

/// Internal drawing resolution per canvas px. plotters places everything
/// on whole pixels of its canvas, which turns steep curves into visible
/// staircases at 800×500; drawing on a 4× canvas and declaring the
/// document 800×500 (its `viewBox` stays 4×) gives quarter-pixel
/// precision. Every size below is in canvas px and goes through [`px`] or
/// [`font`].
pub(crate) const SCALE: u32 = 4;

/// A length in canvas px as internal units.
pub(crate) fn px(v: i32) -> i32 {
    v * SCALE as i32
}

/// The report font at size `pt` (plotters units), in internal units.
pub(crate) fn font(pt: f64) -> FontDesc<'static> {
    (FONT, pt * f64::from(SCALE)).into_font()
}

/// A blank white internal canvas drawing into `svg`.
pub(crate) fn canvas(svg: &mut String) -> Result<DrawingArea<SVGBackend<'_>, Shift>, Unplottable> {
    let root = SVGBackend::with_string(svg, (WIDTH * SCALE, HEIGHT * SCALE)).into_drawing_area();
    root.fill(&WHITE).map_err(drawing_failed)?;
    Ok(root)
}

/// Font family written into the SVG (resolved by the viewer).
pub(crate) const FONT: &str = "sans-serif";
/// Font sizes in plotters' units; its SVG backend writes size / 1.24 px,
/// so these give ≈ 19, 14.5, 12 and 10.5 px.
pub(crate) const TITLE_PT: f64 = 24.0;
/// Axis label font size (plotters units).
pub(crate) const LABEL_PT: f64 = 18.0;
/// Tick label and legend font size (plotters units).
pub(crate) const TICK_PT: f64 = 15.0;
/// Note and value-label font size (plotters units).
pub(crate) const NOTE_PT: f64 = 13.0;

/// Series colours: the Okabe & Ito (2008) colour-blind-safe palette
/// ("Color Universal Design") without its yellow, which is too pale on
/// white, then Paul Tol's wine and grey; series beyond nine reuse them.
pub(crate) const PALETTE: [RGBColor; 9] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(136, 34, 85),   // wine
    RGBColor(153, 153, 153), // grey
];
/// Major grid line colour.
pub(crate) const GRID: RGBColor = RGBColor(221, 221, 221);
/// Minor grid line colour.
pub(crate) const GRID_MINOR: RGBColor = RGBColor(240, 240, 240);
/// Axis, tick and text colour.
pub(crate) const INK: RGBColor = RGBColor(34, 34, 34);

/// Why a figure shows a message instead of data.
pub(crate) type Unplottable = String;

/// A laid-out [`Axis`] as a plotters coordinate: linear in drawing
/// coordinates, major grid at its ticks (labelled with its labels), minor
/// grid at its minor positions.
pub(crate) struct AxisCoord(pub Axis);

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.0.lo) / (self.0.hi - self.0.lo);
        let px = f64::from(limit.0) + f * f64::from(limit.1 - limit.0);
        // NaN cannot occur for drawable points; `as` would map it to 0.
        px.round().clamp(-1e6, 1e6) as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.0.minor.clone()
        } else {
            self.0.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.0.lo..self.0.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format_ext(&self, value: &f64) -> String {
        self.0.label_at(*value)
    }
}

/// Converts a plotters drawing error into the message shown instead.
pub(crate) fn drawing_failed<E: std::fmt::Debug>(e: E) -> Unplottable {
    format!("figure could not be drawn: {e:?}")
}

/// Estimated width in px of `text` at plotters font size `pt`.
pub(crate) fn text_width_px(text: &str, pt: f64) -> f64 {
    text.chars().count() as f64 * pt / 1.24 * 0.6
}

/// Width in px of the widest tick label of `axis`.
pub(crate) fn tick_labels_px(axis: &Axis) -> f64 {
    axis.labels
        .iter()
        .map(|l| text_width_px(l, TICK_PT))
        .fold(0.0, f64::max)
}

/// Gives a mesh the axis, tick and label style every figure shares, and draws it.
pub(crate) fn draw_mesh(
    mesh: &mut MeshStyle<'_, '_, AxisCoord, AxisCoord, SVGBackend<'_>>,
) -> Result<(), Unplottable> {
    mesh.axis_style(INK.stroke_width(SCALE))
        .set_all_tick_mark_size(px(5))
        .label_style(font(TICK_PT).color(&INK))
        .axis_desc_style(font(LABEL_PT).color(&INK))
        .draw()
        .map_err(drawing_failed)
}

/// Shortens `text` to at most `max_chars` characters by replacing its
/// middle with "…", keeping both ends: labels such as `specimen-3-dry` and
/// `specimen-4-dry` usually differ at the end, so it stays readable.
pub(crate) fn truncate(text: &str, max_chars: usize) -> String {
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= max_chars {
        return text.to_string();
    }
    let kept = max_chars.saturating_sub(1);
    let tail = kept / 2;
    let head = kept - tail;
    let mut out: String = chars[..head].iter().collect();
    out.push('…');
    out.extend(&chars[chars.len() - tail..]);
    out
}

/// The legend corner that overlaps the fewest data boxes. Boxes are
/// `[x0, y0, x1, y1]` in plot fractions (0 = left/bottom, 1 = right/top);
/// a legend is taken to fill 40 % × 35 % of the plot. Ties go to the
/// first of upper right, upper left, lower right, lower left.
pub(crate) fn legend_corner(boxes: &[[f64; 4]]) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, [0.6, 0.65, 1.0, 1.0]),
        (SeriesLabelPosition::UpperLeft, [0.0, 0.65, 0.4, 1.0]),
        (SeriesLabelPosition::LowerRight, [0.6, 0.0, 1.0, 0.35]),
        (SeriesLabelPosition::LowerLeft, [0.0, 0.0, 0.4, 0.35]),
    ];
    let overlaps = |c: &[f64; 4]| {
        boxes
            .iter()
            .filter(|b| b[0] <= c[2] && b[2] >= c[0] && b[1] <= c[3] && b[3] >= c[1])
            .count()
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, c) in corners {
        let n = overlaps(&c);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// Writes a small grey note in the bottom-right corner of the canvas.
pub(crate) fn draw_note<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    note: &str,
) -> Result<(), Unplottable> {
    let style = TextStyle::from(font(NOTE_PT))
        .color(&RGBColor(110, 110, 110))
        .pos(Pos::new(HPos::Right, VPos::Bottom));
    root.draw(&Text::new(
        note.to_string(),
        (px(WIDTH as i32 - 8), px(HEIGHT as i32 - 6)),
        style,
    ))
    .map_err(drawing_failed)
}

/// Draws the title (cut with "…" if wider than the canvas) centred at the
/// top of `root` and, under it, a legend of
/// colour swatches in centred rows (wrapped to the canvas width); returns
/// the height used, canvas px.
pub(crate) fn draw_header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    items: &[(String, RGBColor)],
) -> Result<u32, Unplottable> {
    let centre = Pos::new(HPos::Center, VPos::Top);
    let title_style = TextStyle::from(font(TITLE_PT)).color(&INK).pos(centre);
    let max_chars = (f64::from(WIDTH - 40) / text_width_px("m", TITLE_PT)) as usize;
    let title = if title.chars().count() > max_chars {
        let kept: String = title.chars().take(max_chars.saturating_sub(1)).collect();
        format!("{kept}…")
    } else {
        title.to_string()
    };
    root.draw(&Text::new(
        title,
        (px(WIDTH as i32 / 2), px(12)),
        title_style,
    ))
    .map_err(drawing_failed)?;
    const SWATCH: i32 = 14;
    const ROW: i32 = 22;
    let width = |label: &str| SWATCH + 6 + text_width_px(label, TICK_PT).ceil() as i32;
    let mut rows: Vec<Vec<&(String, RGBColor)>> = Vec::new();
    let mut used = 0;
    for item in items {
        let w = width(&item.0);
        if rows.is_empty() || used + 20 + w > WIDTH as i32 - 40 {
            rows.push(Vec::new());
            used = w;
        } else {
            used += 20 + w;
        }
        if let Some(row) = rows.last_mut() {
            row.push(item);
        }
    }
    let label_style = TextStyle::from(font(TICK_PT))
        .color(&INK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let top = 46;
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|i| width(&i.0)).sum::<i32>() + 20 * (row.len() as i32 - 1);
        let mut x = (WIDTH as i32 - total) / 2;
        let y = top + r as i32 * ROW + ROW / 2;
        for (label, colour) in row {
            let swatch = [
                (px(x), px(y - SWATCH / 2)),
                (px(x + SWATCH), px(y + SWATCH / 2)),
            ];
            root.draw(&Rectangle::new(swatch, colour.filled()))
                .map_err(drawing_failed)?;
            root.draw(&Text::new(
                label.clone(),
                (px(x + SWATCH + 6), px(y)),
                label_style.clone(),
            ))
            .map_err(drawing_failed)?;
            x += width(label) + 20;
        }
    }
    Ok((top + rows.len() as i32 * ROW + 4).max(44) as u32)
}

/// `"1 point"`, `"3 points"`.
pub(crate) fn count_of(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncation() {
        assert_eq!(truncate("granite", 4), "gr…e");
        assert_eq!(truncate("specimen-12-frozen", 9), "spec…ozen");
        assert_eq!(truncate("abc", 1), "…");
        assert_eq!(truncate("ice", 4), "ice");
    }

    #[test]
    fn legend_avoids_the_data() {
        // Data crowding the upper right (a rising curve) sends the legend
        // to the upper left; an empty plot keeps the default.
        let rising: Vec<[f64; 4]> = (0..=10)
            .map(|i| {
                let t = i as f64 / 10.0;
                [t, t, t, t]
            })
            .collect();
        assert_eq!(legend_corner(&rising), SeriesLabelPosition::UpperLeft);
        assert_eq!(legend_corner(&[]), SeriesLabelPosition::UpperRight);
    }
}
