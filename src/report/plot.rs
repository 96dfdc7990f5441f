//! The plot model: what a figure shows, independent of how it is drawn.
//!
//! A [`Figure`] is either an x–y [`Plot`] of [`Line`]s (curves, scatter
//! points, fitted lines) or a [`BarChart`] of grouped or stacked bars.
//! Pass data in the units the reader should see (MPa rather than Pa, µs
//! rather than s) and name the unit in the axis label, e.g.
//! `"stress (MPa)"`: the renderer does not rescale.

/// How a [`Line`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// A solid polyline through the points (a measured curve).
    #[default]
    Line,
    /// Markers only, no connecting line (scatter data).
    Points,
    /// A solid polyline with markers (at most about 40 markers are drawn,
    /// evenly spread by index, so dense curves stay readable).
    LineAndPoints,
    /// A dashed polyline (a fitted or reference line).
    Dashed,
}

/// One data series of a [`Plot`].
///
/// `x[i]` pairs with `y[i]`; extra values of the longer vector are ignored.
/// Points with a non-finite coordinate (or one ≤ 0 on a log axis) are not
/// drawn and break the polyline there; the figure notes how many.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Line {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: String,
    /// Abscissae, in the unit named by [`Plot::x_label`].
    pub x: Vec<f64>,
    /// Ordinates, in the unit named by [`Plot::y_label`].
    pub y: Vec<f64>,
    /// How the series is drawn.
    pub style: LineStyle,
}

impl Line {
    /// A series from its label, coordinates and style.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: LineStyle) -> Self {
        Line {
            label: label.into(),
            x,
            y,
            style,
        }
    }

    /// The pairs `(x[i], y[i])` in order, up to the shorter length.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.x.iter().copied().zip(self.y.iter().copied())
    }
}

/// An x–y plot: several [`Line`]s on shared axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plot {
    /// Title drawn above the plot.
    pub title: String,
    /// X-axis label with its unit, e.g. `"strain (–)"`.
    pub x_label: String,
    /// Y-axis label with its unit, e.g. `"stress (MPa)"`.
    pub y_label: String,
    /// The series, drawn in order (later ones on top), coloured from a
    /// colour-blind-safe palette (Okabe & Ito 2008) in that order.
    pub lines: Vec<Line>,
    /// Logarithmic x axis (decade ticks); only x > 0 is drawn.
    pub log_x: bool,
    /// Logarithmic y axis (decade ticks); only y > 0 is drawn.
    pub log_y: bool,
}

impl Plot {
    /// A plot of `lines` on linear axes.
    pub fn linear(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        lines: Vec<Line>,
    ) -> Self {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            lines,
            log_x: false,
            log_y: false,
        }
    }
}

/// A bar chart: one value per (series, category), grouped side by side or
/// stacked.
///
/// A group whose value vector is shorter than `categories` has no bar for
/// the missing categories; extra values are ignored; non-finite values are
/// not drawn (and are counted in a note on the figure).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BarChart {
    /// Title drawn above the chart.
    pub title: String,
    /// Y-axis label with its unit, e.g. `"energy (J)"`.
    pub y_label: String,
    /// Category names along the x axis, in order.
    pub categories: Vec<String>,
    /// The series: (legend label, one value per category).
    pub groups: Vec<(String, Vec<f64>)>,
    /// Stack the series in each category (positive values upwards from 0,
    /// negative values downwards) instead of placing them side by side.
    pub stacked: bool,
}

/// Anything [`render_svg`](super::render_svg) can draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Figure {
    /// An x–y plot.
    Plot(Plot),
    /// A bar chart.
    Bars(BarChart),
}

impl Figure {
    /// The figure's title.
    pub fn title(&self) -> &str {
        match self {
            Figure::Plot(p) => &p.title,
            Figure::Bars(b) => &b.title,
        }
    }
}

impl From<Plot> for Figure {
    fn from(plot: Plot) -> Self {
        Figure::Plot(plot)
    }
}

impl From<BarChart> for Figure {
    fn from(bars: BarChart) -> Self {
        Figure::Bars(bars)
    }
}
