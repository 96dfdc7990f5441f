//! Building a run's report: a summary of the nodes, the warnings, then the
//! sections each stage kind writes for its outputs. Every kind's report gets
//! the same view of the run ([`RunView`], a [`ReportCtx`]): each node's
//! params, its fan-in items with the nodes each needs, and each node's cache
//! key and compute seconds.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::artifact::Artifact;
use crate::exec::{self, NodeResult, Status};
use crate::pipeline::{Instance, Plan, Wire};
use crate::report::{self, Block, Report, Section, Table};
use crate::report_ctx::{FanInItem, NodeCost, ReportCtx};

/// The run as the stages' reports see it.
pub struct RunView<'a> {
    plan: &'a Plan,
    results: BTreeMap<usize, &'a NodeResult>,
}

impl<'a> RunView<'a> {
    /// The view of a plan and its results.
    pub fn new(plan: &'a Plan, results: &'a [NodeResult]) -> Self {
        RunView {
            plan,
            results: results.iter().map(|r| (r.index, r)).collect(),
        }
    }
    fn instance(&self, id: &str) -> Option<&'a Instance> {
        self.plan.instances.iter().find(|inst| inst.id == id)
    }
}

impl ReportCtx for RunView<'_> {
    fn params(&self, id: &str) -> Option<&serde_json::Value> {
        self.instance(id).map(|inst| &inst.checked.canonical)
    }
    fn fan_in(&self, id: &str) -> Option<Vec<FanInItem>> {
        let mut items = Vec::new();
        for (input, wire) in &self.instance(id)?.inputs {
            if let Wire::Many(list) = wire {
                for (label, j) in list {
                    items.push(FanInItem {
                        input: input.clone(),
                        label: label.clone(),
                        needs: exec::with_ancestors(self.plan, &BTreeSet::from([*j])),
                    });
                }
            }
        }
        Some(items)
    }
    fn cost(&self, index: usize) -> Option<NodeCost> {
        self.results.get(&index).map(|r| NodeCost {
            key: r.key.clone().unwrap_or_else(|| format!("node {index}")),
            compute_s: r.compute_s,
        })
    }
}

/// Write `report.md` (and its figures) into the run folder.
pub fn write(
    plan: &Plan,
    results: &[NodeResult],
    run_id: &str,
    warnings: &[String],
    dir: &Path,
) -> std::io::Result<PathBuf> {
    let view = RunView::new(plan, results);
    let mut sections = vec![summary(plan, results)];
    if !warnings.is_empty() {
        sections.push(Section {
            heading: "Warnings".into(),
            blocks: vec![Block::Text(
                warnings
                    .iter()
                    .map(|w| format!("- {w}"))
                    .collect::<Vec<_>>()
                    .join("\n"),
            )],
        });
    }
    // Stage kinds in order of first appearance in the plan.
    let mut kinds: Vec<&str> = Vec::new();
    for inst in &plan.instances {
        if !kinds.contains(&inst.stage.kind()) {
            kinds.push(inst.stage.kind());
        }
    }
    for kind in kinds {
        let outputs: Vec<(String, &Artifact)> = results
            .iter()
            .filter(|r| plan.instances[r.index].stage.kind() == kind)
            .filter_map(|r| {
                r.output
                    .as_ref()
                    .map(|a| (plan.instances[r.index].id.clone(), a))
            })
            .collect();
        if outputs.is_empty() {
            continue;
        }
        let stage = plan
            .instances
            .iter()
            .find(|i| i.stage.kind() == kind)
            .map(|i| i.stage.clone())
            .expect("kind from plan");
        sections.extend(stage.report(&outputs, &view));
    }
    let report = Report {
        title: format!("frostrock run {} of `{}`", run_id, plan.decl.name),
        intro: format!(
            "Pipeline file `{}`{}; {} expanded nodes; seed {}.",
            plan.decl.source.path.display(),
            plan.decl
                .preset
                .as_ref()
                .map(|p| format!(", preset `{p}`"))
                .unwrap_or_default(),
            plan.instances.len(),
            plan.decl.seed
        ),
        sections,
    };
    report::write_report(&report, dir)
}

fn summary(plan: &Plan, results: &[NodeResult]) -> Section {
    let rows = results
        .iter()
        .map(|r| {
            let inst = &plan.instances[r.index];
            let status = match &r.status {
                Status::Skipped(cause) => format!("skipped ({cause} failed)"),
                Status::Failed => format!(
                    "failed: {}",
                    r.error.as_ref().map(|e| e.to_string()).unwrap_or_default()
                ),
                s => s.word().to_string(),
            };
            vec![
                format!("`{}`", inst.id),
                inst.stage.kind().to_string(),
                status,
                format!("{:.3}", r.seconds),
                r.compute_s
                    .map(|c| format!("{c:.3}"))
                    .unwrap_or_else(|| "–".into()),
                r.output
                    .as_ref()
                    .map(|a| format!("`{}`", &a.hash[..16]))
                    .unwrap_or_default(),
            ]
        })
        .collect();
    Section {
        heading: "Nodes".into(),
        blocks: vec![Block::Table(Table {
            headers: [
                "node",
                "stage",
                "cache",
                "seconds",
                "compute (s)",
                "output hash",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        })],
    }
}
