//! The index structures linking pairs, bonds and particles, rebuilt with the
//! Verlet list: each pair's bond, the chunks of whole first particles, and
//! each particle's pairs as first and as second particle (the layout note
//! of [`super::pairs`]).

use super::bonds::{BondRecord, BondStatus};
use super::par::{prefix_counts, STEP_CHUNK};
use super::side_out::SideOut;
use crate::vec3::Vec3;

/// "No bond" marker in [`PairLinks::bond_of`].
pub const NO_BOND: u32 = u32::MAX;

/// Index structures linking pairs, bonds and particles (rebuilt with the Verlet list).
#[derive(Debug, Clone, Default)]
pub struct PairLinks {
    /// Bond record index of each pair, or [`NO_BOND`].
    pub bond_of: Vec<u32>,
    /// First particles of chunk c: `chunk_particle[c]..chunk_particle[c+1]`.
    pub chunk_particle: Vec<u32>,
    /// Bond records of chunk c: `chunk_bond[c]..chunk_bond[c+1]`.
    pub chunk_bond: Vec<u32>,
    /// Pairs with particle i first: `first_start[i]..first_start[i+1]`.
    pub first_start: Vec<u32>,
    /// Pairs with particle i second: `second[second_start[i]..second_start[i+1]]`.
    pub second_start: Vec<u32>,
    /// Pair indices, grouped by second particle, in pair order.
    pub second: Vec<u32>,
}

/// Merge the sorted Verlet pairs with the ends of the intact bonds (sorted), without duplicates.
pub fn merge_bond_pairs(verlet: &[[u32; 2]], bonds: &[BondRecord]) -> Vec<[u32; 2]> {
    let mut out = Vec::with_capacity(verlet.len() + bonds.len() / 8);
    let mut b = bonds
        .iter()
        .filter(|r| r.status == BondStatus::Intact)
        .map(|r| r.ends)
        .peekable();
    for &p in verlet {
        while let Some(&e) = b.peek() {
            if e < p {
                out.push(e);
                b.next();
            } else {
                if e == p {
                    b.next();
                }
                break;
            }
        }
        out.push(p);
    }
    out.extend(b);
    out
}

impl PairLinks {
    /// Build for sorted `pairs` over `n` particles and bond records sorted by ends.
    pub fn build(n: usize, pairs: &[[u32; 2]], bonds: &[BondRecord]) -> Self {
        let mut bond_of = vec![NO_BOND; pairs.len()];
        let mut k = 0;
        for (b, r) in bonds.iter().enumerate() {
            while k < pairs.len() && pairs[k] < r.ends {
                k += 1;
            }
            if k < pairs.len() && pairs[k] == r.ends {
                bond_of[k] = b as u32;
            }
        }
        let first_start = prefix_counts(n, pairs.iter().map(|p| p[0]));
        let second_start = prefix_counts(n, pairs.iter().map(|p| p[1]));
        let mut chunk_particle = vec![0u32];
        let mut last = 0u32;
        for i in 0..n {
            if first_start[i + 1] - first_start[last as usize] >= STEP_CHUNK as u32 {
                last = i as u32 + 1;
                chunk_particle.push(last);
            }
        }
        if last as usize != n {
            chunk_particle.push(n as u32);
        }
        let chunk_bond = chunk_particle
            .iter()
            .enumerate()
            .map(|(c, &i)| match c {
                0 => 0,
                _ if i as usize == n => bonds.len() as u32,
                _ => bonds.partition_point(|r| r.ends[0] < i) as u32,
            })
            .collect();
        let mut fill = second_start.clone();
        let mut second = vec![0u32; pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            let j = p[1] as usize;
            second[fill[j] as usize] = k as u32;
            fill[j] += 1;
        }
        PairLinks {
            bond_of,
            chunk_particle,
            chunk_bond,
            first_start,
            second_start,
            second,
        }
    }

    /// Number of chunks.
    pub fn chunk_count(&self) -> usize {
        self.chunk_particle.len().saturating_sub(1)
    }

    /// Sum the second-side outputs on particle `i` into force `f` and
    /// torque `t` (in pair order), then add its first-side sums `first`.
    #[inline(always)]
    pub fn gather(&self, out: &[SideOut], first: &[Vec3; 2], i: usize, f: &mut Vec3, t: &mut Vec3) {
        let s = &self.second[self.second_start[i] as usize..self.second_start[i + 1] as usize];
        for &k in s {
            let o = &out[k as usize];
            *f += o.force();
            *t += o.torque();
        }
        *f += first[0];
        *t += first[1];
    }
}
