//! Substitution in attribute values and text: `${expression}`, `$(extension)` (`arg`, `find`,
//! `dirname`, `env`, `optenv`, `cwd`, `eval`) and the `$${` / `$$(` escapes, as xacro's lexer
//! splits them; and the expression environment (properties, `load_yaml`, `arg`).

use super::doc::Origin;
use super::eval::{eval, Env};
use super::expand::{Expander, MAX_PROPERTY_DEPTH};
use super::expr::parse;
use super::scope::{Scope, Slot};
use super::value::Value;
use super::yaml;
use crate::description::error::{Error, ErrorKind};
use std::rc::Rc;

/// A piece of a text as xacro's lexer reads it.
enum Piece<'t> {
    /// Plain text.
    Text(&'t str),
    /// `${…}`: the expression inside.
    Expr(&'t str),
    /// `$(…)`: the extension inside.
    Extension(&'t str),
}

/// Splits `text` into pieces: `$$…{` and `$$…(` (an escape: one `$` less), `${` up to the next
/// `}`, `$(` up to the next `)`, and text.
fn lex(text: &str) -> Result<Vec<Piece<'_>>, String> {
    let mut out = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let dollars = rest.bytes().take_while(|&b| b == b'$').count();
        let next = rest.as_bytes().get(dollars).copied();
        if dollars >= 2 && matches!(next, Some(b'{' | b'(')) {
            out.push(Piece::Text(&rest[1..=dollars]));
            rest = &rest[dollars + 1..];
        } else if dollars == 1 && matches!(next, Some(b'{' | b'(')) {
            let close = if next == Some(b'{') { '}' } else { ')' };
            let Some(end) = rest.find(close) else {
                return Err(format!("unterminated `{}` in `{text}`", &rest[..2]));
            };
            let inner = &rest[2..end];
            out.push(if close == '}' {
                Piece::Expr(inner)
            } else {
                Piece::Extension(inner)
            });
            rest = &rest[end + 1..];
        } else {
            // Text up to the next `$` that starts a substitution or escape.
            let mut end = dollars.max(1);
            while end < rest.len() && rest.as_bytes()[end] != b'$' {
                end += 1;
            }
            out.push(Piece::Text(&rest[..end]));
            rest = &rest[end..];
        }
    }
    Ok(out)
}

/// The expression environment of one evaluation: the expander and the scope.
struct Names<'e, 'a> {
    x: &'e mut Expander<'a>,
    scope: Scope,
    /// `$(eval …)`: names are the arguments, not properties.
    args_only: bool,
}

impl Env for Names<'_, '_> {
    fn property(&mut self, name: &str) -> Result<Option<Value>, String> {
        if self.args_only {
            return Ok(match name {
                "true" => Some(Value::Bool(true)),
                "false" => Some(Value::Bool(false)),
                _ => self.x.args.get(name).map(|v| Value::literal(v)),
            });
        }
        let Some((table, slot)) = self.scope.find(name) else {
            return Ok(None);
        };
        match slot {
            Slot::Value(v) => Ok(Some(v)),
            Slot::Block(_) => Err(format!("`{name}` is a block, not a value")),
            Slot::Lazy(text, origin) => {
                if self.x.resolving.len() >= MAX_PROPERTY_DEPTH {
                    return Err(format!(
                        "property definitions refer to one another deeper than \
                         {MAX_PROPERTY_DEPTH} levels"
                    ));
                }
                if self.x.resolving.iter().any(|n| n == name) {
                    let chain = self.x.resolving.join(" -> ");
                    return Err(format!("circular property definition: {chain} -> {name}"));
                }
                self.x.resolving.push(name.to_string());
                let v = self.x.eval_text(&text, &table, &origin);
                self.x.resolving.pop();
                match v {
                    Ok(v) => {
                        let v = match v {
                            Value::Str(s) => Value::literal(&s),
                            v => v,
                        };
                        table.set(name, Slot::Value(v.clone()));
                        Ok(Some(v))
                    }
                    Err(e) => {
                        let msg = e.detail().to_string();
                        self.x.pending.get_or_insert(e);
                        Err(msg)
                    }
                }
            }
        }
    }

    fn load_yaml(&mut self, path: &str) -> Result<Value, String> {
        let (real, _) = self.x.relative(path);
        let text = self
            .x
            .read_file(&real)
            .map_err(|e| format!("load_yaml('{path}'): {e}"))?;
        let limits = self.x.policy.options.limits;
        yaml::parse(&text, limits.max_nodes, limits.max_depth, limits.max_bytes)
            .map_err(|e| format!("load_yaml('{path}'): {}: {e}", real.display()))
    }

    fn arg(&mut self, name: &str) -> Result<Value, String> {
        self.x
            .args
            .get(name)
            .map(|v| Value::str(v.as_str()))
            .ok_or_else(|| format!("undefined argument `{name}` (declare it with <xacro:arg>)"))
    }

    fn max_len(&self) -> usize {
        self.x.policy.options.limits.max_bytes
    }
}

impl Expander<'_> {
    /// Evaluates the substitutions of `text` in `scope` (`origin` locates errors): a text that
    /// is one `${…}` gives the expression's value, typed; otherwise the pieces joined as a
    /// string.
    pub(super) fn eval_text(
        &mut self,
        text: &str,
        scope: &Scope,
        origin: &Origin,
    ) -> Result<Value, Error> {
        if !text.contains('$') {
            return Ok(Value::str(text));
        }
        let pieces = lex(text).map_err(|e| self.err(origin, ErrorKind::Xacro, e))?;
        let mut values = Vec::with_capacity(pieces.len());
        for piece in &pieces {
            values.push(match piece {
                Piece::Text(t) => Value::str(*t),
                Piece::Expr(e) => self.expression(e, scope, origin, false)?,
                Piece::Extension(e) => self.extension(e, scope, origin)?,
            });
        }
        if values.len() == 1 {
            return Ok(values.pop().unwrap_or(Value::None));
        }
        let mut out = String::new();
        for v in &values {
            out.push_str(&v.to_string());
            self.check_len(out.len(), origin)?;
        }
        Ok(Value::Str(Rc::from(out)))
    }

    /// The string of `text`'s substitutions.
    pub(super) fn eval_str(
        &mut self,
        text: &str,
        scope: &Scope,
        origin: &Origin,
    ) -> Result<String, Error> {
        let s = self.eval_text(text, scope, origin)?.to_string();
        self.check_len(s.len(), origin)?;
        Ok(s)
    }

    /// The value of the expression `text` (its own substitutions first).
    fn expression(
        &mut self,
        text: &str,
        scope: &Scope,
        origin: &Origin,
        args_only: bool,
    ) -> Result<Value, Error> {
        let inner = self.eval_str(text, scope, origin)?;
        let result = parse(&inner).and_then(|e| {
            let mut names = Names {
                x: self,
                scope: scope.clone(),
                args_only,
            };
            eval(&e, &mut names)
        });
        result.map_err(|msg| {
            self.pending.take().unwrap_or_else(|| {
                self.err(
                    origin,
                    ErrorKind::Xacro,
                    format!("{msg}, in the expression `${{{text}}}`"),
                )
            })
        })
    }

    /// The value of the extension `$(text)`.
    fn extension(&mut self, text: &str, scope: &Scope, origin: &Origin) -> Result<Value, Error> {
        let inner = self.eval_str(text, scope, origin)?;
        let inner = inner.trim();
        if let Some(expr) = inner.strip_prefix("eval ") {
            let v = self.expression(expr, scope, origin, true)?;
            return Ok(Value::str(v.to_string()));
        }
        let words: Vec<&str> = inner.split_whitespace().collect();
        let fail = |x: &Self, msg: String| x.err(origin, ErrorKind::Xacro, msg);
        let out = match words.as_slice() {
            ["arg", name] => match self.args.get(*name) {
                Some(v) => v.clone(),
                None => {
                    let msg = format!(
                        "undefined argument `$(arg {name})`: declare it with <xacro:arg \
                         name=\"{name}\" default=\"…\"/> or pass it (`--xacro-arg {name}=VALUE`, \
                         `Builder::xacro_arg`, `xacro_args = {{ {name} = \"…\" }}`)"
                    );
                    return Err(fail(self, msg));
                }
            },
            ["find", pkg] => match self.find(pkg) {
                Some(dir) => dir.display().to_string(),
                None => return Err(fail(self, self.unknown_package(pkg))),
            },
            ["dirname"] => self.dirname().display().to_string(),
            ["cwd"] => std::env::current_dir()
                .map(|d| d.display().to_string())
                .unwrap_or_default(),
            ["env", name] => match std::env::var(name) {
                Ok(v) => v,
                Err(_) => {
                    let msg = format!("environment variable `{name}` is not set, in `$({inner})`");
                    return Err(fail(self, msg));
                }
            },
            ["optenv", name, default @ ..] => {
                std::env::var(name).unwrap_or_else(|_| default.join(" "))
            }
            _ => {
                let msg = format!(
                    "unsupported substitution `$({inner})`; dynctl's xacro knows arg, find, \
                     dirname, env, optenv, cwd and eval"
                );
                return Err(fail(self, msg));
            }
        };
        Ok(Value::str(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<String> {
        lex(text)
            .unwrap()
            .iter()
            .map(|p| match p {
                Piece::Text(t) => format!("T{t}"),
                Piece::Expr(e) => format!("E{e}"),
                Piece::Extension(e) => format!("X{e}"),
            })
            .collect()
    }

    #[test]
    fn text_splits_as_xacros_lexer_splits_it() {
        assert_eq!(kinds("${a}"), ["Ea"]);
        assert_eq!(kinds("x${a}_$(arg b)y"), ["Tx", "Ea", "T_", "Xarg b", "Ty"]);
        assert_eq!(kinds("$${a}"), ["T${", "Ta}"]);
        assert_eq!(kinds("a $ b $"), ["Ta ", "T$ b ", "T$"]);
        assert!(lex("${a").is_err());
    }
}
