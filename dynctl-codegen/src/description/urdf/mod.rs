//! URDF: one roxmltree pass reads the links and joints, with their line numbers, after strict
//! checks (`checks`: finite numbers with exact component counts, required attributes, single
//! elements, joint types). Visuals, collisions and materials play no part in the dynamics and
//! are not read.

mod checks;
mod read;

use super::error::{Ctx, Error, ErrorKind};
use super::options::Policy;
use super::tree::{self, RawRobot};
use dynctl_runtime::{Model, DEFAULT_GRAVITY};
use roxmltree::{Document, Node};

/// The URDF version a `<robot version="MAJOR.MINOR">` declares (1.0 when absent).
/// Later versions add `quat_xyzw` origins (1.1) and checked limits (1.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Version(u32, u32);

impl Version {
    /// URDF 1.1: `<origin quat_xyzw>`.
    const QUATERNIONS: Version = Version(1, 1);
    /// URDF 1.2: `<limit>` values checked (ordered bounds, non-negative rates).
    const CHECKED_LIMITS: Version = Version(1, 2);

    /// The declared version (1.0 without the attribute); `Err` with the attribute's text
    /// when it is not `MAJOR.MINOR`.
    fn of<'a>(robot: Node<'a, '_>) -> Result<Version, &'a str> {
        let Some(v) = robot.attribute("version") else {
            return Ok(Version(1, 0));
        };
        v.trim()
            .split_once('.')
            .and_then(|(major, minor)| Some(Version(major.parse().ok()?, minor.parse().ok()?)))
            .ok_or(v)
    }
}

/// The document being read: errors, line numbers and the declared version.
#[derive(Clone, Copy)]
pub(super) struct Xml<'a, 'i> {
    pub(super) ctx: Ctx<'a>,
    pub(super) doc: &'a Document<'i>,
    pub(super) version: Version,
}

impl Xml<'_, '_> {
    /// The 1-based line where `n` starts.
    pub(super) fn line(&self, n: Node<'_, '_>) -> Option<usize> {
        Some(self.doc.text_pos_at(n.range().start).row as usize)
    }

    /// An error located at `n`.
    pub(super) fn err(&self, kind: ErrorKind, n: Node<'_, '_>, detail: impl Into<String>) -> Error {
        self.ctx.err(kind, self.line(n), detail)
    }
}

/// Parses URDF text; `file` names it in errors and warnings (collected in `policy`).
pub(crate) fn parse(text: &str, file: &str, policy: &Policy) -> Result<Model, Error> {
    let ctx = Ctx { file, policy };
    let doc = Document::parse(text).map_err(|e| {
        ctx.err(
            ErrorKind::Syntax,
            Some(e.pos().row as usize),
            format!("malformed XML: {e}"),
        )
    })?;
    let robot = doc.root_element();
    let line = Some(doc.text_pos_at(robot.range().start).row as usize);
    let version = Version::of(robot).map_err(|v| {
        ctx.err(
            ErrorKind::Schema,
            line,
            format!("<robot version=\"{v}\">: expected MAJOR.MINOR (e.g. 1.0)"),
        )
    })?;
    let xml = Xml {
        ctx,
        doc: &doc,
        version,
    };
    if robot.tag_name().name() != "robot" {
        return Err(xml.err(
            ErrorKind::Schema,
            robot,
            format!(
                "root element is <{}>, expected <robot>",
                robot.tag_name().name()
            ),
        ));
    }
    let x_links: Vec<Node<'_, '_>> = children(robot, "link").collect();
    let x_joints: Vec<Node<'_, '_>> = children(robot, "joint").collect();
    for (tag, list) in [("link", &x_links), ("joint", &x_joints)] {
        for &n in list {
            checks::element(xml, tag, n)?;
        }
    }
    let links = x_links.iter().map(|&n| read::link(xml, n)).collect();
    let joints = x_joints
        .iter()
        .map(|&n| read::joint(xml, n))
        .collect::<Result<_, _>>()?;
    tree::build(
        ctx,
        RawRobot {
            name: robot.attribute("name").unwrap_or_default().to_string(),
            links,
            joints,
            gravity: DEFAULT_GRAVITY,
        },
    )
}

/// The child elements of `n` named `tag`.
fn children<'a, 'i: 'a>(n: Node<'a, 'i>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

/// The child element named `tag` (the checks reject a second one where it matters).
fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}
