//! The range check read from the schema: walk a serialised params value
//! ([`Node`]) beside its type's JSON Schema and reject every number outside
//! the schema's `minimum`/`maximum`/`exclusiveMinimum`/`exclusiveMaximum`,
//! every NaN or infinity, and every string outside an `enum`, naming the
//! key. It follows `$ref`, `allOf`, the matching branch of `anyOf`/`oneOf`
//! (an `Option`, a tagged enum), nested tables, maps and lists.

use serde_json::Value;

use crate::error::{key, ParamError};
use crate::tree::Node;

/// Check `node` against `schema` (a root schema with its `$defs`); keys are
/// named below the table `at`.
pub fn check(node: &Node, schema: &Value, at: &str) -> Result<(), ParamError> {
    Walker { root: schema }.walk(node, schema, at)
}

struct Walker<'a> {
    root: &'a Value,
}

/// The bounds a schema puts on a number.
#[derive(Default)]
struct Bounds {
    min: Option<(f64, bool)>,
    max: Option<(f64, bool)>,
}

impl Bounds {
    fn of(s: &Value) -> Bounds {
        let num = |k: &str| s.get(k).and_then(Value::as_f64);
        Bounds {
            min: num("minimum")
                .map(|v| (v, false))
                .or(num("exclusiveMinimum").map(|v| (v, true))),
            max: num("maximum")
                .map(|v| (v, false))
                .or(num("exclusiveMaximum").map(|v| (v, true))),
        }
    }
    fn is_some(&self) -> bool {
        self.min.is_some() || self.max.is_some()
    }
    fn admits(&self, v: f64) -> bool {
        let lo = self
            .min
            .is_none_or(|(m, open)| if open { v > m } else { v >= m });
        let hi = self
            .max
            .is_none_or(|(m, open)| if open { v < m } else { v <= m });
        v.is_finite() && lo && hi
    }
    /// `in [a, b]`, `in (a, b]`, `≥ a`, `< b`, ...
    fn describe(&self) -> String {
        match (self.min, self.max) {
            (Some((a, ao)), Some((b, bo))) => format!(
                "in {}{}, {}{}",
                if ao { "(" } else { "[" },
                number(a),
                number(b),
                if bo { ")" } else { "]" }
            ),
            (Some((a, ao)), None) => format!("{} {}", if ao { ">" } else { "≥" }, number(a)),
            (None, Some((b, bo))) => format!("{} {}", if bo { "<" } else { "≤" }, number(b)),
            (None, None) => String::new(),
        }
    }
}

/// A number as a message shows it: plain, or in exponent form when very
/// large or small (`1e6`, `1e-12`).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn shown(n: &Node) -> String {
    match n {
        Node::Int(i) => i.to_string(),
        Node::Float(f) => number(*f),
        Node::Str(s) => format!("{s:?}"),
        other => format!("{other:?}"),
    }
}

fn type_matches(s: &Value, n: &Node) -> bool {
    let name = match n {
        Node::Null => "null",
        Node::Bool(_) => "boolean",
        Node::Int(_) => "integer",
        Node::Float(_) => "number",
        Node::Str(_) => "string",
        Node::List(_) => "array",
        Node::Map(_) => "object",
    };
    let ok = |t: &str| t == name || (t == "number" && name == "integer");
    match s.get("type") {
        Some(Value::String(t)) => ok(t),
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).any(ok),
        _ => true,
    }
}

fn equals(v: &Value, n: &Node) -> bool {
    match (v, n) {
        (Value::String(a), Node::Str(b)) => a == b,
        (Value::Bool(a), Node::Bool(b)) => a == b,
        (Value::Null, Node::Null) => true,
        (Value::Number(a), Node::Int(b)) => a.as_f64() == Some(*b as f64),
        (Value::Number(a), Node::Float(b)) => a.as_f64() == Some(*b),
        _ => false,
    }
}

impl<'a> Walker<'a> {
    fn resolve(&self, mut s: &'a Value) -> &'a Value {
        for _ in 0..32 {
            let target = s
                .get("$ref")
                .and_then(Value::as_str)
                .and_then(|r| r.strip_prefix("#/$defs/"))
                .and_then(|name| self.root.get("$defs")?.get(name));
            match target {
                Some(t) => s = t,
                None => break,
            }
        }
        s
    }

    fn branches(s: &'a Value) -> impl Iterator<Item = &'a Value> {
        ["anyOf", "oneOf"]
            .into_iter()
            .filter_map(move |k| s.get(k).and_then(Value::as_array))
            .flatten()
    }

    /// Whether `n` has the shape of `s`: its type, its constants, the tag
    /// and key set of an object (enough to tell an enum's variants apart).
    fn matches(&self, n: &Node, s: &'a Value) -> bool {
        let s = self.resolve(s);
        if !type_matches(s, n) {
            return false;
        }
        if let Some(c) = s.get("const") {
            if !equals(c, n) {
                return false;
            }
        }
        if let Some(e) = s.get("enum").and_then(Value::as_array) {
            if !e.iter().any(|v| equals(v, n)) {
                return false;
            }
        }
        if let Node::Map(entries) = n {
            let props = s.get("properties").and_then(Value::as_object);
            let has = |k: &str| entries.iter().any(|(key, _)| key == k);
            let required = s.get("required").and_then(Value::as_array);
            if required.is_some_and(|r| r.iter().filter_map(Value::as_str).any(|k| !has(k))) {
                return false;
            }
            if s.get("additionalProperties") == Some(&Value::Bool(false))
                && entries
                    .iter()
                    .any(|(k, _)| props.is_none_or(|p| !p.contains_key(k)))
            {
                return false;
            }
            for (k, v) in entries {
                let Some(p) = props.and_then(|p| p.get(k)).map(|p| self.resolve(p)) else {
                    continue;
                };
                if (p.get("const").is_some() || p.get("enum").is_some()) && !self.matches(v, p) {
                    return false;
                }
            }
        }
        let mut alternatives = Self::branches(s).peekable();
        alternatives.peek().is_none() || alternatives.any(|b| self.matches(n, b))
    }

    fn walk(&self, n: &Node, schema: &'a Value, at: &str) -> Result<(), ParamError> {
        let s = self.resolve(schema);
        self.check_here(n, s, at)?;
        if let Some(all) = s.get("allOf").and_then(Value::as_array) {
            for sub in all {
                self.walk(n, sub, at)?;
            }
        }
        if let Some(b) = Self::branches(s).find(|b| self.matches(n, b)) {
            self.walk(n, b, at)?;
        }
        match n {
            Node::Map(entries) => {
                let props = s.get("properties").and_then(Value::as_object);
                let rest = s.get("additionalProperties").filter(|v| v.is_object());
                for (k, v) in entries {
                    if let Some(sub) = props.and_then(|p| p.get(k)).or(rest) {
                        self.walk(v, sub, &key(at, k))?;
                    }
                }
            }
            Node::List(items) => {
                let each = s.get("items").filter(|v| v.is_object());
                let fixed = s.get("prefixItems").and_then(Value::as_array);
                for (i, v) in items.iter().enumerate() {
                    if let Some(sub) = fixed.and_then(|f| f.get(i)).or(each) {
                        self.walk(v, sub, &format!("{at}[{i}]"))?;
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The checks of one schema level on one value.
    fn check_here(&self, n: &Node, s: &'a Value, at: &str) -> Result<(), ParamError> {
        let value = match n {
            Node::Int(i) => *i as f64,
            Node::Float(f) => *f,
            Node::Str(_) => {
                let allowed = s.get("enum").and_then(Value::as_array);
                return match allowed {
                    Some(e) if !e.iter().any(|v| equals(v, n)) => Err(ParamError::new(
                        at,
                        format!(
                            "must be one of {}, got {}",
                            e.iter()
                                .map(Value::to_string)
                                .collect::<Vec<_>>()
                                .join(", "),
                            shown(n)
                        ),
                    )),
                    _ => Ok(()),
                };
            }
            _ => return Ok(()),
        };
        let mut bounds = Bounds::of(s);
        if !value.is_finite() && !bounds.is_some() {
            // Say the range of the number branch, if the bounds sit there.
            bounds = Self::branches(s)
                .map(|b| Bounds::of(self.resolve(b)))
                .find(Bounds::is_some)
                .unwrap_or_default();
        }
        if bounds.admits(value) {
            return Ok(());
        }
        let range = bounds.describe();
        let message = match (value.is_finite(), range.is_empty()) {
            (true, _) => format!("must be {range}, got {}", shown(n)),
            (false, true) => format!("must be a finite number, got {}", shown(n)),
            (false, false) => format!("must be a finite number {range}, got {}", shown(n)),
        };
        Err(ParamError::new(at, message))
    }
}
