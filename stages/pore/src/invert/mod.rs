//! `pore.invert`: T2 inversion of a CPMG echo train.
//!
//! m(t_i) = Σ_j f_j exp(−t_i/T2_j) + noise, solved for f ≥ 0 on a
//! log-spaced T2 grid by minimising ‖K f − m‖² + α‖f‖² (Tikhonov, zeroth
//! order) with Lawson–Hanson NNLS ([`nnls`]) on the SVD-compressed kernel
//! ([`kernel`]), α chosen at the S-curve heel ([`alpha`]).

pub mod alpha;
pub mod kernel;
pub mod nnls;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::echo::EchoTrain;
use crate::error::{ParamError, PoreError};
use crate::spectrum::{spectrum_stats, AlphaScan, FitReport, T2Spectrum};
use frostrock_params::{key, Validate};

/// Longest grid T2, ms.
pub const DEFAULT_T2_MAX_MS: f64 = 10_000.0;
/// Grid points.
pub const DEFAULT_GRID_POINTS: usize = 128;
/// Relative singular-value tolerance of the automatic compression rank.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-6;
/// Slope d ln χ / d ln α that defines the S-curve heel.
pub const DEFAULT_HEEL_SLOPE: f64 = 0.1;
/// α scan density, points per decade.
pub const DEFAULT_SCAN_POINTS_PER_DECADE: usize = 2;

/// Parameters of `pore.invert`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct InvertParams {
    /// Shortest T2 of the grid, ms; absent = the first echo time. Components faster than the first
    /// echo are barely constrained by the data: a grid reaching below it lets the NNLS fit the
    /// first echoes' noise with spurious fast components (about 4 % of the area for a 0.3 s decay
    /// at SNR 100 with the grid at TE/2, under 1 % at TE).
    #[schemars(range(min = 1e-3, max = 1e5))]
    pub t2_min_ms: Option<f64>,
    /// Longest T2 of the grid, ms, above `t2_min_ms`.
    #[schemars(range(min = 1e-3, max = 1e6))]
    pub t2_max_ms: f64,
    /// Number of log-spaced grid points.
    #[schemars(range(min = 8, max = 1024))]
    pub grid_points: usize,
    /// Compression rank (number of singular values kept, at most
    /// `grid_points`); absent = automatic by `rank_tolerance`.
    #[schemars(range(min = 1))]
    pub compression_rank: Option<usize>,
    /// Keep singular values ≥ this × the largest.
    #[schemars(range(min = 1e-12, max = 0.1))]
    pub rank_tolerance: f64,
    /// Fixed Tikhonov weight α (objective ‖Kf − m‖² + α‖f‖²); absent =
    /// automatic (S-curve heel).
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    pub alpha: Option<f64>,
    /// Heel slope d ln χ / d ln α.
    #[schemars(range(min = 0.01, max = 1.0))]
    pub heel_slope: f64,
    /// α scan points per decade.
    #[schemars(range(min = 1, max = 10))]
    pub scan_points_per_decade: usize,
}

impl Default for InvertParams {
    fn default() -> Self {
        Self {
            t2_min_ms: None,
            t2_max_ms: DEFAULT_T2_MAX_MS,
            grid_points: DEFAULT_GRID_POINTS,
            compression_rank: None,
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            alpha: None,
            heel_slope: DEFAULT_HEEL_SLOPE,
            scan_points_per_decade: DEFAULT_SCAN_POINTS_PER_DECADE,
        }
    }
}

impl Validate for InvertParams {
    /// The grid ordered (t2_max above t2_min) and the rank within it.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if let Some(t) = self.t2_min_ms {
            if self.t2_max_ms <= t {
                return Err(ParamError::new(
                    key(at, "t2_max_ms"),
                    format!("must exceed t2_min_ms = {t}, got {}", self.t2_max_ms),
                ));
            }
        }
        if let Some(r) = self.compression_rank {
            if r > self.grid_points {
                return Err(ParamError::new(
                    key(at, "compression_rank"),
                    format!(
                        "must be at most grid_points = {}, got {r}",
                        self.grid_points
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl InvertParams {
    /// The T2 grid, s, for a train whose first echo is at `first_echo_s`.
    pub fn grid_s(&self, first_echo_s: f64) -> Result<Vec<f64>, ParamError> {
        let min_s = self.t2_min_ms.map_or(first_echo_s, |t| t * 1e-3);
        let max_s = self.t2_max_ms * 1e-3;
        if !(min_s > 0.0) || max_s <= min_s {
            let field = if self.t2_min_ms.is_some() {
                "t2_min_ms"
            } else {
                "t2_max_ms"
            };
            return Err(ParamError::new(
                field,
                format!(
                    "the grid needs 0 < t2_min < t2_max: t2_min = {min_s} s (the first echo \
                     time unless given), t2_max = {max_s} s"
                ),
            ));
        }
        Ok(kernel::log_grid(min_s, max_s, self.grid_points))
    }
}

/// Runs `pore.invert` on `echoes`.
pub fn invert(params: &InvertParams, echoes: &EchoTrain) -> Result<T2Spectrum, PoreError> {
    params.validate()?;
    echoes.check()?;
    let t2 = params.grid_s(echoes.time_s[0])?;
    let t = &echoes.time_s;
    let m = &echoes.amplitude;
    let mut notes = Vec::new();
    let comp = kernel::compress(t, m, &t2, params.compression_rank, params.rank_tolerance);
    let (chosen, scan, how) = if comp.m_norm2 == 0.0 {
        notes.push("flat zero signal: the spectrum is zero (no liquid seen)".into());
        let pt = alpha::solve_at(
            &comp,
            params.alpha.unwrap_or(comp.s1_squared.max(1.0) * 1e-6),
            None,
        );
        (pt, Vec::new(), "zero signal: no weight needed".to_string())
    } else if let Some(a) = params.alpha {
        let pt = alpha::solve_at(&comp, a, None);
        (pt, Vec::new(), "fixed by the user".to_string())
    } else {
        let h = alpha::choose_heel(&comp, params.heel_slope, params.scan_points_per_decade);
        (h.chosen, h.scan, h.how)
    };
    if !chosen.converged {
        notes.push("NNLS reached its iteration limit before meeting the KKT conditions".into());
    }
    let f: Vec<f64> = chosen.f.iter().map(|v| v.max(0.0)).collect();
    let r = kernel::residual(t, m, &t2, &f);
    let rss: f64 = r.iter().map(|x| x * x).sum();
    let n = t.len();
    let rms = (rss / n as f64).sqrt();
    let noise = echoes.noise_std.filter(|s| *s > 0.0);
    let chi2 = noise.map(|s| rss / (s * s));
    if noise.is_none() {
        notes.push(format!(
            "no noise estimate with the echo train: χ² not given (residual RMS {rms:.4e} {})",
            echoes.signal_units
        ));
    }
    let mut stats = spectrum_stats(&t2, &f);
    let total = stats.total_area;
    if let Some(sigma) = noise {
        if total > 0.0 && total < sigma {
            notes.push(format!(
                "zero-time amplitude {total:.3e} is below the noise σ = {sigma:.3e}: no signal resolvable above the \
                 noise; log-mean, classes and peaks not given"
            ));
            stats.t2_log_mean_s = None;
            stats.classes = None;
            stats.peaks.clear();
        }
    }
    if total > 0.0 {
        let edge = f[0] + f[1] + f[f.len() - 2] + f[f.len() - 1];
        if edge > 0.01 * total {
            notes.push(format!(
                "{:.1} % of the area sits in the outermost grid bins: widen t2_min_ms/t2_max_ms",
                100.0 * edge / total
            ));
        }
        let t_first = t[0];
        let short: f64 = t2
            .iter()
            .zip(&f)
            .filter(|(x, _)| **x < t_first)
            .map(|(_, a)| a)
            .sum();
        if short > 0.01 * total {
            notes.push(format!(
                "{:.1} % of the area has T2 below the first echo time ({:.3e} s): poorly constrained",
                100.0 * short / total,
                t_first
            ));
        }
    } else if comp.m_norm2 > 0.0 {
        notes.push("no non-negative decay explains the data (e.g. pure noise or a wrongly signed train): zero spectrum".into());
    }
    Ok(T2Spectrum {
        t2_s: t2,
        amplitude: f,
        signal_units: echoes.signal_units.clone(),
        fit: Some(FitReport {
            zero_time_amplitude: total,
            residual_rms: rms,
            chi2,
            reduced_chi2: chi2.map(|c| c / n as f64),
            noise_std: noise,
            alpha: chosen.alpha,
            alpha_method: how,
            compression_rank: comp.rank,
            echo_count: n,
            alpha_scan: AlphaScan {
                alpha: scan.iter().map(|s| s.alpha).collect(),
                residual_sum_squares: scan.iter().map(|s| s.rss).collect(),
                compressed_residual_sum_squares: scan.iter().map(|s| s.rss_compressed).collect(),
            },
        }),
        stats,
        notes,
    })
}
