//! Thermal tests: free thermal expansion, conduction along a chain against the
//! analytic solution, the transient proof of the uniform shortcut, growth laws.

mod common;
use common::*;
use frostrock_dem::procedures::freeze::ICE_VOLUME_EXPANSION;
use frostrock_dem::solver::bonds::{BondRecord, BondStatus};
use frostrock_dem::solver::thermal::{IceCurve, ThermalNetwork};
use frostrock_dem::{
    freeze, pack, FreezeParams, GrowthLaw, MaterialParams, PackParams, PathPoint, Phase, Specimen,
    ThermalMode, Vec3,
};

fn small(saturation: f64) -> Specimen {
    pack(
        &PackParams {
            radius_mm: 6.0,
            height_mm: 12.0,
            saturation,
            expansion_steps: 800,
            ..Default::default()
        },
        5,
        &mut (),
    )
    .unwrap()
}

fn point(t: f64, f: f64) -> PathPoint {
    PathPoint {
        temperature_c: t,
        ice_fraction: f,
        ice_volume_expansion: ICE_VOLUME_EXPANSION,
        sustained_pressure_pa: None,
    }
}

/// Mean distance from the centroid over the particles `keep`, m.
fn mean_spread(s: &Specimen, keep: &[usize]) -> f64 {
    let p = &s.particles.position_m;
    let n = keep.len() as f64;
    let c = keep.iter().fold(Vec3::ZERO, |a, &i| a + p[i]) * (1.0 / n);
    keep.iter().map(|&i| (p[i] - c).norm()).sum::<f64>() / n
}

/// The particles held in the bonded assembly: those with an intact bond.
fn bonded(s: &Specimen) -> Vec<usize> {
    let mut held = vec![false; s.particles.len()];
    for b in s.bonds.iter().filter(|b| b.status == BondStatus::Intact) {
        held[b.ends[0] as usize] = true;
        held[b.ends[1] as usize] = true;
    }
    (0..held.len()).filter(|&i| held[i]).collect()
}

#[test]
fn free_bonded_rock_assembly_heated_uniformly_expands_by_alpha_within_1_percent() {
    let sp = small(0.0);
    assert_eq!(sp.count(Phase::Water), 0);
    let base = FreezeParams {
        path: vec![point(20.0, 0.0)],
        relax_ratio: 1e-6,
        relax_steps: 20_000,
        ..Default::default()
    };
    let a = freeze(&base, &sp, &mut ()).unwrap();
    let heated = FreezeParams {
        path: vec![point(20.0, 0.0), point(100.0, 0.0)],
        increments: 4,
        ..base.clone()
    };
    let b = freeze(&heated, &sp, &mut ()).unwrap();
    // A particle with no bond (a rattler: 1-3 of these 140, by packing) is
    // not part of the assembly and nothing makes it follow; counting it
    // measured 1.0-2.8 % less than α·ΔT, the bonded ones ~0.1 % less.
    let keep = bonded(&a.specimen);
    assert!(
        keep.len() * 10 > 9 * sp.particles.len(),
        "{} bonded",
        keep.len()
    );
    let strain = mean_spread(&b.specimen, &keep) / mean_spread(&a.specimen, &keep) - 1.0;
    let expect = MaterialParams::default().rock.expansion_per_k * 80.0;
    assert!(
        (strain - expect).abs() / expect < 0.01,
        "strain {strain:e}, α·ΔT {expect:e}"
    );
    assert_eq!(
        b.steps[1].bonds_broken_tensile + b.steps[1].bonds_broken_shear,
        0
    );
}

#[test]
fn conduction_along_a_chain_matches_the_analytic_decay() {
    // Chain of N touching bonded rock particles, ends held at T0, a sine
    // profile inside: C·dT_i/dt = G·(T_{i+1} − 2T_i + T_{i−1}), whose continuum
    // limit is the heat equation with D = G·Δx²/C: amplitude ∝ exp(−D·π²·t/L²),
    // L = (N−1)·Δx. Discretisation error (π/(N−1))²/12 ≈ 2e-4 for N = 61.
    let n = 61;
    let r = 1e-3;
    let list: Vec<_> = (0..n)
        .map(|i| (Vec3::new(2.0 * r * i as f64, 0.0, 0.0), r, Phase::Rock))
        .collect();
    let mut p = particles(&list);
    let l = 2.0 * r * (n - 1) as f64;
    for i in 0..n {
        p.temperature_k[i] = 273.15 + (std::f64::consts::PI * 2.0 * r * i as f64 / l).sin();
    }
    let bonds = (0..n - 1)
        .map(|i| BondRecord::new(i as u32, i as u32 + 1))
        .collect();
    let mut s = solver(p, bonds, MaterialParams::default(), None);
    let fixed = (0..n).map(|i| i == 0 || i == n - 1).collect();
    let mut net = ThermalNetwork::build(&s, fixed);
    let g = net.conductance_w_per_k[0];
    let m = MaterialParams::default();
    let c = s.state.particles.mass_kg[1] * m.rock.heat_capacity_j_per_kg_k;
    let d = g * (2.0 * r) * (2.0 * r) / c;
    let lambda = d * std::f64::consts::PI.powi(2) / (l * l);
    let dt = 0.1 * net.stable_time_step(&s);
    let t_end = 1.0 / lambda;
    let steps = (t_end / dt).round() as u64;
    let ice = IceCurve::default();
    for _ in 0..steps {
        net.step(&mut s, dt, 273.15, &ice);
    }
    let mid = n / 2;
    let amp = s.state.particles.temperature_k[mid] - 273.15;
    let expect = (-lambda * steps as f64 * dt).exp();
    assert!(
        (amp - expect).abs() / expect < 2e-3,
        "amplitude {amp} vs analytic {expect}"
    );
}

#[test]
fn transient_mode_proves_the_uniform_shortcut() {
    let sp = small(1.0);
    let fp = FreezeParams {
        mode: ThermalMode::Transient,
        path: vec![point(0.0, 0.0), point(-10.0, 0.8)],
        increments: 2,
        relax_steps: 500,
        ..Default::default()
    };
    let r = freeze(&fp, &sp, &mut ()).unwrap();
    let tr = r.transient.unwrap();
    assert!(tr.uniform_before_hold_end, "never uniform");
    // Quasi-steady lag of a solid rock cylinder at ramp rate b is b·R²/(4D); the
    // packing conducts worse (point-like contacts) but a 6 mm specimen stays
    // within a few degrees at 1 °C/min.
    assert!(
        tr.max_difference_c > 0.0 && tr.max_difference_c < 5.0,
        "{}",
        tr.max_difference_c
    );
    assert!(tr.time_to_uniform_s.unwrap() < 3600.0);
}

#[test]
fn physical_growth_adds_the_ice_volume_and_the_study_law_does_not() {
    // Large enough to have interior water (at the free surface the excess
    // of the freezing water escapes).
    let sp = pack(
        &PackParams {
            radius_mm: 11.0,
            height_mm: 22.0,
            expansion_steps: 800,
            ..Default::default()
        },
        5,
        &mut (),
    )
    .unwrap();
    let path = vec![point(20.0, 0.0), point(0.0, 0.0), point(-10.0, 1.0)];
    let run = |law| {
        freeze(
            &FreezeParams {
                path: path.clone(),
                growth_law: law,
                relax_steps: 300,
                ..Default::default()
            },
            &sp,
            &mut (),
        )
        .unwrap()
    };
    let phys = run(GrowthLaw::Physical);
    let study = run(GrowthLaw::StudyLinear);
    let m = MaterialParams::default();
    // Study: ΔR/R0 = α_w·(−20) + (α over the last segment, which runs from liquid to ice)·(−10).
    let dv_study = study.steps[2].water_volume_change;
    let lin = m.water.expansion_per_k * -20.0
        + 0.5 * (m.water.expansion_per_k + m.ice.expansion_per_k) * -10.0;
    assert!(
        (dv_study - 3.0 * lin).abs() < 0.2 * (3.0 * lin).abs(),
        "{dv_study} vs {}",
        3.0 * lin
    );
    // Physical: the interior water grows by the 9 % on top; at the free
    // surface the excess escapes through the open pores (no growth there).
    let probe = frostrock_dem::solver::Solver::new(
        sp.particles.clone(),
        sp.bonds.clone(),
        Vec::new(),
        sp.material.clone(),
        sp.bond_state(),
        frostrock_dem::solver::SolverConfig::for_particles(&sp.particles),
    )
    .unwrap();
    let surface = frostrock_dem::procedures::frost::at_free_surface(&probe, sp.cylinder.radius_m);
    let vol = |i: usize| sp.particles.radius_m[i].powi(3);
    let water: Vec<usize> = (0..sp.particles.len())
        .filter(|&i| sp.particles.phase[i] == Phase::Water)
        .collect();
    let interior = water
        .iter()
        .filter(|&&i| !surface[i])
        .map(|&i| vol(i))
        .sum::<f64>()
        / water.iter().map(|&i| vol(i)).sum::<f64>();
    assert!(interior > 0.1, "interior share {interior}");
    let dv_phys = phys.steps[2].water_volume_change;
    assert!(
        (dv_phys - dv_study - interior * ICE_VOLUME_EXPANSION).abs() < 0.003,
        "{dv_phys} vs {dv_study} + {interior}·g"
    );
    assert!((phys.steps[2].frost_growth_taken.unwrap() - interior).abs() < 0.05);
    assert!(phys.steps[2].max_contact_force_n > study.steps[2].max_contact_force_n);
    assert!(phys.notes[0].contains("physical") && study.notes[0].contains("study_linear"));
    // The contact (overlap lens) volume is defined from the first step: the
    // packed specimen's particles overlap before any force is computed.
    for r in [&phys, &study] {
        assert!(r.steps.iter().all(|s| s.contact_volume_change.is_some()));
        assert!(!r
            .notes
            .iter()
            .any(|n| n.contains("contact volume change undefined")));
    }
    // Growing ice presses the water particles into their neighbours; the
    // study's law shrinks them: more overlap volume against less.
    let cv = |r: &frostrock_dem::FrozenSpecimen| r.steps[2].contact_volume_change.unwrap();
    assert!(
        cv(&phys) > 0.0 && cv(&phys) > cv(&study),
        "{} vs {}",
        cv(&phys),
        cv(&study)
    );
}
