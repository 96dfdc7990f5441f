//! Pressure of pore ice on its walls: the thermodynamic crystallisation
//! pressure (Clapeyron) and the closed-system pressure of the 9 % volume
//! growth, and how much of each a confinement of given stiffness and
//! strength sustains.
//!
//! - Crystallisation pressure: ice in a pore in equilibrium with liquid at
//!   atmospheric pressure (the unfrozen films and small pores) can press on
//!   the wall with p_c = ΔS_f·ΔT/V_i = ρ_i·L·(T0 − T)/T0 ≈ 1.12 MPa per K of
//!   undercooling (Everett 1961, Trans. Faraday Soc. 57, 1541; Scherer
//!   1999, Cem. Concr. Res. 29, 1347). It needs no excess volume: the ice
//!   grows by drawing liquid through the films.
//! - Closed-system (hydraulic) pressure: water freezing in a pore space
//!   without room expands by g = ρ_w/ρ_i − 1 ≈ 9.1 %. The excess over the
//!   pore volume, ε_ex = max(0, S·(1 + g·f_i) − 1) (S degree of
//!   saturation, f_i ice fraction of the pore water), is taken up by
//!   dilating the pore (stiffness K_c = dp/dε_pore) and compressing the
//!   pore filling (K_fill): p_h = ε_ex/(1/K_c + 1/K_fill), with
//!   1/K_fill = f_i/K_ice + (1 − f_i)/K_water (Reuss). It is an upper bound:
//!   water expelled to drained regions lowers it.
//! - A confinement of tensile strength σ_t sustains at most σ_t: above it the
//!   pore wall cracks. The default pore stiffness is that of a spherical
//!   cavity in an elastic solid, K_c = 4G/3 (Lamé; Jaeger, Cook &
//!   Zimmerman, *Fundamentals of Rock Mechanics* 4th ed., §8.2), with
//!   E = 4.0 GPa and ν = 0.20 of the brief: G = 1.67 GPa, K_c = 2.22 GPa.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::constants::{clapeyron_slope_pa_per_k, freezing_volume_growth, ICE_BULK_MODULUS_PA};

/// Bulk modulus of liquid water, Pa (2.2 GPa near 0 °C; CRC Handbook).
pub const WATER_BULK_MODULUS_PA: f64 = 2.2e9;
/// Default pore stiffness K_c = 4G/3 of the brief's sandstone, GPa.
pub const DEFAULT_CONFINEMENT_STIFFNESS_GPA: f64 = 2.22;
/// Default tensile strength of the pore walls, MPa: about UCS/10 of the
/// brief's saturated sandstone (40 MPa), the usual tensile/compressive
/// ratio of sandstones.
pub const DEFAULT_CONFINEMENT_STRENGTH_MPA: f64 = 4.0;

/// The confinement that pore ice presses against.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ConfinementParams {
    /// Pore stiffness K_c = dp/dε_pore, GPa.
    #[schemars(range(min = 0.01, max = 100.0))]
    pub stiffness_gpa: f64,
    /// Tensile strength of the pore walls, MPa.
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub strength_mpa: f64,
}

impl Default for ConfinementParams {
    fn default() -> Self {
        Self {
            stiffness_gpa: DEFAULT_CONFINEMENT_STIFFNESS_GPA,
            strength_mpa: DEFAULT_CONFINEMENT_STRENGTH_MPA,
        }
    }
}

/// Ice pressure on the pore walls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct IcePressure {
    /// Clapeyron crystallisation pressure ρ_i·L·(T0 − T)/T0, Pa (0 without ice).
    pub crystallisation_pa: f64,
    /// Clapeyron slope used, Pa/K.
    pub clapeyron_slope_pa_per_k: f64,
    /// Closed-system pressure of the unaccommodated 9 % growth, Pa (0 when the
    /// air-filled pore space takes it).
    pub closed_system_pa: f64,
    /// Excess of the expanded pore filling over the pore volume, ε_ex, 1.
    pub excess_pore_strain: f64,
    /// Largest of the two that the confinement sustains: min(max(p_c, p_h), σ_t), Pa.
    pub sustained_pa: f64,
    /// Share of the larger demand that the confinement sustains, 1 (1 when
    /// there is no demand).
    pub sustained_fraction: f64,
    /// Pore-wall strain the sustained pressure causes, p/K_c, 1.
    pub pore_wall_strain: f64,
    /// Whether the demand exceeds the wall strength (cracking expected).
    pub exceeds_strength: bool,
}

/// Computes the ice pressure for undercooling `undercooling_k` (T0 − T, K),
/// degree of saturation `s` and ice fraction of the pore water `f_ice`.
pub fn ice_pressure(c: &ConfinementParams, undercooling_k: f64, s: f64, f_ice: f64) -> IcePressure {
    let slope = clapeyron_slope_pa_per_k();
    let p_c = if f_ice > 0.0 {
        slope * undercooling_k.max(0.0)
    } else {
        0.0
    };
    let g = freezing_volume_growth();
    let excess = (s * (1.0 + g * f_ice) - 1.0).max(0.0);
    let k_c = c.stiffness_gpa * 1e9;
    let fill_compliance = f_ice / ICE_BULK_MODULUS_PA + (1.0 - f_ice) / WATER_BULK_MODULUS_PA;
    let p_h = excess / (1.0 / k_c + fill_compliance);
    let demand = p_c.max(p_h);
    let strength = c.strength_mpa * 1e6;
    let sustained = demand.min(strength);
    IcePressure {
        crystallisation_pa: p_c,
        clapeyron_slope_pa_per_k: slope,
        closed_system_pa: p_h,
        excess_pore_strain: excess,
        sustained_pa: sustained,
        sustained_fraction: if demand > 0.0 {
            sustained / demand
        } else {
            1.0
        },
        pore_wall_strain: sustained / k_c,
        exceeds_strength: demand > strength,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clapeyron_and_strength_cap() {
        let c = ConfinementParams::default();
        let p = ice_pressure(&c, 10.0, 0.5, 0.9);
        assert!((p.crystallisation_pa - 11.2e6).abs() < 0.2e6);
        assert_eq!(p.closed_system_pa, 0.0, "half-saturated: room for the 9 %");
        assert_eq!(p.sustained_pa, 4.0e6);
        assert!(p.exceeds_strength);
        // Saturated, fully frozen: ε_ex = g; p_h = g/(1/K_c + 1/K_ice).
        let p = ice_pressure(&c, 1.0, 1.0, 1.0);
        let g = freezing_volume_growth();
        let want = g / (1.0 / 2.22e9 + 1.0 / ICE_BULK_MODULUS_PA);
        assert!((p.closed_system_pa - want).abs() < 1.0);
        let none = ice_pressure(&c, 0.0, 1.0, 0.0);
        assert_eq!(none.sustained_pa, 0.0);
        assert_eq!(none.sustained_fraction, 1.0);
    }
}
