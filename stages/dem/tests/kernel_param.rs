//! The solver's kernel is a param of every stage that runs the solver:
//! written into the params' JSON (so into the cache key) when set, left out
//! when `auto`, so the params of runs that do not set it keep their form.

use frostrock_dem::solver::KernelChoice;
use frostrock_dem::{BarCouplingParams, CalibrateParams, FreezeParams, PackParams, UcsParams};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// `auto` is absent from the default's JSON; `scalar` is there and reads back.
fn check<P: Serialize + DeserializeOwned + Default>(name: &str, set: impl Fn(&mut P)) {
    let v = serde_json::to_value(P::default()).unwrap();
    assert!(v.get("kernel").is_none(), "{name}: auto is written: {v}");
    let mut p = P::default();
    set(&mut p);
    let v = serde_json::to_value(&p).unwrap();
    assert_eq!(v["kernel"], "scalar", "{name}");
    let back: P = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(serde_json::to_value(back).unwrap(), v, "{name}");
}

#[test]
fn kernel_is_a_param_left_out_when_auto() {
    let scalar = KernelChoice::Scalar;
    check::<PackParams>("dem.pack", |p| p.kernel = scalar);
    check::<FreezeParams>("dem.freeze", |p| p.kernel = scalar);
    check::<UcsParams>("dem.ucs", |p| p.kernel = scalar);
    check::<BarCouplingParams>("the bar coupling", |p| p.kernel = scalar);
    // dem.calibrate's trials are dem.ucs runs: the kernel is its `ucs`'s.
    let mut c = CalibrateParams::default();
    c.ucs.kernel = scalar;
    let v = serde_json::to_value(&c).unwrap();
    assert_eq!(v["ucs"]["kernel"], "scalar");
    let v = serde_json::to_value(CalibrateParams::default()).unwrap();
    assert!(v["ucs"].get("kernel").is_none());
}

#[test]
fn an_unknown_kernel_is_refused() {
    let e = serde_json::from_str::<UcsParams>("{\"kernel\": \"avx3\"}").unwrap_err();
    assert!(e.to_string().contains("avx3"), "{e}");
}
