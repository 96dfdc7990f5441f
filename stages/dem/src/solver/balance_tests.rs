//! Tests of the energy balance of [`super::dissipation`]: input (initial +
//! wall work) equals stored (kinetic, rotational, contact, bond, wall) plus
//! dissipated (friction, damping, broken bonds), for a bonded block crushed
//! between platens and for frictional collisions.

use super::bonds::BondRecord;
use super::config::SolverConfig;
use super::step::Solver;
use super::walls::{Wall, WallShape};
use crate::material::MaterialParams;
use crate::particles::{ParticleSet, Phase};
use crate::vec3::Vec3;

use super::test_rng::Lcg;
use super::test_scenes::free_particles;

/// An n³ cubic lattice (spacing `a`) of rock particles of radius 0.95-0.97 r,
/// positions jittered by ±0.025 r so that the chains bend under load (with
/// a = 2r no initial overlap, so the initial energy is only the given
/// motion), every lattice neighbour bonded.
fn jittered_block(n: usize, r: f64, a: f64, seed: u64) -> (ParticleSet, Vec<BondRecord>) {
    let mut rng = Lcg(seed);
    let mut p = ParticleSet::default();
    let id = |i: usize, j: usize, k: usize| ((i * n + j) * n + k) as u32;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let mut jit = || (rng.next() - 0.5) * 0.05 * r;
                let x = Vec3::new(
                    a * i as f64 + jit(),
                    a * j as f64 + jit(),
                    a * k as f64 + jit(),
                );
                let rad = r * (0.95 + 0.02 * rng.next());
                p.push(x, rad, 2600.0, Phase::Rock, 293.15);
            }
        }
    }
    let mut bonds = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                if i + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k), id(i + 1, j, k)));
                }
                if j + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k), id(i, j + 1, k)));
                }
                if k + 1 < n {
                    bonds.push(BondRecord::new(id(i, j, k), id(i, j, k + 1)));
                }
            }
        }
    }
    (p, bonds)
}

/// Platens (stiffness 9e9 N/m) touching the bottom and the top of `p`.
fn platens(p: &ParticleSet) -> Vec<Wall> {
    let (mut zlo, mut zhi) = (f64::MAX, f64::MIN);
    for (x, rad) in p.position_m.iter().zip(&p.radius_m) {
        zlo = zlo.min(x.z - rad);
        zhi = zhi.max(x.z + rad);
    }
    let plane = |z: f64, nz: f64| {
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::new(0.0, 0.0, z),
                normal: Vec3::new(0.0, 0.0, nz),
            },
            9e9,
        )
    };
    vec![plane(zlo, 1.0), plane(zhi, -1.0)]
}

/// Relative residual |input − stored − dissipated| / input.
fn relative_residual(s: &Solver) -> f64 {
    let d = s.state.dissipation();
    d.residual_j(&s.state.energy()).abs() / d.input_j().abs().max(1e-300)
}

/// A solver of free particles `p` (no bonds, no walls, the default
/// material) with the given damping and time-step safety factor.
fn free_solver(p: ParticleSet, damping: f64, time_step_safety: f64) -> Solver {
    let mut cfg = SolverConfig::for_particles(&p);
    cfg.damping = damping;
    cfg.time_step_safety = time_step_safety;
    free_particles(p, cfg)
}

#[test]
fn bonded_block_crushed_by_platens_closes_the_energy_balance() {
    let r = 1e-3;
    let (p, bonds) = jittered_block(6, r, 2.0 * r, 3);
    let walls = platens(&p);
    let mut m = MaterialParams::default();
    m.rock_rock.bond_tensile_strength_mpa = 15.0;
    m.rock_rock.bond_cohesion_mpa = 15.0;
    let mut cfg = SolverConfig::for_particles(&p);
    cfg.damping = 0.7;
    cfg.time_step_safety = 0.5;
    let mut s = Solver::new(p, bonds, walls, m, 0.0, cfg).unwrap();
    // Platens close at 2 × 0.2 m/s: about 2.3 % axial strain over the run.
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.2);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.2);
    let n0 = s.state.bonds.intact();
    let mut worst: f64 = 0.0;
    for k in 0..8000 {
        s.step().unwrap();
        if k % 250 == 249 {
            worst = worst.max(relative_residual(&s));
        }
    }
    let d = s.state.dissipation();
    let e = s.state.energy();
    let broken = n0 - s.state.bonds.intact();
    assert!(
        broken > 20 && s.state.bonds.intact() > 0,
        "{broken} of {n0} bonds broke"
    );
    assert!(d.wall_work_j > 0.0 && d.friction_j > 0.0 && d.damping_j() > 0.0);
    assert!(d.broken_bond_j > 0.0);
    let end = relative_residual(&s);
    eprintln!("crush: worst relative residual {worst:.3e}, at the end {end:.3e}, broken {broken}/{n0}, {d:?}");
    // NOTE: the residual is the O(Δt) error of the incremental springs (each
    // step's increment uses the new geometry, the work the old one), of
    // contact onsets inside a step and of the half-step kinetic energy; it is
    // largest early (onsets at the platens dominate a small input: 1.7e-3
    // measured) and 1.2e-4 of the input at the end.
    assert!(
        worst < 3e-3,
        "worst relative residual {worst:.3e}: {d:?} {e:?}"
    );
    assert!(end < 5e-4, "final relative residual {end:.3e}: {d:?} {e:?}");
    // Each dissipation term is several times the residual: leaving out any
    // of them would fail the test.
    let res = d.residual_j(&e).abs();
    assert!(d.friction_j > 4.0 * res, "{d:?}");
    assert!(d.broken_bond_j > 4.0 * res, "{d:?}");
    assert!(d.damping_rotational_j > 4.0 * res, "{d:?}");
}

#[test]
fn oblique_frictional_collision_closes_the_energy_balance() {
    // Two spheres hit off-centre with spin and slide at the contact; no damping.
    let r = 1e-3;
    let mut p = ParticleSet::default();
    p.push(Vec3::new(0.0, 0.0, 0.0), r, 2600.0, Phase::Rock, 293.15);
    p.push(
        Vec3::new(2.2 * r, 1.0 * r, 0.0),
        0.8 * r,
        2600.0,
        Phase::Rock,
        293.15,
    );
    p.velocity_m_per_s[1] = Vec3::new(-1.0, -0.1, 0.05);
    p.angular_velocity_rad_per_s[0] = Vec3::new(0.0, 0.0, 3000.0);
    let mut s = free_solver(p, 0.0, 0.1);
    let e0 = s.state.energy().total_j();
    let mut touched = false;
    for _ in 0..20_000 {
        s.step().unwrap();
        touched |= s.state.contact_count() > 0;
    }
    assert!(
        touched && s.state.contact_count() == 0,
        "the spheres must meet and part"
    );
    let d = s.state.dissipation();
    assert_eq!(d.damping_j(), 0.0);
    assert!(d.friction_j > 0.05 * e0, "friction must dissipate: {d:?}");
    let res = relative_residual(&s);
    eprintln!("collision: relative residual {res:.3e}, {d:?}");
    assert!(res < 1e-3, "relative residual {res:.3e}: {d:?}");
}

#[test]
fn damped_frictional_gas_closes_the_energy_balance() {
    // 125 spheres with random velocities and spins collide in free space with
    // damping and friction; balance checked all along the run.
    let r = 1e-3;
    let mut rng = Lcg(11);
    let mut p = ParticleSet::default();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..5 {
                let x = Vec3::new(i as f64, j as f64, k as f64) * (2.05 * r);
                p.push(x, r * (0.8 + 0.2 * rng.next()), 2600.0, Phase::Rock, 293.15);
            }
        }
    }
    for i in 0..p.len() {
        let mut u = || rng.next() - 0.5;
        p.velocity_m_per_s[i] = Vec3::new(u(), u(), u()) * 0.5;
        p.angular_velocity_rad_per_s[i] = Vec3::new(u(), u(), u()) * 500.0;
    }
    let mut s = free_solver(p, 0.3, 0.2);
    let mut worst: f64 = 0.0;
    for k in 0..10_000 {
        s.step().unwrap();
        if k % 500 == 499 {
            worst = worst.max(relative_residual(&s));
        }
    }
    let d = s.state.dissipation();
    assert!(d.friction_j > 0.0 && d.damping_j() > 0.0, "{d:?}");
    eprintln!("gas: worst relative residual {worst:.3e}, {d:?}");
    assert!(worst < 2e-3, "worst relative residual {worst:.3e}: {d:?}");
}

#[test]
fn dissipation_is_bit_identical_at_1_2_and_4_threads() {
    let run = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| {
                let (mut p, bonds) = jittered_block(12, 1e-3, 1.9e-3, 5);
                let mut rng = Lcg(9);
                for v in p.velocity_m_per_s.iter_mut() {
                    *v = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 3.0;
                }
                let mut m = MaterialParams::default();
                m.rock_rock.bond_tensile_strength_mpa = 5.0;
                m.rock_rock.bond_cohesion_mpa = 5.0;
                let mut cfg = SolverConfig::for_particles(&p);
                cfg.damping = 0.7;
                let mut s = Solver::new(p, bonds, Vec::new(), m, 0.0, cfg).unwrap();
                for _ in 0..300 {
                    s.step().unwrap();
                }
                let d = s.state.dissipation();
                assert!(d.broken_bond_j > 0.0 && d.friction_j > 0.0);
                [
                    d.friction_j,
                    d.damping_translational_j,
                    d.damping_rotational_j,
                    d.broken_bond_j,
                ]
                .map(f64::to_bits)
            })
    };
    let a = run(1);
    assert_eq!(a, run(2));
    assert_eq!(a, run(4));
}

/// `Solver::force` (gathered on demand from the step's stored outputs): the
/// pair forces cancel in pairs, so the particles' resultants sum to the
/// walls' forces on them, and each resultant is the mass times the
/// undamped acceleration of an undamped step.
#[test]
fn resultant_forces_sum_to_the_platen_forces() {
    let r = 1e-3;
    let (p, bonds) = jittered_block(5, r, 2.0 * r, 5);
    let walls = platens(&p);
    let mut cfg = SolverConfig::for_particles(&p);
    cfg.damping = 0.0;
    let mut s = Solver::new(p, bonds, walls, MaterialParams::default(), 0.0, cfg).unwrap();
    assert!(
        s.force().iter().all(|f| *f == Vec3::ZERO),
        "zero before the first step"
    );
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.2);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.2);
    for _ in 0..400 {
        s.step().unwrap();
    }
    let f = s.force();
    let sum = f.iter().fold(Vec3::ZERO, |a, b| a + *b);
    let scale: f64 = f.iter().map(|v| v.norm()).sum();
    let walls = s
        .state
        .walls
        .iter()
        .fold(Vec3::ZERO, |a, w| a + w.force_on_wall_n);
    assert!(
        walls.norm() > 0.1 * scale / f.len() as f64,
        "the platens push"
    );
    assert!(
        (sum + walls).norm() < 1e-12 * scale,
        "Σ F = {sum:?}, walls {walls:?}, Σ|F| = {scale:e}"
    );
    // One more undamped step: Δv = F·Δt/m with F the step's own force.
    let v0 = s.state.particles.velocity_m_per_s.clone();
    s.step().unwrap();
    let f = s.force();
    for i in 0..f.len() {
        let m = s.state.particles.mass_kg[i] * s.state.mass_factor[i];
        let dv = s.state.particles.velocity_m_per_s[i] - v0[i];
        let want = f[i] * (s.state.dt_s / m);
        assert!(
            (dv - want).norm() <= 1e-12 * want.norm().max(1e-30) + 1e-18,
            "particle {i}"
        );
    }
}
