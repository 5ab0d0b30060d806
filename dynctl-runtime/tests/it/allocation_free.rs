//! The generic models' fused terms over all frames run without allocating (a real-time path):
//! `frames_dynamics_terms` of `GenericFramesModel` and `GenericFloatingFramesModel` under a
//! counting global allocator; so do the LQR designs on stack matrices and the time-varying
//! LQR law, and the batch calls (lanes and the scalar tail).

use crate::alloc_support;
use alloc_support::allocations;
use dynctl_runtime::control::{finite_horizon_lqr, lqr, time_varying_lqr, TimeVaryingLqr};
use dynctl_runtime::linearization::linearize;
use dynctl_runtime::model::{body_inertia, rpy_matrix, Root};
use dynctl_runtime::nalgebra::SMatrix;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::{Controller, JointReference};
use dynctl_runtime::{FloatingFramesModel, FramesModel, GenericFloatingModel, GenericModel};

#[test]
fn fused_frames_terms_do_not_allocate() {
    // The counter sees an allocation.
    assert_eq!(allocations(|| Vec::<u8>::with_capacity(8)).0, 1);
    let model = dynctl_runtime::model::examples::planar_2r();
    let arm = GenericModel::<2>::new(model.clone(), None)
        .and_then(|g| g.with_frames(["j2_link", "tip"]))
        .unwrap();
    let q = SVector::<f64, 2>::from([0.3, -0.7]);
    let qd = SVector::<f64, 2>::from([1.1, 0.4]);
    let (n, terms) = allocations(|| arm.frames_dynamics_terms(&q, &qd));
    assert_eq!(n, 0, "fixed base: {n} allocations");
    // The call did compute something: the elbow is 1 m from the base.
    assert!((terms.poses[0].translation.vector.norm() - 1.0).abs() < 1e-12);

    let mut floating = model;
    let inertia = body_inertia(
        2.0,
        [0.0; 3],
        rpy_matrix([0.0; 3]),
        [0.1, 0.1, 0.1, 0.0, 0.0, 0.0],
    );
    floating.root = Root::FreeFlyer { inertia };
    let robot = GenericFloatingModel::<9, 8>::new(floating)
        .and_then(|g| g.with_frames(["j2_link", "tip"]))
        .unwrap();
    let mut q = SVector::<f64, 9>::zeros();
    q[6] = 1.0;
    q[7] = 0.3;
    let v = SVector::<f64, 8>::from_fn(|k, _| 0.1 * k as f64 - 0.3);
    let (n, terms) = allocations(|| robot.frames_dynamics_terms(&q, &v));
    assert_eq!(n, 0, "floating base: {n} allocations");
    assert!(terms.mass_matrix[(0, 0)] > 0.0);

    lqr_design_and_laws();
    batch_calls_do_not_allocate();
}

/// The LQR designs on stack matrices (infinite horizon, finite horizon and time-varying into
/// a caller's slice) and the time-varying law's `torque` do not allocate.
fn lqr_design_and_laws() {
    let arm = GenericModel::<2>::new(dynctl_runtime::model::examples::planar_2r(), None).unwrap();
    let up = SVector::<f64, 2>::from([std::f64::consts::FRAC_PI_2, 0.0]);
    let zero = SVector::<f64, 2>::zeros();
    let sys = linearize::<f64, 2, 4, _>(&arm, &up, &zero, &zero).zoh(1e-3);
    let (q, r) = (
        SMatrix::<f64, 4, 4>::identity(),
        SMatrix::<f64, 2, 2>::identity(),
    );
    let (n, sol) = allocations(|| lqr(&sys, &q, &r));
    assert_eq!(n, 0, "lqr: {n} allocations");
    let sol = sol.unwrap();
    let mut gains = [SMatrix::<f64, 2, 4>::zeros(); 8];
    let systems = [sys; 8];
    let (n, p) = allocations(|| finite_horizon_lqr(&sys, &q, &r, &sol.p, &mut gains));
    assert_eq!(n, 0, "finite_horizon_lqr: {n} allocations");
    assert!((p.unwrap() - sol.p).amax() < 1e-9 * sol.p.amax());
    let (n, p) = allocations(|| time_varying_lqr(&systems, &q, &r, &sol.p, &mut gains));
    assert_eq!(
        (n, p.is_ok()),
        (0, true),
        "time_varying_lqr: {n} allocations"
    );
    let mut law = TimeVaryingLqr::new(gains.to_vec(), vec![zero; 8], 1e-3).unwrap();
    let reference = JointReference::hold(up);
    let (n, tau) =
        allocations(|| law.torque(3e-3, &(up + SVector::from([0.1, 0.0])), &zero, &reference));
    assert_eq!(n, 0, "TimeVaryingLqr::torque: {n} allocations");
    assert!((tau + sol.k.column(0) * 0.1).amax() < 1e-9 * sol.k.amax());
}

/// `_batch` calls (whole lane packs and a scalar tail, `f64` and `f32`) do not allocate.
fn batch_calls_do_not_allocate() {
    use dynctl_runtime::RobotModel;
    let arm = GenericModel::<2>::new(dynctl_runtime::model::examples::planar_2r(), None).unwrap();
    let q: Vec<SVector<f64, 2>> = (0..11)
        .map(|k| SVector::from([0.1 * k as f64, -0.2]))
        .collect();
    let qd = vec![SVector::<f64, 2>::from([0.5, 1.0]); 11];
    let mut tau = vec![SVector::<f64, 2>::zeros(); 11];
    let (n, r) = allocations(|| arm.inverse_dynamics_batch(&q, &qd, &qd, &mut tau));
    assert_eq!(n, 0, "inverse_dynamics_batch: {n} allocations");
    r.unwrap();
    assert_eq!(tau[10], arm.inverse_dynamics(&q[10], &qd[10], &qd[10]));
    let q32: Vec<SVector<f32, 2>> = q.iter().map(|q| q.cast()).collect();
    let mut m = vec![SMatrix::<f32, 2, 2>::zeros(); 11];
    let (n, r) = allocations(|| arm.mass_matrix_batch(&q32, &mut m));
    assert_eq!(n, 0, "mass_matrix_batch (f32): {n} allocations");
    r.unwrap();
    assert!(m[3][(0, 0)] > 0.0);
}
