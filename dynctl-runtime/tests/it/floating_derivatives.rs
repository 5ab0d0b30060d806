//! The derivatives on a free-flying base, in the free flyer's tangent space
//! (`∂/∂q` = `d/dε f(q ⊕ ε δ)`, Pinocchio's convention), on seeded random trees hung from a
//! random base body: the two routes agree (dual numbers through RNEA / ABA and Carpentier &
//! Mansard's recursion; `−M⁻¹ ∂τ` by solves and by products), and each derivative equals
//! central finite differences along the manifold (`q ⊕ ε eₖ` by `free_flyer::integrate`):
//! `∂τ/∂(q, v)`, `∂q̈/∂(q, v, τ)`, `∂g/∂q` and `Ṁ` (also `= C + Cᵀ`).

use dynctl_runtime::algorithms as alg;
use dynctl_runtime::free_flyer;
use dynctl_runtime::model::{body_inertia, rpy_matrix};
use dynctl_runtime::nalgebra::{DMatrix, DVector, SVector};
use dynctl_runtime::{Dynamic, Model, Root};
use dynctl_test_rng::Rng;

use crate::tree_support;
use tree_support::random_tree;

/// Agreement of two exact routes (rounding only), relative to the matrix's norm.
const TOL: f64 = 1e-10;
/// Central finite-difference step and the agreement it gives (truncation O(h²)).
const FD_STEP: f64 = 1e-5;
const FD_TOL: f64 = 1e-6;
/// Trees and states per tree.
const TREES: usize = 4;
const STATES: usize = 3;

/// A random tree of `n` joints on a free-flying base with a random inertia.
fn floating_tree(rng: &mut Rng, n: usize) -> Model {
    let mut m = random_tree(rng, n);
    let (p1, p2) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
    let p3 = rng.uniform((p1 - p2).abs() + 0.001, p1 + p2);
    let r = rpy_matrix([0; 3].map(|_| rng.uniform(-3.0, 3.0)));
    let c = [0; 3].map(|_| rng.uniform(-0.2, 0.2));
    let inertia = body_inertia(rng.uniform(1.0, 10.0), c, r, [p1, p2, p3, 0.0, 0.0, 0.0]);
    m.root = Root::FreeFlyer { inertia };
    m.validate().expect("a valid floating model");
    m
}

/// A state `(q, v, a, τ)`: the base in a 2 m box with a uniform orientation, joints in [−3, 3].
fn state(rng: &mut Rng, m: &Model) -> [DVector<f64>; 4] {
    let u = [0; 6].map(|_| rng.unit());
    let base = free_flyer::random_configuration(u, [-1.0; 3], [1.0; 3]);
    let joints = rng.vec(m.dof(), -3.0, 3.0);
    let q = DVector::from_iterator(m.nq(), base.iter().copied().chain(joints));
    let mut v = || DVector::from_vec(rng.normal_vec(m.nv()));
    [q, v(), v(), v()]
}

/// `q ⊕ δ ε`: the free flyer's exponential map for the base, `q + δ ε` for the joints.
fn integrate(m: &Model, q: &DVector<f64>, delta: &DVector<f64>, eps: f64) -> DVector<f64> {
    let base = free_flyer::integrate(
        &SVector::<f64, 7>::from_column_slice(&q.as_slice()[..7]),
        &SVector::<f64, 6>::from_column_slice(&delta.as_slice()[..6]),
        eps,
    );
    let joints = (0..m.dof()).map(|i| q[7 + i] + delta[6 + i] * eps);
    DVector::from_iterator(m.nq(), base.iter().copied().chain(joints))
}

/// The unit velocity `e_k`.
fn unit(m: &Model, k: usize) -> DVector<f64> {
    DVector::from_fn(m.nv(), |i, _| f64::from(u8::from(i == k)))
}

/// Central differences of `f` (rows outputs) along `q ⊕ ε e_k`, one column per k.
fn fd_configuration(
    m: &Model,
    q: &DVector<f64>,
    rows: usize,
    f: impl Fn(&DVector<f64>) -> DVector<f64>,
) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(rows, m.nv());
    for k in 0..m.nv() {
        let e = unit(m, k);
        let d = (f(&integrate(m, q, &e, FD_STEP)) - f(&integrate(m, q, &e, -FD_STEP)))
            / (2.0 * FD_STEP);
        out.set_column(k, &d);
    }
    out
}

/// Central differences of `f` in the coordinates of a vector argument `x`.
fn fd_vector(
    x: &DVector<f64>,
    rows: usize,
    f: impl Fn(&DVector<f64>) -> DVector<f64>,
) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(rows, x.len());
    for k in 0..x.len() {
        let (mut hi, mut lo) = (x.clone(), x.clone());
        hi[k] += FD_STEP;
        lo[k] -= FD_STEP;
        out.set_column(k, &((f(&hi) - f(&lo)) / (2.0 * FD_STEP)));
    }
    out
}

fn assert_close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64) {
    let err = (got - want).norm() / want.norm().max(1.0);
    assert!(
        err < tol,
        "{what}: relative error {err:e}\n{got}\n{want}\n{}",
        got - want
    );
}

fn rnea(m: &Model, q: &DVector<f64>, v: &DVector<f64>, a: &DVector<f64>) -> DVector<f64> {
    let mut tau = DVector::zeros(m.nv());
    alg::rnea::<f64, Dynamic>(
        m,
        q.as_slice(),
        v.as_slice(),
        a.as_slice(),
        m.gravity,
        tau.as_mut_slice(),
    );
    tau
}

fn aba(m: &Model, q: &DVector<f64>, v: &DVector<f64>, tau: &DVector<f64>) -> DVector<f64> {
    let mut qdd = DVector::zeros(m.nv());
    alg::aba::<f64, Dynamic>(
        m,
        q.as_slice(),
        v.as_slice(),
        tau.as_slice(),
        m.gravity,
        qdd.as_mut_slice(),
    );
    qdd
}

fn square(m: &Model) -> DMatrix<f64> {
    DMatrix::zeros(m.nv(), m.nv())
}

/// Each random tree (with 1 to 4 joints, so roots and deeper joints) at a few states.
fn each_state(seed: u64, mut check: impl FnMut(&Model, &[DVector<f64>; 4])) {
    let mut rng = Rng::new(seed);
    for t in 0..TREES {
        let m = floating_tree(&mut rng, 1 + t);
        for _ in 0..STATES {
            let x = state(&mut rng, &m);
            check(&m, &x);
        }
    }
}

#[test]
fn inverse_dynamics_derivatives_agree_and_match_finite_differences() {
    each_state(2711, |m, [q, v, a, _]| {
        let x = [q.as_slice(), v.as_slice(), a.as_slice()];
        let (mut dq, mut dv) = (square(m), square(m));
        alg::rnea_derivatives::<f64, Dynamic>(
            m,
            x,
            m.gravity,
            dq.as_mut_slice(),
            dv.as_mut_slice(),
        );
        let (mut dq_a, mut dv_a) = (square(m), square(m));
        let (dq_s, dv_s) = (dq_a.as_mut_slice(), dv_a.as_mut_slice());
        alg::rnea_derivatives_analytical::<f64, Dynamic>(m, x, m.gravity, dq_s, dv_s);
        assert_close("∂τ/∂q analytical = dual", &dq_a, &dq, TOL);
        assert_close("∂τ/∂v analytical = dual", &dv_a, &dv, TOL);
        let fd_q = fd_configuration(m, q, m.nv(), |q| rnea(m, q, v, a));
        assert_close(
            "∂τ/∂q = finite differences on the manifold",
            &dq,
            &fd_q,
            FD_TOL,
        );
        let fd_v = fd_vector(v, m.nv(), |v| rnea(m, q, v, a));
        assert_close("∂τ/∂v = finite differences", &dv, &fd_v, FD_TOL);
        // ∂g/∂q by both routes
        let (mut dg, mut dg_a) = (square(m), square(m));
        alg::gravity_derivative::<f64, Dynamic>(m, q.as_slice(), m.gravity, dg.as_mut_slice());
        let dg_s = dg_a.as_mut_slice();
        alg::gravity_derivative_analytical::<f64, Dynamic>(m, q.as_slice(), m.gravity, dg_s);
        assert_close("∂g/∂q analytical = dual", &dg_a, &dg, TOL);
        let zero = DVector::zeros(m.nv());
        let fd_g = fd_configuration(m, q, m.nv(), |q| rnea(m, q, &zero, &zero));
        assert_close("∂g/∂q = finite differences", &dg, &fd_g, FD_TOL);
    });
}

#[test]
fn forward_dynamics_derivatives_agree_and_match_finite_differences() {
    each_state(2712, |m, [q, v, _, tau]| {
        let x = [q.as_slice(), v.as_slice(), tau.as_slice()];
        let mut outs = [
            [square(m), square(m), square(m)],
            [square(m), square(m), square(m)],
        ];
        let [aba_out, ltdl_out] = &mut outs;
        let [a, b, c] = aba_out.each_mut().map(|d| d.as_mut_slice());
        alg::forward_dynamics_derivatives_aba::<f64, Dynamic>(m, x, m.gravity, [a, b, c]);
        let routes = [
            (
                alg::rnea_derivatives_analytical::<f64, Dynamic>
                    as alg::InverseDynamicsDerivatives<f64>,
                alg::Elimination::Solves,
            ),
            (
                alg::rnea_derivatives::<f64, Dynamic>,
                alg::Elimination::Product,
            ),
        ];
        for how in routes {
            let [a, b, c] = ltdl_out.each_mut().map(|d| d.as_mut_slice());
            alg::forward_dynamics_derivatives::<f64, Dynamic>(m, x, m.gravity, [a, b, c], how);
            for (k, name) in ["∂q̈/∂q", "∂q̈/∂v", "∂q̈/∂τ"].iter().enumerate() {
                assert_close(name, &ltdl_out[k], &aba_out[k], TOL);
            }
        }
        let [dq, dv, dtau] = &outs[0];
        let fd_q = fd_configuration(m, q, m.nv(), |q| aba(m, q, v, tau));
        assert_close(
            "∂q̈/∂q = finite differences on the manifold",
            dq,
            &fd_q,
            FD_TOL,
        );
        let fd_v = fd_vector(v, m.nv(), |v| aba(m, q, v, tau));
        assert_close("∂q̈/∂v = finite differences", dv, &fd_v, FD_TOL);
        let fd_tau = fd_vector(tau, m.nv(), |tau| aba(m, q, v, tau));
        assert_close("∂q̈/∂τ = finite differences", dtau, &fd_tau, FD_TOL);
    });
}

#[test]
fn mass_matrix_dot_is_the_derivative_along_the_velocity() {
    each_state(2713, |m, [q, v, ..]| {
        let mut m_dot = square(m);
        alg::mass_matrix_dot::<f64, Dynamic>(m, q.as_slice(), v.as_slice(), m_dot.as_mut_slice());
        let mut c = square(m);
        alg::coriolis_matrix::<f64, Dynamic>(m, q.as_slice(), v.as_slice(), c.as_mut_slice());
        assert_close("Ṁ = C + Cᵀ", &m_dot, &(&c + c.transpose()), TOL);
        let mass = |q: &DVector<f64>| {
            let mut out = square(m);
            alg::crba::<f64, Dynamic>(m, q.as_slice(), out.as_mut_slice());
            out
        };
        let fd = (mass(&integrate(m, q, v, FD_STEP)) - mass(&integrate(m, q, v, -FD_STEP)))
            / (2.0 * FD_STEP);
        assert_close("Ṁ = d/dt M(q ⊕ v t)", &m_dot, &fd, FD_TOL);
    });
}
