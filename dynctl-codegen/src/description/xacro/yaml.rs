//! `xacro.load_yaml(file)`: a YAML document as a xacro value (mappings as dictionaries with
//! attribute access, sequences as lists, scalars as Python's YAML loader types them).

use super::value::Value;
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::rc::Rc;

/// A YAML value read into a xacro [`Value`].
struct Yaml(Value);

impl<'de> Deserialize<'de> for Yaml {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(YamlVisitor).map(Yaml)
    }
}

struct YamlVisitor;

impl<'de> Visitor<'de> for YamlVisitor {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        i64::try_from(v)
            .map(Value::Int)
            .map_err(|_| E::custom(format!("integer {v} does not fit in 64 bits")))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Ok(Value::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::str(v))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::str(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::None)
    }
    fn visit_none<E: de::Error>(self) -> Result<Value, E> {
        Ok(Value::None)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        Yaml::deserialize(d).map(|y| y.0)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(Yaml(v)) = seq.next_element()? {
            items.push(v);
        }
        Ok(Value::List(Rc::new(items)))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some((Yaml(k), Yaml(v))) = map.next_entry()? {
            items.push((k, v));
        }
        Ok(Value::Dict(Rc::new(items)))
    }
}

/// Parses `text` (at most `max_nodes` nodes, `max_depth` deep, `max_bytes` long).
pub(super) fn parse(
    text: &str,
    max_nodes: usize,
    max_depth: usize,
    max_bytes: usize,
) -> Result<Value, String> {
    let mut budget = serde_saphyr::Budget::default();
    budget.max_nodes = max_nodes;
    budget.max_depth = max_depth;
    // An event opens or closes a collection or is a scalar: at most two per node.
    budget.max_events = max_nodes.saturating_mul(2).max(budget.max_events);
    budget.max_total_scalar_bytes = max_bytes;
    budget.max_reader_input_bytes = Some(max_bytes);
    let mut options = serde_saphyr::Options::default();
    options.budget = Some(budget);
    serde_saphyr::from_str_with_options::<Yaml>(text, options)
        .map(|y| y.0)
        .map_err(|e| {
            use serde_saphyr::MessageFormatter;
            serde_saphyr::DefaultMessageFormatter
                .format_message(e.without_snippet())
                .into_owned()
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mappings_lists_and_scalars_read_as_python_types() {
        let v = parse("a:\n  b: 1\n  c: [0.5, x, true]\nd: ~\n", 100, 10, 1000).unwrap();
        let Value::Dict(d) = v else { panic!("{v:?}") };
        assert_eq!(d[0].0, Value::str("a"));
        let Value::Dict(a) = &d[0].1 else { panic!() };
        assert_eq!(a[0].1, Value::Int(1));
        assert_eq!(
            a[1].1,
            Value::List(Rc::new(vec![
                Value::Float(0.5),
                Value::str("x"),
                Value::Bool(true)
            ]))
        );
        assert_eq!(d[1].1, Value::None);
    }
}
