//! The derivative functions (`Group::Derivatives`) against central finite differences of the
//! functions they differentiate, by every method, on the shipped robots and seeded random
//! trees; and traced = numeric.

use crate::sym_support;

use dynctl_codegen::load_model;
use dynctl_codegen::sym::InputValues;
use dynctl_codegen::trace::{trace_with, TraceOptions};
use dynctl_runtime::registry::{Function, Group, InputKind, Method};
use dynctl_runtime::Model;
use std::path::Path;
use sym_support::*;

/// Central-difference step: truncation `h² f'''` and rounding `ε f / h` both near 1e-10 for
/// these models' magnitudes.
const STEP: f64 = 1e-5;
/// Tolerance of a derivative against its central difference (relative to max(1, max |d|)).
const FD_TOL: f64 = 1e-6;

/// The shipped descriptions (robots/*.urdf, *.yaml).
fn shipped() -> Vec<(Model, usize)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("robots/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("urdf" | "yaml")
            )
        })
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let m = load_model(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let tip = m.default_tip();
            (m, tip)
        })
        .collect()
}

/// Shipped robots and seeded random trees (branches, prismatic and off-axis joints).
fn models() -> Vec<(Model, usize)> {
    let mut all = shipped();
    all.extend((0..3).map(small_tree));
    all.extend([panda_like(7), big_tree(3)]);
    all
}

/// The central difference of `f`'s output (all blocks) along input `wrt`, one column per
/// coordinate, column-major (rows: the output length).
fn central_difference(
    model: &Model,
    tip: usize,
    f: Function,
    x: &InputValues,
    wrt: InputKind,
) -> Vec<f64> {
    let n = x.vector(wrt).len();
    let mut cols = Vec::new();
    for k in 0..n {
        let at = |h: f64| {
            let mut y = x.clone();
            y.vector_mut(wrt)[k] += h;
            reference(model, tip, f, f.spec().methods[0], &y)
        };
        let (plus, minus) = (at(STEP), at(-STEP));
        cols.extend(plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * STEP)));
    }
    cols
}

/// `got` (blocks of n×n) against `want`.
fn assert_close(model: &Model, what: &str, got: &[f64], want: &[f64], tol: f64) {
    let e = rel_err(got, want);
    assert!(e <= tol, "{}: {what}: relative error {e:e}", model.name);
}

/// Every derivative function, by each method, at `states` seeded states of every model, checked
/// against `check(model, tip, function, method, state, value)`.
fn for_each(
    states: usize,
    mut check: impl FnMut(&Model, usize, Function, Method, &InputValues, &[f64]),
) {
    for (model, tip) in models() {
        let mut rng = Rng::new(17);
        for _ in 0..states {
            let x = random_inputs(&mut rng, model.dof());
            for f in Function::ALL
                .into_iter()
                .filter(|f| f.spec().group == Group::Derivatives)
            {
                for &method in f.spec().methods {
                    let value = reference(&model, tip, f, method, &x);
                    check(&model, tip, f, method, &x, &value);
                }
            }
        }
    }
}

#[test]
fn derivatives_equal_central_differences() {
    use InputKind::*;
    for_each(2, |model, tip, f, method, x, value| {
        let n = model.dof();
        let nn = n * n;
        let what = |w: &str| format!("{} ({}) {w}", f.name(), method.name());
        let fd = |g: Function, wrt| central_difference(model, tip, g, x, wrt);
        match f {
            Function::InverseDynamicsDerivatives => {
                let id = Function::InverseDynamics;
                assert_close(model, &what("∂τ/∂q"), &value[..nn], &fd(id, Q), FD_TOL);
                assert_close(model, &what("∂τ/∂q̇"), &value[nn..], &fd(id, Qd), FD_TOL);
            }
            Function::ForwardDynamicsDerivatives => {
                let fdyn = Function::ForwardDynamics;
                assert_close(model, &what("∂q̈/∂q"), &value[..nn], &fd(fdyn, Q), FD_TOL);
                let dqd = &value[nn..2 * nn];
                assert_close(model, &what("∂q̈/∂q̇"), dqd, &fd(fdyn, Qd), FD_TOL);
                let minv = reference(model, tip, Function::MassMatrixInverse, Method::CrbaLtdl, x);
                assert_close(model, &what("∂q̈/∂τ = M⁻¹"), &value[2 * nn..], &minv, 1e-10);
                assert_close(
                    model,
                    &what("∂q̈/∂τ"),
                    &value[2 * nn..],
                    &fd(fdyn, Tau),
                    FD_TOL,
                );
            }
            Function::MassMatrixDot => {
                // Ṁ = Σ ∂M/∂qⱼ q̇ⱼ: the central difference of M along q̇.
                let qd = x.vector(Qd);
                let m_at = |h: f64| {
                    let mut y = x.clone();
                    y.vector_mut(Q)
                        .iter_mut()
                        .zip(qd)
                        .for_each(|(q, v)| *q += h * v);
                    reference(model, tip, Function::MassMatrix, Method::Direct, &y)
                };
                let (p, m) = (m_at(STEP), m_at(-STEP));
                let want: Vec<f64> = p
                    .iter()
                    .zip(&m)
                    .map(|(p, m)| (p - m) / (2.0 * STEP))
                    .collect();
                assert_close(model, &what("Ṁ"), value, &want, FD_TOL);
            }
            Function::GravityDerivative => {
                let g = Function::Gravity;
                assert_close(model, &what("∂g/∂q"), value, &fd(g, Q), FD_TOL);
            }
            _ => unreachable!("only the derivative group is iterated"),
        }
    });
}

#[test]
fn methods_agree_and_mass_matrix_dot_is_c_plus_c_transpose() {
    for_each(3, |model, tip, f, method, x, value| {
        let first = reference(model, tip, f, f.spec().methods[0], x);
        let what = format!(
            "{} by {} vs {}",
            f.name(),
            method.name(),
            f.spec().methods[0].name()
        );
        assert_close(model, &what, value, &first, 1e-10);
        if f == Function::MassMatrixDot {
            let n = model.dof();
            let c = reference(model, tip, Function::CoriolisMatrix, Method::Direct, x);
            let want: Vec<f64> = (0..n * n).map(|k| c[k] + c[(k % n) * n + k / n]).collect();
            assert_close(model, "Ṁ = C + Cᵀ", value, &want, 1e-10);
        }
    });
}

#[test]
fn traced_derivatives_equal_the_numeric_ones() {
    let mut traced = Vec::new();
    for (model, tip) in [ur5(), puma560(), small_tree(1), panda_like(2)] {
        let opts = TraceOptions {
            groups: vec![Group::Derivatives],
            ..TraceOptions::default()
        };
        let set = trace_with(&model, tip, opts).unwrap();
        let group: Vec<Function> = Function::ALL
            .into_iter()
            .filter(|f| f.spec().group == Group::Derivatives)
            .collect();
        let functions: Vec<Function> = set.functions.iter().map(|f| f.function).collect();
        assert_eq!(
            functions, group,
            "every derivative function traced, nothing else"
        );
        let worst = check_against_numeric(&model, &set, 5, 5, 1e-12);
        eprintln!("{}: worst traced vs numeric {worst:e}", model.name);
        traced.extend(set.functions.iter().map(|f| (f.function, f.method)));
    }
    // These models keep each route of ∂τ and ∂q̈ somewhere (the UR5 and PUMA the dual one,
    // the others the analytical one; for ∂q̈ `−M⁻¹ ∂τ` by products on the chains and by
    // tree-sparse solves on the branched tree), so each is checked as traced code too.
    use Function::{ForwardDynamicsDerivatives as Fd, InverseDynamicsDerivatives as Id};
    for (f, m) in [
        (Id, Method::Analytical),
        (Id, Method::Dual),
        (Fd, Method::Analytical),
        (Fd, Method::AnalyticalProduct),
        (Fd, Method::CrbaLtdlProduct),
    ] {
        let covered = traced.contains(&(f, Some(m)));
        assert!(covered, "no model traced {} by {}", f.name(), m.name());
    }
}
