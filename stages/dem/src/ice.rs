//! How frozen pore water acts on the mechanics of the bonded-particle
//! model (docs/freezing-mechanics.md).
//!
//! Two readings ([`IceMechanics`]):
//! - `physical` (default): liquid pore water carries compression only (the
//!   water pairs are linear, frictionless, unbonded); it weakens the
//!   rock-rock bonds by a factor that the 20 °C calibration of the dry and
//!   the saturated state fixes, and that weakening goes as the liquid turns
//!   to ice ([`WaterWeakening`]); ice forms bonds on the water pairs whose
//!   area follows the ice fraction, with the strength of ice on water-water
//!   pairs and the rock–ice adhesion on rock-water pairs, both rising as
//!   the temperature falls and vanishing at 0 °C ([`IceParams`]); bond
//!   strengths rise with the strain rate of an impact ([`RateLaw`]).
//! - `study`: the study's PFC3D reading: every water pair bonded at packing
//!   (60 MPa bonds of the brief), freezing only stiffens the water contacts
//!   towards ice; no weakening, no ice bonds, no rate law.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The reading of frozen pore water in the mechanics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IceMechanics {
    /// Liquid carries compression only, weakens the rock bonds; ice bonds,
    /// rate-dependent strengths (see the module doc).
    #[default]
    Physical,
    /// The study's model: water pairs bonded, ice only stiffens contacts.
    Study,
}

impl IceMechanics {
    /// The mode's name as the pipeline file writes it.
    pub fn name(self) -> &'static str {
        match self {
            IceMechanics::Physical => "physical",
            IceMechanics::Study => "study",
        }
    }
}

/// Reference temperature of the ice strength laws, °C.
pub const ICE_REFERENCE_C: f64 = -10.0;
/// Default uniaxial compressive strength of ice at −10 °C, quasi-static,
/// MPa: Petrovic 2003 (J. Mater. Sci. 38, 1) gives 5–25 MPa over −10 to
/// −20 °C; Jones 1997 (J. Phys. Chem. B 101, 6099) 8.9·ε̇^0.15 MPa at
/// −11 °C, whose brittle branch meets 8 MPa at 0.5 /s.
pub const DEFAULT_ICE_STRENGTH_MPA: f64 = 8.0;
/// Default exponent p of σ_ice(T) = σ_ice(−10 °C)·(θ/10 K)^p: +41 % from
/// −10 to −20 °C, inside Petrovic's range at both; continuous to zero at
/// 0 °C.
pub const DEFAULT_ICE_TEMPERATURE_EXPONENT: f64 = 0.5;
/// Default rock–ice adhesion (bond tensile strength and cohesion) at
/// −10 °C, MPa: of the order of the rock–ice interface shear resistance of
/// Mamot et al. 2018 (The Cryosphere 12, 3333: hundreds of kPa at −10 °C,
/// falling by 64–78 % to −0.5 °C).
pub const DEFAULT_ADHESION_MPA: f64 = 0.6;
/// Default ice-bond radius multiplier λ̄_ice (the bond area follows
/// λ̄_ice²·f): thinner than a grain contact, so that the frozen specimen
/// keeps the lab's E (about 4.0 GPa in every state) within 10 %
/// (docs/freezing-mechanics.md).
pub const DEFAULT_ICE_BOND_RADIUS_MULTIPLIER: f64 = 0.5;
/// Default exponent m of the ice rate law (ε̇/ε̇_b)^m (Jones 1997: 0.15).
pub const DEFAULT_ICE_RATE_EXPONENT: f64 = 0.15;
/// Default strain rate where the brittle-range law of ice rises above its
/// quasi-static strength, 1/s (Jones's 8.9·ε̇^0.15 MPa meets 8 MPa there).
pub const DEFAULT_ICE_BRITTLE_RATE_PER_S: f64 = 0.5;

/// The ice of the `physical` reading: strengths (macro-equivalent values
/// that calibration scales like the rock's), their temperature and rate
/// laws, and the bond geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct IceParams {
    /// Uniaxial compressive strength of ice at −10 °C, quasi-static, MPa: the tensile strength and
    /// cohesion of water-water ice bonds there.
    #[schemars(range(min = 0.01, max = 1000.0))]
    pub strength_mpa: f64,
    /// Exponent p of the temperature law (θ/10 K)^p, θ = −T.
    #[schemars(range(min = 0.0, max = 3.0))]
    pub temperature_exponent: f64,
    /// Rock–ice adhesion at −10 °C, MPa: the tensile strength and cohesion of rock-water ice bonds,
    /// linear in θ (zero at 0 °C), at most the ice's own strength.
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub adhesion_mpa: f64,
    /// Ice-bond radius multiplier λ̄_ice; the bond radius is λ̄_ice·√f·min(R1, R2), so its area
    /// follows the ice fraction f.
    #[schemars(range(min = 0.01, max = 2.0))]
    pub bond_radius_multiplier: f64,
    /// Friction angle of ice bonds, degrees: τ̄_c = c̄ − σ̄·tan φ̄; by default
    /// the rock bonds' of the brief, so that the bond set maps to macro
    /// strength as the rock's does.
    #[schemars(range(min = 0.0, max = 89.0))]
    pub bond_friction_angle_deg: f64,
    /// Exponent m of the rate law of ice and adhesion, (ε̇/ε̇_b)^m.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub rate_exponent: f64,
    /// ε̇_b of that law, 1/s.
    #[schemars(range(min = 1e-9, max = 1e6))]
    pub brittle_rate_per_s: f64,
}

impl Default for IceParams {
    fn default() -> Self {
        IceParams {
            strength_mpa: DEFAULT_ICE_STRENGTH_MPA,
            temperature_exponent: DEFAULT_ICE_TEMPERATURE_EXPONENT,
            adhesion_mpa: DEFAULT_ADHESION_MPA,
            bond_radius_multiplier: DEFAULT_ICE_BOND_RADIUS_MULTIPLIER,
            bond_friction_angle_deg: 45.0,
            rate_exponent: DEFAULT_ICE_RATE_EXPONENT,
            brittle_rate_per_s: DEFAULT_ICE_BRITTLE_RATE_PER_S,
        }
    }
}

impl IceParams {
    /// Strength of ice at `temperature_c`, quasi-static, Pa:
    /// σ(−10 °C)·(θ/10 K)^p, θ = max(0, −T); 0 at and above 0 °C.
    pub fn ice_strength_pa(&self, temperature_c: f64) -> f64 {
        let theta = (-temperature_c).max(0.0);
        if theta == 0.0 {
            return 0.0;
        }
        self.strength_mpa * 1e6 * (theta / -ICE_REFERENCE_C).powf(self.temperature_exponent)
    }

    /// Rock–ice adhesion at `temperature_c`, quasi-static, Pa: linear in θ
    /// through zero at 0 °C, at most the ice's own strength.
    pub fn adhesion_pa(&self, temperature_c: f64) -> f64 {
        let theta = (-temperature_c).max(0.0);
        (self.adhesion_mpa * 1e6 * theta / -ICE_REFERENCE_C)
            .min(self.ice_strength_pa(temperature_c))
    }

    /// Rate factor of ice and adhesion strength at strain rate `rate_per_s`:
    /// max(1, (ε̇/ε̇_b)^m).
    pub fn rate_factor(&self, rate_per_s: f64) -> f64 {
        if rate_per_s.is_nan() || rate_per_s <= self.brittle_rate_per_s {
            return 1.0;
        }
        (rate_per_s / self.brittle_rate_per_s).powf(self.rate_exponent)
    }
}

/// How the liquid saturation S_l weakens the rock-rock bonds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum WeakeningLaw {
    /// χ(S_l) = S_l.
    Linear,
    /// χ(S_l) = (1 − e^(−b·S_l))/(1 − e^(−b)): most of the loss at low
    /// saturation, the form of Hawkins & McConnell 1992 (Q. J. Eng. Geol.
    /// 25, 115: σ = a·e^(−b·w) + c).
    Exponential {
        /// b, 1.
        #[schemars(range(min = 0.01, max = 100.0))]
        rate: f64,
    },
}

/// Water weakening of the rock-rock bonds: their strengths are multiplied
/// by 1 − (1 − w)·χ(S_l), S_l the liquid saturation (pore water that is
/// neither ice nor absent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct WaterWeakening {
    /// w: the strength multiplier at full liquid saturation (1 = no
    /// weakening). `dem.calibrate` with `vary =
    /// "water_weakening"` fits it to the saturated state at 20 °C.
    #[schemars(range(min = 0.01, max = 1.0))]
    pub factor: f64,
    /// χ(S_l).
    pub law: WeakeningLaw,
}

impl Default for WaterWeakening {
    fn default() -> Self {
        WaterWeakening {
            factor: 1.0,
            law: WeakeningLaw::Linear,
        }
    }
}

impl WaterWeakening {
    /// The rock-bond strength multiplier at liquid saturation `s_l` ∈ [0, 1].
    pub fn multiplier(&self, s_l: f64) -> f64 {
        let s = s_l.clamp(0.0, 1.0);
        let chi = match self.law {
            WeakeningLaw::Linear => s,
            WeakeningLaw::Exponential { rate } => (1.0 - (-rate * s).exp()) / (1.0 - (-rate).exp()),
        };
        1.0 - (1.0 - self.factor) * chi
    }
}

/// Default reference (quasi-static) strain rate of the rock's rate law,
/// 1/s: the brief's static loading, 0.05 mm/min on a 50 mm specimen.
pub const DEFAULT_RATE_REFERENCE_PER_S: f64 = 0.05e-3 / 60.0 / 0.05;
/// Default stress-corrosion index n of the rock: the strength of a rock
/// whose cracks grow by stress corrosion scales as ε̇^(1/(n+1)) (the
/// "dynamic fatigue" law: Charles 1958, J. Appl. Phys. 29, 1657; Atkinson &
/// Meredith 1987, *Fracture Mechanics of Rock*, ch. 4). Atkinson (1984, J.
/// Geophys. Res. 89, 4077) compiles indices of tens for rocks in water; the
/// granite of Kendrick et al. 2023 (Adv. Geosci. 62, 11: +35 % from 1e-5 to
/// 1e-2 /s) implies 22, and dry rock is nearly rate-insensitive (Rutter &
/// Mainprice 1978, Pure Appl. Geophys. 116, 634). 50 puts the factor at
/// 1.37 at 150 /s (docs/freezing-mechanics.md, "Rate").
pub const DEFAULT_STRESS_CORROSION_INDEX: f64 = 50.0;

/// Rate dependence of bond strength.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RateLaw {
    /// Whether strengths depend on the strain rate (the `study` reading
    /// has none).
    pub enabled: bool,
    /// Stress-corrosion index n of the rock bonds: strength × (ε̇/ε̇₀)^(1/(n+1)) above ε̇₀.
    #[schemars(range(min = 1.0, max = 1e6))]
    pub stress_corrosion_index: f64,
    /// ε̇₀, 1/s: the rate the static calibration stands for.
    #[schemars(range(min = 1e-12, max = 1e3))]
    pub reference_strain_rate_per_s: f64,
}

impl Default for RateLaw {
    fn default() -> Self {
        RateLaw {
            enabled: true,
            stress_corrosion_index: DEFAULT_STRESS_CORROSION_INDEX,
            reference_strain_rate_per_s: DEFAULT_RATE_REFERENCE_PER_S,
        }
    }
}

impl RateLaw {
    /// Rate factor of rock-bond strength at `rate_per_s`:
    /// (ε̇/ε̇₀)^(1/(n+1)) above ε̇₀, 1 below (and when disabled).
    pub fn rock_factor(&self, rate_per_s: f64) -> f64 {
        if !self.enabled || rate_per_s.is_nan() || rate_per_s <= self.reference_strain_rate_per_s {
            return 1.0;
        }
        (rate_per_s / self.reference_strain_rate_per_s)
            .powf(1.0 / (self.stress_corrosion_index + 1.0))
    }
}

/// Which mechanisms of the `physical` reading act (all by default; the
/// switches let a study say what each adds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Mechanisms {
    /// The water weakening eases as the liquid turns to ice (off: it stays
    /// at the specimen's unfrozen saturation).
    pub weakening_undone: bool,
    /// Ice bonds form on the water pairs as the pore water freezes.
    pub ice_bonds: bool,
    /// The water that freezes grows by its 9 % where the pores cannot take
    /// it, up to the sustained ice pressure (`dem.freeze`'s `physical`
    /// growth law).
    pub frost_growth: bool,
    /// Bond strengths follow the strain rate (the `rate` law, when enabled).
    pub rate_dependence: bool,
}

impl Default for Mechanisms {
    fn default() -> Self {
        Mechanisms {
            weakening_undone: true,
            ice_bonds: true,
            frost_growth: true,
            rate_dependence: true,
        }
    }
}

/// The state a specimen's bonds feel: temperature, ice fraction of the
/// pore water, the specimen's degree of saturation and the strain rate the
/// strengths take.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BondState {
    /// Ice fraction of the pore water f ∈ [0, 1].
    pub ice_fraction: f64,
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Degree of saturation of the specimen's pores S ∈ [0, 1].
    pub saturation: f64,
    /// Strain rate of the rate laws, 1/s (0 = quasi-static).
    pub strain_rate_per_s: f64,
}

impl BondState {
    /// Quasi-static at `ice_fraction`, 20 °C, saturated (the state before
    /// any freezing, and the solver's default).
    pub fn unfrozen(ice_fraction: f64) -> Self {
        BondState {
            ice_fraction,
            temperature_c: 20.0,
            saturation: 1.0,
            strain_rate_per_s: 0.0,
        }
    }

    /// Liquid saturation S·(1 − f).
    #[inline]
    pub fn liquid_saturation(&self) -> f64 {
        self.saturation.clamp(0.0, 1.0) * (1.0 - self.ice_fraction.clamp(0.0, 1.0))
    }
}

impl From<f64> for BondState {
    /// An ice fraction alone: [`BondState::unfrozen`].
    fn from(ice_fraction: f64) -> Self {
        BondState::unfrozen(ice_fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ice_laws_are_continuous_to_zero_at_0c_and_rise_with_cold() {
        let p = IceParams::default();
        assert_eq!(p.ice_strength_pa(0.0), 0.0);
        assert_eq!(p.ice_strength_pa(5.0), 0.0);
        assert_eq!(p.adhesion_pa(0.0), 0.0);
        assert!(p.ice_strength_pa(-1e-6) < 1e4 && p.adhesion_pa(-1e-6) < 1.0);
        assert!((p.ice_strength_pa(-10.0) - 8e6).abs() < 1e-6);
        assert!((p.ice_strength_pa(-20.0) / 8e6 - 2f64.sqrt()).abs() < 1e-12);
        assert!((p.adhesion_pa(-20.0) - 1.2e6).abs() < 1e-6);
        let mut prev = (0.0, 0.0);
        for k in 1..=400 {
            let t = -0.1 * k as f64;
            let now = (p.ice_strength_pa(t), p.adhesion_pa(t));
            assert!(now.0 > prev.0 && now.1 >= prev.1 && now.1 <= now.0, "{t}");
            prev = now;
        }
        assert_eq!(p.rate_factor(0.1), 1.0);
        assert!((p.rate_factor(100.0) - 200f64.powf(0.15)).abs() < 1e-12);
        // Jones 1997: 8.9·ε̇^0.15 MPa at 100 /s = 17.8 MPa; the law gives
        // 8 MPa·(100/0.5)^0.15.
        assert!((8.0 * p.rate_factor(100.0) / (8.9 * 100f64.powf(0.15)) - 1.0).abs() < 0.01);
    }

    #[test]
    fn weakening_and_rate_laws() {
        let w = WaterWeakening {
            factor: 0.75,
            law: WeakeningLaw::Linear,
        };
        assert_eq!(w.multiplier(0.0), 1.0);
        assert_eq!(w.multiplier(1.0), 0.75);
        assert!((w.multiplier(0.2) - 0.95).abs() < 1e-15);
        let e = WaterWeakening {
            factor: 0.75,
            law: WeakeningLaw::Exponential { rate: 5.0 },
        };
        assert!((e.multiplier(1.0) - 0.75).abs() < 1e-15 && e.multiplier(0.0) == 1.0);
        assert!(
            e.multiplier(0.2) < w.multiplier(0.2),
            "most of the loss early"
        );
        let r = RateLaw::default();
        assert_eq!(r.rock_factor(0.0), 1.0);
        assert_eq!(r.rock_factor(r.reference_strain_rate_per_s), 1.0);
        // Three decades above the reference: 1000^(1/51).
        assert!(
            (r.rock_factor(1e3 * r.reference_strain_rate_per_s) - 1000f64.powf(1.0 / 51.0)).abs()
                < 1e-12
        );
        // Kendrick et al.'s +35 % over three decades is n = 22.
        let granite = RateLaw {
            stress_corrosion_index: 22.0,
            ..r
        };
        assert!((granite.rock_factor(1e3 * r.reference_strain_rate_per_s) - 1.35).abs() < 0.01);
        let off = RateLaw {
            enabled: false,
            ..r
        };
        assert_eq!(off.rock_factor(1e3), 1.0);
        assert!((DEFAULT_RATE_REFERENCE_PER_S - 1.0 / 60_000.0).abs() < 1e-15);
    }
}
