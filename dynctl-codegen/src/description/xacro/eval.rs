//! Evaluation of parsed expressions with Python's semantics: integer arithmetic stays integer
//! (checked: an overflow is an error, not a wrap), `/` is true division, `//` and `%` floor,
//! `and`/`or` return an operand, comparisons chain, and the functions of Python's `math` and
//! the few builtins xacro exposes.

use super::expr::{BinOp, CmpOp, Expr};
use super::value::{Num, Value};
use std::cmp::Ordering;
use std::rc::Rc;

/// What an expression reads from its surroundings: properties, and the files `load_yaml` names.
pub(super) trait Env {
    /// The value of the name `name` (a property); `None` when it is not defined.
    fn property(&mut self, name: &str) -> Result<Option<Value>, String>;
    /// The parsed YAML file `path` (relative to the current file).
    fn load_yaml(&mut self, path: &str) -> Result<Value, String>;
    /// The value of `xacro:arg` `name`.
    fn arg(&mut self, name: &str) -> Result<Value, String>;
    /// The longest string a result may be (the description's byte limit).
    fn max_len(&self) -> usize;
}

/// A function of one float.
type Unary = fn(f64) -> f64;
/// A function of two floats.
type Binary = fn(f64, f64) -> f64;

/// The functions of one argument from Python's `math`, as f64 → f64.
const MATH1: &[(&str, Unary)] = &[
    ("sin", f64::sin),
    ("cos", f64::cos),
    ("tan", f64::tan),
    ("asin", f64::asin),
    ("acos", f64::acos),
    ("atan", f64::atan),
    ("sinh", f64::sinh),
    ("cosh", f64::cosh),
    ("tanh", f64::tanh),
    ("exp", f64::exp),
    ("log10", f64::log10),
    ("log2", f64::log2),
    ("fabs", f64::abs),
    ("radians", f64::to_radians),
    ("degrees", f64::to_degrees),
];

/// The functions of two arguments from Python's `math`.
const MATH2: &[(&str, Binary)] = &[
    ("atan2", f64::atan2),
    ("hypot", f64::hypot),
    ("copysign", f64::copysign),
    ("fmod", |a, b| a % b),
];

/// The other functions (with their own argument handling).
const OTHER_FUNCTIONS: &[&str] = &[
    "sqrt",
    "log",
    "pow",
    "floor",
    "ceil",
    "trunc",
    "isnan",
    "isinf",
    "isfinite",
    "abs",
    "min",
    "max",
    "round",
    "int",
    "float",
    "str",
    "bool",
    "len",
    "load_yaml",
    "arg",
    "list",
    "sum",
];

/// The constants of Python's `math`.
const CONSTANTS: &[(&str, f64)] = &[
    ("pi", std::f64::consts::PI),
    ("e", std::f64::consts::E),
    ("tau", std::f64::consts::TAU),
    ("inf", f64::INFINITY),
    ("nan", f64::NAN),
];

/// The namespaces xacro defines.
const MODULES: &[&str] = &["math", "python", "xacro"];

/// The global symbol `name` (a constant, function or namespace), as xacro's global table has
/// it.
fn global(name: &str) -> Option<Value> {
    if let Some((_, v)) = CONSTANTS.iter().find(|(n, _)| *n == name) {
        return Some(Value::Float(*v));
    }
    if let Some(m) = MODULES.iter().find(|m| **m == name) {
        return Some(Value::Module(m));
    }
    let f = MATH1
        .iter()
        .map(|(n, _)| *n)
        .chain(MATH2.iter().map(|(n, _)| *n))
        .chain(OTHER_FUNCTIONS.iter().copied())
        .find(|n| *n == name)?;
    Some(Value::Func(f))
}

/// Evaluates `e` in `env`.
pub(super) fn eval(e: &Expr, env: &mut dyn Env) -> Result<Value, String> {
    match e {
        Expr::Lit(v) => Ok(v.clone()),
        Expr::Name(n) => match env.property(n)? {
            Some(v) => Ok(v),
            None => global(n).ok_or_else(|| format!("name '{n}' is not defined")),
        },
        Expr::List(items) => {
            let items = items
                .iter()
                .map(|i| eval(i, env))
                .collect::<Result<_, _>>()?;
            Ok(Value::List(Rc::new(items)))
        }
        Expr::Neg(a) => match eval(a, env)?.number() {
            Some(Num::Int(i)) => i.checked_neg().map(Value::Int).ok_or_else(overflow),
            Some(Num::Float(f)) => Ok(Value::Float(-f)),
            None => Err("bad operand type for unary -".into()),
        },
        Expr::Pos(a) => match eval(a, env)?.number() {
            Some(Num::Int(i)) => Ok(Value::Int(i)),
            Some(Num::Float(f)) => Ok(Value::Float(f)),
            None => Err("bad operand type for unary +".into()),
        },
        Expr::Not(a) => Ok(Value::Bool(!eval(a, env)?.truthy())),
        Expr::And(a, b) => {
            let a = eval(a, env)?;
            if a.truthy() {
                eval(b, env)
            } else {
                Ok(a)
            }
        }
        Expr::Or(a, b) => {
            let a = eval(a, env)?;
            if a.truthy() {
                Ok(a)
            } else {
                eval(b, env)
            }
        }
        Expr::IfElse(c, a, b) => {
            if eval(c, env)?.truthy() {
                eval(a, env)
            } else {
                eval(b, env)
            }
        }
        Expr::Bin(op, a, b) => {
            let a = eval(a, env)?;
            let b = eval(b, env)?;
            binary(*op, &a, &b, env.max_len())
        }
        Expr::Cmp(first, rest) => {
            let mut left = eval(first, env)?;
            for (op, right) in rest {
                let right = eval(right, env)?;
                if !compare(*op, &left, &right)? {
                    return Ok(Value::Bool(false));
                }
                left = right;
            }
            Ok(Value::Bool(true))
        }
        Expr::Call(f, args) => {
            let f = eval(f, env)?;
            let args: Vec<Value> = args
                .iter()
                .map(|a| eval(a, env))
                .collect::<Result<_, _>>()?;
            match f {
                Value::Func(name) => call(name, &args, env),
                other => Err(format!("'{}' object is not callable", other.type_name())),
            }
        }
        Expr::Index(x, i) => {
            let x = eval(x, env)?;
            let i = eval(i, env)?;
            index(&x, &i)
        }
        Expr::Attr(x, name) => match eval(x, env)? {
            Value::Module(m) => global(name)
                .filter(|v| matches!(v, Value::Func(_) | Value::Float(_)))
                .ok_or_else(|| format!("module '{m}' has no attribute '{name}'")),
            Value::Dict(d) => lookup(&d, &Value::str(name.as_str()))
                .ok_or_else(|| format!("The yaml dictionary has no key '{name}'")),
            other => Err(format!(
                "'{}' object has no attribute '{name}'",
                other.type_name()
            )),
        },
    }
}

fn overflow() -> String {
    "integer overflow (beyond 64 bits)".into()
}

/// `x[i]`: a list or string by (negative-capable) integer index, a dictionary by key.
fn index(x: &Value, i: &Value) -> Result<Value, String> {
    let position = |len: usize| -> Result<usize, String> {
        let Some(Num::Int(k)) = i.number() else {
            return Err(format!("indices must be integers, not {}", i.type_name()));
        };
        let len_i = i64::try_from(len).unwrap_or(i64::MAX);
        let k = if k < 0 { k + len_i } else { k };
        usize::try_from(k)
            .ok()
            .filter(|&k| k < len)
            .ok_or_else(|| "index out of range".to_string())
    };
    match x {
        Value::List(items) => Ok(items[position(items.len())?].clone()),
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            Ok(Value::str(chars[position(chars.len())?].to_string()))
        }
        Value::Dict(d) => lookup(d, i).ok_or_else(|| format!("key {} not found", i.repr())),
        other => Err(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

/// The value of `key` in the dictionary `d`.
fn lookup(d: &[(Value, Value)], key: &Value) -> Option<Value> {
    d.iter()
        .find(|(k, _)| equal(k, key))
        .map(|(_, v)| v.clone())
}

/// Python's `==`.
fn equal(a: &Value, b: &Value) -> bool {
    match (a.number(), b.number()) {
        (Some(Num::Int(x)), Some(Num::Int(y))) => x == y,
        (Some(x), Some(y)) => x.to_f64() == y.to_f64(),
        _ => match (a, b) {
            (Value::List(x), Value::List(y)) => {
                x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| equal(p, q))
            }
            _ => a == b,
        },
    }
}

/// A comparison of two values.
fn compare(op: CmpOp, a: &Value, b: &Value) -> Result<bool, String> {
    let order = || -> Result<Ordering, String> {
        match (a.number(), b.number(), a, b) {
            (Some(Num::Int(x)), Some(Num::Int(y)), _, _) => Ok(x.cmp(&y)),
            (Some(x), Some(y), _, _) => x
                .to_f64()
                .partial_cmp(&y.to_f64())
                .ok_or_else(|| "nan".to_string()),
            (_, _, Value::Str(x), Value::Str(y)) => Ok(x.cmp(y)),
            _ => Err(format!(
                "'<' not supported between instances of '{}' and '{}'",
                a.type_name(),
                b.type_name()
            )),
        }
    };
    // A comparison with nan is false (Python's), except `!=`.
    let ordered = |f: fn(Ordering) -> bool| match order() {
        Ok(o) => Ok(f(o)),
        Err(e) if e == "nan" => Ok(false),
        Err(e) => Err(e),
    };
    match op {
        CmpOp::Eq => Ok(equal(a, b)),
        CmpOp::Ne => Ok(!equal(a, b)),
        CmpOp::Lt => ordered(Ordering::is_lt),
        CmpOp::Le => ordered(Ordering::is_le),
        CmpOp::Gt => ordered(Ordering::is_gt),
        CmpOp::Ge => ordered(Ordering::is_ge),
        CmpOp::In => contains(b, a),
        CmpOp::NotIn => contains(b, a).map(|yes| !yes),
    }
}

/// `item in container`.
fn contains(container: &Value, item: &Value) -> Result<bool, String> {
    match (container, item) {
        (Value::List(l), _) => Ok(l.iter().any(|x| equal(x, item))),
        (Value::Dict(d), _) => Ok(d.iter().any(|(k, _)| equal(k, item))),
        (Value::Str(s), Value::Str(sub)) => Ok(s.contains(&**sub)),
        _ => Err(format!(
            "argument of type '{}' is not iterable",
            container.type_name()
        )),
    }
}

/// An arithmetic operator on two values.
fn binary(op: BinOp, a: &Value, b: &Value, max_len: usize) -> Result<Value, String> {
    match (a.number(), b.number()) {
        (Some(x), Some(y)) => arithmetic(op, x, y),
        _ => match (op, a, b) {
            (BinOp::Add, Value::Str(x), Value::Str(y)) => {
                check_len(x.len() + y.len(), max_len)?;
                Ok(Value::str(format!("{x}{y}")))
            }
            (BinOp::Add, Value::List(x), Value::List(y)) => {
                check_len(x.len() + y.len(), max_len)?;
                Ok(Value::List(Rc::new(
                    x.iter().chain(y.iter()).cloned().collect(),
                )))
            }
            (BinOp::Mul, Value::Str(s), n) | (BinOp::Mul, n, Value::Str(s)) => {
                let Some(Num::Int(k)) = n.number() else {
                    return Err(unsupported(op, a, b));
                };
                let k = usize::try_from(k).unwrap_or(0);
                check_len(s.len().saturating_mul(k), max_len)?;
                Ok(Value::str(s.repeat(k)))
            }
            _ => Err(unsupported(op, a, b)),
        },
    }
}

/// An error past the longest string or list a result may be.
fn check_len(len: usize, max_len: usize) -> Result<(), String> {
    if len > max_len {
        Err(format!(
            "the result would be longer than the byte limit ({max_len})"
        ))
    } else {
        Ok(())
    }
}

fn unsupported(op: BinOp, a: &Value, b: &Value) -> String {
    let sym = match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::FloorDiv => "//",
        BinOp::Mod => "%",
        BinOp::Pow => "**",
    };
    format!(
        "unsupported operand type(s) for {sym}: '{}' and '{}'",
        a.type_name(),
        b.type_name()
    )
}

/// Arithmetic on numbers: integers stay integers where Python's do.
fn arithmetic(op: BinOp, x: Num, y: Num) -> Result<Value, String> {
    if let (Num::Int(a), Num::Int(b)) = (x, y) {
        let r = match op {
            BinOp::Add => a.checked_add(b),
            BinOp::Sub => a.checked_sub(b),
            BinOp::Mul => a.checked_mul(b),
            BinOp::FloorDiv | BinOp::Mod if b == 0 => {
                return Err("integer division or modulo by zero".into())
            }
            // Python floors toward −∞ (Rust's `/` and `%` truncate toward 0).
            BinOp::FloorDiv => a.checked_div(b).map(|q| {
                if a % b != 0 && ((a < 0) != (b < 0)) {
                    q - 1
                } else {
                    q
                }
            }),
            BinOp::Mod => a.checked_rem(b).map(|r| {
                if r != 0 && ((r < 0) != (b < 0)) {
                    r + b
                } else {
                    r
                }
            }),
            BinOp::Pow if b >= 0 => u32::try_from(b).ok().and_then(|b| a.checked_pow(b)),
            BinOp::Div | BinOp::Pow => return float_arithmetic(op, a as f64, b as f64),
        };
        return r.map(Value::Int).ok_or_else(overflow);
    }
    float_arithmetic(op, x.to_f64(), y.to_f64())
}

fn float_arithmetic(op: BinOp, a: f64, b: f64) -> Result<Value, String> {
    let zero = || Err("float division by zero".to_string());
    let r = match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div if b == 0.0 => return zero(),
        BinOp::Div => a / b,
        BinOp::FloorDiv if b == 0.0 => return zero(),
        BinOp::FloorDiv => (a / b).floor(),
        BinOp::Mod if b == 0.0 => return zero(),
        BinOp::Mod => {
            let r = a % b;
            if r != 0.0 && (r < 0.0) != (b < 0.0) {
                r + b
            } else {
                r
            }
        }
        BinOp::Pow if a == 0.0 && b < 0.0 => {
            return Err("0.0 cannot be raised to a negative power".into())
        }
        BinOp::Pow if a < 0.0 && b.fract() != 0.0 => {
            return Err("a negative number to a fractional power is complex".into())
        }
        BinOp::Pow => a.powf(b),
    };
    Ok(Value::Float(r))
}

/// The float of argument `k` of `name`.
fn float_arg(name: &str, args: &[Value], k: usize) -> Result<f64, String> {
    let v = args
        .get(k)
        .ok_or_else(|| format!("{name}() takes more arguments"))?;
    v.as_f64()
        .ok_or_else(|| format!("{name}(): must be a number, not {}", v.type_name()))
}

/// Exactly `n` arguments.
fn arity(name: &str, args: &[Value], n: usize) -> Result<(), String> {
    if args.len() == n {
        Ok(())
    } else {
        Err(format!(
            "{name}() takes {n} argument(s) ({} given)",
            args.len()
        ))
    }
}

/// A float result as an integer (`floor`, `ceil`, `round`, `int`), refusing what has none.
fn to_int(name: &str, x: f64) -> Result<Value, String> {
    const LIMIT: f64 = 9.2e18; // below 2⁶³
    if x.is_finite() && x.abs() < LIMIT {
        Ok(Value::Int(x as i64))
    } else {
        Err(format!("{name}(): cannot convert {x} to an integer"))
    }
}

/// Calls the global function `name`.
fn call(name: &str, args: &[Value], env: &mut dyn Env) -> Result<Value, String> {
    if let Some((_, f)) = MATH1.iter().find(|(n, _)| *n == name) {
        arity(name, args, 1)?;
        return Ok(Value::Float(f(float_arg(name, args, 0)?)));
    }
    if let Some((_, f)) = MATH2.iter().find(|(n, _)| *n == name) {
        arity(name, args, 2)?;
        return Ok(Value::Float(f(
            float_arg(name, args, 0)?,
            float_arg(name, args, 1)?,
        )));
    }
    let x = || float_arg(name, args, 0);
    match name {
        "sqrt" => {
            arity(name, args, 1)?;
            let v = x()?;
            if v < 0.0 {
                return Err("sqrt(): math domain error".into());
            }
            Ok(Value::Float(v.sqrt()))
        }
        "log" => match args.len() {
            1 => Ok(Value::Float(x()?.ln())),
            2 => Ok(Value::Float(x()?.ln() / float_arg(name, args, 1)?.ln())),
            _ => Err("log() takes 1 or 2 arguments".into()),
        },
        "pow" => {
            arity(name, args, 2)?;
            float_arithmetic(BinOp::Pow, x()?, float_arg(name, args, 1)?)
        }
        "floor" | "ceil" | "trunc" => {
            arity(name, args, 1)?;
            let v = x()?;
            let r = match name {
                "floor" => v.floor(),
                "ceil" => v.ceil(),
                _ => v.trunc(),
            };
            to_int(name, r)
        }
        "isnan" | "isinf" | "isfinite" => {
            arity(name, args, 1)?;
            let v = x()?;
            Ok(Value::Bool(match name {
                "isnan" => v.is_nan(),
                "isinf" => v.is_infinite(),
                _ => v.is_finite(),
            }))
        }
        _ => call_builtin(name, args, env),
    }
}

/// The builtins xacro exposes (`abs`, `min`, `max`, `round`, conversions, `len`) and its own
/// `load_yaml` and `arg`.
fn call_builtin(name: &str, args: &[Value], env: &mut dyn Env) -> Result<Value, String> {
    match name {
        "abs" => {
            arity(name, args, 1)?;
            match args[0].number() {
                Some(Num::Int(i)) => i.checked_abs().map(Value::Int).ok_or_else(overflow),
                Some(Num::Float(f)) => Ok(Value::Float(f.abs())),
                None => Err("abs(): bad operand type".into()),
            }
        }
        "min" | "max" => {
            let items: Vec<Value> = match args {
                [Value::List(l)] => l.to_vec(),
                _ => args.to_vec(),
            };
            let mut best = items
                .first()
                .cloned()
                .ok_or_else(|| format!("{name}() arg is an empty sequence"))?;
            for v in &items[1..] {
                let better = if name == "min" { CmpOp::Lt } else { CmpOp::Gt };
                if compare(better, v, &best)? {
                    best = v.clone();
                }
            }
            Ok(best)
        }
        "round" => round(args),
        "int" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Str(s) => super::value::parse_int(s)
                    .map(Value::Int)
                    .ok_or_else(|| format!("invalid literal for int(): '{s}'")),
                v => to_int(name, float_arg(name, std::slice::from_ref(v), 0)?.trunc()).map(|r| {
                    match v.number() {
                        Some(Num::Int(i)) => Value::Int(i),
                        _ => r,
                    }
                }),
            }
        }
        "float" => {
            arity(name, args, 1)?;
            match &args[0] {
                Value::Str(s) => super::value::parse_float(s)
                    .map(Value::Float)
                    .ok_or_else(|| format!("could not convert string to float: '{s}'")),
                _ => Ok(Value::Float(float_arg(name, args, 0)?)),
            }
        }
        "str" => {
            arity(name, args, 1)?;
            Ok(Value::str(args[0].to_string()))
        }
        "bool" => {
            arity(name, args, 1)?;
            Ok(Value::Bool(args[0].truthy()))
        }
        "len" => {
            arity(name, args, 1)?;
            let n = match &args[0] {
                Value::Str(s) => s.chars().count(),
                Value::List(l) => l.len(),
                Value::Dict(d) => d.len(),
                v => return Err(format!("object of type '{}' has no len()", v.type_name())),
            };
            Ok(Value::Int(i64::try_from(n).unwrap_or(i64::MAX)))
        }
        "list" => match args {
            [Value::List(l)] => Ok(Value::List(l.clone())),
            [Value::Dict(d)] => Ok(Value::List(Rc::new(
                d.iter().map(|(k, _)| k.clone()).collect(),
            ))),
            _ => Err("list() takes a list or a dictionary".into()),
        },
        "sum" => match args {
            [Value::List(l)] => l.iter().try_fold(Value::Int(0), |acc, v| {
                binary(BinOp::Add, &acc, v, usize::MAX)
            }),
            _ => Err("sum() takes a list".into()),
        },
        "load_yaml" | "arg" => {
            arity(name, args, 1)?;
            let Value::Str(s) = &args[0] else {
                return Err(format!("{name}() takes a string"));
            };
            if name == "arg" {
                env.arg(s)
            } else {
                env.load_yaml(s)
            }
        }
        _ => Err(format!("`{name}` is not a function")),
    }
}

/// Python's `round(x)` (half to even, an int) and `round(x, n)` (a float).
fn round(args: &[Value]) -> Result<Value, String> {
    let x = float_arg("round", args, 0)?;
    match args.len() {
        1 => match args[0].number() {
            Some(Num::Int(i)) => Ok(Value::Int(i)),
            _ => to_int("round", x.round_ties_even()),
        },
        2 => {
            let Some(Num::Int(n)) = args[1].number() else {
                return Err("round(): the digits must be an integer".into());
            };
            let n = i32::try_from(n).map_err(|_| "round(): too many digits".to_string())?;
            let scale = 10f64.powi(n);
            Ok(Value::Float((x * scale).round_ties_even() / scale))
        }
        _ => Err("round() takes 1 or 2 arguments".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::expr::parse;
    use super::*;

    struct NoEnv;
    impl Env for NoEnv {
        fn property(&mut self, name: &str) -> Result<Option<Value>, String> {
            Ok(match name {
                "x" => Some(Value::Float(0.5)),
                "n" => Some(Value::Int(3)),
                "s" => Some(Value::str("arm")),
                _ => None,
            })
        }
        fn load_yaml(&mut self, _: &str) -> Result<Value, String> {
            Err("no files".into())
        }
        fn arg(&mut self, _: &str) -> Result<Value, String> {
            Err("no args".into())
        }
        fn max_len(&self) -> usize {
            1000
        }
    }

    fn run(text: &str) -> Result<String, String> {
        eval(&parse(text)?, &mut NoEnv).map(|v| v.to_string())
    }

    #[test]
    fn arithmetic_is_pythons() {
        for (text, out) in [
            ("1 + 2", "3"),
            ("7 / 2", "3.5"),
            ("4 / 2", "2.0"),
            ("7 // 2", "3"),
            ("-7 // 2", "-4"),
            ("7 // -2", "-4"),
            ("-7 % 3", "2"),
            ("7 % -3", "-2"),
            ("-7.5 % 2", "0.5"),
            ("2 ** 10", "1024"),
            ("2 ** -1", "0.5"),
            ("-2 ** 2", "-4"),
            ("2 ** 3 ** 2", "512"),
            ("x * 2", "1.0"),
            ("n * x", "1.5"),
            ("pi / 2", "1.5707963267948966"),
            ("radians(180)", "3.141592653589793"),
            ("sqrt(4)", "2.0"),
            ("floor(2.5)", "2"),
            ("round(2.5)", "2"),
            ("round(3.5)", "4"),
            ("abs(-3)", "3"),
            ("max(1, 2.5, 2)", "2.5"),
            ("min([3, 1, 2])", "1"),
            ("int('12')", "12"),
            ("float('0.25')", "0.25"),
            ("True + 1", "2"),
            ("math.cos(0)", "1.0"),
            ("1 < 2 < 3", "True"),
            ("1 < 3 < 2", "False"),
            ("n == 3.0", "True"),
            ("s == 'arm' and n > 2", "True"),
            ("0 or 'b'", "b"),
            ("not n", "False"),
            ("'a' in s", "True"),
            ("2 not in [1, 3]", "True"),
            ("s + '_link'", "arm_link"),
            ("'1' if n > 2 else '2'", "1"),
            ("[1, 2][-1]", "2"),
            ("len(s)", "3"),
            ("str(n) + s", "3arm"),
            ("'ab' * 2", "abab"),
        ] {
            assert_eq!(run(text).as_deref(), Ok(out), "{text}");
        }
    }

    #[test]
    fn errors_name_the_problem() {
        for (text, why) in [
            ("1 / 0", "division by zero"),
            ("y + 1", "name 'y' is not defined"),
            ("s - 1", "unsupported operand"),
            ("2 ** 64", "overflow"),
            ("sqrt(-1)", "domain"),
            ("n(1)", "not callable"),
            ("math.nope", "no attribute"),
            ("'a' * 2000", "byte limit"),
            ("[1][3]", "out of range"),
        ] {
            let e = run(text).unwrap_err();
            assert!(e.contains(why), "{text}: {e}");
        }
    }
}
