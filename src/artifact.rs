//! An artifact: one node's output as canonical JSON bytes, its blake3 hash,
//! and (when computed in this process) the typed value itself.
//!
//! The bytes are what is cached, hashed and logged; serde_json writes floats
//! in their shortest round-trip form, so equal values give equal bytes.

use std::any::Any;
use std::sync::{Arc, OnceLock};

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::stage_error::StageError;

/// A node output.
#[derive(Clone)]
pub struct Artifact {
    /// Type name (what stage inputs match on).
    pub type_name: &'static str,
    /// Canonical JSON.
    pub bytes: Arc<[u8]>,
    /// blake3 of `bytes`, hex.
    pub hash: String,
    value: Arc<OnceLock<Arc<dyn Any + Send + Sync>>>,
}

impl std::fmt::Debug for Artifact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Artifact({}, {}, {} bytes)",
            self.type_name,
            &self.hash[..12],
            self.bytes.len()
        )
    }
}

impl Artifact {
    /// From a typed value.
    pub fn from_value<T: Serialize + Send + Sync + 'static>(
        type_name: &'static str,
        value: T,
    ) -> Result<Artifact, String> {
        let bytes =
            serde_json::to_vec(&value).map_err(|e| format!("output does not serialise: {e}"))?;
        let a = Artifact::from_bytes(type_name, bytes.into());
        let _ = a.value.set(Arc::new(value));
        Ok(a)
    }
    /// From cached bytes (decoded lazily).
    pub fn from_bytes(type_name: &'static str, bytes: Arc<[u8]>) -> Artifact {
        let hash = blake3::hash(&bytes).to_hex().to_string();
        Artifact {
            type_name,
            bytes,
            hash,
            value: Arc::new(OnceLock::new()),
        }
    }
    /// The typed value, decoding the bytes on first use.
    pub fn decode<T: DeserializeOwned + Send + Sync + 'static>(
        &self,
    ) -> Result<Arc<T>, StageError> {
        if let Some(v) = self.value.get() {
            if let Ok(t) = v.clone().downcast::<T>() {
                return Ok(t);
            }
        }
        let t: T = serde_json::from_slice(&self.bytes).map_err(|e| {
            StageError::failed(format!(
                "artifact of type {} does not decode: {e}",
                self.type_name
            ))
        })?;
        let t = Arc::new(t);
        let _ = self.value.set(t.clone());
        Ok(t)
    }
    /// As a JSON value.
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.bytes).unwrap_or(serde_json::Value::Null)
    }
}
