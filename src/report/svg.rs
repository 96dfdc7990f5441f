//! SVG rendering of a [`Figure`]: the entry point, which hands a plot or a
//! bar chart to its drawer ([`super::svg_plot`], [`super::svg_bars`]) and
//! finishes the document, and the "no data" figure. Output is deterministic:
//! the same figure gives the same bytes. Points that cannot be drawn are
//! skipped, so no NaN or infinity reaches the SVG.

use super::plot::Figure;
use super::svg_style::{FONT, HEIGHT, SCALE, WIDTH};
use super::{svg_bars, svg_plot};

/// Renders `fig` as a standalone `WIDTH`×`HEIGHT` SVG document.
///
/// A figure with nothing drawable (no series, no finite point, no
/// category, or a range f64 cannot resolve) renders as a titled frame that
/// says why, e.g. "no data".
pub fn render_svg(fig: &Figure) -> String {
    let drawn = match fig {
        Figure::Plot(p) => svg_plot::draw(p),
        Figure::Bars(b) => svg_bars::draw(b),
    };
    drawn
        .map(finish)
        .unwrap_or_else(|why| message_svg(fig.title(), &why))
}

/// Makes polylines join and end round: plotters draws at whole pixels, and
/// SVG's default miter joins turn a curve's pixel-sized zigzags into
/// visible spikes.
///
/// Also drops empty elements and declares the internal canvas (see [`SCALE`]) as `WIDTH`×`HEIGHT`.
fn finish(svg: String) -> String {
    let internal = format!("width=\"{}\" height=\"{}\"", WIDTH * SCALE, HEIGHT * SCALE);
    let shown = format!("width=\"{WIDTH}\" height=\"{HEIGHT}\"");
    let svg = svg.replacen(&internal, &shown, 1).replace(
        "<polyline ",
        "<polyline stroke-linejoin=\"round\" stroke-linecap=\"round\" ",
    );
    // Legend samples use empty paths and zero-radius dots as "nothing".
    let empty = |l: &str| {
        (l.starts_with("<polyline") && l.ends_with(" points=\"\"/>"))
            || (l.starts_with("<circle") && l.contains(" r=\"0\" "))
    };
    svg.lines()
        .filter(|l| !empty(l))
        .flat_map(|l| [l, "\n"])
        .collect()
}

/// Escapes the five XML special characters.
fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A titled, framed figure that shows `message` instead of data.
pub(crate) fn message_svg(title: &str, message: &str) -> String {
    let (w, h) = (WIDTH, HEIGHT);
    format!(
        concat!(
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n",
            "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\"/>\n",
            "<text x=\"{cx}\" y=\"34\" text-anchor=\"middle\" font-family=\"{font}\" font-size=\"19\" fill=\"#222222\">{title}</text>\n",
            "<rect x=\"60\" y=\"60\" width=\"{fw}\" height=\"{fh}\" fill=\"none\" stroke=\"#BBBBBB\" stroke-dasharray=\"6 4\"/>\n",
            "<text x=\"{cx}\" y=\"{cy}\" text-anchor=\"middle\" font-family=\"{font}\" font-size=\"16\" fill=\"#666666\">{message}</text>\n",
            "</svg>\n"
        ),
        w = w,
        h = h,
        cx = w / 2,
        cy = h / 2 + 20,
        fw = w - 120,
        fh = h - 100,
        font = FONT,
        title = xml_escape(title),
        message = xml_escape(message),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping() {
        assert_eq!(
            xml_escape("a<b & \"c\"\u{1}"),
            "a&lt;b &amp; &quot;c&quot; "
        );
    }
}
