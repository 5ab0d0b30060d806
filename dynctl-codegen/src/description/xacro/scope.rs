//! Property and macro tables: each macro call opens a child of the caller's tables (xacro's
//! scoping is dynamic: a macro body sees the properties of the place it is called from), an
//! include shares its includer's. A property is stored as its text and evaluated at its first
//! use, in the table that defines it (xacro's lazy evaluation).

use super::doc::{Elem, Origin};
use super::value::Value;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// What a property name holds.
#[derive(Clone, Debug)]
pub(super) enum Slot {
    /// Text not evaluated yet, and where it was defined.
    Lazy(Rc<str>, Origin),
    /// An evaluated value.
    Value(Value),
    /// A block (`*name`, `**name` and block properties): an element to insert.
    Block(Rc<Elem>),
}

/// One table of properties and its parent.
#[derive(Debug, Default)]
pub(super) struct Table {
    slots: RefCell<HashMap<String, Slot>>,
    parent: Option<Scope>,
}

/// A shared table of properties.
pub(super) type Scope = Rc<Table>;

impl Table {
    /// The global table.
    pub(super) fn root() -> Scope {
        Rc::new(Table::default())
    }

    /// A child of `parent` (a macro call's local scope).
    pub(super) fn child(parent: &Scope) -> Scope {
        Rc::new(Table {
            slots: RefCell::default(),
            parent: Some(parent.clone()),
        })
    }

    /// The parent table, if any.
    pub(super) fn parent(&self) -> Option<&Scope> {
        self.parent.as_ref()
    }

    /// The outermost table (the global scope).
    pub(super) fn top(self: &Scope) -> Scope {
        let mut t = self.clone();
        while let Some(p) = t.parent.clone() {
            t = p;
        }
        t
    }

    /// The table in this chain that defines `name`, with the slot.
    pub(super) fn find(self: &Scope, name: &str) -> Option<(Scope, Slot)> {
        let mut t = Some(self.clone());
        while let Some(table) = t {
            if let Some(slot) = table.slots.borrow().get(name) {
                return Some((table.clone(), slot.clone()));
            }
            t = table.parent.clone();
        }
        None
    }

    /// Whether `name` is defined in this chain.
    pub(super) fn contains(self: &Scope, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// Defines `name` in this table.
    pub(super) fn set(&self, name: &str, slot: Slot) {
        self.slots.borrow_mut().insert(name.to_string(), slot);
    }

    /// Removes `name` from this table and its ancestors.
    pub(super) fn remove(self: &Scope, name: &str) {
        let mut t = Some(self.clone());
        while let Some(table) = t {
            table.slots.borrow_mut().remove(name);
            t = table.parent.clone();
        }
    }
}

/// A macro parameter: `name`, `*block`, `**content`, with `:=default` or `:=^|default`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Param {
    /// The name as written, with its stars.
    pub(super) name: String,
    /// `:=^`: the caller's property of the same name is the default.
    pub(super) forward: bool,
    /// The default text.
    pub(super) default: Option<String>,
}

/// A macro definition.
#[derive(Debug)]
pub(super) struct Macro {
    pub(super) name: String,
    pub(super) params: Vec<Param>,
    pub(super) body: Rc<Elem>,
}

/// One table of macros and its parent.
#[derive(Debug, Default)]
pub(super) struct MacroTable {
    macros: RefCell<HashMap<String, Rc<Macro>>>,
    parent: Option<Macros>,
}

/// A shared table of macros.
pub(super) type Macros = Rc<MacroTable>;

impl MacroTable {
    /// The global table.
    pub(super) fn root() -> Macros {
        Rc::new(MacroTable::default())
    }

    /// A child of `parent`.
    pub(super) fn child(parent: &Macros) -> Macros {
        Rc::new(MacroTable {
            macros: RefCell::default(),
            parent: Some(parent.clone()),
        })
    }

    /// The macro `name` in this chain.
    pub(super) fn get(self: &Macros, name: &str) -> Option<Rc<Macro>> {
        let mut t = Some(self.clone());
        while let Some(table) = t {
            if let Some(m) = table.macros.borrow().get(name) {
                return Some(m.clone());
            }
            t = table.parent.clone();
        }
        None
    }

    /// Defines (or redefines) a macro in this table.
    pub(super) fn set(&self, m: Macro) {
        self.macros.borrow_mut().insert(m.name.clone(), Rc::new(m));
    }
}

/// Parses a macro's `params` attribute: names separated by blanks, each with an optional
/// default (`name:=value`, `name=value`, `name:=^`, `name:=^|value`; a value may be quoted
/// with `'…'` or `"…"` to hold blanks, or be a `${…}` or `$(…)`).
pub(super) fn parse_params(text: &str) -> Result<Vec<Param>, String> {
    let mut out = Vec::new();
    let mut rest = text.trim_start();
    while !rest.is_empty() {
        let name_len = rest
            .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
            .unwrap_or(rest.len());
        let name = rest[..name_len].to_string();
        let after = rest[name_len..].trim_start();
        let assign = after.strip_prefix(":=").or_else(|| after.strip_prefix('='));
        let Some(value) = assign else {
            if name.is_empty() {
                return Err(format!("bad parameter list `{text}`"));
            }
            out.push(Param {
                name,
                forward: false,
                default: None,
            });
            rest = after;
            continue;
        };
        let value = value.trim_start();
        let (forward, value) = match value.strip_prefix('^') {
            Some(v) => (true, v.strip_prefix('|').unwrap_or(v)),
            None => (false, value),
        };
        let len = default_len(value);
        let default = Some(value[..len].to_string()).filter(|d| !d.is_empty());
        if name.is_empty() {
            return Err(format!("a default without a parameter name in `{text}`"));
        }
        out.push(Param {
            name,
            forward,
            default,
        });
        rest = value[len..].trim_start();
    }
    Ok(out)
}

/// The length of a default value at the start of `s`: up to a blank outside quotes, or one
/// `${…}` / `$(…)`.
fn default_len(s: &str) -> usize {
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if s.starts_with(open) {
            if let Some(end) = s.find(close) {
                return end + 1;
            }
        }
    }
    let mut quote = None;
    for (k, c) in s.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '\'' || c == '"' => quote = Some(c),
            None if c.is_whitespace() => return k,
            None => {}
        }
    }
    s.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(name: &str, forward: bool, default: Option<&str>) -> Param {
        Param {
            name: name.into(),
            forward,
            default: default.map(Into::into),
        }
    }

    #[test]
    fn parameters_read_as_xacro_reads_them() {
        let params = parse_params(
            "prefix *origin **content mass:=1.5 name='a b' x:=${2*y} r:=^ s:=^|0.1 t=$(arg q)",
        )
        .unwrap();
        assert_eq!(
            params,
            vec![
                p("prefix", false, None),
                p("*origin", false, None),
                p("**content", false, None),
                p("mass", false, Some("1.5")),
                p("name", false, Some("'a b'")),
                p("x", false, Some("${2*y}")),
                p("r", true, None),
                p("s", true, Some("0.1")),
                p("t", false, Some("$(arg q)")),
            ]
        );
    }
}
