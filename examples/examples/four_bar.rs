//! A closed kinematic loop: the planar four-bar of `robots/four_bar.urdf` (a tree of three
//! revolute joints, crank, coupler and rocker) whose loop is closed by a 3D constraint between
//! the frames `coupler_tip` and `rocker_tip`, simulated through its constrained forward
//! dynamics (`constraint_dynamics` with Baumgarte stabilisation, semi-implicit Euler) and
//! driven by computed torque on its one independent joint, the crank.
//!
//! The law works on the loop's reduced dynamics: with `G` the null space of the closure's
//! Jacobian (`Jc G = 0`, `G₀ = 1`, so `q̇ = G θ̇` for the crank angle θ) and `w` the
//! acceleration the closure requires at `θ̈ = 0` (`Jc w = −γ`, `w₀ = 0`), `q̈ = G θ̈ + w`, and
//! premultiplying `M q̈ + n = S τ + Jcᵀ λ` by `Gᵀ` removes `λ`:
//! `τ = Gᵀ (M (G a + w) + n)` with `a = θ̈_d + K_d (θ̇_d − θ̇) + K_p (θ_d − θ)`. The law
//! holds its torque over each 1 ms step, so what error remains (below 1e-3 rad) is the
//! first-order step's, and the closure drifts by the step's error too, which Baumgarte keeps
//! from accumulating.
//!
//! `cargo run --release -p dynctl-examples --example four_bar`

use dynctl::constraints::{constraint_dynamics, Baumgarte, ConstraintSet, ContactType};
use dynctl::constraints::{ProximalSettings, ReferenceFrame, RigidConstraintModel};
use dynctl::nalgebra::{Matrix2, SVector, Vector2, Vector3};
use dynctl::{FrameId, FramesDynamicsTerms, FramesModel};

dynctl::robot_model!(
    "../robots/four_bar.urdf",
    name = FourBar,
    frames = ["coupler_tip", "rocker_tip"]
);

/// Simulation step and duration (s).
const DT: f64 = 1e-3;
const DURATION: f64 = 4.0;
/// The crank's reference: `θ_d = THETA0 + AMPLITUDE sin(2π FREQUENCY t)` (rad, Hz).
const THETA0: f64 = 0.7;
const AMPLITUDE: f64 = 1.0;
const FREQUENCY: f64 = 0.5;
/// Computed-torque gains, critically damped at 10 rad/s.
const KP: f64 = 100.0;
const KD: f64 = 20.0;
/// Baumgarte gains of the closure in the plant (critically damped at 100 rad/s).
const BAUMGARTE_KP: f64 = 1e4;
const BAUMGARTE_KD: f64 = 200.0;
/// The proximal solve: the planar loop's out-of-plane row is redundant.
const MU: f64 = 1e-8;
/// How often the example prints (s).
const PRINT_EVERY: f64 = 0.5;

type Terms = FramesDynamicsTerms<f64, 3, 2>;

/// The closure's distance `‖p_coupler_tip − p_rocker_tip‖` (m).
fn gap(q: &SVector<f64, 3>) -> f64 {
    let [a, b] = FrameId::<2>::all().map(|f| FourBar.frame_pose(f, q).translation.vector);
    (a - b).norm()
}

/// A closed configuration with the crank at `crank` (Newton on the closure's x and z rows,
/// from the branch with the coupler and rocker up).
fn closed(crank: f64) -> Result<SVector<f64, 3>, dynctl::Error> {
    let mut q = SVector::<f64, 3>::new(crank, -2.0, -2.1);
    let [tip1, tip2] = FrameId::<2>::all();
    for _ in 0..50 {
        let d: Vector3<f64> = FourBar.frame_pose(tip1, &q).translation.vector
            - FourBar.frame_pose(tip2, &q).translation.vector;
        let j = FourBar.frame_jacobian(tip1, &q) - FourBar.frame_jacobian(tip2, &q);
        let a = Matrix2::new(j[(0, 1)], j[(0, 2)], j[(2, 1)], j[(2, 2)]);
        let inv = a.try_inverse().ok_or_else(|| {
            dynctl::Error::new(dynctl::ErrorKind::Constraint, "the loop is singular")
        })?;
        let step = inv * Vector2::new(d.x, d.z);
        q[1] -= step[0];
        q[2] -= step[1];
    }
    Ok(q)
}

/// `G` (the closure's null space with `G₀ = 1`) and `w` (`Jc w = −γ`, `w₀ = 0`) from the x and
/// z rows of the closure at the state of `terms`.
fn reduced(set: &ConstraintSet<2, 3>, terms: &Terms, v: &SVector<f64, 3>) -> [SVector<f64, 3>; 2] {
    let kin = set.kinematics(terms, v);
    let (j, gamma) = (kin.jacobian, kin.drift);
    let a = Matrix2::new(j[(0, 1)], j[(0, 2)], j[(2, 1)], j[(2, 2)]);
    let inv = a.try_inverse().unwrap_or_else(Matrix2::zeros);
    let g = inv * Vector2::new(-j[(0, 0)], -j[(2, 0)]);
    let w = inv * Vector2::new(-gamma[0], -gamma[2]);
    [
        SVector::from([1.0, g.x, g.y]),
        SVector::from([0.0, w.x, w.y]),
    ]
}

/// The reference `(θ_d, θ̇_d, θ̈_d)` at `t`.
fn reference(t: f64) -> [f64; 3] {
    let w = 2.0 * std::f64::consts::PI * FREQUENCY;
    let (s, c) = (w * t).sin_cos();
    [
        THETA0 + AMPLITUDE * s,
        AMPLITUDE * w * c,
        -AMPLITUDE * w * w * s,
    ]
}

fn main() -> Result<(), dynctl::Error> {
    let frames = FrameId::<2>::all();
    let closure = |gains: Option<Baumgarte>| {
        let c = RigidConstraintModel::between(
            ContactType::Contact3D,
            frames[0],
            frames[1],
            ReferenceFrame::Local,
        );
        ConstraintSet::<2, 3>::new([match gains {
            Some(g) => c.with_baumgarte(g),
            None => c,
        }])
    };
    let plant_loop = closure(Some(Baumgarte::new(BAUMGARTE_KP, BAUMGARTE_KD)?))?;
    let model_loop = closure(None)?;
    let settings = ProximalSettings::new(MU, 100, 1e-10)?;
    // Start on the reference: closed at θ_d(0), moving with θ̇_d(0) along the loop (q̇ = G θ̇).
    let mut q = closed(THETA0)?;
    let at_rest = SVector::<f64, 3>::zeros();
    let [g0, _] = reduced(
        &model_loop,
        &FourBar.frames_dynamics_terms(&q, &at_rest),
        &at_rest,
    );
    let mut v = g0 * reference(0.0)[1];
    let steps = (DURATION / DT).round() as usize;
    let every = (PRINT_EVERY / DT).round() as usize;
    let (mut sum_sq, mut worst_error, mut worst_gap) = (0.0, 0.0_f64, 0.0_f64);
    println!("four-bar: crank tracked by computed torque, the loop closed by a constraint");
    println!("     t (s)   θ_d (rad)   θ (rad)   error (rad)   τ (N·m)   drift (m)   |λ| (N)");
    for k in 0..=steps {
        let t = k as f64 * DT;
        let terms = FourBar.frames_dynamics_terms(&q, &v);
        let [g, w] = reduced(&model_loop, &terms, &v);
        let [pos, vel, acc] = reference(t);
        let a = acc + KD * (vel - v[0]) + KP * (pos - q[0]);
        let tau = g.dot(&(terms.mass_matrix * (g * a + w) + terms.nonlinear_effects));
        let out = constraint_dynamics(
            &terms,
            &v,
            &SVector::from([tau, 0.0, 0.0]),
            &plant_loop,
            &settings,
        )?;
        let (error, drift) = (pos - q[0], gap(&q));
        sum_sq += error * error;
        worst_error = worst_error.max(error.abs());
        worst_gap = worst_gap.max(drift);
        if k % every == 0 {
            println!(
                "{t:10.2} {pos:11.4} {:9.4} {error:13.2e} {tau:9.3} {drift:11.2e} {:9.3}",
                q[0],
                out.lambda.norm()
            );
        }
        v += out.qdd * DT;
        q += v * DT;
    }
    let rms = (sum_sq / (steps + 1) as f64).sqrt();
    println!(
        "four_bar: crank RMS error {rms:.2e} rad, max error {worst_error:.2e} rad, max constraint drift {worst_gap:.2e} m over {DURATION} s"
    );
    Ok(())
}
