//! Cached sub-computations of a node: a stage that runs an inner loop of
//! another stage's work (the trials of `dem.calibrate` are `dem.ucs` runs)
//! stores each one under exactly the key a plain node of that kind, params
//! and inputs would have, so a rerun of a finished loop costs nothing and a
//! `dem.ucs` node with the same params shares the entry.

use crate::artifact::Artifact;
use crate::cache::{node_key, Cache, KeyInput, Lookup};
use crate::stage_error::StageError;

/// What keys a sub-computation: what would key a plain node of its kind.
pub struct SubNode<'a> {
    /// The stage kind.
    pub kind: &'a str,
    /// The stage version.
    pub version: &'a str,
    /// The artifact type name of its output.
    pub type_name: &'static str,
    /// The canonical params.
    pub params: &'a serde_json::Value,
    /// The named input hashes.
    pub inputs: &'a [(&'a str, &'a str)],
}

/// Access to the run's cache for sub-computations.
pub trait Memo: Sync {
    /// The artifact of `sub` (kind, version, canonical params, named input hashes),
    /// from the cache or computed now and stored; `true` when it was a hit.
    fn node(
        &self,
        sub: &SubNode<'_>,
        compute: &mut dyn FnMut() -> Result<Artifact, StageError>,
    ) -> Result<(Artifact, bool), StageError>;
}

/// A memo over the run's cache (or none, with `--no-cache` and replay).
pub struct CacheMemo<'a> {
    /// The cache.
    pub cache: &'a Cache,
    /// Whether to read and write it.
    pub enabled: bool,
}

impl Memo for CacheMemo<'_> {
    fn node(
        &self,
        sub: &SubNode<'_>,
        compute: &mut dyn FnMut() -> Result<Artifact, StageError>,
    ) -> Result<(Artifact, bool), StageError> {
        let SubNode {
            kind,
            version,
            type_name,
            params,
            inputs,
        } = *sub;
        let inputs = inputs
            .iter()
            .map(|(name, hash)| KeyInput::One(name, hash.to_string()))
            .collect();
        // The key a plain node of this kind, params and inputs would get.
        let key = node_key(kind, version, params, None, inputs, &[]);
        let mut corrupt = false;
        if self.enabled {
            match self.cache.get(&key, type_name) {
                Lookup::Hit(a) => return Ok((a, true)),
                Lookup::Corrupt(_) => corrupt = true,
                Lookup::Miss => {}
            }
        }
        let a = compute()?;
        if self.enabled {
            // Written under the entry's lock, like a node's entry, so a
            // sweep of temp files never takes this writer's. A failed write
            // only costs a recomputation next time.
            if let Ok(_lock) = self.cache.lock(&key) {
                if corrupt {
                    let _ = self.cache.set_aside(&key);
                }
                let _ = self.cache.put(&key, &a, kind, version);
            }
        }
        Ok((a, false))
    }
}
