//! Test fixtures: a small but realistic run log, temporary folders, and the
//! independent Python reader (`tests/helpers/read_mcap.py`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::json;

use super::*;

/// A folder under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("frostrock-log-{tag}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
    pub fn join(&self, p: &str) -> PathBuf {
        self.0.join(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub const PIPELINE: &str = "name = \"lab-shpb\"\n[matrix]\ntest = [\"t1\", \"t2\"]\n";
pub const CSV_T1: &[u8] = b"time_s,incident_v\n0,0.001\n1e-6,0.002\n";

pub fn meta(planned: &[&str]) -> RunMeta {
    RunMeta {
        run_id: "20261212T080000Z-abc".into(),
        pipeline_name: "lab-shpb".into(),
        pipeline_path: "pipelines/lab-shpb.toml".into(),
        pipeline_text: PIPELINE.into(),
        preset: None,
        tool_version: "0.1.0".into(),
        matrix: json!({ "test": ["t1", "t2"] }),
        planned_nodes: planned.iter().map(|s| s.to_string()).collect(),
        started_unix_ms: 1_797_000_000_000,
    }
}

pub fn node(id: &str, error: Option<&str>) -> NodeRecord {
    let mut axes = serde_json::Map::new();
    axes.insert("test".into(), json!("t1"));
    NodeRecord {
        id: id.into(),
        stage: "shpb.process".into(),
        stage_version: "1".into(),
        axes,
        params: json!({ "window_us": 250.0 }),
        inputs: vec![InputRecord {
            name: "record".into(),
            node: "signals[test=t1]".into(),
            hash: "ab".repeat(32),
        }],
        output_hash: error.is_none().then(|| "cd".repeat(32)),
        cache: CacheStatus::Miss,
        seconds: 0.125,
        compute_s: Some(0.1),
        error: error.map(str::to_string),
        files: vec![FileRecord {
            path: "data/t1.csv".into(),
            hash: "ef".repeat(32),
        }],
        phase_times_s: [(
            "dem.ucs".to_string(),
            [("pairs".to_string(), 0.75), ("integrate".to_string(), 0.25)].into(),
        )]
        .into(),
    }
}

/// A curve of `n` rows: strain, stress = E·strain with E = 20 GPa, and
/// time = row index · 1 µs, with values that are not round in binary.
pub fn curve(name: &str, n: usize) -> Series {
    let rows = (0..n)
        .map(|i| {
            let strain = 1e-4 * (i as f64).sqrt() / 3.0;
            vec![strain, 20e9 * strain, i as f64 * 1e-6]
        })
        .collect();
    Series {
        name: name.into(),
        columns: vec!["strain".into(), "stress_pa".into(), "time_s".into()],
        rows,
    }
}

/// What the fixture wrote, to compare readers against.
pub struct Fixture {
    pub path: PathBuf,
    pub nodes: Vec<NodeRecord>,
    /// File length right after each `node_finished` returned.
    pub after_node: Vec<u64>,
    /// File length right after `create` returned.
    pub after_create: u64,
}

pub const PLAN: [&str; 4] = [
    "signals[test=t1]",
    "curves[test=t1]",
    "energy[test=t1]",
    "big",
];

/// The fixture's first time stamp, ns: the run's start (`meta`).
pub const FIXTURE_NS: u64 = 1_797_000_000_000_000_000;

/// Writes a finished log: 4 planned nodes, the last of them with a series
/// large enough (`big_rows` rows) to span several chunks. Its time stamps
/// count up from [`FIXTURE_NS`], so its bytes are the same on every run.
pub fn write_fixture(dir: &TempDir, big_rows: usize) -> Fixture {
    let path = dir.join("runs/lab-shpb/r1/run.mcap");
    let mut w = RunLogWriter::create_at(&path, &meta(&PLAN), FIXTURE_NS).unwrap();
    let len = |p: &Path| std::fs::metadata(p).unwrap().len();
    let after_create = len(&path);
    w.attach_file("data/t1.csv", CSV_T1).unwrap();
    w.attach_file("data/t1.csv", CSV_T1).unwrap(); // deduplicated
    let mut nodes = Vec::new();
    let mut after_node = Vec::new();
    let steps: Vec<(NodeRecord, Option<Vec<u8>>, Vec<Series>)> = vec![
        (
            node(PLAN[0], None),
            Some(br#"{"samples":2}"#.to_vec()),
            vec![curve("gauges", 40)],
        ),
        (
            node(PLAN[1], None),
            Some(br#"{"peak_stress_pa":1.5e8,"notes":[]}"#.to_vec()),
            vec![curve("stress_strain", 300), curve("force_balance", 10)],
        ),
        (node(PLAN[2], Some("energy: E_i is zero")), None, vec![]),
        (
            node(PLAN[3], None),
            Some(br#"{"ok":true}"#.to_vec()),
            vec![curve("long", big_rows)],
        ),
    ];
    for (n, artifact, series) in steps {
        let schema =
            json!({"type": "object", "properties": {"peak_stress_pa": {"type": "number"}}});
        let schema = (n.id == PLAN[1]).then_some(&schema);
        w.node_finished(&n, artifact.as_deref(), schema, &series)
            .unwrap();
        after_node.push(len(&path));
        nodes.push(n);
    }
    w.finish().unwrap();
    Fixture {
        path,
        nodes,
        after_node,
        after_create,
    }
}

/// Writes the first `len` bytes of `src` to `dst`.
pub fn truncate_copy(src: &Path, dst: &Path, len: u64) {
    let bytes = std::fs::read(src).unwrap();
    std::fs::write(dst, &bytes[..len as usize]).unwrap();
}

/// Writes the first `len` bytes of `bytes` to `dst`.
pub fn write_prefix(bytes: &[u8], dst: &Path, len: u64) {
    std::fs::write(dst, &bytes[..len as usize]).unwrap();
}

/// Summary of `path` by the Python reader, or `None` (with a note printed)
/// when python3 with the `mcap` package is not available. `Err` carries the
/// reader's stderr when it failed on the file.
pub fn python_summary(path: &Path, args: &[&str]) -> Option<Result<serde_json::Value, String>> {
    let ok = Command::new("python3")
        .args(["-c", "import mcap.reader"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        eprintln!("NOTE: python3 with the `mcap` package not found; Python reader check skipped");
        return None;
    }
    let script = repo_root().join("tests/helpers/read_mcap.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(path)
        .args(args)
        .output()
        .unwrap();
    if !out.status.success() {
        return Some(Err(String::from_utf8_lossy(&out.stderr).into_owned()));
    }
    Some(Ok(serde_json::from_slice(&out.stdout).unwrap()))
}

/// The repository root: three levels above this file (src/log/testutil.rs).
// `file!()` is relative to the manifest dir in the root crate and absolute
// in a crate that includes this module by `#[path]`; `join` handles both.
#[allow(clippy::join_absolute_paths)]
fn repo_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR")).join(file!());
    here.ancestors().nth(3).unwrap().to_path_buf()
}
