//! Building a run's report: a summary of the nodes, the warnings, then the
//! sections each stage kind writes for its outputs.
//!
//! `study.fidelity` sections also get each level's wall time, joined here
//! from the run's node results ([`study_times`]): a level needs its input
//! node and every node above it; the nodes every level needs are shared;
//! a level's wall time is the sum of the compute seconds (`compute_s`: this
//! run's on a miss, the cached entry's on a hit) of the nodes it needs
//! beyond the shared ones, each distinct cache entry counted once.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::artifact::Artifact;
use crate::exec::{self, NodeResult, Status};
use crate::pipeline::{Plan, Wire};
use crate::report::{self, Block, Report, Section, Table};
use crate::stages::study_compare::{self, FidelityStudy};
use crate::stages::study_report::{self, LevelTime, StudyTimes};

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
        if kind == study_compare::KIND {
            let studies: Vec<(String, Arc<FidelityStudy>)> = outputs
                .iter()
                .filter_map(|(id, a)| a.decode::<FidelityStudy>().ok().map(|s| (id.clone(), s)))
                .collect();
            let times = |id: &str, _: &FidelityStudy| {
                let i = plan.instances.iter().position(|inst| inst.id == id)?;
                Some(study_times(plan, results, i))
            };
            sections.extend(study_report::sections(&studies, &times));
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

/// The wall times of the levels of the study node `study` (an index into
/// `plan.instances`), from the run's results (see the module docs).
pub fn study_times(plan: &Plan, results: &[NodeResult], study: usize) -> StudyTimes {
    let by_index: BTreeMap<usize, &NodeResult> = results.iter().map(|r| (r.index, r)).collect();
    let mut needs = Vec::new();
    for (slot, wire) in &plan.instances[study].inputs {
        if let Wire::Many(list) = wire {
            for (label, j) in list {
                needs.push((
                    study_compare::level_label(slot, label),
                    exec::with_ancestors(plan, &BTreeSet::from([*j])),
                ));
            }
        }
    }
    exclusive_times(&needs, &|i| {
        by_index.get(&i).map(|r| {
            (
                r.key.clone().unwrap_or_else(|| format!("node {i}")),
                r.compute_s,
            )
        })
    })
}

/// The join itself: `needs` holds each level's label and the set of nodes
/// it needs; `node(i)` gives a node's cache key (to count an entry shared by
/// identical nodes once) and compute seconds, None for a node that did not
/// run (counted as untimed).
pub fn exclusive_times(
    needs: &[(String, BTreeSet<usize>)],
    node: &dyn Fn(usize) -> Option<(String, Option<f64>)>,
) -> StudyTimes {
    let shared: BTreeSet<usize> = match needs.split_first() {
        None => BTreeSet::new(),
        Some((first, rest)) => rest.iter().fold(first.1.clone(), |acc, (_, n)| {
            acc.intersection(n).copied().collect()
        }),
    };
    let sum = |set: &mut dyn Iterator<Item = usize>| {
        let mut seen = BTreeSet::new();
        let mut t = LevelTime::default();
        for i in set {
            match node(i) {
                Some((key, secs)) => {
                    if !seen.insert(key) {
                        continue;
                    }
                    t.nodes += 1;
                    match secs {
                        Some(s) => t.seconds += s,
                        None => t.untimed += 1,
                    }
                }
                None => {
                    t.nodes += 1;
                    t.untimed += 1;
                }
            }
        }
        t
    };
    StudyTimes {
        levels: needs
            .iter()
            .map(|(label, n)| (label.clone(), sum(&mut n.difference(&shared).copied())))
            .collect(),
        shared: sum(&mut shared.iter().copied()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two levels over a shared source 0: level a needs {0, 1, 2}, level b
    /// {0, 3, 4}; node 4 is an identical copy of 3 (same key), node 2 has no
    /// recorded time.
    #[test]
    fn level_time_is_the_sum_over_its_own_nodes() {
        let needs = vec![
            ("a".to_string(), BTreeSet::from([0, 1, 2])),
            ("b".to_string(), BTreeSet::from([0, 3, 4])),
        ];
        let t = exclusive_times(&needs, &|i| match i {
            0 => Some(("k0".into(), Some(10.0))),
            1 => Some(("k1".into(), Some(0.25))),
            2 => Some(("k2".into(), None)),
            3 | 4 => Some(("k3".into(), Some(2.0))),
            _ => None,
        });
        assert_eq!(
            t.shared,
            LevelTime {
                seconds: 10.0,
                nodes: 1,
                untimed: 0
            }
        );
        assert_eq!(
            t.levels["a"],
            LevelTime {
                seconds: 0.25,
                nodes: 2,
                untimed: 1
            }
        );
        assert_eq!(
            t.levels["b"],
            LevelTime {
                seconds: 2.0,
                nodes: 1,
                untimed: 0
            }
        );
    }

    #[test]
    fn one_level_shares_everything_and_a_missing_node_is_untimed() {
        let needs = vec![("only".to_string(), BTreeSet::from([0, 7]))];
        let t = exclusive_times(&needs, &|i| (i == 0).then(|| ("k".into(), Some(1.5))));
        assert_eq!(t.levels["only"], LevelTime::default());
        assert_eq!(
            t.shared,
            LevelTime {
                seconds: 1.5,
                nodes: 2,
                untimed: 1
            }
        );
        assert!(exclusive_times(&[], &|_| None).levels.is_empty());
    }
}
