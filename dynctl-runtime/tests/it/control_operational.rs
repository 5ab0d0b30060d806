//! Task-space laws against their theory on the 6-DoF arm: the task error of computed torque,
//! the operational-space law and task backstepping follows the analytic e(t); the
//! operational-space quantities (Λ, J̄, n_μ) and the law's collapse to `M J⁻¹[…] + n` for a
//! square Jacobian; the dynamically consistent null space leaves the task untouched while the
//! posture moves; computed torque linearised at the desired state.

use crate::control_support;

use control_support::{q6_nominal, robot_6, vector, Rng};
use dynctl_runtime::control::{
    Controller, DampedPseudoInverse, DualLoopGains, NullSpacePosture, OperationalSpace,
    OperationalSpaceControl, PdGains, TaskBackstepping, TaskComputedTorque, TaskPdGravity,
    VelocityPosture,
};
use dynctl_runtime::nalgebra::{IsometryMatrix3, SMatrix, SVector, Vector3};
use dynctl_runtime::sim::{ControlMode, Simulator};
use dynctl_runtime::trajectory::{Polynomial, PoseTrajectory, Trajectory};
use dynctl_runtime::{
    GenericModel, JointReference, Record, RobotModel, TaskJointReference, TaskReference,
};

/// `e(t)` of the cascade `σ̇ = −kσ`, `ė = −λe + σ` (`k = λ`: critically damped computed
/// torque with `ω = λ`).
fn cascade(e0: f64, ed0: f64, l: f64, k: f64, t: f64) -> f64 {
    let s0 = ed0 + l * e0;
    if (k - l).abs() < 1e-12 {
        (e0 + s0 * t) * (-l * t).exp()
    } else {
        e0 * (-l * t).exp() + s0 * ((-l * t).exp() - (-k * t).exp()) / (k - l)
    }
}

/// The largest deviation of the recorded position error (components 0..3) from `theory`.
fn position_deviation(rec: &Record<6>, theory: impl Fn(usize, f64) -> f64) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..rec.len() {
        for i in 0..3 {
            worst = worst.max((rec.error(k)[i] - theory(i, rec.t[k])).abs());
        }
    }
    worst
}

/// A pose trajectory from the tip at `q0` moved by `offset` (so the run starts off it) to a
/// target 10 cm and 0.4 rad away.
fn pose_trajectory(robot: &GenericModel<6>, offset: &IsometryMatrix3<f64>) -> PoseTrajectory {
    let start = robot.forward_kinematics(&q6_nominal());
    let rot = dynctl_runtime::nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.2, -0.3, 0.15));
    let target = IsometryMatrix3::from_parts(
        (start.translation.vector + Vector3::new(0.06, -0.05, 0.06)).into(),
        rot * start.rotation,
    );
    PoseTrajectory::new(&(offset * start), &target, 1.5).unwrap()
}

/// The initial task error and its rate at `q0` at rest for the reference `r0`.
fn initial_error(
    robot: &GenericModel<6>,
    r0: &TaskReference,
) -> (SVector<f64, 6>, SVector<f64, 6>) {
    let q0 = q6_nominal();
    let e0 = dynctl_runtime::control::task_error(r0, &robot.forward_kinematics(&q0));
    let v = SVector::<f64, 6>::from_iterator(
        r0.linear_velocity
            .iter()
            .chain(r0.angular_velocity.iter())
            .copied(),
    );
    (e0, v)
}

/// Task computed torque (full pose, continuous evaluation) on a perfect model: the position
/// error follows `(e₀ + (ė₀ + ωe₀)t)e^{−ωt}` exactly, the orientation error to first order
/// (its derivative is `ω_d − ω` only near zero).
#[test]
fn task_computed_torque_error_is_critically_damped() {
    let robot = robot_6();
    let offset = IsometryMatrix3::new(
        Vector3::new(0.02, -0.01, 0.015),
        Vector3::new(0.0, 0.03, -0.02),
    );
    let traj = pose_trajectory(&robot, &offset);
    let (e0, ed0) = initial_error(&robot, &traj.sample(0.0));
    let w = 9.0;
    let mut ct =
        TaskComputedTorque::new(robot.clone(), PdGains::<6>::critically_damped(w).unwrap());
    let rec = Simulator::new(robot, 1e-3)
        .with_control(ControlMode::Continuous)
        .run(
            &mut ct,
            |t| traj.sample(t),
            &q6_nominal(),
            &SVector::zeros(),
            2.0,
        )
        .unwrap();
    let worst = position_deviation(&rec, |i, t| cascade(e0[i], ed0[i], w, w, t));
    let mut worst_o: f64 = 0.0;
    for k in 0..rec.len() {
        for i in 3..6 {
            worst_o = worst_o.max((rec.error(k)[i] - cascade(e0[i], ed0[i], w, w, rec.t[k])).abs());
        }
    }
    let eo = e0.fixed_rows::<3>(3).norm();
    eprintln!("task CT: position deviation {worst:e} m, orientation {worst_o:e} rad of {eo:.3}");
    assert!(rec.error_norm(0, 0..3) > 0.02);
    assert!(worst < 1e-6, "{worst:e}");
    // Second order in the orientation error: a few per cent of it at 0.036 rad.
    assert!(worst_o < 0.05 * eo, "{worst_o:e}");
}

/// The operational-space law on the square 6-DoF arm equals the collapsed computed-torque form
/// `τ = M J⁻¹ (μ̈_d + Γ₁ė + Γ₂e − J̇q̇) + n`, and its quantities are `Λ = J⁻ᵀ M J⁻¹`,
/// `J̄ = J⁻¹`, `n_μ = J⁻ᵀ n − Λ J̇q̇`, at random states.
#[test]
fn operational_space_collapses_to_computed_torque_for_a_square_jacobian() {
    let mut rng = Rng::new(40);
    let robot = robot_6();
    let gains = PdGains::<6>::critically_damped(7.0).unwrap();
    let mut osc = OperationalSpaceControl::new(robot.clone(), gains);
    let mut ct = TaskComputedTorque::new(robot.clone(), gains);
    let rel = |a: &SVector<f64, 6>, b: &SVector<f64, 6>| (a - b).norm() / b.norm();
    for _ in 0..10 {
        let q = q6_nominal() + vector::<6>(&mut rng, 0.4);
        let qd: SVector<f64, 6> = vector(&mut rng, 1.0);
        let terms = robot.dynamics_terms(&q, &qd);
        let j_inv = terms.jacobian.try_inverse().unwrap();
        let os =
            OperationalSpace::<6, 6>::from_terms(&terms, &DampedPseudoInverse::default()).unwrap();
        let lambda = j_inv.transpose() * terms.mass_matrix * j_inv;
        assert!((os.inertia - lambda).norm() < 1e-9 * lambda.norm());
        assert!((os.inverse - j_inv).norm() < 1e-9 * j_inv.norm());
        let mu = j_inv.transpose() * terms.nonlinear_effects - lambda * terms.jacobian_dot_qdot;
        let mu_os = os.bias(&terms.nonlinear_effects, &terms.jacobian_dot_qdot);
        assert!(rel(&mu_os, &mu) < 1e-9, "{mu_os} vs {mu}");
        // A reference near the tip, moving.
        let tip = robot.forward_kinematics(&q);
        let mut r = TaskReference::hold(
            &(IsometryMatrix3::new(vector(&mut rng, 0.02), vector(&mut rng, 0.05)) * tip),
        );
        r.linear_velocity = vector(&mut rng, 0.3);
        r.angular_velocity = vector(&mut rng, 0.5);
        r.linear_acceleration = vector(&mut rng, 1.0);
        r.angular_acceleration = vector(&mut rng, 1.0);
        let a = osc.torque(0.0, &q, &qd, &r);
        let b = ct.torque(0.0, &q, &qd, &r);
        assert!(rel(&a, &b) < 1e-9, "{a} vs {b}");
    }
}

/// The dynamically consistent projector: at random states of the 6-DoF arm with a position
/// task (three redundant directions), the posture torque of the torque-level laws produces no
/// task acceleration, `J M⁻¹ Δτ = 0`, whereas the kinematic projector `I − Jᵀ J⁺ᵀ` does.
#[test]
fn torque_level_posture_does_not_accelerate_the_task() {
    let mut rng = Rng::new(41);
    let robot = robot_6();
    let q_rest = q6_nominal() + SVector::from([0.3, 0.0, 0.0, 0.2, -0.3, 0.4]);
    let posture = NullSpacePosture {
        q_rest,
        gains: PdGains::critically_damped(4.0).unwrap(),
    };
    let gains = PdGains::<3>::critically_damped(10.0).unwrap();
    let joint_damping = SVector::repeat(0.5);
    let mut plain = TaskPdGravity::new(robot.clone(), gains, joint_damping).unwrap();
    let mut with = TaskPdGravity::new(robot.clone(), gains, joint_damping)
        .unwrap()
        .with_posture(posture);
    for _ in 0..10 {
        let q = q6_nominal() + vector::<6>(&mut rng, 0.4);
        let qd: SVector<f64, 6> = vector(&mut rng, 1.0);
        let r = TaskReference::hold(&robot.forward_kinematics(&q6_nominal()));
        let dtau = with.torque(0.0, &q, &qd, &r) - plain.torque(0.0, &q, &qd, &r);
        let j = robot.jacobian(&q).fixed_rows::<3>(0).into_owned();
        let m_inv = robot.mass_matrix_inverse(&q);
        let task_acc = j * m_inv * dtau;
        let scale = (j * m_inv).norm() * dtau.norm();
        assert!(dtau.norm() > 0.1, "the posture acts: {dtau}");
        assert!(task_acc.norm() < 1e-12 * scale, "J M⁻¹ Δτ = {task_acc}");
        // The kinematic projector would push the tip.
        let jp = DampedPseudoInverse::default().inverse(&j);
        let u0 = posture.command(&q, &qd);
        let kinematic = u0 - j.transpose() * (jp.transpose() * u0);
        assert!((j * m_inv * kinematic).norm() > 1e-3 * scale);
    }
}

/// Operational-space control of the position (D = 3, three redundant directions) with and
/// without a posture: the position error follows the designed law exactly in both runs (the
/// posture never enters the task), while the posture moves the joints.
#[test]
fn operational_space_task_converges_at_its_rate_while_the_posture_moves() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let mut goal = TaskReference::hold(&robot.forward_kinematics(&q0));
    goal.position += Vector3::new(-0.05, 0.08, 0.04);
    let posture = NullSpacePosture {
        q_rest: q0 + SVector::from([0.4, 0.0, 0.0, 0.3, -0.4, 0.5]),
        gains: PdGains::critically_damped(5.0)
            .unwrap()
            .scaled(&robot.mass_matrix(&q0).diagonal())
            .unwrap(),
    };
    let w = 8.0;
    let gains = PdGains::<3>::critically_damped(w).unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3).with_control(ControlMode::Continuous);
    let mut plain = OperationalSpaceControl::new(robot.clone(), gains);
    let a = sim
        .run(&mut plain, |_| goal, &q0, &SVector::zeros(), 3.0)
        .unwrap();
    let mut with = OperationalSpaceControl::new(robot.clone(), gains).with_posture(posture);
    let b = sim
        .run(&mut with, |_| goal, &q0, &SVector::zeros(), 3.0)
        .unwrap();
    let e0 = a.error(0).to_vec();
    for rec in [&a, &b] {
        let worst = position_deviation(rec, |i, t| cascade(e0[i], 0.0, w, w, t));
        eprintln!("operational space: position deviation {worst:e} m");
        assert!(worst < 1e-6, "{worst:e}");
    }
    let q_end = b.q.last().unwrap();
    let moved = (q_end - q0).norm();
    // The posture settles where Nᵀ K_p (q_rest − q) = 0: K_p (q_rest − q) in the range of Jᵀ,
    // the configuration nearest q_rest that the task allows.
    let j = robot.jacobian(q_end).fixed_rows::<3>(0).into_owned();
    let os = OperationalSpace::new(
        &robot.mass_matrix(q_end),
        &j,
        &DampedPseudoInverse::default(),
    )
    .unwrap();
    let residual = os.null_space_torque(&posture.gains.kp.component_mul(&(posture.q_rest - q_end)));
    eprintln!(
        "posture moved the joints by {moved:.3} rad; null-space residual {:e} N m",
        residual.norm()
    );
    // The posture's potential ½ (q − q_rest)ᵀ K_p (q − q_rest) has come down.
    let potential = |q: &SVector<f64, 6>| {
        let e = posture.q_rest - q;
        0.5 * e.dot(&posture.gains.kp.component_mul(&e))
    };
    assert!(moved > 0.1, "{moved}");
    assert!(potential(q_end) < 0.2 * potential(&q0));
    let scale = posture
        .gains
        .kp
        .component_mul(&(posture.q_rest - q0))
        .norm();
    assert!(residual.norm() < 1e-3 * scale, "{residual}");
    assert!(b.qd.last().unwrap().norm() < 1e-3);
}

/// Task backstepping (position task, one inner rate, a velocity posture): the position error
/// follows the cascade `e₀e^{−λt} + σ₀(e^{−λt} − e^{−kt})/(k − λ)` with and without the
/// posture, which moves the joints.
#[test]
fn task_backstepping_error_follows_the_cascade() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let start = robot.forward_kinematics(&q0);
    let offset = IsometryMatrix3::translation(0.03, -0.02, 0.01);
    let end = IsometryMatrix3::translation(0.05, 0.05, -0.04) * start;
    let traj = PoseTrajectory::new(&(offset * start), &end, 1.5).unwrap();
    let (l, k) = (5.0, 14.0);
    let gains = DualLoopGains::<3, 6>::uniform(l, k);
    let posture = VelocityPosture {
        q_rest: q0 + SVector::from([0.3, 0.0, 0.0, 0.3, -0.3, 0.4]),
        rate: SVector::repeat(2.0),
    };
    let sim = Simulator::new(robot.clone(), 1e-3).with_control(ControlMode::Continuous);
    let (e0, ed0) = initial_error(&robot, &traj.sample(0.0));
    let mut plain = TaskBackstepping::new(robot.clone(), gains);
    let a = sim
        .run(&mut plain, |t| traj.sample(t), &q0, &SVector::zeros(), 2.5)
        .unwrap();
    let mut with = TaskBackstepping::new(robot, gains).with_posture(posture);
    let b = sim
        .run(&mut with, |t| traj.sample(t), &q0, &SVector::zeros(), 2.5)
        .unwrap();
    for rec in [&a, &b] {
        let worst = position_deviation(rec, |i, t| cascade(e0[i], ed0[i], l, k, t));
        eprintln!("task backstepping: position deviation {worst:e} m");
        assert!(worst < 1e-6, "{worst:e}");
    }
    let moved = (0..b.len())
        .map(|s| (b.q[s] - a.q[s]).norm())
        .fold(0.0, f64::max);
    assert!(moved > 0.1, "{moved}");
}

/// Task computed torque with `J`, `J̇q̇` at the desired joint state: on the trajectory it is
/// the measured-state law (exact tracking); off it, it converges. It differs from the
/// measured-state law by terms proportional to the error times the desired speed, and only
/// to second order at a set point (halving the initial error there quarters the difference).
#[test]
fn task_computed_torque_at_the_desired_state() {
    let robot = robot_6();
    let q_a = q6_nominal();
    let joint = Polynomial::quintic(
        &JointReference::hold(q_a),
        &JointReference::hold(q_a + SVector::from([0.4, -0.3, 0.5, 0.2, -0.4, 0.6])),
        1.5,
    )
    .unwrap();
    let reference = |t: f64| TaskJointReference::from_joint(&robot, &joint.sample(t));
    // The task reference is the joint motion's tip motion: its twist is J q̇_d.
    let r = reference(0.6);
    let h = 1e-6;
    let fd = (reference(0.6 + h).task.position - reference(0.6 - h).task.position) / (2.0 * h);
    assert!((fd - r.task.linear_velocity).norm() < 1e-7);
    let fd = (reference(0.6 + h).task.linear_velocity - reference(0.6 - h).task.linear_velocity)
        / (2.0 * h);
    assert!((fd - r.task.linear_acceleration).norm() < 1e-6);

    let gains = PdGains::<6>::critically_damped(10.0).unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3).with_control(ControlMode::Continuous);
    // Both laws from `q_a + dq` along `reference` (or holding its start): the desired-state
    // run and the largest difference of their errors.
    let run_both = |dq: SVector<f64, 6>, moving: bool| {
        let r = |t: f64| reference(if moving { t } else { 0.0 });
        let mut desired = TaskComputedTorque::new(robot.clone(), gains).at_desired_state();
        let a = sim
            .run(&mut desired, r, &(q_a + dq), &SVector::zeros(), 2.0)
            .unwrap();
        let mut measured = TaskComputedTorque::new(robot.clone(), gains);
        let b = sim
            .run(
                &mut measured,
                |t| r(t).task,
                &(q_a + dq),
                &SVector::zeros(),
                2.0,
            )
            .unwrap();
        let diff = (0..a.len())
            .map(|k| {
                (0..6)
                    .map(|i| (a.error(k)[i] - b.error(k)[i]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        (a, diff)
    };
    let (on, _) = run_both(SVector::zeros(), true);
    assert!(on.max_error(0..6) < 1e-7, "{:e}", on.max_error(0..6));
    let dq = SVector::from([0.02, -0.02, 0.03, 0.0, 0.02, -0.01]);
    let (tracking, d_moving) = run_both(dq, true);
    let (_, d1) = run_both(dq, false);
    let (_, d2) = run_both(dq * 0.5, false);
    eprintln!(
        "at desired state: final {:e}; difference tracking {d_moving:e}, at a set point {d1:e}, {d2:e} (ratio {})",
        tracking.final_error(0..6),
        d1 / d2
    );
    assert!(tracking.final_error(0..6) < 1e-6 && tracking.max_error(0..3) > 0.01);
    assert!(
        d_moving > 1e-4,
        "the linearisations differ while moving: {d_moving:e}"
    );
    assert!(
        (3.5..4.5).contains(&(d1 / d2)),
        "second order at rest: ratio {}",
        d1 / d2
    );
}

/// `arm6` with every inertial parameter (masses, first moments, inertias) times `factor`.
fn arm6_scaled(factor: f64) -> GenericModel<6> {
    let mut m = control_support::arm6();
    for j in &mut m.joints {
        let p = j.inertia.to_parameters().map(|x| x * factor);
        j.inertia = dynctl_runtime::spatial::Inertia::from_parameters(&p);
    }
    GenericModel::new(m, Some("tool")).unwrap()
}

/// The damping of `Λ` is a property of the Jacobian, not of the mass unit: at regular
/// configurations `J J̄ = I` for the arm's inertias scaled from grams to tonnes (1e-3 to
/// 1e3), for the position and the full-pose task, and `Λ` scales with the mass,
/// `Λ(kM) = k Λ(M)`, everywhere — near a singularity too, where the damping engages.
#[test]
fn operational_space_damping_does_not_depend_on_the_mass_unit() {
    let dls = DampedPseudoInverse::default();
    let mut rng = Rng::new(29);
    let reference = robot_6();
    let mut configurations = vec![q6_nominal()];
    while configurations.len() < 6 {
        let q = q6_nominal() + vector::<6>(&mut rng, 0.6);
        let j = reference.jacobian(&q);
        if dls.damping(&j) == 0.0 {
            configurations.push(q); // regular for the full pose, so for the position too
        }
    }
    for factor in [1e-3, 1e-1, 1.0, 1e1, 1e3] {
        let robot = arm6_scaled(factor);
        for q in &configurations {
            let (m, j) = (robot.mass_matrix(q), robot.jacobian(q));
            let pose = OperationalSpace::<6, 6>::new(&m, &j, &dls).unwrap();
            let e = (j * pose.inverse - SMatrix::<f64, 6, 6>::identity()).norm();
            assert!(e < 1e-8, "×{factor}: ‖J J̄ − I‖ = {e:e}");
            let j3 = j.fixed_rows::<3>(0).into_owned();
            let position = OperationalSpace::<3, 6>::new(&m, &j3, &dls).unwrap();
            let e = (j3 * position.inverse - SMatrix::<f64, 3, 3>::identity()).norm();
            assert!(e < 1e-8, "×{factor}, position: ‖J J̄ − I‖ = {e:e}");
        }
    }
    // Near a singularity: the stretched arm (q = 0), where the full-pose Jacobian loses rank.
    let q_sing = SVector::<f64, 6>::zeros();
    let j = reference.jacobian(&q_sing);
    assert!(dls.damping(&j) > 0.0, "the stretched arm is singular");
    let unit = OperationalSpace::<6, 6>::new(&reference.mass_matrix(&q_sing), &j, &dls).unwrap();
    let off = (j * unit.inverse - SMatrix::<f64, 6, 6>::identity()).norm();
    assert!(off > 1e-3, "the damping engaged: ‖J J̄ − I‖ = {off:e}");
    for factor in [1e-3, 1e3] {
        let m = arm6_scaled(factor).mass_matrix(&q_sing);
        let os = OperationalSpace::<6, 6>::new(&m, &j, &dls).unwrap();
        let rel = (os.inertia - unit.inertia * factor).norm() / (unit.inertia * factor).norm();
        assert!(rel < 1e-9, "×{factor}: Λ(kM) vs kΛ(M): {rel:e}");
        let e = (j * os.inverse - SMatrix::<f64, 6, 6>::identity()).norm();
        assert!((e - off).abs() < 1e-9, "×{factor}: {e:e} vs {off:e}");
    }
}
