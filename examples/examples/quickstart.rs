//! Quickstart: the Panda (arm joints moving, fingers held) tracks a quintic joint trajectory
//! under computed torque, simulated with RK4 at 1 kHz; prints the RMS and maximum tracking
//! error and writes an SVG plot of the errors and torques.
//!
//! Both the controller's model and the simulated plant are the closed-form code that
//! `robot_model!` generates from `robots/panda.urdf` at compile time.
//!
//! `cargo run --release -p dynctl-examples --example quickstart [plot.svg]`

use dynctl_examples::{arm_offset, load_robot, output_path, panda_ready};
use dynctl_runtime::control::{ComputedTorque, PdGains, Saturated};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::sim::{plot, Simulator};
use dynctl_runtime::trajectory::{Polynomial, Trajectory};
use dynctl_runtime::{JointReference, Model, RobotModel};

dynctl_macros::robot_model!("../robots/panda.urdf", name = Panda, tip = "panda_hand_tcp");

fn run<const N: usize, R: RobotModel<N> + Clone>(robot: R, model: Model) {
    let q_a = panda_ready::<N>();
    let q_b = q_a + arm_offset::<N>([0.6, 0.3, -0.4, 0.5, 0.4, -0.3, 0.8]);
    let traj = Polynomial::quintic(&JointReference::hold(q_a), &JointReference::hold(q_b), 2.0)
        .expect("valid duration");
    // Computed torque, critically damped at 20 rad/s, within the Panda's effort limits.
    let ct = ComputedTorque::new(
        robot.clone(),
        PdGains::critically_damped(20.0).expect("valid gains"),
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
    let figure = plot::Figure::new("Panda: computed torque tracking a quintic (20 rad/s)")
        .with_effort_limits(&limits);
    match figure.write(&rec, &path) {
        Ok(()) => println!("  plot written to {}", path.display()),
        Err(e) => eprintln!("error: {e}"),
    }
}

fn main() {
    let model = load_robot("panda.urdf");
    run::<{ Panda::DOF }, _>(Panda, model);
}
