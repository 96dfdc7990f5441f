//! The step's machinery never changes a bit: every kernel gives the same
//! states; the kept live-pair lists ([`super::simd::live`]) give the bits of
//! a rescan at every step, through breaking bonds, contacts that come and
//! go, pairs skipped by the gap bound and Verlet rebuilds; and the
//! integrate pass's prefetch choice leaves the state alone.

use super::bonds::BondStatus;
use super::config::SolverConfig;
use super::kernel::{Kernel, KernelChoice};
use super::prefetch_choice::{PrefetchChoice, TRIAL_STEPS, WARM_STEPS};
use super::simd::{ChunkLive, Packet, PREFETCH_MIN_PARTICLES};
use super::step::Solver;
use super::test_scenes::{bonded_lattice, free_particles};
use crate::particles::{ParticleSet, Phase};
use crate::vec3::Vec3;

/// A 12³ lattice ([`super::test_scenes::bonded_lattice`]), touching along
/// x and y and 0.03 mm apart along z, with random velocities of up to
/// ~0.3 m/s (contacts come and go, bonds break, and the kept lists serve
/// most steps).
fn lattice() -> Solver {
    bonded_lattice(12, 1.998e-3, 2e-6, 0.4, 11)
}

/// One step of `kept` (its kept live-pair lists serving) and of `fresh`
/// (rescanning every chunk), which must end in the same state.
fn step_both(kept: &mut Solver, fresh: &mut Solver, step: usize) {
    fresh.scratch.live.iter_mut().for_each(ChunkLive::forget);
    kept.step().unwrap();
    fresh.step().unwrap();
    assert!(
        kept.state.state_words() == fresh.state.state_words(),
        "kept lists and rescans differ after step {step}"
    );
}

/// The lattice run 200 steps from the same start by every kernel this CPU
/// has: the same state, bit for bit, as the scalar kernel's.
#[test]
fn every_kernel_gives_the_same_states() {
    let start = lattice();
    let run = |choice: KernelChoice| {
        let config = SolverConfig {
            kernel: choice,
            ..start.config.clone()
        };
        let mut s = Solver::resume(start.state.clone(), config).unwrap();
        for _ in 0..200 {
            s.step().unwrap();
        }
        (s.kernel(), s.state.state_words())
    };
    let (_, scalar) = run(KernelChoice::Scalar);
    let mut ran = vec![Kernel::Scalar.name()];
    for choice in [KernelChoice::Auto, KernelChoice::Avx2, KernelChoice::Avx512] {
        if choice.resolve().is_err() {
            eprintln!("kernel = {:?}: not on this CPU", choice.name());
            continue;
        }
        let (kernel, words) = run(choice);
        assert!(words == scalar, "{} differs from scalar", kernel.name());
        ran.push(kernel.name());
    }
    eprintln!("kernels compared: {ran:?}");
}

/// How many pairs the kept lists skip untested, step after step.
#[derive(Default)]
struct SkipTally {
    /// Pair-steps skipped untested.
    skipped: usize,
    /// Steps on which fewer were skipped than on the last (but some).
    fewer: usize,
    /// Skipped on the last step counted.
    last: Option<usize>,
}

impl SkipTally {
    /// Count the pairs `s`'s next step skips (its reach is the last step's
    /// or more).
    fn count(&mut self, s: &Solver) {
        let sc = &s.scratch;
        let now: usize = sc.live.iter().map(|l| l.skipped(sc.reach_m)).sum();
        self.skipped += now;
        self.fewer += self.last.is_some_and(|last| now < last && now > 0) as usize;
        self.last = Some(now);
    }
}

#[test]
fn kept_live_lists_give_the_bits_of_a_rescan_every_step() {
    let (mut kept, mut fresh) = (lattice(), lattice());
    if kept.kernel() == Kernel::Scalar {
        eprintln!("no packet kernel on this CPU: the kept lists are not used");
        return;
    }
    let (mut tally, mut closed) = (SkipTally::default(), 0.0f64);
    let mut kept_chunks = 0;
    for step in 0..400 {
        tally.count(&kept);
        // Statuses set from outside the pass, as a user of the pub
        // records may: intact bonds broken, broken ones made intact.
        if step == 150 || step == 250 {
            for s in [&mut kept, &mut fresh] {
                let recs = &mut s.state.bonds.records;
                for b in (0..recs.len()).step_by(97) {
                    recs[b].status = match (step, recs[b].status) {
                        (150, BondStatus::Intact) => BondStatus::BrokenShear,
                        (250, BondStatus::BrokenTensile) => BondStatus::Intact,
                        (_, st) => st,
                    };
                }
            }
        }
        kept_chunks += kept.scratch.live.iter().filter(|l| l.is_kept()).count();
        step_both(&mut kept, &mut fresh, step);
        closed = closed.max(kept.scratch.reach_m);
    }
    let broken = kept
        .state
        .bonds
        .records
        .iter()
        .filter(|r| r.status != BondStatus::Intact)
        .count();
    let rebuilds = kept.rebuilds();
    eprintln!(
        "400 steps: {broken} bonds broken, {rebuilds} Verlet builds, gap closure up to {closed:.3e} m, {} pair-steps skipped untested, {} steps on which fewer were skipped than on the last, {kept_chunks} of {} chunk-steps from kept lists",
        tally.skipped,
        tally.fewer,
        400 * kept.scratch.live.len()
    );
    assert!(
        kept_chunks > 100 * kept.scratch.live.len(),
        "the kept lists serve most steps"
    );
    assert!(broken > 0, "bonds break");
}

/// Pairs closing head-on, each particle moving as far as the fastest one,
/// so a gap closes by exactly the bound's 2·d: the tightest case of the
/// gap bound. Every pair must touch at the step a rescan finds it touching.
#[test]
fn head_on_pairs_touch_at_the_step_a_rescan_finds() {
    if Packet::avx2().is_none() {
        eprintln!("no packet kernel on this CPU: the kept lists are not used");
        return;
    }
    let scene = || {
        let mut p = ParticleSet::default();
        let skin = SolverConfig::for_particles(&{
            let mut q = ParticleSet::default();
            q.push(Vec3::ZERO, 1e-3, 2600.0, Phase::Rock, 293.15);
            q
        })
        .skin_m;
        for k in 0..12 {
            let gap = (0.15 + 0.07 * k as f64) * skin;
            let y = k as f64 * 5e-3;
            for (x, v) in [(-1e-3 - 0.5 * gap, 3.0), (1e-3 + 0.5 * gap, -3.0)] {
                p.push(Vec3::new(x, y, 0.0), 1e-3, 2600.0, Phase::Rock, 293.15);
                let i = p.len() - 1;
                p.velocity_m_per_s[i] = Vec3::new(v, 0.0, 0.0);
            }
        }
        let cfg = SolverConfig::for_particles(&p);
        free_particles(p, cfg)
    };
    let (mut kept, mut fresh) = (scene(), scene());
    let mut first_touch = [None; 12];
    let mut tally = SkipTally::default();
    for step in 0..300 {
        tally.count(&kept);
        step_both(&mut kept, &mut fresh, step);
        let x = &kept.state.particles.position_m;
        for (k, t) in first_touch.iter_mut().enumerate() {
            if t.is_none() && (x[2 * k + 1] - x[2 * k]).norm() < 2e-3 {
                *t = Some(step);
            }
        }
    }
    let rebuilds = kept.rebuilds();
    eprintln!("contacts began at steps {first_touch:?}; {rebuilds} Verlet builds, {} pair-steps skipped untested, {} steps on which fewer were skipped than on the last", tally.skipped, tally.fewer);
    assert!(rebuilds > 1, "the Verlet list is rebuilt");
    assert!(tally.skipped > 0, "the gap bound skips pairs");
    assert!(
        tally.fewer > 0,
        "pairs move from skipped to tested as gaps may close"
    );
    assert!(
        first_touch.iter().flatten().count() >= 8,
        "most pairs come into contact"
    );
}

/// The hint never changes a bit: a solver large enough to prefetch ends
/// in the same state with the trial, with the hint always on and with
/// it always off, through the trial and past it.
#[test]
fn the_prefetch_choice_never_changes_the_state() {
    let steps = WARM_STEPS + 2 * TRIAL_STEPS + 10;
    let run = |fixed: Option<bool>| {
        let mut s = bonded_lattice(35, 1.95e-3, 4e-5, 2.0, 3);
        assert!(s.state.particles.len() >= PREFETCH_MIN_PARTICLES);
        if let Some(on) = fixed {
            s.scratch.integrate_prefetch = PrefetchChoice::fixed(on);
        }
        for _ in 0..steps {
            s.step().unwrap();
        }
        (s.state.state_words(), s.integrate_prefetch())
    };
    let (timed, choice) = run(None);
    assert!(choice.is_some(), "the trial ended within {steps} steps");
    let (on, _) = run(Some(true));
    let (off, _) = run(Some(false));
    assert!(timed == on, "the timed choice changed the state");
    assert!(on == off, "the hint changed the state");
}
