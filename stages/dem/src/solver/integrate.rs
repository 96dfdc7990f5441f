//! Integrate pass: each particle's force and torque gathered from its pairs
//! and walls, damped, and the particle advanced by the leapfrog scheme of
//! [`super::leapfrog`], in fixed chunks in parallel, each by the scalar
//! update here or the vector one ([`super::simd`]) as the kernel says.

use super::kernel::Kernel;
use super::leapfrog::{damping, ChunkState, IntegrateFlags, IntegrateInput, Shared, GATHER_AHEAD};
use super::par::STEP_CHUNK;
use super::simd;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// Advance all particles by one step. The damping work of the step is −Σ (F_d·(v⁻+v⁺)/2 +
/// M_d·(ω⁻+ω⁺)/2)·Δt (see [`super::dissipation`]), summed in fixed chunks.
/// With a packet `kernel`, as for the pair pass, each particle is updated in
/// one register a vector ([`super::simd::advance_chunk`]), with the same bits.
pub fn integrate(p: &mut ParticleSet, inp: &IntegrateInput, kernel: Kernel) -> IntegrateFlags {
    let n = p.len();
    let sh = Shared {
        inp,
        mass: &p.mass_kg[..n],
        rref: &p.reference_radius_m[..n],
        mfac: &inp.mass_factor[..n],
        ext: &inp.wall_force_n[..n],
        firsts: &inp.pairs.2[..n],
        xref: (inp.verlet_ref.len() == n).then_some(inp.verlet_ref),
    };
    let parts: Vec<IntegrateFlags> = p
        .position_m
        .par_chunks_mut(STEP_CHUNK)
        .zip(p.velocity_m_per_s.par_chunks_mut(STEP_CHUNK))
        .zip(p.angular_velocity_rad_per_s.par_chunks_mut(STEP_CHUNK))
        .enumerate()
        .map(|(c, ((x, v), w))| {
            let ch = ChunkState {
                base: c * STEP_CHUNK,
                x,
                v,
                w,
            };
            match kernel {
                Kernel::Packet(build) => simd::advance_chunk(build, &sh, ch),
                Kernel::Scalar => advance_scalar(&sh, ch),
            }
        })
        .collect();
    parts
        .into_iter()
        .fold(IntegrateFlags::default(), IntegrateFlags::join)
}

/// Advance one chunk's particles (the scalar form).
pub(super) fn advance_scalar(sh: &Shared, ch: ChunkState) -> IntegrateFlags {
    let inp = sh.inp;
    let (lo, hi) = inp.domain;
    let dt = inp.dt_s;
    let alpha = inp.damping;
    let mut acc = IntegrateFlags::default();
    let ChunkState { base, x, v, w } = ch;
    for (k, ((x, v), w)) in x.iter_mut().zip(v.iter_mut()).zip(w.iter_mut()).enumerate() {
        let i = base + k;
        let mut f = sh.ext[i];
        let mut t = Vec3::ZERO;
        if inp.prefetch {
            simd::prefetch_gather(inp.pairs.0, inp.pairs.1, i + GATHER_AHEAD);
        }
        inp.pairs
            .0
            .gather(inp.pairs.1, &sh.firsts[i], i, &mut f, &mut t);
        let m = sh.mass[i] * sh.mfac[i];
        let inertia = 0.4 * m * sh.rref[i] * sh.rref[i];
        let fd = damping(f, *v, alpha);
        let td = damping(t, *w, alpha);
        let (v0, w0) = (*v, *w);
        *v += (f + fd) * (dt / m);
        *w += (t + td) * (dt / inertia);
        *x += *v * dt;
        acc.damping_translational_j -= fd.dot(v0 + *v) * (0.5 * dt);
        acc.damping_rotational_j -= td.dot(w0 + *w) * (0.5 * dt);
        acc.not_finite |= !(x.is_finite() && v.is_finite() && w.is_finite());
        acc.left_domain |=
            x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z;
        if let Some(r) = sh.xref {
            acc.moved2_m2 = acc.moved2_m2.max((*x - r[i]).norm2());
        }
    }
    acc
}

#[cfg(test)]
#[path = "integrate_tests.rs"]
mod tests;
