//! Quickstart: the Panda (arm joints moving, fingers held) tracks a quintic joint trajectory
//! under computed torque, simulated with RK4 at 1 kHz; prints the RMS and maximum tracking
//! error and writes an SVG plot (per joint: position against the desired one, tracking error,
//! effort against its limit; the four joints of largest error).
//!
//! Both the controller's model and the simulated plant are the closed-form code that
//! `robot_model!` generates from `robots/panda.urdf` at compile time.
//!
//! `cargo run --release -p dynctl-examples --example quickstart [plot.svg]`

use dynctl::control::{ComputedTorque, PdGains, Saturated};
use dynctl::nalgebra::SVector;
use dynctl::sim::{plot, Simulator};
use dynctl::trajectory::{Polynomial, Trajectory};
use dynctl::{JointReference, Model, RobotModel};
use dynctl_examples::{arm_offset, load_robot, output_path, panda_ready};

dynctl::robot_model!("../robots/panda.urdf", name = Panda, tip = "panda_hand_tcp");

/// Computed torque's natural frequency (rad/s): `K_p = ω²`, `K_d = 2ω`.
const OMEGA: f64 = 20.0;
/// The plot shows this many joints, those of largest tracking error.
const SHOWN_JOINTS: usize = 4;
/// What the plot's run idealises and what its gains mean.
const CAPTION: &str = "Idealised: the simulated plant is the controller's own model (no model \
     error, friction, noise or delay); RK4 at 1 kHz, efforts saturated at the URDF limits.\n\
     τ = M(q) (q̈_d + K_d ė + K_p e) + n(q, q̇), K_p = ω², K_d = 2ω: each joint's error is a \
     critically damped 2nd-order system with time constant 1/ω = 50 ms.\n\
     Start 0.05 rad off on panda_joint2; the 4 of 9 joints with the largest error are shown.";

fn run<const N: usize, R: RobotModel<N> + Clone>(robot: R, model: Model) {
    let q_a = panda_ready::<N>();
    let q_b = q_a + arm_offset::<N>([0.6, 0.3, -0.4, 0.5, 0.4, -0.3, 0.8]);
    let traj = Polynomial::quintic(&JointReference::hold(q_a), &JointReference::hold(q_b), 2.0)
        .expect("valid duration");
    // Computed torque, critically damped at OMEGA, within the Panda's effort limits.
    let ct = ComputedTorque::new(
        robot.clone(),
        PdGains::critically_damped(OMEGA).expect("valid gains"),
    );
    let mut controller =
        Saturated::from_effort_limits(ct, &robot, &model).expect("the model's effort limits");
    let limits = *controller.limit();
    let sim = Simulator::new(robot, 1e-3);
    // Start 0.05 rad off on the shoulder joint.
    let q0 = q_a + arm_offset::<N>([0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let rec = sim
        .run(
            &mut controller,
            |t| traj.sample(t),
            &q0,
            &SVector::zeros(),
            3.0,
        )
        .expect("valid settings");
    println!(
        "Panda ({N} joints, tip `{}`, generated closed-form dynamics), computed torque, quintic over 2 s:",
        Panda::TIP
    );
    println!("  RMS tracking error  {:.3e} rad", rec.rms_error(0..N));
    println!("  max tracking error  {:.3e} rad", rec.max_error(0..N));
    println!(
        "  error after 1 s     {:.3e} rad",
        rec.max_error_after(1.0, 0..N)
    );
    println!("  final error         {:.3e} rad", rec.final_error(0..N));
    let path = output_path("quickstart.svg");
    let title = format!(
        "Panda, computed torque (ω = {OMEGA} rad/s) tracking a 2 s quintic: ideal plant = model"
    );
    let figure = plot::Figure::new(&title)
        .with_caption(CAPTION)
        .with_joint_kinds(&model)
        .with_effort_limits(&limits)
        .with_worst_joints(SHOWN_JOINTS);
    match figure.write(&rec, &path) {
        Ok(()) => println!("  plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

fn main() {
    let model = load_robot("panda.urdf");
    run::<{ Panda::DOF }, _>(Panda, model);
}
