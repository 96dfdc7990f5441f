//! `energy.trend`: least-squares lines of E_r, E_t and E_a against E_i
//! across tests (the study fits one line per rock state).

use crate::balance::EnergyBalance;
use crate::error::EnergyError;
use crate::params::TrendParams;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One test of the trend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TrendPoint {
    /// Label (the matrix values of the test, e.g. `test=epoxy02`).
    pub label: String,
    /// E_i, J.
    pub incident_j: f64,
    /// E_r, J.
    pub reflected_j: f64,
    /// E_t, J.
    pub transmitted_j: f64,
    /// E_a, J.
    pub absorbed_j: f64,
}

/// A least-squares line `y = intercept + slope·E_i`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct LineFit {
    /// Slope, J/J.
    pub slope: f64,
    /// Intercept, J (0 when fitted through the origin).
    pub intercept_j: f64,
    /// Coefficient of determination 1 - SS_res/SS_tot, 1 (1 when y has no spread and the fit is exact).
    pub r2: f64,
}

/// Output of `energy.trend`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EnergyTrend {
    /// The tests, in input order.
    pub points: Vec<TrendPoint>,
    /// E_r against E_i.
    pub reflected: LineFit,
    /// E_t against E_i.
    pub transmitted: LineFit,
    /// E_a against E_i.
    pub absorbed: LineFit,
    /// Whether the lines pass through the origin.
    pub through_origin: bool,
    /// Warnings.
    pub notes: Vec<String>,
}

/// Fit `y` against `x` (x has spread: checked by the caller).
fn fit(x: &[f64], y: &[f64], through_origin: bool) -> LineFit {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (slope, intercept) = if through_origin {
        let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
        let sxx: f64 = x.iter().map(|a| a * a).sum();
        (sxy / sxx, 0.0)
    } else {
        let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
        let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
        let b = sxy / sxx;
        (b, my - b * mx)
    };
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let ss_tot: f64 = y.iter().map(|b| (b - my) * (b - my)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res <= 1e-24 * (1.0 + my * my) {
        1.0
    } else {
        0.0
    };
    LineFit {
        slope,
        intercept_j: intercept,
        r2,
    }
}

/// Lines of E_r, E_t, E_a against E_i over `tests` (label, balance).
pub fn trend(
    params: &TrendParams,
    tests: &[(String, EnergyBalance)],
) -> Result<EnergyTrend, EnergyError> {
    params.validate()?;
    if tests.len() < 2 {
        return Err(EnergyError::TooFewPoints(tests.len()));
    }
    let points: Vec<TrendPoint> = tests
        .iter()
        .map(|(label, b)| TrendPoint {
            label: label.clone(),
            incident_j: b.incident_j,
            reflected_j: b.reflected_j,
            transmitted_j: b.transmitted_j,
            absorbed_j: b.absorbed_j,
        })
        .collect();
    let x: Vec<f64> = points.iter().map(|p| p.incident_j).collect();
    if x.iter().any(|v| !v.is_finite()) {
        return Err(EnergyError::BadInput(
            "an incident energy is not finite".into(),
        ));
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    if hi - lo <= 1e-12 * hi.abs().max(f64::MIN_POSITIVE) {
        return Err(EnergyError::IdenticalIncident {
            count: x.len(),
            incident_j: lo,
        });
    }
    let col = |f: fn(&TrendPoint) -> f64| points.iter().map(f).collect::<Vec<f64>>();
    let o = params.through_origin;
    let mut notes = Vec::new();
    if points.len() == 2 && !o {
        notes
            .push("two tests: each line passes through both points, so R² = 1 says nothing".into());
    }
    Ok(EnergyTrend {
        reflected: fit(&x, &col(|p| p.reflected_j), o),
        transmitted: fit(&x, &col(|p| p.transmitted_j), o),
        absorbed: fit(&x, &col(|p| p.absorbed_j), o),
        points,
        through_origin: o,
        notes,
    })
}
