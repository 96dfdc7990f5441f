//! blast.advise against hand-computed charge factors.

use frostrock_energy::{advise, AdviseParams, DemandModel, StateInput, Validate};

fn state(
    label: &str,
    t: f64,
    water: &str,
    sigma_mpa: f64,
    e_gpa: Option<f64>,
    eta: f64,
) -> StateInput {
    StateInput {
        label: label.into(),
        temperature_c: t,
        water: water.into(),
        dynamic_strength_pa: sigma_mpa * 1e6,
        energy_to_peak_j_m3: e_gpa.map(|e| (sigma_mpa * 1e6).powi(2) / (2.0 * e * 1e9)),
        dynamic_modulus_pa: e_gpa.map(|e| e * 1e9),
        strain_rate_per_s: 150.0,
        incident_j: 200.0,
        absorbed_fraction: eta,
        absorbed_per_volume_j_m3: eta * 200.0 / 2.45e-5,
        static_strength_pa: Some(50e6),
        loaded_to_failure: true,
    }
}

fn states() -> Vec<StateInput> {
    vec![
        // D = σ²/(2E): 1e16/2e10 = 5e5 J/m³.
        state("ref", -10.0, "saturated", 100.0, Some(10.0), 0.20),
        // D = 1.21e16/2.2e10 = 5.5e5 (×1.1); η_ref/η = 0.2/0.26̄ = 0.75: ×0.825.
        state("cold", -20.0, "saturated", 110.0, Some(11.0), 0.2 / 0.75),
        // D = 6.4e15/1.6e10 = 4e5 (×0.8); 0.2/0.16 = 1.25: ×1.0.
        state("warm", 20.0, "saturated", 80.0, Some(8.0), 0.16),
        // D = 2.25e16/2e10 = 1.125e6 (×2.25); 0.2/0.25 = 0.8: ×1.8.
        state("dry", -20.0, "dry", 150.0, Some(10.0), 0.25),
    ]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12 * b.abs().max(1.0)
}

#[test]
fn strain_energy_demand_and_coupling_give_the_hand_factors() {
    let p = AdviseParams {
        demand: DemandModel::StrainEnergy,
        ..Default::default()
    };
    let a = advise(&p, &states()).unwrap();
    assert_eq!(a.reference_label, "ref");
    assert!(a.dynamic_modulus_used);
    let f: Vec<f64> = a.states.iter().map(|s| s.charge_factor.unwrap()).collect();
    for (got, want) in f.iter().zip([1.0, 0.825, 1.0, 1.8]) {
        assert!(close(*got, want), "{got} vs {want}");
    }
    assert!(close(a.states[1].demand, 5.5e5));
    assert!(close(a.states[1].demand_ratio, 1.1));
    assert!(close(a.states[1].coupling_ratio.unwrap(), 0.75));
    // Rule against the threshold: colder 0.80-0.85, warmer 1.08-1.10.
    assert_eq!(a.states[1].rule_factor, [0.8, 0.85]);
    assert!(close(a.states[2].rule_factor[0], 1.08) && close(a.states[2].rule_factor[1], 1.10));
    assert_eq!(a.states[1].within_rule, Some(true));
    assert_eq!(a.states[2].within_rule, Some(false));
    assert!(
        a.states[2].comment.contains("below"),
        "{}",
        a.states[2].comment
    );
    assert_eq!(a.states[3].within_rule, Some(false));
    assert!(a.states[3].comment.contains("above") && a.states[3].comment.contains("brittleness"));
    assert!(close(a.states[1].rdif.unwrap(), 2.2));
    assert_eq!(a.assumptions.len(), 5);
}

#[test]
fn another_reference_rescales_the_rule_and_the_factors() {
    let p = AdviseParams {
        reference_temperature_c: 20.0,
        ..Default::default()
    };
    let a = advise(&p, &states()).unwrap();
    assert_eq!(a.reference_label, "warm");
    // cold against warm: D 5.5e5/4e5 = 1.375, η 0.16/0.26̄ = 0.6: ×0.825.
    assert!(close(a.states[1].charge_factor.unwrap(), 0.825));
    // Rule: [0.80/1.10, 0.85/1.08].
    let r = a.states[1].rule_factor;
    assert!(close(r[0], 0.8 / 1.1) && close(r[1], 0.85 / 1.08), "{r:?}");
    assert_eq!(a.states[1].within_rule, Some(false));
}

#[test]
fn other_demand_models() {
    let strength = AdviseParams {
        demand: DemandModel::Strength,
        ..Default::default()
    };
    let a = advise(&strength, &states()).unwrap();
    // dry: σ ×1.5, coupling ×0.8: ×1.2.
    assert!(close(a.states[3].charge_factor.unwrap(), 1.2));
    let none = AdviseParams {
        demand: DemandModel::None,
        ..Default::default()
    };
    let a = advise(&none, &states()).unwrap();
    // Coupling only: the absorbed energy per volume itself is kept.
    assert!(close(a.states[1].charge_factor.unwrap(), 0.75));
    assert!(close(a.states[2].charge_factor.unwrap(), 1.25));
    // Energy to peak (the default): here set to σ²/(2E), so the same factors.
    let a = advise(&AdviseParams::default(), &states()).unwrap();
    assert!(close(a.states[3].charge_factor.unwrap(), 1.8));
    // Without it the default is an error that names the alternatives.
    let mut s = states();
    s[2].energy_to_peak_j_m3 = None;
    let e = advise(&AdviseParams::default(), &s)
        .unwrap_err()
        .to_string();
    assert!(e.contains("strain_energy"), "{e}");
    // A missing dynamic modulus: D ∝ σ² (cold: 1.21 × 0.75 = 0.9075), said in the notes.
    s[2].dynamic_modulus_pa = None;
    let p = AdviseParams {
        demand: DemandModel::StrainEnergy,
        ..Default::default()
    };
    let a = advise(&p, &s).unwrap();
    assert!(!a.dynamic_modulus_used && a.notes[0].contains("common E"));
    assert!(close(a.states[1].charge_factor.unwrap(), 0.9075));
}

#[test]
fn bad_and_undefined_cases() {
    // No absorption: no factor, a comment, no NaN.
    let mut s = states();
    s[1].absorbed_fraction = -0.01;
    let a = advise(&AdviseParams::default(), &s).unwrap();
    assert!(a.states[1].charge_factor.is_none() && a.states[1].within_rule.is_none());
    assert!(a.states[1].comment.contains("absorbs nothing"));
    for st in &a.states {
        assert!(st.demand.is_finite() && st.demand_ratio.is_finite());
        assert!(st.rule_factor.iter().all(|v| v.is_finite()));
    }
    // Missing reference names what there is.
    let p = AdviseParams {
        reference_temperature_c: -30.0,
        ..Default::default()
    };
    let e = advise(&p, &states()).unwrap_err().to_string();
    assert!(
        e.contains("-30 °C, saturated") && e.contains("-20 °C dry"),
        "{e}"
    );
    // Non-finite input.
    let mut s = states();
    s[0].dynamic_strength_pa = f64::NAN;
    assert!(advise(&AdviseParams::default(), &s).is_err());
    // Bad params.
    let p = AdviseParams {
        rule_cut: [0.2, 0.1],
        ..Default::default()
    };
    assert_eq!(p.validate().unwrap_err().field, "rule_cut[1]");
}

#[test]
fn a_specimen_that_stayed_whole_gives_no_charge_factor() {
    // A state the pulse did not break: its η is an elastic bounce.
    let mut s = states();
    s[2].loaded_to_failure = false;
    let a = advise(&AdviseParams::default(), &s).unwrap();
    assert!(a.states[2].charge_factor.is_none() && a.states[2].within_rule.is_none());
    assert!(
        a.states[2].comment.contains("did not break"),
        "{}",
        a.states[2].comment
    );
    assert!(a.states[1].charge_factor.is_some() && a.states[3].charge_factor.is_some());
    // An unbroken reference: no state has a factor, and a note says why.
    let mut s = states();
    s[0].loaded_to_failure = false;
    let a = advise(&AdviseParams::default(), &s).unwrap();
    assert!(a.states.iter().all(|st| st.charge_factor.is_none()));
    assert!(
        a.notes
            .iter()
            .any(|n| n.contains("did not break the reference")),
        "{:?}",
        a.notes
    );
    assert!(a.states[1].comment.contains("reference stayed whole"));
}
