//! The `lqr` example's computation: an infinite-horizon discrete LQR that balances the planar
//! 2R arm (`robots/planar_2r.urdf`, generated with its derivatives) upright from an offset,
//! simulated with the nonlinear generated plant.
//!
//! The arm is linearised at the upright equilibrium `q* = (π/2, 0)`, `q̇* = 0`, `τ* = g(q*) = 0`
//! by the generated `forward_dynamics_derivatives`, discretised by zero-order hold at the
//! control period, and the gain comes from the discrete Riccati equation
//! ([`dynctl::control::lqr`]).

use dynctl::control::{lqr, Lqr, LqrGain};
use dynctl::linearization::{linearize, Discrete};
use dynctl::nalgebra::{Complex, SMatrix, SVector, Vector2};
use dynctl::sim::Simulator;
use dynctl::{JointReference, Record, RobotModel};
use std::f64::consts::FRAC_PI_2;

dynctl::robot_model!(
    "../robots/planar_2r.urdf",
    name = Planar2r,
    tip = "tool",
    derivatives = true
);

/// Control period (s): the ZOH step and the controller's rate.
pub const PERIOD: f64 = 0.01;
/// Plant integration step (s).
pub const SIM_STEP: f64 = 1e-3;
/// Simulated time (s).
pub const DURATION: f64 = 4.0;
/// Start: this far from upright (rad), shoulder and elbow.
pub const OFFSET: [f64; 2] = [0.2, -0.3];
/// State cost: angles weighted 50 (rad⁻²), velocities 1 ((rad/s)⁻²).
pub const STATE_WEIGHTS: [f64; 4] = [50.0, 50.0, 1.0, 1.0];
/// Input cost: 1 (N·m)⁻² per joint.
pub const INPUT_WEIGHT: f64 = 1.0;
/// Settled: the joint error stays below this fraction of the initial offset's norm.
pub const SETTLING_FRACTION: f64 = 0.02;

/// What the example computes.
pub struct Balance {
    /// The upright equilibrium.
    pub upright: Vector2<f64>,
    /// The discretised linearisation at it.
    pub system: Discrete<f64, 2, 4>,
    /// The LQR solution.
    pub solution: LqrGain<2, 4>,
    /// Eigenvalues of the open-loop `A_d`.
    pub open_loop: Vec<Complex<f64>>,
    /// Eigenvalues of the closed-loop `A_d − B_d K`.
    pub closed_loop: Vec<Complex<f64>>,
    /// The nonlinear simulation from the offset.
    pub record: Record<2>,
    /// The first time after which the error stays below [`SETTLING_FRACTION`] of the offset.
    pub settling_time: Option<f64>,
}

/// Linearises, solves the LQR and simulates.
///
/// # Panics
/// Only on a defect of the example (the upright arm is stabilisable and the settings valid).
pub fn balance() -> Balance {
    let robot = Planar2r;
    let upright = Vector2::new(FRAC_PI_2, 0.0);
    let zero = Vector2::zeros();
    let tau_eq = robot.gravity(&upright);
    let system = linearize::<f64, 2, 4, _>(&robot, &upright, &zero, &tau_eq).zoh(PERIOD);
    let q = SMatrix::from_diagonal(&SVector::from(STATE_WEIGHTS));
    let r = SMatrix::<f64, 2, 2>::identity() * INPUT_WEIGHT;
    let solution = lqr(&system, &q, &r).expect("the upright 2R arm is stabilisable");
    let eig = |m: SMatrix<f64, 4, 4>| m.complex_eigenvalues().iter().copied().collect();
    let open_loop = eig(system.a);
    let closed_loop = eig(system.a - system.b * solution.k);
    let mut law = Lqr::<2, 4>::new(solution.k, tau_eq);
    let reference = JointReference::hold(upright);
    let start = upright + Vector2::from(OFFSET);
    let record = Simulator::new(robot, SIM_STEP)
        .with_control_period(PERIOD)
        .run(&mut law, |_| reference, &start, &zero, DURATION)
        .expect("valid simulation settings");
    let bound = SETTLING_FRACTION * Vector2::from(OFFSET).norm();
    let settling_time = settling(&record, bound);
    Balance {
        upright,
        system,
        solution,
        open_loop,
        closed_loop,
        record,
        settling_time,
    }
}

/// The first sample time after which every joint error norm stays below `bound`.
fn settling(record: &Record<2>, bound: f64) -> Option<f64> {
    let last_out = (0..record.len())
        .rev()
        .find(|&k| record.error_norm(k, 0..2) >= bound);
    match last_out {
        None => record.t.first().copied(),
        Some(k) => record.t.get(k + 1).copied(),
    }
}
