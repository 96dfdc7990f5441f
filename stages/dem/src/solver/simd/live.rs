//! The live pairs of a chunk, kept across steps: the packet kernel's list of
//! the pairs that carry or drop something this step ([`ChunkLive::live`]).
//!
//! A full scan tests every pair of the chunk: an intact bond, touching, or
//! holding a force or shear spring from the last step (or, with a bond
//! record, a bond output). That costs about a tenth of the step, most of it
//! on the intact bonds, which are live at every step, and on pairs far apart.
//! So the scan's result is kept per chunk:
//! - the intact bonds (the packet kernel rechecks each one's status where it
//!   reads the record anyway, and takes a changed one to the scalar law,
//!   which reads the status);
//! - every other pair, with a bound on its surface gap: its gap in the
//!   Verlet list's reference state minus a rounding margin, or −∞ for a
//!   pair with a bond record (always tested, so a status set from outside
//!   is seen).
//!
//! A pair's gap can close by at most 2·(d + g) since the reference state,
//! with d the largest centre displacement and g the largest radius growth
//! (the Verlet list's rule, [`crate::solver::neighbours`]). With `reach` the largest
//! 2·(d + g) of any step since the reference, a pair whose bound is at least
//! `reach` has touched at no step since, so it holds nothing and is apart
//! now: it is skipped untested. The others get the scan's full test. So the
//! list is the one a full scan gives, entry for entry, and the pass's bits
//! do not change (a test in `solver/mod.rs` steps a solver with the kept
//! lists against one that rescans every step).
//!
//! A kept list is dropped, and the chunk rescanned at the next step, when a
//! bond of the chunk breaks or an intact bond's status is found changed; a
//! pair with a record found intact again is rescanned at once; all lists
//! go when the Verlet list is rebuilt (which also follows every external
//! change of the state).

use super::prefetch::prefetch;
use crate::solver::bonds::{BondRecord, BondStatus};
use crate::solver::contacts::Kin;
use crate::solver::pair_links::NO_BOND;
use crate::solver::side_out::{holds_force, SideOut};
use crate::vec3::Vec3;
use std::borrow::Cow;

/// Marks, in a live-pair entry, a pair with an intact bond (the rest of the
/// entry is the chunk-local pair index).
pub const INTACT: u32 = 1 << 31;

/// How many pairs ahead a full scan prefetches the second particles' positions.
const SCAN_AHEAD: usize = 16;

/// Relative rounding margin of a gap bound (of R_i + R_j): far above the
/// rounding of the gap and of the touching test (~1e-16 relative).
const GAP_MARGIN: f64 = 1e-9;

/// One chunk's kept scan.
#[derive(Debug, Clone, Default)]
pub struct ChunkLive {
    /// The lists below hold this chunk's last full scan.
    valid: bool,
    /// Live entries of the intact bonds, in pair order.
    intact: Vec<u32>,
    /// The other pairs (chunk-local, in pair order).
    others: Vec<u32>,
    /// Their gap bounds, m (the module note).
    others_gap: Vec<f64>,
}

/// What a scan of one chunk reads (chunk-local pair arrays, all as long as
/// `ends`).
pub(super) struct ScanInput<'a> {
    /// Particle kinematics.
    pub kin: &'a Kin<'a>,
    /// Pair ends.
    pub ends: &'a [[u32; 2]],
    /// Bond record of each pair, or [`NO_BOND`].
    pub bond_of: &'a [u32],
    /// The chunk's bond records (the first is record `b0`).
    pub recs: &'a [BondRecord],
    /// Index of the chunk's first bond record.
    pub b0: usize,
    /// Held normal force, N, per pair.
    pub normal: &'a [f64],
    /// Held shear spring, N, per pair.
    pub shear: &'a [Vec3],
    /// Last output per pair.
    pub out: &'a [SideOut],
    /// Prefetch the second particles' positions.
    pub hint: bool,
    /// The Verlet list's reference positions, m, and radii, m (None: every
    /// pair without an intact bond is tested at every step).
    pub reference: Option<(&'a [Vec3], &'a [f64])>,
    /// Largest gap closure since the reference state, m (the module note).
    pub reach_m: f64,
}

impl ScanInput<'_> {
    /// Pair `k` touches: the packet's operations, so a pair is skipped only
    /// where the packet would find it apart.
    #[inline(always)]
    fn touching(&self, k: usize) -> bool {
        let e = self.ends[k];
        let (i, j) = (e[0] as usize, e[1] as usize);
        let d2 = (self.kin.x[j] - self.kin.x[i]).norm2();
        let rr = self.kin.r[i] + self.kin.r[j];
        d2 < rr * rr && d2 != 0.0
    }

    /// Pair `k` (without an intact bond) touches or holds something.
    #[inline(always)]
    fn live_other(&self, k: usize, has_record: bool) -> bool {
        self.touching(k) || holds_force(self.normal[k], self.shear[k], &self.out[k], has_record)
    }

    /// Bound on pair `k`'s gap for the kept list, m (the module note).
    fn gap_bound(&self, k: usize, has_record: bool) -> f64 {
        match (self.reference, has_record) {
            (Some((x, r)), false) => {
                let e = self.ends[k];
                let (i, j) = (e[0] as usize, e[1] as usize);
                let rr = r[i] + r[j];
                (x[j] - x[i]).norm() - rr - GAP_MARGIN * rr
            }
            _ => f64::NEG_INFINITY,
        }
    }
}

impl ChunkLive {
    /// Forget the kept scan (the next [`Self::live`] rescans).
    pub fn forget(&mut self) {
        self.valid = false;
    }

    /// True while the lists hold a scan (for tests).
    #[cfg(test)]
    pub(crate) fn is_kept(&self) -> bool {
        self.valid
    }

    /// Kept pairs a step with gap closure `reach_m` skips untested (for tests).
    #[cfg(test)]
    pub(crate) fn skipped(&self, reach_m: f64) -> usize {
        match self.valid {
            true => self.others_gap.iter().filter(|&&g| g >= reach_m).count(),
            false => 0,
        }
    }

    /// The chunk's live entries this step, in pair order: from the kept
    /// scan where it still holds, else from a full scan (which is kept).
    pub(super) fn live<'s>(&'s mut self, inp: &ScanInput) -> Cow<'s, [u32]> {
        assert!(
            inp.ends.len() < INTACT as usize,
            "pair pass: chunk too large"
        );
        if self.valid {
            if let Some(extra) = self.others_live(inp) {
                return match extra.is_empty() {
                    true => Cow::Borrowed(&self.intact),
                    false => Cow::Owned(merge(&self.intact, &extra)),
                };
            }
        }
        Cow::Owned(self.scan(inp))
    }

    /// The live pairs among the others, or None when the kept scan no
    /// longer holds (a pair with a record is intact).
    fn others_live(&self, inp: &ScanInput) -> Option<Vec<u32>> {
        let mut extra = Vec::new();
        for (&k, &gap) in self.others.iter().zip(&self.others_gap) {
            if gap >= inp.reach_m {
                continue;
            }
            let k = k as usize;
            let b = inp.bond_of[k];
            let has_record = b != NO_BOND;
            if has_record && inp.recs[b as usize - inp.b0].status == BondStatus::Intact {
                return None;
            }
            if inp.live_other(k, has_record) {
                extra.push(k as u32);
            }
        }
        Some(extra)
    }

    /// Test every pair of the chunk; keep the result and return the live entries.
    fn scan(&mut self, inp: &ScanInput) -> Vec<u32> {
        let n = inp.ends.len();
        let mut live = Vec::with_capacity(n);
        self.intact.clear();
        self.others.clear();
        self.others_gap.clear();
        for (k, &b) in inp.bond_of.iter().enumerate().take(n) {
            if inp.hint {
                if let Some(a) = inp.ends.get(k + SCAN_AHEAD) {
                    prefetch(&inp.kin.x[a[1] as usize]);
                }
            }
            let has_record = b != NO_BOND;
            let rec = b.wrapping_sub(inp.b0 as u32);
            if has_record && inp.recs[rec as usize].status == BondStatus::Intact {
                live.push(k as u32 | INTACT);
                self.intact.push(k as u32 | INTACT);
                continue;
            }
            if inp.live_other(k, has_record) {
                live.push(k as u32);
            }
            self.others.push(k as u32);
            self.others_gap.push(inp.gap_bound(k, has_record));
        }
        self.valid = true;
        live
    }
}

/// The entries of `a` and `b` (each in pair order, no pair in both) in pair order.
fn merge(a: &[u32], b: &[u32]) -> Vec<u32> {
    let key = |e: u32| e & !INTACT;
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if key(a[i]) < key(b[j]) {
            out.push(a[i]);
            i += 1;
        } else {
            out.push(b[j]);
            j += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_pair_order_and_marks() {
        let a = [1 | INTACT, 4 | INTACT, 9 | INTACT];
        let b = [0, 5, 6, 12];
        assert_eq!(
            merge(&a, &b),
            vec![0, 1 | INTACT, 4 | INTACT, 5, 6, 9 | INTACT, 12]
        );
        assert_eq!(merge(&[], &b), b.to_vec());
        assert_eq!(merge(&a, &[]), a.to_vec());
    }
}
