//! `frostrock recover`: a complete, indexed copy of a log cut short.
//!
//! A killed run leaves a log without summary or footer; independent readers
//! in their default (indexed) mode see nothing in it. Recovery reads what is
//! readable (see [`super::scan`]) and writes it again through the MCAP
//! writer, which adds the summary: schemas, channels, statistics, chunk,
//! attachment and metadata indexes, footer and end magic. Records keep their
//! ids, times, sequence numbers and order; metadata and attachments are
//! copied too. Messages of a node whose `/nodes` record was cut off (a node
//! whose series spanned several chunks) are copied as they are.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Record};
use mcap::{Attachment, Writer};

use super::ids::NODES_CHANNEL;
use super::scan::{header, scan};
use super::write::write_options;
use super::{Damage, LogError, MESSAGE_ENCODING, NODES_TOPIC};

/// What [`recover`] read and wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecoverReport {
    /// The input already had its summary and footer.
    pub input_complete: bool,
    /// The input ended in a record that could not be read (it was cut).
    pub input_truncated: bool,
    /// Channels copied.
    pub channels: usize,
    /// Messages copied.
    pub messages: u64,
    /// Node records (messages on `/nodes`) among them.
    pub nodes: u64,
    /// Metadata records copied.
    pub metadata: usize,
    /// Attachments copied.
    pub attachments: usize,
    /// Messages not copied: their channel record was lost with a damaged
    /// chunk (except `/nodes`, whose id is fixed and which is re-declared).
    pub messages_dropped: u64,
    /// Channels copied without their schema, which was lost with a damaged
    /// chunk (their messages are kept; Foxglove shows them untyped).
    pub channels_without_schema: usize,
    /// What was damaged in the input and left out of the copy.
    pub damage: Vec<Damage>,
}

/// Reads what is readable in `input` and writes a complete, indexed copy to
/// `output` (through a temporary file renamed into place, so `output` is
/// never left half-written).
pub fn recover(input: &Path, output: &Path) -> Result<RecoverReport, LogError> {
    if same_file(input, output) {
        return Err(LogError::SameFile {
            path: output.to_path_buf(),
        });
    }
    let tmp = temp_path(output);
    let result = copy(input, &tmp);
    match result {
        Ok(report) => {
            std::fs::rename(&tmp, output).map_err(|e| LogError::io(output, e))?;
            Ok(report)
        }
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

fn copy(input: &Path, tmp: &Path) -> Result<RecoverReport, LogError> {
    let library = match header(input)? {
        Some(h) => format!("{} (recovered by frostrock)", h.library),
        None => "frostrock recover".to_string(),
    };
    let file = File::create(tmp).map_err(|e| LogError::io(tmp, e))?;
    let mut w: Writer<BufWriter<File>> = write_options(&library)
        .create(BufWriter::new(file))
        .map_err(|e| LogError::mcap(tmp, e))?;
    let mut report = RecoverReport {
        input_complete: false,
        input_truncated: false,
        channels: 0,
        messages: 0,
        nodes: 0,
        metadata: 0,
        attachments: 0,
        messages_dropped: 0,
        channels_without_schema: 0,
        damage: vec![],
    };
    let mut schemas = BTreeSet::new();
    let mut channels = BTreeSet::new();
    let mut nodes_channel = None;
    let m = |e| LogError::mcap(tmp, e);
    let end = scan(input, |record| {
        match record {
            Record::Schema { header, data } => {
                w.add_schema_with_id(header.id, &header.name, &header.encoding, data)
                    .map_err(m)?;
                schemas.insert(header.id);
            }
            Record::Channel(c) => {
                let schema_id = if c.schema_id == 0 || schemas.contains(&c.schema_id) {
                    c.schema_id
                } else {
                    report.channels_without_schema += 1;
                    0
                };
                // A repeated identical channel record is accepted by the writer.
                w.add_channel_with_id(c.id, schema_id, &c.topic, &c.message_encoding, &c.metadata)
                    .map_err(m)?;
                if channels.insert(c.id) {
                    report.channels += 1;
                    if c.topic == NODES_TOPIC {
                        nodes_channel = Some(c.id);
                    }
                }
            }
            Record::Message { header, data } => {
                if !channels.contains(&header.channel_id) {
                    if header.channel_id != NODES_CHANNEL {
                        report.messages_dropped += 1;
                        return Ok(());
                    }
                    // `/nodes` lost its channel record with a damaged chunk;
                    // its id is fixed (ids.rs), so it is declared again.
                    w.add_channel_with_id(
                        NODES_CHANNEL,
                        0,
                        NODES_TOPIC,
                        MESSAGE_ENCODING,
                        &Default::default(),
                    )
                    .map_err(m)?;
                    channels.insert(NODES_CHANNEL);
                    nodes_channel = Some(NODES_CHANNEL);
                    report.channels += 1;
                    report.channels_without_schema += 1;
                }
                let h = MessageHeader { ..*header };
                w.write_to_known_channel(&h, data).map_err(m)?;
                report.messages += 1;
                if Some(header.channel_id) == nodes_channel {
                    report.nodes += 1;
                }
            }
            Record::Metadata(meta) => {
                w.write_metadata(meta).map_err(m)?;
                report.metadata += 1;
            }
            Record::Attachment { header, data, .. } => {
                w.attach(&Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name.clone(),
                    media_type: header.media_type.clone(),
                    data: std::borrow::Cow::Borrowed(data),
                })
                .map_err(m)?;
                report.attachments += 1;
            }
            _ => {}
        }
        Ok(())
    })?;
    report.input_complete = end.complete && !end.truncated;
    report.input_truncated = end.truncated;
    report.damage = end.damage;
    w.finish().map_err(m)?;
    let file = w
        .into_inner()
        .into_inner()
        .map_err(|e| LogError::io(tmp, e.into_error()))?;
    file.sync_all().map_err(|e| LogError::io(tmp, e))?;
    Ok(report)
}

/// `output` with `.partial` appended to its file name.
fn temp_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    output.with_file_name(name)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::*;
    use super::*;
    use serde_json::Value;

    /// (topic, messages) of the channels a Python summary lists.
    fn py_channels(summary: &Value) -> Vec<(String, u64)> {
        summary["channels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                (
                    c["topic"].as_str().unwrap().to_string(),
                    c["messages"].as_u64().unwrap(),
                )
            })
            .collect()
    }

    fn names(summary: &Value, key: &str) -> Vec<String> {
        summary[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap().to_string())
            .collect()
    }

    fn rust_channels(log: &RunLog) -> Vec<(String, u64)> {
        log.channels
            .iter()
            .map(|c| (c.topic.clone(), c.messages))
            .collect()
    }

    #[test]
    fn python_reader_opens_a_finished_log_with_the_same_content() {
        let dir = TempDir::new("py-full");
        let fx = write_fixture(&dir, 2_000);
        let log = read_run(&fx.path).unwrap();
        let Some(py) = python_summary(&fx.path, &["--topic", NODES_TOPIC]) else {
            return;
        };
        let py = py.unwrap();
        assert_eq!(py_channels(&py), rust_channels(&log));
        assert_eq!(names(&py, "metadata"), vec![RUN_METADATA]);
        assert_eq!(names(&py, "attachments"), log.attachments);
        let total: u64 = log.channels.iter().map(|c| c.messages).sum();
        assert_eq!(py["statistics"]["message_count"].as_u64(), Some(total));
        let meta = &py["metadata"][0]["metadata"];
        assert_eq!(meta["pipeline_text"], PIPELINE);
        assert_eq!(meta["matrix"], r#"{"test":["t1","t2"]}"#);
        for c in py["channels"].as_array().unwrap() {
            assert_eq!(c["message_encoding"], MESSAGE_ENCODING);
            assert_eq!(c["schema_encoding"], SCHEMA_ENCODING);
        }
        let nodes: Vec<NodeRecord> = py["messages"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| serde_json::from_value(m["data"].clone()).unwrap())
            .collect();
        assert_eq!(nodes, fx.nodes);
    }

    #[test]
    fn recover_makes_a_cut_log_readable_by_indexed_readers() {
        let dir = TempDir::new("recover");
        let fx = write_fixture(&dir, 2_000);
        let cut = dir.join("cut.mcap");
        let fixed = dir.join("fixed.mcap");
        // Cut 20 bytes into the third node's chunk: two nodes survive.
        truncate_copy(&fx.path, &cut, fx.after_node[1] + 20);
        let before = read_run(&cut).unwrap();
        assert!(!before.complete);
        assert_eq!(before.nodes, fx.nodes[..2]);
        let report = recover(&cut, &fixed).unwrap();
        assert!(!report.input_complete && report.input_truncated);
        assert_eq!(report.nodes, 2);
        assert_eq!(report.attachments, 2);
        assert_eq!(report.metadata, 1);
        let after = read_run(&fixed).unwrap();
        assert!(after.complete);
        assert_eq!(after.meta, before.meta);
        assert_eq!(after.nodes, before.nodes);
        assert_eq!(after.channels, before.channels);
        assert_eq!(after.attachments, before.attachments);
        assert_eq!(
            series_csv(&fixed, "/series/curves[test=t1]/stress_strain").unwrap(),
            series_csv(&fx.path, "/series/curves[test=t1]/stress_strain").unwrap()
        );
        assert!(!dir.join("fixed.mcap.partial").exists());
        assert!(matches!(
            recover(&cut, &cut),
            Err(LogError::SameFile { .. })
        ));
        let Some(py_cut) = python_summary(&cut, &[]) else {
            return;
        };
        assert!(py_cut.is_err(), "an indexed read of a cut log should fail");
        // The Python linear reader agrees with ours on what a cut log holds.
        let py_lin = python_summary(&cut, &["--linear"]).unwrap().unwrap();
        assert_eq!(py_lin["truncated"], true);
        assert_eq!(py_channels(&py_lin), rust_channels(&before));
        assert_eq!(names(&py_lin, "attachments"), before.attachments);
        let py = python_summary(&fixed, &["--topic", "/series/signals[test=t1]/gauges"])
            .unwrap()
            .unwrap();
        assert_eq!(py_channels(&py), rust_channels(&after));
        assert_eq!(py["library"], "frostrock 0.1.0 (recovered by frostrock)");
        assert_eq!(names(&py, "metadata"), vec![RUN_METADATA]);
        assert_eq!(names(&py, "attachments"), after.attachments);
        let want = curve("gauges", 40);
        let rows = py["messages"].as_array().unwrap();
        assert_eq!(rows.len(), want.rows.len());
        for (m, row) in rows.iter().zip(&want.rows) {
            for (c, v) in want.columns.iter().zip(row) {
                assert_eq!(m["data"][c].as_f64().unwrap().to_bits(), v.to_bits());
            }
        }
    }

    #[test]
    fn recovering_a_finished_log_keeps_everything() {
        let dir = TempDir::new("recover-full");
        let fx = write_fixture(&dir, 5_000);
        let out = dir.join("copy.mcap");
        let report = recover(&fx.path, &out).unwrap();
        assert!(report.input_complete && !report.input_truncated);
        let (a, b) = (read_run(&fx.path).unwrap(), read_run(&out).unwrap());
        assert_eq!(a, b);
        assert_eq!(
            report.messages,
            a.channels.iter().map(|c| c.messages).sum::<u64>()
        );
    }
}

/// A real `kill -9`: the test binary runs itself as a child that logs nodes
/// without end, and is killed (SIGKILL on Unix) once a few are readable.
#[cfg(test)]
mod kill_tests {
    use super::super::testutil::*;
    use super::super::*;

    const CHILD_ENV: &str = "FROSTROCK_LOG_KILL_CHILD";
    const ROWS: usize = 2_000;

    /// In the child: log nodes `n0, n1, ...` until killed (or, should the
    /// parent be gone, for at most 30 s), then exit without finishing.
    fn child(path: &std::path::Path) -> ! {
        let mut w = RunLogWriter::create(path, &meta(&[])).unwrap();
        let start = std::time::Instant::now();
        for i in 0.. {
            let n = node(&format!("n{i}"), None);
            w.node_finished(&n, Some(b"{}"), None, &[curve("c", ROWS)])
                .unwrap();
            if start.elapsed().as_secs() > 30 {
                break;
            }
        }
        std::process::abort()
    }

    /// Kills the child however the parent test ends.
    struct KillOnDrop(std::process::Child);

    impl Drop for KillOnDrop {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }

    #[test]
    fn a_killed_writer_leaves_every_flushed_node_readable() {
        if let Some(path) = std::env::var_os(CHILD_ENV) {
            child(std::path::Path::new(&path));
        }
        let dir = TempDir::new("kill");
        let path = dir.join("run.mcap");
        // Test names are module paths without the crate name.
        let module = module_path!().split_once("::").unwrap().1;
        let name = format!("{module}::a_killed_writer_leaves_every_flushed_node_readable");
        let proc = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", &name, "--test-threads", "1"])
            .env(CHILD_ENV, &path)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let mut proc = KillOnDrop(proc);
        let start = std::time::Instant::now();
        let seen = loop {
            let n = read_run(&path).map(|l| l.nodes.len()).unwrap_or(0);
            if n >= 3 {
                break n;
            }
            assert!(
                start.elapsed().as_secs() < 60,
                "child logged {n} nodes in 60 s"
            );
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        proc.0.kill().unwrap();
        proc.0.wait().unwrap();
        let log = read_run(&path).unwrap();
        eprintln!(
            "child killed: {seen} nodes seen before, {} read after",
            log.nodes.len()
        );
        assert!(!log.complete);
        assert!(log.nodes.len() >= seen);
        for (i, n) in log.nodes.iter().enumerate() {
            assert_eq!(n, &node(&format!("n{i}"), None));
            let topic = series_topic(&n.id, "c");
            assert_eq!(log.channel(&topic).map(|c| c.messages), Some(ROWS as u64));
        }
        let fixed = dir.join("fixed.mcap");
        let report = super::recover(&path, &fixed).unwrap();
        assert_eq!(report.nodes, log.nodes.len() as u64);
        let after = read_run(&fixed).unwrap();
        assert!(after.complete);
        assert_eq!(after.nodes, log.nodes);
    }
}
