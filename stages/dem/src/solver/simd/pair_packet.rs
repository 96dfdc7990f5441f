//! The packet pair kernel: the fused pair pass of [`crate::solver::pairs`] on four
//! pairs at a time ([`super::lanes`]), for CPUs with AVX2.
//!
//! Per chunk, a pre-pass lists the live pairs (an intact bond, touching, or
//! holding a force from the last step); the others would change nothing and
//! are skipped. Per packet of four live pairs: their particle and pair state
//! are loaded into lanes; the kinematics, the linear contact and the
//! parallel bond are computed for all four lanes, the scalar laws' branches
//! becoming masks and selects (the rare branches, the exact shear rotation
//! and the friction cap, run only when some lane needs them). A plain packet
//! (no break, no contact opening with a force held) stores its results pair
//! by pair in lane rows ([`super::packet_store`]), books the slip losses and
//! adds the first-side sums in pair order. Any other packet is handed to the
//! scalar law pair by pair. Every lane does the scalar IEEE operations in
//! the scalar order, so the packet kernel gives the scalar kernel's bits (a
//! test in `pairs.rs` proves it on a state with sliding contacts, open
//! contacts, skipped pairs and breaking bonds).

use super::lanes::{ends_inside, lane_pairs, rows, Idx4, F4, M4, V4};
use super::live::{ChunkLive, ScanInput, INTACT};
use super::packet_store::{add_first, put_bond, put_contact, put_out};
use super::prefetch::prefetch;
use crate::particles::ParticleSet;
use crate::solver::bonds::{BondRecord, BondStatus, BondStrength};
use crate::solver::contacts::{contact_open, Kin};
use crate::solver::pair_chunks::{Chunk, ChunkPairs, ChunkRange, PairInput, PairStep};
use crate::solver::pair_links::NO_BOND;
use crate::solver::pair_scalar::{one_pair, PairRef};
use crate::solver::side_out::{holds_force, SideOut};
use crate::vec3::Vec3;

/// Pairs per packet.
const LANES: usize = 4;

/// `&s[i]` without the bounds check, for the indices a chunk has checked
/// (the packet loop's notes); checked in debug builds.
///
/// SAFETY: the caller guarantees `i < s.len()`.
#[inline(always)]
unsafe fn at<T>(s: &[T], i: usize) -> &T {
    debug_assert!(i < s.len());
    // SAFETY: the caller's guarantee.
    unsafe { s.get_unchecked(i) }
}

/// `&mut s[i]` without the bounds check (as [`at`]).
///
/// SAFETY: the caller guarantees `i < s.len()`.
#[inline(always)]
unsafe fn at_mut<T>(s: &mut [T], i: usize) -> &mut T {
    debug_assert!(i < s.len());
    // SAFETY: the caller's guarantee.
    unsafe { s.get_unchecked_mut(i) }
}

/// Four values made by `f` from the lane index (an array literal: no
/// iterator or drop guard in the hot loop, unlike `std::array::from_fn`).
#[inline(always)]
fn each<T>(f: impl Fn(usize) -> T) -> [T; LANES] {
    [f(0), f(1), f(2), f(3)]
}

/// Four scalars gathered by `f`.
#[inline(always)]
fn lanes1(f: impl Fn(usize) -> f64) -> F4 {
    F4::new([f(0), f(1), f(2), f(3)])
}

/// Four vectors gathered from the references `f` gives.
#[inline(always)]
fn lanes3<'a>(f: impl Fn(usize) -> &'a Vec3) -> V4 {
    V4::gather([f(0), f(1), f(2), f(3)])
}

/// [`crate::solver::contacts::rotate_into_plane`] on four lanes (same operations).
#[inline(always)]
fn rotate_into_plane(v: V4, n: V4) -> V4 {
    let zero = F4::splat(0.0);
    let m2 = v.norm2();
    let d = v.dot(n);
    let p = v - n.scale(d);
    let x = d * d / m2;
    let small = x.lt(F4::splat(1e-3));
    let approx = p.scale(F4::splat(1.0) + x * (F4::splat(0.5) + F4::splat(0.375) * x));
    let exact_needed = small.not().and(m2.ne(zero));
    let r = if exact_needed.any() {
        let p2 = p.norm2();
        let exact = p2
            .eq(zero)
            .select3(V4::splat(Vec3::ZERO), p.scale((m2 / p2).sqrt()));
        small.select3(approx, exact)
    } else {
        approx
    };
    m2.eq(zero).select3(v, r)
}

/// The pair kinematics of [`crate::solver::contacts::PairGeometry`] on four lanes.
struct Geometry4 {
    n: V4,
    gap: F4,
    li: F4,
    lj: F4,
    vn: F4,
    vs: V4,
    /// ω_j − ω_i, rad/s.
    dw: V4,
}

/// The contact results of four lanes.
struct Contact4 {
    /// Normal force, N.
    fn_: F4,
    /// Lanes that slide (touching only).
    slide: M4,
    /// Slip loss of each sliding lane, J ([`crate::solver::contacts::slide_loss`]; computed here, so
    /// the rotated, trial and capped forces need not live on).
    loss: F4,
    /// Final shear force, N.
    fs: V4,
}

/// The bond geometry of four lanes.
struct Geo4 {
    kn_area: F4,
    ks_area: F4,
    kn_inertia: F4,
    ks_polar: F4,
    inv_area: F4,
    r_over_i: F4,
    r_over_j: F4,
}

/// [`crate::solver::bonds::BondGeometry::from_parts`] on four lanes (same operations; the exact
/// divisions by 4 and 2 as products with 1/4 and 1/2): from R̄ `rb`, k̄_n
/// `kn` and k̄_s/k̄_n `sf`, so a packet reads 16 B a bond instead of 64.
#[inline(always)]
fn geo4(rb: F4, kn: F4, sf: F4) -> Geo4 {
    let pi = F4::splat(std::f64::consts::PI);
    let ks = kn * sf;
    let area = pi * rb * rb;
    let r2 = rb * rb;
    let r4 = r2 * r2;
    let inertia = pi * r4 * F4::splat(0.25);
    let polar = pi * r4 * F4::splat(0.5);
    Geo4 {
        kn_area: kn * area,
        ks_area: ks * area,
        kn_inertia: kn * inertia,
        ks_polar: ks * polar,
        inv_area: F4::splat(1.0) / area,
        r_over_i: rb / inertia,
        r_over_j: rb / polar,
    }
}

/// The bond strengths of four lanes ([`BondStrength`]'s fields).
struct Strength4 {
    tensile: F4,
    cohesion: F4,
    tan_phi: F4,
}

/// The bond results of four lanes (meaningful where a bond is intact).
struct Bond4 {
    fn_new: F4,
    mt_new: F4,
    fs_new: V4,
    mb_new: V4,
    carries: M4,
    /// Bond force and moment on the second particle, N and N·m.
    force: V4,
    moment: V4,
}

/// Pair kinematics of four lanes from the particles' radii `ri`, `rj`,
/// angular velocities `wi`, `wj` and velocities `vi`, `vj`, and the centre
/// offset `d` (of squared length `d2`).
#[inline(always)]
fn geometry4(
    (ri, rj): (F4, F4),
    (wi, wj): (V4, V4),
    (vi, vj): (V4, V4),
    d: V4,
    d2: F4,
) -> Geometry4 {
    let zero = F4::splat(0.0);
    let dist = d2.sqrt();
    let n = dist.gt(zero).select3(
        d.scale(F4::splat(1.0) / dist),
        V4::splat(Vec3::new(0.0, 0.0, 1.0)),
    );
    let gap = dist - ri - rj;
    let half = F4::splat(0.5);
    let li = ri + half * gap;
    let lj = rj + half * gap;
    let w = wj.scale(lj) + wi.scale(li);
    let vrel = vj - vi - w.cross(n);
    let vn = vrel.dot(n);
    Geometry4 {
        n,
        gap,
        li,
        lj,
        vn,
        vs: vrel - n.scale(vn),
        dw: wj - wi,
    }
}

/// [`crate::solver::contacts::contact_part`] on four lanes (results used where touching).
#[inline(always)]
fn contact4(
    g: &Geometry4,
    (kn, ks, mu): (F4, F4, F4),
    shear: V4,
    dt: F4,
    touching: M4,
) -> Contact4 {
    let fn_ = kn * -g.gap;
    let f_rot = rotate_into_plane(shear, g.n);
    let trial = f_rot - g.vs.scale(ks * dt);
    let cap = mu * fn_;
    let m2 = trial.norm2();
    let slide = m2.gt(cap * cap).and(touching);
    if !slide.any() {
        return Contact4 {
            fn_,
            slide,
            loss: F4::splat(0.0),
            fs: trial,
        };
    }
    let m = m2.sqrt();
    let capped = m
        .gt(F4::splat(0.0))
        .select3(trial.scale(cap / m), V4::splat(Vec3::ZERO));
    Contact4 {
        fn_,
        slide,
        loss: slide_loss4(f_rot, capped, trial, ks),
        fs: slide.select3(capped, trial),
    }
}

/// [`slide_loss`] on four lanes (the same operations in the same order).
#[inline(always)]
fn slide_loss4(f_rot: V4, cap: V4, trial: V4, ks: F4) -> F4 {
    (f_rot + cap).dot(trial - cap) / (F4::splat(2.0) * ks)
}

/// [`crate::solver::bonds::bond_part`] on four lanes (results used where intact).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn bond4(
    g: &Geometry4,
    rec: [&BondRecord; LANES],
    (geo, strength): (&Geo4, Strength4),
    dth: V4,
    beta: F4,
    dt: F4,
    intact: M4,
) -> Bond4 {
    let zero = F4::splat(0.0);
    let n = g.n;
    let dth_n = dth.dot(n);
    let dth_s = dth - n.scale(dth_n);
    let fn_old = lanes1(|l| rec[l].normal_force_n);
    let mt_old = lanes1(|l| rec[l].twist_moment_n_m);
    let fs_old = rotate_into_plane(lanes3(|l| &rec[l].shear_force_n), n);
    let mb_old = rotate_into_plane(lanes3(|l| &rec[l].bending_moment_n_m), n);
    let fn_new = fn_old + geo.kn_area * g.vn * dt;
    let fs_new = fs_old - g.vs.scale(geo.ks_area * dt);
    let mt_new = mt_old - geo.ks_polar * dth_n;
    let mb_new = mb_old - dth_s.scale(geo.kn_inertia);
    let inv_area = geo.inv_area;
    let sigma_n = fn_new * inv_area;
    let a = strength.tensile - sigma_n;
    let bm = beta * geo.r_over_i;
    let tensile = a.le(zero).or((bm * bm * mb_new.norm2()).ge(a * a));
    let b = strength.cohesion - sigma_n * strength.tan_phi - beta * mt_new.abs() * geo.r_over_j;
    let shear = b
        .le(zero)
        .or((inv_area * inv_area * fs_new.norm2()).ge(b * b));
    Bond4 {
        fn_new,
        mt_new,
        fs_new,
        mb_new,
        carries: intact.and(tensile.or(shear).not()),
        force: n.scale(-fn_new) + fs_new,
        moment: n.scale(mt_new) + mb_new,
    }
}

/// The chunk's state the write-back updates (chunk-local indices): per
/// pair, per bond record (from `b0`), per first particle (from `pa`).
struct PairSlots<'a> {
    out: &'a mut [SideOut],
    shear: &'a mut [Vec3],
    normal: &'a mut [f64],
    recs: &'a mut [BondRecord],
    first_side: &'a mut [[Vec3; 2]],
    pa: usize,
    b0: usize,
}

impl PairSlots<'_> {
    /// The scalar law on the live pair `entry` ([`one_pair`]), adding its
    /// first-side share: for the pairs the packets do not take, with the
    /// lanes' bits (the kernels' test).
    #[inline(always)]
    fn scalar_pair(
        &mut self,
        (kin, inp, cp): (&Kin, &PairInput, &ChunkPairs),
        entry: u32,
        acc: &mut PairStep,
    ) {
        let k = (entry & !INTACT) as usize;
        let b = cp.bond_of[k];
        // The status is read again: a kept live list ([`super::live`]) may
        // mark a bond whose status was set from outside the pass.
        let bond = match entry & INTACT != 0 {
            true => Some((&mut self.recs[b as usize - self.b0], b))
                .filter(|(r, _)| r.status == BondStatus::Intact),
            false => None,
        };
        let coef = cp.coefficients.get(k);
        let pair = PairRef {
            ends: cp.ends[k],
            coef: &coef,
        };
        let slots = (&mut self.out[k], &mut self.shear[k], &mut self.normal[k]);
        if let Some((fk, tk)) = one_pair(kin, inp, pair, bond, b != NO_BOND, slots, acc) {
            let fp = &mut self.first_side[cp.ends[k][0] as usize - self.pa];
            fp[0] -= fk;
            fp[1] += tk;
        }
    }

    /// Pair `k` neither touches nor has an intact bond, and its bond index is
    /// `bond` ([`NO_BOND`] for none): as the scalar loop's early exit.
    #[inline(always)]
    fn idle(&mut self, coef: &[f64; 3], bond: u32, k: usize, acc: &mut PairStep) {
        let (out, shear, normal) = (&mut self.out[k], &mut self.shear[k], &mut self.normal[k]);
        let has_record = bond != NO_BOND;
        if holds_force(*normal, *shear, out, has_record) {
            contact_open(coef, shear, normal, &mut acc.friction_j);
            *out = SideOut::default();
        }
    }
}

/// How many pairs ahead the packet kernel prefetches the second particles'
/// kinematics (scattered by the spatial order, unlike the first particles).
const SECOND_AHEAD: usize = 16;

/// Hint the second particles' kinematics of the four live pairs from
/// `live[at]` (chunk-local indices).
#[inline(always)]
fn prefetch_second_kinematics(kin: &Kin, pairs: &[[u32; 2]], live: &[u32], at: usize) {
    for &e in live.iter().skip(at).take(LANES) {
        let j = pairs[(e & !INTACT) as usize][1] as usize;
        prefetch(&kin.x[j]);
        prefetch(&kin.v[j]);
        prefetch(&kin.w[j]);
        prefetch(&kin.r[j]);
    }
}

/// All pairs of the chunk's first particles, four at a time, with the
/// chunk's kept live-pair list `chunk_live`.
#[inline(always)]
fn packet_body(
    p: &ParticleSet,
    inp: &PairInput,
    ch: &mut Chunk,
    chunk_live: &mut ChunkLive,
) -> PairStep {
    let ChunkRange { pa, pb, k0, k1, b0 } = ChunkRange::of(inp.links, ch.c);
    let kin = Kin::new(p);
    let cp = ChunkPairs::of(inp, k0, k1);
    let np = k1 - k0;
    // Every pair array np long, so a live entry indexes each (`at`).
    let (pairs, bond_of) = (&cp.ends[..np], &cp.bond_of[..np]);
    let coefficients = cp.coefficients.slice(0, np);
    let mut st = PairSlots {
        out: &mut ch.out[..np],
        shear: &mut ch.shear[..np],
        normal: &mut ch.normal[..np],
        recs: &mut *ch.recs,
        first_side: &mut ch.first_side[..pb - pa],
        pa,
        b0,
    };
    st.first_side.fill([Vec3::ZERO; 2]);
    let none_rec = BondRecord::new(0, 0);
    let sf = inp.shear_fraction;
    let shear_fraction = [sf[0], sf[1], sf[2], 0.0];
    // The three pair types' strengths and, fourth, no limit (for lanes
    // without an intact bond): a kind masked with 3 needs no bounds check.
    let strengths = [
        inp.strength[0],
        inp.strength[1],
        inp.strength[2],
        BondStrength::UNLIMITED,
    ];
    // The same as tables a lane picks from by its kind ([`F4::lookup`]),
    // and the contact's k_s/k_n and μ by pair type (fourth entry unused).
    let table = |f: fn(&BondStrength) -> f64| F4::new(strengths.each_ref().map(f));
    let (tensile_t, cohesion_t, tan_phi_t) = (
        table(|s| s.tensile_pa),
        table(|s| s.cohesion_pa),
        table(|s| s.tan_phi),
    );
    let bond_sf_t = F4::new(shear_fraction);
    let fac = coefficients.factors;
    let contact_sf_t = F4::new([fac[0][0], fac[1][0], fac[2][0], 0.0]);
    let mu_t = F4::new([fac[0][1], fac[1][1], fac[2][1], 0.0]);
    let (dt, beta, zero) = (F4::splat(inp.dt_s), F4::splat(inp.beta), F4::splat(0.0));
    let mut acc = PairStep::default();
    let live = chunk_live.live(&ScanInput {
        kin: &kin,
        ends: pairs,
        bond_of,
        recs: st.recs,
        b0,
        normal: st.normal,
        shear: st.shear,
        out: st.out,
        hint: inp.prefetch,
        reference: inp.reference,
        reach_m: inp.reach_m,
    });
    // The bounds of [`ends_inside`]: first particles pa..pb ≤ n, all in u32.
    let (n, nf) = (kin.x.len(), st.first_side.len());
    let narrow = |v: usize| u32::try_from(v).expect("pair pass: over 2^32 particles");
    let (pa32, nf32, n32) = (narrow(pa), narrow(nf), narrow(n));
    assert!(
        pa + nf <= n,
        "pair pass: the chunk's first particles outside the set"
    );
    // An intact bond's record is the chunk's (`live_pairs` indexed it), so
    // its index is within the bond arrays.
    assert!(
        b0 + st.recs.len() <= inp.bond_kind.len().min(inp.stiffness.len()),
        "pair pass: the chunk's bonds outside the bond arrays"
    );
    let mut stale_bond = false;
    let packets = live.chunks_exact(LANES);
    let tail = packets.remainder();
    for (q, packet) in packets.enumerate() {
        if inp.prefetch {
            prefetch_second_kinematics(&kin, pairs, &live, q * LANES + SECOND_AHEAD);
        }
        let entry: [u32; LANES] = each(|l| packet[l]);
        let ks = each(|l| (entry[l] & !INTACT) as usize);
        // SAFETY (every `at` with a `ks` index): the entries are indices of
        // the chunk's pairs (`live_pairs`), and each pair array is np long.
        let ends = each(|l| unsafe { *at(pairs, ks[l]) });
        let (ii, jj) = (each(|l| ends[l][0] as usize), each(|l| ends[l][1] as usize));
        // The particle indices, checked once for all the packet's reads
        // (`at` with `ii`, `jj`): the first among the chunk's first particles,
        // both in the set.
        assert!(
            ends_inside(ends, pa32, nf32, n32),
            "pair pass: a pair's particle outside the chunk or the set"
        );
        let bl = each(|l| unsafe { *at(bond_of, ks[l]) });
        let intact_l = each(|l| entry[l] & INTACT != 0);
        // SAFETY (particle arrays, all n long as `Kin` makes them): checked
        // by `ends_inside` (a first particle is below pa + nf ≤ n).
        let (xi, xj, vi, vj, wi, wj, ri, rj) = unsafe {
            (
                lanes3(|l| at(kin.x, ii[l])),
                lanes3(|l| at(kin.x, jj[l])),
                lanes3(|l| at(kin.v, ii[l])),
                lanes3(|l| at(kin.v, jj[l])),
                lanes3(|l| at(kin.w, ii[l])),
                lanes3(|l| at(kin.w, jj[l])),
                lanes1(|l| *at(kin.r, ii[l])),
                lanes1(|l| *at(kin.r, jj[l])),
            )
        };
        let d = xj - xi;
        let d2 = d.norm2();
        let rr = ri + rj;
        let touching = d2.lt(rr * rr).and(d2.ne(zero));
        let intact = M4::from_bools(intact_l);
        let active = touching.or(intact);
        if !active.any() {
            for (l, &k) in ks.iter().enumerate() {
                st.idle(&coefficients.get(k), bl[l], k, &mut acc);
            }
            continue;
        }
        let g = geometry4((ri, rj), (wi, wj), (vi, vj), d, d2);
        // [k_n, k_s, μ] as `Coefficients::get` makes them (k_s = k_n·(k_s/k_n)).
        let pair_kind = Idx4::new(each(
            |l| unsafe { *at(coefficients.kind, ks[l]) } as u32 & 3,
        ));
        let kn = lanes1(|l| unsafe { *at(coefficients.kn, ks[l]) });
        let ks_c = kn * contact_sf_t.lookup(pair_kind);
        let coef = (kn, ks_c, mu_t.lookup(pair_kind));
        let (held_shear, held_normal) = unsafe {
            (
                lanes3(|l| at(st.shear, ks[l])),
                lanes1(|l| *at(st.normal, ks[l])),
            )
        };
        let ct = contact4(&g, coef, held_shear, dt, touching);
        // Each lane's bond record: its own where the bond is intact, else
        // an intact lane's (its results are dropped: `carries` is masked
        // with `intact`), so the loads need no branch a lane. A packet
        // without an intact bond takes the empty record with no limit
        // (pair type 3).
        let intact_bits = intact.bits();
        let (rec, kind, stiff) = if intact_bits != 0 {
            let fill = bl[intact_bits.trailing_zeros() as usize] as usize;
            let b = each(|l| if intact_l[l] { bl[l] as usize } else { fill });
            // SAFETY: intact bonds only, whose records the chunk's scan
            // indexed (checked) under the same links ([`super::live`]),
            // within the bond arrays (the assert after the scan).
            let r = unsafe {
                (
                    each(|l| at(st.recs, b[l] - b0)),
                    Idx4::new(each(|l| *at(inp.bond_kind, b[l]) as u32 & 3)),
                    each(|l| *at(inp.stiffness, b[l])),
                )
            };
            // A bond a kept list marks intact but whose status was set
            // from outside: the scalar law, which reads the status.
            stale_bond |= (0..LANES).any(|l| intact_l[l] && r.0[l].status != BondStatus::Intact);
            r
        } else {
            (
                [&none_rec; LANES],
                Idx4::new([3; LANES]),
                [[1.0, 0.0]; LANES],
            )
        };
        let geo = geo4(
            lanes1(|l| stiff[l][0]),
            lanes1(|l| stiff[l][1]),
            bond_sf_t.lookup(kind),
        );
        let strength = Strength4 {
            tensile: tensile_t.lookup(kind),
            cohesion: cohesion_t.lookup(kind),
            tan_phi: tan_phi_t.lookup(kind),
        };
        let dth = g.dw.scale(dt);
        let bd = bond4(&g, rec, (&geo, strength), dth, beta, dt, intact);
        // The common packet: four live pairs, no break, and the open ones
        // (bonded, apart) held nothing: its results go out in rows, with
        // the values the scalar law would store, and the slip losses are
        // booked in pair order. (Decided before the forces are assembled,
        // so the bond state goes out first and need not live on.)
        // (`holds`: the scalar `normal != 0 || shear != ZERO`, NaN included,
        // as masks: a branch a lane mispredicts where contacts come and go.)
        let holds = held_normal
            .ne(zero)
            .or(held_shear.x.ne(zero))
            .or(held_shear.y.ne(zero))
            .or(held_shear.z.ne(zero));
        let plain = !stale_bond
            && active.bits() == 0xF
            && bd.carries.bits() == intact.bits()
            && holds.and(touching.not()).bits() == 0;
        if !plain {
            // Any other packet (a break, a contact that opens): the scalar
            // law pair by pair, which gives the lanes' bits (the kernels'
            // test), so the packet's results are dropped.
            for e in entry {
                st.scalar_pair((&kin, inp, &cp), e, &mut acc);
            }
            continue;
        }
        {
            let (fs, mb) = (bd.fs_new, bd.mb_new);
            let force = rows(bd.fn_new, fs.x, fs.y, fs.z);
            let moment = rows(bd.mt_new, mb.x, mb.y, mb.z);
            for l in (0..LANES).filter(|&l| intact_l[l]) {
                // SAFETY: an intact bond (the assert after `live_pairs`).
                put_bond(
                    unsafe { at_mut(st.recs, bl[l] as usize - b0) },
                    force[l],
                    moment[l],
                );
            }
        }
        let f0 = touching.select3(g.n.scale(ct.fn_) + ct.fs, V4::splat(Vec3::ZERO));
        let f = bd.carries.select3(f0 + bd.force, f0).round_f32();
        let m = bd.carries.select3(bd.moment, V4::splat(Vec3::ZERO));
        let cx = g.n.cross(f);
        let t_first = cx.scale(-g.li) - m;
        let t_second = cx.scale(-g.lj) + m;
        let shear = touching.select3(ct.fs, V4::splat(Vec3::ZERO));
        let contact = rows(shear.x, shear.y, shear.z, touching.select(ct.fn_, zero));
        let out = rows(f.x, f.y, f.z, t_second.x);
        let out_yz = lane_pairs(t_second.y, t_second.z);
        let first_rows = rows(-f.x, -f.y, -f.z, t_first.x);
        let first_yz = lane_pairs(t_first.y, t_first.z);
        let slide = ct.slide.bits();
        if slide != 0 {
            let (ks_c, loss) = (ks_c.to_array(), ct.loss.to_array());
            for l in (0..LANES).filter(|l| slide >> l & 1 != 0) {
                if ks_c[l] > 0.0 {
                    acc.friction_j += loss[l];
                }
            }
        }
        for (l, &k) in ks.iter().enumerate() {
            // SAFETY: `k` is from `ks`; the first particle by `ends_inside`.
            unsafe {
                put_contact(at_mut(st.shear, k), at_mut(st.normal, k), contact[l]);
                put_out(at_mut(st.out, k), out[l], out_yz[l]);
                add_first(
                    at_mut(st.first_side, ii[l] - pa),
                    first_rows[l],
                    first_yz[l],
                );
            }
        }
    }
    // The last live pairs (fewer than four): the scalar law.
    for &e in tail {
        st.scalar_pair((&kin, inp, &cp), e, &mut acc);
    }
    drop(live);
    if stale_bond || !acc.broken.is_empty() {
        chunk_live.forget();
    }
    acc
}

/// A build of the packet kernel: [`packet_body`] compiled with the CPU
/// features `$features` enabled (the same source; only the encoding
/// differs).
macro_rules! packet_build {
    ($(#[$doc:meta])* $name:ident, $features:literal) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// The CPU must support every feature the build enables.
        #[target_feature(enable = $features)]
        pub(super) unsafe fn $name(
            p: &ParticleSet,
            inp: &PairInput,
            ch: &mut Chunk,
            chunk_live: &mut ChunkLive,
        ) -> PairStep {
            packet_body(p, inp, ch, chunk_live)
        }
    };
}

packet_build!(
    /// The packet kernel compiled for AVX2.
    packet_avx2,
    "avx2"
);
packet_build!(
    /// The packet kernel compiled for AVX2 with AVX-512F and AVX-512VL: the
    /// same 256-bit source, encoded with EVEX (32 vector registers, mask
    /// registers).
    packet_avx512,
    "avx2,avx512f,avx512vl"
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::bonds::BondGeometry;

    /// The geometry the packet kernel derives from [R̄, k̄_n] has the bits of
    /// the stored geometry, over radii from 10 µm to 10 mm and the
    /// stiffnesses and ratios of rock, ice and water bonds.
    #[test]
    fn derived_bond_geometry_has_the_stored_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: the packet kernel never runs");
            return;
        }
        let mut rng = crate::solver::test_rng::Lcg(3);
        let mut rnd = || rng.next();
        for _ in 0..5_000 {
            let rb = [(); LANES].map(|_| 1e-5 * 1e3f64.powf(rnd()));
            let kn = [(); LANES].map(|_| 1e9 * 1e5f64.powf(rnd()));
            let sf = [(); LANES].map(|_| 0.1 + 0.9 * rnd());
            let g = geo4(F4::new(rb), F4::new(kn), F4::new(sf));
            let lanes = [
                g.kn_area,
                g.ks_area,
                g.kn_inertia,
                g.ks_polar,
                g.inv_area,
                g.r_over_i,
                g.r_over_j,
            ]
            .map(|f| f.to_array());
            for l in 0..LANES {
                let s = BondGeometry::from_parts(rb[l], kn[l], sf[l]);
                let want = [
                    s.kn_area,
                    s.ks_area,
                    s.kn_inertia,
                    s.ks_polar,
                    s.inv_area,
                    s.r_over_i,
                    s.r_over_j,
                ];
                for (k, w) in want.iter().enumerate() {
                    assert_eq!(
                        lanes[k][l].to_bits(),
                        w.to_bits(),
                        "field {k} at R̄ {}",
                        rb[l]
                    );
                }
            }
        }
    }
}
