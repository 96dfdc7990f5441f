//! The kept live-pair lists ([`super::live`]) against a rescan at every
//! step: the same bits, step after step, through breaking bonds, contacts
//! that come and go, pairs skipped by the gap bound and Verlet rebuilds.

use super::bonds::BondStatus;
use super::{Solver, SolverConfig};
use crate::material::MaterialParams;
use crate::particles::{ParticleSet, Phase};
use crate::vec3::Vec3;

/// A 12³ lattice ([`super::test_scenes::bonded_lattice`]), touching along
/// x and y and 0.03 mm apart along z, with random velocities of up to
/// ~0.3 m/s (contacts come and go, bonds break, and the kept lists serve
/// most steps).
fn lattice() -> Solver {
    super::test_scenes::bonded_lattice(12, 1.998e-3, 2e-6, 0.4, 11)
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
        let now: usize = s.live.iter().map(|l| l.skipped(s.reach_m)).sum();
        self.skipped += now;
        self.fewer += self.last.is_some_and(|last| now < last && now > 0) as usize;
        self.last = Some(now);
    }
}

#[test]
fn kept_live_lists_give_the_bits_of_a_rescan_every_step() {
    if !super::pairs::pair_kernel().is_packet() {
        eprintln!("no packet kernel on this CPU: the kept lists are not used");
        return;
    }
    let (mut kept, mut fresh) = (lattice(), lattice());
    let (mut tally, mut closed) = (SkipTally::default(), 0.0f64);
    let mut kept_chunks = 0;
    for step in 0..400 {
        tally.count(&kept);
        // Statuses set from outside the pass, as a user of the pub
        // records may: intact bonds broken, broken ones made intact.
        if step == 150 || step == 250 {
            for s in [&mut kept, &mut fresh] {
                let recs = &mut s.bonds.records;
                for b in (0..recs.len()).step_by(97) {
                    recs[b].status = match (step, recs[b].status) {
                        (150, BondStatus::Intact) => BondStatus::BrokenShear,
                        (250, BondStatus::BrokenTensile) => BondStatus::Intact,
                        (_, st) => st,
                    };
                }
            }
        }
        kept_chunks += kept.live.iter().filter(|l| l.is_kept()).count();
        fresh.forget_live();
        kept.step().unwrap();
        fresh.step().unwrap();
        assert!(
            kept.state_words() == fresh.state_words(),
            "kept lists and rescans differ after step {step}"
        );
        closed = closed.max(kept.reach_m);
    }
    let broken = kept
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
        400 * kept.live.len()
    );
    assert!(
        kept_chunks > 100 * kept.live.len(),
        "the kept lists serve most steps"
    );
    assert!(broken > 0, "bonds break");
}

/// Pairs closing head-on, each particle moving as far as the fastest one,
/// so a gap closes by exactly the bound's 2·d: the tightest case of the
/// gap bound. Every pair must touch at the step a rescan finds it touching.
#[test]
fn head_on_pairs_touch_at_the_step_a_rescan_finds() {
    if !super::pairs::pair_kernel().is_packet() {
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
        Solver::new(
            p,
            Vec::new(),
            Vec::new(),
            MaterialParams::default(),
            0.0,
            cfg,
        )
        .unwrap()
    };
    let (mut kept, mut fresh) = (scene(), scene());
    let mut first_touch = [None; 12];
    let mut tally = SkipTally::default();
    for step in 0..300 {
        tally.count(&kept);
        fresh.forget_live();
        kept.step().unwrap();
        fresh.step().unwrap();
        assert!(
            kept.state_words() == fresh.state_words(),
            "kept lists and rescans differ after step {step}"
        );
        let x = &kept.particles.position_m;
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
