//! End to end: what a DEM user gets besides the artifacts, on a CI-sized
//! pipeline (tests/data/dem-outputs.toml, about 400 particles): ParaView
//! files under the run directory with a `.pvd` series per kind, whose counts
//! match the artifacts; `foxglove.SceneUpdate` messages on `/scene/<node>`
//! that the independent Python `mcap` reader opens and validates against
//! their schema; none of it on a cache hit; progress bars on a terminal
//! and none with `--json` or on a pipe.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;

/// Attribute `name` of the first element that has it.
fn attr(text: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let rest = text
        .split(&key)
        .nth(1)
        .unwrap_or_else(|| panic!("no {name}"));
    rest.split('"').next().unwrap().to_string()
}

/// The `file` entries of a `.pvd`, with their time steps.
fn pvd_files(pvd: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(pvd).unwrap();
    assert!(text.contains("<VTKFile type=\"Collection\""), "{text}");
    text.lines()
        .filter(|l| l.starts_with("<DataSet "))
        .map(|l| (attr(l, "timestep").parse().unwrap(), attr(l, "file")))
        .collect()
}

fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' => 62,
            b'/' => 63,
            _ => 0,
        }
    };
    let mut out = Vec::new();
    for q in s.as_bytes().chunks(4) {
        let pad = q.iter().filter(|c| **c == b'=').count();
        let v = q.iter().fold(0u32, |a, c| (a << 6) | val(*c));
        out.extend_from_slice(&v.to_be_bytes()[1..4 - pad]);
    }
    out
}

/// The raw values of the named `DataArray` of a `.vtp`, checking its byte-count header.
fn data_array(vtp: &str, name: &str) -> Vec<u8> {
    let start = vtp
        .find(&format!("Name=\"{name}\""))
        .unwrap_or_else(|| panic!("no array {name}"));
    let body = vtp[start..]
        .split('>')
        .nth(1)
        .unwrap()
        .split('<')
        .next()
        .unwrap();
    let raw = unbase64(body);
    let n = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
    assert_eq!(n, raw.len() - 8, "{name}: header byte count");
    raw[8..].to_vec()
}

fn run_dir(v: &serde_json::Value) -> PathBuf {
    Path::new(v["log"].as_str().unwrap())
        .parent()
        .unwrap()
        .to_path_buf()
}

#[test]
fn vtk_series_and_scene_messages_match_the_artifacts_and_a_cache_hit_writes_none() {
    let dir = scratch("dem-outputs");
    let file = root().join("tests/data/dem-outputs.toml");
    let (f, c, out) = (
        file.to_str().unwrap(),
        dir.join("cache"),
        dir.to_str().unwrap(),
    );
    let c = c.to_str().unwrap();
    let first = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    let run = run_dir(&first);
    let log = first["log"].as_str().unwrap();
    let pack = run_json(&dir, &["inspect", log, "--node", "pack", "--json"], 0);
    let ucs = run_json(&dir, &["inspect", log, "--node", "ucs", "--json"], 0);
    let n = pack["particles"]["position_m"].as_array().unwrap().len();
    let bonds = pack["bonds"].as_array().unwrap().len();
    let cracks = ucs["cracks"].as_array().unwrap().len();
    let samples = ucs["curve"]["time_s"].as_array().unwrap().len();
    assert!(n > 200 && bonds > n && cracks > 0, "{n} {bonds} {cracks}");

    // dem.pack: the final state only.
    let pack_dir = run.join("vtk/pack");
    for kind in ["particles", "bonds", "cracks"] {
        let list = pvd_files(&pack_dir.join(format!("{kind}.pvd")));
        assert_eq!(list.len(), 1, "{kind}: {list:?}");
    }
    let p0 = std::fs::read_to_string(pack_dir.join("particles_0000.vtp")).unwrap();
    assert_eq!(attr(&p0, "NumberOfPoints"), n.to_string());
    assert_eq!(attr(&p0, "NumberOfVerts"), n.to_string());
    let radius = data_array(&p0, "radius_m");
    assert_eq!(radius.len(), 4 * n);
    let r0 = f32::from_le_bytes(radius[..4].try_into().unwrap());
    let r0_art = pack["particles"]["radius_m"][0].as_f64().unwrap() as f32;
    assert_eq!(r0, r0_art, "first radius");
    assert_eq!(data_array(&p0, "stress_pa").len(), 9 * 4 * n);
    let b0 = std::fs::read_to_string(pack_dir.join("bonds_0000.vtp")).unwrap();
    assert_eq!(attr(&b0, "NumberOfLines"), bonds.to_string());
    assert_eq!(data_array(&b0, "connectivity").len(), 2 * 8 * bonds);

    // dem.ucs: every 40th sample and the final state, in time order.
    let frames = samples / 40 + usize::from(!samples.is_multiple_of(40));
    let ucs_dir = run.join("vtk/ucs");
    let list = pvd_files(&ucs_dir.join("particles.pvd"));
    assert_eq!(list.len(), frames, "{samples} samples: {list:?}");
    assert!(list.windows(2).all(|w| w[1].0 > w[0].0), "{list:?}");
    for (k, (_, name)) in list.iter().enumerate() {
        assert_eq!(*name, format!("particles_{k:04}.vtp"));
        assert!(ucs_dir.join(name).is_file(), "{name}");
    }
    let last =
        std::fs::read_to_string(ucs_dir.join(format!("cracks_{:04}.vtp", frames - 1))).unwrap();
    assert_eq!(attr(&last, "NumberOfPoints"), cracks.to_string());
    let bl = std::fs::read_to_string(ucs_dir.join(format!("bonds_{:04}.vtp", frames - 1))).unwrap();
    let broken = data_array(&bl, "status")
        .iter()
        .filter(|s| **s != 0)
        .count();
    assert_eq!(broken, cracks, "broken bonds in the last bonds file");

    // The scene topics, read by the independent Python reader.
    if python_mcap() {
        let o = Command::new("python3")
            .arg(root().join("tests/helpers/read_mcap.py"))
            .args([
                log,
                "--topic",
                "/scene/ucs",
                "--validate",
                "/scene/ucs",
                "--validate",
                "/scene/pack",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let py: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let scene_frames = samples / 20 + usize::from(!samples.is_multiple_of(20));
        for (topic, count) in [("/scene/ucs", scene_frames), ("/scene/pack", 1)] {
            let v = &py["validated"][topic];
            assert_eq!(v["schema"], "foxglove.SceneUpdate", "{topic}");
            assert_eq!(v["messages"].as_u64(), Some(count as u64), "{topic}");
            assert_eq!(v["errors"], serde_json::json!([]), "{topic}");
        }
        let ch = py["channels"].as_array().unwrap();
        let scene = ch.iter().find(|c| c["topic"] == "/scene/ucs").unwrap();
        assert_eq!(scene["schema_encoding"], "jsonschema");
        assert_eq!(scene["message_encoding"], "json");
        let msgs = py["messages"].as_array().unwrap();
        let spheres = |m: &serde_json::Value, e: usize| {
            m["data"]["entities"][e]["spheres"]
                .as_array()
                .unwrap()
                .len()
        };
        assert!(
            msgs.iter().all(|m| spheres(m, 0) == n),
            "every particle drawn below 4,000"
        );
        let last = msgs.last().unwrap();
        assert_eq!(spheres(last, 1), cracks.min(1000), "final cracks drawn");
        assert_eq!(last["data"]["entities"][0]["frame_id"], "specimen_mm");
        let d = last["data"]["entities"][0]["spheres"][0]["size"]["x"]
            .as_f64()
            .unwrap();
        let r = pack["particles"]["radius_m"][0].as_f64().unwrap();
        assert!(
            (d - 2e3 * r).abs() < 1e-3,
            "diameter {d} mm of radius {r} m"
        );
    } else {
        eprintln!("python3 with `mcap` not found: scene topics not read independently");
    }

    // A rerun is all hits: no stage runs, so no files and no scenes.
    let second = run_json(&dir, &["run", f, "--json", "--cache", c, "--out", out], 0);
    assert!(misses(&second).is_empty());
    assert!(
        !run_dir(&second).join("vtk").exists(),
        "a cache hit wrote VTK files"
    );
}

/// Output of the binary run on a pseudo-terminal (`script`), or None when
/// `script` is not there.
fn on_a_terminal(dir: &Path, args: &str) -> Option<String> {
    let bin = env!("CARGO_BIN_EXE_frostrock");
    let o = Command::new("script")
        .current_dir(dir)
        .args(["-qfec", &format!("{bin} {args}"), "/dev/null"])
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Bar, spinner or cursor-control characters of a drawn progress bar.
fn has_bar_characters(s: &str) -> bool {
    s.contains(['█', '░', '\u{1b}']) || s.contains("ETA") || s.contains("steps/s")
}

#[test]
fn progress_shows_on_a_terminal_and_never_with_json_or_piped() {
    let dir = scratch("dem-progress");
    let file = root().join("tests/data/dem-outputs.toml");
    let cache = dir.join("cache");
    let base = format!(
        "run '{}' --cache '{}' --out '{}'",
        file.display(),
        cache.display(),
        dir.display()
    );
    let Some(plain) = on_a_terminal(&dir, &base) else {
        eprintln!("`script` not found: the terminal case is not tested");
        return;
    };
    // The run bar with its ETA, and each DEM node's bar with its own step
    // counter (`k/N`), rate and progress line.
    assert!(
        plain.contains(" nodes, ETA ") && plain.contains("steps/s"),
        "no run bar on a terminal: {plain}"
    );
    for (node, line, total) in [
        ("pack", "dem.pack, t = ", "/1500 "),
        ("ucs", "dem.ucs, t = ", ""),
    ] {
        assert!(
            plain.contains(&format!("  {node} ")) && plain.contains(line) && plain.contains(total),
            "no bar of node {node}: {plain}"
        );
    }
    let json = on_a_terminal(&dir, &format!("{base} --no-cache --json")).unwrap();
    assert!(!has_bar_characters(&json), "{json}");
    let v: serde_json::Value =
        serde_json::from_str(json.trim()).expect("only JSON on the terminal");
    assert_eq!(v["nodes"].as_array().unwrap().len(), 2);
    // Piped, with a DEM node computing: the summary only.
    let o = frostrock(
        &dir,
        &[
            "run",
            file.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--force",
            "pack",
        ],
    );
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!has_bar_characters(&err), "progress on a pipe: {err}");
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("(1 computed, 1 from cache)"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn freeze_offers_one_frame_per_path_point_when_asked() {
    let dir = scratch("dem-freeze-frames");
    let file = root().join("tests/data/dem-freeze-frames.toml");
    let c = dir.join("cache");
    let v = run_json(
        &dir,
        &[
            "run",
            file.to_str().unwrap(),
            "--json",
            "--cache",
            c.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
        0,
    );
    let vtk = run_dir(&v).join("vtk/freeze");
    let frames = pvd_files(&vtk.join("particles.pvd"));
    // The default path 20 -> 0 -> -10 -> -20 °C (FreezeParams::default): one
    // state after each point's relaxation, the last being the final state.
    let points = frostrock_dem::FreezeParams::default().path.len();
    assert_eq!(frames.len(), points, "{frames:?}");
    assert!(
        frames.windows(2).all(|w| w[1].0 > w[0].0),
        "times rise: {frames:?}"
    );
    for kind in ["bonds", "cracks"] {
        assert_eq!(
            pvd_files(&vtk.join(format!("{kind}.pvd"))).len(),
            points,
            "{kind}"
        );
    }
}
