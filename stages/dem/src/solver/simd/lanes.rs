//! Four-lane f64 values for the packet pair kernel ([`super::pair_packet`]),
//! on x86-64 AVX registers.
//!
//! Every operation is the scalar IEEE operation applied lane by lane (add,
//! sub, mul, div, sqrt are correctly rounded in both forms; nothing is fused
//! or reassociated; comparisons use the predicates of Rust's operators, NaN
//! included), so a lane gives the same bits as the scalar code. Branches of
//! the scalar laws become masks ([`M4`]) and selects.
//!
//! NOTE: the AVX intrinsics are only reached from code compiled with AVX2
//! enabled (`pair_packet::packet_avx2`, after a run-time check); every function
//! here is `#[inline(always)]`, so it is inlined into that code.

use crate::vec3::Vec3;
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Four f64 lanes.
#[derive(Clone, Copy)]
pub struct F4(__m256d);

/// Four lane masks: all bits set (true) or clear (false).
#[derive(Clone, Copy)]
pub struct M4(__m256d);

/// Four lane indices into a four-entry table held in an [`F4`] (see
/// [`F4::lookup`]).
#[derive(Clone, Copy)]
pub struct Idx4(__m256i);

impl Idx4 {
    /// Lane l selects entry `k[l]`, which must be below 4.
    #[inline(always)]
    pub fn new(k: [u32; 4]) -> Idx4 {
        debug_assert!(k.iter().all(|&k| k < 4));
        // SAFETY: see the module note. Each 64-bit lane holds k; the
        // permute below wants the 32-bit indices 2k (low) and 2k + 1 (high).
        unsafe {
            let k = _mm256_set_epi64x(k[3] as i64, k[2] as i64, k[1] as i64, k[0] as i64);
            let lo = _mm256_add_epi64(k, k);
            let hi = _mm256_slli_epi64::<32>(_mm256_add_epi64(lo, _mm256_set1_epi64x(1)));
            Idx4(_mm256_or_si256(lo, hi))
        }
    }
}

/// Whether the four pairs `ends` ([first, second] particle indices) lie
/// inside a chunk: each first minus `pa` below `nf` (the chunk's first
/// particles), each second below `n` (the set); never when a range is
/// empty. One unsigned compare for all eight indices, so the packet kernel
/// can check its particle indices once a packet (`pair_packet::at`).
#[inline(always)]
pub fn ends_inside(ends: [[u32; 2]; 4], pa: u32, nf: u32, n: u32) -> bool {
    let (Some(last_first), Some(last)) = (nf.checked_sub(1), n.checked_sub(1)) else {
        return false;
    };
    let word = |e: [u32; 2]| (u64::from(e[0]) | u64::from(e[1]) << 32) as i64;
    // SAFETY: see the module note.
    unsafe {
        let v = _mm256_set_epi64x(word(ends[3]), word(ends[2]), word(ends[1]), word(ends[0]));
        // first − pa (wrapping, so a first below pa is huge), second − 0.
        let t = _mm256_sub_epi32(v, _mm256_set1_epi64x(i64::from(pa)));
        let lim = _mm256_set1_epi64x(word([last_first, last]));
        // t ≤ lim, unsigned, lane by lane: max(t, lim) = lim.
        let ok = _mm256_cmpeq_epi32(_mm256_max_epu32(t, lim), lim);
        _mm256_movemask_epi8(ok) == -1
    }
}

impl std::fmt::Debug for F4 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "F4({:?})", self.to_array())
    }
}

/// Per-lane comparison with the predicate `P` (an `_CMP_*` constant).
#[inline(always)]
fn cmp<const P: i32>(a: F4, b: F4) -> M4 {
    // SAFETY: AVX is available wherever this is reached (module note).
    M4(unsafe { _mm256_cmp_pd::<P>(a.0, b.0) })
}

impl F4 {
    /// Lanes from an array.
    #[inline(always)]
    pub fn new(a: [f64; 4]) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_set_pd(a[3], a[2], a[1], a[0]) })
    }

    /// Lane l is entry `idx[l]` of the table `self` (its lanes 0 to 3): a
    /// permute, so the entries' bits are kept.
    #[inline(always)]
    pub fn lookup(self, idx: Idx4) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe {
            _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(
                _mm256_castpd_si256(self.0),
                idx.0,
            ))
        })
    }

    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_set1_pd(x) })
    }

    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 4] {
        let mut a = [0.0; 4];
        // SAFETY: see the module note; `a` holds four f64.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }

    /// Lane `k` (for tests).
    #[cfg(test)]
    pub fn lane(self, k: usize) -> f64 {
        self.to_array()[k]
    }

    /// Lane-wise square root (IEEE, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_sqrt_pd(self.0) })
    }

    /// Each lane rounded to the nearest f32, as f64 (as `x as f32 as f64`).
    #[inline(always)]
    pub fn round_f32(self) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_cvtps_pd(_mm256_cvtpd_ps(self.0)) })
    }

    /// Lane-wise absolute value (clears the sign bit, as `f64::abs`).
    #[inline(always)]
    pub fn abs(self) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }

    /// `self < o` per lane.
    #[inline(always)]
    pub fn lt(self, o: F4) -> M4 {
        cmp::<_CMP_LT_OQ>(self, o)
    }

    /// `self <= o` per lane.
    #[inline(always)]
    pub fn le(self, o: F4) -> M4 {
        cmp::<_CMP_LE_OQ>(self, o)
    }

    /// `self > o` per lane.
    #[inline(always)]
    pub fn gt(self, o: F4) -> M4 {
        cmp::<_CMP_GT_OQ>(self, o)
    }

    /// `self >= o` per lane.
    #[inline(always)]
    pub fn ge(self, o: F4) -> M4 {
        cmp::<_CMP_GE_OQ>(self, o)
    }

    /// `self != o` per lane (true on NaN, as the scalar `!=`).
    #[inline(always)]
    pub fn ne(self, o: F4) -> M4 {
        cmp::<_CMP_NEQ_UQ>(self, o)
    }

    /// `self == o` per lane.
    #[inline(always)]
    pub fn eq(self, o: F4) -> M4 {
        cmp::<_CMP_EQ_OQ>(self, o)
    }
}

impl M4 {
    /// Mask from bools.
    #[inline(always)]
    pub fn from_bools(b: [bool; 4]) -> M4 {
        let m = |x: bool| if x { -1i64 } else { 0 };
        // SAFETY: see the module note.
        M4(unsafe { _mm256_castsi256_pd(_mm256_set_epi64x(m(b[3]), m(b[2]), m(b[1]), m(b[0]))) })
    }

    /// Lane-wise and.
    #[inline(always)]
    pub fn and(self, o: M4) -> M4 {
        // SAFETY: see the module note.
        M4(unsafe { _mm256_and_pd(self.0, o.0) })
    }

    /// Lane-wise or.
    #[inline(always)]
    pub fn or(self, o: M4) -> M4 {
        // SAFETY: see the module note.
        M4(unsafe { _mm256_or_pd(self.0, o.0) })
    }

    /// Lane-wise not.
    #[inline(always)]
    pub fn not(self) -> M4 {
        // SAFETY: see the module note.
        M4(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
    }

    /// The lanes as bits (lane k is bit k).
    #[inline(always)]
    pub fn bits(self) -> u32 {
        // SAFETY: see the module note.
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }

    /// True when some lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.bits() != 0
    }

    /// Per lane: `a` where set, else `b` (bit-exact, no arithmetic).
    #[inline(always)]
    pub fn select(self, a: F4, b: F4) -> F4 {
        // SAFETY: see the module note.
        F4(unsafe { _mm256_blendv_pd(b.0, a.0, self.0) })
    }

    /// [`M4::select`] on each component.
    #[inline(always)]
    pub fn select3(self, a: V4, b: V4) -> V4 {
        V4 {
            x: self.select(a.x, b.x),
            y: self.select(a.y, b.y),
            z: self.select(a.z, b.z),
        }
    }
}

/// Lane-wise binary operators on the AVX intrinsic `$f`.
macro_rules! lane_op {
    ($tr:ident, $m:ident, $f:ident) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $m(self, o: F4) -> F4 {
                // SAFETY: see the module note.
                F4(unsafe { $f(self.0, o.0) })
            }
        }
    };
}
lane_op!(Add, add, _mm256_add_pd);
lane_op!(Sub, sub, _mm256_sub_pd);
lane_op!(Mul, mul, _mm256_mul_pd);
lane_op!(Div, div, _mm256_div_pd);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        // SAFETY: see the module note (flips the sign bit, as the scalar `-x`).
        F4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

/// Four 3-vectors, one per lane (component arrays).
#[derive(Debug, Clone, Copy)]
pub struct V4 {
    /// x components.
    pub x: F4,
    /// y components.
    pub y: F4,
    /// z components.
    pub z: F4,
}

impl V4 {
    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(v: Vec3) -> V4 {
        V4 {
            x: F4::splat(v.x),
            y: F4::splat(v.y),
            z: F4::splat(v.z),
        }
    }

    /// Lanes from four vectors in memory: (x, y) by 128-bit loads, split
    /// into lanes by two unpacks; z by four scalar loads.
    #[inline(always)]
    pub fn gather(v: [&Vec3; 4]) -> V4 {
        let xy = |k: usize| (v[k] as *const Vec3).cast::<f64>();
        // SAFETY: see the module note; each load reads x and y of a `Vec3`
        // (repr(C): three consecutive f64), inside the referenced value.
        unsafe {
            let a = _mm256_insertf128_pd::<1>(
                _mm256_castpd128_pd256(_mm_loadu_pd(xy(0))),
                _mm_loadu_pd(xy(2)),
            );
            let b = _mm256_insertf128_pd::<1>(
                _mm256_castpd128_pd256(_mm_loadu_pd(xy(1))),
                _mm_loadu_pd(xy(3)),
            );
            V4 {
                x: F4(_mm256_unpacklo_pd(a, b)),
                y: F4(_mm256_unpackhi_pd(a, b)),
                z: F4::new([v[0].z, v[1].z, v[2].z, v[3].z]),
            }
        }
    }

    /// The lanes as vectors (for tests).
    #[cfg(test)]
    pub fn to_lanes(self) -> [Vec3; 4] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        let v = |k: usize| Vec3::new(x[k], y[k], z[k]);
        [v(0), v(1), v(2), v(3)]
    }

    /// Dot product per lane (x·x + y·y + z·z order, as [`Vec3::dot`]).
    #[inline(always)]
    pub fn dot(self, o: V4) -> F4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Each component rounded to f32 (as [`Vec3::round_f32`]).
    #[inline(always)]
    pub fn round_f32(self) -> V4 {
        V4 {
            x: self.x.round_f32(),
            y: self.y.round_f32(),
            z: self.z.round_f32(),
        }
    }

    /// Squared norm per lane.
    #[inline(always)]
    pub fn norm2(self) -> F4 {
        self.dot(self)
    }

    /// Cross product per lane (as [`Vec3::cross`]).
    #[inline(always)]
    pub fn cross(self, o: V4) -> V4 {
        V4 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }

    /// Scale every component by `s`.
    #[inline(always)]
    pub fn scale(self, s: F4) -> V4 {
        V4 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Add for V4 {
    type Output = V4;
    #[inline(always)]
    fn add(self, o: V4) -> V4 {
        V4 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl Sub for V4 {
    type Output = V4;
    #[inline(always)]
    fn sub(self, o: V4) -> V4 {
        V4 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

/// One lane's four values (lane l of four [`F4`]s, from [`rows`]), for
/// storing a packet's results pair by pair without going through memory.
#[derive(Clone, Copy)]
pub struct Row(__m256d);

/// The rows of four lane vectors: row l holds lane l of `a`, `b`, `c`, `d`
/// (a 4×4 transpose: moves only, the bits are kept).
#[inline(always)]
pub fn rows(a: F4, b: F4, c: F4, d: F4) -> [Row; 4] {
    // SAFETY: see the module note.
    unsafe {
        let t0 = _mm256_unpacklo_pd(a.0, b.0); // a0 b0 a2 b2
        let t1 = _mm256_unpackhi_pd(a.0, b.0); // a1 b1 a3 b3
        let t2 = _mm256_unpacklo_pd(c.0, d.0); // c0 d0 c2 d2
        let t3 = _mm256_unpackhi_pd(c.0, d.0); // c1 d1 c3 d3
        [
            Row(_mm256_permute2f128_pd::<0x20>(t0, t2)),
            Row(_mm256_permute2f128_pd::<0x20>(t1, t3)),
            Row(_mm256_permute2f128_pd::<0x31>(t0, t2)),
            Row(_mm256_permute2f128_pd::<0x31>(t1, t3)),
        ]
    }
}

impl Row {
    /// Store the four values at `p`.
    ///
    /// # Safety
    /// `p` must be valid for writing four consecutive f64 (no alignment needed).
    #[inline(always)]
    pub unsafe fn store4_f32(self, p: *mut f32) {
        _mm_storeu_ps(p, _mm256_cvtpd_ps(self.0))
    }

    /// Store the row at `p`.
    ///
    /// # Safety
    /// `p` valid for writing four f64.
    #[inline(always)]
    pub unsafe fn store4(self, p: *mut f64) {
        _mm256_storeu_pd(p, self.0)
    }

    /// Store the first two values at `p`, the third at `z`, the fourth at `w`.
    ///
    /// # Safety
    /// `p` must be valid for writing two consecutive f64, `z` and `w` for one.
    #[inline(always)]
    pub unsafe fn store2_1_1(self, p: *mut f64, z: *mut f64, w: *mut f64) {
        let hi = _mm256_extractf128_pd::<1>(self.0);
        _mm_storeu_pd(p, _mm256_castpd256_pd128(self.0));
        _mm_store_sd(z, hi);
        _mm_storeh_pd(w, hi);
    }

    /// Add the four values to the four f64 at `p`, in place (one IEEE add
    /// each).
    ///
    /// # Safety
    /// `p` must be valid for reading and writing four consecutive f64 (no
    /// alignment needed).
    #[inline(always)]
    pub unsafe fn add_into4(self, p: *mut f64) {
        _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), self.0))
    }

    /// The four values (for tests).
    #[cfg(test)]
    pub fn to_array(self) -> [f64; 4] {
        F4(self.0).to_array()
    }
}

/// Lane l of `a` and `b` as a pair, for each lane, to store with
/// [`store_pair`].
#[inline(always)]
pub fn lane_pairs(a: F4, b: F4) -> [__m128d; 4] {
    // SAFETY: see the module note.
    unsafe {
        let lo = _mm256_unpacklo_pd(a.0, b.0); // a0 b0 a2 b2
        let hi = _mm256_unpackhi_pd(a.0, b.0); // a1 b1 a3 b3
        [
            _mm256_castpd256_pd128(lo),
            _mm256_castpd256_pd128(hi),
            _mm256_extractf128_pd::<1>(lo),
            _mm256_extractf128_pd::<1>(hi),
        ]
    }
}

/// Store a pair from [`lane_pairs`] at `p`.
///
/// # Safety
/// `p` must be valid for writing two consecutive f64 (no alignment needed).
#[cfg(test)]
#[inline(always)]
pub unsafe fn store_pair(p: *mut f64, v: __m128d) {
    _mm_storeu_pd(p, v)
}

/// Add a pair from [`lane_pairs`] to the two f64 at `p`, in place.
///
/// # Safety
/// `p` must be valid for reading and writing two consecutive f64 (no
/// alignment needed).
#[inline(always)]
pub unsafe fn add_pair_into(p: *mut f64, v: __m128d) {
    _mm_storeu_pd(p, _mm_add_pd(_mm_loadu_pd(p), v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_match_scalar_ops_bit_for_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let a = [0.1, -3.7, 1e-300, 7.0];
        let b = [0.3, 2.9, 3e-10, -0.0];
        let (fa, fb) = (F4::new(a), F4::new(b));
        let bits = |x: F4| x.to_array().map(f64::to_bits);
        assert_eq!(
            bits(fa + fb),
            std::array::from_fn(|k| (a[k] + b[k]).to_bits())
        );
        assert_eq!(
            bits(fa * fb - fb),
            std::array::from_fn(|k| (a[k] * b[k] - b[k]).to_bits())
        );
        assert_eq!(
            bits(fa / fb),
            std::array::from_fn(|k| (a[k] / b[k]).to_bits())
        );
        assert_eq!(bits(-fb), std::array::from_fn(|k| (-b[k]).to_bits()));
        assert_eq!(
            bits(fa.abs().sqrt()),
            std::array::from_fn(|k| a[k].abs().sqrt().to_bits())
        );
        let m = fa.lt(fb);
        assert_eq!(m.bits(), 0b0111);
        assert_eq!(m.select(fa, fb).to_array(), [0.1, -3.7, 1e-300, -0.0]);
        assert!(m.any() && !m.and(m.not()).any() && m.or(m.not()).bits() == 0b1111);
        assert_eq!(M4::from_bools([true, false, false, true]).bits(), 0b1001);
        let vs = [1.0, 2.0, 3.0, 4.0].map(|k| Vec3::new(k, 10.0 * k, 100.0 * k));
        let g = V4::gather([&vs[0], &vs[1], &vs[2], &vs[3]]);
        assert_eq!(g.to_lanes(), vs);
        // NaN: unequal to everything (as the scalar `!=`), not less, not equal.
        let nan = F4::new([f64::NAN, 0.0, -0.0, 1.0]);
        let z = F4::splat(0.0);
        assert_eq!(nan.ne(z).bits(), 0b1001);
        assert_eq!(nan.eq(z).bits(), 0b0110);
        assert_eq!(nan.lt(z).bits() | nan.ge(z).bits(), 0b1110);
    }

    #[test]
    fn ends_inside_is_the_scalar_test() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let scalar = |e: [[u32; 2]; 4], pa: u32, nf: u32, n: u32| {
            e.iter().all(|&[i, j]| i.wrapping_sub(pa) < nf && j < n)
        };
        let mut rng = crate::solver::test_rng::Lcg(11);
        let mut pick = |m: u32| (rng.next() * f64::from(m)) as u32;
        let mut inside = 0;
        for _ in 0..20_000 {
            // Near the edges: pa, pa + nf, n, the u32 range's ends, and
            // empty ranges (nf or n zero now and then).
            let (pa, nf, n) = (pick(40), pick(41), pick(121));
            let near = |c: u32, r: u32| c.wrapping_add(r).wrapping_sub(3);
            let mut e = [[0; 2]; 4];
            for x in &mut e {
                *x = match pick(8) {
                    0 => [near(pa, pick(7)), near(n, pick(7))],
                    1 => [near(pa + nf, pick(7)), pick(130)],
                    _ => [pa + pick(nf), pick(n)],
                };
                if pick(50) == 0 {
                    x[pick(2) as usize] = u32::MAX - pick(3);
                }
            }
            let want = scalar(e, pa, nf, n);
            inside += usize::from(want);
            assert_eq!(
                super::ends_inside(e, pa, nf, n),
                want,
                "{e:?} pa {pa} nf {nf} n {n}"
            );
        }
        assert!(inside > 1_000, "too few inside cases: {inside}");
    }

    #[test]
    fn lookup_moves_table_entries_unchanged() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let table = [f64::MAX, -0.0, f64::NAN, 1e-310];
        let t = F4::new(table);
        for code in 0..256u32 {
            let k = [0, 2, 4, 6].map(|s| code >> s & 3);
            let got = t.lookup(Idx4::new(k)).to_array().map(f64::to_bits);
            assert_eq!(got, k.map(|k| table[k as usize].to_bits()), "indices {k:?}");
        }
    }

    #[test]
    fn rows_and_lane_pairs_move_lanes_unchanged() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let v = |o: f64| F4::new([o, o + 1.0, o + 2.0, -0.0 * o - 0.0]);
        let (a, b, c, d) = (
            v(10.0),
            v(20.0),
            v(30.0),
            F4::new([f64::NAN, 1e-310, -1.0, 4.0]),
        );
        let r = rows(a, b, c, d);
        for (l, row) in r.iter().enumerate() {
            let got = row.to_array();
            let want = [a.lane(l), b.lane(l), c.lane(l), d.lane(l)];
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "row {l}");
            let mut out = [0.0; 4];
            let o = out.as_mut_ptr();
            // SAFETY: `out` holds four f64.
            unsafe { row.store2_1_1(o, o.add(2), o.add(3)) };
            assert_eq!(out.map(f64::to_bits), want.map(f64::to_bits));
        }
        let p = lane_pairs(a, d);
        for (l, &pl) in p.iter().enumerate() {
            let mut out = [0.0; 2];
            // SAFETY: `out` holds two f64.
            unsafe { store_pair(out.as_mut_ptr(), pl) };
            assert_eq!(
                out.map(f64::to_bits),
                [a.lane(l), d.lane(l)].map(f64::to_bits)
            );
        }
    }
}
