//! The rows of `study.summary`'s artifact: one type per scale, keyed by the
//! rock state ([`Case`]), and the [`StudySummary`] that holds them. Their
//! serialised form is the artifact's (field names and order are kept).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A rock state and, for bar rows, the gas pressure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Case {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Water state.
    pub water: String,
    /// Gas pressure, MPa (None for a state row).
    pub gas_pressure_mpa: Option<f64>,
}

/// Pore scale, one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PoreRow {
    /// State.
    pub case: Case,
    /// Ice fraction of the pore water (mass), 1.
    pub ice_fraction: f64,
    /// Ice saturation V_ice/V_pore, 1.
    pub ice_saturation: f64,
    /// Unfrozen water, m³/m³.
    pub unfrozen_water_volumetric: f64,
    /// Predicted T2 class shares (<10, 10–100, >100 ms) from the freezing curve.
    pub class_fractions: Option<[f64; 3]>,
}

/// Specimen scale, one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SpecimenRow {
    /// State.
    pub case: Case,
    /// Peak strength, Pa.
    pub ucs_pa: f64,
    /// Strain at peak, 1.
    pub strain_at_peak: f64,
    /// E from the 0.05–0.15 % window, Pa.
    pub modulus_pa: Option<f64>,
    /// Poisson's ratio.
    pub poisson_ratio: Option<f64>,
    /// Tensile cracks.
    pub tensile_cracks: u64,
    /// Shear cracks.
    pub shear_cracks: u64,
    /// Main crack angle to the axis, °.
    pub main_crack_angle_deg: Option<f64>,
    /// Quality of that plane, 1 (`UcsResult::crack_planarity`; below
    /// `CLEAR_PLANE_QUALITY` no single plane stands out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack_planarity: Option<f64>,
}

/// Bar and energy scale, one test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BarRow {
    /// State and gas pressure.
    pub case: Case,
    /// Dynamic strength, Pa.
    pub dynamic_strength_pa: f64,
    /// Dynamic modulus, Pa.
    pub dynamic_modulus_pa: Option<f64>,
    /// Mean strain rate, 1/s.
    pub strain_rate_per_s: f64,
    /// Whether the pulse broke the specimen (false: it rebounded whole, see
    /// `ProcessedTest::loaded_to_failure`).
    pub loaded_to_failure: bool,
    /// σ_d/σ_s (None without the state's static test).
    pub rdif: Option<f64>,
    /// E_i, E_r, E_t, E_a, J (None without the test's balance).
    pub energies_j: Option<[f64; 4]>,
    /// η = E_a/E_i.
    pub absorbed_fraction: Option<f64>,
    /// ∫σ dε to the dynamic peak, J/m³.
    pub energy_to_peak_j_m3: Option<f64>,
    /// Fragments of a DEM specimen in the bar (None for the continuum models).
    pub fragments: Option<Fragments>,
}

/// Fragments of a DEM impact, in brief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Fragments {
    /// Mass-weighted mean equivalent diameter, m.
    pub mean_size_m: f64,
    /// Mass share under 1 mm, 1.
    pub under_1mm_mass_fraction: f64,
    /// Mass share of fines (under 1 mm or single particles), 1.
    pub fines_mass_fraction: f64,
    /// Failure class (with the rule in the impact's report).
    pub failure_class: String,
    /// Box-counting dimension of the crack set (None when not fitted).
    pub crack_fractal_dimension: Option<f64>,
}

/// A fitted law per state (RDIF or energy trend).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FitRow {
    /// State.
    pub case: Case,
    /// What was fitted (`RDIF = 1 + k·ε̇^m`, `E_a against E_i`, ...).
    pub law: String,
    /// Its coefficients as text (`k = …, m = …`; `slope …, intercept … J`).
    pub coefficients: String,
    /// R² (None when undefined).
    pub r2: Option<f64>,
}

/// The study's per-state calibration of one state: what the bond set had to
/// become for that state's lab strength (the shift physics must explain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PerStateRow {
    /// State.
    pub case: Case,
    /// Whether the lab tested this state (the brief has no −10 °C target).
    pub has_target: bool,
    /// Peak the fit reached, Pa (when `estimated`: its last trial's).
    pub peak_pa: f64,
    /// Strength scale on the physical model's bond set, 1 (1 = physics alone
    /// reaches the lab value).
    pub strength_scale: f64,
    /// Modulus scale, 1.
    pub modulus_scale: f64,
    /// Whether the fit converged.
    pub converged: bool,
    /// Whether the scales are one secant step from the last trial, not run
    /// (`dem.calibrate`'s `verify = false`); `peak_pa` is then that trial's.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub estimated: bool,
    /// Its trials.
    pub trials: u64,
}

/// The warm temperature of the frozen strength gain, °C.
pub const WARM_C: f64 = 20.0;
/// The frozen temperature of the frozen strength gain, °C.
pub const FROZEN_C: f64 = -20.0;
/// The temperatures of [`FrozenGainRow::predicted_mpa`], °C (its
/// `lab_mpa` are at the first and the last).
pub const GAIN_AT_C: [f64; 3] = [WARM_C, -10.0, FROZEN_C];

/// The frozen strength gain of one water state: lab, prediction, share.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FrozenGainRow {
    /// Water state.
    pub water: String,
    /// Lab UCS at 20 and −20 °C, MPa.
    pub lab_mpa: [f64; 2],
    /// Predicted UCS at 20, −10 and −20 °C, MPa (None where not run).
    pub predicted_mpa: [Option<f64>; 3],
    /// Lab gain from 20 to −20 °C, 1.
    pub lab_gain: f64,
    /// Predicted gain, 1.
    pub predicted_gain: Option<f64>,
    /// Share of the lab's gain the prediction explains, 1.
    pub share_explained: Option<f64>,
}

/// A charge factor of one state at one gas pressure: (case, ours, the rule
/// of thumb's [low, high]).
pub type ChargeRow = (Case, Option<f64>, [f64; 2]);

/// Output of `study.summary`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StudySummary {
    /// Pore scale.
    pub pore: Vec<PoreRow>,
    /// Specimen scale.
    pub specimen: Vec<SpecimenRow>,
    /// Bar and energy scale.
    pub bar: Vec<BarRow>,
    /// Fits per state.
    pub fits: Vec<FitRow>,
    /// The frozen strength gain per water state.
    #[serde(default)]
    pub frozen_gain: Vec<FrozenGainRow>,
    /// The per-state calibrations (the study's approach), when connected.
    #[serde(default)]
    pub per_state: Vec<PerStateRow>,
    /// Charge factors per state and gas pressure: (case, ours, rule [low, high]).
    pub charge: Vec<ChargeRow>,
    /// Each figure of the brief beside ours.
    pub brief: Vec<BriefRow>,
    /// What could not be compared, and why.
    pub notes: Vec<String>,
}

/// One figure of the brief beside ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BriefRow {
    /// Scale (pore, specimen, bar, energy, blasting).
    pub scale: String,
    /// Quantity and state.
    pub quantity: String,
    /// The brief's figure, as text.
    pub brief: String,
    /// Ours, as text.
    pub ours: String,
    /// Difference (relative where both are numbers).
    pub difference: String,
    /// Why they part (or agree).
    pub why: String,
}
