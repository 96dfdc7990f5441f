//! Damaged run logs through the binary, on a real run of the shipped lab
//! SHPB pipeline: a log cut in half, one flipped byte in a middle zstd
//! chunk, one flipped byte inside a data file's attachment. `replay` must
//! fail on each (it cannot recompute and match every node the run had);
//! `inspect` and `recover` keep every intact node and name what was lost.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// A fresh run of lab-shpb: (scratch dir, its log, its node ids).
fn logged_run(name: &str) -> (PathBuf, PathBuf, Vec<String>) {
    let dir = scratch(name);
    let p = copy_pipelines(&dir);
    let v = run_json(
        &dir,
        &["run", p.join("lab-shpb.toml").to_str().unwrap(), "--json"],
        0,
    );
    let log = PathBuf::from(v["log"].as_str().unwrap());
    let log = if log.is_absolute() {
        log
    } else {
        dir.join(log)
    };
    (dir, log, node_ids(&v))
}

fn text(o: &std::process::Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Node ids a log summary holds, sorted (parallel nodes finish in any order).
fn node_ids(summary: &serde_json::Value) -> Vec<String> {
    let mut ids: Vec<String> = summary["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["id"].as_str().unwrap().to_string())
        .collect();
    ids.sort();
    ids
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_log_cut_in_half_fails_replay_and_inspect_names_the_missing_nodes() {
    let (dir, log, ids) = logged_run("log-cut");
    assert!(ids.len() >= 6, "{ids:?}");
    let bytes = std::fs::read(&log).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let empty = scratch("log-cut-empty");
    let o = frostrock(&empty, &["replay", s(&cut)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("have no record in the log"), "{t}");
    assert!(t.contains("MISSING "), "{t}");
    assert!(!t.contains("all "), "{t}");
    let c = run_json(&dir, &["inspect", s(&cut), "--json"], 0);
    assert_eq!(c["complete"], false);
    assert_eq!(c["intact"], true, "a cut is not damage: {}", c["damage"]);
    let kept = node_ids(&c);
    let missing: Vec<String> = c["missing_nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap().to_string())
        .collect();
    assert!(!kept.is_empty() && !missing.is_empty());
    assert_eq!(kept.len() + missing.len(), ids.len());
    let o = frostrock(&dir, &["inspect", s(&cut)]);
    assert!(
        text(&o).contains(&format!(
            "{} of {} planned nodes have no record",
            missing.len(),
            ids.len()
        )),
        "{}",
        text(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&empty);
}

#[test]
fn a_flipped_byte_in_a_middle_chunk_costs_that_chunk_only() {
    let (dir, log, ids) = logged_run("log-flip");
    let mut bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunks = &summary.chunk_indexes;
    assert!(chunks.len() >= 4, "{} chunks", chunks.len());
    let c = &chunks[chunks.len() / 2];
    let pos = (c.chunk_start_offset + c.chunk_length * 3 / 4) as usize;
    bytes[pos] ^= 0x10;
    let bad = dir.join("flipped.mcap");
    std::fs::write(&bad, &bytes).unwrap();
    let empty = scratch("log-flip-empty");
    let o = frostrock(&empty, &["replay", s(&bad)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains(&format!("damaged: chunk at byte {}", c.chunk_start_offset)),
        "{t}"
    );
    let i = run_json(&dir, &["inspect", s(&bad), "--json"], 0);
    assert_eq!(i["complete"], true);
    let damage = i["damage"].as_array().unwrap();
    assert_eq!(damage.len(), 1, "{damage:?}");
    assert_eq!(damage[0]["record"], "chunk");
    assert_eq!(damage[0]["offset"], c.chunk_start_offset);
    let kept = node_ids(&i);
    let lost_nodes = damage[0]["lost"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["topic"] == "/nodes")
        .map_or(0, |l| l["messages"].as_u64().unwrap()) as usize;
    // Every node outside the chunk is kept.
    assert_eq!(kept.len() + lost_nodes, ids.len(), "{kept:?}");
    assert!(kept.iter().all(|k| ids.contains(k)));
    // The recovered copy keeps the same nodes, is whole, and says what it left out.
    let fixed = dir.join("fixed.mcap");
    let o = frostrock(&dir, &["recover", s(&bad), "-o", s(&fixed)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        text(&o).contains("1 damaged part(s) were left out"),
        "{}",
        text(&o)
    );
    let f = run_json(&dir, &["inspect", s(&fixed), "--json"], 0);
    assert_eq!(f["complete"], true);
    assert_eq!(f["intact"], true, "{}", f["damage"]);
    assert_eq!(node_ids(&f), kept);
    if python_mcap() {
        let py = python_summary(&fixed);
        let nodes = py["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["topic"] == "/nodes")
            .unwrap();
        assert_eq!(nodes["messages"].as_u64(), Some(kept.len() as u64));
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&empty);
}

#[test]
fn a_flipped_byte_in_an_attachment_keeps_every_node() {
    let (dir, log, ids) = logged_run("log-attach");
    let mut bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let a = summary
        .attachment_indexes
        .iter()
        .find(|a| !a.name.starts_with("frostrock:"))
        .expect("a data file's attachment");
    let pos = (a.offset + a.length - 40) as usize;
    bytes[pos] ^= 0x01;
    let bad = dir.join("attach.mcap");
    std::fs::write(&bad, &bytes).unwrap();
    let i = run_json(&dir, &["inspect", s(&bad), "--json"], 0);
    assert_eq!(node_ids(&i), ids);
    let damage = i["damage"].as_array().unwrap();
    assert_eq!(damage.len(), 1, "{damage:?}");
    assert_eq!(damage[0]["record"], format!("attachment {:?}", a.name));
    assert!(damage[0]["reason"]
        .as_str()
        .unwrap()
        .starts_with("CRC mismatch"));
    let o = frostrock(&dir, &["inspect", s(&bad)]);
    let t = text(&o);
    assert!(
        t.contains("the log is damaged") && !t.contains("cut short"),
        "{t}"
    );
    let fixed = dir.join("fixed.mcap");
    let o = frostrock(&dir, &["recover", s(&bad), "-o", s(&fixed)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let f = run_json(&dir, &["inspect", s(&fixed), "--json"], 0);
    assert_eq!(node_ids(&f), ids);
    // Replay needs that file, and says which copy is damaged and how.
    let empty = scratch("log-attach-empty");
    let o = frostrock(&empty, &["replay", s(&bad)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains(&a.name) && t.contains("CRC mismatch"), "{t}");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&empty);
}
