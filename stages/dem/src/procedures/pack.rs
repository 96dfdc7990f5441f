//! `dem.pack`: a dense, bonded cylinder of rock and pore-water particles.
//!
//! Counts from porosity (brief): the water particles fill the saturated share
//! of the pore volume, n·S = N_w·V̄_w / (N_r·V̄_r + N_w·V̄_w), of a particle volume
//! φ·V_cyl (φ the requested solid fraction). Packing by radius expansion
//! (Potyondy & Cundall 2004, §3.1): particles placed at random at reduced
//! radii grow, frictionless, inside the rigid cylinder past the jamming point
//! (to solid fraction [`EXPANSION_SOLID_FRACTION`]), then a servo scales all
//! radii back until the time-averaged mean stress is the target isotropic
//! stress within a stated tolerance, then neighbours with a surface gap ≤ the
//! gap tolerance are bonded, typed by pair.

use crate::error::DemError;
use crate::material::MaterialParams;
use crate::observer::DemObserver;
use crate::particles::{sphere_volume, PairKind, ParticleSet, Phase};
pub use crate::procedures::bonding::install_bonds;
use crate::procedures::bonding::report;
pub use crate::procedures::pack_params::*;
use crate::procedures::servo::servo;
pub use crate::procedures::servo::{
    EXPANSION_SOLID_FRACTION, SERVO_MAX_ROUNDS, SERVO_WINDOW_TRANSITS,
};
use crate::solver::walls::{Wall, WallShape};
use crate::solver::{Solver, SolverConfig};
use crate::specimen::{Cylinder, Specimen};
use crate::vec3::Vec3;
use frostrock_params::Validate;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pack a specimen (see the module doc). Deterministic for a seed.
pub fn pack(
    params: &PackParams,
    seed: u64,
    obs: &mut dyn DemObserver,
) -> Result<Specimen, DemError> {
    params.validate()?;
    let mut notes = Vec::new();
    let (nr, nw, scale) = plan_counts(params, &mut notes)?;
    let cyl = params.cylinder();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let material = params.effective_material();
    let m = &material;
    let mut parts = ParticleSet::default();
    let total = nr + nw;
    // Interleave phases in a seeded order so that water is spread evenly.
    let mut phases: Vec<Phase> = (0..total)
        .map(|k| if k < nw { Phase::Water } else { Phase::Rock })
        .collect();
    for k in (1..phases.len()).rev() {
        let j = rng.random_range(0..=k);
        phases.swap(k, j);
    }
    let phi_req = {
        let mut v = 0.0;
        for ph in &phases {
            let r = if *ph == Phase::Rock {
                params.rock_radii_mm
            } else {
                params.water_radii_mm
            };
            v += mean_sphere_volume(r[0] * 1e-3 * scale, r[1] * 1e-3 * scale);
        }
        v / cyl.volume_m3()
    };
    let shrink0 = (0.25 / phi_req).cbrt().min(1.0);
    // The expansion goes on past the requested solid fraction to
    // EXPANSION_SOLID_FRACTION, beyond the jamming point of a frictionless
    // packing in a cylinder: it ends firmly jammed and compacted, and the
    // servo then decompresses it to the target stress (fast), instead of
    // compressing slowly through the jamming point (slow: there a packing
    // keeps finding room and its stress decays after every growth).
    let grow_to = (EXPANSION_SOLID_FRACTION / phi_req).cbrt().max(1.0);
    let mut final_r = Vec::with_capacity(total as usize);
    for ph in &phases {
        let (r, rho) = match ph {
            Phase::Rock => (params.rock_radii_mm, m.rock.density_kg_m3),
            Phase::Water => (params.water_radii_mm, m.water.density_kg_m3),
        };
        let rad = rng.random_range(r[0]..=r[1]) * 1e-3 * scale;
        let rr = cyl.radius_m - rad;
        let (x, y) = loop {
            let x = rng.random_range(-rr..=rr);
            let y = rng.random_range(-rr..=rr);
            if x * x + y * y <= rr * rr {
                break (x, y);
            }
        };
        let z = rng.random_range(rad..=cyl.height_m - rad);
        parts.push(Vec3::new(x, y, z), rad * shrink0, rho, *ph, 293.15);
        final_r.push(rad);
    }
    // Masses at the final radii; the reference radius grows with the expansion.
    let each = parts
        .phase
        .iter()
        .zip(&mut parts.mass_kg)
        .zip(&mut parts.reference_radius_m);
    for (((ph, mass), rref), &r) in each.zip(&final_r) {
        let rho = match ph {
            Phase::Rock => m.rock.density_kg_m3,
            Phase::Water => m.water.density_kg_m3,
        };
        *mass = rho * sphere_volume(r);
        *rref = r;
    }
    // Renumber in Z-order so that neighbours sit near in memory (the
    // expansion moves particles by about a radius, so the order stays local;
    // the finished specimen is sorted again).
    let order = crate::order::spatial_order(
        &parts.position_m,
        2.0 * final_r.iter().cloned().fold(0.0, f64::max),
    );
    let parts = parts.permuted(&order);
    let final_r: Vec<f64> = order.iter().map(|&o| final_r[o as usize]).collect();
    let e_wall = m.rock_rock.contact_modulus_gpa * 1e9;
    let walls = vec![
        Wall::new(
            WallShape::Cylinder {
                radius_m: cyl.radius_m,
            },
            e_wall,
        ),
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::ZERO,
                normal: Vec3::new(0.0, 0.0, 1.0),
            },
            e_wall,
        ),
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::new(0.0, 0.0, cyl.height_m),
                normal: Vec3::new(0.0, 0.0, -1.0),
            },
            e_wall,
        ),
    ];
    let mut cfg = SolverConfig::for_particles(&parts);
    cfg.skin_m = 0.2 * final_r.iter().sum::<f64>() / final_r.len().max(1) as f64;
    cfg.kernel = params.kernel;
    cfg.energy_check_interval = 0; // radius growth pumps energy in; damping takes it out
                                   // NOTE: bond-free packing; friction off while packing gives a denser assembly.
    let mut pm = m.clone();
    for k in [
        PairKind::RockRock,
        PairKind::RockWater,
        PairKind::WaterWater,
    ] {
        pm.pair_mut(k).friction_coefficient = 0.0;
    }
    let mut s = Solver::new(parts, Vec::new(), walls, pm, 0.0, cfg)?;
    let steps_exp = params.expansion_steps;
    for k in 0..steps_exp {
        let f = shrink0 + (grow_to - shrink0) * ((k + 1) as f64 / steps_exp as f64);
        for (r, r1) in s.state.particles.radius_m.iter_mut().zip(&final_r) {
            *r = r1 * f;
        }
        s.state.refresh_contact_coefficients();
        s.step()?;
        if k % 200 == 0 {
            obs.progress("dem.pack", k, Some(steps_exp), s.state.time_s);
        }
    }
    let steps_after_expansion = s.state.step;
    let servo = servo(&mut s, params, cyl, obs)?;
    let p_now = servo.mean_pa;
    let radius_factor = grow_to * servo.radius_factor;
    notes.push(format!(
        "isotropic stress {:.4} MPa (target {} MPa ± {:.0} %): the mean over a window of {} steps ({} wave transits of the height), the second window after the last of {} radius corrections; it changed by {:+.0} % from the window before (near jamming the stress creeps at fixed radii); {} radius-expansion steps to solid fraction {}, {} servo steps",
        p_now * 1e-6,
        params.isotropic_stress_mpa,
        100.0 * params.stress_tolerance,
        servo.window,
        SERVO_WINDOW_TRANSITS,
        servo.rounds,
        100.0 * servo.drift,
        steps_after_expansion,
        EXPANSION_SOLID_FRACTION.max(phi_req),
        s.state.step - steps_after_expansion
    ));
    if !servo.reached {
        notes.push(format!(
            "servo ended at mean stress {:.3} MPa, outside the target {} MPa ± {:.0} % after {} rounds",
            p_now * 1e-6,
            params.isotropic_stress_mpa,
            100.0 * params.stress_tolerance,
            servo.rounds
        ));
    }
    if (radius_factor - 1.0).abs() > 0.05 {
        notes.push(format!(
            "to reach the target stress the servo scaled all radii by {radius_factor:.3}: the solid fraction {} was {} for these radii",
            params.solid_fraction,
            if radius_factor > 1.0 { "too loose" } else { "too dense" }
        ));
    }
    let stress = if obs.wants_snapshots() {
        crate::solver::measure::particle_stress_pa(&s)
    } else {
        Vec::new()
    };
    let times = s.times();
    let time_s = s.state.time_s;
    let spec = finish(
        s,
        params,
        &material,
        cyl,
        scale * radius_factor,
        p_now,
        notes,
    )?;
    if obs.wants_snapshots() {
        let snap = crate::observer::Snapshot {
            particles: &spec.particles,
            bonds: &spec.bonds,
            cracks: &[],
            stress_pa: &stress,
        };
        obs.snapshot("dem.pack", time_s, &snap);
    }
    obs.phase_times("dem.pack", &times);
    Ok(spec)
}

/// Bond the packed assembly and write the report.
fn finish(
    s: Solver,
    params: &PackParams,
    material: &MaterialParams,
    cyl: Cylinder,
    scale: f64,
    p_now: f64,
    mut notes: Vec<String>,
) -> Result<Specimen, DemError> {
    let steps = s.state.step;
    let mut parts = s.state.particles;
    // The packed radii become the reference radii; masses follow the final size.
    for i in 0..parts.len() {
        let rho = match parts.phase[i] {
            Phase::Rock => material.rock.density_kg_m3,
            Phase::Water => material.water.density_kg_m3,
        };
        parts.reference_radius_m[i] = parts.radius_m[i];
        parts.mass_kg[i] = rho * sphere_volume(parts.radius_m[i]);
        parts.velocity_m_per_s[i] = Vec3::ZERO;
        parts.angular_velocity_rad_per_s[i] = Vec3::ZERO;
    }
    let bonds = install_bonds(&parts, material, params.bond_gap_fraction);
    let report = report(&parts, &bonds, &cyl, scale, p_now, steps);
    if report.floater_count > 0 {
        notes.push(format!(
            "{} particles have fewer than 3 contacts or bonds (floaters)",
            report.floater_count
        ));
    }
    Ok(Specimen {
        cylinder: cyl,
        particles: parts,
        bonds,
        material: material.clone(),
        ice_fraction: 0.0,
        temperature_c: 20.0,
        // The pores' saturation as packed: none without water particles.
        saturation: if report.water_count > 0 {
            params.saturation
        } else {
            0.0
        },
        report,
        notes,
    }
    .spatially_sorted())
}
