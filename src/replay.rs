//! `frostrock replay RUN.mcap`: recompute every node from the log alone
//! (its pipeline text and the input files attached to it), with an empty
//! cache, and check each output hash against the one logged. The log is
//! verified as it is read (`log::read_run`): a replay passes only if every
//! node the run planned has a record, recomputes to its hash, and no part
//! of the log is damaged.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::adapters::Registry;
use crate::cache::Cache;
use crate::error::AppError;
use crate::exec::{self, ExecOptions};
use crate::log;
use crate::observe::LogObserver;
use crate::pipeline::files::read_regular;
use crate::pipeline::{FileSource, Limits, Source};
use crate::run::plan_from_source;

/// Files served from a log's attachments; a file the log holds no copy of
/// (a run with `--no-attach` or `attach = false`) is read from disk beside
/// the pipeline file the run named, if it is there.
struct LogFiles<'a> {
    log: &'a Path,
    /// The folder of the pipeline file as the run named it.
    disk: PathBuf,
    /// Files read from disk, said in the report.
    from_disk: Mutex<Vec<String>>,
}

impl FileSource for LogFiles<'_> {
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String> {
        match log::attachment(self.log, path) {
            Ok(Some(b)) => Ok(b.into()),
            Ok(None) => {
                let full = self.disk.join(path);
                let why = "the log holds no copy of it (the run kept data files out of its log: --no-attach or `attach = false`)";
                match read_regular(&full, Limits::default().max_file_bytes) {
                    Ok(b) => {
                        self.from_disk
                            .lock()
                            .unwrap_or_else(|e| e.into_inner())
                            .push(format!("{path}: {why}; read from {}", full.display()));
                        Ok(b.into())
                    }
                    Err(e) => Err(format!(
                        "replay needs the data file `{path}`: {why}, and it cannot be read from disk ({e})"
                    )),
                }
            }
            Err(e) => Err(format!("cannot read attachment `{path}`: {e}")),
        }
    }
}

/// One node compared.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayedNode {
    /// Expanded id.
    pub id: String,
    /// Hash in the log (None: the node failed, or has no record).
    pub logged: Option<String>,
    /// Hash recomputed now.
    pub replayed: Option<String>,
    /// The log holds a record of this node.
    pub recorded: bool,
    /// Whether it was recorded and the hashes agree.
    pub matches: bool,
}

/// The outcome of a replay.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayReport {
    /// The nodes the run planned, in plan order.
    pub nodes: Vec<ReplayedNode>,
    /// The first recorded node whose hash differs, if any.
    pub first_mismatch: Option<String>,
    /// Whether the log was complete (not cut short).
    pub log_complete: bool,
    /// Planned nodes without a record in the log (cut off, or lost with a
    /// damaged chunk): recomputed, but with nothing to compare against.
    pub unrecorded: Vec<String>,
    /// The log's damaged parts.
    pub damage: Vec<log::Damage>,
    /// Data files the log holds no copy of, read from disk instead.
    pub from_disk: Vec<String>,
}

impl ReplayReport {
    /// Ok only if every node the run planned was recorded, recomputed and
    /// matched, and no part of the log is damaged. A damaged or cut log is
    /// bad input (exit 2); a difference on an intact log a failure (exit 1).
    pub fn verdict(&self) -> Result<String, AppError> {
        let matched = self.nodes.iter().filter(|n| n.matches).count();
        let total = self.nodes.len();
        if !self.damage.is_empty() || !self.unrecorded.is_empty() {
            let mut msg = format!(
                "replay: the log does not hold the whole run: {matched} of {total} planned nodes recorded and matched"
            );
            if !self.unrecorded.is_empty() {
                msg += &format!(
                    "; {} have no record in the log ({})",
                    self.unrecorded.len(),
                    self.unrecorded.join(", ")
                );
            }
            if let Some(id) = &self.first_mismatch {
                msg += &format!("; the replay differs from the log first at node {id}");
            }
            for d in &self.damage {
                msg += &format!("\n  damaged: {d}");
            }
            return Err(AppError::BadInput(msg));
        }
        if let Some(id) = &self.first_mismatch {
            return Err(AppError::Failed(format!(
                "replay differs from the log first at node {id} ({matched} of {total} nodes match)"
            )));
        }
        let mut ok = format!("replay: all {total} nodes match the log");
        for f in &self.from_disk {
            ok += &format!("\n  note: {f}");
        }
        if !self.log_complete {
            ok += " (the log has no footer: `frostrock recover` writes a whole copy)";
        }
        Ok(ok)
    }
}

/// Replay a log.
pub fn replay(path: &Path, registry: &Registry, jobs: usize) -> Result<ReplayReport, AppError> {
    let bad = |e: &dyn std::fmt::Display| AppError::BadInput(format!("{}: {e}", path.display()));
    let run = log::read_run(path).map_err(|e| bad(&e))?;
    let damaged = || {
        run.damage
            .iter()
            .map(|d| format!("; damaged: {d}"))
            .collect::<String>()
    };
    // The pipeline text is in the run metadata and in an attachment.
    let (pipeline_path, text) = match &run.meta {
        Some(m) => (m.pipeline_path.clone(), m.pipeline_text.clone()),
        None => match log::attachment(path, log::PIPELINE_ATTACHMENT) {
            Ok(Some(b)) => (
                "pipeline.toml".to_string(),
                String::from_utf8_lossy(&b).into_owned(),
            ),
            Ok(None) | Err(_) => {
                return Err(bad(&format!(
                    "the log has neither its run metadata nor the pipeline file, so there is nothing to replay{}",
                    damaged()
                )))
            }
        },
    };
    let source = Source {
        path: pipeline_path.into(),
        text: text.into(),
    };
    let files = LogFiles {
        log: path,
        disk: source.dir(),
        from_disk: Mutex::new(Vec::new()),
    };
    let limits = Limits::default();
    let preset = run.meta.as_ref().and_then(|m| m.preset.clone());
    let plan = plan_from_source(source, registry, &files, &limits, preset.as_deref()).map_err(
        |e| match e {
            AppError::BadInput(m) => AppError::BadInput(format!("{m}{}", damaged())),
            e => e,
        },
    )?;
    // The nodes the run planned (all of the pipeline's when the log does
    // not say, or a cluster unit's).
    let planned: Vec<String> = match run.meta.as_ref().map(|m| &m.planned_nodes) {
        Some(p) if !p.is_empty() => p.clone(),
        _ => plan.instances.iter().map(|i| i.id.clone()).collect(),
    };
    let selection: BTreeSet<usize> = plan
        .instances
        .iter()
        .enumerate()
        .filter(|(_, inst)| planned.contains(&inst.id))
        .map(|(i, _)| i)
        .collect();
    let tmp = std::env::temp_dir().join(format!(
        "frostrock-replay-{}-{}",
        std::process::id(),
        crate::clock::now_unix_ms()
    ));
    let cache = Cache::new(&tmp);
    let obs = LogObserver::new(&plan, None);
    let results = exec::execute_only(
        &plan,
        &cache,
        &ExecOptions {
            force: vec![],
            use_cache: false,
            jobs,
        },
        Some(&selection),
        &obs,
    );
    let _ = obs.finish();
    let _ = std::fs::remove_dir_all(&tmp);
    let mut nodes = Vec::new();
    for id in &planned {
        let replayed = plan
            .instances
            .iter()
            .position(|inst| inst.id == *id)
            .and_then(|i| results[i].output.as_ref().map(|a| a.hash.clone()));
        let logged = run.node(id);
        nodes.push(ReplayedNode {
            id: id.clone(),
            logged: logged.and_then(|n| n.output_hash.clone()),
            recorded: logged.is_some(),
            matches: logged.is_some_and(|n| n.output_hash == replayed),
            replayed,
        });
    }
    let first_mismatch = nodes
        .iter()
        .find(|n| n.recorded && !n.matches)
        .map(|n| n.id.clone());
    let unrecorded = nodes
        .iter()
        .filter(|n| !n.recorded)
        .map(|n| n.id.clone())
        .collect();
    Ok(ReplayReport {
        nodes,
        first_mismatch,
        log_complete: run.complete,
        unrecorded,
        damage: run.damage.clone(),
        from_disk: files
            .from_disk
            .into_inner()
            .unwrap_or_else(|e| e.into_inner()),
    })
}
