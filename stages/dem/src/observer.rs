//! The observer through which stages report progress, time series and
//! particle snapshots. Every method does nothing by default; the runner
//! forwards to MCAP and a progress bar, tests pass `()`.

use crate::particles::ParticleSet;
use crate::solver::bonds::BondRecord;
use crate::solver::{Crack, PhaseTimes};

/// The state offered to [`DemObserver::snapshot`] (borrowed; copy what you keep).
pub struct Snapshot<'a> {
    /// Particles.
    pub particles: &'a ParticleSet,
    /// Bonds (intact and broken).
    pub bonds: &'a [BondRecord],
    /// Cracks so far.
    pub cracks: &'a [Crack],
    /// Per-particle stress [xx, yy, zz, xy, yz, zx], Pa, compression positive.
    pub stress_pa: &'a [[f64; 6]],
}

/// Receives what a running stage wants to show. Calls come from the stage's
/// thread, in simulation order.
pub trait DemObserver {
    /// Progress of a long loop: `step` of `total_steps` (when known) at `sim_time_s`.
    fn progress(&mut self, _stage: &str, _step: u64, _total_steps: Option<u64>, _sim_time_s: f64) {}
    /// One sample of named series (stress, strain, energy terms, crack counts),
    /// each `(channel, value)` in SI units named by the channel suffix.
    fn sample(&mut self, _stage: &str, _sim_time_s: f64, _values: &[(&str, f64)]) {}
    /// Snapshots wanted every this many curve samples (0 = only the final one).
    /// Returning `false` from [`DemObserver::wants_snapshots`] skips them all.
    fn snapshot_interval(&self) -> u64 {
        0
    }
    /// Whether to build snapshots at all (they cost a stress computation).
    fn wants_snapshots(&self) -> bool {
        false
    }
    /// The particle state (see [`crate::vtk`] to turn it into ParaView files).
    fn snapshot(&mut self, _stage: &str, _sim_time_s: f64, _snap: &Snapshot) {}
    /// Wall-clock time spent per solver phase, at the end of a stage.
    fn phase_times(&mut self, _stage: &str, _times: &PhaseTimes) {}
}

/// The silent observer.
impl DemObserver for () {}

/// Offer a snapshot of the solver if the observer wants one.
pub fn offer_snapshot(obs: &mut dyn DemObserver, stage: &str, s: &crate::solver::Solver) {
    if !obs.wants_snapshots() {
        return;
    }
    let stress = crate::solver::measure::particle_stress_pa(s);
    let snap = Snapshot {
        particles: &s.state.particles,
        bonds: s.state.bond_records(),
        cracks: &s.state.cracks,
        stress_pa: &stress,
    };
    obs.snapshot(stage, s.state.time_s, &snap);
}
