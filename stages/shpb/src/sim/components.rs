//! Parameter tables of the impact set-up: gun, striker, bars, pulse shaper,
//! recorder and solver. Units are the ones users think in (mm, GPa, MPa, µs),
//! converted to SI by methods; defaults live in named consts.

use super::error::ParamError;
use crate::BarProps;
use frostrock_params::key;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default reservoir volume, L.
pub const DEFAULT_GUN_CHAMBER_VOLUME_L: f64 = 10.0;
/// Default drive length of the striker in the barrel, mm.
pub const DEFAULT_GUN_BARREL_LENGTH_MM: f64 = 1000.0;
/// Default bore diameter (the striker diameter), mm.
pub const DEFAULT_GUN_BORE_DIAMETER_MM: f64 = 50.0;
/// Default gun efficiency η (fraction of the net gas work reaching the striker).
pub const DEFAULT_GUN_EFFICIENCY: f64 = 0.6;
/// Default sliding friction of the striker in the barrel, N.
pub const DEFAULT_GUN_FRICTION_N: f64 = 100.0;
/// Default rated maximum gauge pressure of the gun, MPa.
pub const DEFAULT_GUN_MAX_PRESSURE_MPA: f64 = 1.0;
/// Default atmospheric pressure, kPa.
pub const DEFAULT_ATMOSPHERIC_PRESSURE_KPA: f64 = 101.325;
/// Default heat-capacity ratio γ of the driving gas (air or nitrogen).
pub const DEFAULT_HEAT_CAPACITY_RATIO: f64 = 1.4;

/// Default striker length, mm.
pub const DEFAULT_STRIKER_LENGTH_MM: f64 = 400.0;
/// Default diameter of striker and bars (the study's 50 mm bar), mm.
pub const DEFAULT_BAR_DIAMETER_MM: f64 = 50.0;
/// Default Young's modulus of striker and bars (high-strength steel), GPa.
pub const DEFAULT_BAR_MODULUS_GPA: f64 = 210.0;
/// Default density of striker and bars, kg/m³.
pub const DEFAULT_BAR_DENSITY_KG_M3: f64 = 7850.0;
/// Default Poisson's ratio of striker and bars.
pub const DEFAULT_BAR_POISSON: f64 = 0.29;
/// Default length of the incident and transmission bars, mm.
pub const DEFAULT_BAR_LENGTH_MM: f64 = 2000.0;
/// Default distance from a gauge to the specimen face, mm.
pub const DEFAULT_GAUGE_TO_SPECIMEN_MM: f64 = 1000.0;

/// Default pulse-shaper thickness, mm.
pub const DEFAULT_SHAPER_THICKNESS_MM: f64 = 1.0;
/// Default pulse-shaper diameter, mm.
pub const DEFAULT_SHAPER_DIAMETER_MM: f64 = 12.0;
/// Default shaper Young's modulus (annealed copper C11000), GPa.
pub const DEFAULT_SHAPER_MODULUS_GPA: f64 = 117.0;
/// Default shaper initial yield stress σ_y (annealed copper), MPa.
pub const DEFAULT_SHAPER_YIELD_MPA: f64 = 70.0;
/// Default shaper hardening coefficient K of σ = σ_y + K·ε_p^n, MPa.
pub const DEFAULT_SHAPER_HARDENING_MPA: f64 = 450.0;
/// Default shaper hardening exponent n.
pub const DEFAULT_SHAPER_HARDENING_EXPONENT: f64 = 0.45;

/// Default recorder sampling rate (the study's DH5922), MHz.
pub const DEFAULT_SAMPLE_RATE_MHZ: f64 = 1.0;
/// Default largest simulation time step, ns (adjusted down so the striker
/// transit is a whole number of steps).
pub const DEFAULT_TIME_STEP_NS: f64 = 100.0;
/// Default number of cells of the `wave` specimen (1 mm cells in the study's 50 mm specimen).
pub const DEFAULT_SPECIMEN_CELLS: usize = 50;

/// How the driving gas expands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Expansion {
    /// No heat exchange (a fast shot): p·V^γ constant.
    Adiabatic,
    /// Gas held at reservoir temperature (a slow drive): p·V constant.
    Isothermal,
}

/// Gas gun (see [`super::gun`] for the model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GunParams {
    /// Gas expansion law.
    pub expansion: Expansion,
    /// Reservoir volume V0, L.
    #[schemars(range(min = 0.01, max = 1000.0))]
    pub chamber_volume_l: f64,
    /// Drive length of the striker in the barrel L, mm.
    #[schemars(range(min = 10.0, max = 10000.0))]
    pub barrel_length_mm: f64,
    /// Bore diameter, mm.
    #[schemars(range(min = 1.0, max = 200.0))]
    pub bore_diameter_mm: f64,
    /// Efficiency η, fraction of net gas work reaching the striker.
    #[schemars(range(min = 1e-6, max = 1.0))]
    pub efficiency: f64,
    /// Sliding friction force F_f on the striker, N.
    #[schemars(range(min = 0.0, max = 100000.0))]
    pub friction_force_n: f64,
    /// Rated maximum gauge pressure, MPa. A gas pressure above it is an error.
    #[schemars(range(min = 1e-6, max = 100.0))]
    pub max_pressure_mpa: f64,
    /// Atmospheric pressure ahead of the striker, kPa (the default is sea
    /// level's; about 57 kPa at the study's 4,800 m).
    #[schemars(range(min = 1.0, max = 200.0))]
    pub atmospheric_pressure_kpa: f64,
    /// Heat-capacity ratio γ of the gas (adiabatic only).
    #[schemars(range(min = 1.000001, max = 1.7))]
    pub heat_capacity_ratio: f64,
}

impl Default for GunParams {
    fn default() -> Self {
        GunParams {
            expansion: Expansion::Adiabatic,
            chamber_volume_l: DEFAULT_GUN_CHAMBER_VOLUME_L,
            barrel_length_mm: DEFAULT_GUN_BARREL_LENGTH_MM,
            bore_diameter_mm: DEFAULT_GUN_BORE_DIAMETER_MM,
            efficiency: DEFAULT_GUN_EFFICIENCY,
            friction_force_n: DEFAULT_GUN_FRICTION_N,
            max_pressure_mpa: DEFAULT_GUN_MAX_PRESSURE_MPA,
            atmospheric_pressure_kpa: DEFAULT_ATMOSPHERIC_PRESSURE_KPA,
            heat_capacity_ratio: DEFAULT_HEAT_CAPACITY_RATIO,
        }
    }
}

impl GunParams {
    /// Reservoir volume, m³.
    pub fn chamber_volume_m3(&self) -> f64 {
        self.chamber_volume_l * 1e-3
    }
    /// Drive length, m.
    pub fn barrel_length_m(&self) -> f64 {
        self.barrel_length_mm * 1e-3
    }
    /// Bore area π d²/4, m².
    pub fn bore_area_m2(&self) -> f64 {
        let d = self.bore_diameter_mm * 1e-3;
        std::f64::consts::PI * d * d / 4.0
    }
    /// Atmospheric pressure, Pa.
    pub fn atmospheric_pressure_pa(&self) -> f64 {
        self.atmospheric_pressure_kpa * 1e3
    }
}

/// An elastic rod: the striker, or a bar with its strain gauge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RodParams {
    /// Length, mm.
    #[schemars(range(min = 10.0, max = 20000.0))]
    pub length_mm: f64,
    /// Diameter, mm.
    #[schemars(range(min = 1.0, max = 200.0))]
    pub diameter_mm: f64,
    /// Young's modulus, GPa.
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub modulus_gpa: f64,
    /// Density, kg/m³.
    #[schemars(range(min = 100.0, max = 25000.0))]
    pub density_kg_m3: f64,
    /// Poisson's ratio (dispersion only).
    #[schemars(range(min = 0.0, max = 0.49))]
    pub poisson_ratio: f64,
    /// Distance from the strain gauge to the specimen face, mm, inside the
    /// bar (above 0, below `length_mm`); ignored for the striker.
    #[schemars(range(min = 0.0, max = 20000.0))]
    pub gauge_to_specimen_mm: f64,
}

impl Default for RodParams {
    fn default() -> Self {
        RodParams {
            length_mm: DEFAULT_BAR_LENGTH_MM,
            diameter_mm: DEFAULT_BAR_DIAMETER_MM,
            modulus_gpa: DEFAULT_BAR_MODULUS_GPA,
            density_kg_m3: DEFAULT_BAR_DENSITY_KG_M3,
            poisson_ratio: DEFAULT_BAR_POISSON,
            gauge_to_specimen_mm: DEFAULT_GAUGE_TO_SPECIMEN_MM,
        }
    }
}

impl RodParams {
    /// The default striker.
    pub fn default_striker() -> Self {
        RodParams {
            length_mm: DEFAULT_STRIKER_LENGTH_MM,
            ..RodParams::default()
        }
    }
    /// Bar properties in SI (length as given).
    pub fn props(&self) -> BarProps {
        BarProps {
            modulus_pa: self.modulus_gpa * 1e9,
            density_kg_m3: self.density_kg_m3,
            diameter_m: self.diameter_mm * 1e-3,
            poisson_ratio: self.poisson_ratio,
            length_m: self.length_mm * 1e-3,
        }
    }
    /// Mass ρ·A·L, kg.
    pub fn mass_kg(&self) -> f64 {
        let p = self.props();
        p.density_kg_m3 * p.area_m2() * p.length_m
    }
    /// The rule of a bar's gauge: inside the bar, `at` the bar's table.
    pub fn gauge_on_bar(&self, at: &str) -> Result<(), ParamError> {
        if !(self.gauge_to_specimen_mm > 0.0 && self.gauge_to_specimen_mm < self.length_mm) {
            return Err(ParamError::new(
                key(at, "gauge_to_specimen_mm"),
                format!(
                    "must be in (0, length_mm = {}), got {}",
                    self.length_mm, self.gauge_to_specimen_mm
                ),
            ));
        }
        Ok(())
    }
}

/// Pulse shaper: a soft metal disc between striker and incident bar,
/// deformed plastically (see [`super::shaper`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ShaperParams {
    /// Initial thickness h0, mm.
    #[schemars(range(min = 0.05, max = 20.0))]
    pub thickness_mm: f64,
    /// Initial diameter d0, mm, at most the incident bar's.
    #[schemars(range(min = 1.0, max = 200.0))]
    pub diameter_mm: f64,
    /// Young's modulus (elastic loading/unloading), GPa.
    #[schemars(range(min = 0.01, max = 1000.0))]
    pub modulus_gpa: f64,
    /// Initial yield stress σ_y, MPa.
    #[schemars(range(min = 0.0, max = 5000.0))]
    pub yield_stress_mpa: f64,
    /// Hardening coefficient K of σ = σ_y + K·ε_p^n, MPa.
    #[schemars(range(min = 0.0, max = 5000.0))]
    pub hardening_mpa: f64,
    /// Hardening exponent n.
    #[schemars(range(min = 0.001, max = 1.0))]
    pub hardening_exponent: f64,
}

impl Default for ShaperParams {
    fn default() -> Self {
        ShaperParams {
            thickness_mm: DEFAULT_SHAPER_THICKNESS_MM,
            diameter_mm: DEFAULT_SHAPER_DIAMETER_MM,
            modulus_gpa: DEFAULT_SHAPER_MODULUS_GPA,
            yield_stress_mpa: DEFAULT_SHAPER_YIELD_MPA,
            hardening_mpa: DEFAULT_SHAPER_HARDENING_MPA,
            hardening_exponent: DEFAULT_SHAPER_HARDENING_EXPONENT,
        }
    }
}

/// The data recorder on the gauges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RecorderParams {
    /// Sampling rate, MHz.
    #[schemars(range(min = 0.01, max = 1000.0))]
    pub sample_rate_mhz: f64,
    /// Record length from the impact, µs; none: long enough for the
    /// reflected and transmitted pulses to pass their gauges.
    #[schemars(range(min = 1.0, max = 100000.0))]
    pub duration_us: Option<f64>,
}

impl Default for RecorderParams {
    fn default() -> Self {
        RecorderParams {
            sample_rate_mhz: DEFAULT_SAMPLE_RATE_MHZ,
            duration_us: None,
        }
    }
}

/// Numerical resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SolverParams {
    /// Largest time step Δt, ns. The step used is `L_striker/(C0·N)`, N the smallest whole number of striker
    /// cells with a step not above this; bars have Δx = C0·Δt (CFL 1).
    #[schemars(range(min = 1.0, max = 10000.0))]
    pub time_step_ns: f64,
    /// Cells of the `wave` specimen; 0 picks
    /// the most cells (up to 1,000) with Courant number `Cs·Δt/Δx ≤ 0.9` without
    /// substeps: near-exact linear waves, but once the specimen fails the tiny
    /// fragments of a fine mesh give sub-µs force spikes; fewer cells run faster
    /// and smear the fronts (see docs/shpb-impact.md).
    #[schemars(range(min = 0, max = 2000))]
    pub specimen_cells: usize,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            time_step_ns: DEFAULT_TIME_STEP_NS,
            specimen_cells: DEFAULT_SPECIMEN_CELLS,
        }
    }
}
