//! The Slotine–Li adaptive law against computed torque on the UR5 (`robots/ur5.urdf`,
//! generic model) when both start from the same wrong parameters — half the description's
//! inertial parameters — and the plant carries a payload neither knows.
//!
//! The `adaptive` example prints both tracking errors and writes a plot; the crate's test
//! checks that the adaptive law ends far below computed torque.

use crate::load_robot;
use dynctl::control::{AdaptiveGains, ComputedTorque, Controller, PdGains, SlotineLi};
use dynctl::nalgebra::SVector;
use dynctl::sim::{PayloadExt, Simulator};
use dynctl::spatial::Inertia;
use dynctl::{BaseRegressorModel, GenericBaseModel, GenericModel, JointReference, Model, Record};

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

/// The adaptive law's estimate is logged every this many control steps (100 ms).
const LOG_EVERY: usize = 100;

/// The runs: computed torque, then the adaptive law.
pub struct Runs {
    /// Computed torque on the wrong parameters.
    pub computed_torque: Record<N>,
    /// The adaptive law from the same wrong parameters.
    pub adaptive: Record<N>,
    /// The adaptive law's final estimate against the plant's base parameters: the relative
    /// distance at the start and at the end.
    pub estimate_error: (f64, f64),
    /// The adaptive law's estimate `π̂_b(t)`, every [`LOG_EVERY`] steps.
    pub estimates: Vec<(f64, SVector<f64, B>)>,
    /// The plant's base parameters (the payload included): what `π̂_b` should approach.
    pub truth: SVector<f64, B>,
    /// The base parameters' names and the standard parameter each starts from (its index
    /// modulo 10: 0 a mass, 1–3 a first moment, 4–9 an inertia).
    pub names: Vec<(String, usize)>,
}

/// The unit of base parameter `index` (a standard parameter's index into π).
pub fn parameter_unit(index: usize) -> &'static str {
    match index % 10 {
        0 => "kg",
        1..=3 => "kg·m",
        _ => "kg·m²",
    }
}

/// A law logging the adaptive law's estimate every [`LOG_EVERY`] calls.
struct Logged<L> {
    law: L,
    calls: usize,
    log: Vec<(f64, SVector<f64, B>)>,
}

impl<R> Controller<N> for Logged<SlotineLi<R, N, B>>
where
    SlotineLi<R, N, B>: Controller<N, Reference = JointReference<N>>,
{
    type Reference = JointReference<N>;

    fn torque(
        &mut self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        reference: &JointReference<N>,
    ) -> SVector<f64, N> {
        if self.calls.is_multiple_of(LOG_EVERY) {
            self.log.push((t, *self.law.estimate()));
        }
        self.calls += 1;
        self.law.torque(t, q, qd, reference)
    }

    fn reset(&mut self) {
        self.law.reset();
    }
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
    let names = model
        .base_parameter_names()
        .iter()
        .zip(model.base_parameter_indices())
        .map(|(n, i)| (n.to_string(), i))
        .collect();
    let mut ad = Logged {
        law: SlotineLi::new(model, gains, start).expect("finite start"),
        calls: 0,
        log: Vec::new(),
    };
    let adaptive = simulate(&plant, &mut ad);
    let rel = |x: &SVector<f64, B>| (x - truth).norm() / truth.norm();
    Runs {
        computed_torque,
        adaptive,
        estimate_error: (rel(&start), rel(ad.law.estimate())),
        estimates: ad.log,
        truth,
        names,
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
