//! The format-independent half of parsing: a tree of links and joints as read from a file is
//! validated, ordered depth-first and turned into a [`Model`], fixed joints merged.

use super::error::{Ctx, Error, ErrorKind};
use dynctl_runtime::model::body_inertia;
use dynctl_runtime::spatial::{Inertia, Mat3, Pose};
use dynctl_runtime::{Actuator, Frame, Joint, JointKind, JointLimits, Mimic, Model};
use std::collections::HashMap;

/// Mass data of a link as written in a description.
#[derive(Clone, Debug)]
pub(crate) struct RawInertial {
    /// Mass (kg).
    pub(crate) mass: f64,
    /// Centre of mass in the link frame.
    pub(crate) com: [f64; 3],
    /// Orientation of the inertia axes in the link frame.
    pub(crate) rot: Mat3<f64>,
    /// Rotational inertia about the com, `[xx, yy, zz, xy, xz, yz]`.
    pub(crate) i: [f64; 6],
}

/// A link as written in a description.
#[derive(Clone, Debug)]
pub(crate) struct RawLink {
    pub(crate) name: String,
    pub(crate) line: Option<usize>,
    /// `None`: massless.
    pub(crate) inertial: Option<RawInertial>,
}

/// A joint as written in a description.
#[derive(Clone, Debug)]
pub(crate) struct RawJoint {
    pub(crate) name: String,
    pub(crate) line: Option<usize>,
    /// `None`: a fixed joint.
    pub(crate) kind: Option<JointKind>,
    pub(crate) parent: String,
    pub(crate) child: String,
    /// Placement of the child link frame in the parent link frame at `q = 0`.
    pub(crate) origin: Pose<f64>,
    /// The axis as written (normalised by [`build`]).
    pub(crate) axis: [f64; 3],
    pub(crate) limits: Option<JointLimits>,
    pub(crate) mimic: Option<Mimic>,
    /// Armature and friction (URDF `<dynamics>`, YAML keys).
    pub(crate) actuator: Actuator,
}

/// A whole description before validation.
#[derive(Clone, Debug)]
pub(crate) struct RawRobot {
    pub(crate) name: String,
    pub(crate) links: Vec<RawLink>,
    pub(crate) joints: Vec<RawJoint>,
    pub(crate) gravity: [f64; 3],
}

/// Checks a link's mass data and returns its inertia about the link frame origin.
/// `owner` names the element in messages (``link `forearm` ``).
pub(crate) fn inertia(
    ctx: Ctx<'_>,
    line: Option<usize>,
    owner: &str,
    raw: &RawInertial,
) -> Result<Inertia<f64>, Error> {
    let m = raw.mass;
    if !m.is_finite() {
        return Err(ctx.err(
            ErrorKind::InvalidMass,
            line,
            format!("{owner}: mass {m} is not finite"),
        ));
    }
    if m < 0.0 {
        return Err(ctx.err(
            ErrorKind::InvalidMass,
            line,
            format!("{owner}: mass {m} is negative"),
        ));
    }
    let all = raw.i.iter().chain(&raw.com);
    if let Some(x) = all.clone().find(|x| !x.is_finite()) {
        return Err(ctx.err(
            ErrorKind::InvalidNumber,
            line,
            format!("{owner}: inertial value {x} is not finite"),
        ));
    }
    let [xx, yy, zz, xy, xz, yz] = raw.i;
    let scale = raw.i.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let tol = 1e-9 * scale;
    let bad = |what: String| {
        Err(ctx.err(
            ErrorKind::InvalidInertia,
            line,
            format!("{owner}: inertia (ixx={xx}, iyy={yy}, izz={zz}, ixy={xy}, ixz={xz}, iyz={yz}) {what}"),
        ))
    };
    // Positive semi-definite: every principal minor is non-negative.
    for (name, d) in [("ixx", xx), ("iyy", yy), ("izz", zz)] {
        if d < -tol {
            return bad(format!("is not positive semi-definite ({name} < 0)"));
        }
    }
    let minors = [
        ("ixx·iyy − ixy²", xx * yy - xy * xy),
        ("ixx·izz − ixz²", xx * zz - xz * xz),
        ("iyy·izz − iyz²", yy * zz - yz * yz),
    ];
    for (name, d) in minors {
        if d < -tol * scale {
            return bad(format!("is not positive semi-definite ({name} < 0)"));
        }
    }
    let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    if det < -tol * scale * scale {
        return bad("is not positive semi-definite (negative determinant)".into());
    }
    // Triangle inequality of the moments of inertia (holds on the diagonal in any frame).
    for (a, b, c, s) in [
        (xx, yy, zz, "ixx + iyy < izz"),
        (yy, zz, xx, "iyy + izz < ixx"),
        (xx, zz, yy, "ixx + izz < iyy"),
    ] {
        if a + b < c - tol {
            return bad(format!("breaks the triangle inequality ({s})"));
        }
    }
    Ok(body_inertia(m, raw.com, raw.rot, raw.i))
}

/// Normalises a joint axis, rejecting a zero or non-finite one.
pub(crate) fn unit_axis(
    ctx: Ctx<'_>,
    line: Option<usize>,
    joint: &str,
    axis: [f64; 3],
) -> Result<[f64; 3], Error> {
    if axis.iter().any(|x| !x.is_finite()) {
        return Err(ctx.err(
            ErrorKind::InvalidNumber,
            line,
            format!("joint `{joint}`: axis {axis:?} is not finite"),
        ));
    }
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if n.is_nan() || n <= 1e-12 {
        return Err(ctx.err(
            ErrorKind::ZeroAxis,
            line,
            format!("joint `{joint}`: axis is zero"),
        ));
    }
    Ok(axis.map(|x| x / n))
}

/// Checks a placement for non-finite numbers.
pub(crate) fn check_pose(
    ctx: Ctx<'_>,
    line: Option<usize>,
    owner: &str,
    p: &Pose<f64>,
) -> Result<(), Error> {
    let all = p.rot.0.iter().flatten().chain(&p.trans.0);
    if all.clone().any(|x| !x.is_finite()) {
        return Err(ctx.err(
            ErrorKind::InvalidNumber,
            line,
            format!("{owner}: origin is not finite"),
        ));
    }
    Ok(())
}

/// Validates the tree, numbers its moving joints depth-first (children in document order),
/// merges fixed joints into their parent bodies and collects the frames.
pub(crate) fn build(ctx: Ctx<'_>, robot: RawRobot) -> Result<Model, Error> {
    let RawRobot {
        name,
        links,
        joints,
        gravity,
    } = robot;
    if links.is_empty() {
        return Err(ctx.err(
            ErrorKind::Empty,
            None,
            format!("robot `{name}` has no links"),
        ));
    }
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (k, l) in links.iter().enumerate() {
        if let Some(&first) = link_index.get(l.name.as_str()) {
            let at = links[first]
                .line
                .map(|n| format!(" (first at line {n})"))
                .unwrap_or_default();
            return Err(ctx.err(
                ErrorKind::Duplicate,
                l.line,
                format!("link `{}`: duplicate link name{at}", l.name),
            ));
        }
        link_index.insert(&l.name, k);
    }
    let mut joint_index: HashMap<&str, usize> = HashMap::new();
    for (k, j) in joints.iter().enumerate() {
        if let Some(&first) = joint_index.get(j.name.as_str()) {
            let at = joints[first]
                .line
                .map(|n| format!(" (first at line {n})"))
                .unwrap_or_default();
            return Err(ctx.err(
                ErrorKind::Duplicate,
                j.line,
                format!("joint `{}`: duplicate joint name{at}", j.name),
            ));
        }
        joint_index.insert(&j.name, k);
    }

    // Parent joint of each link and child joints of each link, in document order.
    let mut parent_of: Vec<Option<usize>> = vec![None; links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    let mut ends = Vec::with_capacity(joints.len());
    for (k, j) in joints.iter().enumerate() {
        let find = |role: &str, link: &str| {
            link_index.get(link).copied().ok_or_else(|| {
                ctx.err(
                    ErrorKind::UnknownLink,
                    j.line,
                    format!("joint `{}`: {role} link `{link}` does not exist", j.name),
                )
            })
        };
        let p = find("parent", &j.parent)?;
        let c = find("child", &j.child)?;
        if p == c {
            return Err(ctx.err(
                ErrorKind::Cycle,
                j.line,
                format!("joint `{}`: link `{}` is its own parent", j.name, j.child),
            ));
        }
        if let Some(other) = parent_of[c] {
            return Err(ctx.err(
                ErrorKind::MultipleParents,
                j.line,
                format!(
                    "joint `{}`: link `{}` already has parent joint `{}` (a link has one parent)",
                    j.name, j.child, joints[other].name
                ),
            ));
        }
        parent_of[c] = Some(k);
        children[p].push(k);
        ends.push((p, c));
    }

    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_of[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => return Err(cycle_error(ctx, &links, &joints, &parent_of, &ends, 0)),
        [r] => *r,
        [a, b, ..] => {
            return Err(ctx.err(
                ErrorKind::MultipleRoots,
                links[*b].line,
                format!(
                "link `{}`: a second root link (besides `{}`): no joint has it as child, so the \
                     links do not form one tree",
                links[*b].name, links[*a].name
            ),
            ))
        }
    };

    // Inertias of the links about their own frames, validated.
    let mut link_inertia = Vec::with_capacity(links.len());
    for l in &links {
        link_inertia.push(match &l.inertial {
            Some(raw) => inertia(ctx, l.line, &format!("link `{}`", l.name), raw)?,
            None => Inertia::zero(),
        });
    }

    // Depth-first pre-order walk; `state[l]` = (body carrying link l, its placement there).
    let mut state: Vec<Option<(Option<usize>, Pose<f64>)>> = vec![None; links.len()];
    let mut model_joints: Vec<Joint> = Vec::new();
    let mut frames: Vec<Frame> = Vec::with_capacity(links.len());
    let mut moving_index: HashMap<&str, usize> = HashMap::new();
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        let here = match parent_of[l] {
            None => (None, Pose::identity()),
            Some(k) => {
                let j = &joints[k];
                let (p, _) = ends[k];
                let Some((body, at)) = state[p] else {
                    return Err(ctx.err(
                        ErrorKind::Cycle,
                        j.line,
                        format!("joint `{}`: internal ordering error", j.name),
                    ));
                };
                check_pose(ctx, j.line, &format!("joint `{}`", j.name), &j.origin)?;
                let placement = at.compose(&j.origin);
                match j.kind {
                    Some(kind) => {
                        let axis = unit_axis(ctx, j.line, &j.name, j.axis)?;
                        let i = model_joints.len();
                        moving_index.insert(&j.name, i);
                        model_joints.push(Joint {
                            name: j.name.clone(),
                            body: links[l].name.clone(),
                            parent: body,
                            kind,
                            axis,
                            placement,
                            inertia: link_inertia[l],
                            limits: j.limits,
                            mimic: j.mimic.clone(),
                            actuator: j.actuator,
                        });
                        (Some(i), Pose::identity())
                    }
                    None => {
                        // Fixed joint: lump the link's inertia into the carrying body.
                        if let Some(b) = body {
                            model_joints[b].inertia += placement.act_inertia(&link_inertia[l]);
                        }
                        (body, placement)
                    }
                }
            }
        };
        state[l] = Some(here);
        frames.push(Frame {
            name: links[l].name.clone(),
            body: here.0,
            placement: here.1,
        });
        stack.extend(children[l].iter().rev().map(|&k| ends[k].1));
    }
    if let Some(unreached) = state.iter().position(Option::is_none) {
        return Err(cycle_error(
            ctx, &links, &joints, &parent_of, &ends, unreached,
        ));
    }

    // Mimic relations must name a moving joint.
    for j in &joints {
        if let Some(m) = &j.mimic {
            if !moving_index.contains_key(m.joint.as_str()) {
                let why = if joint_index.contains_key(m.joint.as_str()) {
                    "is a fixed joint"
                } else {
                    "does not exist"
                };
                return Err(ctx.err(
                    ErrorKind::UnknownJoint,
                    j.line,
                    format!("joint `{}`: mimicked joint `{}` {why}", j.name, m.joint),
                ));
            }
        }
    }

    for j in &joints {
        check_actuator(ctx, j)?;
    }

    let model = Model {
        name,
        base: links[root].name.clone(),
        joints: model_joints,
        frames,
        gravity,
    };
    model
        .validate()
        .map_err(|e| ctx.err(ErrorKind::InvalidModel, None, e.0))?;
    Ok(model)
}

/// The error for a cycle through link `start` (every link on it has a parent joint).
fn cycle_error(
    ctx: Ctx<'_>,
    links: &[RawLink],
    joints: &[RawJoint],
    parent_of: &[Option<usize>],
    ends: &[(usize, usize)],
    start: usize,
) -> Error {
    // Follow parents until a link repeats; the repeated link is on the cycle.
    let mut seen = vec![false; links.len()];
    let mut l = start;
    while !seen[l] {
        seen[l] = true;
        match parent_of[l] {
            Some(k) => l = ends[k].0,
            None => break,
        }
    }
    let first = l;
    let mut names = vec![links[first].name.as_str()];
    let mut line = None;
    let mut cur = first;
    for _ in 0..links.len() {
        let Some(k) = parent_of[cur] else { break };
        line = line.or(joints[k].line);
        cur = ends[k].0;
        names.push(links[cur].name.as_str());
        if cur == first {
            break;
        }
    }
    names.reverse();
    let j = parent_of[first]
        .map(|k| joints[k].name.as_str())
        .unwrap_or("?");
    ctx.err(
        ErrorKind::Cycle,
        line,
        format!(
            "joint `{j}`: the joints form a cycle through links `{}`",
            names.join("` → `")
        ),
    )
}

/// A joint's damping, friction and armature are finite and non-negative, its offset finite.
fn check_actuator(ctx: Ctx<'_>, j: &RawJoint) -> Result<(), Error> {
    let a = j.actuator;
    let named = [
        ("armature", a.armature),
        ("damping", a.viscous),
        ("friction", a.coulomb),
    ];
    for (what, x) in named {
        if !(x.is_finite() && x >= 0.0) {
            return Err(ctx.err(
                ErrorKind::InvalidNumber,
                j.line,
                format!(
                    "joint `{}`: dynamics {what} {x} is not a finite non-negative number",
                    j.name
                ),
            ));
        }
    }
    if !a.offset.is_finite() {
        return Err(ctx.err(
            ErrorKind::InvalidNumber,
            j.line,
            format!(
                "joint `{}`: dynamics offset {} is not finite",
                j.name, a.offset
            ),
        ));
    }
    Ok(())
}
