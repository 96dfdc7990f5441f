//! The packet kernel against the scalar one, bit for bit, one pass at a
//! time over every chunk.

use super::bonds::{BondStatus, BondStrength};
use super::pair_chunks::{split_chunks, Chunk, PairInput, PairState, PairStep};
use super::pair_links::NO_BOND;
use super::pair_scalar::chunk_body;
use super::simd::{self, ChunkLive, Packet};
use super::step::Solver;
use super::test_scenes::bonded_lattice;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;

/// A kernel run on one chunk.
type ChunkKernel<'k> = &'k dyn Fn(&ParticleSet, &PairInput, &mut Chunk, &mut ChunkLive) -> PairStep;

/// What one pass over all chunks wrote, as bits, with the number of
/// bonds that broke and the friction loss.
struct PassBits {
    bits: Vec<u64>,
    broken: usize,
    friction_j: f64,
}

/// Run every chunk of the solver's current state through `f`, on copies
/// of the mutable state; return the bits of everything written.
fn run_all(s: &Solver, f: ChunkKernel) -> PassBits {
    let (st, links) = (&s.state, &s.scratch.links);
    let c = &st.contacts;
    let (mut out, mut shear, mut normal) = (c.out.clone(), c.shear_n.clone(), c.normal_n.clone());
    let mut recs = st.bonds.records.clone();
    let mut first = st.first_side.clone();
    let mut live = vec![ChunkLive::default(); links.chunk_count()];
    let inp = PairInput {
        pairs: &c.pairs,
        coefficients: c.coefficients(),
        geometry: &st.bonds.geometry,
        stiffness: &st.bonds.stiffness,
        shear_fraction: st.bonds.shear_fraction,
        bond_kind: &st.bonds.kind,
        strength: BondStrength::of_table(&st.table),
        links,
        beta: st.table.moment_contribution,
        dt_s: st.dt_s,
        prefetch: true,
        reference: None,
        reach_m: 0.0,
    };
    let st = PairState {
        out: &mut out,
        first_side: &mut first,
        shear: &mut shear,
        normal: &mut normal,
        records: &mut recs,
    };
    let mut bits = Vec::new();
    let (mut broken, mut friction_j) = (0, 0.0);
    for (mut ch, live) in split_chunks(links, st).into_iter().zip(&mut live) {
        let st = f(&s.state.particles, &inp, &mut ch, live);
        bits.push(st.friction_j.to_bits());
        bits.push(st.broken_bond_j.to_bits());
        bits.extend(st.broken.iter().map(|&b| b as u64));
        broken += st.broken.len();
        friction_j += st.friction_j;
    }
    let v3 = |v: Vec3| [v.x, v.y, v.z].map(f64::to_bits);
    for o in &out {
        bits.extend(v3(o.force()).into_iter().chain(v3(o.torque())));
    }
    for (v, n) in shear.iter().zip(&normal) {
        bits.extend(v3(*v).into_iter().chain([n.to_bits()]));
    }
    for fi in &first {
        bits.extend(v3(fi[0]).into_iter().chain(v3(fi[1])));
    }
    for r in &recs {
        bits.extend([r.normal_force_n, r.twist_moment_n_m].map(f64::to_bits));
        bits.extend(
            v3(r.shear_force_n)
                .into_iter()
                .chain(v3(r.bending_moment_n_m)),
        );
        bits.push(r.status as u64);
    }
    PassBits {
        bits,
        broken,
        friction_j,
    }
}

#[test]
fn packet_and_scalar_kernels_give_the_same_bits() {
    let Some(avx2) = Packet::avx2() else {
        eprintln!("no AVX2 on this CPU: only the scalar kernel exists");
        return;
    };
    // The AVX-512 build is compared too where the CPU has it.
    let wide = Packet::avx512();
    // Touching along x and y, 0.03 mm apart (bonded, open) along z.
    let mut s = bonded_lattice(14, 1.95e-3, 4e-5, 2.0, 7);
    assert!(s.scratch.links.chunk_particle.len() > 3, "several chunks");
    // Compare one pass of both kernels at several points of a run in
    // which bonds break, contacts slide and bonded pairs open.
    let (mut broken, mut sliding, mut open_bonds, mut skipped) = (0, 0, 0, 0);
    for _ in 0..8 {
        for _ in 0..15 {
            s.step().unwrap();
        }
        // The scalar kernel reads the stored geometry, the packet kernel
        // derives it from [R̄, k̄_n]: this compares those too.
        let generic = run_all(&s, &|p, i, c, _| chunk_body(p, i, c));
        let packet = run_all(&s, &|p, i, c, l| simd::pair_chunk(avx2, p, i, c, l));
        assert!(generic.bits == packet.bits, "the kernels differ");
        if let Some(avx512) = wide {
            let packet512 = run_all(&s, &|p, i, c, l| simd::pair_chunk(avx512, p, i, c, l));
            assert!(
                generic.bits == packet512.bits,
                "the AVX-512 build of the packet kernel differs"
            );
            assert_eq!(generic.broken, packet512.broken);
            assert_eq!(generic.friction_j.to_bits(), packet512.friction_j.to_bits());
        }
        broken += generic.broken;
        sliding += (generic.friction_j > 0.0) as usize;
        open_bonds += s
            .state
            .bonds
            .records
            .iter()
            .filter(|r| r.status == BondStatus::Intact)
            .filter(|r| {
                let [i, j] = r.ends.map(|e| e as usize);
                let p = &s.state.particles;
                (p.position_m[j] - p.position_m[i]).norm() > p.radius_m[i] + p.radius_m[j]
            })
            .count();
        // Pairs the packet kernel skips: apart, no intact bond, nothing held.
        let c = &s.state.contacts;
        skipped += (0..c.pairs.len())
            .filter(|&k| {
                let [i, j] = c.pairs[k].map(|e| e as usize);
                let p = &s.state.particles;
                let b = s.scratch.links.bond_of[k];
                let intact =
                    b != NO_BOND && s.state.bonds.records[b as usize].status == BondStatus::Intact;
                let apart =
                    (p.position_m[j] - p.position_m[i]).norm() > p.radius_m[i] + p.radius_m[j];
                apart && !intact && c.normal_n[k] == 0.0 && c.shear_n[k] == Vec3::ZERO
            })
            .count();
    }
    eprintln!(
        "compared passes (AVX-512 build too: {}): {broken} bonds broke, {sliding} with friction loss, {open_bonds} open bonded pairs, {skipped} skipped pairs",
        wide.is_some()
    );
    assert!(
        broken > 0 && sliding > 0 && open_bonds > 0 && skipped > 0,
        "the state exercises every branch"
    );
}
