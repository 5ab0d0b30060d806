//! The constrained dynamics run without allocating (a real-time path): `constraint_dynamics`
//! (exact and proximal), `impulse_dynamics` and `contact_inverse_dynamics` on a floating
//! base, under the counting global allocator (`alloc_support`), also in f32.

use crate::alloc_support;
use alloc_support::allocations;
use dynctl_runtime::constraints::{
    constraint_dynamics, contact_inverse_dynamics, impulse_dynamics, Actuation, ConstraintSet,
    ContactType, ProximalSettings, ReferenceFrame, RigidConstraintModel,
};
use dynctl_runtime::model::{body_inertia, rpy_matrix, Root};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{
    FloatingFramesModel, FloatingModel, FrameId, GenericFloatingFramesModel, GenericFloatingModel,
};

/// The planar 2R arm on a free-flying base (a 2 kg body at the origin), its tip the one frame:
/// the floating model of these tests and of the contact steps' (`allocation_free_contacts`).
pub(crate) fn floating_arm() -> GenericFloatingFramesModel<9, 8, 1> {
    let mut model = dynctl_runtime::model::examples::planar_2r();
    let inertia = body_inertia(
        2.0,
        [0.0; 3],
        rpy_matrix([0.0; 3]),
        [0.1, 0.2, 0.3, 0.0, 0.0, 0.0],
    );
    model.root = Root::FreeFlyer { inertia };
    GenericFloatingModel::<9, 8>::new(model)
        .and_then(|m| m.with_frames(["tip"]))
        .expect("the floating arm")
}

#[test]
fn constrained_dynamics_do_not_allocate() {
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    // The planar arm on a free-flying base, its tip welded to the world.
    let robot = floating_arm();
    let tip = FrameId::<1>::new(0).expect("one frame");
    let weld = RigidConstraintModel::to_world(ContactType::Contact6D, tip, ReferenceFrame::Local);
    let set = ConstraintSet::<1, 6>::new([weld]).expect("6 rows");
    let mut q = robot.neutral();
    q[7] = 0.4;
    q[8] = -0.7;
    let v = SVector::<f64, 8>::from_fn(|k, _| 0.1 * k as f64 - 0.3);
    let tau = SVector::<f64, 8>::from_fn(|k, _| if k < 6 { 0.0 } else { 0.5 });
    let terms = robot.frames_dynamics_terms(&q, &v);
    let exact = ProximalSettings::default();
    let proximal = ProximalSettings::new(1e-9, 20, 1e-12).expect("valid");
    let (n, out) = allocations(|| constraint_dynamics(&terms, &v, &tau, &set, &exact));
    let out = out.expect("solvable");
    assert_eq!(n, 0, "constraint_dynamics: {n} allocations");
    let (n, damped) = allocations(|| constraint_dynamics(&terms, &v, &tau, &set, &proximal));
    assert_eq!(n, 0, "proximal constraint_dynamics: {n} allocations");
    assert!((damped.expect("solvable").qdd - out.qdd).amax() < 1e-6);
    let (n, jump) = allocations(|| impulse_dynamics(&terms, &v, &set, 0.5, &exact));
    assert_eq!(n, 0, "impulse_dynamics: {n} allocations");
    assert!(jump.is_ok());
    let inverse =
        || contact_inverse_dynamics(&terms, &v, &out.qdd, &set, Actuation::UnactuatedBase);
    let (n, id) = allocations(inverse);
    assert_eq!(n, 0, "contact_inverse_dynamics: {n} allocations");
    assert!(id.is_ok());
    // The same algorithms on f32.
    let (q32, v32, tau32) = (q.cast::<f32>(), v.cast::<f32>(), tau.cast::<f32>());
    let terms32 = robot.frames_dynamics_terms(&q32, &v32);
    let (n, out32) = allocations(|| constraint_dynamics(&terms32, &v32, &tau32, &set, &exact));
    assert_eq!(n, 0, "f32 constraint_dynamics: {n} allocations");
    let err = (out32.expect("solvable").qdd.cast::<f64>() - out.qdd).amax();
    assert!(
        err < 1e-3 * (1.0 + out.qdd.amax()),
        "f32 against f64: {err}"
    );
}
