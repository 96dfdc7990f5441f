//! What freezing water does to the particle assembly in `dem.freeze`: the
//! frost growth of the water that the pores cannot take, stopped where the
//! ice pressure reaches what the pores sustain, and the ice bonds that form
//! on the water pairs.

use crate::particles::{sphere_volume, PairKind, Phase};
use crate::procedures::bonding::close_pairs;
use crate::solver::bonds::BondRecord;
use crate::solver::measure::particle_stress_pa;
use crate::solver::Solver;

/// Volume strain of the water that must push on the skeleton at ice
/// fraction `f`: the pore water S·(1 + g·f) beyond the pore space, per unit
/// water, max(0, S·(1 + g·f) − 1)/S (0 without water). A saturated rock
/// takes it all (g·f); below S = 1/(1 + g·f) the air in the pores takes it.
pub fn excess_volume_strain(saturation: f64, g: f64, f: f64) -> f64 {
    if saturation.is_nan() || saturation <= 0.0 {
        return 0.0;
    }
    (saturation * (1.0 + g * f) - 1.0).max(0.0) / saturation
}

/// One increment of frost growth: the excess volume strain of the water
/// particles goes from `from` to `to` (of their unfrozen volume), except on
/// particles at the pressure `limit_pa`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Growth {
    /// Excess volume strain before the increment, 1.
    pub from: f64,
    /// Excess volume strain after it, 1.
    pub to: f64,
    /// Mean stress at which a particle's ice stops growing, Pa (None: no limit).
    pub limit_pa: Option<f64>,
}

impl Growth {
    /// Radius step of a water particle of unfrozen radius `r0_m`, m:
    /// r0·((1 + to)^(1/3) − (1 + from)^(1/3)), so that its volume is
    /// V0·(1 + ε) at any ice fraction whatever the increments.
    pub fn radius_step(&self, r0_m: f64) -> f64 {
        r0_m * ((1.0 + self.to).cbrt() - (1.0 + self.from).cbrt())
    }
}

/// The water particles at the free surface of the specimen: within one
/// largest particle diameter of its mantle (radius `cylinder_radius_m`) or
/// of the ends of its bonded body. There the excess of the water that
/// freezes escapes through the open pores (ice extrudes from a freezing
/// face) instead of pushing on the skeleton, so they do not grow by it.
pub fn at_free_surface(s: &Solver, cylinder_radius_m: f64) -> Vec<bool> {
    let p = &s.state.particles;
    let d = 2.0 * p.radius_m.iter().cloned().fold(0.0, f64::max);
    let (lo, hi) = crate::specimen::body_extent_m(p, s.state.bond_records());
    (0..p.len())
        .map(|i| {
            let x = p.position_m[i];
            let rho = (x.x * x.x + x.y * x.y).sqrt();
            p.phase[i] == Phase::Water
                && (rho + p.radius_m[i] > cylinder_radius_m - d
                    || x.z - p.radius_m[i] < lo + d
                    || x.z + p.radius_m[i] > hi - d)
        })
        .collect()
}

/// Which particles' ice stops growing: those of `surface`
/// ([`at_free_surface`]) and the water particles whose mean stress
/// (Love–Weber average, compression positive) has reached `limit`.
pub fn blocked(s: &Solver, surface: &[bool], limit_pa: Option<f64>) -> Vec<bool> {
    let stress = limit_pa.map(|_| particle_stress_pa(s));
    (0..s.state.particles.len())
        .map(|i| {
            surface.get(i).copied().unwrap_or(false)
                || match (&stress, limit_pa) {
                    (Some(st), Some(limit)) => {
                        s.state.particles.phase[i] == Phase::Water
                            && (st[i][0] + st[i][1] + st[i][2]) / 3.0 >= limit
                    }
                    _ => false,
                }
        })
        .collect()
}

/// Volume of growth asked for and taken in one increment, m³.
pub fn asked_and_taken(s: &Solver, g: &Growth, blocked: &[bool]) -> (f64, f64) {
    let p = &s.state.particles;
    let (mut asked, mut taken) = (0.0, 0.0);
    for i in 0..p.len() {
        if p.phase[i] != Phase::Water {
            continue;
        }
        let v = sphere_volume(p.reference_radius_m[i]) * (g.to - g.from);
        asked += v;
        if !blocked.get(i).copied().unwrap_or(false) {
            taken += v;
        }
    }
    (asked, taken)
}

/// New ice bonds: every pair with a water particle whose surface gap is at
/// most `gap_fraction` × the mean radius and which has no bond record (an
/// intact one, or one that broke: a crack in the ice stays a crack).
pub fn ice_bonds(s: &Solver, gap_fraction: f64) -> Vec<BondRecord> {
    let records = &s.state.bonds.records;
    close_pairs(&s.state.particles, gap_fraction, PairKind::has_water)
        .into_iter()
        .filter(|pair| records.binary_search_by_key(pair, |r| r.ends).is_err())
        .map(|[i, j]| BondRecord::new(i, j))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_excess_is_what_the_air_cannot_take() {
        let g = 0.0909;
        assert!((excess_volume_strain(1.0, g, 1.0) - g).abs() < 1e-15);
        assert!((excess_volume_strain(1.0, g, 0.5) - 0.5 * g).abs() < 1e-15);
        assert_eq!(excess_volume_strain(0.9, g, 1.0), 0.0, "0.9·1.0909 < 1");
        assert_eq!(excess_volume_strain(0.0, g, 1.0), 0.0);
        let s = 0.95;
        assert!((excess_volume_strain(s, g, 1.0) - (s * (1.0 + g) - 1.0) / s).abs() < 1e-15);
        // Increments add up to the whole growth.
        let steps: Vec<f64> = (0..=10)
            .map(|k| excess_volume_strain(1.0, g, k as f64 / 10.0))
            .collect();
        let r: f64 = steps
            .windows(2)
            .map(|w| {
                Growth {
                    from: w[0],
                    to: w[1],
                    limit_pa: None,
                }
                .radius_step(1.0)
            })
            .sum();
        assert!((r - ((1.0 + g).cbrt() - 1.0)).abs() < 1e-15);
    }
}
