//! The format-independent half of parsing: a tree of links and joints as read from a file is
//! validated, ordered depth-first and turned into a [`Model`], fixed joints merged.

use super::error::{Ctx, Error, ErrorKind};
use super::options::JointOrder;
use super::singular;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::spatial::{Inertia, Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, Frame, Joint, JointKind, JointLimits, Mimic, Model, Root};
use std::collections::{HashMap, HashSet};

/// A placement from `xyz` and `rpy` (roll, pitch, yaw about the fixed x, y, z axes): URDF's
/// origins and the YAML format's.
pub(crate) fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose<f64> {
    Pose {
        rot: rpy_matrix(rpy),
        trans: Vec3(xyz),
    }
}

/// Smallest accepted joint-axis norm before normalisation: below it the direction is noise.
const MIN_AXIS_NORM: f64 = 1e-12;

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
    /// `None`: massless. In the link's frame.
    pub(crate) inertial: Option<RawInertial>,
    /// The placement of the link's frame in the frame its parent joint places (for a moving
    /// joint, the joint frame, which the body frame is); `None`: the same frame, as in URDF and
    /// the YAML joint list. Standard DH puts link `i`'s frame at row `i`'s transform from joint
    /// `i`'s frame. Child joints' origins are in the link's frame.
    pub(crate) offset: Option<Pose<f64>>,
}

/// The type of a joint as written in a description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RawKind {
    /// Rigid: the child link is merged into the parent body.
    Fixed,
    /// A one-DoF joint.
    Moving(JointKind),
    /// A URDF `floating` joint: accepted only from a massless root link to the base, where it
    /// makes the base free-flying.
    Floating,
}

/// A joint as written in a description.
#[derive(Clone, Debug)]
pub(crate) struct RawJoint {
    pub(crate) name: String,
    pub(crate) line: Option<usize>,
    /// Fixed, moving or floating.
    pub(crate) kind: RawKind,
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

/// Relative tolerance of the inertia checks (positive semi-definite, triangle inequality),
/// scaled by the largest entry: descriptions exported in single precision or with rounded
/// decimals violate the exact conditions by far less than this, a physically wrong inertia by
/// far more.
const INERTIA_RTOL: f64 = 1e-9;
/// Absolute floor (kg·m²) of the inertia tolerance: exporters write noise of about 1e-16 around
/// the zero inertias of massless or tiny links (iCub, Romeo), which is not a physical claim.
const INERTIA_ATOL: f64 = 1e-15;

/// The physical condition a rotational inertia `[xx, yy, zz, xy, xz, yz]` (about the com)
/// violates, if any: positive semi-definite, and the triangle inequality of its moments.
fn nonphysical(i: [f64; 6]) -> Option<String> {
    let [xx, yy, zz, xy, xz, yz] = i;
    let scale = i.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let tol = INERTIA_RTOL * scale + INERTIA_ATOL;
    // Positive semi-definite: every principal minor is non-negative.
    for (name, d) in [("ixx", xx), ("iyy", yy), ("izz", zz)] {
        if d < -tol {
            return Some(format!("is not positive semi-definite ({name} < 0)"));
        }
    }
    let minors = [
        ("ixx·iyy − ixy²", xx * yy - xy * xy),
        ("ixx·izz − ixz²", xx * zz - xz * xz),
        ("iyy·izz − iyz²", yy * zz - yz * yz),
    ];
    for (name, d) in minors {
        if d < -tol * scale {
            return Some(format!("is not positive semi-definite ({name} < 0)"));
        }
    }
    let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    if det < -tol * scale * scale {
        return Some("is not positive semi-definite (negative determinant)".into());
    }
    // Triangle inequality of the moments of inertia (holds on the diagonal in any frame).
    for (a, b, c, s) in [
        (xx, yy, zz, "ixx + iyy < izz"),
        (yy, zz, xx, "iyy + izz < ixx"),
        (xx, zz, yy, "ixx + izz < iyy"),
    ] {
        if a + b < c - tol {
            return Some(format!("breaks the triangle inequality ({s})"));
        }
    }
    None
}

/// Checks a link's mass data and returns its inertia about the link frame origin. A
/// non-physical rotational inertia is refused, or accepted with a warning under
/// [`ParseOptions::allow_nonphysical_inertia`](super::ParseOptions::allow_nonphysical_inertia).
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
    if let Some(what) = nonphysical(raw.i) {
        let [xx, yy, zz, xy, xz, yz] = raw.i;
        let what = format!(
            "{owner}: inertia (ixx={xx}, iyy={yy}, izz={zz}, ixy={xy}, ixz={xz}, iyz={yz}) {what}"
        );
        if !ctx.policy.options.allow_nonphysical_inertia {
            return Err(ctx.err(
                ErrorKind::InvalidInertia,
                line,
                format!(
                    "{what}; to accept it as written (M may then be indefinite), set the \
                     `allow_nonphysical_inertia` option"
                ),
            ));
        }
        ctx.warn(
            line,
            format!("{what}: accepted as written (allow_nonphysical_inertia); M may be indefinite"),
        );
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
    if n.is_nan() || n <= MIN_AXIS_NORM {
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

/// Validates the tree, numbers its moving joints depth-first (children in document order, or
/// by joint name under [`JointOrder::Pinocchio`]),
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
    let link_index = unique_names(ctx, "link", links.iter().map(|l| (&*l.name, l.line)))?;
    let joint_index = unique_names(ctx, "joint", joints.iter().map(|j| (&*j.name, j.line)))?;
    let mut topology = Topology::connect(ctx, &links, &joints, &link_index)?;
    if ctx.policy.options.joint_order == JointOrder::Pinocchio {
        // Pinocchio's order: each link's child joints by name, byte-wise (a `std::map`).
        for children in &mut topology.children {
            children.sort_by(|&a, &b| joints[a].name.cmp(&joints[b].name));
        }
    }
    let root = topology.root(ctx, &links, &joints)?;
    // Inertias of the links about their own frames, validated.
    let mut link_inertia = Vec::with_capacity(links.len());
    for l in &links {
        link_inertia.push(match &l.inertial {
            Some(raw) => inertia(ctx, l.line, &format!("link `{}`", l.name), raw)?,
            None => Inertia::zero(),
        });
    }
    let start = base_link(ctx, &links, &joints, &topology, &link_inertia, root)?;
    let walk = Walk {
        ctx,
        links: &links,
        joints: &joints,
        topology: &topology,
        link_inertia: &link_inertia,
    };
    let world = (start.base != root).then_some(root);
    let Walked {
        joints: model_joints,
        frames,
        base_inertia,
    } = walk.run(start.base, world)?;
    check_mimics(ctx, &joints, &model_joints, &joint_index)?;
    for j in &joints {
        check_actuator(ctx, j)?;
    }
    let floating = start.floating_joint || ctx.policy.options.floating_base;
    let model = Model {
        name,
        base: links[start.base].name.clone(),
        joints: model_joints,
        frames,
        gravity,
        root: match floating {
            true => Root::FreeFlyer {
                inertia: base_inertia,
            },
            false => Root::Fixed,
        },
    };
    model
        .validate()
        .map_err(|e| ctx.err(ErrorKind::InvalidModel, None, e.message()))?;
    let line_of = |name: &str| joint_index.get(name).and_then(|&k| joints[k].line);
    singular::check(ctx, &model, line_of, links[start.base].line)?;
    Ok(model)
}

/// The link the model's base is, and whether a `floating` joint made it free-flying.
struct BaseLink {
    /// The base link: the root link, or the child of the floating joint at the root.
    base: usize,
    /// Whether a URDF `floating` joint connects the root to `base`.
    floating_joint: bool,
}

/// Finds the base: the root link, or, when a `floating` joint leaves the root, its child. A
/// `floating` joint is accepted only as the root's one joint, from a massless root (usually
/// `world`, which then is no frame of the model), with an identity origin (so `q`'s base pose
/// is the base's placement in the world); any other is an [`ErrorKind::UnsupportedJoint`]
/// naming it and the reason.
fn base_link(
    ctx: Ctx<'_>,
    links: &[RawLink],
    joints: &[RawJoint],
    topology: &Topology,
    link_inertia: &[Inertia<f64>],
    root: usize,
) -> Result<BaseLink, Error> {
    let mut base = BaseLink {
        base: root,
        floating_joint: false,
    };
    for (k, j) in joints.iter().enumerate() {
        if j.kind != RawKind::Floating {
            continue;
        }
        let (parent, child) = topology.ends[k];
        let unsupported = |why: String| {
            ctx.err(
                ErrorKind::UnsupportedJoint,
                j.line,
                format!(
                    "joint `{}`: a `floating` joint is supported only as the free-flying base \
                     (the one joint of a massless root link, to the base link); {why}",
                    j.name
                ),
            )
        };
        let root_name = &links[root].name;
        if parent != root {
            return Err(unsupported(format!(
                "its parent link `{}` is not the root link `{root_name}`",
                links[parent].name
            )));
        }
        if topology.children[root].len() > 1 {
            return Err(unsupported(format!(
                "the root link `{root_name}` has {} joints (a floating base leaves nothing fixed \
                 in the world)",
                topology.children[root].len()
            )));
        }
        if link_inertia[root] != Inertia::zero() {
            return Err(unsupported(format!(
                "the root link `{root_name}` has mass or inertia (it would stay fixed in the \
                 world); move it to `{}`",
                links[child].name
            )));
        }
        if j.origin != Pose::identity() {
            return Err(unsupported(
                "its origin is not the identity (the base pose in `q` is the base's placement in \
                 the world; put the offset in the configuration instead)"
                    .to_string(),
            ));
        }
        base = BaseLink {
            base: child,
            floating_joint: true,
        };
    }
    Ok(base)
}

/// The index of each name, rejecting a name given twice; `what` is `link` or `joint`.
fn unique_names<'a>(
    ctx: Ctx<'_>,
    what: &str,
    names: impl Iterator<Item = (&'a str, Option<usize>)>,
) -> Result<HashMap<&'a str, usize>, Error> {
    let mut index: HashMap<&str, usize> = HashMap::new();
    let mut lines: Vec<Option<usize>> = Vec::new();
    for (k, (name, line)) in names.enumerate() {
        if let Some(&first) = index.get(name) {
            let at = lines[first]
                .map(|n| format!(" (first at line {n})"))
                .unwrap_or_default();
            return Err(ctx.err(
                ErrorKind::Duplicate,
                line,
                format!("{what} `{name}`: duplicate {what} name{at}"),
            ));
        }
        index.insert(name, k);
        lines.push(line);
    }
    Ok(index)
}

/// How the joints connect the links, in document order.
struct Topology {
    /// The joint whose child each link is.
    parent_of: Vec<Option<usize>>,
    /// The joints whose parent each link is.
    children: Vec<Vec<usize>>,
    /// (parent link, child link) of each joint.
    ends: Vec<(usize, usize)>,
}

impl Topology {
    /// Resolves the joints' link names, rejecting unknown links, self-loops and links with two
    /// parents.
    fn connect(
        ctx: Ctx<'_>,
        links: &[RawLink],
        joints: &[RawJoint],
        link_index: &HashMap<&str, usize>,
    ) -> Result<Self, Error> {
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
                        "joint `{}`: link `{}` already has parent joint `{}` (a link has one \
                         parent)",
                        j.name, j.child, joints[other].name
                    ),
                ));
            }
            parent_of[c] = Some(k);
            children[p].push(k);
            ends.push((p, c));
        }
        Ok(Topology {
            parent_of,
            children,
            ends,
        })
    }

    /// The one link without a parent joint.
    fn root(&self, ctx: Ctx<'_>, links: &[RawLink], joints: &[RawJoint]) -> Result<usize, Error> {
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| self.parent_of[l].is_none())
            .collect();
        match roots.as_slice() {
            [] => Err(cycle_error(ctx, links, joints, self, 0)),
            [r] => Ok(*r),
            [a, b, ..] => Err(ctx.err(
                ErrorKind::MultipleRoots,
                links[*b].line,
                format!(
                    "link `{}`: a second root link (besides `{}`): no joint has it as child, so \
                     the links do not form one tree",
                    links[*b].name, links[*a].name
                ),
            )),
        }
    }
}

/// The depth-first walk from the root that numbers the moving joints and lumps fixed ones.
struct Walk<'a> {
    ctx: Ctx<'a>,
    links: &'a [RawLink],
    joints: &'a [RawJoint],
    topology: &'a Topology,
    /// Each link's inertia about its own frame.
    link_inertia: &'a [Inertia<f64>],
}

/// What [`Walk::run`] assembles.
struct Walked {
    /// The moving joints, depth-first.
    joints: Vec<Joint>,
    /// One frame per link.
    frames: Vec<Frame>,
    /// The base body's inertia about the base frame: the root link and the links fixed to it.
    base_inertia: Inertia<f64>,
}

impl Walk<'_> {
    /// Depth-first pre-order from the base link `root`: the model's joints, its frames (one per
    /// link) and the base body's inertia about the base frame (the root link and the links
    /// fixed to it). `world`: the massless link a floating joint connects `root` to, which
    /// is no frame.
    fn run(&self, root: usize, world: Option<usize>) -> Result<Walked, Error> {
        let links = self.links;
        // `state[l]` = (body carrying link l, the placement of its frame there).
        let mut state: Vec<Option<(Option<usize>, Pose<f64>)>> = vec![None; links.len()];
        if let Some(w) = world {
            state[w] = Some((None, Pose::identity()));
        }
        let mut model_joints: Vec<Joint> = Vec::new();
        let mut frames: Vec<Frame> = Vec::with_capacity(links.len());
        let mut base_inertia = Inertia::zero();
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            let here = match self.topology.parent_of[l] {
                Some(k) if Some(self.topology.ends[k].0) != world => {
                    self.attach(k, &state, &mut model_joints, &mut base_inertia)?
                }
                _ => {
                    let at = links[l].offset.unwrap_or_else(Pose::identity);
                    base_inertia += at.act_inertia(&self.link_inertia[l]);
                    (None, at)
                }
            };
            state[l] = Some(here);
            frames.push(Frame {
                name: links[l].name.clone(),
                body: here.0,
                placement: here.1,
            });
            let topology = self.topology;
            stack.extend(
                topology.children[l]
                    .iter()
                    .rev()
                    .map(|&k| topology.ends[k].1),
            );
        }
        if let Some(unreached) = state.iter().position(Option::is_none) {
            return Err(cycle_error(
                self.ctx,
                links,
                self.joints,
                self.topology,
                unreached,
            ));
        }
        Ok(Walked {
            joints: model_joints,
            frames,
            base_inertia,
        })
    }

    /// Attaches the child link of joint `k` (its parent link already placed in `state`): a
    /// moving joint adds a body, a fixed one lumps the link into the carrying body. Returns the
    /// body carrying the child link and the placement of the link's frame there. A link fixed
    /// to the base adds its inertia to `base_inertia`.
    fn attach(
        &self,
        k: usize,
        state: &[Option<(Option<usize>, Pose<f64>)>],
        model_joints: &mut Vec<Joint>,
        base_inertia: &mut Inertia<f64>,
    ) -> Result<(Option<usize>, Pose<f64>), Error> {
        let ctx = self.ctx;
        let j = &self.joints[k];
        let (p, l) = self.topology.ends[k];
        let link = &self.links[l];
        let Some((body, at)) = state[p] else {
            return Err(ctx.err(
                ErrorKind::Cycle,
                j.line,
                format!("joint `{}`: internal ordering error", j.name),
            ));
        };
        check_pose(ctx, j.line, &format!("joint `{}`", j.name), &j.origin)?;
        let placement = at.compose(&j.origin);
        let RawKind::Moving(kind) = j.kind else {
            // Fixed joint: lump the link's inertia into the carrying body.
            let frame = match &link.offset {
                Some(offset) => placement.compose(offset),
                None => placement,
            };
            let lumped = frame.act_inertia(&self.link_inertia[l]);
            match body {
                Some(b) => model_joints[b].inertia += lumped,
                None => *base_inertia += lumped,
            }
            return Ok((body, frame));
        };
        let axis = unit_axis(ctx, j.line, &j.name, j.axis)?;
        let (inertia, frame) = match &link.offset {
            Some(offset) => (offset.act_inertia(&self.link_inertia[l]), *offset),
            None => (self.link_inertia[l], Pose::identity()),
        };
        model_joints.push(Joint {
            name: j.name.clone(),
            body: link.name.clone(),
            parent: body,
            kind,
            axis,
            placement,
            inertia,
            limits: j.limits,
            mimic: j.mimic.clone(),
            actuator: j.actuator,
        });
        Ok((Some(model_joints.len() - 1), frame))
    }
}

/// Mimic relations must name a moving joint.
fn check_mimics(
    ctx: Ctx<'_>,
    joints: &[RawJoint],
    moving: &[Joint],
    joint_index: &HashMap<&str, usize>,
) -> Result<(), Error> {
    // A set, not a search of `moving` per mimic: linear in the joints.
    let moving: HashSet<&str> = moving.iter().map(|mj| mj.name.as_str()).collect();
    for j in joints {
        let Some(m) = &j.mimic else { continue };
        if !moving.contains(m.joint.as_str()) {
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
    Ok(())
}

/// The error for a cycle through link `start` (every link on it has a parent joint).
fn cycle_error(
    ctx: Ctx<'_>,
    links: &[RawLink],
    joints: &[RawJoint],
    topology: &Topology,
    start: usize,
) -> Error {
    let (parent_of, ends) = (&topology.parent_of, &topology.ends);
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
