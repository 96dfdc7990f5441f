//! `pore.freeze`: how the pore water of a rock splits into ice and liquid
//! at a temperature, on the freezing or the thawing branch.
//!
//! Model (see docs/pore.md):
//! 1. The pore space is a set of pore classes (radius r, volume share v),
//!    plus, when the rock has surface beyond the classes' walls (clay, or a
//!    measured specific surface above the walls' area), a surface pool:
//!    bound water of thickness h_b on that extra surface S_x, share
//!    ρ_d·S_x·h_b/n of the pore volume ([`crate::surface`]).
//! 2. Water occupies the smallest pores first (capillary equilibrium: at a
//!    given suction the pores below a cut-off radius are full, the larger
//!    ones drained; Kelvin–Laplace): the surface pool, then the classes.
//!    Drained pores hold no water (adsorbed films in drained pores are
//!    neglected).
//! 3. Below the melting point of the pore solution every surface carries a
//!    liquid film of thickness h(ΔT) that thins with cooling
//!    ([`crate::film`]); a water-filled pore holds an ice core when the
//!    undercooling exceeds K/(r − h) ([`GibbsThomsonParams`]); its film
//!    stays liquid (volume share by [`PoreShape::film_volume_fraction`]).
//!    The surface pool keeps min(1, h/h_b) of its water liquid; the rest
//!    joins the ice. Pores with r ≤ h never freeze.
//! 4. Salt in the pore water lowers the melting point by ΔT_s(b), and the
//!    molality b = b₀·W/L grows as the liquid L shrinks: the partition is
//!    solved for that fixed point ([`crate::salinity`]).
//! 5. Ice occupies ρ_w/ρ_i ≈ 1.091 times the volume of the water it came
//!    from; the 9 % growth and the ice pressure are reported
//!    ([`crate::pressure`]); the partition itself is in liquid-equivalent
//!    volume (mass conservation).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::constants::{freezing_volume_growth, WATER_DENSITY_KG_M3};
use crate::error::{ParamError, PoreError};
use crate::film::FilmLaw;
use crate::gibbs_thomson::{FreezePath, GibbsThomsonParams, DEFAULT_FREEZE_PATH};
use crate::pressure::{ice_pressure, ConfinementParams, IcePressure};
use crate::psd::{
    default_pore_sizes, from_log_normal, from_t2_spectrum, PoreShape, PoreSizeDistribution,
    PoreSizes, DEFAULT_PORE_SHAPE,
};
use crate::salinity::{depression_k, molality_of};
use crate::spectrum::T2Spectrum;
use crate::surface::{SurfaceParams, SurfaceState};
use crate::water::{RockParams, WaterState, DEFAULT_WATER_STATE};
use frostrock_params::{key, Validate};

/// Default temperature, °C (the study's coldest state).
pub const DEFAULT_TEMPERATURE_C: f64 = -20.0;

/// Upper radius bounds of the reported pore-size classes, m; the last class
/// is open above.
pub const CLASS_UPPER_RADIUS_M: [f64; 4] = [10e-9, 100e-9, 1e-6, 10e-6];

/// Parameters of `pore.freeze`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FreezeParams {
    /// Rock porosity and density.
    pub rock: RockParams,
    /// Pore sizes: a log-normal mixture, or `from_t2` a T2 spectrum input.
    pub pore_sizes: PoreSizes,
    /// Pore shape (S/V and film geometry).
    pub pore_shape: PoreShape,
    /// Water state.
    pub water: WaterState,
    /// Temperature, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub temperature_c: f64,
    /// Freezing (cooled from above 0 °C) or thawing (warmed from fully frozen).
    pub path: FreezePath,
    /// Gibbs-Thomson constants and the non-freezing layer δ (the film of
    /// the `fixed` film law).
    pub gibbs_thomson: GibbsThomsonParams,
    /// How the liquid film on the surfaces thins with cooling.
    pub film: FilmLaw,
    /// The rock's surface beyond the pore walls (clay or a measured specific
    /// surface); none given: the pore walls only.
    pub surface: SurfaceParams,
    /// NaCl dissolved in the pore water, g per kg of water.
    #[schemars(range(min = 0.0, max = 300.0))]
    pub salinity_g_per_kg: f64,
    /// Stiffness and strength of the confinement the ice presses against.
    pub confinement: ConfinementParams,
}

impl Default for FreezeParams {
    fn default() -> Self {
        Self {
            rock: RockParams::default(),
            pore_sizes: default_pore_sizes(),
            pore_shape: DEFAULT_PORE_SHAPE,
            water: DEFAULT_WATER_STATE,
            temperature_c: DEFAULT_TEMPERATURE_C,
            path: DEFAULT_FREEZE_PATH,
            gibbs_thomson: GibbsThomsonParams::default(),
            film: FilmLaw::default(),
            surface: SurfaceParams::default(),
            salinity_g_per_kg: 0.0,
            confinement: ConfinementParams::default(),
        }
    }
}

impl Validate for FreezeParams {
    /// The water state against the pores, the pore sizes', film's and
    /// surface's rules.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        self.pore_sizes.rules(&key(at, "pore_sizes"))?;
        self.water.degree_of_saturation(&self.rock)?;
        self.film.rules(&key(at, "film"))?;
        self.surface.rules(&key(at, "surface"))
    }
}

impl FreezeParams {
    /// Temperature in K.
    pub fn temperature_k(&self) -> f64 {
        crate::constants::celsius_to_kelvin(self.temperature_c)
    }
}

/// Per-class state, as shares of each class's own pore volume, for
/// plotting against `psd.radius_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PoreBins {
    /// Water-filled share of the class, 1.
    pub water_fraction: Vec<f64>,
    /// Frozen (liquid-equivalent) share, 1.
    pub ice_fraction: Vec<f64>,
    /// Liquid in unfrozen, water-filled pores, 1.
    pub pore_liquid_fraction: Vec<f64>,
    /// Liquid wall film in frozen pores, 1.
    pub film_liquid_fraction: Vec<f64>,
    /// Transition temperature of the class on this path, °C; None when the
    /// class never freezes (r ≤ δ).
    pub transition_temperature_c: Vec<Option<f64>>,
}

/// Shares of the total pore volume in one radius class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PoreClassState {
    /// Lower radius bound, m.
    pub radius_min_m: f64,
    /// Upper radius bound, m; None for the open last class.
    pub radius_max_m: Option<f64>,
    /// Pore volume in the class, share of all pore volume, 1.
    pub pore_volume_fraction: f64,
    /// Water in the class, share of all pore volume, 1.
    pub water_fraction: f64,
    /// Ice (liquid-equivalent) in the class, share of all pore volume, 1.
    pub ice_fraction: f64,
    /// Liquid in the class (pores and films), share of all pore volume, 1.
    pub liquid_fraction: f64,
}

/// What the DEM stage needs from the pore scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct DemCoupling {
    /// Ice fraction of the pore water (by mass), 1.
    pub ice_fraction_of_pore_water: f64,
    /// Volume growth of the pore water, g·f_i (g = ρ_w/ρ_i − 1), 1.
    pub pore_water_volumetric_expansion: f64,
    /// Linear growth of a water particle with that volume growth,
    /// (1 + g·f_i)^(1/3) − 1, 1.
    pub water_particle_linear_expansion: f64,
    /// Bulk volumetric strain if the excess over the pore space is not
    /// accommodated elastically, n·ε_ex, 1.
    pub unaccommodated_bulk_volumetric_strain: f64,
}

/// The `pore.freeze` artifact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FreezeState {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Branch used.
    pub path: FreezePath,
    /// Porosity n, 1.
    pub porosity: f64,
    /// Dry bulk density, kg/m³.
    pub dry_bulk_density_kg_m3: f64,
    /// Degree of saturation S (all water, liquid-equivalent), 1.
    pub degree_of_saturation: f64,
    /// Total water content, volumetric, m³/m³.
    pub water_content_volumetric: f64,
    /// Total water content, gravimetric, kg/kg.
    pub water_content_gravimetric: f64,
    /// Ice fraction of the pore water (by mass), 1.
    pub ice_fraction_of_pore_water: f64,
    /// Ice saturation S_i = V_ice/V_pore with the ice's own volume, 1 (may
    /// exceed the water saturation by the 9 % growth).
    pub ice_saturation: f64,
    /// Unfrozen water content, volumetric, m³/m³.
    pub unfrozen_water_volumetric: f64,
    /// Unfrozen water content, gravimetric, kg/kg.
    pub unfrozen_water_gravimetric: f64,
    /// Effective liquid porosity: liquid volume over rock volume (what the
    /// NMR sees), m³/m³ (equals `unfrozen_water_volumetric`).
    pub effective_liquid_porosity: f64,
    /// Pore space not taken by ice, n·(1 − S_i) clamped at 0, m³/m³.
    pub ice_free_porosity: f64,
    /// Volume growth of the ice formed over the water it came from, per rock
    /// volume: g·θ_ice, m³/m³.
    pub ice_volume_growth: f64,
    /// Ice pressure on the walls.
    pub pressure: IcePressure,
    /// The DEM stage's inputs.
    pub dem: DemCoupling,
    /// Partition by radius class (<10 nm, 10–100 nm, 0.1–1 µm, 1–10 µm, >10 µm).
    pub classes: Vec<PoreClassState>,
    /// Pore-size distribution used.
    pub psd: PoreSizeDistribution,
    /// Per-bin state on `psd`.
    pub bins: PoreBins,
    /// Film thickness on the surfaces at this temperature, m (δ with the
    /// `fixed` law; the film law's ceiling above the melting point).
    pub film_thickness_m: f64,
    /// The surface pool and the surface the film lies on.
    #[serde(default)]
    pub surface: SurfaceState,
    /// Dissolved salt and the depression of the melting point.
    #[serde(default)]
    pub salinity: SalinityState,
    /// Assumptions and warnings.
    pub notes: Vec<String>,
}

/// Dissolved salt of a [`FreezeState`].
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SalinityState {
    /// NaCl molality of the pore water before freezing, mol/kg.
    pub initial_molality_mol_kg: f64,
    /// NaCl molality of the liquid that stays, mol/kg (freeze-out raises it).
    pub liquid_molality_mol_kg: f64,
    /// Depression of the melting point of that liquid, K.
    pub melting_point_depression_k: f64,
}

/// The pore space a temperature acts on: classes (radius, share of the
/// pore volume), the surface pool and the laws.
struct Space<'a> {
    psd: &'a PoreSizeDistribution,
    /// Water in the pool, share of the pore volume.
    pool_water: f64,
    /// Water-filled share of each class.
    water: Vec<f64>,
    gt: &'a GibbsThomsonParams,
    film: &'a FilmLaw,
    path: FreezePath,
    /// Bound-water thickness of the pool, m.
    bound_m: f64,
    /// Total specific surface, m²/kg (for the Anderson–Tice film law).
    surface_m2_kg: f64,
}

/// One partition at a temperature and melting-point depression.
struct Split {
    bins: PoreBins,
    ice: f64,
    liquid: f64,
    pool_liquid: f64,
    film_m: f64,
}

impl Space<'_> {
    /// Whether the legacy closed form applies (fixed film, no salt), which
    /// keeps the earlier model's numbers to the bit.
    fn legacy(&self, depression_k: f64) -> bool {
        matches!(self.film, FilmLaw::Fixed) && depression_k == 0.0
    }

    /// Film thickness at undercooling `u` below the solution's melting point, m.
    fn film_m(&self, u: f64) -> f64 {
        self.film
            .thickness_m(u, self.gt.nonfreezing_layer_m(), self.surface_m2_kg)
    }

    /// Whether a filled pore of radius `r` holds ice at undercooling `u`
    /// with film `h`: u > K/(r − h) with r > h.
    fn frozen_with(&self, r: f64, u: f64, h: f64) -> bool {
        let core = r - h;
        u > 0.0 && core > 0.0 && u > self.gt.k_k_m(self.path) / core
    }

    /// [`Self::frozen_with`] with the film of the law at `u`.
    fn frozen_at(&self, r: f64, u: f64) -> bool {
        self.frozen_with(r, u, self.film_m(u))
    }

    /// Transition temperature of a pore of radius `r`, °C, for melting-point
    /// depression `d` (K); None when the pore never freezes (r ≤ h at any
    /// undercooling down to absolute zero).
    fn transition_c(&self, r: f64, d: f64) -> Option<f64> {
        if self.legacy(d) {
            return self.gt.transition_temperature_c(self.path, r);
        }
        // Up to absolute zero: a pore that holds no ice there never does.
        let hi = crate::constants::MELTING_POINT_K;
        if !self.frozen_at(r, hi) {
            return None;
        }
        // u − K/(r − h(u)) grows with u (h falls), so bisect the crossing.
        let (mut lo, mut up) = (0.0, hi);
        for _ in 0..200 {
            let mid = 0.5 * (lo + up);
            if self.frozen_at(r, mid) {
                up = mid;
            } else {
                lo = mid;
            }
        }
        Some(-d - up)
    }

    /// The partition at `t` °C with melting-point depression `d` (K).
    fn split(&self, t: f64, d: f64, record_transitions: bool) -> Split {
        let nb = self.psd.radius_m.len();
        let mut bins = PoreBins {
            water_fraction: Vec::with_capacity(nb),
            ice_fraction: Vec::with_capacity(nb),
            pore_liquid_fraction: Vec::with_capacity(nb),
            film_liquid_fraction: Vec::with_capacity(nb),
            transition_temperature_c: Vec::with_capacity(nb),
        };
        let legacy = self.legacy(d);
        let u = -t - d;
        let film_m = if legacy {
            self.gt.nonfreezing_layer_m()
        } else {
            self.film_m(u)
        };
        let (mut ice, mut liquid) = (0.0, 0.0);
        for ((&r, &v), &w) in self
            .psd
            .radius_m
            .iter()
            .zip(&self.psd.volume_fraction)
            .zip(&self.water)
        {
            let frozen = if legacy {
                self.gt.is_frozen(self.path, r, t)
            } else {
                self.frozen_with(r, u, film_m)
            };
            let (ice_b, film_b, pore_b) = if frozen {
                let film = self.psd.shape.film_volume_fraction(r, film_m);
                (w * (1.0 - film), w * film, 0.0)
            } else {
                (0.0, 0.0, w)
            };
            ice += ice_b * v;
            liquid += (film_b + pore_b) * v;
            bins.water_fraction.push(w);
            bins.ice_fraction.push(ice_b);
            bins.film_liquid_fraction.push(film_b);
            bins.pore_liquid_fraction.push(pore_b);
            bins.transition_temperature_c.push(if record_transitions {
                self.transition_c(r, d)
            } else {
                None
            });
        }
        // The surface pool keeps the film's share of its bound layer.
        let pool_liquid = if u > 0.0 && self.pool_water > 0.0 {
            self.pool_water * (film_m / self.bound_m).min(1.0)
        } else {
            self.pool_water
        };
        ice += self.pool_water - pool_liquid;
        liquid += pool_liquid;
        Split {
            bins,
            ice,
            liquid,
            pool_liquid,
            film_m,
        }
    }
}

/// The partition between `wet` (more liquid) and `dry` whose liquid is
/// `liquid` (clamped between theirs): every share linear between the two.
fn blend(wet: Split, dry: Split, liquid: f64) -> Split {
    let span = wet.liquid - dry.liquid;
    let x = if span > 0.0 {
        ((wet.liquid - liquid) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mix = |a: &[f64], b: &[f64]| -> Vec<f64> {
        a.iter().zip(b).map(|(p, q)| p + x * (q - p)).collect()
    };
    let (wb, db) = (&wet.bins, &dry.bins);
    Split {
        bins: PoreBins {
            water_fraction: wb.water_fraction.clone(),
            ice_fraction: mix(&wb.ice_fraction, &db.ice_fraction),
            pore_liquid_fraction: mix(&wb.pore_liquid_fraction, &db.pore_liquid_fraction),
            film_liquid_fraction: mix(&wb.film_liquid_fraction, &db.film_liquid_fraction),
            transition_temperature_c: db.transition_temperature_c.clone(),
        },
        ice: wet.ice + x * (dry.ice - wet.ice),
        liquid: wet.liquid + x * (dry.liquid - wet.liquid),
        pool_liquid: wet.pool_liquid + x * (dry.pool_liquid - wet.pool_liquid),
        film_m: dry.film_m,
    }
}

/// Wall area of a distribution, m² per kg of dry rock: Σ v·(a/r)·n/ρ_d.
fn wall_surface_m2_kg(psd: &PoreSizeDistribution, porosity: f64, dry_density: f64) -> f64 {
    let a = psd.shape.surface_to_volume_factor();
    let per_pore_volume: f64 = psd
        .radius_m
        .iter()
        .zip(&psd.volume_fraction)
        .map(|(r, v)| v * a / r)
        .sum();
    per_pore_volume * porosity / dry_density
}

/// Runs `pore.freeze`. `t2_spectrum` is needed when `pore_sizes` is
/// `from_t2`, and ignored (with a note) otherwise.
pub fn freeze(
    params: &FreezeParams,
    t2_spectrum: Option<&T2Spectrum>,
) -> Result<FreezeState, PoreError> {
    params.validate()?;
    let mut notes = vec![
        "water occupies the smallest pores first (capillary equilibrium); drained pores hold no water"
            .to_string(),
    ];
    let mut psd = match (&params.pore_sizes, t2_spectrum) {
        (
            PoreSizes::LogNormal {
                components,
                radius_bins,
            },
            t2,
        ) => {
            if t2.is_some() {
                notes.push(
                    "a T2 spectrum input was given but pore_sizes is log_normal: spectrum ignored"
                        .into(),
                );
            }
            if params.pore_sizes == default_pore_sizes() {
                notes.push("pore sizes: the default distribution (a trimodal log-normal, medians 0.04, 0.6 and 4 µm, chosen for the brief's sandstone, not measured); give the rock's own with pore_sizes = { kind = \"from_t2\", ... } and a pore.invert input".into());
            }
            from_log_normal(components, *radius_bins, params.pore_shape)
        }
        (
            PoreSizes::FromT2 {
                relaxivity_um_s,
                t2_bulk_s,
            },
            Some(s),
        ) => {
            let (psd, note) = from_t2_spectrum(s, *relaxivity_um_s, *t2_bulk_s, params.pore_shape)?;
            notes.push(format!("pore sizes: from the T2 spectrum input with relaxivity {relaxivity_um_s} µm/s (r = a·ρ2/(1/T2 − 1/T2,bulk)); water relaxing faster than the echo time (clay-bound water) is not in it: give the clay or the specific surface as `surface` to count that water"));
            notes.extend(note);
            psd
        }
        (PoreSizes::FromT2 { .. }, None) => {
            return Err(PoreError::input(
                "t2_spectrum",
                "pore_sizes.kind = \"from_t2\" needs a T2 spectrum input (a pore.invert output)",
            ))
        }
    };
    let s = params.water.degree_of_saturation(&params.rock)?;
    let gt = &params.gibbs_thomson;
    let t = params.temperature_c;
    let n = params.rock.porosity;
    let rho_d = params.rock.dry_bulk_density_kg_m3;
    // The surface: the classes' walls, and the extra surface's pool, which
    // takes its share of the pore volume from the classes.
    let walls_full = wall_surface_m2_kg(&psd, n, rho_d);
    let bound_m = params.surface.bound_water_nm * 1e-9;
    let k_pool = rho_d * bound_m / n; // kg/m²: pool share per m²/kg of extra surface
    let (extra_m2_g, extra_note) = params
        .surface
        .extra_surface_m2_g(1e-3 * walls_full, 1e3 * k_pool);
    notes.extend(extra_note);
    let pool = k_pool * extra_m2_g * 1e3;
    if pool >= 1.0 {
        return Err(ParamError::new(
            "surface",
            format!(
                "the bound water on {extra_m2_g:.3} m²/g of extra surface (ρ_d·S·h_b = {:.4} m³/m³) fills more than the pore space (porosity {n}): lower the clay fraction or bound_water_nm, or check the porosity",
                pool * n
            ),
        )
        .into());
    }
    let walls = walls_full * (1.0 - pool);
    if pool > 0.0 {
        for v in &mut psd.volume_fraction {
            *v *= 1.0 - pool;
        }
        notes.push(format!(
            "{}; its bound water ({} nm) takes {:.1} % of the pore volume (the surface pool: pores between clay platelets, below the resolved sizes); the classes share the rest",
            params.surface.describe(),
            params.surface.bound_water_nm,
            100.0 * pool
        ));
    } else {
        notes.push(params.surface.describe());
    }
    notes.push(params.film.describe());
    // Fill the smallest pores first up to S: the pool, then the classes.
    let pool_water = s.min(pool);
    let mut left = (s - pool_water).max(0.0);
    let mut water = Vec::with_capacity(psd.radius_m.len());
    for &v in &psd.volume_fraction {
        let w = if v > 0.0 {
            (left / v).clamp(0.0, 1.0)
        } else {
            0.0
        };
        left = (left - w * v).max(0.0);
        water.push(w);
    }
    let space = Space {
        psd: &psd,
        pool_water,
        water,
        gt,
        film: &params.film,
        path: params.path,
        bound_m,
        surface_m2_kg: walls + extra_m2_g * 1e3,
    };
    // Salt: solve L = L(ΔT_s(b₀·W/L)) by bisection on L (the right side
    // falls as L grows, so the crossing is unique). The classes freeze in
    // steps, so at the crossing the class at its transition freezes in
    // part: the two partitions either side of it are blended so that the
    // liquid is the crossing's L, and the salt balance b·L = b₀·W holds.
    let b0 = molality_of(params.salinity_g_per_kg);
    let (split, depression, liquid_b) = if b0 > 0.0 && s > 0.0 && t < 0.0 {
        let at_liquid = |l: f64| space.split(t, depression_k(b0 * s / l), false);
        if at_liquid(s).liquid >= s {
            (space.split(t, depression_k(b0), true), depression_k(b0), b0)
        } else {
            let (mut lo, mut hi) = (0.0f64, s);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= 0.0 || at_liquid(mid).liquid > mid {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let l_star = hi;
            let wet = space.split(t, depression_k(b0 * s / lo.max(1e-300)), true);
            let dry = space.split(t, depression_k(b0 * s / hi), true);
            let blended = blend(wet, dry, l_star);
            let b = b0 * s / blended.liquid.max(1e-300);
            (blended, depression_k(b), b)
        }
    } else {
        (space.split(t, depression_k(b0), true), depression_k(b0), b0)
    };
    let Split {
        bins,
        ice,
        liquid,
        pool_liquid,
        film_m,
    } = split;
    let never: f64 = psd
        .volume_fraction
        .iter()
        .zip(&bins.transition_temperature_c)
        .filter(|(_, tt)| tt.is_none())
        .map(|(v, _)| v)
        .sum();
    if never > 0.0 {
        notes.push(format!(
            "{:.3} % of the pore volume lies in pores too small for an ice core (r at or below the film) at any temperature: never ice",
            100.0 * never,
        ));
    }
    if b0 > 0.0 {
        notes.push(format!(
            "salinity {} g/kg NaCl ({b0:.3} mol/kg): the melting point of the pore water is lowered by {:.2} K before freezing; the salt stays in the liquid, whose molality is {liquid_b:.3} mol/kg here, lowering it by {depression:.2} K (dilute-solution law, within ~10 % to 1 mol/kg)",
            params.salinity_g_per_kg,
            depression_k(b0)
        ));
    }
    if t >= 0.0 {
        notes.push("at or above 0 °C no ice forms (freezing requires T strictly below the pore's transition temperature)".into());
    }
    let g = freezing_volume_growth();
    let f_ice = if s > 0.0 {
        (ice / s).clamp(0.0, 1.0)
    } else {
        0.0
    };
    if s == 0.0 {
        notes.push(
            "dry rock: no pore water, hence no ice, no unfrozen water and no NMR signal".into(),
        );
    }
    let theta = s * n;
    let to_grav = WATER_DENSITY_KG_M3 / rho_d;
    let ice_sat = ice * (1.0 + g);
    let pressure = ice_pressure(&params.confinement, -t - depression, s, f_ice);
    if pressure.exceeds_strength {
        notes.push(format!(
            "ice pressure demand {:.2} MPa exceeds the wall strength {} MPa: pore walls crack; sustained pressure capped",
            1e-6 * pressure.crystallisation_pa.max(pressure.closed_system_pa),
            params.confinement.strength_mpa
        ));
    }
    let excess = pressure.excess_pore_strain;
    let dem = DemCoupling {
        ice_fraction_of_pore_water: f_ice,
        pore_water_volumetric_expansion: g * f_ice,
        water_particle_linear_expansion: (1.0 + g * f_ice).cbrt() - 1.0,
        unaccommodated_bulk_volumetric_strain: n * excess,
    };
    let classes = partition(&psd, &bins);
    let surface = SurfaceState {
        pore_wall_surface_m2_g: 1e-3 * walls,
        extra_surface_m2_g: extra_m2_g,
        bound_water_m: bound_m,
        pool_pore_fraction: pool,
        film_m,
        pool_liquid_fraction: pool_liquid,
        pool_ice_fraction: pool_water - pool_liquid,
    };
    Ok(FreezeState {
        temperature_c: t,
        path: params.path,
        porosity: n,
        dry_bulk_density_kg_m3: rho_d,
        degree_of_saturation: s,
        water_content_volumetric: theta,
        water_content_gravimetric: theta * to_grav,
        ice_fraction_of_pore_water: f_ice,
        ice_saturation: ice_sat,
        unfrozen_water_volumetric: liquid * n,
        unfrozen_water_gravimetric: liquid * n * to_grav,
        effective_liquid_porosity: liquid * n,
        ice_free_porosity: (n * (1.0 - ice_sat)).max(0.0),
        ice_volume_growth: g * ice * n,
        pressure,
        dem,
        classes,
        film_thickness_m: film_m,
        surface,
        salinity: SalinityState {
            initial_molality_mol_kg: b0,
            liquid_molality_mol_kg: liquid_b,
            melting_point_depression_k: depression,
        },
        psd,
        bins,
        notes,
    })
}

/// Sums the bins into the radius classes of [`CLASS_UPPER_RADIUS_M`].
fn partition(psd: &PoreSizeDistribution, bins: &PoreBins) -> Vec<PoreClassState> {
    let mut out: Vec<PoreClassState> = (0..=CLASS_UPPER_RADIUS_M.len())
        .map(|k| PoreClassState {
            radius_min_m: if k == 0 {
                0.0
            } else {
                CLASS_UPPER_RADIUS_M[k - 1]
            },
            radius_max_m: CLASS_UPPER_RADIUS_M.get(k).copied(),
            pore_volume_fraction: 0.0,
            water_fraction: 0.0,
            ice_fraction: 0.0,
            liquid_fraction: 0.0,
        })
        .collect();
    for (i, (&r, &v)) in psd.radius_m.iter().zip(&psd.volume_fraction).enumerate() {
        let k = CLASS_UPPER_RADIUS_M
            .iter()
            .position(|&u| r < u)
            .unwrap_or(CLASS_UPPER_RADIUS_M.len());
        let c = &mut out[k];
        c.pore_volume_fraction += v;
        c.water_fraction += v * bins.water_fraction[i];
        c.ice_fraction += v * bins.ice_fraction[i];
        c.liquid_fraction += v * (bins.pore_liquid_fraction[i] + bins.film_liquid_fraction[i]);
    }
    out
}
