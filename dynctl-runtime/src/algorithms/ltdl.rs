//! Sparse `LᵀDL` factorisation of the mass matrix along the kinematic tree.

use super::at;
use super::root::tree_parent;
use crate::model::Model;
use crate::{Real, Storage};

/// Factorises the n×n column-major `h` in place as `H = Lᵀ D L` (Featherstone's LTDL, RBDA
/// §6.5): `L` unit lower-triangular with the tree's sparsity, nonzero only at (k, i) with i an
/// ancestor of k, so the fill-in the branches would induce never appears. On return the
/// diagonal holds D and the lower triangle L (the upper triangle is left unchanged).
///
/// `h` is nv×nv; a free-flying base enters as a chain of six virtual nodes above the root
/// joints (the dense 6×6 base block and the base's coupling to every joint).
pub fn ltdl_factor<T: Real>(model: &Model, h: &mut [T]) {
    let n = model.nv();
    for k in (0..n).rev() {
        // One reciprocal per pivot, shared by every multiplier of row k.
        let inv_kk = T::one() / h[at(n, k, k)];
        let mut i = tree_parent(model, k);
        while let Some(ii) = i {
            // a = H_ki / H_kk ;  H_ij −= a H_kj over the ancestors j of i ;  H_ki = a
            let a = h[at(n, k, ii)] * inv_kk;
            let mut j = Some(ii);
            while let Some(jj) = j {
                let h_kj = h[at(n, k, jj)];
                h[at(n, ii, jj)] -= a * h_kj;
                j = tree_parent(model, jj);
            }
            h[at(n, k, ii)] = a;
            i = tree_parent(model, ii);
        }
    }
}

/// Solves `H x = b` in place (`b` becomes `x`) with the factor of [`ltdl_factor`]:
/// `x = L⁻¹ D⁻¹ L⁻ᵀ b`.
pub fn ltdl_solve<T: Real>(model: &Model, h: &[T], b: &mut [T]) {
    let n = model.nv();
    // b ← L⁻ᵀ b
    for i in (0..n).rev() {
        let mut j = tree_parent(model, i);
        while let Some(jj) = j {
            let b_i = b[i];
            b[jj] -= h[at(n, i, jj)] * b_i;
            j = tree_parent(model, jj);
        }
    }
    // b ← D⁻¹ b (as a product with 1/Dᵢᵢ, the same value for every right-hand side, so a
    // traced M⁻¹ computes each reciprocal once)
    for (i, x) in b.iter_mut().enumerate() {
        *x *= T::one() / h[at(n, i, i)];
    }
    // b ← L⁻¹ b
    for i in 0..n {
        let mut j = tree_parent(model, i);
        while let Some(jj) = j {
            let b_j = b[jj];
            b[i] -= h[at(n, i, jj)] * b_j;
            j = tree_parent(model, jj);
        }
    }
}

/// `M(q)⁻¹` through the tree-sparse `LᵀDL` of `M`, written column-major into `out` (n×n):
/// `M` by [`crba`](super::crba) into a per-call workspace, [`ltdl_factor`], then one
/// [`ltdl_solve`] per unit column; the lower triangle is kept and mirrored, so the result is
/// exactly symmetric.
pub fn mass_matrix_inverse<T: Real, S: Storage>(model: &Model, q: &[T], out: &mut [T]) {
    let n = model.nv();
    let mut h = S::square(n, T::zero());
    let h = h.as_mut();
    super::crba::<T, S>(model, q, h);
    ltdl_factor(model, h);
    for col in 0..n {
        let x = &mut out[col * n..(col + 1) * n];
        x.iter_mut().for_each(|e| *e = T::zero());
        x[col] = T::one();
        ltdl_solve(model, h, x);
    }
    super::mirror_lower(n, out);
}

/// Forward dynamics `q̈ = M(q)⁻¹ (τ − n(q, q̇))` through the tree-sparse `LᵀDL` of `M`:
/// [`crba`](super::crba), [`ltdl_factor`], `n` by [`rnea`](super::rnea) at `q̈ = 0`, and one
/// [`ltdl_solve`]. The alternative to [`aba`](super::aba); `qdd` receives n accelerations.
pub fn forward_dynamics_ltdl<T: Real, S: Storage>(
    model: &Model,
    q: &[T],
    qd: &[T],
    tau: &[T],
    gravity: [T; 3],
    qdd: &mut [T],
) {
    let n = model.nv();
    let mut h = S::square(n, T::zero());
    let h = h.as_mut();
    super::crba::<T, S>(model, q, h);
    ltdl_factor(model, h);
    // b = τ − n(q, q̇) ;  q̈ = H⁻¹ b
    let zero = S::filled(n, T::zero());
    super::rnea::<T, S>(model, q, qd, zero.as_ref(), gravity, qdd);
    for (b, &t) in qdd.iter_mut().zip(tau) {
        *b = t - *b;
    }
    ltdl_solve(model, h, qdd);
}
