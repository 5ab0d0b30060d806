//! [`constraint_dynamics_derivatives`]: `∂q̈` and `∂λ` of [`constraint_dynamics`](super::constraint_dynamics) with respect
//! to `q`, `v` and `τ`, Pinocchio's `computeConstraintDynamicsDerivatives`, by implicit
//! differentiation of the constrained dynamics' KKT system, whose partials come from the same
//! frames terms and constraint kinematics evaluated on [`Dual`] numbers.

use super::analytical;
use super::cholesky::DampedFactor;
use super::dynamics::{finite, solve, ConstraintDynamics};
use super::model::ConstraintSet;
use super::solve::Delassus;
use super::solve::ProximalSettings;
use crate::nalgebra::{SMatrix, SVector};
use crate::{DerivativeModel, FloatingDerivativeModel};
use crate::{Dual, Error, Float, FloatingFramesModel, FramesDynamicsTerms, FramesModel, Real};

/// A frames model as [`constraint_dynamics_derivatives`] evaluates it: its frames terms at any
/// scalar, the tangent of its configuration space and, if it has them, its inverse-dynamics
/// derivatives. Wrap a fixed-base [`FramesModel`] in [`FixedBase`] and a
/// [`FloatingFramesModel`] in [`FloatingBase`] (the dual route), and either in
/// [`WithDerivatives`] with a model of the same robot that has the derivatives group (a
/// [`DerivativeModel`] or [`FloatingDerivativeModel`]: the generic model, or generated code
/// with `derivatives = true`) for the analytical route.
pub trait TangentModel<const NQ: usize, const NV: usize, const F: usize> {
    /// The number of base axes, the first entries of `v`: 6 on a free-flying base, 0 on a
    /// fixed one.
    const BASE_AXES: usize;

    /// The model's `frames_dynamics_terms(q, v)`.
    fn terms<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> FramesDynamicsTerms<T, NV, F>;

    /// `d/dε (q ⊕ ε δ)` at `ε = 0`: the velocity of the configuration along the tangent
    /// direction `δ` (NV entries), Pinocchio's `integrate` differentiated.
    fn tangent<T: Real>(&self, q: &SVector<T, NQ>, delta: &SVector<T, NV>) -> SVector<T, NQ>;

    /// `(∂τ/∂q, ∂τ/∂v)` of inverse dynamics at `(q, v, a)` (`∂/∂q` in the tangent space), if
    /// the model has them: then [`constraint_dynamics_derivatives`] takes the analytical
    /// route. `None` (the default) takes the dual route.
    #[allow(clippy::type_complexity)]
    fn inverse_dynamics_derivatives<T: Float>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> Option<(SMatrix<T, NV, NV>, SMatrix<T, NV, NV>)> {
        let _ = (q, v, a);
        None
    }
}

/// A fixed-base [`FramesModel`] as a [`TangentModel`] (its tangent is `δ` itself).
#[derive(Clone, Copy, Debug)]
pub struct FixedBase<'a, M>(pub &'a M);

/// A [`FloatingFramesModel`] as a [`TangentModel`]: `δ = (v, ω, q̇ⱼ)` moves the base by
/// `M ⊕ δ = M exp₆(v, ω)` (the base velocity in the base frame, as Pinocchio's free flyer).
#[derive(Clone, Copy, Debug)]
pub struct FloatingBase<'a, M>(pub &'a M);

/// A [`TangentModel`] `B` ([`FixedBase`] or [`FloatingBase`]) with the inverse-dynamics
/// derivatives of `D`, a model of the same robot with the derivatives group (for the generic
/// frames models, their `generic()` model; for generated code with frames and
/// `derivatives = true`, the same value): [`constraint_dynamics_derivatives`] then takes the
/// analytical route.
#[derive(Clone, Copy, Debug)]
pub struct WithDerivatives<'a, B, D>(pub B, pub &'a D);

/// The inverse-dynamics derivatives a [`WithDerivatives`] takes from its second model for the
/// base `B`: a [`DerivativeModel`]'s for [`FixedBase`], a [`FloatingDerivativeModel`]'s for
/// [`FloatingBase`] (implemented for every such model; nothing to implement by hand).
pub trait BaseDerivatives<B, const NQ: usize, const NV: usize> {
    /// `(∂τ/∂q, ∂τ/∂v)` of inverse dynamics at `(q, v, a)`, `∂/∂q` in the tangent space.
    #[allow(clippy::type_complexity)]
    fn rnea_derivatives<T: Float>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>);
}

impl<M, D: DerivativeModel<N>, const N: usize> BaseDerivatives<FixedBase<'_, M>, N, N> for D {
    fn rnea_derivatives<T: Float>(
        &self,
        q: &SVector<T, N>,
        v: &SVector<T, N>,
        a: &SVector<T, N>,
    ) -> (SMatrix<T, N, N>, SMatrix<T, N, N>) {
        self.inverse_dynamics_derivatives(q, v, a)
    }
}

impl<M, D, const NQ: usize, const NV: usize> BaseDerivatives<FloatingBase<'_, M>, NQ, NV> for D
where
    D: FloatingDerivativeModel<NQ, NV>,
{
    fn rnea_derivatives<T: Float>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> (SMatrix<T, NV, NV>, SMatrix<T, NV, NV>) {
        self.inverse_dynamics_derivatives(q, v, a)
    }
}

impl<B, D, const NQ: usize, const NV: usize, const F: usize> TangentModel<NQ, NV, F>
    for WithDerivatives<'_, B, D>
where
    B: TangentModel<NQ, NV, F>,
    D: BaseDerivatives<B, NQ, NV>,
{
    const BASE_AXES: usize = B::BASE_AXES;

    fn terms<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> FramesDynamicsTerms<T, NV, F> {
        self.0.terms(q, v)
    }

    fn tangent<T: Real>(&self, q: &SVector<T, NQ>, delta: &SVector<T, NV>) -> SVector<T, NQ> {
        self.0.tangent(q, delta)
    }

    fn inverse_dynamics_derivatives<T: Float>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
        a: &SVector<T, NV>,
    ) -> Option<(SMatrix<T, NV, NV>, SMatrix<T, NV, NV>)> {
        Some(self.1.rnea_derivatives(q, v, a))
    }
}

impl<M: FramesModel<N, F>, const N: usize, const F: usize> TangentModel<N, N, F>
    for FixedBase<'_, M>
{
    const BASE_AXES: usize = 0;

    fn terms<T: Real>(&self, q: &SVector<T, N>, v: &SVector<T, N>) -> FramesDynamicsTerms<T, N, F> {
        self.0.frames_dynamics_terms(q, v)
    }

    fn tangent<T: Real>(&self, _: &SVector<T, N>, delta: &SVector<T, N>) -> SVector<T, N> {
        *delta
    }
}

impl<M, const NQ: usize, const NV: usize, const F: usize> TangentModel<NQ, NV, F>
    for FloatingBase<'_, M>
where
    M: FloatingFramesModel<NQ, NV, F>,
{
    const BASE_AXES: usize = 6;

    fn terms<T: Real>(
        &self,
        q: &SVector<T, NQ>,
        v: &SVector<T, NV>,
    ) -> FramesDynamicsTerms<T, NV, F> {
        self.0.frames_dynamics_terms(q, v)
    }

    /// The position moves by `R v`, the quaternion `(u, w)` by `½ (u, w) ⊗ (ω, 0) =
    /// ½ (w ω + u × ω, −u · ω)`, joint `i` by `δ[6 + i]`.
    fn tangent<T: Real>(&self, q: &SVector<T, NQ>, delta: &SVector<T, NV>) -> SVector<T, NQ> {
        let half = T::from_f64(0.5);
        let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
        let (one, two) = (T::one(), T::from_f64(2.0));
        // R of the unit quaternion (x, y, z, w), row by row.
        let r = [
            [
                one - two * (y * y + z * z),
                two * (x * y - z * w),
                two * (x * z + y * w),
            ],
            [
                two * (x * y + z * w),
                one - two * (x * x + z * z),
                two * (y * z - x * w),
            ],
            [
                two * (x * z - y * w),
                two * (y * z + x * w),
                one - two * (x * x + y * y),
            ],
        ];
        let (lin, om) = (
            [delta[0], delta[1], delta[2]],
            [delta[3], delta[4], delta[5]],
        );
        let u = [x, y, z];
        let cross = [
            u[1] * om[2] - u[2] * om[1],
            u[2] * om[0] - u[0] * om[2],
            u[0] * om[1] - u[1] * om[0],
        ];
        SVector::from_fn(|k, _| match k {
            0..3 => r[k][0] * lin[0] + r[k][1] * lin[1] + r[k][2] * lin[2],
            3..6 => half * (w * om[k - 3] + cross[k - 3]),
            6 => -(half * (u[0] * om[0] + u[1] * om[1] + u[2] * om[2])),
            _ => delta[k - 1],
        })
    }
}

/// [`constraint_dynamics_derivatives`]' result: the solution and its derivatives, each
/// `∂/∂q` column `k` along the tangent direction `eₖ` (`d/dε` at `q ⊕ ε eₖ`: for a floating
/// base, the base's velocity in its own frame, as Pinocchio's `integrate`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintDynamicsDerivatives<T: Float, const NV: usize, const K: usize> {
    /// The solution (as [`constraint_dynamics`](super::constraint_dynamics) returns it).
    pub dynamics: ConstraintDynamics<T, NV, K>,
    /// `∂q̈/∂q`, NV×NV (Pinocchio's `ddq_dq`).
    pub ddq_dq: SMatrix<T, NV, NV>,
    /// `∂q̈/∂v`, NV×NV (`ddq_dv`).
    pub ddq_dv: SMatrix<T, NV, NV>,
    /// `∂q̈/∂τ`, NV×NV (`ddq_dtau`).
    pub ddq_dtau: SMatrix<T, NV, NV>,
    /// `∂λ/∂q`, K×NV (`dlambda_dq`).
    pub dlambda_dq: SMatrix<T, K, NV>,
    /// `∂λ/∂v`, K×NV (`dlambda_dv`).
    pub dlambda_dv: SMatrix<T, K, NV>,
    /// `∂λ/∂τ`, K×NV (`dlambda_dtau`).
    pub dlambda_dtau: SMatrix<T, K, NV>,
}

/// `x` as duals: constants, or seeded with the tangent `dx`.
fn seeded<T: Float, const R: usize>(
    x: &SVector<T, R>,
    dx: Option<&SVector<T, R>>,
) -> SVector<Dual<T>, R> {
    SVector::from_fn(|k, _| Dual {
        re: x[k],
        eps: dx.map_or(<T as Real>::zero(), |d| d[k]),
    })
}

/// The directional derivatives, along the seeds in `q` and `v`, of the KKT residuals at the
/// solution `(q̈, λ)` held fixed: `∂r₁ = ∂M q̈ + ∂n − ∂Jcᵀ λ` and `∂r₂ = ∂Jc q̈ + ∂γ − ∂c`
/// (`c` the Baumgarte target).
fn residual_tangents<M, T, const NQ: usize, const NV: usize, const F: usize, const K: usize>(
    model: &M,
    (q, v): (&SVector<Dual<T>, NQ>, &SVector<Dual<T>, NV>),
    constraints: &ConstraintSet<F, K>,
    solution: &ConstraintDynamics<T, NV, K>,
) -> (SVector<T, NV>, SVector<T, K>)
where
    M: TangentModel<NQ, NV, F>,
    T: Float,
{
    let terms = model.terms(q, v);
    let kin = constraints.kinematics(&terms, v);
    let (dm, dn) = (
        terms.mass_matrix.map(|x| x.eps),
        terms.nonlinear_effects.map(|x| x.eps),
    );
    let dj = kin.jacobian.map(|x| x.eps);
    let (qdd, lambda) = (&solution.qdd, &solution.lambda);
    let r1 = dm * qdd + dn - dj.transpose() * lambda;
    let r2 = dj * qdd + kin.drift.map(|x| x.eps) - kin.correction.map(|x| x.eps);
    (r1, r2)
}

/// The residuals' partials `(∂r₁/∂q, ∂r₂/∂q, ∂r₁/∂v, ∂r₂/∂v)` at the solution by the dual
/// route: [`residual_tangents`] along each tangent direction (2 NV evaluations of the frames
/// terms and the kinematics on [`Dual`]s).
#[allow(clippy::type_complexity)]
fn dual_partials<M, T, const NQ: usize, const NV: usize, const F: usize, const K: usize>(
    model: &M,
    (q, v): (&SVector<T, NQ>, &SVector<T, NV>),
    constraints: &ConstraintSet<F, K>,
    dynamics: &ConstraintDynamics<T, NV, K>,
) -> (
    SMatrix<T, NV, NV>,
    SMatrix<T, K, NV>,
    SMatrix<T, NV, NV>,
    SMatrix<T, K, NV>,
)
where
    M: TangentModel<NQ, NV, F>,
    T: Float,
{
    let (mut r1q, mut r2q) = (SMatrix::<T, NV, NV>::zeros(), SMatrix::<T, K, NV>::zeros());
    let (mut r1v, mut r2v) = (SMatrix::<T, NV, NV>::zeros(), SMatrix::<T, K, NV>::zeros());
    let (q0, v0) = (seeded(q, None), seeded(v, None));
    for k in 0..NV {
        let e =
            SVector::<T, NV>::from_fn(|i, _| <T as Real>::from_f64(f64::from(u8::from(i == k))));
        let dq = model.tangent(q, &e);
        let (r1, r2) =
            residual_tangents(model, (&seeded(q, Some(&dq)), &v0), constraints, dynamics);
        r1q.set_column(k, &r1);
        r2q.set_column(k, &r2);
        let (r1, r2) = residual_tangents(model, (&q0, &seeded(v, Some(&e))), constraints, dynamics);
        r1v.set_column(k, &r1);
        r2v.set_column(k, &r2);
    }
    (r1q, r2q, r1v, r2v)
}

/// `∂q̈` and `∂λ` of [`constraint_dynamics`](super::constraint_dynamics) at the state `(q, v)` under the efforts `tau`
/// and the `constraints`, with respect to `q` (in the tangent space: column `k` is
/// `d/dε` at `q ⊕ ε eₖ`), `v` and `τ` — Pinocchio's `computeConstraintDynamicsDerivatives`,
/// with the same conventions (`λ` the forces on the robot, `M q̈ + n = τ + Jcᵀ λ`).
///
/// By implicit differentiation of the KKT system at the solution: with the residuals
/// `r₁ = M q̈ + n − τ − Jcᵀ λ` and `r₂ = Jc q̈ + γ + Kp e + Kd Jc v` (zero at the solution),
/// `∂λ = (D + μ I)⁻¹ (Jc M⁻¹ ∂r₁ − ∂r₂)` and `∂q̈ = M⁻¹ (Jcᵀ ∂λ − ∂r₁)`, `D = Jc M⁻¹ Jcᵀ`
/// the Delassus matrix and `μ` the damping of `settings` (`∂r/∂τ = (−I, 0)`). The partials of
/// `r₁`, `r₂` along each tangent direction come by one of two routes, both exact:
///
/// - the analytical route, when `model` has inverse-dynamics derivatives
///   ([`TangentModel::inverse_dynamics_derivatives`]: a model wrapped in [`WithDerivatives`]):
///   `∂r₁ = ∂RNEA(q, v, q̈) − ∂(Jcᵀ λ)` and `∂r₂` in closed form from the frames' Jacobians
///   and spatial velocities (the contact forces' effort and each constraint's acceleration
///   and Baumgarte target, over the columns of the frames' supports), for every constraint
///   type, reference frame, loop closure and Baumgarte gain;
/// - otherwise the dual route: one evaluation of `model`'s frames terms and of
///   [`ConstraintSet::kinematics`] on [`Dual`] numbers per direction (2 NV evaluations, several
///   times slower).
///
/// For `μ = 0` this is the exact derivative. For `μ > 0` (redundant
/// constraints, where `D` is singular) `∂λ` is the minimum-norm solution of
/// `D ∂λ = Jc M⁻¹ ∂r₁ − ∂r₂`, found by the same proximal iterations as `λ` (see
/// [`ProximalSettings`]; stopping at a residual of `accuracy` relative to the right-hand
/// side): the derivative of the minimum-norm `λ` the proximal solve converges to, where the
/// constraints' rank is constant. It agrees with Pinocchio's, which differentiates the
/// same solution. Allocation-free (on the stack: mind `NV` for large robots).
///
/// Fails as [`constraint_dynamics`](super::constraint_dynamics) does (a singular Delassus matrix with `mu = 0` is an
/// error naming the dependent row, never a NaN), or if a derivative is not finite.
///
/// ```
/// use dynctl_runtime::constraints::{constraint_dynamics_derivatives, ConstraintSet};
/// use dynctl_runtime::constraints::{ContactType, FixedBase, ProximalSettings};
/// use dynctl_runtime::constraints::{ReferenceFrame, RigidConstraintModel};
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{FramesModel, GenericModel};
///
/// // The planar arm's tip pinned to the world in its plane (the x and y rows of a point
/// // contact, damped for the redundant z row).
/// let model = dynctl_runtime::model::examples::planar_2r();
/// let arm = GenericModel::<2>::new(model, None)?.with_frames(["tip"])?;
/// let tip = arm.frame_id("tip").expect("a frame");
/// let pin = RigidConstraintModel::to_world(ContactType::Contact3D, tip, ReferenceFrame::Local);
/// let set = ConstraintSet::<1, 3>::new([pin])?;
/// let (q, v, tau) = (SVector::from([0.3, 0.4]), SVector::from([0.1, -0.2]), SVector::zeros());
/// let settings = ProximalSettings::new(1e-9, 50, 1e-12)?;
/// let d = constraint_dynamics_derivatives(&FixedBase(&arm), &q, &v, &tau, &set, &settings)?;
/// // A pinned arm does not move whatever the effort: q̈ does not depend on τ.
/// assert!(d.ddq_dtau.norm() < 1e-6);
/// // The force does: pushing the arm pushes the pin.
/// assert!(d.dlambda_dtau.norm() > 1e-3);
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub fn constraint_dynamics_derivatives<
    M,
    T,
    const NQ: usize,
    const NV: usize,
    const F: usize,
    const K: usize,
>(
    model: &M,
    q: &SVector<T, NQ>,
    v: &SVector<T, NV>,
    tau: &SVector<T, NV>,
    constraints: &ConstraintSet<F, K>,
    settings: &ProximalSettings,
) -> Result<ConstraintDynamicsDerivatives<T, NV, K>, Error>
where
    M: TangentModel<NQ, NV, F>,
    T: Float,
{
    let terms = model.terms(q, v);
    let (dynamics, delassus) = solve(&terms, v, tau, constraints, settings)?;
    let (r1q, r2q, r1v, r2v) = match model.inverse_dynamics_derivatives(q, v, &dynamics.qdd) {
        Some((mut r1q, r1v)) => {
            let (mut r2q, mut r2v) = (SMatrix::zeros(), SMatrix::zeros());
            let x = (v, &dynamics.qdd, &dynamics.lambda);
            let out = (&mut r1q, &mut r2q, &mut r2v);
            analytical::residual_partials(&terms, x, (constraints, M::BASE_AXES), out);
            (r1q, r2q, r1v, r2v)
        }
        None => dual_partials(model, (q, v), constraints, &dynamics),
    };
    let mut out = ConstraintDynamicsDerivatives {
        dynamics,
        ddq_dq: SMatrix::zeros(),
        ddq_dv: SMatrix::zeros(),
        ddq_dtau: SMatrix::zeros(),
        dlambda_dq: SMatrix::zeros(),
        dlambda_dv: SMatrix::zeros(),
        dlambda_dtau: SMatrix::zeros(),
    };
    kkt_tail(&delassus, settings, [(&r1q, &r2q), (&r1v, &r2v)], &mut out)?;
    let motion = [
        out.ddq_dq.as_slice(),
        out.ddq_dv.as_slice(),
        out.ddq_dtau.as_slice(),
    ];
    let forces = [
        out.dlambda_dq.as_slice(),
        out.dlambda_dv.as_slice(),
        out.dlambda_dtau.as_slice(),
    ];
    // Without an early exit, so that the test of each block vectorises.
    let all_finite = (motion.into_iter().chain(forces)).fold(true, |ok, block| {
        block.iter().fold(ok, |ok, x| ok & x.is_finite())
    });
    let probe = if all_finite {
        <T as Real>::zero()
    } else {
        <T as Real>::from_f64(f64::NAN)
    };
    finite([&probe], "constraint_dynamics_derivatives")?;
    Ok(out)
}

/// `X = (D + μ I)⁻¹ B` for the columns of `B` by `settings`, written into `x`: with `inverse`
/// (`D⁻¹`, for `μ = 0`) one product, otherwise [`Delassus::proximal`]'s iterations.
fn delassus_solve<T: Float, const NV: usize, const K: usize, const C: usize>(
    delassus: &Delassus<T, NV, K>,
    (damped, inverse): (&DampedFactor<T, K>, Option<&SMatrix<T, K, K>>),
    b: &SMatrix<T, K, C>,
    settings: &ProximalSettings,
    x: &mut SMatrix<T, K, C>,
) {
    match inverse {
        Some(inverse) => x.gemm(<T as Real>::one(), inverse, b, <T as Real>::zero()),
        None => *x = delassus.proximal(damped, b, settings),
    }
}

/// `D⁻¹ = L⁻ᵀ L⁻¹` from the Cholesky factor `D = L Lᵀ`: `L⁻¹` by forward substitution on the
/// identity's columns (lower triangular), then its Gram matrix.
fn cholesky_inverse<T: Float, const K: usize>(chol: &DampedFactor<T, K>) -> SMatrix<T, K, K> {
    let l = chol.l();
    let mut inv = SMatrix::<T, K, K>::zeros();
    for j in 0..K {
        inv[(j, j)] = <T as Real>::one() / l[(j, j)];
        for i in j + 1..K {
            let s = (j..i).fold(<T as Real>::zero(), |s, m| s + l[(i, m)] * inv[(m, j)]);
            inv[(i, j)] = -s / l[(i, i)];
        }
    }
    let mut out = SMatrix::<T, K, K>::zeros();
    for a in 0..K {
        for b in 0..=a {
            let s = (a..K).fold(<T as Real>::zero(), |s, i| s + inv[(i, a)] * inv[(i, b)]);
            out[(a, b)] = s;
            out[(b, a)] = s;
        }
    }
    out
}

/// The implicit derivative of the KKT system from the residuals' partials `(∂r₁, ∂r₂)` along
/// `q` and along `v`, written into `out`: with `A = (D + μ I)⁻¹ Jc M⁻¹` (`= −∂λ/∂τ`, for
/// `∂r₁/∂τ = −I` and `∂r₂/∂τ = 0`), `G = M⁻¹ − M⁻¹ Jcᵀ A` (`= ∂q̈/∂τ`) and
/// `P = (D + μ I)⁻¹ ∂r₂`: `∂λ = A ∂r₁ − P` and `∂q̈ = −G ∂r₁ − M⁻¹ Jcᵀ P`, each block a product
/// into its place in `out` (one inverse of `M`, from its tree-sparse factor).
fn kkt_tail<T: Float, const NV: usize, const K: usize>(
    delassus: &Delassus<T, NV, K>,
    settings: &ProximalSettings,
    partials: [(&SMatrix<T, NV, NV>, &SMatrix<T, K, NV>); 2],
    out: &mut ConstraintDynamicsDerivatives<T, NV, K>,
) -> Result<(), Error> {
    let damped = delassus.damped(settings)?;
    let inverse = (settings.mu() == 0.0).then(|| cholesky_inverse(&damped));
    let solver = (&damped, inverse.as_ref());
    let (one, zero) = (<T as Real>::one(), <T as Real>::zero());
    let minv_jt = &delassus.minv_jt;
    let mut a = SMatrix::<T, K, NV>::zeros();
    delassus_solve(delassus, solver, &minv_jt.transpose(), settings, &mut a);
    out.dlambda_dtau = -a;
    out.ddq_dtau = delassus.mass.inverse();
    out.ddq_dtau.gemm(-one, minv_jt, &a, one);
    let g = &out.ddq_dtau;
    let blocks = [
        (&mut out.ddq_dq, &mut out.dlambda_dq),
        (&mut out.ddq_dv, &mut out.dlambda_dv),
    ];
    for ((ddq, dlambda), (r1, r2)) in blocks.into_iter().zip(partials) {
        // P = (D + μ I)⁻¹ ∂r₂ ;  ∂q̈ = −G ∂r₁ − M⁻¹ Jcᵀ P ;  ∂λ = A ∂r₁ − P
        delassus_solve(delassus, solver, r2, settings, dlambda);
        ddq.gemm(-one, g, r1, zero);
        ddq.gemm(-one, minv_jt, dlambda, one);
        dlambda.gemm(one, &a, r1, -one);
    }
    Ok(())
}
