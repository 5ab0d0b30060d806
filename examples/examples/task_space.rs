//! Task-space computed torque on the Panda: the tool moves 20 cm along a Cartesian line while
//! turning 0.5 rad, quintic time scaling; the redundant joints (the seventh and the fingers)
//! are held near the ready posture in the null space. Prints position and orientation
//! errors and writes an SVG plot.
//!
//! `cargo run --release -p dynctl-examples --example task_space [plot.svg]`

use dynctl::control::{NullSpacePosture, PdGains, Saturated, TaskComputedTorque};
use dynctl::nalgebra::{IsometryMatrix3, Rotation3, SVector, Translation3, Vector3};
use dynctl::sim::{plot, Simulator};
use dynctl::trajectory::{PoseTrajectory, Trajectory};
use dynctl::{Model, RobotModel};
use dynctl_examples::{generic, load_robot, output_path, panda_ready, panda_tip};

fn run<const N: usize>(model: Model) {
    let tip = panda_tip(&model);
    let robot = generic::<N>(model.clone(), tip);
    let q0 = panda_ready::<N>();
    let start = robot.forward_kinematics(&q0);
    let turn = Rotation3::from_scaled_axis(Vector3::new(0.0, 0.3, 0.4)); // 0.5 rad
    let end = IsometryMatrix3::from_parts(
        Translation3::from(start.translation.vector + Vector3::new(0.08, 0.16, -0.08)),
        turn * start.rotation,
    );
    let traj = PoseTrajectory::new(&start, &end, 2.5).expect("valid duration");
    let posture = NullSpacePosture {
        q_rest: q0,
        gains: PdGains::critically_damped(5.0).expect("valid gains"),
    };
    let ct = TaskComputedTorque::new(
        robot.clone(),
        PdGains::<6>::critically_damped(20.0).expect("valid gains"),
    )
    .with_posture(posture);
    let mut controller =
        Saturated::from_effort_limits(ct, &robot, &model).expect("the model's effort limits");
    let limits = *controller.limit();
    // Start with the tool 1 cm off the path.
    let mut q_start = q0;
    q_start[0] += 0.02;
    let rec = Simulator::new(robot, 1e-3)
        .run(
            &mut controller,
            |t| traj.sample(t),
            &q_start,
            &SVector::zeros(),
            3.5,
        )
        .expect("valid settings");
    println!("Panda ({N} joints), task-space computed torque, 20 cm line + 0.5 rad turn in 2.5 s:");
    println!(
        "  position     RMS {:.3e} m    max {:.3e} m    final {:.3e} m",
        rec.rms_error(0..3),
        rec.max_error(0..3),
        rec.final_error(0..3)
    );
    println!(
        "  orientation  RMS {:.3e} rad  max {:.3e} rad  final {:.3e} rad",
        rec.rms_error(3..6),
        rec.max_error(3..6),
        rec.final_error(3..6)
    );
    println!(
        "  largest joint motion off the ready posture at the end: {:.3} rad",
        (rec.q.last().expect("samples") - q0).amax()
    );
    let path = output_path("task_space.svg");
    let figure = plot::Figure::new("Panda: task-space computed torque, 20 cm line + 0.5 rad turn")
        .with_caption(
            "Idealised: the plant is the controller's own generic model (no model error, noise \
             or delay), RK4 at 1 kHz, efforts saturated at the URDF limits.\nTask gains \
             critically damped at ω = 20 rad/s (K_p = ω², K_d = 2ω), null-space posture at \
             5 rad/s; start 0.02 rad off on panda_joint1.",
        )
        .with_joint_kinds(&model)
        .with_effort_limits(&limits);
    match figure.write(&rec, &path) {
        Ok(()) => println!("  plot written to {}", path.display()),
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
