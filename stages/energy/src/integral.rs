//! The wave-energy integral `E = A0·E0·C0·∫ε² dt` on sampled strain.
//!
//! Two rules, both exact for a stated class of signals:
//! - [`IntegrationRule::Trapezoid`]: `Δt·Σ' ε_k²` (end samples halved).
//!   When the pulse starts and ends at zero inside the window this equals
//!   `Δt·Σ ε_k²`, which by Parseval's theorem is the exact integral of the
//!   band-limited (Shannon) reconstruction of the samples; it is also exact
//!   for `sin²` pulses spanning whole half-periods (`sin²` is a
//!   trigonometric polynomial of degree 2, integrated exactly by the
//!   trapezoid rule on ≥ 3 samples a period; Davis & Rabinowitz, *Methods of
//!   Numerical Integration*, 1984, §2.9).
//! - [`IntegrationRule::Linear`]: the exact integral of the straight lines
//!   between samples, `Σ Δt·(a² + a·b + b²)/3` per interval: exact for
//!   piecewise-linear pulses (trapezoids, triangles) with corners on samples.

use frostrock_shpb::BarProps;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// How `∫ε² dt` is taken from samples (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IntegrationRule {
    /// Trapezoid rule on ε²: exact for the band-limited reconstruction.
    Trapezoid,
    /// Exact integral of the piecewise-linear interpolant of ε.
    Linear,
}

/// `∫ε² dt` over consecutive samples `a`, `b` spaced `dt`.
fn interval(rule: IntegrationRule, a: f64, b: f64, dt: f64) -> f64 {
    match rule {
        IntegrationRule::Trapezoid => 0.5 * dt * (a * a + b * b),
        IntegrationRule::Linear => dt * (a * a + a * b + b * b) / 3.0,
    }
}

/// The bar a strain pulse travels in, as its energy sees it: area A0,
/// modulus E0 and wave speed C0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveBar {
    /// Cross-section area A0, m².
    pub area_m2: f64,
    /// Young's modulus E0, Pa.
    pub modulus_pa: f64,
    /// Wave speed C0, m/s.
    pub wave_speed_m_s: f64,
}

impl WaveBar {
    /// The area, modulus and wave speed of `bar`.
    pub fn of(bar: &BarProps) -> Self {
        WaveBar {
            area_m2: bar.area_m2(),
            modulus_pa: bar.modulus_pa,
            wave_speed_m_s: bar.wave_speed_m_s(),
        }
    }

    /// `A0·E0·C0`, the energy per unit `∫ε² dt`, W.
    fn energy_factor(&self) -> f64 {
        self.area_m2 * self.modulus_pa * self.wave_speed_m_s
    }
}

/// Energy carried by the strain pulse `strain` (sampled every `dt_s`)
/// through `bar`: `A0·E0·C0·∫ε² dt`, J.
pub fn wave_energy_j(strain: &[f64], dt_s: f64, bar: WaveBar, rule: IntegrationRule) -> f64 {
    let integral: f64 = strain
        .windows(2)
        .map(|w| interval(rule, w[0], w[1], dt_s))
        .sum();
    bar.energy_factor() * integral
}

/// Running energy `A0·E0·C0·∫₀ᵗ ε² dt` through `bar` at every sample (0 at
/// the first), J.
pub fn cumulative_energy_j(
    strain: &[f64],
    dt_s: f64,
    bar: WaveBar,
    rule: IntegrationRule,
) -> Vec<f64> {
    let k = bar.energy_factor();
    let mut acc = 0.0;
    let mut out = Vec::with_capacity(strain.len());
    for (i, &b) in strain.iter().enumerate() {
        if i > 0 {
            acc += interval(rule, strain[i - 1], b, dt_s);
        }
        out.push(k * acc);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A bar with A0·E0·C0 = 1: the energy is `∫ε² dt` itself.
    const UNIT_BAR: WaveBar = WaveBar {
        area_m2: 1.0,
        modulus_pa: 1.0,
        wave_speed_m_s: 1.0,
    };

    #[test]
    fn half_sine_is_exact_with_the_trapezoid_rule() {
        // ε = ε0·sin(πt/T) on [0, T]: ∫ε² dt = ε0²·T/2 exactly. 41 samples
        // (not a fine grid: exactness is the point, not convergence).
        let (e0, t, n) = (3e-4, 100e-6, 40);
        let dt = t / n as f64;
        let x: Vec<f64> = (0..=n)
            .map(|k| e0 * (PI * k as f64 / n as f64).sin())
            .collect();
        let (a, e, c) = (3.1e-4, 210e9, 5190.0);
        let bar = WaveBar {
            area_m2: a,
            modulus_pa: e,
            wave_speed_m_s: c,
        };
        let exact = a * e * c * e0 * e0 * t / 2.0;
        let got = wave_energy_j(&x, dt, bar, IntegrationRule::Trapezoid);
        assert!(
            (got / exact - 1.0).abs() < 1e-9,
            "relative error {}",
            got / exact - 1.0
        );
        // The linear rule is only second order here: it must NOT be exact.
        let lin = wave_energy_j(&x, dt, bar, IntegrationRule::Linear);
        assert!((lin / exact - 1.0).abs() > 1e-5);
    }

    #[test]
    fn trapezoid_pulse_is_exact_with_the_linear_rule() {
        // Rise τ_r, plateau τ_p, fall τ_f, height h: ∫ε² = h²(τ_r/3 + τ_p + τ_f/3).
        let dt = 0.5e-6;
        let (nr, np, nf, h) = (20usize, 150usize, 30usize, 4e-4);
        let mut x = vec![0.0; 10];
        x.extend((0..nr).map(|k| h * k as f64 / nr as f64));
        x.extend(std::iter::repeat_n(h, np));
        x.extend((0..=nf).map(|k| h * (1.0 - k as f64 / nf as f64)));
        x.extend(vec![0.0; 10]);
        // Corners on samples: the rise runs from index 10 (0) to 10+nr (h),
        // the plateau to 10+nr+np (the fall's first sample is h again), the
        // fall to 10+nr+np+nf (0).
        let (tr, tp, tf) = (nr as f64 * dt, np as f64 * dt, nf as f64 * dt);
        let exact = h * h * (tr / 3.0 + tp + tf / 3.0);
        let got = wave_energy_j(&x, dt, UNIT_BAR, IntegrationRule::Linear);
        assert!(
            (got / exact - 1.0).abs() < 1e-9,
            "relative error {}",
            got / exact - 1.0
        );
        let cum = cumulative_energy_j(&x, dt, UNIT_BAR, IntegrationRule::Linear);
        assert!((cum.last().unwrap() / got - 1.0).abs() < 1e-12 && cum[0] == 0.0);
    }
}
