//! The free flyer's configuration space: `integrate` and `difference` are inverse, agree with
//! closed forms (pure translation, a turn about one axis) and with a fine step-by-step
//! integration of the constant body twist, and random configurations are unit quaternions
//! covering both hemispheres.

use dynctl_runtime::free_flyer::{
    difference, exp6, integrate, log6, normalize, pose, random_configuration, NQ, NV,
};
use dynctl_runtime::nalgebra::{SVector, Vector3};
use dynctl_test_rng::Rng;

/// Agreement of exact computations.
const TOL: f64 = 1e-12;

fn random_q(rng: &mut Rng) -> SVector<f64, NQ> {
    let u = [0; 6].map(|_| rng.unit());
    random_configuration(u, [-2.0; 3], [2.0; 3])
}

fn random_v(rng: &mut Rng, scale: f64) -> SVector<f64, NV> {
    SVector::from_fn(|_, _| scale * rng.normal())
}

/// Distance between two configurations' poses (a quaternion and its negative are one pose).
fn pose_distance(a: &SVector<f64, NQ>, b: &SVector<f64, NQ>) -> f64 {
    let (ma, mb) = (pose(a).unwrap(), pose(b).unwrap());
    (ma.translation.vector - mb.translation.vector).norm() + ma.rotation.angle_to(&mb.rotation)
}

#[test]
fn integrate_and_difference_are_inverse() {
    let mut rng = Rng::new(51);
    for k in 0..200 {
        let q0 = random_q(&mut rng);
        // Up to |ω| ≈ 3 rad, some below the series threshold.
        let scale = [1e-6, 1e-3, 0.5, 1.0][k % 4];
        let v = random_v(&mut rng, scale);
        let q1 = integrate(&q0, &v, 1.0);
        assert!(
            (q1.fixed_rows::<4>(3).norm() - 1.0).abs() < TOL,
            "unit quaternion"
        );
        if v.fixed_rows::<3>(3).norm() < 3.0 {
            let back = difference(&q0, &q1);
            assert!((back - v).norm() < TOL * (1.0 + v.norm()), "{back} vs {v}");
        }
        let q2 = random_q(&mut rng);
        let d = difference(&q0, &q2);
        assert!(pose_distance(&integrate(&q0, &d, 1.0), &q2) < 1e-11);
        // The integrated quaternion keeps the hemisphere of the first.
        assert!(q1.fixed_rows::<4>(3).dot(&q0.fixed_rows::<4>(3)) >= 0.0);
    }
}

#[test]
fn closed_forms() {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    // Turned 90° about z: a body-x velocity moves the base along world y.
    let q0 = SVector::<f64, NQ>::from([1.0, 2.0, 3.0, 0.0, 0.0, s, s]);
    let v = SVector::<f64, NV>::from([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let q1 = integrate(&q0, &v, 0.5);
    let expected = SVector::<f64, NQ>::from([1.0, 2.5, 3.0, 0.0, 0.0, s, s]);
    assert!((q1 - expected).norm() < TOL, "{q1}");
    // A turn about z by θ while moving along body x at speed u traces a circle of radius u/θ.
    let (u, theta) = (2.0, 1.2);
    let v = SVector::<f64, NV>::from([u, 0.0, 0.0, 0.0, 0.0, theta]);
    let q = integrate(&SVector::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]), &v, 1.0);
    let r = u / theta;
    let circle = [r * theta.sin(), r * (1.0 - theta.cos()), 0.0];
    let quat = [0.0, 0.0, (theta / 2.0).sin(), (theta / 2.0).cos()];
    let expected: Vec<f64> = circle.into_iter().chain(quat).collect();
    assert!((q - SVector::<f64, NQ>::from_column_slice(&expected)).norm() < TOL);
}

#[test]
fn exp6_is_the_flow_of_the_constant_body_twist() {
    let mut rng = Rng::new(52);
    for _ in 0..10 {
        let q0 = random_q(&mut rng);
        let v = random_v(&mut rng, 1.0);
        // Many small steps of the first-order update M ← M (1 + [v] h) agree to O(h).
        let steps = 20000;
        let h = 1.0 / steps as f64;
        let mut m = pose(&q0).unwrap();
        let (lin, ang) = (
            v.fixed_rows::<3>(0).into_owned(),
            v.fixed_rows::<3>(3).into_owned(),
        );
        for _ in 0..steps {
            m *= exp6(&(lin * h), &Vector3::zeros());
            m *= exp6(&Vector3::zeros(), &(ang * h));
        }
        let q1 = integrate(&q0, &v, 1.0);
        let m1 = pose(&q1).unwrap();
        let err = (m.translation.vector - m1.translation.vector).norm()
            + m.rotation.angle_to(&m1.rotation);
        assert!(err < 1e-3, "{err}");
        // log6 ∘ exp6 is the identity below a half turn.
        let (l, w) = log6(&exp6(&lin, &ang));
        if ang.norm() < 3.0 {
            assert!((l - lin).norm() + (w - ang).norm() < TOL);
        }
    }
}

#[test]
fn random_configurations_are_unit_and_cover_the_rotations() {
    let mut rng = Rng::new(53);
    let mut mean_z = Vector3::zeros();
    let count = 4000;
    for _ in 0..count {
        let q = random_q(&mut rng);
        assert!((q.fixed_rows::<4>(3).norm() - 1.0).abs() < TOL);
        assert!(q
            .fixed_rows::<3>(0)
            .iter()
            .all(|x| (-2.0..=2.0).contains(x)));
        mean_z += pose(&q).unwrap().rotation * Vector3::z();
    }
    // Uniform rotations: the rotated z axis averages to 0 (σ of the mean ≈ 0.01).
    assert!((mean_z / count as f64).norm() < 0.05);
    // normalize: a scaled quaternion becomes unit.
    let q = SVector::<f64, NQ>::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0]);
    assert_eq!(normalize(&q).unwrap()[6], 1.0);
}

/// A zero (or non-finite) quaternion defines no rotation: `pose`, `normalize` and the floating
/// simulator's `run` reject it with an error naming it (it used to become the identity), and
/// `integrate` gives NaN rather than the identity.
#[test]
fn a_zero_quaternion_is_an_error_not_the_identity() {
    let zero = SVector::<f64, NQ>::zeros();
    let e = normalize(&zero).unwrap_err();
    assert_eq!(e.kind(), dynctl_runtime::ErrorKind::Model);
    assert!(
        e.message()
            .contains("quaternion (x, y, z, w) = (0, 0, 0, 0)"),
        "{e}"
    );
    assert!(pose(&zero).is_err());
    let mut nan = zero;
    nan[6] = f64::NAN;
    assert!(pose(&nan).is_err());
    let moved = integrate(&zero, &SVector::<f64, NV>::repeat(0.1), 0.01);
    assert!(
        moved.fixed_rows::<4>(3).iter().all(|x| x.is_nan()),
        "{moved}"
    );
    // The simulator checks the initial configuration.
    let mut model = dynctl_runtime::model::examples::planar_2r();
    let inertia = dynctl_runtime::model::body_inertia(
        2.0,
        [0.0; 3],
        dynctl_runtime::model::rpy_matrix([0.0; 3]),
        [0.1, 0.1, 0.1, 0.0, 0.0, 0.0],
    );
    model.root = dynctl_runtime::Root::FreeFlyer { inertia };
    let robot = dynctl_runtime::GenericFloatingModel::<9, 8>::new(model).unwrap();
    let sim = dynctl_runtime::sim::FloatingSimulator::new(robot, 1e-3);
    let run =
        |q0: &SVector<f64, 9>| sim.run(q0, &SVector::zeros(), 0.01, |_, _, _| SVector::zeros());
    let e = run(&SVector::zeros()).unwrap_err();
    assert!(e.message().contains("quaternion"), "{e}");
    let mut q0 = SVector::<f64, 9>::zeros();
    q0[6] = 1.0;
    assert!(run(&q0).is_ok());
}
