//! Model builders shared by the integration tests of the algorithms: joints, frames and seeded
//! random kinematic trees.
#![allow(dead_code)]

use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::spatial::{Pose, Vec3};
use dynctl_runtime::{Frame, Joint, JointKind, Model, Root};
use dynctl_test_rng::Rng;

pub fn frame(name: &str, body: Option<usize>, placement: Pose<f64>) -> Frame {
    Frame {
        name: name.into(),
        body,
        placement,
    }
}

pub fn joint(
    name: &str,
    parent: Option<usize>,
    kind: JointKind,
    axis: [f64; 3],
    placement: Pose<f64>,
    inertia: dynctl_runtime::spatial::Inertia<f64>,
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

/// A random tree: each joint's parent is uniformly one of the earlier joints or the base; random
/// axes, placements, revolute or prismatic, and physically valid random inertias.
pub fn random_tree(rng: &mut Rng, n: usize) -> Model {
    let mut joints = Vec::new();
    let mut frames = vec![frame("base", None, Pose::identity())];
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
        joints.push(joint(
            &format!("j{i}"),
            parent,
            kind,
            axis,
            placement,
            inertia,
        ));
        frames.push(frame(&format!("j{i}_link"), Some(i), Pose::identity()));
    }
    let tip_body = n - 1;
    frames.push(frame(
        "tip",
        Some(tip_body),
        Pose {
            rot: rpy_matrix([0.3, 0.2, 0.1]),
            trans: Vec3([0.1, -0.2, 0.3]),
        },
    ));
    Model {
        name: "random".into(),
        base: "base".into(),
        joints,
        frames,
        gravity: [0.3, -0.2, -9.81],
        root: Root::Fixed,
    }
}
