//! The whole-body laws' allocations per control step, under the counting global allocator
//! (`alloc_support`, per thread): `WholeBodyState::new` and
//! `ContactInverseDynamicsControl::control` make none; `WholeBodyQp::control` makes only
//! Clarabel's (its data is preallocated and updated in place; Clarabel 0.10's interior-point
//! solve allocates once per call).

use crate::alloc_support::allocations;
use dynctl_runtime::constraints::RigidConstraintModel;
use dynctl_runtime::constraints::{ConstraintSet, ContactType, ReferenceFrame};
use dynctl_runtime::control::{ComReference, ContactInverseDynamicsControl, FootTask, TaskGains};
use dynctl_runtime::control::{TaskWeights, WholeBodyController, WholeBodyGains, WholeBodyQp};
use dynctl_runtime::control::{WholeBodyQpSettings, WholeBodyReference, WholeBodyState};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{FloatingModel, FrameId};
use dynctl_tests::floating_model;

/// The allocations Clarabel 0.10's solve makes per call once warm (measured: 1). Loading
/// the step's data into the solver makes none (measured through a temporary hook when this
/// test was written).
const CLARABEL_ALLOCATIONS: usize = 1;
#[test]
fn whole_body_laws_allocate_only_inside_clarabel() {
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    let feet = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
    let robot = floating_model::<19, 18>("robots/solo12.urdf")
        .with_frames(feet)
        .expect("Solo12");
    let mut q = robot.neutral();
    for (k, angle) in [
        0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, -0.8, 1.6, 0.0, -0.8, 1.6,
    ]
    .into_iter()
    .enumerate()
    {
        q[7 + k] = angle;
    }
    let v = SVector::<f64, 18>::from_fn(|k, _| 0.01 * k as f64);
    let (n, state) = allocations(|| WholeBodyState::<19, 18, 4>::new(&robot, &q, &v));
    assert_eq!(n, 0, "WholeBodyState::new: {n} allocations");
    let pd = |w| TaskGains::critically_damped(w).expect("ω > 0");
    let gains = WholeBodyGains {
        com: pd(10.0),
        orientation: pd(10.0),
        foot: pd(20.0),
        posture: pd(5.0),
    };
    let weights = TaskWeights {
        com: 1.0,
        orientation: 0.5,
        foot: 1.0,
        posture: 1e-3,
        regularisation: 1e-6,
    };
    let reference = WholeBodyReference {
        com: ComReference::at(state.com),
        posture: q,
        feet: [FootTask::Stance; 4],
    };
    let stance = FrameId::<4>::all().map(|k| {
        RigidConstraintModel::to_world(ContactType::Contact3D, k, ReferenceFrame::LocalWorldAligned)
    });
    let set = ConstraintSet::<4, 12>::new(stance).expect("12 rows");
    let mut cheap = ContactInverseDynamicsControl::new(set, gains, weights).expect("valid");
    let (n, cmd) = allocations(|| cheap.control(&state, &reference));
    assert_eq!(
        n, 0,
        "ContactInverseDynamicsControl::control: {n} allocations"
    );
    assert!(cmd.is_ok());
    let settings = WholeBodyQpSettings::new(0.6, 2.7);
    let mut qp = WholeBodyQp::new(&state, &reference, gains, weights, settings).expect("valid");
    let mut counts = Vec::with_capacity(4);
    let mut lifted = reference;
    lifted.feet[1] = FootTask::Free;
    qp.control(&state, &reference).expect("the warm-up solve");
    for r in [&reference, &lifted, &reference, &lifted] {
        let (n, cmd) = allocations(|| qp.control(&state, r));
        assert!(cmd.is_ok(), "{:?}", cmd.err());
        counts.push(n);
    }
    println!("WholeBodyQp::control allocations per step (all inside Clarabel's solve): {counts:?}");
    assert!(
        counts.iter().all(|&n| n <= CLARABEL_ALLOCATIONS),
        "allocations per step: {counts:?}"
    );
}
