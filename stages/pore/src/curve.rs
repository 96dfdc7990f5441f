//! `pore.curve`: the fan-in summary of a temperature sweep – the unfrozen
//! water curve, the T2 spectral area and classes per temperature – set
//! beside the study's Table 2, with the physical reason for the difference.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::anderson_tice::unfrozen_gravimetric;
use crate::constants::{celsius_to_kelvin, WATER_DENSITY_KG_M3};
use crate::error::PoreError;
use crate::freeze::FreezeState;
use crate::spectrum::{PeakClasses, T2Spectrum};
use frostrock_params::Validate;

/// One row of a study's NMR table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyRow {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Area fractions of the three T2 classes (<10 ms, 10–100 ms, >100 ms), 1.
    pub class_fractions: [f64; 3],
    /// Mean spectral area, the study's units.
    pub spectral_area: f64,
}

/// The study's Table 2 (brief, pore section).
pub fn study_table_2() -> Vec<StudyRow> {
    vec![
        StudyRow {
            temperature_c: 20.0,
            class_fractions: [0.925, 0.071, 0.002],
            spectral_area: 14_683.0,
        },
        StudyRow {
            temperature_c: -10.0,
            class_fractions: [0.914, 0.081, 0.003],
            spectral_area: 17_944.0,
        },
        StudyRow {
            temperature_c: -20.0,
            class_fractions: [0.897, 0.097, 0.003],
            spectral_area: 23_956.0,
        },
    ]
}

/// Reference temperature of the area change, °C (the study's 20 °C).
pub const DEFAULT_CURVE_REFERENCE_C: f64 = 20.0;

/// Parameters of `pore.curve`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CurveParams {
    /// Rows to compare with (by default the study's Table 2).
    pub study: Vec<StudyRow>,
    /// Temperature whose area is the reference of the change, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub reference_temperature_c: f64,
}

impl Default for CurveParams {
    fn default() -> Self {
        Self {
            study: study_table_2(),
            reference_temperature_c: DEFAULT_CURVE_REFERENCE_C,
        }
    }
}

impl Validate for CurveParams {}

/// Predicted against reported at one temperature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StudyComparison {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Study's area change against the reference row, 1.
    pub study_area_change: f64,
    /// Predicted area change of the inverted spectra (what the modelled
    /// instrument sees), 1; None without spectra or with zero reference area.
    pub predicted_area_change: Option<f64>,
    /// Change of the liquid signal an ideal instrument (no echo-time loss)
    /// would see, θ_u(T)·(T_ref/T)/θ_u(T_ref) − 1, 1; None with no
    /// reference liquid.
    pub predicted_liquid_signal_change: Option<f64>,
    /// Study's class fractions, 1.
    pub study_class_fractions: [f64; 3],
    /// Predicted class fractions, 1.
    pub predicted_class_fractions: Option<[f64; 3]>,
}

/// The fast and slow stages of freezing, as shares of the water liquid at
/// 0 °C.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TwoStage {
    /// Frozen between 0 and −4 °C (bulk and capillary water), 1.
    pub frozen_0_to_minus_4c: f64,
    /// Frozen between −4 and −20 °C (films and the smallest pores), 1.
    pub frozen_minus_4_to_minus_20c: f64,
    /// Still liquid at −20 °C, 1.
    pub liquid_at_minus_20c: f64,
}

/// The `pore.curve` artifact (curves are struct-of-vectors, ascending T).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FreezingCurve {
    /// Temperatures, °C.
    pub temperature_c: Vec<f64>,
    /// Unfrozen water, volumetric, m³/m³.
    pub unfrozen_water_volumetric: Vec<f64>,
    /// Unfrozen water, gravimetric, kg/kg.
    pub unfrozen_water_gravimetric: Vec<f64>,
    /// Ice fraction of the pore water, 1.
    pub ice_fraction_of_pore_water: Vec<f64>,
    /// Sustained ice pressure, Pa.
    pub sustained_pressure_pa: Vec<f64>,
    /// Spectral area of each temperature's spectrum, signal units.
    pub spectral_area: Vec<Option<f64>>,
    /// Class fractions of each spectrum.
    pub classes: Vec<Option<PeakClasses>>,
    /// The Anderson–Tice (1972) unfrozen water at each state's specific
    /// surface (pore walls + extra surface), volumetric, m³/m³, capped at
    /// the water content; None at or above 0 °C or without water.
    #[serde(default)]
    pub anderson_tice_unfrozen_volumetric: Vec<Option<f64>>,
    /// How the freezing splits into a fast and a slow stage (the shape NMR
    /// freezing studies of saturated sandstones report); None unless the
    /// sweep holds 0, −4 and −20 °C.
    #[serde(default)]
    pub two_stage: Option<TwoStage>,
    /// Rows matched to the study by temperature.
    pub study: Vec<StudyComparison>,
    /// Where prediction and study part, and why.
    pub notes: Vec<String>,
}

/// Runs `pore.curve`: `states` from the sweep, `spectra` (empty, or one per
/// state in the same order) from its inversions.
pub fn compare_study(
    params: &CurveParams,
    states: &[FreezeState],
    spectra: &[T2Spectrum],
) -> Result<FreezingCurve, PoreError> {
    params.validate()?;
    if states.is_empty() {
        return Err(PoreError::input("states", "no freeze states to summarise"));
    }
    if !spectra.is_empty() && spectra.len() != states.len() {
        return Err(PoreError::input(
            "spectra",
            format!(
                "{} spectra for {} states: give one per state or none",
                spectra.len(),
                states.len()
            ),
        ));
    }
    let mut order: Vec<usize> = (0..states.len()).collect();
    order.sort_by(|&a, &b| states[a].temperature_c.total_cmp(&states[b].temperature_c));
    let area = |i: usize| spectra.get(i).map(|s| s.stats.total_area);
    let near = |t: f64, u: f64| (t - u).abs() < 1e-9;
    let ref_idx = order
        .iter()
        .copied()
        .find(|&i| near(states[i].temperature_c, params.reference_temperature_c));
    let ref_area = ref_idx.and_then(area).filter(|a| *a > 0.0);
    let mut notes = Vec::new();
    let study_ref = params
        .study
        .iter()
        .find(|r| near(r.temperature_c, params.reference_temperature_c));
    let mut study = Vec::new();
    for row in &params.study {
        let Some(&i) = order
            .iter()
            .find(|&&i| near(states[i].temperature_c, row.temperature_c))
        else {
            continue;
        };
        let predicted = spectra
            .get(i)
            .and_then(|s| s.stats.classes.as_ref())
            .map(|c| [c.below_10ms, c.from_10_to_100ms, c.above_100ms]);
        study.push(StudyComparison {
            temperature_c: row.temperature_c,
            study_area_change: study_ref.map_or(0.0, |r| row.spectral_area / r.spectral_area - 1.0),
            predicted_area_change: match (area(i), ref_area) {
                (Some(a), Some(r)) => Some(a / r - 1.0),
                _ => None,
            },
            predicted_liquid_signal_change: ref_idx.and_then(|r| {
                let l0 = states[r].unfrozen_water_volumetric;
                (l0 > 0.0).then(|| {
                    let k = celsius_to_kelvin(params.reference_temperature_c)
                        / celsius_to_kelvin(states[i].temperature_c);
                    states[i].unfrozen_water_volumetric * k / l0 - 1.0
                })
            }),
            study_class_fractions: row.class_fractions,
            predicted_class_fractions: predicted,
        });
    }
    if states.iter().all(|s| s.degree_of_saturation == 0.0) {
        notes.push("dry rock: no pore water, so no ice and no NMR signal at any temperature; area changes are undefined".into());
    } else if !spectra.is_empty() && ref_area.is_some() {
        let coldest = order[0];
        let t = states[coldest].temperature_c;
        let curie = celsius_to_kelvin(params.reference_temperature_c) / celsius_to_kelvin(t);
        let liquid_ratio = ref_idx.map_or(1.0, |r| {
            let l0 = states[r].unfrozen_water_volumetric;
            if l0 > 0.0 {
                states[coldest].unfrozen_water_volumetric / l0
            } else {
                1.0
            }
        });
        notes.push(format!(
            "physics: ice is invisible to NMR and the largest pores freeze first (Gibbs-Thomson), so the liquid \
             signal can only fall on cooling; at {t} °C {:.1} % of the reference liquid stays liquid and the Curie \
             law raises its signal by only {:.1} % (T_ref/T); the study's rising area (+22.2 % at −10 °C, +63.2 % at \
             −20 °C) would need more liquid in frozen rock than in thawed rock, which pore physics forbids; an \
             instrument gain or temperature calibration drift is the likely cause, and the study's growing 10–100 ms \
             class contradicts large pores freezing first",
            100.0 * liquid_ratio,
            100.0 * (curie - 1.0)
        ));
    }
    let anderson_tice: Vec<Option<f64>> = order
        .iter()
        .map(|&i| {
            let st = &states[i];
            let surface = st.surface.pore_wall_surface_m2_g + st.surface.extra_surface_m2_g;
            (st.temperature_c < 0.0 && st.water_content_volumetric > 0.0 && surface > 0.0).then(
                || {
                    let w = unfrozen_gravimetric(surface, -st.temperature_c);
                    (w * st.dry_bulk_density_kg_m3 / WATER_DENSITY_KG_M3)
                        .min(st.water_content_volumetric)
                },
            )
        })
        .collect();
    let at_t = |t: f64| {
        order
            .iter()
            .find(|&&i| near(states[i].temperature_c, t))
            .map(|&i| states[i].unfrozen_water_volumetric)
    };
    let two_stage = match (at_t(0.0), at_t(-4.0), at_t(-20.0)) {
        (Some(l0), Some(l4), Some(l20)) if l0 > 0.0 => Some(TwoStage {
            frozen_0_to_minus_4c: (l0 - l4) / l0,
            frozen_minus_4_to_minus_20c: (l4 - l20) / l0,
            liquid_at_minus_20c: l20 / l0,
        }),
        _ => None,
    };
    if let Some(ts) = &two_stage {
        notes.push(format!(
            "two stages: {:.1} % of the water liquid at 0 °C freezes between 0 and −4 °C (pore bodies, Gibbs-Thomson), {:.1} % between −4 and −20 °C (films thinning, nanopores), {:.1} % stays liquid at −20 °C; NMR freezing studies of saturated sandstones report the same shape, a fast drop to about −4 °C and a slow one below (Wang et al. 2021, Bull. Eng. Geol. Environ., doi:10.1007/s10064-021-02224-3; Huang et al. 2023, Int. J. Min. Sci. Technol. 33:733)",
            100.0 * ts.frozen_0_to_minus_4c,
            100.0 * ts.frozen_minus_4_to_minus_20c,
            100.0 * ts.liquid_at_minus_20c
        ));
    }
    Ok(FreezingCurve {
        anderson_tice_unfrozen_volumetric: anderson_tice,
        two_stage,
        temperature_c: order.iter().map(|&i| states[i].temperature_c).collect(),
        unfrozen_water_volumetric: order
            .iter()
            .map(|&i| states[i].unfrozen_water_volumetric)
            .collect(),
        unfrozen_water_gravimetric: order
            .iter()
            .map(|&i| states[i].unfrozen_water_gravimetric)
            .collect(),
        ice_fraction_of_pore_water: order
            .iter()
            .map(|&i| states[i].ice_fraction_of_pore_water)
            .collect(),
        sustained_pressure_pa: order
            .iter()
            .map(|&i| states[i].pressure.sustained_pa)
            .collect(),
        spectral_area: order.iter().map(|&i| area(i)).collect(),
        classes: order
            .iter()
            .map(|&i| spectra.get(i).and_then(|s| s.stats.classes.clone()))
            .collect(),
        study,
        notes,
    })
}
