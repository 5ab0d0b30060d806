//! MJCF `<equality>` constraints, read and returned beside the model for the constrained
//! dynamics to come: the run-time model is a tree and has no place for loop closures.

use super::source::El;
use super::Mj;
use crate::description::error::{Error, ErrorKind};
use crate::description::tree::RawLink;
use std::collections::HashSet;
use std::fmt;

/// An equality constraint of an MJCF description (`<equality>`): read, checked (the bodies or
/// sites it names exist) and reported, not part of the model's dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// What it constrains.
    pub kind: ConstraintKind,
    /// Its `name`, when it has one.
    pub name: Option<String>,
    /// The first body or site (`body1`, `site1`; for the other kinds their first element).
    pub first: String,
    /// The second body or site (`body2`, `site2`); `None`: the world.
    pub second: Option<String>,
    /// Whether `first` and `second` name sites rather than bodies.
    pub sites: bool,
    /// Whether it is active at the start (`active`, default `true`).
    pub active: bool,
    /// The file and line it was written at.
    pub file: String,
    /// The 1-based line.
    pub line: usize,
}

/// The kinds of [`Constraint`].
#[derive(Clone, Debug, PartialEq)]
pub enum ConstraintKind {
    /// `<connect>`: a ball joint; the point `anchor` of the first body (its frame) coincides
    /// with the same point seen from the second.
    Connect {
        /// The anchor, in the first body's frame (zero with sites: their origins).
        anchor: [f64; 3],
    },
    /// `<weld>`: the two frames keep a relative pose.
    Weld {
        /// The point about which torques are measured, in the second body's frame.
        anchor: [f64; 3],
        /// The relative pose `[x y z w qx qy qz]` as written (MuJoCo's order), `None`: the
        /// pose at the initial configuration.
        relpose: Option<[f64; 7]>,
        /// `torquescale` (default 1).
        torque_scale: f64,
    },
    /// Another kind (`joint`, `tendon`, `flex`, `distance`): named, not read further.
    Other {
        /// The element's tag.
        element: String,
    },
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match &self.kind {
            ConstraintKind::Connect { .. } => "connect",
            ConstraintKind::Weld { .. } => "weld",
            ConstraintKind::Other { element } => element.as_str(),
        };
        write!(f, "{kind}")?;
        if let Some(n) = &self.name {
            write!(f, " `{n}`")?;
        }
        let what = if self.sites { "site" } else { "body" };
        let second = self.second.as_deref().unwrap_or("world");
        write!(f, ": {what} `{}` to `{second}`", self.first)?;
        match &self.kind {
            ConstraintKind::Connect { anchor } => write!(f, ", anchor {anchor:?}")?,
            ConstraintKind::Weld { relpose, .. } => match relpose {
                Some(p) => write!(f, ", relpose {p:?}")?,
                None => write!(f, ", relpose as at q0")?,
            },
            ConstraintKind::Other { .. } => {}
        }
        if !self.active {
            write!(f, " (inactive)")?;
        }
        write!(f, " [{}:{}]", self.file, self.line)
    }
}

/// The constraints of every `<equality>` among `top`; `links` are the model's bodies and
/// sites (the names the constraints may use).
pub(super) fn read<'a>(
    mj: &Mj<'a>,
    top: &[El<'a>],
    links: &[RawLink],
) -> Result<Vec<Constraint>, Error> {
    let names: HashSet<&str> = links.iter().map(|l| l.name.as_str()).collect();
    let mut out = Vec::new();
    for &eq in top.iter().filter(|e| e.tag() == "equality") {
        for el in mj.src.children(eq) {
            out.push(constraint(mj, el, &names)?);
        }
    }
    Ok(out)
}

/// One constraint element.
fn constraint<'a>(mj: &Mj<'a>, el: El<'a>, names: &HashSet<&str>) -> Result<Constraint, Error> {
    let tag = el.tag();
    let owner = format!("<equality>: <{tag}>");
    let sites = el.attribute("site1").is_some();
    let (a, b) = match (tag, sites) {
        ("connect" | "weld", false) => ("body1", "body2"),
        ("connect" | "weld", true) => ("site1", "site2"),
        ("joint", _) => ("joint1", "joint2"),
        ("tendon", _) => ("tendon1", "tendon2"),
        ("flex", _) => ("flex", "flex2"),
        ("distance", _) => ("geom1", "geom2"),
        _ => {
            return Err(mj.src.err(
                ErrorKind::Schema,
                el,
                format!("{owner} is not an equality constraint (MJCF's are connect, weld, joint, tendon, flex)"),
            ))
        }
    };
    let first = el.attribute(a).ok_or_else(|| {
        mj.src
            .err(ErrorKind::Schema, el, format!("{owner} lacks `{a}`"))
    })?;
    let second = el.attribute(b);
    if matches!(tag, "connect" | "weld") {
        for name in std::iter::once(first).chain(second) {
            if name != "world" && !names.contains(name) {
                return Err(mj.src.err(
                    ErrorKind::UnknownLink,
                    el,
                    format!(
                        "{owner}: {} `{name}` does not exist",
                        if sites { "site" } else { "body" }
                    ),
                ));
            }
        }
    }
    let vector = |attr: &'a str| -> Result<[f64; 3], Error> {
        mj.own(el, attr)
            .map(|v| mj.numbers::<3>(v, &owner))
            .transpose()
            .map(Option::unwrap_or_default)
    };
    let kind = match tag {
        "connect" => ConstraintKind::Connect {
            anchor: vector("anchor")?,
        },
        "weld" => ConstraintKind::Weld {
            anchor: vector("anchor")?,
            relpose: mj
                .own(el, "relpose")
                .map(|v| mj.numbers::<7>(v, &owner))
                .transpose()?,
            torque_scale: mj
                .own(el, "torquescale")
                .map(|v| mj.number(v, &owner))
                .transpose()?
                .unwrap_or(1.0),
        },
        other => ConstraintKind::Other {
            element: other.to_string(),
        },
    };
    Ok(Constraint {
        kind,
        name: el.attribute("name").map(str::to_string),
        first: first.to_string(),
        second: second.map(str::to_string),
        sites,
        active: el.attribute("active") != Some("false"),
        file: mj.src.file(el).to_string(),
        line: mj.src.line(el),
    })
}
