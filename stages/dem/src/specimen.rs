//! The `Specimen` artifact: a packed, bonded cylinder (particles, bonds,
//! material) with its packing report. `dem.freeze` and `dem.ucs` take it.

use crate::ice::BondState;
use crate::material::MaterialParams;
use crate::order::spatial_order;
use crate::particles::{PairKind, ParticleSet, Phase};
use crate::solver::bonds::{BondRecord, BondStatus};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Cylinder geometry, axis along z from z = 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Cylinder {
    /// Radius, m.
    pub radius_m: f64,
    /// Height, m.
    pub height_m: f64,
}

impl Cylinder {
    /// Volume π·R²·H, m³.
    pub fn volume_m3(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m * self.height_m
    }
}

/// What the packing achieved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PackReport {
    /// Rock particles.
    pub rock_count: u64,
    /// Water particles.
    pub water_count: u64,
    /// Bonds rock-rock, rock-water, water-water.
    pub bond_counts: [u64; 3],
    /// Void fraction of the cylinder, 1 − Σ V_particle / V_cylinder.
    pub porosity: f64,
    /// Mean contacts + bonds per particle (each pair counted at both ends).
    pub coordination_number: f64,
    /// Particles with fewer than 3 contacts or bonds ("floaters").
    pub floater_count: u64,
    /// Largest overlap, m.
    pub largest_overlap_m: f64,
    /// Largest overlap over the smaller radius of the pair.
    pub largest_overlap_ratio: f64,
    /// Mean stress reached before bonding, Pa (compression positive).
    pub isotropic_stress_pa: f64,
    /// Radius multiplier applied to the requested radii (fit and servo together).
    pub radius_scale: f64,
    /// Mechanical steps the packing took.
    pub steps: u64,
}

impl PackReport {
    /// The report of a specimen laid out by hand rather than packed:
    /// `rock_count` rock particles and `rock_bonds` rock-rock bonds, no
    /// water, no porosity counted, no floaters, overlap or packing stress,
    /// the radii as given and no packing steps.
    pub fn unpacked(rock_count: u64, rock_bonds: u64) -> Self {
        PackReport {
            rock_count,
            water_count: 0,
            bond_counts: [rock_bonds, 0, 0],
            porosity: 0.0,
            coordination_number: 2.0 * rock_bonds as f64 / rock_count as f64,
            floater_count: 0,
            largest_overlap_m: 0.0,
            largest_overlap_ratio: 0.0,
            isotropic_stress_pa: 0.0,
            radius_scale: 1.0,
            steps: 0,
        }
    }
}

/// A packed, bonded specimen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Specimen {
    /// The cylinder the particles fill.
    pub cylinder: Cylinder,
    /// Particle state.
    pub particles: ParticleSet,
    /// Bonds.
    pub bonds: Vec<BondRecord>,
    /// Material the specimen was packed with (freeze and ucs may override).
    pub material: MaterialParams,
    /// Ice fraction of the pore water, 0..1.
    pub ice_fraction: f64,
    /// Temperature of the specimen, °C (20 until `dem.freeze` takes it
    /// elsewhere).
    #[serde(default = "twenty")]
    pub temperature_c: f64,
    /// Degree of saturation of the pores S (the water particles' share of
    /// the pore volume as packed, or after `dem.drain`), 1.
    #[serde(default = "one")]
    pub saturation: f64,
    /// Packing report.
    pub report: PackReport,
    /// Where a reported figure and physics part, and choices made.
    pub notes: Vec<String>,
}

/// Axial extent (low, high z of the particle surfaces), m, of the bonded
/// body: the particles that hold at least one intact bond. Loose particles
/// (liquid water particles, which carry compression only, and rattlers)
/// cannot hold a platen, so a platen closes on the body. All particles when
/// none is bonded.
pub fn body_extent_m(p: &ParticleSet, bonds: &[BondRecord]) -> (f64, f64) {
    let mut held = vec![false; p.len()];
    for b in bonds.iter().filter(|b| b.status == BondStatus::Intact) {
        held[b.ends[0] as usize] = true;
        held[b.ends[1] as usize] = true;
    }
    let any = held.iter().any(|h| *h);
    let mut lo = f64::MAX;
    let mut hi = f64::MIN;
    for ((x, r), h) in p.position_m.iter().zip(&p.radius_m).zip(&held) {
        if *h || !any {
            lo = lo.min(x.z - r);
            hi = hi.max(x.z + r);
        }
    }
    (lo, hi)
}

fn twenty() -> f64 {
    20.0
}
fn one() -> f64 {
    1.0
}

impl Specimen {
    /// The state its bonds feel, quasi-static.
    pub fn bond_state(&self) -> BondState {
        BondState {
            ice_fraction: self.ice_fraction,
            temperature_c: self.temperature_c,
            saturation: self.saturation,
            strain_rate_per_s: 0.0,
        }
    }

    /// Intact bonds of each pair kind.
    pub fn intact_bond_counts(&self) -> [u64; 3] {
        let mut c = [0u64; 3];
        for b in &self.bonds {
            if b.status == BondStatus::Intact {
                let (i, j) = (b.ends[0] as usize, b.ends[1] as usize);
                c[PairKind::of(self.particles.phase[i], self.particles.phase[j]).index()] += 1;
            }
        }
        c
    }

    /// Particles of a phase.
    pub fn count(&self, phase: Phase) -> usize {
        self.particles.count(phase)
    }
}

impl Specimen {
    /// The same specimen with particles renumbered in Z-order of cells of one
    /// diameter, so that neighbours sit close in memory (a large speed-up of
    /// the force loops); bond ends are renumbered to match. Ties keep the old
    /// order, so the result is deterministic.
    pub fn spatially_sorted(mut self) -> Self {
        let p = &self.particles;
        let n = p.len();
        if n == 0 {
            return self;
        }
        let h = 2.0 * p.radius_m.iter().cloned().fold(0.0, f64::max).max(1e-12);
        let order = spatial_order(&p.position_m, h);
        let mut new_of_old = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            new_of_old[old as usize] = new as u32;
        }
        let q = p.permuted(&order);
        self.particles = q;
        for b in &mut self.bonds {
            let (a, c) = (
                new_of_old[b.ends[0] as usize],
                new_of_old[b.ends[1] as usize],
            );
            if a > c {
                // Swapping ends reverses the bond axis n and which particle is
                // "second": the shear force and bending moment (vectors on the
                // second particle) change sign; the twist, a scalar along n
                // on the second particle, does not (its vector n·M̄_t on the
                // new second is −(n·M̄_t) on the old one, as it should be).
                b.shear_force_n = -b.shear_force_n;
                b.bending_moment_n_m = -b.bending_moment_n_m;
                b.ends = [c, a];
            } else {
                b.ends = [a, c];
            }
        }
        self.bonds.sort_by_key(|b| b.ends);
        self
    }
}
