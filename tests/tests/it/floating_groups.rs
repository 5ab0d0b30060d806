//! The opt-in groups of a floating description (`floating_base = true` with `regressor`,
//! `parameters`, `derivatives`): the generated `FloatingRegressorModel`,
//! `FloatingBaseRegressorModel`, `FloatingParameterModel` and `FloatingDerivativeModel` of a
//! three-joint tree on a free flyer (small, so cheap to compile)
//! against `GenericFloatingModel`'s at seeded random states: every function to 1e-12, the
//! constants (π, π_b, K) to round-off, the names to their printed digits, the indices exactly;
//! and each of those functions, generated and generic, on `F64x4` lanes (one state per lane)
//! equal to the `f64` call on each state bit for bit (the `tests/lanes.rs` property, here so
//! that the robot is generated once).

use crate::generated_core::check_parameter_functions;
use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_macros::robot_model;
use dynctl_runtime::nalgebra::{SMatrix, SVector};
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    F64x4, FloatingBaseRegressorModel, FloatingDerivativeModel, FloatingModel,
    FloatingParameterModel, FloatingRegressorModel, GenericFloatingBaseModel, GenericFloatingModel,
    Lanes, Real,
};
use dynctl_test_dispatch::{expect_arm, group, Dispatch, FloatingArguments, Output};
use dynctl_tests::{rel_err, same_combination, workspace_path, Rng};

robot_model!(
    "data/floating_tree.urdf",
    name = FloatingTree,
    floating_base = true,
    regressor = true,
    parameters = true,
    derivatives = true
);

/// Agreement of generated and generic code (different operation orders).
const TOL: f64 = 1e-12;
/// The constants are computed on the host at generation and at run time here: equal up to the
/// round-off of different float flags (see `generated.rs`).
const CONSTANTS_TOL: f64 = 1e-14;
const FILE: &str = "tests/data/floating_tree.urdf";
/// Its NQ, NV, P = 10 (3 + 1) and B.
const NQ: usize = 10;
const NV: usize = 9;
const P: usize = 40;
const B: usize = FloatingTree::BASE_PARAMETERS.len();

/// The generic model of the same description with its base parameters.
fn generic() -> GenericFloatingBaseModel<NQ, NV, B> {
    const FLOATING: ParseOptions = ParseOptions {
        floating_base: true,
        ..ParseOptions::DEFAULT
    };
    let model = load_model_with(workspace_path(FILE), FLOATING)
        .unwrap()
        .model;
    GenericFloatingModel::<NQ, NV>::new(model)
        .and_then(GenericFloatingModel::with_base_parameters)
        .unwrap()
}

/// A state `(q, [v, a, v_r, a_r])` of the floating model.
fn state(
    rng: &mut Rng,
    robot: &impl FloatingModel<NQ, NV>,
) -> (SVector<f64, NQ>, [SVector<f64, NV>; 4]) {
    let x = rng.floating_arguments(robot);
    let v_r = SVector::from_column_slice(&rng.normal_vec(NV));
    let a_r = SVector::from_column_slice(&rng.normal_vec(NV));
    (x.q, [x.v, x.a, v_r, a_r])
}

#[test]
fn floating_regressors_equal_the_generic_model() {
    let generic = generic();
    let generated = FloatingTree;
    let pi = FloatingRegressorModel::<NQ, NV, P>::parameters(&generic);
    let e = rel_err(generated.parameters().as_slice(), pi.as_slice(), 1.0);
    assert!(e < CONSTANTS_TOL, "π: relative error {e:e}");
    let e = rel_err(
        generated.base_parameters().as_slice(),
        generic.base_parameters().as_slice(),
        1.0,
    );
    assert!(e < CONSTANTS_TOL, "π_b: relative error {e:e}");
    for (a, b) in generated
        .base_parameter_names()
        .iter()
        .zip(generic.base_parameter_names())
    {
        assert!(same_combination(a, b), "base parameter `{a}` vs `{b}`");
    }
    assert_eq!(
        generated.base_parameter_indices(),
        generic.base_parameter_indices()
    );
    let (a, b) = (
        generated.base_parameter_map::<P>(),
        generic.base_parameter_map::<P>(),
    );
    let e = rel_err(a.as_slice(), b.as_slice(), 1.0);
    assert!(e < CONSTANTS_TOL, "K: relative error {e:e}");
    let a: Vec<_> = FloatingRegressorModel::<NQ, NV, P>::actuators(&generated).collect();
    let b: Vec<_> = FloatingRegressorModel::<NQ, NV, P>::actuators(&generic).collect();
    assert_eq!(a, b, "the actuators");
    let mut rng = Rng::new(2704);
    for _ in 0..10 {
        let x = state(&mut rng, &generic);
        for f in group(Group::Regressor).chain(group(Group::BaseRegressor)) {
            let a = f.invoke_floating_regressor::<f64, _, NQ, NV, P, B>(&generated, &x);
            let b = f.invoke_floating_regressor::<f64, _, NQ, NV, P, B>(&generic, &x);
            let (a, b) = (expect_arm(f, a), expect_arm(f, b));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(e < TOL, "{FILE}: {}: relative error {e:e}", f.name());
        }
    }
}

#[test]
fn floating_parameter_functions_equal_the_generic_model() {
    let generic = generic();
    let mut rng = Rng::new(2705);
    let nominal = SVector::<f64, P>::from_column_slice(&FloatingTree::PARAMETERS);
    for _ in 0..10 {
        let x = rng.floating_arguments(&generic);
        let pi = SVector::<f64, P>::from_fn(|k, _| nominal[k] + 0.1 * rng.normal());
        let plain = FloatingTree.inverse_dynamics(&x.q, &x.v, &x.a);
        check_parameter_functions(FILE, (&pi, &nominal), plain.as_slice(), |f, pi| {
            let of = |o: Option<Output<f64, NV>>| expect_arm(f, o).to_vec();
            [
                of(f.invoke_floating_parameters(&FloatingTree, &x, pi)),
                of(f.invoke_floating_parameters(generic.generic(), &x, pi)),
            ]
        });
    }
}

#[test]
fn floating_derivatives_equal_the_generic_model() {
    let generic = generic();
    let mut rng = Rng::new(2706);
    for _ in 0..10 {
        let x = rng.floating_arguments(&generic);
        for f in group(Group::Derivatives) {
            let a = expect_arm(f, f.invoke_floating_derivatives(&FloatingTree, &x));
            let b = expect_arm(f, f.invoke_floating_derivatives(generic.generic(), &x));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(
                e < DERIVATIVES_TOL,
                "{FILE}: {}: relative error {e:e}",
                f.name()
            );
        }
    }
}

/// Generated and generic derivatives take different routes (the cheapest traced method
/// against the first), so they agree to the derivatives' rounding, as in `generated.rs`.
const DERIVATIVES_TOL: f64 = 1e-10;

/// One lane-scalar vector from the per-state vectors: lane `k` is `states[k]`.
fn pack<L: Lanes<f64>, const R: usize>(states: &[SVector<f64, R>]) -> SVector<L, R> {
    SVector::from_fn(|i, _| L::from_fn(|k| states[k][i]))
}

/// A state `(q, [v, a, v_r, a_r])` (or `[v, a, τ, _]`).
type State<T> = (SVector<T, NQ>, [SVector<T, NV>; 4]);

/// A parameter function's values at a state and a π.
type PerState<'a> = dyn Fn(&State<f64>, &SVector<f64, P>) -> Vec<f64> + 'a;

/// The dispatcher's arguments of a state `(q, [v, a, τ, _])`.
fn arguments<T: Real>(
    (q, [v, a, tau, _]): &(SVector<T, NQ>, [SVector<T, NV>; 4]),
) -> FloatingArguments<T, NQ, NV> {
    FloatingArguments {
        q: *q,
        v: *v,
        a: *a,
        tau: *tau,
    }
}

/// Asserts that lane `k` of `lanes` is bit for bit `scalars[k]`, for every lane.
fn assert_lanes_equal<L: Lanes<f64>>(what: &str, lanes: &[L], scalars: &[Vec<f64>]) {
    for (k, scalar) in scalars.iter().enumerate() {
        let lane: Vec<f64> = lanes.iter().map(|v| v.lane(k)).collect();
        assert_eq!(&lane, scalar, "{what}: lane {k}");
    }
}

/// The regressor functions of `regressors` and the parameter and derivative functions of
/// `robot` on `L` lanes against `f64`.
fn lanes_equal_scalar<L, R, D>(regressors: &R, robot: &D, seed: u64)
where
    L: Lanes<f64>,
    R: FloatingRegressorModel<NQ, NV, P> + FloatingBaseRegressorModel<NQ, NV, B>,
    D: FloatingParameterModel<NQ, NV, P> + FloatingDerivativeModel<NQ, NV>,
{
    let mut rng = Rng::new(seed);
    let xs: Vec<_> = (0..L::LANES).map(|_| state(&mut rng, robot)).collect();
    let pv = |k: usize| pack::<L, NV>(&xs.iter().map(|x| x.1[k]).collect::<Vec<_>>());
    let packed = (
        pack::<L, NQ>(&xs.iter().map(|x| x.0).collect::<Vec<_>>()),
        [pv(0), pv(1), pv(2), pv(3)],
    );
    for f in group(Group::Regressor).chain(group(Group::BaseRegressor)) {
        let lanes = expect_arm(
            f,
            f.invoke_floating_regressor::<L, R, NQ, NV, P, B>(regressors, &packed),
        );
        let one = |x| {
            expect_arm(
                f,
                f.invoke_floating_regressor::<f64, R, NQ, NV, P, B>(regressors, x),
            )
            .to_vec()
        };
        assert_lanes_equal(
            f.name(),
            &lanes.to_vec(),
            &xs.iter().map(one).collect::<Vec<_>>(),
        );
    }
    let packed_arguments = arguments(&packed);
    for f in group(Group::Derivatives) {
        let lanes = expect_arm(f, f.invoke_floating_derivatives(robot, &packed_arguments));
        let one = |x| expect_arm(f, f.invoke_floating_derivatives(robot, &arguments(x))).to_vec();
        assert_lanes_equal(
            f.name(),
            &lanes.to_vec(),
            &xs.iter().map(one).collect::<Vec<_>>(),
        );
    }
    // The parameter functions at a π of the lanes' own (each lane a different π).
    let pis: Vec<SVector<f64, P>> = (0..L::LANES)
        .map(|_| SVector::from_fn(|_, _| rng.normal()))
        .collect();
    let pi = pack::<L, P>(&pis);
    let (q, [v, a, ..]) = &packed;
    let m: SMatrix<L, NV, NV> = robot.mass_matrix_with(q, &pi);
    let scalars =
        |f: &PerState| -> Vec<Vec<f64>> { xs.iter().zip(&pis).map(|(x, pi)| f(x, pi)).collect() };
    assert_lanes_equal(
        "mass_matrix_with",
        m.as_slice(),
        &scalars(&|x, pi| robot.mass_matrix_with(&x.0, pi).as_slice().to_vec()),
    );
    let n = robot.nonlinear_effects_with(q, v, &pi);
    assert_lanes_equal(
        "nonlinear_effects_with",
        n.as_slice(),
        &scalars(&|x, pi| {
            robot
                .nonlinear_effects_with(&x.0, &x.1[0], pi)
                .as_slice()
                .to_vec()
        }),
    );
    let tau = robot.inverse_dynamics_with(q, v, a, &pi);
    assert_lanes_equal(
        "inverse_dynamics_with",
        tau.as_slice(),
        &scalars(&|x, pi| {
            robot
                .inverse_dynamics_with(&x.0, &x.1[0], &x.1[1], pi)
                .as_slice()
                .to_vec()
        }),
    );
}

#[test]
fn floating_groups_on_lanes_equal_scalar_bit_for_bit() {
    lanes_equal_scalar::<F64x4, _, _>(&FloatingTree, &FloatingTree, 2707);
    let generic = generic();
    lanes_equal_scalar::<F64x4, _, _>(&generic, generic.generic(), 2708);
}
