//! The study's presets (`pipelines/plateau-sandstone.toml`, `--preset
//! quick|standard|full`): each expands to the particle count docs/study.md
//! states, changes the cache key of exactly the nodes whose params it
//! overrides (their descendants then change through their inputs' hashes),
//! and `plan`, the run log and the report say which preset ran.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use common::*;
use frostrock::adapters::Registry;
use frostrock::pipeline::{Limits, Plan};
use frostrock_dem::procedures::pack_params::plan_counts;
use frostrock_dem::PackParams;

const STUDY: &str = "pipelines/plateau-sandstone.toml";

fn plan(preset: Option<&str>) -> Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(STUDY);
    frostrock::run::load_plan_with(&path, &Registry::standard(), &Limits::default(), preset)
        .unwrap_or_else(|e| panic!("{preset:?}: {e}"))
}

/// (rock, water) particles the pack node of `plan` makes.
fn counts(plan: &Plan) -> (u64, u64) {
    let pack = plan.instances.iter().find(|i| i.node == "pack").unwrap();
    // The node's params are the stage's plus its output choices (vtk, scene).
    let mut params = pack.checked.canonical.clone();
    let obj = params.as_object_mut().unwrap();
    obj.remove("vtk");
    obj.remove("scene");
    let p: PackParams = serde_json::from_value(params).unwrap();
    let (rock, water, _) = plan_counts(&p, &mut Vec::new()).unwrap();
    (rock, water)
}

/// Each instance's cache key with every input's hash held fixed: what the
/// node's own params (and kind, version, seed, files) make of it.
fn own_keys(plan: &Plan) -> Vec<(String, String)> {
    plan.instances
        .iter()
        .map(|i| {
            let key = frostrock::exec::key_of(plan, i, &|_| Some("fixed".into())).unwrap();
            (i.id.clone(), key)
        })
        .collect()
}

#[test]
fn presets_expand_to_the_documented_particle_counts() {
    // docs/study.md, "Presets": rock + water particles of the saturated skeleton.
    let documented = [
        (None, 1_373),
        (Some("quick"), 1_373),
        (Some("standard"), 29_940),
        (Some("full"), 64_459),
    ];
    for (preset, total) in documented {
        let (rock, water) = counts(&plan(preset));
        assert_eq!(
            rock + water,
            total,
            "{preset:?}: {rock} rock + {water} water"
        );
        // The saturated skeleton's water share n·S = 0.0859 by volume.
        assert!(
            water > 0 && water < rock / 5,
            "{preset:?}: {rock} rock, {water} water"
        );
    }
}

#[test]
fn a_preset_changes_the_keys_of_exactly_the_nodes_it_overrides() {
    let base = own_keys(&plan(None));
    assert_eq!(
        base,
        own_keys(&plan(Some("quick"))),
        "quick restates the file's own values"
    );
    for preset in ["standard", "full"] {
        let p = plan(Some(preset));
        let decl = p.decl.presets.iter().find(|d| d.name == preset).unwrap();
        let overridden: BTreeSet<&str> = decl.nodes.iter().map(|(id, _, _)| id.as_str()).collect();
        let keys = own_keys(&p);
        assert_eq!(keys.len(), base.len());
        let mut changed = BTreeSet::new();
        for ((id, a), (id_b, b)) in base.iter().zip(&keys) {
            assert_eq!(id, id_b);
            let node = &p.instances.iter().find(|i| i.id == *id).unwrap().node;
            if a != b {
                changed.insert(node.clone());
            }
        }
        let expected: BTreeSet<String> = overridden.iter().map(|s| s.to_string()).collect();
        assert_eq!(changed, expected, "{preset}");
        assert_eq!(p.decl.preset.as_deref(), Some(preset));
    }
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn plan_shows_the_preset_and_an_unknown_one_is_refused() {
    let dir = scratch("presets-plan");
    let cache = dir.join("cache");
    let v = run_json(
        &root(),
        &[
            "plan",
            STUDY,
            "--preset",
            "full",
            "--json",
            "--cache",
            cache.to_str().unwrap(),
        ],
        0,
    );
    assert_eq!(v["presets"]["applied"], "full");
    let names: Vec<&str> = v["presets"]["declared"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["quick", "standard", "full"]);
    assert_eq!(
        v["presets"]["declared"][2]["overrides"][0],
        "node.pack.radius_scale = 0.5545"
    );
    let bad = frostrock(&root(), &["plan", STUDY, "--preset", "fine"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("its presets: quick, standard, full"),
        "{}",
        stderr(&bad)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

const TOY: &str = r#"
name = "toy-presets"
[node.pore]
stage = "pore.freeze"
temperature_c = -5.0
water = "saturated"
rock = { porosity = 0.0859, dry_bulk_density_kg_m3 = 2710.0 }
[preset.cold]
description = "colder"
node.pore.temperature_c = -20.0
"#;

#[test]
fn the_log_and_report_say_which_preset_ran_and_replay_applies_it() {
    let dir = scratch("presets-run");
    let file = dir.join("toy.toml");
    std::fs::write(&file, TOY).unwrap();
    let f = file.to_str().unwrap();
    let plain = run_json(&dir, &["run", f, "--json"], 0);
    let cold = run_json(&dir, &["run", f, "--preset", "cold", "--json"], 0);
    let hash = |v: &serde_json::Value| v["nodes"][0]["output"].as_str().unwrap().to_string();
    assert_ne!(
        hash(&plain),
        hash(&cold),
        "the preset's temperature reached the node"
    );
    let log = cold["log"].as_str().unwrap().to_string();
    let meta = run_json(&dir, &["inspect", &log, "--json"], 0);
    assert_eq!(meta["pipeline"]["preset"], "cold");
    let plain_meta = run_json(
        &dir,
        &["inspect", plain["log"].as_str().unwrap(), "--json"],
        0,
    );
    assert!(plain_meta["pipeline"]["preset"].is_null());
    let report = std::fs::read_to_string(cold["report"].as_str().unwrap()).unwrap();
    assert!(report.contains("preset `cold`"), "{report}");
    // Replay from the log alone gives the preset's hashes.
    let r = run_json(&dir, &["replay", &log, "--json"], 0);
    assert!(r["first_mismatch"].is_null(), "{r}");
    let _ = std::fs::remove_dir_all(&dir);
}
