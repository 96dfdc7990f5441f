//! The pair law one pair at a time: the scalar kernel of the fused pair
//! pass ([`chunk_body`]) and [`one_pair`], which the packet kernel
//! ([`super::simd`]) also runs on the pairs its lanes do not take.

use super::bonds::{bond_part, BondPart, BondRecord, BondStatus};
use super::contacts::{contact_open, contact_part, Kin, PairGeometry};
use super::pair_chunks::{Chunk, ChunkPairs, ChunkRange, PairInput, PairStep};
use super::pair_links::NO_BOND;
use super::side_out::{holds_force, SideOut};
use crate::particles::ParticleSet;
use crate::vec3::Vec3;

/// All pairs of the chunk's first particles, in pair order.
///
/// NOTE: the arrays are re-sliced to the lengths the loop indexes them with
/// (pair arrays to the chunk's pairs, particle arrays to one length, see
/// [`Kin`]), so the compiler drops most bounds checks; same operations.
#[inline(always)]
pub(super) fn chunk_body(p: &ParticleSet, inp: &PairInput, ch: &mut Chunk) -> PairStep {
    let ChunkRange { pa, pb, k0, k1, b0 } = ChunkRange::of(inp.links, ch.c);
    let b0 = b0 as u32;
    let kin = Kin::new(p);
    let ChunkPairs {
        ends: pairs,
        coefficients,
        bond_of,
    } = ChunkPairs::of(inp, k0, k1);
    let np = k1 - k0;
    let (out, shear, normal) = (&mut ch.out[..np], &mut ch.shear[..np], &mut ch.normal[..np]);
    let starts = &inp.links.first_start[pa..pb + 1];
    let mut acc = PairStep::default();
    for (w, fi) in starts.windows(2).zip(ch.first_side.iter_mut()) {
        let (mut f, mut t) = (Vec3::ZERO, Vec3::ZERO);
        for kl in w[0] as usize - k0..w[1] as usize - k0 {
            let b = bond_of[kl];
            let has_record = b != NO_BOND;
            let bond = if has_record {
                let r = &mut ch.recs[(b - b0) as usize];
                (r.status == BondStatus::Intact).then_some((r, b))
            } else {
                None
            };
            let pair = PairRef {
                ends: pairs[kl],
                coef: &coefficients.get(kl),
            };
            if let Some((fk, tk)) = one_pair(
                &kin,
                inp,
                pair,
                bond,
                has_record,
                (&mut out[kl], &mut shear[kl], &mut normal[kl]),
                &mut acc,
            ) {
                f -= fk;
                t += tk;
            }
        }
        *fi = [f, t];
    }
    acc
}

/// The constant inputs of one pair.
#[derive(Clone, Copy)]
pub(super) struct PairRef<'a> {
    pub ends: [u32; 2],
    pub coef: &'a [f64; 3],
}

/// Contact and (intact) bond of `pair`: writes the second-side output and
/// returns the force on the second particle and the torque on the first
/// (None when the pair carries nothing).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn one_pair(
    p: &Kin,
    inp: &PairInput,
    pair: PairRef,
    bond: Option<(&mut BondRecord, u32)>,
    has_record: bool,
    (out, shear, fnorm): (&mut SideOut, &mut Vec3, &mut f64),
    acc: &mut PairStep,
) -> Option<(Vec3, Vec3)> {
    let [i, j] = pair.ends;
    let (i, j) = (i as usize, j as usize);
    let d = p.x[j] - p.x[i];
    let d2 = d.norm2();
    let rr = p.r[i] + p.r[j];
    let touching = d2 < rr * rr && d2 != 0.0;
    let coef = pair.coef;
    if !touching && bond.is_none() {
        // A pair without a bond record carries something only if it touched
        // in the last step; one with a (broken) record may still hold the
        // bond's last output (a status set from outside the pass).
        if holds_force(*fnorm, *shear, out, has_record) {
            contact_open(coef, shear, fnorm, &mut acc.friction_j);
            *out = SideOut::default();
        }
        return None;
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
        let dth = (p.w[j] - p.w[i]) * inp.dt_s;
        let gs = (
            &inp.geometry[b as usize],
            &inp.strength[inp.bond_kind[b as usize] as usize],
        );
        match bond_part(rec, gs, inp.beta, &g, dth, inp.dt_s) {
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
    let f = f.round_f32();
    let o = g.output(f, m);
    *out = SideOut::new(f, o.torque_second);
    Some((f, o.torque_first))
}
