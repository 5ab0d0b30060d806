//! A UR5 tracks a quintic under computed torque within its effort limits, simulated at 1 kHz
//! with the controller's own model as the plant (idealised: no model error, no noise).
use dynctl::control::{ComputedTorque, PdGains, Saturated};
use dynctl::nalgebra::SVector;
use dynctl::sim::{plot::Figure, Simulator};
use dynctl::trajectory::{Polynomial, Trajectory};
use dynctl::JointReference;

// Closed-form code for this robot, generated at compile time (path relative to Cargo.toml).
dynctl::robot_model!("../robots/ur5.urdf", name = Ur5, tip = "tool0");

fn main() -> Result<(), dynctl::Error> {
    let start = SVector::<f64, 6>::from([0.0, -1.2, 1.5, -1.9, -1.6, 0.0]);
    let goal = start + SVector::from([0.8, 0.4, -0.5, 0.6, 0.3, -0.7]);
    let hold = JointReference::hold;
    let desired = Polynomial::quintic(&hold(start), &hold(goal), 2.0)?;
    // τ = M(q)(q̈_d + K_d ė + K_p e) + n(q, q̇), critically damped at 20 rad/s, clamped to the
    // UR5's effort limits (N·m, in the order of Ur5::JOINT_NAMES).
    let law = ComputedTorque::new(Ur5, PdGains::critically_damped(20.0));
    let limits = SVector::from([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]);
    let mut controller = Saturated::new(law, limits)?;
    let q0 = start + SVector::from([0.0, 0.05, 0.0, 0.0, 0.0, 0.0]); // 0.05 rad off
    let sim = Simulator::new(Ur5, 1e-3);
    let at_rest = SVector::zeros();
    let record = sim.run(&mut controller, |t| desired.sample(t), &q0, &at_rest, 3.0)?;
    let (rms, late) = (record.rms_error(0..6), record.max_error_after(1.0, 0..6));
    println!("RMS tracking error {rms:.2e} rad, after 1 s at most {late:.2e} rad");
    Figure::new("UR5, computed torque, plant = model (idealised)")
        .with_effort_limits(&limits)
        .write(&record, "target/own_crate.svg")
}
