//! The generic algorithms on a free-flying base (Pinocchio's `JointModelFreeFlyer`
//! conventions), on seeded random trees hung from a random base body: `M` symmetric positive
//! definite and equal to the whole robot's rigid inertia in its base block, `τ = M q̈ + n`,
//! `C v = n − g`, `Ṁ − 2C` skew (Ṁ by finite differences along `q ⊕ v dt`), forward dynamics
//! inverting inverse dynamics, `M⁻¹`, frame poses, Jacobians and `J̇v` against finite
//! differences along the free-flyer's exponential map, and a free-floating trajectory that
//! conserves the world-frame spatial momentum and the energy.

use dynctl_runtime::algorithms as alg;
use dynctl_runtime::free_flyer;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::{DMatrix, DVector, Matrix3, SVector, Vector3};
use dynctl_runtime::spatial::Inertia;
use dynctl_runtime::{Dynamic, FloatingCentroidalModel, Model, Root};
use dynctl_test_rng::Rng;

use crate::tree_support;
use tree_support::random_tree;

/// Agreement of exact identities (rounding only).
const TOL: f64 = 1e-9;
/// Central finite-difference step and the agreement it gives (truncation O(h²)).
const FD_STEP: f64 = 1e-5;
const FD_TOL: f64 = 1e-6;

/// A random base inertia (mass, centre of mass, rotational inertia satisfying the triangle
/// inequality in a random principal frame).
fn random_inertia(rng: &mut Rng) -> Inertia<f64> {
    let (p1, p2) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    let p3 = rng.uniform((p1 - p2).abs() + 0.001, p1 + p2);
    let r = rpy_matrix([0; 3].map(|_| rng.uniform(-3.0, 3.0)));
    let c = [0; 3].map(|_| rng.uniform(-0.2, 0.2));
    body_inertia(rng.uniform(1.0, 10.0), c, r, [p1, p2, p3, 0.0, 0.0, 0.0])
}

/// A random tree of `n` joints on a free-flying base (the base body alone for `n = 0`).
fn floating_tree(rng: &mut Rng, n: usize) -> Model {
    let mut m = random_tree(rng, n.max(1));
    if n == 0 {
        m.joints.clear();
        m.frames.retain(|f| f.body.is_none());
    }
    m.root = Root::FreeFlyer {
        inertia: random_inertia(rng),
    };
    m.validate().expect("a valid floating model");
    m
}

/// A random configuration: base in a 2 m box with a uniform orientation, joints in [−3, 3].
fn random_q(rng: &mut Rng, m: &Model) -> DVector<f64> {
    let u = [0; 6].map(|_| rng.unit());
    let base = free_flyer::random_configuration(u, [-1.0; 3], [1.0; 3]);
    let joints = rng.vec(m.dof(), -3.0, 3.0);
    DVector::from_iterator(m.nq(), base.iter().copied().chain(joints))
}

fn random_v(rng: &mut Rng, m: &Model) -> DVector<f64> {
    DVector::from_vec(rng.normal_vec(m.nv()))
}

/// `q ⊕ v dt`: the free flyer's exponential map for the base, `q + v dt` for the joints.
fn integrate(m: &Model, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> DVector<f64> {
    let base = free_flyer::integrate(
        &SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7]),
        &SVector::<f64, 6>::from_column_slice(&v.as_slice()[..6]),
        dt,
    );
    let joints = (0..m.dof()).map(|i| q[7 + i] + v[6 + i] * dt);
    DVector::from_iterator(m.nq(), base.iter().copied().chain(joints))
}

fn mass_matrix(m: &Model, q: &DVector<f64>) -> DMatrix<f64> {
    let nv = m.nv();
    let mut out = DMatrix::zeros(nv, nv);
    alg::crba::<f64, Dynamic>(m, q.as_slice(), out.as_mut_slice());
    out
}

fn rnea(
    m: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
    g: [f64; 3],
) -> DVector<f64> {
    let mut tau = DVector::zeros(m.nv());
    alg::rnea::<f64, Dynamic>(
        m,
        q.as_slice(),
        v.as_slice(),
        a.as_slice(),
        g,
        tau.as_mut_slice(),
    );
    tau
}

fn coriolis_matrix(m: &Model, q: &DVector<f64>, v: &DVector<f64>) -> DMatrix<f64> {
    let nv = m.nv();
    let mut out = DMatrix::zeros(nv, nv);
    alg::coriolis_matrix::<f64, Dynamic>(m, q.as_slice(), v.as_slice(), out.as_mut_slice());
    out
}

fn forward_dynamics(
    m: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
) -> DVector<f64> {
    let mut qdd = DVector::zeros(m.nv());
    let x = (q.as_slice(), v.as_slice(), tau.as_slice());
    alg::forward_dynamics_ltdl::<f64, Dynamic>(m, x.0, x.1, x.2, m.gravity, qdd.as_mut_slice());
    qdd
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1.0)
}

/// `[m 1, −m[c]×; m[c]×, I_o]`: a rigid body's spatial inertia in Pinocchio's `[lin; ang]`
/// order from its mass m, centre of mass c and rotational inertia about the origin `I_o`.
fn spatial_inertia(mass: f64, c: Vector3<f64>, i_o: Matrix3<f64>) -> DMatrix<f64> {
    let mc = c.cross_matrix() * mass;
    let mut out = DMatrix::zeros(6, 6);
    out.view_mut((0, 0), (3, 3))
        .copy_from(&(Matrix3::identity() * mass));
    out.view_mut((0, 3), (3, 3)).copy_from(&(-mc));
    out.view_mut((3, 0), (3, 3)).copy_from(&mc);
    out.view_mut((3, 3), (3, 3)).copy_from(&i_o);
    out
}

/// Every body (base included) as (mass, centre of mass, rotational inertia about its centre
/// of mass), in base coordinates at `q`, from the placements alone.
fn bodies_in_base(m: &Model, q: &DVector<f64>) -> Vec<(f64, Vector3<f64>, Matrix3<f64>)> {
    let placements = alg::body_placements::<f64, Dynamic>(m, q.as_slice());
    let Root::FreeFlyer { inertia } = m.root else {
        panic!("a floating model")
    };
    let as_body = |i: &Inertia<f64>, rot: Matrix3<f64>, trans: Vector3<f64>| {
        let c = Vector3::from(i.com().0);
        let ibar = Matrix3::from_row_slice(i.ibar.to_mat3().0.as_flattened());
        // Ī = I_c + m [c]×ᵀ [c]× about the body origin
        let i_com = ibar - c.cross_matrix().transpose() * c.cross_matrix() * i.mass;
        (i.mass, rot * c + trans, rot * i_com * rot.transpose())
    };
    let mut out = vec![as_body(&inertia, Matrix3::identity(), Vector3::zeros())];
    for (i, joint) in m.joints.iter().enumerate() {
        let p = &placements[i];
        let rot = Matrix3::from_row_slice(p.rot.0.as_flattened());
        out.push(as_body(&joint.inertia, rot, Vector3::from(p.trans.0)));
    }
    out
}

#[test]
fn mass_matrix_is_spd_and_its_base_block_is_the_whole_rigid_body() {
    let mut rng = Rng::new(1501);
    for n in [0, 1, 3, 7] {
        let m = floating_tree(&mut rng, n);
        let q = random_q(&mut rng, &m);
        let mm = mass_matrix(&m, &q);
        assert!(rel(&mm, &mm.transpose()) < 1e-14);
        assert!(
            mm.clone().cholesky().is_some(),
            "M is not positive definite (n = {n})"
        );
        // The joints locked: one rigid body, Σ of the bodies' inertias about the base origin.
        let mut rigid = DMatrix::zeros(6, 6);
        for (mass, c, i_com) in bodies_in_base(&m, &q) {
            let parallel = c.cross_matrix().transpose() * c.cross_matrix() * mass;
            rigid += spatial_inertia(mass, c, i_com + parallel);
        }
        let block = mm.view((0, 0), (6, 6)).clone_owned();
        assert!(rel(&block, &rigid) < TOL, "n = {n}: {block} vs {rigid}");
    }
}

#[test]
fn inverse_dynamics_coriolis_and_forward_dynamics_agree() {
    let mut rng = Rng::new(1502);
    for n in [0, 2, 5, 9] {
        let m = floating_tree(&mut rng, n);
        let (q, v, a) = (
            random_q(&mut rng, &m),
            random_v(&mut rng, &m),
            random_v(&mut rng, &m),
        );
        let g = m.gravity;
        let (mm, nle) = (
            mass_matrix(&m, &q),
            rnea(&m, &q, &v, &DVector::zeros(m.nv()), g),
        );
        let tau = rnea(&m, &q, &v, &a, g);
        // τ = M a + n
        assert!((&mm * &a + &nle - &tau).norm() < TOL * tau.norm().max(1.0));
        // C v = n − g
        let grav = rnea(&m, &q, &DVector::zeros(m.nv()), &DVector::zeros(m.nv()), g);
        let c = coriolis_matrix(&m, &q, &v);
        assert!((&c * &v - (&nle - &grav)).norm() < TOL * nle.norm().max(1.0));
        // FD(q, v, τ(q, v, a)) = a by CRBA + LᵀDL and by ABA ;  M⁻¹ M = 1 by both
        assert!((forward_dynamics(&m, &q, &v, &tau) - &a).norm() < TOL * a.norm());
        let mut qdd = DVector::zeros(m.nv());
        let x = (q.as_slice(), v.as_slice(), tau.as_slice());
        alg::aba::<f64, Dynamic>(&m, x.0, x.1, x.2, g, qdd.as_mut_slice());
        assert!((qdd - &a).norm() < TOL * a.norm(), "ABA, n = {n}");
        for inverse in [
            alg::mass_matrix_inverse::<f64, Dynamic>,
            alg::mass_matrix_inverse_aba::<f64, Dynamic>,
        ] {
            let mut minv = DMatrix::zeros(m.nv(), m.nv());
            inverse(&m, q.as_slice(), minv.as_mut_slice());
            assert!(rel(&(minv * &mm), &DMatrix::identity(m.nv(), m.nv())) < TOL);
        }
    }
}

#[test]
fn mass_matrix_rate_minus_twice_coriolis_is_skew() {
    let mut rng = Rng::new(1503);
    for n in [0, 1, 4, 8] {
        let m = floating_tree(&mut rng, n);
        let (q, v) = (random_q(&mut rng, &m), random_v(&mut rng, &m));
        // Ṁ along the motion t ↦ q ⊕ v t
        let plus = mass_matrix(&m, &integrate(&m, &q, &v, FD_STEP));
        let minus = mass_matrix(&m, &integrate(&m, &q, &v, -FD_STEP));
        let m_dot = (plus - minus) / (2.0 * FD_STEP);
        let c = coriolis_matrix(&m, &q, &v);
        let skew = &m_dot - &c * 2.0;
        let sym = &skew + skew.transpose();
        assert!(
            sym.norm() < FD_TOL * m_dot.norm().max(1.0),
            "n = {n}: {sym}"
        );
        // and Ṁ = C + Cᵀ
        assert!(rel(&(&c + c.transpose()), &m_dot) < FD_TOL, "n = {n}");
    }
}

/// Frame `k`'s pose (translation, rotation) in the world.
fn frame_pose(m: &Model, k: usize, q: &DVector<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let p = alg::frame_placement(m, k, q.as_slice());
    (
        Vector3::from(p.trans.0),
        Matrix3::from_row_slice(p.rot.0.as_flattened()),
    )
}

fn frame_jacobian(m: &Model, k: usize, q: &DVector<f64>) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(6, m.nv());
    alg::frame_jacobian::<f64, Dynamic>(m, k, q.as_slice(), j.as_mut_slice());
    j
}

/// The angular velocity ω of `R(t)` from `R(±h)`: `[ω]× ≈ (R(h) − R(−h)) R(0)ᵀ / 2h`.
fn angular_rate(r_plus: &Matrix3<f64>, r_minus: &Matrix3<f64>, r: &Matrix3<f64>) -> Vector3<f64> {
    let w = (r_plus - r_minus) * r.transpose() / (2.0 * FD_STEP);
    Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    ) * 0.5
}

#[test]
fn frames_in_the_world_match_finite_differences() {
    let mut rng = Rng::new(1504);
    for n in [1, 3, 6] {
        let m = floating_tree(&mut rng, n);
        let (q, v) = (random_q(&mut rng, &m), random_v(&mut rng, &m));
        let (q_plus, q_minus) = (
            integrate(&m, &q, &v, FD_STEP),
            integrate(&m, &q, &v, -FD_STEP),
        );
        for k in 0..m.frames.len() {
            let (p, r) = frame_pose(&m, k, &q);
            let ((pp, rp), (pm, rm)) = (frame_pose(&m, k, &q_plus), frame_pose(&m, k, &q_minus));
            // J v = [ṗ; ω] in the world
            let jv = frame_jacobian(&m, k, &q) * &v;
            let velocity = (pp - pm) / (2.0 * FD_STEP);
            let omega = angular_rate(&rp, &rm, &r);
            let expected = DVector::from_iterator(6, velocity.iter().chain(omega.iter()).copied());
            assert!(
                (&jv - &expected).norm() < FD_TOL * expected.norm().max(1.0),
                "frame {k}"
            );
            // J̇ v = d/dt (J v) at constant v (a = 0)
            let jdv_fd = (frame_jacobian(&m, k, &q_plus) * &v
                - frame_jacobian(&m, k, &q_minus) * &v)
                / (2.0 * FD_STEP);
            let jdv = DVector::from_column_slice(&alg::frame_jacobian_dot_qdot::<f64, Dynamic>(
                &m,
                k,
                q.as_slice(),
                v.as_slice(),
            ));
            assert!(
                (&jdv - &jdv_fd).norm() < FD_TOL * jdv_fd.norm().max(1.0),
                "frame {k}"
            );
            // The base frame's pose is the free flyer's.
            if m.frames[k].body.is_none() {
                let base =
                    free_flyer::pose(&SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7]))
                        .unwrap();
                assert!((p - base.translation.vector).norm() < TOL);
                assert!((r - base.rotation.to_rotation_matrix().matrix()).norm() < TOL);
            }
        }
    }
}

/// The world-frame spatial momentum `[p; L_O]` (L about the world origin) and the kinetic
/// energy at `(q, v)`: the base rows of `M v` are the momentum in base coordinates about the
/// base origin.
fn momentum_and_energy(m: &Model, q: &DVector<f64>, v: &DVector<f64>) -> (DVector<f64>, f64) {
    let mm = mass_matrix(m, q);
    let h = (&mm * v).rows(0, 6).clone_owned();
    let base = free_flyer::pose(&SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7])).unwrap();
    let r = base.rotation.to_rotation_matrix().into_inner();
    let p = r * Vector3::new(h[0], h[1], h[2]);
    let l = r * Vector3::new(h[3], h[4], h[5]) + base.translation.vector.cross(&p);
    let energy = 0.5 * v.dot(&(&mm * v));
    (
        DVector::from_iterator(6, p.iter().chain(l.iter()).copied()),
        energy,
    )
}

/// The potential energy `−Σ mᵢ g · cᵢ` in the world at `q`.
fn potential(m: &Model, q: &DVector<f64>) -> f64 {
    let base = free_flyer::pose(&SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7])).unwrap();
    let g = Vector3::from(m.gravity);
    bodies_in_base(m, q)
        .iter()
        .map(|(mass, c, _)| -mass * g.dot(&(base * nalgebra_point(c)).coords))
        .sum()
}

fn nalgebra_point(c: &Vector3<f64>) -> dynctl_runtime::nalgebra::Point3<f64> {
    dynctl_runtime::nalgebra::Point3::from(*c)
}

#[test]
fn generic_floating_model_is_the_algorithms() {
    use dynctl_runtime::{FloatingFramesModel, FloatingModel, FrameId, GenericFloatingModel};
    let mut rng = Rng::new(1506);
    let m = floating_tree(&mut rng, 4);
    assert!(GenericFloatingModel::<10, 9>::new(m.clone()).is_err());
    assert!(GenericFloatingModel::<11, 10>::new(random_tree(&mut rng, 4)).is_err());
    let refused = dynctl_runtime::GenericModel::<4>::new(m.clone(), None).unwrap_err();
    assert!(
        refused.to_string().contains("GenericFloatingModel"),
        "{refused}"
    );
    let names = ["base", "j2_link", "tip"];
    let robot = GenericFloatingModel::<11, 10>::new(m.clone())
        .unwrap()
        .with_frames(names)
        .unwrap();
    assert_eq!(
        robot.joint_names().collect::<Vec<_>>(),
        ["j0", "j1", "j2", "j3"]
    );
    let u = SVector::<f64, 10>::from_fn(|_, _| rng.unit());
    let q = robot.random_configuration(&u, [-1.0; 3], [1.0; 3]);
    assert!((q.fixed_rows::<4>(3).norm() - 1.0).abs() < 1e-15);
    let (v, a) = (
        SVector::<f64, 10>::from_fn(|_, _| rng.normal()),
        SVector::<f64, 10>::from_fn(|_, _| rng.normal()),
    );
    let (qd, vd, ad) = (
        DVector::from_column_slice(q.as_slice()),
        DVector::from_column_slice(v.as_slice()),
        DVector::from_column_slice(a.as_slice()),
    );
    let same = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    };
    assert!(same(
        robot.mass_matrix(&q).as_slice(),
        mass_matrix(&m, &qd).as_slice()
    ));
    assert!(same(
        robot.coriolis_matrix(&q, &v).as_slice(),
        coriolis_matrix(&m, &qd, &vd).as_slice()
    ));
    let tau = robot.inverse_dynamics(&q, &v, &a);
    assert!(same(
        tau.as_slice(),
        rnea(&m, &qd, &vd, &ad, m.gravity).as_slice()
    ));
    assert!((robot.forward_dynamics(&q, &v, &tau) - a).norm() < TOL * a.norm());
    let zero = DVector::zeros(10);
    assert!(same(
        robot.gravity(&q).as_slice(),
        rnea(&m, &qd, &zero, &zero, m.gravity).as_slice()
    ));
    assert!(same(
        robot.coriolis(&q, &v).as_slice(),
        rnea(&m, &qd, &vd, &zero, [0.0; 3]).as_slice()
    ));
    assert!(
        (robot.nonlinear_effects(&q, &v) - robot.coriolis(&q, &v) - robot.gravity(&q)).norm() < TOL
    );
    assert!(
        (robot.mass_matrix_inverse(&q) * robot.mass_matrix(&q) - SMatrix10::identity()).norm()
            < TOL
    );
    check_centroidal(&robot, &m, &q, &v);
    // q ⊕ v ⊖ q = v
    let q1 = robot.integrate(&q, &v, 0.1);
    assert!((robot.difference(&q, &q1) - v * 0.1).norm() < 1e-12);
    assert!(same(q1.as_slice(), integrate(&m, &qd, &vd, 0.1).as_slice()));
    for (k, name) in names.iter().enumerate() {
        let frame = robot.frame_id(name).unwrap();
        assert_eq!(frame, FrameId::new(k).unwrap());
        let index = m.frame_index(name).unwrap();
        let (p, r) = frame_pose(&m, index, &qd);
        let pose = robot.frame_pose(frame, &q);
        assert!((pose.translation.vector - p).norm() < 1e-12);
        assert!((pose.rotation.matrix() - r).norm() < 1e-12);
        let j = robot.frame_jacobian(frame, &q);
        assert!(same(
            j.as_slice(),
            frame_jacobian(&m, index, &qd).as_slice()
        ));
        let jdv = robot.frame_jacobian_dot_qdot(frame, &q, &v);
        let expected =
            alg::frame_jacobian_dot_qdot::<f64, Dynamic>(&m, index, q.as_slice(), v.as_slice());
        assert!(same(jdv.as_slice(), &expected));
    }
}

/// The [`FloatingCentroidalModel`] methods of `robot` against the algorithms on `m`.
fn check_centroidal<R: FloatingCentroidalModel<11, 10>>(
    robot: &R,
    m: &Model,
    q: &SVector<f64, 11>,
    v: &SVector<f64, 10>,
) {
    let qd = DVector::from_column_slice(q.as_slice());
    let same = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    };
    // The centroidal trait is the algorithms too.
    let (a_g, j_c, c) = centroidal(m, &qd);
    assert!(same(
        robot.centroidal_momentum_matrix(q).as_slice(),
        a_g.as_slice()
    ));
    assert!(same(
        robot.centre_of_mass_jacobian(q).as_slice(),
        j_c.as_slice()
    ));
    assert!(same(robot.centre_of_mass(q).as_slice(), c.as_slice()));
    let bias = alg::centroidal_momentum_bias::<f64, Dynamic>(m, q.as_slice(), v.as_slice());
    assert!(same(robot.centroidal_momentum_bias(q, v).as_slice(), &bias));
    assert_eq!(robot.total_mass(), alg::total_mass(m));
}

type SMatrix10 = dynctl_runtime::nalgebra::SMatrix<f64, 10, 10>;

#[test]
fn the_simulator_floats_a_robot_conserving_momentum_and_energy() {
    use dynctl_runtime::sim::{FloatingSimulator, Integrator};
    use dynctl_runtime::GenericFloatingModel;
    let mut rng = Rng::new(1507);
    for gravity in [[0.0; 3], [0.0, 0.0, -9.81]] {
        let mut m = floating_tree(&mut rng, 5);
        m.gravity = gravity;
        let (q0, v0) = (random_q(&mut rng, &m), random_v(&mut rng, &m));
        let robot = GenericFloatingModel::<12, 11>::new(m.clone()).unwrap();
        let sim = FloatingSimulator::new(robot, 1e-3);
        let (q0s, v0s) = (
            SVector::from_column_slice(q0.as_slice()),
            SVector::from_column_slice(v0.as_slice()),
        );
        let run = sim
            .run(&q0s, &v0s, 0.5, |_, _, _| SVector::zeros())
            .unwrap();
        assert_eq!(run.len(), 501);
        let dyn_state = |s: &dynctl_runtime::sim::FloatingSample<12, 11>| {
            (
                DVector::from_column_slice(s.q.as_slice()),
                DVector::from_column_slice(s.v.as_slice()),
            )
        };
        let (h0, e0) = momentum_and_energy(&m, &q0, &v0);
        let total0 = e0 + potential(&m, &q0);
        // The runtime's energies: from the bodies' velocities, and in the world.
        let (q0_, v0_, g) = (q0.as_slice(), v0.as_slice(), m.gravity);
        assert!((alg::kinetic_energy::<f64, Dynamic>(&m, q0_, v0_) - e0).abs() < TOL * e0);
        let pe = alg::potential_energy::<f64, Dynamic>(&m, q0_, g);
        assert!((pe - potential(&m, &q0)).abs() < TOL * pe.abs().max(1.0));
        for s in &run {
            let (q, v) = dyn_state(s);
            assert!(
                (s.q.fixed_rows::<4>(3).norm() - 1.0).abs() < 1e-12,
                "unit quaternion"
            );
            let (h, e) = momentum_and_energy(&m, &q, &v);
            let de = (e + potential(&m, &q) - total0).abs() / total0.abs().max(1.0);
            assert!(de < 1e-10, "t = {}: relative energy drift {de:e}", s.t);
            if gravity == [0.0; 3] {
                let drift = (&h - &h0).norm() / h0.norm();
                assert!(drift < 1e-10, "t = {}: relative drift {drift:e}", s.t);
            } else {
                // Gravity changes the linear momentum by m g t.
                let mass: f64 = bodies_in_base(&m, &q).iter().map(|b| b.0).sum();
                let dp = h.rows(0, 3) - h0.rows(0, 3) - Vector3::from(gravity) * (mass * s.t);
                assert!(dp.norm() < 1e-9 * mass * 9.81, "t = {}: {dp}", s.t);
            }
        }
        // The motion is not trivial: the base moved.
        let last = run.last().unwrap();
        assert!((last.q.fixed_rows::<3>(0) - q0s.fixed_rows::<3>(0)).norm() > 1e-3);
        // Fourth order (Runge–Kutta–Munthe-Kaas): halving the step divides the error by
        // 2⁴ + 1 = 17 against a four times finer run (by 5 for a second-order scheme).
        let end = |h: f64| {
            let sim =
                FloatingSimulator::new(GenericFloatingModel::<12, 11>::new(m.clone()).unwrap(), h);
            let s = *sim
                .run(&q0s, &v0s, 0.2, |_, _, _| SVector::zeros())
                .unwrap()
                .last()
                .unwrap();
            (s.q, s.v)
        };
        let (coarse, half, fine) = (end(1e-2), end(5e-3), end(2.5e-3));
        let err = |(q, v): (SVector<f64, 12>, SVector<f64, 11>)| {
            (q - fine.0).norm() + (v - fine.1).norm()
        };
        let ratio = err(coarse) / err(half);
        assert!(
            (14.0..20.0).contains(&ratio),
            "error ratio {ratio} (order 4: 17)"
        );
        // Semi-implicit Euler is first order: the energy drifts, but boundedly.
        let euler = FloatingSimulator::new(
            GenericFloatingModel::<12, 11>::new(m.clone()).unwrap(),
            1e-4,
        )
        .with_integrator(Integrator::SemiImplicitEuler);
        let end = *euler
            .run(&q0s, &v0s, 0.1, |_, _, _| SVector::zeros())
            .unwrap()
            .last()
            .unwrap();
        let (q, v) = dyn_state(&end);
        let (_, e) = momentum_and_energy(&m, &q, &v);
        assert!((e + potential(&m, &q) - total0).abs() < 1e-2 * total0.abs().max(1.0));
    }
}

/// `A_G`, `J_c` (6×nv, 3×nv) and the centre of mass in the world.
fn centroidal(m: &Model, q: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>, Vector3<f64>) {
    let (mut a_g, mut j_c) = (DMatrix::zeros(6, m.nv()), DMatrix::zeros(3, m.nv()));
    alg::centroidal_momentum_matrix::<f64, Dynamic>(m, q.as_slice(), a_g.as_mut_slice());
    alg::centre_of_mass_jacobian::<f64, Dynamic>(m, q.as_slice(), j_c.as_mut_slice());
    let c = Vector3::from(alg::centre_of_mass::<f64, Dynamic>(m, q.as_slice()));
    (a_g, j_c, c)
}

#[test]
fn centroidal_momentum_in_the_world() {
    let mut rng = Rng::new(1508);
    for n in [0, 3, 6] {
        let m = floating_tree(&mut rng, n);
        let (q, v) = (random_q(&mut rng, &m), random_v(&mut rng, &m));
        let (a_g, j_c, c) = centroidal(&m, &q);
        // The centre of mass from the bodies alone, in the world.
        let base =
            free_flyer::pose(&SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7])).unwrap();
        let bodies = bodies_in_base(&m, &q);
        let mass: f64 = bodies.iter().map(|b| b.0).sum();
        assert!((alg::total_mass(&m) - mass).abs() < 1e-12);
        let c_base = bodies.iter().map(|b| b.1 * b.0).sum::<Vector3<f64>>() / mass;
        assert!((c - (base * nalgebra_point(&c_base)).coords).norm() < TOL);
        // A_G v = [p; L_O − c × p] from the world-frame momentum of M v.
        let (h_o, _) = momentum_and_energy(&m, &q, &v);
        let p = Vector3::new(h_o[0], h_o[1], h_o[2]);
        let l_g = Vector3::new(h_o[3], h_o[4], h_o[5]) - c.cross(&p);
        let expected = DVector::from_iterator(6, p.iter().chain(l_g.iter()).copied());
        assert!(
            (&a_g * &v - &expected).norm() < TOL * expected.norm().max(1.0),
            "n = {n}"
        );
        // J_c v = ċ = p / M, and against finite differences along q ⊕ v dt.
        assert!((&j_c * &v - p / mass).norm() < TOL * p.norm().max(1.0));
        let c_at = |dt: f64| centroidal(&m, &integrate(&m, &q, &v, dt)).2;
        let c_dot = (c_at(FD_STEP) - c_at(-FD_STEP)) / (2.0 * FD_STEP);
        assert!((&j_c * &v - c_dot).norm() < FD_TOL * c_dot.norm().max(1.0));
        // Ȧ_G v = d/dt (A_G v) at constant v.
        let h_at = |dt: f64| centroidal(&m, &integrate(&m, &q, &v, dt)).0 * &v;
        let h_dot = (h_at(FD_STEP) - h_at(-FD_STEP)) / (2.0 * FD_STEP);
        let bias = DVector::from_column_slice(&alg::centroidal_momentum_bias::<f64, Dynamic>(
            &m,
            q.as_slice(),
            v.as_slice(),
        ));
        assert!(
            (&bias - &h_dot).norm() < FD_TOL * h_dot.norm().max(1.0),
            "n = {n}"
        );
    }
}

#[test]
fn floating_joints_are_found_by_name_and_the_neutral_configuration_is_the_identity() {
    use dynctl_runtime::{FloatingModel, GenericFloatingModel};
    let mut rng = Rng::new(2506);
    let m = floating_tree(&mut rng, 4);
    let robot = GenericFloatingModel::<11, 10>::new(m.clone()).unwrap();
    for (i, joint) in m.joints.iter().enumerate() {
        assert_eq!(robot.joint_index(&joint.name), Some(i), "{}", joint.name);
    }
    for unknown in ["j", "J0", "base", ""] {
        assert_eq!(robot.joint_index(unknown), None, "{unknown:?}");
    }
    let q0 = robot.neutral();
    let expected = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(q0.as_slice(), &expected);
    // The base pose is the identity: the base wrench of gravity is −m g in world axes,
    // the moment that of the centre of mass about the origin, and moving from the neutral
    // configuration by v in unit time is exp₆(v) itself.
    let mass = robot.total_mass();
    let up = -mass * Vector3::from(m.gravity);
    let g = robot.gravity(&q0);
    assert!(up.norm() > 1.0 && (g.fixed_rows::<3>(0) - up).norm() < 1e-9 * up.norm());
    let c = robot.centre_of_mass(&q0);
    assert!((g.fixed_rows::<3>(3) - c.cross(&up)).norm() < 1e-9 * up.norm());
    let v = SVector::<f64, 10>::from_fn(|_, _| rng.normal());
    let q1 = robot.integrate(&q0, &v, 1.0);
    let (lin, ang) = (
        v.fixed_rows::<3>(0).into_owned(),
        v.fixed_rows::<3>(3).into_owned(),
    );
    let exp = free_flyer::exp6(&lin, &ang);
    let pose = free_flyer::pose(&q1.fixed_rows::<7>(0).into_owned()).unwrap();
    assert!((pose.to_homogeneous() - exp.to_homogeneous()).norm() < 1e-12);
    assert!((q1.fixed_rows::<4>(7) - v.fixed_rows::<4>(6)).norm() < 1e-15);
}
