//! The Slotine–Li adaptive law against computed torque on the UR5 (`robots/ur5.urdf`,
//! generic model) when both start from the same wrong parameters — half the description's
//! inertial parameters — and the plant carries a payload neither knows.
//!
//! The `adaptive` example prints both tracking errors and writes a plot; the crate's test
//! checks that the adaptive law ends far below computed torque.

use crate::load_robot;
use dynctl_runtime::control::{AdaptiveGains, ComputedTorque, Controller, PdGains, SlotineLi};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::sim::{PayloadExt, Simulator};
use dynctl_runtime::spatial::Inertia;
use dynctl_runtime::{
    BaseRegressorModel, GenericBaseModel, GenericModel, JointReference, Model, Record,
};

/// The UR5's joints and base parameters.
const N: usize = 6;
const B: usize = 36;

/// The controllers' parameters: this fraction of the description's.
pub const WRONG: f64 = 0.5;
/// The payload at the tool that only the plant has (kg).
pub const PAYLOAD_KG: f64 = 2.0;
/// Simulated time (s) and the final window the errors are compared over (s).
pub const DURATION_S: f64 = 40.0;
/// The final window.
pub const WINDOW_S: f64 = 5.0;
/// Computed torque's natural frequency (rad/s).
const OMEGA: f64 = 10.0;
/// The adaptive law: `Λ` (1/s) and `K_D` per joint (N·m·s/rad): the UR5's inertia at home
/// (0.89, 2.2, 0.73, 0.019, 0.0038, 1.3e-4 kg·m²) times a rate of 50 /s, so that the sampled
/// loop stays stable on the light wrist.
const LAMBDA: f64 = 5.0;
const KD: [f64; N] = [45.0, 110.0, 36.0, 0.95, 0.19, 0.0066];
/// The adaptation gain of base parameter b: `Γ_b = GAMMA · (|π_b| + GAMMA_FLOOR)²`, the
/// nominal value's own scale (a uniform Γ moves the wrist's 1e-4 kg·m² parameters by as much
/// as the 10 kg ones).
const GAMMA: f64 = 50.0;
const GAMMA_FLOOR: f64 = 1e-3;

/// Two sines per joint about the UR5's home configuration (rad): persistent excitation.
pub fn reference(t: f64) -> JointReference<N> {
    const HOME: [f64; N] = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];
    let f = |i: usize| {
        let (a, w) = (0.5, 0.8 + 0.23 * i as f64);
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.1 * w * t).sin_cos();
        let w2 = 2.1 * w;
        (
            HOME[i] + a * s1 + 0.4 * a * s2,
            a * w * c1 + 0.4 * a * w2 * c2,
            -a * w * w * s1 - 0.4 * a * w2 * w2 * s2,
        )
    };
    JointReference {
        pos: SVector::from_fn(|i, _| f(i).0),
        vel: SVector::from_fn(|i, _| f(i).1),
        acc: SVector::from_fn(|i, _| f(i).2),
    }
}

/// `model` with every inertial parameter multiplied by `factor`.
fn scaled(model: &Model, factor: f64) -> Model {
    let mut m = model.clone();
    for j in &mut m.joints {
        let p = j.inertia.to_parameters().map(|x| x * factor);
        j.inertia = Inertia::from_parameters(&p);
    }
    m
}

/// The runs: computed torque, then the adaptive law.
pub struct Runs {
    /// Computed torque on the wrong parameters.
    pub computed_torque: Record<N>,
    /// The adaptive law from the same wrong parameters.
    pub adaptive: Record<N>,
    /// The adaptive law's final estimate against the plant's base parameters: the relative
    /// distance at the start and at the end.
    pub estimate_error: (f64, f64),
}

fn simulate<C: Controller<N, Reference = JointReference<N>>>(
    plant: &GenericModel<N>,
    law: &mut C,
) -> Record<N> {
    let r0 = reference(0.0);
    Simulator::new(plant.clone(), 1e-3)
        .run(law, reference, &r0.pos, &r0.vel, DURATION_S)
        .expect("valid settings")
}

/// Runs both laws (deterministic).
pub fn run() -> Runs {
    let nominal = load_robot("ur5.urdf");
    let heavy = nominal.with_tip_payload(PAYLOAD_KG).expect("a tool frame");
    let plant = GenericModel::<N>::new(heavy, Some("tool0")).expect("the UR5");
    let wrong = GenericModel::<N>::new(scaled(&nominal, WRONG), Some("tool0")).expect("the UR5");
    let mut ct = ComputedTorque::new(
        wrong,
        PdGains::critically_damped(OMEGA).expect("valid gains"),
    );
    let computed_torque = simulate(&plant, &mut ct);
    // The regressor depends on the kinematics only; the plant's own base parameters are the
    // truth the estimate should approach.
    let model: GenericBaseModel<N, B> = GenericModel::<N>::new(nominal, Some("tool0"))
        .expect("the UR5")
        .with_base_parameters()
        .expect("B = 36");
    let truth: SVector<f64, B> = plant
        .clone()
        .with_base_parameters::<B>()
        .expect("B")
        .base_parameters();
    let start = model.base_parameters() * WRONG;
    let gamma = model
        .base_parameters()
        .map(|p| GAMMA * (p.abs() + GAMMA_FLOOR).powi(2));
    let gains =
        AdaptiveGains::new(SVector::repeat(LAMBDA), SVector::from(KD), gamma).expect("valid gains");
    let mut ad = SlotineLi::new(model, gains, start).expect("finite start");
    let adaptive = simulate(&plant, &mut ad);
    let rel = |x: &SVector<f64, B>| (x - truth).norm() / truth.norm();
    Runs {
        computed_torque,
        adaptive,
        estimate_error: (rel(&start), rel(ad.estimate())),
    }
}

/// The RMS joint error norm over the final window (rad).
pub fn final_rms(rec: &Record<N>) -> f64 {
    let from = DURATION_S - WINDOW_S;
    let e: Vec<f64> = (0..rec.len())
        .filter(|&k| rec.t[k] >= from)
        .map(|k| rec.error_norm(k, 0..N).powi(2))
        .collect();
    (e.iter().sum::<f64>() / e.len().max(1) as f64).sqrt()
}
