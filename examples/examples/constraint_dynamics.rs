//! Solo12 standing on its four point feet: the joint efforts that hold it still
//! (`contact_inverse_dynamics`), the contact forces and the acceleration under those efforts
//! plus a push (`constraint_dynamics`, Pinocchio's `constraintDynamics`), and a touchdown
//! (`impulse_dynamics`). The model is the closed-form code `robot_model!` generates.
//!
//! `cargo run --release -p dynctl-examples --example constraint_dynamics`

use dynctl::constraints::{constraint_frame, Actuation, Baumgarte};
use dynctl::nalgebra::SVector;
use dynctl::{constraint_dynamics, contact_inverse_dynamics, impulse_dynamics};
use dynctl::{ConstraintSet, ContactType, FloatingFramesModel, FloatingModel, ProximalSettings};
use dynctl::{ReferenceFrame, RigidConstraintModel};

dynctl::robot_model!(
    "../robots/solo12.urdf",
    name = Solo,
    floating_base = true,
    frames = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]
);

/// The legs' standing angles (rad): hip abduction, hip flexion, knee, front and hind.
const FRONT: [f64; 3] = [0.0, 0.8, -1.6];
const HIND: [f64; 3] = [0.0, -0.8, 1.6];
/// Baumgarte gains holding the feet where they stand (critically damped at 20 rad/s).
const KP: f64 = 400.0;
const KD: f64 = 40.0;

fn main() -> Result<(), dynctl::Error> {
    let mut q = Solo.neutral();
    for (leg, angles) in [("FL", FRONT), ("FR", FRONT), ("HL", HIND), ("HR", HIND)] {
        for (joint, angle) in ["HAA", "HFE", "KFE"].iter().zip(angles) {
            let i = Solo
                .joint_index(&format!("{leg}_{joint}"))
                .expect("a Solo12 joint");
            q[7 + i] = angle;
        }
    }
    let v = SVector::<f64, { Solo::NV }>::zeros();
    let terms = Solo.frames_dynamics_terms(&q, &v);
    // Each foot a 3D point contact in world-aligned axes, held where it stands.
    let gains = Baumgarte::new(KP, KD)?;
    let mut feet = Vec::new();
    for (k, name) in Solo.frame_names().iter().enumerate() {
        let frame = constraint_frame(Solo.frame_names(), name)?;
        let c = RigidConstraintModel::to_world(
            ContactType::Contact3D,
            frame,
            ReferenceFrame::LocalWorldAligned,
        );
        feet.push(c.anchored_at(terms.poses[k]).with_baumgarte(gains));
    }
    let feet = ConstraintSet::<4, 12>::new(feet)?;

    // The efforts that hold it still (q̈ = 0), the base unactuated, least joint effort.
    let stand = contact_inverse_dynamics(
        &terms,
        &v,
        &SVector::zeros(),
        &feet,
        Actuation::UnactuatedBase,
    )?;
    let lift: f64 = (0..4).map(|k| stand.lambda[3 * k + 2]).sum();
    println!(
        "standing: foot forces up {:.2?} N (sum {lift:.2} N = m g)",
        [2, 5, 8, 11].map(|r| stand.lambda[r])
    );
    println!(
        "          joint efforts {:.3?} N m",
        &stand.tau.as_slice()[6..]
    );

    // Those efforts under constraint_dynamics: the robot stays (q̈ = 0) on the same forces.
    let exact = ProximalSettings::default();
    let held = constraint_dynamics(&terms, &v, &stand.tau, &feet, &exact)?;
    println!(
        "held:     |q̈| = {:.1e}, |λ − λ_stand| = {:.1e}",
        held.qdd.norm(),
        (held.lambda - stand.lambda).norm()
    );

    // A push on the front knees: the feet stay, the body moves, the forces shift.
    let mut push = stand.tau;
    for leg in ["FL", "FR"] {
        push[6 + Solo.joint_index(&format!("{leg}_KFE")).expect("a joint")] += 0.5;
    }
    let pushed = constraint_dynamics(&terms, &v, &push, &feet, &exact)?;
    println!(
        "pushed:   base acceleration {:.3?}, foot forces up {:.2?} N",
        &pushed.qdd.as_slice()[..6],
        [2, 5, 8, 11].map(|r| pushed.lambda[r])
    );

    // A touchdown at 0.5 m/s downwards, plastic (restitution 0): the feet stop at once.
    let mut fall = v;
    fall[2] = -0.5;
    let touchdown = impulse_dynamics(&terms, &fall, &feet, 0.0, &exact)?;
    println!(
        "touchdown: base velocity after {:.3?}, impulses up {:.3?} N s",
        &touchdown.v_after.as_slice()[..6],
        [2, 5, 8, 11].map(|r| touchdown.impulse[r])
    );
    Ok(())
}
