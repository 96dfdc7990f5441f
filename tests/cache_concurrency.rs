//! Several frostrock processes writing one cache at once, through the
//! binary: they never corrupt it, each entry is computed by exactly one of
//! them (the others wait on its lock and read it), every process gets the
//! same hashes as a run without a cache, and a process killed mid-run
//! leaves nothing a later run takes for an entry.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const PIPELINE: &str = r#"
name = "cache-concurrency"
[matrix]
pressure_mpa = [0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
[node.impact]
stage = "shpb.impact"
gas_pressure_mpa = "$pressure_mpa"
[node.curves]
stage = "shpb.process"
inputs = { record = "impact" }
[node.energy]
stage = "energy.balance"
inputs = { test = "curves" }
[node.trend]
stage = "energy.trend"
inputs = { tests = { from = "energy", over = ["pressure_mpa"] } }
"#;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frostrock-cc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("p.toml"), PIPELINE).unwrap();
    dir
}

fn command(dir: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_frostrock"));
    c.current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

/// The outcome of a finished run of the binary with `args` in `dir`.
fn run(dir: &Path, args: &[&str]) -> Outcome {
    outcome(command(dir, args).output().unwrap())
}

/// Node id -> (cache, output hash) of a finished `run --json`, and its warnings.
type Outcome = (BTreeMap<String, (String, String)>, Vec<String>);

fn outcome(out: std::process::Output) -> Outcome {
    assert!(
        out.status.success(),
        "run failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("--json output");
    let nodes = v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            (
                n["id"].as_str().unwrap().to_string(),
                (
                    n["cache"].as_str().unwrap().to_string(),
                    n["output"].as_str().unwrap().to_string(),
                ),
            )
        })
        .collect();
    let warnings = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect();
    (nodes, warnings)
}

fn hashes(o: &Outcome) -> BTreeMap<String, String> {
    o.0.iter()
        .map(|(k, (_, h))| (k.clone(), h.clone()))
        .collect()
}

fn misses(o: &Outcome) -> usize {
    o.0.values().filter(|(c, _)| c == "miss").count()
}

#[test]
fn concurrent_writers_compute_each_entry_once_and_never_corrupt_the_cache() {
    let dir = scratch("writers");
    let reference = run(
        &dir,
        &["run", "p.toml", "--no-cache", "--out", "ref", "--json"],
    );
    let distinct = misses(&reference);
    assert!(
        distinct >= 19,
        "6 cases x 3 nodes and the trend: {distinct}"
    );
    for round in 0..3 {
        let cache = dir.join(format!("cache-{round}"));
        let cache_arg = cache.display().to_string();
        let children: Vec<_> = (0..3)
            .map(|k| {
                let out = format!("out-{round}-{k}");
                command(
                    &dir,
                    &[
                        "run", "p.toml", "--cache", &cache_arg, "--out", &out, "--json", "-j", "2",
                    ],
                )
                .spawn()
                .unwrap()
            })
            .collect();
        let results: Vec<Outcome> = children
            .into_iter()
            .map(|c| outcome(c.wait_with_output().unwrap()))
            .collect();
        for r in &results {
            assert_eq!(
                hashes(r),
                hashes(&reference),
                "round {round}: a concurrent run differs from the run without a cache"
            );
            assert!(r.1.is_empty(), "round {round}: warnings {:?}", r.1);
        }
        let computed: usize = results.iter().map(misses).sum();
        assert_eq!(computed, distinct, "round {round}: every entry is computed by exactly one process (the others wait on its lock)");
        let after = run(
            &dir,
            &[
                "run", "p.toml", "--cache", &cache_arg, "--out", "after", "--json",
            ],
        );
        assert_eq!(
            misses(&after),
            0,
            "round {round}: a rerun is all cache hits"
        );
        assert!(
            after.1.is_empty(),
            "round {round}: the cache verifies whole: {:?}",
            after.1
        );
        assert_eq!(
            common::temp_files(&cache),
            Vec::<PathBuf>::new(),
            "round {round}: no temp file left behind"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_writer_killed_mid_run_leaves_no_entry_a_later_run_trusts() {
    let dir = scratch("killed");
    let reference = run(
        &dir,
        &["run", "p.toml", "--no-cache", "--out", "ref", "--json"],
    );
    let cache = dir.join("cache").display().to_string();
    for delay_ms in [50u64, 200, 400] {
        let mut victim = command(
            &dir,
            &[
                "run", "p.toml", "--cache", &cache, "--out", "victim", "--json", "-j", "2",
            ],
        )
        .spawn()
        .unwrap();
        let other = command(
            &dir,
            &[
                "run", "p.toml", "--cache", &cache, "--out", "other", "--json", "-j", "2",
            ],
        )
        .spawn()
        .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = victim.kill(); // SIGKILL
        let _ = victim.wait();
        let o = outcome(other.wait_with_output().unwrap());
        assert_eq!(
            hashes(&o),
            hashes(&reference),
            "the surviving writer's results"
        );
        assert!(
            o.1.is_empty(),
            "the surviving writer met no corrupt entry: {:?}",
            o.1
        );
        let after = run(
            &dir,
            &[
                "run", "p.toml", "--cache", &cache, "--out", "after", "--json",
            ],
        );
        assert_eq!(hashes(&after), hashes(&reference));
        assert!(
            after.1.is_empty(),
            "no corrupt entry after the kill: {:?}",
            after.1
        );
        assert_eq!(misses(&after), 0);
        std::fs::remove_dir_all(dir.join("cache")).unwrap();
    }
    let _ = std::fs::remove_dir_all(&dir);
}
