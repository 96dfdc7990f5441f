//! The run observer that records each finished node into the MCAP log and
//! shows progress on a terminal ([`RunProgress`]; nothing when stderr is
//! piped). While a node computes, its stage reports through a [`NodeSink`]:
//! its step counter and progress line go to its bar, scene messages into the log on `/scene/<node id>`,
//! output files under `<run dir>/vtk/<node>/` ([`node_folder_name`]), and
//! solver phase times, summed per stage and phase into the node's record
//! (`phase_times_s`; wall-clock, so never in an artifact or a cache key).

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Mutex;

use crate::exec::{NodeResult, RunObserver, Status};
use crate::log::{CacheStatus, FileRecord, InputRecord, NodeRecord, PhaseSeconds, RunLogWriter};
use crate::pipeline::{Instance, Plan, Wire};
use crate::progress::RunProgress;
use crate::stage::NodeSink;

/// Records nodes into a log and draws the run's progress.
pub struct LogObserver<'a> {
    plan: &'a Plan,
    writer: Mutex<Option<RunLogWriter>>,
    attached: Mutex<BTreeSet<String>>,
    hashes: Mutex<BTreeMap<usize, String>>,
    /// Phase times reported by running nodes, by node id, until each is logged.
    phases: Mutex<BTreeMap<String, PhaseSeconds>>,
    /// The bars, when progress is shown.
    progress: Option<RunProgress>,
    files_dir: Option<PathBuf>,
    /// Whether data files are attached to the log.
    attach: bool,
    /// Problems met while logging (reported after the run).
    pub problems: Mutex<Vec<String>>,
    /// The first write to the log that failed (a full disk): the log is cut there.
    pub log_failure: Mutex<Option<String>>,
}

impl<'a> LogObserver<'a> {
    /// Observe a plan; `writer` is None when no log is written (replay).
    /// No progress is shown until [`LogObserver::with_progress`].
    pub fn new(plan: &'a Plan, writer: Option<RunLogWriter>) -> Self {
        LogObserver {
            plan,
            writer: Mutex::new(writer),
            attached: Mutex::new(BTreeSet::new()),
            hashes: Mutex::new(BTreeMap::new()),
            phases: Mutex::new(BTreeMap::new()),
            progress: None,
            files_dir: None,
            attach: true,
            problems: Mutex::new(Vec::new()),
            log_failure: Mutex::new(None),
        }
    }

    /// Draw the run's progress on stderr: the `wanted` instances (the run's
    /// subset) on `workers` threads.
    pub fn with_progress(mut self, wanted: &BTreeSet<usize>, workers: usize) -> Self {
        self.progress = Some(RunProgress::new(self.plan, wanted, workers));
        self
    }

    /// Let nodes write output files, each under `dir/<node folder>`.
    pub fn with_files_dir(mut self, dir: PathBuf) -> Self {
        self.files_dir = Some(dir);
        self
    }

    /// Whether data files are copied into the log (`--no-attach` and
    /// `attach = false` turn it off).
    pub fn attaching(mut self, attach: bool) -> Self {
        self.attach = attach;
        self
    }

    fn log_failed(&self, e: &dyn std::fmt::Display) {
        self.log_failure
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get_or_insert_with(|| e.to_string());
    }

    fn problem(&self, p: String) {
        self.problems
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(p);
    }

    /// Close the log (summary and index written) and the progress bar.
    pub fn finish(self) -> Result<(), String> {
        if let Some(p) = self.progress {
            p.finish();
        }
        match self.writer.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(w) => w.finish().map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }

    fn record(&self, inst: &Instance, r: &NodeResult) -> NodeRecord {
        NodeRecord {
            id: inst.id.clone(),
            stage: inst.stage.kind().to_string(),
            stage_version: inst.stage.version().to_string(),
            axes: inst.axes.iter().cloned().collect(),
            params: inst.checked.canonical.clone(),
            inputs: Vec::new(),
            output_hash: r.output.as_ref().map(|a| a.hash.clone()),
            cache: if r.status == Status::Hit {
                CacheStatus::Hit
            } else {
                CacheStatus::Miss
            },
            seconds: r.seconds,
            compute_s: r.compute_s,
            error: r.error.as_ref().map(|e| e.to_string()),
            files: inst
                .files
                .iter()
                .map(|f| FileRecord {
                    path: f.path.clone(),
                    hash: f.hash.to_hex().to_string(),
                })
                .collect(),
            phase_times_s: self
                .phases
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .remove(&inst.id)
                .unwrap_or_default(),
        }
    }
}

/// Input records of an instance, given the hashes of finished nodes.
pub fn input_records(
    plan: &Plan,
    inst: &Instance,
    hash_of: &dyn Fn(usize) -> Option<String>,
) -> Vec<InputRecord> {
    let mut out = Vec::new();
    for (name, w) in &inst.inputs {
        let list: Vec<usize> = match w {
            Wire::One(j) => vec![*j],
            Wire::Many(l) => l.iter().map(|(_, j)| *j).collect(),
        };
        for j in list {
            out.push(InputRecord {
                name: name.clone(),
                node: plan.instances[j].id.clone(),
                hash: hash_of(j).unwrap_or_default(),
            });
        }
    }
    out
}

/// The folder name of a node's output files: its id with `[` as `.`, `,`
/// as `.`, `]` dropped and any other character outside `A-Z a-z 0-9 . _ = -`
/// as `_` (so `ucs[temperature_c=-20]` is `ucs.temperature_c=-20`).
pub fn node_folder_name(id: &str) -> String {
    id.chars()
        .filter(|c| *c != ']')
        .map(|c| match c {
            '[' | ',' => '.',
            c if c.is_ascii_alphanumeric() || "._=-".contains(c) => c,
            _ => '_',
        })
        .collect()
}

/// What one node's stage reports to while it computes.
struct Sink<'o, 'a> {
    obs: &'o LogObserver<'a>,
    node: String,
}

impl NodeSink for Sink<'_, '_> {
    fn shows_progress(&self) -> bool {
        self.obs.progress.is_some()
    }
    fn progress(&self, line: &str) {
        if let Some(p) = &self.obs.progress {
            p.line(&self.node, line);
        }
    }
    fn steps(&self, done: u64, total: Option<u64>) {
        if let Some(p) = &self.obs.progress {
            p.steps(&self.node, done, total);
        }
    }
    fn output_dir(&self) -> Option<PathBuf> {
        self.obs
            .files_dir
            .as_ref()
            .map(|d| d.join(node_folder_name(&self.node)))
    }
    fn scene(&self, json: &[u8]) {
        let mut guard = self.obs.writer.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(w) = guard.as_mut() {
            if let Err(e) = w.scene(&self.node, json) {
                drop(guard);
                self.obs.log_failed(&e);
                self.obs
                    .problem(format!("could not log a scene of node {}: {e}", self.node));
            }
        }
    }
    fn warning(&self, message: &str) {
        self.obs.problem(format!("node {}: {message}", self.node));
    }
    fn phase_times(&self, stage: &str, phases: &[(&str, f64)]) {
        let mut all = self.obs.phases.lock().unwrap_or_else(|e| e.into_inner());
        add_phase_times(all.entry(self.node.clone()).or_default(), stage, phases);
    }
}

/// Adds one report of a stage's phase times to a node's sums (per stage and
/// phase). A value that is not a duration (negative, NaN, infinite) is left
/// out, so the log only ever holds finite seconds >= 0.
pub fn add_phase_times(sums: &mut PhaseSeconds, stage: &str, phases: &[(&str, f64)]) {
    let of_stage = sums.entry(stage.to_string()).or_default();
    for (phase, s) in phases {
        if s.is_finite() && *s >= 0.0 {
            *of_stage.entry(phase.to_string()).or_insert(0.0) += s;
        }
    }
}

impl RunObserver for LogObserver<'_> {
    fn node_sink<'s>(&'s self, inst: &Instance) -> Box<dyn NodeSink + 's> {
        Box::new(Sink {
            obs: self,
            node: inst.id.clone(),
        })
    }

    fn node_started(&self, inst: &Instance) {
        if let Some(p) = &self.progress {
            p.started(&inst.id);
        }
    }

    fn node_finished(&self, inst: &Instance, r: &NodeResult) {
        if let Some(p) = &self.progress {
            let computed = (r.status == Status::Miss).then_some(r.compute_s).flatten();
            p.finished(&inst.id, computed);
        }
        if matches!(r.status, Status::Skipped(_)) {
            return;
        }
        let mut rec = self.record(inst, r);
        {
            let mut hashes = self.hashes.lock().unwrap_or_else(|e| e.into_inner());
            rec.inputs = input_records(self.plan, inst, &|j| hashes.get(&j).cloned());
            if let Some(a) = &r.output {
                hashes.insert(r.index, a.hash.clone());
            }
        }
        let series = match &r.output {
            Some(a) => inst.stage.series(a),
            None => Vec::new(),
        };
        let mut guard = self.writer.lock().unwrap_or_else(|e| e.into_inner());
        let Some(w) = guard.as_mut() else { return };
        let mut problems = Vec::new();
        // A file is attached only once a node has read it successfully: a
        // failed node's file (a failed import of a file it should not have
        // named) stays out of the log.
        if self.attach && r.output.is_some() {
            let mut attached = self.attached.lock().unwrap_or_else(|e| e.into_inner());
            for f in &inst.files {
                if attached.insert(f.path.clone()) {
                    if let Err(e) = w.attach_file(&f.path, &f.bytes) {
                        self.log_failed(&e);
                        problems.push(format!("could not attach {} to the log: {e}", f.path));
                    }
                }
            }
        }
        let schema = r.output.as_ref().map(|_| inst.stage.output_schema());
        if let Err(e) = w.node_finished(
            &rec,
            r.output.as_ref().map(|a| &a.bytes[..]),
            schema.as_ref(),
            &series,
        ) {
            self.log_failed(&e);
            problems.push(format!("could not log node {}: {e}", inst.id));
        }
        drop(guard);
        if !problems.is_empty() {
            self.problems
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .extend(problems);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_times_sum_per_stage_and_phase_and_drop_non_durations() {
        let mut sums = PhaseSeconds::new();
        // Two calibration trials and one other stage.
        add_phase_times(&mut sums, "dem.ucs", &[("pairs", 1.5), ("integrate", 0.25)]);
        add_phase_times(&mut sums, "dem.ucs", &[("pairs", 0.5), ("walls", f64::NAN)]);
        add_phase_times(&mut sums, "dem.pack", &[("pairs", 0.125), ("bonds", -1.0)]);
        assert_eq!(sums["dem.ucs"]["pairs"], 2.0);
        assert_eq!(sums["dem.ucs"]["integrate"], 0.25);
        assert!(!sums["dem.ucs"].contains_key("walls"));
        assert_eq!(sums["dem.pack"].len(), 1);
        assert_eq!(sums["dem.pack"]["pairs"], 0.125);
    }
}
