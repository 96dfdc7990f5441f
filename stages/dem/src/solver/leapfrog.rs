//! The integration scheme of the step: each particle's force and torque,
//! gathered from its pairs in a fixed order (pair order,
//! [`super::pair_links::PairLinks::gather`]), gets local non-viscous damping,
//! and the particle is advanced by the central-difference (leapfrog) scheme
//! of PFC:
//!   v(t+Δt/2) = v(t−Δt/2) + (F(t) + F_d)/m·Δt,   x(t+Δt) = x(t) + v(t+Δt/2)·Δt,
//!   ω(t+Δt/2) = ω(t−Δt/2) + (M(t) + M_d)/I·Δt,
//! which is velocity Verlet written on half-step velocities (second order).
//! Local damping (Cundall; Potyondy & Cundall 2004 eq. 4): F_d = −α·|F|·sign(v)
//! per component, α = 0.7 by default.
//!
//! This file holds the pass's inputs and outputs and the damping law; the
//! pass itself is [`super::integrate`] (the scalar update) and
//! [`super::simd`] (the vector one).

use super::pair_links::PairLinks;
use super::side_out::SideOut;
use crate::vec3::Vec3;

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
    pub(super) fn join(self, b: IntegrateFlags) -> IntegrateFlags {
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
    /// Wall force per particle, N.
    pub wall_force_n: &'a [Vec3],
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
    /// Prefetch the outputs to gather (see [`super::simd::prefetch`]).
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
