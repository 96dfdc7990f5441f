//! Spatial ordering of particles: a Z-order (Morton) renumbering over cells
//! of about one diameter, so that particles near in space sit near in
//! memory and the pair loops read their neighbours from cache instead of
//! main memory (measured at 65,000 particles: docs/dem-speed.md,
//! "Particles in Z-order").

use crate::particles::ParticleSet;
use crate::vec3::Vec3;

/// Interleave the low 21 bits of three integers (a Morton / Z-order key).
pub fn morton(x: u64, y: u64, z: u64) -> u64 {
    fn spread(mut v: u64) -> u64 {
        v &= 0x1f_ffff;
        v = (v | v << 32) & 0x1f00000000ffff;
        v = (v | v << 16) & 0x1f0000ff0000ff;
        v = (v | v << 8) & 0x100f00f00f00f00f;
        v = (v | v << 4) & 0x10c30c30c30c30c3;
        (v | v << 2) & 0x1249249249249249
    }
    spread(x) | spread(y) << 1 | spread(z) << 2
}

/// The order (new index → old index) of `position_m` by the Morton key of
/// cells of edge `cell_m`, m, from the lower corner of the set; ties keep
/// the old order, so the result is deterministic.
pub fn spatial_order(position_m: &[Vec3], cell_m: f64) -> Vec<u32> {
    let lo = position_m
        .iter()
        .fold(Vec3::new(f64::MAX, f64::MAX, f64::MAX), |a, x| {
            Vec3::new(a.x.min(x.x), a.y.min(x.y), a.z.min(x.z))
        });
    let h = cell_m.max(1e-300);
    let c = |v: f64, l: f64| ((v - l) / h).max(0.0) as u64;
    let mut keyed: Vec<(u64, u32)> = position_m
        .iter()
        .enumerate()
        .map(|(i, x)| (morton(c(x.x, lo.x), c(x.y, lo.y), c(x.z, lo.z)), i as u32))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

impl ParticleSet {
    /// The set renumbered so that new particle k is old particle `order[k]`
    /// (`order` a permutation of 0..len).
    pub fn permuted(&self, order: &[u32]) -> ParticleSet {
        fn perm<T: Copy>(order: &[u32], v: &[T]) -> Vec<T> {
            order.iter().map(|&o| v[o as usize]).collect()
        }
        ParticleSet {
            position_m: perm(order, &self.position_m),
            velocity_m_per_s: perm(order, &self.velocity_m_per_s),
            angular_velocity_rad_per_s: perm(order, &self.angular_velocity_rad_per_s),
            radius_m: perm(order, &self.radius_m),
            reference_radius_m: perm(order, &self.reference_radius_m),
            mass_kg: perm(order, &self.mass_kg),
            phase: perm(order, &self.phase),
            temperature_k: perm(order, &self.temperature_k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_interleaves_bits() {
        assert_eq!(morton(1, 0, 0), 1);
        assert_eq!(morton(0, 1, 0), 2);
        assert_eq!(morton(0, 0, 1), 4);
        assert_eq!(morton(3, 0, 0), 0b1001);
    }

    #[test]
    fn order_is_a_permutation_grouping_near_points() {
        // Two clusters given interleaved: the order puts each cluster together.
        let mut x = Vec::new();
        for k in 0..50 {
            let off = if k % 2 == 0 { 0.0 } else { 10.0 };
            x.push(Vec3::new(off + 0.01 * k as f64, 0.0, 0.0));
        }
        let o = spatial_order(&x, 1.0);
        let mut seen = o.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..50).collect::<Vec<u32>>());
        assert!(o[..25].iter().all(|&i| i % 2 == 0));
        assert!(o[25..].iter().all(|&i| i % 2 == 1));
    }
}
