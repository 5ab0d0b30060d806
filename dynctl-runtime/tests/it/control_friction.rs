//! Friction compensation in the model-based laws: with friction in the plant, the
//! compensating version removes the offset (PD + gravity) or the tracking error (computed
//! torque, PD + feed-forward, adaptive) the plain one keeps.

use crate::control_support;

use control_support::{planar_2r, plant_friction};
use dynctl_runtime::control::{
    AdaptiveGains, ComputedTorque, Controller, PdFeedforward, PdGains, PdGravity, SlotineLi,
};
use dynctl_runtime::friction::JointFriction;
use dynctl_runtime::nalgebra::{SVector, Vector2};
use dynctl_runtime::sim::{ControlMode, Simulator};
use dynctl_runtime::{Actuator, BaseRegressorModel, GenericModel, JointReference, Record};

fn robot() -> GenericModel<2> {
    GenericModel::new(planar_2r(), Some("tip")).unwrap()
}

fn plant_sim() -> Simulator<GenericModel<2>, 2> {
    let f = plant_friction();
    Simulator::new(robot(), 1e-3)
        .with_friction(f.actuators, f.coulomb)
        .unwrap()
        .with_control(ControlMode::Continuous)
}

fn sines(t: f64) -> JointReference<2> {
    let (w1, w2) = (1.3, 2.1);
    JointReference {
        pos: Vector2::new(0.4 * (w1 * t).sin(), 0.3 + 0.5 * (w2 * t).sin()),
        vel: Vector2::new(0.4 * w1 * (w1 * t).cos(), 0.5 * w2 * (w2 * t).cos()),
        acc: Vector2::new(
            -0.4 * w1 * w1 * (w1 * t).sin(),
            -0.5 * w2 * w2 * (w2 * t).sin(),
        ),
    }
}

fn track<C: Controller<2, Reference = JointReference<2>>>(mut law: C, duration: f64) -> Record<2> {
    let r0 = sines(0.0);
    plant_sim()
        .run(&mut law, sines, &r0.pos, &r0.vel, duration)
        .unwrap()
}

#[test]
fn pd_gravity_with_compensation_removes_the_friction_offset() {
    let gains = PdGains::critically_damped(6.0).unwrap();
    let set = JointReference::hold(Vector2::new(0.5, -0.3));
    let run = |law: &mut PdGravity<GenericModel<2>, 2>| {
        let rec = plant_sim()
            .run(
                law,
                |_| set,
                &Vector2::new(0.3, 0.0),
                &Vector2::zeros(),
                15.0,
            )
            .unwrap();
        SVector::<f64, 2>::from_column_slice(rec.error(rec.len() - 1))
    };
    let plain = run(&mut PdGravity::new(robot(), gains));
    let compensated =
        run(&mut PdGravity::new(robot(), gains).with_friction_compensation(plant_friction()));
    // At rest the smooth Coulomb and the viscous terms vanish: K_p e = τ_o.
    let offsets = Vector2::new(0.3, -0.15);
    let predicted = offsets.component_div(&gains.kp);
    eprintln!("offset {plain:?}, predicted {predicted:?}, compensated {compensated:?}");
    assert!((plain - predicted).norm() < 1e-3 * predicted.norm());
    assert!(compensated.norm() < 1e-6, "{compensated:?}");
}

#[test]
fn computed_torque_with_compensation_is_exact_again() {
    let gains = PdGains::critically_damped(8.0).unwrap();
    let plain = track(ComputedTorque::new(robot(), gains), 6.0);
    let comp = track(
        ComputedTorque::new(robot(), gains).with_friction_compensation(plant_friction()),
        6.0,
    );
    let (p, c) = (plain.max_error(0..2), comp.max_error(0..2));
    eprintln!("computed torque max error: plain {p:.3e}, compensated {c:.3e}");
    // The same friction model at the measured velocity cancels the plant's exactly: the
    // closed loop is ë + K_d ė + K_p e = 0 from e = 0 again (integration error only).
    // The README's figures: 0.18 rad → 2e-12.
    assert!(c < 1e-11 && p > 0.15, "plain {p}, compensated {c}");
}

#[test]
fn pd_feedforward_with_compensation_tracks_better() {
    let gains = PdGains::critically_damped(8.0)
        .unwrap()
        .scaled(&Vector2::new(2.0, 0.3))
        .unwrap();
    let plain = track(PdFeedforward::new(robot(), gains), 6.0);
    let comp = track(
        PdFeedforward::new(robot(), gains).with_friction_compensation(plant_friction()),
        6.0,
    );
    let (p, c) = (plain.rms_error(0..2), comp.rms_error(0..2));
    eprintln!("PD + feed-forward RMS error: plain {p:.3e}, compensated {c:.3e}");
    // At q̇_d instead of q̇ the compensation is exact on the trajectory, which the loop
    // then keeps.
    assert!(c < 1e-3 * p, "plain {p}, compensated {c}");
}

#[test]
fn adaptive_with_compensation_tracks_better() {
    let model = robot().with_base_parameters::<6>().unwrap();
    let pi0 = model.base_parameters() * 0.5;
    let gains = AdaptiveGains::new(
        Vector2::new(5.0, 5.0),
        Vector2::new(20.0, 5.0),
        SVector::repeat(5.0),
    )
    .unwrap();
    let law = SlotineLi::new(model, gains, pi0).unwrap();
    let last = |rec: &Record<2>| rec.max_error_after(30.0, 0..2);
    let plain = last(&track(law.clone(), 40.0));
    let comp = last(&track(
        law.clone().with_friction_compensation(plant_friction()),
        40.0,
    ));
    // Adapting the friction from none (with the plant's Coulomb shape) also removes it.
    let none = JointFriction::new([Actuator::default(); 2], plant_friction().coulomb).unwrap();
    let adapted = law
        .with_friction_adaptation(none, [20.0, 20.0, 20.0])
        .unwrap();
    let adapt = last(&track(adapted, 40.0));
    eprintln!(
        "adaptive max error after 30 s: plain {plain:.3e}, compensated {comp:.3e}, friction \
         adapted {adapt:.3e}"
    );
    assert!(comp < 0.3 * plain, "plain {plain}, compensated {comp}");
    assert!(adapt < 0.3 * plain, "plain {plain}, adapted {adapt}");
}
