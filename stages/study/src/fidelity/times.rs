//! The wall time of each fidelity level, joined from the run's compute
//! seconds per node, and what it buys: the cheapest level within a
//! tolerance and the front of levels no cheaper level beats.
//!
//! A level needs its input node and every node above it; the nodes every
//! level needs are shared; a level's wall time is the sum of the compute
//! seconds (this run's on a miss, the cached entry's on a hit) of the nodes
//! it needs beyond the shared ones, each distinct cache entry counted once.

use std::collections::{BTreeMap, BTreeSet};

use super::types::FidelityStudy;

/// The wall time one level costs (see [`exclusive_times`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LevelTime {
    /// Sum of the compute seconds of the level's own nodes, s.
    pub seconds: f64,
    /// How many nodes (distinct cache entries) that sums.
    pub nodes: usize,
    /// Of those, how many have no recorded compute time (not in the sum).
    pub untimed: usize,
}

/// Wall times of a study's levels (by level label) and of what they share.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StudyTimes {
    /// Per level label.
    pub levels: BTreeMap<String, LevelTime>,
    /// The nodes every level needs.
    pub shared: LevelTime,
}

/// Tolerances (fractions) for which the cheapest level is named.
pub const TOLERANCES: [f64; 3] = [0.01, 0.05, 0.10];

/// The cheapest level (by wall time) whose every defined error is within
/// `tol`; levels without a time are not candidates.
pub fn cheapest_within(s: &FidelityStudy, times: &StudyTimes, tol: f64) -> Option<String> {
    s.levels
        .iter()
        .filter(|l| l.errors.iter().flatten().all(|e| e.abs() <= tol))
        .filter_map(|l| times.levels.get(&l.label).map(|t| (t.seconds, &l.label)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, l)| l.clone())
}

/// The levels (other than the reference) no cheaper level beats on the
/// worst |error| over the quantities: (wall time, worst |error|), by time.
pub fn front(s: &FidelityStudy, t: &StudyTimes) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = s
        .levels
        .iter()
        .filter(|l| l.label != s.reference)
        .filter_map(|l| {
            let worst = l
                .errors
                .iter()
                .flatten()
                .map(|e| e.abs())
                .reduce(f64::max)?;
            Some((t.levels.get(&l.label)?.seconds, worst))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in pts {
        if out.last().is_none_or(|l| p.1 < l.1) {
            out.push(p);
        }
    }
    out
}

/// The wall time of each level and of what every level shares: `needs` holds each level's label and the set of nodes
/// it needs; `node(i)` gives a node's cache key (to count an entry shared by
/// identical nodes once) and compute seconds, None for a node that did not
/// run (counted as untimed).
pub fn exclusive_times(
    needs: &[(String, BTreeSet<usize>)],
    node: &dyn Fn(usize) -> Option<(String, Option<f64>)>,
) -> StudyTimes {
    let shared: BTreeSet<usize> = match needs.split_first() {
        None => BTreeSet::new(),
        Some((first, rest)) => rest.iter().fold(first.1.clone(), |acc, (_, n)| {
            acc.intersection(n).copied().collect()
        }),
    };
    let sum = |set: &mut dyn Iterator<Item = usize>| {
        let mut seen = BTreeSet::new();
        let mut t = LevelTime::default();
        for i in set {
            match node(i) {
                Some((key, secs)) => {
                    if !seen.insert(key) {
                        continue;
                    }
                    t.nodes += 1;
                    match secs {
                        Some(s) => t.seconds += s,
                        None => t.untimed += 1,
                    }
                }
                None => {
                    t.nodes += 1;
                    t.untimed += 1;
                }
            }
        }
        t
    };
    StudyTimes {
        levels: needs
            .iter()
            .map(|(label, n)| (label.clone(), sum(&mut n.difference(&shared).copied())))
            .collect(),
        shared: sum(&mut shared.iter().copied()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fidelity::compare::{compare, ucs_quantities};

    /// Two levels over a shared source 0: level a needs {0, 1, 2}, level b
    /// {0, 3, 4}; node 4 is an identical copy of 3 (same key), node 2 has no
    /// recorded time.
    #[test]
    fn level_time_is_the_sum_over_its_own_nodes() {
        let needs = vec![
            ("a".to_string(), BTreeSet::from([0, 1, 2])),
            ("b".to_string(), BTreeSet::from([0, 3, 4])),
        ];
        let t = exclusive_times(&needs, &|i| match i {
            0 => Some(("k0".into(), Some(10.0))),
            1 => Some(("k1".into(), Some(0.25))),
            2 => Some(("k2".into(), None)),
            3 | 4 => Some(("k3".into(), Some(2.0))),
            _ => None,
        });
        assert_eq!(
            t.shared,
            LevelTime {
                seconds: 10.0,
                nodes: 1,
                untimed: 0
            }
        );
        assert_eq!(
            t.levels["a"],
            LevelTime {
                seconds: 0.25,
                nodes: 2,
                untimed: 1
            }
        );
        assert_eq!(
            t.levels["b"],
            LevelTime {
                seconds: 2.0,
                nodes: 1,
                untimed: 0
            }
        );
    }

    #[test]
    fn one_level_shares_everything_and_a_missing_node_is_untimed() {
        let needs = vec![("only".to_string(), BTreeSet::from([0, 7]))];
        let t = exclusive_times(&needs, &|i| (i == 0).then(|| ("k".into(), Some(1.5))));
        assert_eq!(t.levels["only"], LevelTime::default());
        assert_eq!(
            t.shared,
            LevelTime {
                seconds: 1.5,
                nodes: 2,
                untimed: 1
            }
        );
        assert!(exclusive_times(&[], &|_| None).levels.is_empty());
    }

    fn study() -> (FidelityStudy, StudyTimes) {
        let lv =
            |l: &str, a: f64, b: f64| (l.to_string(), "ucs".to_string(), vec![Some(a), Some(b)]);
        let s = compare(
            ucs_quantities(),
            vec![
                lv("a", 80.0, 100.0),  // worst 20 %, 1 s
                lv("b", 70.0, 100.0),  // worst 30 %, 2 s: beaten by a
                lv("c", 100.0, 95.0),  // worst 5 %, 4 s
                lv("r", 100.0, 100.0), // reference, 9 s
            ],
            "",
        )
        .unwrap();
        let mut t = StudyTimes::default();
        for (l, secs) in [("a", 1.0), ("b", 2.0), ("c", 4.0), ("r", 9.0)] {
            t.levels.insert(
                l.into(),
                LevelTime {
                    seconds: secs,
                    nodes: 1,
                    untimed: 0,
                },
            );
        }
        (s, t)
    }

    #[test]
    fn the_front_and_the_cheapest_level_within_a_tolerance() {
        let (s, t) = study();
        let f = front(&s, &t);
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].0, 1.0);
        assert!((f[0].1 - 0.2).abs() < 1e-12 && (f[1].1 - 0.05).abs() < 1e-12);
        assert_eq!(cheapest_within(&s, &t, 0.25).as_deref(), Some("a"));
        assert_eq!(cheapest_within(&s, &t, 0.10).as_deref(), Some("c"));
        assert_eq!(cheapest_within(&s, &t, 0.01).as_deref(), Some("r"));
    }
}
