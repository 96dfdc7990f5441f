//! `shpb.rdif`: the rate dependence of dynamic strength across tests of one
//! rock state. The dynamic increase factor of each test is
//! `RDIF = σ_d/σ_s` (σ_d the dynamic peak stress from three-wave processing,
//! σ_s the static uniaxial strength), and the tests are fitted by the
//! power law used by the study (and, for rock, by e.g. Zhang & Zhao,
//! Rock Mech. Rock Eng. 47 (2014) 1411, §4):
//!
//! `RDIF = 1 + k·ε̇^m`   (ε̇ in 1/s, so k is in s^m)
//!
//! Fit: a straight line through `ln(RDIF − 1) = ln k + m·ln ε̇` over the
//! tests with RDIF > 1 gives the start; Levenberg-Marquardt on the residuals
//! in linear space, `r_i = RDIF_i − 1 − k·ε̇_i^m` over every test, refines it
//! (least squares on the measured quantity, not on its logarithm, which
//! over-weights the tests nearest RDIF = 1). k is kept positive by fitting
//! `ln k`; ε̇ is scaled by its geometric mean for conditioning. Standard
//! errors from `s²·(JᵀJ)⁻¹` with `s² = SS_res/(n − 2)` (n > 2).
//!
//! Ill-posed cases give `fit = None` and a note saying why, never NaN:
//! fewer than two tests with RDIF > 1 (no start; the static strength may be
//! too high for these rates), or all such tests at one strain rate (m
//! undefined).

use crate::signal::ProcessedTest;
use crate::sim::error::ParamError;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Default largest Levenberg-Marquardt iterations.
pub const DEFAULT_MAX_ITERATIONS: u64 = 200;

/// Which strain rate of a processed test the fit uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RateMeasure {
    /// Mean three-wave strain rate over the rate window (default).
    Mean3Wave,
    /// Mean two-wave strain rate.
    Mean2Wave,
}

/// Which dynamic strength of a processed test the fit uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StrengthMeasure {
    /// Peak three-wave stress (default).
    Peak3Wave,
    /// Peak two-wave (transmitted) stress.
    Peak2Wave,
}

/// Parameters of `shpb.rdif`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RdifParams {
    /// Static uniaxial strength σ_s, MPa; none: from the connected static test.
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 1000.0))]
    pub static_strength_mpa: Option<f64>,
    /// Strain rate used.
    pub strain_rate: RateMeasure,
    /// Dynamic strength used.
    pub strength: StrengthMeasure,
    /// Largest refinement iterations.
    #[schemars(range(min = 1, max = 10000))]
    pub max_iterations: u64,
}

impl Default for RdifParams {
    fn default() -> Self {
        RdifParams {
            static_strength_mpa: None,
            strain_rate: RateMeasure::Mean3Wave,
            strength: StrengthMeasure::Peak3Wave,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

impl Validate for RdifParams {}

/// One test of the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RdifPoint {
    /// Label (the matrix values of the test, e.g. `gas_pressure_mpa=0.3`).
    pub label: String,
    /// Strain rate, 1/s.
    pub strain_rate_per_s: f64,
    /// Dynamic strength σ_d, Pa.
    pub dynamic_strength_pa: f64,
    /// σ_d/σ_s.
    pub rdif: f64,
    /// Fitted RDIF at this rate (None without a fit).
    pub fitted_rdif: Option<f64>,
    /// Measured minus fitted RDIF (None without a fit).
    pub residual: Option<f64>,
}

/// The fitted law `RDIF = 1 + k·ε̇^m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RdifFit {
    /// k, s^m (ε̇ in 1/s).
    pub k: f64,
    /// m, 1.
    pub m: f64,
    /// Standard error of k (None with two tests: no degrees of freedom).
    pub k_std_error: Option<f64>,
    /// Standard error of m (None with two tests).
    pub m_std_error: Option<f64>,
    /// 1 − SS_res/SS_tot on RDIF (None when every RDIF is the same).
    pub r2: Option<f64>,
    /// Root mean square residual of RDIF.
    pub rmse: f64,
    /// k of the log-linear start.
    pub start_k: f64,
    /// m of the log-linear start.
    pub start_m: f64,
    /// Refinement iterations taken.
    pub iterations: u64,
    /// Whether the refinement met its step tolerance.
    pub converged: bool,
}

/// Output of `shpb.rdif`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RdifResult {
    /// Static strength σ_s, Pa.
    pub static_strength_pa: f64,
    /// Where σ_s came from.
    pub static_source: String,
    /// The tests, in input order.
    pub points: Vec<RdifPoint>,
    /// The fit (None when ill-posed: see `notes`).
    pub fit: Option<RdifFit>,
    /// Why there is no fit, and other warnings.
    pub notes: Vec<String>,
}

/// Why the RDIF could not be computed at all.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RdifError {
    /// A parameter is out of range.
    #[error("invalid parameter {0}")]
    Param(#[from] ParamError),
    /// A value is missing, non-finite or non-positive.
    #[error("bad input: {0}")]
    BadInput(String),
}

/// Strain rate and strength of each processed test, by the params' measures.
pub fn rate_points(
    params: &RdifParams,
    tests: &[(String, ProcessedTest)],
) -> Vec<(String, f64, f64)> {
    tests
        .iter()
        .map(|(l, t)| {
            let s = &t.summary;
            let rate = match params.strain_rate {
                RateMeasure::Mean3Wave => s.mean_strain_rate_per_s,
                RateMeasure::Mean2Wave => s.mean_strain_rate_2wave_per_s,
            };
            let sigma = match params.strength {
                StrengthMeasure::Peak3Wave => s.peak_stress_pa,
                StrengthMeasure::Peak2Wave => s.peak_stress_2wave_pa,
            };
            (l.clone(), rate, sigma)
        })
        .collect()
}

/// RDIF of processed tests against a static strength (Pa), with the fit;
/// tests that did not load their specimen to failure are left out with a
/// note ([`ProcessedTest::loaded_to_failure`]).
pub fn rdif(
    params: &RdifParams,
    tests: &[(String, ProcessedTest)],
    static_strength_pa: f64,
    static_source: &str,
) -> Result<RdifResult, RdifError> {
    params.validate()?;
    // A specimen that rebounded whole has no dynamic strength at a rate: its
    // peak is the largest stress the pulse reached.
    let mut notes = Vec::new();
    let mut broken = Vec::new();
    for ((l, rate, sigma), (_, t)) in rate_points(params, tests).into_iter().zip(tests) {
        if rate > 0.0 && !t.loaded_to_failure() {
            notes.push(format!(
                "{l}: the stress fell from its peak of {:.1} MPa with the strain (an elastic unloading): the specimen rebounded whole (not loaded to failure), so the test is left out of the fit",
                sigma * 1e-6
            ));
        } else {
            broken.push((l, rate, sigma));
        }
    }
    if broken.is_empty() && static_strength_pa.is_finite() && static_strength_pa > 0.0 {
        notes.push("no test loaded its specimen to failure: no RDIF to fit".into());
        return Ok(RdifResult {
            static_strength_pa,
            static_source: static_source.to_string(),
            points: Vec::new(),
            fit: None,
            notes,
        });
    }
    let mut out = fit_rdif(
        &broken,
        static_strength_pa,
        static_source,
        params.max_iterations,
    )?;
    notes.append(&mut out.notes);
    out.notes = notes;
    Ok(out)
}

/// RDIF of (label, strain rate 1/s, dynamic strength Pa) points and the fit.
pub fn fit_rdif(
    points: &[(String, f64, f64)],
    static_strength_pa: f64,
    static_source: &str,
    max_iterations: u64,
) -> Result<RdifResult, RdifError> {
    if !(static_strength_pa.is_finite() && static_strength_pa > 0.0) {
        return Err(RdifError::BadInput(format!(
            "static strength must be positive and finite, got {static_strength_pa} Pa"
        )));
    }
    if points.is_empty() {
        return Err(RdifError::BadInput("no tests to fit".into()));
    }
    for (l, rate, sigma) in points {
        if !rate.is_finite() {
            return Err(RdifError::BadInput(format!(
                "{l}: strain rate must be finite, got {rate} 1/s"
            )));
        }
        if !(sigma.is_finite() && *sigma > 0.0) {
            return Err(RdifError::BadInput(format!(
                "{l}: dynamic strength must be positive and finite, got {sigma} Pa"
            )));
        }
    }
    // A test whose mean strain rate around its peak is not positive did not
    // load its specimen to failure (an unbroken specimen rebounds at its
    // peak): it has no dynamic strength at a rate to fit.
    let mut notes = Vec::new();
    let (points, left): (Vec<_>, Vec<_>) = points.iter().cloned().partition(|p| p.1 > 0.0);
    for (l, rate, sigma) in &left {
        notes.push(format!(
            "{l}: mean strain rate {rate:.2} 1/s at a peak of {:.1} MPa: the specimen was not loaded to failure (it rebounds at its peak), so the test is left out of the fit",
            sigma * 1e-6
        ));
    }
    let points = &points[..];
    let x: Vec<f64> = points.iter().map(|p| p.1).collect();
    let y: Vec<f64> = points.iter().map(|p| p.2 / static_strength_pa).collect();
    let fit = match start(&x, &y) {
        Err(why) => {
            notes.push(why);
            None
        }
        Ok((k0, m0)) => refine(&x, &y, k0, m0, max_iterations, &mut notes),
    };
    let pts = points
        .iter()
        .zip(&y)
        .map(|((l, rate, sigma), r)| {
            let f = fit.as_ref().map(|f| 1.0 + f.k * rate.powf(f.m));
            RdifPoint {
                label: l.clone(),
                strain_rate_per_s: *rate,
                dynamic_strength_pa: *sigma,
                rdif: *r,
                fitted_rdif: f,
                residual: f.map(|f| r - f),
            }
        })
        .collect();
    Ok(RdifResult {
        static_strength_pa,
        static_source: static_source.to_string(),
        points: pts,
        fit,
        notes,
    })
}

/// Log-linear start over the tests with RDIF > 1: (k, m), or why not.
fn start(x: &[f64], y: &[f64]) -> Result<(f64, f64), String> {
    let usable: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(_, r)| **r > 1.0)
        .map(|(a, r)| (a.ln(), (r - 1.0).ln()))
        .collect();
    if usable.len() < 2 {
        return Err(format!(
            "no RDIF fit: {} of {} tests have RDIF > 1 and the law 1 + k·ε̇^m needs at least 2 \
             (a static strength above the dynamic ones, or too few tests)",
            usable.len(),
            x.len()
        ));
    }
    let n = usable.len() as f64;
    let mu = usable.iter().map(|p| p.0).sum::<f64>() / n;
    let mv = usable.iter().map(|p| p.1).sum::<f64>() / n;
    let suu: f64 = usable.iter().map(|p| (p.0 - mu).powi(2)).sum();
    if suu <= 1e-12 * (1.0 + mu * mu) {
        return Err(format!(
            "no RDIF fit: the {} tests with RDIF > 1 share one strain rate ({:.4} 1/s), so the exponent m is undefined (vary the impact speed)",
            usable.len(),
            mu.exp()
        ));
    }
    let suv: f64 = usable.iter().map(|p| (p.0 - mu) * (p.1 - mv)).sum();
    let m = suv / suu;
    Ok(((mv - m * mu).exp(), m))
}

/// Sum of squared residuals in scaled parameters (b = ln k + m·ln x0, m).
fn ss(u: &[f64], y: &[f64], b: f64, m: f64) -> Option<f64> {
    let mut s = 0.0;
    for (ui, yi) in u.iter().zip(y) {
        let e = b + m * ui;
        if e > 700.0 {
            return None;
        }
        s += (yi - 1.0 - e.exp()).powi(2);
    }
    Some(s)
}

/// Levenberg-Marquardt refinement in linear space from (k0, m0).
fn refine(
    x: &[f64],
    y: &[f64],
    k0: f64,
    m0: f64,
    max_it: u64,
    notes: &mut Vec<String>,
) -> Option<RdifFit> {
    let ln_x0 = x.iter().map(|v| v.ln()).sum::<f64>() / x.len() as f64;
    let u: Vec<f64> = x.iter().map(|v| v.ln() - ln_x0).collect();
    let (mut b, mut m) = (k0.ln() + m0 * ln_x0, m0);
    let Some(mut cur) = ss(&u, y, b, m) else {
        notes.push("no RDIF fit: k·ε̇^m overflows at the log-linear start".into());
        return None;
    };
    let mut lambda = 1e-3;
    let (mut it, mut converged) = (0, false);
    let normal = |b: f64, m: f64| {
        let (mut a11, mut a12, mut a22, mut g1, mut g2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (ui, yi) in u.iter().zip(y) {
            let g = (b + m * ui).exp();
            let r = yi - 1.0 - g;
            a11 += g * g;
            a12 += g * g * ui;
            a22 += g * g * ui * ui;
            g1 += g * r;
            g2 += g * ui * r;
        }
        (a11, a12, a22, g1, g2)
    };
    while it < max_it {
        it += 1;
        let (a11, a12, a22, g1, g2) = normal(b, m);
        let mut accepted = false;
        for _ in 0..30 {
            let (d11, d22) = (a11 * (1.0 + lambda), a22 * (1.0 + lambda));
            let det = d11 * d22 - a12 * a12;
            if !(det.is_finite() && det > 0.0) {
                lambda *= 10.0;
                continue;
            }
            let db = (d22 * g1 - a12 * g2) / det;
            let dm = (d11 * g2 - a12 * g1) / det;
            match ss(&u, y, b + db, m + dm) {
                Some(s) if s <= cur => {
                    b += db;
                    m += dm;
                    let small =
                        db.abs() < 1e-13 * (1.0 + b.abs()) && dm.abs() < 1e-13 * (1.0 + m.abs());
                    let flat = cur - s <= 1e-30 + 1e-15 * cur;
                    cur = s;
                    lambda = (lambda / 10.0).max(1e-12);
                    accepted = true;
                    converged = small || flat;
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        if !accepted {
            // No downhill step at any damping: a minimum to round-off.
            converged = true;
        }
        if converged {
            break;
        }
    }
    if !converged {
        notes.push(format!(
            "RDIF refinement stopped after {it} iterations without meeting its tolerance"
        ));
    }
    let n = x.len();
    let k = (b - m * ln_x0).exp();
    let my = y.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - my).powi(2)).sum();
    let r2 = (ss_tot > 1e-24 * (1.0 + my * my)).then(|| 1.0 - cur / ss_tot);
    if r2.is_none() {
        notes.push("every test has the same RDIF: R² is undefined".into());
    }
    let (mut k_se, mut m_se) = (None, None);
    if n > 2 {
        let (a11, a12, a22, _, _) = normal(b, m);
        let det = a11 * a22 - a12 * a12;
        if det > 0.0 {
            let s2 = cur / (n - 2) as f64;
            let (vb, vbm, vm) = (s2 * a22 / det, -s2 * a12 / det, s2 * a11 / det);
            let vk = k * k * (vb - 2.0 * ln_x0 * vbm + ln_x0 * ln_x0 * vm);
            k_se = Some(vk.max(0.0).sqrt());
            m_se = Some(vm.max(0.0).sqrt());
        }
    } else {
        notes.push("two tests: the fit passes through both, no standard errors".into());
    }
    let fit = RdifFit {
        k,
        m,
        k_std_error: k_se,
        m_std_error: m_se,
        r2,
        rmse: (cur / n as f64).sqrt(),
        start_k: k0,
        start_m: m0,
        iterations: it,
        converged,
    };
    let finite = [fit.k, fit.m, fit.rmse].iter().all(|v| v.is_finite())
        && fit.k_std_error.is_none_or(f64::is_finite)
        && fit.m_std_error.is_none_or(f64::is_finite);
    if finite {
        Some(fit)
    } else {
        notes
            .push("no RDIF fit: the refinement left non-finite numbers (overflow of k·ε̇^m)".into());
        None
    }
}
