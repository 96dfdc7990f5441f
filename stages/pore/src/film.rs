//! The liquid film that stays on mineral surfaces below 0 °C, and how it
//! thins with cooling.
//!
//! - `premelting` (default): the interfacial premelted film of Dash, Rempel
//!   & Wettlaufer (2006, Rev. Mod. Phys. 78, 695, §II.C): with non-retarded
//!   van der Waals forces its thickness is h = λ·ΔT^(−1/3), ΔT the
//!   undercooling below the bulk melting point of the pore solution. Here
//!   λ is given as the thickness at ΔT = 1 K, h₁. The film thins without
//!   limit in that law; a floor `min_nm` near one molecular layer of water
//!   (0.28 nm, the O–O distance; Dash et al. 2006 discuss the breakdown of
//!   the continuum law at a monolayer) and a ceiling `max_nm` (a film
//!   thicker than that is no film but pore water) bound it.
//!   Default h₁ = 1.54 nm: the film alone then holds the unfrozen water of
//!   the Anderson–Tice relation at S = 5 m²/g and −10 °C (0.71 nm;
//!   [`crate::anderson_tice`]); the test suite checks the other surfaces
//!   and temperatures against that relation (docs/pore.md, "Surface water").
//! - `fixed`: one thickness at every temperature (the non-freezing layer δ
//!   of the Gibbs–Thomson table): the model before films thinned, kept so
//!   that earlier results can be reproduced.
//! - `anderson_tice`: the thickness that makes the film on the specific
//!   surface S carry the Anderson–Tice unfrozen water, h = w_u(S, θ)/(ρ_w·S).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::anderson_tice::unfrozen_gravimetric;
use crate::constants::WATER_DENSITY_KG_M3;
use crate::error::ParamError;
use frostrock_params::{key, Validate};

/// Default premelted-film thickness at 1 K undercooling, nm (see the module doc).
pub const DEFAULT_THICKNESS_AT_1K_NM: f64 = 1.54;
/// Default floor of the film, nm: one molecular layer of water.
pub const DEFAULT_MIN_FILM_NM: f64 = 0.28;
/// Default ceiling of the film, nm.
pub const DEFAULT_MAX_FILM_NM: f64 = 5.0;

/// How the surface film thins with cooling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum FilmLaw {
    /// h = clamp(h₁·ΔT^(−1/3), min, max) (Dash, Rempel & Wettlaufer 2006).
    Premelting {
        /// Thickness at 1 K undercooling h₁, nm.
        #[serde(default = "default_h1")]
        #[schemars(range(min = 0.01, max = 100.0))]
        thickness_at_1k_nm: f64,
        /// Floor, nm.
        #[serde(default = "default_min")]
        #[schemars(range(min = 0.0, max = 10.0))]
        min_nm: f64,
        /// Ceiling, nm, at least the floor.
        #[serde(default = "default_max")]
        #[schemars(range(min = 0.0, max = 100.0))]
        max_nm: f64,
    },
    /// The Gibbs–Thomson non-freezing layer δ at every temperature.
    Fixed,
    /// h = w_u(S, θ)/(ρ_w·S) of Anderson & Tice (1972), capped at `max_nm`.
    AndersonTice {
        /// Ceiling, nm.
        #[serde(default = "default_max")]
        #[schemars(range(min = 0.01, max = 100.0))]
        max_nm: f64,
    },
}

fn default_h1() -> f64 {
    DEFAULT_THICKNESS_AT_1K_NM
}
fn default_min() -> f64 {
    DEFAULT_MIN_FILM_NM
}
fn default_max() -> f64 {
    DEFAULT_MAX_FILM_NM
}

impl Default for FilmLaw {
    fn default() -> Self {
        FilmLaw::Premelting {
            thickness_at_1k_nm: DEFAULT_THICKNESS_AT_1K_NM,
            min_nm: DEFAULT_MIN_FILM_NM,
            max_nm: DEFAULT_MAX_FILM_NM,
        }
    }
}

impl Validate for FilmLaw {
    /// The premelting ceiling at least its floor.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if let FilmLaw::Premelting { min_nm, max_nm, .. } = *self {
            if max_nm < min_nm {
                return Err(ParamError::new(
                    key(at, "max_nm"),
                    format!("must be at least min_nm = {min_nm}, got {max_nm}"),
                ));
            }
        }
        Ok(())
    }
}

impl FilmLaw {
    /// Film thickness at `undercooling_k` below the melting point of the
    /// pore solution, m. `fixed_m` is δ (used by `fixed`), `surface_m2_kg`
    /// the specific surface (used by `anderson_tice`). At no undercooling
    /// (ΔT ≤ 0) the film is at its ceiling (δ for `fixed`).
    pub fn thickness_m(&self, undercooling_k: f64, fixed_m: f64, surface_m2_kg: f64) -> f64 {
        match *self {
            FilmLaw::Fixed => fixed_m,
            FilmLaw::Premelting {
                thickness_at_1k_nm,
                min_nm,
                max_nm,
            } => {
                if undercooling_k <= 0.0 {
                    return max_nm * 1e-9;
                }
                (thickness_at_1k_nm * undercooling_k.powf(-1.0 / 3.0)).clamp(min_nm, max_nm) * 1e-9
            }
            FilmLaw::AndersonTice { max_nm } => {
                let cap = max_nm * 1e-9;
                if undercooling_k <= 0.0 || surface_m2_kg <= 0.0 {
                    return cap;
                }
                let w = unfrozen_gravimetric(surface_m2_kg * 1e-3, undercooling_k);
                (w / (WATER_DENSITY_KG_M3 * surface_m2_kg)).min(cap)
            }
        }
    }

    /// The largest thickness the law gives (its value at 0 K undercooling), m.
    pub fn ceiling_m(&self, fixed_m: f64) -> f64 {
        match *self {
            FilmLaw::Fixed => fixed_m,
            FilmLaw::Premelting { max_nm, .. } | FilmLaw::AndersonTice { max_nm } => max_nm * 1e-9,
        }
    }

    /// A one-line description for the artifact's notes.
    pub fn describe(&self) -> String {
        match *self {
            FilmLaw::Premelting {
                thickness_at_1k_nm,
                min_nm,
                max_nm,
            } => format!(
                "surface film: premelting h = {thickness_at_1k_nm} nm·(ΔT/1 K)^(-1/3), between {min_nm} and {max_nm} nm (Dash, Rempel & Wettlaufer 2006)"
            ),
            FilmLaw::Fixed => {
                "surface film: the fixed non-freezing layer δ at every temperature".into()
            }
            FilmLaw::AndersonTice { max_nm } => format!(
                "surface film: the Anderson-Tice (1972) unfrozen water spread on the specific surface, at most {max_nm} nm"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn premelting_thins_as_the_cube_root_and_is_bounded() {
        let f = FilmLaw::default();
        let h1 = f.thickness_m(1.0, 0.0, 0.0);
        let h8 = f.thickness_m(8.0, 0.0, 0.0);
        assert!((h1 - 1.54e-9).abs() < 1e-21);
        assert!((h8 - 0.77e-9).abs() < 1e-20, "h(8 K) = h(1 K)/2");
        let near = |a: f64, b: f64| (a - b).abs() < 1e-22;
        assert!(near(f.thickness_m(1e9, 0.0, 0.0), 0.28e-9), "the floor");
        assert!(near(f.thickness_m(1e-9, 0.0, 0.0), 5e-9), "the ceiling");
        assert!(near(f.thickness_m(0.0, 0.0, 0.0), 5e-9));
        assert_eq!(FilmLaw::Fixed.thickness_m(10.0, 0.6e-9, 0.0), 0.6e-9);
    }

    #[test]
    fn ranges_name_their_key() {
        let bad = FilmLaw::Premelting {
            thickness_at_1k_nm: 1.0,
            min_nm: 2.0,
            max_nm: 1.0,
        };
        assert_eq!(bad.validate_at("film").unwrap_err().field, "film.max_nm");
    }
}
