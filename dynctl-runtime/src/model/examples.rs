//! Small hand-built models for examples, documentation and tests.

use crate::model::{body_inertia, Frame, Joint, JointKind, Model, Root, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Mat3, Pose, Vec3};
use alloc::string::String;
use alloc::vec;

fn joint(name: &str, parent: Option<usize>, placement: Pose<f64>, inertia: Inertia<f64>) -> Joint {
    Joint {
        name: name.into(),
        body: alloc::format!("{name}_link"),
        parent,
        kind: JointKind::Revolute,
        // About −y: positive angles lift links lying along +x against gravity −z.
        axis: [0.0, -1.0, 0.0],
        placement,
        inertia,
        limits: None,
        mimic: None,
        actuator: Default::default(),
    }
}

fn frame(name: &str, body: Option<usize>, x: f64) -> Frame {
    Frame {
        name: name.into(),
        body,
        placement: Pose {
            rot: Mat3::identity(),
            trans: Vec3([x, 0.0, 0.0]),
        },
    }
}

/// A 1-DoF pendulum: a 1 kg rod of length 1 m along +x (centre of mass at 0.5 m, 0.1 kg·m²
/// about it) rotating about −y at the base; `q = 0` is horizontal, gravity `−z`. Tip frame
/// `tip` at the rod's end.
pub fn pendulum() -> Model {
    let inertia = body_inertia(
        1.0,
        [0.5, 0.0, 0.0],
        Mat3::identity(),
        [0.01, 0.1, 0.1, 0.0, 0.0, 0.0],
    );
    Model {
        name: String::from("pendulum"),
        base: String::from("base"),
        joints: vec![joint("j1", None, Pose::identity(), inertia)],
        frames: vec![
            frame("base", None, 0.0),
            frame("j1_link", Some(0), 0.0),
            frame("tip", Some(0), 1.0),
        ],
        gravity: DEFAULT_GRAVITY,
        root: Root::Fixed,
    }
}

/// A planar 2R arm in the x–z plane, joints about −y, links along +x: link 1 is 1.0 m,
/// 1.5 kg with its centre of mass at 0.5 m and 0.12 kg·m² about it; link 2 is 0.8 kg, centre
/// of mass at 0.4 m, 0.07 kg·m², tip frame `tip` at 0.9 m. `q = 0` is stretched out
/// horizontally; gravity `−z`.
pub fn planar_2r() -> Model {
    let in1 = body_inertia(
        1.5,
        [0.5, 0.0, 0.0],
        Mat3::identity(),
        [0.01, 0.12, 0.12, 0.0, 0.0, 0.0],
    );
    let in2 = body_inertia(
        0.8,
        [0.4, 0.0, 0.0],
        Mat3::identity(),
        [0.01, 0.07, 0.07, 0.0, 0.0, 0.0],
    );
    let elbow = Pose {
        rot: Mat3::identity(),
        trans: Vec3([1.0, 0.0, 0.0]),
    };
    Model {
        name: String::from("planar_2r"),
        base: String::from("base"),
        joints: vec![
            joint("j1", None, Pose::identity(), in1),
            joint("j2", Some(0), elbow, in2),
        ],
        frames: vec![
            frame("base", None, 0.0),
            frame("j1_link", Some(0), 0.0),
            frame("j2_link", Some(1), 0.0),
            frame("tip", Some(1), 0.9),
        ],
        gravity: DEFAULT_GRAVITY,
        root: Root::Fixed,
    }
}
