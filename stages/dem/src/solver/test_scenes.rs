//! Scenes the solver's tests share.

use super::bonds::BondRecord;
use super::config::SolverConfig;
use super::step::Solver;
use super::test_rng::Lcg;
use crate::material::MaterialParams;
use crate::particles::{ParticleSet, Phase};
use crate::vec3::Vec3;

/// A cubic lattice of 1 mm rock particles, `n` a side, bonded along y and z
/// (rock-rock bond tensile strength 5 MPa, so bonds break), `spacing_xy_m`
/// apart along x and y (touching below 2 mm) and 2.03 mm along z (bonded
/// pairs 0.03 mm apart), each position moved by up to ±`jitter_m`/2 and
/// each velocity component drawn in ±`speed_m_per_s`/2, from `seed`.
pub fn bonded_lattice(
    n: usize,
    spacing_xy_m: f64,
    jitter_m: f64,
    speed_m_per_s: f64,
    seed: u64,
) -> Solver {
    let mut p = ParticleSet::default();
    let mut rng = Lcg(seed);
    let mut rnd = || rng.next() - 0.5;
    let mut bonds = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let x = Vec3::new(
                    i as f64 * spacing_xy_m,
                    j as f64 * spacing_xy_m,
                    k as f64 * 2.03e-3,
                );
                p.push(
                    x + Vec3::new(rnd(), rnd(), rnd()) * jitter_m,
                    1e-3,
                    2600.0,
                    Phase::Rock,
                    293.15,
                );
                let id = ((i * n + j) * n + k) as u32;
                if k + 1 < n {
                    bonds.push(BondRecord::new(id, id + 1));
                }
                if j + 1 < n {
                    bonds.push(BondRecord::new(id, id + n as u32));
                }
            }
        }
    }
    for v in p.velocity_m_per_s.iter_mut() {
        *v = Vec3::new(rnd(), rnd(), rnd()) * speed_m_per_s;
    }
    let mut m = MaterialParams::default();
    m.rock_rock.bond_tensile_strength_mpa = 5.0;
    let cfg = SolverConfig::for_particles(&p);
    Solver::new(p, bonds, Vec::new(), m, 0.0, cfg).unwrap()
}

/// A solver of the free particles `p`: no bonds, no walls, the default material.
pub fn free_particles(p: ParticleSet, cfg: SolverConfig) -> Solver {
    Solver::new(
        p,
        Vec::new(),
        Vec::new(),
        MaterialParams::default(),
        0.0,
        cfg,
    )
    .unwrap()
}
