//! The frozen strength gain is a prediction of the shipped study
//! (pipelines/plateau-sandstone.toml), not an input: its static chain (pore
//! states, the one skeleton, the 20 °C calibrations, freezing, UCS) runs as
//! shipped, and then, with no calibration node over temperature, the
//! −20 °C saturated UCS lies within 10 % of the lab's 58.7 MPa, −10 °C lies
//! between 20 and −20 °C, and E stays within 10 % of 4.0 GPa in every state.
//! The dry −20 °C state is reported with the share of the lab's gain it
//! explains, with no factor fitted to it.

mod common;

use common::*;

/// The shipped study with only the nodes of its static chain.
fn static_chain(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("pipelines/plateau-sandstone.toml")).unwrap();
    let mut doc: toml::Table = text.parse().unwrap();
    let keep = [
        "pore",
        "pore_20c",
        "pack",
        "skeleton_dry",
        "pack_coarse",
        "skeleton_dry_coarse",
        "cal_dry_coarse",
        "cal_wet_coarse",
        "cal_dry",
        "cal_wet",
        "specimen",
        "freeze",
        "ucs",
    ];
    let nodes = doc["node"].as_table_mut().unwrap();
    let all: Vec<String> = nodes.keys().cloned().collect();
    for k in all {
        if !keep.contains(&k.as_str()) {
            nodes.remove(&k);
        }
    }
    // Nor the presets' overrides of the nodes left out.
    if let Some(presets) = doc.get_mut("preset").and_then(|p| p.as_table_mut()) {
        for (_, preset) in presets.iter_mut() {
            if let Some(over) = preset.get_mut("node").and_then(|n| n.as_table_mut()) {
                over.retain(|k, _| keep.contains(&k));
            }
        }
    }
    // The static chain does not use the gas pressure axis.
    doc["matrix"]
        .as_table_mut()
        .unwrap()
        .remove("gas_pressure_mpa");
    let path = dir.join("static-chain.toml");
    std::fs::write(&path, toml::to_string(&doc).unwrap()).unwrap();
    path
}

#[test]
fn the_shipped_study_predicts_the_frozen_gain_from_a_20c_calibration() {
    let dir = scratch("frozen-prediction");
    let file = static_chain(&dir);
    let f = file.to_str().unwrap();
    let c = dir.join("cache");
    let run = run_json(
        &dir,
        &[
            "run",
            f,
            "--json",
            "--cache",
            c.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
        0,
    );
    // No calibration node expands over temperature.
    let ids: Vec<String> = run["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_str().unwrap().to_string())
        .collect();
    for cal in ["cal_dry", "cal_wet", "cal_dry_coarse", "cal_wet_coarse"] {
        assert_eq!(
            ids.iter()
                .filter(|i| *i == cal || i.starts_with(&format!("{cal}[")))
                .count(),
            1,
            "{ids:?}"
        );
        assert!(ids.iter().any(|i| i == cal), "{cal} has no axis: {ids:?}");
    }
    let log = run["log"].as_str().unwrap();
    let ucs = |t: i32, w: &str| {
        let id = format!("ucs[temperature_c={t},water={w}]");
        let r = run_json(&dir, &["inspect", log, "--node", &id, "--json"], 0);
        (
            r["peak_stress_pa"].as_f64().unwrap() * 1e-6,
            r["youngs_modulus_window_pa"].as_f64().unwrap() * 1e-9,
        )
    };
    let sat: Vec<(f64, f64)> = [20, -10, -20]
        .iter()
        .map(|t| ucs(*t, "saturated"))
        .collect();
    let dry: Vec<(f64, f64)> = [20, -10, -20].iter().map(|t| ucs(*t, "dry")).collect();
    eprintln!("saturated 20/-10/-20 °C: {sat:?}\ndry: {dry:?}");
    // The 20 °C states carry the calibration (2.5 %; the static test is a
    // new realization of the calibrated specimen: the brief's 5 %).
    assert!((sat[0].0 / 40.0 - 1.0).abs() <= 0.05);
    assert!((dry[0].0 / 52.3 - 1.0).abs() <= 0.05);
    // The prediction: within 10 % of the lab at −20 °C, −10 °C between.
    assert!((sat[2].0 / 58.7 - 1.0).abs() <= 0.10, "{} MPa", sat[2].0);
    assert!(
        sat[0].0 < sat[1].0 && sat[1].0 <= sat[2].0 * 1.02,
        "{sat:?}"
    );
    for (p, e) in sat.iter().chain(&dry) {
        assert!((e / 4.0 - 1.0).abs() <= 0.10, "E {e} GPa (UCS {p} MPa)");
    }
    // Dry: nothing freezes, so the model explains none of the lab's +10 %;
    // its strength stays within the realization spread (no factor fitted).
    let share = (dry[2].0 / dry[0].0 - 1.0) / (57.6 / 52.3 - 1.0);
    eprintln!("dry: {:.0} % of the lab's gain explained", 100.0 * share);
    assert!(share.abs() < 0.3, "{share}");
    let _ = std::fs::remove_dir_all(&dir);
}
