//! The `run` and `plan` commands: load and check a pipeline, execute it
//! against the cache, log every node into `run.mcap` and write the report.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::adapters::Registry;
use crate::cache::Cache;
use crate::clock;
use crate::error::AppError;
use crate::exec::{self, ExecOptions, NodeResult, Status};
use crate::log::{RunLogWriter, RunMeta};
use crate::observe::LogObserver;
use crate::pipeline::{self, DiskFiles, FileSource, Plan, Source};

/// Options of `frostrock run`.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Cache folder (default `.frostrock/cache` beside the pipeline file).
    pub cache: Option<PathBuf>,
    /// Output folder under which `runs/<name>/<run id>/` is made (default `.`).
    pub out: Option<PathBuf>,
    /// Worker threads (0: all cores).
    pub jobs: usize,
    /// Nodes to recompute.
    pub force: Vec<String>,
    /// Neither read nor write the cache.
    pub no_cache: bool,
    /// Draw progress on stderr.
    pub progress: bool,
}

/// What a finished run left behind.
pub struct RunSummary {
    /// The plan that ran.
    pub plan: Plan,
    /// Run id.
    pub run_id: String,
    /// Path of run.mcap.
    pub log: PathBuf,
    /// Path of report.md.
    pub report: PathBuf,
    /// One result per instance run (all, or a unit's), in plan order.
    pub results: Vec<NodeResult>,
    /// Warnings met (corrupt cache entries, negative E_a, logging problems).
    pub warnings: Vec<String>,
    /// What the run adjusted on its own and says on stderr (a `-j` capped,
    /// stale temp files swept from the cache); nothing about the results.
    pub notes: Vec<String>,
}

/// Read, parse and check a pipeline file.
pub fn load_plan(path: &Path, registry: &Registry) -> Result<Plan, AppError> {
    let source = Source::read(path).map_err(|e| {
        AppError::BadInput(format!("cannot read pipeline file {}: {e}", path.display()))
    })?;
    let files = DiskFiles(source.dir());
    plan_from_source(source, registry, &files)
}

/// Parse and check a pipeline text whose files come from `files`.
pub fn plan_from_source(
    source: Source,
    registry: &Registry,
    files: &dyn FileSource,
) -> Result<Plan, AppError> {
    let decl = pipeline::parse(&source)?;
    Ok(pipeline::check(decl, registry, files)?)
}

/// The cache folder a run uses.
pub fn cache_dir(pipeline: &Path, opt: Option<&Path>) -> PathBuf {
    match opt {
        Some(d) => d.to_path_buf(),
        None => Source {
            path: pipeline.to_path_buf(),
            text: "".into(),
        }
        .dir()
        .join(".frostrock")
        .join("cache"),
    }
}

/// Run a pipeline file.
pub fn run(path: &Path, registry: &Registry, opts: &RunOptions) -> Result<RunSummary, AppError> {
    let plan = load_plan(path, registry)?;
    run_plan(path, plan, None, opts)
}

/// Run a checked plan of the pipeline file `path`: all of it, or only the
/// instances of `selection` (a cluster task's unit and what it needs).
pub fn run_plan(
    path: &Path,
    plan: Plan,
    selection: Option<&BTreeSet<usize>>,
    opts: &RunOptions,
) -> Result<RunSummary, AppError> {
    for f in &opts.force {
        if !plan.instances.iter().any(|i| i.id == *f || i.node == *f) {
            return Err(AppError::BadInput(format!(
                "--force {f}: no node of that id in {}",
                path.display()
            )));
        }
    }
    let chosen = |i: usize| selection.is_none_or(|s| s.contains(&i));
    let started = clock::now_unix_ms();
    let run_id = clock::run_id(started);
    let run_dir = opts
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("."))
        .join("runs")
        .join(&plan.decl.name)
        .join(&run_id);
    let run_dir = std::path::absolute(&run_dir).unwrap_or(run_dir);
    std::fs::create_dir_all(&run_dir)
        .map_err(|e| AppError::Failed(format!("cannot create {}: {e}", run_dir.display())))?;
    let log = run_dir.join("run.mcap");
    let meta = RunMeta {
        run_id: run_id.clone(),
        pipeline_name: plan.decl.name.clone(),
        pipeline_path: path.display().to_string(),
        pipeline_text: plan.decl.source.text.to_string(),
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        matrix: plan.matrix_json(),
        planned_nodes: plan
            .instances
            .iter()
            .enumerate()
            .filter(|(i, _)| chosen(*i))
            .map(|(_, inst)| inst.id.clone())
            .collect(),
        started_unix_ms: started,
    };
    let writer = RunLogWriter::create(&log, &meta)
        .map_err(|e| AppError::Failed(format!("cannot write {}: {e}", log.display())))?;
    let cache = Cache::new(cache_dir(path, opts.cache.as_deref()));
    let mut notes = Vec::new();
    if !opts.no_cache {
        match cache.sweep_temp_files() {
            Ok(0) => {}
            Ok(n) => notes.push(format!(
                "removed {n} stale temporary file(s) from the cache {} (left by a writer that was killed mid-write)",
                cache.dir().display()
            )),
            Err(e) => notes.push(format!(
                "could not sweep stale temporary files from the cache {}: {e}",
                cache.dir().display()
            )),
        }
    }
    let wanted = match selection {
        Some(s) => exec::with_ancestors(&plan, s),
        None => (0..plan.instances.len()).collect(),
    };
    notes.extend(exec::thread_count(&plan, &wanted, opts.jobs).1);
    let exec_opts = ExecOptions {
        force: opts.force.clone(),
        use_cache: !opts.no_cache,
        jobs: opts.jobs,
    };
    // Output files of nodes (DEM VTK series) go to <run dir>/vtk/<node>/.
    let obs =
        LogObserver::new(&plan, Some(writer), opts.progress).with_files_dir(run_dir.join("vtk"));
    let results = exec::execute_only(&plan, &cache, &exec_opts, selection, &obs);
    let results: Vec<NodeResult> = results
        .into_iter()
        .filter(|r| r.status != Status::NotSelected)
        .collect();
    let mut warnings: Vec<String> = results
        .iter()
        .flat_map(|r| r.warnings.iter().cloned())
        .collect();
    warnings.extend(obs.problems.lock().map(|p| p.clone()).unwrap_or_default());
    if let Err(e) = obs.finish() {
        warnings.push(format!("the log could not be closed: {e}"));
    }
    let report = crate::report_build::write(&plan, &results, &run_id, &warnings, &run_dir)
        .map_err(|e| {
            AppError::Failed(format!(
                "cannot write the report in {}: {e}",
                run_dir.display()
            ))
        })?;
    Ok(RunSummary {
        plan,
        run_id,
        log,
        report,
        results,
        warnings,
        notes,
    })
}

/// The error a run ends with, if any node failed: the first failure in plan order.
pub fn run_error(summary: &RunSummary) -> Option<AppError> {
    let failed: Vec<&NodeResult> = summary
        .results
        .iter()
        .filter(|r| r.status == Status::Failed)
        .collect();
    let first = failed.first()?;
    let inst = &summary.plan.instances[first.index];
    let skipped = summary
        .results
        .iter()
        .filter(|r| matches!(r.status, Status::Skipped(_)))
        .count();
    let names: Vec<&str> = failed
        .iter()
        .map(|r| summary.plan.instances[r.index].id.as_str())
        .collect();
    let msg = format!(
        "node {} ({}) failed: {}\n{} node(s) failed ({}); {} dependent node(s) did not run; the log is {}",
        inst.id,
        inst.stage.kind(),
        first.error.as_ref().map(|e| e.to_string()).unwrap_or_default(),
        failed.len(),
        names.join(", "),
        skipped,
        summary.log.display()
    );
    Some(match &first.error {
        Some(e) if e.is_bad_input() => AppError::BadInput(msg),
        _ => AppError::Failed(msg),
    })
}

/// One planned node: whether it would hit the cache.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PlannedNode {
    /// Expanded id.
    pub id: String,
    /// Stage kind.
    pub stage: String,
    /// Axis values.
    pub axes: serde_json::Map<String, serde_json::Value>,
    /// Expanded ids of its inputs.
    pub inputs: Vec<String>,
    /// `hit`, `miss`, or `unknown` (an input would be recomputed first).
    pub cache: String,
    /// Cache key, when all inputs' outputs are known.
    pub key: Option<String>,
}

/// Plan without running: the expanded DAG and expected cache hits.
pub fn plan(
    path: &Path,
    registry: &Registry,
    cache_opt: Option<&Path>,
) -> Result<(Plan, Vec<PlannedNode>), AppError> {
    let plan = load_plan(path, registry)?;
    let cache = Cache::new(cache_dir(path, cache_opt));
    let mut hashes: Vec<Option<String>> = vec![None; plan.instances.len()];
    let mut out = Vec::new();
    for (i, inst) in plan.instances.iter().enumerate() {
        let key = exec::key_of(&plan, inst, &|j| hashes[j].clone());
        let meta = key.as_ref().and_then(|k| cache.meta(k));
        let status = match (&key, &meta) {
            (None, _) => "unknown",
            (Some(_), Some(_)) => "hit",
            (Some(_), None) => "miss",
        };
        hashes[i] = meta.map(|m| m.hash);
        out.push(PlannedNode {
            id: inst.id.clone(),
            stage: inst.stage.kind().to_string(),
            axes: inst.axes.iter().cloned().collect(),
            inputs: exec::deps(inst)
                .into_iter()
                .map(|j| plan.instances[j].id.clone())
                .collect(),
            cache: status.to_string(),
            key,
        });
    }
    Ok((plan, out))
}
