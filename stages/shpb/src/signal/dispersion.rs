//! Dispersion of a longitudinal pulse in an elastic bar: first-mode
//! Pochhammer-Chree phase velocity and frequency-domain propagation.
//!
//! A gauge signal measured a distance `d` from the specimen face differs from
//! the face signal not only by the delay `d/C0`: each frequency travels at its
//! own phase velocity `c(f) < C0`, so a sharp pulse grows a trailing ripple
//! (Follansbee & Frantz, J. Eng. Mater. Technol. 105 (1983) 61; Gong, Malvern
//! & Jenkins, J. Eng. Mater. Technol. 112 (1990) 309). [`propagate`] moves a
//! signal by `d` with the exact first-mode phase of each Fourier component,
//! and by `-d` undoes it.

use super::pochhammer::{first_mode_ratio, PhaseVelocityTable};
use crate::BarProps;
use rustfft::{num_complex::Complex, FftPlanner};
use std::f64::consts::PI;

/// Dimensionless frequency `φ = f·a/C0` of a bar (`a` = diameter/2).
fn phi(freq_hz: f64, bar: &BarProps) -> f64 {
    let c0 = bar.wave_speed_m_s();
    let a = 0.5 * bar.diameter_m;
    if c0.is_finite() && c0 > 0.0 && a.is_finite() && a > 0.0 {
        freq_hz.abs() * a / c0
    } else {
        0.0
    }
}

/// First-mode Pochhammer-Chree phase velocity of `bar` at `freq_hz`, m/s.
///
/// Solves the frequency equation (see [`super::pochhammer`]) directly for
/// this one frequency: roots to `|Δ(c/C0)| < 1e-14`. `c → C0` as `f → 0`
/// (Rayleigh-Love: `c/C0 ≈ 1 - ν²(ka)²/4`); towards high frequency `c` dips
/// just below the Rayleigh speed and creeps back to it; above
/// `f·a/C0 = 3` (`a/Λ ≈ 5`) it is held at its value there (see
/// [`super::pochhammer::PHI_MAX`] for the bound on that error).
/// A bar of zero or invalid diameter is non-dispersive (`c = C0`); Poisson's
/// ratio is clamped to `[0.1, 0.495]`.
pub fn phase_velocity_m_s(freq_hz: f64, bar: &BarProps) -> f64 {
    bar.wave_speed_m_s() * first_mode_ratio(phi(freq_hz, bar), bar.poisson_ratio)
}

/// Propagate `signal` (sampled every `dt_s`) a distance `distance_m` along
/// `bar`: every Fourier component is multiplied by `exp(-i·ω·d/c(f))`
/// (first-mode phase velocity, from a [`PhaseVelocityTable`] built for the
/// bar). `d > 0`: the pulse travels forward (arrives later and disperses);
/// `d < 0`: the dispersion of a travel of `|d|` is undone.
///
/// The signal is zero-padded to a power of two at least
/// `n + |d|/(0.3·C0·Δt) + 16` long (0.3·C0 bounds the slowest group velocity
/// of the first mode), so content shifted out of the record leaves it instead
/// of wrapping round; the result is cut back to the input length. The signal
/// should start and end near zero (remove the baseline first): a step at the
/// ends is a step in the padded signal too. The Nyquist bin, which cannot hold
/// a phase and stay real, is scaled by `cos(ω·d/c)`. Real in, real out.
pub fn propagate(signal: &[f64], dt_s: f64, distance_m: f64, bar: &BarProps) -> Vec<f64> {
    let table = PhaseVelocityTable::new(bar.poisson_ratio);
    propagate_with_table(signal, dt_s, distance_m, bar, &table)
}

/// [`propagate`] with a table built once by the caller (processing moves
/// three waves through two bars; the table costs a few milliseconds).
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(x > y)` is meant: it is also true when x is NaN, which must be rejected too"
)]
pub fn propagate_with_table(
    signal: &[f64],
    dt_s: f64,
    distance_m: f64,
    bar: &BarProps,
    table: &PhaseVelocityTable,
) -> Vec<f64> {
    let n = signal.len();
    let c0 = bar.wave_speed_m_s();
    if n == 0
        || distance_m == 0.0
        || !distance_m.is_finite()
        || !(dt_s > 0.0)
        || !dt_s.is_finite()
        || !(c0 > 0.0)
    {
        return signal.to_vec();
    }
    let shift_samples = (distance_m.abs() / (0.3 * c0 * dt_s)).ceil();
    // Cap the padded length at 2^26 samples: a shift beyond it has moved the
    // pulse out of any real record, and what wraps round is then noise.
    let wanted = (n as f64 + shift_samples + 16.0).min((1u64 << 26) as f64) as usize;
    let len = wanted.next_power_of_two().max(2);
    let mut buf: Vec<Complex<f64>> = signal
        .iter()
        .map(|&x| Complex::new(x, 0.0))
        .chain(std::iter::repeat_n(Complex::new(0.0, 0.0), len - n))
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(len).process(&mut buf);
    let a = 0.5 * bar.diameter_m;
    let df = 1.0 / (len as f64 * dt_s);
    let half = len / 2;
    for k in 1..=half {
        let f = k as f64 * df;
        let phi = if a > 0.0 && a.is_finite() {
            f * a / c0
        } else {
            0.0
        };
        let c = c0 * table.ratio(phi);
        let theta = 2.0 * PI * f * distance_m / c;
        if k == half {
            buf[k] *= theta.cos();
        } else {
            let rot = Complex::new(theta.cos(), -theta.sin());
            buf[k] *= rot;
            buf[len - k] *= rot.conj();
        }
    }
    planner.plan_fft_inverse(len).process(&mut buf);
    let scale = 1.0 / len as f64;
    buf[..n].iter().map(|z| z.re * scale).collect()
}

#[cfg(test)]
#[path = "dispersion_tests.rs"]
mod tests;
