//! The packet kernel against the scalar one, bit for bit (a child module of
//! `pairs`, kept in its own file).

use super::*;
use crate::solver::Solver;

/// What one pass over all chunks wrote, as bits, with the number of
/// bonds that broke and the friction loss.
struct PassBits {
    bits: Vec<u64>,
    broken: usize,
    friction_j: f64,
}

/// Run every chunk of the solver's current state through `f`, on copies
/// of the mutable state; return the bits of everything written.
fn run_all(s: &Solver, f: fn(&ParticleSet, &PairInput, &mut Chunk) -> PairStep) -> PassBits {
    let c = &s.contacts;
    let (mut out, mut shear, mut normal) = (c.out.clone(), c.shear_n.clone(), c.normal_n.clone());
    let mut recs = s.bonds.records.clone();
    let mut first = s.first.clone();
    let mut live = vec![crate::solver::live::ChunkLive::default(); s.links.chunk_count()];
    let inp = PairInput {
        pairs: &c.pairs,
        coefficients: c.coefficients(),
        geometry: &s.bonds.geometry,
        stiffness: &s.bonds.stiffness,
        shear_fraction: s.bonds.shear_fraction,
        bond_kind: &s.bonds.kind,
        strength: BondStrength::of_table(&s.table),
        links: &s.links,
        beta: s.table.moment_contribution,
        dt_s: s.dt_s,
        prefetch: true,
        reference: None,
        reach_m: 0.0,
    };
    let st = PairState {
        out: &mut out,
        first: &mut first,
        shear: &mut shear,
        normal: &mut normal,
        records: &mut recs,
        live: &mut live,
    };
    let mut bits = Vec::new();
    let (mut broken, mut friction_j) = (0, 0.0);
    for mut ch in split_chunks(&s.links, st) {
        let st = f(&s.particles, &inp, &mut ch);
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
    if !std::arch::is_x86_feature_detected!("avx2") {
        eprintln!("no AVX2 on this CPU: only the generic path exists");
        return;
    }
    // The AVX-512 build is compared too where the CPU has it.
    let wide = std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512vl");
    // Touching along x and y, 0.03 mm apart (bonded, open) along z.
    let mut s = crate::solver::test_scenes::bonded_lattice(14, 1.95e-3, 4e-5, 2.0, 7);
    assert!(s.links.chunk_particle.len() > 3, "several chunks");
    // Compare one pass of both kernels at several points of a run in
    // which bonds break, contacts slide and bonded pairs open.
    let (mut broken, mut sliding, mut open_bonds, mut skipped) = (0, 0, 0, 0);
    for _ in 0..8 {
        for _ in 0..15 {
            s.step().unwrap();
        }
        // The scalar kernel reads the stored geometry, the packet kernel
        // derives it from [R̄, k̄_n]: this compares those too.
        let generic = run_all(&s, chunk_body);
        let packet = run_all(&s, |p, i, c| unsafe { run_chunk_avx2(p, i, c) });
        assert!(generic.bits == packet.bits, "the kernels differ");
        if wide {
            // SAFETY: the CPU has AVX2, AVX-512F and AVX-512VL (checked above).
            let packet512 = run_all(&s, |p, i, c| unsafe { run_chunk_avx512(p, i, c) });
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
            .bonds
            .records
            .iter()
            .filter(|r| r.status == BondStatus::Intact)
            .filter(|r| {
                let [i, j] = r.ends.map(|e| e as usize);
                let p = &s.particles;
                (p.position_m[j] - p.position_m[i]).norm() > p.radius_m[i] + p.radius_m[j]
            })
            .count();
        // Pairs the packet kernel skips: apart, no intact bond, nothing held.
        let c = &s.contacts;
        skipped += (0..c.pairs.len())
            .filter(|&k| {
                let [i, j] = c.pairs[k].map(|e| e as usize);
                let p = &s.particles;
                let b = s.links.bond_of[k];
                let intact =
                    b != NO_BOND && s.bonds.records[b as usize].status == BondStatus::Intact;
                let apart =
                    (p.position_m[j] - p.position_m[i]).norm() > p.radius_m[i] + p.radius_m[j];
                apart && !intact && c.normal_n[k] == 0.0 && c.shear_n[k] == Vec3::ZERO
            })
            .count();
    }
    eprintln!(
        "compared passes (AVX-512 build too: {wide}): {broken} bonds broke, {sliding} with friction loss, {open_bonds} open bonded pairs, {skipped} skipped pairs"
    );
    assert!(
        broken > 0 && sliding > 0 && open_bonds > 0 && skipped > 0,
        "the state exercises every branch"
    );
}
