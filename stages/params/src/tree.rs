//! [`Node`]: a params value as serde writes it, shaped as its JSON (so the
//! JSON Schema applies) but keeping what JSON loses: a NaN or an infinity
//! stays a float (`serde_json` would write `null`, and `Some(NaN)` would
//! then read as `None`).

use serde::ser::{self, Serialize};

/// One serialised value.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `None`, `()` or a unit struct.
    Null,
    /// A bool.
    Bool(bool),
    /// An integer.
    Int(i128),
    /// A float, finite or not.
    Float(f64),
    /// A string, a char or a unit variant's name.
    Str(String),
    /// A sequence, tuple or fixed-size array.
    List(Vec<Node>),
    /// A struct or map, in serialisation order.
    Map(Vec<(String, Node)>),
}

/// Serialise `value` to a [`Node`].
pub fn to_node<T: Serialize + ?Sized>(value: &T) -> Result<Node, Error> {
    value.serialize(NodeSerializer)
}

/// Why a value could not be serialised.
#[derive(Debug, Clone, PartialEq)]
pub struct Error(String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl ser::Error for Error {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

struct NodeSerializer;

/// A list being written (sequences, tuples; a variant's list under its name).
pub struct ListWriter {
    items: Vec<Node>,
    variant: Option<&'static str>,
}

/// A map or struct being written (a variant's fields under its name).
pub struct MapWriter {
    entries: Vec<(String, Node)>,
    next_key: Option<String>,
    variant: Option<&'static str>,
}

fn tagged(variant: Option<&'static str>, inner: Node) -> Node {
    match variant {
        Some(v) => Node::Map(vec![(v.to_string(), inner)]),
        None => inner,
    }
}

macro_rules! ints {
    ($($f:ident: $t:ty),*) => {
        $(fn $f(self, v: $t) -> Result<Node, Error> {
            Ok(Node::Int(v as i128))
        })*
    };
}

impl ser::Serializer for NodeSerializer {
    type Ok = Node;
    type Error = Error;
    type SerializeSeq = ListWriter;
    type SerializeTuple = ListWriter;
    type SerializeTupleStruct = ListWriter;
    type SerializeTupleVariant = ListWriter;
    type SerializeMap = MapWriter;
    type SerializeStruct = MapWriter;
    type SerializeStructVariant = MapWriter;

    ints!(serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
          serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64);

    fn serialize_bool(self, v: bool) -> Result<Node, Error> {
        Ok(Node::Bool(v))
    }
    fn serialize_i128(self, v: i128) -> Result<Node, Error> {
        Ok(Node::Int(v))
    }
    fn serialize_u128(self, v: u128) -> Result<Node, Error> {
        i128::try_from(v)
            .map(Node::Int)
            .map_err(|_| Error(format!("integer {v} is too large")))
    }
    fn serialize_f32(self, v: f32) -> Result<Node, Error> {
        Ok(Node::Float(v as f64))
    }
    fn serialize_f64(self, v: f64) -> Result<Node, Error> {
        Ok(Node::Float(v))
    }
    fn serialize_char(self, v: char) -> Result<Node, Error> {
        Ok(Node::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Node, Error> {
        Ok(Node::Str(v.to_string()))
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<Node, Error> {
        Ok(Node::List(
            v.iter().map(|b| Node::Int(*b as i128)).collect(),
        ))
    }
    fn serialize_none(self) -> Result<Node, Error> {
        Ok(Node::Null)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<Node, Error> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Node, Error> {
        Ok(Node::Null)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Node, Error> {
        Ok(Node::Null)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        v: &'static str,
    ) -> Result<Node, Error> {
        Ok(Node::Str(v.to_string()))
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Node, Error> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<Node, Error> {
        Ok(tagged(Some(variant), v.serialize(self)?))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<ListWriter, Error> {
        Ok(ListWriter {
            items: Vec::with_capacity(len.unwrap_or(0)),
            variant: None,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<ListWriter, Error> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<ListWriter, Error> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<ListWriter, Error> {
        Ok(ListWriter {
            items: Vec::with_capacity(len),
            variant: Some(variant),
        })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<MapWriter, Error> {
        Ok(MapWriter {
            entries: Vec::new(),
            next_key: None,
            variant: None,
        })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<MapWriter, Error> {
        self.serialize_map(None)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        _: usize,
    ) -> Result<MapWriter, Error> {
        Ok(MapWriter {
            entries: Vec::new(),
            next_key: None,
            variant: Some(variant),
        })
    }
}

impl ListWriter {
    fn push<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        self.items.push(v.serialize(NodeSerializer)?);
        Ok(())
    }
    fn finish(self) -> Result<Node, Error> {
        Ok(tagged(self.variant, Node::List(self.items)))
    }
}

macro_rules! list_impl {
    ($($tr:ident: $m:ident),*) => {
        $(impl ser::$tr for ListWriter {
            type Ok = Node;
            type Error = Error;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
                self.push(v)
            }
            fn end(self) -> Result<Node, Error> {
                self.finish()
            }
        })*
    };
}

list_impl!(SerializeSeq: serialize_element, SerializeTuple: serialize_element,
           SerializeTupleStruct: serialize_field, SerializeTupleVariant: serialize_field);

impl MapWriter {
    fn field<T: Serialize + ?Sized>(&mut self, k: &str, v: &T) -> Result<(), Error> {
        self.entries
            .push((k.to_string(), v.serialize(NodeSerializer)?));
        Ok(())
    }
    fn finish(self) -> Result<Node, Error> {
        Ok(tagged(self.variant, Node::Map(self.entries)))
    }
}

impl ser::SerializeMap for MapWriter {
    type Ok = Node;
    type Error = Error;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Error> {
        self.next_key = Some(match k.serialize(NodeSerializer)? {
            Node::Str(s) => s,
            Node::Int(i) => i.to_string(),
            Node::Bool(b) => b.to_string(),
            other => return Err(Error(format!("a map key must be a string, got {other:?}"))),
        });
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Error> {
        let k = self
            .next_key
            .take()
            .ok_or_else(|| Error("a map value without its key".into()))?;
        self.field(&k, v)
    }
    fn end(self) -> Result<Node, Error> {
        self.finish()
    }
}

macro_rules! struct_impl {
    ($($tr:ident),*) => {
        $(impl ser::$tr for MapWriter {
            type Ok = Node;
            type Error = Error;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, k: &'static str, v: &T) -> Result<(), Error> {
                self.field(k, v)
            }
            fn end(self) -> Result<Node, Error> {
                self.finish()
            }
        })*
    };
}

struct_impl!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    #[serde(rename_all = "snake_case")]
    enum E {
        Unit,
        New(f64),
        Rec { a: u8 },
    }

    #[derive(Serialize)]
    struct S {
        x: f64,
        maybe: Option<f64>,
        list: [f64; 2],
        e: Vec<E>,
    }

    #[test]
    fn a_nan_stays_a_float_and_shapes_follow_json() {
        let s = S {
            x: f64::NAN,
            maybe: Some(f64::INFINITY),
            list: [1.0, 2.0],
            e: vec![E::Unit, E::New(0.5), E::Rec { a: 3 }],
        };
        let Node::Map(m) = to_node(&s).unwrap() else {
            panic!()
        };
        assert!(matches!(m[0].1, Node::Float(x) if x.is_nan()));
        assert_eq!(m[1].1, Node::Float(f64::INFINITY));
        assert_eq!(m[2].1, Node::List(vec![Node::Float(1.0), Node::Float(2.0)]));
        let Node::List(e) = &m[3].1 else { panic!() };
        assert_eq!(e[0], Node::Str("unit".into()));
        assert_eq!(e[1], Node::Map(vec![("new".into(), Node::Float(0.5))]));
        assert_eq!(
            e[2],
            Node::Map(vec![(
                "rec".into(),
                Node::Map(vec![("a".into(), Node::Int(3))])
            )])
        );
    }
}
