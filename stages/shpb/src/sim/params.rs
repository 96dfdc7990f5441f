//! `ImpactParams`: every knob of the `shpb.impact` stage, with the
//! specimen's own table [`SpecimenParams`] and the model choice
//! [`SpecimenModel`]. Pipeline units (MPa, mm, GPa, µs); SI by methods.

use super::components::{GunParams, RecorderParams, RodParams, ShaperParams, SolverParams};
use super::error::ParamError;
use frostrock_params::{key, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default impact gas pressure (gauge), MPa.
pub const DEFAULT_GAS_PRESSURE_MPA: f64 = 0.30;
/// Default specimen length (the study's Φ25 × 50 mm), mm.
pub const DEFAULT_SPECIMEN_LENGTH_MM: f64 = 50.0;
/// Default specimen diameter, mm.
pub const DEFAULT_SPECIMEN_DIAMETER_MM: f64 = 25.0;
/// Default specimen density (Table 1), kg/m³.
pub const DEFAULT_SPECIMEN_DENSITY_KG_M3: f64 = 2710.0;
/// Default static modulus (the study's 0.05-0.15 % window), GPa.
pub const DEFAULT_SPECIMEN_MODULUS_GPA: f64 = 4.0;
/// Default static peak strength (saturated, -20 °C), MPa.
pub const DEFAULT_SPECIMEN_STRENGTH_MPA: f64 = 58.7;
/// Default static strain at peak, 1 (must exceed strength/modulus = 1.47 %).
pub const DEFAULT_SPECIMEN_STRAIN_AT_PEAK: f64 = 0.018;
/// Default rate coefficient k of RDIF = 1 + k·ε̇^n, s^n.
pub const DEFAULT_RATE_COEFFICIENT: f64 = 0.05;
/// Default rate exponent n.
pub const DEFAULT_RATE_EXPONENT: f64 = 0.5;
/// Default rate relaxation time τ, µs.
pub const DEFAULT_RATE_TIME_US: f64 = 2.0;
/// Default residual stiffness fraction of crushed rock.
pub const DEFAULT_RESIDUAL_STIFFNESS: f64 = 0.0;

/// Which specimen model runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum SpecimenModel {
    /// Linear elastic specimen solved exactly by characteristics: only its
    /// impedance ρ·C·A and transit time L/C matter. Bonded faces.
    Elastic,
    /// Uniform stress (force balance assumed), damage law, implicit solve.
    Lumped,
    /// 1D finite-volume specimen with the damage law: stress waves inside it.
    Wave,
    /// A bonded-particle (DEM) specimen supplied by the caller (in a pipeline,
    /// the `dem_specimen` input of `shpb.impact`): see [`super::impact_with`].
    Dem,
}

impl SpecimenModel {
    /// The name used in params and outputs.
    pub fn name(self) -> &'static str {
        match self {
            SpecimenModel::Elastic => "elastic",
            SpecimenModel::Lumped => "lumped",
            SpecimenModel::Wave => "wave",
            SpecimenModel::Dem => "dem",
        }
    }
}

/// The specimen: geometry, density and the damage law's static and rate
/// parameters (see [`super::law`]). The static values may come from a
/// `dem.ucs` artifact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SpecimenParams {
    /// Length along the bar axis, mm.
    #[schemars(range(min = 0.01, max = 1000.0))]
    pub length_mm: f64,
    /// Diameter, mm.
    #[schemars(range(min = 1.0, max = 500.0))]
    pub diameter_mm: f64,
    /// Density, kg/m³.
    #[schemars(range(min = 100.0, max = 25000.0))]
    pub density_kg_m3: f64,
    /// Static Young's modulus E, GPa.
    #[schemars(range(min = 0.001, max = 100000.0))]
    pub modulus_gpa: f64,
    /// Static peak strength σ_c, MPa.
    #[schemars(range(min = 0.01, max = 10000.0))]
    pub strength_mpa: f64,
    /// Static strain at peak ε_c, 1; with damage, between 1.01 and e^10
    /// times strength/modulus.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub strain_at_peak: f64,
    /// Damage on (`true`) or a linear elastic law (`false`).
    pub damage: bool,
    /// Rate coefficient k of RDIF = 1 + k·ε̇^n (ε̇ in 1/s), s^n.
    #[schemars(range(min = 0.0, max = 10.0))]
    pub rate_coefficient: f64,
    /// Rate exponent n.
    #[schemars(range(min = 0.001, max = 3.0))]
    pub rate_exponent: f64,
    /// Relaxation time τ of the rate seen by the law, µs.
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub rate_time_us: f64,
    /// Residual stiffness fraction r of fully crushed rock (damage ≤ 1 - r);
    /// 0 lets a crushed cell carry nothing.
    #[schemars(range(min = 0.0, max = 0.5))]
    pub residual_stiffness: f64,
}

impl Default for SpecimenParams {
    fn default() -> Self {
        SpecimenParams {
            length_mm: DEFAULT_SPECIMEN_LENGTH_MM,
            diameter_mm: DEFAULT_SPECIMEN_DIAMETER_MM,
            density_kg_m3: DEFAULT_SPECIMEN_DENSITY_KG_M3,
            modulus_gpa: DEFAULT_SPECIMEN_MODULUS_GPA,
            strength_mpa: DEFAULT_SPECIMEN_STRENGTH_MPA,
            strain_at_peak: DEFAULT_SPECIMEN_STRAIN_AT_PEAK,
            damage: true,
            rate_coefficient: DEFAULT_RATE_COEFFICIENT,
            rate_exponent: DEFAULT_RATE_EXPONENT,
            rate_time_us: DEFAULT_RATE_TIME_US,
            residual_stiffness: DEFAULT_RESIDUAL_STIFFNESS,
        }
    }
}

impl SpecimenParams {
    /// Length, m.
    pub fn length_m(&self) -> f64 {
        self.length_mm * 1e-3
    }
    /// Cross-section area π d²/4, m².
    pub fn area_m2(&self) -> f64 {
        let d = self.diameter_mm * 1e-3;
        std::f64::consts::PI * d * d / 4.0
    }
    /// 1D wave speed sqrt(E/ρ), m/s.
    pub fn wave_speed_m_s(&self) -> f64 {
        (self.modulus_gpa * 1e9 / self.density_kg_m3).sqrt()
    }
    /// Impedance ρ·C·A, kg/s.
    pub fn impedance_kg_s(&self) -> f64 {
        self.density_kg_m3 * self.wave_speed_m_s() * self.area_m2()
    }
}

impl Validate for SpecimenParams {
    /// With damage, the peak rule: ε_c between 1.01 and e^10 times σ_c/E
    /// (a Weibull shape of 0.1 to 100).
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if self.damage {
            let lin = self.strength_mpa / (self.modulus_gpa * 1e3);
            let (lo, hi) = (lin * 1.01, (lin * 10f64.exp()).min(1.0));
            if !(self.strain_at_peak >= lo && self.strain_at_peak <= hi) {
                return Err(ParamError::new(
                    key(at, "strain_at_peak"),
                    format!(
                        "must be in [{lo:.5}, {hi:.5}] (1.01 to e^10 times strength/modulus = {lin:.5}, \
                         Weibull shape 0.1..100), got {}",
                        self.strain_at_peak
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The knobs of no caller-supplied specimen model: the `dem` table of a
/// bar simulated with the built-in models alone (an empty table is
/// accepted, any key in it refused).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NoModel {}

impl Validate for NoModel {}

/// The `shpb.impact` params of the built-in specimen models.
pub type ImpactParams = ImpactParamsWith<NoModel>;

/// Parameters of the `shpb.impact` stage, with `M` the knobs of a
/// caller-supplied specimen model (`specimen_model = "dem"`: the DEM crate's
/// bar-coupling params, which the coupling crate supplies; this crate does
/// not know the DEM, so it holds them as they are).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ImpactParamsWith<M> {
    /// Gauge pressure of the gun reservoir, MPa, at most `gun.max_pressure_mpa`.
    /// Ignored when `striker_velocity_m_s` is set.
    #[schemars(range(min = 0.0, max = 100.0))]
    pub gas_pressure_mpa: f64,
    /// Striker impact velocity given directly, m/s; none: from the gun.
    #[schemars(range(min = 0.0, max = 200.0))]
    pub striker_velocity_m_s: Option<f64>,
    /// The gas gun.
    pub gun: GunParams,
    /// The striker (its gauge field is ignored).
    pub striker: RodParams,
    /// The incident bar and its gauge.
    pub incident_bar: RodParams,
    /// The transmission bar and its gauge.
    pub transmission_bar: RodParams,
    /// The specimen (by default the study's frozen saturated sandstone).
    pub specimen: SpecimenParams,
    /// Specimen model: `elastic`, `lumped`, `wave` or `dem` (a DEM
    /// specimen supplied by the caller: the `dem_specimen` input in a
    /// pipeline, `sim::impact_with` in Rust).
    pub specimen_model: SpecimenModel,
    /// Pulse shaper between striker and incident bar; none: no shaper.
    pub pulse_shaper: Option<ShaperParams>,
    /// Pochhammer-Chree dispersion between the specimen faces and the gauges.
    pub dispersion: bool,
    /// The recorder.
    pub recorder: RecorderParams,
    /// Numerical resolution.
    pub solver: SolverParams,
    /// Knobs of the `dem` specimen model (in a pipeline: the DEM crate's
    /// `damping`, `time_step_safety`, `max_substeps`, `relax_ratio`,
    /// `relax_steps`, `kernel`); none: their defaults. Not serialised when
    /// absent, so the params of other models keep their form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dem: Option<M>,
}

impl<M> Default for ImpactParamsWith<M> {
    fn default() -> Self {
        ImpactParamsWith {
            gas_pressure_mpa: DEFAULT_GAS_PRESSURE_MPA,
            striker_velocity_m_s: None,
            gun: GunParams::default(),
            striker: RodParams::default_striker(),
            incident_bar: RodParams::default(),
            transmission_bar: RodParams::default(),
            specimen: SpecimenParams::default(),
            specimen_model: SpecimenModel::Lumped,
            pulse_shaper: None,
            dispersion: false,
            recorder: RecorderParams::default(),
            solver: SolverParams::default(),
            dem: None,
        }
    }
}

impl<M> ImpactParamsWith<M> {
    /// Gas gauge pressure, Pa.
    pub fn gas_pressure_pa(&self) -> f64 {
        self.gas_pressure_mpa * 1e6
    }
    /// Recorder sampling interval, s.
    pub fn sample_interval_s(&self) -> f64 {
        1e-6 / self.recorder.sample_rate_mhz
    }
}

impl<M: Validate> Validate for ImpactParamsWith<M> {
    /// The gas pressure within the gun's rating (with no striker velocity
    /// given), each gauge on its bar, the peak rule of the specimen, and a
    /// shaper no wider than the incident bar.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if self.striker_velocity_m_s.is_none() {
            let max = self.gun.max_pressure_mpa;
            let p = self.gas_pressure_mpa;
            if !(0.0..=max).contains(&p) {
                return Err(ParamError::new(
                    key(at, "gas_pressure_mpa"),
                    format!(
                        "{p} MPa is outside the gun's range [0, {max}] MPa \
                         (gun.max_pressure_mpa); raise the rating only if the gun is rated for it"
                    ),
                ));
            }
        }
        self.incident_bar.gauge_on_bar(&key(at, "incident_bar"))?;
        self.transmission_bar
            .gauge_on_bar(&key(at, "transmission_bar"))?;
        self.specimen.rules(&key(at, "specimen"))?;
        if let Some(d) = &self.dem {
            d.rules(&key(at, "dem"))?;
        }
        if let Some(s) = &self.pulse_shaper {
            if s.diameter_mm > self.incident_bar.diameter_mm {
                return Err(ParamError::new(
                    key(at, "pulse_shaper.diameter_mm"),
                    format!(
                        "must not exceed the incident bar diameter {} mm, got {}",
                        self.incident_bar.diameter_mm, s.diameter_mm
                    ),
                ));
            }
        }
        Ok(())
    }
}
