//! Gibbs-Thomson depression of the ice–water transition in a pore, with a
//! non-freezing liquid layer on the wall, on the freezing and the melting
//! branch.
//!
//! ΔT = K/(r − δ) (r pore radius, δ non-freezing layer): the ice core of a
//! pore of radius r has radius r − δ. The two branches differ in the shape
//! of the ice–liquid interface that controls the transition in a
//! cylindrical pore (Brun et al. 1977, Thermochim. Acta 21, 59; Petrov &
//! Furó 2006, Phys. Rev. E 73, 011608):
//! - freezing: ice enters a pore through its opening behind a hemispherical
//!   meniscus (curvature 2/r) – the pore-blocking/meniscus branch –, so
//!   K_f ≈ 2 K_m; Brun et al. fit K_f = 64.67 K·nm (δ_f = 0.57 nm);
//! - melting: the ice core melts from the wall film through a cylindrical
//!   interface (curvature 1/r); Brun et al. fit K_m = 32.33 K·nm
//!   (δ_m = 0.68 nm).
//!
//! One δ stands for both (0.6 nm by default, between Brun's two fits and
//! equal to the t = 0.6 nm of Jähnert et al. 2008, PCCP 10, 6039) because
//! the same layer is the liquid film that the freezing model keeps on the
//! walls of frozen pores.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// K of the freezing branch, K·nm (Brun et al. 1977, water, cylinders).
pub const DEFAULT_K_FREEZING_K_NM: f64 = 64.67;
/// K of the melting branch, K·nm (Brun et al. 1977, water, cylinders).
pub const DEFAULT_K_MELTING_K_NM: f64 = 32.33;
/// Non-freezing layer δ, nm (Jähnert et al. 2008; Brun et al. 0.57–0.68).
pub const DEFAULT_NONFREEZING_LAYER_NM: f64 = 0.6;

/// Which way the temperature went to reach the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FreezePath {
    /// Cooled from above 0 °C: the freezing branch (K_f).
    Freezing,
    /// Warmed from fully frozen: the melting branch (K_m).
    Thawing,
}

/// Default path: freezing (the study cooled its specimens).
pub const DEFAULT_FREEZE_PATH: FreezePath = FreezePath::Freezing;

/// Gibbs-Thomson constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GibbsThomsonParams {
    /// K of the freezing branch, K·nm.
    #[schemars(range(min = 1.0, max = 500.0))]
    pub k_freezing_k_nm: f64,
    /// K of the melting branch, K·nm.
    #[schemars(range(min = 1.0, max = 500.0))]
    pub k_melting_k_nm: f64,
    /// Non-freezing layer δ (also the liquid film left on the walls of a frozen pore), nm.
    #[schemars(range(min = 0.0, max = 10.0))]
    pub nonfreezing_layer_nm: f64,
}

impl Default for GibbsThomsonParams {
    fn default() -> Self {
        Self {
            k_freezing_k_nm: DEFAULT_K_FREEZING_K_NM,
            k_melting_k_nm: DEFAULT_K_MELTING_K_NM,
            nonfreezing_layer_nm: DEFAULT_NONFREEZING_LAYER_NM,
        }
    }
}

impl GibbsThomsonParams {
    /// δ in m.
    pub fn nonfreezing_layer_m(&self) -> f64 {
        self.nonfreezing_layer_nm * 1e-9
    }

    /// K of `path`'s branch, K·m.
    pub fn k_k_m(&self, path: FreezePath) -> f64 {
        1e-9 * match path {
            FreezePath::Freezing => self.k_freezing_k_nm,
            FreezePath::Thawing => self.k_melting_k_nm,
        }
    }

    /// Transition temperature of a pore of radius `radius_m` on `path`, °C:
    /// T = −K/(r − δ). None when r ≤ δ: the pore is all non-freezing layer
    /// and holds no ice at any temperature.
    pub fn transition_temperature_c(&self, path: FreezePath, radius_m: f64) -> Option<f64> {
        let core = radius_m - self.nonfreezing_layer_m();
        (core > 0.0).then(|| -self.k_k_m(path) / core)
    }

    /// Whether a water-filled pore of radius `radius_m` holds an ice core at
    /// `temperature_c` on `path`: strictly below its transition temperature
    /// (so nothing is frozen at exactly 0 °C, or exactly at T(r)).
    pub fn is_frozen(&self, path: FreezePath, radius_m: f64, temperature_c: f64) -> bool {
        self.transition_temperature_c(path, radius_m)
            .is_some_and(|t| temperature_c < t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_nm_pore() {
        let gt = GibbsThomsonParams::default();
        let tf = gt
            .transition_temperature_c(FreezePath::Freezing, 10e-9)
            .unwrap();
        assert!((tf + 64.67 / 9.4).abs() < 1e-12);
        let tm = gt
            .transition_temperature_c(FreezePath::Thawing, 10e-9)
            .unwrap();
        assert!(tm > tf, "hysteresis: melting above freezing");
        assert!(gt
            .transition_temperature_c(FreezePath::Freezing, 0.5e-9)
            .is_none());
        assert!(!gt.is_frozen(FreezePath::Freezing, 1.0, 0.0));
    }
}
