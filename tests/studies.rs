//! End to end through the binary on a CI-sized speed-against-error study
//! (`tests/data/studies-mini.toml`: lumped at two time steps, wave at two
//! cell counts): the report has the level table and the time-error plot;
//! every node's compute seconds are kept in its cache entry and reported
//! again, unchanged, on a hit (run JSON and the log's /nodes records); and
//! timing is metadata only: outputs are bit-identical without the cache,
//! and with the recorded times removed from or changed in the cache.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use common::*;

fn by_id(v: &serde_json::Value, field: &str) -> BTreeMap<String, serde_json::Value> {
    v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| (n["id"].as_str().unwrap().to_string(), n[field].clone()))
        .collect()
}

fn meta_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in std::fs::read_dir(dir).unwrap() {
        let sub = sub.unwrap().path();
        if !sub.is_dir() {
            continue;
        }
        for f in std::fs::read_dir(&sub).unwrap() {
            let f = f.unwrap().path();
            if f.to_str().unwrap().ends_with(".meta.json") {
                out.push(f);
            }
        }
    }
    out
}

/// Rewrite every cache metadata file with `edit`.
fn edit_metas(cache: &Path, edit: &dyn Fn(&mut serde_json::Map<String, serde_json::Value>)) {
    for f in meta_files(cache) {
        let mut m: serde_json::Value = serde_json::from_slice(&std::fs::read(&f).unwrap()).unwrap();
        edit(m.as_object_mut().unwrap());
        std::fs::write(&f, serde_json::to_vec_pretty(&m).unwrap()).unwrap();
    }
}

/// The wall-time cell of a level's row in a study table.
fn time_cell(report: &str, level: &str) -> String {
    let start = format!("| `{level}`");
    let row = report
        .lines()
        .find(|l| l.starts_with(&start))
        .unwrap_or_else(|| panic!("no row of {level}"));
    row.split('|').nth(2).unwrap().trim().to_string()
}

#[test]
fn study_report_timing_on_hits_and_bit_identical_outputs() {
    let dir = scratch("studies");
    let file = root().join("tests/data/studies-mini.toml");
    let f = file.to_str().unwrap();
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    let out = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", f, "--json", "--cache", c, "--out", out];
        args.extend_from_slice(extra);
        run_json(&dir, &args, 0)
    };

    // Cold: every node computed and timed.
    let first = run(&["-j", "2"]);
    let n = first["nodes"].as_array().unwrap().len();
    assert_eq!(n, 9, "2 lumped + 2 wave chains of 2 nodes, and the study");
    assert_eq!(misses(&first).len(), n);
    let t1 = by_id(&first, "compute_s");
    for (id, t) in &t1 {
        let t = t.as_f64().unwrap_or_else(|| panic!("{id}: no compute_s"));
        assert!(t.is_finite() && t > 0.0, "{id}: {t}");
    }

    // The report: the study's section, its table and its plot.
    let report = std::fs::read_to_string(first["report"].as_str().unwrap()).unwrap();
    let sec = report
        .split("## Speed against error: fidelity")
        .nth(1)
        .expect("the study's report section");
    assert!(sec.contains("| level | wall time (s) | dynamic strength (MPa) | error of dynamic strength | E_a (J) |"), "{sec}");
    for level in [
        "`lumped: lumped_dt_ns=200.0`",
        "`lumped: lumped_dt_ns=100.0`",
        "`wave: wave_cells=25`",
        "`wave: wave_cells=50` (reference)",
    ] {
        assert!(sec.contains(level), "{level} missing from\n{sec}");
    }
    assert!(sec.contains("(fidelity-fidelity.svg)"));
    let svg_path =
        Path::new(first["report"].as_str().unwrap()).with_file_name("fidelity-fidelity.svg");
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("wall time of the level (s)"));
    assert!(svg.contains("|error of dynamic strength|"));
    // A level's time in the table is its impact + process compute seconds.
    let row = sec
        .lines()
        .find(|l| l.starts_with("| `wave: wave_cells=25`"))
        .unwrap();
    let shown: f64 = time_cell(sec, "wave: wave_cells=25").parse().unwrap();
    let want = t1["impact_wave[wave_cells=25]"].as_f64().unwrap()
        + t1["curves_wave[wave_cells=25]"].as_f64().unwrap();
    assert!(
        (shown - want).abs() <= 0.01 * want,
        "table {shown}, nodes {want}"
    );

    // The study's errors: the reference's are 0, the coarse wave level's are not.
    let log = first["log"].as_str().unwrap();
    let study = run_json(&dir, &["inspect", log, "--node", "fidelity", "--json"], 0);
    assert_eq!(study["reference"], "wave: wave_cells=50");
    let levels = study["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 4);
    assert!(levels[3]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .all(|e| e == 0.0));
    let e = levels[2]["errors"][0].as_f64().unwrap();
    assert!(e.abs() > 1e-4 && e.abs() < 1.0, "25 against 50 cells: {e}");

    // A rerun: all hits, each reporting the compute time of the miss.
    let second = run(&["-j", "1"]);
    assert!(misses(&second).is_empty(), "{:?}", misses(&second));
    assert_eq!(by_id(&second, "compute_s"), t1);
    assert_eq!(by_id(&second, "output"), by_id(&first, "output"));
    let rec = frostrock::log::read_run(Path::new(second["log"].as_str().unwrap())).unwrap();
    assert_eq!(rec.nodes.len(), n);
    for node in &rec.nodes {
        assert_eq!(
            node.compute_s,
            t1[&node.id].as_f64(),
            "/nodes record of {}",
            node.id
        );
    }
    let report2 = std::fs::read_to_string(second["report"].as_str().unwrap()).unwrap();
    assert!(
        report2.contains(row),
        "the hit's report shows the miss's time: {row}"
    );

    // Timing is not in the artifacts: no cache at all gives the same bytes.
    let uncached = run(&["--no-cache", "-j", "1"]);
    assert_eq!(by_id(&uncached, "output"), by_id(&first, "output"));
    assert_ne!(
        by_id(&uncached, "compute_s"),
        t1,
        "times are measured afresh"
    );

    // Nor in the keys: changed or removed times still hit, with the same outputs.
    edit_metas(&cache, &|m| {
        m.insert("compute_s".into(), serde_json::json!(7.5));
    });
    let edited = run(&[]);
    assert!(misses(&edited).is_empty());
    assert_eq!(by_id(&edited, "output"), by_id(&first, "output"));
    assert!(by_id(&edited, "compute_s").values().all(|t| t == 7.5));
    let rep = std::fs::read_to_string(edited["report"].as_str().unwrap()).unwrap();
    assert_eq!(
        time_cell(&rep, "wave: wave_cells=25"),
        "15.0",
        "2 nodes × 7.5 s"
    );
    edit_metas(&cache, &|m| {
        m.remove("compute_s");
    });
    let old = run(&[]);
    assert!(
        misses(&old).is_empty(),
        "entries from before timing still read"
    );
    assert_eq!(by_id(&old, "output"), by_id(&first, "output"));
    assert!(by_id(&old, "compute_s").values().all(|t| t.is_null()));
    let rep = std::fs::read_to_string(old["report"].as_str().unwrap()).unwrap();
    assert_eq!(time_cell(&rep, "wave: wave_cells=25"), "0 (+2 untimed)");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unknown_reference_is_refused_naming_the_levels() {
    let dir = scratch("studies-bad");
    let text = std::fs::read_to_string(root().join("tests/data/studies-mini.toml"))
        .unwrap()
        .replace(
            "[node.fidelity]\n",
            "[node.fidelity]\nreference = \"wave: wave_cells=400\"\n",
        );
    let p = dir.join("bad.toml");
    std::fs::write(&p, text).unwrap();
    let out = frostrock(
        &dir,
        &[
            "run",
            p.to_str().unwrap(),
            "--no-cache",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("reference `wave: wave_cells=400` is not one of the levels")
            && err.contains("`wave: wave_cells=50`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
