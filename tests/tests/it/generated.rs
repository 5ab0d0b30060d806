//! Every robot in robots/ through `robot_model!`, compared with the generic algorithms
//! (`GenericModel`) at seeded random states: every registry function to 1e-12 relative.

use crate::robots::*;
use dynctl_codegen::load_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Group;
use dynctl_runtime::{
    BaseRegressorModel, CentroidalModel, DerivativeModel, FloatingFramesModel, FloatingModel,
    FrameId, FramesModel, GenericBaseModel, GenericModel, ParameterModel, RegressorModel,
    RobotModel,
};
use dynctl_test_dispatch::{expect_arm, floating_model_functions, group, Arguments, Dispatch};
use dynctl_tests::{floating_model, rel_err, same_combination, workspace_path, Rng};

const TOL: f64 = 1e-12;

/// The inertial parameters π and π_b are constants the generator computes on the host and the
/// runtime at run time: equal up to round-off, which differs in the last bits when the two are
/// built with different float flags (the generator, a build-time tool, without FMA; the code
/// under test with it, as in the x86-64-v3 step), so a few ulps of the vector's norm.
const CONSTANTS_TOL: f64 = 1e-14;

mod fused_frames;

/// Compares `generated` with the generic model of the same description and tip.
fn compare<const N: usize, R: RobotModel<N>>(generated: &R, file: &str, tip: &str, seed: u64) {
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
fn compare_regressors<const N: usize, const P: usize, const B: usize, R>(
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
fn compare_derivatives<const N: usize, R: DerivativeModel<N>>(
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

#[test]
fn derivatives_ur5_scara_panda() {
    compare_derivatives::<6, _>(&Ur5, "robots/ur5.urdf", 12);
    compare_derivatives::<4, _>(&Scara, "robots/scara.urdf", 13);
    compare_derivatives::<9, _>(&Panda, "robots/panda.urdf", 14);
}

/// Compares the `FramesModel` and `CentroidalModel` of `generated` with the generic model's:
/// every frame's pose, J and J̇q̇, the centre of mass, its Jacobian, A_G and Ȧ_G q̇ at seeded
/// random states to 1e-12, the frame names and the total mass exactly.
fn compare_frames<const N: usize, const F: usize, R>(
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

#[test]
fn frames_and_centroidal_panda_scara() {
    compare_frames(&Panda, "robots/panda.urdf", Panda::FRAME_NAMES, 12);
    compare_frames(&Scara, "robots/scara.urdf", Scara::FRAME_NAMES, 13);
    // The generated enum addresses the same frames as the indices.
    for (k, frame) in PandaFrame::ALL.into_iter().enumerate() {
        assert_eq!(FrameId::<5>::from(frame), FrameId::new(k).unwrap());
    }
    let q = SVector::<f64, 9>::from([0.1, -0.4, 0.7, -1.2, -0.3, 1.5, 0.4, 0.01, 0.02]);
    let by_enum = Panda.frame_pose(PandaFrame::PandaHandTcp.into(), &q);
    let by_name = Panda.frame_pose(Panda.frame_id("panda_hand_tcp").unwrap(), &q);
    assert_eq!(by_enum, by_name);
    // The tip frame as one of the frames: the same pose as the single-tip API.
    assert_eq!(by_enum, Panda.forward_kinematics(&q));
    assert_eq!(FrameId::<5>::new(5), None);
}

#[test]
fn regressors_ur5_puma560_scara() {
    compare_regressors::<6, 60, { Ur5::BASE_PARAMETERS.len() }, _>(&Ur5, "robots/ur5.urdf", 8);
    let puma = "robots/puma560.yaml";
    compare_regressors::<6, 60, { Puma560::BASE_PARAMETERS.len() }, _>(&Puma560, puma, 9);
    let scara = "robots/scara.urdf";
    compare_regressors::<4, 40, { Scara::BASE_PARAMETERS.len() }, _>(&Scara, scara, 10);
}

#[test]
fn ur5_parameters_as_input() {
    let model = load_model(workspace_path("robots/ur5.urdf")).unwrap();
    let generic = GenericModel::<6>::new(model.clone(), Some("tool0")).unwrap();
    let mut rng = Rng::new(11);
    for _ in 0..5 {
        let q = SVector::<f64, 6>::from_column_slice(&rng.configuration(&model));
        let mut v = || SVector::<f64, 6>::from_column_slice(&rng.normal_vec(6));
        let (qd, qdd) = (v(), v());
        let pi = SVector::<f64, 60>::from_fn(|k, _| Ur5::PARAMETERS[k] * (1.0 + 0.01 * k as f64));
        let pairs = [
            (
                Ur5.mass_matrix_with(&q, &pi).as_slice().to_vec(),
                generic.mass_matrix_with(&q, &pi).as_slice().to_vec(),
            ),
            (
                Ur5.nonlinear_effects_with(&q, &qd, &pi).as_slice().to_vec(),
                generic
                    .nonlinear_effects_with(&q, &qd, &pi)
                    .as_slice()
                    .to_vec(),
            ),
            (
                Ur5.inverse_dynamics_with(&q, &qd, &qdd, &pi)
                    .as_slice()
                    .to_vec(),
                generic
                    .inverse_dynamics_with(&q, &qd, &qdd, &pi)
                    .as_slice()
                    .to_vec(),
            ),
        ];
        for (a, b) in pairs {
            assert!(rel_err(&a, &b, 1.0) < TOL);
        }
        let nominal = SVector::<f64, 60>::from_column_slice(&Ur5::PARAMETERS);
        let tau = Ur5.inverse_dynamics_with(&q, &qd, &qdd, &nominal);
        assert!(
            rel_err(
                tau.as_slice(),
                Ur5.inverse_dynamics(&q, &qd, &qdd).as_slice(),
                1.0
            ) < TOL
        );
    }
}

#[test]
fn planar_2r() {
    compare(&Planar2r, "robots/planar_2r.urdf", "tool", 1);
    assert_eq!(Planar2r::TIP, "tool");
}

#[test]
fn planar_2r_dh() {
    let tip = load_model(workspace_path("robots/planar_2r.yaml")).unwrap();
    let tip = tip.frames[tip.default_tip()].name.clone();
    compare(&Planar2rDh, "robots/planar_2r.yaml", &tip, 2);
}

#[test]
fn puma560() {
    compare(&Puma560, "robots/puma560.yaml", Puma560::TIP, 3);
}

#[test]
fn scara() {
    compare(&Scara, "robots/scara.urdf", Scara::TIP, 4);
}

#[test]
fn ur5() {
    compare(&Ur5, "robots/ur5.urdf", "tool0", 5);
}

#[test]
fn panda() {
    compare(&Panda, "robots/panda.urdf", Panda::TIP, 6);
}

#[test]
fn quad_panda_split_into_pieces() {
    // `robots::QUAD_PANDA_LAST_PIECES` names the last piece of each split function.
    assert!(QUAD_PANDA_LAST_PIECES.iter().all(|p| !p.is_null()));
    compare(&QuadPanda, "robots/quad_panda.urdf", QuadPanda::TIP, 7);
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

#[test]
fn f32_evaluation_is_close() {
    let q = SVector::<f32, 6>::from([0.1, -0.4, 0.7, 0.2, -0.3, 0.5]);
    let m32 = Ur5.mass_matrix(&q);
    let m64 = Ur5.mass_matrix(&q.map(f64::from));
    assert!(rel_err(m32.map(f64::from).as_slice(), m64.as_slice(), 1.0) < 1e-5);
}

/// The four argument vectors of `args`, mutably, in [`Arguments`] order (q, q̇, q̈, τ).
fn slots<const N: usize>(args: &mut Arguments<f64, N>) -> [&mut SVector<f64, N>; 4] {
    [&mut args.q, &mut args.qd, &mut args.qdd, &mut args.tau]
}

/// Every `RobotModel` function of `robot` at `args`, each output flattened.
fn outputs<const N: usize, R: RobotModel<N>>(robot: &R, args: &Arguments<f64, N>) -> Vec<Vec<f64>> {
    group(Group::Robot)
        .map(|f| expect_arm(f, f.invoke(robot, args)).to_vec())
        .collect()
}

/// NaN and ±∞ in one entry of one argument, for `robot` (generated or generic): every function
/// returns (no panic), and an output entry that stays finite does not depend on that entry (it
/// equals the entry computed with two other finite values there): a non-finite input never
/// yields a finite wrong value.
fn non_finite_propagates<const N: usize, R: RobotModel<N>>(robot: &R, file: &str, seed: u64) {
    let model = load_model(workspace_path(file)).unwrap();
    let mut rng = Rng::new(seed);
    let base = Arguments {
        q: SVector::<f64, N>::from_column_slice(&rng.configuration(&model)),
        qd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
        qdd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
        tau: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)),
    };
    for slot in 0..4 {
        for k in [0, N / 2, N - 1] {
            let with = |x: f64| {
                let mut a = base;
                slots(&mut a)[slot][k] = x;
                outputs(robot, &a)
            };
            let (v1, v2) = (with(0.3), with(-1.7));
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let out = with(bad);
                for (f, ((o, a), b)) in out.iter().zip(&v1).zip(&v2).enumerate() {
                    for (i, x) in o.iter().enumerate() {
                        let independent = *x == a[i] && *x == b[i];
                        assert!(
                            !x.is_finite() || independent,
                            "{file}: function {f}, argument {slot}[{k}] = {bad}: entry {i} is \
                             {x}, but {} and {} with finite values there",
                            a[i],
                            b[i]
                        );
                    }
                }
            }
        }
    }
}

/// Huge but representable inputs (q within the limits, q̇ of 1e100, q̈ and τ of 1e200: results near
/// 1e200, below f64's 1.8e308) are computed without premature overflow, and generated = generic
/// there.
fn huge_inputs_agree<const N: usize, R: RobotModel<N>>(generated: &R, file: &str, tip: &str) {
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<N>::new(model.clone(), Some(tip)).unwrap();
    let mut rng = Rng::new(17);
    let args = Arguments {
        q: SVector::<f64, N>::from_column_slice(&rng.configuration(&model)),
        qd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)) * 1e100,
        qdd: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)) * 1e200,
        tau: SVector::<f64, N>::from_column_slice(&rng.normal_vec(N)) * 1e200,
    };
    for (f, (a, b)) in outputs(generated, &args)
        .iter()
        .zip(outputs(&generic, &args))
        .enumerate()
    {
        assert!(
            a.iter().all(|x| x.is_finite()),
            "{file}: function {f}: {a:?}"
        );
        assert!(
            b.iter().all(|x| x.is_finite()),
            "{file}: function {f}: {b:?}"
        );
        // Max-norm relative error: `rel_err`'s 2-norm would square 1e200 into ∞.
        let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        let e = a
            .iter()
            .zip(&b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
            / scale;
        assert!(e < 1e-9, "{file}: function {f}: relative error {e:e}");
    }
}

#[test]
fn non_finite_and_huge_inputs() {
    let cases: [(&str, &str); 2] = [
        ("robots/ur5.urdf", "tool0"),
        ("robots/panda.urdf", Panda::TIP),
    ];
    non_finite_propagates(&Ur5, cases[0].0, 12);
    non_finite_propagates(&Panda, cases[1].0, 13);
    for (file, tip) in cases {
        let model = load_model(workspace_path(file)).unwrap();
        match model.dof() {
            6 => {
                non_finite_propagates(&GenericModel::<6>::new(model, Some(tip)).unwrap(), file, 14)
            }
            9 => {
                non_finite_propagates(&GenericModel::<9>::new(model, Some(tip)).unwrap(), file, 15)
            }
            d => panic!("{file}: {d} joints"),
        }
    }
    huge_inputs_agree(&Ur5, cases[0].0, cases[0].1);
    huge_inputs_agree(&Panda, cases[1].0, cases[1].1);
}

/// Configurations far outside the joint limits. Revolute angles of about 1e6 rad (beyond the
/// 2¹⁹ of the vectorised sin/cos, so its library fallback) change nothing: every function agrees
/// to `TOL` as within the limits. Prismatic coordinates of about 1e6 m (the Panda's fingers) make
/// M ill-conditioned (cond(M) about 1e13: the fingers' masses at 1e6 m lever arms): M still
/// agrees to `TOL`, but M⁻¹ can only agree to about cond(M)·ε, and the generic M⁻¹ differs from
/// nalgebra's LU inverse of the same M as much. So the difference there is conditioning, not
/// the trigonometry and not a defect of either side.
#[test]
fn far_outside_the_limits() {
    use dynctl_runtime::JointKind;
    let file = "robots/panda.urdf";
    let model = load_model(workspace_path(file)).unwrap();
    let generic = GenericModel::<9>::new(model.clone(), Some(Panda::TIP)).unwrap();
    let mut rng = Rng::new(21);
    for kind in [JointKind::Revolute, JointKind::Prismatic] {
        for _ in 0..10 {
            let mut q = SVector::<f64, 9>::from_column_slice(&rng.configuration(&model));
            for (j, joint) in model.joints.iter().enumerate() {
                if joint.kind == kind {
                    q[j] = 1e6 * rng.normal_vec(1)[0];
                }
            }
            let (m, m_generic) = (Panda.mass_matrix(&q), generic.mass_matrix(&q));
            let e_m = rel_err(m.as_slice(), m_generic.as_slice(), 1.0);
            assert!(e_m < TOL, "{kind:?} far out: M relative error {e_m:e}");
            let inv = Panda.mass_matrix_inverse(&q);
            let inv_generic = generic.mass_matrix_inverse(&q);
            let e_inv = rel_err(inv.as_slice(), inv_generic.as_slice(), 1.0);
            let sv = m_generic.svd(false, false).singular_values;
            let cond = sv.max() / sv.min();
            // cond(M)·ε with a factor 100 for the length of the elimination.
            let bound = (100.0 * cond * f64::EPSILON).max(TOL);
            assert!(
                e_inv < bound,
                "{kind:?} far out: M⁻¹ relative error {e_inv:e}, cond(M) {cond:e}"
            );
            if kind == JointKind::Revolute {
                assert!(
                    cond < 1e4,
                    "revolute angles do not change cond(M): {cond:e}"
                );
                let args = Arguments {
                    q,
                    qd: SVector::<f64, 9>::from_column_slice(&rng.normal_vec(9)),
                    qdd: SVector::<f64, 9>::from_column_slice(&rng.normal_vec(9)),
                    tau: SVector::<f64, 9>::from_column_slice(&rng.normal_vec(9)),
                };
                for (f, (a, b)) in outputs(&Panda, &args)
                    .iter()
                    .zip(outputs(&generic, &args))
                    .enumerate()
                {
                    let e = rel_err(a, &b, 1.0);
                    assert!(
                        e < TOL,
                        "revolute far out: function {f}: relative error {e:e}"
                    );
                }
            } else {
                assert!(
                    cond > 1e10,
                    "1e6 m fingers make M ill-conditioned: {cond:e}"
                );
                let lu = m_generic.try_inverse().unwrap();
                let e_lu = rel_err(inv_generic.as_slice(), lu.as_slice(), 1.0);
                assert!(e_lu < bound, "generic M⁻¹ vs LU {e_lu:e}, cond(M) {cond:e}");
            }
        }
    }
}
