//! Storing a packet's results pair by pair from lane rows
//! ([`super::lanes::rows`]): a pair's contact state, bond state and output
//! each go out in one or two vector stores, instead of lane by lane through
//! memory. Moves only: the stored bits are the lanes' bits.
//!
//! NOTE: like [`super::lanes`], only reached from the AVX2-compiled packet
//! kernel; the layouts these stores rely on are checked at compile time.

use super::lanes::{add_pair_into, Row};
use crate::solver::bonds::BondRecord;
use crate::solver::side_out::SideOut;
use crate::vec3::Vec3;
use std::arch::x86_64::{__m128d, _mm_castps_pd, _mm_cvtpd_ps, _mm_store_sd};
use std::mem::{offset_of, size_of};

// The fields each store covers lie next to each other (both types are repr(C)).
const _: () = {
    let f = offset_of!(BondRecord, normal_force_n);
    assert!(offset_of!(BondRecord, shear_force_n) == f + 8);
    let t = offset_of!(BondRecord, twist_moment_n_m);
    assert!(offset_of!(BondRecord, bending_moment_n_m) == t + 8);
    assert!(offset_of!(SideOut, force_n) == 0);
    assert!(offset_of!(SideOut, torque_n_m) == 12);
    assert!(size_of::<SideOut>() == 24 && size_of::<Vec3>() == 24);
    assert!(size_of::<[Vec3; 2]>() == 48);
};

/// Store a bond's state: `a` = [F̄_n, F̄_s.x, F̄_s.y, F̄_s.z] and
/// `b` = [M̄_t, M̄_b.x, M̄_b.y, M̄_b.z].
#[inline(always)]
pub fn put_bond(r: &mut BondRecord, a: Row, b: Row) {
    let base = (r as *mut BondRecord).cast::<u8>();
    // SAFETY: each store writes four f64 inside `*r` (layout checked above).
    unsafe {
        a.store4(base.add(offset_of!(BondRecord, normal_force_n)).cast());
        b.store4(base.add(offset_of!(BondRecord, twist_moment_n_m)).cast());
    }
}

/// Store a contact's state: `row` = [shear.x, shear.y, shear.z, normal].
#[inline(always)]
pub fn put_contact(shear: &mut Vec3, normal: &mut f64, row: Row) {
    let p = (shear as *mut Vec3).cast::<f64>();
    // SAFETY: two f64 and one f64 inside `*shear` (repr(C)), one at `normal`.
    unsafe { row.store2_1_1(p, p.add(2), normal) }
}

/// Store a pair's second-side output: `row` = [F.x, F.y, F.z, T.x],
/// `yz` = [T.y, T.z].
#[inline(always)]
pub fn put_out(o: &mut SideOut, row: Row, yz: __m128d) {
    let p = (o as *mut SideOut).cast::<f32>();
    // SAFETY: four then two f32 inside `*o` (layout checked above).
    unsafe {
        row.store4_f32(p);
        _mm_store_sd(p.add(4).cast::<f64>(), _mm_castps_pd(_mm_cvtpd_ps(yz)));
    }
}

/// Add a pair's first-side share to a particle's sums `[force, torque]`:
/// `row` = [−F.x, −F.y, −F.z, T.x], `yz` = [T.y, T.z]. Adding −F is
/// subtracting F (IEEE x − y is x + (−y)), so the sums have the bits of
/// `sums[0] -= F; sums[1] += T`.
#[inline(always)]
pub fn add_first(sums: &mut [Vec3; 2], row: Row, yz: __m128d) {
    let p = (sums as *mut [Vec3; 2]).cast::<f64>();
    // SAFETY: four then two f64 inside `*sums` (six consecutive f64, checked above).
    unsafe {
        row.add_into4(p);
        add_pair_into(p.add(4), yz);
    }
}
