//! `frostrock status RUN`: which units of a submission are done, pending,
//! running or failed, and how far the final job is.
//!
//! A unit is *done* when every one of its entries is in the cache (the
//! truth that a rerun goes by); otherwise Slurm's view decides (`squeue`,
//! and `sacct` where accounting is on): pending, running, or failed
//! (failed, cancelled, timed out, or ended without its entries). A task no
//! longer known to Slurm that is not done has failed. Without either tool
//! the state says that the queue could not be asked.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::index;
use super::manifest::Manifest;
use super::queue::{self, JobState, States};
use crate::adapters::Registry;
use crate::cache::Cache;
use crate::error::AppError;
use crate::run::load_plan_with;

/// One unit's state.
#[derive(Debug, Clone, Serialize)]
pub struct UnitStatus {
    /// Unit number.
    pub unit: usize,
    /// Its axis values.
    pub axes: serde_json::Map<String, serde_json::Value>,
    /// `done`, `pending`, `running`, `failed`, `not submitted`, or with no
    /// queue to ask, `started` / `waiting`.
    pub state: String,
    /// Its instances.
    pub nodes: usize,
    /// Of which in the cache.
    pub cached: usize,
    /// Its array task (`job_task`), if submitted.
    pub task: Option<String>,
    /// Task logs written for it (one per attempt).
    pub logs: usize,
}

/// A submission's state.
#[derive(Debug, Clone, Serialize)]
pub struct StatusReport {
    /// The submission folder.
    pub dir: PathBuf,
    /// The pipeline.
    pub pipeline: PathBuf,
    /// Units.
    pub units: Vec<UnitStatus>,
    /// The final job: `done`, `pending`, `running`, `failed`, `not submitted`, `unknown`.
    pub final_state: String,
    /// The final run's log, when done.
    pub final_log: Option<PathBuf>,
    /// Whether `squeue` or `sacct` answered.
    pub queue: bool,
}

impl StatusReport {
    /// Units in a state.
    pub fn count(&self, state: &str) -> usize {
        self.units.iter().filter(|u| u.state == state).count()
    }
}

fn word(s: JobState) -> &'static str {
    match s {
        JobState::Pending => "pending",
        JobState::Running => "running",
        JobState::Completed => "completed",
        JobState::Failed => "failed",
    }
}

/// The state of a submission (`path`: its folder or manifest).
pub fn status(path: &Path, registry: &Registry) -> Result<StatusReport, AppError> {
    let m = Manifest::read(path)?;
    let plan = load_plan_with(
        &m.pipeline,
        registry,
        &Default::default(),
        m.preset.as_deref(),
    )?;
    m.check_plan(&plan)?;
    let hashes = super::cached_hashes(&plan, &Cache::new(&m.cache));
    let is_cached = |id: &str| {
        plan.instances
            .iter()
            .position(|i| i.id == id)
            .is_some_and(|i| hashes[i].is_some())
    };
    let jobs = m.jobs();
    let submitted = jobs.final_job.is_some();
    let mut ids: Vec<String> = jobs.arrays.iter().map(|(id, _)| id.clone()).collect();
    ids.extend(jobs.final_job.clone());
    let states: Option<States> = if submitted { queue::query(&ids) } else { None };
    let mut units = Vec::new();
    for u in &m.units {
        let cached = u.instances.iter().filter(|id| is_cached(id)).count();
        let task = m
            .arrays
            .iter()
            .zip(&jobs.arrays)
            .find(|(c, _)| u.unit >= c.offset && c.tasks.contains(&(u.unit - c.offset)))
            .map(|(c, (job, _))| (job.clone(), u.unit - c.offset));
        let logs = index::unit_logs(&m, u.unit).len();
        let state = if cached == u.instances.len() {
            "done".to_string()
        } else if !submitted {
            "not submitted".to_string()
        } else {
            match (&states, &task) {
                (Some(s), Some((job, t))) => match s.get(&(job.clone(), Some(*t))) {
                    Some(JobState::Completed) | Some(JobState::Failed) | None => {
                        "failed".to_string()
                    }
                    Some(st) => word(*st).to_string(),
                },
                (Some(_), None) => "failed".to_string(),
                (None, _) => if logs > 0 { "started" } else { "waiting" }.to_string(),
            }
        };
        units.push(UnitStatus {
            unit: u.unit,
            axes: u.axes.clone(),
            state,
            nodes: u.instances.len(),
            cached,
            task: task.map(|(j, t)| format!("{j}_{t}")),
            logs,
        });
    }
    let idx = index::read(&m);
    let all_cached = hashes.iter().all(|h| h.is_some());
    let final_state = match (&idx, &jobs.final_job) {
        (Some(_), _) if all_cached => "done".to_string(),
        (_, None) => "not submitted".to_string(),
        (_, Some(job)) => match states.as_ref().map(|s| s.get(&(job.clone(), None))) {
            Some(Some(st)) => word(*st).to_string(),
            Some(None) => "failed".to_string(),
            None => "unknown".to_string(),
        },
    };
    Ok(StatusReport {
        dir: m.dir.clone(),
        pipeline: m.pipeline.clone(),
        final_log: idx.map(|i| i.log),
        units,
        final_state,
        queue: states.is_some(),
    })
}

/// The report as text.
pub fn text(r: &StatusReport) -> String {
    let mut s = format!(
        "submission {}\n  pipeline {}\n",
        r.dir.display(),
        r.pipeline.display()
    );
    let states = [
        "done",
        "pending",
        "running",
        "failed",
        "not submitted",
        "started",
        "waiting",
    ];
    let counts: Vec<String> = states
        .iter()
        .map(|w| (w, r.count(w)))
        .filter(|(_, n)| *n > 0)
        .map(|(w, n)| format!("{n} {w}"))
        .collect();
    s += &format!("  {} units: {}\n", r.units.len(), counts.join(", "));
    if !r.queue {
        s += "  (squeue/sacct did not answer: states from the cache and task logs only)\n";
    }
    for u in &r.units {
        let axes: Vec<String> = u
            .axes
            .iter()
            .map(|(k, v)| format!("{k}={}", crate::pipeline::check::json_display(v)))
            .collect();
        s += &format!(
            "  unit {:>4}  {:<14} {:>3}/{:<3} cached  {:<12} {}\n",
            u.unit,
            u.state,
            u.cached,
            u.nodes,
            u.task.as_deref().unwrap_or("-"),
            axes.join(",")
        );
    }
    s += &format!("  final job: {}", r.final_state);
    if let Some(l) = &r.final_log {
        s += &format!(" (log {})", l.display());
    }
    s.push('\n');
    s
}
