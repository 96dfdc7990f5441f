//! What a pair hands its second particle each step ([`SideOut`], stored per
//! pair as f32: see the precision note of [`super::pairs`]), and the test of
//! an idle pair that still holds something from the last step.

use crate::vec3::Vec3;
use serde::{Deserialize, Serialize};

/// What a pair exerts on its second particle: force, N, and torque, N·m, as
/// f32 (the first particle gets −force, the same rounded values, and a torque
/// summed in the pass; see the module's precision note).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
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
