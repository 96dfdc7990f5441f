//! `study.summary`: the whole study on one page. Every scale's results
//! across the matrix (pore states and their freezing curve, static tests,
//! processed bar tests, energy balances and trends, RDIF fits, blast advice,
//! the per-state calibrations) become one table of rows per scale; the
//! frozen strength gain ([`crate::gain`]), the notes on the absorbed share η
//! ([`crate::eta`]) and the lab's figures beside ours ([`crate::brief`])
//! are read off those rows. Rock states come from the fan-in labels
//! ([`crate::case`]).

use std::sync::Arc;

use frostrock_dem::{CalibrationResult, UcsResult};
use frostrock_energy::{BlastAdvice, EnergyBalance, EnergyTrend};
use frostrock_pore::{FreezeState, FreezingCurve};
use frostrock_shpb::rdif::RdifResult;
use frostrock_shpb::signal::ProcessedTest;
use frostrock_shpb::sim::ImpactReport;

use crate::case::{case, label_value, same_state};
use crate::error::StudyError;
use crate::labelled::Labelled;
use crate::params::SummaryParams;
use crate::rows::{
    BarRow, ChargeRow, FitRow, Fragments, PerStateRow, PoreRow, SpecimenRow, StudySummary,
};
use crate::{brief, eta, gain};

/// A processed bar test with what its caller read off its curve.
#[derive(Debug, Clone)]
pub struct BarTest {
    /// Fan-in label.
    pub label: String,
    /// The test.
    pub test: Arc<ProcessedTest>,
    /// ∫σ dε of the three-wave curve to the peak stress, J/m³.
    pub energy_to_peak_j_m3: Option<f64>,
}

/// Everything `study.summary` collects (each fan-in may be empty).
#[derive(Debug, Clone, Default)]
pub struct SummaryInputs {
    /// Pore states over temperature and water.
    pub pore: Labelled<FreezeState>,
    /// Freezing curves over water.
    pub curves: Labelled<FreezingCurve>,
    /// Static tests over temperature and water.
    pub static_tests: Labelled<UcsResult>,
    /// Processed bar tests over temperature, water and gas pressure.
    pub tests: Vec<BarTest>,
    /// Their energy balances (matched by label).
    pub balances: Labelled<EnergyBalance>,
    /// The simulated impacts (matched by label).
    pub impacts: Labelled<ImpactReport>,
    /// RDIF fits over temperature and water.
    pub rdif: Labelled<RdifResult>,
    /// Energy trends over temperature and water.
    pub trends: Labelled<EnergyTrend>,
    /// Blast advice over gas pressure.
    pub advice: Labelled<BlastAdvice>,
    /// Per-state calibrations over temperature and water.
    pub per_state: Labelled<CalibrationResult>,
}

/// The summary of the inputs.
pub fn summarise(p: &SummaryParams, inputs: &SummaryInputs) -> Result<StudySummary, StudyError> {
    let pore = pore_rows(p, inputs)?;
    let specimen = specimen_rows(p, &inputs.static_tests)?;
    let bar = bar_rows(p, inputs, &specimen)?;
    let fits = fit_rows(p, inputs)?;
    let charge = charge_rows(p, &inputs.advice)?;
    let per_state = per_state_rows(p, &inputs.per_state)?;
    let frozen_gain = gain::frozen_gain(&specimen, &p.targets);
    let mut notes = eta::absorbed_share_notes(&bar);
    let rows = brief::Ours {
        pore: &pore,
        curves: &inputs.curves,
        specimen: &specimen,
        bar: &bar,
        fits: &fits,
        charge: &charge,
    };
    let brief = brief::compare(&rows, &p.targets, &mut notes);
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

fn pore_rows(p: &SummaryParams, inputs: &SummaryInputs) -> Result<Vec<PoreRow>, StudyError> {
    let curves = &inputs.curves;
    let mut pore = Vec::new();
    for (l, s) in &inputs.pore {
        let c = case(p, l)?;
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
    Ok(pore)
}

fn specimen_rows(
    p: &SummaryParams,
    statics: &Labelled<UcsResult>,
) -> Result<Vec<SpecimenRow>, StudyError> {
    statics
        .iter()
        .map(|(l, u)| {
            Ok(SpecimenRow {
                case: case(p, l)?,
                ucs_pa: u.peak_stress_pa,
                strain_at_peak: u.strain_at_peak,
                modulus_pa: u.youngs_modulus_window_pa,
                poisson_ratio: u.poisson_ratio,
                tensile_cracks: u.tensile_cracks,
                shear_cracks: u.shear_cracks,
                main_crack_angle_deg: u.main_crack_angle_deg,
                crack_planarity: u.crack_planarity,
            })
        })
        .collect()
}

/// The fragments of a DEM specimen in the bar, in brief.
fn fragments(r: &ImpactReport) -> Option<Fragments> {
    let o = r.specimen_outcome.as_ref()?;
    let f = o.fragments.as_ref()?;
    Some(Fragments {
        mean_size_m: f.mean_size_m,
        under_1mm_mass_fraction: f.under_1mm_mass_fraction,
        fines_mass_fraction: f.fines_mass_fraction,
        failure_class: f.failure_class.clone(),
        crack_fractal_dimension: o.crack_fractal.as_ref().map(|d| d.dimension),
    })
}

fn bar_rows(
    p: &SummaryParams,
    inputs: &SummaryInputs,
    specimen: &[SpecimenRow],
) -> Result<Vec<BarRow>, StudyError> {
    let mut bar = Vec::new();
    for BarTest {
        label: l,
        test: t,
        energy_to_peak_j_m3,
    } in &inputs.tests
    {
        let c = case(p, l)?;
        let b = inputs
            .balances
            .iter()
            .find(|(bl, _)| bl == l)
            .map(|(_, b)| b);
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
            energy_to_peak_j_m3: *energy_to_peak_j_m3,
            fragments: inputs
                .impacts
                .iter()
                .find(|(il, _)| il == l)
                .and_then(|(_, r)| fragments(r)),
            case: c,
        });
    }
    Ok(bar)
}

fn fit_rows(p: &SummaryParams, inputs: &SummaryInputs) -> Result<Vec<FitRow>, StudyError> {
    let mut fits = Vec::new();
    for (l, r) in &inputs.rdif {
        let (coefficients, r2) = match &r.fit {
            Some(f) => (format!("k = {:.3e} s^m, m = {:.3}", f.k, f.m), f.r2),
            None => ("no fit (see notes)".into(), None),
        };
        fits.push(FitRow {
            case: case(p, l)?,
            law: "RDIF = 1 + k·ε̇^m".into(),
            coefficients,
            r2,
        });
    }
    for (l, t) in &inputs.trends {
        let c = case(p, l)?;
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
    Ok(fits)
}

fn charge_rows(
    p: &SummaryParams,
    advice: &Labelled<BlastAdvice>,
) -> Result<Vec<ChargeRow>, StudyError> {
    let mut charge = Vec::new();
    for (l, a) in advice {
        let gas = label_value(l, &p.pressure_key).and_then(|v| v.parse::<f64>().ok());
        for s in &a.states {
            let mut c = case(p, &s.state.label)?;
            c.gas_pressure_mpa = gas;
            charge.push((c, s.charge_factor, s.rule_factor));
        }
    }
    Ok(charge)
}

fn per_state_rows(
    p: &SummaryParams,
    per_state: &Labelled<CalibrationResult>,
) -> Result<Vec<PerStateRow>, StudyError> {
    per_state
        .iter()
        .map(|(l, c)| {
            Ok(PerStateRow {
                case: case(p, l)?,
                has_target: c.has_target,
                peak_pa: c.peak_stress_pa,
                strength_scale: c.strength_scale,
                modulus_scale: c.modulus_scale,
                converged: c.converged,
                estimated: c.estimated,
                trials: c.trials.len() as u64,
            })
        })
        .collect()
}
