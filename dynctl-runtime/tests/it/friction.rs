//! Joint friction: the regressor columns, the Coulomb factor, and the simulated plant losing
//! exactly the energy viscous friction dissipates.

use dynctl_runtime::algorithms::{kinetic_energy, potential_energy};
use dynctl_runtime::friction::Coulomb;
use dynctl_runtime::nalgebra::{SMatrix, SVector, Vector2};
use dynctl_runtime::{
    model::examples,
    sim::{Integrator, Simulator},
};
use dynctl_runtime::{Actuator, Dynamic, GenericModel, RegressorModel};

fn planar_with_friction() -> GenericModel<2> {
    let mut m = examples::planar_2r();
    m.joints[0].actuator = Actuator {
        armature: 0.0,
        viscous: 0.7,
        coulomb: 0.4,
        offset: 0.1,
    };
    m.joints[1].actuator = Actuator {
        armature: 0.0,
        viscous: 0.2,
        coulomb: 0.9,
        offset: -0.3,
    };
    GenericModel::new(m, None).unwrap()
}

#[test]
fn friction_regressor_times_parameters_is_the_friction_effort() {
    let robot = planar_with_friction();
    let p: SVector<f64, 6> = RegressorModel::<2, 20>::friction_parameters(&robot);
    assert_eq!(p.as_slice(), &[0.7, 0.4, 0.1, 0.2, 0.9, -0.3]);
    for qd in [Vector2::new(0.5, -2.0), Vector2::new(-1.5, 0.0)] {
        let y: SMatrix<f64, 2, 6> = RegressorModel::<2, 20>::friction_regressor(&robot, &qd);
        let tau = RegressorModel::<2, 20>::friction(&robot, &qd);
        assert!((y * p - tau).norm() < 1e-15);
        // τ_f = F_v q̇ + F_c sign(q̇) + τ_o, sign(0) = 0
        let want = |i: usize, fv: f64, fc: f64, fo: f64| {
            fv * qd[i]
                + fc * if qd[i] > 0.0 {
                    1.0
                } else if qd[i] < 0.0 {
                    -1.0
                } else {
                    0.0
                }
                + fo
        };
        assert_eq!(tau[0], want(0, 0.7, 0.4, 0.1));
        assert_eq!(tau[1], want(1, 0.2, 0.9, -0.3));
    }
    let smooth = Coulomb::Smooth { velocity: 0.01 };
    // tanh(q̇ / v_s)
    assert!((smooth.factor(0.1f64) - 10.0f64.tanh()).abs() < 1e-15);
    assert!((smooth.factor(-0.005f64) + 0.5f64.tanh()).abs() < 1e-15);
    assert_eq!(smooth.factor(0.0f64), 0.0);
    assert_eq!(Coulomb::Sign.factor(f64::NAN), 0.0);
    // v_s ≤ 0 (or NaN) defines no smooth term: an error at every constructor, and never
    // `sign` in its place when built by hand.
    for bad in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let e = Coulomb::smooth(bad).unwrap_err();
        assert!(e.message().contains("v_s"), "{e}");
        let by_hand = Coulomb::Smooth { velocity: bad };
        assert!(dynctl_runtime::friction::JointFriction::new(
            [dynctl_runtime::Actuator::default(); 1],
            by_hand
        )
        .is_err());
        assert!(by_hand.factor(0.5f64).is_nan(), "{bad}");
    }
    assert_eq!(Coulomb::smooth(0.01).unwrap(), smooth);
}

#[test]
fn viscous_friction_in_the_plant_dissipates_its_power() {
    // Free motion of the planar 2R under gravity with viscous friction only: the energy lost
    // over the run equals ∫ q̇ᵀ F_v q̇ dt (trapezoid rule), and never grows.
    let mut m = examples::planar_2r();
    let fv = [0.3, 0.15];
    for (j, f) in m.joints.iter_mut().zip(fv) {
        j.actuator.viscous = f;
    }
    let actuators = [m.joints[0].actuator, m.joints[1].actuator];
    let robot = GenericModel::<2>::new(m.clone(), None).unwrap();
    let sim = Simulator::new(robot, 1e-3)
        .with_integrator(Integrator::Rk4)
        .with_friction(actuators, Coulomb::Sign)
        .unwrap();
    let energy = |q: &Vector2<f64>, qd: &Vector2<f64>| {
        kinetic_energy::<f64, Dynamic>(&m, q.as_slice(), qd.as_slice())
            + potential_energy::<f64, Dynamic>(&m, q.as_slice(), m.gravity)
    };
    let power = |qd: &Vector2<f64>| fv[0] * qd[0] * qd[0] + fv[1] * qd[1] * qd[1];
    let (mut q, mut qd) = (Vector2::new(0.8, -0.4), Vector2::zeros());
    let e0 = energy(&q, &qd);
    let (mut e_prev, mut lost) = (e0, 0.0);
    for k in 0..2000 {
        let (q1, qd1) = sim.step(k as f64 * sim.dt, &q, &qd, &Vector2::zeros());
        lost += 0.5 * sim.dt * (power(&qd) + power(&qd1));
        (q, qd) = (q1, qd1);
        let e = energy(&q, &qd);
        assert!(
            e <= e_prev + 1e-9,
            "energy grew at step {k}: {e_prev} → {e}"
        );
        e_prev = e;
    }
    let drop = e0 - e_prev;
    assert!(
        drop > 0.1 * e0.abs().max(1.0) * 0.0 + 1e-3,
        "friction dissipated nothing"
    );
    assert!(
        (drop - lost).abs() < 1e-3 * lost,
        "energy lost {drop} vs dissipated {lost}"
    );
}
