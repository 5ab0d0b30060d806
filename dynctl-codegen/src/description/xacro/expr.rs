//! The expressions inside `${…}`: a tokenizer and a recursive-descent parser of the Python
//! subset descriptions use (numbers, strings, names, `+ - * / // % **`, comparisons (chained),
//! `and`/`or`/`not`, `in`, `x if c else y`, calls, `[index]`, `.attribute`, lists and tuples),
//! with Python's precedence.

use super::value::Value;

/// How deep parentheses, operators and calls may nest in one expression (the parser recurses
/// per level; no description comes near it).
const MAX_NESTING: usize = 100;

/// An operator of two operands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `//`
    FloorDiv,
    /// `%`
    Mod,
    /// `**`
    Pow,
}

/// A comparison.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum CmpOp {
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `in`
    In,
    /// `not in`
    NotIn,
}

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Expr {
    /// A literal number or string.
    Lit(Value),
    /// A name: a property, a constant or a function.
    Name(String),
    /// `[a, b]` or `(a, b)`.
    List(Vec<Expr>),
    /// `-x` (`negate`), `+x`.
    Neg(Box<Expr>),
    /// `+x`.
    Pos(Box<Expr>),
    /// `not x`.
    Not(Box<Expr>),
    /// `a OP b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `a < b <= c …` (Python chains comparisons).
    Cmp(Box<Expr>, Vec<(CmpOp, Expr)>),
    /// `a and b`.
    And(Box<Expr>, Box<Expr>),
    /// `a or b`.
    Or(Box<Expr>, Box<Expr>),
    /// `a if cond else b`: (cond, a, b).
    IfElse(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `f(args)`.
    Call(Box<Expr>, Vec<Expr>),
    /// `x[i]`.
    Index(Box<Expr>, Box<Expr>),
    /// `x.name`.
    Attr(Box<Expr>, String),
}

/// A token of an expression.
#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(Value),
    Str(String),
    Name(String),
    Op(&'static str),
}

/// The operators, longest first (so `**` is not read as two `*`).
const OPERATORS: &[&str] = &[
    "**", "//", "==", "!=", "<=", ">=", "+", "-", "*", "/", "%", "<", ">", "(", ")", "[", "]", ",",
    ".",
];

/// The tokens of `text`.
fn tokenize(text: &str) -> Result<Vec<Tok>, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        let c = bytes[k];
        if c.is_ascii_whitespace() {
            k += 1;
        } else if c.is_ascii_digit()
            || (c == b'.' && bytes.get(k + 1).is_some_and(u8::is_ascii_digit))
        {
            let (tok, len) = number(&text[k..])?;
            out.push(tok);
            k += len;
        } else if c == b'\'' || c == b'"' {
            let (s, len) = string(&text[k..])?;
            out.push(Tok::Str(s));
            k += len;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let len = text[k..]
                .bytes()
                .take_while(|b| b.is_ascii_alphanumeric() || *b == b'_')
                .count();
            out.push(Tok::Name(text[k..k + len].to_string()));
            k += len;
        } else if let Some(op) = OPERATORS.iter().find(|op| text[k..].starts_with(**op)) {
            out.push(Tok::Op(op));
            k += op.len();
        } else {
            let ch = text[k..].chars().next().unwrap_or('?');
            return Err(format!("unexpected character `{ch}`"));
        }
    }
    Ok(out)
}

/// A number literal at the start of `text` and its length in bytes.
fn number(text: &str) -> Result<(Tok, usize), String> {
    let b = text.as_bytes();
    let digits = |from: usize| b[from..].iter().take_while(|c| c.is_ascii_digit()).count();
    let mut len = digits(0);
    let mut float = false;
    if b.get(len) == Some(&b'.') {
        float = true;
        len += 1 + digits(len + 1);
    }
    if matches!(b.get(len), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(b.get(len + 1), Some(b'+' | b'-')));
        let exp = digits(len + 1 + sign);
        if exp > 0 {
            float = true;
            len += 1 + sign + exp;
        }
    }
    let lit = &text[..len];
    if b.get(len)
        .is_some_and(|c| c.is_ascii_alphabetic() || *c == b'_')
    {
        return Err(format!("invalid number literal `{}`", &text[..=len]));
    }
    let value = if float {
        Value::Float(lit.parse().map_err(|_| format!("invalid number `{lit}`"))?)
    } else {
        Value::Int(
            lit.parse()
                .map_err(|_| format!("integer `{lit}` does not fit in 64 bits"))?,
        )
    };
    Ok((Tok::Num(value), len))
}

/// A quoted string at the start of `text` (with `\\`, `\'`, `\"`, `\n`, `\t` escapes) and its
/// length in bytes.
fn string(text: &str) -> Result<(String, usize), String> {
    let quote = text.chars().next().unwrap_or('\'');
    let mut out = String::new();
    let mut chars = text.char_indices().skip(1);
    while let Some((k, c)) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some((_, 'n')) => out.push('\n'),
                Some((_, 't')) => out.push('\t'),
                Some((_, e @ ('\\' | '\'' | '"'))) => out.push(e),
                Some((_, e)) => {
                    out.push('\\');
                    out.push(e);
                }
                None => break,
            },
            c if c == quote => return Ok((out, k + 1)),
            c => out.push(c),
        }
    }
    Err(format!("unterminated string {text}"))
}

/// Parses the expression `text`.
pub(super) fn parse(text: &str) -> Result<Expr, String> {
    let toks = tokenize(text)?;
    if toks.is_empty() {
        return Err("empty expression".into());
    }
    let mut p = Parser {
        toks,
        at: 0,
        depth: 0,
    };
    let e = p.ternary()?;
    match p.toks.get(p.at) {
        None => Ok(e),
        Some(t) => Err(format!("unexpected {} after the expression", describe(t))),
    }
}

/// A token as a message names it.
fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("number `{v}`"),
        Tok::Str(s) => format!("string '{s}'"),
        Tok::Name(n) => format!("`{n}`"),
        Tok::Op(o) => format!("`{o}`"),
    }
}

struct Parser {
    toks: Vec<Tok>,
    at: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }

    fn peek_op(&self, op: &str) -> bool {
        matches!(self.peek(), Some(Tok::Op(o)) if *o == op)
    }

    fn peek_word(&self, word: &str) -> bool {
        matches!(self.peek(), Some(Tok::Name(n)) if n == word)
    }

    fn eat_op(&mut self, op: &str) -> bool {
        let yes = self.peek_op(op);
        self.at += usize::from(yes);
        yes
    }

    fn eat_word(&mut self, word: &str) -> bool {
        let yes = self.peek_word(word);
        self.at += usize::from(yes);
        yes
    }

    fn expect_op(&mut self, op: &str) -> Result<(), String> {
        if self.eat_op(op) {
            Ok(())
        } else {
            match self.peek() {
                Some(t) => Err(format!("expected `{op}`, found {}", describe(t))),
                None => Err(format!("expected `{op}` at the end")),
            }
        }
    }

    /// One level deeper; an error past [`MAX_NESTING`].
    fn enter(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            Err(format!(
                "expression nested deeper than {MAX_NESTING} levels"
            ))
        } else {
            Ok(())
        }
    }

    /// `a if cond else b`, the lowest precedence.
    fn ternary(&mut self) -> Result<Expr, String> {
        self.enter()?;
        let a = self.or()?;
        let e = if self.eat_word("if") {
            let cond = self.or()?;
            if !self.eat_word("else") {
                return Err("`if` without `else`".into());
            }
            let b = self.ternary()?;
            Expr::IfElse(Box::new(cond), Box::new(a), Box::new(b))
        } else {
            a
        };
        self.depth -= 1;
        Ok(e)
    }

    fn or(&mut self) -> Result<Expr, String> {
        let mut a = self.and()?;
        while self.eat_word("or") {
            a = Expr::Or(Box::new(a), Box::new(self.and()?));
        }
        Ok(a)
    }

    fn and(&mut self) -> Result<Expr, String> {
        let mut a = self.not()?;
        while self.eat_word("and") {
            a = Expr::And(Box::new(a), Box::new(self.not()?));
        }
        Ok(a)
    }

    fn not(&mut self) -> Result<Expr, String> {
        if self.eat_word("not") {
            self.enter()?;
            let e = Expr::Not(Box::new(self.not()?));
            self.depth -= 1;
            Ok(e)
        } else {
            self.comparison()
        }
    }

    fn cmp_op(&mut self) -> Option<CmpOp> {
        let op = match self.peek()? {
            Tok::Op("==") => CmpOp::Eq,
            Tok::Op("!=") => CmpOp::Ne,
            Tok::Op("<") => CmpOp::Lt,
            Tok::Op("<=") => CmpOp::Le,
            Tok::Op(">") => CmpOp::Gt,
            Tok::Op(">=") => CmpOp::Ge,
            Tok::Name(n) if n == "in" => CmpOp::In,
            Tok::Name(n) if n == "not" => {
                if !matches!(self.toks.get(self.at + 1), Some(Tok::Name(m)) if m == "in") {
                    return None;
                }
                self.at += 1;
                CmpOp::NotIn
            }
            _ => return None,
        };
        self.at += 1;
        Some(op)
    }

    fn comparison(&mut self) -> Result<Expr, String> {
        let first = self.sum()?;
        let mut rest = Vec::new();
        while let Some(op) = self.cmp_op() {
            rest.push((op, self.sum()?));
        }
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Cmp(Box::new(first), rest)
        })
    }

    fn sum(&mut self) -> Result<Expr, String> {
        let mut a = self.term()?;
        loop {
            let op = if self.eat_op("+") {
                BinOp::Add
            } else if self.eat_op("-") {
                BinOp::Sub
            } else {
                return Ok(a);
            };
            a = Expr::Bin(op, Box::new(a), Box::new(self.term()?));
        }
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut a = self.unary()?;
        loop {
            let op = if self.eat_op("*") {
                BinOp::Mul
            } else if self.eat_op("//") {
                BinOp::FloorDiv
            } else if self.eat_op("/") {
                BinOp::Div
            } else if self.eat_op("%") {
                BinOp::Mod
            } else {
                return Ok(a);
            };
            a = Expr::Bin(op, Box::new(a), Box::new(self.unary()?));
        }
    }

    fn unary(&mut self) -> Result<Expr, String> {
        let wrap: fn(Box<Expr>) -> Expr = if self.eat_op("-") {
            Expr::Neg
        } else if self.eat_op("+") {
            Expr::Pos
        } else {
            return self.power();
        };
        self.enter()?;
        let e = wrap(Box::new(self.unary()?));
        self.depth -= 1;
        Ok(e)
    }

    /// `a ** b`: binds tighter than a unary minus on its left, looser on its right.
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.postfix()?;
        if self.eat_op("**") {
            self.enter()?;
            let exp = self.unary()?;
            self.depth -= 1;
            Ok(Expr::Bin(BinOp::Pow, Box::new(base), Box::new(exp)))
        } else {
            Ok(base)
        }
    }

    fn postfix(&mut self) -> Result<Expr, String> {
        let mut e = self.atom()?;
        loop {
            if self.eat_op("(") {
                let args = self.items(")")?;
                e = Expr::Call(Box::new(e), args.0);
            } else if self.eat_op("[") {
                let index = self.ternary()?;
                self.expect_op("]")?;
                e = Expr::Index(Box::new(e), Box::new(index));
            } else if self.eat_op(".") {
                match self.toks.get(self.at) {
                    Some(Tok::Name(n)) => {
                        e = Expr::Attr(Box::new(e), n.clone());
                        self.at += 1;
                    }
                    _ => return Err("expected a name after `.`".into()),
                }
            } else {
                return Ok(e);
            }
        }
    }

    /// Comma-separated expressions up to `close`; whether a comma was seen.
    fn items(&mut self, close: &str) -> Result<(Vec<Expr>, bool), String> {
        let mut out = Vec::new();
        let mut comma = false;
        while !self.eat_op(close) {
            out.push(self.ternary()?);
            if self.eat_op(",") {
                comma = true;
            } else {
                self.expect_op(close)?;
                break;
            }
        }
        Ok((out, comma))
    }

    fn atom(&mut self) -> Result<Expr, String> {
        let Some(tok) = self.toks.get(self.at).cloned() else {
            return Err("unexpected end of the expression".into());
        };
        self.at += 1;
        match tok {
            Tok::Num(v) => Ok(Expr::Lit(v)),
            Tok::Str(s) => {
                // Adjacent string literals concatenate.
                let mut s = s;
                while let Some(Tok::Str(more)) = self.peek() {
                    s.push_str(more);
                    self.at += 1;
                }
                Ok(Expr::Lit(Value::str(s)))
            }
            Tok::Name(n) => match n.as_str() {
                "True" => Ok(Expr::Lit(Value::Bool(true))),
                "False" => Ok(Expr::Lit(Value::Bool(false))),
                "None" => Ok(Expr::Lit(Value::None)),
                "lambda" | "for" | "import" | "yield" | "await" | "is" | "del" | "global" => Err(
                    format!("`{n}` is not supported in xacro expressions by dynctl"),
                ),
                _ if n.starts_with("__") => Err(format!("use of invalid name `{n}`")),
                _ => Ok(Expr::Name(n)),
            },
            Tok::Op("(") => {
                self.enter()?;
                let (items, comma) = self.items(")")?;
                self.depth -= 1;
                match (items.len(), comma) {
                    (1, false) => Ok(items.into_iter().next().unwrap_or(Expr::List(Vec::new()))),
                    _ => Ok(Expr::List(items)),
                }
            }
            Tok::Op("[") => {
                self.enter()?;
                let (items, _) = self.items("]")?;
                self.depth -= 1;
                Ok(Expr::List(items))
            }
            t => Err(format!("unexpected {}", describe(&t))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(n: &str) -> Box<Expr> {
        Box::new(Expr::Name(n.into()))
    }

    #[test]
    fn precedence_is_pythons() {
        // -2**2 = -(2**2)
        let e = parse("-a**b").unwrap();
        assert_eq!(
            e,
            Expr::Neg(Box::new(Expr::Bin(BinOp::Pow, name("a"), name("b"))))
        );
        // a + b * c
        let e = parse("a + b * c").unwrap();
        assert_eq!(
            e,
            Expr::Bin(
                BinOp::Add,
                name("a"),
                Box::new(Expr::Bin(BinOp::Mul, name("b"), name("c")))
            )
        );
        assert!(matches!(parse("a if b else c").unwrap(), Expr::IfElse(..)));
        assert!(matches!(parse("not a == b").unwrap(), Expr::Not(_)));
        assert!(matches!(parse("x not in y").unwrap(), Expr::Cmp(_, v) if v[0].0 == CmpOp::NotIn));
    }

    #[test]
    fn bad_expressions_are_refused_with_a_reason() {
        for (text, why) in [
            ("1 +", "end"),
            ("(1", "expected `)`"),
            ("1 2", "after the expression"),
            ("a $ b", "unexpected character"),
            ("'abc", "unterminated"),
            ("__import__", "invalid name"),
            ("99999999999999999999", "64 bits"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains(why), "{text}: {e}");
        }
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        assert!(parse(&deep).unwrap_err().contains("nested"));
    }
}
