//! Writing a run log as the run goes.
//!
//! Channel and schema ids follow the layout of `ids.rs`, so two runs
//! of one pipeline give the same ids whatever order their nodes finish in.
//!
//! Times: every message's `log_time` and `publish_time` come from one
//! monotonic nanosecond counter, `t = max(now_ns, t_prev + 1)`, where
//! `now_ns` is the wall clock (ns since the Unix epoch) at write time. The
//! rows of a series get `t0, t0 + 1, t0 + 2, ...` ns in row order, so a
//! reader sorting by time keeps the row order.
//!
//! Chunks are buffered in memory and written whole (`disable_seeking`), so
//! the file on disk only ever grows by complete chunks and records: a
//! process killed at any point leaves at most one partial record at the end.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, WriteOptions, Writer};

use super::foxglove::foxglove_schema;
use super::ids::{ChannelIds, NODES_CHANNEL};
use super::scene;
use super::schema::{self, RowEncoder};
use super::{
    artifact_topic, series_topic, LogError, NodeRecord, RunMeta, Series, MESSAGE_ENCODING,
    NODES_TOPIC, PIPELINE_ATTACHMENT, RUN_METADATA, SCHEMA_ENCODING,
};

/// Writes `run.mcap` while a run goes on. Call [`Self::create`] once,
/// [`Self::attach_file`] for every input file read, [`Self::node_finished`]
/// for every node that finished or failed, then [`Self::finish`].
///
/// Dropping the writer without `finish` still writes the summary on a best
/// effort basis (errors are then ignored); a killed process writes none, and
/// [`super::read_run`] / [`super::recover`] handle that file.
pub struct RunLogWriter {
    path: PathBuf,
    mcap: Writer<BufWriter<File>>,
    ids: ChannelIds,
    clock: Clock,
    attached: BTreeMap<String, blake3::Hash>,
    logged: BTreeSet<String>,
    sequences: BTreeMap<u16, u32>,
    row: Vec<u8>,
}

impl RunLogWriter {
    /// Creates `path` (and its parent folders), writes the header, the
    /// [`RUN_METADATA`] metadata record and the pipeline file as the
    /// [`PIPELINE_ATTACHMENT`] attachment, registers `/nodes`, and flushes.
    /// A file already at `path` is replaced.
    pub fn create(path: &Path, meta: &RunMeta) -> Result<Self, LogError> {
        Self::create_with_clock(path, meta, Clock::default())
    }

    /// [`RunLogWriter::create`] with every time stamp counted up from
    /// `start_ns` instead of read from the wall clock: a log whose bytes
    /// depend only on what is written (the log tests' fixtures).
    #[cfg(test)]
    pub(crate) fn create_at(path: &Path, meta: &RunMeta, start_ns: u64) -> Result<Self, LogError> {
        let clock = Clock {
            last: None,
            fixed_ns: Some(start_ns),
        };
        Self::create_with_clock(path, meta, clock)
    }

    fn create_with_clock(path: &Path, meta: &RunMeta, clock: Clock) -> Result<Self, LogError> {
        let ids = ChannelIds::new(&meta.planned_nodes)?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| LogError::io(dir, e))?;
        }
        let file = File::create(path).map_err(|e| LogError::io(path, e))?;
        let mcap = write_options(&format!("frostrock {}", meta.tool_version))
            .create(BufWriter::new(file))
            .map_err(|e| LogError::mcap(path, e))?;
        let mut w = RunLogWriter {
            path: path.to_path_buf(),
            mcap,
            ids,
            clock,
            attached: BTreeMap::new(),
            logged: BTreeSet::new(),
            sequences: BTreeMap::new(),
            row: Vec::new(),
        };
        let metadata = Metadata {
            name: RUN_METADATA.to_string(),
            metadata: meta_to_map(meta),
        };
        w.mcap
            .write_metadata(&metadata)
            .map_err(|e| LogError::mcap(path, e))?;
        w.attach(
            PIPELINE_ATTACHMENT,
            "application/toml",
            meta.pipeline_text.as_bytes(),
        )?;
        let node_schema = serde_json::to_vec(&schema::node_schema()).unwrap_or_default();
        w.register(
            NODES_CHANNEL,
            schema::NODE_SCHEMA_NAME,
            &node_schema,
            NODES_TOPIC,
            BTreeMap::new(),
        )?;
        w.flush()?;
        Ok(w)
    }

    /// Attaches an input file read by a node, under its path as written in
    /// the pipeline. The same name with the same bytes is stored once; the
    /// same name with other bytes is an [`LogError::AttachmentConflict`].
    pub fn attach_file(&mut self, name: &str, bytes: &[u8]) -> Result<(), LogError> {
        let media = media_type(name);
        self.attach(name, media, bytes)?;
        self.flush()
    }

    /// Logs a finished (or failed) node: its artifact on `/artifact/<id>`
    /// (schema `artifact_schema`, e.g. schemars output, rewritten into the
    /// subset Foxglove reads, see `foxglove.rs`; an empty object schema when
    /// `None`), each
    /// series on `/series/<id>/<name>` (one message per row), and last its
    /// record on `/nodes`; then closes the chunk and flushes it, so a process
    /// killed after this call leaves the node readable.
    ///
    /// Everything is checked before anything is written: an error leaves the
    /// log as it was.
    pub fn node_finished(
        &mut self,
        node: &NodeRecord,
        artifact_json: Option<&[u8]>,
        artifact_schema: Option<&serde_json::Value>,
        series: &[Series],
    ) -> Result<(), LogError> {
        self.check_node(node, artifact_json, series)?;
        let record = serde_json::to_vec(node).map_err(|e| LogError::InvalidNode {
            node: node.id.clone(),
            reason: e.to_string(),
        })?;
        if let Some(bytes) = artifact_json {
            let id = self.ids.artifact(&node.id)?;
            let schema = artifact_schema
                .map(foxglove_schema)
                .unwrap_or_else(schema::permissive_object_schema);
            let meta = BTreeMap::from([
                ("node".to_string(), node.id.clone()),
                ("stage".to_string(), node.stage.clone()),
            ]);
            let schema_bytes = serde_json::to_vec(&schema).unwrap_or_default();
            let name = schema::artifact_schema_name(&node.stage);
            self.register(id, &name, &schema_bytes, &artifact_topic(&node.id), meta)?;
            let t = self.clock.next();
            self.message(id, t, bytes)?;
        }
        for (j, s) in series.iter().enumerate() {
            let id = self.ids.series(&node.id, j)?;
            let columns = serde_json::to_string(&s.columns).unwrap_or_default();
            let meta = BTreeMap::from([
                ("node".to_string(), node.id.clone()),
                ("series".to_string(), s.name.clone()),
                ("columns".to_string(), columns),
            ]);
            let schema_bytes =
                serde_json::to_vec(&schema::series_schema(&s.name, &s.columns)).unwrap_or_default();
            let name = schema::series_schema_name(&s.name);
            self.register(
                id,
                &name,
                &schema_bytes,
                &series_topic(&node.id, &s.name),
                meta,
            )?;
            let encoder = RowEncoder::new(&s.columns);
            let t0 = self.clock.reserve(s.rows.len() as u64);
            let mut row = std::mem::take(&mut self.row);
            for (k, values) in s.rows.iter().enumerate() {
                encoder.encode(values, &mut row);
                self.message(id, t0 + k as u64, &row)?;
            }
            self.row = row;
        }
        let t = self.clock.next();
        self.message(NODES_CHANNEL, t, &record)?;
        self.logged.insert(node.id.clone());
        self.flush()
    }

    /// Writes one `foxglove.SceneUpdate` message (a JSON object, see
    /// `scene.rs`) on `/scene/<node id>`, registering the channel on first
    /// use. Called while the node computes, so its messages precede its
    /// `/nodes` record; they reach the disk with the next flushed chunk.
    pub fn scene(&mut self, node_id: &str, json: &[u8]) -> Result<(), LogError> {
        self.ids.check_planned(node_id)?;
        check_json_object(json).map_err(|reason| LogError::InvalidNode {
            node: node_id.to_string(),
            reason: format!("scene message: {reason}"),
        })?;
        let id = self.ids.scene(node_id)?;
        let meta = BTreeMap::from([("node".to_string(), node_id.to_string())]);
        let topic = super::scene_topic(node_id);
        self.register(id, scene::SCHEMA_NAME, scene::schema_bytes(), &topic, meta)?;
        let t = self.clock.next();
        self.message(id, t, json)
    }

    /// Writes the summary (schemas, channels, statistics, chunk, attachment
    /// and metadata indexes), the footer and the end magic, and flushes.
    pub fn finish(mut self) -> Result<(), LogError> {
        let path = self.path.clone();
        self.mcap.finish().map_err(|e| LogError::mcap(&path, e))?;
        let buffered = self.mcap.into_inner();
        buffered
            .into_inner()
            .map_err(|e| LogError::io(&path, e.into_error()))?;
        Ok(())
    }

    /// Path of the log being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn check_node(
        &self,
        node: &NodeRecord,
        artifact_json: Option<&[u8]>,
        series: &[Series],
    ) -> Result<(), LogError> {
        let bad = |reason: &str| LogError::InvalidNode {
            node: node.id.clone(),
            reason: reason.into(),
        };
        if node.id.is_empty() {
            return Err(bad("empty node id"));
        }
        if self.logged.contains(&node.id) {
            return Err(bad("already logged"));
        }
        if !(node.seconds.is_finite() && node.seconds >= 0.0) {
            return Err(bad("seconds must be finite and >= 0"));
        }
        let phase_ok = |s: &f64| s.is_finite() && *s >= 0.0;
        if !node
            .phase_times_s
            .values()
            .flat_map(|p| p.values())
            .all(phase_ok)
        {
            return Err(bad("phase times must be finite and >= 0"));
        }
        self.ids.check_planned(&node.id)?;
        for (j, s) in series.iter().enumerate() {
            s.validate(&node.id)?;
            if series[..j].iter().any(|o| o.name == s.name) {
                return Err(LogError::InvalidSeries {
                    node: node.id.clone(),
                    series: s.name.clone(),
                    reason: "two series of this node have this name".into(),
                });
            }
        }
        if let Some(bytes) = artifact_json {
            check_json_object(bytes).map_err(|reason| LogError::InvalidArtifact {
                node: node.id.clone(),
                reason,
            })?;
        }
        Ok(())
    }

    fn attach(&mut self, name: &str, media_type: &str, bytes: &[u8]) -> Result<(), LogError> {
        let hash = blake3::hash(bytes);
        match self.attached.get(name) {
            Some(h) if *h == hash => return Ok(()),
            Some(_) => return Err(LogError::AttachmentConflict { name: name.into() }),
            None => {}
        }
        let t = self.clock.next();
        let attachment = Attachment {
            log_time: t,
            create_time: t,
            name: name.to_string(),
            media_type: media_type.to_string(),
            data: std::borrow::Cow::Borrowed(bytes),
        };
        self.mcap
            .attach(&attachment)
            .map_err(|e| LogError::mcap(&self.path, e))?;
        self.attached.insert(name.to_string(), hash);
        Ok(())
    }

    /// Registers a schema and a channel, both with id `id`.
    fn register(
        &mut self,
        id: u16,
        schema_name: &str,
        schema: &[u8],
        topic: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<(), LogError> {
        let path = &self.path;
        self.mcap
            .add_schema_with_id(id, schema_name, SCHEMA_ENCODING, schema)
            .map_err(|e| LogError::mcap(path, e))?;
        self.mcap
            .add_channel_with_id(id, id, topic, MESSAGE_ENCODING, &metadata)
            .map_err(|e| LogError::mcap(path, e))?;
        Ok(())
    }

    fn message(&mut self, channel_id: u16, t: u64, data: &[u8]) -> Result<(), LogError> {
        let seq = self.sequences.entry(channel_id).or_insert(0);
        let header = MessageHeader {
            channel_id,
            sequence: *seq,
            log_time: t,
            publish_time: t,
        };
        *seq = seq.wrapping_add(1);
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|e| LogError::mcap(&self.path, e))
    }

    fn flush(&mut self) -> Result<(), LogError> {
        self.mcap.flush().map_err(|e| LogError::mcap(&self.path, e))
    }
}

/// zstd level of the chunks. Level 1 took 25 % less CPU than zstd's default
/// (3) on a 100 000-row series log (0.071 s against 0.095 s per log, with
/// files of 5.1 and 5.6 MB) and 10 % more bytes on many small nodes: a
/// rerun writes its whole log again, so speed wins.
pub const ZSTD_LEVEL: u32 = 1;

/// Options of every log we write: zstd chunks (level [`ZSTD_LEVEL`]) of the
/// MCAP default size (1 MiB uncompressed), compressed on the calling
/// thread, buffered in memory and written whole (see the module header),
/// full summary.
pub(crate) fn write_options(library: &str) -> WriteOptions {
    WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        .compression_threads(0)
        .disable_seeking(true)
        .library(library)
}

/// The monotonic nanosecond counter described in the module header.
#[derive(Debug, Default)]
struct Clock {
    last: Option<u64>,
    /// Tests: the wall clock read as this, ns, so the log's bytes do not
    /// depend on when it is written.
    fixed_ns: Option<u64>,
}

impl Clock {
    /// Next time stamp, ns.
    fn next(&mut self) -> u64 {
        self.reserve(1)
    }

    /// Reserves `n >= 1` consecutive time stamps and returns the first.
    fn reserve(&mut self, n: u64) -> u64 {
        let now = self.fixed_ns.unwrap_or_else(|| {
            SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX / 2))
                .unwrap_or(0)
        });
        let first = match self.last {
            Some(l) => now.max(l.saturating_add(1)),
            None => now,
        };
        self.last = Some(first.saturating_add(n.max(1) - 1));
        first
    }
}

/// The metadata record's string map; JSON values are stored as JSON text.
fn meta_to_map(meta: &RunMeta) -> BTreeMap<String, String> {
    let mut map = BTreeMap::from([
        ("run_id".into(), meta.run_id.clone()),
        ("pipeline_name".into(), meta.pipeline_name.clone()),
        ("pipeline_path".into(), meta.pipeline_path.clone()),
        ("pipeline_text".into(), meta.pipeline_text.clone()),
        ("tool_version".into(), meta.tool_version.clone()),
        ("matrix".into(), meta.matrix.to_string()),
        (
            "planned_nodes".into(),
            serde_json::to_string(&meta.planned_nodes).unwrap_or_default(),
        ),
        ("started_unix_ms".into(), meta.started_unix_ms.to_string()),
    ]);
    if let Some(p) = &meta.preset {
        map.insert("preset".into(), p.clone());
    }
    map
}

/// Checks `bytes` is one JSON object (Foxglove's `json` encoding needs one).
fn check_json_object(bytes: &[u8]) -> Result<(), String> {
    let first = bytes.iter().find(|b| !b.is_ascii_whitespace());
    if first != Some(&b'{') {
        return Err("does not start with '{'".into());
    }
    serde_json::from_slice::<serde::de::IgnoredAny>(bytes)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Media type of an attached input file, from its extension.
fn media_type(name: &str) -> &'static str {
    let ext = name.rsplit('.').next().unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "csv" => "text/csv",
        "toml" => "application/toml",
        "json" => "application/json",
        "txt" => "text/plain",
        "xlsx" => "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_is_strictly_increasing_and_reserves_blocks() {
        let mut c = Clock::default();
        let a = c.next();
        let b = c.reserve(1000);
        let d = c.next();
        assert!(b > a);
        assert!(
            d >= b + 1000,
            "{d} must come after the reserved block {b}+1000"
        );
    }

    #[test]
    fn artifact_must_be_a_json_object() {
        assert!(check_json_object(b" {\"a\": 1}").is_ok());
        assert!(check_json_object(b"[1]").is_err());
        assert!(check_json_object(b"{\"a\": ").is_err());
        assert!(check_json_object(b"").is_err());
    }
}

#[cfg(test)]
mod log_tests {
    use super::super::testutil::*;
    use super::super::*;

    #[test]
    fn channel_ids_do_not_depend_on_the_order_nodes_finish() {
        let dir = TempDir::new("order");
        let mut logs = Vec::new();
        for (k, order) in [[0, 1, 2, 3], [3, 2, 0, 1]].iter().enumerate() {
            let path = dir.join(&format!("{k}.mcap"));
            let mut w = RunLogWriter::create(&path, &meta(&PLAN)).unwrap();
            for &i in order {
                let series = [curve("a", 3), curve("b", 2)];
                w.node_finished(&node(PLAN[i], None), Some(b"{}"), None, &series)
                    .unwrap();
            }
            w.finish().unwrap();
            logs.push(read_run(&path).unwrap().channels);
        }
        assert_eq!(logs[0].len(), 1 + 4 * 3);
        assert_eq!(logs[0], logs[1]);
    }

    /// With chunks written whole and no seeking back, the file on disk at
    /// any moment is a prefix of the finished file, so the truncation tests
    /// of `read.rs` cover every state a `kill -9` can leave.
    #[test]
    fn the_file_on_disk_only_ever_grows_by_appending() {
        let dir = TempDir::new("append");
        let path = dir.join("run.mcap");
        let mut w = RunLogWriter::create(&path, &meta(&PLAN)).unwrap();
        let mut snapshots = vec![std::fs::read(&path).unwrap()];
        for id in PLAN {
            w.node_finished(&node(id, None), Some(b"{}"), None, &[curve("c", 20_000)])
                .unwrap();
            snapshots.push(std::fs::read(&path).unwrap());
        }
        w.finish().unwrap();
        let last = std::fs::read(&path).unwrap();
        for (k, snap) in snapshots.iter().enumerate() {
            assert!(last.starts_with(snap), "snapshot {k} was overwritten");
        }
        assert!(snapshots.windows(2).all(|p| p[1].len() > p[0].len()));
    }

    #[test]
    fn every_schema_in_a_log_is_one_foxglove_reads() {
        let dir = TempDir::new("fox");
        let path = dir.join("run.mcap");
        let mut w = RunLogWriter::create(&path, &meta(&[])).unwrap();
        // A schemars-style artifact schema with a nullable field and a $ref.
        let artifact_schema = serde_json::json!({
            "type": "object",
            "properties": {
                "e_pa": { "type": ["number", "null"] },
                "fit": { "$ref": "#/$defs/Fit" }
            },
            "$defs": { "Fit": { "type": "object", "properties": { "r2": { "type": "number" } } } }
        });
        let n = node("x", None);
        w.node_finished(&n, Some(b"{}"), Some(&artifact_schema), &[curve("c", 2)])
            .unwrap();
        w.finish().unwrap();
        let mut checked = 0;
        super::super::scan::scan(&path, |r| {
            if let mcap::records::Record::Schema { header, data } = r {
                let v: serde_json::Value = serde_json::from_slice(data).unwrap();
                super::super::foxglove::check_foxglove(&v)
                    .unwrap_or_else(|e| panic!("schema {}: {e}", header.name));
                checked += 1;
            }
            Ok(())
        })
        .unwrap();
        // Node, artifact and series schemas, each once in the data section
        // (the scan stops at its end; the summary repeats them).
        assert_eq!(checked, 3);
    }

    #[test]
    fn rejected_nodes_leave_the_log_unchanged() {
        let dir = TempDir::new("reject");
        let path = dir.join("run.mcap");
        let mut w = RunLogWriter::create(&path, &meta(&PLAN)).unwrap();
        let n = node(PLAN[0], None);
        let mut nan = curve("s", 3);
        nan.rows[1][1] = f64::NAN;
        let mut short = curve("s", 3);
        short.rows[2].pop();
        let mut bad_seconds = n.clone();
        bad_seconds.seconds = f64::INFINITY;
        let mut bad_phase = n.clone();
        bad_phase
            .phase_times_s
            .entry("dem.ucs".into())
            .or_default()
            .insert("walls".into(), f64::NAN);
        let e = |r: Result<(), LogError>| r.unwrap_err().to_string();
        assert!(e(w.node_finished(&n, None, None, &[nan])).contains("NaN"));
        assert!(e(w.node_finished(&n, None, None, &[short])).contains("row 2"));
        assert!(
            e(w.node_finished(&n, None, None, &[curve("s", 1), curve("s", 1)]))
                .contains("two series")
        );
        assert!(e(w.node_finished(&n, Some(b"[1,2]"), None, &[])).contains("JSON object"));
        assert!(e(w.node_finished(&bad_seconds, None, None, &[])).contains("seconds"));
        assert!(e(w.node_finished(&bad_phase, None, None, &[])).contains("phase times"));
        assert!(e(w.node_finished(&node("unplanned", None), None, None, &[])).contains("planned"));
        w.node_finished(&n, Some(b"{}"), None, &[]).unwrap();
        assert!(e(w.node_finished(&n, None, None, &[])).contains("already"));
        w.attach_file("data/t1.csv", CSV_T1).unwrap();
        assert!(matches!(
            w.attach_file("data/t1.csv", b"other"),
            Err(LogError::AttachmentConflict { .. })
        ));
        w.finish().unwrap();
        let log = read_run(&path).unwrap();
        assert_eq!(log.nodes, vec![n]);
        let topics: Vec<&str> = log.channels.iter().map(|c| c.topic.as_str()).collect();
        assert_eq!(topics, vec![NODES_TOPIC, "/artifact/signals[test=t1]"]);
        assert_eq!(log.attachments, vec![PIPELINE_ATTACHMENT, "data/t1.csv"]);
    }

    #[test]
    fn without_a_plan_ids_follow_call_order() {
        let dir = TempDir::new("noplan");
        let path = dir.join("run.mcap");
        let mut w = RunLogWriter::create(&path, &meta(&[])).unwrap();
        w.node_finished(&node("x", None), Some(b"{}"), None, &[curve("c", 2)])
            .unwrap();
        w.finish().unwrap();
        let ids: Vec<(u16, String)> = read_run(&path)
            .unwrap()
            .channels
            .into_iter()
            .map(|c| (c.id, c.topic))
            .collect();
        assert_eq!(
            ids,
            vec![
                (1, "/nodes".to_string()),
                (2, "/artifact/x".to_string()),
                (3, "/series/x/c".to_string())
            ]
        );
    }
}
