//! Joint-space laws in closed loop with the simulator, against their theory: computed torque's
//! exact error law, PD + g convergence and its steady error under a constant disturbance, the
//! PID integral removing it, open-loop feed-forward exact on the trajectory and unstable off
//! it as the linearisation predicts, and model mismatch (a tip payload).

use crate::control_support;

use control_support::{q6_nominal, robot_2r, robot_6, vector, Rng};
use dynctl_runtime::control::{
    Backstepping, ComputedTorque, Controller, DualLoopGains, InverseDynamicsFeedforward,
    PdFeedforward, PdGains, PdGravity, PidGains, PidGravity, Saturated,
};
use dynctl_runtime::nalgebra::{Matrix4, SMatrix, SVector, Vector2};
use dynctl_runtime::trajectory::{Polynomial, Trajectory};
use dynctl_runtime::{
    model::examples,
    sim::{ControlMode, PayloadExt, Simulator},
};
use dynctl_runtime::{GenericModel, JointReference, RobotModel};

/// `e(t) = (e₀ + (ė₀ + ωe₀)t)e^{−ωt}`, per joint.
fn critically_damped_error(e0: f64, ed0: f64, w: f64, t: f64) -> f64 {
    (e0 + (ed0 + w * e0) * t) * (-w * t).exp()
}

/// Computed torque on a perfect model, evaluated continuously: the joint errors follow the
/// critically damped law to 1e-6 (RK4, h = 1 ms) while tracking a quintic.
fn computed_torque_follows_error_law<const N: usize>(
    robot: GenericModel<N>,
    q_a: SVector<f64, N>,
    q_b: SVector<f64, N>,
    omega: SVector<f64, N>,
    rng: &mut Rng,
) -> f64 {
    let traj =
        Polynomial::quintic(&JointReference::hold(q_a), &JointReference::hold(q_b), 1.5).unwrap();
    let mut ct = ComputedTorque::new(
        robot.clone(),
        PdGains::critically_damped_per_axis(&omega).unwrap(),
    );
    let e0: SVector<f64, N> = vector(rng, 0.1);
    let ed0: SVector<f64, N> = vector(rng, 0.3);
    let r0 = traj.sample(0.0);
    let sim = Simulator::new(robot, 1e-3).with_control(ControlMode::Continuous);
    let rec = sim
        .run(
            &mut ct,
            |t| traj.sample(t),
            &(r0.pos - e0),
            &(r0.vel - ed0),
            2.5,
        )
        .unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..rec.len() {
        for i in 0..N {
            let expected = critically_damped_error(e0[i], ed0[i], omega[i], rec.t[k]);
            worst = worst.max((rec.error(k)[i] - expected).abs());
        }
    }
    eprintln!(
        "N = {N}: max |e - e_theory| = {worst:e}, max |e| = {:e}",
        rec.max_error(0..N)
    );
    // The error actually moved: the law was tested away from zero.
    assert!(rec.max_error(0..N) > 0.05);
    worst
}

#[test]
fn computed_torque_error_is_critically_damped_2r() {
    let mut rng = Rng::new(10);
    let worst = computed_torque_follows_error_law(
        robot_2r(),
        Vector2::new(-0.3, 0.4),
        Vector2::new(1.2, -0.8),
        Vector2::new(8.0, 12.0),
        &mut rng,
    );
    assert!(
        worst < 1e-6,
        "deviation from e(t) = (e0 + (ed0 + w e0) t) exp(-w t): {worst:e}"
    );
}

#[test]
fn computed_torque_error_is_critically_damped_6dof() {
    let mut rng = Rng::new(11);
    let q_a = q6_nominal();
    let q_b = q_a + SVector::from([0.5, 0.4, -0.6, 0.3, -0.5, 0.8]);
    let omega = SVector::from([6.0, 7.0, 8.0, 9.0, 10.0, 11.0]);
    let worst = computed_torque_follows_error_law(robot_6(), q_a, q_b, omega, &mut rng);
    assert!(worst < 1e-6, "deviation: {worst:e}");
}

/// Sampled at 1 kHz (zero-order hold) the same law is off by the hold's delay only: the
/// deviation is first order in the period, halving with it.
#[test]
fn zero_order_hold_deviation_is_first_order_in_the_period() {
    let robot = robot_2r();
    let traj = Polynomial::quintic(
        &JointReference::hold(Vector2::new(0.0, 0.0)),
        &JointReference::hold(Vector2::new(1.0, 0.5)),
        1.0,
    )
    .unwrap();
    let dev = |period: f64| {
        let mut ct = ComputedTorque::new(robot.clone(), PdGains::critically_damped(10.0).unwrap());
        let sim = Simulator::new(robot.clone(), 1e-4).with_control_period(period);
        let e0 = Vector2::new(0.1, -0.1);
        let rec = sim
            .run(&mut ct, |t| traj.sample(t), &(-e0), &Vector2::zeros(), 1.5)
            .unwrap();
        (0..rec.len())
            .map(|k| {
                let t = rec.t[k];
                (0..2)
                    .map(|i| (rec.error(k)[i] - critically_damped_error(e0[i], 0.0, 10.0, t)).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (dev(2e-3), dev(1e-3));
    eprintln!("zero-order hold: deviation {d1:e} at 2 ms, {d2:e} at 1 ms");
    assert!(d1 < 1e-2 && d2 < 5e-3, "{d1:e} {d2:e}");
    let ratio = d1 / d2;
    assert!((1.7..2.3).contains(&ratio), "ratio {ratio}");
}

fn mass_diagonal<const N: usize, R: RobotModel<N>>(r: &R, q: &SVector<f64, N>) -> SVector<f64, N> {
    r.mass_matrix(q).diagonal()
}

#[test]
fn pd_gravity_converges_to_a_set_point() {
    let robot = robot_2r();
    let qd = Vector2::new(0.8, -0.5);
    let gains = PdGains::critically_damped(6.0)
        .unwrap()
        .scaled(&mass_diagonal(&robot, &qd))
        .unwrap();
    let mut pd = PdGravity::new(robot.clone(), gains);
    let rec = Simulator::new(robot, 1e-3)
        .run(
            &mut pd,
            |_| JointReference::hold(qd),
            &Vector2::zeros(),
            &Vector2::zeros(),
            6.0,
        )
        .unwrap();
    assert!(rec.final_error(0..2) < 1e-5, "{}", rec.final_error(0..2));
    assert!(rec.qd.last().unwrap().norm() < 1e-4);
    assert!(rec.max_error(0..2) > 0.9); // it started far away
}

/// Under a constant disturbance `d`, PD + g settles at `q − q_d = K_p⁻¹ d`; PID's integral
/// removes that error.
#[test]
fn pid_removes_the_steady_error_pd_leaves_under_a_constant_disturbance() {
    let robot = robot_2r();
    let q_set = Vector2::new(0.6, 0.4);
    let m = mass_diagonal(&robot, &q_set);
    let d = Vector2::new(3.0, -1.5);
    let sim = Simulator::new(robot.clone(), 1e-3).with_control_period(2e-3);
    let reference = |_| JointReference::hold(q_set);

    let pd_gains = PdGains::critically_damped(6.0).unwrap().scaled(&m).unwrap();
    let mut pd = PdGravity::new(robot.clone(), pd_gains);
    let rec = sim
        .run_with_disturbance(
            &mut pd,
            reference,
            |_, _, _| d,
            &q_set,
            &Vector2::zeros(),
            8.0,
        )
        .unwrap();
    let offset = rec.q.last().unwrap() - q_set;
    let predicted = d.component_div(&pd_gains.kp);
    assert!(
        (offset - predicted).norm() < 1e-3 * predicted.norm(),
        "{offset} vs {predicted}"
    );
    assert!(predicted.norm() > 0.02);

    let pid_gains = PidGains::critically_damped(4.0)
        .unwrap()
        .scaled(&m)
        .unwrap();
    let mut pid = PidGravity::new(robot.clone(), pid_gains);
    let rec = sim
        .run_with_disturbance(
            &mut pid,
            reference,
            |_, _, _| d,
            &q_set,
            &Vector2::zeros(),
            8.0,
        )
        .unwrap();
    assert!(
        rec.final_error(0..2) < 1e-5,
        "PID steady error {}",
        rec.final_error(0..2)
    );
    // The integral term has taken over the disturbance: K_i z = −d.
    let ki_z = pid_gains.ki.component_mul(pid.integral());
    assert!((ki_z + d).norm() < 1e-3, "{ki_z}");
}

#[test]
fn pid_integral_is_clamped_and_reset() {
    let robot = robot_2r();
    let limit = Vector2::new(0.5, 2.0);
    let gains = PidGains::from_pd(
        &PdGains::critically_damped(1.0).unwrap(),
        &Vector2::new(2.0, 0.0),
    )
    .unwrap()
    .with_integral_limit(&limit)
    .unwrap();
    let mut pid = PidGravity::new(robot, gains);
    let r = JointReference::hold(Vector2::new(1.0, 1.0));
    let q = Vector2::zeros();
    for k in 0..1000 {
        pid.torque(k as f64 * 0.01, &q, &q, &r);
    }
    // Joint 0: |K_i z| clamped at 0.5 (z = 0.25, not the 10 accumulated); joint 1 has K_i = 0
    // and so no bound.
    assert!((pid.integral()[0] - 0.25).abs() < 1e-12);
    assert!((pid.integral()[1] - 9.99).abs() < 1e-9);
    pid.reset();
    assert_eq!(*pid.integral(), Vector2::zeros());
    pid.torque(5.0, &q, &q, &r);
    assert_eq!(*pid.integral(), Vector2::zeros()); // first call after reset: dt = 0
}

/// Feed-forward on a perfect model, started on the trajectory, reproduces it (continuous
/// evaluation, RK4, h = 0.5 ms): the error stays below 1e-7.
#[test]
fn feedforward_is_exact_on_the_trajectory() {
    let robot = robot_6();
    let q_a = q6_nominal();
    let traj = Polynomial::quintic(
        &JointReference::hold(q_a),
        &JointReference::hold(q_a + SVector::from([0.4, -0.3, 0.5, 0.2, -0.4, 0.6])),
        1.5,
    )
    .unwrap();
    let mut ff = InverseDynamicsFeedforward::new(robot.clone());
    let sim = Simulator::new(robot, 5e-4).with_control(ControlMode::Continuous);
    let rec = sim
        .run(&mut ff, |t| traj.sample(t), &q_a, &SVector::zeros(), 2.0)
        .unwrap();
    assert!(rec.max_error(0..6) < 1e-7, "{:e}", rec.max_error(0..6));
}

/// Started 1e-5 rad off an upright set point, open-loop feed-forward (which here applies
/// `g(q_d) = 0`) lets the arm fall: `x = q − q_d` follows the linearisation
/// `M ẍ = −G x`, `G = ∂g/∂q`, i.e. `[x; ẋ](t) = exp(A t)[x₀; 0]`, growing ~e^{λt}.
#[test]
fn feedforward_drifts_off_an_upright_set_point_as_linearisation_predicts() {
    let robot = robot_2r();
    let q_up = Vector2::new(std::f64::consts::FRAC_PI_2, 0.0);
    assert!(robot.gravity(&q_up).norm() < 1e-12);
    let h = 1e-6;
    let g_jac = SMatrix::<f64, 2, 2>::from_fn(|i, j| {
        let mut dq = Vector2::zeros();
        dq[j] = h;
        (robot.gravity(&(q_up + dq))[i] - robot.gravity(&(q_up - dq))[i]) / (2.0 * h)
    });
    let minv_g = robot.mass_matrix(&q_up).try_inverse().unwrap() * g_jac;
    let mut a = Matrix4::zeros();
    a.fixed_view_mut::<2, 2>(0, 2)
        .copy_from(&SMatrix::<f64, 2, 2>::identity());
    a.fixed_view_mut::<2, 2>(2, 0).copy_from(&(-minv_g));
    let x0 = Vector2::new(1e-5, -0.5e-5);

    let mut ff = InverseDynamicsFeedforward::new(robot.clone());
    let sim = Simulator::new(robot, 1e-3);
    let rec = sim
        .run(
            &mut ff,
            |_| JointReference::hold(q_up),
            &(q_up + x0),
            &Vector2::zeros(),
            1.2,
        )
        .unwrap();
    for t_check in [0.4, 0.8, 1.2] {
        let k = rec
            .t
            .iter()
            .position(|&t| (t - t_check).abs() < 1e-9)
            .unwrap();
        let predicted =
            (a * t_check).exp() * dynctl_runtime::nalgebra::Vector4::new(x0[0], x0[1], 0.0, 0.0);
        let x = rec.q[k] - q_up;
        let px = Vector2::new(predicted[0], predicted[1]);
        assert!(
            (x - px).norm() < 0.01 * px.norm(),
            "t = {t_check}: {x} vs {px}"
        );
    }
    let growth = (rec.q.last().unwrap() - q_up).norm() / x0.norm();
    assert!(growth > 20.0, "growth {growth}");
}

/// A 0.2 kg payload the controller does not know: computed torque keeps the error bounded while
/// tracking and settles at the error the mismatch predicts,
/// `K_p e = M̂⁻¹(g − ĝ)`; PD + g settles at `K_p e = g − ĝ`; PID's integral removes it.
#[test]
fn payload_mismatch_bounded_for_computed_torque_and_removed_by_pid() {
    let nominal = examples::planar_2r();
    let plant = GenericModel::<2>::new(nominal.with_tip_payload(0.2).unwrap(), None).unwrap();
    let model = GenericModel::<2>::new(nominal, None).unwrap();
    let (q_a, q_b) = (Vector2::new(-0.2, 0.3), Vector2::new(0.9, -0.6));
    let traj =
        Polynomial::quintic(&JointReference::hold(q_a), &JointReference::hold(q_b), 1.5).unwrap();
    let sim = Simulator::new(plant.clone(), 1e-3);

    let gains = PdGains::critically_damped(15.0).unwrap();
    let mut ct = ComputedTorque::new(model.clone(), gains);
    let rec = sim
        .run(&mut ct, |t| traj.sample(t), &q_a, &Vector2::zeros(), 5.0)
        .unwrap();
    assert!(
        rec.max_error(0..2) < 0.1,
        "CT max error {}",
        rec.max_error(0..2)
    );
    let e_end = Vector2::from_column_slice(rec.error(rec.len() - 1));
    let q_end = rec.q.last().unwrap();
    let dg = plant.gravity(q_end) - model.gravity(q_end);
    let predicted = (model.mass_matrix(q_end).try_inverse().unwrap() * dg).component_div(&gains.kp);
    assert!(
        (e_end - predicted).norm() < 0.01 * predicted.norm(),
        "{e_end} vs {predicted}"
    );
    assert!(predicted.norm() > 1e-2); // the mismatch is not negligible

    let m = mass_diagonal(&model, &q_b);
    let hold = |_| JointReference::hold(q_b);
    let pd_gains = PdGains::critically_damped(6.0).unwrap().scaled(&m).unwrap();
    let mut pd = PdGravity::new(model.clone(), pd_gains);
    let rec = sim
        .run(&mut pd, hold, &q_b, &Vector2::zeros(), 8.0)
        .unwrap();
    let e_pd = Vector2::from_column_slice(rec.error(rec.len() - 1));
    let q_end = rec.q.last().unwrap();
    let predicted = (plant.gravity(q_end) - model.gravity(q_end)).component_div(&pd_gains.kp);
    assert!(
        (e_pd - predicted).norm() < 0.01 * predicted.norm(),
        "{e_pd} vs {predicted}"
    );

    let mut pid = PidGravity::new(
        model,
        PidGains::critically_damped(4.0)
            .unwrap()
            .scaled(&m)
            .unwrap(),
    );
    let rec = sim
        .run(&mut pid, hold, &q_b, &Vector2::zeros(), 12.0)
        .unwrap();
    assert!(
        rec.final_error(0..2) < 1e-5,
        "PID final error {}",
        rec.final_error(0..2)
    );
    assert!(rec.max_error(0..2) > 1e-2); // the payload did pull the arm away first
}

/// Critically damped gains from a rise time: a computed-torque step response rises from 10 %
/// to 90 % in that time.
#[test]
fn rise_time_gains_give_that_rise_time() {
    let robot = robot_2r();
    let tr = 0.25;
    let mut ct = ComputedTorque::new(robot.clone(), PdGains::from_rise_time(tr).unwrap());
    let step = Vector2::new(0.2, -0.1);
    let sim = Simulator::new(robot, 1e-4).with_control(ControlMode::Continuous);
    let rec = sim
        .run(
            &mut ct,
            |_| JointReference::hold(step),
            &Vector2::zeros(),
            &Vector2::zeros(),
            1.5,
        )
        .unwrap();
    let crossing = |level: f64| {
        let k = (0..rec.len())
            .position(|k| rec.q[k][0] / step[0] >= level)
            .unwrap();
        let (y0, y1) = (rec.q[k - 1][0] / step[0], rec.q[k][0] / step[0]);
        rec.t[k - 1] + (rec.t[k] - rec.t[k - 1]) * (level - y0) / (y1 - y0)
    };
    let measured = crossing(0.9) - crossing(0.1);
    assert!((measured - tr).abs() < 1e-4, "rise time {measured}");
}

#[test]
fn saturation_limits_the_recorded_efforts() {
    let robot = robot_2r();
    let limit = Vector2::new(15.0, 4.0);
    let mut ct = Saturated::new(
        ComputedTorque::new(robot.clone(), PdGains::critically_damped(10.0).unwrap()),
        limit,
    )
    .unwrap();
    let rec = Simulator::new(robot, 1e-3)
        .run(
            &mut ct,
            |_| JointReference::hold(Vector2::new(1.0, 1.0)),
            &Vector2::zeros(),
            &Vector2::zeros(),
            6.0,
        )
        .unwrap();
    let max = rec.max_torque();
    assert!(max[0] <= 15.0 && max[1] <= 4.0);
    assert!(max[0] == 15.0, "the limit was reached: {max}");
    // Gravity needs far less than the limits at the goal, so it still gets there.
    assert!(rec.final_error(0..2) < 1e-3, "{}", rec.final_error(0..2));
    let _ = examples::pendulum();
}

/// A limiter that clamps without telling the law (no anti-windup), for comparison.
struct ClampOnly<C>(C, Vector2<f64>);
impl<C: Controller<2>> Controller<2> for ClampOnly<C> {
    type Reference = C::Reference;
    fn torque(
        &mut self,
        t: f64,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        r: &C::Reference,
    ) -> Vector2<f64> {
        self.0
            .torque(t, q, qd, r)
            .zip_map(&self.1, |x, l| x.clamp(-l, l))
    }
}

/// Limits that reach the law (`Saturated::new`) are validated: negative or NaN is an error,
/// infinite is none; the description's limits are matched by joint name.
#[test]
fn saturation_limits_are_validated_and_matched_by_name() {
    let robot = robot_2r();
    let law = || PdGravity::new(robot.clone(), PdGains::<2>::critically_damped(1.0).unwrap());
    for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
        let e = Saturated::new(law(), Vector2::new(1.0, bad)).unwrap_err();
        assert_eq!(e.kind(), dynctl_runtime::ErrorKind::Control);
        assert!(e.to_string().contains("axis 1"), "{e}");
    }
    assert!(Saturated::new(law(), Vector2::new(0.0, f64::INFINITY)).is_ok());
    // A description listing the joints in another order, with different limits.
    let mut description = examples::planar_2r();
    description.joints.reverse();
    let limit = |effort| {
        Some(dynctl_runtime::JointLimits {
            lower: -3.0,
            upper: 3.0,
            velocity: 2.0,
            effort,
        })
    };
    description.joints[0].limits = limit(7.0); // j2
    description.joints[1].limits = limit(5.0); // j1
    let sat = Saturated::from_effort_limits(law(), &robot, &description).unwrap();
    assert_eq!(*sat.limit(), Vector2::new(5.0, 7.0));
    description.joints[1].limits = None;
    let sat = Saturated::from_effort_limits(law(), &robot, &description).unwrap();
    assert_eq!(*sat.limit(), Vector2::new(f64::INFINITY, 7.0));
    description.joints[0].limits = limit(f64::NAN);
    let e = Saturated::from_effort_limits(law(), &robot, &description).unwrap_err();
    assert!(e.to_string().contains("`j2`"), "{e}");
    description.joints.remove(0);
    let e = Saturated::from_effort_limits(law(), &robot, &description).unwrap_err();
    assert!(e.to_string().contains("no joint `j2`"), "{e}");
    let e = PidGains::<2>::critically_damped(1.0)
        .unwrap()
        .with_integral_limit(&Vector2::new(f64::NAN, 1.0))
        .unwrap_err();
    assert!(e.to_string().contains("integral limit of axis 0"), "{e}");
}

/// A large step under tight effort limits: the error lasts while the output saturates, and
/// an integral that is not told winds up and overshoots far; with `Saturated`'s report
/// (back-calculation, and the integral clamped to the effort limit) the overshoot stays
/// small and the integral's effort never exceeds the limit.
#[test]
fn saturated_pid_does_not_wind_up() {
    let robot = robot_2r();
    let (q0, q_set) = (Vector2::new(-0.6, 0.0), Vector2::new(0.6, 0.3));
    let m = mass_diagonal(&robot, &q_set);
    let gains = PidGains::critically_damped(6.0)
        .unwrap()
        .scaled(&m)
        .unwrap();
    // 1.5× the holding effort: the motion saturates, the goal is reachable.
    let limit = robot.gravity(&q_set).abs() * 1.5 + Vector2::repeat(0.5);
    let sim = Simulator::new(robot.clone(), 1e-3);
    let hold = |_| JointReference::hold(q_set);
    let overshoot = |rec: &dynctl_runtime::Record<2>| {
        // Past the goal along joint 0's direction of travel.
        (0..rec.len())
            .map(|k| rec.q[k][0] - q_set[0])
            .fold(0.0, f64::max)
    };
    let mut plain = ClampOnly(PidGravity::new(robot.clone(), gains), limit);
    let a = sim
        .run(&mut plain, hold, &q0, &Vector2::zeros(), 6.0)
        .unwrap();
    let mut aw = Saturated::new(PidGravity::new(robot.clone(), gains), limit).unwrap();
    let b = sim.run(&mut aw, hold, &q0, &Vector2::zeros(), 6.0).unwrap();
    let (oa, ob) = (overshoot(&a), overshoot(&b));
    eprintln!("step under saturation: overshoot {oa:.3} rad without, {ob:.3} rad with anti-windup");
    assert!(
        a.max_torque()[0] >= limit[0] - 1e-12,
        "the limit was reached"
    );
    assert!(oa > 0.2, "the plain integral winds up: overshoot {oa}");
    assert!(ob < 0.25 * oa, "anti-windup overshoot {ob} vs {oa}");
    assert!(b.final_error(0..2) < 1e-4, "{}", b.final_error(0..2));
    // Unreachable: hold against a disturbance larger than the limit allows. The integral's
    // effort is clamped at the limit (the plain one grows without bound).
    let d = Vector2::new(-2.0 * limit[0], 0.0);
    let mut aw = Saturated::new(PidGravity::new(robot.clone(), gains), limit).unwrap();
    sim.run_with_disturbance(&mut aw, hold, |_, _, _| d, &q_set, &Vector2::zeros(), 3.0)
        .unwrap();
    let ki_z = gains.ki.component_mul(aw.inner.integral());
    assert!(
        ki_z[0].abs() <= limit[0] * (1.0 + 1e-12),
        "{ki_z} vs {limit}"
    );
    let mut plain = ClampOnly(PidGravity::new(robot, gains), limit);
    sim.run_with_disturbance(
        &mut plain,
        hold,
        |_, _, _| d,
        &q_set,
        &Vector2::zeros(),
        3.0,
    )
    .unwrap();
    let ki_z = gains.ki.component_mul(plain.0.integral());
    assert!(ki_z[0].abs() > 3.0 * limit[0], "{ki_z}");
}

/// PD + feed-forward at a set point: near it the error follows the linearisation
/// `M(q_d) ë + K_d ė + (K_p + G) e = 0`, `G = ∂g/∂q (q_d)` (so the law compensates gravity
/// at `q_d`, not at `q`, unlike PD + g), i.e. `[e; ė](t) = exp(A t)[e₀; 0]`.
#[test]
fn pd_feedforward_follows_its_linearisation() {
    let robot = robot_2r();
    let q_d = Vector2::new(0.4, -0.7);
    let h = 1e-6;
    let g_jac = SMatrix::<f64, 2, 2>::from_fn(|i, j| {
        let mut dq = Vector2::zeros();
        dq[j] = h;
        (robot.gravity(&(q_d + dq))[i] - robot.gravity(&(q_d - dq))[i]) / (2.0 * h)
    });
    // Soft gains, so that G matters: K_p + G has eigenvalues well apart from K_p's.
    let gains = PdGains {
        kp: Vector2::new(30.0, 8.0),
        kd: Vector2::new(6.0, 2.0),
    };
    let m_inv = robot.mass_matrix(&q_d).try_inverse().unwrap();
    let mut a = Matrix4::zeros();
    a.fixed_view_mut::<2, 2>(0, 2)
        .copy_from(&SMatrix::<f64, 2, 2>::identity());
    a.fixed_view_mut::<2, 2>(2, 0)
        .copy_from(&(-m_inv * (SMatrix::from_diagonal(&gains.kp) + g_jac)));
    a.fixed_view_mut::<2, 2>(2, 2)
        .copy_from(&(-m_inv * SMatrix::from_diagonal(&gains.kd)));
    let e0 = Vector2::new(2e-5, -1e-5);
    let mut law = PdFeedforward::new(robot.clone(), gains);
    let rec = Simulator::new(robot, 1e-3)
        .with_control(ControlMode::Continuous)
        .run(
            &mut law,
            |_| JointReference::hold(q_d),
            &(q_d - e0),
            &Vector2::zeros(),
            1.5,
        )
        .unwrap();
    let mut worst: f64 = 0.0;
    for k in (0..rec.len()).step_by(50) {
        let x =
            (a * rec.t[k]).exp() * dynctl_runtime::nalgebra::Vector4::new(e0[0], e0[1], 0.0, 0.0);
        let e = Vector2::from_column_slice(rec.error(k));
        worst = worst.max((e - Vector2::new(x[0], x[1])).norm() / e0.norm());
    }
    eprintln!("PD + feed-forward vs linearisation: max relative deviation {worst:e}");
    assert!(worst < 1e-3, "{worst:e}");
    // Without G the prediction is visibly off: the test sees the gravity term.
    let mut a_no_g = a;
    a_no_g
        .fixed_view_mut::<2, 2>(2, 0)
        .copy_from(&(-m_inv * SMatrix::from_diagonal(&gains.kp)));
    let k = rec.t.iter().position(|&t| (t - 0.5).abs() < 1e-9).unwrap();
    let x = (a_no_g * 0.5).exp() * dynctl_runtime::nalgebra::Vector4::new(e0[0], e0[1], 0.0, 0.0);
    let e = Vector2::from_column_slice(rec.error(k));
    assert!((e - Vector2::new(x[0], x[1])).norm() > 0.05 * e0.norm());
}

/// PD + feed-forward while tracking, from an offset: the PD part removes the initial error
/// that open-loop feed-forward keeps (and lets grow).
#[test]
fn pd_feedforward_removes_the_initial_error_feedforward_keeps() {
    let robot = robot_6();
    let q_a = q6_nominal();
    let traj = Polynomial::quintic(
        &JointReference::hold(q_a),
        &JointReference::hold(q_a + SVector::from([0.4, -0.3, 0.5, 0.2, -0.4, 0.6])),
        1.5,
    )
    .unwrap();
    let m = mass_diagonal(&robot, &q_a);
    let sim = Simulator::new(robot.clone(), 1e-3);
    let e0 = SVector::from([0.02, -0.02, 0.02, 0.0, 0.01, 0.0]);
    let mut pdff = PdFeedforward::new(
        robot.clone(),
        PdGains::critically_damped(15.0)
            .unwrap()
            .scaled(&m)
            .unwrap(),
    );
    let a = sim
        .run(
            &mut pdff,
            |t| traj.sample(t),
            &(q_a - e0),
            &SVector::zeros(),
            2.5,
        )
        .unwrap();
    let mut ff = InverseDynamicsFeedforward::new(robot);
    let b = sim
        .run(
            &mut ff,
            |t| traj.sample(t),
            &(q_a - e0),
            &SVector::zeros(),
            2.5,
        )
        .unwrap();
    eprintln!(
        "from {:.3} rad: PD + ff final {:e}, feed-forward final {:e}",
        e0.norm(),
        a.final_error(0..6),
        b.final_error(0..6)
    );
    assert!(a.final_error(0..6) < 1e-5, "{:e}", a.final_error(0..6));
    assert!(b.final_error(0..6) > e0.norm());
}

/// Joint backstepping on a perfect model (continuous evaluation): per joint the error follows
/// the cascade `ṡ = −k s`, `ė = −λ e + s`:
/// `e(t) = e₀ e^{−λt} + s₀ (e^{−λt} − e^{−kt}) / (k − λ)`, `s₀ = ė₀ + λ e₀`.
#[test]
fn backstepping_error_follows_the_cascade() {
    let mut rng = Rng::new(12);
    let robot = robot_6();
    let q_a = q6_nominal();
    let traj = Polynomial::quintic(
        &JointReference::hold(q_a),
        &JointReference::hold(q_a + SVector::from([0.5, 0.4, -0.6, 0.3, -0.5, 0.8])),
        1.5,
    )
    .unwrap();
    let lambda = SVector::from([4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    let k = SVector::from([12.0, 10.0, 15.0, 9.0, 20.0, 9.0]); // k = λ on the last joint
    let mut law = Backstepping::new(
        robot.clone(),
        DualLoopGains {
            outer: lambda,
            inner: k,
        },
    );
    let e0: SVector<f64, 6> = vector(&mut rng, 0.1);
    let ed0: SVector<f64, 6> = vector(&mut rng, 0.3);
    let r0 = traj.sample(0.0);
    let rec = Simulator::new(robot, 1e-3)
        .with_control(ControlMode::Continuous)
        .run(
            &mut law,
            |t| traj.sample(t),
            &(r0.pos - e0),
            &(r0.vel - ed0),
            2.5,
        )
        .unwrap();
    let theory = |i: usize, t: f64| {
        let (l, k) = (lambda[i], k[i]);
        let s0 = ed0[i] + l * e0[i];
        if (k - l).abs() < 1e-12 {
            (e0[i] + s0 * t) * (-l * t).exp()
        } else {
            e0[i] * (-l * t).exp() + s0 * ((-l * t).exp() - (-k * t).exp()) / (k - l)
        }
    };
    let mut worst: f64 = 0.0;
    for s in 0..rec.len() {
        for i in 0..6 {
            worst = worst.max((rec.error(s)[i] - theory(i, rec.t[s])).abs());
        }
    }
    eprintln!("backstepping: max |e - e_theory| = {worst:e}");
    assert!(rec.max_error(0..6) > 0.05);
    assert!(worst < 1e-6, "{worst:e}");
}

/// A NaN measurement makes `PdGravity` return NaN (`g(NaN)`); `Saturated` must not forward
/// it: zero effort on every joint, the call recorded, and the next finite call clamped as
/// usual with the flag cleared.
#[test]
fn saturated_replaces_a_non_finite_command_by_zero_and_reports_it() {
    let robot = robot_2r();
    let law = PdGravity::new(robot.clone(), PdGains::critically_damped(5.0).unwrap());
    let mut sat = Saturated::new(law, Vector2::new(3.0, 3.0)).unwrap();
    let hold = JointReference::hold(Vector2::new(0.3, -0.2));
    let nan = Vector2::new(f64::NAN, 0.0);
    let raw = sat.inner.torque(0.0, &nan, &Vector2::zeros(), &hold);
    assert!(raw.iter().any(|x| x.is_nan()), "the inner law fails: {raw}");
    let tau = sat.torque(0.0, &nan, &Vector2::zeros(), &hold);
    assert_eq!(tau, Vector2::zeros());
    assert!(sat.output_substituted());
    assert_eq!(sat.substitutions(), 1);
    // An infinite velocity too.
    let inf = Vector2::new(0.0, f64::INFINITY);
    assert_eq!(
        sat.torque(0.001, &Vector2::zeros(), &inf, &hold),
        Vector2::zeros()
    );
    assert_eq!(sat.substitutions(), 2);
    let q = Vector2::new(0.1, 0.0);
    let tau = sat.torque(0.002, &q, &Vector2::zeros(), &hold);
    let expected = sat
        .inner
        .torque(0.002, &q, &Vector2::zeros(), &hold)
        .map(|x| x.clamp(-3.0, 3.0));
    assert_eq!(tau, expected);
    assert!(!sat.output_substituted() && sat.substitutions() == 2);
    // Nested limiters: the inner one's zero is finite, the outer passes it on.
    let mut outer = Saturated::new(sat, Vector2::new(1.0, 1.0)).unwrap();
    assert_eq!(
        outer.torque(0.003, &nan, &Vector2::zeros(), &hold),
        Vector2::zeros()
    );
    assert!(outer.inner.output_substituted() && !outer.output_substituted());
}

/// The gain constructors reject what the theory forbids, naming the gain and the value:
/// a negative or zero natural frequency (negative damping), a zero rise time (infinite
/// stiffness), a non-positive inertia, PID without damping.
#[test]
fn gain_constructors_reject_non_positive_or_non_finite_values() {
    let message = |r: Result<PdGains<2>, dynctl_runtime::Error>| {
        let e = r.unwrap_err();
        assert_eq!(e.kind(), dynctl_runtime::ErrorKind::Control);
        e.to_string()
    };
    assert!(message(PdGains::critically_damped(-5.0)).contains("-5"));
    for bad in [0.0, f64::NAN, f64::INFINITY] {
        assert!(PdGains::<2>::critically_damped(bad).is_err(), "{bad}");
        assert!(PidGains::<2>::critically_damped(bad).is_err(), "{bad}");
    }
    assert!(message(PdGains::from_rise_time(0.0)).contains("rise time"));
    assert!(PdGains::<2>::from_rise_time(-0.1).is_err());
    // ω = 3.36/1e-300 overflows ω²: an error, not an infinite stiffness.
    assert!(message(PdGains::from_rise_time(1e-300)).contains("K_p"));
    let per_axis = PdGains::critically_damped_per_axis(&Vector2::new(2.0, -1.0));
    assert!(message(per_axis).contains("axis 1"));
    let g = PdGains::<2>::critically_damped(2.0).unwrap();
    assert!(message(g.scaled(&Vector2::new(1.0, 0.0))).contains("inertia of axis 1"));
    assert!(g.scaled(&Vector2::new(f64::NAN, 1.0)).is_err());
    let e = PidGains::new(Vector2::repeat(1.0), Vector2::repeat(1.0), Vector2::zeros());
    assert!(e.unwrap_err().to_string().contains("K_d of axis 0"));
    let e = PidGains::from_pd(&g, &Vector2::new(1.0, -1.0)).unwrap_err();
    assert!(e.to_string().contains("K_i of axis 1"), "{e}");
    assert!(PidGains::from_pd(&g, &Vector2::zeros()).is_ok()); // K_i = 0: no integral action
}
