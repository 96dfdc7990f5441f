//! `frostrock stages` lists every kind with params, units, defaults and
//! ranges; `frostrock plan` predicts exactly what a run would compute;
//! `frostrock bench dem` turns bad input away with exit code 2, quotes the
//! median of its runs and gives one final-state digest at any thread count.

mod common;

use common::*;

#[test]
fn stages_lists_every_kind_with_units_defaults_and_ranges() {
    let dir = scratch("stages");
    let v = run_json(&dir, &["stages", "--json"], 0);
    let kinds: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["kind"].as_str().unwrap())
        .collect();
    for k in [
        "shpb.import",
        "shpb.process",
        "shpb.impact",
        "energy.balance",
        "energy.trend",
        "pore.freeze",
        "pore.nmr",
        "pore.import",
        "pore.invert",
        "pore.curve",
        "dem.pack",
        "dem.freeze",
        "dem.ucs",
        "dem.calibrate",
    ] {
        assert!(kinds.contains(&k), "{k} missing from {kinds:?}");
    }
    let impact = v
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["kind"] == "shpb.impact")
        .unwrap();
    let p = impact["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["key"] == "gas_pressure_mpa")
        .unwrap();
    assert_eq!(p["unit"], "MPa");
    assert_eq!(p["default"], 0.3);
    assert_eq!(p["minimum"], 0.0);
    let nested = impact["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["key"] == "specimen.length_mm")
        .unwrap();
    assert_eq!(nested["unit"], "mm");
    assert!(
        nested["description"].as_str().unwrap().contains("Length"),
        "{nested}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_predicts_hits_and_misses() {
    let dir = scratch("plan");
    let p = copy_pipelines(&dir);
    let f = p.join("shpb-sweep.toml");
    let f = f.to_str().unwrap();
    let before = run_json(&dir, &["plan", f, "--json"], 0);
    let nodes = before["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 20);
    assert!(nodes.iter().all(|n| n["cache"] != "hit"));
    run_json(&dir, &["run", f, "--json"], 0);
    let after = run_json(&dir, &["plan", f, "--json"], 0);
    assert!(
        after["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| n["cache"] == "hit"),
        "{after}"
    );
    // Change one pressure: its impact misses and its descendants are unknown.
    let text = std::fs::read_to_string(p.join("shpb-sweep.toml"))
        .unwrap()
        .replace("0.40", "0.45");
    std::fs::write(p.join("shpb-sweep.toml"), text).unwrap();
    let edited = run_json(&dir, &["plan", f, "--json"], 0);
    let status = |id: &str| {
        edited["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n["id"].as_str().unwrap().starts_with(id))
            .map(|n| n["cache"].as_str().unwrap().to_string())
            .unwrap()
    };
    assert_eq!(status("impact[gas_pressure_mpa=0.45"), "miss");
    assert_eq!(status("curves[gas_pressure_mpa=0.45"), "unknown");
    assert_eq!(status("impact[gas_pressure_mpa=0.25"), "hit");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every shipped pipeline file (pipelines/*.toml, pipelines/studies/*.toml)
/// is runnable as it is: it parses, its params validate and its DAG expands
/// (`plan` checks all of that and runs nothing).
#[test]
fn every_shipped_pipeline_plans() {
    let dir = scratch("plan-all");
    let p = copy_pipelines(&dir);
    let mut files = Vec::new();
    for sub in [p.clone(), p.join("studies")] {
        for e in std::fs::read_dir(&sub).unwrap() {
            let path = e.unwrap().path();
            if path.extension().is_some_and(|x| x == "toml") {
                files.push(path);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 10, "shipped pipelines: {files:?}");
    assert!(files.iter().any(|f| f.ends_with("studies/dem-65k.toml")));
    for f in &files {
        let plan = run_json(&dir, &["plan", f.to_str().unwrap(), "--json"], 0);
        let n = plan["nodes"].as_array().map_or(0, |a| a.len());
        assert!(n > 0, "{}: no nodes", f.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `frostrock bench dem` on bad input: a missing packing file, a row that is
/// not four numbers, a negative radius, an out-of-range count. Each exits
/// with code 2 and a message naming the file and line or the option.
#[test]
fn bench_dem_rejects_bad_input_with_exit_code_2() {
    let dir = scratch("bench-bad-input");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_owned()
    };
    let word = write("word.xyzr", "0 0 0 1e-3\n0 0 abc 1e-3\n");
    let negative = write("negative.xyzr", "0 0 0 -1e-3\n");
    let missing = dir.join("missing.xyzr").to_str().unwrap().to_owned();
    let cases: [(Vec<&str>, &str); 5] = [
        (vec!["--packing", &missing], "cannot read"),
        (vec!["--packing", &word], "word.xyzr` line 2"),
        (vec!["--packing", &negative], "negative.xyzr` line 1"),
        (vec!["--particles", "0"], "--particles: must be in"),
        (vec!["--runs", "0"], "--runs: must be in [1, 1000], got 0"),
    ];
    for (extra, expect) in cases {
        let mut args = vec!["bench", "dem", "--steps", "5"];
        args.extend(extra);
        let out = frostrock(&dir, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

#[test]
fn bench_dem_quotes_the_median_run_and_one_final_state_at_any_thread_count() {
    let dir = scratch("bench-dem-runs");
    let bench = |threads: &str| {
        let args = [
            "bench",
            "dem",
            "--particles",
            "500",
            "--steps",
            "20",
            "--runs",
            "3",
            "-j",
            threads,
            "--json",
        ];
        let out = frostrock(&dir, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        serde_json::from_slice::<serde_json::Value>(&out.stdout).expect("JSON on stdout")
    };
    let one = bench("1");
    assert_eq!(one["runs"], 3);
    let mut rates: Vec<f64> = one["run_particle_steps_per_s"]
        .as_array()
        .expect("the runs' rates")
        .iter()
        .map(|r| r.as_f64().unwrap())
        .collect();
    assert_eq!(rates.len(), 3);
    rates.sort_by(f64::total_cmp);
    assert_eq!(one["particle_steps_per_s"].as_f64(), Some(rates[1]));
    assert_eq!(one["runs_bit_identical"], true);
    let digest = one["state_blake3"].as_str().unwrap().to_owned();
    assert_eq!(digest.len(), 64);
    // The rate carries the CPU it was measured on (Linux: /proc/cpuinfo).
    if let Ok(info) = std::fs::read_to_string("/proc/cpuinfo") {
        if info.lines().any(|l| l.starts_with("model name")) {
            let cpu = one["cpu_model"].as_str().expect("cpu_model in the report");
            let name = cpu.split(" (family").next().unwrap_or_default();
            assert!(!name.is_empty() && info.contains(name), "{cpu}");
        }
    }
    for threads in ["2", "4"] {
        assert_eq!(
            bench(threads)["state_blake3"].as_str(),
            Some(digest.as_str())
        );
    }
}
