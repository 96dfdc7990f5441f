//! `dem.calibrate`: find the moduli and bond strengths that give a target
//! peak strength and Young's modulus, by a secant iteration in log space on two
//! scale factors, exposed as a step function so that the runner can cache
//! each trial as a node (a rerun of a finished calibration costs nothing).
//!
//! Variables: s_E multiplies every contact and bond modulus (E of a bonded
//! assembly is proportional to it at fixed geometry); s_σ multiplies every
//! bond tensile strength and cohesion (peak strength is nearly proportional to
//! it). Each is updated from the last two trials by the secant of
//! ln y = a + b·ln s (b clamped to [0.3, 3]; b = 1 with one trial), bounded to
//! [0.02, 50]. Converged when both errors are within the tolerance.

use crate::error::{check_range, DemError, ParamError};
use crate::material::MaterialParams;
use crate::observer::DemObserver;
use crate::particles::PairKind;
use crate::specimen::Specimen;
use crate::stages::ucs::{ucs, UcsParams, UcsResult};
use schemars::JsonSchema;
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Default tolerance on both targets (brief: within 5 %).
pub const DEFAULT_TOLERANCE: f64 = 0.05;
/// Default largest number of trials.
pub const DEFAULT_MAX_TRIALS: u64 = 12;

/// Which modulus to match.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModulusMeasure {
    /// The 0.05–0.15 % strain window (the brief's 4.0 GPa).
    Window,
    /// The tangent at 50 % of peak.
    FiftyPercent,
}

/// Parameters of `dem.calibrate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrateParams {
    /// Target peak strength, MPa (default 40.0: saturated, 20 °C). Range [0.1, 1000].
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub target_peak_mpa: f64,
    /// Target Young's modulus, GPa (default 4.0). Range [0.01, 500].
    #[schemars(range(min = 0.01, max = 500.0))]
    pub target_modulus_gpa: f64,
    /// Modulus measure (default `window`).
    pub modulus_measure: ModulusMeasure,
    /// Relative tolerance on both (default [`DEFAULT_TOLERANCE`]). Range [1e-4, 0.5].
    #[schemars(range(min = 0.0001, max = 0.5))]
    pub tolerance: f64,
    /// Largest number of trials (default [`DEFAULT_MAX_TRIALS`]). Range [1, 100].
    #[schemars(range(min = 1, max = 100))]
    pub max_trials: u64,
    /// The UCS test of each trial (its `material` is replaced by the trial's).
    pub ucs: UcsParams,
    /// Starting material; None = the specimen's.
    pub start_material: Option<MaterialParams>,
    /// Targets by state name (e.g. `dry`, `saturated`), one of which
    /// `state` picks in place of `target_peak_mpa` / `target_modulus_gpa`:
    /// lets one node expanded over a water axis (`state = "$water"`)
    /// calibrate each state to its own lab values. Empty = not used.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub targets: BTreeMap<String, StateTarget>,
    /// The key of `targets` to use; required when `targets` is given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub state: Option<String>,
}

/// The lab targets of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateTarget {
    /// Target peak strength, MPa. Range [0.1, 1000].
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub peak_mpa: f64,
    /// Target Young's modulus, GPa. Range [0.01, 500].
    #[schemars(range(min = 0.01, max = 500.0))]
    pub modulus_gpa: f64,
}

impl Default for CalibrateParams {
    fn default() -> Self {
        CalibrateParams {
            target_peak_mpa: 40.0,
            target_modulus_gpa: 4.0,
            modulus_measure: ModulusMeasure::Window,
            tolerance: DEFAULT_TOLERANCE,
            max_trials: DEFAULT_MAX_TRIALS,
            ucs: UcsParams::default(),
            start_material: None,
            targets: BTreeMap::new(),
            state: None,
        }
    }
}

impl CalibrateParams {
    /// The params with `targets[state]` moved into `target_peak_mpa` and
    /// `target_modulus_gpa` (unchanged when `targets` is empty).
    pub fn resolved(&self) -> Result<CalibrateParams, ParamError> {
        if self.targets.is_empty() {
            if let Some(s) = &self.state {
                return Err(ParamError::new(
                    "state",
                    format!("is {s:?} but no `targets` table is given to pick from"),
                ));
            }
            return Ok(self.clone());
        }
        let keys: Vec<&str> = self.targets.keys().map(String::as_str).collect();
        let Some(state) = &self.state else {
            return Err(ParamError::new(
                "state",
                format!("is required with `targets`: one of {keys:?}"),
            ));
        };
        let Some(t) = self.targets.get(state) else {
            return Err(ParamError::new(
                "state",
                format!("{state:?} is not a key of `targets` ({keys:?})"),
            ));
        };
        Ok(CalibrateParams {
            target_peak_mpa: t.peak_mpa,
            target_modulus_gpa: t.modulus_gpa,
            targets: BTreeMap::new(),
            state: None,
            ..self.clone()
        })
    }

    /// Check every range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (k, t) in &self.targets {
            check_range(&format!("targets.{k}.peak_mpa"), t.peak_mpa, 0.1, 1000.0)?;
            check_range(
                &format!("targets.{k}.modulus_gpa"),
                t.modulus_gpa,
                0.01,
                500.0,
            )?;
        }
        let r = self.resolved()?;
        if r.targets.is_empty() && !self.targets.is_empty() {
            return r.validate();
        }
        check_range("target_peak_mpa", self.target_peak_mpa, 0.1, 1000.0)?;
        check_range("target_modulus_gpa", self.target_modulus_gpa, 0.01, 500.0)?;
        check_range("tolerance", self.tolerance, 1e-4, 0.5)?;
        if !(1..=100).contains(&self.max_trials) {
            return Err(ParamError::new(
                "max_trials",
                format!("must lie in [1, 100], got {}", self.max_trials),
            ));
        }
        self.ucs
            .validate()
            .map_err(|e| ParamError::new(format!("ucs.{}", e.field), e.message))?;
        if let Some(m) = &self.start_material {
            m.validate("start_material")?;
        }
        Ok(())
    }
}

/// One finished trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Trial {
    /// Modulus scale s_E of the trial.
    pub modulus_scale: f64,
    /// Strength scale s_σ of the trial.
    pub strength_scale: f64,
    /// Peak strength measured, Pa.
    pub peak_stress_pa: f64,
    /// Modulus measured (the chosen measure), Pa; None when undefined.
    pub youngs_modulus_pa: Option<f64>,
    /// Main crack angle to the axis, degrees.
    pub main_crack_angle_deg: Option<f64>,
}

impl Trial {
    /// A trial from a UCS result.
    pub fn from_ucs(
        modulus_scale: f64,
        strength_scale: f64,
        r: &UcsResult,
        measure: ModulusMeasure,
    ) -> Self {
        Trial {
            modulus_scale,
            strength_scale,
            peak_stress_pa: r.peak_stress_pa,
            youngs_modulus_pa: match measure {
                ModulusMeasure::Window => r.youngs_modulus_window_pa,
                ModulusMeasure::FiftyPercent => r.youngs_modulus_50_pa,
            },
            main_crack_angle_deg: r.main_crack_angle_deg,
        }
    }
}

/// The calibration outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CalibrationResult {
    /// Calibrated material (the best trial's).
    pub material: MaterialParams,
    /// Its modulus scale.
    pub modulus_scale: f64,
    /// Its strength scale.
    pub strength_scale: f64,
    /// Its peak strength, Pa.
    pub peak_stress_pa: f64,
    /// Its modulus, Pa.
    pub youngs_modulus_pa: Option<f64>,
    /// Relative peak error.
    pub peak_error: f64,
    /// Relative modulus error (None when the modulus is undefined).
    pub modulus_error: Option<f64>,
    /// Whether both are within the tolerance.
    pub converged: bool,
    /// All trials in order.
    pub trials: Vec<Trial>,
    /// Notes.
    pub notes: Vec<String>,
}

/// What to do next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Next {
    /// Run a UCS trial with this material (and scales, to record in the trial).
    Run {
        /// Modulus scale.
        modulus_scale: f64,
        /// Strength scale.
        strength_scale: f64,
        /// The material for `UcsParams::material`.
        material: MaterialParams,
    },
    /// Finished (converged or out of trials: see `converged`).
    Done(CalibrationResult),
}

/// The base material scaled: moduli by `se`, bond strengths by `ss`.
pub fn scaled_material(base: &MaterialParams, se: f64, ss: f64) -> MaterialParams {
    let mut m = base.clone();
    for k in [
        PairKind::RockRock,
        PairKind::RockWater,
        PairKind::WaterWater,
    ] {
        let p = m.pair_mut(k);
        p.contact_modulus_gpa *= se;
        p.bond_modulus_gpa *= se;
        p.bond_tensile_strength_mpa *= ss;
        p.bond_cohesion_mpa *= ss;
    }
    m
}

fn errors(p: &CalibrateParams, t: &Trial) -> (f64, Option<f64>) {
    let ep = t.peak_stress_pa / (p.target_peak_mpa * 1e6) - 1.0;
    let ee = t
        .youngs_modulus_pa
        .map(|e| e / (p.target_modulus_gpa * 1e9) - 1.0);
    (ep, ee)
}

/// Secant step in log space for one variable.
fn secant(x: &[(f64, f64)], target: f64) -> f64 {
    let (x1, y1) = x[x.len() - 1];
    let b = if x.len() >= 2 {
        let (x0, y0) = x[x.len() - 2];
        let dx = x1.ln() - x0.ln();
        if dx.abs() > 1e-9 {
            ((y1.ln() - y0.ln()) / dx).clamp(0.3, 3.0)
        } else {
            1.0
        }
    } else {
        1.0
    };
    (x1.ln() + (target.ln() - y1.ln()) / b)
        .exp()
        .clamp(0.02, 50.0)
}

/// The next step of the calibration given the trials so far (see module doc).
pub fn calibrate_next(
    params: &CalibrateParams,
    base: &MaterialParams,
    history: &[Trial],
) -> Result<Next, DemError> {
    params.validate()?;
    let resolved = params.resolved()?;
    let params = &resolved;
    if history.is_empty() {
        return Ok(Next::Run {
            modulus_scale: 1.0,
            strength_scale: 1.0,
            material: base.clone(),
        });
    }
    let score = |t: &Trial| {
        let (ep, ee) = errors(params, t);
        ep.abs().max(ee.map(f64::abs).unwrap_or(f64::INFINITY))
    };
    let best = history
        .iter()
        .min_by(|a, b| score(a).total_cmp(&score(b)))
        .expect("non-empty");
    let last = history.last().expect("non-empty");
    let converged = score(best) <= params.tolerance;
    if converged || history.len() as u64 >= params.max_trials || last.youngs_modulus_pa.is_none() {
        let (ep, ee) = errors(params, best);
        let mut notes = vec![format!(
            "secant iteration in log space on modulus and strength scales; {} trials",
            history.len()
        )];
        if !converged {
            notes.push(if last.youngs_modulus_pa.is_none() {
                "stopped: the last trial's modulus is undefined (too few curve samples in the window)".into()
            } else {
                format!("not converged within {} trials; best errors: peak {:.1} %, E {:?} %", params.max_trials, 100.0 * ep, ee.map(|e| 100.0 * e))
            });
        }
        return Ok(Next::Done(CalibrationResult {
            material: scaled_material(base, best.modulus_scale, best.strength_scale),
            modulus_scale: best.modulus_scale,
            strength_scale: best.strength_scale,
            peak_stress_pa: best.peak_stress_pa,
            youngs_modulus_pa: best.youngs_modulus_pa,
            peak_error: ep,
            modulus_error: ee,
            converged,
            trials: history.to_vec(),
            notes,
        }));
    }
    let xe: Vec<(f64, f64)> = history
        .iter()
        .filter_map(|t| t.youngs_modulus_pa.map(|e| (t.modulus_scale, e)))
        .collect();
    let xs: Vec<(f64, f64)> = history
        .iter()
        .map(|t| (t.strength_scale, t.peak_stress_pa.max(1.0)))
        .collect();
    let se = secant(&xe, params.target_modulus_gpa * 1e9);
    let ss = secant(&xs, params.target_peak_mpa * 1e6);
    Ok(Next::Run {
        modulus_scale: se,
        strength_scale: ss,
        material: scaled_material(base, se, ss),
    })
}

/// The whole loop in one call (for tests and simple use): runs `dem.ucs`
/// for each trial. The runner should drive [`calibrate_next`] instead, caching each trial.
pub fn calibrate(
    params: &CalibrateParams,
    spec: &Specimen,
    obs: &mut dyn DemObserver,
) -> Result<CalibrationResult, DemError> {
    let base = params
        .start_material
        .clone()
        .unwrap_or_else(|| spec.material.clone());
    let mut history = Vec::new();
    loop {
        match calibrate_next(params, &base, &history)? {
            Next::Done(r) => return Ok(r),
            Next::Run {
                modulus_scale,
                strength_scale,
                material,
            } => {
                let up = UcsParams {
                    material: Some(material),
                    ..params.ucs.clone()
                };
                let r = ucs(&up, spec, obs)?;
                let t = Trial::from_ucs(modulus_scale, strength_scale, &r, params.modulus_measure);
                obs.sample(
                    "dem.calibrate",
                    history.len() as f64,
                    &[
                        ("peak_stress_pa", t.peak_stress_pa),
                        ("youngs_modulus_pa", t.youngs_modulus_pa.unwrap_or(0.0)),
                    ],
                );
                history.push(t);
            }
        }
    }
}

#[cfg(test)]
mod state_target_tests {
    use super::*;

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
    }
}
