//! The run's remaining time, estimated from a snapshot of its nodes: the
//! finished ones give each stage kind a mean compute time, the running ones
//! their own step counter and measured step rate, and a model of the
//! executor's schedule turns the per-node estimates into a wall time.
//!
//! Per node, seconds still to go:
//! - running, with a step total and a measured rate r (steps/s): (total −
//!   step)/r, less the time since that count was reported;
//! - running otherwise, or queued: the mean compute seconds of the finished
//!   nodes of its kind that were computed (cache hits, which cost next to
//!   nothing, are left out so they do not pull the mean down), less what a
//!   running node has already spent; unknown when no node of the kind has
//!   been computed yet.
//!
//! The schedule is the executor's (`crate::exec`): a running node holds a
//! worker until it ends; a queued node is ready once its inputs have ended
//! and goes, in the order nodes become ready (plan order among equals), to
//! the worker free first. The run ends when the last node does. The model
//! leaves out a stage's `RUNS_AFTER` hold, which starts a node later than
//! its inputs allow only while a node it runs after is still computing.
//! While some remaining nodes have no basis, the estimate counts them as
//! taking no time and is shown as a bound ("ETA ≥ 40s"); with no basis at
//! all it is "ETA ?". A DEM stage's step total is an upper bound (a test
//! stops at failure), so the estimate leans long.

use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BinaryHeap, HashMap};

/// A finished node.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished<'k> {
    /// Its stage kind.
    pub kind: &'k str,
    /// Seconds its stage computed, when it was computed (None: a cache
    /// hit, a failure or a skip).
    pub computed_s: Option<f64>,
}

/// A node's step counter as last reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steps {
    /// Steps done.
    pub done: u64,
    /// Steps in all, when known ahead.
    pub total: Option<u64>,
    /// Measured steps per second (None until two reports).
    pub rate_per_s: Option<f64>,
    /// Seconds since this count was reported.
    pub age_s: f64,
}

/// A running node.
#[derive(Debug, Clone, PartialEq)]
pub struct Running<'k> {
    /// Its stage kind.
    pub kind: &'k str,
    /// Its index in the plan.
    pub id: usize,
    /// Seconds since it started.
    pub elapsed_s: f64,
    /// Its step counter, if it reports one.
    pub steps: Option<Steps>,
}

/// A node not yet started.
#[derive(Debug, Clone, PartialEq)]
pub struct Queued<'k> {
    /// Its stage kind.
    pub kind: &'k str,
    /// Its index in the plan.
    pub id: usize,
    /// The plan indices of the nodes it reads (those neither running nor
    /// queued have ended, or are not part of the run).
    pub inputs: &'k [usize],
}

/// What is known of a run at one moment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot<'k> {
    /// Finished nodes.
    pub finished: Vec<Finished<'k>>,
    /// Running nodes.
    pub running: Vec<Running<'k>>,
    /// Queued nodes, in plan order (inputs first).
    pub queued: Vec<Queued<'k>>,
    /// Worker threads of the run (at least one is assumed).
    pub workers: usize,
}

/// Mean computed seconds per stage kind.
fn kind_means<'k>(finished: &[Finished<'k>]) -> BTreeMap<&'k str, f64> {
    let mut sums: BTreeMap<&str, (f64, usize)> = BTreeMap::new();
    for f in finished {
        if let Some(s) = f.computed_s.filter(|s| s.is_finite() && *s >= 0.0) {
            let e = sums.entry(f.kind).or_default();
            e.0 += s;
            e.1 += 1;
        }
    }
    sums.into_iter()
        .map(|(k, (s, n))| (k, s / n as f64))
        .collect()
}

/// Seconds a running node still needs, if there is a basis.
fn running_left(r: &Running, means: &BTreeMap<&str, f64>) -> Option<f64> {
    if let Some(Steps {
        done,
        total: Some(total),
        rate_per_s: Some(rate),
        age_s,
    }) = r.steps
    {
        if rate.is_finite() && rate > 0.0 {
            let left = total.saturating_sub(done) as f64 / rate - age_s;
            return Some(left.max(0.0));
        }
    }
    means.get(r.kind).map(|m| (m - r.elapsed_s).max(0.0))
}

/// The run's remaining wall time as far as there is a basis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Seconds until the nodes with an estimate have ended.
    pub seconds: f64,
    /// Remaining nodes without one (counted as taking no time).
    pub without_basis: usize,
}

/// A queued node ready at `at` seconds from now; the heap pops the earliest,
/// then the first in plan order.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ready {
    at: f64,
    pos: usize,
}

impl Eq for Ready {}

impl Ord for Ready {
    fn cmp(&self, other: &Self) -> Ordering {
        self.at.total_cmp(&other.at).then(self.pos.cmp(&other.pos))
    }
}

impl PartialOrd for Ready {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The run's remaining wall time, counting the nodes without a basis as
/// taking no time (see the module doc for the schedule).
pub fn estimate(s: &Snapshot) -> Estimate {
    let means = kind_means(&s.finished);
    let mut without_basis = 0;
    let mut known = |left: Option<f64>| {
        without_basis += left.is_none() as usize;
        left.unwrap_or(0.0)
    };
    // When each remaining node ends; a running node holds a worker till then.
    let mut ends: HashMap<usize, f64> = HashMap::new();
    let mut free: Vec<f64> = Vec::new();
    for r in &s.running {
        let left = known(running_left(r, &means));
        ends.insert(r.id, left);
        free.push(left);
    }
    if free.len() < s.workers.max(1) {
        free.resize(s.workers.max(1), 0.0);
    }
    let cost: Vec<f64> = s
        .queued
        .iter()
        .map(|q| known(means.get(q.kind).copied()))
        .collect();
    let pos: HashMap<usize, usize> = s
        .queued
        .iter()
        .enumerate()
        .map(|(k, q)| (q.id, k))
        .collect();
    // Per queued node: its queued inputs not yet placed, the time its placed
    // inputs end, and the queued nodes that read it.
    let mut waiting = vec![0usize; s.queued.len()];
    let mut ready_at = vec![0.0f64; s.queued.len()];
    let mut readers: Vec<Vec<usize>> = vec![Vec::new(); s.queued.len()];
    let mut heap = BinaryHeap::new();
    for (k, q) in s.queued.iter().enumerate() {
        for j in q.inputs {
            if let Some(&p) = pos.get(j) {
                waiting[k] += 1;
                readers[p].push(k);
            } else if let Some(&e) = ends.get(j) {
                ready_at[k] = ready_at[k].max(e);
            }
        }
        if waiting[k] == 0 {
            heap.push(Reverse(Ready {
                at: ready_at[k],
                pos: k,
            }));
        }
    }
    let mut last = free.iter().copied().fold(0.0, f64::max);
    while let Some(Reverse(Ready { at, pos: k })) = heap.pop() {
        let worker = free
            .iter_mut()
            .min_by(|a, b| a.total_cmp(b))
            .expect("at least one worker");
        let end = worker.max(at) + cost[k];
        *worker = end;
        last = last.max(end);
        for &r in &readers[k] {
            ready_at[r] = ready_at[r].max(end);
            waiting[r] -= 1;
            if waiting[r] == 0 {
                heap.push(Reverse(Ready {
                    at: ready_at[r],
                    pos: r,
                }));
            }
        }
    }
    Estimate {
        seconds: last,
        without_basis,
    }
}

/// Wall seconds until the run ends, or None while a remaining node has no
/// basis for an estimate.
pub fn remaining_s(s: &Snapshot) -> Option<f64> {
    let e = estimate(s);
    (e.without_basis == 0).then_some(e.seconds)
}

/// `ETA 3m05s`; `ETA ≥ 3m05s` while some nodes have no basis; `ETA ?`
/// with none that has.
pub fn eta_text(e: Option<Estimate>) -> String {
    match e {
        Some(e) if e.without_basis == 0 => format!("ETA {}", short_duration(e.seconds)),
        Some(e) if e.seconds > 0.0 => format!("ETA ≥ {}", short_duration(e.seconds)),
        _ => "ETA ?".to_string(),
    }
}

/// Seconds as `42s`, `3m05s`, `2h07m` or `3d04h` (rounded up to the unit shown).
pub fn short_duration(s: f64) -> String {
    let s = if s.is_finite() {
        s.max(0.0).ceil()
    } else {
        0.0
    } as u64;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m{:02}s", s / 60, s % 60),
        3600..86400 => {
            let m = s.div_ceil(60);
            format!("{}h{:02}m", m / 60, m % 60)
        }
        _ => {
            let h = s.div_ceil(3600);
            format!("{}d{:02}h", h / 24, h % 24)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn done(kind: &str, computed_s: Option<f64>) -> Finished<'_> {
        Finished { kind, computed_s }
    }

    /// Queued node `id` reading `inputs`.
    fn queued<'k>(kind: &'k str, id: usize, inputs: &'k [usize]) -> Queued<'k> {
        Queued { kind, id, inputs }
    }

    /// Running node 0 with a step counter.
    fn counting(kind: &str, done: u64, total: Option<u64>, rate: Option<f64>) -> Running<'_> {
        Running {
            kind,
            id: 0,
            elapsed_s: 1.0,
            steps: Some(Steps {
                done,
                total,
                rate_per_s: rate,
                age_s: 0.0,
            }),
        }
    }

    #[test]
    fn two_queued_nodes_of_a_known_kind_on_one_worker_take_twice_the_mean() {
        let s = Snapshot {
            finished: vec![done("dem.ucs", Some(8.0)), done("dem.ucs", Some(12.0))],
            queued: vec![queued("dem.ucs", 1, &[]), queued("dem.ucs", 2, &[])],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(20.0));
        // On two workers they run side by side.
        assert_eq!(remaining_s(&Snapshot { workers: 2, ..s }), Some(10.0));
    }

    #[test]
    fn cache_hits_and_failures_do_not_pull_the_mean_down() {
        let s = Snapshot {
            finished: vec![
                done("dem.ucs", Some(10.0)),
                done("dem.ucs", None),
                done("dem.ucs", None),
            ],
            queued: vec![queued("dem.ucs", 1, &[])],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(10.0));
    }

    #[test]
    fn a_running_node_with_a_total_goes_by_its_rate() {
        // 600 of 1000 steps at 40 steps/s: 10 s to go.
        let r = counting("dem.pack", 600, Some(1000), Some(40.0));
        let s = Snapshot {
            running: vec![r.clone()],
            workers: 2,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(10.0));
        // Reported 4 s ago: 6 s to go; past its total: nothing.
        let mut old = r.clone();
        old.steps.as_mut().unwrap().age_s = 4.0;
        let s2 = Snapshot {
            running: vec![old],
            workers: 2,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s2), Some(6.0));
        let past = counting("dem.pack", 1200, Some(1000), Some(40.0));
        let s3 = Snapshot {
            running: vec![past],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s3), Some(0.0));
    }

    #[test]
    fn no_basis_gives_no_estimate() {
        // A kind never computed.
        let s = Snapshot {
            finished: vec![done("dem.pack", Some(3.0)), done("dem.ucs", None)],
            queued: vec![queued("dem.ucs", 1, &[])],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), None);
        // A counter without a total, or before a rate is measured, and no
        // finished node of its kind.
        for r in [
            counting("dem.ucs", 10, None, Some(50.0)),
            counting("dem.ucs", 10, Some(100), None),
        ] {
            let s = Snapshot {
                running: vec![r],
                workers: 1,
                ..Default::default()
            };
            assert_eq!(remaining_s(&s), None);
        }
        // Nothing left: nothing to wait for.
        assert_eq!(remaining_s(&Snapshot::default()), Some(0.0));
    }

    #[test]
    fn nodes_without_a_basis_are_left_out_and_counted() {
        // A DEM impact 3000 of 10000 bar steps in at 700 steps/s (10 s to
        // go), then a processing and an energy node never timed.
        let s = Snapshot {
            running: vec![counting("shpb.impact", 3000, Some(10000), Some(700.0))],
            queued: vec![
                queued("shpb.process", 1, &[0]),
                queued("energy.balance", 2, &[1]),
            ],
            workers: 2,
            ..Default::default()
        };
        assert_eq!(
            estimate(&s),
            Estimate {
                seconds: 10.0,
                without_basis: 2
            }
        );
        assert_eq!(remaining_s(&s), None);
    }

    #[test]
    fn a_running_node_without_a_count_goes_by_its_kind_less_its_time() {
        let s = Snapshot {
            finished: vec![done("pore.invert", Some(30.0))],
            running: vec![Running {
                kind: "pore.invert",
                id: 0,
                elapsed_s: 12.0,
                steps: None,
            }],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(18.0));
    }

    #[test]
    fn a_node_starts_when_its_inputs_end_on_the_worker_free_first() {
        // Running node 0 (a) has 5 s left. Queued: 1 (a, 4 s) reading
        // nothing starts at once on the free worker and ends at 4 s; 2, 3, 4
        // (b, 3 s) read 0; 5 (c, 2 s) reads 2, 3 and 4. Two workers: 2 and 3
        // start at 5 s on the two workers (free at 4 and 5 s), the first to
        // become ready going to the worker free first; 4 starts at 8 s, 5 at
        // 11 s and ends at 13 s.
        let s = Snapshot {
            finished: vec![
                done("a", Some(4.0)),
                done("b", Some(3.0)),
                done("c", Some(2.0)),
            ],
            running: vec![counting("a", 50, Some(100), Some(10.0))],
            queued: vec![
                queued("a", 1, &[]),
                queued("b", 2, &[0]),
                queued("b", 3, &[0]),
                queued("b", 4, &[0]),
                queued("c", 5, &[2, 3, 4]),
            ],
            workers: 2,
        };
        assert_eq!(remaining_s(&s), Some(13.0));
        // On one worker everything is in series: 5 + 4 + 9 + 2.
        let one = Snapshot { workers: 1, ..s };
        assert_eq!(remaining_s(&one), Some(20.0));
    }

    #[test]
    fn a_long_node_holds_back_only_what_reads_it() {
        // 0 (long, 10 s) and 1 (short, 5 s) start together; 2 (short) reads
        // 1 and runs while 0 still computes: 10 s in all. A model of waves
        // (2 waiting for the whole first wave) would say 15 s.
        let s = Snapshot {
            finished: vec![done("long", Some(10.0)), done("short", Some(5.0))],
            queued: vec![
                queued("long", 0, &[]),
                queued("short", 1, &[]),
                queued("short", 2, &[1]),
            ],
            workers: 2,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(10.0));
        // Reading the long node instead, it waits for it: 15 s.
        let mut chained = s.clone();
        chained.queued[2].inputs = &[0];
        assert_eq!(remaining_s(&chained), Some(15.0));
        // An input that is done (not running or queued) holds nothing back.
        let mut done_input = s.clone();
        done_input.queued[2].inputs = &[7];
        assert_eq!(remaining_s(&done_input), Some(10.0));
    }

    #[test]
    fn durations_read_short_and_round_up() {
        assert_eq!(short_duration(0.0), "0s");
        assert_eq!(short_duration(41.2), "42s");
        assert_eq!(short_duration(185.0), "3m05s");
        assert_eq!(short_duration(7620.0), "2h07m");
        assert_eq!(short_duration(7561.0), "2h07m");
        assert_eq!(short_duration(3.0 * 86400.0 + 4.0 * 3600.0), "3d04h");
        let e = |seconds, without_basis| {
            Some(Estimate {
                seconds,
                without_basis,
            })
        };
        assert_eq!(eta_text(None), "ETA ?");
        assert_eq!(eta_text(e(20.0, 0)), "ETA 20s");
        assert_eq!(eta_text(e(20.0, 2)), "ETA ≥ 20s");
        assert_eq!(eta_text(e(0.0, 2)), "ETA ?");
        assert_eq!(eta_text(e(0.0, 0)), "ETA 0s");
    }
}
