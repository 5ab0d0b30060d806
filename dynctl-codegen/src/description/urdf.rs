//! URDF: urdf-rs reads the data; a roxmltree pass over the same text supplies line numbers and
//! the checks urdf-rs skips (strict numbers, required attributes, joint types).

use super::error::{Ctx, Error, ErrorKind};
use super::options::Policy;
use super::tree::{self, RawInertial, RawJoint, RawKind, RawLink, RawRobot};
use dynctl_runtime::model::rpy_matrix;
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, JointKind, JointLimits, Mimic, Model, DEFAULT_GRAVITY};
use roxmltree::{Document, Node};
use std::borrow::Cow;

/// Numeric attributes checked strictly: element, attribute, number of components.
const NUMERIC: &[(&str, &str, usize)] = &[
    ("origin", "xyz", 3),
    ("origin", "rpy", 3),
    ("axis", "xyz", 3),
    ("mass", "value", 1),
    ("inertia", "ixx", 1),
    ("inertia", "iyy", 1),
    ("inertia", "izz", 1),
    ("inertia", "ixy", 1),
    ("inertia", "ixz", 1),
    ("inertia", "iyz", 1),
    ("limit", "lower", 1),
    ("limit", "upper", 1),
    ("limit", "effort", 1),
    ("limit", "velocity", 1),
    ("mimic", "multiplier", 1),
    ("mimic", "offset", 1),
    ("dynamics", "damping", 1),
    ("dynamics", "friction", 1),
];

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
    let line_of = |n: Node<'_, '_>| Some(doc.text_pos_at(n.range().start).row as usize);
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(ctx.err(
            ErrorKind::Schema,
            line_of(robot),
            format!(
                "root element is <{}>, expected <robot>",
                robot.tag_name().name()
            ),
        ));
    }
    let elems = |tag: &'static str| {
        robot
            .children()
            .filter(move |n| n.is_element() && n.tag_name().name() == tag)
    };
    let x_links: Vec<Node<'_, '_>> = elems("link").collect();
    let x_joints: Vec<Node<'_, '_>> = elems("joint").collect();

    // The checks urdf-rs does not make, with positions.
    for (tag, list) in [("link", &x_links), ("joint", &x_joints)] {
        for &n in list {
            let Some(name) = n.attribute("name") else {
                return Err(ctx.err(
                    ErrorKind::Schema,
                    line_of(n),
                    format!("<{tag}> without a `name` attribute"),
                ));
            };
            let owner = format!("{tag} `{name}`");
            check_numbers(ctx, &owner, n, &line_of)?;
            if tag == "joint" {
                check_joint(ctx, &owner, n, &line_of)?;
            } else {
                check_link(ctx, &owner, n, &line_of)?;
            }
        }
    }

    let data = urdf_rs::read_from_string(&for_urdf_rs(&doc, text))
        .map_err(|e| ctx.err(ErrorKind::Syntax, None, format!("invalid URDF: {e}")))?;
    let same = |a: &[Node<'_, '_>], b: Vec<&str>| {
        a.len() == b.len() && a.iter().zip(b).all(|(n, s)| n.attribute("name") == Some(s))
    };
    if !same(
        &x_links,
        data.links.iter().map(|l| l.name.as_str()).collect(),
    ) || !same(
        &x_joints,
        data.joints.iter().map(|j| j.name.as_str()).collect(),
    ) {
        return Err(ctx.err(
            ErrorKind::Syntax,
            None,
            "urdf-rs and the XML reader disagree on the links and joints of this file",
        ));
    }

    let links = data
        .links
        .iter()
        .zip(&x_links)
        .map(|(l, &n)| raw_link(l, n, line_of(n)))
        .collect();
    let mut joints = Vec::with_capacity(data.joints.len());
    for (j, &n) in data.joints.iter().zip(&x_joints) {
        joints.push(raw_joint(ctx, j, n, line_of(n))?);
    }
    tree::build(
        ctx,
        RawRobot {
            name: data.name,
            links,
            joints,
            gravity: DEFAULT_GRAVITY,
        },
    )
}

/// The text urdf-rs reads: `<texture/>` elements without a `filename` (iCub's and Romeo's
/// exporters write them; urdf-rs requires the attribute, and textures play no part in the
/// dynamics) are cut out. Line numbers come from `doc`, so the cut does not shift them.
fn for_urdf_rs<'t>(doc: &Document<'_>, text: &'t str) -> Cow<'t, str> {
    let cuts: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("texture") && n.attribute("filename").is_none())
        .map(|n| n.range())
        .collect();
    if cuts.is_empty() {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for cut in cuts {
        out.push_str(&text[at..cut.start]);
        at = cut.end;
    }
    out.push_str(&text[at..]);
    Cow::Owned(out)
}

/// A link as urdf-rs read it (`n`: its element, for what urdf-rs does not say).
fn raw_link(l: &urdf_rs::Link, n: Node<'_, '_>, line: Option<usize>) -> RawLink {
    let inertial = child(n, "inertial").map(|_| {
        let i = &l.inertial;
        RawInertial {
            mass: i.mass.value,
            com: i.origin.xyz.0,
            rot: rpy_matrix(i.origin.rpy.0),
            i: [
                i.inertia.ixx,
                i.inertia.iyy,
                i.inertia.izz,
                i.inertia.ixy,
                i.inertia.ixz,
                i.inertia.iyz,
            ],
        }
    });
    RawLink {
        name: l.name.clone(),
        line,
        inertial,
        offset: None,
    }
}

/// A joint as urdf-rs read it (`n`: its element, for which attributes were given).
fn raw_joint(
    ctx: Ctx<'_>,
    j: &urdf_rs::Joint,
    n: Node<'_, '_>,
    line: Option<usize>,
) -> Result<RawJoint, Error> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            RawKind::Moving(JointKind::Revolute)
        }
        urdf_rs::JointType::Prismatic => RawKind::Moving(JointKind::Prismatic),
        urdf_rs::JointType::Fixed => RawKind::Fixed,
        urdf_rs::JointType::Floating => RawKind::Floating,
        ref other => {
            return Err(ctx.err(
                ErrorKind::UnsupportedJoint,
                line,
                format!("joint `{}`: type {other:?} is not supported", j.name),
            ))
        }
    };
    let mimic = j.mimic.as_ref().map(|m| Mimic {
        joint: m.joint.clone(),
        multiplier: m.multiplier.unwrap_or(1.0),
        offset: m.offset.unwrap_or(0.0),
    });
    Ok(RawJoint {
        name: j.name.clone(),
        line,
        kind,
        parent: j.parent.link.clone(),
        child: j.child.link.clone(),
        origin: pose(j.origin.xyz.0, j.origin.rpy.0),
        // urdf-rs defaults a missing <axis> to (1, 0, 0), as the URDF specification says.
        axis: j.axis.xyz.0,
        limits: match kind {
            RawKind::Moving(_) => joint_limits(j, n),
            RawKind::Fixed | RawKind::Floating => None,
        },
        mimic,
        // damping → F_v, friction → F_c (URDF has no armature: a YAML key or an option)
        actuator: Actuator {
            viscous: j.dynamics.as_ref().map_or(0.0, |d| d.damping),
            coulomb: j.dynamics.as_ref().map_or(0.0, |d| d.friction),
            ..Actuator::default()
        },
    })
}

/// The limits of a moving joint: a continuous joint's positions are unbounded; attributes
/// urdf-rs defaults are taken as given only when present (a missing effort is unbounded).
fn joint_limits(j: &urdf_rs::Joint, n: Node<'_, '_>) -> Option<JointLimits> {
    let continuous = j.joint_type == urdf_rs::JointType::Continuous;
    let Some(x) = child(n, "limit") else {
        return continuous.then_some(JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        });
    };
    let lim = &j.limit;
    let given = |attr: &str, value: f64, default: f64| {
        if x.has_attribute(attr) {
            value
        } else {
            default
        }
    };
    let (lower, upper) = if continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (
            given("lower", lim.lower, 0.0),
            given("upper", lim.upper, 0.0),
        )
    };
    Some(JointLimits {
        lower,
        upper,
        velocity: lim.velocity,
        effort: given("effort", lim.effort, f64::INFINITY),
    })
}

/// A placement from URDF `xyz` and `rpy`.
pub(crate) fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose<f64> {
    let rot: Mat3<f64> = rpy_matrix(rpy);
    Pose {
        rot,
        trans: Vec3(xyz),
    }
}

/// The first child element named `tag`.
fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// Strict parsing of every numeric attribute under `n` (urdf-rs drops unparsable components
/// of vectors and accepts `nan` and `inf`).
fn check_numbers(
    ctx: Ctx<'_>,
    owner: &str,
    n: Node<'_, '_>,
    line_of: &dyn Fn(Node<'_, '_>) -> Option<usize>,
) -> Result<(), Error> {
    for d in n.descendants().filter(Node::is_element) {
        let tag = d.tag_name().name();
        for &(_, attr, count) in NUMERIC.iter().filter(|(t, _, _)| *t == tag) {
            let Some(v) = d.attribute(attr) else { continue };
            let parts: Vec<Option<f64>> = v
                .split_whitespace()
                .map(|s| s.parse::<f64>().ok())
                .collect();
            let ok = parts.len() == count && parts.iter().all(|p| p.is_some_and(f64::is_finite));
            if !ok {
                let what = if count == 1 {
                    "a finite number".to_string()
                } else {
                    format!("{count} finite numbers")
                };
                return Err(ctx.err(
                    ErrorKind::InvalidNumber,
                    line_of(d),
                    format!("{owner}: <{tag} {attr}=\"{v}\">: expected {what}"),
                ));
            }
        }
    }
    Ok(())
}

/// Required parts and supported types of a joint.
fn check_joint(
    ctx: Ctx<'_>,
    owner: &str,
    n: Node<'_, '_>,
    line_of: &dyn Fn(Node<'_, '_>) -> Option<usize>,
) -> Result<(), Error> {
    let line = line_of(n);
    let ty = n.attribute("type").ok_or_else(|| {
        ctx.err(
            ErrorKind::Schema,
            line,
            format!("{owner}: missing the `type` attribute"),
        )
    })?;
    match ty {
        // A floating joint is checked where the tree is known (only the base may float).
        "revolute" | "continuous" | "prismatic" | "fixed" | "floating" => {}
        "planar" | "spherical" => {
            return Err(ctx.err(
                ErrorKind::UnsupportedJoint,
                line,
                format!(
                    "{owner}: joint type `{ty}` is not supported (dynctl models trees of \
                     revolute, continuous, prismatic and fixed joints, on a fixed or \
                     free-flying base)"
                ),
            ))
        }
        _ => {
            return Err(ctx.err(
                ErrorKind::UnsupportedJoint,
                line,
                format!("{owner}: unknown joint type `{ty}`"),
            ))
        }
    }
    for role in ["parent", "child"] {
        let link = child(n, role).and_then(|c| c.attribute("link"));
        if link.is_none() {
            return Err(ctx.err(
                ErrorKind::Schema,
                line,
                format!("{owner}: missing <{role} link=\"...\"/>"),
            ));
        }
    }
    if let Some(lim) = child(n, "limit") {
        if !matches!(ty, "fixed" | "floating") && !lim.has_attribute("velocity") {
            return Err(ctx.err(
                ErrorKind::Schema,
                line_of(lim),
                format!("{owner}: <limit> lacks the required `velocity` attribute"),
            ));
        }
    }
    if let Some(m) = child(n, "mimic") {
        if !m.has_attribute("joint") {
            return Err(ctx.err(
                ErrorKind::Schema,
                line_of(m),
                format!("{owner}: <mimic> lacks the `joint` attribute"),
            ));
        }
    }
    if let Some(a) = child(n, "axis") {
        if !a.has_attribute("xyz") {
            return Err(ctx.err(
                ErrorKind::Schema,
                line_of(a),
                format!("{owner}: <axis> lacks the `xyz` attribute"),
            ));
        }
    }
    Ok(())
}

/// Required parts of a link's `<inertial>`.
fn check_link(
    ctx: Ctx<'_>,
    owner: &str,
    n: Node<'_, '_>,
    line_of: &dyn Fn(Node<'_, '_>) -> Option<usize>,
) -> Result<(), Error> {
    let Some(inertial) = child(n, "inertial") else {
        return Ok(());
    };
    let line = line_of(inertial);
    let mass = child(inertial, "mass").ok_or_else(|| {
        ctx.err(
            ErrorKind::Schema,
            line,
            format!("{owner}: <inertial> lacks <mass>"),
        )
    })?;
    if !mass.has_attribute("value") {
        return Err(ctx.err(
            ErrorKind::Schema,
            line_of(mass),
            format!("{owner}: <mass> lacks the `value` attribute"),
        ));
    }
    let inertia = child(inertial, "inertia").ok_or_else(|| {
        ctx.err(
            ErrorKind::Schema,
            line,
            format!("{owner}: <inertial> lacks <inertia>"),
        )
    })?;
    for a in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"] {
        if !inertia.has_attribute(a) {
            return Err(ctx.err(
                ErrorKind::Schema,
                line_of(inertia),
                format!("{owner}: <inertia> lacks the `{a}` attribute"),
            ));
        }
    }
    Ok(())
}
