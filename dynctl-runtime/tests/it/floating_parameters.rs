//! The regressor and run-time-parameter groups on a free-flying base
//! (`FloatingRegressorModel`, `FloatingBaseRegressorModel`, `FloatingParameterModel` of
//! `GenericFloatingModel`), on a seeded random tree hung from a random base body and the planar
//! arm on a free flyer: `Y π = τ`, `Y_r π = M a_r + C v_r + g`, `Y_b π_b = τ` and `Y π' = Y_b K π'`
//! for any π', the base body's columns acting on the base wrench only, and the parameter
//! functions linear in π (equal to `Y π`, and to the `FloatingModel` functions at the nominal π).

use dynctl_runtime::free_flyer;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::{SMatrix, SVector};
use dynctl_runtime::{
    FloatingBaseRegressorModel, FloatingModel, FloatingParameterModel, FloatingRegressorModel,
    GenericFloatingModel, Model, Root,
};
use dynctl_test_rng::Rng;

use crate::tree_support;
use tree_support::random_tree;

/// Agreement of exact identities (rounding only), relative to the larger side's norm.
const TOL: f64 = 1e-11;
/// Joints of the random tree, its NQ, NV, P.
const N: usize = 4;
const NQ: usize = N + 7;
const NV: usize = N + 6;
const P: usize = 10 * (N + 1);
/// States per test.
const STATES: usize = 10;

/// A random tree of [`N`] joints on a free-flying base with a random inertia.
fn floating_tree(rng: &mut Rng) -> GenericFloatingModel<NQ, NV> {
    let mut model = random_tree(rng, N);
    let (p1, p2) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    let p3 = rng.uniform((p1 - p2).abs() + 0.001, p1 + p2);
    let r = rpy_matrix([0; 3].map(|_| rng.uniform(-3.0, 3.0)));
    let c = [0; 3].map(|_| rng.uniform(-0.2, 0.2));
    let inertia = body_inertia(rng.uniform(1.0, 10.0), c, r, [p1, p2, p3, 0.0, 0.0, 0.0]);
    model.root = Root::FreeFlyer { inertia };
    GenericFloatingModel::new(model).expect("a valid floating model")
}

/// The planar arm on a free-flying base (the arm's first joint about the base's z axis).
fn floating_arm() -> GenericFloatingModel<9, 8> {
    let mut model: Model = dynctl_runtime::model::examples::planar_2r();
    let inertia = body_inertia(
        2.0,
        [0.1, 0.0, 0.2],
        rpy_matrix([0.3, 0.0, 0.0]),
        [0.3, 0.2, 0.1, 0.0, 0.0, 0.0],
    );
    model.root = Root::FreeFlyer { inertia };
    GenericFloatingModel::new(model).expect("a valid floating model")
}

/// A state `(q, v, a, v_r, a_r)`: the base anywhere in a 2 m box with a uniform orientation.
fn state<const Q: usize, const V: usize>(rng: &mut Rng) -> (SVector<f64, Q>, [SVector<f64, V>; 4]) {
    let u = [0; 6].map(|_| rng.unit());
    let base = free_flyer::random_configuration(u, [-1.0; 3], [1.0; 3]);
    let q = SVector::from_fn(|k, _| {
        if k < 7 {
            base[k]
        } else {
            rng.uniform(-3.0, 3.0)
        }
    });
    let mut v = || SVector::<f64, V>::from_fn(|_, _| rng.normal());
    (q, [v(), v(), v(), v()])
}

fn assert_close<const R: usize>(what: &str, got: &SVector<f64, R>, want: &SVector<f64, R>) {
    let err = (got - want).norm() / want.norm().max(got.norm()).max(1.0);
    assert!(err < TOL, "{what}: relative error {err:e}\n{got}\n{want}");
}

#[test]
fn the_regressor_times_the_parameters_is_inverse_dynamics() {
    let mut rng = Rng::new(2701);
    let robot = floating_tree(&mut rng);
    let pi: SVector<f64, P> = robot.parameters();
    for _ in 0..STATES {
        let (q, [v, a, v_r, a_r]) = state::<NQ, NV>(&mut rng);
        let y: SMatrix<f64, NV, P> = robot.regressor(&q, &v, &a);
        assert_close("Y π = τ", &(y * pi), &robot.inverse_dynamics(&q, &v, &a));
        // Y_r π = M a_r + C v_r + g, and Y_r = Y at v_r = v
        let y_r: SMatrix<f64, NV, P> = robot.regressor_reference(&q, &v, &v_r, &a_r);
        let want =
            robot.mass_matrix(&q) * a_r + robot.coriolis_matrix(&q, &v) * v_r + robot.gravity(&q);
        assert_close("Y_r π", &(y_r * pi), &want);
        let y_v: SMatrix<f64, NV, P> = robot.regressor_reference(&q, &v, &v, &a);
        assert!(
            (y_v - y).norm() < TOL * y.norm(),
            "Y_r(v_r = v, a_r = a) = Y"
        );
        // The base body's ten columns load the base wrench only.
        let base_columns = y.fixed_view::<N, 10>(6, 0);
        assert_eq!(
            base_columns.norm(),
            0.0,
            "the base body's columns below the base rows"
        );
        assert!(
            y.fixed_view::<6, 10>(0, 0).norm() > 0.0,
            "the base body acts on the base"
        );
    }
}

#[test]
fn the_base_regressor_reproduces_any_parameters() {
    let mut rng = Rng::new(2702);
    let robot = floating_tree(&mut rng);
    check_base::<NQ, NV, P, TREE_BASE_PARAMETERS>(&mut rng, robot);
    check_base::<9, 8, 30, ARM_BASE_PARAMETERS>(&mut rng, floating_arm());
}

/// The base parameters of the seeded random tree: the base body's 10 and 19 of its four
/// joints' 40 (with_base_parameters fails naming the count if the regrouping changes).
const TREE_BASE_PARAMETERS: usize = 29;
/// The base parameters of the planar arm on a free flyer: the base body's 10 and 7 per revolute
/// body (its mass, its first moment along the axis and `XX + YY` regroup into the parent).
const ARM_BASE_PARAMETERS: usize = 24;

/// `Y_b π_b = τ`, `Y_b` the independent columns of `Y`, and `Y π' = Y_b K π'` for a random
/// (not physical) π'.
fn check_base<const Q: usize, const V: usize, const PP: usize, const B: usize>(
    rng: &mut Rng,
    robot: GenericFloatingModel<Q, V>,
) {
    let name = robot.model().name.clone();
    let robot = robot
        .with_base_parameters::<B>()
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let pi_b = robot.base_parameters();
    let indices = robot.base_parameter_indices();
    assert_eq!(
        &indices[..10],
        &core::array::from_fn::<usize, 10, _>(|k| k)[..],
        "{name}: the base body's parameters are all identifiable"
    );
    for _ in 0..STATES {
        let (q, [v, a, v_r, a_r]) = state::<Q, V>(rng);
        let y_b = robot.base_regressor(&q, &v, &a);
        assert_close(
            "Y_b π_b = τ",
            &(y_b * pi_b),
            &robot.inverse_dynamics(&q, &v, &a),
        );
        let y: SMatrix<f64, V, PP> = robot.regressor(&q, &v, &a);
        for (b, &k) in indices.iter().enumerate() {
            assert_eq!(
                y_b.column(b),
                y.column(k),
                "{name}: Y_b column {b} is Y's {k}"
            );
        }
        let other = SVector::<f64, PP>::from_fn(|_, _| rng.normal());
        let k_pi = robot.to_base_parameters::<PP>(&other);
        assert_close("Y π' = Y_b K π'", &(y_b * k_pi), &(y * other));
        let y_rb = robot.base_regressor_reference(&q, &v, &v_r, &a_r);
        let y_r: SMatrix<f64, V, PP> = robot.regressor_reference(&q, &v, &v_r, &a_r);
        assert_close("Y_rb K π' = Y_r π'", &(y_rb * k_pi), &(y_r * other));
    }
}

#[test]
fn the_parameter_functions_are_the_dynamics_linear_in_pi() {
    let mut rng = Rng::new(2703);
    let robot = floating_tree(&mut rng);
    let nominal: SVector<f64, P> = robot.parameters();
    for _ in 0..STATES {
        let (q, [v, a, ..]) = state::<NQ, NV>(&mut rng);
        assert_close(
            "τ(π)",
            &robot.inverse_dynamics_with(&q, &v, &a, &nominal),
            &robot.inverse_dynamics(&q, &v, &a),
        );
        let m = robot.mass_matrix_with(&q, &nominal) - robot.mass_matrix(&q);
        assert!(m.norm() < TOL * robot.mass_matrix(&q).norm(), "M(π) = M");
        let other = SVector::<f64, P>::from_fn(|_, _| rng.normal());
        let y: SMatrix<f64, NV, P> = robot.regressor(&q, &v, &a);
        let tau = robot.inverse_dynamics_with(&q, &v, &a, &other);
        assert_close("τ(π') = Y π'", &tau, &(y * other));
        let split =
            robot.mass_matrix_with(&q, &other) * a + robot.nonlinear_effects_with(&q, &v, &other);
        assert_close("M(π') a + n(π') = τ(π')", &split, &tau);
    }
}
