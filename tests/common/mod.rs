//! Helpers for the end-to-end tests: a scratch copy of a shipped pipeline,
//! running the binary, reading its JSON.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frostrock-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Copy the shipped pipelines folder (files and data) into `dir`.
pub fn copy_pipelines(dir: &Path) -> PathBuf {
    let to = dir.join("pipelines");
    copy_tree(&root().join("pipelines"), &to);
    to
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let name = e.file_name();
        if name == ".frostrock" || name == "runs" {
            continue;
        }
        let p = e.path();
        if p.is_dir() {
            copy_tree(&p, &to.join(&name));
        } else {
            std::fs::copy(&p, to.join(&name)).unwrap();
        }
    }
}

/// Run the binary in `cwd`.
pub fn frostrock(cwd: &Path, args: &[&str]) -> Output {
    frostrock_with(cwd, args, |_| {})
}

/// Run the binary in `cwd`, with `setup` applied to the command first (to
/// set environment variables, say).
pub fn frostrock_with(cwd: &Path, args: &[&str], setup: impl FnOnce(&mut Command)) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_frostrock"));
    cmd.current_dir(cwd).args(args);
    setup(&mut cmd);
    cmd.output().expect("the binary runs")
}

/// Run and parse `--json` stdout, asserting the exit code.
pub fn run_json(cwd: &Path, args: &[&str], code: i32) -> serde_json::Value {
    let out = frostrock(cwd, args);
    assert_eq!(
        out.status.code(),
        Some(code),
        "frostrock {args:?}\nstdout: {}\nstderr: {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

/// (id, `field`) of each node of a run's JSON (`field` a string).
/// The run log a `run --json` output names, resolved against `cwd` when
/// the path is relative.
pub fn log_of(cwd: &Path, v: &serde_json::Value) -> PathBuf {
    let named = v["log"].as_str().expect("the run names its log");
    let joined = cwd.join(named);
    if joined.exists() {
        joined
    } else {
        named.into()
    }
}

pub fn node_field(v: &serde_json::Value, field: &str) -> Vec<(String, String)> {
    v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            (
                n["id"].as_str().unwrap().to_string(),
                n[field].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// (id, cache) of each node of a run's JSON.
pub fn caches(v: &serde_json::Value) -> Vec<(String, String)> {
    node_field(v, "cache")
}

/// Ids of the nodes that were computed (cache miss).
pub fn misses(v: &serde_json::Value) -> Vec<String> {
    caches(v)
        .into_iter()
        .filter(|(_, c)| c == "miss")
        .map(|(id, _)| id)
        .collect()
}

/// Whether python3 with the `mcap` package is available.
pub fn python_mcap() -> bool {
    Command::new("python3")
        .args(["-c", "import mcap"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Summary of a log by the independent Python reader.
pub fn python_summary(log: &Path) -> serde_json::Value {
    let out = Command::new("python3")
        .arg(root().join("tests/helpers/read_mcap.py"))
        .arg(log)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "read_mcap.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Every file in the entry folders of a cache.
pub fn entry_files(cache: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(cache)
        .into_iter()
        .flatten()
        .flatten()
        .flat_map(|sub| {
            std::fs::read_dir(sub.path())
                .into_iter()
                .flatten()
                .flatten()
        })
        .map(|f| f.path())
        .collect()
}

/// Temp files (`.<name>.tmp.<pid>...`) in the entry folders of a cache.
pub fn temp_files(cache: &Path) -> Vec<PathBuf> {
    entry_files(cache)
        .into_iter()
        .filter(|f| {
            f.file_name()
                .is_some_and(|n| n.to_string_lossy().contains(".tmp."))
        })
        .collect()
}
