//! End to end through the binary: a DEM specimen (dem.pack) struck in the
//! bar (shpb.impact, specimen_model = "dem"), its record processed and
//! balanced unchanged; the impact carries fragments and the energy split; a
//! rerun is all cache hits; a DEM impact without its specimen is bad input.

mod common;

use common::*;

#[test]
fn a_dem_specimen_in_the_bar_runs_end_to_end_and_reruns_from_cache() {
    let dir = scratch("dem-impact");
    let file = root().join("tests/data/dem-impact.toml");
    let f = file.to_str().unwrap();
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    let out = dir.to_str().unwrap();
    let first = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    let log = first["log"].as_str().unwrap();
    let imp = run_json(&dir, &["inspect", log, "--node", "impact", "--json"], 0);
    assert_eq!(imp["model"], "dem");
    let o = &imp["specimen_outcome"];
    assert!(o["particles"].as_u64().unwrap() > 100);
    assert!(o["fragments"]["count"].as_u64().unwrap() >= 1);
    let w = o["energy"]["face_work_j"].as_f64().unwrap();
    let residual = o["energy"]["residual_j"].as_f64().unwrap();
    assert!(
        w > 0.0 && residual.abs() < 0.05 * w,
        "W {w}, residual {residual}"
    );
    // The energy stage reads the same record: its E_a is the face work, within
    // what processing's windows and the 1 MHz recorder leave (10 % of W here).
    let en = run_json(&dir, &["inspect", log, "--node", "energy", "--json"], 0);
    let ea = en["absorbed_j"].as_f64().unwrap();
    let ei = en["incident_j"].as_f64().unwrap();
    assert!(
        (ea - w).abs() < 0.1 * w + 0.01 * ei,
        "E_a {ea} vs W {w} (E_i {ei})"
    );
    let second = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    assert!(misses(&second).is_empty(), "{:?}", misses(&second));
    // Without its specimen a DEM impact is bad input (exit 2), naming the input.
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"bad\"\n[node.impact]\nstage = \"shpb.impact\"\nspecimen_model = \"dem\"\nstriker_velocity_m_s = 5.0\n",
    )
    .unwrap();
    let o = frostrock(
        &dir,
        &["run", bad.to_str().unwrap(), "--cache", c, "--out", out],
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("dem_specimen"));
    let _ = std::fs::remove_dir_all(&dir);
}
