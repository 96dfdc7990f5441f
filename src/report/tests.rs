//! End-to-end tests of the report module: SVG output (well-formed,
//! deterministic, degenerate data) and the files `write_report` leaves.

use std::path::PathBuf;

use quick_xml::events::Event;
use quick_xml::Reader;

use super::*;

/// A synthetic SHPB-like curve: linear to 0.004 at 30 GPa, then softening.
fn stress_strain() -> Plot {
    let strain: Vec<f64> = (0..=400).map(|i| i as f64 * 2.5e-5).collect();
    let stress = strain
        .iter()
        .map(|&e| {
            if e < 4e-3 {
                30e3 * e
            } else {
                120.0 - 4e3 * (e - 4e-3)
            }
        })
        .collect();
    let fit_x = vec![0.0, 3e-3];
    let fit_y = vec![0.0, 90.0];
    Plot {
        title: "Dynamic stress–strain".into(),
        x_label: "strain (–)".into(),
        y_label: "stress (MPa)".into(),
        lines: vec![
            Line::new("t1 <3-wave>", strain, stress, LineStyle::Line),
            Line::new("E = 30 GPa fit", fit_x, fit_y, LineStyle::Dashed),
        ],
        ..Plot::default()
    }
}

fn energy_bars(stacked: bool) -> BarChart {
    BarChart {
        title: "Energy split".into(),
        y_label: "energy (J)".into(),
        categories: vec!["t1".into(), "t2".into(), "t3".into()],
        groups: vec![
            ("reflected".into(), vec![40.0, 35.5, 31.0]),
            ("transmitted".into(), vec![20.0, 24.0, 27.5]),
            ("absorbed".into(), vec![10.0, 12.5, f64::NAN]),
        ],
        stacked,
    }
}

/// Parses `svg` as XML (failing on any malformation) and returns the
/// element names in document order and the trimmed text nodes.
fn parse(svg: &str) -> (Vec<String>, Vec<String>) {
    let mut reader = Reader::from_str(svg);
    let (mut names, mut texts) = (Vec::new(), Vec::new());
    let mut depth = 0i32;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                depth += 1;
                names.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap());
            }
            Event::Empty(e) => names.push(String::from_utf8(e.name().as_ref().to_vec()).unwrap()),
            Event::End(_) => depth -= 1,
            Event::Text(t) => {
                let t = t.unescape().expect("valid entities").trim().to_string();
                if !t.is_empty() {
                    texts.push(t);
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(depth, 0, "balanced tags");
    assert_eq!(names.first().map(String::as_str), Some("svg"));
    (names, texts)
}

fn assert_no_nan(svg: &str) {
    for bad in ["NaN", "inf", "Inf"] {
        assert!(!svg.contains(bad), "{bad} in SVG");
    }
}

#[test]
fn plot_is_well_formed_labelled_and_deterministic() {
    let fig = Figure::Plot(stress_strain());
    let svg = render_svg(&fig);
    assert_eq!(svg, render_svg(&fig.clone()), "same input, same bytes");
    assert_no_nan(&svg);
    let (names, texts) = parse(&svg);
    for want in [
        "Dynamic stress–strain",
        "strain (–)",
        "stress (MPa)",
        "t1 <3-wave>",
        "0.008",
        "120",
    ] {
        assert!(
            texts.iter().any(|t| t == want),
            "missing text {want:?} in {texts:?}"
        );
    }
    assert!(names.iter().any(|n| n == "polyline"));
    let header = svg.lines().next().unwrap();
    assert!(
        header.starts_with(r#"<svg width="800" height="500" viewBox="0 0 3200 2000""#),
        "{header}"
    );
}

#[test]
fn bars_grouped_and_stacked() {
    for stacked in [false, true] {
        let svg = render_svg(&Figure::Bars(energy_bars(stacked)));
        assert_no_nan(&svg);
        let (names, texts) = parse(&svg);
        // 8 finite values → 8 bars, plus background, legend box and swatches.
        let rects = names.iter().filter(|n| *n == "rect").count();
        assert!(rects >= 8 + 1 + 3, "{rects} rects");
        for want in [
            "t1",
            "t3",
            "absorbed",
            "energy (J)",
            "1 value not drawn (not finite)",
        ] {
            assert!(
                texts.iter().any(|t| t == want),
                "missing {want:?} in {texts:?}"
            );
        }
        let value = if stacked { "70.0" } else { "35.5" };
        assert!(
            texts.iter().any(|t| t == value),
            "value label {value} in {texts:?}"
        );
    }
}

#[test]
fn log_axes_label_decades_and_skip_non_positive() {
    let rate: Vec<f64> = vec![-1.0, 1e-3, 1e-1, 10.0, 1e3];
    let strength: Vec<f64> = vec![1.0, 1.2, 1.5, 2.0, 3.1];
    let plot = Plot {
        title: "RDIF".into(),
        x_label: "strain rate (1/s)".into(),
        y_label: "DIF (–)".into(),
        lines: vec![Line::new("", rate, strength, LineStyle::Points)],
        log_x: true,
        ..Plot::default()
    };
    let svg = render_svg(&Figure::Plot(plot));
    assert_no_nan(&svg);
    let (names, texts) = parse(&svg);
    for want in [
        "10⁻³",
        "10⁰",
        "10³",
        "1 point not drawn (not finite, or ≤ 0 on a log axis)",
    ] {
        assert!(
            texts.iter().any(|t| t == want),
            "missing {want:?} in {texts:?}"
        );
    }
    assert_eq!(
        names.iter().filter(|n| *n == "circle").count(),
        4,
        "one marker per drawable point"
    );
}

#[test]
fn degenerate_data_draws_a_message_or_a_sane_axis() {
    let empty = Plot {
        title: "nothing".into(),
        ..Plot::default()
    };
    let nan = Line::new("bad", vec![f64::NAN; 3], vec![1.0; 3], LineStyle::Line);
    let all_bad = Plot {
        lines: vec![nan],
        ..Plot::default()
    };
    let huge = Line::new("", vec![0.0, 1.0], vec![-1e308, 1.7e308], LineStyle::Line);
    let huge = Plot {
        lines: vec![huge],
        ..Plot::default()
    };
    for (plot, message) in [
        (empty, "no data"),
        (
            all_bad,
            "no data: 3 points, none finite (and > 0 on a log axis)",
        ),
        (
            huge,
            "no data: the range of the values is too large or too small to plot",
        ),
    ] {
        let svg = render_svg(&Figure::Plot(plot));
        let (_, texts) = parse(&svg);
        assert!(texts.iter().any(|t| t == message), "{texts:?}");
    }
    let no_bars = BarChart {
        title: "none".into(),
        ..BarChart::default()
    };
    assert!(parse(&render_svg(&Figure::Bars(no_bars)))
        .1
        .contains(&"no data".to_string()));

    // One point, and constant data, still get ticks around the value.
    let one = Line::new("", vec![2.0], vec![5.0], LineStyle::LineAndPoints);
    let flat = Line::new("", vec![0.0, 1.0, 2.0], vec![7.0; 3], LineStyle::Line);
    for line in [one, flat] {
        let svg = render_svg(&Figure::Plot(Plot {
            lines: vec![line],
            ..Plot::default()
        }));
        assert_no_nan(&svg);
        let (_, texts) = parse(&svg);
        assert!(!texts.iter().any(|t| t.starts_with("no data")), "{texts:?}");
        assert!(texts.len() >= 4, "tick labels drawn: {texts:?}");
    }
}

/// Random figures mixing ordinary, huge, tiny, negative and non-finite
/// values always give well-formed SVG without NaN or infinity.
#[test]
fn random_hostile_figures_render_cleanly() {
    let mut state = 11u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let specials = [
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e300,
        -1e300,
        1e-300,
        0.0,
        -2.5,
    ];
    let value = move |r: f64, k: f64| {
        if r < 0.15 {
            specials[(k * specials.len() as f64) as usize % specials.len()]
        } else {
            (k - 0.3) * 10f64.powf((r * 20.0).floor() - 10.0)
        }
    };
    for case in 0..150 {
        let n_lines = (next() * 4.0) as usize;
        let lines = (0..n_lines)
            .map(|i| {
                let n = (next() * 30.0) as usize;
                let mut v = || value(next(), next());
                let x: Vec<f64> = (0..n).map(|_| v()).collect();
                let y: Vec<f64> = (0..n).map(|_| v()).collect();
                let style = [
                    LineStyle::Line,
                    LineStyle::Points,
                    LineStyle::LineAndPoints,
                    LineStyle::Dashed,
                ][i % 4];
                Line::new(format!("s{i}"), x, y, style)
            })
            .collect();
        let plot = Plot {
            title: format!("case {case}"),
            lines,
            log_x: next() < 0.3,
            log_y: next() < 0.3,
            ..Plot::default()
        };
        let bars = BarChart {
            title: format!("bars {case}"),
            categories: (0..(next() * 5.0) as usize)
                .map(|c| format!("c{c}"))
                .collect(),
            groups: (0..(next() * 4.0) as usize)
                .map(|g| {
                    (
                        format!("g{g}"),
                        (0..4).map(|_| value(next(), next())).collect(),
                    )
                })
                .collect(),
            stacked: next() < 0.5,
            ..BarChart::default()
        };
        for fig in [Figure::Plot(plot), Figure::Bars(bars)] {
            let svg = render_svg(&fig);
            assert_no_nan(&svg);
            parse(&svg);
        }
    }
}

#[test]
fn dense_signals_are_thinned() {
    let t: Vec<f64> = (0..200_000).map(|i| i as f64 * 1e-3).collect();
    let v = t.iter().map(|t| (t * 3.0).sin()).collect();
    let plot = Plot {
        lines: vec![Line::new("gauge", t, v, LineStyle::Line)],
        ..Plot::default()
    };
    let svg = render_svg(&Figure::Plot(plot));
    assert!(svg.len() < 120_000, "SVG is {} bytes", svg.len());
}

#[test]
fn table_escapes_pipes_and_pads_rows() {
    let table = Table {
        headers: vec!["test".into(), "peak stress".into()],
        rows: vec![
            vec!["a|b".into(), "120 MPa".into()],
            vec!["line\nbreak".into()],
            vec!["c".into(), "-3.5 MPa".into(), "extra".into()],
            vec!["d".into(), "n/a".into()],
        ],
    };
    let md = table.to_markdown();
    let lines: Vec<&str> = md.lines().collect();
    assert_eq!(lines[0], "| test | peak stress |  |");
    assert_eq!(lines[1], "| --- | ---: | --- |");
    assert_eq!(lines[2], "| a\\|b | 120 MPa |  |");
    assert_eq!(lines[3], "| line<br>break |  |  |");
    // Every row has as many unescaped pipes as the header.
    let pipes = |l: &str| l.replace("\\|", "").matches('|').count();
    assert!(lines.iter().all(|l| pipes(l) == pipes(lines[0])));
    assert_eq!(Table::default().to_markdown(), "");
}

#[test]
fn a_keyed_table_takes_its_headings_from_its_cells() {
    let rows = [("a", 1.5), ("b", 20.0)];
    let t = Table::keyed(rows.iter().map(|(n, v)| {
        [
            ("test", format!("`{n}`")),
            ("peak (MPa)", format!("{v:.1}")),
        ]
    }));
    assert_eq!(t.headers, ["test", "peak (MPa)"]);
    assert_eq!(t.rows, [["`a`", "1.5"], ["`b`", "20.0"]]);
    let none: [[(&str, String); 1]; 0] = [];
    assert_eq!(Table::keyed(none).to_markdown(), "");
}

#[test]
#[should_panic(expected = "row 1 names other columns")]
fn a_keyed_row_that_names_other_columns_is_a_bug() {
    let _ = Table::keyed([vec![("a", String::new())], vec![("b", String::new())]]);
}

/// A fresh, empty folder under the system temp dir.
fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frostrock-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn write_report_writes_linked_figures() {
    let figure = |stem: &str, f: Figure| Block::Figure {
        file_stem: stem.into(),
        caption: format!("Caption [{stem}]"),
        figure: f,
    };
    let report = Report {
        title: "Run lab-shpb".into(),
        intro: "Processed 3 tests.".into(),
        sections: vec![
            Section {
                heading: "Curves".into(),
                blocks: vec![
                    Block::Text("Three-wave processing.".into()),
                    figure("stress strain/t1", Figure::Plot(stress_strain())),
                    figure("Stress_strain_t1", Figure::Bars(energy_bars(false))),
                ],
            },
            Section {
                heading: "Energy".into(),
                blocks: vec![
                    Block::Table(Table {
                        headers: vec!["test".into()],
                        rows: vec![vec!["t1".into()]],
                    }),
                    figure("", Figure::Bars(energy_bars(true))),
                ],
            },
        ],
    };
    let dir = scratch_dir("write").join("nested");
    let path = write_report(&report, &dir).unwrap();
    assert_eq!(path, dir.join("report.md"));
    let md = std::fs::read_to_string(&path).unwrap();
    assert!(md.starts_with("# Run lab-shpb\n\nProcessed 3 tests.\n\n## Curves\n"));
    let links: Vec<&str> = md
        .lines()
        .filter_map(|l| {
            l.strip_prefix("![")
                .and_then(|l| l.split_once("]("))
                .map(|(_, r)| r)
        })
        .map(|r| r.trim_end_matches(')'))
        .collect();
    assert_eq!(
        links,
        [
            "stress_strain_t1.svg",
            "Stress_strain_t1-2.svg",
            "figure.svg"
        ]
    );
    assert!(md.contains(
        "![Caption \\[stress strain/t1\\]](stress_strain_t1.svg)\n\n**Figure 1.** Caption"
    ));
    assert!(md.contains("**Figure 3.**"));
    for link in &links {
        let svg = std::fs::read_to_string(dir.join(link)).unwrap();
        parse(&svg);
    }
    let svg = std::fs::read_to_string(dir.join(links[0])).unwrap();
    assert_eq!(svg, render_svg(&Figure::Plot(stress_strain())));
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(files.len(), 4, "no temporary files left: {files:?}");
    // Rewriting replaces the files in place.
    assert_eq!(write_report(&report, &dir).unwrap(), path);
    std::fs::remove_dir_all(dir.parent().unwrap()).unwrap();
}
