//! The energy density a specimen takes up to its dynamic peak: the demand
//! `blast.advise` compares states by.

/// ∫σ dε (trapezoid) of a stress-strain curve from its first sample to the
/// peak stress, J/m³ (strain 1, stress Pa; None for an empty curve or a
/// non-finite integral). The two slices are read to the shorter one's length.
pub fn energy_to_peak(strain: &[f64], stress_pa: &[f64]) -> Option<f64> {
    let (e, s) = (strain, stress_pa);
    let n = e.len().min(s.len());
    let peak = (0..n).max_by(|&a, &b| s[a].total_cmp(&s[b]))?;
    let w: f64 = (1..=peak)
        .map(|i| 0.5 * (s[i] + s[i - 1]) * (e[i] - e[i - 1]))
        .sum();
    w.is_finite().then_some(w)
}

#[cfg(test)]
mod tests {
    use super::energy_to_peak;

    #[test]
    fn a_linear_branch_stores_half_e_epsilon_squared() {
        // σ = E·ε to ε_p = 0.01, then softening that does not count: E·ε_p²/2,
        // exact for the trapezoid rule on a straight line.
        let e_pa = 4e9;
        let strain: Vec<f64> = (0..=150).map(|i| i as f64 * 1e-4).collect();
        let stress: Vec<f64> = strain
            .iter()
            .map(|&x| {
                if x <= 0.01 {
                    e_pa * x
                } else {
                    e_pa * (0.02 - x)
                }
            })
            .collect();
        let w = energy_to_peak(&strain, &stress).unwrap();
        assert!((w - 0.5 * e_pa * 1e-4).abs() < 1e-9 * w, "{w}");
        assert_eq!(energy_to_peak(&[], &[]), None);
        assert_eq!(energy_to_peak(&[0.0, f64::NAN], &[0.0, 1.0]), None);
    }
}
