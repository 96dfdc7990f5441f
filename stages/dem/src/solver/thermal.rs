//! Thermal phase: heat conduction between particles over their bonds and
//! touching contacts (explicit, on its own time step), with latent heat of the
//! pore water taken as an apparent heat capacity.
//!
//! Pipe law (brief; Hahn & Özişik conduction through two spheres in series):
//!   Q_ij = G_ij·(T_j − T_i),  G_ij = Ā / (R_i/k_i + R_j/k_j),
//! which is Q = −k·A·ΔT/Δx for equal conductivities and Δx = R_i + R_j.
//! Ā = π·(λ̄·min(R_i,R_j))² (the bond area of the pair type).
//! Particle balance: C_i·dT_i/dt = Σ_j Q_ij, with
//!   C_i = m_i·c (rock),  C_i = m_i·((1−f)·c_w + f·c_ice + L·df/dT) (water),
//! f(T) the ice fraction of the pore water (from the pore stage).
//! Forward Euler is stable for Δt < min_i C_i/Σ_j G_ij (Gershgorin).

use super::par::Adjacency;
use super::Solver;
use crate::particles::{PairKind, Phase};
use rayon::prelude::*;

/// Latent heat of fusion of water, J/kg.
pub const LATENT_HEAT_J_PER_KG: f64 = 333_550.0;

/// Ice fraction of the pore water as a function of temperature: piecewise
/// linear through (temperature_k, fraction) points sorted by temperature.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IceCurve {
    /// Points (T in K, f ∈ [0,1]), increasing T.
    pub points: Vec<(f64, f64)>,
}

impl IceCurve {
    /// Ice fraction at `t_k` (held constant beyond the ends).
    pub fn fraction(&self, t_k: f64) -> f64 {
        let pts = &self.points;
        match pts.len() {
            0 => 0.0,
            1 => pts[0].1,
            _ => {
                if t_k <= pts[0].0 {
                    return pts[0].1;
                }
                for w in pts.windows(2) {
                    if t_k <= w[1].0 {
                        let s = (t_k - w[0].0) / (w[1].0 - w[0].0).max(1e-300);
                        return w[0].1 + s * (w[1].1 - w[0].1);
                    }
                }
                pts[pts.len() - 1].1
            }
        }
    }

    /// df/dT at `t_k`, 1/K (slope of the segment holding it, 0 outside).
    pub fn slope(&self, t_k: f64) -> f64 {
        for w in self.points.windows(2) {
            if t_k >= w[0].0 && t_k <= w[1].0 && w[1].0 > w[0].0 {
                return (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
            }
        }
        0.0
    }
}

/// The conduction network: pipes, conductances, adjacency, heat capacities.
#[derive(Debug, Clone)]
pub struct ThermalNetwork {
    /// Pipes `[i, j]`.
    pub pairs: Vec<[u32; 2]>,
    /// Conductance of each pipe, W/K.
    pub conductance_w_per_k: Vec<f64>,
    /// Per-particle adjacency.
    pub adjacency: Adjacency,
    /// Particles whose temperature is prescribed (the cooled boundary).
    pub fixed: Vec<bool>,
    heat: Vec<f64>,
}

impl ThermalNetwork {
    /// Build from the solver's intact bonds and touching, unbonded contacts.
    /// `fixed` marks the boundary particles.
    pub fn build(s: &Solver, fixed: Vec<bool>) -> Self {
        let p = &s.state.particles;
        let m = &s.state.material;
        let k_of = |ph: Phase, f: f64| match ph {
            Phase::Rock => m.rock.conductivity_w_per_m_k,
            Phase::Water => {
                (1.0 - f) * m.water.conductivity_w_per_m_k + f * m.ice.conductivity_w_per_m_k
            }
        };
        let mut pipes: Vec<[u32; 2]> = s
            .state
            .bonds
            .records
            .iter()
            .filter(|r| r.status == super::bonds::BondStatus::Intact)
            .map(|r| r.ends)
            .collect();
        for (k, pair) in s.state.contacts.pairs.iter().enumerate() {
            if s.state.contacts.normal_n[k] > 0.0 && !s.state.bonds.is_bonded(*pair) {
                pipes.push(*pair);
            }
        }
        pipes.sort_unstable();
        pipes.dedup();
        let g = pipes
            .iter()
            .map(|&[i, j]| {
                let (i, j) = (i as usize, j as usize);
                let kind = PairKind::of(p.phase[i], p.phase[j]);
                let lam = s.state.table.pairs[kind.index()].radius_multiplier;
                let rb = lam * p.radius_m[i].min(p.radius_m[j]);
                let area = std::f64::consts::PI * rb * rb;
                let f = s.state.ice_fraction();
                area / (p.radius_m[i] / k_of(p.phase[i], f) + p.radius_m[j] / k_of(p.phase[j], f))
            })
            .collect();
        ThermalNetwork {
            adjacency: Adjacency::build(p.len(), &pipes),
            heat: vec![0.0; pipes.len()],
            pairs: pipes,
            conductance_w_per_k: g,
            fixed,
        }
    }

    /// Heat capacity of particle `i` at temperature `t_k`, J/K.
    pub fn capacity(s: &Solver, i: usize, t_k: f64, ice: &IceCurve) -> f64 {
        let p = &s.state.particles;
        let m = &s.state.material;
        match p.phase[i] {
            Phase::Rock => p.mass_kg[i] * m.rock.heat_capacity_j_per_kg_k,
            Phase::Water => {
                let f = ice.fraction(t_k);
                // Latent heat released as f grows on cooling: C += L·m·|df/dT|.
                p.mass_kg[i]
                    * ((1.0 - f) * m.water.heat_capacity_j_per_kg_k
                        + f * m.ice.heat_capacity_j_per_kg_k
                        + LATENT_HEAT_J_PER_KG * ice.slope(t_k).abs())
            }
        }
    }

    /// Largest stable explicit step, s: min_i C_i/Σ_j G_ij (capacities without latent heat, the smallest).
    pub fn stable_time_step(&self, s: &Solver) -> f64 {
        (0..s.state.particles.len())
            .filter(|&i| !self.fixed[i])
            .map(|i| {
                let gsum: f64 = self
                    .adjacency
                    .of(i)
                    .iter()
                    .map(|&e| self.conductance_w_per_k[(e >> 1) as usize])
                    .sum();
                let m = &s.state.material;
                let c = s.state.particles.mass_kg[i]
                    * match s.state.particles.phase[i] {
                        Phase::Rock => m.rock.heat_capacity_j_per_kg_k,
                        Phase::Water => m
                            .water
                            .heat_capacity_j_per_kg_k
                            .min(m.ice.heat_capacity_j_per_kg_k),
                    };
                if gsum > 0.0 {
                    c / gsum
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// One explicit conduction step of `dt_s`; fixed particles keep `fixed_t_k`.
    pub fn step(&mut self, s: &mut Solver, dt_s: f64, fixed_t_k: f64, ice: &IceCurve) {
        let t0 = std::time::Instant::now();
        {
            let temp = &s.state.particles.temperature_k;
            let pairs = &self.pairs;
            let g = &self.conductance_w_per_k;
            self.heat
                .par_iter_mut()
                .enumerate()
                .with_min_len(2048)
                .for_each(|(k, q)| {
                    let [i, j] = pairs[k];
                    *q = g[k] * (temp[j as usize] - temp[i as usize]);
                });
        }
        let cap: Vec<f64> = (0..s.state.particles.len())
            .map(|i| Self::capacity(s, i, s.state.particles.temperature_k[i], ice))
            .collect();
        let adj = &self.adjacency;
        let heat = &self.heat;
        let fixed = &self.fixed;
        s.state
            .particles
            .temperature_k
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, t)| {
                if fixed[i] {
                    *t = fixed_t_k;
                    return;
                }
                let mut q = 0.0;
                for &e in adj.of(i) {
                    let h = heat[(e >> 1) as usize];
                    q += if e & 1 == 0 { h } else { -h };
                }
                *t += dt_s * q / cap[i];
            });
        s.scratch.times.thermal_s += t0.elapsed().as_secs_f64();
    }
}

/// Grow particle radii by `delta_r_m` (thermal expansion, ice growth) and load
/// every intact bond by the matching thermal strain,
/// ΔF̄_n = −k̄_n·Ā·(ΔR_i + ΔR_j), which is the brief's ΔF_n = −k_n·A·α_b·L0·ΔT
/// with L0 = R_i + R_j and α_b the radius-weighted α of the two particles.
/// The energy change is booked into the solver's energy budget.
/// Its wall time (with the two energy evaluations around it) counts as
/// `thermal_s` of the solver's phase times.
pub fn grow(s: &mut Solver, delta_r_m: &[f64]) {
    let t0 = std::time::Instant::now();
    s.external_change(|s| {
        for (r, d) in s.state.particles.radius_m.iter_mut().zip(delta_r_m) {
            *r += d;
        }
        for (rec, g) in s
            .state
            .bonds
            .records
            .iter_mut()
            .zip(&s.state.bonds.geometry)
        {
            if rec.status == super::bonds::BondStatus::Intact {
                let (i, j) = (rec.ends[0] as usize, rec.ends[1] as usize);
                rec.normal_force_n -= g.kn_area * (delta_r_m[i] + delta_r_m[j]);
            }
        }
    });
    s.scratch.times.thermal_s += t0.elapsed().as_secs_f64();
}
