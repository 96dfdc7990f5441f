//! `frostrock stages`: every stage kind with its inputs, output and params
//! (type, unit, default, allowed range, meaning), read from the params'
//! JSON Schema so the listing cannot drift from the code.

use serde_json::{json, Map, Value};

use crate::adapters::Registry;

/// One param of a stage, flattened from its schema (nested tables dotted).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ParamDoc {
    /// Dotted key as written in the pipeline file.
    pub key: String,
    /// JSON type (or the allowed values of an enum).
    pub r#type: String,
    /// Unit, from the key's suffix (`_mm`, `_mpa`, `_c`, ...), if any.
    pub unit: Option<String>,
    /// Default value.
    pub default: Option<Value>,
    /// Smallest allowed value (of each item, for a list).
    pub minimum: Option<Value>,
    /// Whether `minimum` itself is excluded.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub minimum_exclusive: bool,
    /// Largest allowed value (of each item, for a list).
    pub maximum: Option<Value>,
    /// Whether `maximum` itself is excluded.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub maximum_exclusive: bool,
    /// Meaning (the field's doc comment).
    pub description: String,
}

const UNITS: &[(&str, &str)] = &[
    ("_mm", "mm"),
    ("_m", "m"),
    ("_um", "µm"),
    ("_nm", "nm"),
    ("_mpa", "MPa"),
    ("_gpa", "GPa"),
    ("_pa", "Pa"),
    ("_c", "°C"),
    ("_k", "K"),
    ("_s", "s"),
    ("_ms", "ms"),
    ("_us", "µs"),
    ("_hz", "Hz"),
    ("_mhz", "MHz"),
    ("_khz", "kHz"),
    ("_kg_m3", "kg/m³"),
    ("_m_s", "m/s"),
    ("_per_s", "1/s"),
    ("_j", "J"),
    ("_n", "N"),
    ("_v", "V"),
    ("_percent", "%"),
    ("_deg", "°"),
    ("_w_mk", "W/(m·K)"),
    ("_j_kgk", "J/(kg·K)"),
    ("_per_k", "1/K"),
    ("_per_c", "1/°C"),
    ("_m2_s", "m²/s"),
    ("_t_m", "T/m"),
    ("_um_s", "µm/s"),
    ("_k_nm", "K·nm"),
];

fn unit_of(key: &str) -> Option<String> {
    let last = key.rsplit('.').next().unwrap_or(key);
    UNITS
        .iter()
        .filter(|(s, _)| last.ends_with(s))
        .max_by_key(|(s, _)| s.len())
        .map(|(_, u)| u.to_string())
}

fn resolve<'a>(schema: &'a Value, root: &'a Value) -> &'a Value {
    let mut s = schema;
    for _ in 0..8 {
        let r = s.get("$ref").and_then(Value::as_str).or_else(|| {
            s.get("allOf")
                .and_then(|a| a.get(0))
                .and_then(|x| x.get("$ref"))
                .and_then(Value::as_str)
        });
        match r
            .and_then(|r| r.strip_prefix("#/$defs/"))
            .and_then(|n| root.get("$defs").and_then(|d| d.get(n)))
        {
            Some(t) => s = t,
            None => break,
        }
    }
    s
}

fn type_of(s: &Value, root: &Value) -> String {
    let s = resolve(s, root);
    if let Some(e) = s.get("enum").and_then(Value::as_array) {
        return e
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" | ");
    }
    if let Some(one) = s
        .get("oneOf")
        .or_else(|| s.get("anyOf"))
        .and_then(Value::as_array)
    {
        let parts: Vec<String> = one
            .iter()
            .map(|o| {
                let o = resolve(o, root);
                o.get("const")
                    .map(|c| c.to_string())
                    .or_else(|| {
                        o.get("enum").and_then(Value::as_array).map(|e| {
                            e.iter()
                                .map(|v| v.to_string())
                                .collect::<Vec<_>>()
                                .join(" | ")
                        })
                    })
                    .unwrap_or_else(|| type_of(o, root))
            })
            .collect();
        return parts.join(" | ");
    }
    match s.get("type") {
        Some(Value::String(t)) => t.clone(),
        Some(Value::Array(ts)) => ts
            .iter()
            .filter_map(Value::as_str)
            .collect::<Vec<_>>()
            .join(" or "),
        _ => "any".into(),
    }
}

fn flatten(
    prefix: &str,
    schema: &Value,
    root: &Value,
    default: Option<&Value>,
    out: &mut Vec<ParamDoc>,
) {
    let s = resolve(schema, root);
    let Some(props) = s.get("properties").and_then(Value::as_object) else {
        return;
    };
    for (name, p) in props {
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        let def = p
            .get("default")
            .or_else(|| default.and_then(|d| d.get(name)));
        let r = resolve(p, root);
        if r.get("properties").is_some() {
            flatten(&key, p, root, def, out);
            continue;
        }
        let desc = p
            .get("description")
            .or_else(|| r.get("description"))
            .and_then(Value::as_str)
            .unwrap_or("")
            .replace('\n', " ");
        // A list's range is its items'.
        let bounded = match r.get("items") {
            Some(items) if r.get("minimum").is_none() && r.get("maximum").is_none() => {
                resolve(items, root)
            }
            _ => r,
        };
        let (minimum, minimum_exclusive) = bound(bounded, "minimum", "exclusiveMinimum");
        let (maximum, maximum_exclusive) = bound(bounded, "maximum", "exclusiveMaximum");
        out.push(ParamDoc {
            unit: unit_of(&key),
            r#type: type_of(p, root),
            default: def.cloned(),
            minimum,
            minimum_exclusive,
            maximum,
            maximum_exclusive,
            description: desc,
            key,
        });
    }
}

/// A bound of a schema: its value and whether it is exclusive.
fn bound(s: &Value, inclusive: &str, exclusive: &str) -> (Option<Value>, bool) {
    match (s.get(inclusive), s.get(exclusive)) {
        (Some(v), _) => (Some(v.clone()), false),
        (None, Some(v)) => (Some(v.clone()), true),
        (None, None) => (None, false),
    }
}

/// Params of one stage.
pub fn params(schema: &Value) -> Vec<ParamDoc> {
    let mut out = Vec::new();
    flatten("", schema, schema, schema.get("default"), &mut out);
    out
}

/// The listing as JSON.
pub fn json(registry: &Registry) -> Value {
    Value::Array(
        registry
            .all()
            .iter()
            .map(|s| {
                let mut m = Map::new();
                m.insert("kind".into(), json!(s.kind()));
                m.insert("version".into(), json!(s.version()));
                m.insert("about".into(), json!(s.about()));
                m.insert("inputs".into(), json!(s.inputs().iter().map(|i| json!({"name": i.name, "types": i.types, "fan_in": i.many, "optional": i.optional, "doc": i.doc})).collect::<Vec<_>>()));
                m.insert("output".into(), json!(s.output_type()));
                m.insert("uses_seed".into(), json!(s.uses_seed()));
                m.insert("params".into(), serde_json::to_value(params(&s.params_schema())).unwrap_or_default());
                Value::Object(m)
            })
            .collect(),
    )
}

/// The listing as text.
pub fn text(registry: &Registry) -> String {
    let mut out = String::new();
    for s in registry.all() {
        out += &format!("{} (v{}): {}\n", s.kind(), s.version(), s.about());
        for i in s.inputs() {
            out += &format!(
                "  input {}{}: {}{}  {}\n",
                i.name,
                if i.optional { "?" } else { "" },
                i.types.join(" | "),
                if i.many {
                    " (fan-in: { from, over })"
                } else {
                    ""
                },
                i.doc
            );
        }
        out += &format!("  output: {}\n", s.output_type());
        for p in params(&s.params_schema()) {
            let (open, close) = (
                if p.minimum_exclusive { "(" } else { "[" },
                if p.maximum_exclusive { ")" } else { "]" },
            );
            let range = match (&p.minimum, &p.maximum) {
                (Some(a), Some(b)) => format!(" {open}{a} .. {b}{close}"),
                (Some(a), None) => {
                    format!(" [{} {a}]", if p.minimum_exclusive { ">" } else { ">=" })
                }
                (None, Some(b)) => {
                    format!(" [{} {b}]", if p.maximum_exclusive { "<" } else { "<=" })
                }
                _ => String::new(),
            };
            let def = p
                .default
                .as_ref()
                .map(|d| format!(" = {d}"))
                .unwrap_or_default();
            out += &format!(
                "    {}: {}{}{}  {}\n",
                p.key, p.r#type, def, range, p.description
            );
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_listing_shows_values_not_rustdoc_placeholders() {
        let t = text(&Registry::standard());
        let bad: Vec<&str> = t
            .lines()
            .filter(|l| l.contains("[`") || l.contains("`]") || l.contains("DEFAULT_"))
            .collect();
        assert!(
            bad.is_empty(),
            "{} lines with placeholders:\n{}",
            bad.len(),
            bad.join("\n")
        );
    }

    #[test]
    fn open_bounds_and_list_items_show_their_range() {
        let t = text(&Registry::standard());
        let line = |key: &str| {
            t.lines()
                .find(|l| l.trim_start().starts_with(&format!("{key}:")))
                .unwrap_or_else(|| panic!("no {key} in the listing"))
                .to_string()
        };
        assert!(line("static_strength_mpa").contains("(0.0 .. 1000.0]"));
        assert!(line("rule_cut").contains("[0.0 .. 0.9]"));
    }
}
