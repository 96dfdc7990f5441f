//! The fused pair pass's inputs ([`PairInput`]), the state it updates
//! ([`PairState`]) and what it finds ([`PairStep`]); and their cut into
//! chunks of whole first particles, each owning its pairs, bond records and
//! first-side sums (the layout note of [`super::pairs`]).

use super::bonds::{BondGeometry, BondRecord, BondStrength};
use super::contacts::Coefficients;
use super::pair_links::PairLinks;
use super::side_out::SideOut;
use crate::vec3::Vec3;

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
    pub first_side: &'a mut [[Vec3; 2]],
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
    /// [`super::simd::prefetch`]).
    pub prefetch: bool,
    /// The Verlet list's reference positions, m, and radii, m, for the
    /// kept live lists' gap bounds (None: no pair is skipped untested).
    pub reference: Option<(&'a [Vec3], &'a [f64])>,
    /// Largest gap closure since that reference, m ([`super::simd::live`]).
    pub reach_m: f64,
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
    let firsts = split_at_bounds(st.first_side, &links.chunk_particle);
    outs.into_iter()
        .zip(shears)
        .zip(normals)
        .zip(recs)
        .zip(firsts)
        .enumerate()
        .map(|(c, ((((out, shear), normal), recs), first_side))| Chunk {
            c,
            out,
            shear,
            normal,
            recs,
            first_side,
        })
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
    pub first_side: &'a mut [[Vec3; 2]],
}
