//! `dem.calibrate`'s params by state and its unverified estimate (a child
//! module of `calibrate`, kept in its own file).

mod state_target {
    use super::super::*;

    fn with_targets() -> CalibrateParams {
        let mut p = CalibrateParams::default();
        p.targets.insert(
            "dry".into(),
            StateTarget {
                peak_mpa: 52.3,
                modulus_gpa: 4.1,
            },
        );
        p.targets.insert(
            "saturated".into(),
            StateTarget {
                peak_mpa: 40.0,
                modulus_gpa: 3.9,
            },
        );
        p
    }

    #[test]
    fn state_picks_its_targets() {
        let mut p = with_targets();
        p.state = Some("dry".into());
        let r = p.resolved().unwrap();
        assert_eq!((r.target_peak_mpa, r.target_modulus_gpa), (52.3, 4.1));
        assert!(r.targets.is_empty() && r.state.is_none());
        p.validate().unwrap();
    }

    #[test]
    fn unknown_or_missing_state_names_the_key() {
        let mut p = with_targets();
        let e = p.validate().unwrap_err();
        assert_eq!(e.field, "state");
        p.state = Some("wet".into());
        let e = p.validate().unwrap_err();
        assert!(e.field == "state" && e.message.contains("dry"), "{e:?}");
        let q = CalibrateParams {
            state: Some("dry".into()),
            ..CalibrateParams::default()
        };
        assert_eq!(q.validate().unwrap_err().field, "state");
        let mut bad = with_targets();
        bad.state = Some("dry".into());
        bad.targets.get_mut("saturated").unwrap().peak_mpa = -1.0;
        assert_eq!(
            bad.validate().unwrap_err().field,
            "targets.saturated.peak_mpa"
        );
    }

    #[test]
    fn plain_params_serialise_as_before() {
        let v = serde_json::to_value(CalibrateParams::default()).unwrap();
        assert!(v.get("targets").is_none() && v.get("state").is_none());
        // `verify = true` is the default and stays out of the cache key.
        assert!(v.get("verify").is_none());
        let unverified = CalibrateParams {
            verify: false,
            ..CalibrateParams::default()
        };
        let v = serde_json::to_value(unverified).unwrap();
        assert_eq!(v.get("verify"), Some(&serde_json::Value::Bool(false)));
    }
}

mod estimate {
    use super::super::*;

    fn trial(se: f64, ss: f64, peak_mpa: f64, e_gpa: f64) -> Trial {
        Trial {
            modulus_scale: se,
            strength_scale: ss,
            peak_stress_pa: peak_mpa * 1e6,
            youngs_modulus_pa: Some(e_gpa * 1e9),
            main_crack_angle_deg: None,
        }
    }

    fn one_trial_fit(verify: bool) -> CalibrateParams {
        CalibrateParams {
            target_peak_mpa: 40.0,
            target_modulus_gpa: 4.0,
            tolerance: 0.025,
            max_trials: 1,
            verify,
            ..CalibrateParams::default()
        }
    }

    #[test]
    fn an_unverified_fit_reports_the_step_a_verified_fit_would_run() {
        let base = MaterialParams::default();
        let history = [trial(1.0, 1.0, 36.0, 4.4)];
        // Verified, with a second trial allowed: the step it runs.
        let verified = CalibrateParams {
            max_trials: 2,
            ..one_trial_fit(true)
        };
        let Next::Run {
            modulus_scale,
            strength_scale,
            material,
        } = calibrate_next(&verified, &base, &history).unwrap()
        else {
            panic!("a verified fit at 10 % error runs a second trial");
        };
        // One trial: the secant has slope 1, so the step is target / measured.
        assert!((strength_scale - 40.0 / 36.0).abs() < 1e-12);
        assert!((modulus_scale - 4.0 / 4.4).abs() < 1e-12);
        let Next::Done(r) = calibrate_next(&one_trial_fit(false), &base, &history).unwrap() else {
            panic!("an unverified fit out of trials is done");
        };
        assert!(r.estimated && !r.converged && r.has_target);
        assert_eq!(
            (r.modulus_scale, r.strength_scale),
            (modulus_scale, strength_scale)
        );
        assert_eq!(r.material, material);
        // Peak, modulus and errors are the trial's that was run.
        assert_eq!(r.peak_stress_pa, 36e6);
        assert!((r.peak_error + 0.1).abs() < 1e-12);
        assert!((r.modulus_error.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(r.trials.len(), 1);
        // Verified and out of trials: the best trial, not converged.
        let Next::Done(v) = calibrate_next(&one_trial_fit(true), &base, &history).unwrap() else {
            panic!("out of trials");
        };
        assert!(!v.estimated && !v.converged && v.strength_scale == 1.0);
    }

    #[test]
    fn a_first_trial_within_tolerance_is_no_estimate() {
        let base = MaterialParams::default();
        let history = [trial(1.0, 1.0, 40.5, 3.95)];
        let Next::Done(r) = calibrate_next(&one_trial_fit(false), &base, &history).unwrap() else {
            panic!("converged");
        };
        assert!(r.converged && !r.estimated);
        assert_eq!((r.modulus_scale, r.strength_scale), (1.0, 1.0));
        let v = serde_json::to_value(&r).unwrap();
        assert!(v.get("estimated").is_none(), "a run fit keeps its old form");
    }

    #[test]
    fn an_unverified_water_fit_estimates_the_weakening_factor() {
        let base = MaterialParams::default();
        let p = CalibrateParams {
            vary: Vary::WaterWeakening,
            ..one_trial_fit(false)
        };
        let w0 = base.water_weakening.factor;
        let history = [trial(1.0, w0, 44.0, 4.1)];
        let Next::Done(r) = calibrate_next(&p, &base, &history).unwrap() else {
            panic!("done");
        };
        let w = (w0 * 40.0 / 44.0).clamp(0.01, 1.0);
        assert!(r.estimated);
        assert!((r.water_weakening_factor.unwrap() - w).abs() < 1e-12);
        assert!((r.material.water_weakening.factor - w).abs() < 1e-12);
        assert_eq!((r.modulus_scale, r.strength_scale), (1.0, 1.0));
    }
}
