//! Integrator and stability tests: energy drift, convergence order, critical
//! time step, hard cases (stiffness contrast, fragmentation, overlaps).

mod common;
use common::*;
use frostrock_dem::solver::bonds::BondRecord;
use frostrock_dem::{DemError, InstabilityCause, MaterialParams, Phase, Vec3};

const R: f64 = 1.0e-3;
/// Surface gap of bonded test assemblies: keeps the (dissipative, frictional)
/// linear contacts open so the bonded system is purely elastic.
const GAP: f64 = 2e-6;

/// A bonded pair along x, particle 1 displaced by `u0` (bond force zero at the
/// start, so it is prestressed via an initial velocity instead): returns the
/// relative displacement after time `t` with step `dt`.
fn pair_oscillation(dt: f64, t: f64, v0: f64) -> (f64, f64) {
    let mut p = particles(&[
        (Vec3::ZERO, R, Phase::Rock),
        (Vec3::new(2.0 * R + GAP, 0.0, 0.0), R, Phase::Rock),
    ]);
    p.velocity_m_per_s[1] = Vec3::new(v0, 0.0, 0.0);
    p.velocity_m_per_s[0] = Vec3::new(-v0, 0.0, 0.0);
    let m = p.mass_kg[0];
    let mut s = solver(
        p,
        vec![BondRecord::new(0, 1)],
        MaterialParams::default(),
        Some(dt),
    );
    let k = s.state.bonds.geometry[0].kn_area;
    let omega = (2.0 * k / m).sqrt();
    // Leapfrog: the stored velocity is v(t − Δt/2); start it so that v(0) = v0.
    let steps = (t / dt).round() as u64;
    for _ in 0..steps {
        s.step().unwrap();
    }
    let u = (s.state.particles.position_m[1].x - s.state.particles.position_m[0].x) - 2.0 * R - GAP;
    // Exact: u(t) = (2·v0/ω)·sin(ω·t) for the velocity given at t = −Δt/2 (phase error O(Δt²)).
    (u, 2.0 * v0 / omega * (omega * steps as f64 * dt).sin())
}

#[test]
fn central_difference_converges_at_second_order() {
    let v0 = 1e-3;
    let dt0 = 2e-8;
    let t = 3e-6;
    let errs: Vec<f64> = [1.0, 0.5, 0.25]
        .iter()
        .map(|f| {
            let (u, ex) = pair_oscillation(dt0 * f, t, v0);
            (u - ex).abs()
        })
        .collect();
    let o1 = (errs[0] / errs[1]).log2();
    let o2 = (errs[1] / errs[2]).log2();
    assert!(
        o1 > 1.8 && o1 < 2.3 && o2 > 1.8 && o2 < 2.3,
        "orders {o1} {o2}, errors {errs:?}"
    );
}

#[test]
fn energy_drift_is_bounded_over_1e5_steps_without_damping() {
    let (mut p, bonds) = bonded_cube_gap(3, R, GAP);
    let mut rng = Lcg(7);
    for v in p.velocity_m_per_s.iter_mut() {
        *v = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 2e-3;
    }
    for w in p.angular_velocity_rad_per_s.iter_mut() {
        *w = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 2.0;
    }
    let mut s = solver(p, bonds, MaterialParams::default(), None);
    let e0 = s.state.energy().total_j();
    let mut lo = f64::MAX;
    let mut hi = f64::MIN;
    let mut first = 0.0;
    let mut last = 0.0;
    let n = 100_000;
    for k in 0..n {
        s.step().unwrap();
        if k % 100 == 0 {
            let e = s.state.energy().total_j();
            lo = lo.min(e);
            hi = hi.max(e);
            if k < 10_000 {
                first += e;
            }
            if k >= n - 10_000 {
                last += e;
            }
        }
    }
    assert_eq!(s.state.bonds.intact(), 54, "no bond may break");
    let fluct = (hi - lo) / e0;
    let drift = (last - first).abs() / first;
    // Leapfrog half-step energies fluctuate O((ωΔt)²); the secular drift must be far smaller.
    assert!(fluct < 0.3, "energy fluctuation {fluct}");
    assert!(drift < 5e-3, "energy drift {drift} over 1e5 steps");
}

#[test]
fn time_step_at_099_critical_is_stable_and_at_11_is_caught() {
    let mk = |factor: f64| {
        let (mut p, bonds) = bonded_cube_gap(2, R, GAP);
        p.velocity_m_per_s[0] = Vec3::new(1e-3, 0.0, 0.0);
        let probe = solver(p.clone(), bonds.clone(), MaterialParams::default(), None);
        let dt = factor * probe.state.critical_dt_s;
        let mut c = frostrock_dem::solver::SolverConfig::for_particles(&p);
        c.damping = 0.0;
        c.fixed_time_step_s = Some(dt);
        frostrock_dem::solver::Solver::new(p, bonds, Vec::new(), MaterialParams::default(), 0.0, c)
    };
    let mut s = mk(0.99).expect("0.99 of critical is accepted");
    let e0 = s.state.energy().total_j();
    for _ in 0..20_000 {
        s.step().expect("stable");
    }
    let e1 = s.state.energy().total_j();
    assert!((e1 - e0).abs() / e0 < 0.5, "energy {e0} -> {e1}");
    match mk(1.1) {
        Err(DemError::Unstable {
            cause: InstabilityCause::TimeStepOverCritical,
            parameter,
            ..
        }) => {
            assert_eq!(parameter, "time_step_s")
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("1.1 × critical must be caught"),
    }
}

#[test]
fn an_unstable_step_forced_past_the_check_is_caught_at_run_time() {
    let (mut p, bonds) = bonded_cube(2, R);
    p.velocity_m_per_s[0] = Vec3::new(1e-3, 0.0, 0.0);
    let probe = solver(p.clone(), bonds.clone(), MaterialParams::default(), None);
    let mut c = frostrock_dem::solver::SolverConfig::for_particles(&p);
    c.damping = 0.0;
    c.fixed_time_step_s = Some(4.0 * probe.state.critical_dt_s);
    c.skip_time_step_check = true;
    let mut s =
        frostrock_dem::solver::Solver::new(p, bonds, Vec::new(), MaterialParams::default(), 0.0, c)
            .unwrap();
    let mut err = None;
    for _ in 0..100_000 {
        if let Err(e) = s.step() {
            err = Some(e);
            break;
        }
    }
    match err {
        Some(DemError::Unstable {
            cause, parameter, ..
        }) => {
            assert!(matches!(
                cause,
                InstabilityCause::EnergyBlowUp
                    | InstabilityCause::NotFinite
                    | InstabilityCause::LeftDomain
            ));
            assert_eq!(parameter, "time_step_safety");
        }
        other => panic!("blow-up not caught: {other:?}"),
    }
}

#[test]
fn stiffness_contrast_1000_to_1_keeps_both_contact_durations() {
    // A soft (liquid-water-like) and a stiff contact side by side: the step is set
    // by the stiff one; the soft collision still has its analytic duration.
    let mut m = MaterialParams::default();
    m.water_water.contact_modulus_gpa = m.rock_rock.contact_modulus_gpa / 1000.0;
    let v0 = 0.2;
    let mut p = particles(&[
        (Vec3::new(0.0, 0.0, 0.0), R, Phase::Rock),
        (Vec3::new(2.0 * R + 1e-7, 0.0, 0.0), R, Phase::Rock),
        (Vec3::new(0.0, 10.0 * R, 0.0), R, Phase::Water),
        (Vec3::new(2.0 * R + 1e-7, 10.0 * R, 0.0), R, Phase::Water),
    ]);
    for (i, s) in [(0, 1.0), (1, -1.0), (2, 1.0), (3, -1.0)] {
        p.velocity_m_per_s[i] = Vec3::new(s * v0, 0.0, 0.0);
    }
    let mw = p.mass_kg[2];
    // Contact onset inside a step costs energy of order ωΔt: a small safety factor
    // keeps it below the 1 % asserted here.
    let mut s = solver_safety(p, vec![], m.clone(), 0.05);
    let kw = frostrock_dem::solver::contacts::contact_normal_stiffness(
        m.water_water.contact_modulus_gpa * 1e9,
        R,
        R,
    );
    let tc_soft = std::f64::consts::PI * (0.5 * mw / kw).sqrt();
    let mut t_soft = 0.0;
    let e0 = s.state.energy().total_j();
    while s.state.time_s < 3.0 * tc_soft {
        s.step().unwrap();
        for (k, pair) in s.state.contacts.pairs.iter().enumerate() {
            if *pair == [2, 3] && s.state.contacts.normal_n[k] > 0.0 {
                t_soft += s.state.dt_s;
            }
        }
    }
    assert!(
        (t_soft - tc_soft).abs() / tc_soft < 5e-3,
        "soft contact {t_soft:e} vs {tc_soft:e}"
    );
    let e1 = s.state.energy().total_j();
    assert!((e1 - e0).abs() / e0 < 1e-2, "energy {e0} -> {e1}");
    assert!(
        s.state.particles.velocity_m_per_s[3].x > 0.99 * v0
            && s.state.particles.velocity_m_per_s[1].x > 0.99 * v0
    );
}

#[test]
fn all_bonds_broken_fragments_fly_apart() {
    let (mut p, bonds) = bonded_cube(3, R);
    let c = Vec3::new(2.0 * R, 2.0 * R, 2.0 * R);
    for i in 0..p.len() {
        p.velocity_m_per_s[i] = (p.position_m[i] - c) * 50.0; // radial burst, 0.1 m/s at the corners
    }
    let mut m = MaterialParams::default();
    m.rock_rock.bond_tensile_strength_mpa = 0.1;
    m.rock_rock.bond_cohesion_mpa = 0.1;
    let mut s = solver(p, bonds, m, None);
    let e0 = s.state.energy().total_j();
    for _ in 0..20_000 {
        s.step().unwrap();
    }
    assert_eq!(s.state.bonds.intact(), 0);
    assert_eq!(s.state.cracks.len(), 54);
    assert_eq!(s.state.contact_count(), 0, "fragments must have separated");
    assert!(s.state.energy().total_j() <= e0 * 1.001);
    // Every particle still moves away from the centre.
    for i in 0..s.state.particles.len() {
        let r = s.state.particles.position_m[i] - c;
        if r.norm() > 1e-9 {
            assert!(s.state.particles.velocity_m_per_s[i].dot(r) > 0.0);
        }
    }
}

#[test]
fn initially_overlapping_particles_separate_with_the_stored_energy() {
    let overlap = 0.3 * R;
    let p = particles(&[
        (Vec3::ZERO, R, Phase::Rock),
        (Vec3::new(2.0 * R - overlap, 0.0, 0.0), R, Phase::Rock),
    ]);
    // Release from rest has an energy error of order (ωΔt)²: small safety factor.
    let mut s = solver_safety(p, vec![], MaterialParams::default(), 0.05);
    let e0 = s.state.energy().total_j();
    assert!(e0 > 0.0);
    while s.state.step < 10 || s.state.contact_count() > 0 {
        s.step().unwrap();
    }
    s.step().unwrap();
    let ek = s.state.energy().kinetic_j;
    assert!((ek - e0).abs() / e0 < 1e-2, "kinetic {ek} vs stored {e0}");
}

/// Σ m·v, kg·m/s, and Σ m·|v| (its scale).
fn momentum(s: &frostrock_dem::solver::Solver) -> (Vec3, f64) {
    let p = &s.state.particles;
    (p.mass_kg.iter().zip(&p.velocity_m_per_s)).fold((Vec3::ZERO, 0.0), |(a, b), (m, v)| {
        (a + *v * *m, b + m * v.norm())
    })
}

#[test]
fn pair_forces_rounded_to_f32_still_cancel_so_momentum_is_kept() {
    // A pair's force is applied as f32 (solver::pairs), the same rounded
    // value on both particles. Were the two sides rounded apart, each pair
    // would leave ~2^-24 of its force unbalanced every step; equal and
    // opposite, only the f64 sums' rounding (~1e-16) is left. Touching
    // contacts (friction) and bonds, no damping, no walls.
    let (mut p, bonds) = bonded_cube(3, R);
    let mut rng = Lcg(11);
    for v in p.velocity_m_per_s.iter_mut() {
        *v = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 2e-3;
    }
    for w in p.angular_velocity_rad_per_s.iter_mut() {
        *w = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5) * 2.0;
    }
    let mut s = solver(p, bonds, MaterialParams::default(), None);
    let (p0, scale) = momentum(&s);
    let mut worst: f64 = 0.0;
    for _ in 0..20_000 {
        s.step().unwrap();
        worst = worst.max((momentum(&s).0 - p0).norm() / scale);
    }
    eprintln!("largest momentum change over 2e4 steps: {worst:e} of Σ m|v|");
    assert!(worst < 1e-12, "momentum changed by {worst:e} of Σ m|v|");
}
