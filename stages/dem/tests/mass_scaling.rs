//! Selective mass scaling in `dem.ucs` (solver::mass_scaling): the time step
//! grows by the gain, the run takes ~1/gain of the steps, and the
//! quasi-static results stay: peak strength and E within the tolerances
//! below on the same small specimen (radii ×3, ~400 particles).

mod common;
use frostrock_dem::{pack, ucs, MaterialParams, PackParams, UcsParams};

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

#[test]
fn the_target_step_is_kept_when_a_particle_gains_contacts() {
    use frostrock_dem::solver::{Solver, SolverConfig};
    use frostrock_dem::{Phase, Vec3};
    // Three rock spheres in a row, the outer two closing on the middle one
    // (which drifts sideways), stopped before they touch. Apart, each
    // particle's own step is that of one virtual contact; once both
    // neighbours are in its Verlet list the middle one's stiffness doubles
    // and its own step falls by √2 (it does with no scaling). Selective
    // scaling must then raise its inertia again, so the step never falls
    // below the target, and book the kinetic energy the extra inertia adds
    // at the middle one's velocity, so the energy balance still closes.
    let r = 1e-3;
    let mut p = common::particles(&[
        (Vec3::new(-2.0 * r - 4e-4, 0.0, 0.0), r, Phase::Rock),
        (Vec3::ZERO, r, Phase::Rock),
        (Vec3::new(2.0 * r + 4e-4, 0.0, 0.0), r, Phase::Rock),
    ]);
    p.velocity_m_per_s[0] = Vec3::new(0.5, 0.0, 0.0);
    p.velocity_m_per_s[1] = Vec3::new(0.0, 0.1, 0.0);
    p.velocity_m_per_s[2] = Vec3::new(-0.5, 0.0, 0.0);
    let mut c = SolverConfig::for_particles(&p);
    c.damping = 0.0;
    c.mass_scaling_gain = 1.6;
    let mut s = Solver::new(p, Vec::new(), Vec::new(), MaterialParams::default(), 0.0, c)
        .expect("solver builds");
    let dt0 = s.dt_s;
    let start = s.mass_scaling;
    let mut lowest = dt0;
    for _ in 0..1_000 {
        s.step().unwrap();
        lowest = lowest.min(s.dt_s);
    }
    let now = s.mass_scaling;
    assert!(
        lowest >= dt0 * (1.0 - 1e-9),
        "step {dt0:e} fell to {lowest:e}"
    );
    assert!(
        now.largest_factor > 1.9 * start.largest_factor,
        "the middle particle was lifted again: {start:?} -> {now:?}"
    );
    let e = s.energy();
    let d = s.dissipation();
    assert!(
        d.external_j > 0.01 * d.input_j(),
        "the lift's energy is booked: {d:?}"
    );
    assert!(e.contact_j == 0.0, "the spheres must not touch yet");
    let residual = d.residual_j(&e).abs() / d.input_j();
    assert!(
        residual < 1e-12,
        "energy balance residual {residual:e} of the input"
    );
}
