//! The checks a link or joint element passes before it is read: strict numbers, required
//! attributes and elements, at most one of each single element, supported joint types, and
//! the version-dependent rules of origins (1.1) and limits (1.2).

use super::{child, children, Version, Xml};
use crate::description::error::{Error, ErrorKind};
use crate::description::suggest;
use roxmltree::Node;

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
    ("calibration", "rising", 1),
    ("calibration", "falling", 1),
    ("safety_controller", "soft_lower_limit", 1),
    ("safety_controller", "soft_upper_limit", 1),
    ("safety_controller", "k_position", 1),
    ("safety_controller", "k_velocity", 1),
];

/// The URDF joint types dynctl reads (`planar` and `spherical`, the others URDF defines, are
/// refused as unsupported).
const JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating"];

/// The elements of which a joint has at most one.
const JOINT_SINGLES: &[&str] = &[
    "origin",
    "parent",
    "child",
    "axis",
    "limit",
    "calibration",
    "dynamics",
    "mimic",
    "safety_controller",
];

/// The elements of which an `<inertial>` has at most one.
const INERTIAL_SINGLES: &[&str] = &["origin", "mass", "inertia"];

/// The `<limit>` rates URDF 1.2 requires to be non-negative (the last three are new in 1.2).
const RATES: &[&str] = &["effort", "velocity", "acceleration", "deceleration", "jerk"];

/// Checks a `<link>` or `<joint>` element (`tag`) `n`.
pub(super) fn element(xml: Xml<'_>, tag: &str, n: Node<'_, '_>) -> Result<(), Error> {
    let Some(name) = n.attribute("name") else {
        return Err(xml.err(
            ErrorKind::Schema,
            n,
            format!("<{tag}> without a `name` attribute"),
        ));
    };
    let owner = format!("{tag} `{name}`");
    numbers(xml, &owner, n)?;
    origins(xml, &owner, n)?;
    if tag == "joint" {
        single(xml, &owner, n, JOINT_SINGLES)?;
        joint(xml, &owner, n)
    } else {
        single(xml, &owner, n, &["inertial"])?;
        link(xml, &owner, n)
    }
}

/// The components of `text` when it is exactly `count` finite numbers.
pub(in crate::description) fn components(text: &str, count: usize) -> Option<Vec<f64>> {
    let parts: Vec<f64> = text
        .split_whitespace()
        .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()?;
    (parts.len() == count).then_some(parts)
}

/// Strict parsing of every numeric attribute under `n` (finite, with the exact number of
/// components: `nan`, `inf` and stray words are errors, not dropped).
fn numbers(xml: Xml<'_>, owner: &str, n: Node<'_, '_>) -> Result<(), Error> {
    for d in n.descendants().filter(Node::is_element) {
        let tag = d.tag_name().name();
        for &(_, attr, count) in NUMERIC.iter().filter(|(t, _, _)| *t == tag) {
            let Some(v) = d.attribute(attr) else { continue };
            if components(v, count).is_none() {
                let what = if count == 1 {
                    "a finite number".to_string()
                } else {
                    format!("{count} finite numbers")
                };
                return Err(xml.err(
                    ErrorKind::InvalidNumber,
                    d,
                    format!("{owner}: <{tag} {attr}=\"{v}\">: expected {what}"),
                ));
            }
        }
    }
    Ok(())
}

/// Every `<origin quat_xyzw>` under `n`: URDF 1.1 or later (a 1.0 reader, Pinocchio's
/// included, would take the orientation as the identity), four finite numbers of non-zero
/// norm, and no `rpy` beside it.
fn origins(xml: Xml<'_>, owner: &str, n: Node<'_, '_>) -> Result<(), Error> {
    for o in n.descendants().filter(|d| d.has_tag_name("origin")) {
        let Some(v) = o.attribute("quat_xyzw") else {
            continue;
        };
        if xml.version < Version::QUATERNIONS {
            return Err(xml.err(
                ErrorKind::Schema,
                o,
                format!(
                    "{owner}: <origin quat_xyzw> is URDF 1.1; declare <robot version=\"1.1\"> \
                     or give the orientation as `rpy`"
                ),
            ));
        }
        if o.has_attribute("rpy") {
            return Err(xml.err(
                ErrorKind::Schema,
                o,
                format!("{owner}: <origin> has both `rpy` and `quat_xyzw`; give one"),
            ));
        }
        let norm = components(v, 4).map(|q| q.iter().map(|x| x * x).sum::<f64>());
        if !norm.is_some_and(|s| s > 0.0) {
            return Err(xml.err(
                ErrorKind::InvalidNumber,
                o,
                format!(
                    "{owner}: <origin quat_xyzw=\"{v}\">: expected 4 finite numbers, not all zero"
                ),
            ));
        }
    }
    Ok(())
}

/// At most one child element of `n` of each tag in `tags`.
fn single(xml: Xml<'_>, owner: &str, n: Node<'_, '_>, tags: &[&str]) -> Result<(), Error> {
    for &tag in tags {
        let mut found = children(n, tag);
        if let (Some(first), Some(second)) = (found.next(), found.next()) {
            let at = xml
                .line(first)
                .map_or(String::new(), |l| format!(", first on line {l}"));
            return Err(xml.err(
                ErrorKind::Schema,
                second,
                format!("{owner}: <{tag}> given twice{at}; give one"),
            ));
        }
    }
    Ok(())
}

/// Required parts and supported types of a joint.
fn joint(xml: Xml<'_>, owner: &str, n: Node<'_, '_>) -> Result<(), Error> {
    let ty = n.attribute("type").ok_or_else(|| {
        xml.err(
            ErrorKind::Schema,
            n,
            format!("{owner}: missing the `type` attribute"),
        )
    })?;
    match ty {
        // A floating joint is checked where the tree is known (only the base may float).
        _ if JOINT_TYPES.contains(&ty) => {}
        "planar" | "spherical" => {
            return Err(xml.err(
                ErrorKind::UnsupportedJoint,
                n,
                format!(
                    "{owner}: joint type `{ty}` is not supported (dynctl models trees of \
                     revolute, continuous, prismatic and fixed joints, on a fixed or \
                     free-flying base)"
                ),
            ))
        }
        _ => {
            return Err(xml.err(
                ErrorKind::UnsupportedJoint,
                n,
                format!("{owner}: {}", suggest::unknown_joint_type(ty, JOINT_TYPES)),
            ))
        }
    }
    for role in ["parent", "child"] {
        if child(n, role).and_then(|c| c.attribute("link")).is_none() {
            return Err(xml.err(
                ErrorKind::Schema,
                n,
                format!("{owner}: missing <{role} link=\"...\"/>"),
            ));
        }
    }
    for (tag, attr) in [
        ("limit", "velocity"),
        ("mimic", "joint"),
        ("axis", "xyz"),
        ("safety_controller", "k_velocity"),
    ] {
        required(xml, owner, child(n, tag), attr)?;
    }
    if let Some(lim) = child(n, "limit") {
        limit(xml, owner, lim)?;
    }
    Ok(())
}

/// `attr` on element `e`, when there is one.
fn required(xml: Xml<'_>, owner: &str, e: Option<Node<'_, '_>>, attr: &str) -> Result<(), Error> {
    match e {
        Some(e) if !e.has_attribute(attr) => {
            let tag = e.tag_name().name();
            let what = if tag == "limit" { "required " } else { "" };
            Err(xml.err(
                ErrorKind::Schema,
                e,
                format!("{owner}: <{tag}> lacks the {what}`{attr}` attribute"),
            ))
        }
        _ => Ok(()),
    }
}

/// URDF 1.2's rules for a `<limit>`: `lower` ≤ `upper`, and no negative rate.
fn limit(xml: Xml<'_>, owner: &str, lim: Node<'_, '_>) -> Result<(), Error> {
    if xml.version < Version::CHECKED_LIMITS {
        return Ok(());
    }
    // `lower` and `upper` have passed `numbers`; the 1.2 rates may be `inf` (no limit).
    let value = |attr: &str| lim.attribute(attr).map(|v| v.trim().parse::<f64>());
    if let (Some(Ok(lower)), Some(Ok(upper))) = (value("lower"), value("upper")) {
        if upper < lower {
            return Err(xml.err(
                ErrorKind::Schema,
                lim,
                format!("{owner}: <limit> upper {upper} is below lower {lower}"),
            ));
        }
    }
    for &attr in RATES {
        match value(attr) {
            None => {}
            Some(Ok(x)) if x >= 0.0 => {}
            Some(_) => {
                return Err(xml.err(
                    ErrorKind::InvalidNumber,
                    lim,
                    format!(
                        "{owner}: <limit {attr}=\"{}\">: expected a non-negative number",
                        lim.attribute(attr).unwrap_or_default()
                    ),
                ))
            }
        }
    }
    Ok(())
}

/// Required parts of a link's `<inertial>`.
fn link(xml: Xml<'_>, owner: &str, n: Node<'_, '_>) -> Result<(), Error> {
    let Some(inertial) = child(n, "inertial") else {
        return Ok(());
    };
    single(xml, owner, inertial, INERTIAL_SINGLES)?;
    let mass = child(inertial, "mass").ok_or_else(|| {
        xml.err(
            ErrorKind::Schema,
            inertial,
            format!("{owner}: <inertial> lacks <mass>"),
        )
    })?;
    required(xml, owner, Some(mass), "value")?;
    let inertia = child(inertial, "inertia").ok_or_else(|| {
        xml.err(
            ErrorKind::Schema,
            inertial,
            format!("{owner}: <inertial> lacks <inertia>"),
        )
    })?;
    for a in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"] {
        required(xml, owner, Some(inertia), a)?;
    }
    Ok(())
}
