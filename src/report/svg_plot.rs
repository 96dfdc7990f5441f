//! Drawing an x–y [`Plot`]: axes from [`axis`](super::axis), one colour per
//! series, polylines broken at undrawable points, markers, dashed fits and
//! a legend in the emptiest corner.

use plotters::prelude::*;

use super::axis::{linear_axis, log_axis, Axis};
use super::decimate::decimate_m4;
use super::plot::{LineStyle, Plot};
use super::svg_style::{
    canvas, count_of, draw_header, draw_mesh, draw_note, drawing_failed, font, legend_corner, px,
    tick_labels_px, AxisCoord, Unplottable, GRID, GRID_MINOR, INK, PALETTE, SCALE, TICK_PT,
};

/// Most markers drawn for one [`LineStyle::LineAndPoints`] series.
const MAX_MARKERS: usize = 40;
/// Marker radius, canvas px.
const MARKER_RADIUS: i32 = 4;
/// Internal pixel columns per M4 bucket: 2 internal px = ½ canvas px.
const COLUMN_PX: i32 = 2;

/// One series in drawing coordinates (log₁₀ on log axes), split into runs
/// of drawable points.
struct Series {
    label: String,
    style: LineStyle,
    colour: RGBColor,
    runs: Vec<Vec<(f64, f64)>>,
}

/// Maps a value to drawing coordinates, or `None` if it cannot be drawn.
fn to_drawing(v: f64, log: bool) -> Option<f64> {
    match (v.is_finite(), log) {
        (false, _) => None,
        (true, false) => Some(v),
        (true, true) => (v > 0.0).then(|| v.log10()),
    }
}

/// Splits every line into runs of drawable points; returns the series and
/// how many points were skipped.
fn collect(plot: &Plot) -> (Vec<Series>, usize) {
    let mut skipped = 0;
    let series = plot
        .lines
        .iter()
        .enumerate()
        .map(|(i, line)| {
            let mut runs = vec![Vec::new()];
            for (x, y) in line.points() {
                match (to_drawing(x, plot.log_x), to_drawing(y, plot.log_y)) {
                    (Some(x), Some(y)) => runs.last_mut().expect("non-empty").push((x, y)),
                    _ => {
                        skipped += 1;
                        runs.push(Vec::new());
                    }
                }
            }
            runs.retain(|r| !r.is_empty());
            Series {
                label: line.label.clone(),
                style: line.style,
                colour: PALETTE[i % PALETTE.len()],
                runs,
            }
        })
        .collect();
    (series, skipped)
}

/// The one or two path pieces of a legend sample for `style`, relative to
/// the legend entry's anchor, internal px.
fn legend_paths(style: LineStyle) -> [Vec<(i32, i32)>; 2] {
    match style {
        LineStyle::Line | LineStyle::LineAndPoints => [vec![(0, 0), (px(24), 0)], vec![]],
        LineStyle::Dashed => [vec![(0, 0), (px(9), 0)], vec![(px(15), 0), (px(24), 0)]],
        LineStyle::Points => [vec![], vec![]],
    }
}

/// Lays out one axis over drawing-coordinate bounds `(min, max)`.
fn make_axis(bounds: (f64, f64), log: bool) -> Option<Axis> {
    if log {
        log_axis(10f64.powf(bounds.0), 10f64.powf(bounds.1))
    } else {
        linear_axis(bounds.0, bounds.1)
    }
}

/// Draws `plot`, or says why it cannot be drawn.
pub(crate) fn draw(plot: &Plot) -> Result<String, Unplottable> {
    let (series, skipped) = collect(plot);
    let all = || series.iter().flat_map(|s| s.runs.iter().flatten());
    let bounds = |f: fn(&(f64, f64)) -> f64| {
        all().map(f).fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
    };
    let (Some(xb), Some(yb)) = (bounds(|p| p.0), bounds(|p| p.1)) else {
        return Err(match skipped {
            0 => "no data".to_string(),
            n => format!(
                "no data: {}, none finite (and > 0 on a log axis)",
                count_of(n, "point")
            ),
        });
    };
    let (Some(xa), Some(ya)) = (make_axis(xb, plot.log_x), make_axis(yb, plot.log_y)) else {
        return Err("no data: the range of the values is too large or too small to plot".into());
    };
    let frac = |(x, y): (f64, f64)| ((x - xa.lo) / (xa.hi - xa.lo), (y - ya.lo) / (ya.hi - ya.lo));
    let boxes: Vec<[f64; 4]> = all().map(|&p| frac(p)).map(|(x, y)| [x, y, x, y]).collect();

    let mut svg = String::new();
    {
        let root = canvas(&mut svg)?;
        let y_ticks_px = tick_labels_px(&ya);
        let header = draw_header(&root, &plot.title, &[])?;
        let (_, body) = root.split_vertically(px(header as i32 - 14));
        let mut chart = ChartBuilder::on(&body)
            .margin_left(px(12))
            .margin_right(px(28))
            .margin_bottom(px(if skipped > 0 { 22 } else { 10 }))
            .x_label_area_size(px(52))
            .y_label_area_size(px((y_ticks_px + 44.0).round() as i32))
            .build_cartesian_2d(AxisCoord(xa.clone()), AxisCoord(ya.clone()))
            .map_err(drawing_failed)?;
        draw_mesh(
            chart
                .configure_mesh()
                .x_desc(plot.x_label.as_str())
                .y_desc(plot.y_label.as_str())
                .bold_line_style(GRID.stroke_width(SCALE))
                .light_line_style(GRID_MINOR.stroke_width(SCALE)),
        )?;

        let (xr, _) = chart.plotting_area().get_pixel_range();
        let columns = ((xr.end - xr.start) / COLUMN_PX).max(1) as usize;
        let column = |x: f64| ((x - xa.lo) / (xa.hi - xa.lo) * columns as f64).round() as i64;
        let mut any_label = false;
        for s in &series {
            let line = s.colour.stroke_width(2 * SCALE);
            let dot = s.colour.filled();
            let mut labelled = s.label.is_empty();
            any_label |= !s.label.is_empty();
            let total: usize = s.runs.iter().map(Vec::len).sum();
            let marker_stride = match s.style {
                LineStyle::Points => 1,
                _ => total.div_ceil(MAX_MARKERS).max(1),
            };
            let mut index = 0;
            for run in &s.runs {
                let anno = match s.style {
                    LineStyle::Line | LineStyle::LineAndPoints => {
                        let pts = decimate_m4(run, columns, column);
                        chart.draw_series(LineSeries::new(pts, line))
                    }
                    LineStyle::Dashed => chart.draw_series(DashedLineSeries::new(
                        run.iter().copied(),
                        px(9),
                        px(6),
                        line,
                    )),
                    LineStyle::Points => {
                        chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    }
                }
                .map_err(drawing_failed)?;
                if !labelled {
                    labelled = true;
                    let [a, b] = legend_paths(s.style);
                    let r = if s.style == LineStyle::Line || s.style == LineStyle::Dashed {
                        0
                    } else {
                        px(MARKER_RADIUS)
                    };
                    anno.label(s.label.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(a.clone(), line)
                            + PathElement::new(b.clone(), line)
                            + Circle::new((px(12), 0), r, dot)
                    });
                }
                if matches!(s.style, LineStyle::Points | LineStyle::LineAndPoints) {
                    let marks = run
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| (index + i) % marker_stride == 0)
                        .map(|(_, &p)| Circle::new(p, px(MARKER_RADIUS), dot));
                    chart.draw_series(marks).map_err(drawing_failed)?;
                }
                index += run.len();
            }
        }
        if any_label {
            chart
                .configure_series_labels()
                .position(legend_corner(&boxes))
                .margin(px(10))
                .legend_area_size(px(30))
                .label_font(font(TICK_PT).color(&INK))
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(190, 190, 190).stroke_width(SCALE))
                .draw()
                .map_err(drawing_failed)?;
        }
        if skipped > 0 {
            let note = format!(
                "{} not drawn (not finite, or ≤ 0 on a log axis)",
                count_of(skipped, "point")
            );
            draw_note(&root, &note)?;
        }
        root.present().map_err(drawing_failed)?;
    }
    Ok(svg)
}
