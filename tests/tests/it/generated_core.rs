//! Generated against generic on the core robots (`robots_core`): every registry function group
//! of the SCARA (robot, regressor, parameters, derivatives, frames, centroidal) and of Solo12 on
//! its free-flying base, compared with the generic algorithms at seeded random states, to 1e-12
//! relative (derivatives 1e-10). A module of both test binaries, `it` and the x86-64-v3 step's
//! `v3` (built with FMA); the other robots of robots/ are `generated.rs`, in `it` only, with
//! these comparisons.

use crate::robots_core::{Scara, Solo12};
use dynctl_codegen::load_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    BaseRegressorModel, CentroidalModel, DerivativeModel, FloatingFramesModel, FloatingModel,
    FrameId, FramesModel, Function, GenericBaseModel, GenericModel, ParameterModel, RegressorModel,
    RobotModel,
};
use dynctl_test_dispatch::{
    expect_arm, floating_model_functions, group, Arguments, Dispatch, Output,
};
use dynctl_tests::{floating_model, rel_err, same_combination, workspace_path, Rng};

/// Generated against generic (different operation orders).
pub(crate) const TOL: f64 = 1e-12;

/// The inertial parameters π and π_b are constants the generator computes on the host and the
/// runtime at run time: equal up to round-off, which differs in the last bits when the two are
/// built with different float flags (the generator, a build-time tool, without FMA; the code
/// under test with it, as in the x86-64-v3 step), so a few ulps of the vector's norm.
const CONSTANTS_TOL: f64 = 1e-14;

/// Compares `generated` with the generic model of the same description and tip.
pub(crate) fn compare<const N: usize, R: RobotModel<N>>(
    generated: &R,
    file: &str,
    tip: &str,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).unwrap();
    assert_eq!(
        generated.joint_names(),
        generic.joint_names(),
        "{file}: joint order"
    );
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let args = Arguments {
            q: SVector::<f64, N>::from_column_slice(&rng.configuration(&model)),
            qd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
            qdd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
            tau: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
        };
        for f in group(Group::Robot) {
            let a = expect_arm(f, f.invoke(generated, &args));
            let b = expect_arm(f, f.invoke(&generic, &args));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(e < TOL, "{file}: {}: relative error {e:e}", f.name());
        }
    }
}

/// Compares the regressor traits of `generated` with the generic model's: every regressor
/// function at seeded random states to 1e-12, the parameters, base parameters and their map to
/// round-off ([`CONSTANTS_TOL`]), the names to their printed digits, the indices and the
/// actuators exactly.
pub(crate) fn compare_regressors<const N: usize, const P: usize, const B: usize, R>(
    generated: &R,
    file: &str,
    seed: u64,
) where
    R: RegressorModel<N, P> + BaseRegressorModel<N, B>,
{
    let model = load_model(workspace_path(file)).unwrap();
    let generic: GenericBaseModel<N, B> = GenericModel::<N>::new(model.clone(), None)
        .and_then(GenericModel::with_base_parameters)
        .unwrap();
    let pi = RegressorModel::<N, P>::parameters(&generic);
    let e = rel_err(generated.parameters().as_slice(), pi.as_slice(), 1.0);
    assert!(e < CONSTANTS_TOL, "{file}: π: relative error {e:e}");
    let (a, b) = (generated.base_parameters(), generic.base_parameters());
    let e = rel_err(a.as_slice(), b.as_slice(), 1.0);
    assert!(e < CONSTANTS_TOL, "{file}: π_b: relative error {e:e}");
    for (a, b) in generated
        .base_parameter_names()
        .iter()
        .zip(generic.base_parameter_names())
    {
        assert!(
            same_combination(a, b),
            "{file}: base parameter `{a}` vs `{b}`"
        );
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
    assert!(e < CONSTANTS_TOL, "{file}: K: relative error {e:e}");
    assert_eq!(
        RegressorModel::<N, P>::actuators(generated),
        RegressorModel::<N, P>::actuators(&generic)
    );
    let mut rng = Rng::new(seed);
    for _ in 0..5 {
        let mut v = || SVector::<f64, N>::from_column_slice(&rng.normal_vec(N));
        let x = [v(), v(), v(), v(), v()];
        let x = [
            SVector::from_column_slice(&rng.configuration(&model)),
            x[1],
            x[2],
            x[3],
            x[4],
        ];
        for f in group(Group::Regressor).chain(group(Group::BaseRegressor)) {
            let a = expect_arm(f, f.invoke_regressor::<f64, R, N, P, B>(generated, &x));
            let out = f.invoke_regressor::<f64, GenericBaseModel<N, B>, N, P, B>(&generic, &x);
            let b = expect_arm(f, out);
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(e < TOL, "{file}: {}: relative error {e:e}", f.name());
        }
    }
}

/// Compares the [`DerivativeModel`] of `generated` with the generic model's at seeded random
/// states, every derivative function to 1e-10 relative.
pub(crate) fn compare_derivatives<const N: usize, R: DerivativeModel<N>>(
    generated: &R,
    file: &str,
    seed: u64,
) {
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), None).unwrap();
    let mut rng = Rng::new(seed);
    for _ in 0..10 {
        let mut v = || SVector::<f64, N>::from_column_slice(&rng.normal_vec(N));
        let (qd, qdd, tau) = (v(), v(), v());
        let q = SVector::<f64, N>::from_column_slice(&rng.configuration(&model));
        let args = Arguments { q, qd, qdd, tau };
        for f in group(Group::Derivatives) {
            let a = expect_arm(f, f.invoke_derivatives(generated, &args));
            let b = expect_arm(f, f.invoke_derivatives(&generic, &args));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(
                e < DERIVATIVE_TOL,
                "{file}: {}: relative error {e:e}",
                f.name()
            );
        }
    }
}

/// Generated against generic derivatives (the bound: the traced model is the
/// regrouped one, so roundings differ).
const DERIVATIVE_TOL: f64 = 1e-10;

/// Compares the `FramesModel` and `CentroidalModel` of `generated` with the generic model's:
/// every frame's pose, J and J̇q̇, the centre of mass, its Jacobian, A_G and Ȧ_G q̇ at seeded
/// random states to 1e-12, the frame names and the total mass exactly.
pub(crate) fn compare_frames<const N: usize, const F: usize, R>(
    generated: &R,
    file: &str,
    frames: [&str; F],
    seed: u64,
) where
    R: FramesModel<N, F> + CentroidalModel<N>,
{
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), None)
        .and_then(|g| g.with_frames(frames))
        .unwrap();
    assert_eq!(generated.frame_names(), frames, "{file}: frame names");
    assert_eq!(generated.total_mass(), generic.total_mass(), "{file}: mass");
    let mut rng = Rng::new(seed);
    for _ in 0..10 {
        let args = rng.arguments::<N>(&model);
        for f in group(Group::Frames) {
            for frame in FrameId::<F>::all() {
                let a = expect_arm(f, f.invoke_frames(generated, frame, &args));
                let b = expect_arm(f, f.invoke_frames(&generic, frame, &args));
                let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
                let name = frames[frame.index()];
                assert!(e < TOL, "{file}: {} of {name}: error {e:e}", f.name());
            }
        }
        for f in group(Group::Centroidal) {
            let a = expect_arm(f, f.invoke_centroidal(generated, &args));
            let b = expect_arm(f, f.invoke_centroidal(&generic, &args));
            let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
            assert!(e < TOL, "{file}: {}: relative error {e:e}", f.name());
        }
    }
}

/// The parameter functions (`ParameterModel`) of `generated` at parameters π' near its own
/// equal the generic model's to 1e-12, and at its own π its plain functions.
pub(crate) fn compare_parameters<const N: usize, const P: usize, R>(
    generated: &R,
    file: &str,
    tip: &str,
    seed: u64,
) where
    R: ParameterModel<N, P> + RegressorModel<N, P> + RobotModel<N>,
{
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).unwrap();
    let nominal = RegressorModel::<N, P>::parameters(generated);
    let mut rng = Rng::new(seed);
    for _ in 0..5 {
        let q = SVector::<f64, N>::from_column_slice(&rng.configuration(&model));
        let mut v = || SVector::<f64, N>::from_column_slice(&rng.normal_vec(N));
        let (qd, qdd) = (v(), v());
        let x = Arguments {
            q,
            qd,
            qdd,
            tau: SVector::zeros(),
        };
        let pi = SVector::<f64, P>::from_fn(|k, _| nominal[k] * (1.0 + 0.01 * k as f64));
        let plain = generated.inverse_dynamics(&q, &qd, &qdd);
        check_parameter_functions(file, (&pi, &nominal), plain.as_slice(), |f, pi| {
            let of = |o: Option<Output<f64, N>>| expect_arm(f, o).to_vec();
            [
                of(f.invoke_parameters(generated, &x, pi)),
                of(f.invoke_parameters(&generic, &x, pi)),
            ]
        });
    }
}

/// The parameter functions at one state, on either base: each function of
/// [`Group::Parameters`] at the parameters `pi` has the same result on the generated model as
/// on the generic one, to [`TOL`], and the generated `τ` at its own parameters `nominal` is
/// its plain `τ`, `tau`. `call(f, π)` is `f` with the parameters π on the generated and on the
/// generic model (`ParameterModel` or `FloatingParameterModel`, by the dispatchers).
pub(crate) fn check_parameter_functions<const P: usize>(
    file: &str,
    (pi, nominal): (&SVector<f64, P>, &SVector<f64, P>),
    tau: &[f64],
    call: impl Fn(Function, &SVector<f64, P>) -> [Vec<f64>; 2],
) {
    for f in group(Group::Parameters) {
        let [a, b] = call(f, pi);
        let e = rel_err(&a, &b, 1.0);
        assert!(e < TOL, "{file}: {}: relative error {e:e}", f.name());
    }
    let [with_nominal, _] = call(Function::InverseDynamicsWith, nominal);
    let e = rel_err(&with_nominal, tau, 1.0);
    assert!(e < TOL, "{file}: τ at its own π: relative error {e:e}");
}

#[test]
fn scara() {
    compare(&Scara, "robots/scara.urdf", Scara::TIP, 4);
}

#[test]
fn derivatives_scara() {
    compare_derivatives::<4, _>(&Scara, "robots/scara.urdf", 13);
}

#[test]
fn frames_and_centroidal_scara() {
    compare_frames(&Scara, "robots/scara.urdf", Scara::FRAME_NAMES, 13);
}

#[test]
fn regressors_scara() {
    let scara = "robots/scara.urdf";
    compare_regressors::<4, 40, { Scara::BASE_PARAMETERS.len() }, _>(&Scara, scara, 10);
}

#[test]
fn scara_parameters_as_input() {
    compare_parameters::<4, 40, _>(&Scara, "robots/scara.urdf", Scara::TIP, 20);
}

/// Solo-12 on its free-flying base: every floating-model, centroidal and frame function of the
/// generated type equals `GenericFloatingModel`'s at seeded random states (unit quaternions, the base
/// anywhere in a 2 m box) to 1e-12 relative.
#[test]
fn solo12_floating_base() {
    let file = "robots/solo12.urdf";
    let generic = floating_model::<19, 18>(file)
        .with_frames(Solo12::FRAME_NAMES)
        .unwrap();
    let joints: Vec<&str> = Solo12.joint_names().collect();
    assert_eq!(joints, generic.joint_names().collect::<Vec<_>>());
    assert_eq!(Solo12.frame_names(), generic.frame_names());
    let mut rng = Rng::new(12);
    for _ in 0..20 {
        let args = rng.floating_arguments(&generic);
        // The dynamics, centroidal and frame functions and the fused terms over all frames
        // (the same for every `frame`), for each frame.
        for f in floating_model_functions() {
            for frame in FrameId::<5>::all() {
                let a = expect_arm(f, f.invoke_floating(&Solo12, frame, &args));
                let b = expect_arm(f, f.invoke_floating(&generic, frame, &args));
                let e = rel_err(&a.to_vec(), &b.to_vec(), 1.0);
                let name = Solo12::FRAME_NAMES[frame.index()];
                assert!(
                    e < TOL,
                    "{file}: {} ({name}): relative error {e:e}",
                    f.name()
                );
            }
        }
    }
}
