//! The `<worldbody>` tree read into raw links and joints: a link per body (and per site, fixed
//! to its body), a joint per hinge or slide, a fixed joint for a body without joints, a
//! `floating` joint for the free joint of a top-level body. Several joints in one body become
//! a chain through massless links (`{body}:{joint}`, not frames of the model), each joint
//! turning about its anchor as MuJoCo composes them.

mod inertial;
mod joint;

use super::defaults::{Item, MAIN};
use super::source::El;
use super::Mj;
use crate::description::error::{Ctx, Error, ErrorKind};
use crate::description::options::Policy;
use crate::description::tree::{self, RawInertial, RawJoint, RawKind, RawLink};
use dynctl_runtime::spatial::{Mat3, Pose, Vec3};
use dynctl_runtime::{Actuator, Model};
use joint::{joint_pose, Hinge};
use std::collections::{HashMap, HashSet};

/// The name of the world body, MuJoCo's and the fixed base's.
const WORLD: &str = "world";

/// A body's children dynctl reads, or knows to play no part in the dynamics.
const BODY_CHILDREN: &[&str] = &[
    "inertial",
    "joint",
    "freejoint",
    "geom",
    "site",
    "camera",
    "light",
    "body",
    "plugin",
];
/// A body's children that would change the model and are not supported.
const REFUSED: &[&str] = &["frame", "composite", "flexcomp", "attach", "replicate"];

/// What the tree needs after [`tree::build`]: its own policy (every check that names a file
/// has run here, at the element, so the build's repeats are not recorded twice) and the chain
/// links that are no frames.
pub(super) struct Scratch {
    policy: Policy,
    hidden: HashSet<String>,
}

impl Scratch {
    /// The context [`tree::build`] runs in.
    pub(super) fn ctx<'s>(&'s self, file: &'s str) -> Ctx<'s> {
        Ctx {
            file,
            policy: &self.policy,
        }
    }

    /// The model without the frames of the joint chains' massless links.
    pub(super) fn finish(self, mut model: Model) -> Model {
        model.frames.retain(|f| !self.hidden.contains(&f.name));
        model
    }
}

/// The walk's output and bookkeeping.
struct Walk<'m, 'a> {
    mj: &'m Mj<'a>,
    links: Vec<RawLink>,
    joints: Vec<RawJoint>,
    /// The element each link comes from (`None`: the world, a chain link).
    origin: Vec<Option<El<'a>>>,
    /// Names given in the file: bodies and sites (one namespace, the frames'), joints.
    frames: HashMap<String, El<'a>>,
    joint_names: HashMap<String, El<'a>>,
    /// Every name given in the file and made up so far, of links (bodies, sites, the world)
    /// and of joints: a made-up name (of an unnamed element, a fixed joint, a chain link) is
    /// made unique against them when it is made.
    taken: [HashSet<String>; 2],
    /// Chain links.
    hidden: Vec<usize>,
    /// The top-level body with the free joint.
    free: Option<El<'a>>,
}

/// Reads the bodies of every `<worldbody>` among `top`.
pub(super) fn read<'a>(
    mj: &Mj<'a>,
    top: &[El<'a>],
) -> Result<(Vec<RawLink>, Vec<RawJoint>, Scratch), Error> {
    let mut w = Walk {
        mj,
        links: vec![link(WORLD.into(), None, None)],
        joints: Vec::new(),
        origin: vec![None],
        frames: HashMap::new(),
        joint_names: HashMap::new(),
        taken: given_names(mj, top),
        hidden: Vec::new(),
        free: None,
    };
    // (body, parent link, inherited class)
    let mut stack: Vec<(El<'a>, usize, &'a str)> = Vec::new();
    let mut top_level = 0;
    for &world in top.iter().filter(|e| e.tag() == "worldbody") {
        let children = mj.src.children(world);
        w.check_children(&children, "<worldbody>")?;
        for (k, &c) in children.iter().enumerate() {
            match c.tag() {
                "joint" | "freejoint" => {
                    return Err(mj.src.err(
                        ErrorKind::Schema,
                        c,
                        "<worldbody> cannot have joints (the world does not move)",
                    ))
                }
                "site" => w.site(mj.classes.item(&mj.src, c, MAIN)?, 0, k)?,
                "body" => top_level += 1,
                _ => {}
            }
        }
        stack.extend(
            children
                .iter()
                .rev()
                .filter(|c| c.tag() == "body")
                .map(|&c| (c, 0, MAIN)),
        );
    }
    while let Some((el, parent, class)) = stack.pop() {
        let (body, class, children) = w.body(el, parent, class)?;
        stack.extend(children.into_iter().rev().map(|c| (c, body, class)));
    }
    if let Some(free) = w.free {
        w.check_free(free, top_level)?;
    }
    w.finish()
}

/// A raw link.
fn link(name: String, line: Option<usize>, inertial: Option<RawInertial>) -> RawLink {
    RawLink {
        name,
        line,
        inertial,
        offset: None,
    }
}

/// A rigid joint from `parent` to `child` at `origin`.
fn fixed(parent: &str, child: &str, origin: Pose<f64>) -> RawJoint {
    RawJoint {
        name: format!("{child}_fixed"),
        line: None,
        kind: RawKind::Fixed,
        parent: parent.into(),
        child: child.into(),
        origin,
        axis: [0.0, 0.0, 1.0],
        limits: None,
        mimic: None,
        actuator: Actuator::default(),
    }
}

impl<'m, 'a> Walk<'m, 'a> {
    /// Refuses the children of a body (or the world) `owner` dynctl does not know or support.
    fn check_children(&self, children: &[El<'a>], owner: &str) -> Result<(), Error> {
        for &c in children {
            let tag = c.tag();
            if REFUSED.contains(&tag) {
                return Err(self.mj.src.err(
                    ErrorKind::Schema,
                    c,
                    format!("{owner}: <{tag}> is not supported yet"),
                ));
            }
            if !BODY_CHILDREN.contains(&tag) {
                return Err(self.mj.src.err(
                    ErrorKind::Schema,
                    c,
                    format!("{owner}: <{tag}> is not an element of a body"),
                ));
            }
        }
        Ok(())
    }

    /// Records a name written in the file; a second element with it is an error.
    fn claim(&mut self, joint: bool, name: &str, el: El<'a>, what: &str) -> Result<(), Error> {
        let names = match joint {
            true => &mut self.joint_names,
            false => &mut self.frames,
        };
        if let Some(&first) = names.get(name) {
            let src = &self.mj.src;
            return Err(src.err(
                ErrorKind::Duplicate,
                el,
                format!(
                    "{what} `{name}`: the name is taken (first at {}:{}){}",
                    src.file(first),
                    src.line(first),
                    if joint {
                        ""
                    } else {
                        "; bodies and sites are frames, which share one namespace"
                    }
                ),
            ));
        }
        names.insert(name.to_string(), el);
        Ok(())
    }

    /// The name of `el` (claimed), or `made` (made unique) when it has none.
    fn name(&mut self, el: El<'a>, joint: bool, what: &str, made: String) -> Result<String, Error> {
        match el.attribute("name") {
            Some(n) => {
                self.claim(joint, n, el, what)?;
                Ok(n.to_string())
            }
            None => Ok(fresh(&mut self.taken[usize::from(joint)], &made)),
        }
    }

    /// Adds a link and the joint that attaches it (whose name, when `made`, is made unique).
    fn push(
        &mut self,
        l: RawLink,
        origin: Option<El<'a>>,
        (mut j, made): (RawJoint, bool),
    ) -> usize {
        if made {
            j.name = fresh(&mut self.taken[1], &j.name);
        }
        self.links.push(l);
        self.origin.push(origin);
        self.joints.push(j);
        self.links.len() - 1
    }

    /// A `<site>` (the `k`-th child of its body) as a massless link fixed to `parent`.
    fn site(&mut self, item: Item<'a>, parent: usize, k: usize) -> Result<(), Error> {
        let mj = self.mj;
        let body = self.links[parent].name.clone();
        let name = self.name(item.el, false, "site", format!("{body}Site_{k}"))?;
        let owner = format!("site `{name}`");
        let attr = |a: &'a str| mj.classes.attr(item, a);
        let pose = match attr("fromto") {
            Some(v) => {
                let f = mj.numbers::<6>(v, &owner)?;
                let d = [f[3] - f[0], f[4] - f[1], f[5] - f[2]];
                Pose {
                    rot: super::values::z_to(mj.direction(v, &owner, d)?),
                    trans: Vec3([0, 1, 2].map(|i| (f[i] + f[i + 3]) / 2.0)),
                }
            }
            None => mj.placement(item.el, &attr, &owner)?,
        };
        let line = Some(mj.src.line(item.el));
        let mut j = fixed(&body, &name, pose);
        j.line = line;
        self.push(link(name, line, None), Some(item.el), (j, true));
        Ok(())
    }

    /// One `<body>` under link `parent`: its links and joints and its sites; returns its link,
    /// the class its children inherit and its child bodies.
    fn body(
        &mut self,
        el: El<'a>,
        parent: usize,
        class: &'a str,
    ) -> Result<(usize, &'a str, Vec<El<'a>>), Error> {
        let mj = self.mj;
        let parent_name = self.links[parent].name.clone();
        let name = self.name(el, false, "body", format!("{parent_name}Bis"))?;
        let owner = format!("body `{name}`");
        let class = match el.attribute("childclass") {
            Some(c) => mj.classes.known(&mj.src, el, c)?,
            None => class,
        };
        let pose = mj.placement(el, &|a| mj.own(el, a), &owner)?;
        let children = mj.src.children(el);
        self.check_children(&children, &owner)?;
        let inertial = self.inertial(&children, class, &owner)?;
        let line = Some(mj.src.line(el));
        let mut hinges = Vec::new();
        for &c in children
            .iter()
            .filter(|c| matches!(c.tag(), "joint" | "freejoint"))
        {
            let k = hinges.len() + usize::from(self.free == Some(el));
            match self.joint(mj.classes.item(&mj.src, c, class)?, &name, k, parent == 0)? {
                Some(h) => hinges.push(h),
                None if self.free.is_some() => return Err(self.second_free(c)),
                None => self.free = Some(el),
            }
        }
        let body = match (self.free == Some(el), hinges.is_empty()) {
            (true, false) => {
                return Err(mj.src.err(
                    ErrorKind::UnsupportedJoint,
                    hinges[0].el,
                    format!(
                        "{owner}: a free joint and other joints in one body (MuJoCo refuses it)"
                    ),
                ))
            }
            (true, true) => {
                let mut j = fixed(&parent_name, &name, Pose::identity());
                j.kind = RawKind::Floating;
                self.push(link(name, line, inertial), Some(el), (j, true))
            }
            (false, true) => {
                let j = fixed(&parent_name, &name, pose);
                self.push(link(name, line, inertial), Some(el), (j, true))
            }
            (false, false) => self.chain(el, parent, pose, name, inertial, hinges),
        };
        for (k, &s) in children.iter().filter(|c| c.tag() == "site").enumerate() {
            self.site(mj.classes.item(&mj.src, s, class)?, body, k)?;
        }
        let bodies = children.into_iter().filter(|c| c.tag() == "body").collect();
        Ok((body, class, bodies))
    }

    /// The links and joints of a body with hinge and slide joints: joint i turns about its
    /// anchor `pᵢ`, so from the body frame B₀ (the parent's frame composed with the body's
    /// pose) the joint frames are Jᵢ = Jᵢ₋₁ T(pᵢ − pᵢ₋₁) Xᵢ(−refᵢ) Xᵢ(qᵢ) (J₀ = B₀, p₀ = 0) and
    /// the body frame is Jₖ T(−pₖ): MuJoCo's Bᵢ = Bᵢ₋₁ T(pᵢ) Xᵢ(qᵢ − refᵢ) T(−pᵢ).
    fn chain(
        &mut self,
        el: El<'a>,
        parent: usize,
        pose: Pose<f64>,
        name: String,
        inertial: Option<RawInertial>,
        hinges: Vec<Hinge<'a>>,
    ) -> usize {
        let line = Some(self.mj.src.line(el));
        let count = hinges.len();
        let mut from = self.links[parent].name.clone();
        let mut frame = pose;
        let mut anchor = [0.0; 3];
        let mut body = parent;
        for (k, h) in hinges.into_iter().enumerate() {
            let step = Vec3(h.pos) - Vec3(anchor);
            let origin = frame.compose(&Pose {
                rot: Mat3::identity(),
                trans: step,
            });
            let origin = origin.compose(&joint_pose(h.kind, h.axis, -h.reference));
            let last = k + 1 == count;
            let link_name = match last {
                true => name.clone(),
                false => fresh(&mut self.taken[0], &format!("{name}:{}", h.name)),
            };
            let mut l = link(link_name.clone(), line, None);
            if last {
                l.inertial = inertial.clone();
                l.offset = (h.pos != [0.0; 3]).then(|| Pose {
                    rot: Mat3::identity(),
                    trans: -Vec3(h.pos),
                });
            }
            let joint = RawJoint {
                name: h.name,
                line: Some(self.mj.src.line(h.el)),
                kind: RawKind::Moving(h.kind),
                parent: from,
                child: link_name.clone(),
                origin,
                axis: h.axis,
                limits: Some(h.limits),
                mimic: None,
                actuator: h.actuator,
            };
            let chain_link = !last;
            body = self.push(l, Some(el), (joint, false));
            if chain_link {
                self.hidden.push(body);
            }
            from = link_name;
            frame = Pose::identity();
            anchor = h.pos;
        }
        body
    }

    /// The error for a second free joint.
    fn second_free(&self, c: El<'a>) -> Error {
        let first = self
            .free
            .map(|f| format!(" (body `{}`)", f.attribute("name").unwrap_or("?")));
        self.mj.src.err(
            ErrorKind::UnsupportedJoint,
            c,
            format!(
                "a second free joint{}: dynctl models one free-flying base",
                first.unwrap_or_default()
            ),
        )
    }

    /// A free base must be the world's one body, and the world carry no sites (a free-flying
    /// model has no frames fixed in the world).
    fn check_free(&self, free: El<'a>, top_level: usize) -> Result<(), Error> {
        let why = if top_level > 1 {
            Some(format!("the world has {top_level} bodies"))
        } else if self
            .joints
            .iter()
            .any(|j| j.parent == WORLD && j.kind == RawKind::Fixed)
        {
            Some("the world has sites".to_string())
        } else {
            None
        };
        match why {
            Some(why) => Err(self.mj.src.err(
                ErrorKind::UnsupportedJoint,
                free,
                format!(
                    "a free joint makes its body the free-flying base, which must be the world's                      only body; {why} (dynctl models one robot on a free-flying base)"
                ),
            )),
            None => Ok(()),
        }
    }

    /// The links and joints, made-up names made unique, `settotalmass` applied and every
    /// inertia checked where it was written.
    fn finish(mut self) -> Result<(Vec<RawLink>, Vec<RawJoint>, Scratch), Error> {
        let mj = self.mj;
        if let Some(total) = mj.compiler.total_mass {
            let sum: f64 = self
                .links
                .iter()
                .filter_map(|l| l.inertial.as_ref())
                .map(|i| i.mass)
                .sum();
            if sum <= 0.0 {
                return Err(mj.src.err(
                    ErrorKind::InvalidMass,
                    mj.src.root(),
                    format!(
                        "<compiler settotalmass=\"{total}\">: the bodies have no mass to scale"
                    ),
                ));
            }
            let s = total / sum;
            for i in self.links.iter_mut().filter_map(|l| l.inertial.as_mut()) {
                i.mass *= s;
                i.i = i.i.map(|x| x * s);
            }
        }
        for (l, origin) in self.links.iter().zip(&self.origin) {
            if let (Some(raw), Some(el)) = (&l.inertial, origin) {
                tree::inertia(mj.src.ctx(*el), l.line, &format!("body `{}`", l.name), raw)?;
            }
        }
        let hidden = self
            .hidden
            .iter()
            .map(|&k| self.links[k].name.clone())
            .collect();
        let mut options = mj.src.policy.options;
        options.allow_nonphysical_inertia = true;
        let scratch = Scratch {
            policy: Policy::new(options),
            hidden,
        };
        Ok((self.links, self.joints, scratch))
    }
}

/// The names given to bodies and sites ([0], with the world's) and to joints ([1]) anywhere
/// under the `<worldbody>` elements among `top`.
fn given_names(mj: &Mj<'_>, top: &[El<'_>]) -> [HashSet<String>; 2] {
    let mut names = [HashSet::from([WORLD.to_string()]), HashSet::new()];
    let mut stack: Vec<El<'_>> = top
        .iter()
        .copied()
        .filter(|e| e.tag() == "worldbody")
        .collect();
    while let Some(el) = stack.pop() {
        for c in mj.src.children(el) {
            let slot = match c.tag() {
                "body" | "site" => 0,
                "joint" | "freejoint" => 1,
                _ => continue,
            };
            if let Some(n) = c.attribute("name") {
                names[slot].insert(n.to_string());
            }
            if c.tag() == "body" {
                stack.push(c);
            }
        }
    }
    names
}

/// `base`, or `base_2`, `base_3`, ... the first not in `taken`, which it joins.
fn fresh(taken: &mut HashSet<String>, base: &str) -> String {
    let mut name = base.to_string();
    let mut k = 2;
    while taken.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(name.clone());
    name
}
