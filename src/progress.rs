//! The run's progress on a terminal: a run bar (nodes finished of the
//! nodes to run, elapsed time, the run's ETA from [`crate::eta`]) and,
//! below it, one bar per running node (its id, its step counter and
//! measured steps/s, its stage's progress line), removed when the node
//! ends. A node that reports no step counter shows a spinner and its time.
//! Only made when stderr is a terminal: a piped run draws nothing and
//! keeps no progress state. Nothing here enters a log, artifact or key.

use std::collections::{BTreeSet, HashMap, VecDeque};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::eta::{self, Snapshot};
use crate::pipeline::Plan;

/// How often the ETA is recomputed and the bars redrawn between reports.
const TICK: Duration = Duration::from_secs(1);

/// How far back a node's step rate is measured: a stage whose steps slow
/// down (a DEM impact once the pulse arrives) shows its recent rate.
const RATE_WINDOW: Duration = Duration::from_secs(10);

/// A node's step counter in its current phase (a counter that goes back,
/// as in the next calibration trial, starts a new phase).
struct Count {
    /// Reports (time, steps done), the oldest being the phase's first or
    /// the last one at least [`RATE_WINDOW`] before the newest.
    reports: VecDeque<(Instant, u64)>,
    total: Option<u64>,
}

impl Count {
    fn new(at: Instant, done: u64, total: Option<u64>) -> Self {
        Count {
            reports: VecDeque::from([(at, done)]),
            total,
        }
    }

    fn push(&mut self, at: Instant, done: u64) {
        self.reports.push_back((at, done));
        while self.reports.len() > 2 && at.duration_since(self.reports[1].0) >= RATE_WINDOW {
            self.reports.pop_front();
        }
    }

    fn first(&self) -> (Instant, u64) {
        self.reports[0]
    }

    fn last(&self) -> (Instant, u64) {
        self.reports[self.reports.len() - 1]
    }

    /// Steps per second over the window (None before two reports).
    fn rate_per_s(&self) -> Option<f64> {
        let ((t0, s0), (t1, s1)) = (self.first(), self.last());
        let dt = t1.duration_since(t0).as_secs_f64();
        (dt > 0.0).then(|| s1.saturating_sub(s0) as f64 / dt)
    }
}

struct Running {
    started: Instant,
    bar: ProgressBar,
    count: Option<Count>,
    line: String,
}

enum Node {
    /// Not part of this run (a subset was asked for).
    Outside,
    Queued,
    Running(Running),
    /// Ended; the seconds its stage computed when it was computed.
    Done(Option<f64>),
}

/// What the bars show, shared with the ticker thread.
struct Board {
    kinds: Vec<&'static str>,
    /// Plan indices each instance reads.
    inputs: Vec<Vec<usize>>,
    nodes: Vec<Node>,
    workers: usize,
}

impl Board {
    fn snapshot(&self, now: Instant) -> Snapshot<'_> {
        let mut s = Snapshot {
            workers: self.workers,
            ..Default::default()
        };
        for (i, n) in self.nodes.iter().enumerate() {
            let kind = self.kinds[i];
            match n {
                Node::Outside => {}
                Node::Queued => s.queued.push(eta::Queued {
                    kind,
                    id: i,
                    inputs: &self.inputs[i],
                }),
                Node::Done(computed_s) => s.finished.push(eta::Finished {
                    kind,
                    computed_s: *computed_s,
                }),
                Node::Running(r) => s.running.push(eta::Running {
                    kind,
                    id: i,
                    elapsed_s: now.duration_since(r.started).as_secs_f64(),
                    steps: r.count.as_ref().map(|c| eta::Steps {
                        done: c.last().1,
                        total: c.total,
                        rate_per_s: c.rate_per_s(),
                        age_s: now.duration_since(c.last().0).as_secs_f64(),
                    }),
                }),
            }
        }
        s
    }

    fn eta_text(&self) -> String {
        eta::eta_text(Some(eta::estimate(&self.snapshot(Instant::now()))))
    }
}

/// The bars of one run.
pub struct RunProgress {
    multi: MultiProgress,
    top: ProgressBar,
    index: HashMap<String, usize>,
    board: Arc<Mutex<Board>>,
    ticker: Option<(mpsc::Sender<()>, JoinHandle<()>)>,
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar())
}

fn waiting_style() -> ProgressStyle {
    style("  {spinner} {prefix} {elapsed} {wide_msg}")
}

impl RunProgress {
    /// Bars on stderr for the `wanted` instances of `plan`, run on
    /// `workers` threads.
    pub fn new(plan: &Plan, wanted: &BTreeSet<usize>, workers: usize) -> Self {
        Self::with_target(plan, wanted, workers, ProgressDrawTarget::stderr())
    }

    fn with_target(
        plan: &Plan,
        wanted: &BTreeSet<usize>,
        workers: usize,
        target: ProgressDrawTarget,
    ) -> Self {
        let n = plan.instances.len();
        let multi = MultiProgress::with_draw_target(target);
        let top = multi.add(ProgressBar::new(
            wanted.iter().filter(|&&i| i < n).count() as u64
        ));
        top.set_style(style(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} nodes, {msg}",
        ));
        top.set_message(eta::eta_text(None));
        let board = Arc::new(Mutex::new(Board {
            kinds: plan.instances.iter().map(|i| i.stage.kind()).collect(),
            inputs: plan.instances.iter().map(crate::exec::deps).collect(),
            nodes: (0..n)
                .map(|i| {
                    if wanted.contains(&i) {
                        Node::Queued
                    } else {
                        Node::Outside
                    }
                })
                .collect(),
            workers,
        }));
        let (tx, rx) = mpsc::channel::<()>();
        let (b, t) = (board.clone(), top.clone());
        let ticker = std::thread::spawn(move || loop {
            match rx.recv_timeout(TICK) {
                Err(RecvTimeoutError::Timeout) => {}
                _ => return,
            }
            let (text, bars) = {
                let board = b.lock().unwrap_or_else(|e| e.into_inner());
                let bars: Vec<ProgressBar> = board
                    .nodes
                    .iter()
                    .filter_map(|n| match n {
                        Node::Running(r) => Some(r.bar.clone()),
                        _ => None,
                    })
                    .collect();
                (board.eta_text(), bars)
            };
            t.set_message(text);
            for bar in bars {
                bar.tick();
            }
        });
        RunProgress {
            multi,
            top,
            index: plan
                .instances
                .iter()
                .enumerate()
                .map(|(i, inst)| (inst.id.clone(), i))
                .collect(),
            board,
            ticker: Some((tx, ticker)),
        }
    }

    fn board(&self) -> MutexGuard<'_, Board> {
        self.board.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Node `id` started: it gets its bar.
    pub fn started(&self, id: &str) {
        let Some(&i) = self.index.get(id) else { return };
        let bar = self.multi.add(ProgressBar::new_spinner());
        bar.set_style(waiting_style());
        bar.set_prefix(id.to_string());
        bar.tick();
        self.board().nodes[i] = Node::Running(Running {
            started: Instant::now(),
            bar,
            count: None,
            line: String::new(),
        });
    }

    /// Node `id` has done `done` steps of `total`.
    pub fn steps(&self, id: &str, done: u64, total: Option<u64>) {
        let Some(&i) = self.index.get(id) else { return };
        let mut board = self.board();
        let Node::Running(r) = &mut board.nodes[i] else {
            return;
        };
        let now = Instant::now();
        let restyle = match &mut r.count {
            Some(c) if done >= c.last().1 && total == c.total => {
                c.push(now, done);
                false
            }
            _ => {
                r.count = Some(Count::new(now, done, total));
                true
            }
        };
        if restyle {
            r.bar.set_style(match total {
                Some(t) => {
                    r.bar.set_length(t);
                    style("  {prefix} {bar:24} {pos}/{len} {wide_msg}")
                }
                None => {
                    r.bar.unset_length();
                    style("  {spinner} {prefix} step {pos} {wide_msg}")
                }
            });
        }
        r.bar.set_position(done);
        show_line(r);
    }

    /// Node `id`'s stage's current progress line.
    pub fn line(&self, id: &str, line: &str) {
        let Some(&i) = self.index.get(id) else { return };
        if let Node::Running(r) = &mut self.board().nodes[i] {
            r.line = line.to_string();
            show_line(r);
        }
    }

    /// Node `id` ended, its stage having computed for `computed_s` seconds
    /// (None: a cache hit, a failure or a skip): its bar goes. The ETA is
    /// left to the ticker: recomputing it (a pass over all nodes) at each
    /// of a large plan's cache hits would cost n² in all.
    pub fn finished(&self, id: &str, computed_s: Option<f64>) {
        let Some(&i) = self.index.get(id) else { return };
        let old = std::mem::replace(&mut self.board().nodes[i], Node::Done(computed_s));
        if let Node::Running(r) = old {
            r.bar.finish_and_clear();
            self.multi.remove(&r.bar);
        }
        self.top.inc(1);
    }

    /// Stop the ticker and clear the bars.
    pub fn finish(mut self) {
        if let Some((tx, handle)) = self.ticker.take() {
            drop(tx);
            let _ = handle.join();
        }
        self.top.finish_and_clear();
        let _ = self.multi.clear();
    }
}

/// A running node's message: its steps/s, then its stage's line.
fn show_line(r: &Running) {
    let rate = r
        .count
        .as_ref()
        .and_then(Count::rate_per_s)
        .map(|v| format!("{v:.0} steps/s  "))
        .unwrap_or_default();
    r.bar.set_message(format!("{rate}{}", r.line));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::adapters::testkit;

    /// A toy plan: `src[a=1]`, `src[a=2]` (wave 0), `scaled[a=1]`,
    /// `scaled[a=2]` (wave 1), `total` (wave 2).
    fn toy_plan() -> Plan {
        let dir = std::env::temp_dir().join(format!("frostrock-progress-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("toy.toml");
        std::fs::write(
            &file,
            "name = \"toy\"\n[matrix]\na = [1, 2]\n[node.src]\nstage = \"test.const\"\nvalue = \"$a\"\n\
             [node.scaled]\nstage = \"test.scale\"\ninputs = { x = \"src\" }\nfactor = 2\n\
             [node.total]\nstage = \"test.sum\"\ninputs = { xs = { from = \"scaled\", over = [\"a\"] } }\n",
        )
        .unwrap();
        let plan = crate::run::load_plan(&file, &testkit::registry()).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        plan
    }

    #[test]
    fn the_board_follows_nodes_and_a_counter_that_goes_back_starts_a_new_phase() {
        let plan = toy_plan();
        let ids: Vec<String> = plan.instances.iter().map(|i| i.id.clone()).collect();
        assert_eq!(ids.len(), 5, "{ids:?}");
        // `total` is outside the subset asked for.
        let total = ids.iter().position(|i| i == "total").unwrap();
        let wanted: BTreeSet<usize> = (0..5).filter(|&i| i != total).collect();
        let p = RunProgress::with_target(&plan, &wanted, 1, ProgressDrawTarget::hidden());
        assert_eq!(p.top.length(), Some(4));
        let src1 = &plan.instances[0].id;
        p.started(src1);
        p.steps(src1, 40, Some(100));
        p.steps(src1, 60, Some(100));
        {
            let b = p.board();
            let s = b.snapshot(Instant::now());
            assert_eq!((s.running.len(), s.queued.len()), (1, 3));
            let st = s.running[0].steps.unwrap();
            assert_eq!((st.done, st.total), (60, Some(100)));
        }
        // The next phase counts from 5: the rate is measured afresh.
        p.steps(src1, 5, Some(100));
        {
            let b = p.board();
            let Node::Running(r) = &b.nodes[0] else {
                panic!("not running")
            };
            let c = r.count.as_ref().unwrap();
            assert_eq!((c.first().1, c.last().1), (5, 5));
            assert_eq!(c.rate_per_s(), None);
        }
        p.finished(src1, Some(10.0));
        // A second node of the kind was a cache hit: the mean stays 10 s.
        let src2 = &plan.instances[1].id;
        p.started(src2);
        p.finished(src2, None);
        {
            let b = p.board();
            let s = b.snapshot(Instant::now());
            assert_eq!(s.finished.len(), 2);
            assert!(s.running.is_empty());
            assert_eq!(s.queued.len(), 2);
            // Each queued `scaled` node reads its `src` node (index 0 or 1).
            assert!(s
                .queued
                .iter()
                .all(|q| q.kind == "test.scale" && q.inputs.len() == 1 && q.inputs[0] < 2));
        }
        assert_eq!(p.top.position(), 2);
        // No `test.scale` node has been computed: no basis yet.
        assert_eq!(p.board().eta_text(), "ETA ?");
        // One computed in 3 s: the other, on the one worker, 3 s more.
        let scaled: Vec<&String> = ids.iter().filter(|i| i.starts_with("scaled")).collect();
        p.started(scaled[0]);
        p.finished(scaled[0], Some(3.0));
        assert_eq!(p.board().eta_text(), "ETA 3s");
        p.finish();
    }

    #[test]
    fn the_rate_is_over_the_last_ten_seconds_of_the_phase() {
        let t0 = Instant::now();
        let at = |s: u64| t0 + Duration::from_secs(s);
        let mut c = Count::new(t0, 100, Some(10_000));
        c.push(at(4), 300);
        assert_eq!(c.rate_per_s(), Some(50.0));
        // 200 steps/s until 5 s, then 100 steps/s: 10 s on, the window
        // holds the slower steps only.
        let mut c = Count::new(t0, 0, Some(10_000));
        for (s, done) in [(5, 1000), (10, 1500), (20, 2500)] {
            c.push(at(s), done);
        }
        assert_eq!(c.rate_per_s(), Some(100.0));
        assert_eq!(c.reports.len(), 2);
    }
}
