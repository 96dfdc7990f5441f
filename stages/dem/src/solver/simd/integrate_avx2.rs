//! The integrate pass's particle update ([`crate::solver::integrate`]) with
//! each vector in one 256-bit register (x, y, z in lanes 0–2, lane 3 zero),
//! for CPUs with AVX2.
//!
//! Every lane does the scalar update's IEEE operation on its component, in
//! the scalar order (the dot products summed x, then y, then z, as
//! [`Vec3::dot`]), so the update gives the scalar bits (the test in
//! `integrate_tests.rs`). A vector is loaded with a masked load (lane 3 is
//! never read) and stored as two f64 then one.
//!
//! NOTE: every function here is `#[inline(always)]` into [`advance_chunk`],
//! which is compiled with AVX2 and reached only after a run-time check
//! ([`super::Packet`]), so AVX is available wherever the intrinsics run.

use super::prefetch::prefetch_gather;
use crate::solver::leapfrog::{ChunkState, IntegrateFlags, Shared, GATHER_AHEAD};
use crate::solver::side_out::SideOut;
use crate::vec3::Vec3;
use std::arch::x86_64::*;

/// The lanes of a [`Vec3`] (0–2).
#[inline(always)]
fn mask3() -> __m256i {
    // SAFETY: AVX is available wherever this is reached (the module note).
    unsafe { _mm256_set_epi64x(0, -1, -1, -1) }
}

/// Load a vector (lane 3 zero).
#[inline(always)]
fn load(v: &Vec3) -> __m256d {
    // SAFETY: a masked load reads lanes 0–2 only: the three f64 of `*v`
    // (`Vec3` is repr(C)).
    unsafe { _mm256_maskload_pd((v as *const Vec3).cast::<f64>(), mask3()) }
}

/// An output's force and torque as f64 (exact; lane 3 zero).
///
/// # Safety
/// AVX2 (the caller's target feature). The loads read the 24 B of `*o`
/// only: 8 B and 4 B for each vector.
#[inline(always)]
unsafe fn load_out(o: &SideOut) -> (__m256d, __m256d) {
    let p = (o as *const SideOut).cast::<f32>();
    let f = _mm_castpd_ps(_mm_load_sd(p.cast::<f64>())); // fx fy
    let f = _mm_insert_ps::<0x20>(f, _mm_load_ss(p.add(2))); // fx fy fz
    let t = _mm_castpd_ps(_mm_load_sd(p.add(3).cast::<f64>()));
    let t = _mm_insert_ps::<0x20>(t, _mm_load_ss(p.add(5)));
    (_mm256_cvtps_pd(f), _mm256_cvtps_pd(t))
}

/// Store lanes 0–2 into `v`.
#[inline(always)]
fn store(v: &mut Vec3, r: __m256d) {
    let p = (v as *mut Vec3).cast::<f64>();
    // SAFETY: two then one f64 inside `*v` (repr(C)).
    unsafe {
        _mm_storeu_pd(p, _mm256_castpd256_pd128(r));
        _mm_store_sd(p.add(2), _mm256_extractf128_pd::<1>(r));
    }
}

/// Lanes 0–2 of `a·b` summed as [`Vec3::dot`]: (x + y) + z.
#[inline(always)]
fn dot(a: __m256d, b: __m256d) -> f64 {
    // SAFETY: AVX is available (the module note).
    unsafe {
        let p = _mm256_mul_pd(a, b);
        let lo = _mm256_castpd256_pd128(p);
        let xy = _mm_add_sd(lo, _mm_unpackhi_pd(lo, lo));
        _mm_cvtsd_f64(_mm_add_sd(xy, _mm256_extractf128_pd::<1>(p)))
    }
}

/// [`crate::solver::leapfrog::damping`] lane by lane: −α·|f|·sign(v), sign(0) =
/// sign(NaN) = +0 (1 − 0, 0 − 1 or 0 − 0).
#[inline(always)]
fn damping(f: __m256d, v: __m256d, neg_alpha: __m256d) -> __m256d {
    // SAFETY: AVX is available (the module note).
    unsafe {
        let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
        let pos = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(v, zero), one);
        let neg = _mm256_and_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(v, zero), one);
        let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), f);
        _mm256_mul_pd(_mm256_mul_pd(neg_alpha, abs), _mm256_sub_pd(pos, neg))
    }
}

/// Lanes 0–2 of `m` all set.
#[inline(always)]
fn all3(m: __m256d) -> bool {
    // SAFETY: AVX is available (the module note).
    unsafe { _mm256_movemask_pd(m) & 7 == 7 }
}

/// Some lane 0–2 of `m` set.
#[inline(always)]
fn any3(m: __m256d) -> bool {
    // SAFETY: AVX is available (the module note).
    unsafe { _mm256_movemask_pd(m) & 7 != 0 }
}

/// Advance one chunk's particles (the vector form of the scalar loop in
/// [`crate::solver::integrate`]).
///
/// # Safety
/// The CPU must support AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn advance_chunk(sh: &Shared, ch: ChunkState) -> IntegrateFlags {
    let inp = sh.inp;
    let (lo, hi) = inp.domain;
    let (lo, hi) = (load(&lo), load(&hi));
    let dt = inp.dt_s;
    let (dt_v, neg_alpha) = (_mm256_set1_pd(dt), _mm256_set1_pd(-inp.damping));
    let inf = _mm256_set1_pd(f64::INFINITY);
    let sign = _mm256_set1_pd(-0.0);
    let finite = |r: __m256d| _mm256_cmp_pd::<_CMP_LT_OQ>(_mm256_andnot_pd(sign, r), inf);
    let (links, outs) = (inp.pairs.0, inp.pairs.1);
    let mut acc = IntegrateFlags::default();
    let ChunkState { base, x, v, w } = ch;
    // The chunk's slices of the per-particle inputs, walked with its
    // particles (no index checks in the loop).
    let n = x.len();
    let part = base..base + n;
    let per_particle = sh.mass[part.clone()]
        .iter()
        .zip(&sh.mfac[part.clone()])
        .zip(&sh.rref[part.clone()])
        .zip(&sh.ext[part.clone()])
        .zip(&sh.firsts[part.clone()])
        .zip(links.second_start[base..base + n + 1].windows(2));
    let xref = sh.xref.map(|r| &r[part]);
    for (k, (((x, v), w), (((((mass, mfac), rref), ext), first), run))) in x
        .iter_mut()
        .zip(v.iter_mut())
        .zip(w.iter_mut())
        .zip(per_particle)
        .enumerate()
    {
        let i = base + k;
        if inp.prefetch {
            prefetch_gather(links, outs, i + GATHER_AHEAD);
        }
        // The gather of `PairLinks::gather`: second-side outputs in pair
        // order, then the first-side sums.
        let mut fr = load(ext);
        let mut tr = _mm256_setzero_pd();
        for &q in &links.second[run[0] as usize..run[1] as usize] {
            let o = &outs[q as usize];
            // SAFETY: `o` is a whole output (24 B).
            let (fo, to) = unsafe { load_out(o) };
            fr = _mm256_add_pd(fr, fo);
            tr = _mm256_add_pd(tr, to);
        }
        fr = _mm256_add_pd(fr, load(&first[0]));
        tr = _mm256_add_pd(tr, load(&first[1]));
        let m = mass * mfac;
        let inertia = 0.4 * m * rref * rref;
        let (v0, w0) = (load(v), load(w));
        let fd = damping(fr, v0, neg_alpha);
        let td = damping(tr, w0, neg_alpha);
        let v1 = _mm256_add_pd(
            v0,
            _mm256_mul_pd(_mm256_add_pd(fr, fd), _mm256_set1_pd(dt / m)),
        );
        let w1 = _mm256_add_pd(
            w0,
            _mm256_mul_pd(_mm256_add_pd(tr, td), _mm256_set1_pd(dt / inertia)),
        );
        let x1 = _mm256_add_pd(load(x), _mm256_mul_pd(v1, dt_v));
        store(v, v1);
        store(w, w1);
        store(x, x1);
        acc.damping_translational_j -= dot(fd, _mm256_add_pd(v0, v1)) * (0.5 * dt);
        acc.damping_rotational_j -= dot(td, _mm256_add_pd(w0, w1)) * (0.5 * dt);
        acc.not_finite |= !all3(_mm256_and_pd(
            _mm256_and_pd(finite(x1), finite(v1)),
            finite(w1),
        ));
        acc.left_domain |= any3(_mm256_or_pd(
            _mm256_cmp_pd::<_CMP_LT_OQ>(x1, lo),
            _mm256_cmp_pd::<_CMP_GT_OQ>(x1, hi),
        ));
        if let Some(r) = xref {
            let d = _mm256_sub_pd(x1, load(&r[k]));
            acc.moved2_m2 = acc.moved2_m2.max(dot(d, d));
        }
    }
    acc
}
