//! The levels' values and their errors against the reference level.

use frostrock_dem::UcsResult;
use frostrock_energy as energy;
use frostrock_shpb::signal::ProcessedTest;

use super::types::{FidelityParams, FidelityStudy, Level, Quantity, UCS_SLOT};
use crate::error::StudyError;
use crate::labelled::Labelled;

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

/// The study of the connected levels: `bar` holds each bar slot (coarse to
/// fine) with its fan-in of processed tests, `ucs` the UCS levels. Each bar
/// level gets its energy balance with `p.energy`; bar and UCS levels are
/// not mixed.
pub fn study(
    p: &FidelityParams,
    bar: &[(&str, Labelled<ProcessedTest>)],
    ucs: &Labelled<UcsResult>,
) -> Result<FidelityStudy, StudyError> {
    let mut bar_levels = Vec::new();
    for (s, tests) in bar {
        for (label, t) in tests {
            let b = energy::balance(&p.energy, t)
                .map_err(|e| StudyError(format!("{}: {e}", t.source)))?;
            bar_levels.push((
                level_label(s, label),
                s.to_string(),
                vec![
                    Some(t.summary.peak_stress_pa),
                    Some(b.absorbed_j),
                    Some(b.absorbed_fraction),
                ],
            ));
        }
    }
    let ucs_levels: Vec<_> = ucs
        .iter()
        .map(|(label, u)| {
            (
                level_label(UCS_SLOT, label),
                UCS_SLOT.to_string(),
                vec![Some(u.peak_stress_pa), u.youngs_modulus_window_pa],
            )
        })
        .collect();
    let (quantities, levels) = match (bar_levels.is_empty(), ucs_levels.is_empty()) {
        (false, false) => {
            return Err(StudyError(
                "bar levels (lumped/wave/dem) and UCS levels compare different quantities: use one study for each".into(),
            ))
        }
        (true, false) => (ucs_quantities(), ucs_levels),
        _ => (bar_quantities(), bar_levels),
    };
    compare(quantities, levels, &p.reference).map_err(StudyError)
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
