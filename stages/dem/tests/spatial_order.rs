//! Renumbering a specimen in Z-order (`Specimen::spatially_sorted`) changes
//! nothing physical: a loaded bond whose ends swap gives the same forces and
//! torques on the same particles afterwards.

use frostrock_dem::solver::bonds::BondRecord;
use frostrock_dem::solver::{Solver, SolverConfig};
use frostrock_dem::{Cylinder, MaterialParams, PackReport, ParticleSet, Phase, Specimen, Vec3};

/// Force and torque on each particle after one step of `spec`'s state.
fn loads(spec: &Specimen) -> Vec<(Vec3, Vec3)> {
    let mut cfg = SolverConfig::for_particles(&spec.particles);
    cfg.damping = 0.0;
    let mut s = Solver::new(
        spec.particles.clone(),
        spec.bonds.clone(),
        Vec::new(),
        spec.material.clone(),
        0.0,
        cfg,
    )
    .unwrap();
    let v0 = s.state.particles.velocity_m_per_s.clone();
    let w0 = s.state.particles.angular_velocity_rad_per_s.clone();
    s.step().unwrap();
    // Recover F and M from the velocity change (no damping, no walls).
    (0..s.state.particles.len())
        .map(|i| {
            let m = s.state.particles.mass_kg[i];
            let inertia = s.state.particles.inertia(i);
            (
                (s.state.particles.velocity_m_per_s[i] - v0[i]) * (m / s.state.dt_s),
                (s.state.particles.angular_velocity_rad_per_s[i] - w0[i])
                    * (inertia / s.state.dt_s),
            )
        })
        .collect()
}

#[test]
fn a_loaded_bond_with_swapped_ends_gives_the_same_loads() {
    // Particle 0 above particle 1: the Z-order puts 1 first, so the bond's
    // ends swap. Load the bond in tension, shear, bending and twist first.
    let two = || {
        let mut p = ParticleSet::default();
        p.push(
            Vec3::new(0.0, 0.0, 2.0e-3),
            1.0e-3,
            2600.0,
            Phase::Rock,
            293.15,
        );
        p.push(
            Vec3::new(0.1e-3, 0.0, 0.0),
            1.0e-3,
            2600.0,
            Phase::Rock,
            293.15,
        );
        p
    };
    let material = MaterialParams::default();
    let mut s = Solver::new(
        two(),
        vec![BondRecord::new(0, 1)],
        Vec::new(),
        material.clone(),
        0.0,
        SolverConfig::for_particles(&two()),
    )
    .unwrap();
    s.state.particles.velocity_m_per_s[0] = Vec3::new(0.02, -0.01, 0.03);
    s.state.particles.angular_velocity_rad_per_s[0] = Vec3::new(3.0, -2.0, 40.0);
    s.state.particles.angular_velocity_rad_per_s[1] = Vec3::new(-1.0, 5.0, -25.0);
    for _ in 0..5 {
        s.step().unwrap();
    }
    let b = s.state.bonds.records[0];
    assert!(b.twist_moment_n_m.abs() > 0.0 && b.bending_moment_n_m.norm() > 0.0);
    assert!(b.shear_force_n.norm() > 0.0 && b.normal_force_n != 0.0);
    let spec = Specimen {
        cylinder: Cylinder {
            radius_m: 5e-3,
            height_m: 5e-3,
        },
        particles: s.state.particles.clone(),
        bonds: s.state.bonds.records.clone(),
        material,
        ice_fraction: 0.0,
        temperature_c: 20.0,
        saturation: 0.0,
        report: PackReport::unpacked(2, 1),
        notes: Vec::new(),
    };
    let sorted = spec.clone().spatially_sorted();
    assert_eq!(sorted.particles.position_m[0], spec.particles.position_m[1]);
    let a = loads(&spec);
    let z = loads(&sorted);
    for (old, new) in [(0usize, 1usize), (1, 0)] {
        let (fa, ta) = a[old];
        let (fz, tz) = z[new];
        // A pair's force and its second particle's torque are applied as
        // f32 (solver::pairs): within 2^-24 of the exact values a component,
        // so within f32::EPSILON = 2^-23 of each other.
        let tol = f64::from(f32::EPSILON);
        assert!(
            (fa - fz).norm() <= tol * fa.norm(),
            "force {fa:?} vs {fz:?}"
        );
        assert!(
            (ta - tz).norm() <= tol * ta.norm(),
            "torque {ta:?} vs {tz:?}"
        );
    }
}
