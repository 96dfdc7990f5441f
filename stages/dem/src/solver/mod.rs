//! The bonded-particle solver. [`Solver`] ([`step`]) holds the state that
//! defines a simulation ([`DemState`], [`state`]: particles, bonds, the
//! contacts' history, walls, time; serialisable) and the step's scratch
//! memory ([`scratch`]: neighbour lists, links, the packet kernel's kept
//! lists, the prefetch trial, timings), which it rebuilds from the state at
//! will; artifacts store state, never scratch.
//!
//! The time step is a pipeline of named phases: neighbours ([`neighbours`]);
//! the fused pair pass of contacts and bonds ([`pairs`]; the laws in
//! [`contacts`] and [`bonds`]); walls ([`walls`]); integrate
//! ([`integrate`], the scheme in [`leapfrog`]); thermal runs on its own
//! clock ([`thermal`]). The energy accounting is in [`dissipation`]. The
//! hot loops run in the kernel the configuration asks for ([`kernel`]); the
//! vector kernels and all of the crate's `unsafe` are in [`simd`].
//!
//! Determinism: every parallel loop writes per-index results or owns a fixed
//! chunk; forces reach particles by sums in pair order; sums use fixed chunks
//! folded in index order ([`par`]). No atomics, no hash maps.

pub mod bonds;
pub mod config;
pub mod contacts;
pub mod dissipation;
pub mod energy;
pub mod integrate;
pub mod kernel;
mod leapfrog;
pub mod mass_scaling;
pub mod measure;
pub mod neighbours;
mod pair_chunks;
mod pair_links;
mod pair_scalar;
pub mod pairs;
pub mod par;
pub mod prefetch_choice;
mod scratch;
mod side_out;
#[allow(unsafe_code)]
mod simd;
pub mod stability;
pub mod state;
pub mod step;
pub mod thermal;
pub mod walls;

#[cfg(test)]
mod balance_tests;
#[cfg(test)]
mod kernel_tests;
#[cfg(test)]
mod pairs_tests;
#[cfg(test)]
mod resume_tests;
#[cfg(test)]
mod test_rng;
#[cfg(test)]
mod test_scenes;

pub use config::{SolverConfig, DEFAULT_DAMPING, DEFAULT_SKIN_FRACTION, DEFAULT_TIME_STEP_SAFETY};
pub use dissipation::Dissipation;
pub use energy::EnergyReport;
pub use kernel::{Kernel, KernelChoice};
pub use scratch::PhaseTimes;
pub use simd::PREFETCH_MIN_PARTICLES;
pub use state::{Crack, DemState};
pub use step::Solver;
