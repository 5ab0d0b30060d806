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
//! `computeABADerivatives`. On a free-flying base `∂/∂q` is in the free flyer's tangent space
//! (`d/dε f(q ⊕ ε δ)`, the base increment in the base frame: the dual configuration is seeded
//! with [`configuration_tangent`]) and the matrices are nv×nv. Matrices are written
//! column-major, n×n.

use super::root::configuration_tangent;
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

/// What a [`jacobian`] differentiates by.
#[derive(Clone, Copy)]
enum Wrt<'a> {
    /// The coordinates of one input vector (its index).
    Input(usize),
    /// The configuration `q` (input 0) of a free-flying model, in its tangent space: column
    /// `k` along the unit velocity `e_k` ([`configuration_tangent`]).
    Tangent(&'a Model),
}

impl<'a> Wrt<'a> {
    /// The configuration of `model` (input 0): its coordinates for a fixed base, its tangent
    /// space on a free-flying one.
    fn configuration(model: &'a Model) -> Self {
        match model.is_floating() {
            true => Wrt::Tangent(model),
            false => Wrt::Input(0),
        }
    }
}

/// The Jacobian of `f` (n outputs) with respect to `wrt`, one dual pass per column: column `k`
/// of `out` (n × the columns, column-major) is `∂f/∂inputs[wrt][k]` (or along the k-th tangent
/// direction of the configuration).
fn jacobian<T: Real, S: Storage, const K: usize>(
    inputs: [&[T]; K],
    wrt: Wrt<'_>,
    out: &mut [T],
    mut f: impl FnMut([&[Dual<T>]; K], &mut [Dual<T>]),
) {
    let (input, cols) = match wrt {
        Wrt::Input(j) => (j, inputs[j].len()),
        Wrt::Tangent(model) => (0, model.nv()),
    };
    let rows = out.len().checked_div(cols).unwrap_or(0);
    let mut x: [S::Array<Dual<T>>; K] = core::array::from_fn(|j| constants::<T, S>(inputs[j]));
    let mut y = S::filled(rows, Dual::constant(T::zero()));
    // direction k on, or (`on` false) off again
    let seed = |x: &mut [Dual<T>], k: usize, on: bool| match wrt {
        Wrt::Input(_) => x[k].eps = if on { T::one() } else { T::zero() },
        Wrt::Tangent(model) => seed_tangent::<T, S>(model, inputs[0], on.then_some(k), x),
    };
    for k in 0..cols {
        seed(x[input].as_mut(), k, true);
        f(core::array::from_fn(|j| x[j].as_ref()), y.as_mut());
        seed(x[input].as_mut(), k, false);
        for (r, e) in y.as_ref().iter().enumerate() {
            out[at(rows, r, k)] = e.eps;
        }
    }
}

/// Sets the tangents of the dual configuration `x` of `model` (at `q`) to
/// [`configuration_tangent`] along the unit velocity `e_k` (`k = Some`), or to zero.
fn seed_tangent<T: Real, S: Storage>(model: &Model, q: &[T], k: Option<usize>, x: &mut [Dual<T>]) {
    let mut delta = S::filled(model.nv(), T::zero());
    let mut t = S::filled(model.nq(), T::zero());
    if let Some(k) = k {
        delta.as_mut()[k] = T::one();
        configuration_tangent(model, q, delta.as_ref(), t.as_mut());
    }
    for (x, &t) in x.iter_mut().zip(t.as_ref()) {
        x.eps = t;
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
    for (wrt, out) in [(Wrt::configuration(model), dq), (Wrt::Input(1), dqd)] {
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
    jacobian::<T, S, 1>([q], Wrt::configuration(model), out, |[q], tau| {
        let zero = S::filled(model.nv(), Dual::constant(T::zero()));
        rnea::<Dual<T>, S>(model, q, zero.as_ref(), zero.as_ref(), g, tau)
    });
}

/// `Ṁ(q, q̇)`: the derivative of [`crba`]'s `M` along `q̇` (on a free-flying base along
/// `q ⊕ v dt`), one dual pass (n×n, symmetric).
pub fn mass_matrix_dot<T: Real, S: Storage>(model: &Model, q: &[T], qd: &[T], out: &mut [T]) {
    let n = model.nv();
    let mut x = constants::<T, S>(q);
    let mut tangent = S::filled(model.nq(), T::zero());
    let tangent = match model.is_floating() {
        true => {
            configuration_tangent(model, q, qd, tangent.as_mut());
            tangent.as_ref()
        }
        false => qd,
    };
    for (x, &v) in x.as_mut().iter_mut().zip(tangent) {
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
    let n = model.nv();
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
    for (wrt, out) in [(Wrt::configuration(model), dq), (Wrt::Input(1), dqd)] {
        jacobian::<T, S, 3>(x, wrt, out, |[q, qd, tau], qdd| {
            aba::<Dual<T>, S>(model, q, qd, tau, g, qdd)
        });
    }
    mass_matrix_inverse_aba::<T, S>(model, x[0], minv);
}
