//! The raw pipeline file: its declared name, seed, matrix axes and nodes,
//! each with the span it was written at. Nothing here knows the stages; the
//! check against the stage registry happens in [`super::check`].

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::diag::Diagnostic;
use super::preset::{check_presets, parse_presets, PresetDecl};
use super::tree::{Entry, Kind, Span, Val};

/// A pipeline file as read from disk.
#[derive(Debug, Clone)]
pub struct Source {
    /// The file's path as the user named it.
    pub path: PathBuf,
    /// The file's text.
    pub text: Arc<str>,
}

impl Source {
    /// Read a pipeline file: no larger than `max_bytes`, and UTF-8 (a file
    /// that is not is refused naming the line and column of its first bad
    /// byte).
    pub fn read(path: &Path, max_bytes: u64) -> Result<Source, String> {
        let bytes = super::files::read_regular(path, max_bytes)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let good = &e.as_bytes()[..at];
            let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
            let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            let col = String::from_utf8_lossy(&good[line_start..]).chars().count() + 1;
            format!(
                "{}:{line}:{col}: the pipeline file is not UTF-8 text (byte 0x{:02x} on line {line}); save it as UTF-8",
                path.display(),
                e.as_bytes()[at]
            )
        })?;
        Ok(Source {
            path: path.to_path_buf(),
            text: text.into(),
        })
    }
    /// Folder that relative paths in the file are resolved against.
    pub fn dir(&self) -> PathBuf {
        match self.path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }
    /// A diagnostic at a span.
    pub fn diag(&self, span: Span, key: Option<&str>, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            file: self.path.clone(),
            text: self.text.clone(),
            span,
            key: key.map(str::to_string),
            message: message.into(),
            help: None,
        }
    }
}

/// One sweep axis of the `[matrix]` table.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Axis name, used as `$name` in values.
    pub name: String,
    /// Where the axis is declared.
    pub span: Span,
    /// Its values, in file order (a test table's: its rows, as tables of
    /// typed cells, once the table is read by [`super::check`]).
    pub values: Vec<Val>,
    /// A test-table axis (`test = { table = "tests.csv" }`): the path as
    /// written and where.
    pub table: Option<(String, Span)>,
}

/// How a node's input is wired.
#[derive(Debug, Clone)]
pub struct InputDecl {
    /// The stage's input name.
    pub name: String,
    /// Where the input name is written.
    pub span: Span,
    /// The upstream node id.
    pub from: String,
    /// Where the upstream id is written.
    pub from_span: Span,
    /// For a fan-in: the axes collected over (`over = [...]`); `None` for a plain edge.
    pub over: Option<Vec<(String, Span)>>,
}

/// One `[node.ID]` table.
#[derive(Debug, Clone)]
pub struct NodeDecl {
    /// Node id.
    pub id: String,
    /// Where the id is written (the table header).
    pub span: Span,
    /// Stage kind.
    pub stage: String,
    /// Where the stage kind is written.
    pub stage_span: Span,
    /// Inputs, in file order.
    pub inputs: Vec<InputDecl>,
    /// The stage's params: the node table without `stage` and `inputs`.
    pub params: Val,
}

/// A parsed (not yet checked) pipeline.
#[derive(Debug, Clone)]
pub struct PipelineDecl {
    /// The file.
    pub source: Source,
    /// `name`.
    pub name: String,
    /// `seed` (0 when absent).
    pub seed: u64,
    /// `[matrix]` axes in file order.
    pub matrix: Vec<Axis>,
    /// Nodes in file order.
    pub nodes: Vec<NodeDecl>,
    /// `attach` (default true): whether the run log keeps copies of the data
    /// files; `false` for data that may not be shared.
    pub attach: bool,
    /// `[preset.NAME]` tables in file order.
    pub presets: Vec<PresetDecl>,
    /// The preset applied to the nodes' params (`--preset`), if any.
    pub preset: Option<String>,
}

const TOP_KEYS: &[&str] = &[
    "name",
    "seed",
    "description",
    "attach",
    "matrix",
    "node",
    "preset",
];

/// Parse the file's structure (TOML syntax, top-level keys, node shapes).
pub fn parse(source: &Source) -> Result<PipelineDecl, Diagnostic> {
    let root = Val::parse_document(&source.text).map_err(|e| {
        let span = e.span.unwrap_or(0..0);
        source.diag(span, None, e.message)
    })?;
    let top = root.as_table().expect("a document is a table");
    for e in top {
        if !TOP_KEYS.contains(&e.key.as_str()) {
            let mut d = source.diag(
                e.key_span.clone(),
                Some(&e.key),
                format!("unknown top-level key `{}`", e.key),
            );
            d.help = Some(format!("allowed keys: {}", TOP_KEYS.join(", ")));
            return Err(d);
        }
    }
    let name = match root.get("name") {
        Some(e) => match &e.value.kind {
            Kind::Str(s) if valid_name(s) => s.clone(),
            _ => {
                return Err(source.diag(
                    e.value.span.clone(),
                    Some("name"),
                    "`name` must be a non-empty string of letters, digits, `-`, `_` or `.`",
                ))
            }
        },
        None => return Err(source.diag(0..0, Some("name"), "the pipeline has no `name`")),
    };
    let seed = match root.get("seed") {
        Some(e) => match e.value.kind {
            Kind::Int(s) if s >= 0 => s as u64,
            _ => {
                return Err(source.diag(
                    e.value.span.clone(),
                    Some("seed"),
                    "`seed` must be a non-negative integer",
                ))
            }
        },
        None => 0,
    };
    let attach = match root.get("attach") {
        Some(e) => match e.value.kind {
            Kind::Bool(b) => b,
            _ => {
                return Err(source.diag(
                    e.value.span.clone(),
                    Some("attach"),
                    "`attach` must be true or false",
                ))
            }
        },
        None => true,
    };
    let matrix = match root.get("matrix") {
        Some(e) => parse_matrix(source, e)?,
        None => Vec::new(),
    };
    let nodes = match root.get("node") {
        Some(e) => {
            let table = e.value.as_table().ok_or_else(|| {
                source.diag(
                    e.value.span.clone(),
                    Some("node"),
                    "`node` must be a table of `[node.ID]` tables",
                )
            })?;
            table
                .iter()
                .map(|n| parse_node(source, n))
                .collect::<Result<Vec<_>, _>>()?
        }
        None => Vec::new(),
    };
    if nodes.is_empty() {
        return Err(source.diag(
            0..0,
            Some("node"),
            "the pipeline has no nodes: add a `[node.ID]` table with a `stage`",
        ));
    }
    let presets = match root.get("preset") {
        Some(e) => parse_presets(source, e)?,
        None => Vec::new(),
    };
    let decl = PipelineDecl {
        source: source.clone(),
        name,
        seed,
        matrix,
        nodes,
        attach,
        presets,
        preset: None,
    };
    check_presets(&decl)?;
    Ok(decl)
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
}

fn parse_matrix(source: &Source, e: &Entry) -> Result<Vec<Axis>, Diagnostic> {
    let table = e.value.as_table().ok_or_else(|| {
        source.diag(
            e.value.span.clone(),
            Some("matrix"),
            "`matrix` must be a table of arrays",
        )
    })?;
    let mut axes = Vec::new();
    for a in table {
        let key = format!("matrix.{}", a.key);
        if !a.key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(source.diag(
                a.key_span.clone(),
                Some(&key),
                "axis names may hold only letters, digits and `_`",
            ));
        }
        if let Some(t) = a.value.as_table() {
            let path = match t {
                [e] if e.key == "table" => e.value.as_str().filter(|p| !p.trim().is_empty()),
                _ => None,
            };
            let Some(path) = path else {
                return Err(source.diag(
                    a.value.span.clone(),
                    Some(&key),
                    format!(
                        "a test-table axis is written {} = {{ table = \"tests.csv\" }}",
                        a.key
                    ),
                ));
            };
            axes.push(Axis {
                name: a.key.clone(),
                span: a.key_span.clone(),
                values: Vec::new(),
                table: Some((path.to_string(), t[0].value.span.clone())),
            });
            continue;
        }
        let Kind::Array(values) = &a.value.kind else {
            return Err(source.diag(
                a.value.span.clone(),
                Some(&key),
                format!(
                    "axis `{}` must be an array of values or {{ table = \"FILE.csv\" }}",
                    a.key
                ),
            ));
        };
        if values.is_empty() {
            return Err(source.diag(
                a.value.span.clone(),
                Some(&key),
                format!("axis `{}` has no values", a.key),
            ));
        }
        let mut seen = std::collections::HashSet::new();
        for v in values {
            let identity = match &v.kind {
                Kind::Str(s) => format!("s{s}"),
                Kind::Int(i) => format!("i{i}"),
                Kind::Float(f) => format!("f{}", f.to_bits()),
                Kind::Bool(b) => format!("b{b}"),
                _ => {
                    return Err(source.diag(
                        v.span.clone(),
                        Some(&key),
                        "axis values must be strings, numbers or booleans",
                    ))
                }
            };
            if !seen.insert(identity) {
                return Err(source.diag(
                    v.span.clone(),
                    Some(&key),
                    format!("axis `{}` lists this value twice", a.key),
                ));
            }
        }
        axes.push(Axis {
            name: a.key.clone(),
            span: a.key_span.clone(),
            values: values.clone(),
            table: None,
        });
    }
    Ok(axes)
}

fn parse_node(source: &Source, n: &Entry) -> Result<NodeDecl, Diagnostic> {
    let key = format!("node.{}", n.key);
    if !valid_name(&n.key) {
        return Err(source.diag(
            n.key_span.clone(),
            Some(&key),
            "node ids may hold only letters, digits, `-`, `_` or `.`",
        ));
    }
    let Kind::Table(entries) = &n.value.kind else {
        return Err(source.diag(
            n.value.span.clone(),
            Some(&key),
            format!("`{key}` must be a table with a `stage`"),
        ));
    };
    let (stage, stage_span) = match n.value.get("stage") {
        Some(e) => match e.value.as_str() {
            Some(s) => (s.to_string(), e.value.span.clone()),
            None => {
                return Err(source.diag(
                    e.value.span.clone(),
                    Some(&format!("{key}.stage")),
                    "`stage` must be a string such as \"shpb.process\"",
                ))
            }
        },
        None => {
            return Err(source.diag(
                n.key_span.clone(),
                Some(&format!("{key}.stage")),
                format!("node `{}` has no `stage`", n.key),
            ))
        }
    };
    let inputs = match n.value.get("inputs") {
        Some(e) => parse_inputs(source, &key, e)?,
        None => Vec::new(),
    };
    let params: Vec<Entry> = entries
        .iter()
        .filter(|e| e.key != "stage" && e.key != "inputs")
        .cloned()
        .collect();
    Ok(NodeDecl {
        id: n.key.clone(),
        span: n.key_span.clone(),
        stage,
        stage_span,
        inputs,
        params: Val {
            span: n.value.span.clone(),
            kind: Kind::Table(params),
        },
    })
}

fn parse_inputs(source: &Source, node_key: &str, e: &Entry) -> Result<Vec<InputDecl>, Diagnostic> {
    let key = format!("{node_key}.inputs");
    let table = e.value.as_table().ok_or_else(|| {
        source.diag(
            e.value.span.clone(),
            Some(&key),
            "`inputs` must be a table: { input_name = \"node_id\" }",
        )
    })?;
    let mut out = Vec::new();
    for i in table {
        let ikey = format!("{key}.{}", i.key);
        let decl = match &i.value.kind {
            Kind::Str(from) => InputDecl { name: i.key.clone(), span: i.key_span.clone(), from: from.clone(), from_span: i.value.span.clone(), over: None },
            Kind::Table(t) => {
                for f in t {
                    if f.key != "from" && f.key != "over" {
                        return Err(source.diag(f.key_span.clone(), Some(&format!("{ikey}.{}", f.key)), format!("unknown key `{}` in a fan-in input", f.key)).with_help("a fan-in input is { from = \"node_id\", over = [\"axis\", ...] }"));
                    }
                }
                let from = i.value.get("from").and_then(|f| f.value.as_str().map(|s| (s.to_string(), f.value.span.clone())));
                let Some((from, from_span)) = from else {
                    return Err(source.diag(i.value.span.clone(), Some(&ikey), "a fan-in input needs `from = \"node_id\"`"));
                };
                let over = match i.value.get("over") {
                    Some(o) => match &o.value.kind {
                        Kind::Str(s) => vec![(s.clone(), o.value.span.clone())],
                        Kind::Array(a) if !a.is_empty() && a.iter().all(|v| v.as_str().is_some()) => a.iter().map(|v| (v.as_str().unwrap().to_string(), v.span.clone())).collect(),
                        _ => return Err(source.diag(o.value.span.clone(), Some(&format!("{ikey}.over")), "`over` must be an axis name or a non-empty array of axis names")),
                    },
                    None => return Err(source.diag(i.value.span.clone(), Some(&ikey), "a fan-in input needs `over = [\"axis\"]`: the axes it collects across")),
                };
                InputDecl { name: i.key.clone(), span: i.key_span.clone(), from, from_span, over: Some(over) }
            }
            _ => return Err(source.diag(i.value.span.clone(), Some(&ikey), "an input is a node id (\"signals\") or a fan-in { from = \"node_id\", over = [\"axis\"] }")),
        };
        out.push(decl);
    }
    Ok(out)
}

impl Diagnostic {
    /// Add a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}
