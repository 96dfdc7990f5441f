//! [`BarCouplingParams`]: the knobs of a DEM specimen run between two bars.

use crate::solver::KernelChoice;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default local damping α in the impact. Local damping
/// F_d = −α·|F|·sign(v) is a device for reaching static equilibrium
/// (Potyondy & Cundall 2004 used 0.7 for quasi-static tests); in a wave
/// problem it removes about the share α of the work of every oscillation
/// whatever its frequency, so it would attenuate the very pulses the bars
/// measure. The dynamic run uses none: the energy the specimen absorbs goes
/// into broken bonds, friction and the motion of fragments, as in the rock.
pub const DEFAULT_IMPACT_DAMPING: f64 = 0.0;
/// Default safety factor on the critical DEM time step.
pub const DEFAULT_IMPACT_TIME_STEP_SAFETY: f64 = 0.8;
/// Default largest number of DEM substeps per bar step.
pub const DEFAULT_MAX_SUBSTEPS: u64 = 1000;
/// Default unbalanced-force ratio of the relaxation before the impact.
pub const DEFAULT_IMPACT_RELAX_RATIO: f64 = 1e-3;
/// Default largest relaxation steps before the impact.
pub const DEFAULT_IMPACT_RELAX_STEPS: u64 = 5000;

/// Parameters of a bar-coupled DEM specimen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BarCouplingParams {
    /// Local damping α during the impact.
    #[schemars(range(min = 0.0, max = 0.99))]
    pub damping: f64,
    /// Fraction of the critical DEM time step used. The substep is Δt_bar/n with n the smallest
    /// whole number giving a step not above it.
    #[schemars(range(min = 0.01, max = 1.0))]
    pub time_step_safety: f64,
    /// Largest DEM substeps per bar step.
    #[schemars(range(min = 1, max = 1000000))]
    pub max_substeps: u64,
    /// Unbalanced-force ratio that ends the relaxation (damping 0.7, platens clear) before the
    /// platens close on the specimen.
    #[schemars(range(min = 1e-8, max = 0.5))]
    pub relax_ratio: f64,
    /// Largest relaxation steps.
    #[schemars(range(min = 0, max = 10000000))]
    pub relax_steps: u64,
    /// Kernel of the solver's hot loops: `auto` (default: the fastest the
    /// CPU has), `scalar`, `avx2` or `avx512`; the same bits whichever runs.
    #[serde(skip_serializing_if = "KernelChoice::is_auto")]
    pub kernel: KernelChoice,
    /// Stop computing the specimen at the gauge horizon, the last moment a
    /// face's wave can still reach a gauge within the record: the record
    /// (σ_d, E_a) is the same, the DEM steps about a quarter fewer, and the
    /// fragments and energy by mechanism are those at the horizon, which
    /// need not be final (a block may still split while the faces load it:
    /// `docs/shpb-impact.md`, "After the pulses"). False (default): to the
    /// record's end.
    #[serde(skip_serializing_if = "is_false")]
    pub stop_at_gauge_horizon: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl Default for BarCouplingParams {
    fn default() -> Self {
        BarCouplingParams {
            damping: DEFAULT_IMPACT_DAMPING,
            time_step_safety: DEFAULT_IMPACT_TIME_STEP_SAFETY,
            max_substeps: DEFAULT_MAX_SUBSTEPS,
            relax_ratio: DEFAULT_IMPACT_RELAX_RATIO,
            relax_steps: DEFAULT_IMPACT_RELAX_STEPS,
            kernel: KernelChoice::Auto,
            stop_at_gauge_horizon: false,
        }
    }
}

impl Validate for BarCouplingParams {}
