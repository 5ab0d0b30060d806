//! Dense linear algebra of the identification: condition numbers and the normal equations.

use crate::nalgebra::{DMatrix, DVector};

/// `λ_max / λ_min` of a symmetric positive semi-definite matrix (∞ when singular or
/// indefinite by rounding, and for non-finite entries).
pub(crate) fn condition_number(a: &DMatrix<f64>) -> f64 {
    if a.nrows() == 0 || a.iter().any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let e = a.symmetric_eigenvalues();
    let (lo, hi) = (e.min(), e.max());
    if lo > 0.0 {
        hi / lo
    } else {
        f64::INFINITY
    }
}

/// Solves the normal equations `A x = b` (A symmetric positive definite) after scaling them
/// to unit diagonal (Jacobi), returning `x` and `A⁻¹`; `None` if a column is zero or the
/// scaled matrix is not positive definite (a parameter the data do not excite, or two that
/// act alike).
pub(crate) fn solve_normal(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> Option<(DVector<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    let d = DVector::from_fn(n, |k, _| {
        let akk = a[(k, k)];
        if akk > 0.0 {
            1.0 / libm::sqrt(akk)
        } else {
            f64::NAN
        }
    });
    if d.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let scaled = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[i] * d[j]);
    let chol = scaled.cholesky()?;
    let y = chol.solve(&b.component_mul(&d));
    let inv_scaled = chol.inverse();
    let inv = DMatrix::from_fn(n, n, |i, j| inv_scaled[(i, j)] * d[i] * d[j]);
    Some((y.component_mul(&d), inv))
}
