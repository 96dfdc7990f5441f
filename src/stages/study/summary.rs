//! `study.summary`: the whole study on one page. It collects every scale's
//! results across the matrix (pore states and their freezing curve, static
//! tests, processed bar tests, energy balances and trends, RDIF fits, blast
//! advice), lays them out as one table per scale, and sets each figure of the
//! science brief beside ours with the difference and the reason
//! ([`super::brief`]). Rock states are read from the fan-in labels
//! (`temperature_c=-10,water=dry,...`).

use std::sync::Arc;

use frostrock_dem::{CalibrationResult, UcsResult};
use frostrock_energy::{BlastAdvice, EnergyBalance, EnergyTrend};
use frostrock_params::{check_not_blank, ParamError, Validate};
use frostrock_pore::{FreezeState, FreezingCurve};
use frostrock_shpb::rdif::RdifResult;
use frostrock_shpb::signal::ProcessedTest;
use frostrock_shpb::sim::ImpactReport;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::brief::{self, BriefRow};
use crate::stage::{Ctx, InputSpec, Inputs, StageError, TypedStage};
use crate::stages::blast::{energy_to_peak, label_value};

/// Parameters of `study.summary`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SummaryParams {
    /// Label key of the temperature axis.
    pub temperature_key: String,
    /// Label key of the water axis.
    pub water_key: String,
    /// Label key of the gas pressure axis.
    pub pressure_key: String,
}

impl Validate for SummaryParams {
    /// The label keys are named.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        check_not_blank(
            at,
            [
                ("temperature_key", self.temperature_key.as_str()),
                ("water_key", &self.water_key),
                ("pressure_key", &self.pressure_key),
            ],
        )
    }
}

impl Default for SummaryParams {
    fn default() -> Self {
        SummaryParams {
            temperature_key: "temperature_c".into(),
            water_key: "water".into(),
            pressure_key: "gas_pressure_mpa".into(),
        }
    }
}

/// A rock state and, for bar rows, the gas pressure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Case {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Water state.
    pub water: String,
    /// Gas pressure, MPa (None for a state row).
    pub gas_pressure_mpa: Option<f64>,
}

/// Pore scale, one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PoreRow {
    /// State.
    pub case: Case,
    /// Ice fraction of the pore water (mass), 1.
    pub ice_fraction: f64,
    /// Ice saturation V_ice/V_pore, 1.
    pub ice_saturation: f64,
    /// Unfrozen water, m³/m³.
    pub unfrozen_water_volumetric: f64,
    /// Predicted T2 class shares (<10, 10–100, >100 ms) from the freezing curve.
    pub class_fractions: Option<[f64; 3]>,
}

/// Specimen scale, one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SpecimenRow {
    /// State.
    pub case: Case,
    /// Peak strength, Pa.
    pub ucs_pa: f64,
    /// Strain at peak, 1.
    pub strain_at_peak: f64,
    /// E from the 0.05–0.15 % window, Pa.
    pub modulus_pa: Option<f64>,
    /// Poisson's ratio.
    pub poisson_ratio: Option<f64>,
    /// Tensile cracks.
    pub tensile_cracks: u64,
    /// Shear cracks.
    pub shear_cracks: u64,
    /// Main crack angle to the axis, °.
    pub main_crack_angle_deg: Option<f64>,
}

/// Bar and energy scale, one test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BarRow {
    /// State and gas pressure.
    pub case: Case,
    /// Dynamic strength, Pa.
    pub dynamic_strength_pa: f64,
    /// Dynamic modulus, Pa.
    pub dynamic_modulus_pa: Option<f64>,
    /// Mean strain rate, 1/s.
    pub strain_rate_per_s: f64,
    /// Whether the pulse broke the specimen (false: it rebounded whole, see
    /// `ProcessedTest::loaded_to_failure`).
    pub loaded_to_failure: bool,
    /// σ_d/σ_s (None without the state's static test).
    pub rdif: Option<f64>,
    /// E_i, E_r, E_t, E_a, J (None without the test's balance).
    pub energies_j: Option<[f64; 4]>,
    /// η = E_a/E_i.
    pub absorbed_fraction: Option<f64>,
    /// ∫σ dε to the dynamic peak, J/m³.
    pub energy_to_peak_j_m3: Option<f64>,
    /// Fragments of a DEM specimen in the bar (None for the continuum models).
    pub fragments: Option<Fragments>,
}

/// Fragments of a DEM impact, in brief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Fragments {
    /// Mass-weighted mean equivalent diameter, m.
    pub mean_size_m: f64,
    /// Mass share under 1 mm, 1.
    pub under_1mm_mass_fraction: f64,
    /// Mass share of fines (under 1 mm or single particles), 1.
    pub fines_mass_fraction: f64,
    /// Failure class (with the rule in the impact's report).
    pub failure_class: String,
    /// Box-counting dimension of the crack set (None when not fitted).
    pub crack_fractal_dimension: Option<f64>,
}

/// A fitted law per state (RDIF or energy trend).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FitRow {
    /// State.
    pub case: Case,
    /// What was fitted (`RDIF = 1 + k·ε̇^m`, `E_a against E_i`, ...).
    pub law: String,
    /// Its coefficients as text (`k = …, m = …`; `slope …, intercept … J`).
    pub coefficients: String,
    /// R² (None when undefined).
    pub r2: Option<f64>,
}

/// The study's per-state calibration of one state: what the bond set had to
/// become for that state's lab strength (the shift physics must explain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PerStateRow {
    /// State.
    pub case: Case,
    /// Whether the lab tested this state (the brief has no −10 °C target).
    pub has_target: bool,
    /// Peak the fit reached, Pa.
    pub peak_pa: f64,
    /// Strength scale on the physical model's bond set, 1 (1 = physics alone
    /// reaches the lab value).
    pub strength_scale: f64,
    /// Modulus scale, 1.
    pub modulus_scale: f64,
    /// Whether the fit converged.
    pub converged: bool,
    /// Its trials.
    pub trials: u64,
}

/// The frozen strength gain of one water state: lab, prediction, share.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FrozenGainRow {
    /// Water state.
    pub water: String,
    /// Lab UCS at 20 and −20 °C, MPa.
    pub lab_mpa: [f64; 2],
    /// Predicted UCS at 20, −10 and −20 °C, MPa (None where not run).
    pub predicted_mpa: [Option<f64>; 3],
    /// Lab gain from 20 to −20 °C, 1.
    pub lab_gain: f64,
    /// Predicted gain, 1.
    pub predicted_gain: Option<f64>,
    /// Share of the lab's gain the prediction explains, 1.
    pub share_explained: Option<f64>,
}

/// Output of `study.summary`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StudySummary {
    /// Pore scale.
    pub pore: Vec<PoreRow>,
    /// Specimen scale.
    pub specimen: Vec<SpecimenRow>,
    /// Bar and energy scale.
    pub bar: Vec<BarRow>,
    /// Fits per state.
    pub fits: Vec<FitRow>,
    /// The frozen strength gain per water state.
    #[serde(default)]
    pub frozen_gain: Vec<FrozenGainRow>,
    /// The per-state calibrations (the study's approach), when connected.
    #[serde(default)]
    pub per_state: Vec<PerStateRow>,
    /// Charge factors per state and gas pressure: (case, ours, rule [low, high]).
    pub charge: Vec<(Case, Option<f64>, [f64; 2])>,
    /// Each figure of the brief beside ours.
    pub brief: Vec<BriefRow>,
    /// What could not be compared, and why.
    pub notes: Vec<String>,
}

/// `study.summary`.
pub struct Summary;

fn case(p: &SummaryParams, label: &str) -> Result<Case, StageError> {
    let t = label_value(label, &p.temperature_key)
        .and_then(|v| v.parse::<f64>().ok())
        .ok_or_else(|| {
            StageError::BadInput(format!(
                "label `{label}` has no numeric `{}`",
                p.temperature_key
            ))
        })?;
    let w = label_value(label, &p.water_key)
        .ok_or_else(|| StageError::BadInput(format!("label `{label}` has no `{}`", p.water_key)))?;
    Ok(Case {
        temperature_c: t,
        water: w.to_string(),
        gas_pressure_mpa: label_value(label, &p.pressure_key).and_then(|v| v.parse().ok()),
    })
}

fn same_state(a: &Case, b: &Case) -> bool {
    a.temperature_c == b.temperature_c && a.water == b.water
}

fn many<T: serde::de::DeserializeOwned + Clone + Send + Sync + 'static>(
    inputs: &Inputs,
    name: &str,
) -> Vec<(String, Arc<T>)> {
    inputs.many::<T>(name).unwrap_or_default()
}

const fn spec(name: &'static str, ty: &'static [&'static str], doc: &'static str) -> InputSpec {
    InputSpec {
        name,
        types: ty,
        many: true,
        optional: true,
        doc,
    }
}

impl TypedStage for Summary {
    const KIND: &'static str = "study.summary";
    const VERSION: &'static str = "3";
    const ABOUT: &'static str = "the whole study on one page: a table per scale (pore, specimen, bar, energy), fits per state, charge factors, and each figure of the brief beside ours";
    const INPUTS: &'static [InputSpec] = &[
        spec(
            "pore",
            &["FreezeState"],
            "pore states over temperature and water",
        ),
        spec(
            "curves",
            &["FreezingCurve"],
            "freezing curves (pore.curve) over water",
        ),
        spec(
            "static_tests",
            &["UcsResult"],
            "static tests over temperature and water",
        ),
        spec(
            "tests",
            &["ProcessedTest"],
            "processed bar tests over temperature, water and gas pressure",
        ),
        spec(
            "balances",
            &["EnergyBalance"],
            "their energy balances over the same axes",
        ),
        spec(
            "impacts",
            &["ImpactReport"],
            "the simulated impacts over the same axes (fragments of a DEM specimen)",
        ),
        spec(
            "rdif",
            &["RdifResult"],
            "RDIF fits over temperature and water",
        ),
        spec(
            "trends",
            &["EnergyTrend"],
            "energy trends over temperature and water",
        ),
        spec("advice", &["BlastAdvice"], "blast advice over gas pressure"),
        spec(
            "per_state",
            &["CalibrationResult"],
            "the study's approach beside physics: each state calibrated to its own lab UCS, over temperature and water",
        ),
    ];
    type Params = SummaryParams;
    type Output = StudySummary;
    const OUTPUT: &'static str = "StudySummary";
    fn run(p: &SummaryParams, inputs: &Inputs, _: &Ctx) -> Result<StudySummary, StageError> {
        build(p, inputs)
    }
    fn report(outputs: &[(String, Arc<StudySummary>)]) -> Vec<crate::report::Section> {
        super::summary_report::sections(outputs)
    }
}

fn build(p: &SummaryParams, inputs: &Inputs) -> Result<StudySummary, StageError> {
    let curves = many::<FreezingCurve>(inputs, "curves");
    let mut pore = Vec::new();
    for (l, s) in many::<FreezeState>(inputs, "pore") {
        let c = case(p, &l)?;
        let class_fractions = curves
            .iter()
            .find(|(cl, _)| {
                label_value(cl, &p.water_key) == Some(c.water.as_str()) || curves.len() == 1
            })
            .and_then(|(_, cv)| {
                let i = cv
                    .temperature_c
                    .iter()
                    .position(|t| *t == c.temperature_c)?;
                cv.classes
                    .get(i)?
                    .as_ref()
                    .map(|k| [k.below_10ms, k.from_10_to_100ms, k.above_100ms])
            });
        pore.push(PoreRow {
            case: c,
            ice_fraction: s.ice_fraction_of_pore_water,
            ice_saturation: s.ice_saturation,
            unfrozen_water_volumetric: s.unfrozen_water_volumetric,
            class_fractions,
        });
    }
    let mut specimen = Vec::new();
    for (l, u) in many::<UcsResult>(inputs, "static_tests") {
        specimen.push(SpecimenRow {
            case: case(p, &l)?,
            ucs_pa: u.peak_stress_pa,
            strain_at_peak: u.strain_at_peak,
            modulus_pa: u.youngs_modulus_window_pa,
            poisson_ratio: u.poisson_ratio,
            tensile_cracks: u.tensile_cracks,
            shear_cracks: u.shear_cracks,
            main_crack_angle_deg: u.main_crack_angle_deg,
        });
    }
    let balances = many::<EnergyBalance>(inputs, "balances");
    let impacts = many::<ImpactReport>(inputs, "impacts");
    let mut bar = Vec::new();
    for (l, t) in many::<ProcessedTest>(inputs, "tests") {
        let c = case(p, &l)?;
        let b = balances.iter().find(|(bl, _)| *bl == l).map(|(_, b)| b);
        let sigma_s = specimen
            .iter()
            .find(|s| same_state(&s.case, &c))
            .map(|s| s.ucs_pa);
        bar.push(BarRow {
            rdif: sigma_s.map(|s| t.summary.peak_stress_pa / s),
            dynamic_strength_pa: t.summary.peak_stress_pa,
            dynamic_modulus_pa: t.summary.dynamic_modulus_pa,
            strain_rate_per_s: t.summary.mean_strain_rate_per_s,
            loaded_to_failure: t.loaded_to_failure(),
            energies_j: b.map(|b| [b.incident_j, b.reflected_j, b.transmitted_j, b.absorbed_j]),
            absorbed_fraction: b.map(|b| b.absorbed_fraction),
            energy_to_peak_j_m3: energy_to_peak(&t),
            fragments: impacts.iter().find(|(il, _)| *il == l).and_then(|(_, r)| {
                let o = r.specimen_outcome.as_ref()?;
                let f = o.fragments.as_ref()?;
                Some(Fragments {
                    mean_size_m: f.mean_size_m,
                    under_1mm_mass_fraction: f.under_1mm_mass_fraction,
                    fines_mass_fraction: f.fines_mass_fraction,
                    failure_class: f.failure_class.clone(),
                    crack_fractal_dimension: o.crack_fractal.as_ref().map(|d| d.dimension),
                })
            }),
            case: c,
        });
    }
    let mut fits = Vec::new();
    for (l, r) in many::<RdifResult>(inputs, "rdif") {
        let (coefficients, r2) = match &r.fit {
            Some(f) => (format!("k = {:.3e} s^m, m = {:.3}", f.k, f.m), f.r2),
            None => ("no fit (see notes)".into(), None),
        };
        fits.push(FitRow {
            case: case(p, &l)?,
            law: "RDIF = 1 + k·ε̇^m".into(),
            coefficients,
            r2,
        });
    }
    for (l, t) in many::<EnergyTrend>(inputs, "trends") {
        let c = case(p, &l)?;
        for (name, f) in [
            ("E_r", &t.reflected),
            ("E_t", &t.transmitted),
            ("E_a", &t.absorbed),
        ] {
            fits.push(FitRow {
                case: c.clone(),
                law: format!("{name} against E_i"),
                coefficients: format!("slope {:.4}, intercept {:.2} J", f.slope, f.intercept_j),
                r2: Some(f.r2),
            });
        }
    }
    let mut charge = Vec::new();
    for (l, a) in many::<BlastAdvice>(inputs, "advice") {
        let gas = label_value(&l, &p.pressure_key).and_then(|v| v.parse::<f64>().ok());
        for s in &a.states {
            let mut c = case(p, &s.state.label)?;
            c.gas_pressure_mpa = gas;
            charge.push((c, s.charge_factor, s.rule_factor));
        }
    }
    let mut per_state = Vec::new();
    for (l, c) in many::<CalibrationResult>(inputs, "per_state") {
        per_state.push(PerStateRow {
            case: case(p, &l)?,
            has_target: c.has_target,
            peak_pa: c.peak_stress_pa,
            strength_scale: c.strength_scale,
            modulus_scale: c.modulus_scale,
            converged: c.converged,
            trials: c.trials.len() as u64,
        });
    }
    let frozen_gain = frozen_gain(&specimen);
    let mut notes = absorbed_share_notes(&bar);
    let brief = brief::compare(&pore, &curves, &specimen, &bar, &fits, &charge, &mut notes);
    Ok(StudySummary {
        pore,
        specimen,
        bar,
        fits,
        frozen_gain,
        per_state,
        charge,
        brief,
        notes,
    })
}

/// The frozen gain of each water state with lab values at 20 and −20 °C.
fn frozen_gain(specimen: &[SpecimenRow]) -> Vec<FrozenGainRow> {
    let at = |w: &str, t: f64| {
        specimen
            .iter()
            .find(|s| s.case.water == w && s.case.temperature_c == t)
            .map(|s| s.ucs_pa * 1e-6)
    };
    let lab = |w: &str, t: f64| {
        brief::UCS_TARGETS
            .iter()
            .find(|(tw, tt, _)| *tw == w && *tt == t)
            .map(|x| x.2)
    };
    let mut out = Vec::new();
    for w in ["saturated", "dry"] {
        let (Some(l20), Some(l_20)) = (lab(w, 20.0), lab(w, -20.0)) else {
            continue;
        };
        let predicted = [at(w, 20.0), at(w, -10.0), at(w, -20.0)];
        if predicted.iter().all(Option::is_none) {
            continue;
        }
        let lab_gain = l_20 / l20 - 1.0;
        let predicted_gain = match (predicted[0], predicted[2]) {
            (Some(a), Some(b)) if a > 0.0 => Some(b / a - 1.0),
            _ => None,
        };
        out.push(FrozenGainRow {
            water: w.into(),
            lab_mpa: [l20, l_20],
            predicted_mpa: predicted,
            lab_gain,
            predicted_gain,
            share_explained: predicted_gain.map(|g| g / lab_gain),
        });
    }
    out
}

/// How the absorbed share η moves with the incident energy in each state,
/// and why, read off the bar rows (a note per state with three tests or
/// more): a test that did not load its specimen to failure
/// (`ProcessedTest::loaded_to_failure`) returns most of the pulse; among the
/// broken ones η holds when the dynamic strength rises with the pulse and falls when it does not (the face force is capped at a
/// strength that does not move, so more of a larger pulse is reflected).
fn absorbed_share_notes(bar: &[BarRow]) -> Vec<String> {
    let mut states: Vec<(f64, String)> = Vec::new();
    for b in bar {
        let k = (b.case.temperature_c, b.case.water.clone());
        if !states.contains(&k) {
            states.push(k);
        }
    }
    let mut out = Vec::new();
    for (t, w) in states {
        let mut rows: Vec<(f64, f64, f64, bool)> = bar
            .iter()
            .filter(|b| b.case.temperature_c == t && b.case.water == w)
            .filter_map(|b| {
                let e = b.energies_j?;
                Some((
                    e[0],
                    b.absorbed_fraction?,
                    b.dynamic_strength_pa,
                    b.loaded_to_failure,
                ))
            })
            .collect();
        if rows.len() < 3 {
            continue;
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let list = rows
            .iter()
            .map(|r| format!("{:.3}{}", r.1, if r.3 { "" } else { " (unbroken)" }))
            .collect::<Vec<_>>()
            .join(", ");
        let broken: Vec<&(f64, f64, f64, bool)> = rows.iter().filter(|r| r.3).collect();
        let why = if broken.len() < rows.len() && !broken.is_empty() {
            "a pulse that does not reach the dynamic strength leaves the specimen whole: it rebounds and returns most of the energy, so η jumps once the pulse breaks it".to_string()
        } else if broken.len() >= 2 {
            let (first, last) = (broken[0], broken[broken.len() - 1]);
            let strength_rise = last.2 / first.2 - 1.0;
            if last.1 < 0.9 * first.1 && strength_rise < 0.05 {
                format!("the dynamic strength rises by only {:.0} % over these pulses, so the face force is capped near it and a larger pulse is reflected more (η ≲ 2x − x², x = σ_d/σ_incident)", 100.0 * strength_rise)
            } else {
                format!("the dynamic strength rises with the pulse ({:+.0} % from the weakest to the strongest broken test, the rate law and the particles' inertia), so the specimen takes a steady share", 100.0 * strength_rise)
            }
        } else {
            "no test broke the specimen: η is the small loss of an elastic rebound".to_string()
        };
        out.push(format!(
            "η at {t} °C {w}, by incident energy ({:.0}-{:.0} J): {list}; {why}",
            rows[0].0,
            rows[rows.len() - 1].0
        ));
    }
    // With temperature: the warmest against the coldest state of each water
    // state at each gas pressure.
    let mut keys: Vec<(String, f64)> = Vec::new();
    for b in bar {
        if let Some(g) = b.case.gas_pressure_mpa {
            let k = (b.case.water.clone(), g);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    for (w, g) in keys {
        let at: Vec<&BarRow> = bar
            .iter()
            .filter(|b| b.case.water == w && b.case.gas_pressure_mpa == Some(g))
            .filter(|b| b.absorbed_fraction.is_some())
            .collect();
        let warm = at
            .iter()
            .max_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c));
        let cold = at
            .iter()
            .min_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c));
        let (Some(warm), Some(cold)) = (warm, cold) else {
            continue;
        };
        if warm.case.temperature_c == cold.case.temperature_c {
            continue;
        }
        let (ew, ec) = (
            warm.absorbed_fraction.unwrap_or(0.0),
            cold.absorbed_fraction.unwrap_or(0.0),
        );
        let (broke_w, broke_c) = (warm.loaded_to_failure, cold.loaded_to_failure);
        let why = if !broke_w && !broke_c {
            "neither breaks: both rebound whole and η is the small loss of an elastic bounce"
        } else if broke_w && !broke_c {
            "the colder specimen is too strong for this pulse and stays whole, so it absorbs little"
        } else if !broke_w && broke_c {
            "the warmer specimen stays whole and the colder one breaks, so the colder takes more"
        } else if (ec - ew).abs() < 0.02 {
            "both break and take about the same share: a stronger specimen holds a higher face force but the pulse is the same"
        } else if ec > ew {
            "the colder, stronger specimen holds a higher face force before it breaks and takes more of the pulse"
        } else {
            "the colder specimen takes less of the pulse"
        };
        out.push(format!(
            "η at {g} MPa, {w}, from {} to {} °C: {ew:.3} → {ec:.3} (dynamic strength {:.1} → {:.1} MPa): {why}",
            warm.case.temperature_c,
            cold.case.temperature_c,
            warm.dynamic_strength_pa * 1e-6,
            cold.dynamic_strength_pa * 1e-6
        ));
    }
    out
}
