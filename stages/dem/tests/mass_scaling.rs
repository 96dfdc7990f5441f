//! Selective mass scaling in `dem.ucs` (solver::mass_scaling): the mean
//! time step grows by the gain, and the quasi-static results stay: peak
//! strength and E within the tolerances below on small specimens (radii ×3,
//! ~400 particles).

mod common;
use frostrock_dem::{pack, ucs, MaterialParams, PackParams, UcsParams};

/// One specimen (pack seed `seed`) taken to failure without and with
/// selective mass scaling at gain 1.6.
fn scaled_and_not(seed: u64) -> [frostrock_dem::UcsResult; 2] {
    let sp = pack(
        &PackParams {
            radius_scale: 3.0,
            ..Default::default()
        },
        seed,
        &mut (),
    )
    .unwrap();
    [1.0, 1.6].map(|gain| {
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
    })
}

#[test]
fn gain_cuts_the_steps_and_keeps_peak_and_modulus() {
    // Three specimens: a ~400-particle specimen's peak is one realization
    // of a chaotic failure, and the scaled run is another trajectory of
    // it. Over eight specimens the scaled peak moved by 0.0-0.3 % on seven
    // and by 4.1 % on one (docs/dem.md, "Tests that must hold on any
    // realization"), so the peak is judged by the median over the
    // specimens; E (before any failure) and the mean time step on each.
    let mut peak_moves = Vec::new();
    for seed in 1..=3 {
        let [a, b] = scaled_and_not(seed);
        assert_eq!(a.mass_scaling.scaled_particles, 0);
        let m = b.mass_scaling;
        assert!(
            m.scaled_particles > 0 && m.added_mass_fraction > 0.0,
            "{m:?}"
        );
        eprintln!(
            "seed {seed}: steps {} -> {}, dt {:.4e} -> {:.4e}, peak {:.3} -> {:.3} MPa, E {:.3} -> {:.3} GPa, {m:?}",
            a.steps,
            b.steps,
            a.time_step_s,
            b.time_step_s,
            a.peak_stress_pa * 1e-6,
            b.peak_stress_pa * 1e-6,
            a.youngs_modulus_window_pa.unwrap() * 1e-9,
            b.youngs_modulus_window_pa.unwrap() * 1e-9
        );
        // The gain lifts the starting step; contacts that form under load
        // then lower the unscaled run's step, while the scaled run keeps
        // its target (the re-lift), so the gain is judged end to end on
        // the mean step (simulated time over steps; the step counts also
        // hold the post-peak, as long as each failure takes): the gain
        // within 3 % (1.574-1.618 over 15 specimens; without the re-lift
        // the scaled step falls as contacts form: 1.548 on one, failed).
        let mean_dt = |r: &frostrock_dem::UcsResult| {
            r.curve.time_s.last().copied().unwrap_or(0.0) / r.steps as f64
        };
        let gain = mean_dt(&b) / mean_dt(&a);
        eprintln!("seed {seed}: mean step gain {gain:.4}");
        assert!(
            (1.552..1.648).contains(&gain),
            "seed {seed}: mean time step {:.4e} -> {:.4e} s: gain {gain}, asked 1.6",
            mean_dt(&a),
            mean_dt(&b)
        );
        assert!(
            b.time_step_s > 1.3 * a.time_step_s,
            "seed {seed}: time step {} -> {}",
            a.time_step_s,
            b.time_step_s
        );
        let ea = a.youngs_modulus_window_pa.unwrap();
        let de = (b.youngs_modulus_window_pa.unwrap() - ea).abs() / ea;
        assert!(de < 0.01, "seed {seed}: E moved by {:.2} %", 100.0 * de);
        assert!(b.notes.iter().any(|n| n.contains("selective mass scaling")));
        let dp = (b.peak_stress_pa - a.peak_stress_pa).abs() / a.peak_stress_pa;
        assert!(dp < 0.08, "seed {seed}: peak moved by {:.2} %", 100.0 * dp);
        peak_moves.push(dp);
    }
    peak_moves.sort_by(f64::total_cmp);
    assert!(
        peak_moves[1] < 0.01,
        "median peak move {:.2} % (all: {peak_moves:?})",
        100.0 * peak_moves[1]
    );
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
    let dt0 = s.state.dt_s;
    let start = s.state.mass_scaling;
    let mut lowest = dt0;
    for _ in 0..1_000 {
        s.step().unwrap();
        lowest = lowest.min(s.state.dt_s);
    }
    let now = s.state.mass_scaling;
    assert!(
        lowest >= dt0 * (1.0 - 1e-9),
        "step {dt0:e} fell to {lowest:e}"
    );
    assert!(
        now.largest_factor > 1.9 * start.largest_factor,
        "the middle particle was lifted again: {start:?} -> {now:?}"
    );
    let e = s.state.energy();
    let d = s.state.dissipation();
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
