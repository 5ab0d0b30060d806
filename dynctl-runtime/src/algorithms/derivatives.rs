//! Derivatives of the dynamics: ∂τ/∂(q, q̇), ∂q̈/∂(q, q̇, τ), Ṁ and ∂g/∂q.
//!
//! Each is forward-mode differentiation ([`Dual`] numbers) through the generic algorithms
//! every other function uses ([`rnea`], [`aba`], [`crba`]): one pass per column, seeding the
//! column's coordinate. On numbers a pass costs about three primal passes; traced on the
//! symbolic scalar, the primal parts are the same nodes in every pass (hash-consing) and the
//! tangents of the coordinates a body does not depend on are structural zeros, so the
//! generated code keeps only the O(N²) nonzero propagation (tree sparsity included).
//!
//! Coordinates are this crate's: for a revolute or continuous joint its angle, for a prismatic
//! joint its displacement — the tangent space of Pinocchio's `computeRNEADerivatives` /
//! `computeABADerivatives`. Matrices are written column-major, n×n.

use super::{aba, at, crba, ltdl_factor, ltdl_solve, mass_matrix_inverse_aba, rnea};
use crate::model::Model;
use crate::scalar::dual::Dual;
use crate::{Real, Storage};

/// The inputs as duals with zero derivative.
fn constants<T: Real, S: Storage>(x: &[T]) -> S::Array<Dual<T>> {
    let mut d = S::filled(x.len(), Dual::constant(T::zero()));
    for (d, &x) in d.as_mut().iter_mut().zip(x) {
        *d = Dual::constant(x);
    }
    d
}

/// The Jacobian of `f` (n outputs) with respect to input `wrt` of `inputs`, one dual pass per
/// column: column `k` of `out` (n × len(inputs[wrt]), column-major) is `∂f/∂inputs[wrt][k]`.
fn jacobian<T: Real, S: Storage, const K: usize>(
    inputs: [&[T]; K],
    wrt: usize,
    out: &mut [T],
    mut f: impl FnMut([&[Dual<T>]; K], &mut [Dual<T>]),
) {
    let cols = inputs[wrt].len();
    let rows = out.len().checked_div(cols).unwrap_or(0);
    let mut x: [S::Array<Dual<T>>; K] = core::array::from_fn(|j| constants::<T, S>(inputs[j]));
    let mut y = S::filled(rows, Dual::constant(T::zero()));
    for k in 0..cols {
        x[wrt][k].eps = T::one();
        f(core::array::from_fn(|j| x[j].as_ref()), y.as_mut());
        x[wrt][k].eps = T::zero();
        for (r, e) in y.as_ref().iter().enumerate() {
            out[at(rows, r, k)] = e.eps;
        }
    }
}

/// `∂τ/∂q` and `∂τ/∂q̇` of inverse dynamics ([`rnea`]) at `(q, q̇, q̈)` with gravity `gravity`
/// (`∂τ/∂q̈` is `M`), into `dq` and `dqd` (n×n each).
pub fn rnea_derivatives<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    gravity: [T; 3],
    dq: &mut [T],
    dqd: &mut [T],
) {
    let g = gravity.map(Dual::constant);
    for (wrt, out) in [(0, dq), (1, dqd)] {
        jacobian::<T, S, 3>(x, wrt, out, |[q, qd, qdd], tau| {
            rnea::<Dual<T>, S>(model, q, qd, qdd, g, tau)
        });
    }
}

/// `∂g/∂q` of the gravity effort `g(q)` (n×n).
pub fn gravity_derivative<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    gravity: [T; 3],
    out: &mut [T],
) {
    let g = gravity.map(Dual::constant);
    jacobian::<T, S, 1>([q], 0, out, |[q], tau| {
        let zero = S::filled(q.len(), Dual::constant(T::zero()));
        rnea::<Dual<T>, S>(model, q, zero.as_ref(), zero.as_ref(), g, tau)
    });
}

/// `Ṁ(q, q̇)`: the derivative of [`crba`]'s `M` along `q̇`, one dual pass (n×n, symmetric).
pub fn mass_matrix_dot<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T], out: &mut [T]) {
    let n = model.dof();
    let mut x = constants::<T, S>(q);
    for (x, &v) in x.as_mut().iter_mut().zip(qd) {
        x.eps = v;
    }
    let mut m = S::square(n, Dual::constant(T::zero()));
    crba::<Dual<T>, S>(model, x.as_ref(), m.as_mut());
    for (o, e) in out.iter_mut().zip(m.as_ref()) {
        *o = e.eps;
    }
}

/// An algorithm for `(∂τ/∂q, ∂τ/∂q̇)` at `(model, [q, q̇, q̈], gravity)` into the last two
/// arguments: [`rnea_derivatives`] or
/// [`rnea_derivatives_analytical`](super::rnea_derivatives_analytical).
pub type InverseDynamicsDerivatives<T> = fn(&Model, [&[T]; 3], [T; 3], &mut [T], &mut [T]);

/// How [`forward_dynamics_derivatives`] forms `−M⁻¹ ∂τ` from `∂τ/∂(q, q̇)`. The two have
/// operation counts within a few per cent of each other for a chain (the solves skip the zeros
/// of the tree-sparse `L`, the products those of `∂τ`), the products cost more on a branched
/// tree (its `M⁻¹` is dense), and the products are the shorter dependency chains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elimination {
    /// Two tree-sparse [`ltdl_solve`]s per column (each a chain of about 2·depth dependent
    /// multiply-adds).
    Solves,
    /// Dense products with `M⁻¹` (computed anyway, as the third output): every entry an
    /// independent n-term dot product.
    Product,
}

/// `(∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = M⁻¹)` of forward dynamics at `(q, q̇, τ)` through the inverse
/// dynamics: `M` by [`crba`] and its tree-sparse `LᵀDL`, `q̈ = M⁻¹(τ − n)`, `M⁻¹` by one
/// [`ltdl_solve`] per unit column, then `∂q̈/∂(q, q̇) = −M⁻¹ ∂τ/∂(q, q̇)` at that `q̈` (by
/// `dtau`), formed as `elimination` says. `out` holds the three n×n matrices.
pub fn forward_dynamics_derivatives<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    gravity: [T; 3],
    out: [&mut [T]; 3],
    (dtau, elimination): (InverseDynamicsDerivatives<T>, Elimination),
) {
    let [q, qd, tau] = x;
    let n = model.dof();
    let [dq, dqd, minv] = out;
    let mut h = S::square(n, T::zero());
    let h = h.as_mut();
    crba::<T, S>(model, q, h);
    ltdl_factor(model, h);
    // q̈ = M⁻¹ (τ − n(q, q̇))
    let mut qdd = S::filled(n, T::zero());
    let zero = S::filled(n, T::zero());
    rnea::<T, S>(model, q, qd, zero.as_ref(), gravity, qdd.as_mut());
    for (b, &t) in qdd.as_mut().iter_mut().zip(tau) {
        *b = t - *b;
    }
    ltdl_solve(model, h, qdd.as_mut());
    dtau(model, [q, qd, qdd.as_ref()], gravity, dq, dqd);
    for col in 0..n {
        let e = &mut minv[col * n..(col + 1) * n];
        e.iter_mut().for_each(|e| *e = T::zero());
        e[col] = T::one();
        ltdl_solve(model, h, e);
        if elimination == Elimination::Solves {
            for d in [&mut *dq, &mut *dqd] {
                let c = &mut d[col * n..(col + 1) * n];
                ltdl_solve(model, h, c);
                c.iter_mut().for_each(|e| *e = -*e);
            }
        }
    }
    super::mirror_lower(n, minv);
    if elimination == Elimination::Product {
        for d in [dq, dqd] {
            negated_product::<T, S>(n, minv, d);
        }
    }
}

/// `d ← −M⁻¹ d` for the n×n column-major `d`, given `M⁻¹` (`minv`, n×n), by dense products.
fn negated_product<T: Real, S: Storage>(n: usize, minv: &[T], d: &mut [T]) {
    let mut c = S::filled(n, T::zero());
    let c = c.as_mut();
    for col in d.chunks_exact_mut(n.max(1)) {
        c.copy_from_slice(col);
        for (r, e) in col.iter_mut().enumerate() {
            // (−M⁻¹ d)ᵣ = −Σₖ (M⁻¹)ᵣₖ dₖ
            *e = (0..n).fold(T::zero(), |acc, k| acc - minv[at(n, r, k)] * c[k]);
        }
    }
}

/// [`forward_dynamics_derivatives`] by dual numbers through [`aba`] (one pass per column of
/// `∂q̈/∂q` and `∂q̈/∂q̇`) and `M⁻¹` by [`mass_matrix_inverse_aba`]: the alternative the
/// generator compares.
pub fn forward_dynamics_derivatives_aba<T: Real, S: Storage>(
    model: &Model,
    x: [&[T]; 3],
    gravity: [T; 3],
    out: [&mut [T]; 3],
) {
    let g = gravity.map(Dual::constant);
    let [dq, dqd, minv] = out;
    for (wrt, out) in [(0, dq), (1, dqd)] {
        jacobian::<T, S, 3>(x, wrt, out, |[q, qd, tau], qdd| {
            aba::<Dual<T>, S>(model, q, qd, tau, g, qdd)
        });
    }
    mass_matrix_inverse_aba::<T, S>(model, x[0], minv);
}
