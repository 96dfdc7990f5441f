//! Adapter of `blast.advise`: per rock state (temperature and water, read
//! from the fan-in labels) the dynamic strength and modulus of a processed
//! test, η = E_a/E_i of its energy balance and, optionally, the static
//! strength, turned into the charge factor of `frostrock_energy::advise`
//! beside the study's −10 °C rule of thumb.

use std::sync::Arc;

use frostrock_dem::UcsResult;
use frostrock_energy::{self as energy, AdviseParams, BlastAdvice, EnergyBalance, StateInput};
use frostrock_shpb::signal::ProcessedTest;

use super::notes_block;
use crate::report::{BarChart, Block, Figure, Section, Table};
use crate::report_ctx::ReportCtx;
use crate::stage::{Ctx, InputSpec, Inputs, StageError, TypedStage};

/// `blast.advise`.
pub struct Advise;

/// The value of `key` in a fan-in label `a=1,b=x`.
pub(crate) fn label_value<'a>(label: &'a str, key: &str) -> Option<&'a str> {
    label
        .split(',')
        .filter_map(|kv| kv.split_once('='))
        .find(|(k, _)| k.trim() == key)
        .map(|(_, v)| v.trim())
}

/// ∫σ dε of the three-wave curve to its peak stress, J/m³
/// ([`frostrock_energy::energy_to_peak`]).
pub fn energy_to_peak(t: &ProcessedTest) -> Option<f64> {
    energy::energy_to_peak(&t.curves.strain_3wave, &t.curves.stress_3wave_pa)
}

/// The states from the three fan-ins, matched by label.
fn states(p: &AdviseParams, inputs: &Inputs) -> Result<Vec<StateInput>, StageError> {
    let tests = inputs.many::<ProcessedTest>("tests")?;
    let balances = inputs.many::<EnergyBalance>("balances")?;
    let statics = inputs.many::<UcsResult>("static_tests").unwrap_or_default();
    let bad = StageError::bad_input;
    tests
        .iter()
        .map(|(label, t)| {
            let b = balances
                .iter()
                .find(|(l, _)| l == label)
                .map(|(_, b)| b)
                .ok_or_else(|| bad(format!("balances: no energy balance labelled `{label}` (collect both over the same axes)")))?;
            let static_strength_pa = match statics.iter().find(|(l, _)| l == label) {
                Some((_, u)) => Some(u.peak_stress_pa),
                None if statics.is_empty() => None,
                None => return Err(bad(format!("static_tests: none labelled `{label}`"))),
            };
            let t_text = label_value(label, &p.temperature_key)
                .ok_or_else(|| bad(format!("label `{label}` has no `{}` (set temperature_key)", p.temperature_key)))?;
            let temperature_c: f64 = t_text
                .parse()
                .map_err(|_| bad(format!("label `{label}`: `{}` = `{t_text}` is not a number", p.temperature_key)))?;
            let water = label_value(label, &p.water_key)
                .ok_or_else(|| bad(format!("label `{label}` has no `{}` (set water_key)", p.water_key)))?
                .to_string();
            Ok(StateInput {
                label: label.clone(),
                temperature_c,
                water,
                dynamic_strength_pa: t.summary.peak_stress_pa,
                energy_to_peak_j_m3: energy_to_peak(t),
                dynamic_modulus_pa: t.summary.dynamic_modulus_pa,
                strain_rate_per_s: t.summary.mean_strain_rate_per_s,
                incident_j: b.incident_j,
                absorbed_fraction: b.absorbed_fraction,
                absorbed_per_volume_j_m3: b.absorbed_per_volume_j_m3,
                static_strength_pa,
                loaded_to_failure: t.loaded_to_failure(),
            })
        })
        .collect()
}

impl TypedStage for Advise {
    const KIND: &'static str = "blast.advise";
    const VERSION: &'static str = "2";
    const ABOUT: &'static str = "charge factor per rock state against a reference, Q/Q_ref = (D/D_ref)·(η_ref/η) with D the energy density to the dynamic peak, beside the study's -10 °C rule of thumb";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec {
            name: "tests",
            types: &["ProcessedTest"],
            many: true,
            optional: false,
            doc: "processed tests collected over temperature and water (σ_d, E_d, ε̇)",
        },
        InputSpec {
            name: "balances",
            types: &["EnergyBalance"],
            many: true,
            optional: false,
            doc: "their energy balances, collected over the same axes (η = E_a/E_i)",
        },
        InputSpec {
            name: "static_tests",
            types: &["UcsResult"],
            many: true,
            optional: true,
            doc: "static tests over the same axes (σ_s, for the RDIF column)",
        },
    ];
    type Params = AdviseParams;
    type Output = BlastAdvice;
    const OUTPUT: &'static str = "BlastAdvice";
    fn run(p: &AdviseParams, inputs: &Inputs, _: &Ctx) -> Result<BlastAdvice, StageError> {
        let s = states(p, inputs)?;
        energy::advise(p, &s).map_err(|e| StageError::bad_input(e.to_string()))
    }
    fn report(outputs: &[(String, Arc<BlastAdvice>)], _: &dyn ReportCtx) -> Vec<Section> {
        let mut blocks = Vec::new();
        let pct = |f: f64| format!("{:+.1} %", 100.0 * (f - 1.0));
        for (id, a) in outputs {
            let rows: Vec<_> = a
                .states
                .iter()
                .map(|s| {
                    let st = &s.state;
                    [
                        ("state", st.label.clone()),
                        ("σ_d (MPa)", format!("{:.1}", st.dynamic_strength_pa * 1e-6)),
                        (
                            "E_d (GPa)",
                            st.dynamic_modulus_pa
                                .map(|e| format!("{:.2}", e * 1e-9))
                                .unwrap_or_else(|| "–".into()),
                        ),
                        ("ε̇ (1/s)", format!("{:.0}", st.strain_rate_per_s)),
                        (
                            "∫σdε to peak (MJ/m³)",
                            st.energy_to_peak_j_m3
                                .map(|e| format!("{:.3}", e * 1e-6))
                                .unwrap_or_else(|| "–".into()),
                        ),
                        ("η", format!("{:.3}", st.absorbed_fraction)),
                        ("D/D_ref", format!("{:.3}", s.demand_ratio)),
                        (
                            "η_ref/η",
                            s.coupling_ratio
                                .map(|c| format!("{c:.3}"))
                                .unwrap_or_else(|| "–".into()),
                        ),
                        (
                            "charge Q/Q_ref",
                            s.charge_factor
                                .map(|f| format!("×{f:.3} ({})", pct(f)))
                                .unwrap_or_else(|| "–".into()),
                        ),
                        (
                            "rule of thumb",
                            format!("×{:.3}–{:.3}", s.rule_factor[0], s.rule_factor[1]),
                        ),
                        ("where they part", s.comment.clone()),
                    ]
                })
                .collect();
            blocks.push(Block::Text(format!(
                "`{id}`: reference `{}`, demand `{:?}`{}.",
                a.reference_label,
                a.demand,
                if a.dynamic_modulus_used {
                    " with each state's dynamic modulus"
                } else {
                    " with one common modulus"
                }
            )));
            blocks.push(Block::Table(Table::keyed(rows)));
            let cats: Vec<String> = a.states.iter().map(|s| s.state.label.clone()).collect();
            let pick = |f: &dyn Fn(&energy::StateAdvice) -> f64| {
                a.states.iter().map(f).collect::<Vec<f64>>()
            };
            blocks.push(Block::Figure {
                file_stem: format!("charge-{id}"),
                caption: format!("Charge factor against the reference, ours beside the rule of thumb's range ({id})"),
                figure: Figure::Bars(BarChart {
                    title: format!("Charge factor Q/Q_ref, {id}"),
                    y_label: "charge factor (1)".into(),
                    categories: cats,
                    groups: vec![
                        ("ours".into(), pick(&|s| s.charge_factor.unwrap_or(f64::NAN))),
                        ("rule, low".into(), pick(&|s| s.rule_factor[0])),
                        ("rule, high".into(), pick(&|s| s.rule_factor[1])),
                    ],
                    stacked: false,
                }),
            });
        }
        if let Some((_, a)) = outputs.first() {
            blocks.push(Block::Text(format!(
                "Assumptions:\n{}",
                a.assumptions
                    .iter()
                    .map(|s| format!("- {s}"))
                    .collect::<Vec<_>>()
                    .join("\n")
            )));
        }
        blocks.extend(notes_block(outputs.iter().map(|(id, a)| (id, &a.notes))));
        vec![Section {
            heading: "Blasting: charge against the reference state".into(),
            blocks,
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::label_value;

    #[test]
    fn label_values_are_found_by_key() {
        let l = "temperature_c=-10,water=dry";
        assert_eq!(label_value(l, "temperature_c"), Some("-10"));
        assert_eq!(label_value(l, "water"), Some("dry"));
        assert_eq!(label_value(l, "gas"), None);
    }
}
