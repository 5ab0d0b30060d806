//! The values of xacro expressions, with Python's semantics: integers, floats, booleans,
//! strings, `None`, lists and dictionaries (from `load_yaml`), and how `str()` prints each.

use std::fmt::{self, Write as _};
use std::rc::Rc;

/// A value of a xacro expression (Python's types, as far as descriptions use them).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
    /// Python's `None` (and YAML's null).
    None,
    /// `True` / `False`.
    Bool(bool),
    /// An integer (Python's are unbounded; an overflow of 64 bits is an error here).
    Int(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(Rc<str>),
    /// A list (or tuple).
    List(Rc<Vec<Value>>),
    /// A dictionary, in insertion order (YAML mappings).
    Dict(Rc<Vec<(Value, Value)>>),
    /// A function of the global namespace (`sin`, `radians`, `xacro.load_yaml`, …).
    Func(&'static str),
    /// A namespace of functions and constants (`math`, `python`, `xacro`).
    Module(&'static str),
}

impl Value {
    /// A string value.
    pub(super) fn str(s: impl Into<Rc<str>>) -> Value {
        Value::Str(s.into())
    }

    /// Python's name of the value's type, for messages.
    pub(super) fn type_name(&self) -> &'static str {
        match self {
            Value::None => "NoneType",
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Str(_) => "str",
            Value::List(_) => "list",
            Value::Dict(_) => "dict",
            Value::Func(_) => "function",
            Value::Module(_) => "module",
        }
    }

    /// Python's truth value.
    pub(super) fn truthy(&self) -> bool {
        match self {
            Value::None => false,
            Value::Bool(b) => *b,
            Value::Int(i) => *i != 0,
            Value::Float(f) => *f != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::List(l) => !l.is_empty(),
            Value::Dict(d) => !d.is_empty(),
            Value::Func(_) | Value::Module(_) => true,
        }
    }

    /// The value as a number (`bool` counts as an integer, as in Python).
    pub(super) fn number(&self) -> Option<Num> {
        match *self {
            Value::Bool(b) => Some(Num::Int(i64::from(b))),
            Value::Int(i) => Some(Num::Int(i)),
            Value::Float(f) => Some(Num::Float(f)),
            _ => None,
        }
    }

    /// The value as a float, when it is a number.
    pub(super) fn as_f64(&self) -> Option<f64> {
        self.number().map(Num::to_f64)
    }

    /// Python's `repr()`: strings quoted, the rest as `str()`.
    pub(super) fn repr(&self) -> String {
        match self {
            Value::Str(s) => format!("'{}'", s.replace('\\', "\\\\").replace('\'', "\\'")),
            other => other.to_string(),
        }
    }

    /// Python's `_eval_literal` of xacro: a property's text as an int, float or boolean when
    /// it reads as one (not with an underscore), a `'quoted'` text without its quotes, else
    /// the text itself.
    pub(super) fn literal(text: &str) -> Value {
        if text.len() >= 2 && text.starts_with('\'') && text.ends_with('\'') {
            return Value::str(&text[1..text.len() - 1]);
        }
        if text.contains('_') {
            return Value::str(text);
        }
        if let Some(i) = parse_int(text) {
            return Value::Int(i);
        }
        if let Some(f) = parse_float(text) {
            return Value::Float(f);
        }
        match text {
            "true" | "True" => Value::Bool(true),
            "false" | "False" => Value::Bool(false),
            _ => Value::str(text),
        }
    }
}

/// A number: an integer or a float.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Num {
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
}

impl Num {
    /// The number as a float.
    pub(super) fn to_f64(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(f) => f,
        }
    }
}

/// Python's `int(text)`: optional surrounding blanks and sign, decimal digits.
pub(super) fn parse_int(text: &str) -> Option<i64> {
    let t = text.trim();
    let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    t.strip_prefix('+').unwrap_or(t).parse().ok()
}

/// Python's `float(text)`: a decimal number with optional exponent, or `inf`/`nan` words.
pub(super) fn parse_float(text: &str) -> Option<f64> {
    let t = text.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t).to_ascii_lowercase();
    let word = matches!(body.as_str(), "inf" | "infinity" | "nan");
    let numeric = body.bytes().any(|b| b.is_ascii_digit())
        && body
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'+' | b'-'));
    if word || numeric {
        t.parse().ok()
    } else {
        None
    }
}

/// Python's `repr()` of a float: the shortest text that reads back as the same number, in
/// positional notation for exponents −4 to 15 (`0.0001`, `2.0`), scientific outside (`1e-05`,
/// `1e+16`).
pub(super) fn float_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    // Rust's `{:e}` prints the shortest round-trip digits: `d.ddde±x`.
    let sci = format!("{x:e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    if (-4..16).contains(&exp) {
        let point = exp + 1;
        let mut out = String::from(sign);
        if point <= 0 {
            out.push_str("0.");
            out.extend(std::iter::repeat_n('0', point.unsigned_abs() as usize));
            out.push_str(&digits);
        } else {
            let point = point as usize;
            let padded = format!("{digits:0<point$}");
            let (int, frac) = padded.split_at(point);
            let frac = if frac.is_empty() { "0" } else { frac };
            let _ = write!(out, "{int}.{frac}");
        }
        out
    } else {
        let (first, rest) = digits.split_at(1);
        let frac = if rest.is_empty() {
            String::new()
        } else {
            format!(".{rest}")
        };
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{first}{frac}e{esign}{:02}", exp.unsigned_abs())
    }
}

impl fmt::Display for Value {
    /// Python's `str()`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::None => f.write_str("None"),
            Value::Bool(true) => f.write_str("True"),
            Value::Bool(false) => f.write_str("False"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => f.write_str(&float_repr(*x)),
            Value::Str(s) => f.write_str(s),
            Value::List(items) => {
                let parts: Vec<String> = items.iter().map(Value::repr).collect();
                write!(f, "[{}]", parts.join(", "))
            }
            Value::Dict(items) => {
                let parts: Vec<String> = items
                    .iter()
                    .map(|(k, v)| format!("{}: {}", k.repr(), v.repr()))
                    .collect();
                write!(f, "{{{}}}", parts.join(", "))
            }
            Value::Func(name) => write!(f, "<function {name}>"),
            Value::Module(name) => write!(f, "<module {name}>"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_as_python_prints_them() {
        for (x, text) in [
            (2.0, "2.0"),
            (0.5, "0.5"),
            (-0.25, "-0.25"),
            (1e-5, "1e-05"),
            (0.0001, "0.0001"),
            (1e16, "1e+16"),
            (123456.789, "123456.789"),
            (std::f64::consts::FRAC_PI_2, "1.5707963267948966"),
            (0.1 + 0.2, "0.30000000000000004"),
            (-0.0, "-0.0"),
            (2.5e-7, "2.5e-07"),
        ] {
            assert_eq!(float_repr(x), text);
        }
    }

    #[test]
    fn literals_read_as_xacro_reads_them() {
        assert_eq!(Value::literal("3"), Value::Int(3));
        assert_eq!(Value::literal(" -2 "), Value::Int(-2));
        assert_eq!(Value::literal("0.5"), Value::Float(0.5));
        assert_eq!(Value::literal("1e3"), Value::Float(1000.0));
        assert_eq!(Value::literal("true"), Value::Bool(true));
        assert_eq!(Value::literal("'0.5'"), Value::str("0.5"));
        assert_eq!(Value::literal("1_000"), Value::str("1_000"));
        assert_eq!(Value::literal("0 0 1"), Value::str("0 0 1"));
        assert_eq!(Value::literal("e"), Value::str("e"));
    }
}
