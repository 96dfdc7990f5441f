//! End to end: where the CPU has AVX2, the DEM runs the packet pair kernel
//! (built with AVX-512F/VL as well where the CPU has those) and the vector
//! integrate; a CPU without AVX2 runs the scalar forms. `FROSTROCK_DEM_SCALAR=1`
//! forces the scalar forms here and `FROSTROCK_DEM_AVX2=1` the AVX2 build.
//! All must give the same artifacts, hash for hash, so a cache filled on one
//! machine serves the other.

mod common;

use common::*;

/// Which kernel a run is asked for: the CPU's best, the AVX2 build, scalar.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kernel {
    Best,
    Avx2,
    Scalar,
}

/// `frostrock ARGS --json` in `cwd` with the kernel's environment; its
/// parsed stdout.
fn run(cwd: &std::path::Path, args: &[&str], kernel: Kernel) -> serde_json::Value {
    let out = frostrock_with(cwd, args, |cmd| {
        cmd.env_remove("FROSTROCK_DEM_SCALAR")
            .env_remove("FROSTROCK_DEM_AVX2");
        match kernel {
            Kernel::Best => {}
            Kernel::Avx2 => {
                cmd.env("FROSTROCK_DEM_AVX2", "1");
            }
            Kernel::Scalar => {
                cmd.env("FROSTROCK_DEM_SCALAR", "1");
            }
        }
    });
    assert!(
        out.status.success(),
        "frostrock {args:?} ({kernel:?})\nstderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn every_pair_kernel_gives_the_same_artifacts() {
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
    let benches = [Kernel::Scalar, Kernel::Avx2, Kernel::Best].map(|k| run(&dir, &bench, k));
    assert_eq!(benches[0]["pair_kernel"], "scalar");
    let kernels: Vec<&str> = benches
        .iter()
        .map(|b| b["pair_kernel"].as_str().unwrap())
        .collect();
    eprintln!("kernels that ran: {kernels:?}");
    if kernels[1] != "packet-avx2" {
        eprintln!("no AVX2 on this CPU: every run takes the scalar forms");
    }
    assert!(
        kernels[2] == kernels[1] || kernels[2] == "packet-avx512vl",
        "{kernels:?}"
    );
    // The bench's loaded specimen ends in the same state, bit for bit.
    let digest = |v: &serde_json::Value| v["state_blake3"].as_str().unwrap().to_owned();
    assert_eq!(digest(&benches[0]).len(), 64);
    for b in &benches[1..] {
        assert_eq!(digest(&benches[0]), digest(b), "{}", b["pair_kernel"]);
    }
    let file = root().join("tests/data/dem-kernels.toml");
    let f = file.to_str().unwrap();
    let report = |kernel: Kernel| {
        let out = dir.join(format!("{kernel:?}"));
        let (c, o) = (out.join("cache"), out.to_str().unwrap().to_owned());
        let c = c.to_str().unwrap().to_owned();
        let v = run(
            &dir,
            &["run", f, "--json", "--cache", &c, "--out", &o],
            kernel,
        );
        node_field(&v, "output")
    };
    let best = report(Kernel::Best);
    let dem = best
        .iter()
        .filter(|(id, _)| !id.starts_with("pore"))
        .count();
    assert_eq!(dem, 3, "pack, freeze and UCS ran: {best:?}");
    assert_eq!(best, report(Kernel::Scalar));
    if kernels[2] != kernels[1] {
        assert_eq!(best, report(Kernel::Avx2));
    }
}
