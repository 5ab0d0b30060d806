//! The lecture's planar 2R (Spong's two-link arm in a vertical plane, `robots/planar_2r.urdf`,
//! generated code) under the joint-space laws, and the claims the lecture makes about them,
//! each checked on the runs' own numbers:
//!
//! 1. open-loop feed-forward fails under gravity (a small initial error grows; without gravity
//!    it would not);
//! 2. PD + gravity compensation leaves a steady offset when the gravity model is wrong (an
//!    unknown payload), `K_p e = g − ĝ`;
//! 3. PID removes that offset;
//! 4. computed torque is exact on a perfect model: the error follows
//!    `e(t) = (e₀ + (ė₀ + ωe₀)t)e^{−ωt}`.
//!
//! The `lecture_2r` example prints the runs and the claims; the crate's test asserts every
//! claim.

use crate::load_robot;
use dynctl::control::{
    ComputedTorque, Controller, InverseDynamicsFeedforward, PdGains, PdGravity, PidGains,
    PidGravity,
};
use dynctl::nalgebra::Vector2;
use dynctl::sim::{ControlMode, PayloadExt, Simulator};
use dynctl::trajectory::{Polynomial, Trajectory};
use dynctl::{GenericModel, JointReference, Record, RobotModel};

dynctl::robot_model!("../robots/planar_2r.urdf", name = Planar2r, tip = "tool");

/// The payload at the tip that the controllers do not know (kg).
pub const PAYLOAD_KG: f64 = 0.2;
/// The closed-loop natural frequency of every law (rad/s).
pub const OMEGA: f64 = 10.0;
/// The initial error of the tracking runs (rad).
pub const INITIAL_ERROR: [f64; 2] = [0.02, -0.02];
/// Trajectory: a quintic from `Q_A` to `Q_B` (rad) in `MOTION_S`, then held.
pub const Q_A: [f64; 2] = [-0.5, 0.8];
/// The end of the motion (rad).
pub const Q_B: [f64; 2] = [0.9, -0.4];
/// Duration of the motion (s).
pub const MOTION_S: f64 = 2.0;
/// Simulated time of the runs on the perfect model (s).
pub const TRACKING_S: f64 = 3.0;
/// Simulated time of the payload runs (s; the integral needs longer to settle).
pub const PAYLOAD_S: f64 = 8.0;
/// "Grows": the final error at least this many times the initial one.
const GROWTH: f64 = 10.0;

/// A claim of the lecture, with the numbers that decide it.
#[derive(Clone, Debug)]
pub struct Claim {
    /// The claim and its evidence, one line.
    pub text: String,
    /// Whether the numbers bear it out.
    pub holds: bool,
}

/// The runs (law name, record) of both scenarios and the claims.
pub struct Lecture {
    /// Perfect model, started `INITIAL_ERROR` off the trajectory.
    pub perfect: Vec<(&'static str, Record<2>)>,
    /// The same, with the unknown payload on the plant.
    pub payload: Vec<(&'static str, Record<2>)>,
    /// The lecture's claims, checked.
    pub claims: Vec<Claim>,
}

fn trajectory() -> Polynomial<2> {
    let (a, b) = (Vector2::from(Q_A), Vector2::from(Q_B));
    Polynomial::quintic(&JointReference::hold(a), &JointReference::hold(b), MOTION_S)
        .expect("a positive duration")
}

/// Runs `law` on `plant` along the trajectory from `INITIAL_ERROR` off its start, the law
/// evaluated continuously (the lecture's continuous-time theory), RK4 at 1 ms.
fn run<P: RobotModel<2> + Clone, C: Controller<2, Reference = JointReference<2>>>(
    plant: &P,
    mut law: C,
    duration: f64,
) -> Record<2> {
    let traj = trajectory();
    let q0 = traj.sample(0.0).pos - Vector2::from(INITIAL_ERROR);
    Simulator::new(plant.clone(), 1e-3)
        .with_control(ControlMode::Continuous)
        .run(
            &mut law,
            |t| traj.sample(t),
            &q0,
            &Vector2::zeros(),
            duration,
        )
        .expect("valid settings")
}

/// The final error vector of a record.
fn final_error(rec: &Record<2>) -> Vector2<f64> {
    Vector2::from_column_slice(rec.error(rec.len() - 1))
}

/// Runs both scenarios and checks the claims.
pub fn lecture() -> Lecture {
    let model = load_robot("planar_2r.urdf");
    let heavy = GenericModel::<2>::new(
        model
            .with_payload("tool", PAYLOAD_KG, [0.0; 3])
            .expect("the tool frame"),
        Some("tool"),
    )
    .expect("a 2-joint model");
    let m = Planar2r.mass_matrix(&Vector2::from(Q_B)).diagonal();
    let pd = PdGains::critically_damped(OMEGA)
        .expect("valid gains")
        .scaled(&m)
        .expect("valid gains");
    let pid = PidGains::critically_damped(OMEGA / 1.5)
        .expect("valid gains")
        .scaled(&m)
        .expect("valid gains");
    let ct = PdGains::critically_damped(OMEGA).expect("valid gains");
    let perfect = vec![
        (
            "feed-forward",
            run(
                &Planar2r,
                InverseDynamicsFeedforward::new(Planar2r),
                TRACKING_S,
            ),
        ),
        (
            "PD + gravity",
            run(&Planar2r, PdGravity::new(Planar2r, pd), TRACKING_S),
        ),
        (
            "PID + gravity",
            run(&Planar2r, PidGravity::new(Planar2r, pid), TRACKING_S),
        ),
        (
            "computed torque",
            run(&Planar2r, ComputedTorque::new(Planar2r, ct), TRACKING_S),
        ),
    ];
    let payload = vec![
        (
            "feed-forward",
            run(&heavy, InverseDynamicsFeedforward::new(Planar2r), PAYLOAD_S),
        ),
        (
            "PD + gravity",
            run(&heavy, PdGravity::new(Planar2r, pd), PAYLOAD_S),
        ),
        (
            "PID + gravity",
            run(&heavy, PidGravity::new(Planar2r, pid), PAYLOAD_S),
        ),
        (
            "computed torque",
            run(&heavy, ComputedTorque::new(Planar2r, ct), PAYLOAD_S),
        ),
    ];
    let claims = vec![
        feedforward_claim(&model, &perfect[0].1),
        offset_claim(&heavy, &payload[1].1, &pd),
        pid_claim(&payload[1].1, &payload[2].1),
        computed_torque_claim(&perfect[3].1, &ct),
    ];
    Lecture {
        perfect,
        payload,
        claims,
    }
}

/// Claim 1: feed-forward's error grows under gravity, and not without it.
fn feedforward_claim(model: &dynctl::Model, rec: &Record<2>) -> Claim {
    let e0 = Vector2::from(INITIAL_ERROR).norm();
    let growth = rec.final_error(0..2) / e0;
    let mut weightless = model.clone();
    weightless.gravity = [0.0; 3];
    let flat = GenericModel::<2>::new(weightless, Some("tool")).expect("a 2-joint model");
    let flat_rec = run(
        &flat,
        InverseDynamicsFeedforward::new(flat.clone()),
        TRACKING_S,
    );
    let flat_growth = flat_rec.final_error(0..2) / e0;
    Claim {
        text: format!(
            "feed-forward fails under gravity: the {e0:.3} rad initial error grows {growth:.0}x \
             (without gravity {flat_growth:.1}x)"
        ),
        holds: growth > GROWTH && flat_growth < GROWTH,
    }
}

/// Claim 2: PD + g settles at `K_p e = g(q) − ĝ(q)` with the payload.
fn offset_claim(heavy: &GenericModel<2>, rec: &Record<2>, gains: &PdGains<2>) -> Claim {
    let q = rec.q.last().expect("samples");
    let predicted = (heavy.gravity(q) - Planar2r.gravity(q)).component_div(&gains.kp);
    let e = final_error(rec);
    let rel = (e - predicted).norm() / predicted.norm();
    Claim {
        text: format!(
            "PD + gravity leaves an offset under a {PAYLOAD_KG} kg unknown payload: {:.4} rad, \
             K_p^-1 (g - g_model) predicts {:.4} rad ({:.1e} apart)",
            e.norm(),
            predicted.norm(),
            rel
        ),
        holds: e.norm() > 0.01 && rel < 0.02,
    }
}

/// Claim 3: PID removes the offset PD leaves.
fn pid_claim(pd: &Record<2>, pid: &Record<2>) -> Claim {
    let (a, b) = (pd.final_error(0..2), pid.final_error(0..2));
    Claim {
        text: format!("PID removes it: final error {b:.1e} rad (PD + gravity {a:.1e} rad)"),
        holds: b < 1e-5 && b < 1e-3 * a,
    }
}

/// Claim 4: computed torque's error is `(e₀ + (ė₀ + ωe₀)t)e^{−ωt}` on the perfect model.
fn computed_torque_claim(rec: &Record<2>, gains: &PdGains<2>) -> Claim {
    let e0 = Vector2::from(INITIAL_ERROR);
    let mut worst: f64 = 0.0;
    for k in 0..rec.len() {
        let t = rec.t[k];
        for i in 0..2 {
            let w = gains.kd[i] / 2.0;
            let theory = e0[i] * (1.0 + w * t) * (-w * t).exp();
            worst = worst.max((rec.error(k)[i] - theory).abs());
        }
    }
    Claim {
        text: format!(
            "computed torque is exact: the error follows (e0 + w e0 t) exp(-w t) to {worst:.1e} rad"
        ),
        holds: worst < 1e-6,
    }
}
