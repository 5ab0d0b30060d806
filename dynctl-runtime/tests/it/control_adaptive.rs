//! The Slotine–Li adaptive law: it learns what computed torque with the same wrong parameters
//! cannot, its Lyapunov function decreases as the proof says, and the estimates stay bounded.

use crate::control_support;

use control_support::{arm6, robot_2r};
use dynctl_runtime::control::{AdaptiveGains, ComputedTorque, Controller, PdGains, SlotineLi};
use dynctl_runtime::friction::{Coulomb, JointFriction};
use dynctl_runtime::nalgebra::{SVector, Vector2};
use dynctl_runtime::sim::Simulator;
use dynctl_runtime::spatial::Inertia;
use dynctl_runtime::{
    Actuator, BaseRegressorModel, GenericBaseModel, GenericModel, JointReference, Model,
};
use dynctl_runtime::{Record, RobotModel};

/// The wrong parameters of the tests: every inertial parameter at this fraction of the truth.
const WRONG: f64 = 0.5;

/// An adaptation gain so small that the estimate does not move over a run.
const FROZEN: f64 = 1e-12;

/// `model` with every body's inertial parameters multiplied by `factor` (still physical).
fn scaled(model: &Model, factor: f64) -> Model {
    let mut m = model.clone();
    for j in &mut m.joints {
        let p = j.inertia.to_parameters().map(|x| x * factor);
        j.inertia = Inertia::from_parameters(&p);
    }
    m
}

/// A persistently exciting reference: two sines per joint (rad).
fn sines<const N: usize>(t: f64) -> JointReference<N> {
    let f = |i: usize, d: usize| {
        let (a, w) = (0.4, 1.0 + 0.37 * i as f64);
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.3 * w * t).sin_cos();
        let b = 0.5 * a;
        match d {
            0 => 0.3 + a * s1 + b * s2,
            1 => a * w * c1 + b * 2.3 * w * c2,
            _ => -a * w * w * s1 - b * (2.3 * w) * (2.3 * w) * s2,
        }
    };
    JointReference {
        pos: SVector::from_fn(|i, _| f(i, 0)),
        vel: SVector::from_fn(|i, _| f(i, 1)),
        acc: SVector::from_fn(|i, _| f(i, 2)),
    }
}

fn base_2r() -> GenericBaseModel<2, 6> {
    robot_2r().with_base_parameters::<6>().unwrap()
}

fn gains_2r(gamma: f64) -> AdaptiveGains<2, 6> {
    AdaptiveGains::new(
        Vector2::new(5.0, 5.0),
        Vector2::new(20.0, 5.0),
        SVector::repeat(gamma),
    )
    .unwrap()
}

/// The RMS of the joint error norm over the samples with `t ≥ from`.
fn rms_after<const N: usize>(rec: &Record<N>, from: f64) -> f64 {
    rms_between(rec, from, f64::INFINITY)
}

/// The RMS of the joint error norm over the samples with `from ≤ t < to`.
fn rms_between<const N: usize>(rec: &Record<N>, from: f64, to: f64) -> f64 {
    let ks: Vec<usize> = (0..rec.len())
        .filter(|&k| rec.t[k] >= from && rec.t[k] < to)
        .collect();
    let sum: f64 = ks.iter().map(|&k| rec.error_norm(k, 0..N).powi(2)).sum();
    (sum / ks.len() as f64).sqrt()
}

#[test]
fn adaptive_learns_what_computed_torque_with_the_same_wrong_parameters_misses() {
    let plant = base_2r();
    let wrong = GenericModel::<2>::new(scaled(plant.model(), WRONG), Some("tip")).unwrap();
    let sim = Simulator::new(plant.clone(), 1e-3);
    let q0 = sines::<2>(0.0).pos;
    let v0 = sines::<2>(0.0).vel;
    let duration = 30.0;
    let mut ct = ComputedTorque::new(wrong, PdGains::critically_damped(5.0).unwrap());
    let ct_rec = sim.run(&mut ct, sines, &q0, &v0, duration).unwrap();
    let pi0 = plant.base_parameters() * WRONG;
    let mut ad = SlotineLi::new(plant.clone(), gains_2r(5.0), pi0).unwrap();
    let ad_rec = sim.run(&mut ad, sines, &q0, &v0, duration).unwrap();
    let (ct_err, ad_err) = (rms_after(&ct_rec, 25.0), rms_after(&ad_rec, 25.0));
    eprintln!("last 5 s RMS error: computed torque {ct_err:.3e}, adaptive {ad_err:.3e}");
    eprintln!(
        "estimate {:?} true {:?}",
        ad.estimate(),
        plant.base_parameters()
    );
    // The adaptive law tracks within a small bound; computed torque keeps its error (the
    // README's figures: 7e-4 rad RMS against 0.7 rad).
    assert!(ad_err < 8e-4, "adaptive error {ad_err}");
    assert!(ct_err > 0.65, "computed torque error {ct_err}");
    assert!(
        ct_err > 10.0 * ad_err,
        "computed torque {ct_err} vs adaptive {ad_err}"
    );
    // And the adaptive error shrinks over the run (it is learning, not just high gain).
    // The same law without adaptation (Γ ≈ 0, π̂ frozen at the wrong values) keeps an error:
    // the adaptation, not the feedback K_D s, removes it.
    let mut frozen = SlotineLi::new(plant.clone(), gains_2r(FROZEN), pi0).unwrap();
    let frozen_err = rms_after(
        &sim.run(&mut frozen, sines, &q0, &v0, duration).unwrap(),
        25.0,
    );
    eprintln!("frozen estimate {frozen_err:.3e}");
    assert!(
        ad_err < 0.2 * frozen_err,
        "frozen {frozen_err}, adaptive {ad_err}"
    );
}

/// What a run of [`lyapunov_run`] saw.
struct LyapunovRun {
    /// `V` at every control instant.
    v: Vec<f64>,
    /// `∫ sᵀ K_D s dt` up to every control instant (rectangles).
    dissipated: Vec<f64>,
    /// The largest `|π̃_k| / √(2 γ_k V₀)` over the run and the parameters (≤ 1 by the proof).
    worst_estimate_ratio: f64,
    /// Whether the projection was active at some instant.
    projected: bool,
}

/// Runs the adaptive law on its own model (the plant) from `offset` off the reference and
/// `WRONG` times the true base parameters, recording `V = ½ sᵀMs + ½ π̃ᵀΓ⁻¹π̃`.
fn lyapunov_run<const N: usize, const B: usize>(
    plant: &GenericBaseModel<N, B>,
    gains: AdaptiveGains<N, B>,
    bounds: Option<(SVector<f64, B>, SVector<f64, B>)>,
    friction: Option<(JointFriction<N>, [f64; 3])>,
    offset: f64,
    duration: f64,
) -> LyapunovRun {
    let truth = plant.base_parameters();
    let mut law = SlotineLi::new(plant.clone(), gains, truth * WRONG).unwrap();
    if let Some((lo, hi)) = bounds {
        law = law.with_bounds(lo, hi).unwrap();
    }
    let h = 1e-3;
    let mut sim = Simulator::new(plant.clone(), h);
    if let Some((f, gamma)) = friction {
        // The plant has `f`; the law starts from no friction at all.
        sim = sim.with_friction(f.actuators, f.coulomb).unwrap();
        let none = JointFriction::new([Actuator::default(); N], f.coulomb).unwrap();
        law = law.with_friction_adaptation(none, gamma).unwrap();
    }
    let (mut q, mut qd) = (sines::<N>(0.0).pos.add_scalar(offset), sines::<N>(0.0).vel);
    let mut run = LyapunovRun {
        v: Vec::new(),
        dissipated: Vec::new(),
        worst_estimate_ratio: 0.0,
        projected: false,
    };
    let mut dissipated = 0.0;
    let steps = (duration / h).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * h;
        let r = sines::<N>(t);
        let tau = law.torque(t, &q, &qd, &r);
        let (_, _, s) = law.reference(&q, &qd, &r);
        let err = law.estimate() - truth;
        if let Some((lo, hi)) = &bounds {
            let inside = (0..B).all(|b| (lo[b]..=hi[b]).contains(&law.estimate()[b]));
            assert!(inside, "estimate {:?} left the box", law.estimate());
            run.projected |= (0..B).any(|b| [lo[b], hi[b]].contains(&law.estimate()[b]));
        }
        let kinetic = 0.5 * (s.transpose() * plant.mass_matrix(&q) * s)[0];
        let mut v = kinetic + 0.5 * err.component_div(&gains.gamma).dot(&err);
        if let (Some((f, gamma)), Some(est)) = (&friction, law.friction_estimate()) {
            for (a, e) in f.actuators.iter().zip(&est.actuators) {
                let d = [
                    e.viscous - a.viscous,
                    e.coulomb - a.coulomb,
                    e.offset - a.offset,
                ];
                v += (0..3).map(|k| 0.5 * d[k] * d[k] / gamma[k]).sum::<f64>();
            }
        }
        run.v.push(v);
        run.dissipated.push(dissipated);
        let v0 = run.v[0];
        for b in 0..B {
            let ratio = err[b].abs() / (2.0 * gains.gamma[b] * v0).sqrt();
            run.worst_estimate_ratio = run.worst_estimate_ratio.max(ratio);
        }
        dissipated += h * s.dot(&gains.kd.component_mul(&s));
        (q, qd) = sim.step(t, &q, &qd, &tau);
    }
    run
}

fn check_lyapunov(run: &LyapunovRun, what: &str) {
    let v0 = run.v[0];
    let rise = run
        .v
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let last = run.v.len() - 1;
    let (drop, dissipated) = (v0 - run.v[last], run.dissipated[last]);
    eprintln!(
        "{what}: V₀ {v0:.4e}, V_T {:.4e}, largest rise per step {rise:.2e}, V₀ − V_T {drop:.4e} \
         vs ∫sᵀK_D s {dissipated:.4e}, worst |π̃|/√(2γV₀) {:.4}",
        run.v[last], run.worst_estimate_ratio
    );
    // V does not increase (to integration error: the per-step rise of the sampled law).
    assert!(
        rise < RISE_TOL * v0,
        "{what}: V rose by {rise:.3e} in one step"
    );
    // It decreases by what K_D dissipates, V̇ = −sᵀK_D s; the projection only removes more.
    let excess = if run.projected {
        (dissipated - drop).max(0.0)
    } else {
        (drop - dissipated).abs()
    };
    assert!(
        excess < DISSIPATION_TOL * dissipated,
        "{what}: V fell by {drop:.4e}, K_D dissipated {dissipated:.4e}"
    );
    assert!(
        drop > 0.25 * v0,
        "{what}: V fell only from {v0:.3e} by {drop:.3e}"
    );
    // Bounded estimates: ½ π̃ᵀΓ⁻¹π̃ ≤ V ≤ V₀.
    assert!(run.worst_estimate_ratio <= 1.0 + DISSIPATION_TOL);
}

/// The largest rise of V in one 1 ms step, relative to V₀: the sampled law and RK4 perturb
/// V̇ = −sᵀK_D s by O(h).
const RISE_TOL: f64 = 1e-6;
/// Relative agreement of V's fall with the dissipation integral (rectangles, O(h)).
const DISSIPATION_TOL: f64 = 0.01;

#[test]
fn lyapunov_function_decreases_by_the_dissipation_2r() {
    let run = lyapunov_run(&base_2r(), gains_2r(5.0), None, None, 0.1, 10.0);
    check_lyapunov(&run, "2R");
}

#[test]
fn lyapunov_function_decreases_by_the_dissipation_6dof() {
    let plant = GenericModel::<6>::new(arm6(), Some("tool"))
        .unwrap()
        .with_base_parameters::<36>()
        .unwrap();
    let gains = AdaptiveGains::new(
        SVector::repeat(4.0),
        SVector::from([8.0, 8.0, 4.0, 1.0, 0.5, 0.5]),
        SVector::repeat(0.5),
    )
    .unwrap();
    let run = lyapunov_run(&plant, gains, None, None, 0.05, 5.0);
    check_lyapunov(&run, "6-DoF");
}

#[test]
fn projection_keeps_the_estimates_in_their_box_and_v_decreasing() {
    let plant = base_2r();
    let truth = plant.base_parameters();
    // A box around the truth (it must contain it) that the free estimates leave: the MZ
    // parameters, zero in truth, drift by more than 0.02 without it.
    let width = truth.abs() * 0.6 + SVector::repeat(0.02);
    let bounds = (truth - width, truth + width);
    let run = lyapunov_run(&plant, gains_2r(5.0), Some(bounds), None, 0.1, 30.0);
    assert!(run.projected, "the box never constrained the estimates");
    check_lyapunov(&run, "2R, box");
    let free = lyapunov_run(&plant, gains_2r(5.0), None, None, 0.1, 30.0);
    let last = run.v.len() - 1;
    eprintln!(
        "V_T with the box {:.4e}, without {:.4e}",
        run.v[last], free.v[last]
    );
}

#[test]
fn bad_gains_bounds_and_states_are_errors_not_panics() {
    let plant = base_2r();
    let g = gains_2r(1.0);
    let nan = SVector::<f64, 6>::repeat(f64::NAN);
    assert!(SlotineLi::new(plant.clone(), g, nan).is_err());
    let pi = plant.base_parameters();
    let law = SlotineLi::new(plant.clone(), g, pi).unwrap();
    assert!(law
        .clone()
        .with_bounds(pi, pi - SVector::repeat(1.0))
        .is_err());
    assert!(law
        .clone()
        .with_bounds(
            pi * 2.0 + SVector::repeat(1.0),
            pi * 3.0 + SVector::repeat(2.0)
        )
        .is_err());
    assert!(AdaptiveGains::<2, 6>::new(Vector2::new(-1.0, 1.0), g.kd, g.gamma).is_err());
    assert!(
        AdaptiveGains::<2, 6>::new(g.lambda, Vector2::new(f64::INFINITY, 1.0), g.gamma).is_err()
    );
    // Λ = 0 (s → 0 no longer implies e → 0) and K_D = 0 (V̇ = 0) are errors naming the gain.
    let e = AdaptiveGains::<2, 6>::new(Vector2::new(1.0, 0.0), g.kd, g.gamma).unwrap_err();
    assert!(e.to_string().contains("Λ of axis 1"), "{e}");
    let e = AdaptiveGains::<2, 6>::new(g.lambda, Vector2::zeros(), g.gamma).unwrap_err();
    assert!(e.to_string().contains("K_D of axis 0"), "{e}");
    let none = JointFriction::new([Actuator::default(); 2], Coulomb::Sign).unwrap();
    assert!(law
        .clone()
        .with_friction_adaptation(none, [0.0, 1.0, 1.0])
        .is_err());
    assert!(law
        .clone()
        .with_friction_adaptation(none, [1.0, f64::NAN, 1.0])
        .is_err());
    let mut f = law
        .clone()
        .with_friction_adaptation(none, [1.0; 3])
        .unwrap();
    let r = sines::<2>(0.0);
    f.torque(0.0, &r.pos, &r.vel, &r);
    f.torque(1e-3, &(r.pos * 0.9), &r.vel, &r);
    assert_ne!(f.friction_estimate(), Some(&none));
    f.reset();
    assert_eq!(f.friction_estimate(), Some(&none));
    // A NaN state gives NaN efforts but leaves the estimate as it was.
    let mut law = law;
    let r = sines::<2>(0.0);
    law.torque(0.0, &r.pos, &r.vel, &r);
    let bad = Vector2::new(f64::NAN, 0.0);
    let _ = law.torque(1e-3, &bad, &r.vel, &r);
    assert_eq!(law.estimate(), &pi);
    // reset returns to the initial estimate.
    let _ = law.torque(2e-3, &(r.pos * 1.1), &r.vel, &r);
    assert_ne!(law.estimate(), &pi);
    law.reset();
    assert_eq!(law.estimate(), &pi);
}

#[test]
fn lyapunov_function_with_adapted_friction_decreases_by_the_dissipation() {
    let a = |viscous, coulomb, offset| Actuator {
        armature: 0.0,
        viscous,
        coulomb,
        offset,
    };
    // The plant's friction; the law starts from none and adapts it.
    let plant_friction = JointFriction::new(
        [a(0.8, 0.5, 0.3), a(0.3, 0.2, -0.15)],
        Coulomb::Smooth { velocity: 0.05 },
    )
    .unwrap();
    let run = lyapunov_run(
        &base_2r(),
        gains_2r(5.0),
        None,
        Some((plant_friction, [2.0, 2.0, 2.0])),
        0.1,
        10.0,
    );
    check_lyapunov(&run, "2R, adapted friction");
}
