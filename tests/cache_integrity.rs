//! Damaged caches through the binary, on the shipped lab SHPB pipeline: an
//! entry replaced by another entry of the same stage, a directory in place
//! of an entry, temp files left by writers killed with `kill -9`; and a
//! `-j` far beyond what the run can use.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use common::*;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs lab-shpb on `cache`: (node id -> output hash, the run's JSON).
fn run(dir: &Path, cache: &Path, extra: &[&str]) -> (BTreeMap<String, String>, serde_json::Value) {
    let p = dir.join("pipelines/lab-shpb.toml");
    let mut args = vec!["run", s(&p), "--cache", s(cache), "--json"];
    args.extend(extra);
    let v = run_json(dir, &args, 0);
    (node_field(&v, "output").into_iter().collect(), v)
}

/// A scratch folder with the shipped pipelines, and its cache folder.
fn fresh(name: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    copy_pipelines(&dir);
    let cache = dir.join("cache");
    (dir, cache)
}

fn warnings(v: &serde_json::Value) -> Vec<String> {
    v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

/// The cache's entries: (key, stage, artifact path, metadata path).
fn entries(cache: &Path) -> Vec<(String, String, PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for sub in std::fs::read_dir(cache).unwrap().flatten() {
        if !sub.path().is_dir() || sub.file_name() == "damaged" {
            continue;
        }
        for f in std::fs::read_dir(sub.path()).unwrap().flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if let Some(key) = name.strip_suffix(".meta.json") {
                let meta: serde_json::Value =
                    serde_json::from_slice(&std::fs::read(f.path()).unwrap()).unwrap();
                out.push((
                    key.to_string(),
                    meta["stage"].as_str().unwrap().to_string(),
                    sub.path().join(format!("{key}.json")),
                    f.path(),
                ));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn an_entry_swapped_for_another_of_its_stage_is_recomputed_with_a_warning() {
    let (dir, cache) = fresh("cache-swap");
    let (reference, _) = run(&dir, &cache, &[]);
    let all = entries(&cache);
    let same_stage: Vec<_> = all.iter().filter(|e| e.1 == "shpb.process").collect();
    assert!(same_stage.len() >= 2, "{all:?}");
    let (from, to) = (same_stage[0], same_stage[1]);
    std::fs::copy(&from.2, &to.2).unwrap();
    std::fs::copy(&from.3, &to.3).unwrap();
    let (hashes, v) = run(&dir, &cache, &[]);
    assert_eq!(hashes, reference, "the swapped entry was served");
    let w = warnings(&v);
    assert!(
        w.iter().any(
            |w| w.contains(&format!("names the entry {}", from.0)) && w.contains("moved aside")
        ),
        "{w:?}"
    );
    // Only the swapped node recomputes: its output has the reference hash,
    // so its descendants' keys are unchanged.
    assert_eq!(misses(&v).len(), 1, "{v}");
    // Repaired: the next run is all hits, without a word.
    let (hashes, v) = run(&dir, &cache, &[]);
    assert_eq!(hashes, reference);
    assert!(misses(&v).is_empty() && warnings(&v).is_empty(), "{v}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_directory_in_place_of_an_entry_is_moved_aside_once() {
    let (dir, cache) = fresh("cache-dir");
    let (reference, _) = run(&dir, &cache, &[]);
    let (key, _, data, _) = entries(&cache).into_iter().next().unwrap();
    std::fs::remove_file(&data).unwrap();
    std::fs::create_dir(&data).unwrap();
    std::fs::write(data.join("inside"), b"x").unwrap();
    let (hashes, v) = run(&dir, &cache, &[]);
    assert_eq!(hashes, reference);
    let w = warnings(&v);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("is not a regular file") && w[0].contains("moved aside"),
        "{w:?}"
    );
    let (hashes, v) = run(&dir, &cache, &[]);
    assert_eq!(hashes, reference);
    assert!(warnings(&v).is_empty(), "warned again: {v}");
    assert!(misses(&v).is_empty());
    // The directory is kept, whole, under damaged/.
    let aside: Vec<PathBuf> = std::fs::read_dir(cache.join("damaged"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    assert_eq!(aside.len(), 1, "{aside:?}");
    assert!(aside[0]
        .file_name()
        .unwrap()
        .to_string_lossy()
        .starts_with(&format!("{key}.json.")));
    assert!(aside[0].join("inside").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn temp_files_of_writers_killed_mid_write_are_removed_by_the_next_run() {
    let (dir, cache) = fresh("cache-kill");
    let p = dir.join("pipelines/lab-shpb.toml");
    // A storm of kill -9s at varied moments of runs that write entries.
    for (k, delay_ms) in [5u64, 20, 40, 60, 90, 130].iter().enumerate() {
        let _ = std::fs::remove_dir_all(&cache);
        let mut victim = std::process::Command::new(env!("CARGO_BIN_EXE_frostrock"))
            .current_dir(&dir)
            .args([
                "run",
                s(&p),
                "--cache",
                s(&cache),
                "--out",
                &format!("v{k}"),
            ])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(*delay_ms));
        let _ = victim.kill(); // SIGKILL
        let _ = victim.wait();
        // One temp file the way a writer killed between create and rename
        // leaves it, so the sweep is tested whatever the kills hit.
        let sub = cache.join("ab");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(sub.join(format!(".ab{k}.json.tmp.99999.1.0")), b"{\"half").unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        let (_, v) = run(&dir, &cache, &[]);
        assert!(temp_files(&cache).is_empty(), "{:?}", temp_files(&cache));
        let notes = v["notes"].as_array().unwrap();
        assert!(
            notes
                .iter()
                .any(|n| n.as_str().unwrap().contains("stale temporary file")),
            "{notes:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_jobs_count_beyond_what_the_run_can_use_is_capped_and_said() {
    let dir = scratch("jobs-cap");
    copy_pipelines(&dir);
    let p = dir.join("pipelines/lab-shpb.toml");
    let one = run_json(&dir, &["run", s(&p), "--no-cache", "-j", "1", "--json"], 0);
    let start = std::time::Instant::now();
    let out = frostrock(&dir, &["run", s(&p), "--no-cache", "-j", "10000", "--json"]);
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("note: -j 10000 capped at "), "{stderr}");
    let many: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cap: usize = many["notes"][0].as_str().unwrap()["-j 10000 capped at ".len()..]
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let cpus = std::thread::available_parallelism().unwrap().get();
    assert!(cap < 10000 && cap <= one["nodes"].as_array().unwrap().len().max(cpus));
    let outputs = |v: &serde_json::Value| -> BTreeMap<String, String> {
        node_field(v, "output").into_iter().collect()
    };
    assert_eq!(outputs(&many), outputs(&one));
    eprintln!("-j 10000: {took:?} (capped at {cap})");
    // Within what the machine can use: no note.
    let out = frostrock(&dir, &["run", s(&p), "--no-cache", "-j", "1", "--json"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("capped"));
    let _ = std::fs::remove_dir_all(&dir);
}
