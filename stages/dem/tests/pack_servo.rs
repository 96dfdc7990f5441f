//! The stress measures of the packing servo (`solver::measure`): the affine
//! estimate of the mean stress against the two-sphere closed form, its
//! inverse, and a packing at a stated stress tolerance.

mod common;

use common::{particles, solver};
use frostrock_dem::solver::contacts::contact_normal_stiffness;
use frostrock_dem::solver::measure::{affine_mean_stress_pa, affine_strain_for, mean_stress_pa};
use frostrock_dem::Validate;
use frostrock_dem::{pack, MaterialParams, PackParams, Phase, Vec3};

/// Two rock spheres of radius r overlapping by δ, no friction.
fn pair(r: f64, delta: f64) -> frostrock_dem::solver::Solver {
    let p = particles(&[
        (Vec3::ZERO, r, Phase::Rock),
        (Vec3::new(2.0 * r - delta, 0.0, 0.0), r, Phase::Rock),
    ]);
    let mut m = MaterialParams::default();
    m.rock_rock.friction_coefficient = 0.0;
    let mut s = solver(p, Vec::new(), m, None);
    s.step().unwrap();
    s
}

#[test]
fn affine_mean_stress_matches_the_two_sphere_closed_form() {
    let (r, delta, v) = (1e-3, 2e-6, 1e-6);
    let s = pair(r, delta);
    let e = s.state.table.pairs[0].contact_modulus_pa;
    let d = (s.state.particles.position_m[1] - s.state.particles.position_m[0]).norm();
    let k = contact_normal_stiffness(e, r, r);
    // p = (1/3V)·F·d with F = k·δ (Love–Weber trace of one pair).
    let p0 = k * (2.0 * r - d) * d / (3.0 * v);
    let a0 = affine_mean_stress_pa(&s, v, 0.0);
    assert!((a0 - p0).abs() <= 1e-9 * p0, "{a0} vs {p0}");
    // The measured stress holds the force the step computed, k·δ at the
    // overlap before the step moved the spheres, on the current branch,
    // as the step applied it: rounded to f32 (within 2^-24 of it).
    let m = mean_stress_pa(&s, v);
    let pm = k * delta * d / (3.0 * v);
    assert!((m - pm).abs() <= 1e-7 * pm, "{m} vs {pm}");
    // Scaled radii: k(1+ε)·(2r(1+ε) − d)·d/3V.
    for eps in [-5e-4, 1e-4, 1e-3] {
        let want = (k * (1.0 + eps) * (2.0 * r * (1.0 + eps) - d)).max(0.0) * d / (3.0 * v);
        let got = affine_mean_stress_pa(&s, v, eps);
        assert!((got - want).abs() <= 1e-9 * p0, "ε {eps}: {got} vs {want}");
    }
    // Shrunk past the overlap, the pair opens.
    assert_eq!(affine_mean_stress_pa(&s, v, -2.0 * delta / r), 0.0);
}

#[test]
fn affine_strain_inverts_the_estimate() {
    let (r, v) = (1e-3, 1e-6);
    let s = pair(r, 1e-6);
    for goal in [0.5, 2.0, 10.0].map(|f| f * affine_mean_stress_pa(&s, v, 0.0)) {
        let eps = affine_strain_for(&s, v, goal, -0.01, 0.01);
        let got = affine_mean_stress_pa(&s, v, eps);
        assert!((got - goal).abs() <= 1e-9 * goal, "{got} vs {goal}");
    }
    // A goal out of reach returns the bound.
    assert_eq!(affine_strain_for(&s, v, 1e30, -0.01, 0.01), 0.01);
}

#[test]
fn packing_reaches_a_stated_looser_tolerance_and_says_so() {
    let p = PackParams {
        radius_mm: 6.0,
        height_mm: 12.0,
        expansion_steps: 1000,
        stress_tolerance: 0.25,
        // The study's reading: every pair bonded, so coordination counts
        // the water particles' bonds as the servo test was written for.
        material: frostrock_dem::MaterialParams::brief_saturated(),
        ..Default::default()
    };
    let sp = pack(&p, 5, &mut ()).unwrap();
    let r = &sp.report;
    assert!(
        (r.isotropic_stress_pa - 1e5).abs() <= 0.25e5,
        "stress {}",
        r.isotropic_stress_pa
    );
    let note = sp
        .notes
        .iter()
        .find(|n| n.starts_with("isotropic stress"))
        .expect("the servo's note");
    assert!(
        note.contains("± 25 %") && note.contains("wave transits"),
        "{note}"
    );
    assert!(r.coordination_number > 4.0);
}

#[test]
fn a_stress_tolerance_out_of_range_names_the_field() {
    for t in [0.0, 0.6, f64::NAN] {
        let p = PackParams {
            stress_tolerance: t,
            ..Default::default()
        };
        assert_eq!(p.validate().unwrap_err().field, "stress_tolerance");
    }
}
