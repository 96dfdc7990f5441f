//! Checking a declared pipeline against the stage registry and expanding
//! its matrix into the sealed [`Plan`] that the runner executes.
//!
//! Order of checks: structure (in [`super::model`]), missing nodes and
//! cycles (in [`super::graph`]), then stage kinds, input names and artifact
//! types, axes, and last each expanded node's params and files.

use std::collections::BTreeMap;
use std::sync::Arc;

use super::diag::Diagnostic;
use super::graph;
use super::model::{NodeDecl, PipelineDecl};
use super::subst;
use super::tree::{Span, Val};
use crate::adapters::Registry;
use crate::stage::{Checked, LoadedFile, Stage};

/// Where a node's files come from: the disk beside the pipeline, or a run
/// log's attachments (replay).
pub trait FileSource: Sync {
    /// The bytes of a file named in the pipeline (as written).
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String>;
}

/// Files on disk, relative to a folder.
pub struct DiskFiles(pub std::path::PathBuf);

impl FileSource for DiskFiles {
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String> {
        let full = self.0.join(path);
        std::fs::read(&full)
            .map(Into::into)
            .map_err(|e| format!("cannot read {}: {e}", full.display()))
    }
}

/// How an expanded node gets one input.
#[derive(Debug, Clone)]
pub enum Wire {
    /// From one instance.
    One(usize),
    /// A fan-in: (label, instance) in matrix order.
    Many(Vec<(String, usize)>),
}

/// One expanded node: a declared node at one combination of its axes.
#[derive(Clone)]
pub struct Instance {
    /// Expanded id, e.g. `curves[test=synthA]`.
    pub id: String,
    /// The declared node id.
    pub node: String,
    /// The stage kind.
    pub stage: Arc<dyn Stage>,
    /// The axis values this instance took, in matrix order.
    pub axes: Vec<(String, serde_json::Value)>,
    /// Checked params.
    pub checked: Checked,
    /// Inputs by name.
    pub inputs: Vec<(String, Wire)>,
    /// Files read, with bytes.
    pub files: Vec<LoadedFile>,
    /// Span of the node's table header.
    pub span: Span,
}

/// A checked, expanded pipeline: only this can run.
pub struct Plan {
    /// The declaration it came from.
    pub decl: PipelineDecl,
    /// Instances in a topological order.
    pub instances: Vec<Instance>,
}

impl Plan {
    /// The resolved matrix as JSON.
    pub fn matrix_json(&self) -> serde_json::Value {
        serde_json::Value::Object(
            self.decl
                .matrix
                .iter()
                .map(|a| {
                    (
                        a.name.clone(),
                        serde_json::Value::Array(a.values.iter().map(Val::to_json).collect()),
                    )
                })
                .collect(),
        )
    }
}

/// Check and expand.
pub fn check(
    decl: PipelineDecl,
    registry: &Registry,
    files: &dyn FileSource,
) -> Result<Plan, Diagnostic> {
    let src = decl.source.clone();
    let order = graph::order(&decl)?;
    let stages: Vec<Arc<dyn Stage>> = decl
        .nodes
        .iter()
        .map(|n| {
            registry.get(&n.stage).ok_or_else(|| {
                src.diag(
                    n.stage_span.clone(),
                    Some(&format!("node.{}.stage", n.id)),
                    format!("unknown stage kind `{}`", n.stage),
                )
                .with_help(format!("known kinds: {}", registry.kinds().join(", ")))
            })
        })
        .collect::<Result<_, _>>()?;
    let index_of = |id: &str| {
        decl.nodes
            .iter()
            .position(|n| n.id == id)
            .expect("checked by graph::order")
    };
    for (i, n) in decl.nodes.iter().enumerate() {
        check_inputs(&decl, n, &stages[i], &|id| stages[index_of(id)].clone())?;
    }
    // Axes each node varies over, in topological order.
    let axis_pos = |name: &str| decl.matrix.iter().position(|a| a.name == name);
    let mut axes: Vec<Vec<usize>> = vec![Vec::new(); decl.nodes.len()];
    for &i in &order {
        let n = &decl.nodes[i];
        let mut refs = Vec::new();
        subst::references(&n.params, &mut refs);
        let mut set = std::collections::BTreeSet::new();
        for (name, span) in refs {
            let a = axis_pos(&name)
                .ok_or_else(|| unknown_axis(&decl, &name, span, &format!("node.{}", n.id)))?;
            set.insert(a);
        }
        for inp in &n.inputs {
            let up = &axes[index_of(&inp.from)];
            match &inp.over {
                None => set.extend(up.iter().copied()),
                Some(over) => {
                    let mut removed = Vec::new();
                    for (name, span) in over {
                        let key = format!("node.{}.inputs.{}.over", n.id, inp.name);
                        let a = axis_pos(name)
                            .ok_or_else(|| unknown_axis(&decl, name, span.clone(), &key))?;
                        if !up.contains(&a) {
                            return Err(src.diag(span.clone(), Some(&key), format!("node `{}` does not vary over axis `{name}`, so there is nothing to collect across it", inp.from)));
                        }
                        removed.push(a);
                    }
                    set.extend(up.iter().copied().filter(|a| !removed.contains(a)));
                }
            }
        }
        axes[i] = set.into_iter().collect();
    }
    // Expand.
    let mut instances: Vec<Instance> = Vec::new();
    let mut by_node: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &i in &order {
        let n = &decl.nodes[i];
        for combo in combinations(&decl, &axes[i]) {
            let inst = expand_one(
                &decl,
                n,
                &stages[i],
                &combo,
                &instances,
                &by_node,
                &|id| index_of(id),
                files,
            )?;
            by_node.entry(i).or_default().push(instances.len());
            instances.push(inst);
        }
    }
    Ok(Plan { decl, instances })
}

fn unknown_axis(decl: &PipelineDecl, name: &str, span: Span, key: &str) -> Diagnostic {
    let known: Vec<&str> = decl.matrix.iter().map(|a| a.name.as_str()).collect();
    decl.source
        .diag(span, Some(key), format!("unknown matrix axis `{name}`"))
        .with_help(if known.is_empty() {
            "the pipeline has no [matrix] table".to_string()
        } else {
            format!("axes in [matrix]: {}", known.join(", "))
        })
}

fn check_inputs(
    decl: &PipelineDecl,
    n: &NodeDecl,
    stage: &Arc<dyn Stage>,
    upstream: &dyn Fn(&str) -> Arc<dyn Stage>,
) -> Result<(), Diagnostic> {
    let src = &decl.source;
    let specs = stage.inputs();
    for inp in &n.inputs {
        let key = format!("node.{}.inputs.{}", n.id, inp.name);
        let Some(spec) = specs.iter().find(|s| s.name == inp.name) else {
            let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
            return Err(src
                .diag(
                    inp.span.clone(),
                    Some(&key),
                    format!("stage `{}` has no input `{}`", stage.kind(), inp.name),
                )
                .with_help(if names.is_empty() {
                    "this stage takes no inputs".into()
                } else {
                    format!("its inputs: {}", names.join(", "))
                }));
        };
        if spec.many && inp.over.is_none() {
            return Err(src
                .diag(
                    inp.span.clone(),
                    Some(&key),
                    format!(
                        "input `{}` of `{}` collects across matrix axes",
                        inp.name,
                        stage.kind()
                    ),
                )
                .with_help(format!(
                    "write {} = {{ from = \"{}\", over = [\"axis\"] }}",
                    inp.name, inp.from
                )));
        }
        if !spec.many && inp.over.is_some() {
            return Err(src
                .diag(
                    inp.span.clone(),
                    Some(&key),
                    format!(
                        "input `{}` of `{}` takes one artifact, not a fan-in",
                        inp.name,
                        stage.kind()
                    ),
                )
                .with_help(format!("write {} = \"{}\"", inp.name, inp.from)));
        }
        let up = upstream(&inp.from);
        if !spec.types.contains(&up.output_type()) {
            return Err(src.diag(
                inp.from_span.clone(),
                Some(&key),
                format!(
                    "input `{}` of `{}` takes {}, but node `{}` ({}) gives {}",
                    inp.name,
                    stage.kind(),
                    spec.types.join(" or "),
                    inp.from,
                    up.kind(),
                    up.output_type()
                ),
            ));
        }
    }
    for spec in specs.iter().filter(|s| !s.optional) {
        if !n.inputs.iter().any(|i| i.name == spec.name) {
            return Err(src.diag(
                n.span.clone(),
                Some(&format!("node.{}.inputs", n.id)),
                format!(
                    "node `{}` ({}) needs input `{}`: {}",
                    n.id,
                    stage.kind(),
                    spec.name,
                    spec.doc
                ),
            ));
        }
    }
    Ok(())
}

/// All combinations of the given axes (indices into the matrix), last axis fastest.
fn combinations(decl: &PipelineDecl, axes: &[usize]) -> Vec<Vec<(usize, usize)>> {
    let mut out = vec![Vec::new()];
    for &a in axes {
        let mut next = Vec::new();
        for c in &out {
            for v in 0..decl.matrix[a].values.len() {
                let mut c2 = c.clone();
                c2.push((a, v));
                next.push(c2);
            }
        }
        out = next;
    }
    out
}

fn label(decl: &PipelineDecl, combo: &[(usize, usize)]) -> String {
    combo
        .iter()
        .map(|&(a, v)| {
            format!(
                "{}={}",
                decl.matrix[a].name,
                subst::display(&decl.matrix[a].values[v])
            )
        })
        .collect::<Vec<_>>()
        .join(",")
}

#[allow(clippy::too_many_arguments)]
fn expand_one(
    decl: &PipelineDecl,
    n: &NodeDecl,
    stage: &Arc<dyn Stage>,
    combo: &[(usize, usize)],
    instances: &[Instance],
    by_node: &BTreeMap<usize, Vec<usize>>,
    index_of: &dyn Fn(&str) -> usize,
    files: &dyn FileSource,
) -> Result<Instance, Diagnostic> {
    let src = &decl.source;
    let lab = label(decl, combo);
    let id = if combo.is_empty() {
        n.id.clone()
    } else {
        format!("{}[{lab}]", n.id)
    };
    let value_of = |name: &str| -> Option<Val> {
        combo
            .iter()
            .find(|(a, _)| decl.matrix[*a].name == name)
            .map(|&(a, v)| decl.matrix[a].values[v].clone())
    };
    let params = subst::substitute(&n.params, &value_of);
    let checked = stage.check(&params.to_json()).map_err(|issue| {
        let (span, found) = params.span_of_path(&issue.path);
        let key = if issue.path.is_empty() {
            format!("node.{}", n.id)
        } else {
            format!("node.{}.{}", n.id, issue.path.join("."))
        };
        let at = if combo.is_empty() {
            String::new()
        } else {
            format!(" (case {lab})")
        };
        let mut d = src.diag(
            span,
            Some(&key),
            format!("node `{}` ({}){at}: {}", n.id, stage.kind(), issue.message),
        );
        if !found && !issue.path.is_empty() {
            d.help = Some(format!(
                "`{}` takes its default here; set it in [node.{}]",
                issue.path.join("."),
                n.id
            ));
        }
        d
    })?;
    let mut loaded = Vec::new();
    for f in &checked.files {
        let bytes = files.read(&f.path).map_err(|e| {
            let (span, _) = params.span_of_path(&[f.key.to_string()]);
            src.diag(
                span,
                Some(&format!("node.{}.{}", n.id, f.key)),
                format!("node `{}`: {e}", n.id),
            )
            .with_help("paths are relative to the pipeline file")
        })?;
        loaded.push(LoadedFile {
            path: f.path.clone(),
            bytes,
        });
    }
    let mut inputs = Vec::new();
    for inp in &n.inputs {
        let up = index_of(&inp.from);
        let cands = &by_node[&up];
        let matches = |inst: &Instance, skip: &[&str]| {
            inst.axes
                .iter()
                .filter(|(name, _)| !skip.contains(&name.as_str()))
                .all(|(name, v)| value_of(name).map(|x| &x.to_json() == v).unwrap_or(false))
        };
        let wire = match &inp.over {
            None => Wire::One(
                *cands
                    .iter()
                    .find(|&&k| matches(&instances[k], &[]))
                    .expect("axes of inputs are a subset of the node's"),
            ),
            Some(over) => {
                let skip: Vec<&str> = over.iter().map(|(s, _)| s.as_str()).collect();
                Wire::Many(
                    cands
                        .iter()
                        .filter(|&&k| matches(&instances[k], &skip))
                        .map(|&k| {
                            let inst = &instances[k];
                            let l = inst
                                .axes
                                .iter()
                                .filter(|(name, _)| skip.contains(&name.as_str()))
                                .map(|(name, v)| format!("{name}={}", json_display(v)))
                                .collect::<Vec<_>>()
                                .join(",");
                            (l, k)
                        })
                        .collect(),
                )
            }
        };
        inputs.push((inp.name.clone(), wire));
    }
    let axes = combo
        .iter()
        .map(|&(a, v)| {
            (
                decl.matrix[a].name.clone(),
                decl.matrix[a].values[v].to_json(),
            )
        })
        .collect();
    Ok(Instance {
        id,
        node: n.id.clone(),
        stage: stage.clone(),
        axes,
        checked,
        inputs,
        files: loaded,
        span: n.span.clone(),
    })
}

/// Text of an axis value held as JSON.
pub fn json_display(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
