//! The mass matrix's `M = Lᵀ D L` factor (Featherstone's LTDL, RBDA §6.5) on the stack, from
//! `M`'s values alone, for the constrained-dynamics solves.
//!
//! Eliminated from the last index to the first, a kinematic tree's `M` (parents numbered before
//! children, a free-flying base as a chain of six nodes at the root) has no fill-in: `L` is
//! nonzero at `(k, i)` only for `i` an ancestor of `k`. The factorisation below is the dense
//! `LᵀDL` algorithm (valid for every symmetric positive definite matrix) that skips each row
//! operation whose multiplier is an exact zero, so on a tree it does the tree-sparse work
//! without being told the tree (the [`FramesDynamicsTerms`](crate::FramesDynamicsTerms) carry
//! none): a skipped operation would have subtracted `0 · x`, so the factor is the dense one.
//! The solves then visit each row's nonzero multipliers only (recorded after the
//! factorisation).

use crate::nalgebra::{SMatrix, SVector};
use crate::{Error, ErrorKind, Float, Real};

/// `M = Lᵀ D L` with `L` unit lower-triangular: `D`'s reciprocals and `L`'s multipliers, with
/// the columns of each row of `L` that are nonzero.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MassFactor<T: Float, const NV: usize> {
    /// `L`'s multipliers transposed: `lt[(i, k)] = L[k][i]` for `i < k` (column `k` holds row
    /// `k` of `L`, contiguous); the rest unused.
    lt: SMatrix<T, NV, NV>,
    /// `1 / Dᵢ`.
    inv_d: SVector<T, NV>,
    /// Row `k` of `L` is nonzero (below the diagonal) at the columns `cols[k][..len[k]]`.
    cols: [[u16; NV]; NV],
    len: [u16; NV],
}

impl<T: Float, const NV: usize> MassFactor<T, NV> {
    /// Factors `m` (its upper triangle is read); fails if it is not positive definite (or not
    /// finite).
    #[inline]
    #[cfg(test)]
    pub fn new(m: &SMatrix<T, NV, NV>) -> Result<Self, Error> {
        let mut out = Self::unfactored(m);
        out.factor_in_place()?;
        Ok(out)
    }

    /// `m` itself, to be factored in place by [`factor_in_place`](Self::factor_in_place).
    #[inline]
    pub fn unfactored(m: &SMatrix<T, NV, NV>) -> Self {
        MassFactor {
            lt: *m,
            inv_d: SVector::from_element(<T as Real>::zero()),
            cols: [[0u16; NV]; NV],
            len: [0u16; NV],
        }
    }

    /// [`new`](Self::new) in place: factors the matrix of [`unfactored`](Self::unfactored);
    /// fails if it is not positive definite (or not finite).
    #[inline]
    pub fn factor_in_place(&mut self) -> Result<(), Error> {
        let zero = <T as Real>::zero();
        // lt[(j, i)] (j ≤ i) holds H_ij; column k's rows i < k become row k of L.
        let h = self.lt.as_mut_slice();
        for k in (0..NV).rev() {
            let d = h[k * NV + k];
            if !(d > zero && d.is_finite()) {
                return Err(not_positive_definite());
            }
            let inv = <T as Real>::one() / d;
            self.inv_d[k] = inv;
            // Row k's nonzeros (descending): final now, as every later row is eliminated.
            let (cols, mut len) = (&mut self.cols[k], 0);
            for i in (0..k).rev() {
                if h[k * NV + i] != zero {
                    cols[len] = i as u16;
                    len += 1;
                }
            }
            self.len[k] = len as u16;
            let (head, column_k) = h.split_at_mut(k * NV);
            for (n, &i) in cols[..len].iter().enumerate() {
                // a = H_ki / H_kk ;  H_ij −= a H_kj (j ≤ i, the nonzeros of row k) ;  L_ki = a
                let i = usize::from(i);
                let a = column_k[i] * inv;
                let column_i = &mut head[i * NV..][..NV];
                for &j in &cols[n..len] {
                    let j = usize::from(j);
                    column_i[j] -= a * column_k[j];
                }
                column_k[i] = a;
            }
        }
        if self.inv_d.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(not_positive_definite())
        }
    }

    /// The nonzero multipliers of row `k` of `L`: `(i, L[k][i])`.
    fn row(&self, k: usize) -> impl Iterator<Item = (usize, T)> + '_ {
        let cols = &self.cols[k][..usize::from(self.len[k])];
        cols.iter()
            .map(move |&i| (usize::from(i), self.lt[(usize::from(i), k)]))
    }

    /// `b ← L⁻ᵀ b`.
    pub fn lt_solve(&self, b: &mut [T]) {
        for k in (0..NV).rev() {
            let b_k = b[k];
            if b_k == <T as Real>::zero() {
                continue;
            }
            for (i, l) in self.row(k) {
                b[i] -= l * b_k;
            }
        }
    }

    /// `b ← L⁻¹ b`.
    pub fn l_solve(&self, b: &mut [T]) {
        for k in 0..NV {
            let s = self.row(k).fold(b[k], |s, (i, l)| s - l * b[i]);
            b[k] = s;
        }
    }

    /// `1 / Dₖ`.
    pub fn inv_d(&self, k: usize) -> T {
        self.inv_d[k]
    }

    /// `Y ← Y L⁻¹` for the `K` rows of `Y` (K×NV, column-major: its column `k` is contiguous),
    /// from the last column to the first, each column pushed into the columns of its row of
    /// `L`'s nonzeros (an all-zero column skipped): `Jc L⁻¹` for a constraint Jacobian `Jc`,
    /// the rows' `L⁻ᵀ` solves done together.
    pub fn right_l_solve<const K: usize>(&self, y: &mut SMatrix<T, K, NV>) {
        let zero = <T as Real>::zero();
        let y = y.as_mut_slice();
        for k in (1..NV).rev() {
            let (left, right) = y.split_at_mut(k * K);
            let y_k = &right[..K];
            if y_k.iter().all(|x| *x == zero) {
                continue;
            }
            for (i, l) in self.row(k) {
                for (a, b) in left[i * K..][..K].iter_mut().zip(y_k) {
                    *a -= l * *b;
                }
            }
        }
    }

    /// `Y D⁻¹ Yᵀ` (K×K, exactly symmetric: its lower triangle mirrored).
    pub fn weighted_gram<const K: usize>(&self, y: &SMatrix<T, K, NV>) -> SMatrix<T, K, K> {
        let mut out = SMatrix::<T, K, K>::from_element(<T as Real>::zero());
        self.weighted_gram_into(y, &mut out);
        out
    }

    /// [`weighted_gram`](Self::weighted_gram) written into `out`: the sum over the columns `k`
    /// of `Y` of `yₖ yₖᵀ / Dₖ` (each entry of `yₖ` that is zero skipped; whole columns of
    /// `K`, which vectorise without masks), its lower triangle then mirrored.
    pub fn weighted_gram_into<const K: usize>(
        &self,
        y: &SMatrix<T, K, NV>,
        out: &mut SMatrix<T, K, K>,
    ) {
        let zero = <T as Real>::zero();
        out.fill(zero);
        let g = out.as_mut_slice();
        for (y_k, w) in y.as_slice().chunks_exact(K).zip(self.inv_d.iter()) {
            for (j, y_jk) in y_k.iter().enumerate() {
                if *y_jk == zero {
                    continue;
                }
                let s = *w * *y_jk;
                for (a, b) in g[j * K..][..K].iter_mut().zip(y_k) {
                    *a += s * *b;
                }
            }
        }
        for j in 0..K {
            for i in j + 1..K {
                out[(j, i)] = out[(i, j)];
            }
        }
    }

    /// `b ← D⁻¹ b`.
    pub fn d_solve(&self, b: &mut [T]) {
        for (x, d) in b.iter_mut().zip(self.inv_d.iter()) {
            *x *= *d;
        }
    }

    /// `M⁻¹ B`, column by column.
    pub fn solve<const C: usize>(&self, b: &SMatrix<T, NV, C>) -> SMatrix<T, NV, C> {
        let mut x = *b;
        for c in x.as_mut_slice().chunks_exact_mut(NV) {
            self.lt_solve(c);
            self.d_solve(c);
            self.l_solve(c);
        }
        x
    }

    /// `M⁻¹ = L⁻¹ D⁻¹ L⁻ᵀ`, the weighted Gram matrix of `L⁻¹ = I L⁻¹` ([`right_l_solve`](
    /// Self::right_l_solve) on the identity's rows): both run along rows of the identity at
    /// once (vectorised, no chain of dependent column solves) and skip `L⁻¹`'s zeros (a
    /// joint's column is nonzero at its subtree's rows only); exactly symmetric.
    pub fn inverse(&self) -> SMatrix<T, NV, NV> {
        let mut l_inv = SMatrix::<T, NV, NV>::identity();
        self.right_l_solve(&mut l_inv);
        self.weighted_gram(&l_inv)
    }
}

fn not_positive_definite() -> Error {
    Error::new(
        ErrorKind::Constraint,
        "the mass matrix is not positive definite (or not finite): its LᵀDL factorisation \
         meets a pivot that is not positive",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynctl_test_rng::Rng;

    /// Size of the test matrices: a free-flying base's six nodes and eight joints.
    const N: usize = 14;

    /// A tree of `N` nodes (parents numbered before children): a chain of six (a floating
    /// base) under which each node hangs from a random earlier one, so the tree branches.
    fn parents(rng: &mut Rng) -> [Option<usize>; N] {
        core::array::from_fn(|k| match k {
            0 => None,
            1..=5 => Some(k - 1),
            _ => Some(5 + rng.below(k - 5)),
        })
    }

    /// `Lᵀ D L` for a random unit lower-triangular `L` with the tree's sparsity (nonzero at
    /// (k, i) for i an ancestor of k) and random positive `D`: a mass matrix's structure.
    fn tree_spd(rng: &mut Rng, parent: &[Option<usize>; N]) -> SMatrix<f64, N, N> {
        let mut l = SMatrix::<f64, N, N>::identity();
        for k in 0..N {
            let mut i = parent[k];
            while let Some(a) = i {
                l[(k, a)] = rng.uniform(-1.0, 1.0);
                i = parent[a];
            }
        }
        let d =
            SMatrix::<f64, N, N>::from_diagonal(&SVector::from_fn(|_, _| rng.uniform(0.1, 2.0)));
        l.transpose() * d * l
    }

    /// A dense random symmetric positive definite matrix (no zeros to skip).
    fn dense_spd(rng: &mut Rng) -> SMatrix<f64, N, N> {
        let a = SMatrix::<f64, N, N>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        a * a.transpose() + SMatrix::identity() * 0.5
    }

    fn agrees_with_cholesky(m: &SMatrix<f64, N, N>, rng: &mut Rng) {
        let f = MassFactor::new(m).expect("positive definite");
        let chol = m.cholesky().expect("positive definite");
        let b = SMatrix::<f64, N, 3>::from_fn(|_, _| rng.normal());
        let scale = chol.inverse().amax().max(1.0);
        assert!((f.solve(&b) - chol.solve(&b)).amax() < 1e-12 * scale * b.amax());
        assert!((f.inverse() - chol.inverse()).amax() < 1e-12 * scale);
        assert!((m * f.inverse() - SMatrix::<f64, N, N>::identity()).amax() < 1e-10);
        // The three solves compose to M⁻¹: L⁻ᵀ, D⁻¹, L⁻¹ one after the other.
        let mut x = b.column(0).into_owned();
        f.lt_solve(x.as_mut_slice());
        f.d_solve(x.as_mut_slice());
        f.l_solve(x.as_mut_slice());
        assert!((m * x - b.column(0)).amax() < 1e-10);
    }

    #[test]
    fn the_tree_factor_solves_as_the_dense_cholesky_on_trees_and_dense_matrices() {
        let mut rng = Rng::new(27);
        for _ in 0..20 {
            let parent = parents(&mut rng);
            let m = tree_spd(&mut rng, &parent);
            agrees_with_cholesky(&m, &mut rng);
            // L keeps the tree's sparsity: row k of L is nonzero at k's ancestors only.
            let f = MassFactor::new(&m).expect("positive definite");
            for k in 0..N {
                let mut ancestors = [false; N];
                let mut i = parent[k];
                while let Some(a) = i {
                    ancestors[a] = true;
                    i = parent[a];
                }
                assert!(f.row(k).all(|(i, _)| ancestors[i]), "row {k}");
            }
            agrees_with_cholesky(&dense_spd(&mut rng), &mut rng);
        }
    }

    /// Rows of the test constraint Jacobians.
    const K: usize = 9;

    /// `Jc L⁻¹` and `Jc M⁻¹ Jcᵀ` by the factor's in-place routines against the dense ones:
    /// `(Jc L⁻¹) L = Jc` with `L` rebuilt from its rows, the Gram matrix against Cholesky's
    /// `Jc M⁻¹ Jcᵀ`, exactly symmetric.
    fn schur_agrees(m: &SMatrix<f64, N, N>, jc: &SMatrix<f64, K, N>) {
        let f = MassFactor::new(m).expect("positive definite");
        let mut l = SMatrix::<f64, N, N>::identity();
        for k in 0..N {
            for (i, x) in f.row(k) {
                l[(k, i)] = x;
            }
        }
        let mut y = *jc;
        f.right_l_solve(&mut y);
        assert!((y * l - jc).amax() < 1e-12 * jc.amax().max(1.0));
        let d = f.weighted_gram(&y);
        let chol = m.cholesky().expect("positive definite");
        let dense = jc * chol.solve(&jc.transpose());
        assert!((d - dense).amax() < 1e-10 * dense.amax().max(1.0));
        assert_eq!(d, d.transpose());
    }

    #[test]
    fn the_schur_blocks_equal_the_dense_ones_on_trees_and_dense_matrices() {
        let mut rng = Rng::new(29);
        for _ in 0..20 {
            let parent = parents(&mut rng);
            let m = tree_spd(&mut rng, &parent);
            // Each group of three rows a point of one node: nonzero at its ancestors only
            // (and the node), some columns of the support exactly zero too.
            let mut jc = SMatrix::<f64, K, N>::zeros();
            for r in 0..K / 3 {
                let mut i = Some(6 + rng.below(N - 6));
                while let Some(a) = i {
                    if rng.below(5) > 0 {
                        for row in 3 * r..3 * r + 3 {
                            jc[(row, a)] = rng.uniform(-1.0, 1.0);
                        }
                    }
                    i = parent[a];
                }
            }
            schur_agrees(&m, &jc);
            let dense = SMatrix::<f64, K, N>::from_fn(|_, _| rng.normal());
            schur_agrees(&m, &dense);
            schur_agrees(&dense_spd(&mut rng), &dense);
        }
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_refused() {
        let mut rng = Rng::new(28);
        let parent = parents(&mut rng);
        let mut m = tree_spd(&mut rng, &parent);
        m[(3, 3)] = -1.0;
        assert!(MassFactor::new(&m).is_err());
        let mut m = tree_spd(&mut rng, &parent);
        m[(N - 1, 2)] = f64::NAN;
        m[(2, N - 1)] = f64::NAN;
        let e = MassFactor::new(&m).expect_err("not finite");
        assert!(e.to_string().contains("not positive definite"), "{e}");
    }
}
