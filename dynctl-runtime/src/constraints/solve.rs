//! The linear algebra the constrained-dynamics functions share: the tree-sparse `LᵀDL` factor
//! of `M` ([`MassFactor`]), the Delassus matrix `D = Jc M⁻¹ Jcᵀ` and the solution of `D λ = b`,
//! exactly (`μ = 0`) or by Pinocchio's proximal iterations for rank-deficient constraint sets.
//! All on the stack.

use super::factor::MassFactor;
use crate::nalgebra::{Cholesky, Const, SMatrix, SVector};
use crate::Real;
use crate::{Error, ErrorKind, Float};
use alloc::format;
use alloc::string::String;

/// A Delassus pivot below this fraction of its diagonal entry means the row is a combination
/// of the rows before it to ten digits (its force is not determined by the dynamics): the
/// exact solve refuses it rather than return forces of order `1/ε`.
const DELASSUS_PIVOT_RATIO: f64 = 1e-10;

/// Pinocchio's `ProximalSettings`: the damping `mu` and the stopping rule of the proximal
/// iterations `λₖ₊₁ = (D + μ I)⁻¹ (b + μ λₖ)` from `λ₀ = 0`, which converge to the
/// minimum-norm solution of `D λ = b` when one exists, also for a singular `D` (redundant
/// constraints); they stop at the first `λ` with `‖D λ − b‖∞ ≤ accuracy` and fail (the
/// constraints cannot be satisfied) if none of `max_iterations` gets there. `mu = 0` (the
/// [`Default`], Pinocchio's too) is one exact solve (the iterations and accuracy unused),
/// which fails on a singular Delassus matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProximalSettings {
    mu: f64,
    max_iterations: usize,
    accuracy: f64,
}

impl Default for ProximalSettings {
    /// The exact solve: `mu = 0`, one iteration, accuracy `1e-12`.
    fn default() -> Self {
        ProximalSettings {
            mu: 0.0,
            max_iterations: 1,
            accuracy: 1e-12,
        }
    }
}

impl ProximalSettings {
    /// Damping `mu` (≥ 0, in the unit of `D`: 1/kg for point contacts), at most
    /// `max_iterations` (≥ 1) iterations, stopping when the constraint residual `‖D λ − b‖∞`
    /// (the constraint acceleration's error, m/s², or the velocity's for an impulse) is at most
    /// `accuracy` (> 0); fails naming the value that is out of range.
    ///
    /// ```
    /// use dynctl_runtime::constraints::ProximalSettings;
    /// assert!(ProximalSettings::new(1e-8, 20, 1e-12).is_ok());
    /// assert!(ProximalSettings::new(-1.0, 20, 1e-12).is_err());
    /// assert!(ProximalSettings::new(1e-8, 0, 1e-12).is_err());
    /// ```
    pub fn new(mu: f64, max_iterations: usize, accuracy: f64) -> Result<Self, Error> {
        let fail = |what: &str| {
            Err(Error::new(
                ErrorKind::Constraint,
                format!("ProximalSettings: {what}"),
            ))
        };
        if !(mu.is_finite() && mu >= 0.0) {
            return fail(&format!("mu must be finite and non-negative, got {mu}"));
        }
        if max_iterations == 0 {
            return fail("max_iterations must be at least 1, got 0");
        }
        if !(accuracy.is_finite() && accuracy > 0.0) {
            return fail(&format!(
                "accuracy must be finite and positive, got {accuracy}"
            ));
        }
        Ok(ProximalSettings {
            mu,
            max_iterations,
            accuracy,
        })
    }

    /// The damping `μ`.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// The largest number of iterations.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The residual at which the iterations stop.
    pub fn accuracy(&self) -> f64 {
        self.accuracy
    }
}

/// How a solve of `D λ = b` ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence<T> {
    /// The iterations run (1 for the exact solve).
    pub iterations: usize,
    /// `‖D λ − b‖∞` at the solution.
    pub residual: T,
}

/// The Schur complement of `M` in the constrained system, without `M⁻¹ Jcᵀ`: with
/// `M = Lᵀ D_M L` and `Y = Jc L⁻¹` (K×NV, in `Jc`'s layout: a row of `Jc` keeps its zeros
/// outside its frame's ancestors), the Delassus matrix is `D = Jc M⁻¹ Jcᵀ = Y D_M⁻¹ Yᵀ`, so
/// that `Jc M⁻¹ y = Y D_M⁻¹ L⁻ᵀ y` and `M⁻¹ (y + Jcᵀ λ) = L⁻¹ D_M⁻¹ (L⁻ᵀ y + Yᵀ λ)`.
pub(crate) struct Schur<T: Float, const NV: usize, const K: usize> {
    pub mass: MassFactor<T, NV>,
    /// `Y = Jc L⁻¹`.
    pub jl: SMatrix<T, K, NV>,
    /// `D = Jc M⁻¹ Jcᵀ` (symmetric: its lower triangle mirrored).
    pub matrix: SMatrix<T, K, K>,
}

impl<T: Float, const NV: usize, const K: usize> Schur<T, NV, K> {
    /// Factors `m` and forms `D` for `jc`; fails if `m` is not positive definite.
    #[inline]
    pub fn new(m: &SMatrix<T, NV, NV>, jc: &SMatrix<T, K, NV>) -> Result<Self, Error> {
        let mass = MassFactor::new(m)?;
        let mut jl = *jc;
        mass.right_l_solve(&mut jl);
        let matrix = mass.weighted_gram(&jl);
        Ok(Schur { mass, jl, matrix })
    }

    /// `u = D_M⁻¹ L⁻ᵀ y` (in place) and `Jc M⁻¹ y = Y u`.
    pub fn project(&self, y: &mut SVector<T, NV>) -> SVector<T, K> {
        self.mass.lt_solve(y.as_mut_slice());
        self.mass.d_solve(y.as_mut_slice());
        self.jl * *y
    }

    /// `x ← L⁻¹ (x + D_M⁻¹ Yᵀ λ)`: with `x = u` of [`project`](Self::project),
    /// `M⁻¹ (y + Jcᵀ λ)`; with `x = 0`, `M⁻¹ Jcᵀ λ`.
    pub fn lift(&self, x: &mut SVector<T, NV>, lambda: &SVector<T, K>) {
        let force = self.jl.tr_mul(lambda);
        for (k, f) in force.iter().enumerate() {
            x[k] += self.mass.inv_d(k) * *f;
        }
        self.mass.l_solve(x.as_mut_slice());
    }

    /// With `M⁻¹ Jcᵀ = L⁻¹ D_M⁻¹ Yᵀ`.
    pub fn into_delassus(self) -> Delassus<T, NV, K> {
        let mut minv_jt = self.jl.transpose();
        for c in minv_jt.as_mut_slice().chunks_exact_mut(NV) {
            self.mass.d_solve(c);
            self.mass.l_solve(c);
        }
        Delassus {
            mass: self.mass,
            minv_jt,
            matrix: self.matrix,
        }
    }
}

/// `M`'s factor, `M⁻¹ Jcᵀ` and the Delassus matrix `D = Jc M⁻¹ Jcᵀ`.
pub(crate) struct Delassus<T: Float, const NV: usize, const K: usize> {
    pub mass: MassFactor<T, NV>,
    pub minv_jt: SMatrix<T, NV, K>,
    pub matrix: SMatrix<T, K, K>,
}

impl<T: Float, const NV: usize, const K: usize> Delassus<T, NV, K> {
    /// Factors `m` and forms `D` for `jc`; fails if `m` is not positive definite.
    pub fn new(m: &SMatrix<T, NV, NV>, jc: &SMatrix<T, K, NV>) -> Result<Self, Error> {
        Schur::new(m, jc).map(Schur::into_delassus)
    }

    /// The Cholesky factor of `D + μ I`; fails if it is singular (for `μ = 0`, also on a
    /// vanishing pivot: redundant constraints).
    pub fn damped(&self, settings: &ProximalSettings) -> Result<Cholesky<T, Const<K>>, Error> {
        damped(&self.matrix, settings)
    }

    /// `X` with `D X = B` for the columns of `B`, by `damped` (`D + μ I`'s factor): for
    /// `μ = 0` one solve, otherwise the proximal iterations `Xₖ₊₁ = (D + μ I)⁻¹ (B + μ Xₖ)`
    /// from `X₀ = 0` (the minimum-norm solution, as [`solve`](Self::solve)), until
    /// `‖D X − B‖∞ ≤ accuracy · max(1, ‖B‖∞)` or `max_iterations`: the same iterations on
    /// the derivative's right-hand sides.
    pub fn proximal<const C: usize>(
        &self,
        damped: &Cholesky<T, Const<K>>,
        b: &SMatrix<T, K, C>,
        settings: &ProximalSettings,
    ) -> SMatrix<T, K, C> {
        let mut x = damped.solve(b);
        if settings.mu == 0.0 {
            return x;
        }
        let mu = <T as Real>::from_f64(settings.mu);
        let scale = b.amax().max(<T as Real>::one());
        let accuracy = <T as Real>::from_f64(settings.accuracy) * scale;
        for _ in 1..settings.max_iterations {
            if (self.matrix * x - b).amax() <= accuracy {
                break;
            }
            x = damped.solve(&(b + x * mu));
        }
        x
    }
}

/// `λ` with `D λ = b` (`matrix` is `D`) by `settings` (see [`ProximalSettings`]).
pub(crate) fn solve_lambda<T: Float, const K: usize>(
    matrix: &SMatrix<T, K, K>,
    b: &SVector<T, K>,
    settings: &ProximalSettings,
) -> Result<(SVector<T, K>, Convergence<T>), Error> {
    let mu = <T as Real>::from_f64(settings.mu);
    let chol = damped(matrix, settings)?;
    let residual_of = |lambda: &SVector<T, K>| (matrix * lambda - b).amax();
    if settings.mu == 0.0 {
        let lambda = chol.solve(b);
        let residual = residual_of(&lambda);
        if !residual.is_finite() {
            return Err(singular(settings, None));
        }
        return Ok((
            lambda,
            Convergence {
                iterations: 1,
                residual,
            },
        ));
    }
    let accuracy = <T as Real>::from_f64(settings.accuracy);
    let mut lambda = SVector::<T, K>::zeros();
    for iteration in 1..=settings.max_iterations {
        lambda = chol.solve(&(b + lambda * mu));
        let residual = residual_of(&lambda);
        if !residual.is_finite() {
            return Err(singular(settings, None));
        }
        if residual <= accuracy {
            return Ok((
                lambda,
                Convergence {
                    iterations: iteration,
                    residual,
                },
            ));
        }
    }
    let residual = residual_of(&lambda);
    Err(Error::new(
        ErrorKind::Constraint,
        format!(
            "the constraints cannot be satisfied: after {} proximal iterations (mu = {:e}) \
             the constraint residual is {residual:?}, above the accuracy {:e} (contradictory \
             constraints, e.g. a loop that cannot close, or too few iterations)",
            settings.max_iterations, settings.mu, settings.accuracy
        ),
    ))
}

/// The Cholesky factor of `D + μ I`; fails if it is singular (for `μ = 0`, also on a
/// vanishing pivot: redundant constraints).
fn damped<T: Float, const K: usize>(
    matrix: &SMatrix<T, K, K>,
    settings: &ProximalSettings,
) -> Result<Cholesky<T, Const<K>>, Error> {
    let mu = <T as Real>::from_f64(settings.mu);
    let damped = matrix + SMatrix::<T, K, K>::identity() * mu;
    let chol = damped.cholesky().ok_or_else(|| singular(settings, None))?;
    if settings.mu == 0.0 {
        check_pivots(matrix, &chol, settings)?;
    }
    Ok(chol)
}

/// Fails on a pivot of `D`'s factor that is a vanishing fraction of its diagonal entry.
fn check_pivots<T: Float, const K: usize>(
    matrix: &SMatrix<T, K, K>,
    chol: &Cholesky<T, Const<K>>,
    settings: &ProximalSettings,
) -> Result<(), Error> {
    let l = chol.l_dirty();
    let scale = (0..K).fold(<T as Real>::zero(), |m, i| m.max(matrix[(i, i)]));
    let ratio = <T as Real>::from_f64(DELASSUS_PIVOT_RATIO);
    for i in 0..K {
        let pivot = l[(i, i)] * l[(i, i)];
        if !(pivot > ratio * matrix[(i, i)] && pivot > ratio * scale) {
            return Err(singular(settings, Some(i)));
        }
    }
    Ok(())
}

fn singular(settings: &ProximalSettings, row: Option<usize>) -> Error {
    let at = row.map_or(String::new(), |r| {
        format!(" (row {r} depends on the rows before it)")
    });
    Error::new(
        ErrorKind::Constraint,
        format!(
            "the Delassus matrix Jc M⁻¹ Jcᵀ is singular{at} with mu = {:e}: the constraints \
             are redundant (or the state is not finite); use ProximalSettings with mu > 0",
            settings.mu
        ),
    )
}
