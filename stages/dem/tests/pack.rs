//! `dem.pack`: counts, fit rule, packing quality, determinism.

use frostrock_dem::{pack, DemError, PackParams, Phase, RadiusPolicy, Validate};

fn small() -> PackParams {
    PackParams {
        radius_mm: 8.0,
        height_mm: 16.0,
        expansion_steps: 1500,
        ..Default::default()
    }
}

#[test]
fn small_cylinder_packs_dense_bonded_and_at_the_target_stress() {
    let p = small();
    let sp = pack(&p, 1, &mut ()).unwrap();
    let r = &sp.report;
    eprintln!("{r:#?}\n{:#?}", sp.notes);
    // Water share of particle volume = n·S (brief's count rule).
    let vw: f64 = (0..sp.particles.len())
        .filter(|&i| sp.particles.phase[i] == Phase::Water)
        .map(|i| sp.particles.radius_m[i].powi(3))
        .sum();
    let va: f64 = sp.particles.radius_m.iter().map(|r| r.powi(3)).sum();
    assert!(
        (vw / va - p.rock_porosity).abs() < 0.03,
        "water volume share {}",
        vw / va
    );
    assert!(
        (r.isotropic_stress_pa - 1e5).abs() <= 0.1e5 + 1.0,
        "stress {}",
        r.isotropic_stress_pa
    );
    assert!(
        r.coordination_number > 4.0,
        "coordination {}",
        r.coordination_number
    );
    assert!(
        r.largest_overlap_ratio < 0.05,
        "overlap ratio {}",
        r.largest_overlap_ratio
    );
    assert!(r.porosity > 0.3 && r.porosity < 0.5);
    // The physical reading (the default) bonds only rock to rock: liquid
    // water is no cement. The study's reading bonds the water pairs too.
    assert!(r.bond_counts[0] > 0 && r.bond_counts[1] == 0 && r.bond_counts[2] == 0);
    let study = pack(
        &PackParams {
            material: frostrock_dem::MaterialParams::brief_saturated(),
            ..small()
        },
        1,
        &mut (),
    )
    .unwrap();
    assert!(study.report.bond_counts[0] > 0 && study.report.bond_counts[1] > 0);
    assert_eq!(sp.saturation, 1.0);
}

#[test]
fn packing_is_deterministic_for_a_seed() {
    let mut p = small();
    p.radius_mm = 5.0;
    p.height_mm = 10.0;
    p.expansion_steps = 400;
    let a = serde_json::to_string(&pack(&p, 3, &mut ()).unwrap()).unwrap();
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| serde_json::to_string(&pack(&p, 3, &mut ()).unwrap()).unwrap());
    assert_eq!(a, b);
    let c = serde_json::to_string(&pack(&p, 4, &mut ()).unwrap()).unwrap();
    assert_ne!(a, c);
}

#[test]
fn the_studys_count_with_the_studys_radii_is_rejected_with_both_choices() {
    let p = PackParams {
        rock_count: Some(56_428),
        water_count: Some(8_210),
        ..Default::default()
    };
    match frostrock_dem::procedures::pack::plan_counts(&p, &mut Vec::new()) {
        Err(DemError::Impossible { message, .. }) => {
            assert!(message.contains("scale all radii by"), "{message}");
            assert!(message.contains("particles"), "{message}");
        }
        other => panic!("expected an Impossible error, got {other:?}"),
    }
    let p = PackParams {
        radius_policy: RadiusPolicy::ScaleToFit,
        ..p
    };
    let mut notes = Vec::new();
    let (nr, nw, s) = frostrock_dem::procedures::pack::plan_counts(&p, &mut notes).unwrap();
    assert_eq!((nr, nw), (56_428, 8_210));
    // The brief: radii scale down about 1.8× (1/s between 1.6 and 2.0 at φ 0.5–0.64).
    assert!(1.0 / s > 1.6 && 1.0 / s < 2.0, "scale 1/{}", 1.0 / s);
    assert!(notes[0].contains("scaled"));
}

#[test]
fn derived_counts_follow_the_porosity_rule() {
    let p = PackParams::default();
    let mut notes = Vec::new();
    let (nr, nw, _) = frostrock_dem::procedures::pack::plan_counts(&p, &mut notes).unwrap();
    // n = N_w·V_w / (N_r·V_r + N_w·V_w).
    let vr = frostrock_dem::procedures::pack::mean_sphere_volume(1.0e-3, 1.2e-3);
    let vw = frostrock_dem::procedures::pack::mean_sphere_volume(0.8e-3, 0.95e-3);
    let n = nw as f64 * vw / (nr as f64 * vr + nw as f64 * vw);
    assert!((n - 0.0859).abs() < 1e-3, "n = {n}");
    assert!(nr + nw > 9_000 && nr + nw < 11_500, "{nr} + {nw}");
}

#[test]
fn bad_parameters_name_the_field() {
    let p = PackParams {
        saturation: 1.5,
        ..Default::default()
    };
    assert_eq!(p.validate().unwrap_err().field, "saturation");
    let p = PackParams {
        rock_radii_mm: [1.2, 1.0],
        ..Default::default()
    };
    assert_eq!(p.validate().unwrap_err().field, "rock_radii_mm");
}
