//! The simulator: RK4 conserves the energy of the unforced robot (fourth order in the step),
//! semi-implicit Euler's energy error is first order, bad settings are errors, the zero-order hold
//! samples at its period, and the record's CSV and statistics.

use crate::control_support;

use control_support::{arm6, planar_2r, vector, Rng};
use dynctl_runtime::algorithms::{kinetic_energy, potential_energy};
use dynctl_runtime::control::{Controller, PdGains, PdGravity};
use dynctl_runtime::nalgebra::{SVector, Vector2};
use dynctl_runtime::sim::{ControlMode, Integrator, PayloadExt, Simulator};
use dynctl_runtime::{ErrorKind, Fixed, GenericModel, JointReference, Model, RobotModel};

fn energy<const N: usize>(model: &Model, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
    kinetic_energy::<f64, Fixed<N>>(model, q.as_slice(), qd.as_slice())
        + potential_energy::<f64, Fixed<N>>(model, q.as_slice(), model.gravity)
}

/// Max |E(t) − E(0)| over `duration` of the unforced motion from `(q, qd)`, relative to the
/// largest kinetic energy reached (the energy the motion exchanges).
fn energy_drift<const N: usize>(
    model: Model,
    integrator: Integrator,
    dt: f64,
    duration: f64,
    mut q: SVector<f64, N>,
    mut qd: SVector<f64, N>,
) -> f64 {
    let robot = GenericModel::<N>::new(model.clone(), None).unwrap();
    let sim = Simulator::new(robot, dt).with_integrator(integrator);
    let e0 = energy(&model, &q, &qd);
    let mut ke_max = kinetic_energy::<f64, Fixed<N>>(&model, q.as_slice(), qd.as_slice());
    let mut worst: f64 = 0.0;
    let steps = (duration / dt).round() as usize;
    for k in 0..steps {
        (q, qd) = sim.step(k as f64 * dt, &q, &qd, &SVector::zeros());
        worst = worst.max((energy(&model, &q, &qd) - e0).abs());
        ke_max = ke_max.max(kinetic_energy::<f64, Fixed<N>>(
            &model,
            q.as_slice(),
            qd.as_slice(),
        ));
    }
    worst / ke_max
}

#[test]
fn rk4_conserves_energy_of_the_unforced_2r() {
    let drift = energy_drift(
        planar_2r(),
        Integrator::Rk4,
        1e-3,
        10.0,
        Vector2::new(0.3, -0.5),
        Vector2::new(1.0, -2.0),
    );
    eprintln!("2R RK4 h=1ms 10s: relative energy drift {drift:e}");
    assert!(drift < 1e-8, "{drift:e}");
}

#[test]
fn rk4_conserves_energy_of_the_unforced_6dof() {
    let mut rng = Rng::new(30);
    for _ in 0..3 {
        let q: SVector<f64, 6> = vector(&mut rng, 2.0);
        let qd: SVector<f64, 6> = vector(&mut rng, 2.0);
        let drift = energy_drift(arm6(), Integrator::Rk4, 1e-3, 5.0, q, qd);
        eprintln!("6-DoF RK4 h=1ms 5s: relative energy drift {drift:e}");
        assert!(drift < 1e-7, "{drift:e}");
    }
}

/// RK4's energy error is fourth order: halving the step divides it by about 16.
#[test]
fn rk4_energy_error_is_fourth_order() {
    let (q, qd) = (Vector2::new(0.3, -0.5), Vector2::new(3.0, -4.0));
    let a = energy_drift(planar_2r(), Integrator::Rk4, 4e-3, 2.0, q, qd);
    let b = energy_drift(planar_2r(), Integrator::Rk4, 2e-3, 2.0, q, qd);
    eprintln!("RK4 drift h=4ms {a:e}, h=2ms {b:e}, ratio {}", a / b);
    assert!((10.0..24.0).contains(&(a / b)), "ratio {}", a / b);
}

/// Semi-implicit Euler (in `q, q̇`; not symplectic when `M` depends on `q`): its energy error
/// is first order in the step, a few per cent of the exchanged energy at 1 ms.
#[test]
fn semi_implicit_euler_energy_error_is_first_order() {
    let (q, qd) = (Vector2::new(0.3, -0.5), Vector2::new(1.0, -2.0));
    let a = energy_drift(
        planar_2r(),
        Integrator::SemiImplicitEuler,
        1e-3,
        10.0,
        q,
        qd,
    );
    let b = energy_drift(
        planar_2r(),
        Integrator::SemiImplicitEuler,
        5e-4,
        10.0,
        q,
        qd,
    );
    eprintln!("semi-implicit Euler: {a:e} (1 ms), {b:e} (0.5 ms)");
    assert!(a < 0.08, "{a}");
    assert!((1.6..2.5).contains(&(a / b)), "ratio {}", a / b);
}

#[test]
fn bad_settings_are_errors() {
    let robot = GenericModel::<2>::new(planar_2r(), None).unwrap();
    let mut pd = PdGravity::new(robot.clone(), PdGains::critically_damped(1.0).unwrap());
    let r = |_| JointReference::hold(Vector2::zeros());
    let z = Vector2::zeros();
    let e = Simulator::new(robot.clone(), 1e-3)
        .with_control_period(1.5e-3)
        .run(&mut pd, r, &z, &z, 1.0)
        .unwrap_err();
    assert!(e.message().contains("whole number"), "{e}");
    assert_eq!(e.kind(), ErrorKind::Sim);
    let e = Simulator::new(robot.clone(), 0.0)
        .run(&mut pd, r, &z, &z, 1.0)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Sim, "{e}");
    let e = Simulator::new(robot, 1e-3)
        .run(&mut pd, r, &z, &z, f64::NAN)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Sim, "{e}");
}

/// A controller that counts its calls and returns a constant.
struct Counting(usize);
impl Controller<2> for Counting {
    type Reference = JointReference<2>;
    fn torque(
        &mut self,
        _: f64,
        _: &Vector2<f64>,
        _: &Vector2<f64>,
        _: &JointReference<2>,
    ) -> Vector2<f64> {
        self.0 += 1;
        Vector2::new(1.0, 0.0)
    }
}

#[test]
fn zero_order_hold_samples_at_its_period_and_records_csv() {
    let robot = GenericModel::<2>::new(planar_2r(), None).unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3).with_control_period(5e-3);
    let mut c = Counting(0);
    let r = |t: f64| JointReference::hold(Vector2::new(t, 0.0));
    let rec = sim
        .run(&mut c, r, &Vector2::zeros(), &Vector2::zeros(), 0.1)
        .unwrap();
    assert_eq!(c.0, 21); // t = 0, 5 ms, …, 100 ms
    assert_eq!(rec.len(), 21);
    assert!((rec.t[20] - 0.1).abs() < 1e-12);
    assert_eq!(rec.error(20)[0], 0.1 - rec.q[20][0]);
    let csv = rec.to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,q0,q1,qd0,qd1,q_des0,q_des1,tau0,tau1,e0,e1"
    );
    let row: Vec<f64> = lines
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row.len(), 11);
    assert_eq!((row[0], row[5], row[7]), (0.005, 0.005, 1.0));
    // Continuous mode calls the law at every RK4 stage.
    let mut c = Counting(0);
    Simulator::new(robot, 1e-3)
        .with_control(ControlMode::Continuous)
        .run(&mut c, r, &Vector2::zeros(), &Vector2::zeros(), 0.01)
        .unwrap();
    assert_eq!(c.0, 10 * 4 + 1);
}

#[test]
fn disturbance_enters_the_plant() {
    let robot = GenericModel::<2>::new(planar_2r(), None).unwrap();
    let sim = Simulator::new(robot.clone(), 1e-3);
    let mut pd = PdGravity::new(
        robot.clone(),
        PdGains {
            kp: Vector2::zeros(),
            kd: Vector2::zeros(),
        },
    );
    let q0 = Vector2::new(0.2, 0.1);
    let d = Vector2::new(0.5, -0.2);
    let rec = sim
        .run_with_disturbance(
            &mut pd,
            |_| JointReference::hold(q0),
            |_, _, _| d,
            &q0,
            &Vector2::zeros(),
            1e-3,
        )
        .unwrap();
    // One step from rest with τ = g(q) + d: q̈ = M⁻¹ d.
    let qdd = robot.mass_matrix(&q0).try_inverse().unwrap() * d;
    assert!((rec.qd[1] / 1e-3 - qdd).norm() < 1e-3 * qdd.norm());
}

#[test]
fn payload_is_a_point_mass_on_the_tip_body() {
    let model = planar_2r();
    let heavy = model.with_payload("tip", 0.5, [0.1, 0.0, 0.0]).unwrap();
    let (a, b) = (&model.joints[1].inertia, &heavy.joints[1].inertia);
    assert_eq!(b.mass, a.mass + 0.5);
    // The tip frame is at 0.9 m, the payload 0.1 m beyond: first moment grows by 0.5 · 1.0.
    assert!((b.h.0[0] - a.h.0[0] - 0.5).abs() < 1e-12);
    // Gravity torque at the stretched-out pose grows by m g x for both joints.
    let r0 = GenericModel::<2>::new(model.clone(), None).unwrap();
    let r1 = GenericModel::<2>::new(heavy, None).unwrap();
    let dg = r1.gravity(&Vector2::zeros()) - r0.gravity(&Vector2::zeros());
    assert!(
        (dg - Vector2::new(0.5 * 9.81 * 2.0, 0.5 * 9.81 * 1.0)).norm() < 1e-9,
        "{dg}"
    );
    let e = model.with_payload("nowhere", 1.0, [0.0; 3]).unwrap_err();
    assert!(e.message().contains("nowhere"), "{e}");
    assert_eq!(e.kind(), ErrorKind::Model);
    assert!(model.with_payload("base", 1.0, [0.0; 3]).is_err());
    assert!(model.with_tip_payload(-1.0).is_err());
}
