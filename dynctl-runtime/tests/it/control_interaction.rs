//! Interaction laws against their theory on the 6-DoF arm: the stiffness measured from a
//! simulated push equals the commanded one (joint and task impedance, with and without a
//! sensor, anisotropic); the sensed task impedance follows the desired mass–spring–damper in
//! time; admittance control's tip follows its mass–spring–damper; hybrid force/motion
//! control brings the contact force on a compliant wall to the commanded one while the
//! tangential motion tracks; the passivity-based laws' storage functions never increase
//! (and a law with the Coriolis term dropped breaks that); at seeded random states each
//! law's closed loop is exactly the stated one; gains are validated.

use crate::control_support;

use control_support::{add_frame, arm6, pose, q6_nominal, robot_6, vector, Rng};
use dynctl_runtime::control::{
    Admittance, Controller, ForceFeedback, HybridForceMotion, HybridGains, HybridReference,
    ImpedanceGains, JointImpedance, NullSpacePosture, OperationalSpaceControl, PadenPanja,
    PassivityBased, PassivityGains, PdGains, TaskImpedance,
};
use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_runtime::sim::{AtFrame, CompliantWall, ControlMode, Environment, Push, Simulator};
use dynctl_runtime::{
    FrameId, FramesModel, GenericModel, JointReference, Record, RobotModel, TaskReference,
};

/// Relative tolerance of a steady-state displacement against `K⁻¹ f`: the push is held for
/// 3 s, 15+ time constants of the slowest axis, so the transient is below 1e-6 of it.
const STATIC_TOLERANCE: f64 = 1e-3;

/// The diagonal of `M(q)` at the nominal configuration: the wrist's inertias are ~1e-3
/// kg·m², so joint gains are scaled by it (else RK4 at 1 ms meets a stiff loop).
fn inertia_diagonal() -> SVector<f64, 6> {
    robot_6().mass_matrix(&q6_nominal()).diagonal()
}

/// Critically damped joint gains at `omega` (rad/s) on every joint's own inertia.
fn joint_gains(omega: f64) -> ImpedanceGains<6> {
    let m = inertia_diagonal();
    ImpedanceGains::damping_ratio(m * (omega * omega), &m, 1.0).unwrap()
}

fn posture() -> NullSpacePosture<6> {
    NullSpacePosture {
        q_rest: q6_nominal(),
        gains: PdGains::critically_damped(6.0)
            .and_then(|g| g.scaled(&inertia_diagonal()))
            .unwrap(),
    }
}

/// Anisotropic task gains: K = (300, 600, 1200) N/m, critically damped for 2 kg.
fn task_gains() -> ImpedanceGains<3> {
    ImpedanceGains::damping_ratio(
        Vector3::new(300.0, 600.0, 1200.0),
        &Vector3::repeat(2.0),
        1.0,
    )
    .unwrap()
}

/// A push of `force` from 0.2 s, ramped over 0.2 s, held to the end.
fn push(force: Vector3<f64>) -> Push {
    Push::new(force, 0.2, 1e9, 0.2).unwrap()
}

fn tip(robot: &GenericModel<6>, q: &SVector<f64, 6>) -> Vector3<f64> {
    robot.forward_kinematics(q).translation.vector
}

/// The tip's steady displacement under `force` against `K⁻¹ f`, axis by axis (relative to
/// the largest).
fn stiffness_error(
    rec: &Record<6>,
    robot: &GenericModel<6>,
    p0: &Vector3<f64>,
    expected: &Vector3<f64>,
) -> f64 {
    let d = tip(robot, rec.q.last().unwrap()) - p0;
    (d - expected).amax() / expected.amax()
}

#[test]
fn task_impedance_stiffness_from_a_push_is_the_commanded_one() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let p0 = tip(&robot, &q0);
    let hold = TaskReference::hold(&robot.forward_kinematics(&q0));
    let sim = Simulator::new(robot.clone(), 1e-3);
    let mut rng = Rng::new(29);
    let g = task_gains();
    for _ in 0..2 {
        let f = vector::<3>(&mut rng, 6.0);
        let expected = f.component_div(&g.stiffness);
        let mut kept = TaskImpedance::<_, 6, 3>::new(robot.clone(), g).with_posture(posture());
        let rec = sim
            .run_with_environment(&mut kept, |_| hold, &push(f), &q0, &SVector::zeros(), 3.0)
            .unwrap();
        let err = stiffness_error(&rec, &robot, &p0, &expected);
        assert!(
            err < STATIC_TOLERANCE,
            "inertia kept: {err:.2e} of K⁻¹f = {expected:?}"
        );
        // The record holds the push it applied.
        assert!((rec.wrench.last().unwrap().fixed_rows::<3>(0) - f).norm() < 1e-12);
        let mut shaped =
            TaskImpedance::<_, 6, 3>::with_inertia(robot.clone(), g, Vector3::repeat(2.0))
                .unwrap()
                .with_posture(posture());
        let rec = sim
            .run_with_sensor(&mut shaped, |_| hold, &push(f), &q0, &SVector::zeros(), 3.0)
            .unwrap();
        let err = stiffness_error(&rec, &robot, &p0, &expected);
        assert!(
            err < STATIC_TOLERANCE,
            "inertia shaped: {err:.2e} of K⁻¹f = {expected:?}"
        );
    }
}

/// `M_d ë + D ė + K e = −f(t)` per axis (`e = p_d − p`, so the displacement `x = −e` obeys
/// `M_d ẍ + D ẋ + K x = f`), RK4 at `dt`, sampled every step.
fn mass_spring_damper(
    m: &Vector3<f64>,
    g: &ImpedanceGains<3>,
    f: impl Fn(f64) -> Vector3<f64>,
    dt: f64,
    steps: usize,
) -> Vec<Vector3<f64>> {
    let acc = |t: f64, x: &Vector3<f64>, v: &Vector3<f64>| {
        (f(t) - g.damping.component_mul(v) - g.stiffness.component_mul(x)).component_div(m)
    };
    let (mut x, mut v) = (Vector3::zeros(), Vector3::zeros());
    let mut out = vec![x];
    for k in 0..steps {
        let t = k as f64 * dt;
        let (k1x, k1v) = (v, acc(t, &x, &v));
        let (k2x, k2v) = (
            v + k1v * (dt / 2.0),
            acc(
                t + dt / 2.0,
                &(x + k1x * (dt / 2.0)),
                &(v + k1v * (dt / 2.0)),
            ),
        );
        let (k3x, k3v) = (
            v + k2v * (dt / 2.0),
            acc(
                t + dt / 2.0,
                &(x + k2x * (dt / 2.0)),
                &(v + k2v * (dt / 2.0)),
            ),
        );
        let (k4x, k4v) = (v + k3v * dt, acc(t + dt, &(x + k3x * dt), &(v + k3v * dt)));
        x += (k1x + (k2x + k3x) * 2.0 + k4x) * (dt / 6.0);
        v += (k1v + (k2v + k3v) * 2.0 + k4v) * (dt / 6.0);
        out.push(x);
    }
    out
}

/// The largest deviation of the tip displacement from `theory` over the record, relative
/// to the largest theoretical displacement.
fn response_deviation(
    rec: &Record<6>,
    robot: &GenericModel<6>,
    p0: &Vector3<f64>,
    theory: &[Vector3<f64>],
) -> f64 {
    let scale = theory.iter().map(|x| x.amax()).fold(0.0, f64::max);
    (0..rec.len())
        .map(|k| ((tip(robot, &rec.q[k]) - p0) - theory[k]).amax())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn sensed_task_impedance_follows_the_desired_mass_spring_damper() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let p0 = tip(&robot, &q0);
    let hold = TaskReference::hold(&robot.forward_kinematics(&q0));
    let g = task_gains();
    let (dt, duration) = (1e-3, 1.5);
    // Two desired inertias: the response depends on M_d, not on the arm's Λ.
    for md in [Vector3::new(2.0, 2.0, 2.0), Vector3::new(0.5, 4.0, 1.0)] {
        let f = Vector3::new(4.0, -3.0, 5.0);
        let p = push(f);
        let mut law = TaskImpedance::<_, 6, 3>::with_inertia(robot.clone(), g, md)
            .unwrap()
            .with_posture(posture());
        let sim = Simulator::new(robot.clone(), dt).with_control(ControlMode::Continuous);
        let rec = sim
            .run_with_sensor(&mut law, |_| hold, &p, &q0, &SVector::zeros(), duration)
            .unwrap();
        let theory = mass_spring_damper(&md, &g, |t| f * p.profile(t), dt, rec.len() - 1);
        let dev = response_deviation(&rec, &robot, &p0, &theory);
        assert!(
            dev < 2e-3,
            "M_d = {md:?}: tip off the mass–spring–damper by {dev:.2e}"
        );
    }
}

#[test]
fn joint_impedance_stiffness_from_a_push_is_the_commanded_one() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let hold = JointReference::hold(q0);
    let sim = Simulator::new(robot.clone(), 1e-3);
    // Anisotropic: 8 to 20 rad/s on the joints' own inertias.
    let omega = SVector::<f64, 6>::from([8.0, 10.0, 12.0, 14.0, 16.0, 20.0]);
    let m = inertia_diagonal();
    let k = m.component_mul(&omega.component_mul(&omega));
    let g = ImpedanceGains::damping_ratio(k, &m, 1.0).unwrap();
    let f = Vector3::new(3.0, -5.0, 4.0);
    let mut kept = JointImpedance::new(robot.clone(), g);
    let mut shaped = JointImpedance::with_inertia(robot.clone(), g, m).unwrap();
    let recs = [
        sim.run_with_environment(&mut kept, |_| hold, &push(f), &q0, &SVector::zeros(), 4.0),
        sim.run_with_sensor(&mut shaped, |_| hold, &push(f), &q0, &SVector::zeros(), 4.0),
    ];
    for (name, rec) in ["inertia kept", "inertia shaped"].iter().zip(recs) {
        let rec = rec.unwrap();
        let q = rec.q.last().unwrap();
        // At rest K (q − q_d) = J(q)ᵀ f.
        let tau_ext = robot.jacobian(q).fixed_rows::<3>(0).transpose() * f;
        let err = (k.component_mul(&(q - q0)) - tau_ext).amax() / tau_ext.amax();
        assert!(
            err < STATIC_TOLERANCE,
            "{name}: K(q − q_d) off Jᵀf by {err:.2e}"
        );
        assert!((q - q0).amax() > 1e-3, "{name}: the push moved nothing");
    }
}

#[test]
fn a_push_at_a_frame_acts_through_that_frame_s_jacobian() {
    // arm6 with a frame 5 cm along its third body (the elbow) next to the tool.
    let mut m = arm6();
    add_frame(&mut m, "elbow", 2, pose([0.05, 0.02, 0.0], [0.0; 3]));
    let robot = GenericModel::<6>::new(m, Some("tool"))
        .unwrap()
        .with_frames(["elbow", "tool"])
        .unwrap();
    let [elbow, tool] = FrameId::<2>::all();
    let q0 = q6_nominal();
    let hold = JointReference::hold(q0);
    let sim = Simulator::new(robot.clone(), 1e-3);
    let omega = SVector::<f64, 6>::from([8.0, 10.0, 12.0, 14.0, 16.0, 20.0]);
    let m = inertia_diagonal();
    let k = m.component_mul(&omega.component_mul(&omega));
    let g = ImpedanceGains::damping_ratio(k, &m, 1.0).unwrap();
    let f = Vector3::new(3.0, -5.0, 4.0);
    let rest = SVector::zeros();
    let mut law = JointImpedance::new(robot.clone(), g);
    let rec = sim
        .run_with_environment_at(
            &AtFrame(elbow),
            &mut law,
            |_| hold,
            &push(f),
            &q0,
            &rest,
            4.0,
        )
        .unwrap();
    let q = rec.q.last().unwrap();
    // At rest K (q − q_d) = J_elbow(q)ᵀ f: the joints past the elbow carry none of it.
    let tau_ext = robot
        .frame_jacobian(elbow, q)
        .fixed_rows::<3>(0)
        .transpose()
        * f;
    let err = (k.component_mul(&(q - q0)) - tau_ext).amax() / tau_ext.amax();
    assert!(
        err < STATIC_TOLERANCE,
        "K(q − q_d) off J_elbowᵀf by {err:.2e}"
    );
    assert!(tau_ext.rows(3, 3).amax() < 1e-12 * tau_ext.amax());
    let last = rec.wrench.last().unwrap();
    assert!(
        (last.fixed_rows::<3>(0) - f).amax() < 1e-12,
        "recorded {last:?}"
    );
    // At the tool frame the run is the tip's.
    let mut law = JointImpedance::new(robot.clone(), g);
    let at_tool = sim
        .run_with_environment_at(
            &AtFrame(tool),
            &mut law,
            |_| hold,
            &push(f),
            &q0,
            &rest,
            1.0,
        )
        .unwrap();
    let mut law = JointImpedance::new(robot.clone(), g);
    let at_tip = sim
        .run_with_environment(&mut law, |_| hold, &push(f), &q0, &rest, 1.0)
        .unwrap();
    let gap = at_tool
        .q
        .iter()
        .zip(&at_tip.q)
        .fold(0.0_f64, |e, (a, b)| e.max((a - b).amax()));
    assert!(gap < 1e-12, "tool frame and tip differ by {gap:e} rad");
}

/// The inner motion loop's natural frequency (rad/s): stiff against the outer loop's.
const INNER_OMEGA: f64 = 150.0;

#[test]
fn admittance_tip_follows_the_desired_mass_spring_damper() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let p0 = tip(&robot, &q0);
    let hold = TaskReference::hold(&robot.forward_kinematics(&q0));
    let g = ImpedanceGains::damping_ratio(
        Vector3::new(200.0, 400.0, 300.0),
        &Vector3::repeat(3.0),
        0.7,
    )
    .unwrap();
    let md = Vector3::repeat(3.0);
    let inner = OperationalSpaceControl::<_, 6, 3>::new(
        robot.clone(),
        PdGains::critically_damped(INNER_OMEGA).unwrap(),
    )
    .with_posture(posture());
    let mut law = Admittance::new(inner, g, md).unwrap();
    let f = Vector3::new(-4.0, 5.0, 3.0);
    let p = push(f);
    let (dt, duration) = (1e-3, 2.0);
    let rec = Simulator::new(robot.clone(), dt)
        .run_with_sensor(&mut law, |_| hold, &p, &q0, &SVector::zeros(), duration)
        .unwrap();
    let theory = mass_spring_damper(&md, &g, |t| f * p.profile(t), dt, rec.len() - 1);
    let dev = response_deviation(&rec, &robot, &p0, &theory);
    // The inner loop is a spring Λ ω² in series with K: ~1 % more compliance, and it lags the
    // compliant reference (ω ≈ 8–12 rad/s) a little.
    assert!(
        dev < 0.03,
        "admittance: tip off the mass–spring–damper by {dev:.2e}"
    );
    let at_rest = (tip(&robot, rec.q.last().unwrap()) - p0 - f.component_div(&g.stiffness)).amax();
    assert!(
        at_rest < 0.02 * f.component_div(&g.stiffness).amax(),
        "{at_rest:.2e} m"
    );
}

/// A line 3 cm along y and back (sinusoid, period 3 s) in front of the wall, hold in z.
fn along_wall(p0: Vector3<f64>, orientation: TaskReference, t: f64) -> TaskReference {
    let w = 2.0 * std::f64::consts::PI / 3.0;
    TaskReference {
        position: p0 + Vector3::new(0.0, 0.03 * (w * t).sin(), 0.0),
        linear_velocity: Vector3::new(0.0, 0.03 * w * (w * t).cos(), 0.0),
        linear_acceleration: Vector3::new(0.0, -0.03 * w * w * (w * t).sin(), 0.0),
        ..orientation
    }
}

#[test]
fn hybrid_control_brings_the_contact_force_to_the_commanded_one() {
    let robot = robot_6();
    let q0 = q6_nominal();
    let p0 = tip(&robot, &q0);
    let hold = TaskReference::hold(&robot.forward_kinematics(&q0));
    let gains = HybridGains::new(
        SVector::repeat(900.0),
        SVector::repeat(60.0),
        SVector::repeat(0.2),
        SVector::repeat(80.0),
    )
    .unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3);
    // Walls 1 cm in front of the tip, outward normal −x, soft and stiff; two force levels.
    for (k, c, fd) in [(5e3, 20.0, 10.0), (5e4, 50.0, 6.0)] {
        let wall =
            CompliantWall::new(p0 + Vector3::new(0.01, 0.0, 0.0), -Vector3::x(), k, c).unwrap();
        let mut law = HybridForceMotion::<_, 6, 3>::new(robot.clone(), gains, [false, true, true])
            .unwrap()
            .with_posture(posture());
        let reference = |t| HybridReference {
            motion: along_wall(p0, hold, t),
            force: Vector3::new(fd, 0.0, 0.0),
        };
        let rec = sim
            .run_with_sensor(&mut law, reference, &wall, &q0, &SVector::zeros(), 4.0)
            .unwrap();
        let settled: Vec<usize> = (0..rec.len()).filter(|&i| rec.t[i] >= 1.5).collect();
        let force_err = settled
            .iter()
            .map(|&i| (rec.wrench[i][0] + fd).abs())
            .fold(0.0, f64::max);
        assert!(
            force_err < 0.02 * fd,
            "k = {k}: contact force off −{fd} N by {force_err:.3} N"
        );
        // Decoupled: the motion axes track through the approach and the impact too.
        let motion_err = (0..rec.len())
            .map(|i| rec.error(i)[1].abs().max(rec.error(i)[2].abs()))
            .fold(0.0, f64::max);
        assert!(
            motion_err < 1e-3,
            "k = {k}: tangential error {motion_err:.2e} m"
        );
        // In contact: the tip is inside the wall by f_d / k.
        let depth = wall.penetration(&tip(&robot, rec.q.last().unwrap()));
        assert!(
            (depth - fd / k).abs() < 0.02 * fd / k,
            "depth {depth:.3e} m"
        );
    }
}

/// The largest rise of a storage function between samples, relative to its start, that
/// still counts as `V̇ ≤ 0`: RK4's error on 1 ms steps, far below any real rise.
const MONOTONE: f64 = 1e-9;

/// The largest increase of `v` between consecutive samples, relative to its initial value.
fn largest_increase(v: &[f64]) -> f64 {
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max)
        / v[0]
}

fn sinusoid(t: f64) -> JointReference<6> {
    let a = SVector::<f64, 6>::from([0.4, 0.3, 0.3, 0.5, 0.4, 0.6]);
    let w = SVector::<f64, 6>::from([1.3, 1.7, 2.1, 1.1, 2.5, 1.9]);
    JointReference {
        pos: q6_nominal() + a.component_mul(&w.map(|w| (w * t).sin())),
        vel: a.component_mul(&w.map(|w| w * (w * t).cos())),
        acc: -a.component_mul(&w.map(|w| w * w * (w * t).sin())),
    }
}

/// A wrong Slotine–Li law: the Coriolis term `C q̇_r` dropped.
struct WithoutCoriolis(PassivityBased<GenericModel<6>, 6>);

impl Controller<6> for WithoutCoriolis {
    type Reference = JointReference<6>;
    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, 6>,
        qd: &SVector<f64, 6>,
        r: &JointReference<6>,
    ) -> SVector<f64, 6> {
        let l = self.0.gains.lambda;
        let qd_r = r.vel + l.component_mul(&(r.pos - q));
        let c = self.0.model.coriolis_matrix(q, qd) * qd_r;
        self.0.torque(t, q, qd, r) - c
    }
}

#[test]
fn passivity_based_storage_never_increases() {
    let robot = robot_6();
    let mut rng = Rng::new(2929);
    let sim = Simulator::new(robot.clone(), 1e-3).with_control(ControlMode::Continuous);
    let gains = PassivityGains::new(SVector::repeat(4.0), inertia_diagonal() * 20.0).unwrap();
    let pp_gains = joint_gains(8.0);
    for _ in 0..2 {
        let q0 = sinusoid(0.0).pos + vector::<6>(&mut rng, 0.3);
        let qd0 = vector::<6>(&mut rng, 1.0);
        let mut sl = PassivityBased::new(robot.clone(), gains);
        let rec = sim.run(&mut sl, sinusoid, &q0, &qd0, 3.0).unwrap();
        let v: Vec<f64> = (0..rec.len())
            .map(|k| sl.storage(&rec.q[k], &rec.qd[k], &sinusoid(rec.t[k])))
            .collect();
        assert!(
            largest_increase(&v) < MONOTONE,
            "Slotine–Li: V rose by {:.2e} of V₀",
            largest_increase(&v)
        );
        assert!(
            v.last().unwrap() / v[0] < 1e-3,
            "Slotine–Li: V fell only to {:.2e} of V₀",
            v.last().unwrap() / v[0]
        );
        let mut pp = PadenPanja::new(robot.clone(), pp_gains);
        let rec = sim.run(&mut pp, sinusoid, &q0, &qd0, 3.0).unwrap();
        let v: Vec<f64> = (0..rec.len())
            .map(|k| pp.storage(&rec.q[k], &rec.qd[k], &sinusoid(rec.t[k])))
            .collect();
        assert!(
            largest_increase(&v) < MONOTONE,
            "Paden–Panja: V rose by {:.2e} of V₀",
            largest_increase(&v)
        );
        assert!(v.last().unwrap() < &v[0]);
        // The check can fail: without C q̇_r the same storage rises along the way.
        let mut wrong = WithoutCoriolis(PassivityBased::new(robot.clone(), gains));
        let rec = sim.run(&mut wrong, sinusoid, &q0, &qd0, 3.0).unwrap();
        let v: Vec<f64> = (0..rec.len())
            .map(|k| sl.storage(&rec.q[k], &rec.qd[k], &sinusoid(rec.t[k])))
            .collect();
        let rise = largest_increase(&v);
        assert!(
            rise > 100.0 * MONOTONE,
            "the wrong law kept V monotone ({rise:.2e})"
        );
    }
}

#[test]
fn interaction_gains_and_environments_are_validated() {
    let ok = SVector::<f64, 3>::repeat(1.0);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let v = SVector::<f64, 3>::new(1.0, bad, 1.0);
        assert!(
            ImpedanceGains::new(v, ok).is_err() && ImpedanceGains::new(ok, v).is_err(),
            "{bad}"
        );
        assert!(
            PassivityGains::new(v, ok).is_err() && PassivityGains::new(ok, v).is_err(),
            "{bad}"
        );
        assert!(
            HybridGains::new(v, ok, ok, ok).is_err() && HybridGains::new(ok, ok, ok, v).is_err()
        );
        let g = ImpedanceGains::new(ok, ok).unwrap();
        assert!(TaskImpedance::<_, 6, 3>::with_inertia(robot_6(), g, v).is_err());
        assert!(Admittance::new((), g, v).is_err());
        assert!(CompliantWall::new(Vector3::zeros(), Vector3::x(), bad, 1.0).is_err());
    }
    let g = HybridGains::new(ok, ok, ok, ok).unwrap();
    assert!(HybridForceMotion::<_, 6, 3>::new(robot_6(), g, [true; 3]).is_err());
    assert!(CompliantWall::new(Vector3::zeros(), Vector3::x(), 1.0, -1.0).is_err());
    assert!(Push::new(Vector3::new(f64::NAN, 0.0, 0.0), 0.0, 1.0, 0.1).is_err());
    assert!(Push::new(Vector3::x(), 0.0, 1.0, 0.6).is_err()); // ramps overlap
                                                              // The wall pushes, never pulls: leaving it fast gives no force.
    let wall = CompliantWall::new(Vector3::zeros(), Vector3::x(), 1e3, 1e3).unwrap();
    let inside = dynctl_runtime::nalgebra::IsometryMatrix3::translation(-1e-3, 0.0, 0.0);
    let leaving = SVector::<f64, 6>::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        wall.wrench(0.0, &inside, &leaving),
        SVector::<f64, 6>::zeros()
    );
}

/// A random task reference near the tip at `q` (desired velocity and acceleration too).
fn random_task_reference(
    rng: &mut Rng,
    robot: &GenericModel<6>,
    q: &SVector<f64, 6>,
) -> TaskReference {
    let mut r = TaskReference::hold(&robot.forward_kinematics(q));
    r.position += vector::<3>(rng, 0.02);
    r.linear_velocity = vector::<3>(rng, 0.2);
    r.linear_acceleration = vector::<3>(rng, 1.0);
    r
}

/// The plant's joint acceleration under `tau` and the wrench `w` on the tip, and the tip's
/// linear acceleration `J q̈ + J̇q̇`.
fn plant_response(
    robot: &GenericModel<6>,
    q: &SVector<f64, 6>,
    qd: &SVector<f64, 6>,
    tau: &SVector<f64, 6>,
    w: &SVector<f64, 6>,
) -> (SVector<f64, 6>, Vector3<f64>) {
    let j = robot.jacobian(q);
    let qdd = robot.forward_dynamics(q, qd, &(tau + j.transpose() * w));
    let xdd = j * qdd + robot.jacobian_dot_qdot(q, qd);
    (qdd, Vector3::new(xdd[0], xdd[1], xdd[2]))
}

#[test]
fn closed_loops_are_the_stated_ones_at_random_states() {
    let robot = robot_6();
    let mut rng = Rng::new(290);
    let g6 = joint_gains(10.0);
    let g3 = task_gains();
    let md3 = Vector3::new(1.5, 2.5, 4.0);
    let md6 = inertia_diagonal() * 2.0;
    let pg = PassivityGains::new(SVector::repeat(3.0), inertia_diagonal() * 10.0).unwrap();
    let hg = HybridGains::new(
        Vector3::repeat(400.0),
        Vector3::repeat(40.0),
        Vector3::repeat(0.1),
        Vector3::repeat(50.0),
    )
    .unwrap();
    for _ in 0..5 {
        let q = q6_nominal() + vector::<6>(&mut rng, 0.3);
        let qd = vector::<6>(&mut rng, 0.8);
        let w = SVector::<f64, 6>::new(
            rng.uniform(-8.0, 8.0),
            rng.uniform(-8.0, 8.0),
            rng.uniform(-8.0, 8.0),
            0.0,
            0.0,
            0.0,
        );
        let tau_ext = robot.jacobian(&q).transpose() * w;
        let jr = JointReference {
            pos: q + vector::<6>(&mut rng, 0.1),
            vel: vector::<6>(&mut rng, 0.5),
            acc: vector::<6>(&mut rng, 2.0),
        };
        let (e, ed) = (jr.pos - q, jr.vel - qd);
        let (m, c) = (robot.mass_matrix(&q), robot.coriolis_matrix(&q, &qd));
        let spring = g6.stiffness.component_mul(&e) + g6.damping.component_mul(&ed);

        // Joint impedance, robot's inertia: M ë + (C + D) ė + K e = −τ_ext.
        let mut law = JointImpedance::new(robot.clone(), g6);
        let (qdd, _) = plant_response(&robot, &q, &qd, &law.torque(0.0, &q, &qd, &jr), &w);
        let residual = m * (jr.acc - qdd) + c * ed + spring + tau_ext;
        assert!(
            residual.amax() < 1e-9 * tau_ext.amax(),
            "joint impedance (kept): {residual:?}"
        );
        // Joint impedance, shaped: M_d ë + D ė + K e = −τ_ext.
        let mut law = JointImpedance::with_inertia(robot.clone(), g6, md6).unwrap();
        law.measure(&w);
        let (qdd, _) = plant_response(&robot, &q, &qd, &law.torque(0.0, &q, &qd, &jr), &w);
        let residual = md6.component_mul(&(jr.acc - qdd)) + spring + tau_ext;
        assert!(
            residual.amax() < 1e-9 * tau_ext.amax(),
            "joint impedance (shaped): {residual:?}"
        );
        // Slotine–Li without adaptation: M ṡ + (C + K_D) s = 0.
        let mut law = PassivityBased::new(robot.clone(), pg);
        let (qdd, _) = plant_response(
            &robot,
            &q,
            &qd,
            &law.torque(0.0, &q, &qd, &jr),
            &SVector::zeros(),
        );
        let s = ed + pg.lambda.component_mul(&e);
        let sd = jr.acc + pg.lambda.component_mul(&ed) - qdd;
        let residual = m * sd + c * s + pg.kd.component_mul(&s);
        assert!(
            residual.amax() < 1e-9 * (pg.kd.component_mul(&s)).amax(),
            "Slotine–Li: {residual:?}"
        );

        // Task impedance, shaped: M_d ë + D ė + K e = −f (position rows), posture untouched.
        let tr = random_task_reference(&mut rng, &robot, &q);
        let tip = robot.forward_kinematics(&q).translation.vector;
        let v = (robot.jacobian(&q) * qd).fixed_rows::<3>(0).into_owned();
        let (te, ted) = (tr.position - tip, tr.linear_velocity - v);
        let f = Vector3::new(w[0], w[1], w[2]);
        let mut law = TaskImpedance::<_, 6, 3>::with_inertia(robot.clone(), g3, md3)
            .unwrap()
            .with_posture(posture());
        law.measure(&w);
        let (_, xdd) = plant_response(&robot, &q, &qd, &law.torque(0.0, &q, &qd, &tr), &w);
        let residual = md3.component_mul(&(tr.linear_acceleration - xdd))
            + g3.stiffness.component_mul(&te)
            + g3.damping.component_mul(&ted)
            + f;
        assert!(
            residual.amax() < 1e-8 * f.amax(),
            "task impedance (shaped): {residual:?}"
        );
        // Hybrid: ẍ = Ω a_m + Ω̃ a_f exactly, the contact wrench cancelled.
        let mut law = HybridForceMotion::<_, 6, 3>::new(robot.clone(), hg, [false, true, true])
            .unwrap()
            .with_posture(posture());
        law.measure(&w);
        let hr = HybridReference {
            motion: tr,
            force: Vector3::new(5.0, 0.0, 0.0),
        };
        let (_, xdd) = plant_response(&robot, &q, &qd, &law.torque(0.0, &q, &qd, &hr), &w);
        let a_m = tr.linear_acceleration + hg.kd.component_mul(&ted) + hg.kp.component_mul(&te);
        let a_f = hg.kf[0] * (5.0 + w[0]) - hg.kv[0] * v[0];
        let expected = Vector3::new(a_f, a_m[1], a_m[2]);
        assert!(
            (xdd - expected).amax() < 1e-8 * expected.amax(),
            "hybrid: {xdd:?} against {expected:?}"
        );
    }
}
