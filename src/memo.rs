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
        if !self.enabled {
            return Ok((compute()?, false));
        }
        match self.cache.get(&key, type_name) {
            Lookup::Hit(a) => return Ok((a, true)),
            Lookup::Corrupt(_) | Lookup::Miss => {}
        }
        // On a miss take the entry's lock, waiting while another process
        // computes the same sub-computation (cluster tasks whose per-state
        // fits share a `ucs` test), then look again before computing. Held
        // in this process, it is not waited for (`lock_unless_held_here`):
        // computed here too, and written by its holder.
        let lock = match self.cache.lock_unless_held_here(&key) {
            Ok(Some(lock)) => lock,
            Ok(None) | Err(_) => return Ok((compute()?, false)),
        };
        let corrupt = match self.cache.get(&key, type_name) {
            Lookup::Hit(a) => return Ok((a, true)),
            Lookup::Corrupt(_) => true,
            Lookup::Miss => false,
        };
        let a = compute()?;
        // Written under the entry's lock, so a sweep of temp files never
        // takes this writer's. A failed write only costs a recomputation
        // next time.
        if corrupt {
            let _ = self.cache.set_aside(&key);
        }
        let _ = self.cache.put(&key, &a, kind, version);
        drop(lock);
        Ok((a, false))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    fn artifact() -> Result<Artifact, StageError> {
        Artifact::from_value("T", vec![1.0f64, 2.0]).map_err(StageError::failed)
    }

    static PARAMS: std::sync::LazyLock<serde_json::Value> =
        std::sync::LazyLock::new(|| serde_json::json!({"rate": 2.0}));

    /// An empty cache in a fresh folder of its own.
    fn scratch(name: &str) -> (std::path::PathBuf, Cache) {
        let dir =
            std::env::temp_dir().join(format!("frostrock-memo-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        (dir, cache)
    }

    /// A UCS test as a calibration trial asks for it.
    fn sub(params: &serde_json::Value) -> SubNode<'_> {
        SubNode {
            kind: "dem.ucs",
            version: "8",
            type_name: "T",
            params,
            inputs: &[("specimen", "abc")],
        }
    }

    /// The key [`sub`] has, as a plain `dem.ucs` node's.
    fn key() -> String {
        node_key(
            "dem.ucs",
            "8",
            &PARAMS,
            None,
            vec![KeyInput::One("specimen", "abc".into())],
            &[],
        )
    }

    #[test]
    fn a_sub_computation_another_process_computes_is_waited_for_and_read() {
        let (dir, cache) = scratch("wait");
        let memo = CacheMemo {
            cache: &cache,
            enabled: true,
        };
        let (sub, key) = (sub(&PARAMS), key());
        // Another process: its own open of the lock file, locked, outside
        // this process's registry of held locks.
        let sub_dir = cache.dir().join(&key[..2]);
        std::fs::create_dir_all(&sub_dir).unwrap();
        let other = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(sub_dir.join(format!("{key}.lock")))
            .unwrap();
        other.lock().unwrap();
        let computed = AtomicUsize::new(0);
        let (hit, waited) = std::thread::scope(|s| {
            let asking = s.spawn(|| {
                let t = std::time::Instant::now();
                let (_, hit) = memo
                    .node(&sub, &mut || {
                        computed.fetch_add(1, Ordering::SeqCst);
                        artifact()
                    })
                    .unwrap();
                (hit, t.elapsed())
            });
            // The other process computes for a while, writes, lets go.
            std::thread::sleep(Duration::from_millis(300));
            cache
                .put(&key, &artifact().unwrap(), "dem.ucs", "8")
                .unwrap();
            drop(other);
            asking.join().unwrap()
        });
        assert_eq!(
            computed.load(Ordering::SeqCst),
            0,
            "computed though it was being computed"
        );
        assert!(
            hit && waited >= Duration::from_millis(250),
            "hit {hit} after {waited:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_sub_computation_locked_in_this_process_is_computed_without_waiting() {
        let (dir, cache) = scratch("here");
        let memo = CacheMemo {
            cache: &cache,
            enabled: true,
        };
        let (sub, key) = (sub(&PARAMS), key());
        // This thread's own frames hold the entry (a worker that, inside a
        // node computing it, ran the job asking for it): waiting would never
        // end, so it computes, and leaves the writing to the holder.
        let held = cache.lock(&key).unwrap();
        let (a, hit) = memo.node(&sub, &mut artifact).unwrap();
        assert!(!hit);
        assert_eq!(a.hash, artifact().unwrap().hash);
        assert!(matches!(cache.get(&key, "T"), Lookup::Miss));
        drop(held);
        // Let go: the next ask takes the lock, computes and writes.
        let (_, hit) = memo.node(&sub, &mut artifact).unwrap();
        assert!(!hit);
        assert!(matches!(cache.get(&key, "T"), Lookup::Hit(_)));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
