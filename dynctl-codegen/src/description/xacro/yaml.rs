//! `xacro.load_yaml(file)`: a YAML document as a xacro value (mappings as dictionaries with
//! attribute access, sequences as lists, scalars as Python's YAML loader types them), with
//! xacro's unit tags (`!degrees 90`, `!millimeters 12.5`: an expression times the unit, in
//! radians or metres).

use super::eval::{eval, Env};
use super::expr;
use super::value::{float_repr, Value};
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::borrow::Cow;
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

/// xacro's YAML unit tags and what each multiplies its value by.
const UNITS: &[(&str, f64)] = &[
    ("!radians", 1.0),
    ("!degrees", std::f64::consts::PI / 180.0),
    ("!meters", 1.0),
    ("!millimeters", 0.001),
    ("!foot", 0.3048),
    ("!inches", 0.0254),
];

/// The names a unit tag's expression sees: the global constants and functions only.
struct Globals;

impl Env for Globals {
    fn property(&mut self, _: &str) -> Result<Option<Value>, String> {
        Ok(None)
    }
    fn load_yaml(&mut self, _: &str) -> Result<Value, String> {
        Err("load_yaml() in a YAML unit tag".into())
    }
    fn arg(&mut self, _: &str) -> Result<Value, String> {
        Err("arg() in a YAML unit tag".into())
    }
    fn max_len(&self) -> usize {
        1 << 10
    }
}

/// `text` with each unit-tagged scalar (up to the end of its line, a `,`, `]`, `}` or `#`)
/// replaced by its value in the base unit.
fn apply_units(text: &str) -> Result<Cow<'_, str>, String> {
    let tagged = |s: &str| {
        UNITS
            .iter()
            .filter_map(|&(tag, f)| {
                let k = s.find(tag)?;
                let next = s[k + tag.len()..].chars().next();
                next.is_some_and(char::is_whitespace).then_some((k, tag, f))
            })
            .min_by_key(|&(k, _, _)| k)
    };
    if tagged(text).is_none() {
        return Ok(Cow::Borrowed(text));
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some((k, tag, factor)) = tagged(rest) {
        out.push_str(&rest[..k]);
        let after = &rest[k + tag.len()..];
        let end = after
            .find([',', ']', '}', '#', '\n', '\r'])
            .unwrap_or(after.len());
        let source = after[..end].trim();
        let value = expr::parse(source)
            .and_then(|e| eval(&e, &mut Globals))
            .and_then(|v| {
                v.as_f64()
                    .ok_or_else(|| format!("a {} where a number was expected", v.type_name()))
            })
            .map_err(|e| format!("`{tag} {source}`: {e}"))?;
        // Blanks around the number keep a following comment a comment.
        out.push(' ');
        out.push_str(&float_repr(value * factor));
        out.push(' ');
        rest = &after[end..];
    }
    out.push_str(rest);
    Ok(Cow::Owned(out))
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
    let text = apply_units(text)?;
    serde_saphyr::from_str_with_options::<Yaml>(&text, options)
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

    #[test]
    fn unit_tags_convert_to_radians_and_metres() {
        let v = parse(
            "a: !degrees 90\nb: [!millimeters 2 * 5, !inches 1]\nc: !radians pi / 4 # rad\n",
            100,
            10,
            1000,
        )
        .unwrap();
        let Value::Dict(d) = v else { panic!("{v:?}") };
        assert_eq!(d[0].1, Value::Float(std::f64::consts::FRAC_PI_2));
        let Value::List(b) = &d[1].1 else { panic!() };
        assert_eq!(b[0], Value::Float(0.01));
        assert_eq!(b[1], Value::Float(0.0254));
        assert_eq!(d[2].1, Value::Float(std::f64::consts::FRAC_PI_4));
        assert!(parse("a: !degrees x\n", 100, 10, 1000)
            .unwrap_err()
            .contains("!degrees x"));
    }
}
