//! The fused pair pass: one loop over the candidate pairs (the Verlet list
//! merged with the intact bonds) computes, per pair, the kinematics once and
//! from them the linear contact ([`super::contacts`]) and the parallel bond
//! ([`super::bonds`]).
//!
//! Layout: pairs are sorted `[i, j]` (i < j), so the pairs of particle i as
//! first particle are the contiguous range `first_start[i]..first_start[i+1]`;
//! bonds are sorted by their ends, so the bonds of a range of first particles
//! are a contiguous range of the records. Work is cut into chunks of whole
//! first particles (≥ [`STEP_CHUNK`] pairs each, fixed by the pair list, not
//! by the thread count); each chunk owns its pairs' state, its bond records
//! and its particles' first-side sums (no shared writes, no atomics).
//! The first-side force and torque of each particle are summed in the pass
//! (in pair order); only the second-side share is stored per pair
//! ([`SideOut`]) and gathered in the integrate pass, over the pairs where the
//! particle is second (listed in `second`, in pair order).
//!
//! Precision: a pair's force is rounded to f32 once a step (round to
//! nearest, within 2^-24 ≈ 6e-8 of it a component) and that rounded force is
//! what both particles get, equal and opposite, so the internal forces still
//! cancel to the f64 sums' rounding; the torques are its moments (plus the
//! bond moment) in f64, the second particle's stored as f32. Everything the
//! pairs hold from step to step (shear springs, normal forces, bond forces and
//! moments) and every sum stays f64, so the rounding does not accumulate in
//! any state: it is a perturbation of 6e-8 of each force, far below the
//! model's own (damping, time step, stiffness calibration). The stored
//! outputs are half the bytes (24 B a pair, not 48 B), which is most of what
//! the step gains: the integrate pass gathers them scattered over the pair
//! list. Mixed precision of this kind (forces in single, accumulation in
//! double) is the default of molecular-dynamics codes such as GROMACS.
//!
//! Determinism: per-chunk loss sums and break lists are folded in chunk order.

use super::bonds::{bond_part, BondGeometry, BondPart, BondRecord, BondStatus, BondStrength};
use super::contacts::{contact_open, contact_part, Coefficients, Kin, PairGeometry};
use super::live::ChunkLive;
use super::par::STEP_CHUNK;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// What a pair exerts on its second particle: force, N, and torque, N·m, as
/// f32 (the first particle gets −force, the same rounded values, and a torque
/// summed in the pass; see the module's precision note).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct SideOut {
    /// Force on the second particle (contact plus bond), N.
    pub force_n: [f32; 3],
    /// Torque on the second particle, N·m.
    pub torque_n_m: [f32; 3],
}

impl SideOut {
    /// Force `force_n` (N) and torque `torque_second` (N·m), each component
    /// rounded to the nearest f32.
    #[inline(always)]
    pub fn new(force_n: Vec3, torque_second: Vec3) -> SideOut {
        let narrow = |v: Vec3| [v.x as f32, v.y as f32, v.z as f32];
        SideOut {
            force_n: narrow(force_n),
            torque_n_m: narrow(torque_second),
        }
    }

    /// Force, N (exact in f64).
    #[inline(always)]
    pub fn force(&self) -> Vec3 {
        widen(self.force_n)
    }

    /// Torque, N·m (exact in f64).
    #[inline(always)]
    pub fn torque(&self) -> Vec3 {
        widen(self.torque_n_m)
    }
}

/// An f32 vector as f64 (exact).
#[inline(always)]
fn widen([x, y, z]: [f32; 3]) -> Vec3 {
    Vec3::new(f64::from(x), f64::from(y), f64::from(z))
}

/// True when a pair that neither touches nor has an intact bond still holds
/// something from the last step: a normal force, a shear spring, or (with a
/// bond record) the bond's last output. Such a pair is opened; any other
/// idle pair changes nothing (the packet kernel skips it).
#[inline(always)]
pub(super) fn holds_force(normal: f64, shear: Vec3, out: &SideOut, has_record: bool) -> bool {
    normal != 0.0 || shear != Vec3::ZERO || (has_record && out.force_n != [0.0; 3])
}

/// "No bond" marker in [`PairLinks::bond_of`].
pub const NO_BOND: u32 = u32::MAX;

/// Index structures linking pairs, bonds and particles (rebuilt with the Verlet list).
#[derive(Debug, Clone, Default)]
pub struct PairLinks {
    /// Bond record index of each pair, or [`NO_BOND`].
    pub bond_of: Vec<u32>,
    /// First particles of chunk c: `chunk_particle[c]..chunk_particle[c+1]`.
    pub chunk_particle: Vec<u32>,
    /// Bond records of chunk c: `chunk_bond[c]..chunk_bond[c+1]`.
    pub chunk_bond: Vec<u32>,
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
        let mut chunk_particle = vec![0u32];
        let mut last = 0u32;
        for i in 0..n {
            if first_start[i + 1] - first_start[last as usize] >= STEP_CHUNK as u32 {
                last = i as u32 + 1;
                chunk_particle.push(last);
            }
        }
        if last as usize != n {
            chunk_particle.push(n as u32);
        }
        let chunk_bond = chunk_particle
            .iter()
            .enumerate()
            .map(|(c, &i)| match c {
                0 => 0,
                _ if i as usize == n => bonds.len() as u32,
                _ => bonds.partition_point(|r| r.ends[0] < i) as u32,
            })
            .collect();
        let mut fill = second_start.clone();
        let mut second = vec![0u32; pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            let j = p[1] as usize;
            second[fill[j] as usize] = k as u32;
            fill[j] += 1;
        }
        PairLinks {
            bond_of,
            chunk_particle,
            chunk_bond,
            first_start,
            second_start,
            second,
        }
    }

    /// Number of chunks.
    pub fn chunk_count(&self) -> usize {
        self.chunk_particle.len().saturating_sub(1)
    }

    /// Hint that the second-side outputs of particle `i` will be gathered
    /// soon (they lie scattered over the pair list); no-op past the end.
    #[inline(always)]
    pub fn prefetch_second(&self, out: &[SideOut], i: usize) {
        if i + 1 < self.second_start.len() {
            let (a, b) = (
                self.second_start[i] as usize,
                self.second_start[i + 1] as usize,
            );
            for &k in &self.second[a..b] {
                // A 24 B output straddles two cache lines at two of every
                // eight pair indices (offsets 48 and 120 of every 192 B),
                // so hint the line of its last f32 as well as its first.
                let o = &out[k as usize];
                super::prefetch::prefetch(o);
                super::prefetch::prefetch(&o.torque_n_m[2]);
            }
        }
    }

    /// Sum the second-side outputs on particle `i` into force `f` and
    /// torque `t` (in pair order), then add its first-side sums `first`.
    #[inline(always)]
    pub fn gather(&self, out: &[SideOut], first: &[Vec3; 2], i: usize, f: &mut Vec3, t: &mut Vec3) {
        let s = &self.second[self.second_start[i] as usize..self.second_start[i + 1] as usize];
        for &k in s {
            let o = &out[k as usize];
            *f += o.force();
            *t += o.torque();
        }
        *f += first[0];
        *t += first[1];
    }
}

/// Cut `v` into consecutive pieces at `bounds` (offsets, first 0, last v.len()).
fn split_at_bounds<'a, T>(mut v: &'a mut [T], bounds: &[u32]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len());
    for w in bounds.windows(2) {
        let (a, b) = std::mem::take(&mut v).split_at_mut((w[1] - w[0]) as usize);
        out.push(a);
        v = b;
    }
    out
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
    /// Per-pair second-side output.
    pub out: &'a mut [SideOut],
    /// Per-particle first-side sums [force, torque].
    pub first: &'a mut [[Vec3; 2]],
    /// Contact shear history.
    pub shear: &'a mut [Vec3],
    /// Contact normal force.
    pub normal: &'a mut [f64],
    /// Bond records.
    pub records: &'a mut [BondRecord],
    /// Kept live-pair lists, one a chunk ([`super::live`]).
    pub live: &'a mut [ChunkLive],
}

/// Constant inputs of the fused pass.
pub struct PairInput<'a> {
    /// Candidate pairs.
    pub pairs: &'a [[u32; 2]],
    /// Contact [k_n, k_s, μ] per pair.
    pub coefficients: Coefficients<'a>,
    /// Bond geometry per record.
    pub geometry: &'a [BondGeometry],
    /// [R̄, k̄_n] per record ([`super::bonds::BondSet::stiffness`]).
    pub stiffness: &'a [[f64; 2]],
    /// k̄_s/k̄_n per pair type, as the geometry was made with.
    pub shear_fraction: [f64; 3],
    /// Pair type per record ([`crate::particles::PairKind::index`]).
    pub bond_kind: &'a [u8],
    /// Bond strength per pair type.
    pub strength: [BondStrength; 3],
    /// Links.
    pub links: &'a PairLinks,
    /// Moment contribution β̄.
    pub beta: f64,
    /// Increment time step, s (0 on the first step).
    pub dt_s: f64,
    /// Prefetch the second particles' kinematics (packet kernel; see
    /// [`super::prefetch`]).
    pub prefetch: bool,
    /// The Verlet list's reference positions, m, and radii, m, for the
    /// kept live lists' gap bounds (None: no pair is skipped untested).
    pub reference: Option<(&'a [Vec3], &'a [f64])>,
    /// Largest gap closure since that reference, m ([`super::live`]).
    pub reach_m: f64,
}

/// One step of contacts and bonds over all pairs (see the module doc).
pub fn compute(p: &ParticleSet, inp: &PairInput, st: PairState) -> PairStep {
    let parts: Vec<PairStep> = split_chunks(inp.links, st)
        .into_par_iter()
        .map(|mut ch| run_chunk(p, inp, &mut ch))
        .collect();
    let mut total = PairStep::default();
    for part in parts {
        total.friction_j += part.friction_j;
        total.broken_bond_j += part.broken_bond_j;
        total.broken.extend(part.broken);
    }
    total
}

/// The mutable state cut into the chunks' pieces, in chunk order (the
/// chunks of `links`: each owns its pairs, bond records and first particles).
pub(super) fn split_chunks<'a>(links: &PairLinks, st: PairState<'a>) -> Vec<Chunk<'a>> {
    let pair_bounds: Vec<u32> = links
        .chunk_particle
        .iter()
        .map(|&i| links.first_start[i as usize])
        .collect();
    let outs = split_at_bounds(st.out, &pair_bounds);
    let shears = split_at_bounds(st.shear, &pair_bounds);
    let normals = split_at_bounds(st.normal, &pair_bounds);
    let recs = split_at_bounds(st.records, &links.chunk_bond);
    let firsts = split_at_bounds(st.first, &links.chunk_particle);
    assert_eq!(
        st.live.len(),
        firsts.len(),
        "pair pass: one kept live list a chunk"
    );
    outs.into_iter()
        .zip(shears)
        .zip(normals)
        .zip(recs)
        .zip(firsts)
        .zip(st.live.iter_mut())
        .enumerate()
        .map(
            |(c, (((((out, shear), normal), recs), first), live))| Chunk {
                c,
                out,
                shear,
                normal,
                recs,
                first,
                live,
            },
        )
        .collect()
}

/// The ranges of one chunk: first particles `pa..pb`, pairs `k0..k1`, and
/// its first bond record `b0` (its records are a contiguous run from there).
#[derive(Debug, Clone, Copy)]
pub(super) struct ChunkRange {
    pub pa: usize,
    pub pb: usize,
    pub k0: usize,
    pub k1: usize,
    pub b0: usize,
}

impl ChunkRange {
    /// Ranges of chunk `c`.
    #[inline(always)]
    pub fn of(links: &PairLinks, c: usize) -> Self {
        let (pa, pb) = (
            links.chunk_particle[c] as usize,
            links.chunk_particle[c + 1] as usize,
        );
        ChunkRange {
            pa,
            pb,
            k0: links.first_start[pa] as usize,
            k1: links.first_start[pb] as usize,
            b0: links.chunk_bond[c] as usize,
        }
    }
}

/// The constant per-pair inputs of the pairs `k0..k1` of a chunk.
pub(super) struct ChunkPairs<'a> {
    pub ends: &'a [[u32; 2]],
    pub coefficients: Coefficients<'a>,
    pub bond_of: &'a [u32],
}

impl<'a> ChunkPairs<'a> {
    /// Slices of `inp` for the pairs `k0..k1`.
    #[inline(always)]
    pub fn of(inp: &PairInput<'a>, k0: usize, k1: usize) -> Self {
        ChunkPairs {
            ends: &inp.pairs[k0..k1],
            coefficients: inp.coefficients.slice(k0, k1),
            bond_of: &inp.links.bond_of[k0..k1],
        }
    }
}

/// One chunk's mutable state.
pub(super) struct Chunk<'a> {
    /// Chunk index.
    pub c: usize,
    /// Second-side outputs of the chunk's pairs.
    pub out: &'a mut [SideOut],
    /// Shear histories of the chunk's pairs.
    pub shear: &'a mut [Vec3],
    /// Normal forces of the chunk's pairs.
    pub normal: &'a mut [f64],
    /// Bond records of the chunk.
    pub recs: &'a mut [BondRecord],
    /// First-side sums of the chunk's first particles.
    pub first: &'a mut [[Vec3; 2]],
    /// The chunk's kept live-pair list (packet kernel).
    pub live: &'a mut ChunkLive,
}

/// Run one chunk: the packet kernel ([`super::pair_packet`], four pairs a
/// time in 256-bit lanes) where the CPU has AVX2, built with AVX-512F/VL
/// too where the CPU has those; else the scalar loop.
///
/// NOTE: all give the same bits: Rust never contracts a·b + c into an FMA,
/// every operation stays IEEE-rounded, and the packet kernel does the scalar
/// operations lane by lane in the scalar order (test below). The AVX-512
/// build is the same source: the compiler may encode it with 32 vector
/// registers and mask registers, never with other arithmetic.
fn run_chunk(p: &ParticleSet, inp: &PairInput, ch: &mut Chunk) -> PairStep {
    #[cfg(target_arch = "x86_64")]
    {
        match pair_kernel() {
            // SAFETY: the CPU supports AVX2, AVX-512F and AVX-512VL (checked
            // by `pair_kernel`).
            PairKernel::PacketAvx512 => return unsafe { run_chunk_avx512(p, inp, ch) },
            // SAFETY: the CPU supports AVX2 (checked by `pair_kernel`).
            PairKernel::PacketAvx2 => return unsafe { run_chunk_avx2(p, inp, ch) },
            PairKernel::Scalar => {}
        }
    }
    chunk_body(p, inp, ch)
}

/// Environment variable that forces the scalar pair kernel when set (for
/// side-by-side timing; every kernel gives the same bits).
pub const SCALAR_KERNEL_ENV: &str = "FROSTROCK_DEM_SCALAR";

/// Environment variable that keeps the packet kernel to its AVX2 build on a
/// CPU with AVX-512 too (for side-by-side timing; the same bits).
pub const AVX2_KERNEL_ENV: &str = "FROSTROCK_DEM_AVX2";

/// Which code runs the pair pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairKernel {
    /// Four pairs at a time in 256-bit lanes, the packet kernel built with
    /// AVX-512F and AVX-512VL enabled as well: 32 vector registers, fewer
    /// spills (1.045–1.054× at 65,004 particles on 2 threads of a Zen 5,
    /// medians of alternated rounds, `docs/dem-speed.md`, "Session 17").
    PacketAvx512,
    /// Four pairs at a time in 256-bit lanes ([`super::pair_packet`]).
    PacketAvx2,
    /// One pair at a time.
    Scalar,
}

impl PairKernel {
    /// Name for reports.
    pub fn name(self) -> &'static str {
        match self {
            PairKernel::PacketAvx512 => "packet-avx512vl",
            PairKernel::PacketAvx2 => "packet-avx2",
            PairKernel::Scalar => "scalar",
        }
    }

    /// Whether it is a build of the packet kernel (the vector integrate
    /// pass and the kept live lists go with it).
    pub fn is_packet(self) -> bool {
        self != PairKernel::Scalar
    }
}

/// The pair kernel of this process: the packet kernel where the CPU has AVX2
/// and [`SCALAR_KERNEL_ENV`] is not set, in its AVX-512 build where the CPU
/// also has AVX-512F and AVX-512VL and [`AVX2_KERNEL_ENV`] is not set
/// (decided once).
pub fn pair_kernel() -> PairKernel {
    static KERNEL: std::sync::OnceLock<PairKernel> = std::sync::OnceLock::new();
    *KERNEL.get_or_init(|| {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::env::var_os(SCALAR_KERNEL_ENV).is_none()
            {
                if std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::env::var_os(AVX2_KERNEL_ENV).is_none()
                {
                    return PairKernel::PacketAvx512;
                }
                return PairKernel::PacketAvx2;
            }
        }
        PairKernel::Scalar
    })
}

/// The packet kernel compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_chunk_avx2(p: &ParticleSet, inp: &PairInput, ch: &mut Chunk) -> PairStep {
    super::pair_packet::packet_body(p, inp, ch)
}

/// The packet kernel compiled for AVX2 with AVX-512F and AVX-512VL: the same
/// 256-bit source, encoded with EVEX (32 vector registers, mask registers).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f,avx512vl")]
unsafe fn run_chunk_avx512(p: &ParticleSet, inp: &PairInput, ch: &mut Chunk) -> PairStep {
    super::pair_packet::packet_body(p, inp, ch)
}

/// All pairs of the chunk's first particles, in pair order.
///
/// NOTE: the arrays are re-sliced to the lengths the loop indexes them with
/// (pair arrays to the chunk's pairs, particle arrays to one length, see
/// [`Kin`]), so the compiler drops most bounds checks; same operations.
#[inline(always)]
fn chunk_body(p: &ParticleSet, inp: &PairInput, ch: &mut Chunk) -> PairStep {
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
    for (w, fi) in starts.windows(2).zip(ch.first.iter_mut()) {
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

#[cfg(all(test, target_arch = "x86_64"))]
#[path = "pairs_tests.rs"]
mod tests;
