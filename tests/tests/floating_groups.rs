//! The opt-in groups of a floating description (`floating_base = true` with `regressor`,
//! `parameters`): the generated `FloatingRegressorModel`, `FloatingBaseRegressorModel` and
//! `FloatingParameterModel` of a three-joint tree on a free flyer (small, so cheap to compile)
//! against `GenericFloatingModel`'s at seeded random states: every function to 1e-12, the
//! constants (π, π_b, K) to round-off, the names to their printed digits, the indices exactly.

use dynctl_codegen::{load_model_with, ParseOptions};
use dynctl_macros::robot_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    FloatingBaseRegressorModel, FloatingModel, FloatingParameterModel, FloatingRegressorModel,
    GenericFloatingBaseModel, GenericFloatingModel,
};
use dynctl_test_dispatch::{expect_arm, group, Dispatch};
use dynctl_tests::{rel_err, same_combination, workspace_path, Rng};

robot_model!(
    "data/floating_tree.urdf",
    name = FloatingTree,
    floating_base = true,
    regressor = true,
    parameters = true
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
    let robot = FloatingTree;
    let mut rng = Rng::new(2705);
    for _ in 0..10 {
        let (q, [v, a, ..]) = state(&mut rng, &generic);
        let pi =
            SVector::<f64, P>::from_fn(|k, _| FloatingTree::PARAMETERS[k] + 0.1 * rng.normal());
        let pairs = [
            (
                robot.mass_matrix_with(&q, &pi).as_slice().to_vec(),
                generic.mass_matrix_with(&q, &pi).as_slice().to_vec(),
            ),
            (
                robot
                    .nonlinear_effects_with(&q, &v, &pi)
                    .as_slice()
                    .to_vec(),
                generic
                    .nonlinear_effects_with(&q, &v, &pi)
                    .as_slice()
                    .to_vec(),
            ),
            (
                robot
                    .inverse_dynamics_with(&q, &v, &a, &pi)
                    .as_slice()
                    .to_vec(),
                generic
                    .inverse_dynamics_with(&q, &v, &a, &pi)
                    .as_slice()
                    .to_vec(),
            ),
        ];
        for (k, (a, b)) in pairs.into_iter().enumerate() {
            let e = rel_err(&a, &b, 1.0);
            assert!(
                e < TOL,
                "{FILE}: parameter function {k}: relative error {e:e}"
            );
        }
        let nominal = SVector::<f64, P>::from_column_slice(&FloatingTree::PARAMETERS);
        let tau = robot.inverse_dynamics_with(&q, &v, &a, &nominal);
        let e = rel_err(
            tau.as_slice(),
            robot.inverse_dynamics(&q, &v, &a).as_slice(),
            1.0,
        );
        assert!(e < TOL, "τ(π nominal) = τ: relative error {e:e}");
    }
}
