//! Pulse detection on the incident gauge and moving waves to the specimen
//! faces.
//!
//! Pulse start: the incident pulse is compressive (positive). Let `i50` be
//! the first sample at or above half the channel's maximum. Walking back
//! from `i50`, the detection sample is the earliest of the unbroken run of
//! samples at or above the threshold `max(trigger_fraction·peak,
//! noise_sigmas·σ)`, `σ` the standard deviation of the pre-trigger samples.
//! The pre-trigger samples run from the record start to `guard` before a
//! first, rough start (the same walk at `trigger_fraction·peak` alone);
//! their mean is the baseline removed from the channel. A threshold start is
//! late by the time the pulse takes to climb to the threshold, so the pulse
//! *foot* is found by extending the line through the threshold sample and
//! the half-peak sample back to the baseline; the analysis window opens
//! there. The pulse end is the first sample after the peak back below the
//! threshold.

use super::dispersion::propagate_with_table;
use super::pochhammer::PhaseVelocityTable;
use crate::BarProps;

/// Mean and (population) standard deviation.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (0.0, 0.0);
    }
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n;
    (m, v.sqrt())
}

/// Where the incident pulse sits in its channel, in samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseSpan {
    /// First sample of the pulse above the threshold.
    pub start: usize,
    /// Foot of the rising edge (see module docs), in samples (fractional).
    pub foot: f64,
    /// First sample after the pulse (back below the threshold), or the record end.
    pub end: usize,
    /// Whether the pulse was still above threshold at the record end.
    pub truncated: bool,
    /// Baseline removed (mean of the pre-trigger samples), strain.
    pub baseline: f64,
    /// Standard deviation of the pre-trigger samples, strain.
    pub noise: f64,
    /// Number of pre-trigger samples used.
    pub pretrigger_samples: usize,
    /// Threshold used for start and end, strain above baseline.
    pub threshold: f64,
}

/// Last index `< from` whose value is below `thr`, walking back from `from`.
fn walk_back(x: &[f64], from: usize, thr: f64) -> usize {
    let mut i = from;
    while i > 0 && x[i] >= thr {
        i -= 1;
    }
    i
}

/// Detect the incident pulse (see module docs). `None` when the channel has
/// no positive pulse or no pre-trigger samples.
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > y)` is meant: it is also true when x is NaN, which must be rejected too"
)]
pub fn detect_incident(
    x: &[f64],
    trigger_fraction: f64,
    noise_sigmas: f64,
    guard: usize,
) -> Option<PulseSpan> {
    let peak0 = x.iter().cloned().fold(f64::MIN, f64::max);
    if !(peak0 > 0.0) {
        return None;
    }
    let i50 = x.iter().position(|&v| v >= 0.5 * peak0)?;
    let rough = walk_back(x, i50, trigger_fraction * peak0);
    let pre_end = rough.checked_sub(guard).filter(|&n| n >= 16)?;
    let (baseline, noise) = mean_std(&x[..pre_end]);
    let peak = peak0 - baseline;
    if !(peak > noise_sigmas * noise) {
        return None;
    }
    let thr = (trigger_fraction * peak).max(noise_sigmas * noise);
    let start = walk_back(x, i50, baseline + thr) + 1;
    let (v_thr, v50) = (x[start] - baseline, x[i50] - baseline);
    let foot = if i50 > start && v50 > v_thr {
        let slope = (v50 - v_thr) / (i50 - start) as f64;
        (start as f64 - v_thr / slope).max(pre_end as f64)
    } else {
        start as f64
    };
    let ipk = i50
        + x[i50..]
            .iter()
            .enumerate()
            .fold((0, f64::MIN), |b, (i, &v)| if v > b.1 { (i, v) } else { b })
            .0;
    let ipk = ipk.min(x.len() - 1);
    let end_rel = x[ipk..].iter().position(|&v| v - baseline < thr);
    let (end, truncated) = match end_rel {
        Some(k) => (ipk + k, false),
        None => (x.len(), true),
    };
    Some(PulseSpan {
        start,
        foot,
        end,
        truncated,
        baseline,
        noise,
        pretrigger_samples: pre_end,
        threshold: thr,
    })
}

/// Move a gauge signal a distance `d` along `bar` (`d > 0`: later, as the
/// wave travels on; `d < 0`: earlier). Without dispersion correction the
/// signal is delayed by `d/C0` with linear interpolation between samples
/// (zero outside the record); with it, every Fourier component travels at its
/// first-mode Pochhammer-Chree phase velocity ([`propagate_with_table`]).
pub fn move_wave(
    x: &[f64],
    dt: f64,
    d: f64,
    bar: &BarProps,
    table: Option<&PhaseVelocityTable>,
) -> Vec<f64> {
    if let Some(table) = table {
        return propagate_with_table(x, dt, d, bar, table);
    }
    let shift = d / bar.wave_speed_m_s() / dt; // in samples
    let n = x.len();
    (0..n)
        .map(|i| {
            let s = i as f64 - shift;
            if s < 0.0 || s > (n - 1) as f64 {
                return 0.0;
            }
            let k = s.floor() as usize;
            let w = s - k as f64;
            if k + 1 < n {
                x[k] * (1.0 - w) + x[k + 1] * w
            } else {
                x[k]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_start_baseline_and_end_of_a_trapezoid() {
        // Baseline 1e-5, noise-free ramp from sample 500 to 600, plateau to 1500, ramp down to 1600.
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let i = i as f64;
                let v = if i < 500.0 {
                    0.0
                } else if i < 600.0 {
                    (i - 500.0) / 100.0
                } else if i < 1500.0 {
                    1.0
                } else if i < 1600.0 {
                    (1600.0 - i) / 100.0
                } else {
                    0.0
                };
                1e-5 + 4e-4 * v
            })
            .collect();
        let p = detect_incident(&x, 0.055, 5.0, 20).unwrap();
        assert!((p.baseline - 1e-5).abs() < 1e-15);
        // Threshold 5.5 % of 4e-4: the ramp passes it at sample 505.5; the
        // straight ramp extends back to its true foot, sample 500.
        assert_eq!(p.start, 506);
        assert!((p.foot - 500.0).abs() < 1e-9, "foot {}", p.foot);
        assert_eq!(p.end, 1595);
        assert!(!p.truncated);
    }

    #[test]
    fn linear_shift_moves_by_the_travel_time() {
        let bar = BarProps::steel(0.02, 2.0);
        let dt = 1e-7;
        let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.01).sin()).collect();
        let d = 37.5 * dt * bar.wave_speed_m_s();
        let y = move_wave(&x, dt, d, &bar, None);
        // y[i] = x(i - 37.5): the mean of x[i-38] and x[i-37].
        assert!((y[100] - 0.5 * (x[62] + x[63])).abs() < 1e-12);
        assert_eq!(y[10], 0.0);
        let back = move_wave(&y, dt, -d, &bar, None);
        assert!((back[500] - x[500]).abs() < 1e-4);
    }
}
