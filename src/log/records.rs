//! The data a run log holds: run description, node records, series, and
//! what a reader returns.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Wall-clock seconds per solver phase of each stage a node ran: stage
/// (`dem.ucs`) -> phase (`pairs`) -> seconds, summed over every run of that
/// stage in the node (a calibration's trials).
pub type PhaseSeconds = BTreeMap<String, BTreeMap<String, f64>>;

/// Description of a run, stored in the [`super::RUN_METADATA`] metadata record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMeta {
    /// Run id (also the name of the run's folder).
    pub run_id: String,
    /// The pipeline's `name`.
    pub pipeline_name: String,
    /// Path of the pipeline file as the user gave it.
    pub pipeline_path: String,
    /// Full text of the pipeline file.
    pub pipeline_text: String,
    /// The pipeline file's preset the run applied (`--preset`), if any.
    #[serde(default)]
    pub preset: Option<String>,
    /// Version of the frostrock binary that ran it.
    pub tool_version: String,
    /// Resolved matrix (axis name -> list of values).
    pub matrix: serde_json::Value,
    /// Expanded node ids in plan (topological) order. They fix the channel
    /// ids (see the channel-id layout in `log/ids.rs`); an empty list means "not known", and ids
    /// are then given in the order nodes finish.
    pub planned_nodes: Vec<String>,
    /// Wall-clock start of the run, in ms since the Unix epoch.
    pub started_unix_ms: u64,
}

/// Whether a node's output came from the cache.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CacheStatus {
    /// Output read from the cache.
    Hit,
    /// Output computed in this run.
    Miss,
}

/// One input of a node: which upstream node fed it, with that output's hash.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputRecord {
    /// Input name as declared by the stage.
    pub name: String,
    /// Expanded id of the upstream node.
    pub node: String,
    /// Hex hash of the upstream node's output artifact.
    pub hash: String,
}

/// One file a node read, with the hash of its bytes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileRecord {
    /// Path as written in the pipeline (relative to the pipeline file); also
    /// the name of the file's attachment.
    pub path: String,
    /// Hex hash of the file's bytes.
    pub hash: String,
}

/// What the log says about one finished (or failed) node; the JSON of the
/// `/nodes` messages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeRecord {
    /// Expanded node id, e.g. `curves[test=synthA]`.
    pub id: String,
    /// Stage kind, e.g. `shpb.process`.
    pub stage: String,
    /// Stage version string.
    pub stage_version: String,
    /// Matrix values this expanded node took (axis -> value).
    #[serde(default)]
    pub axes: serde_json::Map<String, serde_json::Value>,
    /// Canonical params.
    #[serde(default)]
    pub params: serde_json::Value,
    /// Inputs, in the stage's declared order.
    #[serde(default)]
    pub inputs: Vec<InputRecord>,
    /// Hex hash of the output artifact; `None` (field left out of the JSON)
    /// when the node failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_hash: Option<String>,
    /// Cache hit or miss.
    pub cache: CacheStatus,
    /// Wall time spent on the node, in s (finite, >= 0).
    pub seconds: f64,
    /// Seconds the stage took to compute the output: this run's on a miss,
    /// the original compute time kept in the cache entry on a hit (left out
    /// of the JSON when unknown: a failure, or an entry from before timing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compute_s: Option<f64>,
    /// Error message when the node failed (field left out of the JSON
    /// otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Files the node read.
    #[serde(default)]
    pub files: Vec<FileRecord>,
    /// Where the node's compute time went, per solver stage and phase, in s
    /// (finite, >= 0; DEM stages report them). Wall-clock, so not
    /// deterministic: it is kept here only, never in an artifact or a cache
    /// key. Empty (left out of the JSON) on a cache hit, for stages that
    /// report none, and in logs from before phase timing.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub phase_times_s: PhaseSeconds,
}

/// A table of numbers a stage records, e.g. a stress-strain curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Topic suffix, e.g. `stress_strain` (non-empty, no `/`).
    pub name: String,
    /// Column names, unit-suffixed (`strain`, `stress_pa`); the first is x.
    pub columns: Vec<String>,
    /// Rows, each with one finite value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// Checks the series can be logged: a valid name, unique non-empty
    /// columns, and rows of the right length holding finite numbers (JSON
    /// cannot hold NaN or infinities).
    pub fn validate(&self, node: &str) -> Result<(), super::LogError> {
        let bad = |reason: String| super::LogError::InvalidSeries {
            node: node.to_string(),
            series: self.name.clone(),
            reason,
        };
        if self.name.trim().is_empty() || self.name.contains('/') {
            return Err(bad("name must be non-empty and contain no '/'".into()));
        }
        if self.columns.is_empty() {
            return Err(bad("no columns".into()));
        }
        for (i, c) in self.columns.iter().enumerate() {
            if c.is_empty() {
                return Err(bad(format!("column {i} has an empty name")));
            }
            if self.columns[..i].contains(c) {
                return Err(bad(format!("column {c:?} appears twice")));
            }
        }
        for (r, row) in self.rows.iter().enumerate() {
            if row.len() != self.columns.len() {
                return Err(bad(format!(
                    "row {r} has {} values, expected {} (one per column)",
                    row.len(),
                    self.columns.len()
                )));
            }
            if let Some(c) = row.iter().position(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "row {r}, column {:?} is {} (only finite values can be logged)",
                    self.columns[c], row[c]
                )));
            }
        }
        Ok(())
    }
}

/// One channel of a log, with how many messages a reader found on it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChannelInfo {
    /// MCAP channel id (see the layout in `log/ids.rs`).
    pub id: u16,
    /// Topic name.
    pub topic: String,
    /// Name of the channel's schema (empty if none).
    pub schema: String,
    /// Messages read on this channel.
    pub messages: u64,
}

/// Everything [`super::read_run`] found in a log.
#[derive(Debug, Clone, PartialEq)]
pub struct RunLog {
    /// The run description, if its metadata record was read.
    pub meta: Option<RunMeta>,
    /// Node records in the order they were logged.
    pub nodes: Vec<NodeRecord>,
    /// Channels in channel-id order (deterministic, see `log/ids.rs`).
    pub channels: Vec<ChannelInfo>,
    /// Attachment names in file order.
    pub attachments: Vec<String>,
    /// True when the file has its summary, footer and end magic; false when
    /// it was cut short (a killed run) and only its complete part was read.
    pub complete: bool,
    /// Records that failed verification (CRC, framing, the summary's
    /// counts), each skipped whole; empty for an intact log. A log cut
    /// short is not damage: its end is in `complete`.
    pub damage: Vec<Damage>,
}

/// One damaged part of a log: what it was, where, why it was rejected, and
/// the messages lost with it (as far as the log's indexes tell).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Damage {
    /// Byte offset of the record (or of the unreadable bytes) in the file.
    pub offset: u64,
    /// What it is: `chunk`, `attachment "data/t1.csv"`, `metadata`,
    /// `summary`, `unreadable bytes`.
    pub record: String,
    /// Why it was rejected, e.g. a CRC mismatch with both values.
    pub reason: String,
    /// Messages it held, per topic (from the message indexes that follow a
    /// chunk, or the summary); empty when no index tells.
    pub lost: Vec<LostMessages>,
}

/// Messages of one topic lost with a damaged record.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct LostMessages {
    /// Topic (or `channel <id>` when its channel record was lost too).
    pub topic: String,
    /// Number of messages.
    pub messages: u64,
}

impl std::fmt::Display for Damage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} at byte {}: {}",
            self.record, self.offset, self.reason
        )?;
        if !self.lost.is_empty() {
            let parts: Vec<String> = self
                .lost
                .iter()
                .map(|l| format!("{} on {}", l.messages, l.topic))
                .collect();
            write!(f, "; lost messages: {}", parts.join(", "))?;
        }
        Ok(())
    }
}

impl RunLog {
    /// The record of node `id`, if it was logged.
    pub fn node(&self, id: &str) -> Option<&NodeRecord> {
        self.nodes.iter().find(|n| n.id == id)
    }

    /// The channel of `topic`, if the log has one.
    pub fn channel(&self, topic: &str) -> Option<&ChannelInfo> {
        self.channels.iter().find(|c| c.topic == topic)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_times_are_optional_in_the_json() {
        let mut rec = super::super::testutil::node("n", None);
        let v = serde_json::to_value(&rec).unwrap();
        assert_eq!(v["phase_times_s"]["dem.ucs"]["pairs"], 0.75);
        // A record from before phase timing reads, with none.
        let mut old = v.clone();
        old.as_object_mut().unwrap().remove("phase_times_s");
        let back: NodeRecord = serde_json::from_value(old).unwrap();
        assert!(back.phase_times_s.is_empty());
        // None is written as no field at all.
        rec.phase_times_s.clear();
        let v = serde_json::to_value(&rec).unwrap();
        assert!(v.get("phase_times_s").is_none(), "{v}");
    }
}
