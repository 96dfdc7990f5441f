//! Selective mass scaling in `dem.ucs` (solver::mass_scaling): the time step
//! grows by the gain, the run takes ~1/gain of the steps, and the
//! quasi-static results stay: peak strength and E within the tolerances
//! below on the same small specimen (radii ×3, ~400 particles).

use frostrock_dem::{pack, ucs, PackParams, UcsParams};

#[test]
fn gain_cuts_the_steps_and_keeps_peak_and_modulus() {
    let sp = pack(
        &PackParams {
            radius_scale: 3.0,
            ..Default::default()
        },
        1,
        &mut (),
    )
    .unwrap();
    let run = |gain: f64| {
        ucs(
            &UcsParams {
                strain_rate_per_s: 2.0,
                mass_scaling_gain: gain,
                ..Default::default()
            },
            &sp,
            &mut (),
        )
        .unwrap()
    };
    let a = run(1.0);
    let b = run(1.6);
    assert_eq!(a.mass_scaling.scaled_particles, 0);
    let m = b.mass_scaling;
    assert!(
        m.scaled_particles > 0 && m.added_mass_fraction > 0.0,
        "{m:?}"
    );
    eprintln!(
        "steps {} -> {}, dt {:.4e} -> {:.4e}, peak {:.3} -> {:.3} MPa, E {:.3} -> {:.3} GPa, {m:?}",
        a.steps,
        b.steps,
        a.time_step_s,
        b.time_step_s,
        a.peak_stress_pa * 1e-6,
        b.peak_stress_pa * 1e-6,
        a.youngs_modulus_window_pa.unwrap() * 1e-9,
        b.youngs_modulus_window_pa.unwrap() * 1e-9
    );
    // The gain lifts the starting step; contacts that form or open under
    // load then move each run's step (the reported one is the last), so
    // the gain is judged end to end: the run takes 1/gain of the steps.
    let step_ratio = b.steps as f64 / a.steps as f64;
    assert!(
        (step_ratio * 1.6 - 1.0).abs() < 0.08,
        "steps {} -> {}: ratio {step_ratio}, 1/gain 0.625",
        a.steps,
        b.steps
    );
    assert!(
        b.time_step_s > 1.3 * a.time_step_s,
        "time step {} -> {}",
        a.time_step_s,
        b.time_step_s
    );
    let dp = (b.peak_stress_pa - a.peak_stress_pa).abs() / a.peak_stress_pa;
    let ea = a.youngs_modulus_window_pa.unwrap();
    let de = (b.youngs_modulus_window_pa.unwrap() - ea).abs() / ea;
    assert!(dp < 0.03, "peak moved by {:.2} %", 100.0 * dp);
    assert!(de < 0.03, "E moved by {:.2} %", 100.0 * de);
    assert!(b.notes.iter().any(|n| n.contains("selective mass scaling")));
}
