//! Contacts with a plane in the simulators (`dynctl_runtime::sim::Contacts`): a box (the
//! 2 kg `robots/box.urdf`, and scaled to 100 kg) and Solo12 dropped on the ground, the box on
//! an inclined plane, the planar arm pressing on a table, under the compliant and the rigid
//! model; the plane never pulls and friction stays in its cone; bad input is an error.

use dynctl_runtime::control::{PdGains, PdGravity};
use dynctl_runtime::model::{body_inertia, examples, rpy_matrix, Root};
use dynctl_runtime::nalgebra::{SVector, UnitQuaternion, Vector3};
use dynctl_runtime::sim::{CompliantContact, CompliantWall, ContactModel, ContactRecord};
use dynctl_runtime::sim::{ContactRun, Contacts, FloatingSimulator, Plane, RigidContact};
use dynctl_runtime::{ErrorKind, FloatingFramesModel, FloatingModel, FramesModel, RobotModel};
use dynctl_runtime::{GenericFloatingFramesModel, GenericFloatingModel, GenericModel};
use dynctl_runtime::{JointReference, Simulator};
use dynctl_tests::{workspace_path, Rng};

type Solo = GenericFloatingFramesModel<19, 18, 4>;
type Cuboid = GenericFloatingFramesModel<7, 6, 4>;
const FEET: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
const CORNERS: [&str; 4] = ["corner_fl", "corner_fr", "corner_hl", "corner_hr"];
/// The simulation step (s).
const DT: f64 = 1e-3;
const G: f64 = 9.81;
/// The box's half height (m): its centre is this far above the plane when it rests on it.
const HALF_HEIGHT: f64 = 0.05;
/// The seed of the random drops.
const SEED: u64 = 20261225;

fn floating(path: &str) -> dynctl_runtime::model::Model {
    let options = dynctl_codegen::ParseOptions {
        floating_base: true,
        ..Default::default()
    };
    dynctl_codegen::load_model_with(workspace_path(path), options)
        .expect(path)
        .model
}

fn solo() -> Solo {
    GenericFloatingModel::<19, 18>::new(floating("robots/solo12.urdf"))
        .and_then(|m| m.with_frames(FEET))
        .expect("Solo12 with its feet")
}

/// The box of `mass` kg: `robots/box.urdf`'s 2 kg body with its inertia scaled to the mass.
fn cuboid(mass: f64) -> Cuboid {
    let mut model = floating("robots/box.urdf");
    let s = mass / 12.0;
    let (a, b, c) = (0.2_f64, 0.2_f64, 0.1_f64);
    let moments = [
        s * (b * b + c * c),
        s * (a * a + c * c),
        s * (a * a + b * b),
    ];
    let inertia = body_inertia(mass, [0.0; 3], rpy_matrix([0.0; 3]), {
        [moments[0], moments[1], moments[2], 0.0, 0.0, 0.0]
    });
    model.root = Root::FreeFlyer { inertia };
    GenericFloatingModel::<7, 6>::new(model)
        .and_then(|m| m.with_frames(CORNERS))
        .expect("the box with its corners")
}

/// The box's configuration at `position` with orientation `rotation`.
fn pose(position: Vector3<f64>, rotation: UnitQuaternion<f64>) -> SVector<f64, 7> {
    let c = rotation.coords;
    SVector::from([position.x, position.y, position.z, c.x, c.y, c.z, c.w])
}

fn corners(model: ContactModel) -> Contacts<4, 12> {
    Contacts::new(cuboid(2.0).frame_names(), &CORNERS, model).expect("the corners")
}

fn compliant(plane: Plane, mass: f64) -> ContactModel {
    ContactModel::Compliant(CompliantContact::for_mass(plane, mass).expect("defaults"))
}

fn rigid(plane: Plane, mu: f64) -> ContactModel {
    ContactModel::Rigid(RigidContact::new(plane, mu).expect("valid"))
}

/// The plane never pulls, and friction stays inside its cone `‖f_t‖ ≤ μ f_n`.
fn assert_unilateral_in_cone(record: &ContactRecord, mu: f64, what: &str) {
    let min = record.min_normal_force();
    assert!(min >= 0.0, "{what}: a normal force of {min} N pulls");
    for r in &record.reports {
        let ratio = r.friction_ratio();
        assert!(
            ratio <= mu * (1.0 + 1e-9),
            "{what}: friction ratio {ratio} > μ = {mu}"
        );
    }
}

/// `½ vᵀ M v + m g z` of the box (its centre of mass is the base origin).
fn box_energy(robot: &Cuboid, mass: f64, q: &SVector<f64, 7>, v: &SVector<f64, 6>) -> f64 {
    0.5 * v.dot(&(robot.mass_matrix(q) * v)) + mass * G * q[2]
}

/// Energy a frictionless rigid drop may gain (J, per J of initial energy): rounding. (The
/// time stepping's impacts are plastic, its free flight under semi-implicit Euler loses
/// `½ m g² h²` per step, and the gap target `u_n ≥ −φ/h` lands the corners on the plane
/// rather than in it, so the Baumgarte push-out has nothing to add; measured: no gain at all.)
const ENERGY_GAIN: f64 = 1e-9;

#[test]
fn frictionless_rigid_drop_does_not_gain_energy() {
    let (mass, robot) = (2.0, cuboid(2.0));
    let contacts = corners(rigid(Plane::ground(), 0.0));
    let sim = FloatingSimulator::new(robot.clone(), DT);
    let mut rng = Rng::new(SEED);
    for drop in 0..4 {
        let tilt = UnitQuaternion::from_euler_angles(
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-3.0, 3.0),
        );
        let q0 = pose(Vector3::new(0.0, 0.0, 0.1 + 0.15), tilt);
        let v0 = SVector::<f64, 6>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let run = sim
            .run_with_contacts(&contacts, (&q0, &v0), 1.0, |_, _, _| SVector::zeros())
            .expect("a drop");
        let e0 = box_energy(&robot, mass, &q0, &v0);
        let worst = run
            .samples
            .iter()
            .map(|s| box_energy(&robot, mass, &s.q, &s.v) - e0)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            worst <= ENERGY_GAIN * e0.abs(),
            "drop {drop}: the energy rose by {worst} J from {e0} J"
        );
        let touched = run.contacts.reports.iter().any(|r| r.normal_force > 0.0);
        assert!(touched, "drop {drop}: the box never touched the ground");
        assert_unilateral_in_cone(&run.contacts, 0.0, "frictionless drop");
        let low = run.samples.last().map_or(0.0, |s| s.q[2]);
        assert!(
            low > 0.0,
            "drop {drop}: the box fell through the ground ({low} m)"
        );
    }
}

/// The static penetration's agreement with `m g / (4 k)` 1.5 s after a 5 cm drop (relative):
/// the linearly implicit step is exact at rest, what is left is the decay of the bounce
/// (ζ = 0.5 on four contacts; measured 3e-13).
const SETTLED: f64 = 1e-6;

/// The smallest impulse the ground applies to the box over a step, `m Δv_z + m g h` (N·s),
/// along a flat drop at `speed` (m/s) onto `model`.
fn least_ground_impulse(mass: f64, model: CompliantContact, speed: f64) -> f64 {
    let sim = FloatingSimulator::new(cuboid(mass), DT);
    let q0 = pose(
        Vector3::new(0.0, 0.0, HALF_HEIGHT + 0.001),
        UnitQuaternion::identity(),
    );
    let v0 = SVector::from([0.0, 0.0, -speed, 0.0, 0.0, 0.0]);
    let contacts = corners(ContactModel::Compliant(model));
    let run = sim
        .run_with_contacts(&contacts, (&q0, &v0), 0.3, |_, _, _| SVector::zeros())
        .expect("a drop");
    run.samples
        .windows(2)
        .map(|w| mass * (w[1].v[2] - w[0].v[2]) + mass * G * DT)
        .fold(f64::INFINITY, f64::min)
}

/// A fast drop onto an overdamped floor: the linearly implicit damping would pull the box
/// back as it leaves, unless the separating contacts are released.
#[test]
fn compliant_ground_never_pulls_a_leaving_body() {
    let mass = 2.0;
    let soft = CompliantContact::for_mass(Plane::ground(), mass).expect("defaults");
    for damping in [soft.wall.damping, 10.0 * soft.wall.damping] {
        let wall = CompliantWall::new(Vector3::zeros(), Vector3::z(), soft.wall.stiffness, damping)
            .expect("a wall");
        let model = CompliantContact::new(wall, 0.0, soft.slip_velocity).expect("valid");
        let pull = least_ground_impulse(mass, model, 3.0);
        assert!(
            pull >= -1e-12,
            "c = {damping} N·s/m: the ground pulled with {pull} N·s"
        );
    }
}

#[test]
fn compliant_drop_settles_to_the_static_penetration() {
    for mass in [2.0, 100.0] {
        let robot = cuboid(mass);
        let model = CompliantContact::for_mass(Plane::ground(), mass).expect("defaults");
        let contacts = corners(ContactModel::Compliant(model));
        let sim = FloatingSimulator::new(robot, DT);
        let q0 = pose(
            Vector3::new(0.0, 0.0, HALF_HEIGHT + 0.05),
            UnitQuaternion::identity(),
        );
        let run = sim
            .run_with_contacts(&contacts, (&q0, &SVector::zeros()), 1.5, |_, _, _| {
                SVector::zeros()
            })
            .expect("a drop");
        let expected = model.static_penetration(mass * G, 4);
        for r in run.contacts.at(run.contacts.len() - 1) {
            let err = (r.penetration - expected).abs() / expected;
            assert!(
                err < SETTLED,
                "{mass} kg: penetration {} m, m g / (4 k) = {expected} m",
                r.penetration
            );
        }
        assert_unilateral_in_cone(&run.contacts, model.friction, "compliant drop");
        let deepest = run.contacts.max_penetration();
        assert!(
            deepest < 10.0 * expected,
            "{mass} kg: {deepest} m deep at the impact"
        );
    }
}

/// The box resting on a plane tilted by `theta` about y, friction `mu`, for `duration`
/// seconds: its displacement down the slope (m).
fn slide(
    model: impl Fn(Plane) -> ContactModel,
    theta: f64,
    duration: f64,
) -> (f64, ContactRun<7, 6>) {
    let normal = Vector3::new(theta.sin(), 0.0, theta.cos());
    let plane = Plane::new(Vector3::zeros(), normal).expect("a plane");
    let contacts = corners(model(plane));
    let tilt = UnitQuaternion::from_euler_angles(0.0, theta, 0.0);
    let start = normal * HALF_HEIGHT;
    let q0 = pose(start, tilt);
    let sim = FloatingSimulator::new(cuboid(2.0), DT);
    let run = sim
        .run_with_contacts(&contacts, (&q0, &SVector::zeros()), duration, |_, _, _| {
            SVector::zeros()
        })
        .expect("a slide");
    let down = Vector3::new(theta.cos(), 0.0, -theta.sin());
    let end = run.samples.last().expect("samples").q;
    (
        (Vector3::new(end[0], end[1], end[2]) - start).dot(&down),
        run,
    )
}

/// The friction coefficient of the slopes, and the slopes below and above `tan θ = μ`.
const MU: f64 = 0.5;
const STICK_RATIO: f64 = 0.8;
const SLIDE_RATIO: f64 = 1.25;
/// The sliding acceleration's agreement with `g (sin θ − μ cos θ)` (relative).
const SLIDE_TOL: f64 = 0.02;

#[test]
fn box_on_a_slope_sticks_below_the_friction_angle_and_slides_above() {
    let duration = 1.0;
    type Model = fn(Plane) -> ContactModel;
    let models: [(&str, Model, f64); 2] = [
        ("rigid", |p| rigid(p, MU), 1e-6),
        (
            "compliant",
            |p| {
                let c = CompliantContact::for_mass(p, 2.0).and_then(|c| c.with_friction(MU));
                ContactModel::Compliant(c.expect("valid"))
            },
            STICK_RATIO * dynctl_runtime::sim::SLIP_VELOCITY * duration,
        ),
    ];
    for (name, model, creep) in models {
        let stick = (STICK_RATIO * MU).atan();
        let (moved, run) = slide(model, stick, duration);
        assert!(
            moved.abs() <= creep,
            "{name}: below the friction angle the box moved {moved} m (allowed {creep} m)"
        );
        assert_unilateral_in_cone(&run.contacts, MU, name);
        let theta = (SLIDE_RATIO * MU).atan();
        let (moved, run) = slide(model, theta, duration);
        let expected = 0.5 * G * (theta.sin() - MU * theta.cos()) * duration * duration;
        assert!(
            (moved - expected).abs() < SLIDE_TOL * expected,
            "{name}: above the friction angle the box slid {moved} m, expected {expected} m"
        );
        assert_unilateral_in_cone(&run.contacts, MU, name);
    }
}

/// Solo12 standing (HFE ±0.8, KFE ∓1.6), its lowest foot `height` above the ground.
fn solo_standing(robot: &Solo, height: f64) -> SVector<f64, 19> {
    let mut q = robot.neutral();
    let leg = [0.0, 0.8, -1.6];
    for k in 0..12 {
        let sign = if k < 6 { 1.0 } else { -1.0 };
        q[7 + k] = sign * leg[k % 3];
    }
    let lowest = FloatingFramesModel::frames_dynamics_terms(robot, &q, &SVector::zeros())
        .poses
        .iter()
        .map(|p| p.translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] += height - lowest;
    q
}

/// Joint PD gains holding Solo12's legs (N·m/rad, N·m·s/rad).
const SOLO_KP: f64 = 5.0;
const SOLO_KD: f64 = 0.1;
/// After the drop: the base's largest speed (m/s, rad/s) and the share of the weight each
/// foot carries at least.
const AT_REST: f64 = 0.02;
const FOOT_SHARE: f64 = 0.1;

#[test]
fn solo12_dropped_from_10_cm_comes_to_rest_on_its_feet() {
    let robot = solo();
    let mass = dynctl_runtime::FloatingCentroidalModel::total_mass(&robot);
    let q_ref = solo_standing(&robot, 0.1);
    let hold = |_: f64, q: &SVector<f64, 19>, v: &SVector<f64, 18>| {
        SVector::<f64, 18>::from_fn(|k, _| {
            if k < 6 {
                0.0
            } else {
                SOLO_KP * (q_ref[k + 1] - q[k + 1]) - SOLO_KD * v[k]
            }
        })
    };
    for model in [
        compliant(Plane::ground(), mass),
        rigid(Plane::ground(), 0.8),
    ] {
        let contacts = Contacts::<4, 12>::new(robot.frame_names(), &FEET, model).expect("feet");
        let sim = FloatingSimulator::new(robot.clone(), DT);
        let run = sim
            .run_with_contacts(&contacts, (&q_ref, &SVector::zeros()), 1.5, hold)
            .expect("the drop does not blow up");
        let end = run.samples.last().expect("samples");
        let speed = end.v.fixed_rows::<6>(0).amax();
        assert!(
            speed < AT_REST,
            "{model:?}: the base still moves at {speed}"
        );
        let last = run.contacts.at(run.contacts.len() - 1);
        let total: f64 = last.iter().map(|r| r.normal_force).sum();
        assert!(
            (total - mass * G).abs() < 0.02 * mass * G,
            "{model:?}: the feet carry {total} N of the weight {} N",
            mass * G
        );
        for (name, r) in FEET.iter().zip(last) {
            assert!(
                r.normal_force > FOOT_SHARE * mass * G / 4.0,
                "{model:?}: {name} carries {} N",
                r.normal_force
            );
        }
        assert!(end.q[2] > 0.1, "{model:?}: the base sank to {} m", end.q[2]);
        assert_unilateral_in_cone(&run.contacts, 0.8, "Solo12");
    }
}

/// At rest the contact force balances gravity and the controller's effort to this accuracy
/// (N·m, against |g| ≈ 30 N·m), the joints still to this (rad/s): the rigid contact settles;
/// the compliant one creeps at up to the regularisation velocity (1 cm/s at the tip), so its
/// balance holds up to the creep's `M q̈ + C q̇`.
const RIGID_BALANCE: (f64, f64) = (1e-3, 1e-3);
const COMPLIANT_BALANCE: (f64, f64) = (1e-2, 1e-2);

#[test]
fn planar_arm_pressing_on_a_table_is_balanced_by_the_contact_force() {
    let arm = GenericModel::<2>::new(examples::planar_2r(), None)
        .and_then(|m| m.with_frames(["tip"]))
        .expect("the arm with its tip");
    let table = Plane::new(Vector3::new(0.0, 0.0, -0.5), Vector3::z()).expect("a table");
    let gains = PdGains::critically_damped(5.0).expect("gains");
    let reference = JointReference::hold(SVector::from([-0.6, 0.0]));
    let mass = 5.0;
    let models = [
        (compliant(table, mass), COMPLIANT_BALANCE),
        (rigid(table, 1.0), RIGID_BALANCE),
    ];
    for (model, (balance, still)) in models {
        let contacts = Contacts::<1, 3>::new(arm.frame_names(), &["tip"], model).expect("tip");
        let mut law = PdGravity::new(arm.clone(), gains);
        let sim = Simulator::new(arm.clone(), DT);
        let q0 = SVector::zeros();
        let rec = sim
            .run_with_contacts(&mut law, |_| reference, &contacts, &q0, &q0, 3.0)
            .expect("the arm on the table");
        let k = rec.len() - 1;
        let (q, tau) = (rec.q[k], rec.tau[k]);
        let r = rec.contacts.at(k)[0];
        assert!(
            r.normal_force > 1.0,
            "{model:?}: the tip does not press ({r:?})"
        );
        let f = Vector3::z() * r.normal_force + r.tangential_force;
        let j = arm.frame_jacobian(arm.frame_id("tip").expect("tip"), &q);
        let residual = tau + j.fixed_rows::<3>(0).transpose() * f - arm.gravity(&q);
        assert!(
            residual.amax() < balance && rec.qd[k].amax() < still,
            "{model:?}: τ + Jᵀ f − g = {residual:?} at q̇ = {:?}",
            rec.qd[k]
        );
        assert_unilateral_in_cone(&rec.contacts, 1.0, "table");
    }
}

#[test]
fn bad_contact_input_is_a_clear_error() {
    let ground = Plane::ground();
    let wall = CompliantWall::new(Vector3::zeros(), Vector3::z(), -1.0, 1.0);
    assert!(wall.unwrap_err().to_string().contains("stiffness -1"));
    let wall = CompliantWall::new(Vector3::zeros(), Vector3::z(), 1e4, 10.0).expect("valid");
    let e = CompliantContact::new(wall, -0.1, 1e-3).unwrap_err();
    assert!(e.to_string().contains("-0.1"), "{e}");
    assert!(CompliantContact::new(wall, 0.5, 0.0).is_err());
    assert!(RigidContact::new(ground, f64::NAN).is_err());
    assert!(RigidContact::new(ground, -1.0).is_err());
    assert!(RigidContact::new(ground, 0.5)
        .and_then(|r| r.with_solver(0, 1e-9))
        .is_err());
    assert!(CompliantContact::for_mass(ground, 0.0).is_err());
    assert!(Plane::new(Vector3::zeros(), Vector3::zeros()).is_err());
    let model = rigid(ground, 0.5);
    let robot = cuboid(2.0);
    let names = robot.frame_names();
    let e = Contacts::<4, 3>::new(names, &["corner_xx"], model).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Sim);
    assert!(e.to_string().contains("`corner_xx`") && e.to_string().contains("corner_fl"));
    assert!(Contacts::<4, 6>::new(names, &["corner_fl"], model).is_err());
    assert!(Contacts::<4, 6>::new(names, &["corner_fl", "corner_fl"], model).is_err());
    assert!(Contacts::<4, 0>::new(names, &[], model).is_err());
    let contacts = corners(model);
    let q0 = pose(Vector3::new(0.0, 0.0, 0.2), UnitQuaternion::identity());
    for dt in [0.0, -1e-3, f64::NAN] {
        let sim = FloatingSimulator::new(cuboid(2.0), dt);
        let e = sim
            .run_with_contacts(&contacts, (&q0, &SVector::zeros()), 1.0, |_, _, _| {
                SVector::zeros()
            })
            .unwrap_err();
        assert!(e.to_string().contains("step must be positive"), "{e}");
    }
    let sim = FloatingSimulator::new(cuboid(2.0), DT);
    let mut few = [Default::default(); 3];
    let step = sim.step_with_contacts(
        &contacts,
        0.0,
        (&q0, &SVector::zeros()),
        |_, _, _| SVector::zeros(),
        &mut few,
    );
    assert!(step.is_err());
    let bad = sim.run_with_contacts(&contacts, (&q0, &SVector::zeros()), 0.1, |_, _, _| {
        SVector::repeat(f64::NAN)
    });
    assert!(bad.unwrap_err().to_string().contains("not finite"));
}
