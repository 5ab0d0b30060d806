//! The regressors: `Y π = τ` and `Y_r π = M q̈_r + C q̇_r + g` to 1e-12 on the shipped robots and
//! random trees, the base parameters (B = the numerical rank by SVD, `Y_b π_b = τ`), and
//! traced = numeric for the regressor groups.

use crate::sym_support;

use dynctl_codegen::load_model;
use dynctl_codegen::trace::{trace_with, TraceOptions};
use dynctl_runtime::algorithms::{
    coriolis_matrix, crba, joint_torque_regressor, model_parameters, reference_regressor,
    reference_torques_model, rnea, Columns,
};
use dynctl_runtime::nalgebra::DMatrix;
use dynctl_runtime::registry::{Function, Group, InputKind::*, Method};
use dynctl_runtime::{BaseParameters, Dynamic, Model};
use sym_support::*;

const TOL: f64 = 1e-12;

/// The largest model whose stacked regressor the test decomposes by SVD (debug builds).
const MAX_SVD_DOF: usize = 12;

/// Every shipped robot and the hand-built and random models of `sym_support`.
fn models() -> Vec<(String, Model)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut out: Vec<(String, Model)> = [
        "planar_2r.urdf",
        "planar_2r.yaml",
        "puma560.yaml",
        "scara.urdf",
        "ur5.urdf",
        "panda.urdf",
        "quad_panda.urdf",
    ]
    .iter()
    .map(|f| {
        (
            f.to_string(),
            load_model(root.join("robots").join(f)).unwrap(),
        )
    })
    .collect();
    out.push(("small_tree".into(), small_tree(3).0));
    out.push(("panda_like".into(), panda_like(4).0));
    out.push(("big_tree".into(), big_tree(5).0));
    out
}

/// `a · x` for the column-major `rows × (x.len())` matrix `a`.
fn mul(a: &[f64], rows: usize, x: &[f64]) -> Vec<f64> {
    (0..rows)
        .map(|r| x.iter().enumerate().map(|(c, v)| a[c * rows + r] * v).sum())
        .collect()
}

/// The model's nominal π.
fn parameters(m: &Model) -> Vec<f64> {
    let mut pi = vec![0.0; 10 * m.dof()];
    model_parameters(m, &mut pi);
    pi
}

#[test]
fn regressor_times_parameters_is_inverse_dynamics() {
    for (name, m) in models() {
        let (n, pi) = (m.dof(), parameters(&m));
        let mut rng = Rng::new(11);
        for _ in 0..3 {
            let x = random_inputs(&mut rng, n);
            let (q, qd, qdd) = (x.vector(Q), x.vector(Qd), x.vector(Qdd));
            let mut y = vec![0.0; n * pi.len()];
            joint_torque_regressor::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, Columns::All, &mut y);
            let mut tau = vec![0.0; n];
            rnea::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, &mut tau);
            let e = rel_err(&mul(&y, n, &pi), &tau);
            assert!(e < TOL, "{name}: Y π vs τ: {e:e}");
        }
    }
}

#[test]
fn reference_regressor_is_slotine_li() {
    for (name, m) in models() {
        let (n, pi) = (m.dof(), parameters(&m));
        let mut rng = Rng::new(12);
        for _ in 0..3 {
            let x = random_inputs(&mut rng, n);
            let [q, qd, qd_r, qdd_r] = [Q, Qd, QdR, QddR].map(|k| x.vector(k));
            let mut y = vec![0.0; n * pi.len()];
            reference_regressor::<f64, Dynamic>(
                &m,
                [q, qd, qd_r, qdd_r],
                m.gravity,
                Columns::All,
                &mut y,
            );
            // M q̈_r + C(q, q̇) q̇_r + g
            let (mut mm, mut c, mut g) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
            crba::<f64, Dynamic>(&m, q, &mut mm);
            coriolis_matrix::<f64, Dynamic>(&m, q, qd, &mut c);
            let zero = vec![0.0; n];
            rnea::<f64, Dynamic>(&m, q, &zero, &zero, m.gravity, &mut g);
            let want: Vec<f64> = (0..n)
                .map(|i| mul(&mm, n, qdd_r)[i] + mul(&c, n, qd_r)[i] + g[i])
                .collect();
            let e = rel_err(&mul(&y, n, &pi), &want);
            assert!(e < TOL, "{name}: Y_r π vs M q̈_r + C q̇_r + g: {e:e}");
            let mut tau = vec![0.0; n];
            reference_torques_model::<f64, Dynamic>(&m, [q, qd, qd_r, qdd_r], m.gravity, &mut tau);
            let e = rel_err(&tau, &want);
            assert!(e < TOL, "{name}: reference_torques: {e:e}");
        }
    }
}

/// The regressor stacked over `states` random states (a different generator from the base
/// parameters' own).
fn stacked(m: &Model, states: usize, seed: u64) -> DMatrix<f64> {
    let n = m.dof();
    let p = 10 * n;
    let mut rng = Rng::new(seed);
    let mut w = DMatrix::<f64>::zeros(states * n, p);
    let mut y = vec![0.0; n * p];
    for s in 0..states {
        let x = random_inputs(&mut rng, n);
        let (q, qd, qdd) = (x.vector(Q), x.vector(Qd), x.vector(Qdd));
        joint_torque_regressor::<f64, Dynamic>(m, q, qd, qdd, m.gravity, Columns::All, &mut y);
        for k in 0..p {
            for i in 0..n {
                w[(s * n + i, k)] = y[k * n + i];
            }
        }
    }
    w
}

#[test]
fn base_parameters_are_the_rank_and_reproduce_the_efforts() {
    for (name, m) in models() {
        let (n, pi) = (m.dof(), parameters(&m));
        let base = BaseParameters::of(&m);
        // B = numerical rank (SVD, singular values above 1e-9 of the largest); the 32-DoF
        // tree's SVD (4 700 × 320) is left to the release-mode campaign.
        if n <= MAX_SVD_DOF {
            let w = stacked(&m, 4 * n + 20, 13);
            let sv = w.singular_values();
            let top = sv.max();
            let rank = sv.iter().filter(|s| **s > 1e-9 * top).count();
            assert_eq!(base.count(), rank, "{name}: B vs SVD rank");
        }
        let (gap_indep, gap_dep) = base.rank_gap();
        assert!(
            gap_indep > 1e-6 && gap_dep < 1e-12,
            "{name}: rank gap {gap_indep:e} / {gap_dep:e}"
        );
        // Y_b π_b = τ at other states
        let pi_b = base.apply(&pi);
        let mut rng = Rng::new(14);
        for _ in 0..3 {
            let x = random_inputs(&mut rng, n);
            let (q, qd, qdd) = (x.vector(Q), x.vector(Qd), x.vector(Qdd));
            let cols = Columns::Only(base.independent());
            let mut y = vec![0.0; n * base.count()];
            joint_torque_regressor::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, cols, &mut y);
            let mut tau = vec![0.0; n];
            rnea::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, &mut tau);
            let e = rel_err(&mul(&y, n, &pi_b), &tau);
            assert!(e < TOL, "{name}: Y_b π_b vs τ: {e:e}");
        }
        assert_eq!(base.names().len(), base.count());
    }
}

#[test]
fn ur5_base_parameter_names_regroup_the_distal_masses() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let m = load_model(root.join("robots/ur5.urdf")).unwrap();
    let base = BaseParameters::of(&m);
    assert_eq!(base.count(), 36);
    // The shoulder-lift link's ZZ absorbs the distal masses at the upper arm's 0.425 m.
    let zz2 = base.names().iter().find(|s| s.starts_with("ZZ2")).unwrap();
    assert_eq!(
        zz2,
        "ZZ2 + 0.180625·m3 + 0.180625·m4 + 0.180625·m5 + 0.180625·m6"
    );
}

#[test]
fn traced_regressors_equal_the_numeric_ones() {
    for (name, m, tip) in [
        ("ur5", ur5().0, ur5().1),
        ("small_tree", small_tree(21).0, small_tree(21).1),
    ] {
        let groups = vec![
            Group::Robot,
            Group::Regressor,
            Group::BaseRegressor,
            Group::Parameters,
        ];
        let opts = TraceOptions {
            groups,
            ..TraceOptions::default()
        };
        let set = trace_with(&m, tip, opts).unwrap();
        assert!(set.regrouped);
        let mut rng = Rng::new(15);
        for _ in 0..3 {
            let x = random_inputs(&mut rng, m.dof()).with(Params, parameters(&m));
            for f in [
                Function::Regressor,
                Function::RegressorReference,
                Function::BaseRegressor,
                Function::BaseRegressorReference,
                Function::MassMatrixWith,
                Function::NonlinearEffectsWith,
                Function::InverseDynamicsWith,
            ] {
                let traced = set.eval(set.get(f).unwrap(), &x);
                let want = reference(&m, tip, f, Method::Direct, &x);
                let e = rel_err(&traced, &want);
                assert!(e < TOL, "{name}: {}: {e:e}", f.name());
            }
        }
    }
}

#[test]
fn dynamics_with_the_nominal_parameters_are_the_constant_dynamics() {
    for (name, m) in models() {
        let mut rng = Rng::new(16);
        let mut x = random_inputs(&mut rng, m.dof());
        // A different π too: the run-time dynamics are Y π for any π.
        let pi: Vec<f64> = parameters(&m).iter().map(|p| p * 1.3).collect();
        x.set(Params, parameters(&m));
        let pairs = [
            (Function::MassMatrixWith, Function::MassMatrix),
            (Function::NonlinearEffectsWith, Function::NonlinearEffects),
            (Function::InverseDynamicsWith, Function::InverseDynamics),
        ];
        for (with, constant) in pairs {
            let a = reference(&m, 0, with, Method::Direct, &x);
            let b = reference(&m, 0, constant, Method::Direct, &x);
            assert!(rel_err(&a, &b) < TOL, "{name}: {}", with.name());
        }
        x.set(Params, pi.clone());
        let tau = reference(&m, 0, Function::InverseDynamicsWith, Method::Direct, &x);
        let y = reference(&m, 0, Function::Regressor, Method::Direct, &x);
        assert!(
            rel_err(&tau, &mul(&y, m.dof(), &pi)) < TOL,
            "{name}: τ(1.3 π) vs Y · 1.3 π"
        );
    }
}

#[test]
fn armature_is_on_the_mass_matrix_diagonal_everywhere() {
    use dynctl_runtime::algorithms::aba;
    let (mut m, _) = panda_like(8);
    let plain = m.clone();
    for (i, j) in m.joints.iter_mut().enumerate() {
        j.actuator.armature = 0.05 * (i + 1) as f64;
    }
    let (n, pi) = (m.dof(), parameters(&m));
    let mut rng = Rng::new(17);
    let x = random_inputs(&mut rng, n);
    let (q, qd, qdd) = (x.vector(Q), x.vector(Qd), x.vector(Qdd));
    let (mut ma, mut mp) = (vec![0.0; n * n], vec![0.0; n * n]);
    crba::<f64, Dynamic>(&m, q, &mut ma);
    crba::<f64, Dynamic>(&plain, q, &mut mp);
    for i in 0..n {
        mp[i * n + i] += m.joints[i].actuator.armature;
    }
    assert!(rel_err(&ma, &mp) < TOL, "M + diag(I_a)");
    // τ = Y π + I_a q̈, and ABA inverts it.
    let mut tau = vec![0.0; n];
    rnea::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, &mut tau);
    let mut y = vec![0.0; n * pi.len()];
    joint_torque_regressor::<f64, Dynamic>(&m, q, qd, qdd, m.gravity, Columns::All, &mut y);
    let y_pi = mul(&y, n, &pi);
    let want: Vec<f64> = (0..n)
        .map(|i| y_pi[i] + m.joints[i].actuator.armature * qdd[i])
        .collect();
    assert!(rel_err(&tau, &want) < TOL, "τ = Y π + I_a q̈");
    let mut back = vec![0.0; n];
    aba::<f64, Dynamic>(&m, q, qd, &tau, m.gravity, &mut back);
    assert!(
        rel_err(&back, qdd) < 1e-10,
        "ABA(RNEA(q̈)) = q̈ with armature"
    );
}

#[test]
fn traced_dynamics_with_armature_equal_the_numeric_ones() {
    let (mut m, tip) = small_tree(22);
    for (i, j) in m.joints.iter_mut().enumerate() {
        j.actuator.armature = 0.1 + 0.02 * i as f64;
    }
    let set = dynctl_codegen::trace::trace(&m, tip).unwrap();
    let mut rng = Rng::new(23);
    let x = random_inputs(&mut rng, m.dof());
    for f in [
        Function::MassMatrix,
        Function::MassMatrixInverse,
        Function::InverseDynamics,
        Function::ForwardDynamics,
    ] {
        let traced = set.eval(set.get(f).unwrap(), &x);
        let want = reference(&m, tip, f, Method::Direct, &x);
        assert!(rel_err(&traced, &want) < TOL, "{}", f.name());
    }
}

#[test]
fn the_armature_option_sets_every_joint_and_rejects_a_wrong_count() {
    use dynctl_codegen::{generate, ErrorKind, Options};
    let (m, _) = ur5();
    let opts = |a: Vec<f64>| Options {
        armature: Some(a),
        groups: vec![Group::Regressor],
        ..Options::default()
    };
    let code = generate(&m, "ur5", &opts(vec![0.5; 6])).unwrap().code;
    assert_eq!(code.matches("armature: 0.5,").count(), 6);
    let e = generate(&m, "ur5", &opts(vec![0.5; 5])).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidArmature);
    assert!(e.to_string().contains("armature has 5 values"), "{e}");
    let e = generate(&m, "ur5", &opts(vec![-1.0; 6])).unwrap_err();
    assert!(e.to_string().contains("not finite and non-negative"), "{e}");
}
