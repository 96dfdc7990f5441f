//! The vector integrate update against the scalar one, bit for bit (a child
//! module of `integrate`, kept in its own file).

use super::*;
use crate::solver::pair_links::PairLinks;
use crate::solver::side_out::SideOut;
use crate::solver::simd::Packet;
use crate::solver::test_rng::Lcg;

/// A random vector; some components exactly +0 or −0 (the damping
/// sign's edge), some near ±f64::MAX when `wild` (sums overflow).
fn vec(rng: &mut Lcg, scale: f64, wild: bool) -> Vec3 {
    let mut c = || {
        let u = rng.next();
        match (u * 10.0) as u32 {
            0 => 0.0,
            1 => -0.0,
            2 if wild => f64::MAX * (4.0 * u - 0.9),
            _ => scale * (rng.next() - 0.5),
        }
    };
    Vec3::new(c(), c(), c())
}

/// Run the scalar and the vector update on the same random state;
/// return both results as bits.
fn both(build: Packet, seed: u64, wild: bool) -> [Vec<u64>; 2] {
    let mut rng = Lcg(seed);
    let n = 300;
    let mut pairs = Vec::new();
    for i in 0..n as u32 {
        for _ in 0..4 {
            let j = i + 1 + (rng.next() * 12.0) as u32;
            if j < n as u32 {
                pairs.push([i, j]);
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let links = PairLinks::build(n, &pairs, &[]);
    let outs: Vec<SideOut> = (0..pairs.len())
        .map(|_| {
            let f = vec(&mut rng, 10.0, wild);
            SideOut::new(f, vec(&mut rng, 1e-3, wild))
        })
        .collect();
    let firsts: Vec<[Vec3; 2]> = (0..n)
        .map(|_| [vec(&mut rng, 10.0, wild), vec(&mut rng, 1e-3, false)])
        .collect();
    let ext: Vec<Vec3> = (0..n).map(|_| vec(&mut rng, 1.0, false)).collect();
    let mass: Vec<f64> = (0..n).map(|_| 1e-5 * (1.0 + rng.next())).collect();
    let rref: Vec<f64> = (0..n).map(|_| 1e-3 * (0.5 + rng.next())).collect();
    let mfac: Vec<f64> = (0..n).map(|_| 1.0 + 10.0 * rng.next()).collect();
    let x0: Vec<Vec3> = (0..n).map(|_| vec(&mut rng, 0.05, false)).collect();
    let v0: Vec<Vec3> = (0..n).map(|_| vec(&mut rng, 1.0, false)).collect();
    let w0: Vec<Vec3> = (0..n).map(|_| vec(&mut rng, 100.0, false)).collect();
    let xref: Vec<Vec3> = x0.iter().map(|x| *x + vec(&mut rng, 1e-4, false)).collect();
    let inp = IntegrateInput {
        pairs: (&links, &outs, &firsts),
        wall_force_n: &ext,
        dt_s: 1e-7,
        damping: 0.7,
        // Tight enough that some particles are outside.
        domain: (Vec3::new(-0.02, -0.03, -0.03), Vec3::new(0.03, 0.02, 0.03)),
        mass_factor: &mfac,
        verlet_ref: &xref,
        prefetch: true,
    };
    let sh = Shared {
        inp: &inp,
        mass: &mass,
        rref: &rref,
        mfac: &mfac,
        ext: &ext,
        firsts: &firsts,
        xref: Some(&xref),
    };
    let run = |vector: Option<Packet>| {
        let (mut x, mut v, mut w) = (x0.clone(), v0.clone(), w0.clone());
        let ch = ChunkState {
            base: 0,
            x: &mut x,
            v: &mut v,
            w: &mut w,
        };
        let flags = match vector {
            Some(build) => simd::advance_chunk(build, &sh, ch),
            None => advance_scalar(&sh, ch),
        };
        let mut bits = vec![
            flags.damping_translational_j.to_bits(),
            flags.damping_rotational_j.to_bits(),
            flags.moved2_m2.to_bits(),
            flags.not_finite as u64,
            flags.left_domain as u64,
        ];
        for a in [&x, &v, &w] {
            bits.extend(a.iter().flat_map(|p| [p.x, p.y, p.z]).map(f64::to_bits));
        }
        bits
    };
    [run(None), run(Some(build))]
}

#[test]
fn vector_update_has_the_scalar_bits() {
    let Some(build) = Packet::avx2() else {
        eprintln!("no AVX2 on this CPU: only the scalar update runs");
        return;
    };
    for seed in 1..6 {
        let [s, v] = both(build, seed, false);
        assert_eq!(s, v, "seed {seed}");
        assert_eq!(s[4], 1, "some particle outside the domain (seed {seed})");
    }
    // Forces near f64::MAX (±inf once stored as f32 outputs): velocities
    // overflow to ±inf or NaN, which both forms flag as not finite. Every
    // finite value and infinity has the same bits; a NaN's sign may
    // differ (the stage stops on it, so no artifact holds one).
    let [s, v] = both(build, 9, true);
    let nan_free = |b: &[u64]| -> Vec<u64> {
        let canonical = f64::NAN.to_bits();
        b.iter()
            .map(|&w| {
                if f64::from_bits(w).is_nan() {
                    canonical
                } else {
                    w
                }
            })
            .collect()
    };
    assert!(
        s.iter().any(|&w| f64::from_bits(w).is_nan()),
        "the wild case makes NaN"
    );
    assert_eq!(nan_free(&s), nan_free(&v));
    assert_eq!(s[3], 1, "overflow flagged as not finite");
}
