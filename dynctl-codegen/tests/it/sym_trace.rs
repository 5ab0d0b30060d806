//! Tracing the runtime's algorithms on hand-built models: every traced function equals the
//! numeric algorithm, structural properties hold, and the operation counts meet the targets.

use crate::sym_support;

use dynctl_codegen::stats::table_of;
use dynctl_codegen::sym::{Graph, InputKind, InputValues, NodeId};
use dynctl_codegen::trace::{trace, FunctionSet};
use dynctl_runtime::nalgebra::SVector;
use dynctl_runtime::registry::Function as F;
use dynctl_runtime::{GenericModel, Model};
use dynctl_test_dispatch::{expect_arm, Arguments, Dispatch};
use std::time::Instant;
use sym_support::*;

fn traced(model: &Model, tip: usize) -> FunctionSet {
    let t = Instant::now();
    let set = trace(model, tip).expect("valid model traces");
    eprintln!(
        "{}: traced {} functions in {:.1} ms, {} graph nodes",
        model.name,
        set.functions.len(),
        t.elapsed().as_secs_f64() * 1e3,
        set.graph.len()
    );
    eprint!("{}", table_of(&set).render_text());
    set
}

/// The functions traced by default: the `RobotModel` group's.
fn robot_functions() -> Vec<F> {
    F::ALL
        .into_iter()
        .filter(|f| f.spec().group == dynctl_runtime::registry::Group::Robot)
        .collect()
}

#[test]
fn hand_built_models_match_the_numeric_algorithms() {
    let models = [planar_2r(), ur5(), puma560(), panda_like(7), small_tree(11)];
    for (model, tip) in &models {
        let set = traced(model, *tip);
        let names: Vec<_> = set.functions.iter().map(|f| f.function).collect();
        assert_eq!(names, robot_functions());
        let worst = check_against_numeric(model, &set, 42, 20, 1e-12);
        eprintln!("{}: worst relative error {worst:e}", model.name);
    }
}

fn svec<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::from_column_slice(v)
}

#[test]
fn generic_model_agrees_for_the_ur5() {
    let (model, tip) = ur5();
    let set = trace(&model, tip).unwrap();
    let gm = GenericModel::<6>::new(model.clone(), Some("tool")).unwrap();
    let mut rng = Rng::new(5);
    for _ in 0..10 {
        let x = random_inputs(&mut rng, 6);
        let args = Arguments {
            q: svec::<6>(x.vector(InputKind::Q)),
            qd: svec::<6>(x.vector(InputKind::Qd)),
            qdd: svec::<6>(x.vector(InputKind::Qdd)),
            tau: svec::<6>(x.vector(InputKind::Tau)),
        };
        for f in &set.functions {
            let want = expect_arm(f.function, f.function.invoke(&gm, &args)).to_vec();
            let got = set.eval(f, &x);
            // M⁻¹ and q̈ may be computed by another algorithm than GenericModel's:
            // conditioning-level tolerance.
            let tol = match f.method {
                Some(m) if m != f.function.spec().methods[0] => 1e-9,
                _ => 1e-12,
            };
            let e = rel_err(&got, &want);
            assert!(e < tol, "{}: relative error {e:e}", f.name);
        }
    }
}

fn eval_at(g: &Graph, outs: &[NodeId], x: &InputValues) -> Vec<f64> {
    g.eval(outs, x)
}

#[test]
fn mass_matrix_derivative_is_c_plus_c_transpose() {
    for (model, tip) in [ur5(), small_tree(3), panda_like(9)] {
        let set = trace(&model, tip).unwrap();
        let n = model.dof();
        let mut g = set.graph.clone();
        let m = set.get(F::MassMatrix).unwrap().outputs.clone();
        let c = set.get(F::CoriolisMatrix).unwrap().outputs.clone();
        let dm: Vec<Vec<NodeId>> = (0..n).map(|k| g.derivative(&m, InputKind::Q, k)).collect();
        let mut rng = Rng::new(17);
        for _ in 0..5 {
            let x = random_inputs(&mut rng, n);
            let cv = eval_at(&g, &c, &x);
            let mut mdot = vec![0.0; n * n];
            for (k, d) in dm.iter().enumerate() {
                for (acc, v) in mdot.iter_mut().zip(eval_at(&g, d, &x)) {
                    *acc += v * x.vector(InputKind::Qd)[k];
                }
            }
            let mut ctc = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    ctc[j * n + i] = cv[j * n + i] + cv[i * n + j];
                }
            }
            let e = rel_err(&mdot, &ctc);
            assert!(e < 1e-11, "{}: Ṁ vs C + Cᵀ: {e:e}", model.name);
        }
    }
}

#[test]
fn jacobian_is_the_derivative_of_forward_kinematics() {
    for (model, tip) in [ur5(), small_tree(5), panda_like(1)] {
        let set = trace(&model, tip).unwrap();
        let n = model.dof();
        let mut g = set.graph.clone();
        let fk = set.get(F::ForwardKinematics).unwrap().outputs.clone();
        let j = set.get(F::Jacobian).unwrap().outputs.clone();
        let dfk: Vec<Vec<NodeId>> = (0..n).map(|k| g.derivative(&fk, InputKind::Q, k)).collect();
        let mut rng = Rng::new(23);
        for _ in 0..5 {
            let x = random_inputs(&mut rng, n);
            let jv = eval_at(&g, &j, &x);
            let p = eval_at(&g, &fk, &x);
            let r = |i: usize, k: usize| p[3 + 3 * i + k];
            for (k, d) in dfk.iter().enumerate() {
                let dv = eval_at(&g, d, &x);
                // ∂R/∂q_k Rᵀ = [ω_k]×
                let w =
                    |i: usize, l: usize| (0..3).map(|m| dv[3 + 3 * i + m] * r(l, m)).sum::<f64>();
                let got = [dv[0], dv[1], dv[2], w(2, 1), w(0, 2), w(1, 0)];
                let e = rel_err(&got, &jv[6 * k..6 * k + 6]);
                assert!(
                    e < 1e-12,
                    "{} column {k}: {got:?} vs {:?}",
                    model.name,
                    &jv[6 * k..6 * k + 6]
                );
            }
        }
    }
}

#[test]
fn structural_zeros_and_symmetry_carry_no_code() {
    let (model, tip) = small_tree(2);
    let set = trace(&model, tip).unwrap();
    let n = model.dof();
    let m = &set.get(F::MassMatrix).unwrap().outputs;
    let minv = &set.get(F::MassMatrixInverse).unwrap().outputs;
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[j * n + i], m[i * n + j], "M({i},{j})");
            assert_eq!(minv[j * n + i], minv[i * n + j], "M⁻¹({i},{j})");
        }
    }
    // Joints 2 (branch 1) and 4 (branch 2) share only the root: M(2, 4) = 0 structurally.
    assert!(set.graph.is_zero(m[4 * n + 2]));
    let c = &set.get(F::CoriolisMatrix).unwrap().outputs;
    assert!(set.graph.is_zero(c[4 * n + 2]) && set.graph.is_zero(c[2 * n + 4]));
    // The tip is on branch 2: the Jacobian columns of joints 1, 2 are zero.
    let jac = &set.get(F::Jacobian).unwrap().outputs;
    assert!(jac[6..18].iter().all(|&o| set.graph.is_zero(o)));
    // gravity reads only q; forward dynamics reads q, q̇ and τ.
    let used = |f: F| set.graph.inputs_used(&set.get(f).unwrap().outputs);
    assert_eq!(
        used(F::Gravity).into_iter().collect::<Vec<_>>(),
        vec![InputKind::Q]
    );
    assert_eq!(
        used(F::ForwardDynamics).into_iter().collect::<Vec<_>>(),
        vec![InputKind::Q, InputKind::Qd, InputKind::Tau]
    );
    // The fused function shares everything: it costs less than its parts added up.
    let cost = |f: F| set.op_counts(set.get(f).unwrap()).total();
    let parts: usize = [
        F::ForwardKinematics,
        F::Jacobian,
        F::JacobianDotQdot,
        F::MassMatrix,
        F::NonlinearEffects,
    ]
    .into_iter()
    .map(cost)
    .sum();
    assert!(cost(F::DynamicsTerms) < parts);
    // Every output node is in the (pruned) graph, and nothing dead is left.
    let all: Vec<NodeId> = set
        .functions
        .iter()
        .flat_map(|f| f.outputs.iter().copied())
        .collect();
    assert_eq!(set.graph.topo_order(&all).len(), set.graph.len());
}

#[test]
fn six_dof_inverse_dynamics_is_under_250_multiplications() {
    for (model, tip) in [ur5(), puma560()] {
        let set = trace(&model, tip).unwrap();
        let c = set.op_counts(set.get(F::InverseDynamics).unwrap());
        eprintln!("{}: inverse dynamics {c:?}", model.name);
        assert!(c.mul < 250, "{}: {} multiplications", model.name, c.mul);
        assert!(c.sin_cos <= 6);
    }
}

#[test]
fn a_31_dof_tree_traces_and_matches() {
    let (model, tip) = big_tree(99);
    assert!(model.dof() >= 30);
    let set = traced(&model, tip);
    let c = set.op_counts(set.get(F::CoriolisMatrix).unwrap());
    eprintln!("big_tree coriolis_matrix {c:?}");
    check_against_numeric(&model, &set, 8, 2, 1e-12);
}

#[test]
fn op_table_json_lists_every_function_with_its_counts() {
    let (model, tip) = puma560();
    let set = trace(&model, tip).unwrap();
    let table = table_of(&set);
    let json = table.render_json();
    for f in &set.functions {
        let c = set.op_counts(f);
        let want = format!(
            "\"{}\": {{\"add\": {}, \"mul\": {}, \"div\": {}, \"neg\": {}, \"sin_cos\": {}",
            f.name,
            c.add + c.neg,
            c.mul,
            c.div,
            c.neg,
            c.sin_cos
        );
        assert!(json.contains(&want), "{want} not in {json}");
    }
    assert!(json.contains("\"method\": \"crba+ltdl\"") || json.contains("\"method\": \"aba\""));
    let text = table.render_text();
    assert_eq!(text.lines().count(), 2 + robot_functions().len());
    // Unknown tips are errors, not panics: the crate's error, naming no file (a model in memory).
    let e = trace(&model, model.frames.len()).unwrap_err();
    assert_eq!(e.kind(), dynctl_codegen::ErrorKind::UnknownTip);
    assert_eq!(e.file(), "");
    assert!(
        e.to_string()
            .starts_with(&format!("model `{}` has", model.name)),
        "{e}"
    );
}

#[test]
fn a_model_without_joints_traces() {
    let mut model = empty_model("rigid");
    model.frames.push(dynctl_runtime::Frame {
        name: "tool".into(),
        body: None,
        placement: dynctl_runtime::spatial::Pose::identity(),
    });
    let set = trace(&model, 1).unwrap();
    let fk = set.get(F::ForwardKinematics).unwrap();
    assert_eq!(fk.outputs.len(), 12);
    assert!(set.get(F::MassMatrix).unwrap().outputs.is_empty());
    let x = InputValues::default();
    assert_eq!(
        set.eval(fk, &x),
        vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    );
}
