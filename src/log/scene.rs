//! `foxglove.SceneUpdate` messages: 3D scenes (spheres) that Foxglove
//! Studio's 3D panel draws from a `/scene/<node id>` topic of the run log.
//!
//! The message layout is Foxglove's `SceneUpdate` (foxglove-sdk,
//! `schemas/jsonschema/SceneUpdate.json`): `deletions` and `entities`, each
//! entity with `timestamp`, `frame_id`, `id`, `lifetime`, `frame_locked`,
//! `metadata` and one array per primitive kind. The panel matches the schema
//! *name* `foxglove.SceneUpdate`; the schema text declares the same fields
//! in the subset Foxglove's JSON Schema reader accepts (see `foxglove.rs`:
//! the deletion `type` enum is declared as an integer, and primitive kinds
//! we never fill, such as arrows or texts, as arrays of empty objects). Every
//! message names every primitive array (empty when unused), as Foxglove's own
//! writers do.
//!
//! An entity replaces the earlier entity of the same `id` on its topic, and
//! `lifetime` 0 keeps it until then, so a stage that sends `particles` and
//! `cracks` entities at several steps shows them evolving as the log plays.

use std::fmt::Write;
use std::sync::OnceLock;

use serde_json::{json, Value};

/// Schema name Foxglove's 3D panel recognises.
pub const SCHEMA_NAME: &str = "foxglove.SceneUpdate";

/// One sphere: centre, diameter and colour, in the scene's length unit
/// (Foxglove reads metres; a caller drawing a 5 cm specimen may say mm and
/// name the unit in its frame id and metadata).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub position: [f64; 3],
    /// Diameter.
    pub diameter: f64,
    /// Colour, red, green, blue, alpha in [0, 1].
    pub rgba: [f32; 4],
}

/// One entity of a scene: spheres in one frame of reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Entity {
    /// Entity id (replaces the earlier entity of this id on the topic).
    pub id: String,
    /// Frame of reference.
    pub frame_id: String,
    /// Time stamp, s (here: simulated time).
    pub time_s: f64,
    /// Key-value pairs shown with the entity.
    pub metadata: Vec<(String, String)>,
    /// Its spheres.
    pub spheres: Vec<Sphere>,
}

/// The JSON Schema of a [`SCHEMA_NAME`] message, in the subset Foxglove reads.
pub fn schema() -> Value {
    let num = json!({ "type": "number" });
    let int = json!({ "type": "integer" });
    let string = json!({ "type": "string" });
    // Every field required, as in Foxglove's own schema (its `required` lists
    // name every field of these types), so a validator catches a missing one.
    let obj = |props: Value| {
        let required: Vec<String> = props
            .as_object()
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default();
        json!({ "type": "object", "properties": props, "required": required })
    };
    let time = obj(json!({ "sec": int, "nsec": int }));
    let vec3 = obj(json!({ "x": num, "y": num, "z": num }));
    let quat = obj(json!({ "x": num, "y": num, "z": num, "w": num }));
    let color = obj(json!({ "r": num, "g": num, "b": num, "a": num }));
    let sphere = obj(json!({
        "pose": obj(json!({ "position": vec3, "orientation": quat })),
        "size": vec3,
        "color": color,
    }));
    let unused = json!({ "type": "array", "items": obj(json!({})) });
    let entity = obj(json!({
        "timestamp": time,
        "frame_id": string,
        "id": string,
        "lifetime": time,
        "frame_locked": { "type": "boolean" },
        "metadata": { "type": "array", "items": obj(json!({ "key": string, "value": string })) },
        "arrows": unused,
        "cubes": unused,
        "spheres": { "type": "array", "items": sphere },
        "cylinders": unused,
        "lines": unused,
        "triangles": unused,
        "texts": unused,
        "models": unused,
    }));
    let deletion = obj(json!({ "timestamp": time, "type": int, "id": string }));
    let mut s = obj(json!({
        "deletions": { "type": "array", "items": deletion },
        "entities": { "type": "array", "items": entity },
    }));
    s["title"] = json!(SCHEMA_NAME);
    s
}

/// [`schema`] as bytes, built once.
pub fn schema_bytes() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| serde_json::to_vec(&schema()).unwrap_or_default())
}

/// Decimal places of lengths written: 1e-4 of the unit (0.1 µm for mm), far
/// below a particle's size; a 5,000-sphere message is about 0.8 MB.
const DECIMALS: usize = 4;

/// One `SceneUpdate` message (JSON bytes) adding or replacing `entities`.
/// Spheres with a non-finite centre or diameter are left out.
pub fn scene_update(entities: &[Entity]) -> Vec<u8> {
    let mut s = String::with_capacity(
        256 + entities
            .iter()
            .map(|e| 170 * e.spheres.len())
            .sum::<usize>(),
    );
    s.push_str("{\"deletions\":[],\"entities\":[");
    for (k, e) in entities.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        let t = if e.time_s.is_finite() {
            e.time_s.max(0.0)
        } else {
            0.0
        };
        let sec = t.floor();
        let nsec = (((t - sec) * 1e9).round() as u64).min(999_999_999);
        let _ = write!(
            s,
            "{{\"timestamp\":{{\"sec\":{},\"nsec\":{nsec}}},\"frame_id\":{},\"id\":{},\"lifetime\":{{\"sec\":0,\"nsec\":0}},\"frame_locked\":false,\"metadata\":[",
            sec as u64,
            json!(e.frame_id),
            json!(e.id)
        );
        for (j, (key, value)) in e.metadata.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            let _ = write!(s, "{{\"key\":{},\"value\":{}}}", json!(key), json!(value));
        }
        s.push_str("],\"arrows\":[],\"cubes\":[],\"spheres\":[");
        let mut first = true;
        for p in &e.spheres {
            let [x, y, z] = p.position;
            let d = p.diameter;
            if ![x, y, z, d].iter().all(|v| v.is_finite()) {
                continue;
            }
            if !first {
                s.push(',');
            }
            first = false;
            let c = p.rgba.map(|v| {
                if v.is_finite() {
                    v.clamp(0.0, 1.0)
                } else {
                    1.0
                }
            });
            let m = DECIMALS;
            let _ = write!(
                s,
                "{{\"pose\":{{\"position\":{{\"x\":{x:.m$},\"y\":{y:.m$},\"z\":{z:.m$}}},\"orientation\":{{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}}},\"size\":{{\"x\":{d:.m$},\"y\":{d:.m$},\"z\":{d:.m$}}},\"color\":{{\"r\":{:.3},\"g\":{:.3},\"b\":{:.3},\"a\":{:.3}}}}}",
                c[0], c[1], c[2], c[3]
            );
        }
        s.push_str("],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}");
    }
    s.push_str("]}");
    s.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entity(n: usize) -> Entity {
        Entity {
            id: "particles".into(),
            frame_id: "specimen".into(),
            time_s: 1.25e-3,
            metadata: vec![("stage".into(), "dem.ucs \"x\"".into())],
            spheres: (0..n)
                .map(|i| Sphere {
                    position: [i as f64, -2.5, 12.5],
                    diameter: 2.2,
                    rgba: [0.5, 0.4, 0.3, 1.0],
                })
                .collect(),
        }
    }

    #[test]
    fn the_schema_is_in_the_foxglove_subset() {
        super::super::foxglove::check_foxglove(&schema()).unwrap();
        assert_eq!(schema()["title"], SCHEMA_NAME);
    }

    #[test]
    fn a_message_holds_every_field_the_schema_declares_with_its_type() {
        let mut bad = entity(3);
        bad.spheres[1].position[0] = f64::NAN;
        let msg: Value = serde_json::from_slice(&scene_update(&[entity(4), bad])).unwrap();
        let es = msg["entities"].as_array().unwrap();
        assert_eq!(es.len(), 2);
        assert_eq!(es[0]["spheres"].as_array().unwrap().len(), 4);
        assert_eq!(
            es[1]["spheres"].as_array().unwrap().len(),
            2,
            "NaN sphere left out"
        );
        assert_eq!(es[0]["timestamp"], json!({ "sec": 0, "nsec": 1_250_000 }));
        assert_eq!(es[0]["metadata"][0]["value"], "dem.ucs \"x\"");
        let sp = &es[0]["spheres"][3];
        assert_eq!(sp["pose"]["position"]["x"].as_f64(), Some(3.0));
        assert_eq!(sp["size"]["z"].as_f64(), Some(2.2));
        assert_eq!(sp["pose"]["orientation"]["w"].as_f64(), Some(1.0));
        // Every key of the message is declared by the schema, with its JSON type.
        fn walk(v: &Value, s: &Value, path: &str) {
            match v {
                Value::Object(m) => {
                    assert_eq!(s["type"], "object", "{path}");
                    for (k, x) in m {
                        let sub = &s["properties"][k];
                        assert!(!sub.is_null(), "{path}.{k} not in the schema");
                        walk(x, sub, &format!("{path}.{k}"));
                    }
                }
                Value::Array(a) => {
                    assert_eq!(s["type"], "array", "{path}");
                    for x in a {
                        walk(x, &s["items"], path);
                    }
                }
                Value::Number(n) => {
                    let t = s["type"].as_str().unwrap();
                    assert!(
                        t == "number" || (t == "integer" && n.is_u64()),
                        "{path}: {n} is not {t}"
                    );
                }
                Value::String(_) => assert_eq!(s["type"], "string", "{path}"),
                Value::Bool(_) => assert_eq!(s["type"], "boolean", "{path}"),
                Value::Null => panic!("{path}: null"),
            }
        }
        walk(&msg, &schema(), "$");
    }
}
