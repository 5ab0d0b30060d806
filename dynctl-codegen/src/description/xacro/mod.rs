//! xacro, the XML macro language robot vendors ship their URDF in, expanded to URDF before it
//! is parsed. Every error names the file and line in the xacro source — through includes and
//! macro expansion (with the chain of macro calls) — and so do the URDF parser's errors about
//! the expanded robot, through the expansion's line map.
//!
//! Supported: `xacro:property` (values, lazily evaluated as xacro does; defaults, blocks,
//! `scope`, `remove`), `xacro:arg` and `$(arg …)`, `xacro:macro` with default (`p:=1`),
//! forwarded (`p:=^|1`) and block (`*origin`, `**content`) parameters, `xacro:insert_block`,
//! `xacro:include` (relative to the including file; `$(find pkg)` and `package://pkg/…`
//! through [`XacroOptions::packages`], else `ROS_PACKAGE_PATH` / `AMENT_PREFIX_PATH`),
//! `xacro:if`/`xacro:unless`, `xacro:element`, `xacro:attribute`, `xacro:call`, `${…}`
//! expressions with Python's semantics (numbers, strings, comparisons, `and`/`or`/`not`, `in`,
//! conditional expressions, `math` functions and constants, `xacro.load_yaml(…)` with
//! `['key']` and `.key` access), and `$(dirname)`, `$(env …)`, `$(optenv …)`, `$(eval …)`.
//! Anything else in the xacro namespace is refused with an error naming it.

mod doc;
mod eval;
mod expand;
mod expr;
mod include;
mod output;
mod scope;
mod text;
mod value;
mod yaml;

pub(crate) use doc::is_xacro_element;

use super::error::{Ctx, Error};
use super::options::{Policy, Warning};
use doc::Origin;
use std::path::{Path, PathBuf};

/// How xacro files are expanded: the arguments (`$(arg NAME)`) and the packages
/// (`$(find NAME)`, `package://NAME/…`).
///
/// ```
/// use dynctl_codegen::XacroOptions;
/// let options = XacroOptions::default().arg("ur_type", "ur5e").package("ur_description", "vendor/ur");
/// assert_eq!(options.args, [("ur_type".to_string(), "ur5e".to_string())]);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct XacroOptions {
    /// `NAME=VALUE` pairs, overriding each `<xacro:arg name="NAME" default="…"/>`.
    pub args: Vec<(String, String)>,
    /// `NAME=DIR` pairs: the directory of each package `$(find NAME)` and `package://NAME/…`
    /// name (a later pair for the same name wins). A package not listed is looked up on
    /// `ROS_PACKAGE_PATH` (a directory `NAME` in one of its directories), then as
    /// `share/NAME` under an `AMENT_PREFIX_PATH` prefix.
    pub packages: Vec<(String, PathBuf)>,
}

impl XacroOptions {
    /// With the argument `name` set to `value`.
    pub fn arg(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.args.push((name.into(), value.into()));
        self
    }

    /// With package `name` at `dir`.
    pub fn package(mut self, name: impl Into<String>, dir: impl Into<PathBuf>) -> Self {
        self.packages.push((name.into(), dir.into()));
        self
    }
}

/// An expanded xacro document: URDF text, where each of its lines came from, and the files
/// read.
pub(crate) struct Expansion {
    pub(crate) text: String,
    lines: Vec<Origin>,
    /// Every file read (the top file, includes, YAML files), in order.
    pub(crate) files: Vec<PathBuf>,
}

impl Expansion {
    /// The xacro source of line `line` of the expanded text.
    fn origin(&self, line: Option<usize>) -> Option<&Origin> {
        self.lines.get(line?.checked_sub(1)?)
    }

    /// An error about the expanded text, located in the xacro source.
    pub(crate) fn relocate(&self, e: Error) -> Error {
        match self.origin(e.line()) {
            Some(o) => Error::new(e.kind(), &*o.file, Some(o.line), e.detail()),
            None => e,
        }
    }

    /// A warning about the expanded text, located in the xacro source.
    pub(crate) fn relocate_warning(&self, w: Warning) -> Warning {
        match self.origin(w.line()) {
            Some(o) => w.relocated(&o.file, o.line),
            None => w,
        }
    }
}

/// Whether the xacro `text` is a macro library: every element under its root is a definition
/// (`xacro:macro`, `xacro:property`, `xacro:arg`, `xacro:include`) and at least one is a
/// macro, so that it expands to a robot without links (other files include it and call its
/// macros). Decided on the file's own text, before expansion, so a library whose includes name
/// packages not installed is still one; a text that is no well-formed XML is not.
///
/// ```
/// use dynctl_codegen::is_xacro_macro_library;
/// let ns = "xmlns:xacro=\"http://www.ros.org/wiki/xacro\"";
/// let lib = format!("<robot {ns}><xacro:macro name=\"m\" params=\"\"><link name=\"a\"/></xacro:macro></robot>");
/// assert!(is_xacro_macro_library(&lib));
/// let robot = format!("<robot {ns}><xacro:macro name=\"m\" params=\"\"/><link name=\"a\"/></robot>");
/// assert!(!is_xacro_macro_library(&robot));
/// ```
pub fn is_macro_library(text: &str) -> bool {
    let Ok(doc) = roxmltree::Document::parse(text) else {
        return false;
    };
    let mut macros = 0;
    for child in doc.root_element().children().filter(|n| n.is_element()) {
        if !is_xacro_element(child) {
            return false;
        }
        match child.tag_name().name() {
            "macro" => macros += 1,
            "property" | "arg" | "include" => {}
            _ => return false,
        }
    }
    macros > 0
}

/// Whether the XML `text` declares the xacro namespace (then it is expanded before it is
/// read as URDF).
pub(crate) fn declares_namespace(text: &str) -> bool {
    doc::NAMESPACES.iter().any(|ns| text.contains(ns))
}

/// Expands the xacro document `text`, read from `path` and named `file` in messages (files it
/// includes are named by their path relative to it), within the limits of `policy`.
pub(crate) fn expand(
    text: &str,
    file: &str,
    path: &Path,
    options: &XacroOptions,
    policy: &Policy,
) -> Result<Expansion, Error> {
    let ctx = Ctx { file, policy };
    let root = doc::read(ctx, text)?;
    let mut x = expand::Expander::new(policy, options, path.to_path_buf(), file);
    let robot = x.root(&root)?;
    let out = output::write(&robot);
    Ok(Expansion {
        text: out.text,
        lines: out.lines,
        files: x.files,
    })
}
