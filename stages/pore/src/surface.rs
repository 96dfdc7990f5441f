//! The rock's mineral surface beyond the walls of its pore-size
//! distribution: a measured specific surface (BET or EGME), or a clay
//! fraction of a named clay mineral. That surface holds water in pores
//! too small for the distribution to resolve (between clay platelets): the
//! surface pool of `pore.freeze`, a layer of bound water of thickness
//! h_b on the extra surface, which thins with the film law below 0 °C.
//!
//! Specific surfaces of the clay minerals (total surface, EGME), m²/g:
//! kaolinite 10–20, illite 65–100, chlorite about 42, smectite 700–840
//! (Mitchell & Soga 2005, *Fundamentals of Soil Behavior*, 3rd ed., ch. 3;
//! Santamarina, Klein, Wang & Prencke 2002, Can. Geotech. J. 39, 233). The
//! middle of each range is the default.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::ParamError;
use frostrock_params::{key, Validate};

/// Default bound-water thickness on the extra surface, nm: about three
/// molecular layers of water (0.28 nm each), the clay-bound water of the
/// dual-water model (Clavier, Coates & Dumanoir 1984, SPE J. 24, 153).
pub const DEFAULT_BOUND_WATER_NM: f64 = 1.0;

/// A clay mineral, with its specific surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ClayMineral {
    /// Kaolinite, 15 m²/g (10–20).
    Kaolinite,
    /// Illite, 80 m²/g (65–100).
    Illite,
    /// Chlorite, 42 m²/g.
    Chlorite,
    /// Smectite (montmorillonite), 770 m²/g (700–840).
    Smectite,
}

impl ClayMineral {
    /// Specific surface, m²/g (see the module doc).
    pub fn specific_surface_m2_g(self) -> f64 {
        match self {
            ClayMineral::Kaolinite => 15.0,
            ClayMineral::Illite => 80.0,
            ClayMineral::Chlorite => 42.0,
            ClayMineral::Smectite => 770.0,
        }
    }
}

/// The surface parameters of `pore.freeze`. Give at most one source: a
/// measured `specific_surface_m2_g`, or `clay_fraction` with
/// `clay_mineral`; neither means the pore walls of the distribution only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SurfaceParams {
    /// Measured total specific surface (BET or EGME), m²/g of dry rock: the part beyond the pore
    /// walls of the distribution is the extra surface.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub specific_surface_m2_g: Option<f64>,
    /// Clay mass fraction of the dry rock, 1; needs `clay_mineral`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub clay_fraction: Option<f64>,
    /// The clay mineral of `clay_fraction`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clay_mineral: Option<ClayMineral>,
    /// Bound-water thickness on the extra surface at and above 0 °C, nm.
    #[schemars(range(min = 0.1, max = 10.0))]
    pub bound_water_nm: f64,
}

impl Default for SurfaceParams {
    fn default() -> Self {
        Self {
            specific_surface_m2_g: None,
            clay_fraction: None,
            clay_mineral: None,
            bound_water_nm: DEFAULT_BOUND_WATER_NM,
        }
    }
}

/// What the surface resolved to, for the artifact.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SurfaceState {
    /// Wall area of the pore-size distribution, m²/g of dry rock.
    pub pore_wall_surface_m2_g: f64,
    /// Surface beyond those walls, m²/g (0 with the pore walls only).
    pub extra_surface_m2_g: f64,
    /// Bound-water thickness h_b on the extra surface, m.
    pub bound_water_m: f64,
    /// Capacity of the surface pool ρ_d·S_x·h_b, share of the pore volume, 1.
    pub pool_pore_fraction: f64,
    /// Film thickness on every surface at this temperature, m.
    pub film_m: f64,
    /// Liquid in the surface pool, share of the pore volume, 1.
    pub pool_liquid_fraction: f64,
    /// Ice formed from the surface pool, share of the pore volume, 1.
    pub pool_ice_fraction: f64,
}

impl Validate for SurfaceParams {
    /// At most one source: a measured surface, or a clay fraction with its
    /// mineral.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if self.specific_surface_m2_g.is_some()
            && (self.clay_fraction.is_some() || self.clay_mineral.is_some())
        {
            return Err(ParamError::new(
                key(at, "specific_surface_m2_g"),
                "give either a measured specific surface or a clay fraction with its mineral, not both (a measured surface already includes the clay's)",
            ));
        }
        match (self.clay_fraction, self.clay_mineral) {
            (Some(_), None) => Err(ParamError::new(
                key(at, "clay_mineral"),
                "is needed with clay_fraction: one of kaolinite, illite, chlorite, smectite",
            )),
            (None, Some(_)) => Err(ParamError::new(
                key(at, "clay_fraction"),
                "is needed with clay_mineral (the clay mass fraction of the dry rock)",
            )),
            _ => Ok(()),
        }
    }
}

impl SurfaceParams {
    /// The extra surface, m²/g, beyond the walls of a distribution whose
    /// walls would be `walls_m2_g` (m²/g) if it held the whole pore volume;
    /// `pool_per_surface_g_m2` is k = ρ_d·h_b/n, so that the pool takes the
    /// share c = k·S_x of the pore volume and the distribution's walls
    /// shrink to W₀·(1 − c). A measured total S then gives
    /// S = S_x + W₀·(1 − k·S_x), i.e. S_x = (S − W₀)/(1 − k·W₀). A note says
    /// when a measured surface is at or below the walls (no extra surface).
    pub fn extra_surface_m2_g(
        &self,
        walls_m2_g: f64,
        pool_per_surface_g_m2: f64,
    ) -> (f64, Option<String>) {
        if let Some(s) = self.specific_surface_m2_g {
            let denominator = 1.0 - pool_per_surface_g_m2 * walls_m2_g;
            if s <= walls_m2_g || denominator <= 0.0 {
                return (0.0, Some(format!(
                    "the measured specific surface {s} m²/g is not above the {walls_m2_g:.3} m²/g of the pore-size distribution's walls: no extra surface (the distribution has at least the rock's wall area)"
                )));
            }
            return ((s - walls_m2_g) / denominator, None);
        }
        match (self.clay_fraction, self.clay_mineral) {
            (Some(c), Some(m)) => (c * m.specific_surface_m2_g(), None),
            _ => (0.0, None),
        }
    }

    /// A one-line description for the notes.
    pub fn describe(&self) -> String {
        if let Some(s) = self.specific_surface_m2_g {
            return format!("surface: measured specific surface {s} m²/g");
        }
        match (self.clay_fraction, self.clay_mineral) {
            (Some(c), Some(m)) => format!(
                "surface: {:.1} % {m:?} clay at {} m²/g (Mitchell & Soga 2005): {:.2} m²/g of rock beyond the pore walls",
                100.0 * c,
                m.specific_surface_m2_g(),
                c * m.specific_surface_m2_g()
            ),
            _ => "surface: the pore walls of the distribution only (no clay or measured surface given)".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sources_resolve_and_conflicts_name_their_key() {
        let p: SurfaceParams = serde_json::from_str("{}").unwrap();
        assert_eq!(p.extra_surface_m2_g(2.0, 0.0).0, 0.0);
        let p: SurfaceParams =
            serde_json::from_str(r#"{"clay_fraction": 0.1, "clay_mineral": "illite"}"#).unwrap();
        assert_eq!(p.extra_surface_m2_g(2.0, 0.01).0, 8.0);
        let p: SurfaceParams = serde_json::from_str(r#"{"specific_surface_m2_g": 5.0}"#).unwrap();
        assert_eq!(p.extra_surface_m2_g(2.0, 0.0).0, 3.0);
        // S = S_x + W₀·(1 − k·S_x).
        let (sx, _) = p.extra_surface_m2_g(2.0, 0.05);
        assert!((sx + 2.0 * (1.0 - 0.05 * sx) - 5.0).abs() < 1e-12);
        assert!(p.extra_surface_m2_g(6.0, 0.0).1.is_some());
        let both: SurfaceParams = serde_json::from_str(
            r#"{"specific_surface_m2_g": 5.0, "clay_fraction": 0.1, "clay_mineral": "illite"}"#,
        )
        .unwrap();
        assert_eq!(
            both.validate_at("surface").unwrap_err().field,
            "surface.specific_surface_m2_g"
        );
        let half: SurfaceParams = serde_json::from_str(r#"{"clay_fraction": 0.1}"#).unwrap();
        assert_eq!(
            half.validate_at("surface").unwrap_err().field,
            "surface.clay_mineral"
        );
        let bad: SurfaceParams =
            serde_json::from_str(r#"{"clay_fraction": 1.5, "clay_mineral": "kaolinite"}"#).unwrap();
        assert_eq!(
            bad.validate_at("surface").unwrap_err().field,
            "surface.clay_fraction"
        );
        assert!(serde_json::from_str::<SurfaceParams>(r#"{"clay": 0.1}"#).is_err());
    }
}
