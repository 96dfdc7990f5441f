//! Deterministic channel ids.
//!
//! Nodes finish in whatever order the thread pool lets them, so ids handed
//! out in call order would differ between two runs of one pipeline. With
//! the plan known (`n` planned node ids, node `i` at index `i`):
//!
//! - `/nodes` is channel 1;
//! - `/artifact/<node i>` is channel `2 + i`;
//! - series `j` (0-based, in the order the stage returns them) of node `i`
//!   is channel `2 + n + i·s + j`, with `s = min(64, ⌊(65535 − 2 − 2n) / n⌋)`
//!   series slots per node;
//! - `/scene/<node i>` is channel `2 + n + n·s + i`.
//!
//! Every channel's schema has the channel's id (schema id 1 is the node
//! record schema), so schema ids are deterministic too. Without a plan
//! (`planned_nodes` empty) ids are given sequentially from 2 in call order.

use std::collections::BTreeMap;

use super::LogError;

/// Channel (and schema) id of `/nodes`.
pub const NODES_CHANNEL: u16 = 1;
/// Most series slots a node gets.
const MAX_SERIES_PER_NODE: usize = 64;

/// Hands out channel ids by the layout above.
#[derive(Debug)]
pub struct ChannelIds {
    /// Planned node id -> index in plan order.
    planned: BTreeMap<String, usize>,
    /// Series slots per planned node.
    slots: usize,
    /// Next id in sequential mode.
    next_free: usize,
    /// Scene ids given in sequential mode (one channel per node).
    scenes: BTreeMap<String, u16>,
}

impl ChannelIds {
    /// Lays out ids for `planned` node ids (may be empty: sequential mode).
    pub fn new(planned: &[String]) -> Result<Self, LogError> {
        let n = planned.len();
        let mut map = BTreeMap::new();
        for (i, id) in planned.iter().enumerate() {
            if map.insert(id.clone(), i).is_some() {
                return Err(LogError::InvalidNode {
                    node: id.clone(),
                    reason: "appears twice in planned_nodes".into(),
                });
            }
        }
        let slots = (usize::from(u16::MAX) - 2)
            .saturating_sub(2 * n)
            .checked_div(n)
            .unwrap_or(0)
            .min(MAX_SERIES_PER_NODE);
        if n > 0 && slots == 0 {
            return Err(LogError::TooManyChannels {
                reason: format!("{n} planned nodes leave no channel ids for their series"),
            });
        }
        Ok(ChannelIds {
            planned: map,
            slots,
            next_free: 2,
            scenes: BTreeMap::new(),
        })
    }

    /// Whether ids follow a plan.
    pub fn planned(&self) -> bool {
        !self.planned.is_empty()
    }

    /// Index of a node in the plan; an error if a plan exists without it.
    pub fn check_planned(&self, node: &str) -> Result<(), LogError> {
        if self.planned() && !self.planned.contains_key(node) {
            return Err(LogError::InvalidNode {
                node: node.into(),
                reason: "not in the run's planned_nodes".into(),
            });
        }
        Ok(())
    }

    /// Id of the artifact channel of `node`.
    pub fn artifact(&mut self, node: &str) -> Result<u16, LogError> {
        match self.planned.get(node) {
            Some(&i) => Ok(to_id(2 + i)),
            None => self.sequential(),
        }
    }

    /// Id of series number `j` of `node`.
    pub fn series(&mut self, node: &str, j: usize) -> Result<u16, LogError> {
        match self.planned.get(node) {
            Some(&i) if j < self.slots => Ok(to_id(2 + self.planned.len() + i * self.slots + j)),
            Some(_) => Err(LogError::TooManyChannels {
                reason: format!("node {node:?} records more than {} series", self.slots),
            }),
            None => self.sequential(),
        }
    }

    /// Id of the scene channel of `node`.
    pub fn scene(&mut self, node: &str) -> Result<u16, LogError> {
        let n = self.planned.len();
        match self.planned.get(node) {
            Some(&i) => Ok(to_id(2 + n + n * self.slots + i)),
            None => match self.scenes.get(node) {
                Some(&id) => Ok(id),
                None => {
                    let id = self.sequential()?;
                    self.scenes.insert(node.to_string(), id);
                    Ok(id)
                }
            },
        }
    }

    fn sequential(&mut self) -> Result<u16, LogError> {
        let id = u16::try_from(self.next_free).map_err(|_| LogError::TooManyChannels {
            reason: "more than 65534 channels".into(),
        })?;
        self.next_free += 1;
        Ok(id)
    }
}

/// Converts an id the layout keeps below 65536.
fn to_id(v: usize) -> u16 {
    u16::try_from(v).unwrap_or(u16::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planned_ids_do_not_depend_on_call_order_and_never_collide() {
        let plan: Vec<String> = (0..300).map(|i| format!("n{i}")).collect();
        let mut fwd = ChannelIds::new(&plan).unwrap();
        let mut rev = ChannelIds::new(&plan).unwrap();
        let ids = |c: &mut ChannelIds, i: usize| -> Vec<u16> {
            let node = format!("n{i}");
            let mut v = vec![c.artifact(&node).unwrap()];
            v.extend((0..c.slots).map(|j| c.series(&node, j).unwrap()));
            v
        };
        let f: Vec<Vec<u16>> = (0..300).map(|i| ids(&mut fwd, i)).collect();
        let mut r: Vec<Vec<u16>> = (0..300).rev().map(|i| ids(&mut rev, i)).collect();
        r.reverse();
        assert_eq!(f, r);
        let mut seen = std::collections::BTreeSet::from([NODES_CHANNEL]);
        for id in f.iter().flatten() {
            assert!(seen.insert(*id), "id {id} given twice");
        }
        assert_eq!(seen.len(), 1 + 300 * (1 + fwd.slots));
        for i in 0..300 {
            let id = fwd.scene(&format!("n{i}")).unwrap();
            assert!(seen.insert(id), "scene id {id} collides");
        }
        // The largest plan that still gets one series slot keeps every id below 65536.
        let big: Vec<String> = (0..21_844).map(|i| format!("b{i}")).collect();
        let mut b = ChannelIds::new(&big).unwrap();
        assert_eq!(b.slots, 1);
        assert!(b.scene("b21843").unwrap() > b.series("b21843", 0).unwrap());
        assert!(fwd.series("n0", fwd.slots).is_err());
    }

    #[test]
    fn unplanned_nodes_are_rejected_when_a_plan_exists() {
        let ids = ChannelIds::new(&["a".to_string()]).unwrap();
        assert!(ids.check_planned("a").is_ok());
        assert!(ids.check_planned("b").is_err());
        assert!(ChannelIds::new(&["a".into(), "a".into()]).is_err());
    }
}
