//! The run's remaining time, estimated from a snapshot of its nodes: the
//! finished ones give each stage kind a mean compute time, the running ones
//! their own step counter and measured step rate, and a model of the
//! schedule (waves by depth, [`crate::exec::waves`], each shared among the
//! workers and finished before the next starts) turns the per-node
//! estimates into a wall time. The executor starts a node as soon as its
//! inputs are done, not by waves, so the model leans long where a wave
//! would wait for its slowest node.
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
//! Within a wave the nodes go, in order, to whichever worker is free first
//! (a running node holds its worker); the run's estimate is the sum of the
//! waves' spans. While some remaining nodes have no basis, the estimate
//! leaves them out and is shown as a bound ("ETA ≥ 40s"); with no basis at
//! all it is "ETA ?". A DEM stage's step total is an upper bound (a test stops
//! at failure), so the estimate leans long.

use std::collections::BTreeMap;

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
    /// Its wave (0 for nodes reading no other node).
    pub wave: usize,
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
    /// Its wave.
    pub wave: usize,
}

/// What is known of a run at one moment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Snapshot<'k> {
    /// Finished nodes.
    pub finished: Vec<Finished<'k>>,
    /// Running nodes.
    pub running: Vec<Running<'k>>,
    /// Queued nodes, in plan order.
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
    /// Remaining nodes without one (left out of `seconds`).
    pub without_basis: usize,
}

/// The run's remaining wall time, leaving out the nodes without a basis.
pub fn estimate(s: &Snapshot) -> Estimate {
    let means = kind_means(&s.finished);
    let workers = s.workers.max(1);
    let mut without_basis = 0;
    let mut known = |left: Option<f64>| {
        without_basis += left.is_none() as usize;
        left
    };
    // Per wave: the loads of its running nodes, then its queued nodes.
    let mut waves: BTreeMap<usize, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for r in &s.running {
        let w = waves.entry(r.wave).or_default();
        w.0.extend(known(running_left(r, &means)));
    }
    for q in &s.queued {
        let w = waves.entry(q.wave).or_default();
        w.1.extend(known(means.get(q.kind).copied()));
    }
    Estimate {
        seconds: waves
            .into_values()
            .map(|(running, queued)| wave_span(running, &queued, workers))
            .sum(),
        without_basis,
    }
}

/// Wall seconds until the run ends, or None while a remaining node has no
/// basis for an estimate.
pub fn remaining_s(s: &Snapshot) -> Option<f64> {
    let e = estimate(s);
    (e.without_basis == 0).then_some(e.seconds)
}

/// Seconds until the last node of a wave ends: `workers` workers, the busy
/// ones ending after `busy` seconds, take the `queued` nodes in order, each
/// to the worker free first.
fn wave_span(mut busy: Vec<f64>, queued: &[f64], workers: usize) -> f64 {
    if busy.len() < workers {
        busy.resize(workers, 0.0);
    }
    for q in queued {
        let first = busy
            .iter_mut()
            .min_by(|a, b| a.total_cmp(b))
            .expect("at least one worker");
        *first += q;
    }
    busy.into_iter().fold(0.0, f64::max)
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

    fn queued(kind: &str, wave: usize) -> Queued<'_> {
        Queued { kind, wave }
    }

    fn counting(kind: &str, done: u64, total: Option<u64>, rate: Option<f64>) -> Running<'_> {
        Running {
            kind,
            wave: 0,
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
            queued: vec![queued("dem.ucs", 1), queued("dem.ucs", 1)],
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
            queued: vec![queued("dem.ucs", 1)],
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
            queued: vec![queued("dem.ucs", 1)],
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
            queued: vec![queued("shpb.process", 1), queued("energy.balance", 2)],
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
                wave: 0,
                elapsed_s: 12.0,
                steps: None,
            }],
            workers: 1,
            ..Default::default()
        };
        assert_eq!(remaining_s(&s), Some(18.0));
    }

    #[test]
    fn waves_add_and_a_wave_fills_the_worker_free_first() {
        // Wave 0: a running node with 5 s left and a queued 4 s one on two
        // workers: the queued one starts at once, the wave ends at 5 s.
        // Wave 1: three 3 s nodes on two workers: 6 s. Wave 2: one 2 s node.
        let s = Snapshot {
            finished: vec![
                done("a", Some(4.0)),
                done("b", Some(3.0)),
                done("c", Some(2.0)),
            ],
            running: vec![counting("a", 50, Some(100), Some(10.0))],
            queued: vec![
                queued("a", 0),
                queued("b", 1),
                queued("b", 1),
                queued("b", 1),
                queued("c", 2),
            ],
            workers: 2,
        };
        assert_eq!(remaining_s(&s), Some(5.0 + 6.0 + 2.0));
        // On one worker everything is in series.
        let one = Snapshot { workers: 1, ..s };
        assert_eq!(remaining_s(&one), Some(5.0 + 4.0 + 9.0 + 2.0));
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
