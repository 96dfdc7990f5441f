//! End to end through the binary on a CI-sized specimen pipeline (pore ->
//! pack -> freeze -> calibrate / UCS): the calibration reaches its target,
//! a rerun is all cache hits, and a forced calibration recomputes nothing of
//! its trials (each is a cached dem.ucs entry) and gives the same output.

mod common;

use common::*;

#[test]
fn calibration_trials_are_cached_and_a_rerun_is_free() {
    let dir = scratch("dem");
    let file = root().join("tests/data/dem-small.toml");
    let f = file.to_str().unwrap();
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    let out = dir.to_str().unwrap();
    let first = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    assert_eq!(
        misses(&first).len(),
        first["nodes"].as_array().unwrap().len()
    );
    let log = first["log"].as_str().unwrap();
    let cal = run_json(&dir, &["inspect", log, "--node", "cal", "--json"], 0);
    assert!(!cal["trials"].as_array().unwrap().is_empty());
    let peak_err = cal["peak_error"].as_f64().unwrap();
    if cal["converged"].as_bool().unwrap() {
        assert!(
            peak_err.abs() <= 0.05,
            "converged but peak error {peak_err}"
        );
    }
    let ucs = run_json(&dir, &["inspect", log, "--node", "ucs", "--json"], 0);
    assert!(
        ucs["peak_stress_pa"].as_f64().unwrap() > 1e6,
        "{}",
        ucs["peak_stress_pa"]
    );
    let second = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    assert!(misses(&second).is_empty(), "{:?}", misses(&second));
    let forced = run_json(
        &dir,
        &[
            "run", f, "--json", "--cache", c, "--out", out, "--force", "cal",
        ],
        0,
    );
    assert_eq!(misses(&forced), ["cal"]);
    let node = |v: &serde_json::Value, id: &str| {
        v["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n["id"] == id)
            .unwrap()
            .clone()
    };
    assert_eq!(
        node(&forced, "cal")["output"],
        node(&first, "cal")["output"]
    );
    // The trials came from the cache: far cheaper than computing them.
    let (t_first, t_forced) = (
        node(&first, "cal")["seconds"].as_f64().unwrap(),
        node(&forced, "cal")["seconds"].as_f64().unwrap(),
    );
    assert!(
        t_forced < 0.2 * t_first,
        "forced calibration took {t_forced} s against {t_first} s"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Cache entries (one `KEY.json` a node or sub-computation, beside its
/// `.meta.json` and `.lock`).
fn entries(cache: &std::path::Path) -> usize {
    entry_files(cache)
        .iter()
        .filter(|f| {
            let n = f.file_name().unwrap_or_default().to_string_lossy();
            n.ends_with(".json") && !n.ends_with(".meta.json")
        })
        .count()
}

#[test]
fn a_calibration_trial_of_the_specimens_own_material_is_the_plain_ucs_entry() {
    let dir = scratch("dem-shared-trial");
    let file = root().join("tests/data/dem-shared-trial.toml");
    let cache = dir.join("cache");
    let (f, c, out) = (
        file.to_str().unwrap(),
        cache.to_str().unwrap(),
        dir.to_str().unwrap(),
    );
    // One worker: `ucs` (first in the file) finishes before `cal` starts.
    let run = run_json(
        &dir,
        &["run", f, "--json", "--cache", c, "--out", out, "-j", "1"],
        0,
    );
    assert_eq!(misses(&run).len(), 4);
    // pack, ucs, cal, cal_estimate: each calibration's one trial is ucs's
    // entry, not another (the UCS test ran once).
    assert_eq!(entries(&cache), 4);
    let log = run["log"].as_str().unwrap();
    let ucs = run_json(&dir, &["inspect", log, "--node", "ucs", "--json"], 0);
    let cal = run_json(&dir, &["inspect", log, "--node", "cal", "--json"], 0);
    let trials = cal["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 1);
    assert_eq!(trials[0]["peak_stress_pa"], ucs["peak_stress_pa"]);
    // Unverified: the secant step from that trial (slope 1 after one trial:
    // scale = target / measured), reported as an estimate, not run.
    let est = run_json(
        &dir,
        &["inspect", log, "--node", "cal_estimate", "--json"],
        0,
    );
    assert_eq!(est["trials"].as_array().unwrap().len(), 1);
    assert_eq!(est["estimated"], true);
    assert_eq!(est["converged"], false);
    let peak = ucs["peak_stress_pa"].as_f64().unwrap();
    let e = ucs["youngs_modulus_window_pa"].as_f64().unwrap();
    let ss = est["strength_scale"].as_f64().unwrap();
    let se = est["modulus_scale"].as_f64().unwrap();
    assert!(
        (ss * peak / 80e6 - 1.0).abs() < 1e-12,
        "s_σ {ss}, peak {peak}"
    );
    assert!((se * e / 8e9 - 1.0).abs() < 1e-12, "s_E {se}, E {e}");
    assert_eq!(est["peak_stress_pa"], ucs["peak_stress_pa"]);
    assert!(
        cal.get("estimated").is_none(),
        "a verified fit keeps its form"
    );
    let report =
        std::fs::read_to_string(std::path::Path::new(log).with_file_name("report.md")).unwrap();
    assert!(report.contains("estimated: one step, not run"), "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}
