//! Models and helpers shared by the `control_*` tests.
#![allow(dead_code)]

use dynctl_runtime::friction::{Coulomb, JointFriction};
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::spatial::{Inertia, Pose, Vec3};
use dynctl_runtime::{Actuator, GenericModel, JointKind, Model};

use crate::tree_support;
pub use tree_support::add_frame;
use tree_support::{empty_model, push_joint};

pub use dynctl_runtime::model::examples::planar_2r;

pub use dynctl_test_rng::Rng;

/// The friction of the planar 2R plant in the friction tests (`control_friction`,
/// `control_sliding`): viscous, Coulomb (smooth, so that the fixed-step plant does not
/// chatter at rest) and an offset per joint.
pub fn plant_friction() -> JointFriction<2> {
    let a = |viscous, coulomb, offset| Actuator {
        armature: 0.0,
        viscous,
        coulomb,
        offset,
    };
    JointFriction::new(
        [a(0.8, 0.5, 0.3), a(0.3, 0.2, -0.15)],
        Coulomb::Smooth { velocity: 0.05 },
    )
    .unwrap()
}

/// A vector with entries uniform in `[−s, s)`.
pub fn vector<const N: usize>(rng: &mut Rng, s: f64) -> SVector<f64, N> {
    SVector::from_fn(|_, _| rng.uniform(-s, s))
}

pub fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose<f64> {
    Pose {
        rot: rpy_matrix(rpy),
        trans: Vec3(xyz),
    }
}

fn link(mass: f64, com: [f64; 3], i: f64) -> Inertia<f64> {
    body_inertia(mass, com, rpy_matrix([0.0; 3]), [i, i, i, 0.0, 0.0, 0.0])
}

fn revolute(
    name: &str,
    parent: Option<usize>,
    axis: [f64; 3],
    placement: Pose<f64>,
    inertia: Inertia<f64>,
) -> dynctl_runtime::Joint {
    tree_support::joint(name, parent, JointKind::Revolute, axis, placement, inertia)
}

/// A 6-DoF spatial arm built in code (UR-like: base yaw, three parallel pitch joints, a wrist
/// yaw and a wrist pitch), with a tool frame 8 cm past the last joint.
pub fn arm6() -> Model {
    let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let _ = x;
    let joints = vec![
        revolute(
            "j1",
            None,
            z,
            pose([0.0, 0.0, 0.3], [0.0; 3]),
            link(3.0, [0.0, 0.0, 0.05], 0.02),
        ),
        revolute(
            "j2",
            Some(0),
            y,
            pose([0.0, 0.1, 0.05], [0.0; 3]),
            link(2.5, [0.2, 0.0, 0.0], 0.03),
        ),
        revolute(
            "j3",
            Some(1),
            y,
            pose([0.4, -0.05, 0.0], [0.0; 3]),
            link(1.5, [0.17, 0.0, 0.0], 0.015),
        ),
        revolute(
            "j4",
            Some(2),
            y,
            pose([0.35, 0.05, 0.0], [0.0; 3]),
            link(0.8, [0.0, 0.03, 0.0], 0.004),
        ),
        revolute(
            "j5",
            Some(3),
            z,
            pose([0.0, 0.08, 0.0], [0.0; 3]),
            link(0.8, [0.0, 0.0, 0.02], 0.003),
        ),
        revolute(
            "j6",
            Some(4),
            y,
            pose([0.0, 0.0, 0.08], [0.0; 3]),
            link(0.3, [0.0, 0.02, 0.0], 0.001),
        ),
    ];
    let mut m = empty_model("arm6");
    for j in joints {
        push_joint(&mut m, j);
    }
    add_frame(&mut m, "tool", 5, pose([0.0, 0.08, 0.0], [0.0; 3]));
    m
}

/// A 4-DoF spatial arm built in code: base yaw and three parallel pitch joints, a tool frame
/// 15 cm past the last; with a position task (D = 3) it has one redundant direction (the
/// self-motion of the three pitch joints that keeps the tool still).
pub fn arm4() -> Model {
    let (y, z) = ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let joints = vec![
        revolute(
            "a1",
            None,
            z,
            pose([0.0, 0.0, 0.3], [0.0; 3]),
            link(2.0, [0.0, 0.0, 0.05], 0.02),
        ),
        revolute(
            "a2",
            Some(0),
            y,
            pose([0.0, 0.0, 0.1], [0.0; 3]),
            link(2.0, [0.17, 0.0, 0.0], 0.03),
        ),
        revolute(
            "a3",
            Some(1),
            y,
            pose([0.35, 0.0, 0.0], [0.0; 3]),
            link(1.2, [0.15, 0.0, 0.0], 0.015),
        ),
        revolute(
            "a4",
            Some(2),
            y,
            pose([0.3, 0.0, 0.0], [0.0; 3]),
            link(0.5, [0.07, 0.0, 0.0], 0.004),
        ),
    ];
    let mut m = empty_model("arm4");
    for j in joints {
        push_joint(&mut m, j);
    }
    add_frame(&mut m, "tool", 3, pose([0.15, 0.0, 0.0], [0.0; 3]));
    m
}

pub fn robot_4() -> GenericModel<4> {
    GenericModel::new(arm4(), Some("tool")).unwrap()
}

pub fn robot_2r() -> GenericModel<2> {
    GenericModel::new(planar_2r(), Some("tip")).unwrap()
}

pub fn robot_6() -> GenericModel<6> {
    GenericModel::new(arm6(), Some("tool")).unwrap()
}

/// A configuration of `arm6` well away from singularities.
pub fn q6_nominal() -> SVector<f64, 6> {
    SVector::from([0.2, -0.7, 1.1, -0.6, 0.5, 0.3])
}
