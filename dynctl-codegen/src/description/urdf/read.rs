//! Reading checked `<link>` and `<joint>` elements into the format-independent raw tree, with
//! the URDF specification's defaults for what is left out.

use super::checks::components;
use super::{child, Xml};
use crate::description::error::{Error, ErrorKind};
use crate::description::tree::{pose, RawInertial, RawJoint, RawKind, RawLink};
use dynctl_runtime::model::snap;
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, JointKind, JointLimits, Mimic};
use roxmltree::Node;

/// A joint's axis when it has no `<axis>`: (1, 0, 0), as the URDF specification says.
const DEFAULT_AXIS: [f64; 3] = [1.0, 0.0, 0.0];

/// The `K` components of numeric attribute `attr` of `e`, `None` when absent (`checks` has
/// rejected every malformed value, so a present one parses).
fn numbers<const K: usize>(e: Option<Node<'_, '_>>, attr: &str) -> Option<[f64; K]> {
    components(e?.attribute(attr)?, K)?.try_into().ok()
}

/// A scalar attribute of `e`, or `default`.
fn number(e: Option<Node<'_, '_>>, attr: &str, default: f64) -> f64 {
    numbers::<1>(e, attr).map_or(default, |[x]| x)
}

/// The placement an `<origin>` gives (identity when absent): `xyz`, and `rpy` or `quat_xyzw`
/// (`checks` has rejected a `quat_xyzw` before URDF 1.1 and one beside `rpy`).
fn origin(o: Option<Node<'_, '_>>) -> Pose<f64> {
    let xyz = numbers(o, "xyz").unwrap_or_default();
    match numbers::<4>(o, "quat_xyzw") {
        Some(q) => Pose {
            rot: quaternion_matrix(q),
            trans: Vec3(xyz),
        },
        None => pose(xyz, numbers(o, "rpy").unwrap_or_default()),
    }
}

/// The rotation of the quaternion `[x, y, z, w]` (normalised here; `checks` has rejected a
/// zero one).
pub(in crate::description) fn quaternion_matrix(q: [f64; 4]) -> Mat3<f64> {
    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    let [x, y, z, w] = q.map(|c| c / norm);
    let m = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    Mat3(m.map(|r| r.map(snap)))
}

/// A checked `<link>`.
pub(super) fn link(xml: Xml<'_>, n: Node<'_, '_>) -> RawLink {
    let inertial = child(n, "inertial").map(|i| {
        let at = origin(child(i, "origin"));
        let inertia = child(i, "inertia");
        RawInertial {
            mass: number(child(i, "mass"), "value", 0.0),
            com: at.trans.0,
            rot: at.rot,
            i: ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"].map(|a| number(inertia, a, 0.0)),
        }
    });
    RawLink {
        name: n.attribute("name").unwrap_or_default().to_string(),
        line: xml.line(n),
        inertial,
        offset: None,
    }
}

/// A checked `<joint>`.
pub(super) fn joint(xml: Xml<'_>, n: Node<'_, '_>) -> Result<RawJoint, Error> {
    let name = n.attribute("name").unwrap_or_default();
    let ty = n.attribute("type").unwrap_or_default();
    let kind = match ty {
        "revolute" | "continuous" => RawKind::Moving(JointKind::Revolute),
        "prismatic" => RawKind::Moving(JointKind::Prismatic),
        "fixed" => RawKind::Fixed,
        "floating" => RawKind::Floating,
        other => {
            return Err(xml.err(
                ErrorKind::UnsupportedJoint,
                n,
                format!("joint `{name}`: type `{other}` is not supported"),
            ))
        }
    };
    let link = |role: &str| {
        child(n, role)
            .and_then(|c| c.attribute("link"))
            .unwrap_or_default()
            .to_string()
    };
    let mimic = child(n, "mimic").map(|m| Mimic {
        joint: m.attribute("joint").unwrap_or_default().to_string(),
        multiplier: number(Some(m), "multiplier", 1.0),
        offset: number(Some(m), "offset", 0.0),
    });
    let dynamics = child(n, "dynamics");
    Ok(RawJoint {
        name: name.to_string(),
        line: xml.line(n),
        kind,
        parent: link("parent"),
        child: link("child"),
        origin: origin(child(n, "origin")),
        axis: numbers(child(n, "axis"), "xyz").unwrap_or(DEFAULT_AXIS),
        limits: match kind {
            RawKind::Moving(_) => limits(child(n, "limit"), ty == "continuous"),
            RawKind::Fixed | RawKind::Floating => None,
        },
        mimic,
        // damping → F_v, friction → F_c (URDF has no armature: a YAML key or an option)
        actuator: Actuator {
            viscous: number(dynamics, "damping", 0.0),
            coulomb: number(dynamics, "friction", 0.0),
            ..Actuator::default()
        },
    })
}

/// The limits of a moving joint from its `<limit>`: a continuous joint's positions are
/// unbounded (and so is everything when it has no `<limit>`); a missing `lower` or `upper` is
/// 0, a missing effort unbounded. `None`: a bounded joint without `<limit>`.
fn limits(lim: Option<Node<'_, '_>>, continuous: bool) -> Option<JointLimits> {
    let unbounded = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
    let Some(lim) = lim else {
        return continuous.then_some(unbounded);
    };
    let (lower, upper) = if continuous {
        (unbounded.lower, unbounded.upper)
    } else {
        (
            number(Some(lim), "lower", 0.0),
            number(Some(lim), "upper", 0.0),
        )
    };
    Some(JointLimits {
        lower,
        upper,
        // `checks` requires `velocity` on every `<limit>`.
        velocity: number(Some(lim), "velocity", 0.0),
        effort: number(Some(lim), "effort", f64::INFINITY),
    })
}
