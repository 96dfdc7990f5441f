//! RDIF fit: known k, m recovered exactly from exact points and within the
//! stated error from noisy ones; ill-posed sets give a note, never NaN.

use frostrock_shpb::rdif::{fit_rdif, RdifParams};
use frostrock_shpb::Validate;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

const SIGMA_S: f64 = 50e6;

fn points(k: f64, m: f64, rates: &[f64]) -> Vec<(String, f64, f64)> {
    rates
        .iter()
        .map(|&r| (format!("r={r}"), r, SIGMA_S * (1.0 + k * r.powf(m))))
        .collect()
}

#[test]
fn exact_points_give_k_and_m_to_round_off() {
    for (k, m) in [(0.05, 0.5), (2.0e-3, 1.1), (0.3, 0.2)] {
        let r = fit_rdif(
            &points(k, m, &[120.0, 200.0, 400.0, 600.0]),
            SIGMA_S,
            "given",
            200,
        )
        .unwrap();
        let f = r.fit.expect("a fit");
        assert!((f.k / k - 1.0).abs() < 1e-9, "k {} vs {k}", f.k);
        assert!((f.m - m).abs() < 1e-9, "m {} vs {m}", f.m);
        assert!((f.r2.unwrap() - 1.0).abs() < 1e-12);
        assert!(f.rmse < 1e-10);
        // With every RDIF > 1 the log-linear start is already exact.
        assert!((f.start_m - m).abs() < 1e-9);
        for p in &r.points {
            assert!(p.residual.unwrap().abs() < 1e-10);
        }
    }
}

#[test]
fn noisy_points_give_k_and_m_within_three_standard_errors() {
    // 1 % relative noise on σ_d, 15 tests over 100-600 1/s, 20 seeds:
    // the truth lies within 3 standard errors, and m within 0.1.
    let (k, m) = (0.05, 0.5);
    let rates: Vec<f64> = (0..15).map(|i| 100.0 + 500.0 * i as f64 / 14.0).collect();
    let noise = Normal::new(0.0, 0.01).unwrap();
    for seed in 0..20 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let pts: Vec<_> = points(k, m, &rates)
            .into_iter()
            .map(|(l, r, s)| (l, r, s * (1.0 + noise.sample(&mut rng))))
            .collect();
        let f = fit_rdif(&pts, SIGMA_S, "given", 200).unwrap().fit.unwrap();
        let (ke, me) = (f.k_std_error.unwrap(), f.m_std_error.unwrap());
        assert!(
            (f.m - m).abs() < 3.0 * me + 1e-12,
            "seed {seed}: m {} ± {me}",
            f.m
        );
        assert!(
            (f.k - k).abs() < 3.0 * ke + 1e-12,
            "seed {seed}: k {} ± {ke}",
            f.k
        );
        assert!((f.m - m).abs() < 0.1, "seed {seed}: m {}", f.m);
        assert!(f.converged && f.r2.unwrap() > 0.8);
    }
}

#[test]
fn linear_refinement_beats_the_log_start_on_noisy_data() {
    // Points near RDIF = 1 dominate the log fit; the refinement minimises
    // the linear residuals, so its SS is never above the start's.
    let pts = vec![
        ("a".to_string(), 100.0, SIGMA_S * 1.02),
        ("b".to_string(), 200.0, SIGMA_S * 1.90),
        ("c".to_string(), 400.0, SIGMA_S * 2.05),
        ("d".to_string(), 600.0, SIGMA_S * 2.40),
    ];
    let r = fit_rdif(&pts, SIGMA_S, "given", 200).unwrap();
    let f = r.fit.unwrap();
    let ss = |k: f64, m: f64| -> f64 {
        pts.iter()
            .map(|p| (p.2 / SIGMA_S - 1.0 - k * p.1.powf(m)).powi(2))
            .sum()
    };
    assert!(ss(f.k, f.m) < 0.5 * ss(f.start_k, f.start_m));
}

#[test]
fn ill_posed_sets_give_a_note_and_no_nan() {
    // All at one rate.
    let same = points(0.05, 0.5, &[300.0, 300.0, 300.0]);
    let r = fit_rdif(&same, SIGMA_S, "given", 200).unwrap();
    assert!(r.fit.is_none());
    assert!(
        r.notes[0].contains("share one strain rate"),
        "{:?}",
        r.notes
    );
    // Static strength above every dynamic one: RDIF <= 1.
    let weak = points(0.05, 0.5, &[100.0, 200.0, 400.0]);
    let r = fit_rdif(&weak, 10.0 * SIGMA_S, "given", 200).unwrap();
    assert!(r.fit.is_none());
    assert!(
        r.notes[0].contains("0 of 3 tests have RDIF > 1"),
        "{:?}",
        r.notes
    );
    assert!(r
        .points
        .iter()
        .all(|p| p.rdif < 1.0 && p.residual.is_none()));
    // One usable point.
    let one = points(0.05, 0.5, &[100.0]);
    assert!(fit_rdif(&one, SIGMA_S, "given", 200).unwrap().fit.is_none());
    // Everything serialises (no NaN anywhere).
    serde_json::to_string(&r).unwrap();
    // Bad inputs are errors.
    assert!(fit_rdif(&one, 0.0, "given", 200).is_err());
    assert!(fit_rdif(&[("x".into(), f64::NAN, 1e6)], SIGMA_S, "given", 200).is_err());
    assert!(fit_rdif(&[], SIGMA_S, "given", 200).is_err());
    assert!(RdifParams {
        static_strength_mpa: Some(-1.0),
        ..Default::default()
    }
    .validate()
    .is_err());
}

#[test]
fn two_points_fit_exactly_without_standard_errors() {
    let r = fit_rdif(&points(0.05, 0.5, &[150.0, 450.0]), SIGMA_S, "given", 200).unwrap();
    let f = r.fit.unwrap();
    assert!((f.m - 0.5).abs() < 1e-9 && f.k_std_error.is_none());
}

#[test]
fn points_below_one_enter_the_linear_refinement() {
    // One test under RDIF = 1 is left out of the start but kept in the fit.
    let mut pts = points(0.05, 0.5, &[200.0, 400.0, 600.0]);
    pts.insert(0, ("low".into(), 50.0, SIGMA_S * 0.97));
    let r = fit_rdif(&pts, SIGMA_S, "given", 200).unwrap();
    let f = r.fit.unwrap();
    assert!((f.start_m - 0.5).abs() < 1e-9);
    assert!(r.points[0].residual.unwrap() < 0.0);
    assert!(f.m != f.start_m);
}
