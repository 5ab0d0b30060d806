//! Every other robot in robots/ through `robot_model!` (the core robots are
//! `generated_core.rs`, also in the x86-64-v3 step's binary), compared with the generic
//! algorithms (`GenericModel`) at seeded random states: every registry function to 1e-12
//! relative; and non-finite, huge and far-out inputs.

use crate::generated_core::{
    compare, compare_derivatives, compare_frames, compare_parameters, compare_regressors, TOL,
};
use crate::robots::*;
use dynctl_codegen::load_model;
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Group;
use dynctl_runtime::{FrameId, FramesModel, GenericModel, RobotModel};
use dynctl_test_dispatch::{expect_arm, group, Arguments, Dispatch};
use dynctl_tests::{rel_err, workspace_path, Rng};

mod fused_frames;

#[test]
fn derivatives_ur5_panda() {
    compare_derivatives::<6, _>(&Ur5, "robots/ur5.urdf", 12);
    compare_derivatives::<9, _>(&Panda, "robots/panda.urdf", 14);
}

#[test]
fn frames_and_centroidal_panda() {
    compare_frames(&Panda, "robots/panda.urdf", Panda::FRAME_NAMES, 12);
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
fn regressors_ur5_puma560() {
    compare_regressors::<6, 60, { Ur5::BASE_PARAMETERS.len() }, _>(&Ur5, "robots/ur5.urdf", 8);
    let puma = "robots/puma560.yaml";
    compare_regressors::<6, 60, { Puma560::BASE_PARAMETERS.len() }, _>(&Puma560, puma, 9);
}

#[test]
fn ur5_parameters_as_input() {
    compare_parameters::<6, 60, _>(&Ur5, "robots/ur5.urdf", "tool0", 11);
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
