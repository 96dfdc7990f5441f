//! End to end: where a DEM node's time goes. On the CI-sized DEM outputs
//! pipeline (tests/data/dem-outputs.toml: pack and UCS, about 400
//! particles) each computed node's `/nodes` record carries its solver phase
//! times (`phase_times_s`, stage -> phase -> s), the pair pass among them
//! and the phases within the node's compute time; `inspect` prints them
//! one line per node; the independent Python `mcap` reader sees them in
//! messages valid against the `/nodes` schema; a cache hit (nothing ran)
//! has none, with the same output hashes.

mod common;

use std::process::Command;

use common::*;
use serde_json::Value;

const PHASES: [&str; 6] = [
    "neighbours",
    "pairs",
    "bonds",
    "walls",
    "thermal",
    "integrate",
];

fn node<'a>(summary: &'a Value, id: &str) -> &'a Value {
    summary["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["id"] == id)
        .unwrap_or_else(|| panic!("no node {id}: {summary}"))
}

/// The phase times of `stage` in a node record, checked: all six phases,
/// finite and >= 0, a positive pair pass, their sum within the node's
/// compute time. Returns the sum.
fn checked_phases(rec: &Value, stage: &str) -> f64 {
    let all = rec["phase_times_s"].as_object().unwrap_or_else(|| {
        panic!("no phase_times_s in {rec}");
    });
    assert_eq!(all.len(), 1, "one stage ran: {rec}");
    let p = all[stage].as_object().unwrap();
    let mut sum = 0.0;
    for name in PHASES {
        let t = p[name].as_f64().unwrap_or_else(|| panic!("{name}: {rec}"));
        assert!(t.is_finite() && t >= 0.0, "{name} = {t}");
        sum += t;
    }
    assert_eq!(p.len(), PHASES.len(), "{rec}");
    assert!(p["pairs"].as_f64().unwrap() > 0.0, "pair pass: {rec}");
    let compute = rec["seconds"].as_f64().unwrap();
    assert!(
        sum > 0.0 && sum <= compute,
        "phases sum to {sum} s, the node took {compute} s"
    );
    sum
}

#[test]
fn dem_nodes_log_their_phase_times_and_inspect_shows_them() {
    let dir = scratch("phase-times");
    let pipeline = root().join("tests/data/dem-outputs.toml");
    let cache = dir.join("cache");
    let run = || {
        let args = [pipeline.to_str().unwrap(), "--json", "--cache"];
        let rest = [cache.to_str().unwrap(), "--out", dir.to_str().unwrap()];
        let all: Vec<&str> = ["run"].into_iter().chain(args).chain(rest).collect();
        run_json(&dir, &all, 0)
    };
    let first = run();
    let log = first["log"].as_str().unwrap().to_string();
    let summary = run_json(&dir, &["inspect", &log, "--json"], 0);
    let pack_s = checked_phases(node(&summary, "pack"), "dem.pack");
    let ucs_s = checked_phases(node(&summary, "ucs"), "dem.ucs");

    // The text summary: one line per node, its total first, then shares.
    let o = frostrock(&dir, &["inspect", &log]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let section = text
        .split("where the time went")
        .nth(1)
        .unwrap_or_else(|| panic!("no phase section:\n{text}"));
    for (id, stage, total) in [("pack", "dem.pack", pack_s), ("ucs", "dem.ucs", ucs_s)] {
        let line = section
            .lines()
            .find(|l| l.split_whitespace().next() == Some(id))
            .unwrap_or_else(|| panic!("no line of {id}:\n{text}"));
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[1], stage, "{line}");
        let shown: f64 = words[2].parse().unwrap();
        assert!((shown - total).abs() <= 5e-4, "{line}: total {total}");
        assert!(line.contains(" pairs ") && line.contains(" %)"), "{line}");
    }

    // The independent reader: the records are valid against their schema.
    if python_mcap() {
        let o = Command::new("python3")
            .arg(root().join("tests/helpers/read_mcap.py"))
            .args([&log, "--topic", "/nodes", "--validate", "/nodes"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let py: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(py["validated"]["/nodes"]["errors"], serde_json::json!([]));
        let ucs = py["messages"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["data"]["id"] == "ucs")
            .unwrap();
        assert_eq!(checked_phases(&ucs["data"], "dem.ucs"), ucs_s);
    } else {
        eprintln!("python3 with `mcap` not found: /nodes not read independently");
    }

    // A rerun is all hits: nothing ran, so no phase times; same outputs.
    let second = run();
    assert!(misses(&second).is_empty());
    let again = run_json(
        &dir,
        &["inspect", second["log"].as_str().unwrap(), "--json"],
        0,
    );
    for id in ["pack", "ucs"] {
        let rec = node(&again, id);
        assert!(
            rec["phase_times_s"].as_object().unwrap().is_empty(),
            "{rec}"
        );
        assert_eq!(rec["output"], node(&summary, id)["output"], "{id}");
    }
    let o = frostrock(&dir, &["inspect", second["log"].as_str().unwrap()]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(!text.contains("where the time went"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `shpb.impact` with the DEM specimen in the bar logs the solver's phase
/// times under `dem.impact` (tests/data/dem-impact.toml, ~400 particles).
#[test]
fn a_dem_specimen_in_the_bar_logs_its_phase_times() {
    let dir = scratch("phase-times-impact");
    let pipeline = root().join("tests/data/dem-impact.toml");
    let cache = dir.join("cache");
    let args = [
        "run",
        pipeline.to_str().unwrap(),
        "--json",
        "--cache",
        cache.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    let first = run_json(&dir, &args, 0);
    let log = first["log"].as_str().unwrap().to_string();
    let summary = run_json(&dir, &["inspect", &log, "--json"], 0);
    checked_phases(node(&summary, "impact"), "dem.impact");
    let _ = std::fs::remove_dir_all(&dir);
}
