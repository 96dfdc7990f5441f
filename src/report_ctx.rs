//! What a stage's report may read of the run besides its own outputs: each
//! node's checked params, the items of its fan-in inputs with the nodes each
//! needs, and each node's cache key and compute seconds. The report builder
//! ([`crate::report_build`]) hands every stage kind the same view; `()` is
//! the empty view (nothing known).

use std::collections::BTreeSet;

/// One collected item of a fan-in input of a node.
#[derive(Debug, Clone, PartialEq)]
pub struct FanInItem {
    /// The input's name.
    pub input: String,
    /// The label of the collected instance.
    pub label: String,
    /// The nodes it needs: the upstream node and every node above it, as
    /// indices for [`ReportCtx::cost`].
    pub needs: BTreeSet<usize>,
}

/// What the run knows of a node it ran.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeCost {
    /// Its cache key (identical nodes share one), or `node <index>`.
    pub key: String,
    /// Seconds the stage took to compute it (this run's on a miss, the cache
    /// entry's on a hit); None when not recorded.
    pub compute_s: Option<f64>,
}

/// The run as a stage's report sees it (by node id; every answer None when
/// unknown).
pub trait ReportCtx {
    /// The checked params of node `id` (canonical JSON, defaults filled).
    fn params(&self, _id: &str) -> Option<&serde_json::Value> {
        None
    }
    /// The items of every fan-in input of node `id`, in input and matrix order.
    fn fan_in(&self, _id: &str) -> Option<Vec<FanInItem>> {
        None
    }
    /// The cache key and compute seconds of node `index`; None for a node
    /// that did not run.
    fn cost(&self, _index: usize) -> Option<NodeCost> {
        None
    }
}

impl ReportCtx for () {}
