//! The solver's knobs ([`SolverConfig`]): not a stage's params, which each
//! stage builds it from.

use super::kernel::KernelChoice;
use crate::particles::ParticleSet;
use crate::vec3::Vec3;

/// Default local damping α (Potyondy & Cundall 2004 used 0.7).
pub const DEFAULT_DAMPING: f64 = 0.7;
/// Default safety factor on the critical time step.
pub const DEFAULT_TIME_STEP_SAFETY: f64 = 0.8;
/// Default Verlet skin as a fraction of the mean radius.
pub const DEFAULT_SKIN_FRACTION: f64 = 0.15;

/// Solver knobs (not a stage's params: stages build it from theirs).
#[derive(Debug, Clone, PartialEq)]
pub struct SolverConfig {
    /// Local damping α ∈ [0, 1).
    pub damping: f64,
    /// Fraction of the critical time step used when `fixed_time_step_s` is None.
    pub time_step_safety: f64,
    /// A fixed time step, s, checked against the critical one.
    pub fixed_time_step_s: Option<f64>,
    /// When true the fixed time step is NOT checked against the critical one
    /// (for tests of the run-time instability detection only).
    pub skip_time_step_check: bool,
    /// Verlet skin, m.
    pub skin_m: f64,
    /// Domain box (lower, upper corner), m: a particle outside stops the run.
    pub domain: (Vec3, Vec3),
    /// Steps between energy checks (0 = never).
    pub energy_check_interval: u64,
    /// Relative tolerance of the energy check.
    pub energy_tolerance: f64,
    /// Mass multiplier for density scaling (1 = none).
    pub mass_scale: f64,
    /// Time-step gain of selective mass scaling ([`mass_scaling`]), ≥ 1
    /// (1 = none): the particles whose own critical step is below this times
    /// the smallest get just enough inertial mass to reach it, at the start.
    pub mass_scaling_gain: f64,
    /// Which kernel runs the pair and integrate passes ([`KernelChoice`];
    /// every kernel gives the same bits).
    pub kernel: KernelChoice,
}

impl SolverConfig {
    /// Defaults for a set of particles: skin from the mean radius, domain the
    /// bounding box grown by its own size on every side.
    pub fn for_particles(p: &ParticleSet) -> Self {
        let n = p.len().max(1) as f64;
        let mean_r = p.radius_m.iter().sum::<f64>() / n;
        let (mut lo, mut hi) = (
            Vec3::new(f64::MAX, f64::MAX, f64::MAX),
            Vec3::new(f64::MIN, f64::MIN, f64::MIN),
        );
        for (x, r) in p.position_m.iter().zip(&p.radius_m) {
            lo = Vec3::new(lo.x.min(x.x - r), lo.y.min(x.y - r), lo.z.min(x.z - r));
            hi = Vec3::new(hi.x.max(x.x + r), hi.y.max(x.y + r), hi.z.max(x.z + r));
        }
        let size = (hi - lo).norm().max(mean_r * 10.0);
        let grow = Vec3::new(size, size, size);
        SolverConfig {
            damping: DEFAULT_DAMPING,
            time_step_safety: DEFAULT_TIME_STEP_SAFETY,
            fixed_time_step_s: None,
            skip_time_step_check: false,
            skin_m: DEFAULT_SKIN_FRACTION * mean_r,
            domain: (lo - grow, hi + grow),
            energy_check_interval: 200,
            energy_tolerance: 0.25,
            mass_scale: 1.0,
            mass_scaling_gain: 1.0,
            kernel: KernelChoice::Auto,
        }
    }
}
