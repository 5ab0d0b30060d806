//! The documents xacro works on, as owned trees: each element keeps its file and line (the
//! origin every error and the expanded URDF's line map name), whether it is in the xacro
//! namespace, and its attributes and children. Comments and processing instructions play no
//! part in a description and are dropped.

use super::super::error::{Ctx, Error};
use super::super::lines::LineIndex;
use super::super::urdf::read_document;
use roxmltree::Node;
use std::rc::Rc;

/// The namespace URIs xacro files declare (`xmlns:xacro="…"`), in their spellings in the wild.
pub(super) const NAMESPACES: &[&str] = &[
    "http://www.ros.org/wiki/xacro",
    "http://ros.org/wiki/xacro",
    "http://wiki.ros.org/xacro",
    "http://www.ros.org/xacro",
    "https://www.ros.org/wiki/xacro",
    "https://ros.org/wiki/xacro",
    "https://wiki.ros.org/xacro",
];

/// Whether `uri` is the xacro namespace.
fn is_xacro_namespace(uri: &str) -> bool {
    NAMESPACES.contains(&uri.trim_end_matches('/'))
}

/// Whether the element `n` is in the xacro namespace.
pub(crate) fn is_xacro_element(n: Node<'_, '_>) -> bool {
    n.is_element() && n.tag_name().namespace().is_some_and(is_xacro_namespace)
}

/// Where an element comes from: the file (as messages name it) and the 1-based line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Origin {
    pub(super) file: Rc<str>,
    pub(super) line: usize,
}

/// An attribute: in the xacro namespace (`xacro:name`) or not, its local name and value.
#[derive(Clone, Debug)]
pub(super) struct Attr {
    pub(super) xacro: bool,
    pub(super) name: String,
    pub(super) value: String,
}

/// A node of a document: an element or text.
#[derive(Clone, Debug)]
pub(super) enum XNode {
    Elem(Rc<Elem>),
    Text(Rc<str>),
}

/// An element.
#[derive(Clone, Debug)]
pub(super) struct Elem {
    /// In the xacro namespace (`xacro:macro`, a macro call).
    pub(super) xacro: bool,
    /// The local name.
    pub(super) name: String,
    pub(super) attrs: Vec<Attr>,
    pub(super) children: Vec<XNode>,
    pub(super) origin: Origin,
}

impl Elem {
    /// The value of the attribute `name` (outside the xacro namespace).
    pub(super) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|a| !a.xacro && a.name == name)
            .map(|a| a.value.as_str())
    }

    /// The element as messages name it: `<xacro:NAME>` or `<NAME>`.
    pub(super) fn tag(&self) -> String {
        if self.xacro {
            format!("<xacro:{}>", self.name)
        } else {
            format!("<{}>", self.name)
        }
    }
}

/// Parses `text` (the file `file`, as messages name it) within the parse's limits into its
/// root element.
pub(super) fn read(ctx: Ctx<'_>, text: &str) -> Result<Elem, Error> {
    let doc = read_document(ctx, text)?;
    let lines = LineIndex::new(text);
    let file: Rc<str> = Rc::from(ctx.file);
    // The depth is bounded by the limits `read_document` checked.
    Ok(convert(doc.root_element(), &lines, &file))
}

/// The owned tree of the element `n`.
fn convert(n: Node<'_, '_>, lines: &LineIndex, file: &Rc<str>) -> Elem {
    let attrs = n
        .attributes()
        .map(|a| Attr {
            xacro: a.namespace().is_some_and(is_xacro_namespace),
            name: a.name().to_string(),
            value: a.value().to_string(),
        })
        .collect();
    let children = n
        .children()
        .filter_map(|c| {
            if c.is_element() {
                Some(XNode::Elem(Rc::new(convert(c, lines, file))))
            } else if c.is_text() {
                c.text().map(|t| XNode::Text(Rc::from(t)))
            } else {
                None
            }
        })
        .collect();
    Elem {
        xacro: is_xacro_element(n),
        name: n.tag_name().name().to_string(),
        attrs,
        children,
        origin: Origin {
            file: file.clone(),
            line: lines.line(n.range().start),
        },
    }
}
