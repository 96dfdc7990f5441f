//! The report of `study.fidelity`: for each level its wall time (joined by
//! the runner from the cache's compute seconds), its values and errors
//! against the reference, the cheapest level within a few tolerances, and a
//! plot of wall time against |error| (log axes).

use std::collections::BTreeMap;
use std::sync::Arc;

use super::study_compare::FidelityStudy;
use crate::report::{fmt_num, Block, Figure, Line, LineStyle, Plot, Section, Table};

/// The wall time one level costs (see `crate::report_build::study_times`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LevelTime {
    /// Sum of the compute seconds of the level's own nodes, s.
    pub seconds: f64,
    /// How many nodes (distinct cache entries) that sums.
    pub nodes: usize,
    /// Of those, how many have no recorded compute time (not in the sum).
    pub untimed: usize,
}

/// Wall times of a study's levels (by level label) and of what they share.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StudyTimes {
    /// Per level label.
    pub levels: BTreeMap<String, LevelTime>,
    /// The nodes every level needs.
    pub shared: LevelTime,
}

/// Tolerances (fractions) for which the cheapest level is named.
pub const TOLERANCES: [f64; 3] = [0.01, 0.05, 0.10];

fn pct(e: Option<f64>) -> String {
    e.map(|e| format!("{:+.2} %", e * 100.0))
        .unwrap_or_else(|| "–".into())
}

/// A value in the unit a reader expects (MPa, GPa, J, or a fraction).
fn value(v: Option<f64>, unit: &str) -> (String, &'static str) {
    let Some(v) = v else {
        return ("–".into(), "");
    };
    match unit {
        "Pa" if v.abs() >= 1e8 => (fmt_num(v * 1e-9, 4), "GPa"),
        "Pa" => (fmt_num(v * 1e-6, 4), "MPa"),
        "J" => (fmt_num(v, 4), "J"),
        _ => (format!("{v:.4}"), ""),
    }
}

fn time_text(t: Option<&LevelTime>) -> String {
    match t {
        None => "–".into(),
        Some(t) if t.untimed > 0 => format!("{} (+{} untimed)", fmt_num(t.seconds, 3), t.untimed),
        Some(t) => fmt_num(t.seconds, 3),
    }
}

/// The cheapest level (by wall time) whose every defined error is within
/// `tol`; levels without a time are not candidates.
pub fn cheapest_within(s: &FidelityStudy, times: &StudyTimes, tol: f64) -> Option<String> {
    s.levels
        .iter()
        .filter(|l| l.errors.iter().flatten().all(|e| e.abs() <= tol))
        .filter_map(|l| times.levels.get(&l.label).map(|t| (t.seconds, &l.label)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, l)| l.clone())
}

/// Report sections of studies; `times` gives the joined wall times of a
/// study node (by id), None when unknown.
pub fn sections(
    outputs: &[(String, Arc<FidelityStudy>)],
    times: &dyn Fn(&str, &FidelityStudy) -> Option<StudyTimes>,
) -> Vec<Section> {
    outputs
        .iter()
        .map(|(id, s)| section(id, s, times(id, s).as_ref()))
        .collect()
}

fn section(id: &str, s: &FidelityStudy, times: Option<&StudyTimes>) -> Section {
    let mut headers = vec!["level".to_string(), "wall time (s)".into()];
    let units: Vec<&str> = s
        .levels
        .iter()
        .find(|l| l.label == s.reference)
        .map(|r| {
            r.values
                .iter()
                .zip(&s.quantities)
                .map(|(v, q)| value(*v, &q.unit).1)
                .collect()
        })
        .unwrap_or_default();
    for (i, q) in s.quantities.iter().enumerate() {
        let u = units.get(i).copied().unwrap_or("");
        headers.push(if u.is_empty() {
            q.name.clone()
        } else {
            format!("{} ({u})", q.name)
        });
        headers.push(format!("error of {}", q.name));
    }
    let rows = s
        .levels
        .iter()
        .map(|l| {
            let mark = if l.label == s.reference {
                " (reference)"
            } else {
                ""
            };
            let mut row = vec![
                format!("`{}`{mark}", l.label),
                time_text(times.and_then(|t| t.levels.get(&l.label))),
            ];
            for (i, q) in s.quantities.iter().enumerate() {
                let v = l.values.get(i).copied().flatten();
                let text = match (v, units.get(i)) {
                    (Some(x), Some(&"GPa")) => fmt_num(x * 1e-9, 4),
                    (Some(x), Some(&"MPa")) => fmt_num(x * 1e-6, 4),
                    _ => value(v, &q.unit).0,
                };
                row.push(text);
                row.push(pct(l.errors.get(i).copied().flatten()));
            }
            row
        })
        .collect();
    let mut text = format!(
        "Study `{id}`: errors are signed relative errors (x − x_ref)/|x_ref| against `{}`.",
        s.reference
    );
    if let Some(t) = times {
        text.push_str(&format!(
            " A level's wall time is the sum of the compute seconds of the nodes it needs beyond those every level shares \
             (on a cache hit, the time the entry took when it was computed); the shared nodes took {} s ({} nodes).",
            fmt_num(t.shared.seconds, 3),
            t.shared.nodes
        ));
    }
    let mut blocks = vec![Block::Text(text), Block::Table(Table { headers, rows })];
    if let Some(t) = times {
        let picks: Vec<String> = TOLERANCES
            .iter()
            .map(|tol| {
                let who = cheapest_within(s, t, *tol)
                    .map(|l| format!("`{l}`"))
                    .unwrap_or_else(|| "none".into());
                format!("- within {:.0} % on every quantity: {who}", tol * 100.0)
            })
            .collect();
        blocks.push(Block::Text(format!(
            "Cheapest level:\n{}",
            picks.join("\n")
        )));
        blocks.push(Block::Figure {
            file_stem: format!("fidelity-{id}"),
            caption: format!(
                "Wall time against |error| of each level of `{id}` (the reference, error 0, is not drawn on log axes)"
            ),
            figure: Figure::Plot(time_error_plot(s, t)),
        });
    }
    blocks.extend(super::notes_block(std::iter::once((
        &id.to_string(),
        &s.notes,
    ))));
    Section {
        heading: format!("Speed against error: {id}"),
        blocks,
    }
}

/// One scatter series a quantity: (wall time, |error| in %) of the levels
/// with both; and a dashed front through the levels that are cheaper than
/// every level with a smaller worst error ([`front`]).
pub fn time_error_plot(s: &FidelityStudy, t: &StudyTimes) -> Plot {
    let mut lines: Vec<Line> = s
        .quantities
        .iter()
        .enumerate()
        .map(|(i, q)| {
            let mut pts: Vec<(f64, f64)> = s
                .levels
                .iter()
                .filter(|l| l.label != s.reference)
                .filter_map(|l| {
                    let e = l.errors.get(i).copied().flatten()?;
                    let secs = t.levels.get(&l.label)?.seconds;
                    Some((secs, e.abs() * 100.0))
                })
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Line::new(
                format!("|error of {}|", q.name),
                pts.iter().map(|p| p.0).collect(),
                pts.iter().map(|p| p.1).collect(),
                LineStyle::Points,
            )
        })
        .collect();
    let f = front(s, t);
    lines.push(Line::new(
        "cheapest for its worst error",
        f.iter().map(|p| p.0).collect(),
        f.iter().map(|p| p.1 * 100.0).collect(),
        LineStyle::Dashed,
    ));
    Plot {
        title: "Speed against error".into(),
        x_label: "wall time of the level (s)".into(),
        y_label: "|relative error| (%)".into(),
        lines,
        log_x: true,
        log_y: true,
    }
}

/// The levels (other than the reference) no cheaper level beats on the
/// worst |error| over the quantities: (wall time, worst |error|), by time.
pub fn front(s: &FidelityStudy, t: &StudyTimes) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = s
        .levels
        .iter()
        .filter(|l| l.label != s.reference)
        .filter_map(|l| {
            let worst = l
                .errors
                .iter()
                .flatten()
                .map(|e| e.abs())
                .reduce(f64::max)?;
            Some((t.levels.get(&l.label)?.seconds, worst))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|l| p.1 < l.1) {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::study_compare::{compare, ucs_quantities};

    fn study() -> (FidelityStudy, StudyTimes) {
        let lv =
            |l: &str, a: f64, b: f64| (l.to_string(), "ucs".to_string(), vec![Some(a), Some(b)]);
        let s = compare(
            ucs_quantities(),
            vec![
                lv("a", 80.0, 100.0),  // worst 20 %, 1 s
                lv("b", 70.0, 100.0),  // worst 30 %, 2 s: beaten by a
                lv("c", 100.0, 95.0),  // worst 5 %, 4 s
                lv("r", 100.0, 100.0), // reference, 9 s
            ],
            "",
        )
        .unwrap();
        let mut t = StudyTimes::default();
        for (l, secs) in [("a", 1.0), ("b", 2.0), ("c", 4.0), ("r", 9.0)] {
            t.levels.insert(
                l.into(),
                LevelTime {
                    seconds: secs,
                    nodes: 1,
                    untimed: 0,
                },
            );
        }
        (s, t)
    }

    #[test]
    fn the_front_and_the_cheapest_level_within_a_tolerance() {
        let (s, t) = study();
        let f = front(&s, &t);
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].0, 1.0);
        assert!((f[0].1 - 0.2).abs() < 1e-12 && (f[1].1 - 0.05).abs() < 1e-12);
        assert_eq!(cheapest_within(&s, &t, 0.25).as_deref(), Some("a"));
        assert_eq!(cheapest_within(&s, &t, 0.10).as_deref(), Some("c"));
        assert_eq!(cheapest_within(&s, &t, 0.01).as_deref(), Some("r"));
    }

    #[test]
    fn the_section_has_the_table_and_the_plot() {
        let (s, t) = study();
        let sec = section("study", &s, Some(&t));
        let Block::Table(table) = &sec.blocks[1] else {
            panic!("a table second")
        };
        assert_eq!(table.rows.len(), 4);
        assert_eq!(table.rows[0][1], "1.00");
        assert_eq!(table.rows[0][3], "-20.00 %");
        assert!(table.rows[3][0].ends_with("(reference)"));
        assert!(sec
            .blocks
            .iter()
            .any(|b| matches!(b, Block::Figure { figure: Figure::Plot(p), .. } if p.log_x && p.log_y && p.lines.len() == 3)));
        // Without times: the table only, times shown as unknown.
        let bare = section("study", &s, None);
        assert!(!bare
            .blocks
            .iter()
            .any(|b| matches!(b, Block::Figure { .. })));
    }
}
