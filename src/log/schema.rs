//! JSON Schemas of the log's channels, and the JSON encoding of series rows.
//!
//! Foxglove Studio reads `jsonschema` schemas to list a message's fields; a
//! series row is an object whose properties are the series' columns, all of
//! JSON type `number`.

use serde_json::{json, Value};

/// Schema name of the `/nodes` channel.
pub const NODE_SCHEMA_NAME: &str = "frostrock.NodeRecord";

/// JSON Schema of a [`super::NodeRecord`] message, in the subset Foxglove
/// reads (see `foxglove.rs`): nullable fields (`output_hash`, `error`) are
/// declared by their value type and not required; `axes`, `params` and
/// `phase_times_s` (stage -> phase -> seconds) are free-form objects.
pub fn node_schema() -> Value {
    let string = json!({ "type": "string" });
    let free = json!({ "type": "object", "properties": {} });
    let record = |fields: &[&str]| {
        let props: serde_json::Map<String, Value> = fields
            .iter()
            .map(|f| (f.to_string(), string.clone()))
            .collect();
        json!({ "type": "object", "required": fields, "properties": props })
    };
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": NODE_SCHEMA_NAME,
        "type": "object",
        "required": ["id", "stage", "stage_version", "cache", "seconds"],
        "properties": {
            "id": string,
            "stage": string,
            "stage_version": string,
            "axes": free,
            "params": free,
            "inputs": { "type": "array", "items": record(&["name", "node", "hash"]) },
            "output_hash": string,
            "cache": { "type": "string", "enum": ["hit", "miss"] },
            "seconds": { "type": "number", "minimum": 0 },
            "compute_s": { "type": "number", "minimum": 0 },
            "error": string,
            "files": { "type": "array", "items": record(&["path", "hash"]) },
            "phase_times_s": free
        }
    })
}

/// Schema name of an artifact channel of a stage kind.
pub fn artifact_schema_name(stage: &str) -> String {
    format!("frostrock.artifact.{stage}")
}

/// The permissive schema used when the runner gives none for an artifact.
pub fn permissive_object_schema() -> Value {
    json!({ "type": "object", "properties": {} })
}

/// Schema name of a series channel.
pub fn series_schema_name(series: &str) -> String {
    format!("frostrock.series.{series}")
}

/// JSON Schema of one row of a series: every column a required number.
pub fn series_schema(name: &str, columns: &[String]) -> Value {
    let props: serde_json::Map<String, Value> = columns
        .iter()
        .map(|c| (c.clone(), json!({ "type": "number" })))
        .collect();
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": series_schema_name(name),
        "type": "object",
        "required": columns,
        "properties": props,
    })
}

/// Encodes rows as `{"col":value,...}` JSON objects with the columns in
/// their given order. Keys are escaped once; numbers use serde_json's
/// shortest round-trip formatting, so values read back bit-identical.
pub struct RowEncoder {
    /// `{"a":`, `,"b":`, ... one per column.
    prefixes: Vec<Vec<u8>>,
}

impl RowEncoder {
    /// Prepares the key prefixes of `columns`.
    pub fn new(columns: &[String]) -> Self {
        let prefixes = columns
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let mut p = Vec::with_capacity(c.len() + 4);
                p.push(if i == 0 { b'{' } else { b',' });
                // A String always serialises.
                serde_json::to_writer(&mut p, c).expect("string serialises");
                p.push(b':');
                p
            })
            .collect();
        RowEncoder { prefixes }
    }

    /// Writes one row (same length as the columns, finite values) into `out`,
    /// replacing its content.
    pub fn encode(&self, row: &[f64], out: &mut Vec<u8>) {
        out.clear();
        for (p, v) in self.prefixes.iter().zip(row) {
            out.extend_from_slice(p);
            // Finite f64 always serialises.
            serde_json::to_writer(&mut *out, v).expect("finite f64 serialises");
        }
        out.push(b'}');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_bit_exact_in_column_order() {
        let cols = vec!["strain".to_string(), "stress \"pa\"".to_string()];
        let enc = RowEncoder::new(&cols);
        let mut buf = Vec::new();
        let row = [1e-300, -0.1 + 0.2];
        enc.encode(&row, &mut buf);
        let text = std::str::from_utf8(&buf).unwrap();
        assert!(text.starts_with("{\"strain\":"), "{text}");
        let v: serde_json::Map<String, Value> = serde_json::from_slice(&buf).unwrap();
        assert_eq!(v["strain"].as_f64().unwrap().to_bits(), row[0].to_bits());
        assert_eq!(
            v["stress \"pa\""].as_f64().unwrap().to_bits(),
            row[1].to_bits()
        );
    }

    #[test]
    fn series_schema_lists_columns_as_required_numbers() {
        let cols = vec!["time_s".to_string(), "strain".to_string()];
        let s = series_schema("gauges", &cols);
        assert_eq!(s["required"], json!(["time_s", "strain"]));
        assert_eq!(s["properties"]["strain"]["type"], "number");
        super::super::foxglove::check_foxglove(&s).unwrap();
    }

    #[test]
    fn node_schema_is_in_the_foxglove_subset_and_matches_the_record() {
        use super::super::foxglove::{check_foxglove, foxglove_schema};
        let s = node_schema();
        check_foxglove(&s).unwrap();
        check_foxglove(&permissive_object_schema()).unwrap();
        // Rewriting changes nothing but the dropped "$schema" and "minimum"/"enum".
        assert_eq!(
            foxglove_schema(&s)["properties"]["inputs"],
            s["properties"]["inputs"]
        );
        // Every field of a serialised record is declared, with its JSON type.
        let ok_node = super::super::testutil::node("n", None);
        let failed = super::super::testutil::node("n", Some("boom"));
        for rec in [ok_node, failed] {
            let v = serde_json::to_value(&rec).unwrap();
            for (k, val) in v.as_object().unwrap() {
                let ty = s["properties"][k]["type"]
                    .as_str()
                    .unwrap_or_else(|| panic!("{k}"));
                let ok = match ty {
                    "string" => val.is_string(),
                    "number" => val.is_number(),
                    "object" => val.is_object(),
                    "array" => val.is_array(),
                    _ => false,
                };
                assert!(ok, "field {k}: {val} is not a {ty}");
            }
        }
    }
}
