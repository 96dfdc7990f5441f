//! Executing a sealed plan: nodes whose inputs are ready run in parallel
//! (rayon), each first looked up in the cache by its content key; a
//! failure stops its descendants while independent nodes finish.
//!
//! Results do not depend on the thread count: every artifact is computed
//! from its inputs alone, and the result list is kept in plan order.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::AssertUnwindSafe;
use std::sync::Mutex;
use std::time::Instant;

use crate::artifact::Artifact;
use crate::cache::{node_key, Cache, KeyInput, Lookup};
use crate::pipeline::{Instance, Plan, Wire};
use crate::stage::{Ctx, InputValue, Inputs, NodeSink, StageError};

/// How a node ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Taken from the cache (or from an identical node of this run).
    Hit,
    /// Computed.
    Miss,
    /// Its stage failed.
    Failed,
    /// Not run because an input failed (the failed node's id).
    Skipped(String),
    /// Outside the subset asked for ([`execute_only`]): not run, not logged.
    NotSelected,
}

impl Status {
    /// `hit`, `miss`, `failed` or `skipped`.
    pub fn word(&self) -> &'static str {
        match self {
            Status::Hit => "hit",
            Status::Miss => "miss",
            Status::Failed => "failed",
            Status::Skipped(_) => "skipped",
            Status::NotSelected => "not-selected",
        }
    }
}

/// The result of one expanded node.
#[derive(Debug, Clone)]
pub struct NodeResult {
    /// Index into `plan.instances`.
    pub index: usize,
    /// Cache key (None when skipped).
    pub key: Option<String>,
    /// How it ended.
    pub status: Status,
    /// Wall time of this run's work on the node, s (a hit: the lookup).
    pub seconds: f64,
    /// Seconds the stage took to compute the output: measured now on a
    /// miss, the original compute time from the cache entry on a hit (None
    /// when the entry predates timing, or the node failed or was skipped).
    /// Not part of the cache key nor of the artifact.
    pub compute_s: Option<f64>,
    /// Its output.
    pub output: Option<Artifact>,
    /// Its error.
    pub error: Option<StageError>,
    /// Warnings (e.g. a corrupt cache entry recomputed).
    pub warnings: Vec<String>,
}

/// Execution switches.
#[derive(Debug, Clone, Default)]
pub struct ExecOptions {
    /// Node ids (declared or expanded) to recompute regardless of the cache.
    pub force: Vec<String>,
    /// Read and write the cache.
    pub use_cache: bool,
    /// Worker threads (0: rayon's default).
    pub jobs: usize,
}

/// Told about each node as it ends (called from worker threads).
pub trait RunObserver: Sync {
    /// A node is about to run.
    fn node_started(&self, _inst: &Instance) {}
    /// A node ended.
    fn node_finished(&self, _inst: &Instance, _result: &NodeResult) {}
    /// The sink a node's stage reports to while it computes (progress,
    /// output files, scene messages); the default shows and keeps nothing.
    fn node_sink<'s>(&'s self, _inst: &Instance) -> Box<dyn NodeSink + 's> {
        Box::new(())
    }
}

impl RunObserver for () {}

/// The cache key of an instance, given its inputs' output hashes (None
/// while one of them is unknown).
pub fn key_of(
    plan: &Plan,
    inst: &Instance,
    hash_of: &dyn Fn(usize) -> Option<String>,
) -> Option<String> {
    let mut inputs = Vec::with_capacity(inst.inputs.len());
    for (name, wire) in &inst.inputs {
        inputs.push(match wire {
            Wire::One(j) => KeyInput::One(name, hash_of(*j)?),
            Wire::Many(list) => KeyInput::Many(
                name,
                list.iter()
                    .map(|(label, j)| Some((label.as_str(), hash_of(*j)?)))
                    .collect::<Option<Vec<_>>>()?,
            ),
        });
    }
    let files: Vec<(&str, blake3::Hash)> = inst
        .files
        .iter()
        .map(|f| (f.path.as_str(), f.hash))
        .collect();
    Some(node_key(
        inst.stage.kind(),
        inst.stage.version(),
        &inst.checked.canonical,
        inst.stage.uses_seed().then_some(plan.decl.seed),
        inputs,
        &files,
    ))
}

/// A bad-input error of a node that read data files, located at the
/// pipeline's file:line:key of the files (the stage's message gives the
/// data file's own line and column).
fn locate(e: StageError, inst: &Instance) -> StageError {
    if !e.is_bad_input() || inst.files.is_empty() {
        return e;
    }
    let at: Vec<String> = inst
        .files
        .iter()
        .map(|f| format!("data file {} named at {}", f.path, f.named_at))
        .collect();
    e.named_at(at.join("; "))
}

/// Run a plan.
pub fn execute(
    plan: &Plan,
    cache: &Cache,
    opts: &ExecOptions,
    obs: &dyn RunObserver,
) -> Vec<NodeResult> {
    execute_only(plan, cache, opts, None, obs)
}

/// Run the instances in `only` (indices into `plan.instances`) and every
/// instance they need; with `None`, the whole plan. The others end as
/// [`Status::NotSelected`] without the observer hearing of them.
pub fn execute_only(
    plan: &Plan,
    cache: &Cache,
    opts: &ExecOptions,
    only: Option<&BTreeSet<usize>>,
    obs: &dyn RunObserver,
) -> Vec<NodeResult> {
    let n = plan.instances.len();
    let all: BTreeSet<usize> = (0..n).collect();
    let wanted = only.map_or(all, |o| with_ancestors(plan, o));
    let (threads, _) = thread_count(plan, &wanted, opts.jobs);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let mut results: Vec<Option<NodeResult>> = vec![None; n];
    if only.is_some() {
        for (i, slot) in results
            .iter_mut()
            .enumerate()
            .filter(|(i, _)| !wanted.contains(i))
        {
            *slot = Some(NodeResult {
                index: i,
                key: None,
                status: Status::NotSelected,
                seconds: 0.0,
                compute_s: None,
                output: None,
                error: None,
                warnings: vec![],
            });
        }
    }
    let mut dependents = vec![Vec::new(); n];
    let mut unfinished_inputs = vec![0usize; n];
    for (i, inst) in plan.instances.iter().enumerate() {
        let mut d = deps(inst);
        d.sort_unstable();
        d.dedup();
        unfinished_inputs[i] = d.len();
        for j in d {
            dependents[j].push(i);
        }
    }
    // The instances of each kind a stage runs after, for `Sched::waits`.
    let mut of_kind: BTreeMap<&'static str, Vec<usize>> = plan
        .instances
        .iter()
        .flat_map(|inst| {
            inst.stage
                .runs_after()
                .iter()
                .map(|(kind, _)| (*kind, Vec::new()))
        })
        .collect();
    for (i, inst) in plan.instances.iter().enumerate() {
        if let Some(list) = of_kind.get_mut(inst.stage.kind()) {
            list.push(i);
        }
    }
    let sched = Sched {
        results,
        unfinished_inputs,
        dependents,
        of_kind,
        held: Vec::new(),
        running: Vec::new(),
        followers: Vec::new(),
    };
    let first: Vec<usize> = (0..n)
        .filter(|&i| sched.results[i].is_none() && sched.unfinished_inputs[i] == 0)
        .collect();
    let shared = Shared {
        plan,
        cache,
        opts,
        obs,
        sched: Mutex::new(sched),
    };
    pool.scope_fifo(|s| {
        let jobs = shared
            .sched
            .lock()
            .expect("scheduler")
            .start(&shared, first);
        for job in jobs {
            shared.spawn(s, job);
        }
    });
    let results = shared.sched.into_inner().expect("scheduler").results;
    results
        .into_iter()
        .map(|r| r.expect("every node ends"))
        .collect()
}

/// What the scheduler shares with the node jobs it spawns.
struct Shared<'a> {
    plan: &'a Plan,
    cache: &'a Cache,
    opts: &'a ExecOptions,
    obs: &'a dyn RunObserver,
    sched: Mutex<Sched>,
}

/// A node to compute: its index, cache key and input artifacts by index.
type Job = (usize, String, BTreeMap<usize, Artifact>);

/// The run's progress: a node starts as soon as its inputs are done and a
/// worker is free (no waves), so a long node holds back only what reads it.
struct Sched {
    /// Each instance's result once it ended.
    results: Vec<Option<NodeResult>>,
    /// Per instance, how many of its distinct inputs have not ended.
    unfinished_inputs: Vec<usize>,
    /// Per instance, the instances reading it.
    dependents: Vec<Vec<usize>>,
    /// The instances of each kind some stage runs after.
    of_kind: BTreeMap<&'static str, Vec<usize>>,
    /// Ready instances held back by [`Sched::waits`].
    held: Vec<usize>,
    /// Running instances with their cache keys.
    running: Vec<(usize, String)>,
    /// (follower, leader): identical instances (same key) compute once.
    followers: Vec<(usize, usize)>,
}

impl<'a> Shared<'a> {
    /// Run a job on the pool; when it ends, record it and spawn what became
    /// ready.
    fn spawn<'s>(&'s self, s: &rayon::ScopeFifo<'s>, (i, key, inputs): Job) {
        s.spawn_fifo(move |s| {
            let r = run_one(self.plan, i, &key, &inputs, self.cache, self.opts, self.obs);
            let jobs = {
                let mut st = self.sched.lock().expect("scheduler");
                let ready = st.end(self, r);
                st.start(self, ready)
            };
            for job in jobs {
                self.spawn(s, job);
            }
        });
    }
}

impl Sched {
    /// Record a result, and its followers' when it led; the instances whose
    /// last input this was, in plan order.
    fn end(&mut self, sh: &Shared<'_>, r: NodeResult) -> Vec<usize> {
        let i = r.index;
        self.running.retain(|(k, _)| *k != i);
        let (mine, rest): (Vec<_>, Vec<_>) = self.followers.iter().partition(|(_, l)| *l == i);
        self.followers = rest;
        let mut ended = vec![i];
        for (f, _) in mine {
            let fr = NodeResult {
                index: f,
                status: if r.output.is_some() {
                    Status::Hit
                } else {
                    r.status.clone()
                },
                seconds: 0.0,
                warnings: vec![],
                ..r.clone()
            };
            sh.obs.node_finished(&sh.plan.instances[f], &fr);
            self.results[f] = Some(fr);
            ended.push(f);
        }
        self.results[i] = Some(r);
        let mut ready = Vec::new();
        for e in ended {
            for &d in &self.dependents[e] {
                self.unfinished_inputs[d] -= 1;
                if self.unfinished_inputs[d] == 0 {
                    ready.push(d);
                }
            }
        }
        ready.sort_unstable();
        ready
    }

    /// Start the ready instances `ready` and those held back before: skip
    /// one with a failed input (its readers become ready in turn), attach
    /// one to a running identical instance, hold back one that runs after a
    /// not yet ended instance ([`crate::stage::TypedStage::RUNS_AFTER`])
    /// unless nothing would run otherwise; the rest are the jobs to spawn.
    fn start(&mut self, sh: &Shared<'_>, ready: Vec<usize>) -> Vec<Job> {
        let plan = sh.plan;
        let mut queue: Vec<usize> = std::mem::take(&mut self.held);
        queue.extend(ready);
        queue.sort_unstable();
        queue.reverse();
        let mut jobs = Vec::new();
        while let Some(i) = queue.pop() {
            if self.results[i].is_some() {
                continue;
            }
            let inst = &plan.instances[i];
            if let Some(bad) = deps(inst)
                .into_iter()
                .find(|&j| self.results[j].as_ref().is_some_and(|r| r.output.is_none()))
            {
                let cause = match &self.results[bad].as_ref().unwrap().status {
                    Status::Skipped(c) => c.clone(),
                    _ => plan.instances[bad].id.clone(),
                };
                let r = NodeResult {
                    index: i,
                    key: None,
                    status: Status::Skipped(cause),
                    seconds: 0.0,
                    compute_s: None,
                    output: None,
                    error: None,
                    warnings: vec![],
                };
                sh.obs.node_finished(inst, &r);
                let more = self.end(sh, r);
                queue.extend(more.into_iter().rev());
                continue;
            }
            if self.waits(plan, i) {
                self.held.push(i);
                continue;
            }
            jobs.extend(self.launch(plan, i));
        }
        if self.running.is_empty() && !self.held.is_empty() {
            // Nothing runs that a held instance could wait for: start them.
            for i in std::mem::take(&mut self.held) {
                jobs.extend(self.launch(plan, i));
            }
        }
        jobs
    }

    /// Instance `i`, its inputs done, as a job; none when an identical
    /// instance (same key) is running: it follows that one.
    fn launch(&mut self, plan: &Plan, i: usize) -> Option<Job> {
        let inst = &plan.instances[i];
        let key = key_of(plan, inst, &|j| {
            self.results[j]
                .as_ref()
                .and_then(|r| r.output.as_ref().map(|a| a.hash.clone()))
        })
        .expect("inputs are done");
        if let Some((l, _)) = self.running.iter().find(|(_, k)| *k == key) {
            self.followers.push((i, *l));
            return None;
        }
        let inputs = deps(inst)
            .into_iter()
            .filter_map(|j| Some((j, self.results[j].as_ref()?.output.clone()?)))
            .collect();
        self.running.push((i, key.clone()));
        Some((i, key, inputs))
    }

    /// Whether instance `i` runs after another instance that has not ended:
    /// one of a kind its stage names, reading the same artifact on that input.
    fn waits(&self, plan: &Plan, i: usize) -> bool {
        let input_hash = |k: usize, name: &str| -> Option<&str> {
            let (_, wire) = plan.instances[k].inputs.iter().find(|(n, _)| n == name)?;
            match wire {
                Wire::One(j) => self.results[*j]
                    .as_ref()?
                    .output
                    .as_ref()
                    .map(|a| a.hash.as_str()),
                Wire::Many(_) => None,
            }
        };
        plan.instances[i]
            .stage
            .runs_after()
            .iter()
            .any(|(kind, name)| {
                let Some(h) = input_hash(i, name) else {
                    return false;
                };
                self.of_kind
                    .get(kind)
                    .into_iter()
                    .flatten()
                    .any(|&k| k != i && self.results[k].is_none() && input_hash(k, name) == Some(h))
            })
    }
}

/// A set of instances with every instance they read from, transitively.
pub fn with_ancestors(plan: &Plan, set: &BTreeSet<usize>) -> BTreeSet<usize> {
    let mut out = BTreeSet::new();
    let mut stack: Vec<usize> = set
        .iter()
        .copied()
        .filter(|&i| i < plan.instances.len())
        .collect();
    while let Some(i) = stack.pop() {
        if out.insert(i) {
            stack.extend(deps(&plan.instances[i]));
        }
    }
    out
}

/// Instances an instance reads from.
pub fn deps(inst: &Instance) -> Vec<usize> {
    let mut d = Vec::new();
    for (_, w) in &inst.inputs {
        match w {
            Wire::One(j) => d.push(*j),
            Wire::Many(list) => d.extend(list.iter().map(|(_, j)| *j)),
        }
    }
    d
}

fn forced(opts: &ExecOptions, inst: &Instance) -> bool {
    opts.force.iter().any(|f| *f == inst.id || *f == inst.node)
}

fn run_one(
    plan: &Plan,
    i: usize,
    key: &str,
    inputs: &BTreeMap<usize, Artifact>,
    cache: &Cache,
    opts: &ExecOptions,
    obs: &dyn RunObserver,
) -> NodeResult {
    let inst = &plan.instances[i];
    obs.node_started(inst);
    let start = Instant::now();
    let mut warnings = Vec::new();
    // Look up; on a miss take the entry's lock (waiting while another
    // process computes the same entry) and look again before computing.
    let lookup = opts.use_cache && !forced(opts, inst);
    let mut lock = None;
    let mut corrupt = None;
    for _attempt in 0..2 {
        if lookup {
            match cache.get_timed(key, inst.stage.output_type()) {
                (Lookup::Hit(a), compute_s) => {
                    let r = NodeResult {
                        index: i,
                        key: Some(key.to_string()),
                        status: Status::Hit,
                        seconds: start.elapsed().as_secs_f64(),
                        compute_s,
                        output: Some(a),
                        error: None,
                        warnings,
                    };
                    obs.node_finished(inst, &r);
                    return r;
                }
                (Lookup::Corrupt(why), _) => corrupt = Some(why),
                (Lookup::Miss, _) => corrupt = None,
            }
        }
        if !opts.use_cache || lock.is_some() {
            break;
        }
        match cache.lock(key) {
            Ok(l) => lock = Some(l),
            Err(e) => {
                warnings.push(format!(
                    "could not lock the cache entry of {}: {e}; computing it unlocked",
                    inst.id
                ));
                break;
            }
        }
    }
    // Seen again with the lock held (or no lock to be had): set it aside,
    // so the recomputed entry can take its place.
    if let Some(why) = corrupt {
        warnings.push(set_aside_warning(cache, key, &inst.id, &why));
    }
    let out = |j: usize| inputs.get(&j).expect("inputs are done");
    let items = inst
        .inputs
        .iter()
        .map(|(name, w)| {
            let v = match w {
                Wire::One(j) => InputValue::One(out(*j)),
                Wire::Many(list) => {
                    InputValue::Many(list.iter().map(|(l, j)| (l.clone(), out(*j))).collect())
                }
            };
            (name.as_str(), v)
        })
        .collect();
    let inputs = Inputs::new(items);
    let memo = crate::memo::CacheMemo {
        cache,
        enabled: opts.use_cache,
    };
    let sink = obs.node_sink(inst);
    let ctx = Ctx {
        seed: plan.decl.seed,
        files: &inst.files,
        memo: &memo,
        sink: &*sink,
    };
    let compute_start = Instant::now();
    let computed = std::panic::catch_unwind(AssertUnwindSafe(|| {
        inst.stage.run(&inst.checked.canonical, &inputs, &ctx)
    }))
    .unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Err(StageError::failed(format!(
            "stage panicked (a bug; please report it): {msg}"
        )))
    });
    let compute_s = compute_start.elapsed().as_secs_f64();
    let r = match computed {
        Ok(a) => {
            if opts.use_cache {
                if let Err(e) = cache.put_timed(
                    key,
                    &a,
                    inst.stage.kind(),
                    inst.stage.version(),
                    Some(compute_s),
                ) {
                    warnings.push(format!(
                        "could not write the cache entry of {}: {e}",
                        inst.id
                    ));
                }
            }
            drop(lock.take());
            NodeResult {
                index: i,
                key: Some(key.to_string()),
                status: Status::Miss,
                seconds: start.elapsed().as_secs_f64(),
                compute_s: Some(compute_s),
                output: Some(a),
                error: None,
                warnings,
            }
        }
        Err(e) => NodeResult {
            index: i,
            key: Some(key.to_string()),
            status: Status::Failed,
            seconds: start.elapsed().as_secs_f64(),
            compute_s: None,
            output: None,
            error: Some(locate(e, inst)),
            warnings,
        },
    };
    obs.node_finished(inst, &r);
    r
}

/// Moves a corrupt entry aside and says so (or why it could not be).
pub(crate) fn set_aside_warning(cache: &Cache, key: &str, id: &str, why: &str) -> String {
    match cache.set_aside(key) {
        Ok(moved) => format!(
            "cache entry of {id} is corrupt ({why}); moved aside to {}; recomputing",
            moved
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Err(e) => format!(
            "cache entry of {id} is corrupt ({why}) and could not be moved aside ({e}); recomputing"
        ),
    }
}

/// The most instances of `wanted` that can run at once: the largest wave
/// of the executor, which runs every instance whose inputs are done, so an
/// instance's wave is one more than its deepest input's.
pub fn widest_wave(plan: &Plan, wanted: &BTreeSet<usize>) -> usize {
    let mut width: std::collections::BTreeMap<usize, usize> = Default::default();
    for (i, w) in waves(plan).into_iter().enumerate() {
        if wanted.contains(&i) {
            *width.entry(w).or_default() += 1;
        }
    }
    width.values().copied().max().unwrap_or(0)
}

/// The wave of each instance: 0 for an instance reading no other, else one
/// more than its deepest input's ([`widest_wave`]).
fn waves(plan: &Plan) -> Vec<usize> {
    let mut wave = vec![0usize; plan.instances.len()];
    // Plan order is topological: inputs come first.
    for (i, inst) in plan.instances.iter().enumerate() {
        wave[i] = deps(inst).iter().map(|&j| wave[j] + 1).max().unwrap_or(0);
    }
    wave
}

/// The worker threads a run uses for `jobs` asked (0: one a CPU), and a
/// note when the request was capped. Threads beyond both the widest wave
/// and the CPU count cannot help (a node's own parallel loops run on the
/// same pool, so the CPU count stays available) and cost: `-j 10000` spent
/// minutes starting and stealing between idle threads.
pub fn thread_count(plan: &Plan, wanted: &BTreeSet<usize>, jobs: usize) -> (usize, Option<String>) {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    if jobs == 0 {
        return (cpus, None);
    }
    let wave = widest_wave(plan, wanted);
    let cap = wave.max(cpus);
    if jobs <= cap {
        return (jobs, None);
    }
    (
        cap,
        Some(format!(
            "-j {jobs} capped at {cap}: the widest wave of this run's DAG has {wave} node(s) and the machine has {cpus} CPU(s)"
        )),
    )
}
