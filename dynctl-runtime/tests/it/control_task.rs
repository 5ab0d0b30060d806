//! Task-space laws on the 6-DoF arm: computed torque converges in position and orientation
//! (and tracks exactly on a perfect model), the null-space posture leaves the task untouched,
//! PD + g converges to a pose, PID removes the steady error of a constant disturbance, and the
//! damped least-squares inverse.

use crate::control_support;

use control_support::{q6_nominal, robot_4, robot_6, Rng};
use dynctl_runtime::control::{
    Controller, DampedPseudoInverse, NullSpacePosture, PdGains, PidGains, Saturated,
    TaskComputedTorque, TaskPdGravity, TaskPidGravity,
};
use dynctl_runtime::nalgebra::{
    IsometryMatrix3, Matrix6, Rotation3, SMatrix, SVector, Translation3, Vector3,
};
use dynctl_runtime::sim::{ControlMode, Simulator};
use dynctl_runtime::trajectory::{PoseTrajectory, Trajectory};
use dynctl_runtime::{RobotModel, TaskReference};

/// The target: 10 cm along a diagonal and 0.4 rad about a tilted axis from the start pose.
fn target(start: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
    let rot = Rotation3::from_scaled_axis(Vector3::new(0.2, -0.3, 0.15));
    IsometryMatrix3::from_parts(
        Translation3::from(start.translation.vector + Vector3::new(0.06, -0.05, 0.06)),
        rot * start.rotation,
    )
}

#[test]
fn task_computed_torque_converges_in_position_and_orientation() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let start = robot.forward_kinematics(&q0);
    // The trajectory starts 3 cm and 0.1 rad away from where the tip is.
    let offset = IsometryMatrix3::new(Vector3::new(0.03, 0.0, -0.01), Vector3::new(0.0, 0.1, 0.0));
    let traj = PoseTrajectory::new(&(offset * start), &target(&start), 2.0).unwrap();
    let mut ct = TaskComputedTorque::new(
        robot.clone(),
        PdGains::<6>::critically_damped(12.0).unwrap(),
    );
    let rec = Simulator::new(robot, 1e-3)
        .run(&mut ct, |t| traj.sample(t), &q0, &SVector::zeros(), 4.0)
        .unwrap();
    let (p0, o0) = (rec.error_norm(0, 0..3), rec.error_norm(0, 3..6));
    assert!(p0 > 0.02 && o0 > 0.09, "{p0} {o0}");
    let (pf, of) = (rec.final_error(0..3), rec.final_error(3..6));
    eprintln!("task CT: initial {p0:.3} m {o0:.3} rad, final {pf:e} m {of:e} rad");
    assert!(pf < 1e-6 && of < 1e-6, "final errors {pf:e} m, {of:e} rad");
    // No overshoot beyond the initial error (critically damped, decoupled).
    assert!(rec.max_error(0..3) <= 1.01 * p0 && rec.max_error(3..6) <= 1.01 * o0);
}

/// On a perfect model and started on the trajectory, the task error stays at round-off
/// level under the continuous law.
#[test]
fn task_computed_torque_tracks_exactly_from_the_trajectory() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let start = robot.forward_kinematics(&q0);
    let traj = PoseTrajectory::new(&start, &target(&start), 1.5).unwrap();
    let mut ct = TaskComputedTorque::new(
        robot.clone(),
        PdGains::<6>::critically_damped(10.0).unwrap(),
    );
    let rec = Simulator::new(robot, 1e-3)
        .with_control(ControlMode::Continuous)
        .run(&mut ct, |t| traj.sample(t), &q0, &SVector::zeros(), 2.0)
        .unwrap();
    eprintln!(
        "task CT on trajectory: {:e} m {:e} rad",
        rec.max_error(0..3),
        rec.max_error(3..6)
    );
    assert!(rec.max_error(0..3) < 1e-7 && rec.max_error(3..6) < 1e-7);
}

/// Position-only task (D = 3) on the 6-DoF arm: three redundant directions. The posture acts
/// in the null space only (the task error is the same with and without it) and brings the
/// redundant motion to rest near the preferred configuration.
#[test]
fn position_task_with_null_space_posture() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let p_goal = robot.forward_kinematics(&q0).translation.vector + Vector3::new(-0.05, 0.08, 0.04);
    let mut goal = TaskReference::hold(&robot.forward_kinematics(&q0));
    goal.position = p_goal;
    let q_rest = q0 + SVector::from([0.3, 0.0, 0.0, 0.2, -0.3, 0.4]);
    let posture = NullSpacePosture {
        q_rest,
        gains: PdGains::critically_damped(4.0).unwrap(),
    };
    let sim = Simulator::new(robot.clone(), 1e-3).with_control(ControlMode::Continuous);
    let gains = PdGains::<3>::critically_damped(10.0).unwrap();

    let mut plain = TaskComputedTorque::new(robot.clone(), gains);
    let a = sim
        .run(&mut plain, |_| goal, &q0, &SVector::zeros(), 6.0)
        .unwrap();
    let mut with = TaskComputedTorque::new(robot.clone(), gains).with_posture(posture);
    let b = sim
        .run(&mut with, |_| goal, &q0, &SVector::zeros(), 6.0)
        .unwrap();

    assert!(b.final_error(0..3) < 1e-8, "{:e}", b.final_error(0..3));
    let same = (0..a.len())
        .map(|k| (a.error_norm(k, 0..3) - b.error_norm(k, 0..3)).abs())
        .fold(0.0, f64::max);
    assert!(same < 1e-7, "the posture disturbed the task by {same:e}");
    // The posture has moved the redundant joints (the joint paths differ) and settled them.
    let (qa, qb) = (a.q.last().unwrap(), b.q.last().unwrap());
    assert!((qa - qb).norm() > 0.1);
    assert!(b.qd.last().unwrap().norm() < 1e-4);
    // At rest the posture's residual lies in the task's row space: J⁺J u₀ = u₀.
    let j = robot.jacobian(qb).fixed_rows::<3>(0).into_owned();
    let u0 = posture.command(qb, &SVector::zeros());
    let jp = DampedPseudoInverse::default().inverse(&j);
    assert!((u0 - jp * (j * u0)).norm() < 1e-5 * (1.0 + u0.norm()));
}

fn pd_task_gains() -> PdGains<6> {
    PdGains {
        kp: SVector::from([400.0, 400.0, 400.0, 30.0, 30.0, 30.0]),
        kd: SVector::from([60.0, 60.0, 60.0, 2.0, 2.0, 2.0]),
    }
}

#[test]
fn task_pd_gravity_converges_to_a_pose() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let goal = TaskReference::hold(&target(&robot.forward_kinematics(&q0)));
    let mut pd = TaskPdGravity::new(robot.clone(), pd_task_gains(), SVector::zeros()).unwrap();
    let rec = Simulator::new(robot, 1e-3)
        .run(&mut pd, |_| goal, &q0, &SVector::zeros(), 8.0)
        .unwrap();
    eprintln!(
        "task PD: final {:e} m {:e} rad",
        rec.final_error(0..3),
        rec.final_error(3..6)
    );
    assert!(rec.final_error(0..3) < 1e-5 && rec.final_error(3..6) < 1e-5);
}

/// A constant joint disturbance: task PD + g settles where `Jᵀ K_p ẽ = −d`; task PID's
/// integral removes the error.
#[test]
fn task_pid_removes_the_steady_error_of_a_constant_disturbance() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let goal = TaskReference::hold(&robot.forward_kinematics(&q0));
    let d = SVector::from([1.0, -2.0, 1.5, 0.5, -0.3, 0.2]);
    let sim = Simulator::new(robot.clone(), 1e-3);
    let mut pd = TaskPdGravity::new(robot.clone(), pd_task_gains(), SVector::zeros()).unwrap();
    let a = sim
        .run_with_disturbance(&mut pd, |_| goal, |_, _, _| d, &q0, &SVector::zeros(), 8.0)
        .unwrap();
    let e = SVector::<f64, 6>::from_column_slice(a.error(a.len() - 1));
    let j = robot.jacobian(a.q.last().unwrap());
    let residual = j.transpose() * pd_task_gains().kp.component_mul(&e) + d;
    assert!(
        residual.norm() < 1e-3 * d.norm(),
        "Jᵀ Kp e + d = {residual}"
    );
    assert!(a.final_error(0..3) > 1e-3);

    let mut gains = PidGains::from_pd(
        &pd_task_gains(),
        &SVector::from([2000.0, 2000.0, 2000.0, 60.0, 60.0, 60.0]),
    )
    .unwrap();
    gains = gains.with_integral_limit(&SVector::repeat(50.0)).unwrap();
    let mut pid = TaskPidGravity::new(robot, gains, SVector::zeros()).unwrap();
    let b = sim
        .run_with_disturbance(
            &mut pid,
            |_| goal,
            |_, _, _| d,
            &q0,
            &SVector::zeros(),
            12.0,
        )
        .unwrap();
    eprintln!(
        "task PID: PD leaves {:e} m, PID {:e} m {:e} rad",
        a.final_error(0..3),
        b.final_error(0..3),
        b.final_error(3..6)
    );
    assert!(b.final_error(0..3) < 1e-5 && b.final_error(3..6) < 1e-5);
}

#[test]
fn damped_pseudo_inverse() {
    let mut rng = Rng::new(20);
    let dls = DampedPseudoInverse::default();
    for _ in 0..20 {
        let j = SMatrix::<f64, 6, 7>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        // Far from singular: the exact right inverse, J J⁺ = I.
        let a = j * j.transpose();
        let s_min = a.symmetric_eigen().eigenvalues.min();
        if s_min.sqrt() > dls.epsilon {
            assert_eq!(dls.damping(&j), 0.0);
            assert!((j * dls.inverse(&j) - Matrix6::identity()).norm() < 1e-9);
        }
        // A rank-deficient Jacobian: finite, bounded by 1/(2λ_max) in every direction.
        let mut js = j;
        let row = js.row(0).into_owned();
        js.set_row(5, &(row * 2.0));
        let damping = dls.damping(&js);
        assert!(
            (damping - dls.lambda_max * dls.lambda_max).abs() < 1e-9,
            "{damping}"
        );
        let p = dls.inverse(&js);
        let norm = p.svd(false, false).singular_values.max();
        assert!(norm <= 1.0 / (2.0 * dls.lambda_max) + 1e-9, "{norm}");
    }
}

/// A limiter that clamps without telling the law (no anti-windup), for comparison.
struct ClampOnly<C>(C, SVector<f64, 6>);
impl<C: Controller<6>> Controller<6> for ClampOnly<C> {
    type Reference = C::Reference;
    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, 6>,
        qd: &SVector<f64, 6>,
        r: &C::Reference,
    ) -> SVector<f64, 6> {
        self.0
            .torque(t, q, qd, r)
            .zip_map(&self.1, |x, l| x.clamp(-l, l))
    }
}

/// Task PID (full pose) under tight joint limits: the saturated joint torque, mapped to the
/// task through `J⁺ᵀ`, pulls the integral back (back-calculation). Without the report the
/// integral winds up and the tip overshoots, which the same law without limits does not; with
/// it the saturated run overshoots no more than the free one and converges like it.
#[test]
fn saturated_task_pid_does_not_wind_up() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let mut goal = TaskReference::hold(&robot.forward_kinematics(&q0));
    let step = Vector3::new(0.15, 0.0, 0.1);
    goal.position += step;
    let gains = PidGains::from_pd(
        &pd_task_gains(),
        &SVector::from([1000.0, 1000.0, 1000.0, 60.0, 60.0, 60.0]),
    )
    .unwrap();
    // Enough to hold the goal, not to move there at full speed.
    let limit = robot.gravity(&q0).abs() * 1.3 + SVector::repeat(1.0);
    let sim = Simulator::new(robot.clone(), 1e-3);
    // How far the tip goes past the goal along the step.
    let overshoot = |rec: &dynctl_runtime::Record<6>| {
        (0..rec.len())
            .map(|k| -Vector3::from_column_slice(&rec.error(k)[..3]).dot(&step.normalize()))
            .fold(0.0, f64::max)
    };
    let mut free = TaskPidGravity::new(robot.clone(), gains, SVector::zeros()).unwrap();
    let f = sim
        .run(&mut free, |_| goal, &q0, &SVector::zeros(), 6.0)
        .unwrap();
    let mut plain = ClampOnly(
        TaskPidGravity::new(robot.clone(), gains, SVector::zeros()).unwrap(),
        limit,
    );
    let a = sim
        .run(&mut plain, |_| goal, &q0, &SVector::zeros(), 6.0)
        .unwrap();
    let mut aw = Saturated::new(
        TaskPidGravity::new(robot, gains, SVector::zeros()).unwrap(),
        limit,
    )
    .unwrap();
    let b = sim
        .run(&mut aw, |_| goal, &q0, &SVector::zeros(), 6.0)
        .unwrap();
    let (of, oa, ob) = (overshoot(&f), overshoot(&a), overshoot(&b));
    eprintln!(
        "task PID step: overshoot {of:.4} m free, {oa:.4} m saturated, {ob:.4} m with \
         anti-windup; final {:.1e}, {:.1e}, {:.1e} m",
        f.final_error(0..3),
        a.final_error(0..3),
        b.final_error(0..3)
    );
    assert!(
        (0..6).any(|i| a.max_torque()[i] >= limit[i] - 1e-12),
        "the limits were reached"
    );
    assert!(
        oa > 0.02 && oa > 10.0 * of,
        "the plain integral winds up: {oa} vs {of}"
    );
    assert!(ob <= of + 1e-3, "{ob} vs {of}");
    assert!(b.final_error(0..3) <= 1.2 * f.final_error(0..3) + 1e-6);
    assert!(a.final_error(0..3) > 3.0 * f.final_error(0..3));
}

/// Task PD + g on a redundant arm (4 joints, position task): started at the set point with a
/// pure self-motion, `q̇₀ ∈ null J`, `|q̇₀| = 1 rad/s`. The task damping `Jᵀ K_d J` does not
/// see it; the joint damping `D` does: after 20 s it has decayed (`|q̇| < 1e-6`) and the tip
/// is back at the set point. The same law with `D = 0` (the field set by hand: `new` refuses
/// it for `N > D`) keeps most of the self-motion and drifts the joints.
#[test]
fn task_pd_gravity_damps_the_self_motion_of_a_redundant_arm() {
    let robot = robot_4();
    let q0 = SVector::<f64, 4>::from([0.3, 0.6, -1.2, 0.8]);
    let goal = TaskReference::hold(&robot.forward_kinematics(&q0));
    let j = robot.jacobian(&q0).fixed_rows::<3>(0).into_owned();
    // null(J) of a 3×4 J: the signed 3×3 minors, n_k = (−1)^k det(J without column k).
    let minor = |k: usize| {
        let cols: Vec<usize> = (0..4).filter(|&c| c != k).collect();
        let m = dynctl_runtime::nalgebra::Matrix3::from_fn(|r, c| j[(r, cols[c])]);
        (-1.0f64).powi(k as i32) * m.determinant()
    };
    let qd0 = SVector::<f64, 4>::from_fn(|k, _| minor(k)).normalize();
    assert!((j * qd0).norm() < 1e-12 && (qd0.norm() - 1.0).abs() < 1e-12);
    let gains = PdGains::<3>::critically_damped(10.0)
        .unwrap()
        .scaled(&SVector::repeat(2.0))
        .unwrap();
    let joint_damping = SVector::repeat(2.0);
    assert!(TaskPdGravity::new(robot.clone(), gains, SVector::<f64, 4>::zeros()).is_err());
    let sim = Simulator::new(robot.clone(), 1e-3);
    let mut law = TaskPdGravity::new(robot.clone(), gains, joint_damping).unwrap();
    let rec = sim.run(&mut law, |_| goal, &q0, &qd0, 20.0).unwrap();
    let (qd_end, q_end) = (rec.qd.last().unwrap(), rec.q.last().unwrap());
    let tip = robot.forward_kinematics(q_end).translation.vector - goal.position;
    eprintln!(
        "with D: |q̇(20)| = {:.3e}, drift {:.3e} rad, tip {:.3e} m",
        qd_end.norm(),
        (q_end - q0).norm(),
        tip.norm()
    );
    assert!(qd_end.norm() < 1e-6, "|q̇(20)| = {}", qd_end.norm());
    assert!(tip.norm() < 1e-5, "tip error {}", tip.norm());
    let mut old = TaskPdGravity::new(robot.clone(), gains, joint_damping).unwrap();
    old.joint_damping = SVector::zeros();
    let rec = sim.run(&mut old, |_| goal, &q0, &qd0, 20.0).unwrap();
    let (qd_end, q_end) = (rec.qd.last().unwrap(), rec.q.last().unwrap());
    eprintln!(
        "without D: |q̇(20)| = {:.3e}, drift {:.3e} rad",
        qd_end.norm(),
        (q_end - q0).norm()
    );
    assert!(
        qd_end.norm() > 0.3,
        "undamped self-motion decayed: {}",
        qd_end.norm()
    );
}
