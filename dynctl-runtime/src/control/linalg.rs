//! Small fixed-size linear algebra for the task-space laws: damped least-squares inverses.

use crate::nalgebra::{SMatrix, SVector};

/// Jacobi sweeps stop when the off-diagonal energy falls below this fraction of the squared
/// diagonal scale: far below f64's resolution of the eigenvalues (ε² ≈ 5e-32 is the floor).
const JACOBI_OFF_DIAGONAL: f64 = 1e-30;

/// The damped least-squares (Levenberg–Marquardt) inverse of a `D×N` Jacobian,
/// `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹`, with the damping switched on only near singularities
/// (Chiaverini's rule): with `σ_min` the smallest singular value of `J`,
/// `λ² = (1 − (σ_min/ε)²) λ_max²` when `σ_min < ε`, else `λ² = 0` (the exact right
/// pseudo-inverse). Allocation-free; `σ_min²` is the smallest eigenvalue of `J Jᵀ`, found by
/// cyclic Jacobi rotations.
///
/// ```
/// use dynctl_runtime::control::DampedPseudoInverse;
/// use dynctl_runtime::nalgebra::Matrix2x3;
/// let dls = DampedPseudoInverse::default();
/// let j = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 2.0, 0.0);
/// let pinv = dls.inverse(&j);
/// assert!((j * pinv - nalgebra::Matrix2::identity()).norm() < 1e-12); // far from singular
/// let singular = Matrix2x3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
/// assert!(dls.inverse(&singular).iter().all(|x| x.is_finite()));
/// # use dynctl_runtime::nalgebra;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedPseudoInverse {
    /// Singular-value threshold `ε` below which damping starts.
    pub epsilon: f64,
    /// Damping at a singularity, `λ_max`.
    pub lambda_max: f64,
}

impl Default for DampedPseudoInverse {
    /// `ε = 0.04`, `λ_max = 0.04`.
    fn default() -> Self {
        DampedPseudoInverse {
            epsilon: 0.04,
            lambda_max: 0.04,
        }
    }
}

impl DampedPseudoInverse {
    /// The damping `λ²` used for `J`.
    pub fn damping<const D: usize, const N: usize>(&self, j: &SMatrix<f64, D, N>) -> f64 {
        self.gram_damping(&(j * j.transpose()))
    }

    /// The damping `λ²` for a Gram matrix `A = J Jᵀ` (symmetric positive semi-definite, its
    /// eigenvalues the squared singular values of `J`).
    pub(crate) fn gram_damping<const D: usize>(&self, a: &SMatrix<f64, D, D>) -> f64 {
        let s2 = min_eigenvalue(a).max(0.0);
        let e2 = self.epsilon * self.epsilon;
        if s2 < e2 {
            (1.0 - s2 / e2) * self.lambda_max * self.lambda_max
        } else {
            0.0
        }
    }

    /// `(A + λ² I)⁻¹` for a Gram matrix `A = J Jᵀ`, with `λ²` from [`gram_damping`]; `None`
    /// if even the damped matrix cannot be factored (non-finite input, or `λ_max = 0` at a
    /// singularity).
    ///
    /// [`gram_damping`]: Self::gram_damping
    pub(crate) fn damped_gram_inverse<const D: usize>(
        &self,
        a: &SMatrix<f64, D, D>,
    ) -> Option<SMatrix<f64, D, D>> {
        let damped = a + SMatrix::<f64, D, D>::identity() * self.gram_damping(a);
        damped.cholesky().map(|c| c.inverse())
    }

    /// `(A + λ² μ I)⁻¹` for a weighted Gram matrix `A = J W Jᵀ` (`W = M⁻¹`: `A = Λ⁻¹`): the
    /// damping is decided by `J` alone (`λ²` of [`damping`](Self::damping), zero unless
    /// `σ_min(J) < ε`) and carried into `A`'s unit by `μ = tr A / tr(J Jᵀ)`, the mean of `W`
    /// along `J`'s rows (1/kg for `W = M⁻¹`). So the switch does not depend on the weight's
    /// unit (grams or tonnes), `J J̄ = I` holds exactly wherever `J` is regular, and the
    /// damped inverse scales with the weight: `W → W/k` gives `(A + λ²μI)⁻¹ → k (…)⁻¹`. For
    /// `J = 0` (`tr(J Jᵀ) = 0`, then `A = 0`) `μ = 1`. `None` if even the damped matrix
    /// cannot be factored.
    pub(crate) fn damped_weighted_gram_inverse<const D: usize, const N: usize>(
        &self,
        j: &SMatrix<f64, D, N>,
        a: &SMatrix<f64, D, D>,
    ) -> Option<SMatrix<f64, D, D>> {
        let lambda2 = self.damping(j);
        let damped = if lambda2 > 0.0 {
            let scale = j.norm_squared(); // tr(J Jᵀ)
            let mu = if scale > 0.0 { a.trace() / scale } else { 1.0 };
            a + SMatrix::<f64, D, D>::identity() * (lambda2 * mu)
        } else {
            *a
        };
        damped.cholesky().map(|c| c.inverse())
    }

    /// `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹` (zero if even the damped matrix cannot be factored, which
    /// only happens for non-finite input or `λ_max = 0` at a singularity).
    pub fn inverse<const D: usize, const N: usize>(
        &self,
        j: &SMatrix<f64, D, N>,
    ) -> SMatrix<f64, N, D> {
        match self.damped_gram_inverse(&(j * j.transpose())) {
            Some(inv) => j.transpose() * inv,
            None => SMatrix::zeros(),
        }
    }
}

/// The smallest eigenvalue of a symmetric matrix, by cyclic Jacobi sweeps (at most 30; each
/// sweep zeroes every off-diagonal entry once, converging quadratically).
pub(crate) fn min_eigenvalue<const D: usize>(a: &SMatrix<f64, D, D>) -> f64 {
    let mut a = *a;
    for _ in 0..30 {
        let mut off = 0.0;
        for p in 0..D {
            for q in p + 1..D {
                off += a[(p, q)] * a[(p, q)];
            }
        }
        let scale: f64 = (0..D).map(|i| a[(i, i)].abs()).sum();
        if off <= (JACOBI_OFF_DIAGONAL * scale * scale).max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                // Rotation zeroing a[p][q]: tan 2φ = 2a_pq / (a_qq − a_pp).
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + libm::sqrt(theta * theta + 1.0));
                let c = 1.0 / libm::sqrt(t * t + 1.0);
                let s = t * c;
                for k in 0..D {
                    let akp = a[(k, p)];
                    let akq = a[(k, q)];
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..D {
                    let apk = a[(p, k)];
                    let aqk = a[(q, k)];
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..D).map(|i| a[(i, i)]).fold(f64::INFINITY, f64::min)
}

/// The first `D` rows of a 6×N matrix (`D = 3`: the linear-velocity rows).
pub(crate) fn rows<const D: usize, const N: usize>(j: &SMatrix<f64, 6, N>) -> SMatrix<f64, D, N> {
    j.fixed_rows::<D>(0).into_owned()
}

/// The first `D` entries of a 6-vector.
pub(crate) fn head<const D: usize>(v: &SVector<f64, 6>) -> SVector<f64, D> {
    v.fixed_rows::<D>(0).into_owned()
}
