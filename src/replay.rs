//! `frostrock replay RUN.mcap`: recompute every node from the log alone
//! (its pipeline text and the input files attached to it), with an empty
//! cache, and check each output hash against the one logged.

use std::path::Path;
use std::sync::Arc;

use crate::adapters::Registry;
use crate::cache::Cache;
use crate::error::AppError;
use crate::exec::{self, ExecOptions};
use crate::log;
use crate::observe::LogObserver;
use crate::pipeline::{FileSource, Source};
use crate::run::plan_from_source;

/// Files served from a log's attachments.
struct LogFiles<'a>(&'a Path);

impl FileSource for LogFiles<'_> {
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String> {
        match log::attachment(self.0, path) {
            Ok(Some(b)) => Ok(b.into()),
            Ok(None) => Err(format!("the log holds no attachment `{path}`")),
            Err(e) => Err(format!("cannot read attachment `{path}`: {e}")),
        }
    }
}

/// One node compared.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayedNode {
    /// Expanded id.
    pub id: String,
    /// Hash in the log.
    pub logged: Option<String>,
    /// Hash recomputed now.
    pub replayed: Option<String>,
    /// Whether they agree.
    pub matches: bool,
}

/// The outcome of a replay.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayReport {
    /// Nodes in plan order.
    pub nodes: Vec<ReplayedNode>,
    /// The first node whose hash differs (or that is missing), if any.
    pub first_mismatch: Option<String>,
    /// Whether the log was complete (not cut short).
    pub log_complete: bool,
}

/// Replay a log.
pub fn replay(path: &Path, registry: &Registry, jobs: usize) -> Result<ReplayReport, AppError> {
    let run =
        log::read_run(path).map_err(|e| AppError::BadInput(format!("{}: {e}", path.display())))?;
    let meta = run.meta.as_ref().ok_or_else(|| {
        AppError::BadInput(format!(
            "{}: the log has no run metadata, so there is nothing to replay",
            path.display()
        ))
    })?;
    let source = Source {
        path: meta.pipeline_path.clone().into(),
        text: meta.pipeline_text.clone().into(),
    };
    let plan = plan_from_source(source, registry, &LogFiles(path))?;
    let tmp = std::env::temp_dir().join(format!(
        "frostrock-replay-{}-{}",
        std::process::id(),
        crate::clock::now_unix_ms()
    ));
    let cache = Cache::new(&tmp);
    let obs = LogObserver::new(&plan, None, false);
    let results = exec::execute(
        &plan,
        &cache,
        &ExecOptions {
            force: vec![],
            use_cache: false,
            jobs,
        },
        &obs,
    );
    let _ = obs.finish();
    let _ = std::fs::remove_dir_all(&tmp);
    let mut nodes = Vec::new();
    for r in &results {
        let id = plan.instances[r.index].id.clone();
        let logged = run.nodes.iter().find(|n| n.id == id);
        let Some(logged) = logged else {
            // A log cut short lacks the nodes after the cut: nothing to compare.
            if run.complete {
                nodes.push(ReplayedNode {
                    id,
                    logged: None,
                    replayed: r.output.as_ref().map(|a| a.hash.clone()),
                    matches: false,
                });
            }
            continue;
        };
        let replayed = r.output.as_ref().map(|a| a.hash.clone());
        nodes.push(ReplayedNode {
            id,
            matches: logged.output_hash == replayed,
            logged: logged.output_hash.clone(),
            replayed,
        });
    }
    let first_mismatch = nodes.iter().find(|n| !n.matches).map(|n| n.id.clone());
    Ok(ReplayReport {
        nodes,
        first_mismatch,
        log_complete: run.complete,
    })
}
