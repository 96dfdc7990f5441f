//! The step's scratch memory ([`StepScratch`]): what the step keeps to go
//! fast and rebuilds from the state at will (the Verlet list, the links of
//! pairs to bonds and particles, the packet kernel's kept live lists, the
//! prefetch trial, the kernel), and the per-phase timings. No artifact
//! stores it, and no result depends on it.

use super::config::SolverConfig;
use super::kernel::Kernel;
use super::neighbours::VerletList;
use super::pair_links::PairLinks;
use super::prefetch_choice::PrefetchChoice;
use super::simd::ChunkLive;
use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Wall-clock seconds spent in each phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PhaseTimes {
    /// Verlet checks and rebuilds (incl. the critical time step).
    pub neighbours_s: f64,
    /// The fused pair pass: linear contacts and parallel bonds ([`pairs`]).
    pub contacts_s: f64,
    /// Crack bookkeeping of the bonds that broke (the bond law itself runs in
    /// the fused pair pass, timed in `contacts_s`).
    pub bonds_s: f64,
    /// Walls.
    pub walls_s: f64,
    /// Heat conduction and thermal growth.
    pub thermal_s: f64,
    /// Gather, damping, integration and checks.
    pub integrate_s: f64,
}

impl PhaseTimes {
    /// Sum of all phases, s.
    pub fn total_s(&self) -> f64 {
        self.neighbours_s
            + self.contacts_s
            + self.bonds_s
            + self.walls_s
            + self.thermal_s
            + self.integrate_s
    }
}

/// The step's scratch memory.
#[derive(Debug, Clone)]
pub(super) struct StepScratch {
    /// The kernel the passes run (resolved from the configuration).
    pub kernel: Kernel,
    /// Candidate pairs and their reference state.
    pub verlet: VerletList,
    /// Links of the pairs to bonds and particles (rebuilt with the Verlet list).
    pub links: PairLinks,
    /// The packet kernel's kept live-pair lists, one a chunk ([`super::simd::live`]).
    pub live: Vec<ChunkLive>,
    /// Largest 2·(d + g) of any step since the Verlet list's build, m:
    /// how far a pair's gap may have closed since ([`super::simd::live`]).
    pub reach_m: f64,
    /// Each wall's reference point at the last rebuild.
    pub wall_ref: Vec<Vec3>,
    /// The state changed from outside the step: rebuild before the next one.
    pub stale: bool,
    /// Largest squared displacement from the Verlet reference after the
    /// last step, m² (from the integrate pass); None when unknown.
    ///
    /// NOTE: particles move only in `step` and inside `external_change`
    /// (which clears this and forces a rebuild); code that moves them
    /// otherwise must call `external_change`.
    pub moved2: Option<f64>,
    /// Whether the integrate pass prefetches, chosen by timing it
    /// ([`super::prefetch_choice`]; a hint, so the state is the same either way).
    pub integrate_prefetch: PrefetchChoice,
    /// Per-phase wall-clock times.
    pub times: PhaseTimes,
}

impl StepScratch {
    /// Empty scratch for a solver of `config` running `kernel`: stale, so
    /// the first step rebuilds it.
    pub fn new(config: &SolverConfig, kernel: Kernel) -> Self {
        StepScratch {
            kernel,
            verlet: VerletList::new(config.skin_m),
            links: PairLinks::default(),
            live: Vec::new(),
            reach_m: 0.0,
            wall_ref: Vec::new(),
            stale: true,
            moved2: None,
            integrate_prefetch: PrefetchChoice::default(),
            times: PhaseTimes::default(),
        }
    }
}
