//! `blast.advise`: the change of explosive charge across rock states (temperature
//! and water) that keeps the rock's energy uptake per unit volume in step with
//! what it needs to break, against a reference state, set beside the study's
//! rule of thumb (−10 °C threshold: colder, cut the charge by 15–20 %; warmer,
//! raise it by 8–10 %).
//!
//! Derivation. With the same explosive and hole geometry, the energy the
//! blast sends into a unit volume of rock is `e·Q` (Q the charge, e a
//! constant of the geometry). A share η of it is absorbed (taken from the
//! bar test at the same incident energy: η = E_a/E_i). To break the rock in
//! state s as the reference breaks, the absorbed energy per unit volume must
//! be the same multiple of the state's specific fracture-energy demand D_s:
//!
//! `η_s·e·Q_s / D_s = η_ref·e·Q_ref / D_ref  ⇒  Q_s/Q_ref = (D_s/D_ref)·(η_ref/η_s)`.
//!
//! Demand models: `energy_to_peak` (default), `D = ∫σ dε` from zero to the
//! peak of the dynamic stress-strain curve, the energy per unit volume the
//! specimen took up before it failed at that rate (measured, no modulus
//! needed); `strain_energy`, `D = σ_d²/(2·E_d)`, the uniaxial elastic
//! strain energy density at dynamic failure (the energy-based view of rock
//! failure of Xie, Ju & Li, Chin. J. Rock Mech. Eng. 24(17), 2005);
//! `strength`, `D ∝ σ_d` (powder
//! factor in proportion to strength, the common empirical rule);
//! `none`, `D` the same for every state, so the charge keeps the absorbed
//! energy per unit volume itself the same as at the reference (coupling only).
//!
//! Assumptions (stated in every output): (1) the energy per unit charge that
//! reaches the rock is the same in every state (same explosive, coupling and
//! geometry); (2) the bar's η at the chosen gas pressure stands for the
//! blast's coupling, although in a rock mass the transmitted part goes on to
//! load rock farther out instead of leaving into a steel bar; (3) the same
//! fragmentation needs the same multiple of D; (4) the bar's strain rates
//! (10²–10³ /s) are those of the rock near the hole.
//!
//! The rule of thumb is relative to a design at the threshold: factor
//! 0.80–0.85 colder than −10 °C, 1.08–1.10 warmer, 1 at it. Against a
//! reference state other than the threshold it is divided by the rule's own
//! factor at the reference (ranges combined worst case; 1 for a state on the
//! reference's side of the threshold).

use crate::error::{EnergyError, ParamError};
use frostrock_params::{check_not_blank, key, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default reference temperature, °C: the rule's threshold, so the two factors compare directly.
pub const DEFAULT_REFERENCE_TEMPERATURE_C: f64 = -10.0;
/// Default reference water state: the rule is for water-bearing rock.
pub const DEFAULT_REFERENCE_WATER: &str = "saturated";
/// The study's threshold temperature, °C.
pub const DEFAULT_THRESHOLD_C: f64 = -10.0;
/// The study's cut below the threshold, fraction [low, high].
pub const DEFAULT_RULE_CUT: [f64; 2] = [0.15, 0.20];
/// The study's raise above the threshold, fraction [low, high].
pub const DEFAULT_RULE_RAISE: [f64; 2] = [0.08, 0.10];

/// How the fracture-energy demand of a state is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DemandModel {
    /// D = ∫σ dε to the dynamic peak (default).
    EnergyToPeak,
    /// D = σ_d²/(2·E_d).
    StrainEnergy,
    /// D ∝ σ_d.
    Strength,
    /// D the same everywhere: keep the absorbed energy per volume itself.
    None,
}

/// Parameters of `blast.advise`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AdviseParams {
    /// Reference temperature, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub reference_temperature_c: f64,
    /// Reference water state.
    pub reference_water: String,
    /// Demand model.
    pub demand: DemandModel,
    /// Rule-of-thumb threshold, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub threshold_c: f64,
    /// Rule: cut below the threshold, fraction `[low, high]`, low ≤ high.
    #[schemars(inner(range(min = 0.0, max = 0.9)))]
    pub rule_cut: [f64; 2],
    /// Rule: raise above the threshold, fraction `[low, high]`, low ≤ high.
    #[schemars(inner(range(min = 0.0, max = 2.0)))]
    pub rule_raise: [f64; 2],
    /// Key of the temperature in the input labels.
    pub temperature_key: String,
    /// Key of the water state in the input labels.
    pub water_key: String,
}

impl Default for AdviseParams {
    fn default() -> Self {
        AdviseParams {
            reference_temperature_c: DEFAULT_REFERENCE_TEMPERATURE_C,
            reference_water: DEFAULT_REFERENCE_WATER.into(),
            demand: DemandModel::EnergyToPeak,
            threshold_c: DEFAULT_THRESHOLD_C,
            rule_cut: DEFAULT_RULE_CUT,
            rule_raise: DEFAULT_RULE_RAISE,
            temperature_key: "temperature_c".into(),
            water_key: "water".into(),
        }
    }
}

impl Validate for AdviseParams {
    /// Each rule range ordered (low ≤ high) and the label keys and
    /// reference water named.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        for (name, r) in [("rule_cut", self.rule_cut), ("rule_raise", self.rule_raise)] {
            if r[1] < r[0] {
                return Err(ParamError::new(
                    key(at, &format!("{name}[1]")),
                    format!("must be at least {name}[0] = {}, got {}", r[0], r[1]),
                ));
            }
        }
        check_not_blank(
            at,
            [
                ("reference_water", self.reference_water.as_str()),
                ("temperature_key", &self.temperature_key),
                ("water_key", &self.water_key),
            ],
        )
    }
}

impl AdviseParams {
    /// The rule's charge factor at a temperature, relative to a design at the threshold: [low, high].
    pub fn rule_factor(&self, temperature_c: f64) -> [f64; 2] {
        if temperature_c < self.threshold_c {
            [1.0 - self.rule_cut[1], 1.0 - self.rule_cut[0]]
        } else if temperature_c > self.threshold_c {
            [1.0 + self.rule_raise[0], 1.0 + self.rule_raise[1]]
        } else {
            [1.0, 1.0]
        }
    }
}

/// What the advice needs of one rock state (one bar test and its balance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StateInput {
    /// Label of the state.
    pub label: String,
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Water state.
    pub water: String,
    /// Dynamic strength σ_d, Pa.
    pub dynamic_strength_pa: f64,
    /// ∫σ dε from zero to the dynamic peak, J/m³ (None when the curve has none).
    pub energy_to_peak_j_m3: Option<f64>,
    /// Dynamic modulus E_d, Pa (None when processing found none).
    pub dynamic_modulus_pa: Option<f64>,
    /// Strain rate of the test, 1/s.
    pub strain_rate_per_s: f64,
    /// Incident energy E_i, J.
    pub incident_j: f64,
    /// η = E_a/E_i.
    pub absorbed_fraction: f64,
    /// E_a per specimen volume, J/m³.
    pub absorbed_per_volume_j_m3: f64,
    /// Static strength σ_s, Pa (None when not connected).
    pub static_strength_pa: Option<f64>,
    /// Whether the pulse broke the specimen. A specimen that rebounds whole
    /// returns most of the pulse: its η is the loss of an elastic bounce,
    /// not the uptake of breaking rock, so it gives no charge factor.
    pub loaded_to_failure: bool,
}

/// The advice for one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StateAdvice {
    /// The state's inputs.
    pub state: StateInput,
    /// Fracture-energy demand D (J/m³ for `energy_to_peak` and `strain_energy`; Pa for `strength`; 1 for `none`).
    pub demand: f64,
    /// D/D_ref.
    pub demand_ratio: f64,
    /// η_ref/η (None when η ≤ 0 or the specimen stayed whole in either state).
    pub coupling_ratio: Option<f64>,
    /// Q/Q_ref = (D/D_ref)·(η_ref/η) (None when `coupling_ratio` is).
    pub charge_factor: Option<f64>,
    /// σ_d/σ_s (None without a static strength).
    pub rdif: Option<f64>,
    /// The rule of thumb's factor relative to the reference, [low, high].
    pub rule_factor: [f64; 2],
    /// Whether ours lies in the rule's range (None without a factor).
    pub within_rule: Option<bool>,
    /// Where and why ours and the rule part.
    pub comment: String,
}

/// Output of `blast.advise`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BlastAdvice {
    /// Label of the reference state.
    pub reference_label: String,
    /// Demand model used.
    pub demand: DemandModel,
    /// Whether D used the dynamic modulus (false: a common modulus, D ∝ σ_d²).
    pub dynamic_modulus_used: bool,
    /// Per state, in input order.
    pub states: Vec<StateAdvice>,
    /// The assumptions behind the factors.
    pub assumptions: Vec<String>,
    /// Warnings.
    pub notes: Vec<String>,
}

/// The assumptions every advice rests on.
pub fn assumptions() -> Vec<String> {
    [
        "the energy per unit charge that reaches the rock is the same in every state (same explosive, coupling and hole geometry)",
        "the bar's η = E_a/E_i at this incident energy stands for the blast's coupling (in a rock mass the transmitted part loads rock farther out instead of leaving into a steel bar)",
        "the same fragmentation needs the same multiple of the fracture-energy demand D",
        "the bar's strain rates stand for those of the rock near the hole",
        "the rule of thumb is taken relative to a design at its threshold (factor 1 there)",
    ]
    .map(String::from)
    .to_vec()
}

/// Charge factors of `states` against the reference state.
pub fn advise(params: &AdviseParams, states: &[StateInput]) -> Result<BlastAdvice, EnergyError> {
    params.validate()?;
    let bad = |m: String| EnergyError::BadInput(m);
    for s in states {
        let finite = [
            s.temperature_c,
            s.dynamic_strength_pa,
            s.strain_rate_per_s,
            s.incident_j,
            s.absorbed_fraction,
            s.absorbed_per_volume_j_m3,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite || s.dynamic_strength_pa <= 0.0 {
            return Err(bad(format!(
                "{}: dynamic strength must be positive and every value finite",
                s.label
            )));
        }
    }
    let reference = states
        .iter()
        .position(|s| {
            s.water == params.reference_water
                && (s.temperature_c - params.reference_temperature_c).abs() < 1e-9
        })
        .ok_or_else(|| {
            let have: Vec<String> = states
                .iter()
                .map(|s| format!("{} °C {}", s.temperature_c, s.water))
                .collect();
            bad(format!(
                "the reference state ({} °C, {}) is not among the inputs: {}",
                params.reference_temperature_c,
                params.reference_water,
                have.join("; ")
            ))
        })?;
    let mut notes = Vec::new();
    let dynamic_modulus_used = states
        .iter()
        .all(|s| s.dynamic_modulus_pa.is_some_and(|e| e > 0.0));
    if params.demand == DemandModel::StrainEnergy && !dynamic_modulus_used {
        notes.push("a state has no dynamic modulus: D = σ_d²/(2·E) with one common E for all states (D ∝ σ_d²)".into());
    }
    let to_peak_used = states.iter().all(|s| {
        s.energy_to_peak_j_m3
            .is_some_and(|e| e > 0.0 && e.is_finite())
    });
    if params.demand == DemandModel::EnergyToPeak && !to_peak_used {
        return Err(bad("a state has no positive energy to peak: choose demand = \"strain_energy\" or \"strength\"".into()));
    }
    let demand_of = |s: &StateInput| match params.demand {
        DemandModel::EnergyToPeak => s.energy_to_peak_j_m3.unwrap_or(1.0),
        DemandModel::StrainEnergy => {
            let e = if dynamic_modulus_used {
                s.dynamic_modulus_pa.unwrap_or(1.0)
            } else {
                1.0
            };
            s.dynamic_strength_pa.powi(2) / (2.0 * e)
        }
        DemandModel::Strength => s.dynamic_strength_pa,
        DemandModel::None => 1.0,
    };
    let r = &states[reference];
    let (d_ref, eta_ref) = (demand_of(r), r.absorbed_fraction);
    if eta_ref <= 0.0 {
        notes.push(format!(
            "the reference {} absorbs nothing (η = {eta_ref:.4}): no charge factor is defined",
            r.label
        ));
    } else if !r.loaded_to_failure {
        notes.push(format!(
            "the pulse did not break the reference {} (it rebounded whole, η = {eta_ref:.3} is an elastic bounce): no charge factor is defined at this incident energy; take one that breaks the reference",
            r.label
        ));
    }
    let rule_ref = params.rule_factor(r.temperature_c);
    let out = states
        .iter()
        .map(|s| {
            let d = demand_of(s);
            let demand_ratio = d / d_ref;
            let coupling_ratio = (eta_ref > 0.0
                && s.absorbed_fraction > 0.0
                && r.loaded_to_failure
                && s.loaded_to_failure)
                .then(|| eta_ref / s.absorbed_fraction);
            let charge_factor = coupling_ratio.map(|c| c * demand_ratio);
            let rf = params.rule_factor(s.temperature_c);
            // Same side of the threshold as the reference: the rule gives the same charge.
            let rule_factor = if rf == rule_ref {
                [1.0, 1.0]
            } else {
                [rf[0] / rule_ref[1], rf[1] / rule_ref[0]]
            };
            let within_rule =
                charge_factor.map(|f| f >= rule_factor[0] - 1e-12 && f <= rule_factor[1] + 1e-12);
            let comment = comment(
                s,
                charge_factor,
                demand_ratio,
                coupling_ratio,
                rule_factor,
                within_rule,
                r.loaded_to_failure,
            );
            StateAdvice {
                state: s.clone(),
                demand: d,
                demand_ratio,
                coupling_ratio,
                charge_factor,
                rdif: s
                    .static_strength_pa
                    .filter(|v| *v > 0.0)
                    .map(|v| s.dynamic_strength_pa / v),
                rule_factor,
                within_rule,
                comment,
            }
        })
        .collect();
    Ok(BlastAdvice {
        reference_label: r.label.clone(),
        demand: params.demand,
        dynamic_modulus_used,
        states: out,
        assumptions: assumptions(),
        notes,
    })
}

fn comment(
    s: &StateInput,
    f: Option<f64>,
    demand: f64,
    coupling: Option<f64>,
    rule: [f64; 2],
    within: Option<bool>,
    reference_broken: bool,
) -> String {
    let (Some(f), Some(c)) = (f, coupling) else {
        if !s.loaded_to_failure {
            return format!(
                "the pulse did not break this specimen (it rebounded whole, η = {:.3} is an elastic bounce): no charge factor at this incident energy",
                s.absorbed_fraction
            );
        }
        if !reference_broken {
            return "the reference stayed whole at this incident energy: no charge factor".into();
        }
        return format!(
            "η = {:.4}: the state absorbs nothing in the bar, so no charge keeps its uptake",
            s.absorbed_fraction
        );
    };
    if within == Some(true) {
        return "within the rule of thumb".into();
    }
    let side = if f > rule[1] { "above" } else { "below" };
    let mut why = format!(
        "×{f:.3} is {side} the rule's ×{:.3}–{:.3}: demand ×{demand:.3} (strength and stiffness), coupling ×{c:.3} (η_ref/η)",
        rule[0], rule[1]
    );
    if side == "above" && demand > 1.0 {
        why.push_str("; the stronger rock needs more energy to break than its better uptake saves, where the rule counts on frozen rock breaking more easily (brittleness, which a strength-based demand does not carry)");
    } else if side == "below" && demand < 1.0 {
        why.push_str("; the weaker rock needs less energy than the rule allows for");
    } else if side == "above" {
        why.push_str("; the rock takes up a smaller share of the incident energy here (lower η)");
    } else {
        why.push_str("; the rock takes up a larger share of the incident energy here (higher η)");
    }
    why
}
