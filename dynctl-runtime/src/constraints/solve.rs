//! The linear algebra the constrained-dynamics functions share: the tree-sparse `LᵀDL` factor
//! of `M` ([`MassFactor`]), the Delassus matrix `D = Jc M⁻¹ Jcᵀ` and the solution of `D λ = b`,
//! exactly (`μ = 0`) or by Pinocchio's proximal iterations for rank-deficient constraint sets.
//! All on the stack.

use super::cholesky::{DampedFactor, Pivot};
use super::factor::MassFactor;
use crate::nalgebra::{SMatrix, SVector};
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
/// that `Jc M⁻¹ y = Y D_M⁻¹ L⁻ᵀ y` and `M⁻¹ (y + Jcᵀ λ) = L⁻¹ D_M⁻¹ (L⁻ᵀ y + Yᵀ λ)`. A
/// workspace: [`form`](Self::form) and [`solve_lambda`](Self::solve_lambda) write it in place,
/// so that nothing of it is moved.
pub(crate) struct Schur<T: Float, const NV: usize, const K: usize> {
    pub mass: MassFactor<T, NV>,
    /// `Y = Jc L⁻¹`.
    pub jl: SMatrix<T, K, NV>,
    /// `D = Jc M⁻¹ Jcᵀ` (symmetric: its lower triangle mirrored).
    pub matrix: SMatrix<T, K, K>,
    /// The Cholesky factor of `D + μ I` of the last [`solve_lambda`](Self::solve_lambda).
    pub factor: DampedFactor<T, K>,
}

impl<T: Float, const NV: usize, const K: usize> Schur<T, NV, K> {
    /// `m` and `jc` unfactored, for [`form`](Self::form).
    #[inline]
    pub fn unformed(m: &SMatrix<T, NV, NV>, jc: &SMatrix<T, K, NV>) -> Self {
        Schur {
            mass: MassFactor::unfactored(m),
            jl: *jc,
            matrix: SMatrix::from_element(<T as Real>::zero()),
            factor: DampedFactor::zeros(),
        }
    }

    /// Factors `m` and forms `D` for `jc`; fails if `m` is not positive definite.
    pub fn new(m: &SMatrix<T, NV, NV>, jc: &SMatrix<T, K, NV>) -> Result<Self, Error> {
        let mut out = Self::unformed(m, jc);
        out.form()?;
        Ok(out)
    }

    /// [`new`](Self::new) in place, from [`unformed`](Self::unformed): `M`'s factor, then
    /// `Y = Jc L⁻¹` over `Jc` and `D`; fails if `M` is not positive definite.
    #[inline]
    pub fn form(&mut self) -> Result<(), Error> {
        self.mass.factor_in_place()?;
        self.mass.right_l_solve(&mut self.jl);
        self.mass.weighted_gram_into(&self.jl, &mut self.matrix);
        Ok(())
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

    /// `λ` with `D λ = b` by `settings` (see [`ProximalSettings`]), `D + μ I` factored into
    /// [`factor`](Self::factor).
    pub fn solve_lambda(
        &mut self,
        b: &SVector<T, K>,
        settings: &ProximalSettings,
    ) -> Result<(SVector<T, K>, Convergence<T>), Error> {
        damped_into(&mut self.factor, &self.matrix, settings)?;
        solve_lambda(&self.matrix, &self.factor, b, settings)
    }

    /// With `M⁻¹ Jcᵀ = L⁻¹ D_M⁻¹ Yᵀ`, and the factor of `D + μ I` for the `mu` of the
    /// [`solve_lambda`](Self::solve_lambda) that wrote it.
    pub fn to_delassus(&self, mu: f64) -> Delassus<T, NV, K> {
        let mut minv_jt = self.jl.transpose();
        for c in minv_jt.as_mut_slice().chunks_exact_mut(NV) {
            self.mass.d_solve(c);
            self.mass.l_solve(c);
        }
        Delassus {
            mass: self.mass,
            minv_jt,
            matrix: self.matrix,
            factor: Some((mu, self.factor)),
        }
    }
}

/// `M`'s factor, `M⁻¹ Jcᵀ` and the Delassus matrix `D = Jc M⁻¹ Jcᵀ`, with the factor of
/// `D + μ I` of the forward solve (and its `μ`) when one was made.
pub(crate) struct Delassus<T: Float, const NV: usize, const K: usize> {
    pub mass: MassFactor<T, NV>,
    pub minv_jt: SMatrix<T, NV, K>,
    pub matrix: SMatrix<T, K, K>,
    factor: Option<(f64, DampedFactor<T, K>)>,
}

impl<T: Float, const NV: usize, const K: usize> Delassus<T, NV, K> {
    /// Factors `m` and forms `D` for `jc`; fails if `m` is not positive definite.
    pub fn new(m: &SMatrix<T, NV, NV>, jc: &SMatrix<T, K, NV>) -> Result<Self, Error> {
        let schur = Schur::new(m, jc)?;
        let mut out = schur.to_delassus(0.0);
        out.factor = None;
        Ok(out)
    }

    /// The Cholesky factor of `D + μ I`: the forward solve's when it was made for the same
    /// `μ`, else factored here; fails if it is singular (for `μ = 0`, also on a vanishing
    /// pivot: redundant constraints).
    pub fn damped(&self, settings: &ProximalSettings) -> Result<DampedFactor<T, K>, Error> {
        match self.factor {
            Some((mu, factor)) if mu == settings.mu => Ok(factor),
            _ => {
                let mut factor = DampedFactor::zeros();
                damped_into(&mut factor, &self.matrix, settings)?;
                Ok(factor)
            }
        }
    }

    /// `X` with `D X = B` for the columns of `B`, by `damped` (`D + μ I`'s factor): for
    /// `μ = 0` one solve, otherwise the proximal iterations `Xₖ₊₁ = (D + μ I)⁻¹ (B + μ Xₖ)`
    /// from `X₀ = 0` (the minimum-norm solution, as [`solve`](Self::solve)), until
    /// `‖D X − B‖∞ ≤ accuracy · max(1, ‖B‖∞)` or `max_iterations`: the same iterations on
    /// the derivative's right-hand sides.
    pub fn proximal<const C: usize>(
        &self,
        damped: &DampedFactor<T, K>,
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

/// `λ` with `D λ = b` (`matrix` is `D`, `factor` that of `D + μ I`) by `settings` (see
/// [`ProximalSettings`]).
fn solve_lambda<T: Float, const K: usize>(
    matrix: &SMatrix<T, K, K>,
    factor: &DampedFactor<T, K>,
    b: &SVector<T, K>,
    settings: &ProximalSettings,
) -> Result<(SVector<T, K>, Convergence<T>), Error> {
    let mu = <T as Real>::from_f64(settings.mu);
    let residual_of = |lambda: &SVector<T, K>| (matrix * lambda - b).amax();
    if settings.mu == 0.0 {
        let mut lambda = *b;
        factor.solve_in_place(lambda.as_mut_slice());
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
        lambda = b + lambda * mu;
        factor.solve_in_place(lambda.as_mut_slice());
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

/// `factor` ← the Cholesky factor of `D + μ I` (`matrix` is `D`); fails if it is singular
/// (for `μ = 0`, also on a pivot that is a vanishing fraction of its diagonal entry:
/// redundant constraints).
fn damped_into<T: Float, const K: usize>(
    factor: &mut DampedFactor<T, K>,
    matrix: &SMatrix<T, K, K>,
    settings: &ProximalSettings,
) -> Result<(), Error> {
    let mu = <T as Real>::from_f64(settings.mu);
    let ratio = if settings.mu == 0.0 {
        DELASSUS_PIVOT_RATIO
    } else {
        0.0
    };
    factor
        .factor(matrix, mu, <T as Real>::from_f64(ratio))
        .map_err(|pivot| match pivot {
            Pivot::NotPositive => singular(settings, None),
            Pivot::Dependent(row) => singular(settings, Some(row)),
        })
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
