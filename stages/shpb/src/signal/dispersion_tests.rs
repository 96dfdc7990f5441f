//! Tests of the Pochhammer-Chree solver and of frequency-domain propagation.

use super::*;
use crate::signal::pochhammer::{rayleigh_ratio, PHI_MAX};

fn steel_bar(diameter_m: f64) -> BarProps {
    BarProps::steel(diameter_m, 2.0)
}

/// Smooth trapezoid: raised-cosine ramps of `rise` samples, flat `flat` samples.
fn smooth_trapezoid(n: usize, start: usize, rise: usize, flat: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let i = i as f64;
            let (s, r, f) = (start as f64, rise as f64, flat as f64);
            if i < s || i > s + 2.0 * r + f {
                0.0
            } else if i < s + r {
                0.5 - 0.5 * (PI * (i - s) / r).cos()
            } else if i <= s + r + f {
                1.0
            } else {
                0.5 + 0.5 * (PI * (i - s - r - f) / r).cos()
            }
        })
        .collect()
}

#[test]
fn low_frequency_limit_is_rayleigh_love_with_fourth_order_error() {
    // c/C0 = 1 - ν²K²/4 + O(K⁴) (Love 1927, §278). The error must fall by
    // about 16 when K halves, which also proves the root is the first mode.
    let nu = 0.29;
    let err = |phi: f64| {
        let r = first_mode_ratio(phi, nu);
        let k = 2.0 * PI * phi / r;
        (r - (1.0 - nu * nu * k * k / 4.0)).abs()
    };
    let (e1, e2) = (err(0.02), err(0.01));
    assert!(e1 < 2e-6, "error {e1}");
    let order = (e1 / e2).log2();
    assert!((order - 4.0).abs() < 0.2, "observed order {order}");
    assert_eq!(first_mode_ratio(0.0, nu), 1.0);
}

#[test]
fn high_frequency_limit_approaches_the_rayleigh_speed() {
    // The first mode dips below c_R and creeps back towards it from below
    // (the classic Pochhammer-Chree curve, e.g. Graff 1975 fig. 8.5): at
    // φ = 3 it is within 0.7 % of c_R (0.3 % for ν = 0.29) and still rising.
    for nu in [0.1, 0.25, 0.29, 0.33, 0.45] {
        let table = PhaseVelocityTable::new(nu);
        let c_r = rayleigh_ratio(nu);
        let (at_max, before) = (table.ratio(PHI_MAX), table.ratio(PHI_MAX - 0.2));
        assert!(
            at_max < c_r && (c_r - at_max) / c_r < 7e-3,
            "nu {nu}: {at_max} vs {c_r}"
        );
        assert!(at_max > before, "nu {nu}: not rising towards c_R");
        assert_eq!(table.ratio(10.0), at_max);
        assert!((first_mode_ratio(10.0, nu) - at_max).abs() < 1e-10);
    }
    // Rayleigh speed for ν = 0.25: c_R/c2 = sqrt(2 - 2/sqrt(3)) = 0.919402
    // (Graff 1975, §6.3), and (C0/c2)² = 2.5.
    let exact = (2.0 - 2.0 / 3f64.sqrt()).sqrt() / 2.5f64.sqrt();
    assert!((rayleigh_ratio(0.25) - exact).abs() < 1e-13);
}

#[test]
fn table_matches_direct_solves_and_decreases() {
    for (nu, tol) in [(0.1, 1e-9), (0.29, 1e-10), (0.45, 1e-10)] {
        let table = PhaseVelocityTable::new(nu);
        let mut worst: f64 = 0.0;
        for j in 0..3000 {
            let phi = 0.000_31 + j as f64 * (PHI_MAX - 0.001) / 3000.0;
            worst = worst.max((table.ratio(phi) - first_mode_ratio(phi, nu)).abs());
        }
        assert!(worst < tol, "nu {nu}: interpolation error {worst}");
    }
    let table = PhaseVelocityTable::new(0.29);
    // φ(K) increases (positive group velocity) and c/C0 falls to its dip.
    let nodes: Vec<(f64, f64)> = table.nodes().collect();
    assert!(
        nodes.windows(2).all(|w| w[1].0 > w[0].0),
        "phi not monotonic"
    );
    let dip = nodes.iter().map(|n| n.1).fold(1.0, f64::min);
    let falling: Vec<&(f64, f64)> = nodes.iter().take_while(|n| n.1 > dip).collect();
    assert!(
        falling.windows(2).all(|w| w[1].1 < w[0].1),
        "c not falling before the dip"
    );
}

#[test]
fn phase_velocity_tends_to_c0_and_is_dispersive() {
    let bar = steel_bar(0.02);
    let c0 = bar.wave_speed_m_s();
    assert!((phase_velocity_m_s(1.0, &bar) / c0 - 1.0).abs() < 1e-9);
    let c100k = phase_velocity_m_s(100e3, &bar);
    let c300k = phase_velocity_m_s(300e3, &bar);
    assert!(c100k < c0 && c300k < c100k && c300k > rayleigh_ratio(0.29) * c0);
}

#[test]
fn forward_then_back_restores_the_pulse() {
    // 0.1 µs sampling, a 10 µs-rise pulse through 1 m of a 20 mm steel bar and
    // back. The phase factors cancel exactly; what remains is FFT rounding
    // (~1e-15 of the peak) and the dispersive ripple that left the 819 µs
    // window before the backward step, which cannot be brought back: the
    // raised-cosine edges have a spectrum falling only as f⁻³, and the last
    // 50 µs of the forward record still hold ripple of ~7e-8 of the peak.
    // Tolerance 1e-6 of the peak; the error must also be of the size of the
    // ripple that left (it is not hiding a larger fault).
    let bar = steel_bar(0.02);
    let dt = 1e-7;
    let x = smooth_trapezoid(8192, 500, 100, 800);
    let y = propagate(&x, dt, 1.0, &bar);
    let back = propagate(&y, dt, -1.0, &bar);
    let err = x
        .iter()
        .zip(&back)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let tail = y[8192 - 500..].iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(
        err < 1e-6 && err < 10.0 * tail,
        "round trip error {err}, tail {tail}"
    );
    // The forward pulse really dispersed (it is not the delayed input).
    let delay = (1.0 / bar.wave_speed_m_s() / dt).round() as usize;
    let shifted_diff = (delay..8192)
        .map(|i| (y[i] - x[i - delay]).abs())
        .fold(0.0, f64::max);
    assert!(shifted_diff > 1e-3, "no dispersion seen: {shifted_diff}");
    // A phase-only filter keeps the signal energy (Parseval) while the pulse stays in the window.
    let (ex, ey): (f64, f64) = (x.iter().map(|v| v * v).sum(), y.iter().map(|v| v * v).sum());
    assert!((ey / ex - 1.0).abs() < 1e-6, "energy ratio {}", ey / ex);
}

#[test]
fn thin_bar_is_a_pure_delay() {
    // d = 250·Δt·C0 in a 1 nm bar: f·a/C0 < 1e-6 up to Nyquist, so c = C0
    // to 1e-13 and the output is the input moved by exactly 250 samples.
    let bar = steel_bar(1e-9);
    let dt = 1e-7;
    let x = smooth_trapezoid(4096, 300, 40, 200);
    let d = 250.0 * dt * bar.wave_speed_m_s();
    let y = propagate(&x, dt, d, &bar);
    let err = (0..4096)
        .map(|i| (y[i] - if i >= 250 { x[i - 250] } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-12, "delay error {err}");
    let back = propagate(&y, dt, -d, &bar);
    assert!(x.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-12));
}

#[test]
fn degenerate_inputs_do_not_panic() {
    let bar = steel_bar(0.02);
    assert!(propagate(&[], 1e-7, 1.0, &bar).is_empty());
    assert_eq!(propagate(&[1.0, 2.0], 0.0, 1.0, &bar), vec![1.0, 2.0]);
    assert_eq!(propagate(&[1.0], 1e-7, 1.0, &bar).len(), 1);
    assert_eq!(propagate(&[1.0, 2.0], 1e-7, f64::NAN, &bar), vec![1.0, 2.0]);
    let mut odd = steel_bar(0.02);
    odd.poisson_ratio = f64::NAN;
    assert!(phase_velocity_m_s(2e5, &odd).is_finite());
}
