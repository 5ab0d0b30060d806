//! The Cholesky factor `D + μ I = L Lᵀ` of the (damped) Delassus matrix, K×K on the stack,
//! factored in place column by column (the updates of a column are contiguous, column-major),
//! with the pivot test of the exact solve: written once over the scalar.

use crate::nalgebra::{ComplexField, SMatrix};
use crate::{Float, Real};

/// How a factorisation failed: a pivot that is not positive (or not finite), or (for the
/// exact solve) the first row whose pivot is a vanishing fraction of its diagonal entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Pivot {
    /// A pivot `≤ 0` or not finite: the matrix is not positive definite.
    NotPositive,
    /// The row whose pivot failed the ratio test: it depends on the rows before it.
    Dependent(usize),
}

/// `A = L Lᵀ` with `L` lower triangular (its strict upper triangle is not `L`'s).
#[derive(Clone, Copy, Debug)]
pub(crate) struct DampedFactor<T: Float, const K: usize> {
    l: SMatrix<T, K, K>,
}

impl<T: Float, const K: usize> DampedFactor<T, K> {
    /// All zero: the workspace [`factor`](Self::factor) overwrites.
    pub fn zeros() -> Self {
        let zero = <T as Real>::zero();
        DampedFactor {
            l: SMatrix::from_element(zero),
        }
    }

    /// The factor of `matrix + μ I`, as [`factor`](Self::factor).
    #[cfg(test)]
    pub fn new(matrix: &SMatrix<T, K, K>, mu: T, ratio: T) -> Result<Self, Pivot> {
        let mut out = Self::zeros();
        out.factor(matrix, mu, ratio)?;
        Ok(out)
    }

    /// Factors `matrix + μ I` (`mu` = `μ`, its lower triangle read) in place; with
    /// `ratio > 0`, also fails on the first pivot `Lᵢᵢ²` that is not above `ratio` times both
    /// its diagonal entry and the largest one of `matrix` (a row that is a combination of the
    /// rows before it).
    #[inline]
    pub fn factor(&mut self, matrix: &SMatrix<T, K, K>, mu: T, ratio: T) -> Result<(), Pivot> {
        let zero = <T as Real>::zero();
        self.l.copy_from(matrix);
        // D + μ I first, then the pivots (as a dense factorisation of the damped matrix).
        for j in 0..K {
            self.l[(j, j)] += mu;
        }
        let scale = (0..K).fold(zero, |m, i| m.max(matrix[(i, i)]));
        let mut dependent = None;
        let a = self.l.as_mut_slice();
        for j in 0..K {
            let (done, rest) = a.split_at_mut((j + 1) * K);
            let column = &mut done[j * K..];
            let pivot = column[j];
            if !(pivot > zero && pivot.is_finite()) {
                return Err(Pivot::NotPositive);
            }
            let diagonal = matrix[(j, j)];
            if dependent.is_none() && !(pivot > ratio * diagonal && pivot > ratio * scale) {
                dependent = Some(j);
            }
            let d = ComplexField::sqrt(pivot);
            column[j] = d;
            for x in &mut column[j + 1..] {
                *x /= d;
            }
            // The later columns: a[i][k] −= L[i][j] L[k][j] for i ≥ k > j, on whole columns
            // (which vectorise without masks): the rows above the diagonal, never read, take
            // values that are not L's.
            for (n, later) in rest.chunks_exact_mut(K).enumerate() {
                let l_kj = column[j + 1 + n];
                for (x, l_ij) in later.iter_mut().zip(column.iter()) {
                    *x -= *l_ij * l_kj;
                }
            }
        }
        match dependent {
            Some(row) if ratio > zero => Err(Pivot::Dependent(row)),
            _ => Ok(()),
        }
    }

    /// `L` (its lower triangle; the strict upper one is not `L`'s).
    pub fn l(&self) -> &SMatrix<T, K, K> {
        &self.l
    }

    /// `b ← A⁻¹ b`: `L y = b` forward, then `Lᵀ x = y` backward.
    #[inline]
    pub fn solve_in_place(&self, b: &mut [T]) {
        let l = self.l.as_slice();
        for j in 0..K {
            let y = b[j] / l[j * K + j];
            b[j] = y;
            for (x, l_ij) in b[j + 1..K].iter_mut().zip(&l[j * K + j + 1..(j + 1) * K]) {
                *x -= *l_ij * y;
            }
        }
        for j in (0..K).rev() {
            let column = &l[j * K + j + 1..(j + 1) * K];
            let s = column
                .iter()
                .zip(&b[j + 1..K])
                .fold(b[j], |s, (l_ij, x)| s - *l_ij * *x);
            b[j] = s / l[j * K + j];
        }
    }

    /// `A⁻¹ B`, column by column.
    pub fn solve<const C: usize>(&self, b: &SMatrix<T, K, C>) -> SMatrix<T, K, C> {
        let mut x = *b;
        for c in x.as_mut_slice().chunks_exact_mut(K) {
            self.solve_in_place(c);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynctl_test_rng::Rng;

    const K: usize = 9;

    fn spd(rng: &mut Rng) -> SMatrix<f64, K, K> {
        let a = SMatrix::<f64, K, K>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        a * a.transpose() + SMatrix::identity() * 0.1
    }

    #[test]
    fn the_factor_solves_as_nalgebras_cholesky_with_and_without_damping() {
        let mut rng = Rng::new(31);
        for mu in [0.0, 1e-3, 0.5] {
            let a = spd(&mut rng);
            let f = DampedFactor::new(&a, mu, 1e-10).expect("positive definite");
            let damped = a + SMatrix::<f64, K, K>::identity() * mu;
            let chol = damped.cholesky().expect("positive definite");
            let l = f.l().lower_triangle();
            assert!((l - chol.l()).amax() < 1e-12);
            assert!((l * l.transpose() - damped).amax() < 1e-12);
            let b = SMatrix::<f64, K, 4>::from_fn(|_, _| rng.normal());
            assert!((damped * f.solve(&b) - b).amax() < 1e-10);
        }
    }

    #[test]
    fn a_dependent_row_and_an_indefinite_matrix_are_refused() {
        let mut rng = Rng::new(32);
        let mut a = spd(&mut rng);
        // Row and column 5 a copy of 2: its pivot vanishes.
        for i in 0..K {
            a[(5, i)] = a[(2, i)];
        }
        for i in 0..K {
            a[(i, 5)] = a[(i, 2)];
        }
        a[(5, 5)] = a[(2, 2)];
        let dependent = DampedFactor::new(&a, 0.0, 1e-10).map(|_| ());
        assert!(matches!(
            dependent,
            Err(Pivot::Dependent(5)) | Err(Pivot::NotPositive)
        ));
        // Row 5's pivot is rounding (either refusal); damped, the same matrix factors.
        assert!(DampedFactor::new(&a, 1e-6, 0.0).is_ok());
        let mut b = spd(&mut rng);
        b[(3, 3)] = -1.0;
        assert_eq!(
            DampedFactor::new(&b, 0.0, 1e-10).map(|_| ()),
            Err(Pivot::NotPositive)
        );
        b[(3, 3)] = f64::NAN;
        assert_eq!(
            DampedFactor::new(&b, 0.0, 0.0).map(|_| ()),
            Err(Pivot::NotPositive)
        );
    }
}
