//! The interaction path runs without allocating (a real-time path): the wall's joint effort
//! `Jᵀ w` the simulator adds at every stage, and one evaluation of each interaction law,
//! under the counting global allocator (`alloc_support`).

use crate::alloc_support;
use crate::control_support;
use alloc_support::allocations;
use control_support::{q6_nominal, robot_6};
use dynctl_runtime::control::{
    Admittance, Controller, ForceFeedback, HybridForceMotion, HybridGains, HybridReference,
    ImpedanceGains, JointImpedance, OperationalSpaceControl, PassivityBased, PassivityGains,
    PdGains, TaskImpedance,
};
use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_runtime::sim::{CompliantWall, Simulator};
use dynctl_runtime::{JointReference, RobotModel, TaskReference};

#[test]
fn interaction_path_does_not_allocate() {
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    let robot = robot_6();
    let q = q6_nominal();
    let qd = SVector::<f64, 6>::repeat(0.1);
    let p = robot.forward_kinematics(&q).translation.vector;
    // The tip 1 mm inside a wall.
    let wall = CompliantWall::new(p + Vector3::x() * 1e-3, Vector3::x(), 1e4, 10.0).unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3);
    let (n, tau) = allocations(|| sim.external_effort(&wall, 0.0, &q, &qd));
    assert_eq!(n, 0, "external effort: {n} allocations");
    assert!(tau.norm() > 1.0, "the wall pushed: {tau:?}");

    let w = SVector::<f64, 6>::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let task = TaskReference::hold(&robot.forward_kinematics(&q));
    let joint = JointReference::hold(q);
    let g3 = ImpedanceGains::new(Vector3::repeat(500.0), Vector3::repeat(50.0)).unwrap();
    let g6 = ImpedanceGains::new(SVector::repeat(5.0), SVector::repeat(0.5)).unwrap();
    let mut imp =
        TaskImpedance::<_, 6, 3>::with_inertia(robot.clone(), g3, Vector3::repeat(2.0)).unwrap();
    let mut jimp = JointImpedance::with_inertia(robot.clone(), g6, SVector::repeat(0.1)).unwrap();
    let hg = HybridGains::new(
        Vector3::repeat(400.0),
        Vector3::repeat(40.0),
        Vector3::repeat(0.1),
        Vector3::repeat(50.0),
    )
    .unwrap();
    let mut hyb =
        HybridForceMotion::<_, 6, 3>::new(robot.clone(), hg, [false, true, true]).unwrap();
    let inner = OperationalSpaceControl::<_, 6, 3>::new(
        robot.clone(),
        PdGains::critically_damped(50.0).unwrap(),
    );
    let mut adm = Admittance::new(inner, g3, Vector3::repeat(2.0)).unwrap();
    let pg = PassivityGains::new(SVector::repeat(4.0), SVector::repeat(1.0)).unwrap();
    let mut pb = PassivityBased::new(robot.clone(), pg);
    let hybrid_ref = HybridReference {
        motion: task,
        force: Vector3::new(10.0, 0.0, 0.0),
    };
    let (n, out) = allocations(|| {
        imp.measure(&w);
        jimp.measure(&w);
        hyb.measure(&w);
        adm.measure(&w);
        [
            imp.torque(0.0, &q, &qd, &task),
            jimp.torque(0.0, &q, &qd, &joint),
            hyb.torque(0.0, &q, &qd, &hybrid_ref),
            adm.torque(0.0, &q, &qd, &task),
            adm.torque(1e-3, &q, &qd, &task),
            pb.torque(0.0, &q, &qd, &joint),
        ]
    });
    assert_eq!(n, 0, "interaction laws: {n} allocations");
    assert!(out
        .iter()
        .all(|t| t.iter().all(|x| x.is_finite()) && t.norm() > 0.0));
}
