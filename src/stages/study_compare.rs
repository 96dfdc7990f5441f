//! `study.fidelity`: the same case at several fidelity levels, each level's
//! error against a reference level (speed against error, issue 6).
//!
//! A level is one upstream node of a fan-in slot. The bar slots `lumped`,
//! `wave` and `dem` take `shpb.process` outputs (the specimen model the
//! chain above ran), the `ucs` slot takes `dem.ucs` outputs; bar and UCS
//! levels are not mixed in one study. Levels are ordered coarse to fine by
//! slot (`lumped` < `wave` < `dem`) and, within a slot, in matrix order, so
//! list an axis's values from coarse to fine: the default reference is the
//! last level (the finest), or the level named by `reference`.
//!
//! Quantities compared:
//! - bar levels: dynamic strength σ_d (the three-wave peak stress of
//!   `shpb.process`), the absorbed energy E_a and the absorbed fraction
//!   η = E_a/E_i, from the same `energy::balance` (and params) as an
//!   `energy.balance` node;
//! - UCS levels: peak strength σ_c and Young's modulus E (0.05-0.15 % window).
//!
//! The error of a level is the signed relative error e = (x − x_ref)/|x_ref|
//! (undefined, and left out, when x_ref = 0 or a value is missing). The
//! artifact holds values and errors only, so it is deterministic; the wall
//! time of each level is joined by the report (`crate::report_build`), from
//! the compute seconds the cache keeps with every entry.

use std::sync::Arc;

use frostrock_dem::UcsResult;
use frostrock_energy::{self as energy, BalanceParams};
use frostrock_params::Validate;
use frostrock_shpb::signal::ProcessedTest;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::report::Section;
use crate::stage::{Ctx, InputSpec, Inputs, StageError, TypedStage};

/// Kind name of the stage.
pub const KIND: &str = "study.fidelity";
/// Bar slots in fidelity order (coarse to fine).
pub const BAR_SLOTS: [&str; 3] = ["lumped", "wave", "dem"];
/// The UCS slot.
pub const UCS_SLOT: &str = "ucs";

/// Params of `study.fidelity`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FidelityParams {
    /// Label of the reference level, as the report lists it
    /// (`slot: axis=value,...`, e.g. `wave: specimen_cells=200`); default
    /// empty: the last level of the finest connected slot.
    pub reference: String,
    /// Energy balance of each bar level (same params as `energy.balance`).
    pub energy: BalanceParams,
}

impl Validate for FidelityParams {}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Quantity {
    /// Short name, e.g. `dynamic strength`.
    pub name: String,
    /// Unit of the values (SI), e.g. `Pa`; `1` for a fraction.
    pub unit: String,
}

/// One fidelity level's values and errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Level {
    /// `slot: fan-in label` (see [`level_label`]).
    pub label: String,
    /// The input slot it came through.
    pub slot: String,
    /// One value per quantity, SI (None: the upstream result has none).
    pub values: Vec<Option<f64>>,
    /// Signed relative error against the reference, one per quantity
    /// (None: undefined, see the module docs).
    pub errors: Vec<Option<f64>>,
}

/// Output of `study.fidelity`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FidelityStudy {
    /// The quantities compared, in the order of each level's values.
    pub quantities: Vec<Quantity>,
    /// Label of the reference level.
    pub reference: String,
    /// The levels, coarse to fine.
    pub levels: Vec<Level>,
    /// What to know when reading the errors.
    pub notes: Vec<String>,
}

/// The label of a level: its slot and its fan-in label.
pub fn level_label(slot: &str, fan_label: &str) -> String {
    if fan_label.is_empty() {
        slot.to_string()
    } else {
        format!("{slot}: {fan_label}")
    }
}

/// Signed relative error (x − r)/|r|; None when undefined.
pub fn relative_error(x: Option<f64>, r: Option<f64>) -> Option<f64> {
    let (x, r) = (x?, r?);
    let e = (x - r) / r.abs();
    (r != 0.0 && e.is_finite()).then_some(e)
}

/// Compare levels (label, slot, values) against the reference: errors of
/// every quantity. `reference` empty picks the last level.
pub fn compare(
    quantities: Vec<Quantity>,
    levels: Vec<(String, String, Vec<Option<f64>>)>,
    reference: &str,
) -> Result<FidelityStudy, String> {
    if levels.is_empty() {
        return Err(
            "no levels: connect at least one of the inputs lumped, wave, dem or ucs".into(),
        );
    }
    let ri = if reference.is_empty() {
        levels.len() - 1
    } else {
        levels
            .iter()
            .position(|l| l.0 == reference)
            .ok_or_else(|| {
                let names: Vec<String> = levels.iter().map(|l| format!("`{}`", l.0)).collect();
                format!(
                    "reference `{reference}` is not one of the levels: {}",
                    names.join(", ")
                )
            })?
    };
    let mut notes = Vec::new();
    let refv = levels[ri].2.clone();
    for (q, r) in quantities.iter().zip(&refv) {
        match r {
            None => notes.push(format!(
                "the reference has no {}: its errors are left out",
                q.name
            )),
            Some(0.0) => notes.push(format!(
                "the reference's {} is 0: relative errors are undefined",
                q.name
            )),
            _ => {}
        }
    }
    let levels = levels
        .into_iter()
        .map(|(label, slot, values)| {
            let errors = values
                .iter()
                .zip(&refv)
                .map(|(x, r)| relative_error(*x, *r))
                .collect();
            Level {
                label,
                slot,
                values: values
                    .into_iter()
                    .map(|v| v.filter(|x| x.is_finite()))
                    .collect(),
                errors,
            }
        })
        .collect::<Vec<_>>();
    Ok(FidelityStudy {
        quantities,
        reference: levels[ri].label.clone(),
        levels,
        notes,
    })
}

fn q(name: &str, unit: &str) -> Quantity {
    Quantity {
        name: name.into(),
        unit: unit.into(),
    }
}

/// The quantities of bar levels.
pub fn bar_quantities() -> Vec<Quantity> {
    vec![
        q("dynamic strength", "Pa"),
        q("E_a", "J"),
        q("η = E_a/E_i", "1"),
    ]
}

/// The quantities of UCS levels.
pub fn ucs_quantities() -> Vec<Quantity> {
    vec![q("peak strength", "Pa"), q("E (0.05-0.15 %)", "Pa")]
}

/// A fan-in slot's items, or none when it is not connected.
fn slot<T: serde::de::DeserializeOwned + Clone + Send + Sync + 'static>(
    inputs: &Inputs,
    name: &str,
) -> Vec<(String, Arc<T>)> {
    inputs.many::<T>(name).unwrap_or_default()
}

/// `study.fidelity`.
pub struct Fidelity;

const INPUTS: &[InputSpec] = &[
    InputSpec {
        name: "lumped",
        types: &["ProcessedTest"],
        many: true,
        optional: true,
        doc: "levels run with the `lumped` specimen model (shpb.process outputs), coarsest slot",
    },
    InputSpec {
        name: "wave",
        types: &["ProcessedTest"],
        many: true,
        optional: true,
        doc: "levels run with the `wave` specimen model (shpb.process outputs)",
    },
    InputSpec {
        name: "dem",
        types: &["ProcessedTest"],
        many: true,
        optional: true,
        doc: "levels run with the DEM specimen in the bar (shpb.process outputs), finest slot",
    },
    InputSpec {
        name: "ucs",
        types: &["UcsResult"],
        many: true,
        optional: true,
        doc: "dem.ucs results at several resolutions (not mixed with bar levels)",
    },
];

impl TypedStage for Fidelity {
    const KIND: &'static str = KIND;
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "the same case at several fidelity levels: each level's relative error of dynamic strength, E_a and η (or UCS peak strength and E) against the finest; the report adds each level's wall time";
    const INPUTS: &'static [InputSpec] = INPUTS;
    type Params = FidelityParams;
    type Output = FidelityStudy;
    const OUTPUT: &'static str = "FidelityStudy";
    fn run(p: &FidelityParams, inputs: &Inputs, _: &Ctx) -> Result<FidelityStudy, StageError> {
        let mut bar = Vec::new();
        for s in BAR_SLOTS {
            for (label, t) in slot::<ProcessedTest>(inputs, s) {
                let b = energy::balance(&p.energy, &t)
                    .map_err(|e| StageError::BadInput(format!("{}: {e}", t.source)))?;
                bar.push((
                    level_label(s, &label),
                    s.to_string(),
                    vec![
                        Some(t.summary.peak_stress_pa),
                        Some(b.absorbed_j),
                        Some(b.absorbed_fraction),
                    ],
                ));
            }
        }
        let ucs: Vec<_> = slot::<UcsResult>(inputs, UCS_SLOT)
            .into_iter()
            .map(|(label, u)| {
                (
                    level_label(UCS_SLOT, &label),
                    UCS_SLOT.to_string(),
                    vec![Some(u.peak_stress_pa), u.youngs_modulus_window_pa],
                )
            })
            .collect();
        let (quantities, levels) = match (bar.is_empty(), ucs.is_empty()) {
            (false, false) => {
                return Err(StageError::BadInput(
                    "bar levels (lumped/wave/dem) and UCS levels compare different quantities: use one study for each".into(),
                ))
            }
            (true, false) => (ucs_quantities(), ucs),
            _ => (bar_quantities(), bar),
        };
        compare(quantities, levels, &p.reference).map_err(StageError::BadInput)
    }
    fn report(outputs: &[(String, Arc<FidelityStudy>)]) -> Vec<Section> {
        super::study_report::sections(outputs, &|_, _| None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lv(label: &str, v: &[f64]) -> (String, String, Vec<Option<f64>>) {
        (
            label.into(),
            "wave".into(),
            v.iter().map(|x| Some(*x)).collect(),
        )
    }

    #[test]
    fn errors_are_relative_to_the_last_level_by_default() {
        let s = compare(
            bar_quantities(),
            vec![lv("a", &[90.0, 11.0, 0.2]), lv("b", &[100.0, 10.0, 0.25])],
            "",
        )
        .unwrap();
        assert_eq!(s.reference, "b");
        let e = &s.levels[0].errors;
        assert!((e[0].unwrap() + 0.1).abs() < 1e-15);
        assert!((e[1].unwrap() - 0.1).abs() < 1e-15);
        assert!((e[2].unwrap() + 0.2).abs() < 1e-15);
        assert!(s.levels[1].errors.iter().all(|e| *e == Some(0.0)));
    }

    #[test]
    fn a_named_reference_is_used_and_an_unknown_one_is_refused() {
        let levels = vec![lv("a", &[90.0, 10.0, 0.2]), lv("b", &[100.0, 10.0, 0.25])];
        let s = compare(bar_quantities(), levels.clone(), "a").unwrap();
        assert_eq!(s.reference, "a");
        assert!((s.levels[1].errors[0].unwrap() - 10.0 / 90.0).abs() < 1e-15);
        let e = compare(bar_quantities(), levels, "c").unwrap_err();
        assert!(e.contains("`c`") && e.contains("`a`, `b`"), "{e}");
        assert!(compare(bar_quantities(), vec![], "").is_err());
    }

    #[test]
    fn missing_or_zero_references_give_no_error_and_a_note() {
        let s = compare(
            ucs_quantities(),
            vec![
                ("x".into(), "ucs".into(), vec![Some(1.0), Some(2.0)]),
                ("y".into(), "ucs".into(), vec![Some(0.0), None]),
            ],
            "",
        )
        .unwrap();
        assert_eq!(s.levels[0].errors, vec![None, None]);
        assert_eq!(s.notes.len(), 2);
        assert_eq!(relative_error(Some(1.0), Some(f64::NAN)), None);
        assert_eq!(relative_error(Some(-3.0), Some(-2.0)), Some(-0.5));
    }
}
