//! `dem.ucs` and `dem.calibrate` on a small specimen (radii ×3, ~400 particles).

use frostrock_dem::procedures::calibrate::{calibrate_next, Next, Trial};
use frostrock_dem::{calibrate, pack, ucs, CalibrateParams, MaterialParams, PackParams, UcsParams};

/// Counts what the stage reports.
#[derive(Default)]
struct Recorder {
    samples: usize,
    snapshots: usize,
    vtk_len: usize,
}

impl frostrock_dem::DemObserver for Recorder {
    fn sample(&mut self, _: &str, _: f64, v: &[(&str, f64)]) {
        assert!(v.iter().all(|(_, x)| x.is_finite()));
        self.samples += 1;
    }
    fn wants_snapshots(&self) -> bool {
        true
    }
    fn snapshot_interval(&self) -> u64 {
        100
    }
    fn snapshot(&mut self, _: &str, _: f64, snap: &frostrock_dem::Snapshot) {
        self.snapshots += 1;
        self.vtk_len = frostrock_dem::vtk::particles_vtk(snap, "ucs").len()
            + frostrock_dem::vtk::cracks_vtk(snap.cracks, "c").len();
    }
}

fn specimen() -> frostrock_dem::Specimen {
    pack(
        &PackParams {
            radius_scale: 3.0,
            // The study's reading (water pairs bonded): the loading-test
            // mechanics these tests check; the frozen-water readings have
            // their own tests (tests/freezing.rs).
            material: frostrock_dem::MaterialParams::brief_saturated(),
            ..Default::default()
        },
        1,
        &mut (),
    )
    .unwrap()
}

#[test]
fn ucs_gives_a_quasi_static_brittle_curve_with_sane_moduli() {
    let sp = specimen();
    let mut rec = Recorder::default();
    // 1 /s: at the pipelines' 2 /s the largest platen mismatch of a
    // ~400-particle specimen is one bond break near a platen before the
    // peak, 0.9-5.0 % over ten specimens (docs/dem.md, "Accuracy"): at the
    // 5 % tolerance. At 1 /s it is 0.15-2.0 %. (The pipelines' ~1,400-
    // particle specimens give 0.8-1.9 % at 2 /s.)
    let up = UcsParams {
        strain_rate_per_s: 1.0,
        ..Default::default()
    };
    let r = ucs(&up, &sp, &mut rec).unwrap();
    assert_eq!(rec.samples, r.curve.time_s.len());
    assert!(rec.snapshots >= 2 && rec.vtk_len > 1000);
    assert!(r.quasi_static, "platen mismatch {}", r.platen_mismatch);
    let e = r.youngs_modulus_window_pa.unwrap();
    let e50 = r.youngs_modulus_50_pa.unwrap();
    // Bonded assemblies: E a fraction of the bond modulus (9 GPa) of the same order.
    assert!(e > 1e9 && e < 9e9, "E {e}");
    assert!((e50 - e).abs() / e < 0.3, "E50 {e50} vs E {e}");
    let nu = r.poisson_ratio.unwrap();
    assert!(nu > 0.0 && nu < 0.5, "nu {nu}");
    // Post-peak drop reached, cracks mostly tensile (Potyondy & Cundall 2004).
    assert!(*r.curve.axial_stress_pa.last().unwrap() < 0.75 * r.peak_stress_pa);
    assert!(r.tensile_cracks > r.shear_cracks);
    assert!(r.curve.axial_stress_pa.iter().all(|x| x.is_finite()));
    // Deterministic (and the observer changes nothing): a silent rerun gives the same bits.
    let r2 = ucs(&up, &sp, &mut ()).unwrap();
    assert_eq!(
        serde_json::to_string(&r).unwrap(),
        serde_json::to_string(&r2).unwrap()
    );
}

#[test]
fn calibration_reaches_the_saturated_20c_targets_within_5_percent() {
    let sp = specimen();
    let cp = CalibrateParams {
        ucs: UcsParams {
            strain_rate_per_s: 2.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = calibrate(&cp, &sp, &mut ()).unwrap();
    assert!(r.converged, "{:?}", r.notes);
    assert!(r.peak_error.abs() <= 0.05 && r.modulus_error.unwrap().abs() <= 0.05);
    assert!((r.peak_stress_pa - 40e6).abs() <= 2e6);
}

#[test]
fn secant_step_converges_on_a_power_law_model() {
    // y_E = 6 GPa·s_E^1.0, y_σ = 47 MPa·s_σ^0.8: the step function must land within 5 %.
    let p = CalibrateParams::default();
    let base = MaterialParams::default();
    let mut hist: Vec<Trial> = Vec::new();
    for _ in 0..12 {
        match calibrate_next(&p, &base, &hist).unwrap() {
            Next::Run {
                modulus_scale,
                strength_scale,
                ..
            } => hist.push(Trial {
                modulus_scale,
                strength_scale,
                peak_stress_pa: 47e6 * strength_scale.powf(0.8),
                youngs_modulus_pa: Some(6e9 * modulus_scale),
                main_crack_angle_deg: None,
            }),
            Next::Done(r) => {
                assert!(r.converged && hist.len() <= 4, "{} trials", hist.len());
                return;
            }
        }
    }
    panic!("did not finish");
}

/// Calibrate at a coarse level first, then correct at the target level:
/// started from the coarse calibration's material, the target level's
/// secant (peak ∝ s_σ, E ∝ s_E from its first trial) meets the 2.5 %
/// tolerance within two UCS runs, though its first trial (the coarse
/// material) is about 20 % off on both. Coarse radii ×3 (~400 particles),
/// target ×2 (~1,400, the quick study's level).
#[test]
fn a_coarse_calibration_starts_the_target_level_within_two_trials() {
    let at = |radius_scale: f64| {
        pack(
            &PackParams {
                radius_scale,
                material: MaterialParams::brief_saturated(),
                ..Default::default()
            },
            1,
            &mut (),
        )
        .unwrap()
    };
    let cp = CalibrateParams {
        ucs: UcsParams {
            strain_rate_per_s: 2.0,
            ..Default::default()
        },
        tolerance: 0.025,
        ..Default::default()
    };
    let coarse = calibrate(&cp, &at(3.0), &mut ()).unwrap();
    assert!(coarse.converged, "{:?}", coarse.notes);
    let fine = calibrate(
        &CalibrateParams {
            start_material: Some(coarse.material.clone()),
            ..cp.clone()
        },
        &at(2.0),
        &mut (),
    )
    .unwrap();
    println!(
        "coarse {} trials, target level {} trials (first trial's errors: peak {:+.1} %, E {:+.1} %)",
        coarse.trials.len(),
        fine.trials.len(),
        100.0 * (fine.trials[0].peak_stress_pa / 40e6 - 1.0),
        100.0 * (fine.trials[0].youngs_modulus_pa.unwrap() / 4e9 - 1.0)
    );
    assert!(fine.converged, "{:?}", fine.notes);
    assert!(
        fine.trials.len() <= 2,
        "{} trials: {:?}",
        fine.trials.len(),
        fine.trials
    );
    assert!(fine.peak_error.abs() <= 0.025 && fine.modulus_error.unwrap().abs() <= 0.025);
}
