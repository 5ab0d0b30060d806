//! The whole-body laws (`control::WholeBodyQp`, `control::ContactInverseDynamicsControl`) on
//! Solo12 (the run-time model of robots/solo12.urdf), in closed loop with the constrained
//! forward dynamics as the plant (the stance feet bilateral 3D contacts, `constraint_dynamics`,
//! semi-implicit Euler through `integrate`: a valid plant while the stance holds, which the
//! assertions on the forces check). Standing from a seeded perturbation and moving the centre
//! of mass along a circle: its error below a bound, every normal force ≥ 0 and inside the
//! cone, the torques inside their limits, the command satisfying the floating-base dynamics;
//! a foot lifted while three hold; the infeasible cases; the constructors' validation.

use dynctl_runtime::constraints::{
    constraint_dynamics, Baumgarte, ConstraintSet, ContactType, ProximalSettings, ReferenceFrame,
    RigidConstraintModel,
};
use dynctl_runtime::control::{
    ComReference, ContactInverseDynamicsControl, FootTask, TaskGains, TaskWeights,
    WholeBodyCommand, WholeBodyController, WholeBodyGains, WholeBodyQp, WholeBodyQpSettings,
    WholeBodyReference, WholeBodyState,
};
use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_runtime::{ErrorKind, FloatingModel, FrameId, GenericFloatingFramesModel};
use dynctl_runtime::{FloatingFramesModel, GenericFloatingModel};
use dynctl_tests::{workspace_path, Rng};

type Solo = GenericFloatingFramesModel<19, 18, 4>;
type State = WholeBodyState<19, 18, 4>;
type Reference = WholeBodyReference<19, 4>;
const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
/// The legs' standing angles (rad): hip abduction, hip flexion, knee; front and hind.
const FRONT: [f64; 3] = [0.0, 0.8, -1.6];
const HIND: [f64; 3] = [0.0, -0.8, 1.6];
/// Seed of the initial perturbations.
const SEED: u64 = 20261225;
/// Control and plant step (s).
const DT: f64 = 0.002;
/// Ground friction and Solo12's joint effort limit (N m: its actuators' peak, ≈ 2.7).
const MU: f64 = 0.6;
const TORQUE_LIMIT: f64 = 2.7;
/// Baumgarte gains of the plant's feet (holding them where they touched down).
const PLANT_KP: f64 = 100.0;
const PLANT_KD: f64 = 20.0;
/// The bound on the centre of mass's tracking error after the first settling (m).
const COM_BOUND: f64 = 0.004;
/// Time after which the bound holds (s): the initial 1 cm offset decays at ω = 10 rad/s.
const SETTLE: f64 = 0.5;
/// Solver tolerance on the cones, limits and dynamics of a command (Clarabel's accuracy
/// ≈ 1e-8 relative, on forces of ≈ 6 N).
const QP_TOL: f64 = 1e-6;
/// Tolerance on the plant's forces against the cones: the plant's Baumgarte terms, which the
/// QP does not model, shift its forces slightly from the command's.
const PLANT_TOL: f64 = 0.02;

fn solo() -> Solo {
    let options = dynctl_codegen::ParseOptions {
        floating_base: true,
        ..Default::default()
    };
    let model = dynctl_codegen::load_model_with(workspace_path("robots/solo12.urdf"), options)
        .expect("robots/solo12.urdf")
        .model;
    GenericFloatingModel::<19, 18>::new(model)
        .and_then(|m| m.with_frames(FEET))
        .expect("Solo12 with its feet")
}

/// The standing configuration, the feet on the ground `z = 0`.
fn standing(robot: &Solo) -> SVector<f64, 19> {
    let mut q = robot.neutral();
    for (leg, angles) in [("FL", FRONT), ("FR", FRONT), ("HL", HIND), ("HR", HIND)] {
        for (joint, angle) in ["HAA", "HFE", "KFE"].iter().zip(angles) {
            let i = robot.joint_index(&format!("{leg}_{joint}")).expect("joint");
            q[7 + i] = angle;
        }
    }
    let lowest = FrameId::<4>::all()
        .map(|k| robot.frame_pose(k, &q).translation.vector.z)
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest;
    q
}

fn gains() -> WholeBodyGains {
    let pd = |omega| TaskGains::critically_damped(omega).expect("ω > 0");
    WholeBodyGains {
        com: pd(10.0),
        orientation: pd(10.0),
        foot: pd(20.0),
        posture: pd(5.0),
    }
}

fn weights() -> TaskWeights {
    TaskWeights {
        com: 1.0,
        orientation: 0.5,
        foot: 1.0,
        posture: 1e-3,
        regularisation: 1e-6,
    }
}

/// The plant's contacts: the stance feet held where they are at `q`.
fn plant_contacts<const K: usize>(
    robot: &Solo,
    q: &SVector<f64, 19>,
    feet: &[usize],
) -> ConstraintSet<4, K> {
    let gains = Baumgarte::new(PLANT_KP, PLANT_KD).expect("gains");
    let set = feet.iter().map(|&k| {
        let frame = FrameId::new(k).expect("a foot");
        let pose = robot.frame_pose(frame, q);
        RigidConstraintModel::to_world(
            ContactType::Contact3D,
            frame,
            ReferenceFrame::LocalWorldAligned,
        )
        .anchored_at(pose)
        .with_baumgarte(gains)
    });
    ConstraintSet::new(set).expect("3 rows per foot")
}

/// One plant step under `tau`: the feet's forces (world axes, zero for swing feet) and the
/// next state.
fn plant_step<const K: usize>(
    robot: &Solo,
    state: &State,
    tau: &SVector<f64, 18>,
    contacts: &ConstraintSet<4, K>,
) -> ([Vector3<f64>; 4], SVector<f64, 19>, SVector<f64, 18>) {
    let out = constraint_dynamics(
        &state.terms,
        &state.v,
        tau,
        contacts,
        &ProximalSettings::default(),
    )
    .expect("the plant's stance holds");
    let mut forces = [Vector3::zeros(); 4];
    for (i, c) in contacts.constraints().iter().enumerate() {
        forces[c.frame().0.index()] = Vector3::from_fn(|r, _| out.lambda[3 * i + r]);
    }
    let v = state.v + out.qdd * DT;
    (forces, robot.integrate(&state.q, &v, DT), v)
}

/// Asserts that `force` is a stance force of the cone `μ` to `tol` (N).
fn assert_in_cone(force: &Vector3<f64>, tol: f64, what: &str) {
    let tangential = force.xy().norm();
    assert!(force.z >= -tol, "{what}: normal force {} < 0", force.z);
    assert!(
        tangential <= MU * force.z + tol,
        "{what}: |f_t| = {tangential} > μ f_n = {}",
        MU * force.z
    );
}

/// Asserts the command satisfies the floating-base dynamics, its limits and cones.
fn assert_command(state: &State, cmd: &WholeBodyCommand<18, 4>, stance: &[bool; 4], t: f64) {
    let mut wrench = state.terms.mass_matrix * cmd.qdd + state.terms.nonlinear_effects - cmd.tau;
    for k in 0..4 {
        let j = state.terms.jacobians[k].fixed_rows::<3>(0);
        wrench -= j.transpose() * cmd.forces[k];
        if stance[k] {
            assert_in_cone(
                &cmd.forces[k],
                QP_TOL,
                &format!("t = {t:.3}: command, {}", FEET[k]),
            );
        } else {
            assert!(
                cmd.forces[k].norm() == 0.0,
                "a swing foot carries {}",
                cmd.forces[k]
            );
        }
    }
    assert!(
        wrench.amax() < QP_TOL * 10.0,
        "t = {t:.3}: M q̈ + n − τ − Jᵀλ = {}",
        wrench.amax()
    );
    assert!(cmd.tau.rows(0, 6).amax() == 0.0, "the base is actuated");
    assert!(
        cmd.tau.amax() <= TORQUE_LIMIT + QP_TOL,
        "t = {t:.3}: |τ| = {}",
        cmd.tau.amax()
    );
}

/// The reference standing at `com` with every foot in stance but `swing`.
fn reference(q: &SVector<f64, 19>, com: ComReference, feet: [FootTask; 4]) -> Reference {
    WholeBodyReference {
        com,
        posture: *q,
        feet,
    }
}

/// A state near `q`: the base displaced by up to 1 cm and its joints by 0.05 rad, seeded
/// small velocities; the feet stay on the ground (they are where the plant holds them).
fn perturbed(
    robot: &Solo,
    q: &SVector<f64, 19>,
    rng: &mut Rng,
) -> (SVector<f64, 19>, SVector<f64, 18>) {
    let mut q = *q;
    for k in 0..2 {
        q[k] += rng.uniform(-0.01, 0.01);
    }
    for k in 7..19 {
        q[k] += rng.uniform(-0.05, 0.05);
    }
    let lowest = FrameId::<4>::all()
        .map(|k| robot.frame_pose(k, &q).translation.vector.z)
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest;
    (q, SVector::zeros())
}

#[test]
fn the_qp_stands_and_moves_its_centre_of_mass_along_a_circle() {
    let robot = solo();
    let nominal = standing(&robot);
    let mut rng = Rng::new(SEED);
    let (mut q, mut v) = perturbed(&robot, &nominal, &mut rng);
    let contacts = plant_contacts::<12>(&robot, &q, &[0, 1, 2, 3]);
    let home = WholeBodyState::new(&robot, &nominal, &SVector::zeros()).com;
    let stance = [FootTask::Stance; 4];
    let state = State::new(&robot, &q, &v);
    let settings = WholeBodyQpSettings::new(MU, TORQUE_LIMIT);
    let r0 = reference(&nominal, ComReference::at(home), stance);
    let mut qp = WholeBodyQp::new(&state, &r0, gains(), weights(), settings).expect("valid");
    // The circle: radius 1.5 cm at 1 rad/s... 2 rad/s, starting once settled.
    let (radius, omega) = (0.015, 2.0);
    let mut worst = 0.0_f64;
    for step in 0..(1.5 / DT) as usize {
        let t = step as f64 * DT;
        let s = (t - SETTLE).max(0.0);
        let phase = omega * s;
        let on = if t > SETTLE { 1.0 } else { 0.0 };
        let com = ComReference {
            position: home
                + Vector3::new(radius * (phase.cos() - 1.0), radius * phase.sin(), 0.0) * on,
            velocity: Vector3::new(-phase.sin(), phase.cos(), 0.0) * (radius * omega * on),
            acceleration: Vector3::new(-phase.cos(), -phase.sin(), 0.0)
                * (radius * omega * omega * on),
        };
        let state = State::new(&robot, &q, &v);
        let error = (state.com - com.position).norm();
        if t > SETTLE {
            worst = worst.max(error);
        }
        let cmd = qp
            .control(&state, &reference(&nominal, com, stance))
            .expect("feasible");
        assert_command(&state, &cmd, &[true; 4], t);
        let (forces, q1, v1) = plant_step(&robot, &state, &cmd.tau, &contacts);
        for (k, f) in forces.iter().enumerate() {
            assert_in_cone(
                f,
                PLANT_TOL * f.z.max(1.0),
                &format!("t = {t:.3}: plant, {}", FEET[k]),
            );
        }
        (q, v) = (q1, v1);
    }
    assert!(
        worst < COM_BOUND,
        "centre-of-mass error {worst} m after {SETTLE} s"
    );
}

/// The front-right foot, lifted while the other three hold.
const LIFTED: usize = 1;
/// How high it is lifted (m), and the bound on its tracking error once up (m).
const LIFT: f64 = 0.03;
const FOOT_BOUND: f64 = 0.003;
/// The bound on the centre of mass's error on three feet (m): the lift moves the lifted
/// foot's load onto the others in one step, a jump in the forces the error absorbs.
const THREE_FEET_COM_BOUND: f64 = 0.006;

#[test]
fn three_feet_hold_while_the_fourth_lifts() {
    let robot = solo();
    let nominal = standing(&robot);
    let (mut q, mut v) = (nominal, SVector::<f64, 18>::zeros());
    let four = plant_contacts::<12>(&robot, &q, &[0, 1, 2, 3]);
    let three = plant_contacts::<9>(&robot, &q, &[0, 2, 3]);
    let state = State::new(&robot, &q, &v);
    let feet0 = state.terms.poses.map(|p| p.translation.vector);
    // The centre of mass over the three feet's centroid, pulled 30 % of the way from home.
    let triangle = (feet0[0] + feet0[2] + feet0[3]) / 3.0;
    let home = state.com;
    let target = Vector3::new(triangle.x, triangle.y, home.z) * 0.6 + home * 0.4;
    let settings = WholeBodyQpSettings::new(MU, TORQUE_LIMIT);
    let r0 = reference(&nominal, ComReference::at(home), [FootTask::Stance; 4]);
    let mut qp = WholeBodyQp::new(&state, &r0, gains(), weights(), settings).expect("valid");
    let (shift, lift_at, end) = (0.4, 0.6, 1.2);
    let mut worst_com = 0.0_f64;
    for step in 0..(end / DT) as usize {
        let t = step as f64 * DT;
        let alpha = (t / shift).min(1.0);
        let com = ComReference::at(home + (target - home) * alpha);
        let lifted = t >= lift_at;
        let mut feet = [FootTask::Stance; 4];
        if lifted {
            let rise = ((t - lift_at) / 0.2).min(1.0);
            feet[LIFTED] = FootTask::Swing {
                position: feet0[LIFTED] + Vector3::z() * (LIFT * rise),
                velocity: Vector3::z() * if rise < 1.0 { LIFT / 0.2 } else { 0.0 },
                acceleration: Vector3::zeros(),
            };
        }
        let state = State::new(&robot, &q, &v);
        if t > shift + 0.3 {
            worst_com = worst_com.max((state.com - com.position).norm());
        }
        let cmd = qp
            .control(&state, &reference(&nominal, com, feet))
            .expect("feasible");
        let stance = feet.map(|f| f == FootTask::Stance);
        assert_command(&state, &cmd, &stance, t);
        let (forces, q1, v1) = if lifted {
            plant_step(&robot, &state, &cmd.tau, &three)
        } else {
            plant_step(&robot, &state, &cmd.tau, &four)
        };
        for k in (0..4).filter(|&k| stance[k]) {
            let f = &forces[k];
            assert_in_cone(
                f,
                PLANT_TOL * f.z.max(1.0),
                &format!("t = {t:.3}: plant, {}", FEET[k]),
            );
        }
        (q, v) = (q1, v1);
    }
    let state = State::new(&robot, &q, &v);
    let foot = state.terms.poses[LIFTED].translation.vector;
    let foot_error = (foot - (feet0[LIFTED] + Vector3::z() * LIFT)).norm();
    assert!(
        foot_error < FOOT_BOUND,
        "the lifted foot is {foot_error} m from its target"
    );
    assert!(
        worst_com < THREE_FEET_COM_BOUND,
        "centre-of-mass error {worst_com} m on three feet"
    );
    let tilt = state.base_orientation().angle();
    assert!(tilt < 0.05, "the base tilted by {tilt} rad");
}

#[test]
fn an_infeasible_qp_is_an_error_and_a_narrow_cone_is_tracked_less_well() {
    let robot = solo();
    let q = standing(&robot);
    let state = State::new(&robot, &q, &SVector::zeros());
    let stance = [FootTask::Stance; 4];
    // 3 m/s² sideways needs |f_t| / f_n ≈ 0.3: more than a cone of μ = 0.05 allows.
    let mut push = ComReference::at(state.com);
    push.acceleration = Vector3::new(0.0, 3.0, 0.0);
    let r = reference(&q, push, stance);
    let mut hard = WholeBodyQpSettings::new(0.05, TORQUE_LIMIT);
    hard.hard_com = true;
    let mut qp = WholeBodyQp::new(&state, &r, gains(), weights(), hard).expect("valid");
    let err = qp.control(&state, &r).expect_err("infeasible");
    assert_eq!(err.kind(), ErrorKind::Control);
    assert!(err.to_string().contains("infeasible"), "{err}");
    assert!(err.to_string().contains("centre-of-mass"), "{err}");
    // The same request as a weighted task: a command inside the narrow cones, falling short.
    let narrow = WholeBodyQpSettings::new(0.05, TORQUE_LIMIT);
    let mut qp = WholeBodyQp::new(&state, &r, gains(), weights(), narrow).expect("valid");
    let cmd = qp.control(&state, &r).expect("soft tasks stay feasible");
    let (mut lateral, mut normal) = (Vector3::zeros(), 0.0);
    for f in &cmd.forces {
        assert!(
            f.xy().norm() <= 0.05 * f.z + QP_TOL,
            "outside the narrow cone: {f}"
        );
        lateral += Vector3::new(f.x, f.y, 0.0);
        normal += f.z;
    }
    let ratio = lateral.norm() / normal;
    assert!(
        ratio > 0.04 && ratio <= 0.05 + QP_TOL,
        "the cones' edge is used: {ratio}"
    );
    // Torque limits below what standing needs, with the centre of mass held as a constraint.
    // (As a weighted task this is feasible: the base may fall while the feet hold.)
    let mut weak = WholeBodyQpSettings::new(MU, 0.01);
    weak.hard_com = true;
    let still = reference(&q, ComReference::at(state.com), stance);
    let mut qp = WholeBodyQp::new(&state, &still, gains(), weights(), weak).expect("valid");
    let err = qp.control(&state, &still).expect_err("too weak to stand");
    assert!(err.to_string().contains("infeasible"), "{err}");
}

#[test]
fn the_contact_inverse_dynamics_law_stands() {
    let robot = solo();
    let nominal = standing(&robot);
    let mut rng = Rng::new(SEED + 1);
    let (mut q, mut v) = perturbed(&robot, &nominal, &mut rng);
    let contacts = plant_contacts::<12>(&robot, &q, &[0, 1, 2, 3]);
    let home = State::new(&robot, &nominal, &SVector::zeros()).com;
    let mut law = ContactInverseDynamicsControl::new(contacts, gains(), weights()).expect("valid");
    let r = reference(&nominal, ComReference::at(home), [FootTask::Stance; 4]);
    let mut worst = 0.0_f64;
    for step in 0..(1.0 / DT) as usize {
        let t = step as f64 * DT;
        let state = State::new(&robot, &q, &v);
        if t > SETTLE {
            worst = worst.max((state.com - home).norm());
        }
        let cmd = law.control(&state, &r).expect("a command");
        let (forces, q1, v1) = plant_step(&robot, &state, &cmd.tau, law.stance());
        // The law's q̈ and forces are the plant's: it is contact-consistent.
        for k in 0..4 {
            let gap = (forces[k] - cmd.forces[k]).norm();
            assert!(
                gap < 1e-6 * (1.0 + forces[k].norm()),
                "t = {t:.3}, {}: {gap} N",
                FEET[k]
            );
        }
        (q, v) = (q1, v1);
    }
    assert!(worst < COM_BOUND, "centre-of-mass error {worst} m");
}

#[test]
fn constructors_validate_gains_weights_and_settings() {
    let robot = solo();
    let q = standing(&robot);
    let state = State::new(&robot, &q, &SVector::zeros());
    let r = reference(&q, ComReference::at(state.com), [FootTask::Stance; 4]);
    let settings = WholeBodyQpSettings::new(MU, TORQUE_LIMIT);
    let message = |g: WholeBodyGains, w: TaskWeights, s: WholeBodyQpSettings<18>| {
        WholeBodyQp::new(&state, &r, g, w, s)
            .err()
            .expect("refused")
            .to_string()
    };
    let mut g = gains();
    g.posture.kd = -1.0;
    assert!(message(g, weights(), settings).contains("posture task's K_d"));
    let mut w = weights();
    w.com = f64::NAN;
    assert!(message(gains(), w, settings).contains("centre-of-mass weight"));
    w = weights();
    w.regularisation = 0.0;
    assert!(message(gains(), w, settings).contains("regularisation ε"));
    let mut s = settings;
    s.friction = 0.0;
    assert!(message(gains(), weights(), s).contains("friction coefficient"));
    s = settings;
    s.torque_limit[9] = 0.0;
    assert!(message(gains(), weights(), s).contains("torque limit of v[9]"));
    assert!(TaskGains::critically_damped(-1.0).is_err());
    let contacts = plant_contacts::<12>(&robot, &q, &[0, 1, 2, 3]);
    let mut g = gains();
    g.com.kp = f64::INFINITY;
    let err = ContactInverseDynamicsControl::new(contacts, g, weights()).expect_err("refused");
    assert!(
        err.to_string().contains("centre-of-mass task's K_p"),
        "{err}"
    );
    let foot = FrameId::<4>::new(0).expect("a foot");
    let local = RigidConstraintModel::to_world(ContactType::Contact3D, foot, ReferenceFrame::Local);
    let set = ConstraintSet::<4, 3>::new([local]).expect("3 rows");
    let err = ContactInverseDynamicsControl::new(set, gains(), weights()).expect_err("refused");
    assert!(err.to_string().contains("LocalWorldAligned"), "{err}");
}
