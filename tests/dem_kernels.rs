//! End to end: where the CPU has AVX2, the DEM runs the packet pair kernel
//! and the vector integrate; a CPU without it runs the scalar forms
//! (`FROSTROCK_DEM_SCALAR=1` forces them here). Both must give the same
//! artifacts, hash for hash, so a cache filled on one machine serves the
//! other.

mod common;

use common::*;

/// `frostrock ARGS --json` in `cwd`, with `FROSTROCK_DEM_SCALAR` set or
/// not; its parsed stdout.
fn run(cwd: &std::path::Path, args: &[&str], scalar: bool) -> serde_json::Value {
    let out = frostrock_with(cwd, args, |cmd| {
        match scalar {
            true => cmd.env("FROSTROCK_DEM_SCALAR", "1"),
            false => cmd.env_remove("FROSTROCK_DEM_SCALAR"),
        };
    });
    assert!(
        out.status.success(),
        "frostrock {args:?} (scalar {scalar})\nstderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn scalar_and_vector_kernels_give_the_same_artifacts() {
    let dir = scratch("kernels");
    let bench = [
        "bench",
        "dem",
        "--particles",
        "500",
        "--steps",
        "5",
        "--json",
    ];
    let (scalar_bench, vector_bench) = (run(&dir, &bench, true), run(&dir, &bench, false));
    assert_eq!(scalar_bench["pair_kernel"], "scalar");
    if vector_bench["pair_kernel"] != "packet-avx2" {
        eprintln!("no AVX2 on this CPU: both runs take the scalar forms");
    }
    // The bench's loaded specimen ends in the same state, bit for bit.
    let digest = |v: &serde_json::Value| v["state_blake3"].as_str().unwrap().to_owned();
    assert_eq!(digest(&scalar_bench).len(), 64);
    assert_eq!(digest(&scalar_bench), digest(&vector_bench));
    let file = root().join("tests/data/dem-kernels.toml");
    let f = file.to_str().unwrap();
    let report = |scalar: bool| {
        let out = dir.join(if scalar { "scalar" } else { "vector" });
        let (c, o) = (out.join("cache"), out.to_str().unwrap().to_owned());
        let c = c.to_str().unwrap().to_owned();
        let v = run(
            &dir,
            &["run", f, "--json", "--cache", &c, "--out", &o],
            scalar,
        );
        node_field(&v, "output")
    };
    let (vector, scalar) = (report(false), report(true));
    let dem = vector
        .iter()
        .filter(|(id, _)| !id.starts_with("pore"))
        .count();
    assert_eq!(dem, 3, "pack, freeze and UCS ran: {vector:?}");
    assert_eq!(vector, scalar);
}
