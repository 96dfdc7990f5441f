//! End to end: every kernel of the DEM solver (the `kernel` param of the
//! stages that run it: `auto`, `scalar`, `avx2`, `avx512`) gives the same
//! artifacts, hash for hash, so a cache filled on one machine serves
//! another. The choice is part of each node's params, so of its cache key;
//! `auto` (the default) is left out of the params and keeps the keys of
//! pipelines that do not set it.

mod common;

use common::*;
use frostrock_dem::solver::KernelChoice;

/// The kernels this CPU runs, `auto` first (an explicit choice the CPU
/// lacks is refused, so it is left out).
fn kernels() -> Vec<KernelChoice> {
    let ks: Vec<KernelChoice> = KernelChoice::ALL
        .into_iter()
        .filter(|k| k.resolve().is_ok())
        .collect();
    eprintln!("kernels on this CPU: {ks:?}");
    assert_eq!(ks[..2], [KernelChoice::Auto, KernelChoice::Scalar]);
    ks
}

/// The pipeline text with `kernel = "<k>"` in every DEM node (none for `auto`).
fn with_kernel(pipeline: &str, k: KernelChoice) -> String {
    pipeline
        .lines()
        .map(|l| match l.starts_with("stage = \"dem.") && !k.is_auto() {
            true => format!("{l}\nkernel = \"{}\"\n", k.name()),
            false => format!("{l}\n"),
        })
        .collect()
}

#[test]
fn every_kernel_gives_the_same_bench_state() {
    let dir = scratch("kernels-bench");
    let runs: Vec<serde_json::Value> = kernels()
        .into_iter()
        .map(|k| {
            let args: Vec<&str> = "bench dem --particles 500 --steps 5 --json --kernel"
                .split(' ')
                .chain([k.name()])
                .collect();
            run_json(&dir, &args, 0)
        })
        .collect();
    assert_eq!(runs[1]["pair_kernel"], "scalar");
    let ran: Vec<&str> = runs
        .iter()
        .map(|b| b["pair_kernel"].as_str().unwrap())
        .collect();
    eprintln!("kernels that ran: {ran:?}");
    // The bench's loaded specimen ends in the same state, bit for bit.
    let digest = |v: &serde_json::Value| v["state_blake3"].as_str().unwrap().to_owned();
    assert_eq!(digest(&runs[0]).len(), 64);
    for b in &runs[1..] {
        assert_eq!(digest(&runs[0]), digest(b), "{}", b["pair_kernel"]);
    }
}

#[test]
fn every_kernel_gives_the_same_artifacts() {
    let dir = scratch("kernels-pipeline");
    let text = std::fs::read_to_string(root().join("tests/data/dem-kernels.toml")).unwrap();
    // One cache for all runs: a kernel's DEM nodes must miss the entries
    // another kernel left (their keys differ), the pore nodes hit them.
    let cache = dir.join("cache");
    let cache = cache.to_str().unwrap();
    let mut first: Option<Vec<(String, String)>> = None;
    for k in kernels() {
        let file = dir.join(format!("dem-kernels-{}.toml", k.name()));
        std::fs::write(&file, with_kernel(&text, k)).unwrap();
        let out = dir.join(k.name());
        let args = [
            "run",
            file.to_str().unwrap(),
            "--json",
            "--cache",
            cache,
            "--out",
            out.to_str().unwrap(),
        ];
        let v = run_json(&dir, &args, 0);
        let outputs = node_field(&v, "output");
        let dem: Vec<(String, String)> = caches(&v)
            .into_iter()
            .filter(|(id, _)| !id.starts_with("pore"))
            .collect();
        assert_eq!(dem.len(), 3, "pack, freeze and UCS ran: {outputs:?}");
        match &first {
            None => first = Some(outputs),
            Some(auto) => {
                assert_eq!(auto, &outputs, "kernel = {:?}", k.name());
                assert!(
                    dem.iter().all(|(_, c)| c == "miss"),
                    "kernel = {:?} is in the DEM nodes' keys: {dem:?}",
                    k.name()
                );
            }
        }
    }
}
