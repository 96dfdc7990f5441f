//! The study's lab figures that `study.summary` sets beside the pipeline's
//! results. They are params (`[nodes.<id>.params.targets]`), each defaulting
//! to the study's value, so a pipeline run against another study's lab
//! results names them in its own file.

use frostrock_params::{key, ParamError, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::rows::{FROZEN_C, WARM_C};

/// One static strength of the lab.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UcsTarget {
    /// Water state (as in the labels, e.g. `saturated`, `dry`).
    pub water: String,
    /// Temperature, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub temperature_c: f64,
    /// Uniaxial compressive strength, MPa.
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 1e4))]
    pub ucs_mpa: f64,
}

/// The strain rate the lab's bar reached at one gas pressure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RateTarget {
    /// Gas pressure of the gun, MPa.
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 100.0))]
    pub gas_pressure_mpa: f64,
    /// Mean strain rate, 1/s.
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 1e6))]
    pub strain_rate_per_s: f64,
}

/// The study's lab figures (each default is the study's value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct StudyTargets {
    /// Static strengths by water state and temperature. Default: the study's static tests,
    /// saturated 40.0 MPa at 20 °C and 58.7 MPa at −20 °C, dry 52.3 MPa at
    /// 20 °C and 57.6 MPa at −20 °C.
    pub ucs: Vec<UcsTarget>,
    /// Strain rate per gas pressure. Default: the study's bar
    /// tests, 200 1/s at 0.25 MPa, 400 1/s at 0.30 MPa, 600 1/s at 0.40 MPa.
    pub strain_rates: Vec<RateTarget>,
    /// Calibration tolerance on the static strength and modulus, %. Default
    /// 5: the study's calibration, within 5 %.
    #[schemars(extend("exclusiveMinimum" = 0.0), range(max = 100.0))]
    pub calibration_tolerance_percent: f64,
    /// Effective (liquid) porosity of the saturated rock, unfrozen and
    /// frozen, %, set beside the coldest saturated state. Default
    /// [8.59, 6.15]: the study's effective porosity, 8.59 → 6.15 %.
    #[schemars(inner(range(min = 0.01, max = 100.0)))]
    pub liquid_porosity_percent: [f64; 2],
    /// Young's modulus from the 0.05–0.15 % strain window and the scatter
    /// quoted with it, GPa. Default [4.0, 0.2]: the study's 4.0 GPa from
    /// that window (the scatter is shown, not compared).
    #[schemars(inner(range(min = 1e-3, max = 1e3)))]
    pub youngs_modulus_gpa: [f64; 2],
    /// Poisson's ratio and the scatter quoted with it. Default [0.20, 0.02]:
    /// the study's 0.20 (the scatter is shown only).
    #[schemars(inner(range(min = 1e-3, max = 0.5)))]
    pub poisson_ratio: [f64; 2],
    /// Angle of the main crack to the axis, °. Default 45: the study's
    /// static failure, one main shear crack near 45°.
    #[schemars(range(min = 0.0, max = 90.0))]
    pub main_crack_angle_deg: f64,
    /// Incident energy of the bar tests, [low, high] with low ≤ high, J
    /// (read with 10 % slack). Default [100, 300]: the study's incident
    /// energies.
    #[schemars(inner(range(min = 1e-3, max = 1e6)))]
    pub incident_energy_j: [f64; 2],
    /// Threshold of the blasting rule of thumb, °C. Default −10: the
    /// study's rule (as `blast.advise`'s `threshold_c`).
    #[schemars(range(min = -100.0, max = 100.0))]
    pub rule_threshold_c: f64,
    /// Rule of thumb: charge cut below the threshold, [low, high] with
    /// low ≤ high, %. Default [15, 20]: the study's rule (as
    /// `blast.advise`'s `rule_cut`).
    #[schemars(inner(range(min = 0.0, max = 90.0)))]
    pub rule_cut_percent: [f64; 2],
    /// Rule of thumb: charge raise above the threshold, [low, high] with
    /// low ≤ high, %. Default [8, 10]: the study's rule (as
    /// `blast.advise`'s `rule_raise`).
    #[schemars(inner(range(min = 0.0, max = 200.0)))]
    pub rule_raise_percent: [f64; 2],
}

fn ucs(water: &str, temperature_c: f64, ucs_mpa: f64) -> UcsTarget {
    UcsTarget {
        water: water.into(),
        temperature_c,
        ucs_mpa,
    }
}

fn rate(gas_pressure_mpa: f64, strain_rate_per_s: f64) -> RateTarget {
    RateTarget {
        gas_pressure_mpa,
        strain_rate_per_s,
    }
}

impl Default for StudyTargets {
    fn default() -> Self {
        StudyTargets {
            ucs: vec![
                ucs("saturated", 20.0, 40.0),
                ucs("saturated", -20.0, 58.7),
                ucs("dry", 20.0, 52.3),
                ucs("dry", -20.0, 57.6),
            ],
            strain_rates: vec![rate(0.25, 200.0), rate(0.30, 400.0), rate(0.40, 600.0)],
            calibration_tolerance_percent: 5.0,
            liquid_porosity_percent: [8.59, 6.15],
            youngs_modulus_gpa: [4.0, 0.2],
            poisson_ratio: [0.20, 0.02],
            main_crack_angle_deg: 45.0,
            incident_energy_j: [100.0, 300.0],
            rule_threshold_c: -10.0,
            rule_cut_percent: [15.0, 20.0],
            rule_raise_percent: [8.0, 10.0],
        }
    }
}

impl StudyTargets {
    /// The lab's static strength of a state, MPa.
    pub fn ucs_mpa(&self, water: &str, temperature_c: f64) -> Option<f64> {
        self.ucs
            .iter()
            .find(|u| u.water == water && u.temperature_c == temperature_c)
            .map(|u| u.ucs_mpa)
    }
    /// The lab's frozen strength gain of a water state, from [`WARM_C`] to
    /// [`FROZEN_C`], 1.
    pub fn frozen_gain(&self, water: &str) -> Option<f64> {
        Some(self.ucs_mpa(water, FROZEN_C)? / self.ucs_mpa(water, WARM_C)? - 1.0)
    }
    /// The calibration tolerance as a fraction.
    pub fn calibration_tolerance(&self) -> f64 {
        self.calibration_tolerance_percent / 100.0
    }
}

impl Validate for StudyTargets {
    /// The rule no schema range says: every [low, high] pair in order.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        for (name, r) in [
            ("incident_energy_j", self.incident_energy_j),
            ("rule_cut_percent", self.rule_cut_percent),
            ("rule_raise_percent", self.rule_raise_percent),
        ] {
            if r[1] < r[0] {
                return Err(ParamError::new(
                    key(at, &format!("{name}[1]")),
                    format!("must be at least {name}[0] = {}, got {}", r[0], r[1]),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_the_study_and_pass_their_checks() {
        let t = StudyTargets::default();
        t.validate_at("targets").unwrap();
        assert_eq!(t.ucs_mpa("saturated", -20.0), Some(58.7));
        assert_eq!(t.ucs_mpa("dry", -10.0), None);
        assert_eq!(
            format!("{:+.0} %", 100.0 * t.frozen_gain("saturated").unwrap()),
            "+47 %"
        );
        assert_eq!(
            format!("{:+.0} %", 100.0 * t.frozen_gain("dry").unwrap()),
            "+10 %"
        );
        assert_eq!(t.calibration_tolerance(), 0.05);
    }

    #[test]
    fn a_figure_out_of_range_is_named() {
        let mut t = StudyTargets::default();
        t.ucs[1].ucs_mpa = 0.0;
        assert_eq!(
            t.validate_at("targets").unwrap_err().field,
            "targets.ucs[1].ucs_mpa"
        );
        let t = StudyTargets {
            rule_cut_percent: [20.0, 15.0],
            ..StudyTargets::default()
        };
        assert_eq!(
            t.validate_at("targets").unwrap_err().field,
            "targets.rule_cut_percent[1]"
        );
    }
}
