//! The runner's output choices of a DEM node, written beside the stage's own
//! params in the pipeline file:
//!
//! ```toml
//! [node.ucs]
//! stage = "dem.ucs"
//! strain_rate_per_s = 2.0
//! vtk = { every_samples = 40 }   # or "final" (default) or "none"
//! scene = "final"                # or { every_samples = N } (default 40) or "none"
//! ```
//!
//! `vtk` writes ParaView files of the particles, bonds and cracks under
//! `<run dir>/vtk/<node>/`; `scene` sends `foxglove.SceneUpdate` spheres to
//! the log's `/scene/<node>` topic. `every_samples = N` takes a snapshot at
//! every N-th curve sample of `dem.ucs` (of its `samples`) and, in
//! `dem.freeze`, one per point of the temperature path; every choice but
//! `none` includes the final state. Both are params of the node: changing
//! them recomputes that node (its artifact is the same, so nodes downstream
//! stay cached), and a cache hit writes no files and no scenes.
//!
//! [`WithOutputs`] reads the two keys and hands every other key to the
//! stage's params type, through the same deserializer, so unknown keys and
//! bad values are still reported with their path.

use std::borrow::Cow;
use std::fmt;
use std::marker::PhantomData;

use frostrock_params::{ParamError, Validate};
use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, DeserializeSeed, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Default snapshot spacing of the scene, in curve samples (10 frames over
/// `dem.ucs`'s default 400 samples, plus the final state).
pub const DEFAULT_SCENE_EVERY_SAMPLES: u64 = 40;

/// When to take snapshots of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Snapshots {
    /// Never.
    None,
    /// The final state only.
    Final,
    /// Every this many curve samples, and the final state.
    Every(u64),
}

impl Snapshots {
    /// The spacing in curve samples, 0 when only the final state (or none) is taken.
    pub fn every(self) -> u64 {
        match self {
            Snapshots::Every(n) => n,
            _ => 0,
        }
    }
}

const EXPECTED: &str = "expected \"final\", \"none\" or { every_samples = N } with N ≥ 1";

impl Serialize for Snapshots {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Every {
            every_samples: u64,
        }
        match self {
            Snapshots::None => s.serialize_str("none"),
            Snapshots::Final => s.serialize_str("final"),
            Snapshots::Every(n) => Every { every_samples: *n }.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Snapshots {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Every {
            every_samples: u64,
        }
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Word(String),
            Every(Every),
        }
        match Raw::deserialize(d) {
            Ok(Raw::Word(w)) if w == "none" => Ok(Snapshots::None),
            Ok(Raw::Word(w)) if w == "final" => Ok(Snapshots::Final),
            Ok(Raw::Every(Every { every_samples })) if every_samples >= 1 => {
                Ok(Snapshots::Every(every_samples))
            }
            Ok(Raw::Word(w)) => Err(de::Error::custom(format!(
                "unknown choice {w:?}: {EXPECTED}"
            ))),
            _ => Err(de::Error::custom(EXPECTED)),
        }
    }
}

impl JsonSchema for Snapshots {
    fn schema_name() -> Cow<'static, str> {
        "Snapshots".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        schemars::json_schema!({
            "description": "when to take snapshots: \"final\", \"none\" or { every_samples = N } (every N-th curve sample, and the final state)",
            "anyOf": [
                { "type": "string", "enum": ["final", "none"] },
                {
                    "type": "object",
                    "properties": { "every_samples": { "type": "integer", "minimum": 1 } },
                    "required": ["every_samples"]
                }
            ]
        })
    }
}

/// A stage's params `P` with the node's `vtk` and `scene` choices.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WithOutputs<P> {
    /// The stage's own params.
    #[serde(flatten)]
    pub params: P,
    /// ParaView files (default: the final state).
    pub vtk: Snapshots,
    /// Foxglove scene messages (default: every [`DEFAULT_SCENE_EVERY_SAMPLES`] samples).
    pub scene: Snapshots,
}

impl<P> WithOutputs<P> {
    /// `params` with the default choices.
    pub fn new(params: P) -> Self {
        WithOutputs {
            params,
            vtk: Snapshots::Final,
            scene: Snapshots::Every(DEFAULT_SCENE_EVERY_SAMPLES),
        }
    }
}

impl<'de, P: Deserialize<'de>> Deserialize<'de> for WithOutputs<P> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(Outer(PhantomData))
    }
}

struct Outer<P>(PhantomData<P>);

impl<'de, P: Deserialize<'de>> Visitor<'de> for Outer<P> {
    type Value = WithOutputs<P>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a table of params")
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        let (mut vtk, mut scene) = (None, None);
        let params = P::deserialize(de::value::MapAccessDeserializer::new(Filter {
            map,
            vtk: &mut vtk,
            scene: &mut scene,
        }))?;
        let mut out = WithOutputs::new(params);
        out.vtk = vtk.unwrap_or(out.vtk);
        out.scene = scene.unwrap_or(out.scene);
        Ok(out)
    }
}

/// The map with `vtk` and `scene` taken out.
struct Filter<'o, A> {
    map: A,
    vtk: &'o mut Option<Snapshots>,
    scene: &'o mut Option<Snapshots>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Filter<'_, A> {
    type Error = A::Error;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        loop {
            let Some(key) = self.map.next_key::<String>()? else {
                return Ok(None);
            };
            match key.as_str() {
                "vtk" => *self.vtk = Some(self.map.next_value()?),
                "scene" => *self.scene = Some(self.map.next_value()?),
                _ => {
                    return seed
                        .deserialize(de::value::StringDeserializer::<A::Error>::new(key))
                        .map(Some)
                }
            }
        }
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// The stage's params are checked; the output choices are valid once read.
impl<P: Validate> Validate for WithOutputs<P> {
    fn validate_at(&self, at: &str) -> Result<(), ParamError> {
        self.params.validate_at(at)
    }
}

impl<P: JsonSchema> JsonSchema for WithOutputs<P> {
    fn schema_name() -> Cow<'static, str> {
        P::schema_name()
    }
    fn json_schema(g: &mut SchemaGenerator) -> Schema {
        let mut s = P::json_schema(g);
        let choice = |what: &str, default: serde_json::Value| {
            let mut v = Snapshots::json_schema(&mut SchemaGenerator::default()).to_value();
            v["description"] = serde_json::Value::String(what.to_string());
            v["default"] = default;
            v
        };
        let vtk = choice(
            "ParaView files (particles, bonds, cracks as .vtp with a .pvd series) under <run dir>/vtk/<node>/: \"final\", \"none\" or { every_samples = N }",
            serde_json::json!("final"),
        );
        let scene = choice(
            "foxglove.SceneUpdate spheres (at most 5,000) on the log's /scene/<node> topic: \"final\", \"none\" or { every_samples = N }",
            serde_json::json!({ "every_samples": DEFAULT_SCENE_EVERY_SAMPLES }),
        );
        if let Some(props) = s.get_mut("properties").and_then(|p| p.as_object_mut()) {
            props.insert("vtk".into(), vtk);
            props.insert("scene".into(), scene);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
    #[serde(deny_unknown_fields, default)]
    struct P {
        rate: f64,
        inner: Inner,
    }
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
    #[serde(deny_unknown_fields, default)]
    struct Inner {
        n: u64,
    }
    impl Default for P {
        fn default() -> Self {
            P {
                rate: 1.0,
                inner: Inner::default(),
            }
        }
    }

    fn parse(v: serde_json::Value) -> Result<WithOutputs<P>, String> {
        serde_path_to_error::deserialize(v).map_err(|e| format!("{} | {}", e.path(), e.inner()))
    }

    #[test]
    fn the_choices_are_read_beside_the_params_and_round_trip() {
        let w = parse(
            serde_json::json!({ "rate": 2.0, "vtk": { "every_samples": 5 }, "scene": "none" }),
        )
        .unwrap();
        assert_eq!(w.params.rate, 2.0);
        assert_eq!((w.vtk, w.scene), (Snapshots::Every(5), Snapshots::None));
        let v = serde_json::to_value(&w).unwrap();
        assert_eq!(v["vtk"], serde_json::json!({ "every_samples": 5 }));
        assert_eq!(parse(v).unwrap(), w);
        let d = parse(serde_json::json!({})).unwrap();
        assert_eq!(
            (d.vtk, d.scene),
            (
                Snapshots::Final,
                Snapshots::Every(DEFAULT_SCENE_EVERY_SAMPLES)
            )
        );
    }

    #[test]
    fn bad_keys_and_values_keep_their_path() {
        let e = parse(serde_json::json!({ "rat": 2.0 })).unwrap_err();
        assert!(e.contains("unknown field `rat`"), "{e}");
        let e = parse(serde_json::json!({ "inner": { "n": "x" } })).unwrap_err();
        assert!(e.starts_with("inner.n |"), "{e}");
        let e = parse(serde_json::json!({ "vtk": "sometimes" })).unwrap_err();
        assert!(e.starts_with("vtk |") && e.contains("\"sometimes\""), "{e}");
        let e = parse(serde_json::json!({ "scene": { "every_samples": 0 } })).unwrap_err();
        assert!(e.contains("N ≥ 1"), "{e}");
    }

    #[test]
    fn the_schema_lists_both_choices_with_their_defaults() {
        let s = serde_json::to_value(schemars::schema_for!(WithOutputs<P>)).unwrap();
        assert_eq!(s["properties"]["vtk"]["default"], "final");
        assert_eq!(s["properties"]["scene"]["default"]["every_samples"], 40);
        assert!(s["properties"]["rate"].is_object());
    }
}
