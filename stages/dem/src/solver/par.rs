//! Deterministic parallel helpers: fixed-size chunks, reduced in index order,
//! so that a sum has the same bits at any thread count.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Chunk length of every deterministic reduction (independent of thread count).
pub const CHUNK: usize = 2048;

/// Chunk length of the per-step force and integration passes (fixed, so the
/// per-step loss sums they return are thread-count independent).
pub const STEP_CHUNK: usize = 1024;

/// Σ_{i<n} f(i), summed sequentially inside fixed chunks, chunks summed in order.
pub fn det_sum<F: Fn(usize) -> f64 + Sync>(n: usize, f: F) -> f64 {
    let parts: Vec<f64> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut s = 0.0;
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                s += f(i);
            }
            s
        })
        .collect();
    parts.iter().sum()
}

/// max_{i<n} f(i) (max is exact, so any order gives the same bits); 0 when n = 0.
pub fn det_max<F: Fn(usize) -> f64 + Sync>(n: usize, f: F) -> f64 {
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(&f)
        .reduce(|| 0.0, f64::max)
}

/// Offsets of a compressed row layout over `n` particles: `start[i]` is
/// how many of `particles` are below `i`, so particle `i` owns
/// `start[i]..start[i+1]` (length n + 1).
pub fn prefix_counts(n: usize, particles: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut start = vec![0u32; n + 1];
    for i in particles {
        start[i as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    start
}

/// Compressed adjacency: for each particle, the pairs it belongs to, in pair order.
/// Entry `e` encodes pair `e >> 1` and side `e & 1` (0 = first particle, 1 = second).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Adjacency {
    /// `start[i]..start[i+1]` indexes `entries` for particle `i`.
    pub start: Vec<u32>,
    /// Encoded (pair, side) entries.
    pub entries: Vec<u32>,
}

impl Adjacency {
    /// Build from a pair list over `n` particles (sequential: the fill order is the pair order).
    pub fn build(n: usize, pairs: &[[u32; 2]]) -> Self {
        let start = prefix_counts(n, pairs.iter().flatten().copied());
        let mut fill = start.clone();
        let mut entries = vec![0u32; 2 * pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            for (side, &i) in p.iter().enumerate() {
                let i = i as usize;
                entries[fill[i] as usize] = ((k as u32) << 1) | side as u32;
                fill[i] += 1;
            }
        }
        Adjacency { start, entries }
    }

    /// The entries of particle `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.entries[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn det_sum_is_thread_count_independent() {
        let f = |i: usize| ((i as f64) * 0.37).sin() * 1e-3 + 1.0 / (1.0 + i as f64);
        let run = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| det_sum(100_000, f))
        };
        let a = run(1);
        assert_eq!(a.to_bits(), run(2).to_bits());
        assert_eq!(a.to_bits(), run(4).to_bits());
    }

    #[test]
    fn adjacency_lists_pairs_in_order() {
        let a = Adjacency::build(3, &[[0, 1], [0, 2], [1, 2]]);
        assert_eq!(a.of(0), &[0, 2]);
        assert_eq!(a.of(1), &[1, 4]);
        assert_eq!(a.of(2), &[3, 5]);
    }
}
