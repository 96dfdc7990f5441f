//! The schema and the check agree, for every stage kind: the default params
//! pass, and every number the params' JSON Schema bounds is refused just
//! outside its range with an issue naming that key, and accepted at an
//! inclusive bound (save the few rules that bound one field by another).
//! Tables that are absent by default (`Option`s) are filled with their own
//! defaults so their ranges are tried too.

use std::sync::Arc;

use frostrock::adapters::Registry;
use frostrock::stage::Stage;
use serde_json::{json, Value};

/// Keys whose own bound is refused because a rule ties them to another
/// field at its default: (stage kind, the rule, the keys it ties).
const TIED: &[(&str, &str, &[&str])] = &[
    (
        "shpb.import",
        "on the bar",
        &[
            "incident_gauge_to_specimen_mm",
            "transmission_gauge_to_specimen_mm",
        ],
    ),
    (
        "shpb.process",
        "below modulus_hi_fraction",
        &["modulus_lo_fraction"],
    ),
    (
        "shpb.process",
        "above modulus_lo_fraction",
        &["modulus_hi_fraction"],
    ),
    (
        "shpb.impact",
        "at most gun.max_pressure_mpa",
        &["gas_pressure_mpa"],
    ),
    (
        "shpb.impact",
        "at least gas_pressure_mpa",
        &["gun.max_pressure_mpa"],
    ),
    (
        "shpb.impact",
        "longer than its gauge distance",
        &["incident_bar.length_mm", "transmission_bar.length_mm"],
    ),
    (
        "shpb.impact",
        "inside the bar",
        &[
            "incident_bar.gauge_to_specimen_mm",
            "transmission_bar.gauge_to_specimen_mm",
        ],
    ),
    (
        "shpb.impact",
        "at most the incident bar's",
        &["pulse_shaper.diameter_mm"],
    ),
    (
        "shpb.impact",
        "the peak rule",
        &[
            "specimen.modulus_gpa",
            "specimen.strength_mpa",
            "specimen.strain_at_peak",
        ],
    ),
    ("pore.invert", "below t2_max_ms", &["t2_min_ms"]),
    (
        "pore.freeze",
        "at most the premelting max_nm",
        &["film.min_nm"],
    ),
    (
        "pore.freeze",
        "at least the premelting min_nm",
        &["film.max_nm"],
    ),
    (
        "pore.freeze",
        "holds the water content given",
        &["rock.porosity"],
    ),
    (
        "dem.pack",
        "resolved by the particles",
        &["radius_mm", "height_mm", "radius_scale"],
    ),
    (
        "dem.pack",
        "min ≤ max",
        &["rock_radii_mm[0]", "water_radii_mm[0]"],
    ),
    (
        "dem.pack",
        "min ≤ max, resolved by the particles",
        &["rock_radii_mm[1]", "water_radii_mm[1]"],
    ),
    (
        "dem.freeze",
        "no ice above 0 °C",
        &[
            "path[0].ice_fraction",
            "path[2].temperature_c",
            "path[3].temperature_c",
        ],
    ),
    (
        "blast.advise",
        "low ≤ high",
        &[
            "rule_cut[0]",
            "rule_cut[1]",
            "rule_raise[0]",
            "rule_raise[1]",
        ],
    ),
    (
        "study.summary",
        "low ≤ high",
        &[
            "targets.incident_energy_j[0]",
            "targets.incident_energy_j[1]",
            "targets.rule_cut_percent[0]",
            "targets.rule_cut_percent[1]",
            "targets.rule_raise_percent[0]",
            "targets.rule_raise_percent[1]",
        ],
    ),
];

/// Params that take the enum variants (and the tables) the defaults do not.
const VARIANTS: &[(&str, &str)] = &[
    ("pore.freeze", r#"{"film": {"law": "anderson_tice"}}"#),
    (
        "pore.freeze",
        r#"{"pore_sizes": {"kind": "from_t2", "relaxivity_um_s": 10, "t2_bulk_s": 2}}"#,
    ),
    ("pore.freeze", r#"{"water": {"degree_of_saturation": 0.5}}"#),
    ("pore.freeze", r#"{"water": {"gravimetric_content": 0.01}}"#),
    ("pore.freeze", r#"{"water": {"volumetric_content": 0.05}}"#),
    (
        "pore.freeze",
        r#"{"surface": {"clay_fraction": 0.1, "clay_mineral": "illite"}}"#,
    ),
    (
        "dem.pack",
        r#"{"material": {"water_weakening": {"law": {"law": "exponential", "rate": 5}}}}"#,
    ),
];

fn resolve<'a>(s: &'a Value, root: &'a Value) -> &'a Value {
    let mut s = s;
    while let Some(t) = s
        .get("$ref")
        .and_then(Value::as_str)
        .and_then(|r| r.strip_prefix("#/$defs/"))
        .and_then(|n| root.get("$defs")?.get(n))
    {
        s = t;
    }
    s
}

/// The branch of `s` that `value` takes: the non-null one of an `Option`,
/// the variant of a tagged enum whose tag (or key) `value` has; else `s`.
fn branch<'a>(s: &'a Value, root: &'a Value, value: &Value) -> &'a Value {
    let s = resolve(s, root);
    let Some(bs) = s
        .get("anyOf")
        .or_else(|| s.get("oneOf"))
        .and_then(Value::as_array)
    else {
        return s;
    };
    let takes = |b: &Value| {
        if b.get("type") == Some(&json!("null")) {
            return false;
        }
        let Some(m) = value.as_object() else {
            return true;
        };
        let consts = b
            .get("properties")
            .and_then(Value::as_object)
            .is_none_or(|p| {
                p.iter().all(|(k, ps)| {
                    let ps = resolve(ps, root);
                    ps.get("const").is_none_or(|c| m.get(k) == Some(c))
                })
            });
        let required = b.get("required").and_then(Value::as_array).is_none_or(|r| {
            r.iter()
                .filter_map(Value::as_str)
                .all(|k| m.contains_key(k))
        });
        consts && required
    };
    bs.iter()
        .map(|b| resolve(b, root))
        .find(|b| takes(b))
        .map_or(s, |b| branch(b, root, value))
}

/// A bound of a number: its value and whether it is exclusive.
type Bound = Option<(f64, bool)>;

/// One bounded number: its key (dotted, `[i]` for list items), path
/// segments, bounds and whether it is an integer.
struct Leaf {
    key: String,
    path: Vec<String>,
    min: Bound,
    max: Bound,
    integer: bool,
}

fn bounds(s: &Value) -> (Bound, Bound) {
    let n = |k: &str| s.get(k).and_then(Value::as_f64);
    (
        n("minimum")
            .map(|v| (v, false))
            .or(n("exclusiveMinimum").map(|v| (v, true))),
        n("maximum")
            .map(|v| (v, false))
            .or(n("exclusiveMaximum").map(|v| (v, true))),
    )
}

fn is_integer(s: &Value) -> bool {
    match s.get("type") {
        Some(Value::String(t)) => t == "integer",
        Some(Value::Array(t)) => t.contains(&json!("integer")),
        _ => false,
    }
}

/// An absent (null) value whose schema allows more: an `Option`.
struct Absent {
    key: String,
    path: Vec<String>,
    fill: Value,
}

/// The bounded numbers of `value`, walked beside `schema`, and the absent
/// values with what to fill them with (a table's defaults, or a number in
/// its range).
fn walk(
    value: &Value,
    schema: &Value,
    root: &Value,
    key: &str,
    path: &mut Vec<String>,
    out: &mut Vec<Leaf>,
    absent: &mut Vec<Absent>,
) {
    let s = branch(schema, root, value);
    let (min, max) = bounds(s);
    if value.is_null() {
        let fill = if s.get("properties").is_some() {
            Some(json!({}))
        } else {
            min.or(max).map(|(b, open)| match (is_integer(s), open) {
                (true, _) => json!(b as i64 + i64::from(open)),
                (false, true) => json!(b + 1e-3),
                (false, false) => json!(b),
            })
        };
        if let Some(fill) = fill {
            absent.push(Absent {
                key: key.to_string(),
                path: path.clone(),
                fill,
            });
        }
        return;
    }
    if (min.is_some() || max.is_some()) && s.get("items").is_none() {
        out.push(Leaf {
            key: key.to_string(),
            path: path.clone(),
            min,
            max,
            integer: is_integer(s),
        });
        return;
    }
    match value {
        Value::Object(m) => {
            let Some(props) = s.get("properties").and_then(Value::as_object) else {
                return;
            };
            for (k, sub) in props {
                let v = m.get(k).unwrap_or(&Value::Null);
                let sub_key = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                path.push(k.clone());
                walk(v, sub, root, &sub_key, path, out, absent);
                path.pop();
            }
        }
        Value::Array(items) => {
            let Some(each) = s.get("items") else { return };
            for (i, v) in items.iter().enumerate() {
                path.push(i.to_string());
                walk(v, each, root, &format!("{key}[{i}]"), path, out, absent);
                path.pop();
            }
        }
        _ => {}
    }
}

fn get<'a>(v: &'a Value, path: &[String]) -> &'a Value {
    path.iter().fold(v, |cur, p| match cur {
        Value::Array(a) => &a[p.parse::<usize>().unwrap()],
        _ => &cur[p.as_str()],
    })
}

fn schema_at<'a>(schema: &'a Value, root: &'a Value, path: &[String]) -> &'a Value {
    path.iter().fold(schema, |s, p| {
        let s = branch(s, root, &Value::Null);
        match p.parse::<usize>() {
            Ok(_) => &s["items"],
            Err(_) => &s["properties"][p.as_str()],
        }
    })
}

fn set(v: &mut Value, path: &[String], x: Value) {
    let mut cur = v;
    for p in path {
        cur = match cur {
            Value::Object(m) => m.entry(p.clone()).or_insert(Value::Null),
            Value::Array(a) => &mut a[p.parse::<usize>().unwrap()],
            _ => panic!("no {p}"),
        };
    }
    *cur = x;
}

/// Params that pass, each with the bounded numbers to try: the defaults,
/// and the defaults with one absent value filled (the fills that a rule
/// refuses alone, e.g. a clay fraction without its mineral, are said).
fn bases(stage: &Arc<dyn Stage>, start: &Value) -> Vec<(Value, Vec<Leaf>)> {
    let mut raw = start.clone();
    let checked = loop {
        match stage.check(&raw) {
            Ok(c) => break c,
            // A file the node reads has no default: name one.
            Err(e) if e.message.contains("must name the file") => {
                raw[e.path.join(".")] = json!("data.csv");
            }
            Err(e) => panic!("{}: the default params fail: {e:?}", stage.kind()),
        }
    };
    let schema = stage.params_schema();
    let value = checked.canonical;
    let (mut leaves, mut absent) = (Vec::new(), Vec::new());
    walk(
        &value,
        &schema,
        &schema,
        "",
        &mut vec![],
        &mut leaves,
        &mut absent,
    );
    let mut out = vec![(value.clone(), leaves)];
    for a in absent {
        let mut v = value.clone();
        set(&mut v, &a.path, a.fill);
        match stage.check(&v) {
            Ok(c) => {
                let (mut leaves, mut more) = (Vec::new(), Vec::new());
                let sub = schema_at(&schema, &schema, &a.path);
                walk(
                    get(&c.canonical, &a.path),
                    sub,
                    &schema,
                    &a.key,
                    &mut a.path.clone(),
                    &mut leaves,
                    &mut more,
                );
                out.push((c.canonical, leaves));
            }
            Err(e) => eprintln!(
                "{}: {} not tried ({:?}: {})",
                stage.kind(),
                a.key,
                e.path,
                e.message
            ),
        }
    }
    out
}

fn outside(leaf: &Leaf) -> Vec<Value> {
    let mut v = Vec::new();
    let step = |x: f64, up: bool| {
        if leaf.integer {
            json!(if up { x as i64 + 1 } else { x as i64 - 1 })
        } else if up {
            json!(x.next_up())
        } else {
            json!(x.next_down())
        }
    };
    if let Some((m, open)) = leaf.min {
        v.push(if open { json!(m) } else { step(m, false) });
    }
    if let Some((m, open)) = leaf.max {
        v.push(if open { json!(m) } else { step(m, true) });
    }
    v
}

#[test]
fn every_schema_range_is_the_check() {
    let registry = Registry::standard();
    let mut problems = Vec::new();
    let mut tried = 0;
    for stage in registry.all() {
        let starts = VARIANTS
            .iter()
            .filter(|(k, _)| *k == stage.kind())
            .map(|(_, v)| serde_json::from_str::<Value>(v).unwrap());
        for start in std::iter::once(json!({})).chain(starts) {
            for (value, leaves) in bases(stage, &start) {
                for leaf in &leaves {
                    for x in outside(leaf) {
                        tried += 1;
                        let mut v = value.clone();
                        set(&mut v, &leaf.path, x.clone());
                        match stage.check(&v) {
                            Ok(_) => {
                                problems.push(format!("{} {} = {x} passes", stage.kind(), leaf.key))
                            }
                            Err(e) if e.path != leaf.path => problems.push(format!(
                                "{} {} = {x} is refused naming {:?}: {}",
                                stage.kind(),
                                leaf.key,
                                e.path,
                                e.message
                            )),
                            Err(_) => {}
                        }
                    }
                    for (b, open) in [leaf.min, leaf.max].into_iter().flatten() {
                        let tied = TIED.iter().any(|(k, _, keys)| {
                            *k == stage.kind() && keys.contains(&leaf.key.as_str())
                        });
                        if open || tied {
                            continue;
                        }
                        let mut v = value.clone();
                        set(
                            &mut v,
                            &leaf.path,
                            if leaf.integer {
                                json!(b as i64)
                            } else {
                                json!(b)
                            },
                        );
                        if let Err(e) = stage.check(&v) {
                            problems.push(format!(
                                "{} {} = {b} (a bound) is refused: {:?} {}",
                                stage.kind(),
                                leaf.key,
                                e.path,
                                e.message
                            ));
                        }
                    }
                }
            }
        }
    }
    assert!(tried > 300, "only {tried} values tried");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn a_refusal_names_the_allowed_range() {
    let registry = Registry::standard();
    let ucs = registry.get("dem.ucs").unwrap();
    let e = ucs
        .check(&json!({ "quasi_static_tolerance": 2.0 }))
        .unwrap_err();
    assert_eq!(e.path, ["quasi_static_tolerance"]);
    assert_eq!(e.message, "must be in [1e-6, 1], got 2");
    let freeze = registry.get("dem.freeze").unwrap();
    let e = freeze
        .check(&json!({ "path": [{ "temperature_c": -10.0, "ice_fraction": 1.5 }] }))
        .unwrap_err();
    assert_eq!(e.path, ["path", "0", "ice_fraction"]);
    assert_eq!(e.message, "must be in [0, 1], got 1.5");
}
