//! Every joint-space law on one trajectory of the Panda (via points, piecewise quintic), with
//! a perfect model and with a 1.5 kg payload at the hand that the controllers do not know.
//! Prints a table of RMS and maximum tracking errors.
//!
//! `cargo run --release -p dynctl-examples --example compare_controllers`

use dynctl_examples::{arm_offset, generic, load_robot, mass_diagonal, panda_ready, panda_tip};
use dynctl_runtime::control::{
    ComputedTorque, Controller, InverseDynamicsFeedforward, PdGains, PdGravity, PidGains,
    PidGravity, Saturated,
};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::sim::{PayloadExt, Simulator};
use dynctl_runtime::trajectory::{Interpolation, Trajectory, ViaPoints};
use dynctl_runtime::{GenericModel, JointReference, Model};

const PAYLOAD_KG: f64 = 1.5;

/// (RMS, max) error of the arm joints (the first 7; the fingers are only held) of
/// `controller` on `plant` along `traj`.
fn evaluate<const N: usize, C>(
    plant: &GenericModel<N>,
    mut controller: C,
    traj: &ViaPoints<N>,
) -> (f64, f64)
where
    C: Controller<N, Reference = JointReference<N>>,
{
    let sim = Simulator::new(plant.clone(), 1e-3);
    let q0 = traj.sample(0.0).pos;
    let rec = sim
        .run(
            &mut controller,
            |t| traj.sample(t),
            &q0,
            &SVector::zeros(),
            traj.duration() + 1.0,
        )
        .expect("valid settings");
    (rec.rms_error(0..7), rec.max_error(0..7))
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
    let traj = ViaPoints::new(&points, &[1.2, 1.2, 1.2], Interpolation::Quintic)
        .expect("valid via points");

    // Gains: PD at ω and PID with a triple pole at ω/1.5, both scaled by diag M(q_a);
    // computed torque at ω. Every law within the Panda's effort limits.
    let m = mass_diagonal(&nominal, &q_a);
    let omega = 20.0;
    let sat = |c| Saturated::from_effort_limits(c, &nominal, &model).expect("effort limits");
    let pd = PdGains::critically_damped(omega).scaled(&m);
    let pid = PidGains::critically_damped(omega / 1.5).scaled(&m);
    let ct = PdGains::critically_damped(omega);
    type Eval<'a, const N: usize> = Box<dyn Fn(&GenericModel<N>) -> (f64, f64) + 'a>;
    let rows: [(&str, Eval<N>); 4] = [
        (
            "inverse-dynamics feed-forward",
            Box::new(|p| {
                let law = InverseDynamicsFeedforward::new(nominal.clone());
                evaluate(
                    p,
                    Saturated::from_effort_limits(law, &nominal, &model).expect("effort limits"),
                    &traj,
                )
            }),
        ),
        (
            "PD + gravity",
            Box::new(|p| evaluate(p, sat(PdGravity::new(nominal.clone(), pd)), &traj)),
        ),
        (
            "PID + gravity",
            Box::new(|p| {
                let law = PidGravity::new(nominal.clone(), pid);
                evaluate(
                    p,
                    Saturated::from_effort_limits(law, &nominal, &model).expect("effort limits"),
                    &traj,
                )
            }),
        ),
        (
            "computed torque",
            Box::new(|p| {
                let law = ComputedTorque::new(nominal.clone(), ct);
                evaluate(
                    p,
                    Saturated::from_effort_limits(law, &nominal, &model).expect("effort limits"),
                    &traj,
                )
            }),
        ),
    ];
    println!(
        "Panda ({N} joints), via-point trajectory ({:.1} s), RK4 1 ms, control 1 kHz, effort limits on.",
        traj.duration()
    );
    println!(
        "Arm joint tracking error |q_d - q| (rad); mismatch: a {PAYLOAD_KG} kg payload at the hand"
    );
    println!("that the controllers do not know.\n");
    println!(
        "{:<30} {:>11} {:>11} {:>13} {:>13}",
        "law", "RMS", "max", "RMS mismatch", "max mismatch"
    );
    println!("{}", "-".repeat(82));
    for (name, eval) in &rows {
        let (rms, max) = eval(&nominal);
        let (rms_h, max_h) = eval(&heavy);
        println!("{name:<30} {rms:>11.2e} {max:>11.2e} {rms_h:>13.2e} {max_h:>13.2e}");
    }
    println!(
        "\nGains: PD {omega} rad/s and PID {:.1} rad/s (triple pole) scaled by diag M(q_a); \
         computed torque {omega} rad/s.",
        omega / 1.5
    );
    println!(
        "Feed-forward has no feedback: the O(h) error of the 1 ms hold grows along the \
         gravity-unstable motion of the arm."
    );
}

fn main() {
    let model = load_robot("panda.urdf");
    match model.dof() {
        9 => run::<9>(model),
        7 => run::<7>(model),
        n => eprintln!("error: expected the Panda with 7 or 9 joints, got {n}"),
    }
}
