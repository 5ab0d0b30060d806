//! Linearisation (A, B; Euler and zero-order-hold discretisation; along a trajectory) and the
//! discrete LQR, on the hand-built planar 2R arm.

use dynctl_runtime::control::{lqr, Lqr};
use dynctl_runtime::linearization::{linearize, linearize_along, state, Continuous, Discrete};
use dynctl_runtime::nalgebra::{DMatrix, SMatrix, SVector, Vector2};
use dynctl_runtime::{model::examples, sim::Simulator};
use dynctl_runtime::{GenericModel, JointReference, RobotModel};
use dynctl_test_rng::Rng;
use std::f64::consts::FRAC_PI_2;

type Arm = GenericModel<2>;

fn arm() -> Arm {
    GenericModel::new(examples::planar_2r(), None).unwrap()
}

fn random_point(rng: &mut Rng) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
    let mut v = |s: f64| Vector2::new(s * rng.normal(), s * rng.normal());
    (v(1.5), v(1.0), v(3.0))
}

/// `ẋ = f(x, u) = (q̇, q̈(q, q̇, τ))`.
fn f(robot: &Arm, x: &SVector<f64, 4>, u: &Vector2<f64>) -> SVector<f64, 4> {
    let (q, qd) = (x.fixed_rows::<2>(0).into(), x.fixed_rows::<2>(2).into());
    state::<f64, 2, 4>(&qd, &robot.forward_dynamics(&q, &qd, u))
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.amax()
}

#[test]
fn a_and_b_are_the_jacobians_of_the_state_equation() {
    let robot = arm();
    let mut rng = Rng::new(41);
    let h = 1e-6;
    for _ in 0..10 {
        let (q, qd, tau) = random_point(&mut rng);
        let lin: Continuous<f64, 2, 4> = linearize(&robot, &q, &qd, &tau);
        let x = state::<f64, 2, 4>(&q, &qd);
        for j in 0..4 {
            let mut e = SVector::<f64, 4>::zeros();
            e[j] = h;
            let col = (f(&robot, &(x + e), &tau) - f(&robot, &(x - e), &tau)) / (2.0 * h);
            assert!((col - lin.a.column(j)).amax() < 1e-6, "A column {j}");
        }
        for j in 0..2 {
            let mut e = Vector2::zeros();
            e[j] = h;
            let col = (f(&robot, &x, &(tau + e)) - f(&robot, &x, &(tau - e))) / (2.0 * h);
            assert!((col - lin.b.column(j)).amax() < 1e-6, "B column {j}");
        }
    }
}

#[test]
fn euler_is_identity_plus_a_h_and_zoh_is_the_matrix_exponential() {
    let robot = arm();
    let mut rng = Rng::new(42);
    for h in [1e-3, 0.05, 0.7] {
        let (q, qd, tau) = random_point(&mut rng);
        let lin = linearize::<f64, 2, 4, _>(&robot, &q, &qd, &tau);
        let euler = lin.euler(h);
        assert_eq!(euler.a, SMatrix::identity() + lin.a * h);
        assert_eq!(euler.b, lin.b * h);
        // exp([[A, B], [0, 0]] h) = [[A_d, B_d], [0, I]]
        let mut aug = DMatrix::<f64>::zeros(6, 6);
        aug.view_mut((0, 0), (4, 4)).copy_from(&(lin.a * h));
        aug.view_mut((0, 4), (4, 2)).copy_from(&(lin.b * h));
        let e = aug.exp();
        let zoh = lin.zoh(h);
        let scale = max_abs(&e).max(1.0);
        let ad = DMatrix::from_column_slice(4, 4, zoh.a.as_slice());
        let bd = DMatrix::from_column_slice(4, 2, zoh.b.as_slice());
        let err_a = max_abs(&(ad - e.view((0, 0), (4, 4)))) / scale;
        let err_b = max_abs(&(bd - e.view((0, 4), (4, 2)))) / scale;
        assert!(
            err_a < 1e-12 && err_b < 1e-12,
            "h = {h}: {err_a:e} {err_b:e}"
        );
        // Euler is ZOH to first order: the difference shrinks as h².
        let small = (lin.zoh(h / 10.0).a - lin.euler(h / 10.0).a).amax();
        let large = (zoh.a - euler.a).amax();
        if h < 0.1 {
            let ratio = large / small;
            assert!((80.0..120.0).contains(&ratio), "h = {h}: ratio {ratio}");
        }
    }
}

#[test]
fn zoh_of_non_finite_a_does_not_hang() {
    let lin = Continuous::<f64, 2, 4> {
        a: SMatrix::from_element(f64::INFINITY),
        b: SMatrix::zeros(),
    };
    let d = lin.zoh(0.01);
    assert!(d.a.iter().any(|x| !x.is_finite()));
}

#[test]
fn along_a_trajectory_is_the_pointwise_linearisation() {
    let robot = arm();
    let mut rng = Rng::new(43);
    let points: Vec<_> = (0..5).map(|_| random_point(&mut rng)).collect();
    let all = linearize_along::<f64, 2, 4, _>(&robot, &points);
    assert_eq!(all.len(), 5);
    for (lin, (q, qd, tau)) in all.iter().zip(&points) {
        assert_eq!(*lin, linearize(&robot, q, qd, tau));
    }
}

/// The 2R arm upright, `q* = (π/2, 0)` (g(q*) = 0), ZOH at `H`.
const H: f64 = 0.01;

fn upright() -> (Arm, Vector2<f64>, Discrete<f64, 2, 4>) {
    let robot = arm();
    let up = Vector2::new(FRAC_PI_2, 0.0);
    let zero = Vector2::zeros();
    assert!(robot.gravity(&up).amax() < 1e-12);
    let sys = linearize::<f64, 2, 4, _>(&robot, &up, &zero, &zero).zoh(H);
    (robot, up, sys)
}

#[test]
fn lqr_solves_the_riccati_equation_and_stabilises_the_linearisation() {
    let (_, _, sys) = upright();
    let (q, r) = (
        SMatrix::<f64, 4, 4>::identity() * 10.0,
        SMatrix::<f64, 2, 2>::identity(),
    );
    let sol = lqr(&sys, &q, &r).unwrap();
    // DARE residual: P = Q + Aᵀ P A − Aᵀ P B K.
    let (a, b, p) = (sys.a, sys.b, sol.p);
    let residual = q + a.transpose() * p * a - a.transpose() * p * b * sol.k - p;
    assert!(residual.amax() < 1e-8 * p.amax(), "{residual}");
    // The open loop is unstable upright, the closed loop inside the unit circle.
    let open = a
        .complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    let closed = (a - b * sol.k)
        .complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    assert!(open > 1.01 && closed < 1.0, "open {open}, closed {closed}");
}

#[test]
fn lqr_of_an_unstabilisable_pair_is_an_error() {
    let (_, _, mut sys) = upright();
    sys.b = SMatrix::zeros();
    let e = lqr(&sys, &SMatrix::identity(), &SMatrix::identity()).unwrap_err();
    assert!(e.to_string().contains("LQR"), "{e}");
    let (_, _, sys) = upright();
    // A negative input cost: R + BᵀPB is not positive definite.
    let r = -SMatrix::<f64, 2, 2>::identity();
    assert!(lqr(&sys, &SMatrix::identity(), &r).is_err());
}

#[test]
fn lqr_stabilises_the_nonlinear_arm_upright_from_an_offset() {
    let (robot, up, sys) = upright();
    let q = SMatrix::<f64, 4, 4>::from_diagonal(&SVector::from([50.0, 50.0, 1.0, 1.0]));
    let sol = lqr(&sys, &q, &SMatrix::identity()).unwrap();
    let mut ctrl = Lqr::<2, 4>::new(sol.k, robot.gravity(&up));
    let reference = JointReference::hold(up);
    let offset = up + Vector2::new(0.15, -0.2);
    let sim = Simulator::new(robot, 1e-3).with_control_period(H);
    let rec = sim
        .run(&mut ctrl, |_| reference, &offset, &Vector2::zeros(), 4.0)
        .unwrap();
    assert!(rec.final_error(0..2) < 1e-4, "{}", rec.final_error(0..2));
    // Without feedback the arm falls.
    let mut hold = Lqr::<2, 4>::new(SMatrix::zeros(), Vector2::zeros());
    let (robot, ..) = upright();
    let fall = Simulator::new(robot, 1e-3)
        .run(&mut hold, |_| reference, &offset, &Vector2::zeros(), 2.0)
        .unwrap();
    assert!(fall.final_error(0..2) > 0.5);
}
