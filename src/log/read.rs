//! Reading a run log back: the run, its nodes, one artifact, one
//! attachment, one series as CSV.
//!
//! Every reader here uses the verified linear [`super::scan`], so it works
//! the same on a finished log, on one cut short by a killed run, and on one
//! with damaged records (each costs only itself).

use std::collections::BTreeMap;
use std::path::Path;

use mcap::records::Record;

use super::ids::NODES_CHANNEL;
use super::scan::{scan, scan_source};
use super::{
    artifact_topic, csv, ChannelInfo, LogError, NodeRecord, RunLog, RunMeta, NODES_TOPIC,
    RUN_METADATA,
};

/// Reads everything readable in the log at `path`: run description, node
/// records, channels with message counts, attachment names, whether the
/// file is complete, and what is damaged. Every chunk and attachment is
/// verified (see [`super::scan`]); a damaged one is skipped and listed in
/// [`RunLog::damage`], the rest read. A truncated file gives what precedes
/// the cut, with `complete == false`; a file that is not MCAP is an error.
pub fn read_run(path: &Path) -> Result<RunLog, LogError> {
    let file = std::fs::File::open(path).map_err(|e| LogError::io(path, e))?;
    let len = file.metadata().map_err(|e| LogError::io(path, e))?.len();
    read_run_from(path, file, len)
}

/// [`read_run`] over any seekable source of `len` bytes (`path` names it in
/// errors).
pub(crate) fn read_run_from(
    path: &Path,
    src: impl std::io::Read + std::io::Seek,
    len: u64,
) -> Result<RunLog, LogError> {
    let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
    let mut channels: BTreeMap<u16, (String, u16)> = BTreeMap::new();
    let mut counts: BTreeMap<u16, u64> = BTreeMap::new();
    let mut meta = None;
    let mut nodes = Vec::new();
    let mut attachments = Vec::new();
    let mut meta_damage = None;
    let mut node_damage = Vec::new();
    let mut visit = |record: &Record<'_>| {
        match record {
            Record::Schema { header, .. } => {
                schemas.insert(header.id, header.name.clone());
            }
            Record::Channel(c) => {
                channels.insert(c.id, (c.topic.clone(), c.schema_id));
            }
            Record::Message { header, data } => {
                *counts.entry(header.channel_id).or_insert(0) += 1;
                // A frostrock log's `/nodes` is channel 1 (ids.rs), so its
                // records read even when the chunk holding the channel
                // record was damaged.
                let is_nodes = match channels.get(&header.channel_id) {
                    Some((topic, _)) => topic == NODES_TOPIC,
                    None => header.channel_id == NODES_CHANNEL,
                };
                if is_nodes {
                    // A verified record always decodes; one from a cut
                    // tail that no CRC covers may not: it is lost, as
                    // damage, and the rest of the log is still read.
                    match serde_json::from_slice::<NodeRecord>(data) {
                        Ok(node) => nodes.push(node),
                        Err(e) => node_damage.push(super::Damage {
                            offset: 0,
                            record: format!(
                                "{NODES_TOPIC} message {} (in the unchecked tail of a cut log)",
                                header.sequence
                            ),
                            reason: format!("does not decode: {e}"),
                            lost: vec![super::LostMessages {
                                topic: NODES_TOPIC.into(),
                                messages: 1,
                            }],
                        }),
                    }
                }
            }
            Record::Metadata(m) if m.name == RUN_METADATA && meta.is_none() => {
                // The metadata record has no CRC of its own: one that does
                // not decode is damage (the data section's CRC says so too).
                match meta_from_map(path, &m.metadata) {
                    Ok(m) => meta = Some(m),
                    Err(e) => meta_damage = Some(e.to_string()),
                }
            }
            Record::Attachment { header, .. } => attachments.push(header.name.clone()),
            _ => {}
        }
        Ok(())
    };
    let end = scan_source(path, src, len, |r| visit(r).map(|()| true))?;
    // Channels whose record was lost but whose messages were read are
    // named from the summary, if the file has one.
    for id in counts.keys() {
        if !channels.contains_key(id) {
            let topic = end.topics.get(id).cloned().unwrap_or_else(|| {
                if *id == NODES_CHANNEL {
                    NODES_TOPIC.to_string()
                } else {
                    format!("channel {id} (its channel record was lost)")
                }
            });
            channels.insert(*id, (topic, 0));
        }
    }
    let channels = channels
        .iter()
        .map(|(id, (topic, schema_id))| ChannelInfo {
            id: *id,
            topic: topic.clone(),
            schema: schemas.get(schema_id).cloned().unwrap_or_default(),
            messages: counts.get(id).copied().unwrap_or(0),
        })
        .collect();
    let mut damage = end.damage;
    damage.extend(node_damage);
    if let Some(reason) = meta_damage {
        damage.insert(
            0,
            super::Damage {
                offset: 0,
                record: format!("metadata {RUN_METADATA:?}"),
                reason,
                lost: vec![],
            },
        );
    }
    Ok(RunLog {
        meta,
        nodes,
        channels,
        attachments,
        complete: end.complete && !end.truncated,
        damage,
    })
}

/// The output artifact of node `node_id` as JSON, or `None` if the log has
/// none for it (the node is unknown, failed, or was cut off).
pub fn node_artifact(path: &Path, node_id: &str) -> Result<Option<serde_json::Value>, LogError> {
    let topic = artifact_topic(node_id);
    let mut channel = None;
    let mut found: Option<serde_json::Value> = None;
    let end = scan(path, |record| {
        match record {
            Record::Channel(c) if c.topic == topic => channel = Some(c.id),
            Record::Message { header, data }
                if Some(header.channel_id) == channel && found.is_none() =>
            {
                found = Some(serde_json::from_slice(data).map_err(|e| corrupt(path, &topic, e))?);
            }
            _ => {}
        }
        Ok(())
    })?;
    if found.is_none() {
        if let Some(d) = lost_on(&end.damage, &topic) {
            return Err(corrupt(path, &topic, d));
        }
    }
    Ok(found)
}

/// The bytes of the attachment called `name` (the pipeline file is
/// [`super::PIPELINE_ATTACHMENT`], input files their path as written in the
/// pipeline), or `None` if there is none.
///
/// A damaged copy (its CRC fails) is an error that says so, not `None`.
pub fn attachment(path: &Path, name: &str) -> Result<Option<Vec<u8>>, LogError> {
    let mut found = None;
    let end = scan(path, |record| {
        if let Record::Attachment { header, data, .. } = record {
            if header.name == name && found.is_none() {
                found = Some(data.to_vec());
            }
        }
        Ok(())
    })?;
    if found.is_none() {
        let record = format!("attachment {name:?}");
        if let Some(d) = end.damage.iter().find(|d| d.record == record) {
            return Err(corrupt(path, &record, d));
        }
    }
    Ok(found)
}

/// The damage that lost messages of `topic`, if any.
fn lost_on<'a>(damage: &'a [super::Damage], topic: &str) -> Option<&'a super::Damage> {
    damage
        .iter()
        .find(|d| d.lost.iter().any(|l| l.topic == topic))
}

/// One recorded series as CSV: a header line of its columns, then one line
/// per row in time order. Numbers are written in their shortest round-trip
/// form, so parsing them back gives the logged `f64`s exactly.
pub fn series_csv(path: &Path, topic: &str) -> Result<String, LogError> {
    let mut channel: Option<(u16, Vec<String>)> = None;
    let mut rows: Vec<(u64, Vec<f64>)> = Vec::new();
    let end = scan(path, |record| {
        match record {
            Record::Channel(c) if c.topic == topic && channel.is_none() => {
                let columns = c
                    .metadata
                    .get("columns")
                    .ok_or_else(|| corrupt(path, topic, "channel has no \"columns\" metadata"))?;
                let columns: Vec<String> =
                    serde_json::from_str(columns).map_err(|e| corrupt(path, topic, e))?;
                channel = Some((c.id, columns));
            }
            Record::Message { header, data } => {
                let Some((id, columns)) = &channel else {
                    return Ok(());
                };
                if header.channel_id == *id {
                    rows.push((header.log_time, decode_row(path, topic, columns, data)?));
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    if let Some(d) = lost_on(&end.damage, topic) {
        return Err(corrupt(path, topic, format!("rows were lost: {d}")));
    }
    let Some((_, columns)) = channel else {
        return Err(LogError::NoSuchTopic {
            path: path.to_path_buf(),
            topic: topic.to_string(),
        });
    };
    // Stable: rows with equal times (none from our writer) keep file order.
    rows.sort_by_key(|(t, _)| *t);
    let rows: Vec<Vec<f64>> = rows.into_iter().map(|(_, r)| r).collect();
    Ok(csv::to_csv(&columns, &rows))
}

/// Decodes one `{column: number}` row message into the columns' order.
fn decode_row(
    path: &Path,
    topic: &str,
    columns: &[String],
    data: &[u8],
) -> Result<Vec<f64>, LogError> {
    let obj: serde_json::Map<String, serde_json::Value> =
        serde_json::from_slice(data).map_err(|e| corrupt(path, topic, e))?;
    columns
        .iter()
        .map(|c| {
            obj.get(c)
                .and_then(serde_json::Value::as_f64)
                .ok_or_else(|| corrupt(path, topic, format!("row without number {c:?}")))
        })
        .collect()
}

/// Rebuilds a [`RunMeta`] from the metadata record's string map.
fn meta_from_map(path: &Path, map: &BTreeMap<String, String>) -> Result<RunMeta, LogError> {
    let get = |k: &str| {
        map.get(k)
            .cloned()
            .ok_or_else(|| corrupt(path, RUN_METADATA, format!("missing key {k:?}")))
    };
    let json = |k: &str| -> Result<serde_json::Value, LogError> {
        serde_json::from_str(&get(k)?).map_err(|e| corrupt(path, RUN_METADATA, format!("{k}: {e}")))
    };
    let planned_nodes = match map.get("planned_nodes") {
        Some(s) => serde_json::from_str(s)
            .map_err(|e| corrupt(path, RUN_METADATA, format!("planned_nodes: {e}")))?,
        None => Vec::new(),
    };
    Ok(RunMeta {
        run_id: get("run_id")?,
        pipeline_name: get("pipeline_name")?,
        pipeline_path: get("pipeline_path")?,
        pipeline_text: get("pipeline_text")?,
        preset: map.get("preset").cloned(),
        tool_version: get("tool_version")?,
        matrix: json("matrix")?,
        planned_nodes,
        started_unix_ms: get("started_unix_ms")?
            .parse()
            .map_err(|e| corrupt(path, RUN_METADATA, format!("started_unix_ms: {e}")))?,
    })
}

fn corrupt(path: &Path, what: &str, reason: impl std::fmt::Display) -> LogError {
    LogError::Corrupt {
        path: path.to_path_buf(),
        what: what.to_string(),
        reason: reason.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::*;
    use super::*;

    const BIG: usize = 30_000;

    fn count(log: &RunLog, topic: &str) -> Option<u64> {
        log.channel(topic).map(|c| c.messages)
    }

    /// Series messages each fixture node wrote.
    fn expected_series(node: usize) -> Vec<(&'static str, u64)> {
        match node {
            0 => vec![("gauges", 40)],
            1 => vec![("stress_strain", 300), ("force_balance", 10)],
            2 => vec![],
            _ => vec![("long", BIG as u64)],
        }
    }

    #[test]
    fn finished_log_reads_back_everything() {
        let dir = TempDir::new("full");
        let fx = write_fixture(&dir, BIG);
        let log = read_run(&fx.path).unwrap();
        assert!(log.complete);
        assert_eq!(log.meta, Some(meta(&PLAN)));
        assert_eq!(log.nodes, fx.nodes);
        assert_eq!(log.attachments, vec![PIPELINE_ATTACHMENT, "data/t1.csv"]);
        let got: Vec<(u16, &str, &str, u64)> = log
            .channels
            .iter()
            .map(|c| (c.id, c.topic.as_str(), c.schema.as_str(), c.messages))
            .collect();
        // Ids by the layout of ids.rs: n = 4 planned nodes, 64 series slots each.
        let want = vec![
            (1, "/nodes", "frostrock.NodeRecord", 4),
            (
                2,
                "/artifact/signals[test=t1]",
                "frostrock.artifact.shpb.process",
                1,
            ),
            (
                3,
                "/artifact/curves[test=t1]",
                "frostrock.artifact.shpb.process",
                1,
            ),
            (5, "/artifact/big", "frostrock.artifact.shpb.process", 1),
            (
                6,
                "/series/signals[test=t1]/gauges",
                "frostrock.series.gauges",
                40,
            ),
            (
                70,
                "/series/curves[test=t1]/stress_strain",
                "frostrock.series.stress_strain",
                300,
            ),
            (
                71,
                "/series/curves[test=t1]/force_balance",
                "frostrock.series.force_balance",
                10,
            ),
            (198, "/series/big/long", "frostrock.series.long", BIG as u64),
        ];
        assert_eq!(got, want);
        assert_eq!(log.node("energy[test=t1]"), Some(&fx.nodes[2]));
        let art = node_artifact(&fx.path, "curves[test=t1]").unwrap().unwrap();
        assert_eq!(art["peak_stress_pa"], 1.5e8);
        assert_eq!(node_artifact(&fx.path, "energy[test=t1]").unwrap(), None);
        assert_eq!(
            attachment(&fx.path, "data/t1.csv").unwrap().as_deref(),
            Some(CSV_T1)
        );
        assert_eq!(
            attachment(&fx.path, PIPELINE_ATTACHMENT)
                .unwrap()
                .as_deref(),
            Some(PIPELINE.as_bytes())
        );
        assert_eq!(attachment(&fx.path, "nope").unwrap(), None);
    }

    #[test]
    fn series_csv_round_trips_every_value_bit_exact() {
        let dir = TempDir::new("csv");
        let fx = write_fixture(&dir, 10);
        let csv = series_csv(&fx.path, "/series/curves[test=t1]/stress_strain").unwrap();
        let want = curve("stress_strain", 300);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("strain,stress_pa,time_s"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), want.rows.len());
        for (got, exp) in rows.iter().zip(&want.rows) {
            let g: Vec<u64> = got.iter().map(|v| v.to_bits()).collect();
            let e: Vec<u64> = exp.iter().map(|v| v.to_bits()).collect();
            assert_eq!(g, e);
        }
        assert!(matches!(
            series_csv(&fx.path, "/series/none"),
            Err(LogError::NoSuchTopic { .. })
        ));
    }

    /// Checks a read of a log cut at `cut` bytes against what was written.
    fn check_cut(fx: &Fixture, bytes: &[u8], cut: u64, scratch: &std::path::Path) {
        let full_len = bytes.len() as u64;
        write_prefix(bytes, scratch, cut);
        let res = read_run(scratch);
        if cut < mcap::MAGIC.len() as u64 {
            assert!(matches!(res, Err(LogError::NotMcap { .. })), "cut {cut}");
            return;
        }
        let log = res.unwrap_or_else(|e| panic!("cut {cut}: {e}"));
        assert_eq!(log.complete, cut == full_len, "cut {cut}");
        // Every node flushed before the cut is there ...
        let flushed = fx.after_node.iter().filter(|&&end| end <= cut).count();
        // ... and no node whose writing started after the cut.
        let started = 1 + fx.after_node.iter().filter(|&&end| end < cut).count();
        let n = log.nodes.len();
        assert!(n >= flushed && n <= started.min(4), "cut {cut}: {n} nodes");
        assert_eq!(log.nodes[..], fx.nodes[..n], "cut {cut}");
        if cut >= fx.after_create {
            assert!(log.meta.is_some(), "cut {cut}");
            assert!(count(&log, "/nodes").is_some(), "cut {cut}");
        }
        // A node record implies its artifact and all its series rows.
        for (k, node) in log.nodes.iter().enumerate() {
            for (name, rows) in expected_series(k) {
                assert_eq!(
                    count(&log, &series_topic(&node.id, name)),
                    Some(rows),
                    "cut {cut}"
                );
            }
            let art = count(&log, &artifact_topic(&node.id));
            assert_eq!(art, node.error.is_none().then_some(1), "cut {cut}");
        }
    }

    #[test]
    fn truncated_logs_read_up_to_their_last_flushed_node() {
        let dir = TempDir::new("cut");
        let fx = write_fixture(&dir, BIG);
        let bytes = std::fs::read(&fx.path).unwrap();
        let full = bytes.len() as u64;
        let scratch = dir.join("cut.mcap");
        let mut cuts: Vec<u64> = (0..=20).map(|k| full * k / 20).collect();
        cuts.extend(0..40);
        for &end in fx.after_node.iter().chain([&fx.after_create]) {
            cuts.extend([end - 1, end, end + 1]);
        }
        // Dense sweep over the small nodes, sparse over the big one.
        cuts.extend((0..fx.after_node[2] + 64).step_by(13));
        let sparse = ((full - fx.after_node[2]) / 150).max(1) as usize;
        cuts.extend((fx.after_node[2]..full).step_by(sparse));
        cuts.extend(full - 40..full);
        cuts.retain(|&c| c <= full);
        for cut in cuts {
            check_cut(&fx, &bytes, cut, &scratch);
        }
    }

    #[test]
    fn garbage_and_damaged_files_are_errors_or_prefixes_never_panics() {
        let dir = TempDir::new("garbage");
        let p = dir.join("g.mcap");
        for bytes in [
            &b""[..],
            b"name = \"lab-shpb\"\n",
            &[0x89, b'M', b'C', b'A'],
            &[0u8; 4096],
        ] {
            std::fs::write(&p, bytes).unwrap();
            assert!(matches!(read_run(&p), Err(LogError::NotMcap { .. })));
            assert!(series_csv(&p, "/nodes").is_err());
            assert!(recover(&p, &dir.join("r.mcap")).is_err());
            assert!(!dir.join("r.mcap").exists() && !dir.join("r.mcap.partial").exists());
        }
        assert!(matches!(
            read_run(&dir.join("missing.mcap")),
            Err(LogError::Io { .. })
        ));
        // Magic followed by noise: no panic, nothing read.
        let mut noisy = mcap::MAGIC.to_vec();
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..10_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            noisy.push(x as u8);
        }
        std::fs::write(&p, &noisy).unwrap();
        if let Ok(log) = read_run(&p) {
            assert!(!log.complete && log.nodes.is_empty());
        }
    }

    /// Whether `got` is `want` with some elements left out, order kept.
    fn subsequence(got: &[NodeRecord], want: &[NodeRecord]) -> bool {
        let mut it = want.iter();
        got.iter().all(|g| it.any(|w| w == g))
    }

    fn read_bytes(bytes: &[u8]) -> Result<RunLog, LogError> {
        let cursor = std::io::Cursor::new(bytes);
        read_run_from(Path::new("mem.mcap"), cursor, bytes.len() as u64)
    }

    #[test]
    fn every_flipped_byte_of_a_finished_log_is_found_and_costs_one_record() {
        // A flip anywhere (the opcodes and lengths of chunks among them) is
        // reported, by a record's CRC, the data section's or the summary's,
        // and loses at most the one node whose chunk it hit.
        let dir = TempDir::new("flips");
        let fx = write_fixture(&dir, 10);
        let good = std::fs::read(&fx.path).unwrap();
        let clean = read_bytes(&good).unwrap();
        assert!(
            clean.complete && clean.damage.is_empty(),
            "{:?}",
            clean.damage
        );
        for pos in 8..good.len() {
            let mut bad = good.clone();
            bad[pos] ^= 0x5A;
            let log = read_bytes(&bad).unwrap_or_else(|e| panic!("flip at {pos}: {e}"));
            assert!(
                !log.damage.is_empty() || !log.complete,
                "flip at {pos} went unnoticed"
            );
            assert!(subsequence(&log.nodes, &fx.nodes), "flip at {pos}");
            assert!(
                log.nodes.len() >= 3,
                "flip at {pos}: {} nodes",
                log.nodes.len()
            );
        }
        let mut bad = good.clone();
        bad[3] ^= 1;
        assert!(matches!(read_bytes(&bad), Err(LogError::NotMcap { .. })));
    }

    #[test]
    fn a_damaged_chunk_says_what_it_held_and_the_nodes_after_it_read() {
        let dir = TempDir::new("chunk");
        let fx = write_fixture(&dir, 10);
        let good = std::fs::read(&fx.path).unwrap();
        // The middle of the second node's chunk (its compressed data).
        let pos = ((fx.after_node[0] + fx.after_node[1]) / 2) as usize;
        let mut bad = good.clone();
        bad[pos] ^= 0x01;
        // Finished, and cut short (no summary) after the third node.
        for cut in [bad.len(), fx.after_node[2] as usize + 5] {
            let log = read_bytes(&bad[..cut]).unwrap();
            let ids: Vec<&str> = log.nodes.iter().map(|n| n.id.as_str()).collect();
            let want = [PLAN[0], PLAN[2], PLAN[3]];
            assert_eq!(ids, want[..ids.len()], "cut {cut}");
            assert!(ids.len() >= 2, "cut {cut}");
            assert_eq!(log.complete, cut == bad.len());
            let d = &log.damage[0];
            assert_eq!(d.record, "chunk", "{d}");
            assert!(d.offset >= fx.after_node[0] && d.offset < pos as u64, "{d}");
            let lost: Vec<(&str, u64)> = d
                .lost
                .iter()
                .map(|l| (l.topic.as_str(), l.messages))
                .collect();
            // Without a summary, topics whose channel record was in the lost
            // chunk are known by channel id only.
            let finished = cut == bad.len();
            for (topic, id, n) in [
                ("/nodes", 1, 1),
                ("/artifact/curves[test=t1]", 3, 1),
                ("/series/curves[test=t1]/stress_strain", 70, 300),
                ("/series/curves[test=t1]/force_balance", 71, 10),
            ] {
                let name = match finished || id == 1 {
                    true => topic.to_string(),
                    false => format!("channel {id}"),
                };
                assert!(lost.contains(&(name.as_str(), n)), "{lost:?}");
            }
            // What the chunk held is explained, so the counts agree otherwise.
            assert_eq!(log.damage.len(), 1, "{:?}", log.damage);
            std::fs::write(dir.join("bad.mcap"), &bad[..cut]).unwrap();
            let err = series_csv(
                &dir.join("bad.mcap"),
                "/series/curves[test=t1]/stress_strain",
            )
            .unwrap_err()
            .to_string();
            assert!(
                !finished || err.contains("rows were lost") && err.contains("chunk at byte"),
                "{err}"
            );
            assert!(series_csv(&dir.join("bad.mcap"), "/series/signals[test=t1]/gauges").is_ok());
        }
    }

    #[test]
    fn a_damaged_chunk_length_in_a_cut_log_is_damage_not_the_end() {
        let dir = TempDir::new("chunklen");
        let fx = write_fixture(&dir, 10);
        let mut bad = std::fs::read(&fx.path).unwrap();
        bad.truncate(fx.after_node[2] as usize + 5);
        // The second node's chunk starts where the first node's ended: make
        // its length run past the end of the file (by 64 KiB, a length the
        // file could hold were it longer).
        let at = fx.after_node[0] as usize;
        assert_eq!(bad[at], 0x06);
        bad[at + 3] ^= 0x01;
        assert!(bad.len() < 1 << 16);
        let log = read_bytes(&bad).unwrap();
        let ids: Vec<&str> = log.nodes.iter().map(|n| n.id.as_str()).collect();
        assert_eq!(ids, [PLAN[0], PLAN[2]]);
        assert!(!log.complete);
        assert_eq!(log.damage.len(), 1, "{:?}", log.damage);
        assert_eq!(log.damage[0].offset, at as u64);
        assert!(log.damage[0].reason.starts_with("record length damaged"));
    }

    #[test]
    fn a_damaged_attachment_costs_only_itself() {
        let dir = TempDir::new("attach");
        let fx = write_fixture(&dir, 10);
        let mut bad = std::fs::read(&fx.path).unwrap();
        let at = bad.windows(CSV_T1.len()).position(|w| w == CSV_T1).unwrap();
        bad[at + 5] ^= 0x20;
        let p = dir.join("bad.mcap");
        std::fs::write(&p, &bad).unwrap();
        let log = read_run(&p).unwrap();
        assert!(log.complete);
        assert_eq!(log.nodes, fx.nodes);
        assert_eq!(log.attachments, vec![PIPELINE_ATTACHMENT]);
        assert_eq!(log.damage.len(), 1, "{:?}", log.damage);
        assert_eq!(log.damage[0].record, r#"attachment "data/t1.csv""#);
        assert!(log.damage[0].reason.starts_with("CRC mismatch (stored 0x"));
        let err = attachment(&p, "data/t1.csv").unwrap_err().to_string();
        assert!(err.contains("CRC mismatch"), "{err}");
        assert!(attachment(&p, PIPELINE_ATTACHMENT).unwrap().is_some());
    }

    #[test]
    fn a_cut_log_is_not_damage() {
        let dir = TempDir::new("cutnodmg");
        let fx = write_fixture(&dir, 10);
        let good = std::fs::read(&fx.path).unwrap();
        for cut in 8..good.len() {
            let log = read_bytes(&good[..cut]).unwrap();
            assert!(!log.complete, "cut {cut}");
            assert!(log.damage.is_empty(), "cut {cut}: {:?}", log.damage);
            assert_eq!(log.nodes[..], fx.nodes[..log.nodes.len()], "cut {cut}");
        }
    }
}
