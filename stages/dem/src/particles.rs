//! The particle set: struct-of-arrays state indexed by a typed [`ParticleId`].

use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Kelvin at 0 °C.
pub const ZERO_C_K: f64 = 273.15;

/// Index of a particle in a [`ParticleSet`].
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, JsonSchema,
)]
pub struct ParticleId(pub u32);

impl ParticleId {
    /// The index as `usize`.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The material a particle stands for.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Mineral skeleton.
    Rock,
    /// Pore water (liquid or, by its ice fraction, frozen).
    Water,
}

/// The three contact/bond pair types of the brief.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum PairKind {
    /// Rock against rock.
    RockRock,
    /// Rock against water.
    RockWater,
    /// Water against water.
    WaterWater,
}

impl PairKind {
    /// The pair type of two phases.
    #[inline]
    pub fn of(a: Phase, b: Phase) -> PairKind {
        match (a, b) {
            (Phase::Rock, Phase::Rock) => PairKind::RockRock,
            (Phase::Water, Phase::Water) => PairKind::WaterWater,
            _ => PairKind::RockWater,
        }
    }

    /// Index 0..3 into per-pair tables.
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }

    /// True when one of the two particles is water.
    #[inline]
    pub fn has_water(self) -> bool {
        self != PairKind::RockRock
    }
}

/// Mechanical and thermal state of all particles, one vector per quantity.
///
/// Spheres: mass `m = ρ·4/3·π·R³`, moment of inertia `I = 2/5·m·R²`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
pub struct ParticleSet {
    /// Centre positions, m.
    pub position_m: Vec<Vec3>,
    /// Translational velocities, m/s (at the half step in the solver).
    pub velocity_m_per_s: Vec<Vec3>,
    /// Angular velocities, rad/s.
    pub angular_velocity_rad_per_s: Vec<Vec3>,
    /// Current radii, m.
    pub radius_m: Vec<f64>,
    /// Reference radii at the reference temperature, m (thermal growth is measured from these).
    pub reference_radius_m: Vec<f64>,
    /// Masses, kg (fixed at packing: growth does not create mass).
    pub mass_kg: Vec<f64>,
    /// Phase of each particle.
    pub phase: Vec<Phase>,
    /// Temperatures, K.
    pub temperature_k: Vec<f64>,
}

impl ParticleSet {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius_m.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.radius_m.is_empty()
    }

    /// Add a particle at rest; mass from `density_kg_m3`.
    pub fn push(
        &mut self,
        position_m: Vec3,
        radius_m: f64,
        density_kg_m3: f64,
        phase: Phase,
        temperature_k: f64,
    ) -> ParticleId {
        let id = ParticleId(self.len() as u32);
        self.position_m.push(position_m);
        self.velocity_m_per_s.push(Vec3::ZERO);
        self.angular_velocity_rad_per_s.push(Vec3::ZERO);
        self.radius_m.push(radius_m);
        self.reference_radius_m.push(radius_m);
        self.mass_kg.push(density_kg_m3 * sphere_volume(radius_m));
        self.phase.push(phase);
        self.temperature_k.push(temperature_k);
        id
    }

    /// Moment of inertia of particle `i`, kg·m² (`2/5·m·R²` of a solid sphere,
    /// with the reference radius so that it does not change with growth).
    #[inline]
    pub fn inertia(&self, i: usize) -> f64 {
        0.4 * self.mass_kg[i] * self.reference_radius_m[i] * self.reference_radius_m[i]
    }

    /// Count of particles of a phase.
    pub fn count(&self, phase: Phase) -> usize {
        self.phase.iter().filter(|p| **p == phase).count()
    }
}

/// Volume of a sphere `4/3·π·R³`, m³.
#[inline]
pub fn sphere_volume(radius_m: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius_m * radius_m * radius_m
}
