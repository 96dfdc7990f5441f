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
//!
//! `vary = "water_weakening"` instead fits the water weakening factor w of
//! the rock-rock bonds (`MaterialParams::water_weakening.factor`) to the
//! target peak with the moduli and strengths held: the secant on
//! ln peak = a + b·ln w, w in [0.01, 1]; the modulus is reported, not
//! targeted (the lab's E is the same with and without water). This is how
//! the saturated state at 20 °C fixes w on the skeleton the dry state was
//! calibrated on.

use crate::error::{DemError, ParamError};
use crate::material::MaterialParams;
use crate::observer::DemObserver;
use crate::particles::PairKind;
use crate::procedures::ucs::{ucs, UcsParams, UcsResult};
use crate::specimen::Specimen;
use frostrock_params::{key, Validate};
use schemars::JsonSchema;
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Default tolerance on both targets (brief: within 5 %).
pub const DEFAULT_TOLERANCE: f64 = 0.05;
/// Default largest number of trials.
pub const DEFAULT_MAX_TRIALS: u64 = 12;

/// What a calibration varies.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Vary {
    /// Every modulus (s_E) and every bond strength (s_σ), including the ice's.
    #[default]
    ModuliAndStrengths,
    /// The water weakening factor w alone (the target peak only).
    WaterWeakening,
}

/// What to do when `targets` has no row for `state`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MissingTarget {
    /// A parameter error naming `state`.
    #[default]
    Error,
    /// No trial: the result says the state has no lab target and returns
    /// the starting material (for a per-state sweep over states the lab did
    /// not all test).
    Skip,
}

/// Which modulus to match.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModulusMeasure {
    /// The 0.05–0.15 % strain window (the brief's 4.0 GPa).
    Window,
    /// The tangent at 50 % of peak.
    FiftyPercent,
}

impl ModulusMeasure {
    /// This measure of a uniaxial test's Young's modulus, Pa (None when
    /// the test did not give it).
    pub fn of(self, r: &UcsResult) -> Option<f64> {
        match self {
            ModulusMeasure::Window => r.youngs_modulus_window_pa,
            ModulusMeasure::FiftyPercent => r.youngs_modulus_50_pa,
        }
    }
}

/// Parameters of `dem.calibrate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrateParams {
    /// Target peak strength, MPa (by default the saturated rock's at 20 °C).
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub target_peak_mpa: f64,
    /// Target Young's modulus, GPa.
    #[schemars(range(min = 0.01, max = 500.0))]
    pub target_modulus_gpa: f64,
    /// Modulus measure.
    pub modulus_measure: ModulusMeasure,
    /// Relative tolerance on both.
    #[schemars(range(min = 0.0001, max = 0.5))]
    pub tolerance: f64,
    /// Largest number of trials.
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
    /// What to vary.
    #[serde(default, skip_serializing_if = "is_default")]
    pub vary: Vary,
    /// When `targets` has no row for `state`.
    #[serde(default, skip_serializing_if = "is_default")]
    pub missing_target: MissingTarget,
    /// Whether every step is run. `false`: when `max_trials` trials miss the
    /// tolerance, the next secant step's scales are reported as an estimate
    /// (`CalibrationResult::estimated`) instead of being run. With
    /// `max_trials = 1` a fit then costs one UCS run; for a diagnostic fit
    /// whose material nothing downstream uses (the study's per-state fits).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub verify: bool,
}

fn is_true(x: &bool) -> bool {
    *x
}

fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

/// The lab targets of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateTarget {
    /// Target peak strength, MPa.
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub peak_mpa: f64,
    /// Target Young's modulus, GPa.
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
            vary: Vary::default(),
            missing_target: MissingTarget::default(),
            verify: true,
        }
    }
}

impl CalibrateParams {
    /// Whether `targets` is given, `state` names no row of it and
    /// `missing_target = "skip"`: the calibration has nothing to fit.
    pub fn has_no_target(&self) -> bool {
        self.missing_target == MissingTarget::Skip
            && !self.targets.is_empty()
            && self
                .state
                .as_ref()
                .is_some_and(|s| !self.targets.contains_key(s))
    }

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
            if self.missing_target == MissingTarget::Skip {
                return Ok(CalibrateParams {
                    targets: BTreeMap::new(),
                    state: None,
                    ..self.clone()
                });
            }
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
}

impl Validate for CalibrateParams {
    /// `state` picks a row of `targets` (see [`CalibrateParams::resolved`]).
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        self.resolved()
            .map(|_| ())
            .map_err(|e| ParamError::new(key(at, &e.field), e.message))
    }
}

/// One finished trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Trial {
    /// Modulus scale s_E of the trial (1 when only w varies).
    pub modulus_scale: f64,
    /// Strength scale s_σ of the trial, or the water weakening factor w
    /// when `vary = "water_weakening"`.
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
            youngs_modulus_pa: measure.of(r),
            main_crack_angle_deg: r.main_crack_angle_deg,
        }
    }
}

/// The calibration outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CalibrationResult {
    /// Calibrated material (the best trial's; the estimate's when
    /// `estimated`).
    pub material: MaterialParams,
    /// What was varied.
    #[serde(default)]
    pub vary: Vary,
    /// The fitted water weakening factor (`vary = "water_weakening"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub water_weakening_factor: Option<f64>,
    /// False when the state had no lab target (`missing_target = "skip"`):
    /// nothing was fitted.
    #[serde(default = "yes")]
    pub has_target: bool,
    /// Its modulus scale.
    pub modulus_scale: f64,
    /// Its strength scale.
    pub strength_scale: f64,
    /// Its peak strength, Pa (when `estimated`: the last trial's, which the
    /// estimated step corrects).
    pub peak_stress_pa: f64,
    /// Its modulus, Pa (when `estimated`: the last trial's).
    pub youngs_modulus_pa: Option<f64>,
    /// Relative peak error (of the trial `peak_stress_pa` is from).
    pub peak_error: f64,
    /// Relative modulus error (None when the modulus is undefined).
    pub modulus_error: Option<f64>,
    /// Whether both are within the tolerance in a trial that was run.
    pub converged: bool,
    /// True when the scales and the material are the next secant step
    /// after the last trial, not run (`verify = false`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub estimated: bool,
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
    // Ice is a micro-parameter of the same assembly: scaled alike, so that
    // a frozen contact is not stiffer or stronger than the calibration says.
    m.ice_modulus_gpa *= se;
    m.ice_bonds.strength_mpa *= ss;
    m.ice_bonds.adhesion_mpa *= ss;
    m
}

fn yes() -> bool {
    true
}

fn is_false(x: &bool) -> bool {
    !*x
}

/// The base material with water weakening factor `w`.
pub fn weakened_material(base: &MaterialParams, w: f64) -> MaterialParams {
    let mut m = base.clone();
    m.water_weakening.factor = w;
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
    if params.has_no_target() {
        let state = params.state.clone().unwrap_or_default();
        return Ok(Next::Done(CalibrationResult {
            material: base.clone(),
            vary: params.vary,
            water_weakening_factor: None,
            has_target: false,
            modulus_scale: 1.0,
            strength_scale: 1.0,
            peak_stress_pa: 0.0,
            youngs_modulus_pa: None,
            peak_error: 0.0,
            modulus_error: None,
            converged: false,
            estimated: false,
            trials: Vec::new(),
            notes: vec![format!(
                "no lab target for state {state:?} (targets has {:?}): nothing fitted, the starting material returned",
                params.targets.keys().collect::<Vec<_>>()
            )],
        }));
    }
    let resolved = params.resolved()?;
    let params = &resolved;
    let weakening = params.vary == Vary::WaterWeakening;
    if history.is_empty() {
        return Ok(Next::Run {
            modulus_scale: 1.0,
            strength_scale: if weakening {
                base.water_weakening.factor
            } else {
                1.0
            },
            material: base.clone(),
        });
    }
    let score = |t: &Trial| {
        let (ep, ee) = errors(params, t);
        if weakening {
            ep.abs()
        } else {
            ep.abs().max(ee.map(f64::abs).unwrap_or(f64::INFINITY))
        }
    };
    let best = history
        .iter()
        .min_by(|a, b| score(a).total_cmp(&score(b)))
        .expect("non-empty");
    let last = history.last().expect("non-empty");
    let converged = score(best) <= params.tolerance;
    let stuck = !weakening && last.youngs_modulus_pa.is_none();
    let out_of_trials = history.len() as u64 >= params.max_trials;
    if !converged && !stuck && out_of_trials && !params.verify {
        return Ok(Next::Done(estimate(params, base, history)));
    }
    if converged || out_of_trials || stuck {
        let (ep, ee) = errors(params, best);
        let mut notes = vec![if weakening {
            format!(
                "secant iteration in log space on the water weakening factor w (moduli and strengths held); {} trials; w = {:.4}",
                history.len(),
                best.strength_scale
            )
        } else {
            format!(
                "secant iteration in log space on modulus and strength scales; {} trials",
                history.len()
            )
        }];
        if !converged {
            notes.push(if stuck {
                "stopped: the last trial's modulus is undefined (too few curve samples in the window)".into()
            } else {
                format!("not converged within {} trials; best errors: peak {:.1} %, E {:?} %", params.max_trials, 100.0 * ep, ee.map(|e| 100.0 * e))
            });
        }
        let material = if weakening {
            weakened_material(base, best.strength_scale)
        } else {
            scaled_material(base, best.modulus_scale, best.strength_scale)
        };
        return Ok(Next::Done(CalibrationResult {
            material,
            vary: params.vary,
            water_weakening_factor: weakening.then_some(best.strength_scale),
            has_target: true,
            modulus_scale: if weakening { 1.0 } else { best.modulus_scale },
            strength_scale: if weakening { 1.0 } else { best.strength_scale },
            peak_stress_pa: best.peak_stress_pa,
            youngs_modulus_pa: best.youngs_modulus_pa,
            peak_error: ep,
            modulus_error: ee,
            converged,
            estimated: false,
            trials: history.to_vec(),
            notes,
        }));
    }
    let (modulus_scale, strength_scale, material) = next_step(params, base, history);
    Ok(Next::Run {
        modulus_scale,
        strength_scale,
        material,
    })
}

/// The next secant step from the trials so far: (s_E, s_σ or w, material).
/// `params` are resolved; `history` is not empty and, unless only w varies,
/// its last trial has a modulus.
fn next_step(
    params: &CalibrateParams,
    base: &MaterialParams,
    history: &[Trial],
) -> (f64, f64, MaterialParams) {
    let xs: Vec<(f64, f64)> = history
        .iter()
        .map(|t| (t.strength_scale, t.peak_stress_pa.max(1.0)))
        .collect();
    if params.vary == Vary::WaterWeakening {
        let w = secant(&xs, params.target_peak_mpa * 1e6).clamp(0.01, 1.0);
        return (1.0, w, weakened_material(base, w));
    }
    let xe: Vec<(f64, f64)> = history
        .iter()
        .filter_map(|t| t.youngs_modulus_pa.map(|e| (t.modulus_scale, e)))
        .collect();
    let se = secant(&xe, params.target_modulus_gpa * 1e9);
    let ss = secant(&xs, params.target_peak_mpa * 1e6);
    (se, ss, scaled_material(base, se, ss))
}

/// The result of a fit out of trials with `verify = false`: the next secant
/// step's scales and material, not run; the peak, modulus and errors are the
/// last trial's, the one the step corrects.
fn estimate(
    params: &CalibrateParams,
    base: &MaterialParams,
    history: &[Trial],
) -> CalibrationResult {
    let weakening = params.vary == Vary::WaterWeakening;
    let last = history.last().expect("non-empty");
    let (ep, ee) = errors(params, last);
    let (se, ss, material) = next_step(params, base, history);
    CalibrationResult {
        material,
        vary: params.vary,
        water_weakening_factor: weakening.then_some(ss),
        has_target: true,
        modulus_scale: se,
        strength_scale: if weakening { 1.0 } else { ss },
        peak_stress_pa: last.peak_stress_pa,
        youngs_modulus_pa: last.youngs_modulus_pa,
        peak_error: ep,
        modulus_error: ee,
        converged: false,
        estimated: true,
        trials: history.to_vec(),
        notes: vec![format!(
            "estimated, not run (verify = false): one secant step in log space after {} trial(s) (peak {:+.1} %, E {} against the targets); the scales are the step's, the peak and E the last trial's",
            history.len(),
            100.0 * ep,
            ee.map(|e| format!("{:+.1} %", 100.0 * e)).unwrap_or_else(|| "undefined".into()),
        )],
    }
}

/// The calibration loop from `base`: [`calibrate_next`] picks each trial,
/// `run_trial` runs its uniaxial test (given the trial's material and its
/// number from 0; the runner caches each as a `dem.ucs` node), until a
/// trial meets the targets or the trials run out.
pub fn calibrate_by<R: std::borrow::Borrow<UcsResult>, E: From<DemError>>(
    params: &CalibrateParams,
    base: &MaterialParams,
    mut run_trial: impl FnMut(MaterialParams, usize) -> Result<R, E>,
) -> Result<CalibrationResult, E> {
    let mut history: Vec<Trial> = Vec::new();
    loop {
        match calibrate_next(params, base, &history)? {
            Next::Done(r) => return Ok(r),
            Next::Run {
                modulus_scale,
                strength_scale,
                material,
            } => {
                let r = run_trial(material, history.len())?;
                history.push(Trial::from_ucs(
                    modulus_scale,
                    strength_scale,
                    r.borrow(),
                    params.modulus_measure,
                ));
            }
        }
    }
}

/// The whole loop in one call (for tests and simple use): [`calibrate_by`]
/// with each trial a plain [`ucs`] run from the specimen's material (or
/// `start_material`), each trial's peak and modulus sampled to `obs`.
pub fn calibrate(
    params: &CalibrateParams,
    spec: &Specimen,
    obs: &mut dyn DemObserver,
) -> Result<CalibrationResult, DemError> {
    let base = params
        .start_material
        .clone()
        .unwrap_or_else(|| spec.material.clone());
    calibrate_by(params, &base, |material, k| {
        let up = UcsParams {
            material: Some(material),
            ..params.ucs.clone()
        };
        let r = ucs(&up, spec, obs)?;
        let modulus = params.modulus_measure.of(&r).unwrap_or(0.0);
        obs.sample(
            "dem.calibrate",
            k as f64,
            &[
                ("peak_stress_pa", r.peak_stress_pa),
                ("youngs_modulus_pa", modulus),
            ],
        );
        Ok(r)
    })
}

#[cfg(test)]
#[path = "calibrate_tests.rs"]
mod tests;
