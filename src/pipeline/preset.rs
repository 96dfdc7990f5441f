//! Presets: named sets of param overrides declared in the pipeline file,
//! `[preset.NAME]` with an optional `description` and `[preset.NAME.node.ID]`
//! tables, one picked per run (`--preset NAME`). A preset's values replace
//! the node's params key by key; a table merges into the node's table of the
//! same key (so `ucs = { strain_rate_per_s = 5.0 }` leaves the table's other
//! keys). A preset changes nothing but params, so it reaches the cache keys
//! of exactly the nodes whose params it changes.

use super::diag::Diagnostic;
use super::model::{PipelineDecl, Source};
use super::tree::{Entry, Kind, Span, Val};

/// One `[preset.NAME]` table.
#[derive(Debug, Clone)]
pub struct PresetDecl {
    /// Its name (`--preset NAME`).
    pub name: String,
    /// Where the name is written.
    pub span: Span,
    /// Its `description`, if any.
    pub description: Option<String>,
    /// Overrides by node id, in file order: (node id, where written, the
    /// table of param values).
    pub nodes: Vec<(String, Span, Val)>,
}

impl PresetDecl {
    /// Each overridden param as `node.ID.key.path = value`, in file order.
    pub fn lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (id, _, table) in &self.nodes {
            flat(&format!("node.{id}"), table, &mut out);
        }
        out
    }
}

/// What `plan` prints of the presets: none when the file has none;
/// otherwise each preset (the applied one marked, with its overrides).
pub fn describe(decl: &PipelineDecl) -> Vec<String> {
    if decl.presets.is_empty() {
        return Vec::new();
    }
    let mut out = vec![match &decl.preset {
        Some(p) => format!("preset {p} applied"),
        None => "no preset applied (the file's own values); --preset NAME picks one".to_string(),
    }];
    for p in &decl.presets {
        let mark = if decl.preset.as_deref() == Some(p.name.as_str()) {
            "*"
        } else {
            " "
        };
        out.push(format!(
            "{mark} preset {}{}",
            p.name,
            p.description
                .as_deref()
                .map(|d| format!(": {d}"))
                .unwrap_or_default()
        ));
        if mark == "*" {
            out.extend(p.lines().into_iter().map(|l| format!("      {l}")));
        }
    }
    out
}

/// The presets as JSON for `plan --json`: `{"applied": name|null, "declared": [...]}`.
pub fn json(decl: &PipelineDecl) -> serde_json::Value {
    serde_json::json!({
        "applied": decl.preset,
        "declared": decl.presets.iter().map(|p| serde_json::json!({
            "name": p.name,
            "description": p.description,
            "overrides": p.lines(),
        })).collect::<Vec<_>>(),
    })
}

fn flat(prefix: &str, v: &Val, out: &mut Vec<String>) {
    match &v.kind {
        Kind::Table(entries) => {
            for e in entries {
                flat(&format!("{prefix}.{}", e.key), &e.value, out);
            }
        }
        _ => out.push(format!("{prefix} = {}", v.to_json())),
    }
}

/// Parse the `preset` top-level table.
pub fn parse_presets(source: &Source, e: &Entry) -> Result<Vec<PresetDecl>, Diagnostic> {
    let table = e.value.as_table().ok_or_else(|| {
        source.diag(
            e.value.span.clone(),
            Some("preset"),
            "`preset` must be a table of `[preset.NAME]` tables",
        )
    })?;
    let mut out = Vec::new();
    for p in table {
        let key = format!("preset.{}", p.key);
        let Kind::Table(entries) = &p.value.kind else {
            return Err(source.diag(
                p.value.span.clone(),
                Some(&key),
                format!("`{key}` must be a table with `description` and `[{key}.node.ID]` tables"),
            ));
        };
        let mut description = None;
        let mut nodes = Vec::new();
        for entry in entries {
            match entry.key.as_str() {
                "description" => match entry.value.as_str() {
                    Some(s) => description = Some(s.to_string()),
                    None => {
                        return Err(source.diag(
                            entry.value.span.clone(),
                            Some(&format!("{key}.description")),
                            "`description` must be a string",
                        ))
                    }
                },
                "node" => {
                    let Some(list) = entry.value.as_table() else {
                        return Err(source.diag(
                            entry.value.span.clone(),
                            Some(&format!("{key}.node")),
                            format!(
                                "`{key}.node` must hold `[{key}.node.ID]` tables of param values"
                            ),
                        ));
                    };
                    for n in list {
                        let nkey = format!("{key}.node.{}", n.key);
                        if n.value.as_table().is_none() {
                            return Err(source.diag(
                                n.value.span.clone(),
                                Some(&nkey),
                                format!("`{nkey}` must be a table of the node's param values"),
                            ));
                        }
                        nodes.push((n.key.clone(), n.key_span.clone(), n.value.clone()));
                    }
                }
                other => {
                    return Err(source
                        .diag(
                            entry.key_span.clone(),
                            Some(&format!("{key}.{other}")),
                            format!("unknown key `{other}` in `{key}`"),
                        )
                        .with_help(format!(
                        "a preset holds `description` and `[{key}.node.ID]` tables of param values"
                    )))
                }
            }
        }
        out.push(PresetDecl {
            name: p.key.clone(),
            span: p.key_span.clone(),
            description,
            nodes,
        });
    }
    Ok(out)
}

/// Check every preset against the nodes (each overridden node exists, and no
/// preset sets `stage` or `inputs`), so a bad preset is found whichever is
/// picked.
pub fn check_presets(decl: &PipelineDecl) -> Result<(), Diagnostic> {
    for p in &decl.presets {
        for (id, span, table) in &p.nodes {
            let key = format!("preset.{}.node.{id}", p.name);
            if !decl.nodes.iter().any(|n| n.id == *id) {
                let known: Vec<&str> = decl.nodes.iter().map(|n| n.id.as_str()).collect();
                return Err(decl
                    .source
                    .diag(
                        span.clone(),
                        Some(&key),
                        format!(
                            "preset `{}` overrides node `{id}`, which the pipeline does not have",
                            p.name
                        ),
                    )
                    .with_help(format!("nodes: {}", known.join(", "))));
            }
            for e in table.as_table().unwrap_or_default() {
                if e.key == "stage" || e.key == "inputs" {
                    return Err(decl.source.diag(
                        e.key_span.clone(),
                        Some(&format!("{key}.{}", e.key)),
                        format!("a preset changes params only, not `{}`: the pipeline's graph is the same under every preset", e.key),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Apply the preset `name` to the nodes' params and record it in the
/// declaration. An unknown name, or any name for a file without presets,
/// is an error listing what there is.
pub fn apply(decl: &mut PipelineDecl, name: &str) -> Result<(), String> {
    let Some(p) = decl.presets.iter().find(|p| p.name == name).cloned() else {
        let file = decl.source.path.display();
        return Err(if decl.presets.is_empty() {
            format!("--preset {name}: {file} declares no presets (`[preset.NAME]` tables)")
        } else {
            let names: Vec<&str> = decl.presets.iter().map(|p| p.name.as_str()).collect();
            format!(
                "--preset {name}: {file} has no preset of that name; its presets: {}",
                names.join(", ")
            )
        });
    };
    for (id, _, table) in &p.nodes {
        if let Some(node) = decl.nodes.iter_mut().find(|n| n.id == *id) {
            merge(&mut node.params, table);
        }
    }
    decl.preset = Some(name.to_string());
    Ok(())
}

/// Merge `over` into `base`: tables key by key (recursively), anything else
/// replaced, keeping the override's span so errors point at the preset.
fn merge(base: &mut Val, over: &Val) {
    match (&mut base.kind, &over.kind) {
        (Kind::Table(b), Kind::Table(o)) => {
            for e in o {
                match b.iter_mut().find(|x| x.key == e.key) {
                    Some(x) => merge(&mut x.value, &e.value),
                    None => b.push(e.clone()),
                }
            }
        }
        _ => *base = over.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::model::parse;
    use std::path::PathBuf;

    fn decl(text: &str) -> Result<PipelineDecl, Diagnostic> {
        parse(&Source {
            path: PathBuf::from("p.toml"),
            text: text.into(),
        })
    }

    const FILE: &str = r#"
name = "p"
[node.a]
stage = "dem.pack"
radius_scale = 2.0
ucs = { strain_rate_per_s = 2.0, mass_scaling_gain = 1.0 }
[node.b]
stage = "dem.ucs"
inputs = { specimen = "a" }
[preset.fine]
description = "finer"
node.a.radius_scale = 0.7
node.a.ucs = { strain_rate_per_s = 5.0 }
"#;

    #[test]
    fn a_preset_replaces_values_and_merges_tables() {
        let mut d = decl(FILE).unwrap();
        apply(&mut d, "fine").unwrap();
        let p = d.nodes[0].params.to_json();
        assert_eq!(p["radius_scale"], 0.7);
        assert_eq!(p["ucs"]["strain_rate_per_s"], 5.0);
        assert_eq!(
            p["ucs"]["mass_scaling_gain"], 1.0,
            "the table's other keys stay"
        );
        assert_eq!(d.nodes[1].params.to_json(), serde_json::json!({}));
        assert_eq!(d.preset.as_deref(), Some("fine"));
        assert_eq!(
            d.presets[0].lines(),
            vec![
                "node.a.radius_scale = 0.7",
                "node.a.ucs.strain_rate_per_s = 5.0"
            ]
        );
    }

    #[test]
    fn an_unknown_preset_lists_the_file_s_presets() {
        let mut d = decl(FILE).unwrap();
        let e = apply(&mut d, "full").unwrap_err();
        assert!(e.contains("its presets: fine"), "{e}");
        let mut none = decl("name = \"p\"\n[node.a]\nstage = \"dem.pack\"\n").unwrap();
        assert!(apply(&mut none, "fine")
            .unwrap_err()
            .contains("declares no presets"));
    }

    #[test]
    fn a_preset_of_a_missing_node_or_of_the_graph_is_refused_at_its_line() {
        let bad = FILE.replace("node.a.radius_scale", "node.z.radius_scale");
        let e = decl(&bad).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("preset.fine.node.z"));
        assert!(e.message.contains("does not have"), "{}", e.message);
        let bad = FILE.replace("node.a.radius_scale = 0.7", "node.b.stage = \"dem.pack\"");
        let e = decl(&bad).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("preset.fine.node.b.stage"));
        let bad = FILE.replace("description = \"finer\"", "speed = 1");
        assert_eq!(
            decl(&bad).unwrap_err().key.as_deref(),
            Some("preset.fine.speed")
        );
    }
}
