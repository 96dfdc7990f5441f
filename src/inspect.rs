//! `frostrock inspect RUN.mcap`: what a log holds, as text or JSON; one
//! node's artifact; one recorded series as CSV. The text lists, after the
//! nodes, where each computed node's time went per solver phase (from its
//! record's `phase_times_s`, which DEM stages fill).

use std::path::Path;

use crate::error::AppError;
use crate::log;

fn bad(path: &Path, e: impl std::fmt::Display) -> AppError {
    AppError::BadInput(format!("{}: {e}", path.display()))
}

/// The whole log summary as JSON.
pub fn summary_json(path: &Path) -> Result<serde_json::Value, AppError> {
    let run = log::read_run(path).map_err(|e| bad(path, e))?;
    Ok(serde_json::json!({
        "complete": run.complete,
        "intact": run.damage.is_empty(),
        "run_id": run.meta.as_ref().map(|m| m.run_id.clone()),
        "pipeline": run.meta.as_ref().map(|m| serde_json::json!({"name": m.pipeline_name, "path": m.pipeline_path, "text": m.pipeline_text, "preset": m.preset, "tool_version": m.tool_version, "matrix": m.matrix})),
        "nodes": run.nodes.iter().map(|n| serde_json::json!({
            "id": n.id, "stage": n.stage, "stage_version": n.stage_version, "axes": n.axes, "cache": n.cache,
            "seconds": n.seconds, "output": n.output_hash, "inputs": n.inputs, "files": n.files, "error": n.error, "params": n.params,
            "phase_times_s": n.phase_times_s,
        })).collect::<Vec<_>>(),
        "channels": run.channels,
        "attachments": run.attachments,
        "damage": run.damage,
        "missing_nodes": missing_nodes(&run),
        "artifact_lost": artifact_lost(&run),
    }))
}

/// Planned nodes with no record in the log (cut off or lost with a damaged
/// chunk), in plan order.
pub fn missing_nodes(run: &log::RunLog) -> Vec<String> {
    let planned = run.meta.as_ref().map(|m| m.planned_nodes.as_slice());
    planned
        .unwrap_or_default()
        .iter()
        .filter(|id| run.node(id).is_none())
        .cloned()
        .collect()
}

/// Recorded nodes that succeeded but whose artifact message is not in the
/// log (lost with a damaged chunk).
pub fn artifact_lost(run: &log::RunLog) -> Vec<String> {
    run.nodes
        .iter()
        .filter(|n| n.error.is_none())
        .filter(|n| {
            run.channel(&log::artifact_topic(&n.id))
                .is_none_or(|c| c.messages == 0)
        })
        .map(|n| n.id.clone())
        .collect()
}

/// What the text summary says of the log's integrity: damage, a cut, the
/// planned nodes without a record; or that every check passed.
fn integrity_text(run: &log::RunLog) -> String {
    let mut s = String::new();
    if !run.damage.is_empty() {
        s += &format!(
            "the log is damaged: {} part(s) failed verification and were skipped, every other record was read:\n",
            run.damage.len()
        );
        for d in &run.damage {
            s += &format!("  - {d}\n");
        }
    }
    if !run.complete {
        s += "the log was cut short (no footer): shown up to the cut (`frostrock recover` writes a whole copy)\n";
    }
    let missing = missing_nodes(run);
    if !missing.is_empty() {
        let planned = run.meta.as_ref().map_or(0, |m| m.planned_nodes.len());
        s += &format!(
            "{} of {planned} planned nodes have no record in the log: {}\n",
            missing.len(),
            missing.join(", ")
        );
    }
    let lost = artifact_lost(run);
    if !lost.is_empty() {
        s += &format!(
            "nodes whose record survived but whose artifact was lost: {}\n",
            lost.join(", ")
        );
    }
    if s.is_empty() {
        s += "verified: every chunk, attachment, data-section and summary CRC, and the summary's counts\n";
    }
    s
}

/// The log summary as text.
pub fn summary_text(path: &Path) -> Result<String, AppError> {
    let run = log::read_run(path).map_err(|e| bad(path, e))?;
    let mut s = String::new();
    if let Some(m) = &run.meta {
        s += &format!(
            "run {} of pipeline `{}` ({}), frostrock {}\n",
            m.run_id, m.pipeline_name, m.pipeline_path, m.tool_version
        );
    }
    s += &integrity_text(&run);
    s += &format!("\n{} nodes:\n", run.nodes.len());
    for n in &run.nodes {
        let status = match &n.error {
            Some(e) => format!("FAILED: {e}"),
            None => format!("{:?}", n.cache).to_lowercase(),
        };
        s += &format!(
            "  {:<48} {:<16} {:<5} {:>9.3} s  {}\n",
            n.id,
            n.stage,
            status,
            n.seconds,
            n.output_hash.as_deref().map(|h| &h[..16]).unwrap_or("-")
        );
    }
    s += &phase_times_text(&run.nodes);
    s += &format!("\n{} channels:\n", run.channels.len());
    for c in &run.channels {
        s += &format!("  {:<64} {:>8} messages\n", c.topic, c.messages);
    }
    if !run.attachments.is_empty() {
        s += &format!("\nattachments: {}\n", run.attachments.join(", "));
    }
    Ok(s)
}

/// The phase-times section of the summary: one line per node and stage that
/// reported them, its total and its non-zero phases, largest first, each with
/// its share of the total (empty when no node reported any).
fn phase_times_text(nodes: &[log::NodeRecord]) -> String {
    let mut s = String::new();
    for n in nodes {
        for (stage, phases) in &n.phase_times_s {
            let total: f64 = phases.values().sum();
            let mut list: Vec<(&String, f64)> = phases
                .iter()
                .map(|(p, t)| (p, *t))
                .filter(|(_, t)| *t > 0.0)
                .collect();
            list.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(b.0)));
            let parts: Vec<String> = list
                .iter()
                .map(|(p, t)| format!("{p} {t:.3} s ({:.0} %)", 100.0 * t / total))
                .collect();
            s += &format!(
                "  {:<48} {:<16} {:>9.3} s  {}\n",
                n.id,
                stage,
                total,
                parts.join(", ")
            );
        }
    }
    if s.is_empty() {
        return s;
    }
    format!("\nwhere the time went (wall-clock s per solver phase; not deterministic, kept in the log only):\n{s}")
}

/// What `frostrock recover` says it did.
pub fn recover_text(input: &Path, output: &Path, r: &log::RecoverReport) -> String {
    let mut s = format!(
        "wrote {}: {} node records, {} messages on {} channels, {} attachments, {} metadata records\n",
        output.display(),
        r.nodes,
        r.messages,
        r.channels,
        r.attachments,
        r.metadata
    );
    let state = match (r.input_complete, r.input_truncated) {
        (true, _) => "finished",
        (false, true) => "cut short",
        (false, false) => "without footer",
    };
    s += &format!("{} was {state}", input.display());
    if r.damage.is_empty() {
        s += " and no part of it is damaged\n";
    } else {
        s += &format!(
            "; {} damaged part(s) were left out, every intact record copied:\n",
            r.damage.len()
        );
        for d in &r.damage {
            s += &format!("  - {d}\n");
        }
    }
    if r.messages_dropped > 0 {
        s += &format!(
            "{} messages left out: their channel record was lost\n",
            r.messages_dropped
        );
    }
    if r.channels_without_schema > 0 {
        s += &format!(
            "{} channels copied without their schema, which was lost\n",
            r.channels_without_schema
        );
    }
    s
}

/// One node's artifact as JSON.
pub fn node(path: &Path, id: &str) -> Result<serde_json::Value, AppError> {
    match log::node_artifact(path, id).map_err(|e| bad(path, e))? {
        Some(v) => Ok(v),
        None => {
            let run = log::read_run(path).map_err(|e| bad(path, e))?;
            let ids: Vec<String> = run.nodes.iter().map(|n| n.id.clone()).collect();
            Err(AppError::BadInput(format!(
                "{}: no artifact of node `{id}`; nodes in the log: {}",
                path.display(),
                ids.join(", ")
            )))
        }
    }
}

/// One series as CSV.
pub fn topic_csv(path: &Path, topic: &str) -> Result<String, AppError> {
    log::series_csv(path, topic).map_err(|e| bad(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(id: &str, phases: &[(&str, &str, f64)]) -> log::NodeRecord {
        let mut sums = log::PhaseSeconds::new();
        for (stage, phase, t) in phases {
            crate::observe::add_phase_times(&mut sums, stage, &[(phase, *t)]);
        }
        log::NodeRecord {
            id: id.into(),
            stage: "dem.ucs".into(),
            stage_version: "1".into(),
            axes: Default::default(),
            params: serde_json::json!({}),
            inputs: vec![],
            output_hash: None,
            cache: log::CacheStatus::Miss,
            seconds: 1.0,
            compute_s: None,
            error: None,
            files: vec![],
            phase_times_s: sums,
        }
    }

    #[test]
    fn phase_times_show_largest_first_with_shares_and_no_zero_phases() {
        let text = phase_times_text(&[
            record("pore", &[]),
            record(
                "ucs",
                &[
                    ("dem.ucs", "integrate", 1.0),
                    ("dem.ucs", "pairs", 3.0),
                    ("dem.ucs", "thermal", 0.0),
                ],
            ),
        ]);
        let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("  ")).collect();
        assert_eq!(lines.len(), 1, "{text}");
        let l = lines[0];
        assert!(l.trim_start().starts_with("ucs "), "{l}");
        assert!(l.contains("dem.ucs"), "{l}");
        assert!(
            l.ends_with("4.000 s  pairs 3.000 s (75 %), integrate 1.000 s (25 %)"),
            "{l}"
        );
        assert!(!l.contains("thermal"), "{l}");
        // No node with phase times: no section.
        assert_eq!(phase_times_text(&[record("pore", &[])]), "");
    }
}
