//! Every law on the Panda, with a perfect model and with a 1.5 kg payload at the hand that the
//! controllers do not know: the joint-space laws on a via-point trajectory (piecewise
//! quintic), the task-space laws on a Cartesian line with a turn of the hand (redundant
//! directions held by each law's posture). Prints tables of RMS and maximum tracking errors
//! and writes a plot of the error norms against time (log scale).
//!
//! `cargo run --release -p dynctl-examples --example compare_controllers [plot.svg]`

use dynctl::control::{
    Backstepping, ComputedTorque, Controller, DampedPseudoInverse, DualLoopGains,
    InverseDynamicsFeedforward, NullSpacePosture, OperationalSpace, OperationalSpaceControl,
    PdFeedforward, PdGains, PdGravity, PidGains, PidGravity, Saturated, TaskBackstepping,
    TaskComputedTorque, TaskPdGravity, TaskPidGravity, VelocityPosture,
};
use dynctl::nalgebra::{IsometryMatrix3, Rotation3, SVector, Translation3, Vector3};
use dynctl::sim::plot::Comparison;
use dynctl::sim::{PayloadExt, Simulator, TrackingReference};
use dynctl::trajectory::{Interpolation, PoseTrajectory, Trajectory, ViaPoints};
use dynctl::{GenericModel, Model, Record, RobotModel};
use dynctl_examples::{
    arm_offset, generic, load_robot, named, output_path, panda_ready, panda_tip,
};

const PAYLOAD_KG: f64 = 1.5;
/// Closed-loop natural frequency of the laws (rad/s).
const OMEGA: f64 = 20.0;
/// Natural frequency of the postures (rad/s).
const POSTURE_OMEGA: f64 = 5.0;
/// Backstepping's outer and inner rates (rad/s): `λ k = OMEGA²` like the other laws' stiffness,
/// but poles at 10 and 40 instead of a double pole at 20 (which would equal computed torque).
const DUAL_LOOP: (f64, f64) = (10.0, 40.0);
/// Simulated time after the motion ends (s).
const SETTLE_S: f64 = 1.0;

/// A run's record: `law`, saturated at the model's effort limits, on `plant` from `q0` at rest.
fn simulate<const N: usize, C, F>(
    plant: &GenericModel<N>,
    law: C,
    model: &Model,
    reference: F,
    q0: &SVector<f64, N>,
    duration: f64,
) -> Record<N>
where
    C: Controller<N>,
    C::Reference: TrackingReference<N>,
    F: FnMut(f64) -> C::Reference,
{
    let mut law = Saturated::from_effort_limits(law, plant, model).expect("the effort limits");
    Simulator::new(plant.clone(), 1e-3)
        .run(&mut law, reference, q0, &SVector::zeros(), duration)
        .expect("valid settings")
}

/// The joint-space laws along `traj`, on `plant`: (name, record) for each.
fn joint_runs<const N: usize>(
    nominal: &GenericModel<N>,
    plant: &GenericModel<N>,
    model: &Model,
    traj: &ViaPoints<N>,
) -> Vec<(&'static str, Record<N>)> {
    let q0 = traj.sample(0.0).pos;
    let d = traj.duration() + SETTLE_S;
    let r = |t| traj.sample(t);
    // PD laws at OMEGA and PID with a triple pole at OMEGA/1.5, scaled by diag M(q0).
    let m = nominal.mass_matrix(&q0).diagonal();
    let pd = PdGains::critically_damped(OMEGA)
        .expect("valid gains")
        .scaled(&m)
        .expect("valid gains");
    let pid = PidGains::critically_damped(OMEGA / 1.5)
        .expect("valid gains")
        .scaled(&m)
        .expect("valid gains");
    let ct = PdGains::critically_damped(OMEGA).expect("valid gains");
    let dual = DualLoopGains::uniform(DUAL_LOOP.0, DUAL_LOOP.1);
    let n = nominal.clone();
    vec![
        (
            "feed-forward",
            simulate(
                plant,
                InverseDynamicsFeedforward::new(n.clone()),
                model,
                r,
                &q0,
                d,
            ),
        ),
        (
            "PD + feed-forward",
            simulate(plant, PdFeedforward::new(n.clone(), pd), model, r, &q0, d),
        ),
        (
            "PD + gravity",
            simulate(plant, PdGravity::new(n.clone(), pd), model, r, &q0, d),
        ),
        (
            "PID + gravity",
            simulate(plant, PidGravity::new(n.clone(), pid), model, r, &q0, d),
        ),
        (
            "computed torque",
            simulate(plant, ComputedTorque::new(n.clone(), ct), model, r, &q0, d),
        ),
        (
            "backstepping",
            simulate(plant, Backstepping::new(n, dual), model, r, &q0, d),
        ),
    ]
}

/// The task-space laws along `traj` (full pose), each with its posture at `q0`.
fn task_runs<const N: usize>(
    nominal: &GenericModel<N>,
    plant: &GenericModel<N>,
    model: &Model,
    traj: &PoseTrajectory,
    q0: &SVector<f64, N>,
) -> Vec<(&'static str, Record<N>)> {
    let d = traj.duration() + SETTLE_S;
    let r = |t| traj.sample(t);
    // Task stiffness per unit task inertia, scaled by diag Λ(q0); postures as stiffnesses
    // scaled by diag M(q0) for the torque-level laws, per unit inertia for computed torque.
    let j = nominal.jacobian(q0);
    let m = nominal.mass_matrix(q0);
    let os = OperationalSpace::<6, N>::new(&m, &j, &DampedPseudoInverse::default())
        .expect("M positive definite");
    let lambda = os.inertia.diagonal();
    let unit = PdGains::critically_damped(POSTURE_OMEGA).expect("valid gains");
    let torque_posture = NullSpacePosture {
        q_rest: *q0,
        gains: unit.scaled(&m.diagonal()).expect("valid gains"),
    };
    let accel_posture = NullSpacePosture {
        q_rest: *q0,
        gains: unit,
    };
    let velocity_posture = VelocityPosture {
        q_rest: *q0,
        rate: SVector::repeat(POSTURE_OMEGA),
    };
    let pd = PdGains::<6>::critically_damped(OMEGA)
        .expect("valid gains")
        .scaled(&lambda)
        .expect("valid gains");
    let pid = PidGains::<6>::critically_damped(OMEGA / 1.5)
        .expect("valid gains")
        .scaled(&lambda)
        .expect("valid gains");
    let ct = PdGains::<6>::critically_damped(OMEGA).expect("valid gains");
    let n = nominal.clone();
    vec![
        (
            "task PD + gravity",
            simulate(
                plant,
                TaskPdGravity::new(n.clone(), pd, torque_posture.gains.kd)
                    .expect("valid gains")
                    .with_posture(torque_posture),
                model,
                r,
                q0,
                d,
            ),
        ),
        (
            "task PID + gravity",
            simulate(
                plant,
                TaskPidGravity::new(n.clone(), pid, torque_posture.gains.kd)
                    .expect("valid gains")
                    .with_posture(torque_posture),
                model,
                r,
                q0,
                d,
            ),
        ),
        (
            "task computed torque",
            simulate(
                plant,
                TaskComputedTorque::new(n.clone(), ct).with_posture(accel_posture),
                model,
                r,
                q0,
                d,
            ),
        ),
        (
            "operational space",
            simulate(
                plant,
                OperationalSpaceControl::new(n.clone(), ct).with_posture(torque_posture),
                model,
                r,
                q0,
                d,
            ),
        ),
        (
            "task backstepping",
            simulate(
                plant,
                TaskBackstepping::new(n, DualLoopGains::<6, N>::uniform(DUAL_LOOP.0, DUAL_LOOP.1))
                    .with_posture(velocity_posture),
                model,
                r,
                q0,
                d,
            ),
        ),
    ]
}

/// Prints RMS and max of error components `cols` for the nominal and the mismatched runs.
fn table<const N: usize>(
    unit: &str,
    cols: std::ops::Range<usize>,
    nominal: &[(&str, Record<N>)],
    heavy: &[(&str, Record<N>)],
) {
    println!(
        "{:<24} {:>11} {:>11} {:>13} {:>13}",
        format!("law ({unit})"),
        "RMS",
        "max",
        "RMS mismatch",
        "max mismatch"
    );
    println!("{}", "-".repeat(76));
    for ((name, a), (_, b)) in nominal.iter().zip(heavy) {
        println!(
            "{name:<24} {:>11.2e} {:>11.2e} {:>13.2e} {:>13.2e}",
            a.rms_error(cols.clone()),
            a.max_error(cols.clone()),
            b.rms_error(cols.clone()),
            b.max_error(cols.clone())
        );
    }
    println!();
}

fn run<const N: usize>(model: Model) {
    let tip = panda_tip(&model);
    let nominal = generic::<N>(model.clone(), tip);
    let heavy_model = match tip {
        Some(t) => model.with_payload(t, PAYLOAD_KG, [0.0; 3]),
        None => model.with_tip_payload(PAYLOAD_KG),
    }
    .expect("payload on an existing frame");
    let heavy = generic::<N>(heavy_model, tip);

    let q_a = panda_ready::<N>();
    let points = [
        q_a,
        q_a + arm_offset::<N>([0.5, 0.3, -0.3, 0.4, 0.3, -0.3, 0.5]),
        q_a + arm_offset::<N>([0.8, -0.1, 0.2, 0.7, -0.2, 0.2, -0.4]),
        q_a + arm_offset::<N>([0.2, 0.2, 0.0, 0.2, 0.0, 0.3, 0.0]),
    ];
    let via = ViaPoints::new(&points, &[1.2, 1.2, 1.2], Interpolation::Quintic)
        .expect("valid via points");
    let start = nominal.forward_kinematics(&q_a);
    let end = IsometryMatrix3::from_parts(
        Translation3::from(start.translation.vector + Vector3::new(0.08, 0.16, -0.08)),
        Rotation3::from_scaled_axis(Vector3::new(0.0, 0.3, 0.4)) * start.rotation,
    );
    let line = PoseTrajectory::new(&start, &end, 2.5).expect("valid duration");

    println!(
        "Panda ({N} joints), RK4 1 ms, control 1 kHz, effort limits on; all laws at {OMEGA} rad/s \
         (backstepping: outer {} and inner {} rad/s).",
        DUAL_LOOP.0, DUAL_LOOP.1
    );
    println!("Mismatch: a {PAYLOAD_KG} kg payload at the hand that the controllers do not know.\n");
    let joint = (
        joint_runs(&nominal, &nominal, &model, &via),
        joint_runs(&nominal, &heavy, &model, &via),
    );
    println!(
        "Joint space, via points ({:.1} s): arm joint error |q_d - q|",
        via.duration()
    );
    table("rad", 0..7, &joint.0, &joint.1);
    let task = (
        task_runs(&nominal, &nominal, &model, &line, &q_a),
        task_runs(&nominal, &heavy, &model, &line, &q_a),
    );
    println!("Task space, 20 cm line + 0.5 rad turn (2.5 s): position error |p_d - p|");
    table("m", 0..3, &task.0, &task.1);
    println!("Task space: orientation error |log(R_d R^T)|");
    table("rad", 3..6, &task.0, &task.1);
    println!(
        "Feed-forward has no feedback: the O(h) error of the 1 ms hold grows along the \
         gravity-unstable motion of the arm."
    );

    let path = output_path("compare_controllers.svg");
    let written = Comparison::new(&format!("Panda: every law at {OMEGA} rad/s, 1 kHz"))
        .panel(
            "joint space, perfect model",
            "|q_d - q| [rad]",
            0..7,
            &named(&joint.0),
        )
        .panel(
            &format!("joint space, unknown {PAYLOAD_KG} kg payload"),
            "|q_d - q| [rad]",
            0..7,
            &named(&joint.1),
        )
        .panel(
            "task space, perfect model",
            "|p_d - p| [m]",
            0..3,
            &named(&task.0),
        )
        .panel(
            &format!("task space, unknown {PAYLOAD_KG} kg payload"),
            "|p_d - p| [m]",
            0..3,
            &named(&task.1),
        )
        .write(&path);
    match written {
        Ok(()) => println!("plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

fn main() {
    let model = load_robot("panda.urdf");
    match model.dof() {
        9 => run::<9>(model),
        7 => run::<7>(model),
        n => eprintln!("error: expected the Panda with 7 or 9 joints, got {n}"),
    }
}
