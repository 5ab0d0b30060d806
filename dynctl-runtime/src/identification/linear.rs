//! Dense linear algebra of the identification: condition numbers and least squares by QR.

use crate::nalgebra::{DMatrix, DVector};

/// Rows of `[Φ τ]` folded into the triangular factor at a time (bounds the working matrix
/// to `(CHUNK + cols + 1) × (cols + 1)` however long the log).
const CHUNK: usize = 1024;
/// A scaled regressor (unit columns) whose smallest singular value is below this fraction
/// of its largest does not determine the unknowns: the solution's relative error `ε κ`
/// would exceed 1e-6 (and with noise far more).
const RANK_TOLERANCE: f64 = 1e-10;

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

/// A least-squares fit `min Σ_r w_r (τ_r − φ_rᵀ x)²`.
pub(crate) struct Fit {
    /// The solution.
    pub x: DVector<f64>,
    /// `diag((Φᵀ W Φ)⁻¹)`, for the standard deviations.
    pub inverse_diagonal: DVector<f64>,
    /// The condition number of `W^{1/2} Φ` (unscaled).
    pub condition: f64,
}

/// Solves the weighted least squares over `rows` (row-major, `cols` entries each) and
/// `tau` (one per row), row `r` weighted by `weight(r)`, by Householder QR of the
/// column-scaled `[W^{1/2} Φ D⁻¹  W^{1/2} τ]` (`D` the column norms), accumulated over
/// blocks of rows: `[R̃; block] = Q R̃'`. The normal equations would square the condition
/// number; QR works on `Φ` itself. `None` if a column is zero or the scaled `R` is
/// numerically singular (an unknown the data do not excite, or two that act alike).
pub(crate) fn least_squares(
    rows: &[f64],
    tau: &[f64],
    weight: impl Fn(usize) -> f64,
    cols: usize,
) -> Option<Fit> {
    let mut norm = DVector::<f64>::zeros(cols);
    for (r, phi) in rows.chunks_exact(cols).enumerate() {
        for (n, p) in norm.iter_mut().zip(phi) {
            *n += weight(r) * p * p;
        }
    }
    norm.apply(|n| *n = libm::sqrt(*n));
    if norm.iter().any(|n| !(*n > 0.0 && n.is_finite())) {
        return None;
    }
    let mut tri = DMatrix::<f64>::zeros(cols + 1, cols + 1);
    for (c, block) in rows.chunks(CHUNK * cols).enumerate() {
        let first = c * CHUNK;
        let len = block.len() / cols;
        let mut m = DMatrix::<f64>::zeros(cols + 1 + len, cols + 1);
        m.view_mut((0, 0), (cols + 1, cols + 1)).copy_from(&tri);
        for (i, phi) in block.chunks_exact(cols).enumerate() {
            let s = libm::sqrt(weight(first + i));
            for j in 0..cols {
                m[(cols + 1 + i, j)] = s * phi[j] / norm[j];
            }
            m[(cols + 1 + i, cols)] = s * tau[first + i];
        }
        tri = m.qr().r();
    }
    let r = tri.view((0, 0), (cols, cols)).into_owned();
    let sv = r.singular_values();
    let (lo, hi) = (sv.min(), sv.max());
    if lo.is_nan() || lo <= RANK_TOLERANCE * hi {
        return None;
    }
    let z = tri.view((0, cols), (cols, 1)).into_owned();
    let y = r.solve_upper_triangular(&z)?;
    let r_inv = r.clone().try_inverse()?;
    let unscaled = DMatrix::from_fn(cols, cols, |i, j| r[(i, j)] * norm[j]);
    let sv = unscaled.singular_values();
    Some(Fit {
        x: DVector::from_fn(cols, |j, _| y[j] / norm[j]),
        inverse_diagonal: DVector::from_fn(cols, |j, _| {
            r_inv.row(j).norm_squared() / (norm[j] * norm[j])
        }),
        condition: sv.max() / sv.min(),
    })
}
