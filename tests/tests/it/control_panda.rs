//! The operational-space law on the redundant Panda (generated code, 9 joints with the
//! fingers, full-pose task of the hand's TCP): the position error follows the designed
//! critically damped law exactly, the orientation error to first order, with or without the
//! null-space posture — which moves the redundant joints towards its rest configuration.

use crate::robots::Panda;
use dynctl_runtime::control::{task_error, NullSpacePosture, OperationalSpaceControl, PdGains};
use dynctl_runtime::nalgebra::{IsometryMatrix3, SVector, Vector3};
use dynctl_runtime::sim::{ControlMode, Simulator};
use dynctl_runtime::trajectory::{PoseTrajectory, Trajectory};
use dynctl_runtime::{Record, RobotModel};

const N: usize = Panda::DOF;

/// `(e₀ + (ė₀ + ωe₀)t) e^{−ωt}`.
fn critically_damped(e0: f64, ed0: f64, w: f64, t: f64) -> f64 {
    (e0 + (ed0 + w * e0) * t) * (-w * t).exp()
}

/// The largest deviation of error components `cols` from the critically damped law.
fn deviation(
    rec: &Record<N>,
    e0: &[f64],
    ed0: &[f64],
    w: f64,
    cols: std::ops::Range<usize>,
) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..rec.len() {
        for i in cols.clone() {
            let e = critically_damped(e0[i], ed0[i], w, rec.t[k]);
            worst = worst.max((rec.error(k)[i] - e).abs());
        }
    }
    worst
}

#[test]
fn panda_operational_space_rate_with_moving_posture() {
    assert_eq!(N, 9, "the Panda with its two finger joints");
    let arm = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let q0 = SVector::<f64, N>::from_fn(|i, _| if i < 7 { arm[i] } else { 0.02 });
    let start = Panda.forward_kinematics(&q0);
    // The trajectory starts 2 cm and 0.05 rad off the tip and moves 12 cm, turning 0.3 rad.
    let offset = IsometryMatrix3::new(
        Vector3::new(0.02, -0.01, 0.01),
        Vector3::new(0.0, 0.05, 0.0),
    );
    let end =
        IsometryMatrix3::new(Vector3::new(0.05, 0.1, -0.05), Vector3::new(0.2, 0.0, 0.22)) * start;
    let traj = PoseTrajectory::new(&(offset * start), &end, 2.0).unwrap();
    let r0 = traj.sample(0.0);
    let e0 = task_error(&r0, &start);
    let ed0 = [0.0; 6]; // the trajectory and the arm start at rest
    let w = 10.0;
    let gains = PdGains::<6>::critically_damped(w).unwrap();
    let q_rest = q0 + SVector::from([0.5, 0.0, -0.5, 0.0, 0.4, 0.0, -0.4, 0.01, 0.01]);
    let posture = NullSpacePosture {
        q_rest,
        gains: PdGains::critically_damped(4.0)
            .unwrap()
            .scaled(&Panda.mass_matrix(&q0).diagonal())
            .unwrap(),
    };
    let sim = Simulator::new(Panda, 1e-3).with_control(ControlMode::Continuous);
    let mut plain = OperationalSpaceControl::new(Panda, gains);
    let a = sim
        .run(&mut plain, |t| traj.sample(t), &q0, &SVector::zeros(), 2.5)
        .unwrap();
    let mut with = OperationalSpaceControl::new(Panda, gains).with_posture(posture);
    let b = sim
        .run(&mut with, |t| traj.sample(t), &q0, &SVector::zeros(), 2.5)
        .unwrap();
    let eo = e0.fixed_rows::<3>(3).norm();
    for (name, rec) in [("no posture", &a), ("posture", &b)] {
        let dp = deviation(rec, e0.as_slice(), &ed0, w, 0..3);
        let d_o = deviation(rec, e0.as_slice(), &ed0, w, 3..6);
        eprintln!("Panda OSC, {name}: deviation from e(t): position {dp:e} m, orientation {d_o:e} rad (of {eo:.3})");
        assert!(dp < 1e-6, "{name}: {dp:e}");
        assert!(d_o < 0.05 * eo, "{name}: {d_o:e}");
    }
    assert!(a.error_norm(0, 0..3) > 0.02);
    // The posture moved the arm and lowered its potential; without it the self-motion the
    // task excites is undamped (the documented reason to give a redundant arm a posture).
    let moved = (b.q.last().unwrap() - q0).norm();
    let drift = a.qd.last().unwrap().norm();
    let potential = |q: &SVector<f64, N>| {
        let e = q_rest - q;
        e.dot(&posture.gains.kp.component_mul(&e))
    };
    eprintln!(
        "posture: joints moved {moved:.3} rad, potential {:.3} -> {:.3}; \
         without it the self-motion is at {drift:.3} rad/s at the end",
        potential(&q0),
        potential(b.q.last().unwrap())
    );
    assert!(moved > 0.1, "{moved}");
    assert!(potential(b.q.last().unwrap()) < 0.5 * potential(&q0));
}
