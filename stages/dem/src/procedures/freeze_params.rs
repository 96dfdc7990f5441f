//! Parameters of `dem.freeze` (the temperature path and its pore states,
//! thermal mode, growth law, increments and relaxation, the chamber's
//! programme for the transient mode) with their defaults and ranges.

use crate::error::ParamError;
use crate::ice::Mechanisms;
use crate::material::MaterialParams;
use crate::solver::KernelChoice;
use frostrock_params::{key, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Volume growth of water on freezing (ρ_w/ρ_ice − 1 = 999.8/916.7 − 1).
pub const ICE_VOLUME_EXPANSION: f64 = 0.0907;
/// Default increments per path segment.
pub const DEFAULT_INCREMENTS: u64 = 10;
/// Default largest relaxation steps per increment.
pub const DEFAULT_RELAX_STEPS: u64 = 3000;
/// Default unbalanced-force ratio that counts as equilibrium.
pub const DEFAULT_RELAX_RATIO: f64 = 1e-3;
/// Default parts an increment's frost growth is applied in.
pub const DEFAULT_GROWTH_SUBSTEPS: u64 = 20;
/// Default steps after each growth part.
pub const DEFAULT_GROWTH_SUBSTEP_STEPS: u64 = 50;
/// Default chamber cooling rate, °C/min (brief: 1 °C/min).
pub const DEFAULT_COOLING_RATE_C_PER_MIN: f64 = 1.0;
/// Default hold, h (brief: 48 h).
pub const DEFAULT_HOLD_H: f64 = 48.0;
/// Default centre-surface difference that counts as uniform, °C (brief: 0.5 °C).
pub const DEFAULT_UNIFORM_THRESHOLD_C: f64 = 0.5;

/// One point of the temperature path with the pore state there (the runner
/// maps the pore stage's result into these plain numbers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PathPoint {
    /// Chamber temperature, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub temperature_c: f64,
    /// Ice fraction of the pore water at this point (0 above 0 °C).
    #[schemars(range(min = 0.0, max = 1.0))]
    pub ice_fraction: f64,
    /// Volume growth of water as it turns to ice, g = ρ_w/ρ_ice − 1.
    #[serde(default = "default_expansion")]
    #[schemars(range(min = 0.0, max = 0.2))]
    pub ice_volume_expansion: f64,
    /// Ice pressure the pores sustain here (the pore stage's), Pa: frost growth stops on a water
    /// particle whose mean stress has reached it; None = no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 1e10))]
    pub sustained_pressure_pa: Option<f64>,
}

fn default_expansion() -> f64 {
    ICE_VOLUME_EXPANSION
}

/// Temperature field mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ThermalMode {
    /// Every particle at the chamber temperature.
    Uniform,
    /// Conduction from the cooled surface first (proves the uniform shortcut).
    Transient,
}

/// Water particle growth law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GrowthLaw {
    /// ΔR = α·R0·ΔT with α by phase (the study's law).
    StudyLinear,
    /// The study's law plus the frost growth of the freezing water where
    /// the pores cannot take it, up to the sustained ice pressure.
    Physical,
}

/// Parameters of `dem.freeze`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FreezeParams {
    /// Temperature of the specimen at the start, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub start_temperature_c: f64,
    /// The path, at least one point (by default 20 → 0 → −10 → −20 °C with
    /// bulk-water ice fractions 0, 0, 1, 1: replace them with the pore
    /// stage's).
    pub path: Vec<PathPoint>,
    /// Mode.
    pub mode: ThermalMode,
    /// Growth law.
    pub growth_law: GrowthLaw,
    /// Increments per segment.
    #[schemars(range(min = 1, max = 1000))]
    pub increments: u64,
    /// Largest relaxation steps per increment.
    #[schemars(range(min = 10, max = 10000000))]
    pub relax_steps: u64,
    /// Equilibrium unbalanced-force ratio.
    #[schemars(range(min = 1e-8, max = 0.5))]
    pub relax_ratio: f64,
    /// Local damping α.
    #[schemars(range(min = 0.0, max = 0.99))]
    pub damping: f64,
    /// Kernel of the solver's hot loops: `auto` (default: the fastest the
    /// CPU has), `scalar`, `avx2` or `avx512`; the same bits whichever runs.
    #[serde(skip_serializing_if = "KernelChoice::is_auto")]
    pub kernel: KernelChoice,
    /// Transient mode: chamber cooling rate, °C/min.
    #[schemars(range(min = 0.01, max = 100.0))]
    pub cooling_rate_c_per_min: f64,
    /// Transient mode: hold at the last temperature, h.
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub hold_h: f64,
    /// Transient mode: centre-surface difference counted as uniform, °C.
    #[schemars(range(min = 1e-6, max = 10.0))]
    pub uniform_threshold_c: f64,
    /// Surface gap under which a water pair bonds as it freezes, fraction of
    /// the mean radius (by default the packing's bond gap fraction).
    #[schemars(range(min = 0.0, max = 1.0))]
    pub ice_bond_gap_fraction: f64,
    /// The freezing mechanisms that act (`physical` reading); None = the
    /// material's.
    pub mechanisms: Option<Mechanisms>,
    /// Parts an increment's frost growth is applied in.
    #[schemars(range(min = 1, max = 1000))]
    pub growth_substeps: u64,
    /// Steps after each part but the last.
    #[schemars(range(min = 0, max = 1000000))]
    pub growth_substep_steps: u64,
    /// Material; None = the specimen's.
    pub material: Option<MaterialParams>,
}

impl Default for FreezeParams {
    fn default() -> Self {
        let pt = |t: f64, f: f64| PathPoint {
            temperature_c: t,
            ice_fraction: f,
            ice_volume_expansion: ICE_VOLUME_EXPANSION,
            sustained_pressure_pa: None,
        };
        FreezeParams {
            start_temperature_c: 20.0,
            path: vec![pt(20.0, 0.0), pt(0.0, 0.0), pt(-10.0, 1.0), pt(-20.0, 1.0)],
            mode: ThermalMode::Uniform,
            growth_law: GrowthLaw::Physical,
            increments: DEFAULT_INCREMENTS,
            relax_steps: DEFAULT_RELAX_STEPS,
            relax_ratio: DEFAULT_RELAX_RATIO,
            damping: crate::solver::DEFAULT_DAMPING,
            kernel: KernelChoice::Auto,
            cooling_rate_c_per_min: DEFAULT_COOLING_RATE_C_PER_MIN,
            hold_h: DEFAULT_HOLD_H,
            uniform_threshold_c: DEFAULT_UNIFORM_THRESHOLD_C,
            ice_bond_gap_fraction: crate::procedures::pack::DEFAULT_BOND_GAP_FRACTION,
            mechanisms: None,
            growth_substeps: DEFAULT_GROWTH_SUBSTEPS,
            growth_substep_steps: DEFAULT_GROWTH_SUBSTEP_STEPS,
            material: None,
        }
    }
}

impl Validate for FreezeParams {
    /// A path of at least one point, with no ice above 0 °C.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if self.path.is_empty() {
            return Err(ParamError::new(key(at, "path"), "needs at least one point"));
        }
        for (k, p) in self.path.iter().enumerate() {
            if p.temperature_c > 0.0 && p.ice_fraction > 0.0 {
                return Err(ParamError::new(
                    key(at, &format!("path[{k}].ice_fraction")),
                    format!(
                        "no ice can exist at {} °C, got {}",
                        p.temperature_c, p.ice_fraction
                    ),
                ));
            }
        }
        Ok(())
    }
}
