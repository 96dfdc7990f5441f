//! `energy.balance`: incident, reflected, transmitted and absorbed energy of
//! one processed test.

use crate::error::EnergyError;
use crate::integral::{cumulative_energy_j, IntegrationRule, WaveBar};
use crate::params::{BalanceParams, BalanceWindow};
use frostrock_params::Validate;
use frostrock_shpb::signal::ProcessedTest;
use frostrock_shpb::BarProps;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Energy split of one test, J, with the running energies for plots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EnergyBalance {
    /// Source of the test (file or simulation).
    pub source: String,
    /// Incident energy E_i, J.
    pub incident_j: f64,
    /// Reflected energy E_r, J.
    pub reflected_j: f64,
    /// Transmitted energy E_t, J.
    pub transmitted_j: f64,
    /// Absorbed energy E_a = E_i - E_r - E_t, J (may be negative: see notes).
    pub absorbed_j: f64,
    /// E_r/E_i, 1.
    pub reflected_fraction: f64,
    /// E_t/E_i, 1.
    pub transmitted_fraction: f64,
    /// Dissipation efficiency η = E_a/E_i, 1.
    pub absorbed_fraction: f64,
    /// Absorbed energy per specimen volume E_a/(A_s·L_s), J/m³.
    pub absorbed_per_volume_j_m3: f64,
    /// Integration window on the face time base (start, end), s.
    pub window_s: [f64; 2],
    /// Window choice.
    pub window: BalanceWindow,
    /// Integration rule.
    pub rule: IntegrationRule,
    /// Time from the window start, s.
    pub time_s: Vec<f64>,
    /// Running incident energy, J.
    pub cumulative_incident_j: Vec<f64>,
    /// Running reflected energy, J.
    pub cumulative_reflected_j: Vec<f64>,
    /// Running transmitted energy, J.
    pub cumulative_transmitted_j: Vec<f64>,
    /// Running absorbed energy E_i - E_r - E_t, J.
    pub cumulative_absorbed_j: Vec<f64>,
    /// Warnings.
    pub notes: Vec<String>,
}

fn bar_ok(b: &BarProps) -> bool {
    [b.modulus_pa, b.density_kg_m3, b.diameter_m]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0)
}

/// The energy split of `test` (formulas in the crate docs).
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > y)` is meant: it is also true when x is NaN, which must be rejected too"
)]
pub fn balance(params: &BalanceParams, test: &ProcessedTest) -> Result<EnergyBalance, EnergyError> {
    params.validate()?;
    let p = &test.pulses;
    let n = p.time_s.len();
    if n < 2
        || p.incident_strain.len() != n
        || p.reflected_strain.len() != n
        || p.transmitted_strain.len() != n
    {
        return Err(EnergyError::BadInput(format!(
            "pulses must share one time base of at least 2 samples (time {n}, incident {}, reflected {}, transmitted {})",
            p.incident_strain.len(),
            p.reflected_strain.len(),
            p.transmitted_strain.len()
        )));
    }
    let all = [
        &p.incident_strain,
        &p.reflected_strain,
        &p.transmitted_strain,
    ];
    if all.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(EnergyError::BadInput(
            "a pulse holds a non-finite sample".into(),
        ));
    }
    let (bi, bt) = (&test.setup.incident, &test.setup.transmission);
    if !bar_ok(bi) || !bar_ok(bt) {
        return Err(EnergyError::BadInput(
            "bar modulus, density and diameter must be positive".into(),
        ));
    }
    let dt = test.sample_interval_s;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(EnergyError::BadInput(format!("sample interval {dt} s")));
    }
    let end = match params.window {
        BalanceWindow::Whole => n,
        BalanceWindow::ToPeakStress => {
            let t_peak = test.summary.time_at_peak_s;
            (p.time_s.iter().position(|&t| t > t_peak).unwrap_or(n)).max(2)
        }
    };
    let rule = params.rule;
    let run = |x: &[f64], b: &BarProps| cumulative_energy_j(&x[..end], dt, WaveBar::of(b), rule);
    let ci = run(&p.incident_strain, bi);
    let cr = run(&p.reflected_strain, bi);
    let ct = run(&p.transmitted_strain, bt);
    let ca: Vec<f64> = (0..end).map(|k| ci[k] - cr[k] - ct[k]).collect();
    let (ei, er, et) = (ci[end - 1], cr[end - 1], ct[end - 1]);
    if !(ei > 0.0) {
        return Err(EnergyError::NoIncidentEnergy(format!("E_i = {ei} J")));
    }
    let ea = ei - er - et;
    let mut notes = Vec::new();
    if ea < 0.0 {
        notes.push(format!(
            "E_a < 0: the reflected and transmitted pulses carry {:.3} J ({:.1} % of E_i) more than the incident one, which no passive specimen can do; check the bar constants (E0, C0), the gauge calibration and the window",
            -ea,
            -100.0 * ea / ei
        ));
    }
    let volume = test.specimen.area_m2() * test.specimen.length_m;
    Ok(EnergyBalance {
        source: test.source.clone(),
        incident_j: ei,
        reflected_j: er,
        transmitted_j: et,
        absorbed_j: ea,
        reflected_fraction: er / ei,
        transmitted_fraction: et / ei,
        absorbed_fraction: ea / ei,
        absorbed_per_volume_j_m3: if volume > 0.0 { ea / volume } else { 0.0 },
        window_s: [p.time_s[0], p.time_s[end - 1]],
        window: params.window,
        rule,
        time_s: p.time_s[..end].to_vec(),
        cumulative_incident_j: ci,
        cumulative_reflected_j: cr,
        cumulative_transmitted_j: ct,
        cumulative_absorbed_j: ca,
        notes,
    })
}
