//! Two-particle analytic tests: collision duration and restitution of the
//! linear contact, stiffness and break loads of the parallel bond.

mod common;
use common::*;
use frostrock_dem::material::PairTable;
use frostrock_dem::solver::bonds::{BondGeometry, BondRecord, BondSet, BondStatus};
use frostrock_dem::solver::contacts::contact_normal_stiffness;
use frostrock_dem::{MaterialParams, Phase, Vec3};
use std::f64::consts::PI;

const R: f64 = 1.0e-3;

#[test]
fn normal_collision_has_analytic_duration_and_unit_restitution() {
    // Head-on collision, no damping: t_c = π·√(m*/k_n), m* = m/2, e = 1.
    let v0 = 0.5;
    let mut p = particles(&[
        (Vec3::new(0.0, 0.0, 0.0), R, Phase::Rock),
        (Vec3::new(2.0 * R + 1e-6, 0.0, 0.0), R, Phase::Rock),
    ]);
    p.velocity_m_per_s[0] = Vec3::new(v0, 0.0, 0.0);
    p.velocity_m_per_s[1] = Vec3::new(-v0, 0.0, 0.0);
    let m = p.mass_kg[0];
    let mat = MaterialParams::default();
    let kn = contact_normal_stiffness(mat.rock_rock.contact_modulus_gpa * 1e9, R, R);
    let tc = PI * (0.5 * m / kn).sqrt();
    let dt = tc / 2000.0;
    let mut s = solver(p, vec![], mat, Some(dt));
    let mut in_contact = 0u64;
    for _ in 0..10_000 {
        s.step().unwrap();
        if s.state.contacts.normal_n.first().copied().unwrap_or(0.0) > 0.0 {
            in_contact += 1;
        }
    }
    let measured = in_contact as f64 * dt;
    assert!(
        (measured - tc).abs() / tc < 2e-3,
        "contact duration {measured:e} vs analytic {tc:e}"
    );
    let v_after = s.state.particles.velocity_m_per_s[1].x;
    assert!(
        (v_after - v0).abs() / v0 < 1e-3,
        "restitution {}",
        v_after / v0
    );
}

/// A bonded pair along x, driven kinematically: particle 1 moves/rotates at a
/// constant rate; returns the bond set after `steps` steps and the geometry.
fn drive(
    v: Vec3,
    w: Vec3,
    steps: usize,
    dt: f64,
    mat: &MaterialParams,
) -> (BondSet, BondGeometry, Vec<usize>) {
    let mut p = particles(&[
        (Vec3::new(0.0, 0.0, 0.0), R, Phase::Rock),
        (Vec3::new(2.0 * R, 0.0, 0.0), R, Phase::Rock),
    ]);
    let table = PairTable::new(mat, &0.0.into());
    let mut b = BondSet::new(vec![BondRecord::new(0, 1)], &p, &table);
    let g = b.geometry[0];
    let mut broke_at = Vec::new();
    for k in 0..steps {
        p.velocity_m_per_s[1] = v;
        p.angular_velocity_rad_per_s[1] = w;
        if b.compute(&p, &table, dt) {
            broke_at.push(k + 1);
        }
        p.position_m[1] += v * dt;
    }
    (b, g, broke_at)
}

#[test]
fn bond_tension_stiffness_and_break_load_are_analytic() {
    let mat = MaterialParams::default();
    let dt = 1e-8;
    let v = 1e-3; // m/s → displacement per step 1e-11 m
    let (b, g, _) = drive(Vec3::new(v, 0.0, 0.0), Vec3::ZERO, 100, dt, &mat);
    let k = g.kn_area;
    // k̄_n·Ā = Ē/(2R)·π·R² for λ̄ = 1.
    let expect_k = mat.rock_rock.bond_modulus_gpa * 1e9 / (2.0 * R) * PI * R * R;
    assert!((k - expect_k).abs() / expect_k < 1e-12);
    let u = v * dt * 100.0;
    assert!((b.records[0].normal_force_n - k * u).abs() / (k * u) < 1e-9);
    // Break: σ̄ = F̄n/Ā ≥ σ̄_c at u = σ̄_c·Ā/k.
    let sigma_c = mat.rock_rock.bond_tensile_strength_mpa * 1e6;
    let u_break = sigma_c * g.area_m2() / k;
    let steps = (u_break / (v * dt)) as usize + 5;
    let (b, _, broke) = drive(Vec3::new(v, 0.0, 0.0), Vec3::ZERO, steps, dt, &mat);
    assert_eq!(b.records[0].status, BondStatus::BrokenTensile);
    let u_at = broke[0] as f64 * v * dt;
    assert!(
        (u_at - u_break).abs() / u_break < 1e-3,
        "broke at {u_at:e}, analytic {u_break:e}"
    );
}

#[test]
fn bond_shear_stiffness_and_break_load_are_analytic() {
    let mat = MaterialParams::default();
    let (dt, v) = (1e-8, 1e-3);
    let (b, g, _) = drive(Vec3::new(0.0, v, 0.0), Vec3::ZERO, 50, dt, &mat);
    let ks = g.ks_area;
    let kn = g.kn_area;
    assert!((kn / ks - mat.rock_rock.bond_stiffness_ratio).abs() < 1e-12);
    // Small rotation of the axis: |F_s| = k_s·u to first order.
    let u = v * dt * 50.0;
    let fs = b.records[0].shear_force_n.norm();
    assert!((fs - ks * u).abs() / (ks * u) < 1e-6, "{fs} vs {}", ks * u);
    // Shear break (σ̄ ≈ 0): τ̄ = |F̄s|/Ā ≥ c̄.
    let c = mat.rock_rock.bond_cohesion_mpa * 1e6;
    // The pair separates by √(L²+u²) − L as it shears, a bond tension that lowers
    // τ̄_c = c̄ − σ̄·tan φ̄: solve k̄_s·u = c̄ − k̄_n·(√(L²+u²) − L)·tan φ̄ by bisection.
    let l = 2.0 * R;
    let tan_phi = mat.rock_rock.bond_friction_angle_deg.to_radians().tan();
    let resid = |u: f64| {
        g.ks_pa_per_m() * u - (c - g.kn_pa_per_m() * ((l * l + u * u).sqrt() - l) * tan_phi)
    };
    let (mut lo, mut hi) = (0.0, 2.0 * c / g.ks_pa_per_m());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if resid(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let u_break = 0.5 * (lo + hi);
    let v2 = 1e-1;
    let steps = (u_break / (v2 * dt)) as usize + 5;
    let (b, _, broke) = drive(Vec3::new(0.0, v2, 0.0), Vec3::ZERO, steps, dt, &mat);
    assert_eq!(b.records[0].status, BondStatus::BrokenShear);
    let u_at = broke[0] as f64 * v2 * dt;
    assert!(
        (u_at - u_break).abs() / u_break < 2e-3,
        "broke at {u_at:e}, analytic {u_break:e}"
    );
}

#[test]
fn bond_twist_and_bending_stiffness_and_break_moments_are_analytic() {
    let mat = MaterialParams::default();
    let dt = 1e-8;
    let w = 1.0; // rad/s → 1e-8 rad per step
                 // Twist about the bond axis: M̄_t = k̄_s·J̄·θ; breaks when |M̄_t|·R̄/J̄ ≥ c̄.
    let (b, g, _) = drive(Vec3::ZERO, Vec3::new(w, 0.0, 0.0), 100, dt, &mat);
    let th = w * dt * 100.0;
    let mt = b.records[0].twist_moment_n_m;
    assert!((mt.abs() - g.ks_polar * th).abs() / (g.ks_polar * th) < 1e-9);
    let c = mat.rock_rock.bond_cohesion_mpa * 1e6;
    let th_break = c * g.polar_m4() / g.radius_m / (g.ks_polar);
    let steps = (th_break / (w * dt)) as usize + 5;
    let (b2, _, broke) = drive(Vec3::ZERO, Vec3::new(w, 0.0, 0.0), steps, dt, &mat);
    assert_eq!(b2.records[0].status, BondStatus::BrokenShear);
    assert!((broke[0] as f64 * w * dt - th_break).abs() / th_break < 1e-3);
    // Bending about z: M̄_b = k̄_n·Ī·θ at the first order (the contact point also
    // shears by R·θ, which the shear force takes: check the moment only).
    let (b, g, _) = drive(Vec3::ZERO, Vec3::new(0.0, 0.0, w), 100, dt, &mat);
    let mb = b.records[0].bending_moment_n_m.norm();
    let expect = g.kn_inertia * th;
    assert!((mb - expect).abs() / expect < 1e-6, "{mb} vs {expect}");
    // Break in tension by bending when β̄·|M̄_b|·R̄/Ī ≥ σ̄_c (shear part below c̄ here).
    let sigma_c = mat.rock_rock.bond_tensile_strength_mpa * 1e6;
    let th_break = sigma_c * g.inertia_m4() / g.radius_m / (g.kn_inertia);
    let steps = (th_break / (w * dt)) as usize + 5;
    let (b3, _, broke) = drive(Vec3::ZERO, Vec3::new(0.0, 0.0, w), steps, dt, &mat);
    assert_eq!(b3.records[0].status, BondStatus::BrokenTensile);
    assert!((broke[0] as f64 * w * dt - th_break).abs() / th_break < 1e-3);
}

#[test]
fn compression_raises_shear_strength_by_the_friction_angle() {
    // τ̄_c = c̄ − σ̄·tan φ̄ with σ̄ = F̄n/Ā < 0 in compression.
    let mat = MaterialParams::default();
    let p = particles(&[
        (Vec3::new(0.0, 0.0, 0.0), R, Phase::Rock),
        (Vec3::new(2.0 * R, 0.0, 0.0), R, Phase::Rock),
    ]);
    let table = PairTable::new(&mat, &0.0.into());
    let mut b = BondSet::new(vec![BondRecord::new(0, 1)], &p, &table);
    let g = b.geometry[0];
    let c = mat.rock_rock.bond_cohesion_mpa * 1e6;
    let sigma = -20e6;
    b.records[0].normal_force_n = sigma * g.area_m2();
    // Shear stress just below and just above c̄ + 20 MPa·tan 45°.
    let tau_c = c - sigma * (45f64).to_radians().tan();
    b.records[0].shear_force_n = Vec3::new(0.0, 0.999 * tau_c * g.area_m2(), 0.0);
    assert!(!b.compute(&p, &table, 1e-9));
    b.records[0].shear_force_n = Vec3::new(0.0, 1.001 * tau_c * g.area_m2(), 0.0);
    assert!(b.compute(&p, &table, 1e-9));
    assert_eq!(b.records[0].status, BondStatus::BrokenShear);
}
