//! Physics and calculus checks of `FramesModel` and `CentroidalModel` (the generic model; the
//! generated code equals it, `generated.rs`): Jacobians are the derivatives of the poses and
//! of the centre of mass, `J̇q̇` and `Ȧ_G q̇` the derivatives of `J q̇` and `A_G q̇` along `q̇`,
//! and `A_G q̇` is the momentum summed over the bodies' velocities. Panda (prismatic fingers),
//! UR5 and the 32-joint tree of four Pandas, at seeded random states.

use dynctl_codegen::{generate, load_model, ErrorKind, Options};
use dynctl_runtime::algorithms::{frame_jacobian, frame_placement};
use dynctl_runtime::nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use dynctl_runtime::{
    CentroidalModel, Dynamic, FrameId, FramesModel, GenericFramesModel, GenericModel, Model,
};
use dynctl_tests::{rel_err, workspace_path, Rng};

/// Central-difference step: error O(h²) ≈ 1e-10 for these O(1) functions, rounding
/// O(ε / h) ≈ 1e-11.
const H: f64 = 1e-5;
/// Agreement of a central difference with the analytic derivative (relative to its norm).
const FD_TOL: f64 = 1e-7;
/// Agreement of two exact computations of one quantity.
const TOL: f64 = 1e-12;

/// `(f(x + h d) − f(x − h d)) / 2h` for a vector-valued `f` of `q`.
fn central<const N: usize>(
    q: &SVector<f64, N>,
    d: &SVector<f64, N>,
    f: impl Fn(&SVector<f64, N>) -> Vec<f64>,
) -> Vec<f64> {
    let (a, b) = (f(&(q + d * H)), f(&(q - d * H)));
    a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * H)).collect()
}

/// The model at `file` with `frames`.
fn with_frames<const N: usize, const F: usize>(
    file: &str,
    frames: [&str; F],
) -> (Model, GenericFramesModel<N, F>) {
    let model = load_model(workspace_path(file)).unwrap();
    let robot = GenericModel::<N>::new(model.clone(), None)
        .and_then(|g| g.with_frames(frames))
        .unwrap();
    (model, robot)
}

/// Column k of every frame's Jacobian is the derivative of its pose along joint k (position,
/// and `ω` from `Ṙ Rᵀ = [ω]×`); `J̇q̇` is the derivative of `J q̇` along `q̇`.
fn check_frame_derivatives<const N: usize, const F: usize>(file: &str, frames: [&str; F]) {
    let (model, robot) = with_frames::<N, F>(file, frames);
    let mut rng = Rng::new(31);
    for _ in 0..5 {
        let q = SVector::<f64, N>::from_column_slice(&rng.configuration(&model));
        let qd = SVector::<f64, N>::from_column_slice(&rng.normal_vec(N));
        for frame in FrameId::<F>::all() {
            let name = frames[frame.index()];
            let j = robot.frame_jacobian(frame, &q);
            for k in 0..N {
                let e_k = SVector::<f64, N>::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
                let pose = |q: &SVector<f64, N>| robot.frame_pose(frame, q);
                let dp = central(&q, &e_k, |q| pose(q).translation.vector.as_slice().to_vec());
                let dr = central(&q, &e_k, |q| pose(q).rotation.matrix().as_slice().to_vec());
                let w = Matrix3::from_column_slice(&dr) * pose(&q).rotation.matrix().transpose();
                let omega = [w[(2, 1)], w[(0, 2)], w[(1, 0)]];
                let fd: Vec<f64> = dp.iter().chain(&omega).copied().collect();
                let col: Vec<f64> = j.column(k).iter().copied().collect();
                let e = rel_err(&col, &fd, 1.0);
                assert!(e < FD_TOL, "{file} {name}: J column {k} vs FD: {e:e}");
            }
            let jq = central(&q, &qd, |q| {
                (robot.frame_jacobian(frame, q) * qd).as_slice().to_vec()
            });
            let jdqd = robot.frame_jacobian_dot_qdot(frame, &q, &qd);
            let e = rel_err(jdqd.as_slice(), &jq, 1.0);
            assert!(e < FD_TOL, "{file} {name}: J̇q̇ vs FD: {e:e}");
        }
    }
}

#[test]
fn frame_jacobians_are_pose_derivatives() {
    check_frame_derivatives::<9, 4>(
        "robots/panda.urdf",
        [
            "panda_leftfinger",
            "panda_rightfinger",
            "panda_hand_tcp",
            "panda_link3",
        ],
    );
    check_frame_derivatives::<6, 2>("robots/ur5.urdf", ["tool0", "wrist_1_link"]);
}

/// The momentum `[p; L_G]` of every body from its velocity (the body-origin Jacobian), its
/// mass, centre of mass and rotational inertia: `p = Σ m vᵢ_c`,
/// `L_G = Σ Rᵢ I_cᵢ Rᵢᵀ ωᵢ + (cᵢ − c) × m vᵢ_c`.
fn momentum_from_bodies(model: &Model, q: &[f64], qd: &[f64], c: Vector3<f64>) -> [f64; 6] {
    let n = model.dof();
    let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
    let mut jac = vec![0.0; 6 * n];
    for (i, joint) in model.joints.iter().enumerate() {
        let frame = model
            .frames
            .iter()
            .position(|f| f.body == Some(i) && f.name == joint.body)
            .expect("every body has a frame at its origin");
        let pose = frame_placement(model, frame, q);
        frame_jacobian::<f64, Dynamic>(model, frame, q, &mut jac);
        let v = SMatrix::<f64, 6, 1>::from_column_slice(
            &(0..6)
                .map(|r| (0..n).map(|k| jac[6 * k + r] * qd[k]).sum())
                .collect::<Vec<f64>>(),
        );
        let (v_o, w) = (
            v.fixed_rows::<3>(0).into_owned(),
            v.fixed_rows::<3>(3).into_owned(),
        );
        let rot = Matrix3::from_row_slice(pose.rot.0.as_flattened());
        let inertia = &joint.inertia;
        let m = inertia.mass;
        if m == 0.0 {
            continue;
        }
        let c_local = Vector3::from(inertia.h.0) / m;
        let i_origin = Matrix3::from_row_slice(inertia.ibar.to_mat3().0.as_flattened());
        // I_c = Ī − m (|c|² 1 − c cᵀ)
        let i_c = i_origin
            - (Matrix3::identity() * c_local.norm_squared() - c_local * c_local.transpose()) * m;
        let r_c = rot * c_local;
        let c_i = Vector3::from(pose.trans.0) + r_c;
        let v_c = v_o + w.cross(&r_c);
        p += v_c * m;
        l += rot * i_c * rot.transpose() * w + (c_i - c).cross(&(v_c * m));
    }
    [p[0], p[1], p[2], l[0], l[1], l[2]]
}

/// `J_c` is the derivative of the centre of mass, `A_G q̇` the bodies' momentum, its linear
/// rows `M J_c q̇`, and `Ȧ_G q̇` the derivative of `A_G q̇` along `q̇`.
fn check_centroidal<const N: usize>(file: &str, seed: u64) {
    let model = load_model(workspace_path(file)).unwrap();
    let robot = GenericModel::<N>::new(model.clone(), None).unwrap();
    let mass: f64 = model.joints.iter().map(|j| j.inertia.mass).sum();
    assert_eq!(robot.total_mass(), mass);
    let mut rng = Rng::new(seed);
    for _ in 0..5 {
        let q = SVector::<f64, N>::from_column_slice(&rng.configuration(&model));
        let qd = SVector::<f64, N>::from_column_slice(&rng.normal_vec(N));
        let j_c = robot.centre_of_mass_jacobian(&q);
        let fd = central(&q, &qd, |q| robot.centre_of_mass(q).as_slice().to_vec());
        let e = rel_err((j_c * qd).as_slice(), &fd, 1.0);
        assert!(e < FD_TOL, "{file}: J_c q̇ vs FD of c: {e:e}");
        let h = robot.centroidal_momentum_matrix(&q) * qd;
        let c = robot.centre_of_mass(&q);
        let bodies = momentum_from_bodies(&model, q.as_slice(), qd.as_slice(), c);
        let e = rel_err(h.as_slice(), &bodies, 1.0);
        assert!(
            e < TOL * 100.0,
            "{file}: A_G q̇ vs the bodies' momentum: {e:e}"
        );
        let p = (j_c * qd) * mass;
        let e = rel_err(&h.as_slice()[..3], p.as_slice(), 1.0);
        assert!(e < TOL, "{file}: p vs M J_c q̇: {e:e}");
        let dh = central(&q, &qd, |q| {
            (robot.centroidal_momentum_matrix(q) * qd)
                .as_slice()
                .to_vec()
        });
        let bias = robot.centroidal_momentum_bias(&q, &qd);
        let e = rel_err(bias.as_slice(), &dh, 1.0);
        assert!(e < FD_TOL, "{file}: Ȧ_G q̇ vs FD: {e:e}");
    }
}

#[test]
fn centroidal_momentum_is_the_bodies_momentum() {
    check_centroidal::<9>("robots/panda.urdf", 41);
    check_centroidal::<6>("robots/ur5.urdf", 42);
    check_centroidal::<32>("robots/quad_panda.urdf", 43);
}

#[test]
fn unknown_or_repeated_frames_are_errors() {
    let model = load_model(workspace_path("robots/ur5.urdf")).unwrap();
    let generic = GenericModel::<6>::new(model.clone(), None).unwrap();
    let e = generic.with_frames(["tool0", "nowhere"]).unwrap_err();
    assert!(e.to_string().contains("no frame `nowhere`"), "{e}");
    for (frames, what) in [
        (vec!["nowhere"], "unknown frame `nowhere`"),
        (vec!["tool0", "tool0"], "frame `tool0` is listed twice"),
    ] {
        let opts = Options {
            frames: frames.into_iter().map(String::from).collect(),
            ..Options::default()
        };
        let e = generate(&model, "ur5.urdf", &opts).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::UnknownFrame);
        assert!(e.to_string().contains(what), "{e}");
    }
    // The default output has no FramesModel and no CentroidalModel.
    let code = generate(&model, "ur5.urdf", &Options::default())
        .unwrap()
        .code;
    assert!(!code.contains("FramesModel") && !code.contains("CentroidalModel"));
}
