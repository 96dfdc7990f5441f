//! The rock and its water state: porosity and density, and the three ways
//! a lab states how much water a rock holds (degree of saturation,
//! gravimetric or volumetric content), converted to one degree of
//! saturation with an error naming the largest possible value.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::constants::WATER_DENSITY_KG_M3;
use crate::error::ParamError;

/// Porosity of the brief's sandstone (helium, Table 1), 1.
pub const DEFAULT_POROSITY: f64 = 0.0859;
/// Density of the brief's sandstone (Table 1), taken as the dry bulk
/// density, kg/m³.
pub const DEFAULT_DRY_BULK_DENSITY_KG_M3: f64 = 2710.0;

/// The rock matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RockParams {
    /// Connected porosity n, 1.
    #[schemars(range(min = 0.001, max = 0.6))]
    pub porosity: f64,
    /// Dry bulk density ρ_d (mass of solids over total volume), kg/m³.
    #[schemars(range(min = 500.0, max = 5000.0))]
    pub dry_bulk_density_kg_m3: f64,
}

impl Default for RockParams {
    fn default() -> Self {
        Self {
            porosity: DEFAULT_POROSITY,
            dry_bulk_density_kg_m3: DEFAULT_DRY_BULK_DENSITY_KG_M3,
        }
    }
}

impl RockParams {
    /// Grain (solid) density ρ_s = ρ_d/(1 − n), kg/m³.
    pub fn grain_density_kg_m3(&self) -> f64 {
        self.dry_bulk_density_kg_m3 / (1.0 - self.porosity)
    }
    /// Largest gravimetric water content, w_max = n·ρ_w/ρ_d, kg/kg.
    pub fn max_gravimetric_content(&self) -> f64 {
        self.porosity * WATER_DENSITY_KG_M3 / self.dry_bulk_density_kg_m3
    }
}

/// How much water the rock holds. In TOML either a word (`"dry"`,
/// `"saturated"`) or a one-key table such as
/// `{ gravimetric_content = 0.02 }`. All values are fractions, not percent.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WaterState {
    /// No pore water (S = 0).
    Dry,
    /// Fully saturated pores (S = 1), e.g. the study's vacuum saturation.
    Saturated,
    /// Degree of saturation S = V_w/V_pore, 1.
    DegreeOfSaturation(#[schemars(range(min = 0.0, max = 1.0))] f64),
    /// Gravimetric water content w = m_w/m_solids, kg/kg, at most n·ρ_w/ρ_d.
    GravimetricContent(#[schemars(range(min = 0.0))] f64),
    /// Volumetric water content θ = V_w/V_total, m³/m³, at most n.
    VolumetricContent(#[schemars(range(min = 0.0))] f64),
}

/// Default water state: saturated (the study's SS specimens).
pub const DEFAULT_WATER_STATE: WaterState = WaterState::Saturated;

impl WaterState {
    /// Degree of saturation implied for `rock` (the state's own range is
    /// its schema's); a value the pores cannot hold is an error naming the
    /// largest possible value.
    /// θ = S·n, w = θ·ρ_w/ρ_d.
    pub fn degree_of_saturation(&self, rock: &RockParams) -> Result<f64, ParamError> {
        let n = rock.porosity;
        match *self {
            WaterState::Dry => Ok(0.0),
            WaterState::Saturated => Ok(1.0),
            WaterState::DegreeOfSaturation(s) => Ok(s),
            WaterState::VolumetricContent(theta) => {
                if !theta.is_finite() || theta > n * (1.0 + 1e-12) {
                    return Err(ParamError::new(
                        "water.volumetric_content",
                        format!(
                            "{theta} m³/m³ is more than the pores can hold: the largest possible \
                             volumetric water content is the porosity, {n} ({:.2} %)",
                            100.0 * n
                        ),
                    ));
                }
                Ok((theta / n).min(1.0))
            }
            WaterState::GravimetricContent(w) => {
                let w_max = rock.max_gravimetric_content();
                if !w.is_finite() || w > w_max * (1.0 + 1e-12) {
                    return Err(ParamError::new(
                        "water.gravimetric_content",
                        format!(
                            "{w} kg/kg is more than the pores can hold: with porosity {n} and dry \
                             density {} kg/m³ the largest possible gravimetric water content is \
                             {w_max:.5} kg/kg ({:.2} %); give a fraction, not percent, or state \
                             the water as degree_of_saturation or volumetric_content",
                            rock.dry_bulk_density_kg_m3,
                            100.0 * w_max
                        ),
                    ));
                }
                Ok((w / w_max).min(1.0))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brief_max_gravimetric_is_about_3_2_percent() {
        let rock = RockParams::default();
        assert!((rock.max_gravimetric_content() - 0.0317).abs() < 0.0001);
        let err = WaterState::GravimetricContent(0.05)
            .degree_of_saturation(&rock)
            .unwrap_err();
        assert_eq!(err.field, "water.gravimetric_content");
        assert!(err.message.contains("3.17 %"), "{}", err.message);
        let s = WaterState::GravimetricContent(0.0317 / 2.0)
            .degree_of_saturation(&rock)
            .unwrap();
        assert!((s - 0.5).abs() < 0.01);
    }

    #[test]
    fn volumetric_and_words() {
        let rock = RockParams::default();
        assert!(WaterState::VolumetricContent(0.09)
            .degree_of_saturation(&rock)
            .is_err());
        let s = WaterState::VolumetricContent(0.0859)
            .degree_of_saturation(&rock)
            .unwrap();
        assert!((s - 1.0).abs() < 1e-12);
        assert_eq!(WaterState::Dry.degree_of_saturation(&rock).unwrap(), 0.0);
        let w: WaterState = serde_json::from_str("\"saturated\"").unwrap();
        assert_eq!(w, WaterState::Saturated);
        let w: WaterState = serde_json::from_str("{\"gravimetric_content\":0.01}").unwrap();
        assert_eq!(w, WaterState::GravimetricContent(0.01));
    }
}
