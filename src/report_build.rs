//! Building a run's report: a summary of the nodes, the warnings, then the
//! sections each stage kind writes for its outputs.

use std::path::{Path, PathBuf};

use crate::artifact::Artifact;
use crate::exec::{NodeResult, Status};
use crate::pipeline::Plan;
use crate::report::{self, Block, Report, Section, Table};

/// Write `report.md` (and its figures) into the run folder.
pub fn write(
    plan: &Plan,
    results: &[NodeResult],
    run_id: &str,
    warnings: &[String],
    dir: &Path,
) -> std::io::Result<PathBuf> {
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
        sections.extend(stage.report(&outputs));
    }
    let report = Report {
        title: format!("frostrock run {} of `{}`", run_id, plan.decl.name),
        intro: format!(
            "Pipeline file `{}`; {} expanded nodes; seed {}.",
            plan.decl.source.path.display(),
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
