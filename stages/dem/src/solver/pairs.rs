//! The fused pair pass: one loop over the candidate pairs (the Verlet list
//! merged with the intact bonds) computes, per pair, the kinematics once and
//! from them the linear contact ([`super::contacts`]) and the parallel bond
//! ([`super::bonds`]), and writes one combined output per pair. The gather
//! then reads one output per neighbour instead of two.
//!
//! Layout: pairs are sorted `[i, j]` (i < j) and bonds are sorted by their
//! ends, so the bonds a chunk of pairs refers to form one contiguous range
//! of the bond records: each parallel chunk gets its own mutable slice of
//! records (no shared writes, no atomics). The pairs of particle i where it
//! is the first particle are the contiguous range `first_start[i]..first_start[i+1]`,
//! those where it is the second are listed in `second` in pair order, so a
//! gather visits them in pair order (second-side pairs, then first-side).
//!
//! Determinism: chunks of [`STEP_CHUNK`] pairs; per-chunk loss sums and
//! break lists are folded in chunk order.

use super::bonds::{bond_part, BondGeometry, BondPart, BondRecord, BondStatus};
use super::contacts::{contact_open, contact_part, PairGeometry, PairOut};
use super::par::STEP_CHUNK;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// "No bond" marker in [`PairLinks::bond_of`].
pub const NO_BOND: u32 = u32::MAX;

/// Index structures linking pairs, bonds and particles (rebuilt with the Verlet list).
#[derive(Debug, Clone, Default)]
pub struct PairLinks {
    /// Bond record index of each pair, or [`NO_BOND`].
    pub bond_of: Vec<u32>,
    /// Bond records of pair chunk c: `bond_split[c]..bond_split[c+1]`.
    pub bond_split: Vec<u32>,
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
        let chunks = pairs.len().div_ceil(STEP_CHUNK);
        let mut bond_split = Vec::with_capacity(chunks + 1);
        for c in 0..chunks {
            let first = pairs[c * STEP_CHUNK];
            bond_split.push(bonds.partition_point(|r| r.ends < first) as u32);
        }
        bond_split.push(bonds.len() as u32);
        if let Some(s) = bond_split.first_mut() {
            *s = 0;
        }
        let mut first_start = vec![0u32; n + 1];
        let mut second_start = vec![0u32; n + 1];
        for p in pairs {
            first_start[p[0] as usize + 1] += 1;
            second_start[p[1] as usize + 1] += 1;
        }
        for i in 0..n {
            first_start[i + 1] += first_start[i];
            second_start[i + 1] += second_start[i];
        }
        let mut fill = second_start.clone();
        let mut second = vec![0u32; pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            let j = p[1] as usize;
            second[fill[j] as usize] = k as u32;
            fill[j] += 1;
        }
        PairLinks {
            bond_of,
            bond_split,
            first_start,
            second_start,
            second,
        }
    }

    /// Sum the pair outputs on particle `i` into force `f` and torque `t`, in pair order.
    #[inline(always)]
    pub fn gather(&self, out: &[PairOut], i: usize, f: &mut Vec3, t: &mut Vec3) {
        let s = &self.second[self.second_start[i] as usize..self.second_start[i + 1] as usize];
        for &k in s {
            let o = &out[k as usize];
            *f += o.force_n;
            *t += o.torque_second;
        }
        for o in &out[self.first_start[i] as usize..self.first_start[i + 1] as usize] {
            *f -= o.force_n;
            *t += o.torque_first;
        }
    }
}

/// What the fused pass found in one step.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PairStep {
    /// Friction loss of the step, J.
    pub friction_j: f64,
    /// Strain energy of the bonds that broke in the step, J.
    pub broken_bond_j: f64,
    /// Bonds that broke in the step, in bond order.
    pub broken: Vec<u32>,
}

/// Mutable per-pair state the fused pass updates.
pub struct PairState<'a> {
    /// Per-pair output.
    pub out: &'a mut [PairOut],
    /// Contact shear history.
    pub shear: &'a mut [Vec3],
    /// Contact normal force.
    pub normal: &'a mut [f64],
    /// Bond records.
    pub records: &'a mut [BondRecord],
}

/// Constant inputs of the fused pass.
pub struct PairInput<'a> {
    /// Candidate pairs.
    pub pairs: &'a [[u32; 2]],
    /// Contact [k_n, k_s, μ] per pair.
    pub coefficients: &'a [[f64; 3]],
    /// Bond geometry per record.
    pub geometry: &'a [BondGeometry],
    /// Links.
    pub links: &'a PairLinks,
    /// Moment contribution β̄.
    pub beta: f64,
    /// Increment time step, s (0 on the first step).
    pub dt_s: f64,
}

/// One step of contacts and bonds over all pairs (see the module doc).
pub fn compute(p: &ParticleSet, inp: &PairInput, st: PairState) -> PairStep {
    let links = inp.links;
    // Split the records into the per-chunk ranges.
    let mut rest = st.records;
    let mut rec_chunks = Vec::with_capacity(links.bond_split.len());
    let mut at = 0u32;
    for w in links.bond_split.windows(2) {
        let (a, b) = std::mem::take(&mut rest).split_at_mut((w[1] - at) as usize);
        debug_assert_eq!(w[0], at);
        rec_chunks.push(a);
        rest = b;
        at = w[1];
    }
    let parts: Vec<PairStep> = st
        .out
        .par_chunks_mut(STEP_CHUNK)
        .zip(st.shear.par_chunks_mut(STEP_CHUNK))
        .zip(st.normal.par_chunks_mut(STEP_CHUNK))
        .zip(rec_chunks.into_par_iter())
        .enumerate()
        .map(|(c, (((out, shear), normal), recs))| {
            let base = c * STEP_CHUNK;
            let b0 = links.bond_split[c];
            let mut acc = PairStep::default();
            for (k, ((o, sh), fnorm)) in out
                .iter_mut()
                .zip(shear.iter_mut())
                .zip(normal.iter_mut())
                .enumerate()
            {
                let kk = base + k;
                let b = links.bond_of[kk];
                let bond = if b != NO_BOND {
                    let r = &mut recs[(b - b0) as usize];
                    (r.status == BondStatus::Intact).then_some((r, b))
                } else {
                    None
                };
                one_pair(p, inp, kk, bond, o, sh, fnorm, &mut acc);
            }
            acc
        })
        .collect();
    let mut total = PairStep::default();
    for part in parts {
        total.friction_j += part.friction_j;
        total.broken_bond_j += part.broken_bond_j;
        total.broken.extend(part.broken);
    }
    total
}

/// Contact and (intact) bond of pair `k`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn one_pair(
    p: &ParticleSet,
    inp: &PairInput,
    k: usize,
    bond: Option<(&mut BondRecord, u32)>,
    out: &mut PairOut,
    shear: &mut Vec3,
    fnorm: &mut f64,
    acc: &mut PairStep,
) {
    let [i, j] = inp.pairs[k];
    let (i, j) = (i as usize, j as usize);
    let d = p.position_m[j] - p.position_m[i];
    let d2 = d.norm2();
    let rr = p.radius_m[i] + p.radius_m[j];
    let touching = d2 < rr * rr && d2 != 0.0;
    let coef = &inp.coefficients[k];
    if !touching && bond.is_none() {
        if *fnorm != 0.0 || *shear != Vec3::ZERO {
            contact_open(coef, shear, fnorm, &mut acc.friction_j);
            *out = PairOut::default();
        }
        return;
    }
    let g = PairGeometry::new(p, i, j, d, d2);
    let mut f = if touching {
        contact_part(&g, coef, inp.dt_s, shear, fnorm, &mut acc.friction_j)
    } else {
        contact_open(coef, shear, fnorm, &mut acc.friction_j);
        Vec3::ZERO
    };
    let mut m = Vec3::ZERO;
    if let Some((rec, b)) = bond {
        let dth = (p.angular_velocity_rad_per_s[j] - p.angular_velocity_rad_per_s[i]) * inp.dt_s;
        match bond_part(rec, &inp.geometry[b as usize], inp.beta, &g, dth, inp.dt_s) {
            BondPart::Carries(fb, mb) => {
                f += fb;
                m = mb;
            }
            BondPart::Broke(e) => {
                acc.broken_bond_j += e;
                acc.broken.push(b);
            }
        }
    }
    *out = PairOut {
        force_n: f,
        torque_first: g.ai.cross(-f) - m,
        torque_second: g.aj.cross(f) + m,
    };
}
