//! URDF: one roxmltree pass reads the links and joints, with their line numbers, after strict
//! checks (`checks`: finite numbers with exact component counts, required attributes, single
//! elements, joint types). Visuals, collisions and materials play no part in the dynamics and
//! are not read.

mod checks;
mod read;

// Shared with the MJCF reader: strict numbers, quaternions and the limited XML parse.
pub(in crate::description) use checks::components;
pub(in crate::description) use read::quaternion_matrix;

use super::error::{Ctx, Error, ErrorKind};
use super::limits::{self, Limit};
use super::lines::LineIndex;
use super::options::Policy;
use super::tree::{self, RawRobot};
use super::xacro;
use dynctl_runtime::{Model, DEFAULT_GRAVITY};
use roxmltree::{Document, Node, ParsingOptions};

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
pub(super) struct Xml<'a> {
    pub(super) ctx: Ctx<'a>,
    /// The line starts of the text (roxmltree's `text_pos_at` rescans the text from its start
    /// at each call: quadratic over a document's elements).
    pub(super) lines: &'a LineIndex,
    pub(super) version: Version,
}

impl Xml<'_> {
    /// The 1-based line where `n` starts.
    pub(super) fn line(&self, n: Node<'_, '_>) -> Option<usize> {
        Some(self.lines.line(n.range().start))
    }

    /// An error located at `n`.
    pub(super) fn err(&self, kind: ErrorKind, n: Node<'_, '_>, detail: impl Into<String>) -> Error {
        self.ctx.err(kind, self.line(n), detail)
    }
}

/// Parses URDF text; `file` names it in errors and warnings (collected in `policy`).
pub(crate) fn parse(text: &str, file: &str, policy: &Policy) -> Result<Model, Error> {
    let ctx = Ctx { file, policy };
    let doc = read_document(ctx, text)?;
    let lines = LineIndex::new(text);
    let robot = doc.root_element();
    let line = Some(lines.line(robot.range().start));
    let version = Version::of(robot).map_err(|v| {
        ctx.err(
            ErrorKind::Schema,
            line,
            format!("<robot version=\"{v}\">: expected MAJOR.MINOR (e.g. 1.0)"),
        )
    })?;
    let xml = Xml {
        ctx,
        lines: &lines,
        version,
    };
    if robot.tag_name().name() != "robot" {
        return Err(xml.err(
            ErrorKind::Schema,
            robot,
            match robot.tag_name().name() {
                "mujoco" => "root element is <mujoco>: this is an MJCF (MuJoCo) file, not URDF \
                             (load it as MJCF: `load_model` or `Format::detect` choose MJCF for \
                             a `<mujoco>` root, or `Format::Mjcf`)"
                    .to_string(),
                other => format!("root element is <{other}>, expected <robot>"),
            },
        ));
    }
    refuse_xacro(xml, robot)?;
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

/// Refuses a document with an element in the xacro namespace: read as plain URDF, its macros
/// would be skipped and a smaller robot read.
fn refuse_xacro(xml: Xml<'_>, robot: Node<'_, '_>) -> Result<(), Error> {
    match robot.descendants().find(|n| xacro::is_xacro_element(*n)) {
        None => Ok(()),
        Some(n) => Err(xml.err(
            ErrorKind::Xacro,
            n,
            format!(
                "<xacro:{}> is xacro, which this URDF reader does not expand: load the file \
                 by path (a `.xacro` file, or one that declares the xacro namespace, is \
                 expanded) or parse it as `Format::Xacro`",
                n.tag_name().name()
            ),
        )),
    }
}

/// Parses the XML within the size, node and depth limits of the parse's options.
pub(in crate::description) fn read_document<'i>(
    ctx: Ctx<'_>,
    text: &'i str,
) -> Result<Document<'i>, Error> {
    let limits = ctx.policy.options.limits;
    limits::check_bytes(ctx, text.len())?;
    let options = ParsingOptions {
        nodes_limit: u32::try_from(limits.max_nodes).unwrap_or(u32::MAX),
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| match e {
        roxmltree::Error::NodesLimitReached => Limit::Nodes.exceeded(ctx, None, None),
        roxmltree::Error::UnknownNamespace(ref prefix, pos) if prefix == "xacro" => ctx.err(
            ErrorKind::Xacro,
            Some(pos.row as usize),
            format!(
                "malformed XML: {e}: a xacro file must declare \
                 xmlns:xacro=\"http://www.ros.org/wiki/xacro\""
            ),
        ),
        e => ctx.err(
            ErrorKind::Syntax,
            Some(e.pos().row as usize),
            format!("malformed XML: {e}"),
        ),
    })?;
    // The depth of elements in elements, in one pass over the nodes in document order (each
    // parent before its children; roxmltree parses without recursion, and the ceiling refuses
    // what no description looks like, as the YAML parser does).
    let mut depth = vec![0_usize; doc.descendants().count()];
    for n in doc.descendants().filter(Node::is_element) {
        let above = n.parent().map_or(0, |p| depth[p.id().get_usize()]);
        depth[n.id().get_usize()] = above + 1;
        if above + 1 > limits.max_depth {
            let line = LineIndex::new(text).line(n.range().start);
            return Err(Limit::Depth.exceeded(ctx, Some(line), None));
        }
    }
    Ok(doc)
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
