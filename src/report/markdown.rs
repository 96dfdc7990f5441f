//! The report document model and its Markdown writer.
//!
//! A [`Report`] is a title, an intro and [`Section`]s of [`Block`]s: text
//! paragraphs, [`Table`]s and figures. [`write_report`] writes
//! `report.md` and one SVG per figure into a folder, every file written to
//! a temporary name and renamed into place, the figures first, so a
//! `report.md` that exists always has its figures beside it.

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::format::NOT_A_NUMBER;
use super::plot::Figure;
use super::svg::render_svg;

/// File name of the report document inside the output folder.
pub const REPORT_FILE: &str = "report.md";

/// A table of already formatted cells (see [`fmt_si`](super::fmt_si)).
///
/// Cells are Markdown inline text; `|` and line breaks are escaped when
/// written. Short rows are padded with empty cells; a row longer than the
/// header widens the table. A column whose cells all start with a number
/// (ignoring empty, `n/a` and dash cells) is right-aligned.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column headings.
    pub headers: Vec<String>,
    /// Rows of cells, in order.
    pub rows: Vec<Vec<String>>,
}

/// One element of a [`Section`].
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A Markdown paragraph, written as given.
    Text(String),
    /// A table.
    Table(Table),
    /// A figure, written to `<file_stem>.svg` beside the report and shown
    /// with its numbered caption.
    Figure {
        /// File name without extension; sanitised to `[A-Za-z0-9_-]` and
        /// made unique (case-insensitively) within the report.
        file_stem: String,
        /// Caption (Markdown inline text) under the figure.
        caption: String,
        /// What to draw.
        figure: Figure,
    },
}

/// A `##` section of a [`Report`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Section heading (one line; line breaks become spaces).
    pub heading: String,
    /// The section's content, in order.
    pub blocks: Vec<Block>,
}

/// A run report: a `#` title, an intro paragraph and sections.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Document title.
    pub title: String,
    /// Paragraph under the title (Markdown); empty for none.
    pub intro: String,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

/// Replaces every character outside `[A-Za-z0-9_-]` by `_`; an empty stem
/// becomes `figure`.
pub fn sanitize_stem(stem: &str) -> String {
    let s: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "figure".to_string()
    } else {
        s
    }
}

/// One line of text: line breaks become spaces, ends trimmed.
fn one_line(text: &str) -> String {
    text.split(['\r', '\n'])
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
        .trim()
        .to_string()
}

/// Escapes a table cell: `|` → `\|`, line breaks → `<br>`.
fn escape_cell(cell: &str) -> String {
    cell.trim()
        .replace('|', "\\|")
        .replace("\r\n", "<br>")
        .replace(['\n', '\r'], "<br>")
}

/// Whether a cell reads as a number (`12`, `-3.5 MPa`, `.5`, `+1e3`).
fn looks_numeric(cell: &str) -> bool {
    let mut c = cell.trim().chars();
    match c.next() {
        Some(d) if d.is_ascii_digit() => true,
        Some('-' | '+' | '.' | '−') => c.next().is_some_and(|d| d.is_ascii_digit() || d == '.'),
        _ => false,
    }
}

impl Table {
    /// A table built row by row from (heading, cell) pairs, each heading
    /// beside the cell it names, so that the two cannot drift apart. The
    /// headings are the first row's; every row must name the same headings
    /// in the same order (checked in debug builds and the unit tests: a
    /// mismatch is a bug of the report code, not of any input). No rows: an empty table, not written.
    pub fn keyed<H, R>(rows: impl IntoIterator<Item = R>) -> Table
    where
        H: Into<String>,
        R: IntoIterator<Item = (H, String)>,
    {
        let mut headers: Vec<String> = Vec::new();
        let mut cells = Vec::new();
        for (k, row) in rows.into_iter().enumerate() {
            let (names, row): (Vec<String>, Vec<String>) =
                row.into_iter().map(|(h, c)| (h.into(), c)).unzip();
            if k == 0 {
                headers = names;
            } else if cfg!(any(test, debug_assertions)) {
                assert_eq!(names, headers, "row {k} names other columns");
            }
            cells.push(row);
        }
        Table {
            headers,
            rows: cells,
        }
    }
    /// The table as GitHub-flavoured Markdown (empty for no columns).
    pub fn to_markdown(&self) -> String {
        let width = self
            .rows
            .iter()
            .map(Vec::len)
            .chain([self.headers.len()])
            .max()
            .unwrap_or(0);
        if width == 0 {
            return String::new();
        }
        let cell =
            |row: &[String], i: usize| row.get(i).map(|c| escape_cell(c)).unwrap_or_default();
        let line = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
        let mut out = line((0..width).map(|i| cell(&self.headers, i)).collect());
        let rule = (0..width).map(|i| {
            let mut cells = self
                .rows
                .iter()
                .filter_map(|r| r.get(i))
                .filter(|c| !matches!(c.trim(), "" | NOT_A_NUMBER | "—" | "-"));
            let numeric = cells.clone().next().is_some() && cells.all(|c| looks_numeric(c));
            if numeric { "---:" } else { "---" }.to_string()
        });
        out.push_str(&line(rule.collect()));
        for row in &self.rows {
            out.push_str(&line((0..width).map(|i| cell(row, i)).collect()));
        }
        out
    }
}

impl Report {
    /// The Markdown document and the figures it links, as
    /// (file name, figure) in document order. Figures are numbered from 1
    /// and linked by relative path (`<stem>.svg`).
    pub fn to_markdown(&self) -> (String, Vec<(String, &Figure)>) {
        let mut md = String::new();
        let mut figures = Vec::new();
        let mut used = BTreeSet::new();
        if !self.title.trim().is_empty() {
            md.push_str(&format!("# {}\n\n", one_line(&self.title)));
        }
        if !self.intro.trim().is_empty() {
            md.push_str(&format!("{}\n\n", self.intro.trim()));
        }
        for section in &self.sections {
            md.push_str(&format!("## {}\n\n", one_line(&section.heading)));
            for block in &section.blocks {
                match block {
                    Block::Text(text) if text.trim().is_empty() => {}
                    Block::Text(text) => md.push_str(&format!("{}\n\n", text.trim())),
                    Block::Table(table) => {
                        let t = table.to_markdown();
                        if !t.is_empty() {
                            md.push_str(&format!("{t}\n"));
                        }
                    }
                    Block::Figure {
                        file_stem,
                        caption,
                        figure,
                    } => {
                        let base = sanitize_stem(file_stem);
                        let mut stem = base.clone();
                        let mut k = 2;
                        while !used.insert(stem.to_ascii_lowercase()) {
                            stem = format!("{base}-{k}");
                            k += 1;
                        }
                        let file = format!("{stem}.svg");
                        let caption = one_line(caption);
                        let alt = caption.replace('[', "\\[").replace(']', "\\]");
                        let n = figures.len() + 1;
                        md.push_str(&format!(
                            "![{alt}]({file})\n\n**Figure {n}.** {caption}\n\n"
                        ));
                        figures.push((file, figure));
                    }
                }
            }
        }
        (md.trim_end().to_string() + "\n", figures)
    }
}

/// Distinguishes the temporary files of concurrent writes in one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a temporary file in the same folder,
/// synced and then renamed over `path`, so readers never see half a file.
fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = path.with_file_name(format!(".{name}.tmp.{}.{n}", std::process::id()));
    let result = (|| {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes `dir/report.md` and one `dir/<stem>.svg` per figure (creating
/// `dir` if needed), each atomically, figures first; returns the path of
/// `report.md`.
pub fn write_report(report: &Report, dir: &Path) -> io::Result<PathBuf> {
    fs::create_dir_all(dir)?;
    let (md, figures) = report.to_markdown();
    for (file, figure) in figures {
        write_atomic(&dir.join(file), render_svg(figure).as_bytes())?;
    }
    let path = dir.join(REPORT_FILE);
    write_atomic(&path, md.as_bytes())?;
    Ok(path)
}
