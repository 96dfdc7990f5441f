//! `shpb.process` on simulated records (`shpb.impact`): the processing must
//! recover the true specimen stress history that only a simulation knows,
//! by the three-wave and two-wave methods, with and without dispersion; and
//! its force-balance index must flag the long `wave` specimen.
//!
//! Stated errors (max |σ_processed - σ_true| over the processing window,
//! relative to the true peak stress, 1 MHz recorder as in the study): see
//! `TOL_*` below and docs/shpb-impact.md.

use frostrock_shpb::signal::{process, ProcessParams, ProcessedTest};
use frostrock_shpb::sim::{impact, ImpactParams, ImpactReport, SpecimenModel};

/// `lumped`: three-wave vs (N1 + N2)/(2·As) and two-wave vs N2/As (measured 3.9 %, at the sharp
/// unloading right after the incident tail).
const TOL_LUMPED: f64 = 0.05;
/// `wave`, three-wave, to the peak (measured 1.5 %).
const TOL_WAVE_3: f64 = 0.03;
/// `wave`, two-wave, to the peak (measured 2.0 %).
const TOL_WAVE_2: f64 = 0.03;
/// Dispersion on and corrected, to the peak, both methods and models (measured ≤ 1.0 %).
const TOL_DISPERSED: f64 = 0.02;

fn simulate(model: SpecimenModel, dispersion: bool) -> ImpactReport {
    let p = ImpactParams {
        gas_pressure_mpa: 0.30,
        specimen_model: model,
        dispersion,
        ..ImpactParams::default()
    };
    impact(&p).expect("impact")
}

fn run_process(r: &ImpactReport, correct: bool) -> ProcessedTest {
    let pp = ProcessParams {
        dispersion_correction: correct,
        ..ProcessParams::default()
    };
    process(&pp, &r.record).expect("process")
}

/// (three-wave error, two-wave error) relative to the true peak stress:
/// max over the window, leaving out the samples next to a jump of the
/// incident pulse (its front and tail). A recorder sampling a perfectly
/// sharp simulated step every 1 µs cannot say where inside the sample the
/// step lies, and F1 = E·A·(ε_i + ε_r) is a small difference of two shifted
/// steps there; a lab pulse rises over several µs and has no such samples.
fn errors(r: &ImpactReport, t: &ProcessedTest, to_peak: bool) -> (f64, f64) {
    let truth = r.record.truth.as_ref().unwrap();
    let area = r.record.specimen.area_m2();
    let dt = r.record.sample_interval_s;
    let w0 = ((t.window_start_s - r.record.start_time_s) / dt).round() as usize;
    let n = t.curves.time_s.len();
    let inc = &t.pulses.incident_strain;
    let inc_peak = inc.iter().cloned().fold(0.0, f64::max);
    let jump = |k: usize| {
        let (a, b) = (k.saturating_sub(3), (k + 3).min(n - 1));
        (inc[b] - inc[a]).abs() > 0.2 * inc_peak
    };
    let true3: Vec<f64> = (0..n)
        .map(|k| {
            0.5 * (truth.incident_face_force_n[w0 + k] + truth.transmission_face_force_n[w0 + k])
                / area
        })
        .collect();
    let true2: Vec<f64> = (0..n)
        .map(|k| truth.transmission_face_force_n[w0 + k] / area)
        .collect();
    let peak = true3.iter().cloned().fold(0.0, f64::max);
    // Up to the true peak only when asked (the loading branch).
    let end = if to_peak {
        true3.iter().position(|s| *s == peak).unwrap() + 1
    } else {
        n
    };
    let err = |a: &[f64], b: &[f64]| {
        (0..end)
            .filter(|&k| !jump(k))
            .map(|k| (a[k] - b[k]).abs())
            .fold(0.0, f64::max)
            / peak
    };
    (
        err(&t.curves.stress_3wave_pa, &true3),
        err(&t.curves.stress_2wave_pa, &true2),
    )
}

#[test]
fn processing_recovers_the_true_stress_lumped() {
    let r = simulate(SpecimenModel::Lumped, false);
    let t = run_process(&r, false);
    let (e3, e2) = errors(&r, &t, false);
    println!("lumped: three-wave {e3:.4}, two-wave {e2:.4}");
    assert!(e3 < TOL_LUMPED, "three-wave error {e3}");
    assert!(e2 < TOL_LUMPED, "two-wave error {e2}");
    // Peak two-wave stress vs the true peak (the three-wave peak can sit on a jump sample).
    let rel = (t.summary.peak_stress_2wave_pa - r.peak_stress_pa).abs() / r.peak_stress_pa;
    assert!(
        rel < 0.01,
        "peak {} vs {}",
        t.summary.peak_stress_2wave_pa,
        r.peak_stress_pa
    );
}

/// The `wave` specimen up to its true peak (the loading branch): after the
/// peak the damage localises, the specimen fragments and the face forces
/// chatter faster than a 1 MHz recorder resolves.
#[test]
fn processing_recovers_the_true_stress_wave() {
    let r = simulate(SpecimenModel::Wave, false);
    let t = run_process(&r, false);
    let (e3, e2) = errors(&r, &t, true);
    println!("wave: three-wave {e3:.4}, two-wave {e2:.4}");
    assert!(e3 < TOL_WAVE_3, "three-wave error {e3}");
    assert!(e2 < TOL_WAVE_2, "two-wave error {e2}");
}

/// With dispersion on in the simulation and corrected in processing, the
/// two-wave and three-wave stresses are recovered up to the true peak (the
/// loading branch); uncorrected they are clearly worse.
#[test]
fn processing_recovers_the_stress_with_dispersion() {
    for model in [SpecimenModel::Lumped, SpecimenModel::Wave] {
        let r = simulate(model, true);
        let (e3, e2) = errors(&r, &run_process(&r, true), true);
        let (b3, b2) = errors(&r, &run_process(&r, false), true);
        println!(
            "{model:?} dispersed, to the peak: corrected three-wave {e3:.4}, two-wave {e2:.4}; uncorrected {b3:.4}, {b2:.4}"
        );
        assert!(
            e3 < TOL_DISPERSED && e2 < TOL_DISPERSED,
            "{model:?}: {e3}, {e2}"
        );
        assert!(
            b3 > 2.0 * e3 && b2 > 2.0 * e2,
            "{model:?}: uncorrected {b3}, {b2}"
        );
    }
}

/// The striker leaves the bar before the reflected pulse comes back, so the
/// impact end is free and the returning wave is dispersed over its whole
/// round trip: the corrected three-wave stress of the lumped specimen holds
/// over the whole window, past the peak too (with the return dispersed only
/// from the impact end, the front force late in the window was off by up to
/// 15 %).
#[test]
fn the_whole_window_holds_with_a_free_impact_end() {
    let r = simulate(SpecimenModel::Lumped, true);
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("dispersed over their whole round trip")),
        "{:?}",
        r.notes
    );
    let (e3, e2) = errors(&r, &run_process(&r, true), false);
    println!("lumped dispersed, whole window: three-wave {e3:.4}, two-wave {e2:.4}");
    assert!(e3 < TOL_DISPERSED && e2 < TOL_DISPERSED, "{e3}, {e2}");
}

#[test]
fn force_balance_flags_the_long_wave_specimen_early() {
    let r = simulate(SpecimenModel::Wave, false);
    let t = run_process(&r, false);
    let b = &t.balance;
    // Early in the pulse (first defined samples) the faces are far apart.
    let early = b.index.iter().take(5).cloned().fold(0.0, f64::max);
    assert!(early > 0.5, "early index {early}");
    assert!(
        t.notes.iter().any(|n| n.contains("poor force equilibrium")),
        "{:?}",
        t.notes
    );
    // The lumped specimen (balance assumed) shows a far smaller index.
    let l = simulate(SpecimenModel::Lumped, false);
    let tl = run_process(&l, false);
    let (mw, ml) = (
        b.mean_index_to_peak.unwrap(),
        tl.balance.mean_index_to_peak.unwrap(),
    );
    println!("mean balance index to peak: wave {mw:.3}, lumped {ml:.3}");
    assert!(ml < 0.3 * mw, "lumped {ml} vs wave {mw}");
}

/// A specimen the pulse breaks keeps its strain; one it does not break
/// unloads elastically and gives its strain back: `loaded_to_failure` tells
/// them apart on the processed record alone (the elastic specimen, and the
/// damage specimen made ten times stronger than the pulse, rebound; the
/// default damage specimen breaks).
#[test]
fn a_specimen_that_rebounds_whole_is_not_loaded_to_failure() {
    let broken = run_process(&simulate(SpecimenModel::Lumped, false), false);
    assert!(broken.loaded_to_failure(), "{:?}", broken.summary);
    let elastic = run_process(&simulate(SpecimenModel::Elastic, false), false);
    assert!(!elastic.loaded_to_failure(), "{:?}", elastic.summary);
    let mut p = ImpactParams {
        gas_pressure_mpa: 0.30,
        specimen_model: SpecimenModel::Lumped,
        ..ImpactParams::default()
    };
    p.specimen.strength_mpa *= 10.0;
    p.specimen.strain_at_peak *= 10.0;
    let strong = run_process(&impact(&p).expect("impact"), false);
    assert!(!strong.loaded_to_failure(), "{:?}", strong.summary);
}
