//! MJCF default classes: the top-level `<default>` is class `main`, each nested
//! `<default class="NAME">` a child class inheriting its parent's values. An element's
//! attribute is its own, else its class's (its `class=`, else the `childclass` of the nearest
//! enclosing body that has one, else `main`), else that class's parent's, up to `main`.

use super::source::{El, Sources};
use crate::description::error::{Error, ErrorKind};
use std::collections::HashMap;

/// The class every element falls back to.
pub(super) const MAIN: &str = "main";

/// The elements whose defaults dynctl reads.
const DEFAULTED: &[&str] = &["joint", "geom", "site"];

/// One `<default>` class.
struct Class<'a> {
    /// The enclosing class (`None` for `main`).
    parent: Option<&'a str>,
    /// Its `joint`, `geom` and `site` elements.
    items: Vec<El<'a>>,
}

/// The default classes of a model.
pub(super) struct Classes<'a> {
    map: HashMap<&'a str, Class<'a>>,
}

/// An element that takes defaults, with the class it resolves to.
#[derive(Clone, Copy)]
pub(super) struct Item<'a> {
    pub(super) el: El<'a>,
    pub(super) class: &'a str,
}

/// An attribute as found: the element it is written on (the item or a `<default>` entry)
/// and its text.
#[derive(Clone, Copy)]
pub(super) struct Val<'a> {
    pub(super) el: El<'a>,
    pub(super) name: &'a str,
    pub(super) text: &'a str,
}

impl<'a> Classes<'a> {
    /// Reads the `<default>` trees among `top` (the children of `<mujoco>`).
    pub(super) fn read(src: &Sources<'a>, top: &[El<'a>]) -> Result<Self, Error> {
        let mut map: HashMap<&'a str, Class<'a>> = HashMap::new();
        let mut lines: HashMap<&'a str, El<'a>> = HashMap::new();
        let mut stack: Vec<(El<'a>, Option<&'a str>)> = top
            .iter()
            .rev()
            .filter(|e| e.tag() == "default")
            .map(|&e| (e, None))
            .collect();
        while let Some((el, parent)) = stack.pop() {
            let name = match (el.attribute("class"), parent) {
                (Some(name), _) => name,
                (None, None) => MAIN,
                (None, Some(_)) => {
                    return Err(src.err(
                        ErrorKind::Schema,
                        el,
                        "a nested <default> without a `class` attribute",
                    ))
                }
            };
            if let Some(&first) = lines.get(name) {
                return Err(src.err(
                    ErrorKind::Duplicate,
                    el,
                    format!(
                        "<default class=\"{name}\">: the class is defined twice (first at {}:{})",
                        src.file(first),
                        src.line(first)
                    ),
                ));
            }
            lines.insert(name, el);
            let children = src.children(el);
            let items = children
                .iter()
                .copied()
                .filter(|c| DEFAULTED.contains(&c.tag()))
                .collect();
            map.insert(name, Class { parent, items });
            let nested = children.iter().rev().filter(|c| c.tag() == "default");
            stack.extend(nested.map(|&c| (c, Some(name))));
        }
        Ok(Classes { map })
    }

    /// The class of `el`: its `class` attribute (which must name a class), else `inherited`.
    pub(super) fn item(
        &self,
        src: &Sources<'a>,
        el: El<'a>,
        inherited: &'a str,
    ) -> Result<Item<'a>, Error> {
        let class = match el.attribute("class") {
            Some(c) => self.known(src, el, c)?,
            None => inherited,
        };
        Ok(Item { el, class })
    }

    /// `name` when it is a class (`main` always is), else an error at `el`.
    pub(super) fn known(
        &self,
        src: &Sources<'a>,
        el: El<'a>,
        name: &'a str,
    ) -> Result<&'a str, Error> {
        if name == MAIN || self.map.contains_key(name) {
            return Ok(name);
        }
        let mut names: Vec<&str> = self.map.keys().copied().collect();
        names.sort_unstable();
        Err(src.err(
            ErrorKind::Schema,
            el,
            format!(
                "<{}>: class `{name}` is not defined (classes: {})",
                el.tag(),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ),
        ))
    }

    /// The attribute `name` of `item`: its own, else its class chain's.
    pub(super) fn attr(&self, item: Item<'a>, name: &'a str) -> Option<Val<'a>> {
        if let Some(text) = item.el.attribute(name) {
            return Some(Val {
                el: item.el,
                name,
                text,
            });
        }
        self.inherited(item.el.tag(), item.class, name)
    }

    /// The attribute `name` of a `<tag>` in class `class` or its ancestors.
    pub(super) fn inherited(&self, tag: &str, class: &'a str, name: &'a str) -> Option<Val<'a>> {
        let mut class = Some(class);
        // A class's ancestors are fewer than the classes (the tree has no cycle).
        for _ in 0..=self.map.len() {
            let c = self.map.get(class?)?;
            let found = c.items.iter().find(|e| e.tag() == tag);
            if let Some(text) = found.and_then(|e| e.attribute(name)) {
                return Some(Val {
                    el: *found?,
                    name,
                    text,
                });
            }
            class = c.parent;
        }
        None
    }
}
