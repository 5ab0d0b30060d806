//! The one builder of kinematic-tree literals every integration test shares: joints and
//! frames, models grown joint by joint, and seeded random trees. The runtime's test binary declares it
//! as a module (`control_support` uses it from there); dynctl-codegen's `sym_support` includes
//! this file by `#[path]` (it needs only the runtime's types and the test generator,
//! which all of them already depend on, so no crate gains a dependency).
#![allow(dead_code)]

use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::spatial::{Inertia, Pose, Vec3};
use dynctl_runtime::{Frame, Joint, JointKind, Model, Root, DEFAULT_GRAVITY};
use dynctl_test_rng::Rng;

/// A frame named `name` on body `body` (`None`: the base) at `placement` in that body.
pub fn frame(name: &str, body: Option<usize>, placement: Pose<f64>) -> Frame {
    Frame {
        name: name.into(),
        body,
        placement,
    }
}

/// A joint named `name` moving the body `{name}_link`, without limits, mimic or actuator.
pub fn joint(
    name: &str,
    parent: Option<usize>,
    kind: JointKind,
    axis: [f64; 3],
    placement: Pose<f64>,
    inertia: Inertia<f64>,
) -> Joint {
    Joint {
        name: name.into(),
        body: format!("{name}_link"),
        parent,
        kind,
        axis,
        placement,
        inertia,
        limits: None,
        mimic: None,
        actuator: Default::default(),
    }
}

/// An empty fixed-base model with a base frame and the default gravity.
pub fn empty_model(name: &str) -> Model {
    Model {
        name: name.into(),
        base: "base".into(),
        joints: Vec::new(),
        frames: vec![frame("base", None, Pose::identity())],
        gravity: DEFAULT_GRAVITY,
        root: Root::Fixed,
    }
}

/// Appends `joint` and a frame named after its body at the body's origin; returns the joint's
/// index.
pub fn push_joint(m: &mut Model, joint: Joint) -> usize {
    let i = m.joints.len();
    m.frames.push(frame(&joint.body, Some(i), Pose::identity()));
    m.joints.push(joint);
    i
}

/// Adds a frame `name` on body `b` at `placement` and returns its frame index.
pub fn add_frame(m: &mut Model, name: &str, b: usize, placement: Pose<f64>) -> usize {
    m.frames.push(frame(name, Some(b), placement));
    m.frames.len() - 1
}

/// A random tree: each joint's parent is uniformly one of the earlier joints or the base; random
/// axes, placements, revolute or prismatic, and physically valid random inertias.
pub fn random_tree(rng: &mut Rng, n: usize) -> Model {
    let mut m = empty_model("random");
    m.gravity = [0.3, -0.2, -9.81];
    for i in 0..n {
        let parent = if i == 0 {
            None
        } else {
            let k = rng.below(i + 1);
            if k == i {
                None
            } else {
                Some(k)
            }
        };
        let a = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let axis = a.map(|x| x / norm);
        let kind = if rng.uniform(0.0, 1.0) < 0.25 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let placement = Pose {
            rot: rpy_matrix([
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
            ]),
            trans: Vec3([
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
            ]),
        };
        // principal moments satisfying the triangle inequality, in a random principal frame
        let (p1, p2) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
        let p3 = rng.uniform((p1 - p2).abs() + 0.001, p1 + p2);
        let r = rpy_matrix([
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.0, 3.0),
        ]);
        let inertia = body_inertia(
            rng.uniform(0.2, 3.0),
            [
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
            ],
            r,
            [p1, p2, p3, 0.0, 0.0, 0.0],
        );
        let name = format!("j{i}");
        push_joint(&mut m, joint(&name, parent, kind, axis, placement, inertia));
    }
    let tip = Pose {
        rot: rpy_matrix([0.3, 0.2, 0.1]),
        trans: Vec3([0.1, -0.2, 0.3]),
    };
    add_frame(&mut m, "tip", n - 1, tip);
    m
}
