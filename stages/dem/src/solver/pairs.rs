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

use super::kernel::Kernel;
use super::pair_chunks::{split_chunks, Chunk, PairInput, PairState, PairStep};
use super::pair_scalar::chunk_body;
use super::simd::{self, ChunkLive};
use crate::particles::ParticleSet;
use rayon::prelude::*;

/// One step of contacts and bonds over all pairs (see the module doc), by
/// `kernel`; `live` holds the packet kernel's kept live-pair lists, one a
/// chunk of [`PairInput::links`] ([`simd::live`]).
pub fn compute(
    p: &ParticleSet,
    inp: &PairInput,
    st: PairState,
    live: &mut [ChunkLive],
    kernel: Kernel,
) -> PairStep {
    let chunks = split_chunks(inp.links, st);
    assert_eq!(
        live.len(),
        chunks.len(),
        "pair pass: one kept live list a chunk"
    );
    let parts: Vec<PairStep> = chunks
        .into_par_iter()
        .zip(live.par_iter_mut())
        .map(|(mut ch, live)| run_chunk(kernel, p, inp, &mut ch, live))
        .collect();
    let mut total = PairStep::default();
    for part in parts {
        total.friction_j += part.friction_j;
        total.broken_bond_j += part.broken_bond_j;
        total.broken.extend(part.broken);
    }
    total
}

/// Run one chunk: the packet kernel ([`simd`], four pairs a time in 256-bit
/// lanes) in the build `kernel` names, else the scalar loop.
///
/// NOTE: all give the same bits: Rust never contracts a·b + c into an FMA,
/// every operation stays IEEE-rounded, and the packet kernel does the scalar
/// operations lane by lane in the scalar order (`pairs_tests.rs`). The
/// AVX-512 build is the same source: the compiler may encode it with 32
/// vector registers and mask registers, never with other arithmetic.
fn run_chunk(
    kernel: Kernel,
    p: &ParticleSet,
    inp: &PairInput,
    ch: &mut Chunk,
    live: &mut ChunkLive,
) -> PairStep {
    match kernel {
        Kernel::Packet(build) => simd::pair_chunk(build, p, inp, ch, live),
        Kernel::Scalar => chunk_body(p, inp, ch),
    }
}
