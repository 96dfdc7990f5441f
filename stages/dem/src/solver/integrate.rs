//! Integrate phase: gather each particle's force and torque from its pairs in a
//! fixed order (pair order, [`super::pairs::PairLinks::gather`]), apply local non-viscous damping, advance
//! by the central-difference (leapfrog) scheme of PFC:
//!   v(t+Δt/2) = v(t−Δt/2) + (F(t) + F_d)/m·Δt,   x(t+Δt) = x(t) + v(t+Δt/2)·Δt,
//!   ω(t+Δt/2) = ω(t−Δt/2) + (M(t) + M_d)/I·Δt,
//! which is velocity Verlet written on half-step velocities (second order).
//! Local damping (Cundall; Potyondy & Cundall 2004 eq. 4): F_d = −α·|F|·sign(v)
//! per component, α = 0.7 by default.

use super::pairs::{pair_kernel, PairLinks, SideOut};
use super::par::STEP_CHUNK;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// How many particles ahead the integrate pass prefetches the
/// second-side outputs it will gather.
pub(super) const GATHER_AHEAD: usize = 8;

/// Sign with sign(0) = 0.
#[inline]
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Local non-viscous damping force for force `f` and velocity `v`.
#[inline]
pub fn damping(f: Vec3, v: Vec3, alpha: f64) -> Vec3 {
    Vec3::new(
        -alpha * f.x.abs() * sgn(v.x),
        -alpha * f.y.abs() * sgn(v.y),
        -alpha * f.z.abs() * sgn(v.z),
    )
}

/// What the integrate phase found.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IntegrateFlags {
    /// Some position or velocity is not finite.
    pub not_finite: bool,
    /// Some particle is outside the domain box.
    pub left_domain: bool,
    /// Work of the translational damping force in the step, J.
    pub damping_translational_j: f64,
    /// Work of the rotational damping moment in the step, J.
    pub damping_rotational_j: f64,
    /// Largest squared displacement from the Verlet reference positions
    /// after the step, m² (0 when no reference was given).
    pub moved2_m2: f64,
}

impl IntegrateFlags {
    /// Combine two chunks' results (the caller folds chunks in index order).
    fn join(self, b: IntegrateFlags) -> IntegrateFlags {
        IntegrateFlags {
            not_finite: self.not_finite || b.not_finite,
            left_domain: self.left_domain || b.left_domain,
            damping_translational_j: self.damping_translational_j + b.damping_translational_j,
            damping_rotational_j: self.damping_rotational_j + b.damping_rotational_j,
            moved2_m2: self.moved2_m2.max(b.moved2_m2),
        }
    }
}

/// Inputs of one integration step.
pub struct IntegrateInput<'a> {
    /// Pair links, the second-side pair outputs and the first-side sums.
    pub pairs: (&'a PairLinks, &'a [SideOut], &'a [[Vec3; 2]]),
    /// External (wall) force per particle, N.
    pub ext_force: &'a [Vec3],
    /// Time step, s.
    pub dt_s: f64,
    /// Local damping α.
    pub damping: f64,
    /// Domain box (lower, upper corner), m.
    pub domain: (Vec3, Vec3),
    /// Inertial over physical mass per particle (density and selective mass
    /// scaling), 1 when not scaled.
    pub mass_factor: &'a [f64],
    /// Verlet reference positions (for [`IntegrateFlags::moved2_m2`]); empty
    /// when their count differs from the particles'.
    pub verlet_ref: &'a [Vec3],
    /// Prefetch the outputs to gather (see [`super::prefetch`]).
    pub prefetch: bool,
}

/// The read-only inputs of one step, cut to the particle count.
pub(super) struct Shared<'a> {
    pub inp: &'a IntegrateInput<'a>,
    pub mass: &'a [f64],
    pub rref: &'a [f64],
    pub mfac: &'a [f64],
    pub ext: &'a [Vec3],
    pub firsts: &'a [[Vec3; 2]],
    pub xref: Option<&'a [Vec3]>,
}

/// One chunk's particles from `base`: positions, velocities, angular
/// velocities.
pub(super) struct ChunkState<'a> {
    pub base: usize,
    pub x: &'a mut [Vec3],
    pub v: &'a mut [Vec3],
    pub w: &'a mut [Vec3],
}

/// Advance all particles by one step. The damping work of the step is −Σ (F_d·(v⁻+v⁺)/2 +
/// M_d·(ω⁻+ω⁺)/2)·Δt (see [`super::dissipation`]), summed in fixed chunks.
/// Where the CPU has AVX2 (and the scalar kernels are not forced, as for the
/// pair pass), each particle is updated in one register a vector
/// ([`super::integrate_avx2`]), with the same bits.
pub fn integrate(p: &mut ParticleSet, inp: &IntegrateInput) -> IntegrateFlags {
    let n = p.len();
    let sh = Shared {
        inp,
        mass: &p.mass_kg[..n],
        rref: &p.reference_radius_m[..n],
        mfac: &inp.mass_factor[..n],
        ext: &inp.ext_force[..n],
        firsts: &inp.pairs.2[..n],
        xref: (inp.verlet_ref.len() == n).then_some(inp.verlet_ref),
    };
    let vector = pair_kernel().is_packet();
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
            #[cfg(target_arch = "x86_64")]
            {
                if vector {
                    // SAFETY: the CPU has AVX2 (`pair_kernel` checked it).
                    return unsafe { super::integrate_avx2::advance_chunk(&sh, ch) };
                }
            }
            let _ = vector;
            advance_scalar(&sh, ch)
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
            inp.pairs.0.prefetch_second(inp.pairs.1, i + GATHER_AHEAD);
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
mod tests {
    use super::*;

    #[test]
    fn sign_is_one_minus_one_or_positive_zero() {
        assert_eq!(sgn(2.5).to_bits(), 1.0f64.to_bits());
        assert_eq!(sgn(-1e-300).to_bits(), (-1.0f64).to_bits());
        for x in [0.0, -0.0, f64::NAN] {
            assert_eq!(sgn(x).to_bits(), 0.0f64.to_bits(), "sgn({x})");
        }
    }

    #[test]
    fn damping_opposes_velocity_with_fraction_of_force() {
        let d = damping(Vec3::new(2.0, -3.0, 1.0), Vec3::new(1.0, 1.0, 0.0), 0.7);
        assert!((d.x + 1.4).abs() < 1e-15 && (d.y + 2.1).abs() < 1e-15 && d.z == 0.0);
    }
}
