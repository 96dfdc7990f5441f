//! Walls phase: loading platens (planes) and the packing cylinder, frictionless
//! linear springs against the particles. Each wall keeps the particles within
//! reach (refreshed with the Verlet list) and sums its force over them in index
//! order, so wall totals are deterministic.
//!
//! Particle-wall stiffness: k_n = E_w·π·R²/R = E_w·π·R (the linear
//! deformability law with the wall as a particle of infinite radius and the
//! particle's own radius as length, PFC5 ball-facet convention).

use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The shape of a wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WallShape {
    /// Plane through `point_m` with unit `normal` pointing into the specimen.
    Plane {
        /// A point on the plane, m.
        point_m: Vec3,
        /// Inward unit normal.
        normal: Vec3,
    },
    /// Inside of a cylinder about the z axis through the origin.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
    },
}

/// One wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Shape and position.
    pub shape: WallShape,
    /// Velocity of a plane wall, m/s (ignored for the cylinder).
    pub velocity_m_per_s: Vec3,
    /// Wall contact modulus E_w, Pa.
    pub modulus_pa: f64,
    /// Particles within reach.
    pub candidates: Vec<u32>,
    /// Total force the particles exert on the wall in the last step, N.
    pub force_on_wall_n: Vec3,
    /// Sum of normal force magnitudes on the wall in the last step, N.
    pub normal_force_n: f64,
}

impl Wall {
    /// A wall with no candidates yet.
    pub fn new(shape: WallShape, modulus_pa: f64) -> Self {
        Wall {
            shape,
            velocity_m_per_s: Vec3::ZERO,
            modulus_pa,
            candidates: Vec::new(),
            force_on_wall_n: Vec3::ZERO,
            normal_force_n: 0.0,
        }
    }

    /// Gap between the wall and particle surface (negative = overlap), m,
    /// and the unit normal pointing from the wall into the particle.
    #[inline]
    pub fn gap(&self, x: Vec3, r: f64) -> (f64, Vec3) {
        match self.shape {
            WallShape::Plane { point_m, normal } => ((x - point_m).dot(normal) - r, normal),
            WallShape::Cylinder { radius_m } => {
                let rho = (x.x * x.x + x.y * x.y).sqrt();
                let e = if rho > 0.0 {
                    Vec3::new(x.x / rho, x.y / rho, 0.0)
                } else {
                    Vec3::new(1.0, 0.0, 0.0)
                };
                (radius_m - rho - r, -e)
            }
        }
    }

    /// Refresh the candidate list: particles with gap below `reach_m`.
    pub fn refresh(&mut self, p: &ParticleSet, reach_m: f64) {
        self.candidates = (0..p.len() as u32)
            .filter(|&i| self.gap(p.position_m[i as usize], p.radius_m[i as usize]).0 < reach_m)
            .collect();
    }

    /// Move a plane wall by its velocity over `dt_s`.
    pub fn advance(&mut self, dt_s: f64) {
        if let WallShape::Plane { point_m, .. } = &mut self.shape {
            *point_m += self.velocity_m_per_s * dt_s;
        }
    }

    /// Stiffness against a particle of radius `r`, N/m.
    #[inline]
    pub fn stiffness(&self, r: f64) -> f64 {
        self.modulus_pa * std::f64::consts::PI * r
    }
}

/// Apply every wall's force to `ext_force` (zeroed at the candidates first) and
/// record wall totals. Returns the elastic energy stored in wall contacts, J.
pub fn apply_walls(walls: &mut [Wall], p: &ParticleSet, ext_force: &mut [Vec3]) -> f64 {
    for w in walls.iter() {
        for &i in &w.candidates {
            ext_force[i as usize] = Vec3::ZERO;
        }
    }
    let mut energy = 0.0;
    for w in walls.iter_mut() {
        let mut total = Vec3::ZERO;
        let mut normal = 0.0;
        for &i in &w.candidates {
            let i = i as usize;
            let (g, n) = w.gap(p.position_m[i], p.radius_m[i]);
            if g < 0.0 {
                let k = w.stiffness(p.radius_m[i]);
                let f = n * (-g * k);
                ext_force[i] += f;
                total -= f;
                normal += -g * k;
                energy += 0.5 * k * g * g;
            }
        }
        w.force_on_wall_n = total;
        w.normal_force_n = normal;
    }
    energy
}
