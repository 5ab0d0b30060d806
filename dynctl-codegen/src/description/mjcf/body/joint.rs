//! A body's `<joint>` and `<freejoint>` elements: hinges and slides with their anchor, axis,
//! `ref`, limits and drive (armature, damping, friction loss), and the checks of a free joint.

use super::super::defaults::{Item, Val};
use super::super::source::El;
use super::Walk;
use crate::description::error::{Error, ErrorKind};
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, JointKind, JointLimits};

/// A hinge or slide joint as read.
pub(super) struct Hinge<'a> {
    pub(super) el: El<'a>,
    pub(super) name: String,
    pub(super) kind: JointKind,
    /// The anchor in the body frame.
    pub(super) pos: [f64; 3],
    pub(super) axis: [f64; 3],
    /// MuJoCo's `ref`: the coordinate at which the body is as written.
    pub(super) reference: f64,
    pub(super) limits: JointLimits,
    pub(super) actuator: Actuator,
}

impl<'a> Walk<'_, 'a> {
    /// A `<joint>` or `<freejoint>` of body `body` (its `k`-th): `None` for a free joint (which
    /// must be in a top-level body and carry no armature, damping or friction).
    pub(super) fn joint(
        &mut self,
        item: Item<'a>,
        body: &str,
        k: usize,
        top: bool,
    ) -> Result<Option<Hinge<'a>>, Error> {
        let mj = self.mj;
        let el = item.el;
        let free_element = el.tag() == "freejoint";
        let attr = |a: &'a str| match free_element {
            true => mj.own(el, a),
            false => mj.classes.attr(item, a),
        };
        let made = match free_element {
            true => format!("{body}_free"),
            false => format!("{body}Joint_{k}"),
        };
        let name = self.name(el, true, "joint", made)?;
        let owner = format!("joint `{name}`");
        let ty = if free_element {
            "free"
        } else {
            attr("type").map_or("hinge", |v| v.text)
        };
        let kind = match ty {
            "hinge" => JointKind::Revolute,
            "slide" => JointKind::Prismatic,
            "free" => return self.free_joint(el, &attr, &owner, top).map(|()| None),
            "ball" => {
                return Err(mj.src.err(
                    ErrorKind::UnsupportedJoint,
                    el,
                    format!(
                        "{owner}: type `ball` is not supported yet (dynctl models hinge and slide joints, and a free joint at the root)"
                    ),
                ))
            }
            other => {
                return Err(mj.src.err(
                    ErrorKind::UnsupportedJoint,
                    el,
                    format!("{owner}: unknown joint type `{other}` (MJCF's are free, ball, slide, hinge)"),
                ))
            }
        };
        let number = |a: &'a str| attr(a).map(|v| mj.non_negative(v, &owner)).transpose();
        let actuator = Actuator {
            armature: number("armature")?.unwrap_or(0.0),
            viscous: number("damping")?.unwrap_or(0.0),
            coulomb: number("frictionloss")?.unwrap_or(0.0),
            offset: 0.0,
        };
        let axis = match attr("axis") {
            Some(v) => mj.direction(v, &owner, mj.numbers::<3>(v, &owner)?)?,
            None => [0.0, 0.0, 1.0],
        };
        let pos = attr("pos")
            .map(|v| mj.numbers::<3>(v, &owner))
            .transpose()?
            .unwrap_or_default();
        let angle = |x: f64| match kind {
            JointKind::Revolute => mj.compiler.angle(x),
            JointKind::Prismatic => x,
        };
        let reference = attr("ref")
            .map(|v| mj.number(v, &owner))
            .transpose()?
            .map_or(0.0, angle);
        Ok(Some(Hinge {
            el,
            name,
            kind,
            pos,
            axis,
            reference,
            limits: self.limits(&attr, &owner, angle)?,
            actuator,
        }))
    }

    /// A joint's position limits: `range` when `limited` is `true`, or `auto` (the default)
    /// and a range is given; unbounded otherwise.
    fn limits(
        &self,
        attr: &dyn Fn(&'a str) -> Option<Val<'a>>,
        owner: &str,
        angle: impl Fn(f64) -> f64,
    ) -> Result<JointLimits, Error> {
        let mj = self.mj;
        let range = attr("range")
            .map(|v| mj.numbers::<2>(v, owner).map(|r| (v, r)))
            .transpose()?;
        let limited = match attr("limited") {
            None => range.is_some(),
            Some(v) => match v.text {
                "true" => true,
                "false" => false,
                "auto" => range.is_some(),
                _ => return Err(mj.keyword_error(v, owner, &["true", "false", "auto"])),
            },
        };
        let mut limits = JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        };
        match (limited, range) {
            (false, _) => {}
            (true, Some((v, [lo, hi]))) => {
                if hi < lo {
                    return Err(mj.bad(v, owner, "a range `lower upper` with lower ≤ upper"));
                }
                (limits.lower, limits.upper) = (angle(lo), angle(hi));
            }
            (true, None) => {
                return Err(mj.src.err(
                    ErrorKind::Schema,
                    attr("limited").map_or_else(|| mj.src.root(), |v| v.el),
                    format!("{owner}: limited, without a `range`"),
                ))
            }
        }
        Ok(limits)
    }

    /// Checks a free joint: in a top-level body, without armature, damping or friction (the
    /// free-flying base has no drive).
    fn free_joint(
        &self,
        el: El<'a>,
        attr: &dyn Fn(&'a str) -> Option<Val<'a>>,
        owner: &str,
        top: bool,
    ) -> Result<(), Error> {
        let mj = self.mj;
        if !top {
            return Err(mj.src.err(
                ErrorKind::UnsupportedJoint,
                el,
                format!(
                    "{owner}: a free joint must be in a top-level body (a child of <worldbody>)"
                ),
            ));
        }
        for a in ["armature", "damping", "frictionloss"] {
            let Some(v) = attr(a) else { continue };
            if mj.number(v, owner)? != 0.0 {
                return Err(mj.src.err(
                    ErrorKind::UnsupportedJoint,
                    v.el,
                    format!(
                        "{owner}: {a} {} on the free joint is not supported (the free-flying base \
                         has no drive); set it to 0",
                        v.text
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The transform `X(q)` of a hinge (rotation about `axis`) or slide (translation along it).
pub(super) fn joint_pose(kind: JointKind, axis: [f64; 3], q: f64) -> Pose<f64> {
    match kind {
        JointKind::Revolute => {
            let (s, c) = q.sin_cos();
            Pose {
                rot: dynctl_runtime::model::axis_rotation::<f64>(axis, s, c),
                trans: Vec3::zero(),
            }
        }
        JointKind::Prismatic => Pose {
            rot: Mat3::identity(),
            trans: Vec3(axis).scale(q),
        },
    }
}
