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
use crate::pipeline::{self, DiskFiles, FileSource, Limits, Plan, Source};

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
    /// The matrix and data-file limits.
    pub limits: Limits,
    /// Keep data files out of the run log (`--no-attach`).
    pub no_attach: bool,
    /// The pipeline file's preset to apply (`--preset`).
    pub preset: Option<String>,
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
    /// Why the log is cut short, if a write to it failed (a full disk).
    pub log_cut: Option<String>,
    /// What the run adjusted on its own and says on stderr (a `-j` capped,
    /// stale temp files swept from the cache); nothing about the results.
    pub notes: Vec<String>,
}

/// Read, parse and check a pipeline file under the default limits, without a preset.
pub fn load_plan(path: &Path, registry: &Registry) -> Result<Plan, AppError> {
    load_plan_with(path, registry, &Limits::default(), None)
}

/// Read, parse and check a pipeline file under `limits`, with its preset
/// `preset` applied.
pub fn load_plan_with(
    path: &Path,
    registry: &Registry,
    limits: &Limits,
    preset: Option<&str>,
) -> Result<Plan, AppError> {
    let source = Source::read(path, limits.max_file_bytes).map_err(|e| {
        AppError::BadInput(format!("cannot read pipeline file {}: {e}", path.display()))
    })?;
    let files = DiskFiles {
        dir: source.dir(),
        max_bytes: limits.max_file_bytes,
    };
    plan_from_source(source, registry, &files, limits, preset)
}

/// Parse and check a pipeline text whose files come from `files`, with its
/// preset `preset` applied.
pub fn plan_from_source(
    source: Source,
    registry: &Registry,
    files: &dyn FileSource,
    limits: &Limits,
    preset: Option<&str>,
) -> Result<Plan, AppError> {
    let mut decl = pipeline::parse(&source)?;
    if let Some(name) = preset {
        pipeline::preset::apply(&mut decl, name).map_err(AppError::BadInput)?;
    }
    Ok(pipeline::check_with(decl, registry, files, limits)?)
}

/// Whether the run log keeps copies of the data files.
pub fn attaches(plan: &Plan, opts: &RunOptions) -> bool {
    plan.decl.attach && !opts.no_attach
}

/// A warning for each data path that leaves the pipeline's folder
/// (absolute, or `..` out of it): such a file may be private, and unless
/// the run is made with `--no-attach` (or `attach = false`) it is copied
/// into the log.
pub fn outside_paths(plan: &Plan, attach: bool) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let files = plan
        .tables
        .iter()
        .chain(plan.instances.iter().flat_map(|i| &i.files));
    files
        .filter(|f| pipeline::files::leaves_folder(&f.path) && seen.insert(f.path.clone()))
        .map(|f| {
            format!(
                "data file {} (named at {}) is outside the pipeline's folder{}",
                f.path,
                f.named_at,
                if attach {
                    "; a copy goes into the run log (--no-attach or `attach = false` keeps it out)"
                } else {
                    ""
                }
            )
        })
        .collect()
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
    let plan = load_plan_with(path, registry, &opts.limits, opts.preset.as_deref())?;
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
        preset: plan.decl.preset.clone(),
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
    let mut writer = RunLogWriter::create(&log, &meta)
        .map_err(|e| AppError::Failed(format!("cannot write {}: {e}", log.display())))?;
    let attach = attaches(&plan, opts);
    let mut early_warnings = outside_paths(&plan, attach);
    if attach {
        for t in &plan.tables {
            if let Err(e) = writer.attach_file(&t.path, &t.bytes) {
                early_warnings.push(format!("could not attach {} to the log: {e}", t.path));
            }
        }
    }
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
    let (workers, capped) = exec::thread_count(&plan, &wanted, opts.jobs);
    notes.extend(capped);
    let exec_opts = ExecOptions {
        force: opts.force.clone(),
        use_cache: !opts.no_cache,
        jobs: opts.jobs,
    };
    // Output files of nodes (DEM VTK series) go to <run dir>/vtk/<node>/.
    let mut obs = LogObserver::new(&plan, Some(writer))
        .with_files_dir(run_dir.join("vtk"))
        .attaching(attach);
    if opts.progress {
        obs = obs.with_progress(&wanted, workers);
    }
    let results = exec::execute_only(&plan, &cache, &exec_opts, selection, &obs);
    let results: Vec<NodeResult> = results
        .into_iter()
        .filter(|r| r.status != Status::NotSelected)
        .collect();
    let mut warnings = early_warnings;
    warnings.extend(results.iter().flat_map(|r| r.warnings.iter().cloned()));
    warnings.extend(obs.problems.lock().map(|p| p.clone()).unwrap_or_default());
    let mut failure = obs.log_failure.lock().ok().and_then(|f| f.clone());
    if let Err(e) = obs.finish() {
        warnings.push(format!("the log could not be closed: {e}"));
        failure.get_or_insert(e);
    }
    let log_cut = failure.map(|e| {
        format!(
            "the log {} is cut short by a failed write ({e}); `frostrock recover {}` writes a readable copy of what it holds",
            log.display(),
            log.display()
        )
    });
    let report = crate::report_build::write(&plan, &results, &run_id, &warnings, &run_dir)
        .map_err(|e| {
            AppError::Failed(format!(
                "cannot write the report in {}: {e}; {}",
                run_dir.display(),
                log_cut
                    .clone()
                    .unwrap_or_else(|| format!("the log {} is complete", log.display()))
            ))
        })?;
    Ok(RunSummary {
        plan,
        run_id,
        log,
        report,
        results,
        warnings,
        log_cut,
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
    let Some(first) = failed.first() else {
        return summary.log_cut.clone().map(AppError::Failed);
    };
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
    ) + &summary.log_cut.as_ref().map(|c| format!("\n{c}")).unwrap_or_default();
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
    limits: &Limits,
    preset: Option<&str>,
) -> Result<(Plan, Vec<PlannedNode>), AppError> {
    let plan = load_plan_with(path, registry, limits, preset)?;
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
