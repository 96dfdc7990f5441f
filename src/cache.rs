//! The content-addressed artifact cache.
//!
//! Key = blake3 of (stage kind, stage version, canonical params, seed when
//! the stage uses it, upstream output hashes, bytes-hashes of files read).
//! Hashing upstream *outputs* (not their inputs) means an intermediate that
//! recomputes to the same bytes stops the rerun wave ("backdating").
//!
//! An entry is two files in `<dir>/<k0k1>/`: `<key>.json` (the artifact
//! bytes) and `<key>.meta.json` (type, length and blake3 of the bytes,
//! and the seconds the node took to compute, which is *not* part of the key
//! or of the artifact: a hit reports the original compute time).
//! Both are written to a temp file and renamed into place, the artifact
//! first and the metadata last, so a reader that finds the metadata finds
//! a whole artifact. An entry is served only if its metadata's key equals
//! its file name, its type is the node's output type, and the artifact's
//! length and hash match the metadata; otherwise (and when a directory or
//! other non-file stands in its place) it is reported as corrupt, moved
//! into `damaged/` and recomputed. Temp files of killed writers are swept
//! at the start of each run ([`Cache::sweep_temp_files`]).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::artifact::Artifact;

/// Metadata of one cache entry.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct EntryMeta {
    /// The cache key.
    pub key: String,
    /// Artifact type name.
    pub type_name: String,
    /// blake3 of the artifact bytes.
    pub hash: String,
    /// Length of the artifact bytes.
    pub bytes: u64,
    /// Stage kind that made it.
    pub stage: String,
    /// Stage version that made it.
    pub version: String,
    /// Seconds the stage took to compute the artifact when it was stored
    /// (None for entries written before timing was recorded, or by a writer
    /// that did not time it). Never part of the key or the artifact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compute_s: Option<f64>,
}

/// What a lookup found.
#[derive(Debug)]
pub enum Lookup {
    /// A whole, verified entry.
    Hit(Artifact),
    /// No entry.
    Miss,
    /// An entry that fails verification (reason).
    Corrupt(String),
}

/// The cache folder.
#[derive(Debug, Clone)]
pub struct Cache {
    dir: PathBuf,
}

/// One input of a node as its cache key sees it.
pub enum KeyInput<'a> {
    /// A single input: its name and the output hash of the node it reads.
    One(&'a str, String),
    /// A fan-in: its name and, per collected node in order, its label and
    /// output hash.
    Many(&'a str, Vec<(&'a str, String)>),
}

impl KeyInput<'_> {
    fn name(&self) -> &str {
        match self {
            KeyInput::One(n, _) | KeyInput::Many(n, _) => n,
        }
    }
}

/// The cache key of a node: its stage kind and version, canonical params,
/// the seed (for kinds that use it), its inputs' output hashes (in name
/// order) and the bytes of the files it reads. The one place a key is made:
/// a plain node ([`crate::exec::key_of`]) and a cached sub-computation
/// ([`crate::memo`]) with the same parts get the same key.
pub fn node_key(
    kind: &str,
    version: &str,
    params: &serde_json::Value,
    seed: Option<u64>,
    mut inputs: Vec<KeyInput<'_>>,
    files: &[(&str, blake3::Hash)],
) -> String {
    let mut k = KeyBuilder::new(kind, version);
    k.field("params", params.to_string().as_bytes());
    if let Some(seed) = seed {
        k.field("seed", &seed.to_le_bytes());
    }
    inputs.sort_by(|a, b| a.name().cmp(b.name()));
    for input in &inputs {
        match input {
            KeyInput::One(name, hash) => {
                k.field(&format!("input:{name}"), hash.as_bytes());
            }
            KeyInput::Many(name, list) => {
                k.field(
                    &format!("fan-in:{name}"),
                    &(list.len() as u64).to_le_bytes(),
                );
                for (label, hash) in list {
                    k.field(label, hash.as_bytes());
                }
            }
        }
    }
    for (path, hash) in files {
        k.field(&format!("file:{path}"), hash.as_bytes());
    }
    k.finish()
}

/// Builds a cache key from its parts, each length-prefixed so that no two
/// different part lists give the same byte stream.
struct KeyBuilder(blake3::Hasher);

impl KeyBuilder {
    /// Start a key for a stage kind and version.
    pub fn new(kind: &str, version: &str) -> Self {
        let mut h = blake3::Hasher::new();
        h.update(b"frostrock-cache-key-v1");
        let mut k = KeyBuilder(h);
        k.field("kind", kind.as_bytes());
        k.field("version", version.as_bytes());
        k
    }
    /// Add a named field.
    pub fn field(&mut self, name: &str, bytes: &[u8]) -> &mut Self {
        for part in [name.as_bytes(), bytes] {
            self.0.update(&(part.len() as u64).to_le_bytes());
            self.0.update(part);
        }
        self
    }
    /// The key, hex.
    pub fn finish(&self) -> String {
        self.0.finalize().to_hex().to_string()
    }
}

impl Cache {
    /// A cache rooted at `dir` (created on first write).
    pub fn new(dir: impl Into<PathBuf>) -> Cache {
        Cache { dir: dir.into() }
    }
    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
    fn paths(&self, key: &str) -> (PathBuf, PathBuf) {
        let sub = self.dir.join(&key[..2.min(key.len())]);
        (
            sub.join(format!("{key}.json")),
            sub.join(format!("{key}.meta.json")),
        )
    }
    /// The metadata of an entry, if present and readable.
    pub fn meta(&self, key: &str) -> Option<EntryMeta> {
        let (_, meta) = self.paths(key);
        let text = std::fs::read(meta).ok()?;
        serde_json::from_slice(&text).ok()
    }
    /// Look an entry up and verify it.
    pub fn get(&self, key: &str, type_name: &'static str) -> Lookup {
        self.get_timed(key, type_name).0
    }
    /// Look an entry up and verify it; with a hit, the compute seconds its
    /// metadata records (None for entries from before timing).
    pub fn get_timed(&self, key: &str, type_name: &'static str) -> (Lookup, Option<f64>) {
        match self.lookup(key, type_name) {
            Ok((a, meta)) => (Lookup::Hit(a), meta.compute_s),
            Err(l) => (l, None),
        }
    }
    fn lookup(&self, key: &str, type_name: &'static str) -> Result<(Artifact, EntryMeta), Lookup> {
        let (data, meta_path) = self.paths(key);
        let meta_bytes = read_entry_file(&meta_path)?.ok_or(Lookup::Miss)?;
        let meta: EntryMeta = match serde_json::from_slice(&meta_bytes) {
            Ok(m) => m,
            Err(e) => {
                return Err(Lookup::Corrupt(format!(
                    "{} is not valid metadata: {e}",
                    meta_path.display()
                )))
            }
        };
        if meta.key != key {
            return Err(Lookup::Corrupt(format!(
                "{} names the entry {} (another entry's files were copied here)",
                meta_path.display(),
                meta.key
            )));
        }
        if meta.type_name != type_name {
            return Err(Lookup::Corrupt(format!(
                "{} holds a {}, the node makes a {type_name}",
                meta_path.display(),
                meta.type_name
            )));
        }
        let bytes = read_entry_file(&data)?.ok_or_else(|| {
            Lookup::Corrupt(format!("{} is missing beside its metadata", data.display()))
        })?;
        if bytes.len() as u64 != meta.bytes {
            return Err(Lookup::Corrupt(format!(
                "{} holds {} bytes, its metadata says {}",
                data.display(),
                bytes.len(),
                meta.bytes
            )));
        }
        let a = Artifact::from_bytes(type_name, bytes.into());
        if a.hash != meta.hash {
            return Err(Lookup::Corrupt(format!(
                "{} does not match its recorded hash",
                data.display()
            )));
        }
        Ok((a, meta))
    }
    /// Moves an entry's files (whatever they are: a directory or a FIFO in
    /// place of one too) into `<cache>/damaged/`, so that the entry can be
    /// written again and the bad files stay for a look; the new paths.
    pub fn set_aside(&self, key: &str) -> std::io::Result<Vec<PathBuf>> {
        let (data, meta) = self.paths(key);
        let damaged = self.dir.join(DAMAGED_DIR);
        std::fs::create_dir_all(&damaged)?;
        let stamp = format!(
            "{}.{}.{}",
            crate::clock::now_unix_ms(),
            std::process::id(),
            unique()
        );
        let mut moved = Vec::new();
        // Metadata first, so no reader pairs it with a missing artifact.
        for path in [meta, data] {
            if std::fs::symlink_metadata(&path).is_err() {
                continue;
            }
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("entry");
            let to = damaged.join(format!("{name}.{stamp}"));
            std::fs::rename(&path, &to)?;
            moved.push(to);
        }
        Ok(moved)
    }
    /// Removes the temporary files of writers that died mid-write (`kill
    /// -9`): those older than the lock of every writer still running.
    ///
    /// A writer takes its entry's lock, stamps the lock file with the
    /// file system's time, then writes its temp files; so a temp file older
    /// than every held lock, and than this sweep's own stamp (taken first,
    /// so a writer that starts during the sweep is younger), belongs to no
    /// running writer. Times are all the file system's (on NFS the
    /// server's), never compared with this host's clock. Returns how many
    /// were removed.
    pub fn sweep_temp_files(&self) -> std::io::Result<usize> {
        let Ok(subs) = std::fs::read_dir(&self.dir) else {
            return Ok(0);
        };
        let mut temps = Vec::new();
        let mut locks = Vec::new();
        for sub in subs.flatten() {
            if !sub.file_type().is_ok_and(|t| t.is_dir()) || sub.file_name() == DAMAGED_DIR {
                continue;
            }
            let Ok(files) = std::fs::read_dir(sub.path()) else {
                continue;
            };
            for f in files.flatten() {
                let name = f.file_name();
                let name = name.to_string_lossy();
                if name.starts_with('.') && name.contains(".tmp.") {
                    temps.push(f.path());
                } else if name.ends_with(".lock") {
                    locks.push(f.path());
                }
            }
        }
        if temps.is_empty() {
            return Ok(0);
        }
        let stamp = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(self.dir.join(SWEEP_STAMP))?;
        let mut cutoff = stamp_now(&stamp)?;
        for lock in locks {
            let Ok(file) = std::fs::File::open(&lock) else {
                continue;
            };
            if let Err(std::fs::TryLockError::WouldBlock) = file.try_lock() {
                if let Ok(t) = file.metadata().and_then(|m| m.modified()) {
                    cutoff = cutoff.min(t);
                }
            }
        }
        let mut removed = 0;
        for tmp in temps {
            let old = std::fs::metadata(&tmp)
                .and_then(|m| m.modified())
                .is_ok_and(|t| t < cutoff);
            if old && std::fs::remove_file(&tmp).is_ok() {
                removed += 1;
            }
        }
        Ok(removed)
    }
    /// Store an artifact under a key (artifact first, metadata last, each atomically).
    pub fn put(&self, key: &str, a: &Artifact, stage: &str, version: &str) -> std::io::Result<()> {
        self.put_timed(key, a, stage, version, None)
    }
    /// Store an artifact with the seconds it took to compute (kept in the
    /// metadata only: the key and the artifact bytes do not depend on it).
    pub fn put_timed(
        &self,
        key: &str,
        a: &Artifact,
        stage: &str,
        version: &str,
        compute_s: Option<f64>,
    ) -> std::io::Result<()> {
        let (data, meta_path) = self.paths(key);
        let meta = EntryMeta {
            key: key.to_string(),
            type_name: a.type_name.to_string(),
            hash: a.hash.clone(),
            bytes: a.bytes.len() as u64,
            stage: stage.to_string(),
            version: version.to_string(),
            compute_s: compute_s.filter(|s| s.is_finite() && *s >= 0.0),
        };
        write_atomic(&data, &a.bytes)?;
        write_atomic(
            &meta_path,
            &serde_json::to_vec_pretty(&meta).map_err(std::io::Error::other)?,
        )
    }
    /// Take the entry's exclusive lock, waiting while another thread or
    /// process holds it (see [`EntryLock`]).
    pub fn lock(&self, key: &str) -> std::io::Result<EntryLock> {
        let path = self.lock_path(key)?;
        register(&path);
        EntryLock::take(path)
    }
    /// Take the entry's lock, waiting only while another process holds it:
    /// `None` at once when a lock of this process holds it or waits for it.
    /// A stage's sub-computation (`crate::memo`) runs on the worker pool,
    /// which may have started it on a thread whose own unfinished frames hold
    /// that lock (a worker waiting in a parallel loop runs queued jobs), so
    /// waiting there could never end.
    pub fn lock_unless_held_here(&self, key: &str) -> std::io::Result<Option<EntryLock>> {
        let path = self.lock_path(key)?;
        {
            let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
            if held.contains_key(&path) {
                return Ok(None);
            }
            held.insert(path.clone(), 1);
        }
        EntryLock::take(path).map(Some)
    }
    fn lock_path(&self, key: &str) -> std::io::Result<PathBuf> {
        let (data, _) = self.paths(key);
        let dir = data.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir)?;
        Ok(dir.join(format!("{key}.lock")))
    }
}

/// The lock files this process's [`EntryLock`]s hold or wait for, with how
/// many of them each.
static HELD: std::sync::Mutex<std::collections::BTreeMap<PathBuf, usize>> =
    std::sync::Mutex::new(std::collections::BTreeMap::new());

fn register(path: &Path) {
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    *held.entry(path.to_path_buf()).or_default() += 1;
}

fn unregister(path: &Path) {
    let mut held = HELD.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = held.get_mut(path) {
        *n -= 1;
        if *n == 0 {
            held.remove(path);
        }
    }
}

/// An exclusive lock on one cache entry (`<key>.lock` beside it), held while
/// its artifact is computed and written, so that of several processes that
/// need the same entry (array tasks sharing an upstream node) one computes
/// it and the others wait and then read it. It is an advisory `flock(2)`
/// (std's `File::lock`): released on drop, and by the kernel when the
/// holder dies, so a killed task leaves no stale lock. On NFS, Linux maps
/// `flock` to POSIX locks held by the server (nfs(5), `local_lock=none`, the
/// default). The lock files stay (empty): removing one while another process
/// waits on it would let a third lock a new file and compute alongside.
#[derive(Debug)]
pub struct EntryLock {
    _file: std::fs::File,
    path: PathBuf,
}

impl EntryLock {
    /// Open and lock `path`, registered in [`HELD`] by the caller (and
    /// unregistered here if it fails).
    fn take(path: PathBuf) -> std::io::Result<EntryLock> {
        let file = (|| {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .read(true)
                .write(true)
                .open(&path)?;
            file.lock()?;
            // The lock's time says since when this writer runs (see
            // `sweep_temp_files`).
            stamp_now(&file)?;
            Ok(file)
        })();
        match file {
            Ok(file) => Ok(EntryLock { _file: file, path }),
            Err(e) => {
                unregister(&path);
                Err(e)
            }
        }
    }
}

impl Drop for EntryLock {
    fn drop(&mut self) {
        unregister(&self.path);
    }
}

/// Folder of the cache where entries that failed verification are moved.
pub const DAMAGED_DIR: &str = "damaged";
/// File whose time a temp-file sweep sets to the file system's now.
const SWEEP_STAMP: &str = ".sweep-stamp";

/// Sets a file's times to the file system's now (`futimens` with
/// `UTIME_NOW`; on NFS the server's clock) and returns its new mtime.
fn stamp_now(file: &std::fs::File) -> std::io::Result<std::time::SystemTime> {
    use std::os::fd::AsRawFd;
    // SAFETY: a valid open descriptor; a null `times` means "now" for both.
    if unsafe { libc::futimens(file.as_raw_fd(), std::ptr::null()) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    file.metadata()?.modified()
}

/// The bytes of one file of an entry: `Ok(None)` when there is none,
/// `Err(Corrupt)` when it cannot be read or is not a regular file (a
/// directory, FIFO or device in its place is never opened, so never hangs).
fn read_entry_file(path: &Path) -> Result<Option<Vec<u8>>, Lookup> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(Lookup::Corrupt(format!(
                "cannot read {}: {e}",
                path.display()
            )))
        }
        Ok(m) if !m.is_file() => {
            return Err(Lookup::Corrupt(format!(
                "{} is not a regular file",
                path.display()
            )))
        }
        Ok(_) => {}
    }
    std::fs::read(path)
        .map(Some)
        .map_err(|e| Lookup::Corrupt(format!("cannot read {}: {e}", path.display())))
}

/// Write a file by temp file and rename, so readers see the old or the new
/// file whole, never a part.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().and_then(|s| s.to_str()).unwrap_or("entry");
    // The clock's nanoseconds keep names apart across hosts of a shared
    // filesystem, where two writers may have the same pid.
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    let tmp = dir.join(format!(
        ".{name}.tmp.{}.{nanos}.{}",
        std::process::id(),
        unique()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    N.fetch_add(1, Ordering::Relaxed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_corruption_detected() {
        let dir = std::env::temp_dir().join(format!("frostrock-cache-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        let a = Artifact::from_value("T", vec![1.5f64, 2.5]).unwrap();
        let key = KeyBuilder::new("k", "1").field("p", b"{}").finish();
        assert!(matches!(cache.get(&key, "T"), Lookup::Miss));
        cache.put(&key, &a, "k", "1").unwrap();
        match cache.get(&key, "T") {
            Lookup::Hit(b) => assert_eq!(b.hash, a.hash),
            other => panic!("expected a hit, got {other:?}"),
        }
        let (data, _) = cache.paths(&key);
        std::fs::write(&data, b"[1.5,2.6]").unwrap();
        assert!(matches!(cache.get(&key, "T"), Lookup::Corrupt(_)));
        std::fs::write(&data, b"[1.5").unwrap();
        assert!(matches!(cache.get(&key, "T"), Lookup::Corrupt(_)));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn entry_lock_waits_for_its_holder() {
        use std::time::Duration;
        let dir = std::env::temp_dir().join(format!("frostrock-cache-lock-{}", std::process::id()));
        let cache = Cache::new(&dir);
        let held = cache.lock("abcd").unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        let c2 = cache.clone();
        let t = std::thread::spawn(move || {
            let _l = c2.lock("abcd").unwrap();
            tx.send(()).unwrap();
        });
        assert!(
            rx.recv_timeout(Duration::from_millis(300)).is_err(),
            "a second locker must wait while the lock is held"
        );
        drop(held);
        rx.recv_timeout(Duration::from_secs(10))
            .expect("the second locker gets the lock once it is released");
        t.join().unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn compute_seconds_ride_in_the_metadata_only() {
        let dir = std::env::temp_dir().join(format!("frostrock-cache-time-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        let a = Artifact::from_value("T", vec![3.0f64]).unwrap();
        cache.put_timed("aa11", &a, "k", "1", Some(1.25)).unwrap();
        cache.put("bb22", &a, "k", "1").unwrap();
        let (hit, secs) = cache.get_timed("aa11", "T");
        assert!(matches!(hit, Lookup::Hit(ref b) if b.hash == a.hash && b.bytes == a.bytes));
        assert_eq!(secs, Some(1.25));
        assert_eq!(cache.get_timed("bb22", "T").1, None);
        // The artifact files are the same bytes whatever the timing.
        let (d1, m1) = cache.paths("aa11");
        let (d2, _) = cache.paths("bb22");
        assert_eq!(std::fs::read(d1).unwrap(), std::fs::read(d2).unwrap());
        // An entry written before timing existed (no `compute_s`) still reads.
        let mut old: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&m1).unwrap()).unwrap();
        old.as_object_mut().unwrap().remove("compute_s");
        std::fs::write(&m1, serde_json::to_vec(&old).unwrap()).unwrap();
        let (hit, secs) = cache.get_timed("aa11", "T");
        assert!(matches!(hit, Lookup::Hit(_)));
        assert_eq!(secs, None);
        // A non-finite time is not stored.
        cache
            .put_timed("cc33", &a, "k", "1", Some(f64::NAN))
            .unwrap();
        assert_eq!(cache.meta("cc33").unwrap().compute_s, None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_swapped_or_retyped_entry_or_a_fifo_in_its_place_is_not_served() {
        let dir = std::env::temp_dir().join(format!("frostrock-cache-swap-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        let a = Artifact::from_value("T", vec![1.0f64]).unwrap();
        let b = Artifact::from_value("T", vec![2.0f64]).unwrap();
        cache.put("aa01", &a, "k", "1").unwrap();
        cache.put("aa02", &b, "k", "1").unwrap();
        let (d1, m1) = cache.paths("aa01");
        let (d2, m2) = cache.paths("aa02");
        std::fs::copy(&d2, &d1).unwrap();
        std::fs::copy(&m2, &m1).unwrap();
        match cache.get("aa01", "T") {
            Lookup::Corrupt(why) => assert!(why.contains("names the entry aa02"), "{why}"),
            other => panic!("a swapped entry was {other:?}"),
        }
        match cache.get("aa02", "U") {
            Lookup::Corrupt(why) => assert!(why.contains("holds a T, the node makes a U"), "{why}"),
            other => panic!("a retyped entry was {other:?}"),
        }
        // A FIFO is never opened (reading one would wait for a writer forever).
        std::fs::remove_file(&d2).unwrap();
        let fifo = std::ffi::CString::new(d2.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
        match cache.get("aa02", "T") {
            Lookup::Corrupt(why) => assert!(why.contains("not a regular file"), "{why}"),
            other => panic!("a FIFO entry was {other:?}"),
        }
        let moved = cache.set_aside("aa02").unwrap();
        assert_eq!(moved.len(), 2);
        assert!(moved.iter().all(|p| p.starts_with(dir.join(DAMAGED_DIR))));
        assert!(matches!(cache.get("aa02", "T"), Lookup::Miss));
        cache.put("aa02", &b, "k", "1").unwrap();
        assert!(matches!(cache.get("aa02", "T"), Lookup::Hit(x) if x.hash == b.hash));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_sweep_spares_temp_files_younger_than_a_held_lock() {
        use std::time::Duration;
        let dir =
            std::env::temp_dir().join(format!("frostrock-cache-sweep-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let cache = Cache::new(&dir);
        let sub = dir.join("ab");
        std::fs::create_dir_all(&sub).unwrap();
        let old = sub.join(".ab01.json.tmp.1.2.3");
        std::fs::write(&old, b"half").unwrap();
        std::thread::sleep(Duration::from_millis(30));
        let held = cache.lock("ab02").unwrap();
        std::thread::sleep(Duration::from_millis(30));
        let young = sub.join(".ab02.json.tmp.4.5.6");
        std::fs::write(&young, b"being written").unwrap();
        assert_eq!(cache.sweep_temp_files().unwrap(), 1);
        assert!(!old.exists() && young.exists());
        drop(held);
        std::thread::sleep(Duration::from_millis(30));
        assert_eq!(cache.sweep_temp_files().unwrap(), 1);
        assert!(!young.exists());
        assert_eq!(cache.sweep_temp_files().unwrap(), 0);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn key_parts_are_unambiguous() {
        let a = KeyBuilder::new("ab", "c").finish();
        let b = KeyBuilder::new("a", "bc").finish();
        assert_ne!(a, b);
    }
}
