//! Properties of the generic algorithms on a planar 2R arm (closed form) and on seeded random
//! kinematic trees: M symmetric positive definite, Ṁ − 2C skew, RNEA = M q̈ + C q̇ + g,
//! ABA ∘ RNEA = identity, ½ q̇ᵀ M q̇ = kinetic energy, J and J̇q̇ against finite differences,
//! LTDL inverse, and the `GenericModel` trait implementation against the algorithms.

use dynctl_runtime::algorithms as alg;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::{DMatrix, DVector, SVector};
use dynctl_runtime::spatial::{Pose, Vec3};
use dynctl_runtime::{Dynamic, GenericModel, JointKind, Model, RobotModel, Root};
use dynctl_test_rng::Rng;

use crate::tree_support;
use tree_support::{frame, joint, random_tree};

// Planar 2R in the x–z plane, joints about −y so positive q lifts the links against gravity −z.
const L1: f64 = 1.0;
const LC1: f64 = 0.5;
const LC2: f64 = 0.4;
const M1: f64 = 1.5;
const M2: f64 = 0.8;
const I1: f64 = 0.12; // about the com, axis y
const I2: f64 = 0.07;
const G: f64 = 9.81;

fn planar_2r() -> Model {
    let axis = [0.0, -1.0, 0.0];
    let id = Pose::identity();
    let off = Pose {
        rot: rpy_matrix([0.0; 3]),
        trans: Vec3([L1, 0.0, 0.0]),
    };
    let in1 = body_inertia(
        M1,
        [LC1, 0.0, 0.0],
        rpy_matrix([0.0; 3]),
        [0.01, I1, I1, 0.0, 0.0, 0.0],
    );
    let in2 = body_inertia(
        M2,
        [LC2, 0.0, 0.0],
        rpy_matrix([0.0; 3]),
        [0.01, I2, I2, 0.0, 0.0, 0.0],
    );
    Model {
        name: "planar_2r".into(),
        base: "base".into(),
        joints: vec![
            joint("j1", None, JointKind::Revolute, axis, id, in1),
            joint("j2", Some(0), JointKind::Revolute, axis, off, in2),
        ],
        frames: vec![
            frame("base", None, id),
            frame("j1_link", Some(0), id),
            frame("j2_link", Some(1), id),
            frame(
                "tip",
                Some(1),
                Pose {
                    rot: rpy_matrix([0.0; 3]),
                    trans: Vec3([0.9, 0.0, 0.0]),
                },
            ),
        ],
        gravity: [0.0, 0.0, -G],
        root: Root::Fixed,
    }
}

fn mass_matrix(m: &Model, q: &[f64]) -> DMatrix<f64> {
    let n = m.dof();
    let mut out = DMatrix::zeros(n, n);
    alg::crba::<f64, Dynamic>(m, q, out.as_mut_slice());
    out
}
fn coriolis_matrix(m: &Model, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = m.dof();
    let mut out = DMatrix::zeros(n, n);
    alg::coriolis_matrix::<f64, Dynamic>(m, q, qd, out.as_mut_slice());
    out
}
fn rnea(m: &Model, q: &[f64], qd: &[f64], qdd: &[f64], g: [f64; 3]) -> DVector<f64> {
    let mut out = DVector::zeros(m.dof());
    alg::rnea::<f64, Dynamic>(m, q, qd, qdd, g, out.as_mut_slice());
    out
}
fn jacobian(m: &Model, tip: usize, q: &[f64]) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(6, m.dof());
    alg::frame_jacobian::<f64, Dynamic>(m, tip, q, out.as_mut_slice());
    out
}
fn add(q: &[f64], d: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(d).map(|(a, b)| a + h * b).collect()
}
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / (1.0 + b.norm())
}

#[test]
fn planar_2r_matches_closed_form() {
    let m = planar_2r();
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let q = rng.vec(2, -3.0, 3.0);
        let qd = rng.vec(2, -2.0, 2.0);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I1 + I2;
        let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
        let m22 = M2 * LC2 * LC2 + I2;
        let expect_m = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        assert!(rel(&mass_matrix(&m, &q), &expect_m) < 1e-13);
        let h = -M2 * L1 * LC2 * s2;
        let expect_c =
            DMatrix::from_row_slice(2, 2, &[h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0]);
        assert!(rel(&coriolis_matrix(&m, &q, &qd), &expect_c) < 1e-13);
        let g1 = (M1 * LC1 + M2 * L1) * G * q[0].cos() + M2 * LC2 * G * (q[0] + q[1]).cos();
        let g2 = M2 * LC2 * G * (q[0] + q[1]).cos();
        let g = rnea(&m, &q, &[0.0; 2], &[0.0; 2], m.gravity);
        assert!(
            (g[0] - g1).abs() < 1e-12 && (g[1] - g2).abs() < 1e-12,
            "{g} vs {g1} {g2}"
        );
    }
}

fn check_properties(m: &Model, rng: &mut Rng) {
    let n = m.dof();
    let tip = m.frame_index("tip").unwrap();
    let q = rng.vec(n, -3.0, 3.0);
    let qd = rng.vec(n, -2.0, 2.0);
    let qdd = rng.vec(n, -2.0, 2.0);
    let mm = mass_matrix(m, &q);
    // M symmetric positive definite
    assert!(rel(&mm, &mm.transpose()) < 1e-14);
    assert!(mm.clone().cholesky().is_some(), "M not positive definite");
    // Ṁ − 2C skew, Ṁ by central differences along q̇
    let h = 1e-6;
    let m_dot = (mass_matrix(m, &add(&q, &qd, h)) - mass_matrix(m, &add(&q, &qd, -h))) / (2.0 * h);
    let c = coriolis_matrix(m, &q, &qd);
    let s = &m_dot - &c * 2.0;
    assert!(
        (&s + s.transpose()).norm() < 1e-6 * (1.0 + m_dot.norm()),
        "Ṁ − 2C not skew"
    );
    // RNEA = M q̈ + C q̇ + g
    let tau = rnea(m, &q, &qd, &qdd, m.gravity);
    let g = rnea(m, &q, &vec![0.0; n], &vec![0.0; n], m.gravity);
    let lhs = &mm * DVector::from_column_slice(&qdd) + &c * DVector::from_column_slice(&qd) + &g;
    assert!(
        (&lhs - &tau).norm() < 1e-10 * (1.0 + tau.norm()),
        "RNEA ≠ M q̈ + C q̇ + g"
    );
    // ABA(RNEA(q̈)) = q̈
    let mut qdd_back = vec![0.0; n];
    alg::aba::<f64, Dynamic>(m, &q, &qd, tau.as_slice(), m.gravity, &mut qdd_back);
    let err = add(&qdd_back, &qdd, -1.0)
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-9, "ABA ∘ RNEA off by {err}");
    // ½ q̇ᵀ M q̇ = Σ ½ vᵀ I v
    let qdv = DVector::from_column_slice(&qd);
    let ke = 0.5 * qdv.dot(&(&mm * &qdv));
    let ke_bodies = alg::kinetic_energy::<f64, Dynamic>(m, &q, &qd);
    assert!((ke - ke_bodies).abs() < 1e-12 * (1.0 + ke));
    // M⁻¹ by LTDL and by ABA columns
    let mut minv = DMatrix::zeros(n, n);
    alg::mass_matrix_inverse::<f64, Dynamic>(m, &q, minv.as_mut_slice());
    assert!(rel(&(&minv * &mm), &DMatrix::identity(n, n)) < 1e-10);
    let mut minv_aba = DMatrix::zeros(n, n);
    alg::mass_matrix_inverse_aba::<f64, Dynamic>(m, &q, minv_aba.as_mut_slice());
    assert!(rel(&(&minv_aba * &mm), &DMatrix::identity(n, n)) < 1e-10);
    // q̈ by LTDL equals q̈ by ABA
    let mut qdd_ltdl = vec![0.0; n];
    alg::forward_dynamics_ltdl::<f64, Dynamic>(
        m,
        &q,
        &qd,
        tau.as_slice(),
        m.gravity,
        &mut qdd_ltdl,
    );
    let err = add(&qdd_ltdl, &qdd_back, -1.0)
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-9, "LᵀDL forward dynamics off ABA by {err}");
    // J against finite differences of the tip pose along q̇
    let j = jacobian(m, tip, &q);
    let p_plus = alg::frame_placement(m, tip, &add(&q, &qd, h));
    let p_minus = alg::frame_placement(m, tip, &add(&q, &qd, -h));
    let p0 = alg::frame_placement(m, tip, &q);
    let v_fd = (p_plus.trans - p_minus.trans).scale(1.0 / (2.0 * h));
    // ω× = Ṙ Rᵀ
    let r_dot = |a: usize, b: usize| (p_plus.rot.0[a][b] - p_minus.rot.0[a][b]) / (2.0 * h);
    let mut w_hat = [[0.0; 3]; 3];
    for (a, row) in w_hat.iter_mut().enumerate() {
        for (b, e) in row.iter_mut().enumerate() {
            *e = (0..3).map(|k| r_dot(a, k) * p0.rot.0[b][k]).sum();
        }
    }
    let twist_fd = DVector::from_column_slice(&[
        v_fd.0[0],
        v_fd.0[1],
        v_fd.0[2],
        w_hat[2][1],
        w_hat[0][2],
        w_hat[1][0],
    ]);
    let twist = &j * &qdv;
    assert!(
        (&twist - &twist_fd).norm() < 1e-6 * (1.0 + twist.norm()),
        "J q̇ {twist} vs {twist_fd}"
    );
    // J̇q̇: d/dt (J q̇) at q̈ = 0 is J̇ q̇; finite differences of J along q̇
    let j_dot =
        (jacobian(m, tip, &add(&q, &qd, h)) - jacobian(m, tip, &add(&q, &qd, -h))) / (2.0 * h);
    let jdqd_fd = &j_dot * &qdv;
    // The Jacobian gives the velocity of the moving tip point: the classical acceleration of the
    // tip origin is d/dt(v) — equal to J̇ q̇ for the linear rows as well.
    let jdqd = DVector::from_column_slice(&alg::frame_jacobian_dot_qdot::<f64, Dynamic>(
        m, tip, &q, &qd,
    ));
    assert!(
        (&jdqd - &jdqd_fd).norm() < 1e-6 * (1.0 + jdqd.norm()),
        "J̇q̇ {jdqd} vs {jdqd_fd}"
    );
}

#[test]
fn planar_2r_properties() {
    let m = planar_2r();
    let mut rng = Rng::new(11);
    for _ in 0..10 {
        check_properties(&m, &mut rng);
    }
}

#[test]
fn random_trees_properties() {
    let mut rng = Rng::new(2026);
    for n in 1..=12 {
        for _ in 0..4 {
            let m = random_tree(&mut rng, n);
            m.validate().unwrap();
            check_properties(&m, &mut rng);
        }
    }
}

#[test]
fn generic_model_matches_algorithms() {
    let mut rng = Rng::new(5);
    let m = random_tree(&mut rng, 5);
    let gm = GenericModel::<5>::new(m.clone(), Some("tip")).unwrap();
    let q = SVector::<f64, 5>::from_column_slice(&rng.vec(5, -3.0, 3.0));
    let qd = SVector::<f64, 5>::from_column_slice(&rng.vec(5, -2.0, 2.0));
    let qdd = SVector::<f64, 5>::from_column_slice(&rng.vec(5, -2.0, 2.0));
    let tau = gm.inverse_dynamics(&q, &qd, &qdd);
    let n = gm.nonlinear_effects(&q, &qd);
    let mm = gm.mass_matrix(&q);
    assert!((mm * qdd + n - tau).norm() < 1e-10);
    assert!((gm.coriolis(&q, &qd) + gm.gravity(&q) - n).norm() < 1e-10);
    assert!((gm.coriolis_matrix(&q, &qd) * qd - gm.coriolis(&q, &qd)).norm() < 1e-10);
    assert!((gm.forward_dynamics(&q, &qd, &tau) - qdd).norm() < 1e-9);
    assert!(
        (gm.mass_matrix_inverse(&q) * mm
            - dynctl_runtime::nalgebra::SMatrix::<f64, 5, 5>::identity())
        .norm()
            < 1e-9
    );
    let iso = gm.forward_kinematics(&q);
    let p = alg::frame_placement(&m, m.frame_index("tip").unwrap(), q.as_slice());
    assert!(
        (iso.translation.vector - dynctl_runtime::nalgebra::Vector3::from(p.trans.0)).norm()
            < 1e-14
    );
    let r = iso.rotation;
    for a in 0..3 {
        for b in 0..3 {
            assert!((r[(a, b)] - p.rot.0[a][b]).abs() < 1e-12);
        }
    }
    assert_eq!(gm.joint_names(), ["j0", "j1", "j2", "j3", "j4"]);
    // f32 works through the same trait
    let q32 = q.map(|x| x as f32);
    let g32 = gm.gravity(&q32);
    assert!((g32.map(|x| x as f64) - gm.gravity(&q)).norm() < 1e-3 * (1.0 + gm.gravity(&q).norm()));
}

#[test]
fn joints_are_found_by_name_and_the_neutral_configuration_is_zero() {
    let mut rng = Rng::new(25);
    let m = random_tree(&mut rng, 5);
    let gm = GenericModel::<5>::new(m.clone(), Some("tip")).unwrap();
    for (i, joint) in m.joints.iter().enumerate() {
        assert_eq!(gm.joint_index(&joint.name), Some(i), "{}", joint.name);
    }
    // Exact names only: no prefix, case folding or frame names.
    for unknown in ["j", "J1", "j1 ", "tip", ""] {
        assert_eq!(gm.joint_index(unknown), None, "{unknown:?}");
    }
    assert_eq!(gm.neutral(), SVector::<f64, 5>::zeros());
    // At the neutral configuration the tip is where the placements alone put it.
    let p = alg::frame_placement(&m, m.frame_index("tip").unwrap(), &[0.0; 5]);
    let tip = gm.forward_kinematics(&gm.neutral()).translation.vector;
    assert!((tip - dynctl_runtime::nalgebra::Vector3::from(p.trans.0)).norm() < 1e-14);
}
