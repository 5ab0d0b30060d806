//! The expansion walk, xacro's `eval_all`: attributes and text substituted, properties and
//! macros recorded, macro calls and blocks inserted, includes read in place, conditionals
//! kept or dropped, `xacro:element` / `xacro:attribute` built. Anything else in the xacro
//! namespace is an unknown macro: an error naming the element, never dropped.

use super::doc::{self, Attr, Elem, Origin, XNode};
use super::scope::{parse_params, Macro, MacroTable, Macros, Param, Scope, Slot, Table};
use super::value::Value;
use super::XacroOptions;
use crate::description::error::{Ctx, Error, ErrorKind};
use crate::description::limits::Limit;
use crate::description::options::Policy;
use std::collections::HashMap;
use std::path::PathBuf;
use std::rc::Rc;

/// How deep elements and macro calls may nest in the expansion, together (the walk recurses
/// once per level, within a test thread's 2 MiB stack; real descriptions nest a few dozen
/// levels, and a recursive macro without an end stops here with a message).
pub(super) const MAX_EXPANSION_DEPTH: usize = 200;

/// How deep property definitions may refer to one another when they are evaluated (each level
/// recurses through the evaluator).
pub(super) const MAX_PROPERTY_DEPTH: usize = 100;

/// A file being expanded: its path as read and as messages name it.
pub(super) struct Frame {
    pub(super) real: PathBuf,
    pub(super) shown: Rc<str>,
}

/// The state of one expansion.
pub(super) struct Expander<'a> {
    pub(super) policy: &'a Policy,
    pub(super) options: &'a XacroOptions,
    /// The arguments: the caller's, then `xacro:arg` defaults.
    pub(super) args: HashMap<String, String>,
    /// Every file read, in order (the top file first).
    pub(super) files: Vec<PathBuf>,
    /// The include stack (the top file at the bottom).
    pub(super) frames: Vec<Frame>,
    /// The macro calls being expanded: the macro and where it was called.
    calls: Vec<(String, Origin)>,
    /// The properties being evaluated (to report a circular definition).
    pub(super) resolving: Vec<String>,
    /// An error from a property evaluated inside an expression, with its own location.
    pub(super) pending: Option<Error>,
    /// Nodes visited and bytes of text produced (bounded by the limits).
    work: usize,
    bytes: usize,
    /// The nesting of elements and macro calls being expanded (an error leaves it as it is:
    /// the expansion ends there).
    depth: usize,
}

impl<'a> Expander<'a> {
    /// An expander for the file `real` (named `shown`).
    pub(super) fn new(
        policy: &'a Policy,
        options: &'a XacroOptions,
        real: PathBuf,
        shown: &str,
    ) -> Self {
        Expander {
            policy,
            options,
            args: options.args.iter().cloned().collect(),
            files: vec![real.clone()],
            frames: vec![Frame {
                real,
                shown: Rc::from(shown),
            }],
            calls: Vec::new(),
            resolving: Vec::new(),
            pending: None,
            work: 0,
            bytes: 0,
            depth: 0,
        }
    }

    /// An error at `origin`, naming the macro calls it is inside.
    pub(super) fn err(&self, origin: &Origin, kind: ErrorKind, detail: impl Into<String>) -> Error {
        let mut detail = format!("xacro: {}", detail.into());
        for (name, at) in self.calls.iter().rev() {
            detail.push_str(&format!(
                "\n  in macro `{name}` called at {}:{}",
                at.file, at.line
            ));
        }
        Error::new(kind, &*origin.file, Some(origin.line), detail)
    }

    /// Refuses a text longer than the byte limit.
    pub(super) fn check_len(&self, len: usize, origin: &Origin) -> Result<(), Error> {
        let max = self.policy.options.limits.max_bytes;
        if len > max {
            let ctx = Ctx {
                file: &origin.file,
                policy: self.policy,
            };
            return Err(Limit::Bytes.exceeded(ctx, Some(origin.line), Some(len)));
        }
        Ok(())
    }

    /// Counts a node visited and `bytes` of output; an error past the limits.
    fn count(&mut self, origin: &Origin, bytes: usize) -> Result<(), Error> {
        self.work += 1;
        self.bytes += bytes;
        let ctx = Ctx {
            file: &origin.file,
            policy: self.policy,
        };
        if self.work > self.policy.options.limits.max_nodes {
            return Err(Limit::Nodes.exceeded(ctx, Some(origin.line), None));
        }
        self.check_len(self.bytes, origin)
    }

    /// One level deeper (an element or a macro call); an error past [`MAX_EXPANSION_DEPTH`].
    fn enter(&mut self, origin: &Origin) -> Result<(), Error> {
        self.depth += 1;
        if self.depth > MAX_EXPANSION_DEPTH {
            let msg = format!(
                "the expansion nests deeper than {MAX_EXPANSION_DEPTH} elements and macro calls \
                 (a recursive macro without an end?)"
            );
            return Err(self.err(origin, ErrorKind::Xacro, msg));
        }
        Ok(())
    }

    /// Expands the document's root element.
    pub(super) fn root(&mut self, root: &Elem) -> Result<Elem, Error> {
        let macros = MacroTable::root();
        let scope = Table::root();
        self.element(root, root.name.clone(), &macros, &scope)
    }

    /// The output element of `e` named `name`: attributes substituted, children expanded.
    fn element(
        &mut self,
        e: &Elem,
        name: String,
        macros: &Macros,
        scope: &Scope,
    ) -> Result<Elem, Error> {
        self.enter(&e.origin)?;
        let mut attrs = Vec::with_capacity(e.attrs.len());
        for a in e.attrs.iter().filter(|a| !a.xacro) {
            let value = self.eval_str(&a.value, scope, &e.origin)?;
            self.count(&e.origin, value.len())?;
            attrs.push(Attr {
                xacro: false,
                name: a.name.clone(),
                value,
            });
        }
        let mut children = Vec::new();
        self.children(
            &e.children,
            macros,
            scope,
            &mut attrs,
            &mut children,
            &e.origin,
        )?;
        self.depth -= 1;
        Ok(Elem {
            xacro: false,
            name,
            attrs,
            children,
            origin: e.origin.clone(),
        })
    }

    /// Expands `nodes` into `out`; `attrs` are the enclosing output element's (for
    /// `xacro:attribute`), `at` the element holding the nodes (it locates errors in text).
    fn children(
        &mut self,
        nodes: &[XNode],
        macros: &Macros,
        scope: &Scope,
        attrs: &mut Vec<Attr>,
        out: &mut Vec<XNode>,
        at: &Origin,
    ) -> Result<(), Error> {
        for node in nodes {
            match node {
                XNode::Text(t) => {
                    let s = self.eval_str(t, scope, at)?;
                    self.count(at, s.len())?;
                    out.push(XNode::Text(Rc::from(s)));
                }
                XNode::Elem(e) if e.xacro => self.directive(e, macros, scope, attrs, out)?,
                XNode::Elem(e) => {
                    self.count(&e.origin, e.name.len())?;
                    let el = self.element(e, e.name.clone(), macros, scope)?;
                    out.push(XNode::Elem(Rc::new(el)));
                }
            }
        }
        Ok(())
    }

    /// A required attribute of a xacro element.
    fn required<'e>(&self, e: &'e Elem, name: &str) -> Result<&'e str, Error> {
        e.attr(name).ok_or_else(|| {
            self.err(
                &e.origin,
                ErrorKind::Xacro,
                format!("{} without the `{name}` attribute", e.tag()),
            )
        })
    }

    /// A xacro element.
    fn directive(
        &mut self,
        e: &Rc<Elem>,
        macros: &Macros,
        scope: &Scope,
        attrs: &mut Vec<Attr>,
        out: &mut Vec<XNode>,
    ) -> Result<(), Error> {
        self.count(&e.origin, 0)?;
        match e.name.as_str() {
            "property" => self.property(e, scope),
            "macro" => self.define_macro(e, macros),
            "arg" => {
                let name = self.required(e, "name")?.to_string();
                let default = self.required(e, "default")?;
                if !self.args.contains_key(&name) {
                    let v = self.eval_str(default, scope, &e.origin)?;
                    self.args.insert(name, v);
                }
                Ok(())
            }
            "include" => self.include(e, macros, scope, attrs, out),
            "if" | "unless" => {
                let cond = self.required(e, "value")?;
                let v = self.eval_text(cond, scope, &e.origin)?;
                let keep = self.boolean(&v, cond, e)? == (e.name == "if");
                if keep {
                    self.children(&e.children, macros, scope, attrs, out, &e.origin)?;
                }
                Ok(())
            }
            "insert_block" => self.insert_block(e, macros, scope, attrs, out),
            "element" => {
                let name_text = e
                    .attrs
                    .iter()
                    .find(|a| a.xacro && a.name == "name")
                    .map(|a| a.value.clone())
                    .ok_or_else(|| {
                        self.err(
                            &e.origin,
                            ErrorKind::Xacro,
                            "<xacro:element> without `xacro:name`",
                        )
                    })?;
                let name = self.eval_str(&name_text, scope, &e.origin)?;
                if name.is_empty() {
                    return Err(self.err(
                        &e.origin,
                        ErrorKind::Xacro,
                        "<xacro:element>: empty name",
                    ));
                }
                let el = self.element(e, name, macros, scope)?;
                out.push(XNode::Elem(Rc::new(el)));
                Ok(())
            }
            "attribute" => {
                let name = self.eval_str(self.required(e, "name")?, scope, &e.origin)?;
                let value = self.eval_str(self.required(e, "value")?, scope, &e.origin)?;
                if name.is_empty() {
                    return Err(self.err(
                        &e.origin,
                        ErrorKind::Xacro,
                        "<xacro:attribute>: empty name",
                    ));
                }
                attrs.retain(|a| a.name != name);
                attrs.push(Attr {
                    xacro: false,
                    name,
                    value,
                });
                Ok(())
            }
            "call" => {
                let name = self.eval_str(self.required(e, "macro")?, scope, &e.origin)?;
                self.call(e, &name, macros, scope, out)
            }
            name => {
                let name = name.to_string();
                self.call(e, &name, macros, scope, out)
            }
        }
    }

    /// xacro's boolean of a condition's value: `true`/`True`/`false`/`False` or an integer
    /// text, or the truth of a typed value.
    fn boolean(&self, v: &Value, cond: &str, e: &Elem) -> Result<bool, Error> {
        match v {
            Value::Str(s) => match &**s {
                "true" | "True" => Ok(true),
                "false" | "False" => Ok(false),
                s => super::value::parse_int(s).map(|i| i != 0).ok_or_else(|| {
                    self.err(
                        &e.origin,
                        ErrorKind::Xacro,
                        format!(
                            "{} value=\"{cond}\" evaluated to \"{s}\", which is not a boolean",
                            e.tag()
                        ),
                    )
                }),
            },
            v => Ok(v.truthy()),
        }
    }

    /// `<xacro:property>`: a value (lazy by default), a default, a block, or a removal.
    fn property(&mut self, e: &Rc<Elem>, scope: &Scope) -> Result<(), Error> {
        let name = self.eval_str(self.required(e, "name")?, scope, &e.origin)?;
        if !valid_name(&name) {
            let msg = format!("property name `{name}` is not a valid Python identifier");
            return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
        }
        let remove = match e.attr("remove") {
            Some(r) => {
                let v = self.eval_text(r, scope, &e.origin)?;
                self.boolean(&v, r, e)?
            }
            None => false,
        };
        let (value, default) = (e.attr("value"), e.attr("default"));
        if usize::from(value.is_some()) + usize::from(default.is_some()) + usize::from(remove) > 1 {
            let msg =
                format!("property `{name}`: `value`, `default` and `remove` exclude each other");
            return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
        }
        if remove {
            scope.remove(&name);
            return Ok(());
        }
        let value = match (value, default) {
            (Some(v), _) => v,
            (None, Some(_)) if scope.contains(&name) => return Ok(()),
            (None, Some(d)) => d,
            (None, None) => {
                scope.set(&format!("**{name}"), Slot::Block(e.clone()));
                return Ok(());
            }
        };
        let lazy_text = e.attr("lazy_eval").unwrap_or("true");
        let lazy_value = self.eval_text(lazy_text, scope, &e.origin)?;
        let mut lazy = self.boolean(&lazy_value, lazy_text, e)?;
        let target = match e.attr("scope") {
            Some("global") => {
                lazy = false;
                scope.top()
            }
            Some("parent") => {
                lazy = false;
                match scope.parent() {
                    Some(p) => p.clone(),
                    None => return Ok(()),
                }
            }
            Some(other) if !other.is_empty() => {
                let msg = format!("property `{name}`: unknown scope `{other}` (parent or global)");
                return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
            }
            _ => scope.clone(),
        };
        let slot = if lazy {
            match Value::literal(value) {
                Value::Str(_) => Slot::Lazy(Rc::from(value), e.origin.clone()),
                v => Slot::Value(v),
            }
        } else {
            match self.eval_text(value, scope, &e.origin)? {
                Value::Str(s) => Slot::Value(Value::literal(&s)),
                v => Slot::Value(v),
            }
        };
        target.set(&name, slot);
        Ok(())
    }

    /// `<xacro:macro name params>`.
    fn define_macro(&mut self, e: &Rc<Elem>, macros: &Macros) -> Result<(), Error> {
        let name = self.required(e, "name")?;
        let name = name.strip_prefix("xacro:").unwrap_or(name).to_string();
        if name == "call" || name.contains('.') {
            let msg =
                format!("invalid macro name `{name}` (`call` and names with `.` are reserved)");
            return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
        }
        let params = parse_params(e.attr("params").unwrap_or(""))
            .map_err(|m| self.err(&e.origin, ErrorKind::Xacro, format!("macro `{name}`: {m}")))?;
        macros.set(Macro {
            name,
            params,
            body: e.clone(),
        });
        Ok(())
    }

    /// `<xacro:insert_block name>`: a `**` block's children, or a `*` block itself, expanded
    /// where it is inserted.
    fn insert_block(
        &mut self,
        e: &Rc<Elem>,
        macros: &Macros,
        scope: &Scope,
        attrs: &mut Vec<Attr>,
        out: &mut Vec<XNode>,
    ) -> Result<(), Error> {
        let name = self.eval_str(self.required(e, "name")?, scope, &e.origin)?;
        let found = [format!("**{name}"), format!("*{name}")]
            .into_iter()
            .enumerate()
            .find_map(|(k, key)| match scope.find(&key) {
                Some((_, Slot::Block(b))) => Some((k == 0, b)),
                _ => None,
            });
        let Some((content_only, block)) = found else {
            let msg = format!("undefined block `{name}`");
            return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
        };
        if content_only {
            self.children(&block.children, macros, scope, attrs, out, &block.origin)
        } else {
            let el = self.element(&block, block.name.clone(), macros, scope)?;
            out.push(XNode::Elem(Rc::new(el)));
            Ok(())
        }
    }

    /// `<xacro:include filename [optional]>`: the file's root's children, expanded in place
    /// with the includer's properties and macros.
    fn include(
        &mut self,
        e: &Rc<Elem>,
        macros: &Macros,
        scope: &Scope,
        attrs: &mut Vec<Attr>,
        out: &mut Vec<XNode>,
    ) -> Result<(), Error> {
        let spec = self.required(e, "filename")?;
        let fail = |x: &Self, msg: String| x.err(&e.origin, ErrorKind::Xacro, msg);
        if e.attr("ns").is_some() {
            return Err(fail(
                self,
                "<xacro:include ns=…> (namespaced includes) is not supported by dynctl".into(),
            ));
        }
        let optional = match e.attr("optional") {
            Some(o) => {
                let v = self.eval_text(o, scope, &e.origin)?;
                self.boolean(&v, o, e)?
            }
            None => false,
        };
        let name = self.eval_str(spec, scope, &e.origin)?;
        if name.contains(['*', '?', '[']) {
            return Err(fail(
                self,
                format!("<xacro:include filename=\"{name}\">: globbing is not supported by dynctl"),
            ));
        }
        let path = self.package_url(&name).map_err(|m| fail(self, m))?;
        let (real, shown) = self.relative(&path);
        if self.frames.iter().any(|f| f.real == real) {
            return Err(fail(
                self,
                format!("{} includes itself (an include cycle)", real.display()),
            ));
        }
        let text = match self.read_file(&real) {
            Ok(t) => t,
            Err(_) if optional && !real.exists() => return Ok(()),
            Err(m) => {
                let msg = format!("<xacro:include filename=\"{name}\">: {m}");
                return Err(self.err(&e.origin, ErrorKind::Io, msg));
            }
        };
        let ctx = Ctx {
            file: &shown,
            policy: self.policy,
        };
        let root = doc::read(ctx, &text)?;
        self.frames.push(Frame { real, shown });
        let result = self.children(&root.children, macros, scope, attrs, out, &root.origin);
        self.frames.pop();
        result
    }

    /// A macro call: `<xacro:NAME attr="…">blocks</xacro:NAME>`.
    fn call(
        &mut self,
        e: &Rc<Elem>,
        name: &str,
        macros: &Macros,
        scope: &Scope,
        out: &mut Vec<XNode>,
    ) -> Result<(), Error> {
        let Some(m) = macros.get(name) else {
            let msg = format!(
                "unknown macro or unsupported xacro element <xacro:{name}> (dynctl's xacro \
                 knows property, macro, arg, include, if, unless, insert_block, element, \
                 attribute, call, and the macros defined before this point)"
            );
            return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
        };
        self.enter(&e.origin)?;
        let local = Table::child(scope);
        let local_macros = MacroTable::child(macros);
        let mut unset: Vec<&Param> = m.params.iter().collect();
        for a in e.attrs.iter().filter(|a| !a.xacro || e.name == "call") {
            if e.name == "call" && a.name == "macro" {
                continue;
            }
            let Some(k) = unset.iter().position(|p| p.name == a.name) else {
                let msg = format!("macro `{name}` has no parameter `{}`", a.name);
                return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
            };
            unset.remove(k);
            let v = match self.eval_text(&a.value, scope, &e.origin)? {
                Value::Str(s) => Value::literal(&s),
                v => v,
            };
            local.set(&a.name, Slot::Value(v));
        }
        self.bind_blocks(e, &m, &mut unset, macros, scope, &local)?;
        for p in unset {
            let v = match (&p.default, p.forward) {
                (_, true) if scope.contains(&p.name) => {
                    let text = format!("${{{}}}", p.name);
                    self.eval_text(&text, scope, &e.origin)?
                }
                (Some(d), _) => self.eval_text(d, scope, &e.origin)?,
                (None, _) => {
                    let msg = format!(
                        "macro `{name}`: parameter `{}` is not given and has no default",
                        p.name
                    );
                    return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
                }
            };
            let v = match v {
                Value::Str(s) => Value::literal(&s),
                v => v,
            };
            local.set(&p.name, Slot::Value(v));
        }
        self.calls.push((name.to_string(), e.origin.clone()));
        let mut ignored = Vec::new();
        let result = self.children(
            &m.body.children,
            &local_macros,
            &local,
            &mut ignored,
            out,
            &m.body.origin,
        );
        self.calls.pop();
        self.depth -= 1;
        result
    }

    /// Binds a macro call's child elements (expanded in the caller's scope) to the macro's
    /// block parameters, in order; removes those from `unset`.
    fn bind_blocks(
        &mut self,
        e: &Rc<Elem>,
        m: &Macro,
        unset: &mut Vec<&Param>,
        macros: &Macros,
        scope: &Scope,
        local: &Scope,
    ) -> Result<(), Error> {
        let mut ignored = Vec::new();
        let mut blocks = Vec::new();
        self.children(
            &e.children,
            macros,
            scope,
            &mut ignored,
            &mut blocks,
            &e.origin,
        )?;
        let mut blocks = blocks.into_iter().filter_map(|n| match n {
            XNode::Elem(b) => Some(b),
            XNode::Text(_) => None,
        });
        let mut k = 0;
        while k < unset.len() {
            if !unset[k].name.starts_with('*') {
                k += 1;
                continue;
            }
            let Some(block) = blocks.next() else {
                let msg = format!(
                    "macro `{}`: not enough blocks for `{}`",
                    m.name, unset[k].name
                );
                return Err(self.err(&e.origin, ErrorKind::Xacro, msg));
            };
            local.set(&unset[k].name, Slot::Block(block));
            unset.remove(k);
        }
        if let Some(extra) = blocks.next() {
            let msg = format!("macro `{}`: unused block <{}>", m.name, extra.name);
            return Err(self.err(&extra.origin, ErrorKind::Xacro, msg));
        }
        Ok(())
    }
}

/// Whether `name` is a Python identifier that is not a keyword (xacro's `is_valid_name`) and
/// does not start with `__`.
fn valid_name(name: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&name)
        && !name.starts_with("__")
}
