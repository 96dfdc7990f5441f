//! Helpers shared by the integration tests.
#![allow(dead_code)]

use frostrock_dem::solver::bonds::BondRecord;
use frostrock_dem::solver::{Solver, SolverConfig};
use frostrock_dem::{MaterialParams, ParticleSet, Phase, Vec3};

/// Rock density of the default material, kg/m³.
pub const RHO: f64 = 2600.0;

/// Particles from (position, radius, phase).
pub fn particles(list: &[(Vec3, f64, Phase)]) -> ParticleSet {
    let mut p = ParticleSet::default();
    for (x, r, ph) in list {
        let rho = if *ph == Phase::Rock { RHO } else { 960.0 };
        p.push(*x, *r, rho, *ph, 293.15);
    }
    p
}

/// A solver without damping and with a fixed time step `dt` (None = automatic).
pub fn solver(
    p: ParticleSet,
    bonds: Vec<BondRecord>,
    m: MaterialParams,
    dt: Option<f64>,
) -> Solver {
    let mut c = SolverConfig::for_particles(&p);
    c.damping = 0.0;
    c.fixed_time_step_s = dt;
    Solver::new(p, bonds, Vec::new(), m, 0.0, c).expect("solver builds")
}

/// A solver without damping, automatic step at `safety` × critical.
pub fn solver_safety(
    p: ParticleSet,
    bonds: Vec<BondRecord>,
    m: MaterialParams,
    safety: f64,
) -> Solver {
    let mut c = SolverConfig::for_particles(&p);
    c.damping = 0.0;
    c.time_step_safety = safety;
    Solver::new(p, bonds, Vec::new(), m, 0.0, c).expect("solver builds")
}

/// A simple cubic lattice of n³ rock particles of radius r touching, all neighbours bonded.
pub fn bonded_cube(n: usize, r: f64) -> (ParticleSet, Vec<BondRecord>) {
    bonded_cube_gap(n, r, 0.0)
}

/// As [`bonded_cube`] with a surface gap `gap` between neighbours (so that the
/// linear contacts stay open and the system is purely elastic).
pub fn bonded_cube_gap(n: usize, r: f64, gap: f64) -> (ParticleSet, Vec<BondRecord>) {
    let mut list = Vec::new();
    let id = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let a = 2.0 * r + gap;
                list.push((
                    Vec3::new(a * i as f64, a * j as f64, a * k as f64),
                    r,
                    Phase::Rock,
                ));
            }
        }
    }
    let mut bonds = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                if i + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k) as u32, id(i + 1, j, k) as u32));
                }
                if j + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k) as u32, id(i, j + 1, k) as u32));
                }
                if k + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k) as u32, id(i, j, k + 1) as u32));
                }
            }
        }
    }
    (particles(&list), bonds)
}

/// Deterministic pseudo-random numbers in [0,1) for tests: the unit tests'
/// generator (`src/solver/test_rng.rs`, only compiled for tests).
#[path = "../../src/solver/test_rng.rs"]
mod test_rng;
#[allow(unused_imports)] // not every test binary draws numbers
pub use test_rng::Lcg;
